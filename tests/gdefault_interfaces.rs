//! The default orientation level E = 1 of the Galerkin theory (derivations/galerkin.md §17):
//! every route without `--galerkin-orientation` (hcs, sweep, batch) gives the numbers of the
//! same route with `--galerkin-orientation 1`; reproduce lines and provenances name E at every
//! level, so an E = 0 line reruns to E = 0; an E = 0 batch key is the key earlier versions
//! wrote (eq. 17.1), so an output of an old plan without E keeps meaning E = 0: the new
//! default plan refuses it, the plan with `galerkin_orientation = 0` resumes it.

use roughgas::batch::point::fnv1a64;
use roughgas::batch::{Method, Plan, Point};

mod common;

use common::cli::{output, roughgas, run, shell};

fn ok(args: &[&str]) -> String {
    run(args).ok()
}

fn hcs(extra: &[&str]) -> serde_json::Value {
    let mut a = vec!["hcs", "--theory", "galerkin", "--json"];
    a.extend_from_slice(extra);
    serde_json::from_str(&ok(&a)).unwrap()
}

/// The runaway scene of galerkin.md §10 (sigma1/sigma2 1.5, equal density, alpha 0.9).
const RUNAWAY: [&str; 4] = ["--size-ratio", "1.5", "--mass-ratio", "3.375"];

/// A cheap ladder (K 6, P 2 against K 2, P 1) for the tests of the flags' plumbing.
const CHEAP: [&str; 4] = ["--galerkin-spin-nodes", "6", "--galerkin-laguerre", "2"];

/// Tolerance on the identical impurity's ratios at the default level (the error estimate of
/// [`identical_impurity_has_ratios_one_at_the_default_level`]).
const IDENTITY: f64 = 1e-7;

fn tau_rot(d: &serde_json::Value) -> f64 {
    d["impurity"]["tau_rot"].as_f64().unwrap()
}

/// `hcs --theory galerkin` without E is `--galerkin-orientation 1` bit for bit, its whole
/// document (provenance included: the reproduce line names the resolved E), on the ladder
/// (20, 5, 1) against (16, 4, 1); the rungs and the provenance's settings name orientation 1.
/// At the runaway E = 0 is > 2 % away in T1rot/T2rot (galerkin.md §10, §11: ~15 %), so a
/// default that still resolved to E = 0 fails here (checked by setting
/// `DEFAULT_ORIENTATION = 0`: this test and the four below fail).
#[test]
fn hcs_default_is_orientation_level_one() {
    let default = hcs(&RUNAWAY);
    let e1 = hcs(&[&RUNAWAY[..], &["--galerkin-orientation", "1"]].concat());
    assert_eq!(default, e1);
    let rungs = default["convergence"]["rungs"].as_array().unwrap();
    let kpe = |r: &serde_json::Value| (r["spin_nodes"].clone(), r["laguerre"].clone());
    assert_eq!(kpe(&rungs[0]), (16.into(), 4.into()));
    assert_eq!(kpe(&rungs[1]), (20.into(), 5.into()));
    for r in rungs {
        assert_eq!(r["orientation"], 1);
    }
    let settings = &default["provenance"]["settings"]["rungs"];
    assert_eq!(settings[0]["orientation"], 1);
    assert_eq!(settings[1]["orientation"], 1);
    let reproduce = default["provenance"]["reproduce"].as_str().unwrap();
    assert!(
        reproduce.contains("--galerkin-spin-nodes 20 --galerkin-laguerre 5 --galerkin-decades 3.0 --galerkin-orientation 1"),
        "{reproduce}"
    );
    let e0 = hcs(&[&RUNAWAY[..], &["--galerkin-orientation", "0"]].concat());
    assert!(
        (tau_rot(&default) / tau_rot(&e0) - 1.0).abs() > 0.02,
        "the default is not E = 1: {} vs E = 0 {}",
        tau_rot(&default),
        tau_rot(&e0)
    );
}

