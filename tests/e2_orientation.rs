//! The second orientation level E = 2 (derivations/galerkin.md §18): the quartic cosh tests
//! `24 [cosh(lambda chi) - 1 - lambda^2 chi^2/2] exp(-a x - b y)` (eq. 18.1). The
//! closed-form elements (eqs. 18.3-18.5) against an independent Monte Carlo of the collision
//! integral and against the general merged form, the drift (eq. 18.4) against a finite
//! difference of the scaling, the exact limits at E = 2, the host's convergence in E, and the
//! ranges (built E <= 2, offered E <= 1: the impurity at E = 2 is nearly singular, §18.7).

mod common;

use common::galerkin_mc::*;
use roughgas::collision::PairRule;
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::basis::TestFn;
use roughgas::theory::galerkin::tensor::PairTensor;
use roughgas::theory::galerkin::{galerkin_host, galerkin_impurity, Basis};

/// The unequal pair of galerkin.md §3 (masses 2 : 1, sizes 1.3 : 1, kappa 0.5 / 0.4, alpha
/// 0.7, beta 0.4) with E = 2 on both sides.
fn unequal() -> (ImpurityProblem, Basis, Basis, PairRule, f64) {
    unequal_pair(res(3, 1, 2))
}

/// The production tensor at E = 2 (the correlated marginals with the chi tilts of eq. 18.5)
/// against an independent Monte Carlo of the collision integral (3.1) for every test
/// (isotropic, chi^2 and quartic) of three trial pairs: both at level 2 (the sum over j's
/// sign), level 2 against level 1, level 0 against level 2 (the mirror reduction checked by
/// the Monte Carlo's random signs). Within 5 standard errors (the closed form has no error of
/// its own); the check must also see a 2 % error: asserted for the elements whose 5 standard
/// errors are below 2 % (at least 8 of them, 3 quartic).
#[test]
fn level_two_tensor_matches_monte_carlo_of_the_collision_integral() {
    let (p, bi, bj, rule, sig) = unequal();
    let t = PairTensor::derive(&bi, &bj, &rule, sig, 1.0);
    let level = bi.res.isotropic_n();
    let cases = [
        (2 * level + bi.idx(1, 1), 2 * level + bj.idx(2, 0)),
        (2 * level + bi.idx(2, 0), level + bj.idx(1, 1)),
        (bi.idx(0, 1), 2 * level + bj.idx(1, 0)),
    ];
    let (resolved, resolved_quartic) = assert_tensor_matches_mc(&p, &bi, &bj, &t, &cases, 41, 2);
    assert!(
        resolved >= 8 && resolved_quartic >= 3,
        "resolved at 2 %: {resolved} ({resolved_quartic} quartic tests)"
    );
}

/// Two independent closed-form routes to the same elements: the correlated marginals (eq.
/// 18.5, `derive`) and the general merged 4 x 4 + 8 x 8 form with the chi tilt as an
/// indefinite exponent (eqs. 3.6, 8.7, 18.3; `derive_general`), at three (alpha, beta) and
/// with E = 2 on either side. Tolerance 1e-11 of the largest element: rounding in ~10^2
/// operations, times the cancellation of the quartic combination (its value is ~1e-2 of
/// the cosh term); a 2 % error in any quartic element is 10^8 tolerances.
#[test]
fn level_two_elements_agree_between_the_two_closed_forms() {
    let (p, _, _, _, sig) = unequal();
    for (ei, ej) in [(2, 2), (2, 0), (1, 2)] {
        let bi = Basis::new(res(3, 1, ei), &p.impurity, 1.3, 2.0).unwrap();
        let bj = Basis::new(res(3, 1, ej), &p.host, 1.0, 0.5).unwrap();
        for (alpha, beta) in [(0.7, 0.4), (0.9, -0.5), (1.0, 1.0)] {
            let pp = ImpurityProblem::new(0.8, -0.3, alpha, beta, 0.5, 0.4, 2.0, 1.3).unwrap();
            let rule = PairRule::new(&pp.impurity, &pp.host, &pp.pair12);
            let fast = PairTensor::derive(&bi, &bj, &rule, sig, 1.0);
            let general = PairTensor::derive_general(&bi, &bj, &rule, sig, 1.0);
            let scale = general.data.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (k, (x, y)) in fast.data.iter().zip(&general.data).enumerate() {
                assert!(
                    (x - y).abs() < 1e-11 * scale,
                    "E ({ei}, {ej}) alpha {alpha} beta {beta} element {k}: {x} {y}"
                );
            }
        }
    }
}

