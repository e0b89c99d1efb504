//! Uniaxial trials, anti-aligned by construction (derivations/galerkin.md §20): the elements
//! of the impurity's operator on them (the closed form of §3 in the marginal `(u, v'_i,
//! omega'_i)`, averaged over the axis by Gauss-Legendre, eqs. 20.3-20.5) against an
//! independent Monte Carlo of the collision integral (3.1) with a random axis per sample; the
//! axis quadrature's convergence; the single member's moments against their closed forms
//! (eq. 20.2) and a Monte Carlo; the drift against the scaling derivative; the isotropic
//! limit eta -> 0; the exact limits of the impurity's problem with a uniaxial level.

mod common;

use common::galerkin_mc::*;
use common::mc::mean_and_stderr;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::axial::{
    Axial, AxialElements, Member, ANISOTROPY, AXIS_NODES, CHIRALITY,
};
use roughgas::theory::galerkin::correlated::CorrelatedElements;
use roughgas::theory::galerkin::impurity::galerkin_impurity_with;
use roughgas::theory::galerkin::{galerkin_host, Basis};

/// The two axial levels at their a-priori parameters (eqs. 20.1, 20.8).
const KINDS: [Axial; 2] = [Axial::Uniaxial(ANISOTROPY), Axial::Chiral(CHIRALITY)];

/// The unequal pair of galerkin.md §3 (masses 2 : 1, sizes 1.3 : 1, kappa 0.5 / 0.4, alpha
/// 0.7, beta 0.4): the impurity E = 1 plus an axial level, the host at E = 1.
fn unequal(kind: Axial) -> (ImpurityProblem, Basis, Basis, PairRule, f64) {
    let (p, _, bj, rule, sig) = unequal_pair(res(3, 1, 1));
    let bi = Basis::with_axial(res(3, 1, 1), &p.impurity, 1.3, 2.0, kind).unwrap();
    (p, bi, bj, rule, sig)
}

/// The axial member of trial `a` of `b` (eqs. 20.1, 20.8).
fn member(b: &Basis, a: usize) -> Member {
    let (t, r) = b.temperatures(a);
    Member::new(t / b.mass, r / b.inertia, b.axial.unwrap())
}

/// A member drawn at a uniformly random axis n (eq. 20.1): `(v, omega) = F(n) g`.
fn draw_axial(rng: &mut Xoshiro256PlusPlus, m: &Member) -> (Vec3, Vec3) {
    let n = gauss3(rng).normalize();
    let (_, f) = m.covariance(&[n.x, n.y, n.z]);
    let g = nalgebra::SVector::<f64, 6>::from_iterator(
        gauss3(rng).iter().chain(gauss3(rng).iter()).copied(),
    );
    let z = f * g;
    (Vec3::new(z[0], z[1], z[2]), Vec3::new(z[3], z[4], z[5]))
}

/// The row of a single partner trial `b` (its coefficient 1).
fn element_row(el: &AxialElements, bi: &Basis, bj: &Basis, a: usize, b: usize) -> Vec<f64> {
    let mut c = vec![0.0; bj.n()];
    c[b] = 1.0;
    el.row(&member(bi, a), bj, &c)
}

/// The uniaxial elements against the Monte Carlo of the collision integral (3.1): sigma_hat
/// uniform, `PairRule::collide`, the uniaxial member drawn at a random axis per sample (the
/// isotropic average of eq. 20.3, not the code's fixed axis and mu quadrature), the partner at
/// level 0 and at level 1 (random sign of rho), every test (isotropic, chi^2, quartic) of
/// three trial pairs within 5 standard errors (2·10⁶ samples each; the closed form's own
/// error is the quadrature's, < 1e-12, see below). At least 6 elements are resolved to 2 %
/// (5 standard errors below 2 % of the value): those would see a 2 % error. A 2 % error
/// injected into the elements (by hand: `row` times 1.02) fails it.
#[test]
fn uniaxial_elements_match_monte_carlo_of_the_collision_integral() {
    elements_match_monte_carlo(KINDS[0], 91, 2);
}

/// [`uniaxial_elements_match_monte_carlo_of_the_collision_integral`] for the chiral level
/// (eq. 20.8; its mu quadrature over [-1, 1], eq. 20.9). Its quartic elements agree within 5
/// standard errors but are not resolved to 2 % at these cases (the chiral member's chi^4 is
/// small); the isotropic and chi^2 ones are. Injection: as there.
#[test]
fn chiral_elements_match_monte_carlo_of_the_collision_integral() {
    elements_match_monte_carlo(KINDS[1], 191, 0);
}

