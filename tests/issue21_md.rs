//! Issue 21, the MD items: the theory a mixture run is compared with (item 3), the named reason
//! of an early stop (item 7), `--zero-density`'s provenance, reproduce line and table (item 9),
//! and `--alpha11`/`--beta11` (item 15).

use roughgas::md::{self, ImpurityMode, MdSettings, RunOptions};
use roughgas::model::MixtureProblem;
use roughgas::theory::mixture::mixture_hcs;
use roughgas::ImpurityProblem;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn md_cmd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .arg("md")
        .args(args)
        .output()
        .unwrap()
}

fn stdout_json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

// ---- item 3: mixture mode compares with the mixture theory at the simulated x1 ----

/// A mixture-mode run with N1 = 50, N2 = 450 (x1 = 0.1), size ratio 1.25, mass ratio 2.
const MIXTURE_RUN: [&str; 12] = [
    "--impurity-mode",
    "mixture",
    "--hosts",
    "450",
    "--impurities",
    "50",
    "--size-ratio",
    "1.25",
    "--mass-ratio",
    "2",
    "--collisions-per-particle",
    "1",
];

/// `md --impurity-mode mixture` with N1 = 50, N2 = 450 (x1 = 0.1, size ratio 1.25, mass
/// ratio 2): the JSON's theory is the mixture theory of mixture.md at x1 = N1/(N1+N2) = 0.1,
/// computed here through the library; at this x1 it differs from the tracer limit by more
/// than 2 % in tau_rot (0.33 vs 0.34 in theta at the scene, 2.35 vs 2.62 in tau_rot),
/// so a run still compared with the tracer theory, or at x1 = N1/N2 = 0.111, fails.
#[test]
fn mixture_run_carries_the_mixture_theory_at_its_concentration() {
    let out = md_cmd(&[&MIXTURE_RUN[..], &["--json"]].concat());
    let v = stdout_json(&out);
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 2.0, 1.25).unwrap();
    let m = MixtureProblem::new(p, None, 0.1).unwrap();
    let b = *mixture_hcs(&m).physical_branch().unwrap();
    let th = &v["theory"];
    assert!(th["name"].as_str().unwrap().contains("mixture"), "{th}");
    assert_eq!(th["concentration"].as_f64().unwrap(), 0.1);
    for (k, want) in [
        ("theta", b.theta),
        ("tau_tr", b.tau_tr),
        ("tau_rot", b.tau_rot),
    ] {
        let got = th[k].as_f64().unwrap();
        assert!((got - want).abs() <= 1e-12 * want, "{k}: {got} vs {want}");
    }
    // the tracer limit is far enough that the test can tell them apart (> 2 %)
    let tracer = roughgas::theory::impurity_hcs(&p).tau_rot().unwrap();
    assert!(
        (tracer / b.tau_rot - 1.0).abs() > 0.02,
        "{tracer} {}",
        b.tau_rot
    );
    // the human table names the same theory and shows its numbers
    let out = md_cmd(&[&MIXTURE_RUN[..], &["--quiet"]].concat());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Maxwellian theory (mixture) at x1 = 0.1"),
        "{text}"
    );
    let row = text.lines().find(|l| l.starts_with("tau_rot")).unwrap();
    assert!(
        row.trim_end()
            .ends_with(&roughgas::io::format::num(b.tau_rot)),
        "{row}"
    );
}

/// A tracer run keeps the tracer theory (x1 = 0) in its JSON.
#[test]
fn tracer_run_carries_the_tracer_theory() {
    let v = stdout_json(&md_cmd(&[
        "--hosts",
        "200",
        "--impurities",
        "2",
        "--collisions-per-particle",
        "1",
        "--json",
    ]));
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    assert_eq!(v["theory"]["concentration"], 0.0);
    assert!(v["theory"]["name"].as_str().unwrap().contains("tracer"));
    assert_eq!(
        v["theory"]["theta"].as_f64(),
        roughgas::theory::host_hcs(&p).theta()
    );
    assert_eq!(
        v["theory"]["tau_rot"].as_f64(),
        roughgas::theory::impurity_hcs(&p).tau_rot()
    );
}

// ---- item 7: the reason of an early stop ----

