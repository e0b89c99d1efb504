//! The Galerkin theory's collision integrals by plain Monte Carlo (derivations/galerkin.md eq.
//! 3.1), independent of the closed forms they check: trial members drawn directly (eq. 8.1),
//! test functions evaluated from their definitions (eqs. 2.4, 8.2, 18.1), the collision by the
//! one rule `PairRule::collide`. Shared by tests/galerkin_orientation.rs (levels 0-1) and
//! tests/e2_orientation.rs (level 2).

use super::mc::mean_and_stderr;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::basis::TestFn;
use roughgas::theory::galerkin::tensor::PairTensor;
use roughgas::theory::galerkin::{Basis, Resolution};

pub fn res(k: usize, p: usize, e: usize) -> Resolution {
    Resolution {
        spin_nodes: k,
        laguerre: p,
        decades: 3.0,
        orientation: e,
    }
}

/// The unequal pair of the Monte Carlo checks of the collision tensor (masses 2 : 1, sizes
/// 1.3 : 1, kappa 0.5 / 0.4, alpha 0.7, beta 0.4) at resolution `r`: the problem, the
/// impurity's and the host's bases, their rule and the contact distance sigma_12.
pub fn unequal_pair(r: Resolution) -> (ImpurityProblem, Basis, Basis, PairRule, f64) {
    let p = ImpurityProblem::new(0.8, -0.3, 0.7, 0.4, 0.5, 0.4, 2.0, 1.3).unwrap();
    let bi = Basis::new(r, &p.impurity, 1.3, 2.0).unwrap();
    let bj = Basis::new(r, &p.host, 1.0, 0.5).unwrap();
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sig = 0.5 * (p.impurity.sigma + p.host.sigma);
    (p, bi, bj, rule, sig)
}

pub fn scene(alpha: f64, beta: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, 0.4, 0.4, s * s * s, s).unwrap()
}

pub fn gauss3(rng: &mut Xoshiro256PlusPlus) -> Vec3 {
    let mut g = || <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng);
    Vec3::new(g(), g(), g())
}

/// A member of the trial pair of eq. 8.1, drawn directly, the sign of rho at random (the
/// parity-even mixture, not the mirror-reduced sum of the code).
pub fn draw(rng: &mut Xoshiro256PlusPlus, b: &Basis, a: usize) -> (Vec3, Vec3) {
    let (t, r) = b.temperatures(a);
    let rho = b.correlation(a) * if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
    let (g, h) = (gauss3(rng), gauss3(rng));
    let v = g * (t / b.mass).sqrt();
    let w = (g * rho + h * (1.0 - rho * rho).sqrt()) * (r / b.inertia).sqrt();
    (v, w)
}

/// `24 [cosh(s) - 1 - s^2/2]` at `s = lambda chi`, as `s^4` times its series where the
/// difference would cancel (`|s| < 0.1`: truncation below 1e-13 relative).
pub fn quartic_factor(lambda: f64, chi: f64) -> f64 {
    let s = lambda * chi;
    let s2 = s * s;
    if s.abs() < 0.1 {
        s2 * s2 * (1.0 + s2 / 30.0 + s2 * s2 / 1680.0 + s2 * s2 * s2 / 151_200.0)
    } else {
        24.0 * (s.cosh() - 1.0 - 0.5 * s2)
    }
}

/// A test function evaluated directly from its definition (eqs. 2.4, 8.2, 18.1).
pub fn psi(t: &TestFn, b: &Basis, v: &Vec3, w: &Vec3) -> f64 {
    let (x, y) = (
        0.5 * b.mass * v.norm_squared(),
        0.5 * b.inertia * w.norm_squared(),
    );
    let chi = 0.5 * (b.mass * b.inertia).sqrt() * v.dot(w);
    let orientation = match t.ec {
        0 => 1.0,
        1 => chi * chi,
        _ => quartic_factor(t.lambda, chi),
    };
    x.powi(t.ex as i32) * y.powi(t.ey as i32) * orientation * (-t.a * x - t.b * y).exp()
}

/// eq. 3.1 by plain Monte Carlo for trial functions a (species 1) and b (species 2): sigma_hat
/// uniform on the sphere, weight 4 pi sigma^2 Theta(g.sigma_hat)(g.sigma_hat), the collision
/// by `PairRule::collide`. Mean and standard error per test function.
#[allow(clippy::too_many_arguments)]
pub fn mc_row(
    p: &ImpurityProblem,
    bi: &Basis,
    bj: &Basis,
    a: usize,
    b: usize,
    n: usize,
    seed: u64,
) -> Vec<(f64, f64)> {
    mc_row_drawn(
        p,
        bi,
        |rng| draw(rng, bi, a),
        |rng| draw(rng, bj, b),
        n,
        seed,
    )
}

