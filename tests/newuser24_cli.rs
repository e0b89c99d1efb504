//! Findings of the newuser24 pass (session 24): each test failed before its fix.
//!
//! `NEWUSER24_BIN=/path/to/roughgas` runs these tests against another binary (how each was
//! seen to fail on the binary before its fix).

mod common;

use common::cli::{output, Run};
use std::process::Command;

/// The binary under test: `NEWUSER24_BIN` if set, else this crate's.
fn bin() -> Command {
    match std::env::var_os("NEWUSER24_BIN") {
        Some(b) => Command::new(b),
        None => Command::new(env!("CARGO_BIN_EXE_roughgas")),
    }
}

fn run(args: &[&str]) -> Run {
    output(bin().args(args))
}

/// A batch plan with an unknown key said `p.toml: line 7: unknown field `colour`` (no plan
/// key), where README promises errors naming the plan key and a scene file names
/// `physics.colour`. Now the TOML error of a plan names its key as a scene's does, with the
/// element of an array of tables (`point[1]`), also in an inline table.
#[test]
fn a_plan_with_an_unknown_key_names_the_plan_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    for (text, line, key) in [
        (
            "methods = [\"theory\"]\n[grid]\nalpha = [0.9]\n[base.physics]\ncolour = 3\n",
            "line 5",
            "`base.physics.colour`",
        ),
        ("[grid]\nalpah = [0.9]\n", "line 2", "`grid.alpah`"),
        (
            "[[point]]\nphysics = { alpha = 0.8 }\n[[point]]\nmethod = \"md\"\nphysics = { alpah = 0.8 }\n",
            "line 5",
            "`point[1].physics.alpah`",
        ),
        (
            "[[point]]\nmethod = \"md\"\n[point.physics]\nalpah = 0.8\n",
            "line 4",
            "`point[0].physics.alpah`",
        ),
        (
            "[[point]]\nmethod = \"md\"\n[[point]]\nmethdo = \"md\"\n",
            "line 4",
            "`point[1].methdo`",
        ),
    ] {
        let plan = dir.path().join("p.toml");
        std::fs::write(&plan, text).unwrap();
        let out = dir.path().join("out.jsonl");
        let err = run(&[
            "batch",
            plan.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .refused(&[line, key]);
        assert!(err.contains("unknown field"), "{err}");
        assert!(!out.exists(), "a refused plan wrote {}", out.display());
    }
}

/// `roughgas merge /no/such/dir/out.jsonl a b` said "invalid value ... for `--OUT`": merge has
/// no flag `--OUT` (OUT is its first, positional argument; its other refusals say `OUT`).
#[test]
fn merge_names_its_positional_out_not_a_flag() {
    let dir = tempfile::tempdir().unwrap();
    let shard = dir.path().join("a.jsonl");
    std::fs::write(&shard, "").unwrap();
    let err = run(&[
        "merge",
        "/nonexistent-dir-newuser24/out.jsonl",
        shard.to_str().unwrap(),
    ])
    .refused(&["`OUT`", "an existing folder"]);
    assert!(!err.contains("--OUT"), "{err}");
}

/// `roughgas batch plan.toml --theory galerkin --dimension 2` (a plan without a `theory` key)
/// said "allowed 3 with theory = "galerkin"": the plan has no such key; the theory was the
/// command line's. The refusal now names what the user wrote, the flag or the plan key; and
/// a grid point of a plan whose base sets `physics.dimension = 2` was named `grid
/// physics.dimension`, no key of the plan: it is `base.physics.dimension`.
#[test]
fn a_galerkin_batch_of_disks_names_the_theory_where_it_was_given() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "[grid]\nsize_ratio = [0.5, 1.0]\n").unwrap();
    let out = dir.path().join("o.jsonl");
    let (p, o) = (plan.to_str().unwrap(), out.to_str().unwrap());
    let err = run(&[
        "batch",
        p,
        "--out",
        o,
        "--quiet",
        "--theory",
        "galerkin",
        "--dimension",
        "2",
    ])
    .refused(&["--dimension", "--theory galerkin", "3D only"]);
    assert!(!err.contains("theory = \"galerkin\""), "{err}");
    // the plan's key, the plan's words
    std::fs::write(
        &plan,
        "theory = \"galerkin\"\n[base.physics]\ndimension = 2\n[grid]\nsize_ratio = [0.5]\n",
    )
    .unwrap();
    let err = run(&["batch", p, "--out", o, "--quiet"])
        .refused(&["base.physics.dimension", "theory = \"galerkin\""]);
    assert!(!err.contains("--theory"), "{err}");
    assert!(!out.exists());
}

