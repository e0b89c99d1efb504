//! `roughgas md --dimension 2` end to end (derivations/md.md §11): the JSON names the
//! dimension, a checkpoint of disks resumes bit-identically and refuses spheres (naming the
//! dimension), `--initial theory` and the theory column are the 2D theory's.

use std::process::Command;

fn md(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .arg("md")
        .args(args)
        .output()
        .expect("run roughgas")
}

const DISKS: &[&str] = &[
    "--dimension",
    "2",
    "--hosts",
    "400",
    "--impurities",
    "20",
    "--seed",
    "9",
    "--quiet",
    "--json",
];

fn run(extra: &[&str]) -> serde_json::Value {
    let mut a = DISKS.to_vec();
    a.extend(extra);
    let out = md(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn disk_checkpoint_resumes_bit_identically_and_refuses_spheres() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("disks.ck");
    let ck = ck.to_str().unwrap();
    let straight = run(&["--collisions-per-particle", "6"]);
    assert_eq!(
        straight["provenance"]["problem"]["dimension"], 2,
        "{straight}"
    );
    let l = straight["box_length"].as_f64().unwrap();
    // the area fraction of 400 unit disks at phi = 0.02 (eq. 11.1)
    let want = (400.0 * std::f64::consts::PI / 4.0 / 0.02f64).sqrt();
    assert!((l / want - 1.0).abs() < 1e-12, "box {l}, want {want}");
    run(&[
        "--collisions-per-particle",
        "3",
        "--checkpoint",
        ck,
        "--every",
        "1000",
    ]);
    let resumed = run(&["--collisions-per-particle", "6", "--resume", ck]);
    for k in ["collisions", "events", "crossings"] {
        assert_eq!(straight[k], resumed[k], "{k}");
    }
    assert_eq!(straight["theta"]["mean"], resumed["theta"]["mean"]);
    let out = md(&[
        "--dimension",
        "3",
        "--collisions-per-particle",
        "6",
        "--resume",
        ck,
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--dimension 2") && err.contains("disks") && err.contains("spheres"),
        "{err}"
    );
}

/// `--initial theory` starts disks at the 2D Maxwellian HCS, and the report's theory column is
/// the 2D theory (host theta of `hcs --dimension 2`, not the spheres').
#[test]
fn initial_theory_and_the_theory_column_are_the_disks() {
    let v = run(&["--initial", "theory", "--collisions-per-particle", "2"]);
    let p: roughgas::ImpurityProblem =
        serde_json::from_value(v["provenance"]["problem"].clone()).unwrap();
    assert_eq!(p.dimension, roughgas::model::Dimension::Two);
    let theta = roughgas::theory::host_hcs(&p).theta();
    assert_eq!(v["theory"]["theta"].as_f64(), theta, "{}", v["theory"]);
    // the disks' theta differs from the spheres' of the same coefficients by far more than 2 %
    let spheres = p.in_dimension(roughgas::model::Dimension::Three).unwrap();
    let t3 = roughgas::theory::host_hcs(&spheres).theta().unwrap();
    assert!((theta.unwrap() / t3 - 1.0).abs() > 0.2);
}