/// [`mc_row`] with the members of species i and j drawn by `draw_i`, `draw_j` (e.g. the
/// uniaxial trials of galerkin.md eq. 20.1 at a random axis).
pub fn mc_row_drawn(
    p: &ImpurityProblem,
    bi: &Basis,
    mut draw_i: impl FnMut(&mut Xoshiro256PlusPlus) -> (Vec3, Vec3),
    mut draw_j: impl FnMut(&mut Xoshiro256PlusPlus) -> (Vec3, Vec3),
    n: usize,
    seed: u64,
) -> Vec<(f64, f64)> {
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sig = 0.5 * (p.impurity.sigma + p.host.sigma);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let nt = bi.tests.len();
    let (mut s1, mut s2) = (vec![0.0; nt], vec![0.0; nt]);
    for _ in 0..n {
        let (mut vi, mut wi) = draw_i(&mut rng);
        let (mut vj, mut wj) = draw_j(&mut rng);
        let sh = gauss3(&mut rng).normalize();
        let gn = sh.dot(&(vi - vj));
        if gn <= 0.0 {
            continue;
        }
        let before: Vec<f64> = bi.tests.iter().map(|t| psi(t, bi, &vi, &wi)).collect();
        rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
        let w = 4.0 * std::f64::consts::PI * sig * sig * gn;
        for (k, t) in bi.tests.iter().enumerate() {
            let v = w * (psi(t, bi, &vi, &wi) - before[k]);
            s1[k] += v;
            s2[k] += v * v;
        }
    }
    mean_and_stderr(&s1, &s2, n)
}

/// The closed-form tensor `t` against [`mc_row`] for the trial pairs `(a, b)` of `cases` (2·10⁶
/// samples each, seeds `seed + case`): every element within 5 standard errors (the closed form
/// has no error of its own). Returns how many elements the Monte Carlo resolves to 2 % (5
/// standard errors below 2 % of the value: those would see a 2 % error), in all and among the
/// tests of orientation power `ec`.
pub fn assert_tensor_matches_mc(
    p: &ImpurityProblem,
    bi: &Basis,
    bj: &Basis,
    t: &PairTensor,
    cases: &[(usize, usize)],
    seed: u64,
    ec: u8,
) -> (usize, usize) {
    let n = bi.n();
    let (mut resolved, mut resolved_ec) = (0, 0);
    for (case, &(a, b)) in cases.iter().enumerate() {
        let mc = mc_row(p, bi, bj, a, b, 2_000_000, seed + case as u64);
        for (psi, (m, se)) in mc.into_iter().enumerate() {
            let v = t.data[(a * bj.n() + b) * n + psi];
            assert!(
                (v - m).abs() < 5.0 * se + 1e-15,
                "case {case}, test {psi}: exact {v}, MC {m} +- {se}"
            );
            if 5.0 * se < 0.02 * v.abs() {
                resolved += 1;
                if bi.tests[psi].ec == ec {
                    resolved_ec += 1;
                }
            }
        }
    }
    (resolved, resolved_ec)
}

/// The impurity's operator (eq. 5.1) at basis `b` by the rank-one sums of §13 and by the
/// element-by-element contraction of eq. 12.7, rows of length `b.n()`, asserted equal to 1e-12
/// of each row's largest element; `(rank-one, elements)` for further checks.
pub fn operator_both_ways(
    p: &ImpurityProblem,
    host: &roughgas::theory::galerkin::GalerkinHost,
    b: &Basis,
    label: &str,
) -> (Vec<f64>, Vec<f64>) {
    use roughgas::theory::galerkin::correlated::CorrelatedElements;
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sig = 0.5 * (p.impurity.sigma + p.host.sigma);
    let el = CorrelatedElements::new(b, &rule, sig, 1.0).unwrap();
    let fast = roughgas::theory::galerkin::impurity::lorentz_operator(p, host, b);
    let slow = el.contract_by_elements(b, &host.basis, &host.a);
    let n = b.n();
    for (a, (rf, rs)) in fast.chunks(n).zip(slow.chunks(n)).enumerate() {
        let m = rs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (psi, (x, y)) in rf.iter().zip(rs).enumerate() {
            assert!(
                (x - y).abs() <= 1e-12 * m,
                "{label}, row {a}, test {psi}: {x} {y}"
            );
        }
    }
    (fast, slow)
}