/// A file given to `--resume` that is not a checkpoint of this kind, truncated or missing was
/// refused as "x.json: not a roughgas MD checkpoint ..." (also "... truncated", and DSMC's
/// other dimension "c.ck: checkpoint was written with --dimension 3"): no flag named, where
/// the other refusals of the same file say "--resume c.ck: ..." (README: exit status 2 names
/// the flag). Every refusal of the file now names `--resume FILE`.
#[test]
fn every_refused_checkpoint_names_the_resume_flag() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let small = |cmd: &str| -> Vec<String> {
        [cmd, "--hosts", "200", "--impurities", "10", "--quiet"]
            .iter()
            .map(|s| s.to_string())
            .chain(if cmd == "dsmc" {
                vec!["--replicas".to_string(), "1".to_string()]
            } else {
                vec![]
            })
            .collect()
    };
    for cmd in ["dsmc", "md"] {
        let ck = path(&format!("{cmd}.ck"));
        let mut a = small(cmd);
        a.extend(["--collisions-per-particle", "2", "--checkpoint", &ck].map(String::from));
        let args: Vec<&str> = a.iter().map(String::as_str).collect();
        run(&args).ok();
        let good = std::fs::read(&ck).unwrap();
        let truncated = path("truncated.ck");
        std::fs::write(&truncated, &good[..good.len() / 2]).unwrap();
        let foreign = path("not-a-checkpoint.json");
        std::fs::write(&foreign, "{\"box\": 1}\n").unwrap();
        let missing = path("missing.ck");
        let mut cases = vec![
            (truncated.clone(), vec![], "truncated"),
            (foreign.clone(), vec![], "not a roughgas"),
            (missing.clone(), vec![], "no such checkpoint"),
        ];
        if cmd == "dsmc" {
            cases.push((ck.clone(), vec!["--dimension", "2"], "--dimension 3"));
        }
        for (file, extra, says) in cases {
            let mut a = small(cmd);
            a.extend(["--collisions-per-particle", "4", "--resume", &file].map(String::from));
            a.extend(extra.iter().map(|s| s.to_string()));
            let args: Vec<&str> = a.iter().map(String::as_str).collect();
            run(&args).refused(&[&format!("--resume {file}"), says]);
        }
    }
}

/// `roughgas scene --scene disks.toml` (a scene with `physics.dimension = 2`) answered "ok:
/// disks.toml: alpha22=0.9 ... size_ratio=1", word for word the line of a sphere scene: the
/// check of a scene said nothing of its dimension (it names the mixture and the theory when
/// they are set). It now adds `dimension: 2 (disks)`, and a sphere scene's check is unchanged.
#[test]
fn checking_a_disks_scene_says_disks() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("disks.toml");
    std::fs::write(&file, "[physics]\ndimension = 2\nkappa = 0.8\n").unwrap();
    let disks = run(&["scene", "--scene", file.to_str().unwrap()]).ok();
    assert!(disks.contains("dimension: 2 (disks)"), "{disks}");
    assert!(disks.contains("kappa1=0.8"), "{disks}");
    let spheres = run(&["scene"]).ok();
    assert!(!spheres.contains("dimension"), "{spheres}");
    assert_eq!(spheres.lines().count(), 1, "{spheres}");
}

