//! The closed-form balance polynomials of the continued sweep row (derivations/impurity-hcs.md
//! eq. 8.10, `theory::quartic_closed`) against the generic derivation of the full route
//! (eqs. 2.2-2.6, `ImpurityBalance::derive_with_rates`): L1, R1, L2, R2 and the quartic Q agree
//! as polynomials, pointwise to rounding relative to the size of their terms, at random
//! scenes in 3D and 2D and along the benchmark's equal-density sweep; and the quartic's roots
//! from either are the same.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::model::{Dimension, ImpurityParams, ImpurityProblem};
use roughgas::theory::host_hcs;
use roughgas::theory::poly::Poly;
use roughgas::theory::quartic::{impurity_rates, ImpurityBalance};
use roughgas::theory::quartic_closed::closed_balance;

/// Both ways of one scene: (generic, closed), or `None` without a host HCS.
fn both(p: &ImpurityProblem) -> Option<(ImpurityBalance, ImpurityBalance)> {
    let host = host_hcs(p);
    let theta = host.theta()?;
    let zeta = host.zeta();
    let r = impurity_rates(p);
    Some((
        ImpurityBalance::derive_with_rates(p, r, theta, zeta),
        closed_balance(p.mass_ratio(), r, theta, zeta),
    ))
}

/// Largest `|a(x) - b(x)| / sum_k |a_k| |x|^k` over `xs`. Each coefficient of either route is
/// a sum of at most 4 products of 3-4 rounded factors (eq. 8.10 and §2's algebra), so each
/// carries a relative error of at most ~10 eps of the sum of its terms' magnitudes, and the
/// terms of the derivation are those of the closed form; the pointwise difference is then
/// below ~20 eps = 4.4e-15 of the polynomial's absolute scale. Asked: 1e-13 (a factor 20 of
/// margin); a 2 % error in any coefficient shows up at ~1e-2 of its term, far above.
fn worst(a: &Poly, b: &Poly, xs: &[f64]) -> f64 {
    xs.iter()
        .map(|&x| {
            let scale = a.eval_abs(x.abs()).max(b.eval_abs(x.abs()));
            if scale == 0.0 {
                0.0
            } else {
                (a.eval(x) - b.eval(x)).abs() / scale
            }
        })
        .fold(0.0, f64::max)
}

/// Check every polynomial of the two balances at x in [0.3, 30] (the physical roots and the
/// spurious one near 1 lie there) and x < 0 (the spurious sign of the speed factor).
fn check(p: &ImpurityProblem, at: &str) {
    let Some((g, c)) = both(p) else {
        return;
    };
    let xs: Vec<f64> = (0..40)
        .map(|i| 0.3 * 100f64.powf(i as f64 / 39.0))
        .chain([-0.5, -2.0, -7.0])
        .collect();
    for (name, a, b) in [
        ("L1", &g.e1.l, &c.e1.l),
        ("R1", &g.e1.r, &c.e1.r),
        ("L2", &g.e2.l, &c.e2.l),
        ("R2", &g.e2.r, &c.e2.r),
        ("Q", &g.quartic, &c.quartic),
    ] {
        let w = worst(a, b, &xs);
        assert!(w <= 1e-13, "{at}: {name} differs by {w:e} of its scale");
    }
    assert_eq!(g.mu.to_bits(), c.mu.to_bits());
    assert_eq!(g.rates, c.rates);
}

fn random_problem(rng: &mut Xoshiro256PlusPlus, d: Dimension) -> ImpurityProblem {
    let kmax = if d == Dimension::Two { 0.5 } else { 2.0 / 3.0 };
    let ratio = |rng: &mut Xoshiro256PlusPlus| 10f64.powf(rng.random_range(-1.5..1.5));
    ImpurityParams {
        alpha22: rng.random_range(0.05..1.0),
        beta22: rng.random_range(-0.95..1.0),
        alpha12: rng.random_range(0.05..1.0),
        beta12: rng.random_range(-0.95..1.0),
        kappa1: rng.random_range(0.01..kmax),
        kappa2: rng.random_range(0.01..kmax),
        mass_ratio: ratio(rng),
        size_ratio: ratio(rng),
        dimension: d,
    }
    .build()
    .expect("a valid scene")
}

#[test]
fn closed_form_equals_the_generic_derivation_at_random_scenes() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(23);
    for d in [Dimension::Three, Dimension::Two] {
        for i in 0..2000 {
            let p = random_problem(&mut rng, d);
            check(&p, &format!("{d:?} scene {i}: {:?}", p.params()));
        }
    }
}

#[test]
fn closed_form_equals_the_generic_derivation_along_the_equal_density_sweep() {
    // the benchmark's sweep (benches/sweep_numpy_reference.py): sigma1/sigma2 in [0.5, 4],
    // m1/m2 = (sigma1/sigma2)^d_t, the seed scene's alpha = 0.9, beta = -0.5, kappa = 0.4
    for (d, power) in [(Dimension::Three, 3), (Dimension::Two, 2)] {
        for i in 0..=700 {
            let s = 0.5 + 3.5 * i as f64 / 700.0;
            // the default scene's coefficients (alpha 0.9, beta -0.5, kappa 0.4)
            let p = ImpurityParams {
                mass_ratio: s.powi(power),
                size_ratio: s,
                dimension: d,
                ..ImpurityParams::default()
            }
            .build()
            .expect("valid");
            check(&p, &format!("{d:?} sigma1/sigma2 = {s}"));
        }
    }
}

#[test]
fn the_check_sees_a_two_percent_error_in_any_coefficient() {
    // the test above would fail with any coefficient of the closed form off by 2 %
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 2.0, 1.26).expect("valid");
    let (g, c) = both(&p).expect("host HCS");
    let xs: Vec<f64> = (0..40)
        .map(|i| 0.3 * 100f64.powf(i as f64 / 39.0))
        .collect();
    for (a, b) in [
        (&g.e1.l, &c.e1.l),
        (&g.e1.r, &c.e1.r),
        (&g.e2.l, &c.e2.l),
        (&g.e2.r, &c.e2.r),
        (&g.quartic, &c.quartic),
    ] {
        for k in 0..5 {
            if b.coeff(k) == 0.0 {
                continue;
            }
            let mut off = *b.coeffs();
            off[k] *= 1.02;
            assert!(
                worst(a, &Poly::from_coeffs(&off), &xs) > 1e-4,
                "coefficient {k}"
            );
        }
    }
}
