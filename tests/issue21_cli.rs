//! Issue 21, items 1, 6, 8, 10, 11: wrong answers without a warning (mimic missing roots), one
//! rule for the theory's JSON, the scene parser naming the key the user wrote, help claims
//! that are true, and messages. Every test here failed on main before the fix.

use roughgas::model::{ImpurityProblem, MixtureProblem};
use roughgas::theory::mimic::{
    common_coefficient_mass_ratio, mimic_checked, CrossCheck, Setting, CHECK_TOL,
};
use roughgas::theory::mixture::{evolution::relax_mixture, mixture_hcs};
use roughgas::theory::RatioState;
use serde_json::Value;
mod common;

use common::cli::run_parts as run;

fn json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

fn refused(args: &[&str]) -> String {
    let (code, _, err) = run(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    err
}

fn common(size_ratio: f64) -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, size_ratio).unwrap()
}

// ---- item 1: mimic finds every root the closed condition finds --------------------------------

/// Along sigma1/sigma2 in [1/4, 4] (28 points, log) at x1 = 0.5 and 0.8, with common
/// coefficients: the HCS route finds the closed condition's m1/m2 (eq. 4.4) at every point,
/// to `CHECK_TOL` = 1e-8 (the HCS solver's residual 1e-10 over d ln tau/d ln mu ~ 0.2, a
/// factor 20 of margin), and the run-time check says they agree. On main 4 and 9 of these 28
/// points had no solution.
#[test]
fn mimic_agrees_with_the_closed_condition_along_curves() {
    for x1 in [0.5, 0.8] {
        let setting = Setting::Mixture { x1, pair11: None };
        for k in 0..28 {
            let s = 0.25 * 16f64.powf(k as f64 / 27.0);
            let (sols, check) = mimic_checked(&common(s), setting);
            let closed = common_coefficient_mass_ratio(s, x1);
            assert!(
                matches!(check, CrossCheck::Agree { .. }),
                "x1 {x1} size {s}: {check:?} {sols:?}"
            );
            assert!(
                sols.iter()
                    .any(|m| (m.mass_ratio / closed - 1.0).abs() < CHECK_TOL),
                "x1 {x1} size {s}: {sols:?} vs {closed}"
            );
        }
    }
}

/// The mixture HCS solver found no root at m1/m2 = 2.7392, sigma1/sigma2 = 2, x1 = 0.5 (the
/// bisection lost the branch where its partner on the conic runs off to infinity). Around
/// it, the physical branch is the fixed point the time integration reaches from equal
/// temperatures (an independent route: RK4 to |dy/ds| < 1e-12, so the ratios agree to 1e-8).
#[test]
fn mixture_hcs_has_the_attracting_root_where_it_lost_the_branch() {
    for mu in [2.7384, 2.7388, 2.7392, 2.7396, 2.74] {
        let mut b = common(2.0);
        b.impurity.mass = mu;
        let m = MixtureProblem::new(b, None, 0.5).unwrap();
        let h = mixture_hcs(&m);
        let ph = h
            .physical_branch()
            .unwrap_or_else(|| panic!("mu {mu}: {h:?}"));
        let e = relax_mixture(&m, RatioState::equal(), 1e4).unwrap();
        assert!(e.converged);
        for (a, b) in [
            (ph.tau_tr, e.state.tau_tr),
            (ph.tau_rot, e.state.tau_rot),
            (ph.theta, e.state.theta),
        ] {
            assert!((a / b - 1.0).abs() < 1e-8, "mu {mu}: {a} vs {b}");
        }
    }
}

