//! `--theory sonine --dimension 2` on the command line (derivations/sonine.md §11): `hcs` and
//! `sweep` accept disks on the Sonine path and give the library's answer.

use roughgas::model::{Dimension, ImpurityProblem, Species};
use roughgas::theory::sonine::{sonine_hcs, Level, SonineImpurityState};
mod common;

use common::cli::run;

#[test]
fn hcs_sonine_for_disks_is_the_library_answer() {
    let out = run(&[
        "hcs",
        "--theory",
        "sonine",
        "--dimension",
        "2",
        "--json",
        "--size-ratio",
        "0.5",
        "--mass-ratio",
        "0.25",
    ]);
    let d = out.json();
    assert_eq!(d["provenance"]["problem"]["dimension"], 2);
    assert_eq!(d["cumulants"]["host"]["b"], 0.0);
    // the library at the same disk problem (kappa 1/2, the uniform disk, is the 2D default)
    let mut p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.5, 0.5, 0.25, 0.5).unwrap();
    p.dimension = Dimension::Two;
    p.host = Species::new_in(Dimension::Two, "2", 1.0, 1.0, 0.5).unwrap();
    p.impurity = Species::new_in(Dimension::Two, "1", 0.25, 0.5, 0.5).unwrap();
    let s = sonine_hcs(&p, Level::Quadratic);
    let SonineImpurityState::Hcs(i) = s.impurity else {
        panic!("{:?}", s.impurity)
    };
    assert_eq!(d["impurity"]["tau_tr"].as_f64().unwrap(), i.tau_tr);
    assert_eq!(d["impurity"]["tau_rot"].as_f64().unwrap(), i.tau_rot);
    assert_eq!(
        d["host"]["theta"].as_f64().unwrap(),
        s.host.hcs().unwrap().theta
    );
}

#[test]
fn sweep_sonine_for_disks_uses_the_areal_equal_density() {
    let out = run(&[
        "sweep",
        "--theory",
        "sonine",
        "--dimension",
        "2",
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "1.5",
        "--points",
        "3",
        "--mass-law",
        "equal-density",
    ]);
    let text = out.ok();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 4, "{text}");
    // the identical impurity (S = 1, m1/m2 = 1) is the host: ratios exactly 1
    let mid: Vec<&str> = rows[2].split(',').collect();
    assert_eq!((mid[1], mid[2]), ("1.0", "1.0"), "{}", rows[2]);
    for k in [5, 6] {
        let v: f64 = mid[k].parse().unwrap();
        assert!((v - 1.0).abs() < 1e-11, "column {k}: {v}");
    }
}
