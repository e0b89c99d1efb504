//! The theory commands for disks (`--dimension 2`): hcs, sweep with the equal-density law
//! m1/m2 = (sigma1/sigma2)^2, mimic with its closed 2D route, and the Sonine theory refused
//! until it supports disks (derivations/production-rates.md §3.2, mixture.md §4.7).

mod common;

use common::cli::run;

fn json(args: &[&str]) -> serde_json::Value {
    run(args).json()
}

#[test]
fn hcs_of_disks_carries_the_dimension_and_the_smooth_disk_zeta() {
    let d = json(&["hcs", "--dimension", "2", "--json"]);
    assert_eq!(d["provenance"]["problem"]["dimension"], 2);
    assert_eq!(d["provenance"]["problem"]["host"]["kappa"], 0.5);
    // identical impurity: ratios 1
    for k in ["tau_tr", "tau_rot"] {
        let v = d["impurity"][k].as_f64().unwrap();
        assert!((v - 1.0).abs() < 1e-10, "{k} {v}");
    }
    // every root of the quartic is listed
    assert_eq!(d["impurity"]["branches"].as_array().unwrap().len(), 4);
    // smooth disks: zeta = sqrt(pi) (1 - alpha^2) in units n2 sigma2 sqrt(T2tr/m2)
    let d = json(&[
        "hcs",
        "--dimension",
        "2",
        "--alpha",
        "0.8",
        "--beta",
        "-1",
        "--json",
    ]);
    let z = d["host"]["zeta"].as_f64().unwrap();
    let expected = std::f64::consts::PI.sqrt() * (1.0 - 0.64);
    assert!((z / expected - 1.0).abs() < 1e-14, "{z} vs {expected}");
    let text = run(&["hcs", "--dimension", "2"]).ok();
    assert!(
        text.contains("rough disks") && text.contains("units n2 sigma2 sqrt(T2tr/m2)"),
        "{text}"
    );
    // the mixture path too
    let d = json(&[
        "hcs",
        "--dimension",
        "2",
        "--concentration",
        "0.4",
        "--size-ratio",
        "1.5",
        "--mass-ratio",
        "2.25",
        "--json",
    ]);
    assert_eq!(d["provenance"]["problem"]["dimension"], 2);
    assert!(d["impurity"]["tau_tr"].as_f64().unwrap() > 1.0);
}

#[test]
fn sweep_of_disks_uses_the_areal_equal_density_law() {
    let o = run(&[
        "sweep",
        "--dimension",
        "2",
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "2",
        "--points",
        "4",
        "--mass-law",
        "equal-density",
    ]);
    let text = o.ok();
    assert!(text.contains("\"dimension\":2"), "{text}");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("varied"))
        .map(|l| l.split(',').take(7).map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r[1], r[0] * r[0], "m1/m2 = (sigma1/sigma2)^2: {r:?}");
        // each row is the hcs of that point
        let d = json(&[
            "hcs",
            "--dimension",
            "2",
            "--size-ratio",
            &r[0].to_string(),
            "--mass-ratio",
            &r[1].to_string(),
            "--json",
        ]);
        assert_eq!(d["impurity"]["tau_tr"].as_f64().unwrap(), r[5]);
        assert_eq!(d["impurity"]["tau_rot"].as_f64().unwrap(), r[6]);
    }
}

#[test]
fn mimic_of_disks_agrees_with_the_closed_2d_condition() {
    let d = json(&["mimic", "--dimension", "2", "--size-ratio", "2", "--json"]);
    let text = d.to_string();
    assert!(text.contains("\"agree\""), "{text}");
    // mu (1 + mu) = 2 sigma12^2 = 4.5 (mixture.md eq. 4.7)
    let mu = (-1.0 + (1.0f64 + 18.0).sqrt()) / 2.0;
    assert!(text.contains(&format!("{:.6}", mu)[..7]), "{mu} in {text}");
    let o = run(&[
        "mimic",
        "--dimension",
        "2",
        "--from",
        "0.5",
        "--to",
        "2",
        "--points",
        "3",
    ]);
    let csv = o.ok();
    let last = csv.lines().last().unwrap();
    // equal-density column (sigma1/sigma2)^2 = 4 at the last point, cross-check agrees
    assert!(
        last.starts_with("2.0,") && last.contains(",4.0,agree"),
        "{last}"
    );
}

/// The Sonine theory of disks through the CLI (sonine.md §11): `hcs --theory sonine
/// --dimension 2` prints the library's 2D Sonine HCS (full precision), with the 2D Maxwellian
/// under `maxwellian` (not the spheres': theta differs by far more than 2 %).
#[test]
fn sonine_theory_of_disks_through_the_cli_is_the_library_s() {
    let v = json(&["hcs", "--dimension", "2", "--theory", "sonine", "--json"]);
    let p: roughgas::ImpurityProblem =
        serde_json::from_value(v["provenance"]["problem"].clone()).unwrap();
    assert_eq!(p.dimension, roughgas::model::Dimension::Two);
    let s = roughgas::theory::sonine::sonine_hcs(&p, roughgas::theory::sonine::Level::Quadratic);
    let roughgas::theory::sonine::SonineHostState::Hcs(h) = s.host else {
        panic!("no 2D Sonine host");
    };
    assert_eq!(v["host"]["theta"].as_f64(), Some(h.theta));
    let m = roughgas::theory::host_hcs(&p).theta();
    assert_eq!(v["maxwellian"]["host"]["theta"].as_f64(), m);
    let spheres =
        roughgas::theory::host_hcs(&p.in_dimension(roughgas::model::Dimension::Three).unwrap())
            .theta()
            .unwrap();
    assert!((m.unwrap() / spheres - 1.0).abs() > 0.2);
}