/// The identical impurity (the default scene) at the default level: T1tr/T2tr = T1rot/T2rot = 1
/// (eq. 5.2). Error estimate: the null vector of a projected system whose floating-point floor
/// is ~1e-12 at E = 0 (galerkin.md §6.2) but 1.0e-9 in T1rot/T2rot at (20, 5, 1) (measured:
/// 0.99999999898; the oriented rung's larger, worse-conditioned system); [`IDENTITY`] = 1e-7
/// leaves two decades, a 2 % error is 2 x 10^5 tolerances (checked by hand: tau_rot x 1.02 in
/// hcs_report::galerkin_parts fails it).
#[test]
fn identical_impurity_has_ratios_one_at_the_default_level() {
    let d = hcs(&[]);
    assert_eq!(d["convergence"]["rungs"][1]["orientation"], 1);
    for k in ["tau_tr", "tau_rot"] {
        let v = d["impurity"][k].as_f64().unwrap();
        assert!((v - 1.0).abs() < IDENTITY, "{k} {v}");
    }
    assert_eq!(d["convergence"]["certificate"]["status"], "converged");
}

/// Reproduce lines name E at every level: an E = 0 document's line carries
/// `--galerkin-orientation 0` (without it, it would now rerun at E = 1) and reruns to the same
/// document; the default's carries `--galerkin-orientation 1`.
#[test]
fn reproduce_lines_name_the_orientation_level_always() {
    let here = std::env::current_dir().unwrap();
    for (extra, flag) in [
        (
            &["--galerkin-orientation", "0"][..],
            "--galerkin-orientation 0",
        ),
        (&[][..], "--galerkin-orientation 1"),
    ] {
        let d = hcs(&[&CHEAP[..], &RUNAWAY[..], extra].concat());
        let reproduce = d["provenance"]["reproduce"].as_str().unwrap();
        assert!(reproduce.contains(flag), "{reproduce}");
        let again = shell(reproduce, &here).json();
        assert_eq!(again, d, "{reproduce}");
    }
}

/// The human report names E; at E = 0 only it says what E = 0 misses.
#[test]
fn human_report_names_the_level_and_warns_at_level_zero() {
    let human = |extra: &[&str]| {
        let mut a = vec!["hcs", "--theory", "galerkin"];
        a.extend_from_slice(&CHEAP);
        a.extend_from_slice(extra);
        ok(&a)
    };
    let d = human(&[]);
    assert!(d.contains("E = 1 orientation levels"), "{d}");
    assert!(!d.contains("note: E = 0"), "{d}");
    let z = human(&["--galerkin-orientation", "0"]);
    assert!(z.contains("E = 0 orientation levels"), "{z}");
    assert!(
        z.contains("note: E = 0 has no v-omega orientation correlation"),
        "{z}"
    );
}

/// `sweep --theory galerkin` without E: each row is `hcs` at the default level at its point (the
/// host solved once, the same host), the identical impurity's ratios 1 (eq. 5.2; the
/// tolerances of [`identical_impurity_has_ratios_one_at_the_default_level`]), and the
/// provenance's reproduce line and settings name E = 1.
#[test]
fn sweep_default_is_orientation_level_one() {
    let csv = ok(&[
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "1",
        "--to",
        "1.5",
        "--points",
        "2",
        "--mass-law",
        "equal-density",
        "--theory",
        "galerkin",
    ]);
    let prov = csv.lines().next().unwrap();
    assert!(prov.contains("--galerkin-orientation 1\""), "{prov}");
    assert!(prov.contains("\"orientation\":1"), "{prov}");
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |row: &[&str], k: &str| row[head.iter().position(|h| *h == k).unwrap()].to_string();
    for line in lines {
        let row: Vec<&str> = line.split(',').collect();
        let (s, m) = (col(&row, "size_ratio"), col(&row, "mass_ratio"));
        let d = hcs(&["--size-ratio", &s, "--mass-ratio", &m]);
        // the same arithmetic on the same host: equal to rounding (1e-12, 10^10 below 2 %)
        for (c, v) in [
            ("theta", &d["host"]["theta"]),
            ("tau_tr", &d["impurity"]["tau_tr"]),
            ("tau_rot", &d["impurity"]["tau_rot"]),
        ] {
            let (a, b): (f64, f64) = (col(&row, c).parse().unwrap(), v.as_f64().unwrap());
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{c} at {s}: {a} vs {b}");
        }
        assert_eq!(
            col(&row, "galerkin_status"),
            d["convergence"]["certificate"]["status"].as_str().unwrap()
        );
        if s == "1.0" {
            for c in ["tau_tr", "tau_rot"] {
                let v: f64 = col(&row, c).parse().unwrap();
                assert!((v - 1.0).abs() < IDENTITY, "{c} {v}");
            }
        }
    }
}