/// The case on the command line: a solution, and the check line saying the routes
/// agree (JSON: `cross_check.status`).
#[test]
fn mimic_cli_reports_the_root_and_the_cross_check() {
    let (code, out, err) = run(&["mimic", "--size-ratio", "2", "--concentration", "0.5"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NO SOLUTION"), "{out}");
    assert!(out.contains("m1/m2 = 2.42065   "), "{out}");
    assert!(out.contains("agrees with the HCS route"), "{out}");
    let d = json(&[
        "mimic",
        "--size-ratio",
        "2",
        "--concentration",
        "0.5",
        "--json",
    ]);
    assert_eq!(d["cross_check"]["status"], "agree", "{d}");
    let closed = d["cross_check"]["closed_form"].as_f64().unwrap();
    assert!((d["mass_ratio"].as_f64().unwrap() / closed - 1.0).abs() < CHECK_TOL);
    // unequal coefficients: the closed condition does not apply, and says so
    let d = json(&["mimic", "--size-ratio", "2", "--alpha12", "0.7", "--json"]);
    assert_eq!(d["cross_check"]["status"], "not_applicable", "{d}");
    let (_, csv, _) = run(&[
        "mimic",
        "--from",
        "0.5",
        "--to",
        "3",
        "--points",
        "6",
        "--concentration",
        "0.8",
    ]);
    let rows: Vec<&str> = csv.lines().skip(2).collect();
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().all(|r| r.ends_with(",agree")), "{csv}");
}

// ---- item 6: the top level is the theory asked for ---------------------------------------------

/// `hcs --theory sonine --json`: `impurity.tau_rot` is the Sonine value (the library's Sonine
/// solver, exactly; on main it was the Maxwellian one), and the Maxwellian under `maxwellian`
/// equals plain `hcs --json`'s top level.
#[test]
fn sonine_json_has_the_sonine_answer_on_top_and_the_maxwellian_beside_it() {
    let flags = ["--size-ratio", "2", "--mass-ratio", "8"];
    let mut a = vec!["hcs", "--theory", "sonine", "--json"];
    a.extend(flags);
    let s = json(&a);
    let mut b = vec!["hcs", "--json"];
    b.extend(flags);
    let m = json(&b);
    assert_eq!(s["theory"], "sonine");
    assert_eq!(m["theory"], "maxwellian");
    assert_eq!(s["maxwellian"]["impurity"], m["impurity"]);
    assert_eq!(s["maxwellian"]["host"], m["host"]);
    assert!(s["maxwellian"]["impurity"]["branches"].is_array());
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 8.0, 2.0).unwrap();
    let lib = roughgas::theory::sonine::sonine_hcs(&p, roughgas::theory::sonine::Level::Quadratic);
    let roughgas::theory::sonine::SonineImpurityState::Hcs(i) = lib.impurity else {
        panic!("no Sonine HCS")
    };
    // the same solver on the same problem: equal up to the rounding of a different call path
    // (1e-12; the Maxwellian value differs by 3 % here)
    let close = |a: &Value, b: f64| (a.as_f64().unwrap() / b - 1.0).abs() < 1e-12;
    assert!(close(&s["impurity"]["tau_rot"], i.tau_rot), "{s}");
    assert!(close(&s["impurity"]["tau_tr"], i.tau_tr), "{s}");
    assert_ne!(s["impurity"]["tau_rot"], m["impurity"]["tau_rot"]);
    // the sweep's main columns are the same Sonine numbers
    let (code, csv, err) = run(&[
        "sweep",
        "--vary",
        "alpha",
        "--from",
        "0.9",
        "--to",
        "0.9",
        "--points",
        "1",
        "--size-ratio",
        "2",
        "--mass-ratio",
        "8",
        "--theory",
        "sonine",
    ]);
    assert_eq!(code, 0, "{err}");
    let row: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert!(
        (row[6].parse::<f64>().unwrap() / i.tau_rot - 1.0).abs() < 1e-12,
        "{csv}"
    );
}

/// `--sonine-level` without `--theory sonine` is refused in hcs, sweep and batch (on main hcs
/// and sweep ignored it).
#[test]
fn sonine_level_without_sonine_is_refused_everywhere() {
    let e = refused(&["hcs", "--sonine-level", "linear"]);
    assert!(
        e.contains("--sonine-level") && e.contains("--theory sonine"),
        "{e}"
    );
    let e = refused(&[
        "sweep",
        "--vary",
        "alpha",
        "--from",
        "0.5",
        "--to",
        "1",
        "--points",
        "2",
        "--sonine-level",
        "linear",
    ]);
    assert!(e.contains("--sonine-level"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "[grid]\nalpha = [0.9]\n").unwrap();
    let e = refused(&[
        "batch",
        plan.to_str().unwrap(),
        "--sonine-level",
        "linear",
        "--quiet",
    ]);
    assert!(e.contains("--sonine-level"), "{e}");
    let e = refused(&[
        "hcs",
        "--theory",
        "maxwellian",
        "--sonine-level",
        "quadratic",
    ]);
    assert!(e.contains("--sonine-level"), "{e}");
}

// ---- item 8: the scene parser names the key the user wrote -------------------------------------

fn printed_scene() -> String {
    let (code, out, err) = run(&["scene", "--print"]);
    assert_eq!(code, 0, "{err}");
    out
}

fn check_scene(text: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.toml");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = run(&["scene", "--scene", p.to_str().unwrap()]);
    (code, err)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

#[test]
fn unknown_keys_are_named_as_written_with_their_line() {
    let base = printed_scene();
    // appended to a printed scene (it lands in [md])
    let text = format!("{base}bogus_key = 1\n");
    let (code, err) = check_scene(&text);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("md.bogus_key"), "{err}");
    assert!(
        err.contains(&format!("line {}", line_of(&text, "bogus_key"))),
        "{err}"
    );
    assert!(!err.contains("dsmc.sample_every"), "{err}");
    // a typo in [physics], with a count written as a float elsewhere (the second parse)
    let text = base
        .replace("alpha12 = ", "alfa12 = ")
        .replace("hosts = 10000", "hosts = 1e4");
    let (code, err) = check_scene(&text);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("physics.alfa12"), "{err}");
    assert!(
        err.contains(&format!("line {}", line_of(&text, "alfa12"))),
        "{err}"
    );
    assert!(!err.contains("sample_every"), "{err}");
    // an md alias that is wrong elsewhere is named as the user wrote it
    let text = "[md]\nsample_interval = 0.5\nhosts = 1e3\nbogus = 2\n";
    let (code, err) = check_scene(text);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("md.bogus") && err.contains("line 4"), "{err}");
}