fn elements_match_monte_carlo(kind: Axial, seed: u64, quartic_resolved: usize) {
    let (p, bi, bj, rule, sig) = unequal(kind);
    let el = AxialElements::new(&bi, &rule, sig, 1.0, AXIS_NODES);
    let level = bi.res.isotropic_n();
    let cases = [
        (2 * level + 1, 2),
        (2 * level + 4, bj.res.isotropic_n() + 3),
        (2 * level + 2, bj.res.isotropic_n()),
    ];
    let (mut resolved, mut quartic) = (0, 0);
    for (case, &(a, b)) in cases.iter().enumerate() {
        let exact = element_row(&el, &bi, &bj, a, b);
        let m = member(&bi, a);
        let mc = mc_row_drawn(
            &p,
            &bi,
            |rng| draw_axial(rng, &m),
            |rng| draw(rng, &bj, b),
            2_000_000,
            seed + case as u64,
        );
        for (psi, ((mean, se), v)) in mc.into_iter().zip(&exact).enumerate() {
            assert!(
                (v - mean).abs() < 5.0 * se + 1e-15,
                "case {case}, test {psi}: exact {v}, MC {mean} +- {se}"
            );
            if 5.0 * se < 0.02 * v.abs() {
                resolved += 1;
                quartic += usize::from(bi.tests[psi].ec == 2);
            }
        }
    }
    eprintln!("{kind:?}: resolved to 2 %: {resolved} elements, {quartic} quartic");
    assert!(
        resolved >= 6 && quartic >= quartic_resolved,
        "{resolved} {quartic}"
    );
}

/// The axis quadrature (eq. 20.4) converges geometrically: the elements at 2, 4, 6, 8 nodes in
/// mu per half of [-1, 1] (4-16 in cos theta on [-1, 1]) against 12 (measured, uniaxial: 2.9e-3,
/// 2.2e-5, 3.2e-7, 6.2e-9 of the row's largest element; chiral: printed), below 1e-7 at
/// [`AXIS_NODES`] (a 2 % error is 10^5 of it).
#[test]
fn axis_quadrature_converges() {
    const { assert!(AXIS_NODES >= 8) };
    for kind in KINDS {
        quadrature_converges(kind);
    }
}

fn quadrature_converges(kind: Axial) {
    let (_, bi, bj, rule, sig) = unequal(kind);
    let level = bi.res.isotropic_n();
    let (a, b) = (2 * level + 5, bj.res.isotropic_n() + 2);
    let rows: Vec<Vec<f64>> = [2, 4, 6, 8, 12]
        .iter()
        .map(|&q| element_row(&AxialElements::new(&bi, &rule, sig, 1.0, q), &bi, &bj, a, b))
        .collect();
    let best = rows.last().unwrap();
    let scale = best.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let change: Vec<f64> = rows
        .iter()
        .map(|r| {
            r.iter()
                .zip(best)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
                / scale
        })
        .collect();
    eprintln!(
        "{kind:?}: max change against 12 nodes, at 2, 4, 6, 8: {:?}",
        &change[..4]
    );
    assert!(change[3] < 1e-7, "{change:?}");
    assert!(change[0] > 1e-6, "the quadrature is needed: {change:?}");
}

/// eta -> 0: the uniaxial member is the isotropic Gaussian, and its row equals the
/// correlated marginals' (§12) for the level-0 trial at the same (T, R) to rounding (1e-12 of
/// the row's largest element), for every test, the partner's coefficients of either sign.
#[test]
fn isotropic_limit_equals_the_isotropic_trial() {
    for zero in [Axial::Uniaxial(0.0), Axial::Chiral(0.0)] {
        isotropic_limit(zero);
    }
}

fn isotropic_limit(zero: Axial) {
    let (_, bi, bj, rule, sig) = unequal(KINDS[0]);
    let el = AxialElements::new(&bi, &rule, sig, 1.0, AXIS_NODES);
    let iso = CorrelatedElements::new(&bi, &rule, sig, 1.0).unwrap();
    let c: Vec<f64> = (0..bj.n())
        .map(|b| (0.2 + 0.1 * b as f64) * if b % 3 == 1 { -1.0 } else { 1.0 })
        .collect();
    let l = iso.contract_by_elements(&bi, &bj, &c);
    let n = bi.n();
    for a in [0, 3, bi.res.isotropic_n() - 1] {
        let (t, r) = bi.temperatures(a);
        let row = el.row(&Member::new(t / bi.mass, r / bi.inertia, zero), &bj, &c);
        let want = &l[a * n..][..n];
        let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (psi, (x, y)) in row.iter().zip(want).enumerate() {
            assert!(
                (x - y).abs() < 1e-12 * scale,
                "{zero:?} A {a} test {psi}: {x} {y}"
            );
        }
    }
}