/// The drift of the quartic tests (eq. 18.4) against its definition, `D[psi][A] =
/// d/ds E_A[psi(e^{s/2} v, e^{s/2} omega)]` at s = 0 (the generator of `x, y -> e^s x, e^s
/// y`), by a central difference of the closed-form test expectation over rescaled trials
/// (`T, R -> e^s T, e^s R` is the same Gaussian rescaled): the difference's error h^2 ~ 1e-6
/// relative, tolerance 1e-5; a 2 % error is 2000 tolerances.
#[test]
fn quartic_drift_is_the_scaling_derivative() {
    let p = scene(0.8, -0.5, 1.0);
    let b = Basis::new(res(3, 2, 2), &p.host, 1.0, 0.4).unwrap();
    let d = b.drift_matrix();
    let n = b.n();
    let h = 1e-3;
    // E_A[psi] for A's temperatures scaled by e^s (the grid is placed relative to the
    // references, eq. 2.1, so every trial's T and R scale together, rho kept)
    let value = |s: f64, a: usize, t: &TestFn| {
        Basis::new(res(3, 2, 2), &p.host, s.exp(), 0.4 * s.exp())
            .unwrap()
            .test_expectation(a, t)
    };
    let mut checked = 0;
    for (j, t) in b.tests.iter().enumerate().filter(|(_, t)| t.ec == 2) {
        for a in [0, n / 3 + 4, 2 * n / 3 + 1, n - 1] {
            let fd = (value(h, a, t) - value(-h, a, t)) / (2.0 * h);
            let got = d[j * n + a];
            assert!(
                (got - fd).abs() < 1e-5 * fd.abs().max(1e-3 * value(0.0, a, t).abs()),
                "test {j} trial {a}: {got} {fd}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 12);
}

/// An impurity identical to the host at E = 2 (eq. 5.2): the host's grids, tensor and
/// coefficients solve its equations to the host's Newton residual (1e-12), so tau_tr = tau_rot
/// = 1 and the host's orientation cumulant, to that residual times the condition of the
/// impurity's linear system. At E = 2 that condition is ~1e8-1e9 (measured at (4, 2, 2):
/// tau_tr - 1 = 1.8e-5, tau_rot - 1 = 6.5e-4; < 1e-9 at E = 1, tests/galerkin_orientation.rs):
/// the near-singularity of galerkin.md §18.7, which is why E = 2 is not offered. Bound 2e-3
/// (3x the measured floor): a 2 % error is 10 tolerances.
#[test]
fn identical_impurity_has_ratios_one_at_level_two() {
    let p = scene(0.8, -0.2, 1.0);
    let r = res(4, 2, 2);
    let h = galerkin_host(&p, r).unwrap().unwrap();
    let imp = galerkin_impurity(&p, &h, r).unwrap().unwrap();
    let (bh, bi) = (
        h.basis.orientation_cumulant(&h.a),
        imp.basis.orientation_cumulant(&imp.a),
    );
    eprintln!(
        "identical impurity at (4, 2, 2): tau_tr - 1 = {:.2e}, tau_rot - 1 = {:.2e}, b {bh} {bi}",
        imp.tau_tr - 1.0,
        imp.tau_rot - 1.0
    );
    assert!((imp.tau_tr - 1.0).abs() < 2e-3, "{}", imp.tau_tr);
    assert!((imp.tau_rot - 1.0).abs() < 2e-3, "{}", imp.tau_rot);
    assert!((bh - bi).abs() < 2e-3, "{bh} {bi}");
    assert!(bh.abs() > 1e-2, "the host is correlated: {bh}");
}

/// alpha = 1, beta = +1 at E = 2: energy conserved, equipartition exact, the uncorrelated
/// Maxwellian at theta = 1 solves eq. 4.2 at the start: theta = 1, zeta = 0, b = 0 (Newton's
/// tolerance 1e-12; bound 1e-9). A 2 % error in theta is 10^7 tolerances.
#[test]
fn elastic_perfectly_rough_host_at_level_two() {
    let p = scene(1.0, 1.0, 1.0);
    let h = galerkin_host(&p, res(4, 1, 2)).unwrap().unwrap();
    assert!((h.theta - 1.0).abs() < 1e-9, "{}", h.theta);
    assert!(h.zeta.abs() < 1e-9, "{}", h.zeta);
    assert!(h.basis.orientation_cumulant(&h.a).abs() < 1e-9);
}

/// The host converges in E (galerkin.md §18.6): at alpha 0.7, (8, 2), theta moves by
/// 6.8e-5 from E = 1 to E = 2 (measured) against 1.6 % from E = 0 to E = 1, and zeta by
/// 2e-5. Bounds: 5e-4 for E 1 -> 2 (7x the measured change, 30x below a 2 % error, which
/// fails it) and E 0 -> 1 above 1 % (the orientation correlation's share, galerkin.md §10).
#[test]
fn host_converges_in_orientation_level() {
    let p = scene(0.7, -0.5, 1.0);
    let theta = |e| galerkin_host(&p, res(8, 2, e)).unwrap().unwrap();
    let (h0, h1, h2) = (theta(0), theta(1), theta(2));
    let rel = |x: f64, y: f64| (x / y - 1.0).abs();
    assert!(rel(h2.theta, h1.theta) < 5e-4, "{} {}", h2.theta, h1.theta);
    assert!(rel(h2.zeta, h1.zeta) < 5e-4, "{} {}", h2.zeta, h1.zeta);
    assert!(rel(h1.theta, h0.theta) > 1e-2, "{} {}", h1.theta, h0.theta);
    let (b1, b2) = (
        h1.basis.orientation_cumulant(&h1.a),
        h2.basis.orientation_cumulant(&h2.a),
    );
    assert!((b2 - b1).abs() < 2e-3, "{b1} {b2}");
}

/// The ranges: a basis takes E <= 2 (the built level, eq. 18.1) and refuses 3 naming
/// `--galerkin-orientation` and [0, 2]; the offered range (the ladder, the CLI) stays [0, 1]
/// (galerkin.md §18.7): `hcs --galerkin-orientation 2` exits with status 2 naming the flag and
/// [0, 1].
#[test]
fn orientation_ranges_built_and_offered() {
    let host = scene(0.9, -0.5, 1.0).host;
    assert!(Basis::new(res(8, 2, 2), &host, 1.0, 0.3).is_ok());
    let err = Basis::new(res(8, 2, 3), &host, 1.0, 0.3)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--galerkin-orientation") && err.contains("[0, 2]"),
        "{err}"
    );
    let err = res(8, 2, 2).validate().unwrap_err().to_string();
    assert!(err.contains("[0, 1]"), "{err}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(["hcs", "--theory", "galerkin", "--galerkin-orientation", "2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--galerkin-orientation") && err.contains("[0, 1]"),
        "{err}"
    );
}
