//! The Galerkin theory (derivations/galerkin.md): exact limits, the closed-form collision
//! tensor against an independent Monte Carlo of the collision integral, convergence with the
//! resolution, and agreement with the long DSMC runs of issue 19.

mod common;

use common::galerkin_mc::unequal_pair;
use common::mc::mean_and_stderr;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::basis::TestFn;
use roughgas::theory::galerkin::tensor::PairTensor;
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, Basis, GalerkinHost, HostFailure, ImpurityFailure, Resolution,
};

fn res(k: usize, p: usize) -> Resolution {
    Resolution {
        spin_nodes: k,
        laguerre: p,
        decades: 3.0,
        orientation: 0,
    }
}

fn scene(alpha: f64, beta: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, 0.4, 0.4, s * s * s, s).unwrap()
}

fn host(p: &ImpurityProblem, r: Resolution) -> GalerkinHost {
    galerkin_host(p, r).unwrap().unwrap()
}

/// eq. 5.2: an impurity identical to the host solves the impurity's linear problem with the
/// host's own coefficients (same grids, same tensor), so tau_tr = tau_rot = 1 to the linear
/// solve's rounding. A 2 % error in either ratio is 10^7 times the tolerance.
#[test]
fn identical_impurity_has_ratios_exactly_one() {
    for (alpha, beta) in [(0.9, -0.5), (0.7, 0.3)] {
        let p = scene(alpha, beta, 1.0);
        let r = res(8, 2);
        let h = host(&p, r);
        let imp = galerkin_impurity(&p, &h, r).unwrap().unwrap();
        assert!(
            (imp.tau_tr - 1.0).abs() < 1e-9,
            "{alpha} {beta}: {}",
            imp.tau_tr
        );
        assert!(
            (imp.tau_rot - 1.0).abs() < 1e-9,
            "{alpha} {beta}: {}",
            imp.tau_rot
        );
        assert_eq!(imp.passes, 1);
    }
}

/// alpha = 1, beta = +1 conserves energy and equipartition is exact: the Maxwellian at
/// theta = 1 is the HCS with zeta = 0 (eq. 4.2 holds at the start to rounding). A 2 % error
/// in theta is 10^7 tolerances.
#[test]
fn elastic_perfectly_rough_host_is_maxwellian_at_equipartition() {
    let p = scene(1.0, 1.0, 1.0);
    let h = host(&p, res(6, 2));
    assert!((h.theta - 1.0).abs() < 1e-9, "{}", h.theta);
    assert!(h.zeta.abs() < 1e-9, "{}", h.zeta);
    for c in h.cumulants {
        assert!(c.abs() < 1e-8, "{:?}", h.cumulants);
    }
}

/// eq. 4.5: beta22 = -1 leaves the spins untouched (alpha = 1 or not): no stationary spin
/// distribution, a typed failure, never a number.
#[test]
fn smooth_host_is_rotation_decoupled() {
    for alpha in [1.0, 0.9] {
        let p = scene(alpha, -1.0, 1.0);
        assert_eq!(
            galerkin_host(&p, res(6, 1)).unwrap().unwrap_err(),
            HostFailure::RotationDecoupled
        );
    }
}

/// beta12 = -1 decouples the impurity's rotation (eq. 5.5): its spins are never changed,
/// the rescaling drives them out, no stationary state: a typed failure, never a number.
#[test]
fn smooth_impurity_is_rotation_decoupled() {
    let p = ImpurityProblem::new(0.9, -0.5, 0.8, -1.0, 0.4, 0.4, 2.0, 1.2).unwrap();
    let r = res(8, 2);
    let h = host(&p, r);
    assert_eq!(
        galerkin_impurity(&p, &h, r).unwrap().unwrap_err(),
        ImpurityFailure::RotationDecoupled
    );
}

fn normal3(rng: &mut Xoshiro256PlusPlus, sd: f64) -> Vec3 {
    let mut g = || <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng);
    Vec3::new(g(), g(), g()) * sd
}

/// A test function evaluated directly (eq. 2.4).
fn psi(t: &TestFn, x: f64, y: f64) -> f64 {
    x.powi(t.ex as i32) * y.powi(t.ey as i32) * (-t.a * x - t.b * y).exp()
}

/// eq. 3.1 by plain Monte Carlo: velocities and spins drawn from the trial Gaussians A, B, a
/// random sigma_hat on the whole sphere with weight 4 pi Theta(g.sigma_hat)(g.sigma_hat) (not
/// eq. 3.3's fixed z), the collision by `PairRule::collide`, the test functions evaluated
/// directly. Returns mean and standard error per test function.
fn mc_row(
    p: &ImpurityProblem,
    bi: &Basis,
    bj: &Basis,
    a: usize,
    b: usize,
    n: usize,
    seed: u64,
) -> Vec<(f64, f64)> {
    let (si, sj) = (&p.impurity, &p.host);
    let rule = PairRule::new(si, sj, &p.pair12);
    let sig = 0.5 * (si.sigma + sj.sigma);
    let (ti, ri) = bi.temperatures(a);
    let (tj, rj) = bj.temperatures(b);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let nt = bi.tests.len();
    let (mut s1, mut s2) = (vec![0.0; nt], vec![0.0; nt]);
    for _ in 0..n {
        let mut vi = normal3(&mut rng, (ti / si.mass).sqrt());
        let mut wi = normal3(&mut rng, (ri / bi.inertia).sqrt());
        let mut vj = normal3(&mut rng, (tj / sj.mass).sqrt());
        let mut wj = normal3(&mut rng, (rj / bj.inertia).sqrt());
        let sh = normal3(&mut rng, 1.0).normalize();
        let gn = sh.dot(&(vi - vj));
        if gn <= 0.0 {
            continue;
        }
        let energy = |v: &Vec3, w: &Vec3| {
            (
                0.5 * si.mass * v.norm_squared(),
                0.5 * bi.inertia * w.norm_squared(),
            )
        };
        let (x0, y0) = energy(&vi, &wi);
        rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
        let (x1, y1) = energy(&vi, &wi);
        let w = 4.0 * std::f64::consts::PI * sig * sig * gn;
        for (k, t) in bi.tests.iter().enumerate() {
            let v = w * (psi(t, x1, y1) - psi(t, x0, y0));
            s1[k] += v;
            s2[k] += v * v;
        }
    }
    mean_and_stderr(&s1, &s2, n)
}