/// The two runs: inelastic collapse (alpha 0.3, packing 0.1: stops after ~4 of 200
/// collisions per particle) and a shear instability (alpha 0.6, 20000 hosts at packing 0.05:
/// after ~18 of 600). Each names its guard in `stopped` (not `cap`), exits with status 1
/// and keeps the guard's message in `failure`.
#[test]
fn early_stops_name_their_reason() {
    for (args, stopped, words) in [
        (
            vec!["--alpha", "0.3", "--packing", "0.1"],
            "collapse",
            "inelastic collapse",
        ),
        (
            vec![
                "--alpha",
                "0.6",
                "--hosts",
                "20000",
                "--packing",
                "0.05",
                "--collisions-per-particle",
                "600",
            ],
            "instability",
            "instability",
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--json", "--quiet"]);
        let out = md_cmd(&a);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let v = stdout_json(&out);
        assert_eq!(v["stopped"], stopped, "{args:?}");
        assert!(v["failure"].as_str().unwrap().contains(words), "{v}");
        assert!(v["collisions_per_particle"].as_f64().unwrap() < 100.0);
        assert_eq!(v["stationary"], false);
    }
}

/// A run that ends normally still says `cap`; the collapse reason survives a checkpoint (the
/// checkpoint stores the message, md.md §6) and a resume of it.
#[test]
fn cap_stays_cap_and_collapse_survives_a_checkpoint() {
    let v = stdout_json(&md_cmd(&[
        "--hosts",
        "200",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "2",
        "--json",
    ]));
    assert_eq!(v["stopped"], "cap");
    let dir = std::env::temp_dir().join(format!("issue21_md_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ck = dir.join("collapse.ckpt");
    let ck = ck.to_str().unwrap();
    let base = ["--alpha", "0.3", "--packing", "0.1", "--json", "--quiet"];
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--checkpoint", ck]);
    let first = stdout_json(&md_cmd(&a));
    assert_eq!(first["stopped"], "collapse");
    let mut b: Vec<&str> = base.to_vec();
    b.extend(["--resume", ck]);
    let again = stdout_json(&md_cmd(&b));
    assert_eq!(again["stopped"], "collapse", "{again}");
    assert_eq!(again["failure"], first["failure"]);
    std::fs::remove_dir_all(&dir).ok();
}

// ---- item 9: --zero-density provenance, reproduce line, table ----

const ZERO: [&str; 8] = [
    "--hosts",
    "300",
    "--impurities",
    "30",
    "--collisions-per-particle",
    "10",
    "--zero-density",
    "0.005",
];

/// The JSON has a top-level provenance whose reproduce line, run by a shell, prints the same
/// numbers (both runs and the extrapolation; only the wall-clock fields may differ).
#[test]
fn zero_density_reproduce_line_reruns_the_same_numbers() {
    let mut a = ZERO.to_vec();
    a.push("--json");
    let v = stdout_json(&md_cmd(&a));
    let line = v["provenance"]["reproduce"].as_str().unwrap();
    assert!(line.contains("--zero-density 0.005"), "{line}");
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_roughgas")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = Command::new("sh")
        .arg("-c")
        .arg(line)
        .env("PATH", &path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let w = stdout_json(&o);
    assert_eq!(w["zero_density"], v["zero_density"]);
    assert_eq!(w["theory"], v["theory"]);
    for k in 0..2 {
        for q in [
            "theta",
            "tau_tr",
            "tau_rot",
            "cumulants",
            "collisions",
            "events",
        ] {
            assert_eq!(w["runs"][k][q], v["runs"][k][q], "run {k} {q}");
        }
    }
    assert_eq!(w["provenance"]["scene"], v["provenance"]["scene"]);
}

/// The human table has the theory column and its columns line up, whatever the cells hold
/// (`(NOT STATIONARY)` included): every row's cells start where the header's do.
#[test]
fn zero_density_table_has_a_theory_column_and_aligns() {
    let mut a = ZERO.to_vec();
    a.push("--quiet");
    let out = md_cmd(&a);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    let header = lines.iter().find(|l| l.starts_with("quantity")).unwrap();
    assert!(header.contains("Maxwellian theory (tracer)"), "{text}");
    let starts: Vec<usize> = [
        "packing 0.02",
        "packing 0.005",
        "packing -> 0",
        "Maxwellian",
    ]
    .iter()
    .map(|h| header.find(h).unwrap())
    .collect();
    let rows: Vec<&&str> = lines
        .iter()
        .filter(|l| l.starts_with("theta") || l.starts_with("tau_"))
        .collect();
    assert_eq!(rows.len(), 3, "{text}");
    assert!(text.contains("NOT STATIONARY"), "a short run: {text}");
    for r in rows {
        let b = r.as_bytes();
        for &s in &starts {
            assert!(
                b[s - 1] == b' ' && b[s - 2] == b' ' && b[s] != b' ',
                "misaligned at {s}:\n{header}\n{r}"
            );
        }
    }
}

// ---- item 15: --alpha11 / --beta11 ----

fn elastic_smooth_mixture(alpha11: Option<f64>, beta11: Option<f64>) -> md::MdReport {
    // every 22 and 12 collision elastic and smooth: energy is conserved and no spin changes,
    // except through the 11 coefficients
    let p = ImpurityProblem::new(1.0, -1.0, 1.0, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap();
    let s = MdSettings {
        hosts: 300,
        impurities: 300,
        packing: 0.05,
        collisions_per_particle: 20.0,
        impurity_mode: ImpurityMode::Mixture,
        alpha11,
        beta11,
        seed: 3,
        ..MdSettings::default()
    };
    md::simulate(
        &p,
        &s,
        &RunOptions {
            quiet: true,
            keep_series: true,
            ..Default::default()
        },
    )
    .unwrap()
}

/// The 11 coefficients reach the 11 collisions and only them (exact limits, md.md §9.8):
/// with 22 and 12 elastic and smooth, `alpha11 = 1` and `beta11 = +1` (perfectly rough)
/// conserve energy (no rescaling beyond round-off) while the impurities' spins change (the
/// hosts' spins never change); the default (the 12 values) changes neither;
/// `alpha11 = 0.98` (a 2 % error in the restitution) cools, so the run is rescaled.
#[test]
fn alpha11_beta11_act_on_the_impurity_pairs_only() {
    let rough = elastic_smooth_mixture(Some(1.0), Some(1.0));
    assert!(rough.collisions_by_pair.n11 > 1000);
    assert!(rough.max_rescale < 1e-9, "{}", rough.max_rescale);
    let t_rot = |r: &md::MdReport, k: usize| r.series[k].observation.impurity.t_rot;
    let host_rot = |r: &md::MdReport, k: usize| r.series[k].observation.host.t_rot;
    let last = rough.series.len() - 1;
    // equal start temperatures are already equipartitioned, so the spins change but their
    // mean square only fluctuates (~1/sqrt(300) = 6 %); the energy-restoring rescalings
    // (|1 - s| < 1e-9) move every spin by round-off only, hence the 1e-8 tolerances
    let moved = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(moved(t_rot(&rough, last), t_rot(&rough, 0)) > 1e-4);
    assert!(moved(host_rot(&rough, last), host_rot(&rough, 0)) < 1e-8);
    let default = elastic_smooth_mixture(None, None);
    assert!(default.max_rescale < 1e-9);
    let last = default.series.len() - 1;
    assert!(moved(t_rot(&default, last), t_rot(&default, 0)) < 1e-8);
    let lossy = elastic_smooth_mixture(Some(0.98), None);
    assert!(lossy.max_rescale > 1e-6, "{}", lossy.max_rescale);
}

/// The flags parse, go into the provenance's scene, and are refused outside mixture mode.
#[test]
fn alpha11_flags_parse_and_are_refused_for_tracers() {
    let v = stdout_json(&md_cmd(&[
        "--impurity-mode",
        "mixture",
        "--hosts",
        "200",
        "--impurities",
        "20",
        "--alpha11",
        "0.7",
        "--beta11",
        "0.2",
        "--collisions-per-particle",
        "1",
        "--json",
    ]));
    let scene = v["provenance"]["scene"].as_str().unwrap();
    assert!(
        scene.contains("alpha11 = 0.7") && scene.contains("beta11 = 0.2"),
        "{scene}"
    );
    for (args, needle) in [
        (vec!["--alpha11", "0.7"], "--alpha11"),
        (
            vec!["--impurity-mode", "mixture", "--beta11", "2"],
            "beta11",
        ),
    ] {
        let out = md_cmd(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// A scene's mixture keys (`physics.concentration`, `physics.alpha11`) reach MD as they reach
/// `hcs` and `dsmc` (issue 21 item 2; they were silently ignored): N1 follows x1 from the
/// hosts, the 11 coefficient is the scene's, and the theory compared with is the mixture's at
/// the simulated x1; an `md.` key that disagrees is refused.
#[test]
fn scene_mixture_keys_reach_md() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("mix.toml");
    std::fs::write(
        &scene,
        "[physics]\nconcentration = 0.1\nalpha11 = 0.8\n[md]\nhosts = 500\nimpurity_mode = \"mixture\"\ncollisions_per_particle = 1\n",
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    let out = md_cmd(&["--scene", s, "--json", "--quiet"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = stdout_json(&out);
    // N1 = round(x1/(1 - x1) N2) = round(55.6) = 56
    assert_eq!(v["impurities"].as_u64(), Some(56));
    let sc = v["provenance"]["scene"].as_str().unwrap();
    assert!(sc.contains("alpha11 = 0.8"), "{sc}");
    assert!(sc.contains("concentration = 0.1"), "{sc}");
    let x_run = v["theory"]["concentration"].as_f64().unwrap();
    // to 1 ulp: serde_json's default float parser may round the last bit differently
    assert!(
        (x_run - 56.0 / 556.0).abs() <= 2.0 * f64::EPSILON * x_run,
        "{x_run}"
    );
    std::fs::write(
        &scene,
        "[physics]\nconcentration = 0.1\n[md]\nhosts = 500\nimpurity_mode = \"mixture\"\nconcentration = 0.2\n",
    )
    .unwrap();
    let out = md_cmd(&["--scene", s, "--json", "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("physics.concentration") && err.contains("md.concentration"),
        "{err}"
    );
}