/// `roughgas dsmc --concentration 0.5 --json`: `collisions` (and the table's "collisions N",
/// its acceptance and collisions/s) counted the 22 and 12 collisions only, not the 11 ones
/// (`collisions_11`), a quarter of all at x1 = 0.5 (dsmc.md §8.4 counts "6.0e6 collisions
/// (11, 12, 22)" for the run whose `collisions` said 4.5e6). Now `collisions` is every pair's.
/// Identical species at x1 = 0.5: 22 : 12 : 11 = 1 : 2 : 1 in expectation (pair counts
/// N2^2/2, N1 N2, N1^2/2); with ~5000 22 collisions the ratios' Poisson error is ~2 %, so
/// 10 % is five of it.
#[test]
fn mixture_dsmc_counts_its_11_collisions_in_the_total() {
    let args = [
        "dsmc",
        "--concentration",
        "0.5",
        "--particles",
        "2000",
        "--collisions-per-particle",
        "10",
        "--replicas",
        "1",
        "--quiet",
    ];
    let v: serde_json::Value =
        serde_json::from_str(&run(&[&args[..], &["--json"]].concat()).ok()).expect("JSON");
    let n = |k: &str| v[k].as_u64().unwrap_or_else(|| panic!("{k}: {v}"));
    let (c22, c12, c11) = (
        n("host_collisions"),
        n("impurity_collisions"),
        v["mixture"]["collisions_11"]
            .as_u64()
            .or_else(|| v["collisions_11"].as_u64())
            .expect("collisions_11"),
    );
    assert!(
        (c11 as f64 / c22 as f64 - 1.0).abs() < 0.1,
        "{c22} {c12} {c11}"
    );
    assert!(
        (c12 as f64 / c22 as f64 - 2.0).abs() < 0.2,
        "{c22} {c12} {c11}"
    );
    assert_eq!(n("collisions"), c22 + c12 + c11);
    assert!(n("candidates") >= n("collisions"));
    let table = run(&args).ok();
    assert!(
        table.contains(&format!(
            "collisions {} (host {c22}, impurity {c12}, 11 pairs {c11})",
            c22 + c12 + c11
        )),
        "{table}"
    );
}

/// `roughgas mimic --size-ratio 2 --beta -1` (smooth spheres) said "NO SOLUTION: no m1/m2 in
/// [1e-4, 1e4] gives T1tr = T2tr" and "WARNING: the two routes DISAGREE: closed condition ...
/// gives m1/m2 = 2.721024682, the HCS route found no root", though `hcs --beta -1 --mass-ratio
/// 2.7210246816812815 --size-ratio 2` has the translational HCS with T1tr/T2tr = 1: the HCS
/// route needed tau_rot, which a smooth impurity-host pair does not have. Now it solves
/// T1tr = T2tr on the translational HCS, agrees with eq. 4.3 (mu (1 + mu) = 2 sigma_12^4,
/// sigma_12 = 1.5: mu = 2.72102...) to the cross check's 1e-8, and says tau_rot is undefined.
#[test]
fn mimic_of_a_smooth_impurity_solves_the_translational_condition() {
    let v: serde_json::Value =
        serde_json::from_str(&run(&["mimic", "--size-ratio", "2", "--beta", "-1", "--json"]).ok())
            .unwrap();
    assert_eq!(v["status"], "solved", "{v}");
    let mu = v["mass_ratio"].as_f64().unwrap();
    let closed = (-1.0 + (1.0f64 + 8.0 * 1.5f64.powi(4)).sqrt()) / 2.0;
    assert!((mu / closed - 1.0).abs() < 1e-8, "{mu} {closed}");
    assert!((v["tau_tr"].as_f64().unwrap() - 1.0).abs() < 1e-8, "{v}");
    assert!(v["tau_rot"].is_null() && v["theta"].is_null(), "{v}");
    assert_eq!(v["condition_code"], "rotation_undefined");
    assert_eq!(v["cross_check"]["status"], "agree", "{v}");
    // beta12 = -1 in a rough host: theta exists, tau_rot does not; the curve's CSV says so
    let csv = run(&[
        "mimic", "--from", "0.5", "--to", "2", "--points", "2", "--beta12", "-1",
    ])
    .ok();
    let rows: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    for row in &rows[1..] {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f[5], "rotation_undefined", "{row}");
        assert!((f[2].parse::<f64>().unwrap() - 1.0).abs() < 1e-8, "{row}");
        assert!(f[3].is_empty() && !f[4].is_empty(), "{row}");
    }
    let table = run(&["mimic", "--size-ratio", "2", "--beta", "-1"]).ok();
    assert!(
        table.contains("tau_rot = undefined") && !table.contains("DISAGREE"),
        "{table}"
    );
}