/// The plan of one Galerkin point (size 1.25) with `extra` keys.
fn plan_text(extra: &str) -> String {
    format!("theory = \"galerkin\"\n{extra}[grid]\nsize_ratio = [1.25]\nmass_ratio = [1.953125]\n")
}

fn key(extra: &str) -> String {
    let plan = Plan::parse(&plan_text(extra), "plan.toml", std::path::Path::new(".")).unwrap();
    assert_eq!(plan.points.len(), 1);
    plan.points[0].key.clone()
}

/// Batch keys hash the resolved E (eq. 17.1): a plan without E has the key of
/// `galerkin_orientation = 1`, not that of `= 0`; the E = 0 key is the one the code before the
/// default changed wrote for a plan without E (its hashed text, spelled out here: rung lines
/// and no orientation line), so the lines of an old output keep meaning E = 0.
#[test]
fn batch_keys_hash_the_resolved_level_and_keep_old_keys() {
    let (default, e0, e1) = (
        key(""),
        key("galerkin_orientation = 0\n"),
        key("galerkin_orientation = 1\n"),
    );
    assert_eq!(default, e1);
    assert_ne!(default, e0);
    let plan = Plan::parse(&plan_text(""), "plan.toml", std::path::Path::new(".")).unwrap();
    let scene = Point::scene_text(Method::Theory, &plan.points[0].scene);
    let old = format!("theory\n{scene}\ntheory = galerkin\nrung = 8 2 3.0\nrung = 12 3 3.0\n");
    assert_eq!(e0, format!("theory-{:016x}", fnv1a64(old.as_bytes())));
    let new = format!(
        "theory\n{scene}\ntheory = galerkin\nrung = 16 4 3.0\norientation = 1\nrung = 20 5 3.0\norientation = 1\n"
    );
    assert_eq!(default, format!("theory-{:016x}", fnv1a64(new.as_bytes())));
}

/// An output of the E = 0 plan (the same keys as an old plan without E, above) is refused by
/// the plan without E (exit 2 naming `--out`, the file untouched) and resumed by the plan with
/// `galerkin_orientation = 0` (nothing rerun); its line's provenance names
/// `--galerkin-orientation 0`.
#[test]
fn batch_output_at_level_zero_is_refused_by_the_default_plan() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.jsonl");
    let plan = dir.path().join("plan.toml");
    let batch = |extra: &str| {
        std::fs::write(&plan, plan_text(extra)).unwrap();
        output(
            roughgas()
                .args(["batch", plan.to_str().unwrap(), "--quiet", "--out"])
                .arg(&out),
        )
    };
    batch("galerkin_orientation = 0\n").ok();
    let written = std::fs::read_to_string(&out).unwrap();
    assert_eq!(written.lines().count(), 1);
    // the line's provenance (its reproduce line) names E = 0
    assert!(written.contains("--galerkin-orientation 0"), "{written}");
    let why = batch("").refused(&["--out"]);
    // the refusal says how to resume (the lead's hint, src/batch/run.rs)
    assert!(
        why.contains("`galerkin_orientation = 0` resumes them"),
        "{why}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), written);
    batch("galerkin_orientation = 0\n").ok();
    assert_eq!(std::fs::read_to_string(&out).unwrap(), written);
}
