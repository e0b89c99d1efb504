//! `roughgas md --zero-density PHI` (derivations/md.md §9.7): two tracer runs, each the same
//! trajectory as a plain `md --packing` run, and their linear extrapolation to phi -> 0
//! (eq. 9.7).

use serde_json::Value;
use std::process::Command;

fn md(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .arg("md")
        .args(args)
        .output()
        .unwrap()
}

const SCENE: [&str; 10] = [
    "--hosts",
    "300",
    "--impurities",
    "300",
    "--size-ratio",
    "1.25",
    "--mass-ratio",
    "1.953125",
    "--collisions-per-particle",
    "30",
];

fn json(out: &std::process::Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Each of the two runs is bit for bit the plain run at its packing, and the reported
/// zero-density value is eq. 9.7 of the two (mean and standard error).
#[test]
fn zero_density_is_eq_9_7_of_two_plain_runs() {
    let mut a: Vec<&str> = SCENE.to_vec();
    a.extend(["--json", "--quiet", "--zero-density", "0.005"]);
    let z = json(&md(&a));
    for (k, phi) in [(0, "0.02"), (1, "0.005")] {
        let mut b: Vec<&str> = SCENE.to_vec();
        b.extend(["--json", "--quiet", "--packing", phi]);
        let plain = json(&md(&b));
        for q in ["theta", "tau_tr", "tau_rot"] {
            assert_eq!(z["runs"][k][q], plain[q], "{q} at {phi}");
        }
    }
    let (pa, pb) = (0.02, 0.005);
    for q in ["theta", "tau_tr", "tau_rot"] {
        let m = |k: usize, f: &str| z["runs"][k][q][f].as_f64().unwrap();
        let (ya, yb, sa, sb) = (m(0, "mean"), m(1, "mean"), m(0, "stderr"), m(1, "stderr"));
        let y0 = (pa * yb - pb * ya) / (pa - pb);
        let s0 = ((pa * sb).powi(2) + (pb * sa).powi(2)).sqrt() / (pa - pb);
        let got = &z["zero_density"][q];
        assert!(
            (got["mean"].as_f64().unwrap() - y0).abs() < 1e-12 * y0.abs(),
            "{q}"
        );
        assert!(
            (got["stderr"].as_f64().unwrap() - s0).abs() < 1e-12 * s0,
            "{q}"
        );
    }
    assert_eq!(
        z["zero_density"]["packings"],
        serde_json::json!([0.02, 0.005])
    );
}

#[test]
fn zero_density_refuses_what_it_cannot_do() {
    for (args, needle) in [
        (vec!["--zero-density", "0.05"], "--zero-density"),
        (vec!["--zero-density", "0"], "--zero-density"),
        (vec!["--zero-density", "nan"], "--zero-density"),
        (
            vec!["--zero-density", "0.005", "--impurity-mode", "mixture"],
            "tracers",
        ),
        (
            vec!["--zero-density", "0.005", "--impurities", "0"],
            "tracers",
        ),
        (
            vec![
                "--zero-density",
                "0.005",
                "--series",
                "/tmp/rg_zd_series.csv",
            ],
            "--series",
        ),
    ] {
        let out = md(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