/// One member of each kind, its cumulants from the basis's functionals (eq. 8.3's b) against
/// their closed forms: uniaxial `b = -(12/5) eta^2`, `a11 = 0` (eq. 20.2); chiral `b = -(2/3)
/// c^2`, `a11 = 4 c^2/9` (eq. 20.8); and `<chi^2>`, `<x y>`, `<x^2>` against a Monte Carlo
/// at random axes (10^6 samples, within 5 standard errors, each resolved to 2 %).
#[test]
fn member_moments_match_closed_form_and_monte_carlo() {
    for (kind, b_exact, a11_exact) in [
        (KINDS[0], -2.4 * ANISOTROPY * ANISOTROPY, 0.0),
        (
            KINDS[1],
            -2.0 / 3.0 * CHIRALITY * CHIRALITY,
            4.0 / 9.0 * CHIRALITY * CHIRALITY,
        ),
    ] {
        let (_, bi, _, _, _) = unequal(kind);
        let a = 2 * bi.res.isotropic_n() + 3;
        let mut c = vec![0.0; bi.n()];
        c[a] = 1.0;
        let b = bi.orientation_cumulant(&c);
        assert!((b - b_exact).abs() < 1e-12, "{kind:?}: b {b}");
        let dot = |f: Vec<f64>| f[a];
        let (x, y, xy) = (
            dot(bi.moment_functional(1, 0)),
            dot(bi.moment_functional(0, 1)),
            dot(bi.moment_functional(1, 1)),
        );
        let a11 = xy / (x * y) - 1.0;
        assert!((a11 - a11_exact).abs() < 1e-12, "{kind:?}: a11 {a11}");
        let m = member(&bi, a);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        let n = 1_000_000;
        let (mut s1, mut s2) = (vec![0.0; 3], vec![0.0; 3]);
        for _ in 0..n {
            let (v, w) = draw_axial(&mut rng, &m);
            let (xx, yy) = (
                0.5 * bi.mass * v.norm_squared(),
                0.5 * bi.inertia * w.norm_squared(),
            );
            let chi = 0.5 * (bi.mass * bi.inertia).sqrt() * v.dot(&w);
            for (k, val) in [chi * chi, xx * yy, xx * xx].iter().enumerate() {
                s1[k] += val;
                s2[k] += val * val;
            }
        }
        let exact = [
            dot(bi.chi2_functional()),
            xy,
            dot(bi.moment_functional(2, 0)),
        ];
        for ((mean, se), e) in mean_and_stderr(&s1, &s2, n).into_iter().zip(exact) {
            assert!((mean - e).abs() < 5.0 * se, "{kind:?}: {mean} +- {se}, {e}");
            assert!(5.0 * se < 0.02 * e, "{se} {e}");
        }
    }
}

/// The drift of an axial trial (eq. 3.2 with eq. 18.4's chi d_chi) against the derivative of
/// `E_A[psi]` along the scaling `(T, R) -> e^s (T, R)` (central difference, h = 1e-3: the
/// truncation ~h^2 times the third derivative, ~1e-6 relative; bound 1e-5 relative plus
/// 1e-10 absolute, the rounding floor of the quartic test's cancellation, 24 [cosh - 1 -
/// lambda^2 chi^2/2] of O(1) terms, ~24 eps/h), every kind of test. A 2 % error is 2000
/// tolerances where the element exceeds 1e-5.
#[test]
fn axial_drift_is_the_scaling_derivative() {
    for kind in KINDS {
        let (p, bi, _, _, _) = unequal(kind);
        let d = bi.drift_matrix();
        let n = bi.n();
        let h = 1e-3;
        let value = |s: f64, a: usize, psi: usize| {
            Basis::with_axial(
                res(3, 1, 1),
                &p.impurity,
                1.3 * s.exp(),
                2.0 * s.exp(),
                kind,
            )
            .unwrap()
            .test_expectation(a, &bi.tests[psi])
        };
        let first = 2 * bi.res.isotropic_n();
        let mut kinds = [0; 3];
        for psi in 0..n {
            for a in [first, first + 3, n - 1] {
                let fd = (value(h, a, psi) - value(-h, a, psi)) / (2.0 * h);
                let got = d[psi * n + a];
                assert!(
                    (got - fd).abs() < 1e-5 * fd.abs() + 1e-10,
                    "{kind:?} test {psi} trial {a}: {got} {fd}"
                );
                kinds[bi.tests[psi].ec as usize] += 1;
            }
        }
        assert!(kinds.iter().all(|&k| k > 0), "{kinds:?}");
    }
}

