//! The Galerkin theory with orientation levels (derivations/galerkin.md §8): trial Gaussians
//! with a v-omega cross-covariance and the tests chi^2 exp(-a x - b y). The closed-form
//! tensor against an independent Monte Carlo of the collision integral, the exact limits, the
//! orientation cumulant of a correlated trial, and the bad-input error.

mod common;

use common::galerkin_mc::*;
use roughgas::theory::galerkin::tensor::PairTensor;
use roughgas::theory::galerkin::{galerkin_host, galerkin_impurity, Basis};

/// The closed-form tensor (eqs. 3.5, 8.6) against the Monte Carlo of eq. 3.1 for an unequal
/// pair (masses 2 : 1, sizes 1.3 : 1, kappa 0.5 / 0.4, alpha 0.7, beta 0.4), for every test
/// function (isotropic and chi^2) of three trial pairs: both correlated (the sum over j's
/// sign), one correlated each way (the mirror reduction of eq. 8.6 is checked by the random
/// signs of the Monte Carlo). Within 5 standard errors (the closed form has no error of its
/// own); the check must also see a 2 % error: asserted for the elements whose 5 standard
/// errors are below 2 % (at least 8 of them, orientation tests among them).
#[test]
fn correlated_tensor_matches_monte_carlo_of_the_collision_integral() {
    let (p, bi, bj, rule, sig) = unequal_pair(res(3, 1, 1));
    let t = PairTensor::derive(&bi, &bj, &rule, sig, 1.0);
    let n = bi.n();
    let level = n / 2;
    let cases = [
        (level + bi.idx(1, 1), level + bj.idx(2, 0)),
        (bi.idx(2, 0), level + bj.idx(1, 1)),
        (level + bi.idx(0, 1), bj.idx(1, 0)),
    ];
    for (case, &(a, _)) in cases.iter().enumerate() {
        assert_eq!(bi.correlation(a) != 0.0, case != 1);
    }
    let (resolved, resolved_chi) = assert_tensor_matches_mc(&p, &bi, &bj, &t, &cases, 11, 1);
    assert!(
        resolved >= 8 && resolved_chi >= 3,
        "resolved at 2 %: {resolved} ({resolved_chi} orientation tests)"
    );
}

/// An impurity identical to the host (eq. 5.2) with orientation levels: the host's grids,
/// tensor and coefficients, so tau_tr = tau_rot = 1 to the linear solve's rounding, and the
/// impurity's orientation cumulant is the host's. A 2 % error is 10^7 tolerances.
#[test]
fn identical_impurity_has_ratios_exactly_one_with_orientation() {
    let p = scene(0.8, -0.2, 1.0);
    let r = res(5, 1, 1);
    let h = galerkin_host(&p, r).unwrap().unwrap();
    let imp = galerkin_impurity(&p, &h, r).unwrap().unwrap();
    assert!((imp.tau_tr - 1.0).abs() < 1e-9, "{}", imp.tau_tr);
    assert!((imp.tau_rot - 1.0).abs() < 1e-9, "{}", imp.tau_rot);
    let (bh, bi) = (
        h.basis.orientation_cumulant(&h.a),
        imp.basis.orientation_cumulant(&imp.a),
    );
    assert!((bh - bi).abs() < 1e-9, "{bh} {bi}");
    assert!(
        bh.abs() > 1e-3,
        "the host has an orientation correlation: {bh}"
    );
}

/// alpha = 1, beta = +1 conserves energy and equipartition is exact: the Maxwellian
/// (uncorrelated, b = 0) at theta = 1 is the HCS with zeta = 0 also with orientation levels
/// (eq. 4.2 holds at the start). A 2 % error in theta is 10^7 tolerances.
#[test]
fn elastic_perfectly_rough_host_is_uncorrelated_maxwellian() {
    let p = scene(1.0, 1.0, 1.0);
    let h = galerkin_host(&p, res(4, 1, 1)).unwrap().unwrap();
    assert!((h.theta - 1.0).abs() < 1e-9, "{}", h.theta);
    assert!(h.zeta.abs() < 1e-9, "{}", h.zeta);
    assert!(h.basis.orientation_cumulant(&h.a).abs() < 1e-9);
}

/// The orientation cumulant of one correlated trial is b = 2 rho^2 (eq. 8.3), of an
/// uncorrelated one 0, and the level's rho is e/(E+1) = 1/2 (eq. 8.1).
#[test]
fn orientation_cumulant_of_a_correlated_trial() {
    let p = scene(0.9, -0.5, 1.0);
    let b = Basis::new(res(3, 1, 1), &p.host, 1.0, 0.4).unwrap();
    let n = b.n();
    for a in [0, 3, n / 2 + 2, n / 2 + 5] {
        let mut c = vec![0.0; n];
        c[a] = 1.0;
        let rho = b.correlation(a);
        assert_eq!(rho, if a < n / 2 { 0.0 } else { 0.5 });
        let got = b.orientation_cumulant(&c);
        assert!((got - 2.0 * rho * rho).abs() < 1e-12, "{a}: {got}");
    }
}

/// More orientation levels than 1: an error naming the flag and its range.
#[test]
fn too_many_orientation_levels_are_refused() {
    let err = res(8, 2, 2).validate().unwrap_err().to_string();
    assert!(
        err.contains("--galerkin-orientation") && err.contains("[0, 1]"),
        "{err}"
    );
}

/// The CLI: `--galerkin-orientation 2` is refused naming the flag (exit 2), and the flag
/// without `--theory galerkin` too.
#[test]
fn cli_refuses_bad_orientation() {
    for args in [
        &["hcs", "--theory", "galerkin", "--galerkin-orientation", "2"][..],
        &["hcs", "--galerkin-orientation", "1"][..],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--galerkin-orientation"), "{args:?}: {err}");
    }
}

/// The host at alpha 0.7 with one orientation level against long DSMC (issue 19: theta
/// 3.550 +- 0.005, zeta 1.3973; observables.md §5: b -0.0697 +- 0.0016). Tolerances: the
/// resolution error of (8, 2, 1) against (16, 3, 1) (theta 0.16 %, zeta 0.02 %, b 0.002;
/// galerkin.md §10) plus the DSMC error, rounded up: 0.5 %, 0.3 %, 0.005. A 2 % error
/// either way in theta or zeta fails it (b's bound only catches errors above ~10 %, the DSMC
/// error bar being 2 % of b). The isotropic representation (E = 0) misses theta by +1.3 %.
#[test]
fn orientation_brings_the_host_to_dsmc_at_alpha_07() {
    let h = galerkin_host(&scene(0.7, -0.5, 1.0), res(8, 2, 1))
        .unwrap()
        .unwrap();
    let rel = |x: f64, y: f64| (x / y - 1.0).abs();
    assert!(rel(h.theta, 3.550) < 0.005, "{}", h.theta);
    assert!(rel(h.zeta, 1.3973) < 0.003, "{}", h.zeta);
    let b = h.basis.orientation_cumulant(&h.a);
    assert!((b + 0.0697).abs() < 0.005, "{b}");
}