#[test]
fn counts_as_floats_are_accepted_in_printed_scenes_and_plans() {
    let base = printed_scene();
    assert!(base.contains("hosts = 10000"));
    let (code, err) = check_scene(&base.replacen("hosts = 10000", "hosts = 1e4", 1));
    assert_eq!(code, 0, "{err}");
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(
        &plan,
        "methods = [\"dsmc\"]\n[base.dsmc]\nsample_interval = 2.0\nhosts = 1e3\n[grid]\nalpha = [0.9]\n",
    )
    .unwrap();
    let out = dir.path().join("o.jsonl");
    // resolve only (a dry run is not in the CLI): a plan that resolves shows the point count
    let (code, _, err) = run(&[
        "batch",
        plan.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "1/2",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let p = roughgas::batch::Plan::load(&plan).unwrap();
    assert_eq!(p.points[0].scene.dsmc.sample_interval, 2.0);
    assert_eq!(p.points[0].scene.dsmc.hosts, 1000);
}

// ---- item 10: help and README claims that are checked ----------------------------------------

fn help(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{err}");
    out
}

#[test]
fn help_states_the_real_minimum_and_lists_every_figure() {
    let h = help(&["dsmc", "--help"]);
    let hosts = h.split("--hosts").nth(1).unwrap();
    let want = format!("(>= {})", roughgas::dsmc::MIN_HOSTS);
    assert!(hosts[..200.min(hosts.len())].contains(&want), "{hosts}");
    // the minimum in help is the one enforced
    let below = (roughgas::dsmc::MIN_HOSTS - 1).to_string();
    let e = refused(&["dsmc", "--hosts", &below]);
    assert!(e.contains("--hosts"), "{e}");
    let f = help(&["figure", "--help"]);
    assert!(!f.contains("MD skipped"), "{f}");
    let top = help(&["--help"]);
    for name in ["mixture", "mimicry", "cumulants", "transient"] {
        assert!(top.contains(name), "{name}: {top}");
    }
    let d = help(&["dsmc", "--help"]);
    assert!(
        !d.contains("shortens the transient of heavy impurities"),
        "{d}"
    );
}

/// The README's Sonine accuracy statement names the trust the tool gives at sigma1/sigma2 =
/// 1.25 (equal density, alpha = 0.9): `poor`.
#[test]
fn readme_sonine_claim_matches_the_trust_mark() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        readme.contains("`poor` at σ1/σ2 = 1.25"),
        "README row changed"
    );
    let d = json(&[
        "hcs",
        "--theory",
        "sonine",
        "--size-ratio",
        "1.25",
        "--mass-ratio",
        "1.953125",
        "--json",
    ]);
    assert_eq!(d["impurity"]["trust"], "poor", "{d}");
    assert!(!readme.contains("7.8 s wall"));
}

// ---- item 11: messages ----------------------------------------------------------------------

