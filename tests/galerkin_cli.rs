//! `roughgas hcs --theory galerkin` (derivations/galerkin.md §6): the answer with its
//! certificate, the Maxwellian beside it, and the refusals.

mod common;

use common::cli::run;

fn refused(args: &[&str], names: &str) {
    run(args).refused(&[names]);
}

/// The identical impurity (the default scene) gives ratios 1 to rounding at both rungs
/// (eq. 5.2); the top level is the Galerkin answer, the Maxwellian sits under `maxwellian`;
/// the certificate states its status, last change and tolerance, and matches the rungs.
#[test]
fn hcs_galerkin_json_has_answer_certificate_and_maxwellian() {
    let out = run(&[
        "hcs",
        "--theory",
        "galerkin",
        "--json",
        "--galerkin-spin-nodes",
        "8",
        "--galerkin-laguerre",
        "2",
    ]);
    let d = out.json();
    assert_eq!(d["theory"], "galerkin");
    assert_eq!(d["host"]["status"], "hcs");
    for k in ["tau_tr", "tau_rot"] {
        let v = d["impurity"][k].as_f64().unwrap();
        assert!((v - 1.0).abs() < 1e-9, "{k} {v}");
    }
    assert!(d["maxwellian"]["host"]["theta"].as_f64().unwrap() > 0.3);
    let rungs = d["convergence"]["rungs"].as_array().unwrap();
    assert_eq!(rungs.len(), 2);
    assert_eq!(rungs[0]["spin_nodes"], 4);
    assert_eq!(rungs[0]["laguerre"], 1);
    let c = &d["convergence"]["certificate"];
    let (t0, t1) = (
        rungs[0]["theta"].as_f64().unwrap(),
        rungs[1]["theta"].as_f64().unwrap(),
    );
    let z = |r: &serde_json::Value| r["zeta"].as_f64().unwrap();
    let change = ((t1 - t0) / t1)
        .abs()
        .max(((z(&rungs[1]) - z(&rungs[0])) / z(&rungs[1])).abs());
    assert!((c["last_change"].as_f64().unwrap() - change).abs() < 1e-12);
    assert_eq!(c["tolerance"], 5e-3);
    let status = if change < 5e-3 {
        "converged"
    } else {
        "not_converged"
    };
    assert_eq!(c["status"], status);
    assert_eq!(
        d["host"]["theta"].as_f64().unwrap(),
        rungs[1]["theta"].as_f64().unwrap()
    );
}

/// The human report prints the certificate's verdict in words.
#[test]
fn hcs_galerkin_human_states_the_certificate() {
    let out = run(&[
        "hcs",
        "--theory",
        "galerkin",
        "--galerkin-spin-nodes",
        "8",
        "--galerkin-laguerre",
        "2",
    ]);
    let s = out.ok();
    assert!(s.contains("Galerkin theory"), "{s}");
    assert!(s.contains("converged"), "{s}");
}

#[test]
fn galerkin_refusals_name_the_parameter() {
    refused(&["hcs", "--galerkin-laguerre", "3"], "--galerkin-laguerre");
    refused(
        &["hcs", "--theory", "sonine", "--galerkin-spin-nodes", "12"],
        "--galerkin-spin-nodes",
    );
    refused(
        &["hcs", "--theory", "galerkin", "--galerkin-spin-nodes", "4"],
        "--galerkin-spin-nodes",
    );
    refused(
        &["hcs", "--theory", "galerkin", "--galerkin-decades", "0.5"],
        "--galerkin-decades",
    );
    refused(
        &["hcs", "--theory", "galerkin", "--dimension", "2"],
        "the Galerkin theory is 3D only",
    );
    // sweep offers the theory now (tests/galerkin_interfaces.rs); disks are refused there too
    refused(
        &[
            "sweep",
            "--vary",
            "size-ratio",
            "--from",
            "1",
            "--to",
            "1",
            "--points",
            "1",
            "--theory",
            "galerkin",
            "--dimension",
            "2",
        ],
        "--dimension",
    );
}
