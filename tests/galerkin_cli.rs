//! `roughgas hcs --theory galerkin` (derivations/galerkin.md §6): the answer with its
//! certificate, the Maxwellian beside it, and the refusals.

mod common;

use common::cli::{most_significant_digits, run};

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

/// README "Human output": 6 significant digits. The Galerkin lines printed fixed decimals
/// (`T1rot/T2rot = 20309.354693`, eleven digits of a number certified to 6e-4, and the
/// Maxwellian `24479.297271`).
#[test]
fn hcs_galerkin_human_lines_print_significant_digits() {
    let args = [
        "hcs",
        "--theory",
        "galerkin",
        "--size-ratio",
        "2",
        "--mass-ratio",
        "8",
        "--galerkin-spin-nodes",
        "8",
        "--galerkin-laguerre",
        "2",
    ];
    let s = run(&args).ok();
    for key in ["  host: theta", "  impurity: T1tr", "  (Maxwellian theory"] {
        let line = s
            .lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("no {key:?} line in {s}"));
        assert!(
            most_significant_digits(line) <= 6,
            "more than 6 significant digits: {line}"
        );
    }
    let d = run(&[&args[..], &["--json"]].concat()).json();
    let line = s.lines().find(|l| l.starts_with("  impurity:")).unwrap();
    let printed: f64 = line
        .rsplit("T1rot/T2rot = ")
        .next()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no number in {line}"));
    let exact = d["impurity"]["tau_rot"].as_f64().unwrap();
    assert!(
        ((printed - exact) / exact).abs() < 1e-5,
        "{printed} vs {exact}"
    );
}

/// A Galerkin `no_hcs` says why where the scene does (galerkin.md eqs. 4.5, 5.5): a smooth
/// host (beta22 = -1) is `rotation_decoupled` and its impurity `no_host_hcs`; a smooth
/// impurity pair (beta12 = -1) makes the impurity `rotation_decoupled`. It printed "no
/// Galerkin HCS" with no reason and the JSON had only `"status": "no_hcs"`.
#[test]
fn galerkin_no_hcs_names_its_reason() {
    let v = run(&["hcs", "--theory", "galerkin", "--beta", "-1", "--json"]).json();
    assert_eq!(v["host"]["status"], "no_hcs");
    assert_eq!(v["host"]["reason"], "rotation_decoupled");
    assert_eq!(v["impurity"]["reason"], "no_host_hcs");
    let out = run(&["hcs", "--theory", "galerkin", "--beta", "-1"]).ok();
    assert!(out.contains("host: no Galerkin HCS (beta22 = -1"), "{out}");
    assert!(
        out.contains("impurity: no Galerkin HCS (the host has none)"),
        "{out}"
    );
    let v = run(&["hcs", "--theory", "galerkin", "--beta12", "-1", "--json"]).json();
    assert_eq!(v["host"]["status"], "hcs");
    assert!(v["host"].get("reason").is_none());
    assert_eq!(v["impurity"]["reason"], "rotation_decoupled");
    let out = run(&["hcs", "--theory", "galerkin", "--beta12", "-1"]).ok();
    assert!(
        out.contains("impurity: no Galerkin HCS (beta12 = -1"),
        "{out}"
    );
}