/// Range errors of settings name the flag on the command line and the key in a scene; every
/// error (ours and clap's) has the same prefix.
#[test]
fn range_errors_name_flags_and_keys_in_one_style() {
    for (args, flag) in [
        (vec!["dsmc", "--hosts", "5"], "`--hosts`"),
        (vec!["dsmc", "--replicas", "0"], "`--replicas`"),
        (
            vec!["dsmc", "--sample-interval", "-1"],
            "`--sample-interval`",
        ),
        (vec!["md", "--packing", "0.9"], "`--packing`"),
        (vec!["md", "--hosts", "3"], "`--hosts`"),
        (
            vec![
                "md",
                "--checkpoint",
                "/nonexistent-dir/x.ck",
                "--every",
                "0",
            ],
            "`--every`",
        ),
        (vec!["hcs", "--alpha", "2"], "`--alpha`"),
    ] {
        let e = refused(&args);
        assert!(e.contains(flag), "{args:?}: {e}");
        assert!(e.starts_with("roughgas: error: "), "{e}");
    }
    let (code, e) = check_scene("[dsmc]\nhosts = 5\n");
    assert_eq!(code, 2);
    assert!(e.contains("`dsmc.hosts`"), "{e}");
    // clap's errors carry the same prefix
    let e = refused(&["hcs", "--no-such-flag"]);
    assert!(e.starts_with("roughgas: error: "), "{e}");
    let e = refused(&[
        "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "1.5",
    ]);
    assert!(e.starts_with("roughgas: error: "), "{e}");
    let e = refused(&["mimic", "--from", "1"]);
    assert!(e.contains("--to is required with --from"), "{e}");
    assert!(!e.contains("missing for"), "{e}");
}

/// An elastic gas (alpha = 1, beta = +-1 conserves energy) does not cool: zeta prints 0, not
/// the rounding residue of the gains and losses (1.3e-16 on main); the tracer and the
/// mixture, human, JSON and CSV.
#[test]
fn the_elastic_gas_has_zeta_zero_and_numbers_print_as_decimals() {
    let (_, out, _) = run(&["hcs", "--alpha", "1", "--beta", "1"]);
    assert!(out.contains("zeta = 0 "), "{out}");
    let d = json(&["hcs", "--alpha", "1", "--beta", "1", "--json"]);
    assert_eq!(d["host"]["zeta"], 0.0);
    let d = json(&[
        "hcs",
        "--alpha",
        "1",
        "--beta",
        "1",
        "--concentration",
        "0.5",
        "--json",
    ]);
    assert_eq!(d["host"]["zeta"], 0.0, "{d}");
    let (_, csv, _) = run(&[
        "sweep", "--vary", "beta", "--from", "-1", "--to", "1", "--points", "2", "--alpha", "1",
    ]);
    for row in csv.lines().skip(2) {
        assert_eq!(row.split(',').nth(4), Some("0.0"), "{csv}");
    }
    // a dissipative gas keeps its zeta (the threshold is 1e-13, rates are O(1))
    let d = json(&["hcs", "--alpha", "0.999", "--beta", "1", "--json"]);
    assert!(d["host"]["zeta"].as_f64().unwrap() > 1e-3, "{d}");
    // the mixture's human output prints decimals, not `1.000000e0`
    let (_, out, _) = run(&["hcs", "--concentration", "0.5"]);
    assert!(!out.contains("e0") && !out.contains("e-1"), "{out}");
    assert!(out.contains("tau_tr = T1tr/T2tr = 1 "), "{out}");
}

/// Grid values and derived parameters are the intended decimals: 0.84 (not
/// 0.8400000000000001), the equal-density mass 0.5375^3 = 0.155287109375 (not
/// 0.15528710937499998), and a mimic curve's sizes.
#[test]
fn grids_and_derived_parameters_print_as_the_intended_decimals() {
    let (_, csv, _) = run(&[
        "sweep", "--vary", "alpha", "--from", "0.6", "--to", "1", "--points", "11",
    ]);
    assert!(csv.lines().any(|l| l.starts_with("0.84,")), "{csv}");
    let (_, csv, _) = run(&[
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "0.6",
        "--points",
        "5",
        "--mass-law",
        "equal-density",
    ]);
    assert!(csv.contains("\n0.525,0.144703125,"), "{csv}");
    let (_, csv, _) = run(&[
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "0.5375",
        "--to",
        "0.6",
        "--points",
        "2",
        "--mass-law",
        "equal-density",
    ]);
    assert!(csv.contains("\n0.5375,0.155287109375,"), "{csv}");
    let (_, csv, _) = run(&["mimic", "--from", "0.6", "--to", "1", "--points", "11"]);
    assert!(csv.lines().any(|l| l.starts_with("0.84,")), "{csv}");
}

/// A batch cannot run DSMC or MD of a mixture yet: refused when the plan is read (exit 2),
/// not silently run as the tracer.
#[test]
fn batch_refuses_simulations_of_a_mixture() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(
        &plan,
        "methods = [\"dsmc\"]\n[base.physics]\nconcentration = 0.3\n[grid]\nalpha = [0.9]\n",
    )
    .unwrap();
    let e = refused(&["batch", plan.to_str().unwrap(), "--quiet"]);
    assert!(e.contains("physics.concentration"), "{e}");
}