/// README: "Notation, signs and units follow derivations/conventions.md", but that file stopped
/// before the disks: no d_t, d_r, no disk kappa range, no zeta unit n2 sigma2 sqrt(T2tr/m2),
/// no cumulant normalisations 4<c^4>/(d_t(d_t+2)) etc., which `--dimension 2` output uses.
/// It now has the project's dimension conventions, and they are the ones the CLI prints.
#[test]
fn the_conventions_readme_links_cover_the_disks() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivations/conventions.md"
    ))
    .unwrap();
    for needle in [
        "d_t = 2, d_r = 1",
        "kappa = 4 I/(m sigma^2) in (0, 1]",
        "zeta for disks is in units of n2 sigma2 sqrt(T2tr/m2)",
        "m1/m2 = (sigma1/sigma2)^d_t",
        "a20 = 4<c^4>/(d_t(d_t+2)) - 1",
        "b vanishes identically for disks",
    ] {
        assert!(text.contains(needle), "conventions.md lacks {needle:?}");
    }
    let hcs = run(&["hcs", "--dimension", "2"]).ok();
    assert!(hcs.contains("units n2 sigma2 sqrt(T2tr/m2)"), "{hcs}");
}

/// `roughgas hcs --theory sonine --kappa 1e-300` printed "host: NO CONVERGENCE (best residual
/// inf, ...)": an `inf` in the human output (the JSON has null) where no trial point had a
/// finite residual. It now says so in words; a finite residual is printed as before.
#[test]
fn a_sonine_failure_without_a_finite_residual_prints_no_inf() {
    let out = run(&["hcs", "--theory", "sonine", "--kappa", "1e-300"]).ok();
    assert!(out.contains("NO CONVERGENCE (no finite residual"), "{out}");
    for word in ["inf", "NaN", "nan"] {
        assert!(
            !out.split(|c: char| !c.is_ascii_alphanumeric())
                .any(|w| w == word),
            "{word} in: {out}"
        );
    }
    let finite = run(&["hcs", "--theory", "sonine", "--beta12", "-0.99"]).ok();
    assert!(finite.contains("best residual 1.97e-1"), "{finite}");
}

/// A plan with `theory = "sonine"` (or `batch --theory sonine`) and a mixture point
/// (`physics.concentration`) ran, wrote an output of error lines ("invalid value sonine for
/// `theory`: allowed maxwellian with physics.concentration") and exited 0, where README says
/// the whole plan is validated first and a bad plan creates no output file (a Galerkin plan
/// of a mixture is refused so, and `hcs --theory sonine --concentration` exits 2). Now it is
/// refused up front naming the point's concentration key and where the theory came from.
#[test]
fn a_sonine_plan_of_a_mixture_is_refused_before_it_runs() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    let out = dir.path().join("o.jsonl");
    let (p, o) = (plan.to_str().unwrap(), out.to_str().unwrap());
    std::fs::write(
        &plan,
        "theory = \"sonine\"\n[base.physics]\nconcentration = 0.3\n[grid]\nalpha = [0.9, 0.7]\n",
    )
    .unwrap();
    run(&["batch", p, "--out", o, "--quiet"]).refused(&[
        "base.physics.concentration",
        "theory = \"sonine\"",
        "tracer limit",
    ]);
    assert!(!out.exists(), "a refused plan wrote {o}");
    std::fs::write(
        &plan,
        "[grid]\nalpha = [0.9]\n[[point]]\nphysics = { concentration = 0.3 }\n",
    )
    .unwrap();
    run(&["batch", p, "--out", o, "--quiet", "--theory", "sonine"])
        .refused(&["point[0].physics.concentration", "--theory sonine"]);
    assert!(!out.exists(), "a refused plan wrote {o}");
    // the Maxwellian theory of the same mixture plan still runs
    run(&["batch", p, "--out", o, "--quiet"]).ok();
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 2);
}