/// The closed-form tensor (eq. 3.5) against the Monte Carlo of eq. 3.1 for an unequal
/// impurity-host pair (different masses, sizes, kappas, alpha, beta), every test function
/// of two trial pairs, within 5 standard errors (the closed form has no error of its own).
/// The check must also see a 2 % error: asserted for the elements whose 5 standard errors
/// are below 2 % of the element (at least 6 of them; 4 10^6 samples per pair).
#[test]
fn tensor_matches_monte_carlo_of_the_collision_integral() {
    let (p, bi, bj, rule, sig) = unequal_pair(res(4, 2));
    let t = PairTensor::derive(&bi, &bj, &rule, sig, 1.0);
    let n = bi.n();
    let mut resolved = 0;
    for (case, (a, b)) in [(bi.idx(1, 1), bj.idx(2, 0)), (bi.idx(3, 2), bj.idx(1, 1))]
        .into_iter()
        .enumerate()
    {
        let mc = mc_row(&p, &bi, &bj, a, b, 4_000_000, 5 + case as u64);
        for (psi, (m, se)) in mc.into_iter().enumerate() {
            let v = t.data[(a * bj.n() + b) * n + psi];
            assert!(
                (v - m).abs() < 5.0 * se + 1e-15,
                "{a} {b} {psi}: exact {v}, MC {m} +- {se}"
            );
            if 5.0 * se < 0.02 * v.abs() {
                resolved += 1;
            }
        }
    }
    assert!(resolved >= 6, "only {resolved} elements resolved at 2 %");
}

/// Convergence (eq. 6.1): at alpha = 0.7, where the Sonine expansion has no solution, the
/// host's theta changes less from K = 12 to 16 than from 8 to 12 (measured: 2.8e-3, 1e-5;
/// galerkin.md §6), and the last change is below the certificate's tolerance 5e-3.
#[test]
fn host_change_shrinks_with_spin_resolution() {
    let p = scene(0.7, -0.5, 1.0);
    let th: Vec<f64> = [8, 12, 16]
        .iter()
        .map(|&k| host(&p, res(k, 2)).theta)
        .collect();
    let (d1, d2) = ((th[1] - th[0]).abs(), (th[2] - th[1]).abs());
    assert!(d2 < 0.1 * d1, "{th:?}");
    assert!(d2 / th[2] < 5e-3, "{th:?}");
}

/// The same in the translational resolution P at alpha 0.7 (measured changes of theta
/// P 3 -> 4 -> 5 -> 6 at K = 12: 2.2e-3, 4.7e-4, 2.1e-4): long, behind --ignored.
#[test]
#[ignore = "long: 4 s"]
fn host_change_shrinks_with_translational_resolution() {
    let p = scene(0.7, -0.5, 1.0);
    let th: Vec<f64> = (3..=6).map(|pp| host(&p, res(12, pp)).theta).collect();
    let d: Vec<f64> = th.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    assert!(d[1] < d[0] && d[2] < d[1], "{th:?}");
}

/// Long DSMC (issue 19's table; sonine.md §8 for zeta): host at beta = -0.5, kappa = 2/5.
/// The tolerance is the measured systematic error of the converged isotropic representation
/// (theta +0.9 % at alpha 0.9; zeta -0.09 % at 0.9, -0.43 % at 0.7; galerkin.md §7) plus the
/// DSMC error bar, rounded up: 1.0 % (theta, 0.9), 0.3 % and 0.6 % (zeta). A 2 % error
/// injected either way in any of these fails it. theta at alpha 0.7 (+1.4 %, tolerance 1.6 %)
/// catches only an upward 2 % error.
#[test]
fn host_agrees_with_long_dsmc() {
    let r = res(12, 3);
    let h9 = host(&scene(0.9, -0.5, 1.0), r);
    let h7 = host(&scene(0.7, -0.5, 1.0), r);
    let rel = |x: f64, y: f64| (x / y - 1.0).abs();
    assert!(rel(h9.theta, 0.3247) < 0.010, "{}", h9.theta);
    assert!(rel(h9.zeta, 1.0330) < 0.003, "{}", h9.zeta);
    assert!(rel(h7.zeta, 1.3973) < 0.006, "{}", h7.zeta);
    assert!(rel(h7.theta, 3.550) < 0.016, "{}", h7.theta);
}
