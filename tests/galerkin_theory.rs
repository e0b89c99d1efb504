//! The Galerkin theory (derivations/galerkin.md): exact limits, the collision tensor against
//! an independent Monte Carlo of the collision integral, conservation of number.

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::quadrature::Side;
use roughgas::theory::galerkin::tensor::{contracted_operator, PairTensor};
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, Basis, HostFailure, Resolution,
};

fn res(k: usize, p: usize, q: usize) -> Resolution {
    Resolution {
        spin_nodes: k,
        laguerre: p,
        points: q,
        decades: 4.0,
    }
}

fn scene(alpha: f64, beta: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, 0.4, 0.4, s * s * s, s).unwrap()
}

/// eq. 5.2: an impurity identical to the host solves the impurity's linear problem with the
/// host's own coefficients, so tau_tr = tau_rot = 1 up to the linear solve's rounding (the
/// impurity's operator is the host's tensor contracted with the host, from the same points).
/// A 2 % error in the impurity's drift (zeta) moves the ratios by far more than 1e-9.
#[test]
fn identical_impurity_has_ratios_exactly_one() {
    for (alpha, beta) in [(0.9, -0.5), (0.7, 0.3)] {
        let p = scene(alpha, beta, 1.0);
        let r = res(16, 1, 256);
        let host = galerkin_host(&p, r).unwrap().unwrap();
        let imp = galerkin_impurity(&p, &host, r).unwrap().unwrap();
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
    }
}

/// eq. 3.7: beta22 = -1 leaves the spins untouched; no stationary spin distribution.
#[test]
fn smooth_host_is_rotation_decoupled() {
    let p = scene(0.9, -1.0, 1.0);
    assert_eq!(
        galerkin_host(&p, res(8, 1, 64)).unwrap().unwrap_err(),
        HostFailure::RotationDecoupled
    );
}

/// eq. 3.2: the rule conserves the number of particles and every point changes the test
/// functions by a partition of unity, so the hat-sum of the p' = 0 productions vanishes to
/// rounding for every pair of trial functions; and the contracted operator (eq. 5.1) is the
/// tensor contracted with the partner.
#[test]
fn tensor_conserves_number_and_contracts() {
    let p = scene(0.8, 0.2, 1.3);
    let r = res(6, 2, 64);
    let bi = Basis::new(r, 1.4, 2.0).unwrap();
    let bj = Basis::new(r, 1.0, 0.5).unwrap();
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let si = Side {
        basis: &bi,
        species: &p.impurity,
    };
    let sj = Side {
        basis: &bj,
        species: &p.host,
    };
    let t = PairTensor::derive(si, sj, &rule, 1.0);
    let n = bi.n();
    let mut scale = 0.0f64;
    for ab in 0..n * bj.n() {
        let row = &t.data[ab * n..(ab + 1) * n];
        let s: f64 = (0..bi.k()).map(|k| row[bi.idx(k, 0)]).sum();
        let m = row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        scale = scale.max(m);
        assert!(s.abs() < 1e-12 * m.max(1e-300), "{ab}: {s} vs {m}");
    }
    assert!(scale > 0.1);
    let b: Vec<f64> = (0..bj.n()).map(|i| 0.3 + 0.1 * (i as f64).sin()).collect();
    let full = t.contract_partner(&b);
    let fast = contracted_operator(si, sj, &rule, 1.0, &b);
    for (x, y) in full.iter().zip(&fast) {
        assert!((x - y).abs() < 1e-12 * scale, "{x} vs {y}");
    }
}

/// Draw s from hat k's triangular density by rejection (independent of eq. 4.2's inverse).
fn hat_sample(b: &Basis, k: usize, rng: &mut Xoshiro256PlusPlus) -> f64 {
    loop {
        let lo = b.node(k.saturating_sub(1));
        let hi = b.node((k + 1).min(b.k() - 1));
        let s = lo + (hi - lo) * rng.random::<f64>();
        let lam: f64 = b.hats_at(s).iter().filter(|h| h.0 == k).map(|h| h.1).sum();
        if rng.random::<f64>() < lam {
            return s;
        }
    }
}

fn normal3(rng: &mut Xoshiro256PlusPlus) -> Vec3 {
    let mut g = || <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng);
    Vec3::new(g(), g(), g())
}