/// The impurity with an axial level at resolution `r` (the passes of eq. 5.4).
fn solve(
    p: &ImpurityProblem,
    r: roughgas::theory::galerkin::Resolution,
    kind: Axial,
) -> (f64, f64, f64, f64, f64) {
    let h = galerkin_host(p, r).unwrap().unwrap();
    let imp = galerkin_impurity_with(p, &h, None, |t, rr| {
        Basis::with_axial(r, &p.impurity, t, rr, kind)
    })
    .unwrap()
    .unwrap();
    let first = 2 * r.isotropic_n();
    let axial = imp.a[first..].iter().map(|x| x.abs()).fold(0.0, f64::max);
    (
        imp.tau_tr,
        imp.tau_rot,
        h.basis.orientation_cumulant(&h.a),
        imp.basis.orientation_cumulant(&imp.a),
        axial,
    )
}

/// alpha = 1, beta = +1 with an unequal impurity (masses 2 : 1, sizes 1.3 : 1, kappa 0.5 /
/// 0.4): energy conserved, the Maxwellian at equal temperatures solves the equations exactly
/// in any representation (its axial weights zero), so tau_tr = tau_rot = 1, b_1 = 0 (bound
/// 1e-9: the host's Newton tolerance 1e-12 times the condition; a 2 % error is 10^7 of it);
/// the axial weights themselves to 1e-6 (measured 1.7e-8 uniaxial: they sit along the
/// system's weakest direction, condition ~1e4 above the moments').
#[test]
fn elastic_perfectly_rough_limit_with_an_axial_level() {
    let p = ImpurityProblem::new(1.0, 1.0, 1.0, 1.0, 0.4, 0.5, 2.0, 1.3).unwrap();
    for kind in KINDS {
        let (tt, tr, bh, bi, axial) = solve(&p, res(4, 2, 1), kind);
        eprintln!(
            "{kind:?}: tau - 1 = {:.1e}, {:.1e}, b {bh:.1e} {bi:.1e}, axial {axial:.1e}",
            tt - 1.0,
            tr - 1.0
        );
        for v in [tt - 1.0, tr - 1.0, bh, bi] {
            assert!(v.abs() < 1e-9, "{kind:?}: {v}");
        }
        assert!(axial < 1e-6, "{kind:?}: {axial}");
    }
}

/// An impurity identical to the host (alpha 0.8, beta -0.2) with an axial level. Not an exact
/// limit here: the host is solved at E = 1, whose coefficients do not satisfy the quartic
/// rows, so the impurity's answer is that of a larger representation and tends to the host's
/// only as that representation converges (measured: uniaxial |tau_rot - 1| 0.29 at (4, 2),
/// 0.020 at (8, 2), 0.0058 at (12, 3); the E = 2 trials of §18 with the same E = 1 host: 6e-4,
/// 4e-5, 5e-4). Asserted: the deviation at (8, 2) is below 3 % and below a fifth of (4, 2)'s
/// (a 2 % error in tau at (8, 2) fails the first).
#[test]
fn identical_impurity_tends_to_the_host() {
    let p = scene(0.8, -0.2, 1.0);
    for kind in KINDS {
        let (tt4, tr4, ..) = solve(&p, res(4, 2, 1), kind);
        let (tt8, tr8, bh, bi, _) = solve(&p, res(8, 2, 1), kind);
        let (d4, d8) = (
            (tt4 - 1.0).abs().max((tr4 - 1.0).abs()),
            (tt8 - 1.0).abs().max((tr8 - 1.0).abs()),
        );
        eprintln!(
            "{kind:?}: max |tau - 1| {d4:.2e} at (4, 2), {d8:.2e} at (8, 2); b {bh:.4} {bi:.4}"
        );
        assert!(d8 < 0.03, "{kind:?}: {d8}");
        assert!(d8 < 0.2 * d4 || d8 < 1e-3, "{kind:?}: {d4} {d8}");
    }
}