/// A scene's `dsmc.initial = [2.0, 3.0]` ran with tau_rot = 1 (the list was read field by
/// field, missing fields defaulted), `[]` with equal temperatures and `[2, 3, 4, 5]` dropped
/// the 5, all silently, where `--initial 2,3` is refused ("expected three numbers"). A list is
/// now exactly three ratios, else refused naming the key; the table form is unchanged.
#[test]
fn a_scene_initial_list_must_hold_three_ratios() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    let s = scene.to_str().unwrap();
    let dsmc = |initial: &str| {
        std::fs::write(
            &scene,
            format!("[dsmc]\ninitial = {initial}\nhosts = 100\nimpurities = 10\ncollisions_per_particle = 1\nreplicas = 1\n"),
        )
        .unwrap();
        run(&["dsmc", "--scene", s, "--quiet", "--json"])
    };
    for bad in ["[2.0, 3.0]", "[]", "[2.0, 3.0, 4.0, 5.0]"] {
        dsmc(bad).refused(&["dsmc.initial", "three ratios"]);
    }
    for good in [
        "[2.0, 3.0, 4]",
        "{ theta = 2.0, tau_tr = 3.0, tau_rot = 4.0 }",
    ] {
        let v: serde_json::Value = serde_json::from_str(&dsmc(good).ok()).unwrap();
        let i = &v["provenance"]["settings"]["initial"];
        assert_eq!(
            (
                i["theta"].as_f64(),
                i["tau_tr"].as_f64(),
                i["tau_rot"].as_f64()
            ),
            (Some(2.0), Some(3.0), Some(4.0)),
            "{good}: {i}"
        );
    }
    // a table may still leave ratios out (they are 1), and names an unknown one
    let v: serde_json::Value = serde_json::from_str(&dsmc("{ theta = 2.0 }").ok()).unwrap();
    assert_eq!(v["provenance"]["settings"]["initial"]["tau_rot"], 1.0);
    dsmc("{ thta = 2.0 }").refused(&["thta"]);
}

/// A plan of DSMC points with `dsmc.initial_theory = true` at a scene without a Maxwellian
/// HCS (beta12 = -1) ran, wrote "invalid value theory for `initial`" error lines and exited 0,
/// where `roughgas dsmc --initial theory --beta12 -1` is refused (exit 2) and README says a
/// plan is validated before anything runs. It is now refused up front naming the key.
#[test]
fn a_dsmc_plan_starting_at_a_theory_without_an_hcs_is_refused_before_it_runs() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    let out = dir.path().join("o.jsonl");
    let (p, o) = (plan.to_str().unwrap(), out.to_str().unwrap());
    let small = "hosts = 100\nimpurities = 10\ncollisions_per_particle = 1\nreplicas = 1\n";
    std::fs::write(
        &plan,
        format!("methods = [\"dsmc\"]\n[base.dsmc]\ninitial_theory = true\n{small}[grid]\nbeta12 = [-0.5, -1.0]\n"),
    )
    .unwrap();
    let err = run(&["batch", p, "--out", o, "--quiet"]).refused(&[
        "base.dsmc.initial_theory",
        "no physical HCS",
        "beta12 = -1",
    ]);
    assert!(!out.exists(), "a refused plan wrote {o}: {err}");
    // where the theory has an HCS, the plan runs
    std::fs::write(
        &plan,
        format!("methods = [\"dsmc\"]\n[base.dsmc]\ninitial_theory = true\n{small}[grid]\nbeta12 = [-0.5]\n"),
    )
    .unwrap();
    run(&["batch", p, "--out", o, "--quiet"]).ok();
    let line = std::fs::read_to_string(&out).unwrap();
    assert!(line.contains("\"status\":\"ok\""), "{line}");
}