/// eq. 3.2 by plain Monte Carlo: random sigma_hat on the sphere with weight
/// 4 pi Theta(g.sigma_hat)(g.sigma_hat) (not eq. 4.3's +-z), spin directions from normalised
/// Gaussian vectors, hat positions by rejection, velocities from a pseudo-random generator.
/// Returns the means and standard errors of `sum_psi c_psi T[A][B][psi]` for each `c`.
#[allow(clippy::too_many_arguments)]
fn mc_element(
    p: &ImpurityProblem,
    bi: &Basis,
    bj: &Basis,
    a: (usize, usize),
    b: (usize, usize),
    cs: &[&Vec<f64>],
    n: usize,
    seed: u64,
) -> Vec<(f64, f64)> {
    let (si, sj) = (&p.impurity, &p.host);
    let rule = PairRule::new(si, sj, &p.pair12);
    let sig = 0.5 * (si.sigma + sj.sigma);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut sum = vec![0.0; cs.len()];
    let mut sum2 = vec![0.0; cs.len()];
    let mut li = vec![0.0; bi.np()];
    let mut lj = vec![0.0; bj.np()];
    let psi = |c: &[f64], x: f64, s: f64| -> f64 {
        let mut v = 0.0;
        for (k, lam) in bi.hats_at(s) {
            let mut xp = lam;
            for pp in 0..bi.np() {
                v += c[bi.idx(k, pp)] * xp;
                xp *= x;
            }
        }
        v
    };
    for _ in 0..n {
        let s_i = hat_sample(bi, a.0, &mut rng);
        let s_j = hat_sample(bj, b.0, &mut rng);
        let mut vi = normal3(&mut rng) * (bi.t_tr / si.mass).sqrt();
        let mut vj = normal3(&mut rng) * (bj.t_tr / sj.mass).sqrt();
        let mut wi =
            normal3(&mut rng).normalize() * (s_i.exp_m1() * (2.0 * bi.t_rot / si.inertia()).sqrt());
        let mut wj =
            normal3(&mut rng).normalize() * (s_j.exp_m1() * (2.0 * bj.t_rot / sj.inertia()).sqrt());
        let sh = normal3(&mut rng).normalize();
        let gn = sh.dot(&(vi - vj));
        let mut val = vec![0.0; cs.len()];
        if gn > 0.0 {
            let xi = 0.5 * si.mass * vi.norm_squared() / bi.t_tr;
            let xj = 0.5 * sj.mass * vj.norm_squared() / bj.t_tr;
            bi.laguerre_at(xi, &mut li);
            bj.laguerre_at(xj, &mut lj);
            let pre: Vec<f64> = cs.iter().map(|c| psi(c, xi, s_i)).collect();
            rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
            let xi2 = 0.5 * si.mass * vi.norm_squared() / bi.t_tr;
            let s_i2 = (0.5 * si.inertia() * wi.norm_squared() / bi.t_rot)
                .sqrt()
                .ln_1p();
            let w = 4.0
                * std::f64::consts::PI
                * gn
                * li[a.1]
                * lj[b.1]
                * sig
                * sig
                * bi.hat_mass(a.0)
                * bj.hat_mass(b.0);
            for (v, (c, pr)) in val.iter_mut().zip(cs.iter().zip(&pre)) {
                *v = w * (psi(c, xi2, s_i2) - pr);
            }
        }
        for (k, v) in val.iter().enumerate() {
            sum[k] += v;
            sum2[k] += v * v;
        }
    }
    (0..cs.len())
        .map(|k| {
            let mean = sum[k] / n as f64;
            (mean, ((sum2[k] / n as f64 - mean * mean) / n as f64).sqrt())
        })
        .collect()
}

/// The tensor (eq. 4.4) against the Monte Carlo of eq. 3.2 for an impurity-host pair, within
/// 4 combined errors: the Monte Carlo's standard error and the quadrature's, estimated as the
/// change from Q/4 to Q points (the rule's error shrinks with Q, so this bounds it; measured
/// 0.3-0.5 % at Q = 2^16 -> 2^18). The same check must reject a 2 % error in the tensor: asserted
/// for every element large enough (tolerance below 2 % of the element).
#[test]
fn tensor_matches_monte_carlo_of_the_collision_integral() {
    let p = ImpurityProblem::new(0.8, -0.3, 0.7, 0.4, 0.5, 0.4, 2.0, 1.3).unwrap();
    let (q, q4) = (1 << 18, 1 << 16);
    let bi = Basis::new(res(4, 1, q), 1.3, 2.0).unwrap();
    let bj = Basis::new(res(4, 1, q), 1.0, 0.5).unwrap();
    let bi4 = Basis::new(res(4, 1, q4), 1.3, 2.0).unwrap();
    let bj4 = Basis::new(res(4, 1, q4), 1.0, 0.5).unwrap();
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let side = |b| Side {
        basis: b,
        species: &p.impurity,
    };
    let host = |b| Side {
        basis: b,
        species: &p.host,
    };
    let t = PairTensor::derive(side(&bi), host(&bj), &rule, 1.0);
    let t4 = PairTensor::derive(side(&bi4), host(&bj4), &rule, 1.0);
    let n = bi.n();
    // functionals: the translational energy x, the hat interpolant of the rotational energy
    // y = (e^s - 1)^2, and one hat's number
    let mut energy_tr = vec![0.0; n];
    let mut energy_rot = vec![0.0; n];
    let mut hat1 = vec![0.0; n];
    for k in 0..bi.k() {
        energy_tr[bi.idx(k, 1)] = 1.0;
        energy_rot[bi.idx(k, 0)] = bi.node(k).exp_m1().powi(2);
    }
    hat1[bi.idx(1, 0)] = 1.0;
    let cs = [&energy_tr, &energy_rot, &hat1];
    let mut checked = 0;
    for (case, (a, b)) in [((1, 0), (1, 0)), ((2, 1), (1, 0)), ((1, 0), (2, 1))]
        .into_iter()
        .enumerate()
    {
        // the lowest-variance pair gets 4e6 samples (SE 0.2 %), the others 1e6
        let samples = if case == 0 { 4_000_000 } else { 1_000_000 };
        let mc = mc_element(&p, &bi, &bj, a, b, &cs, samples, 11 + case as u64);
        for (c, (m, se)) in cs.iter().zip(mc) {
            let row = |t: &PairTensor| -> f64 {
                let ab = (bi.idx(a.0, a.1) * bj.n()) + bj.idx(b.0, b.1);
                (0..n).map(|s| c[s] * t.data[ab * n + s]).sum()
            };
            let (v, v4) = (row(&t), row(&t4));
            let tol = 4.0 * (se * se + (v - v4).powi(2)).sqrt();
            assert!(
                (v - m).abs() < tol,
                "{a:?} {b:?}: quadrature {v} (Q/4: {v4}), MC {m} +- {se}"
            );
            if tol < 0.02 * v.abs() {
                checked += 1;
            }
        }
    }
    // the test has the power to see a 2 % error in at least these many elements
    assert!(checked >= 2, "only {checked} elements testable at 2 %");
}
