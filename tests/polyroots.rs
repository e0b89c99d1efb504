//! The robust root finder (derivations/impurity-hcs.md §4) on polynomials with known roots,
//! including the inputs on which `roots::find_roots_quartic` 0.0.8 silently fails.

mod common;

use num_complex::Complex64 as C;
use proptest::prelude::*;
use roughgas::theory::poly::Poly;
use roughgas::theory::polyroots::{all_roots, companion_only, RootMethod};

fn from_roots(lead: f64, r: &[C]) -> Poly {
    let mut p = vec![C::new(lead, 0.0)];
    for &z in r {
        let mut q = vec![C::new(0.0, 0.0); p.len() + 1];
        for (k, &a) in p.iter().enumerate() {
            q[k + 1] += a;
            q[k] -= a * z;
        }
        p = q;
    }
    Poly::from_coeffs(&p.iter().map(|c| c.re).collect::<Vec<_>>())
}

/// Every expected root is matched by a distinct computed root within `rel` (relative to max(|z|, floor)).
fn assert_matches(got: &[C], want: &[C], rel: f64, floor: f64) {
    assert_eq!(got.len(), want.len(), "root count: got {got:?}");
    let mut used = vec![false; got.len()];
    for w in want {
        let (k, d) = got
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, g)| (k, (g - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d <= rel * w.norm().max(floor),
            "root {w} not found: nearest off by {d:e}; got {got:?}"
        );
        used[k] = true;
    }
}

fn r(re: f64) -> C {
    C::new(re, 0.0)
}

/// (name, leading coefficient, roots, relative accuracy expected)
fn hard_cases() -> Vec<(&'static str, f64, Vec<C>, f64)> {
    vec![
        (
            "huge root (tiny leading coefficient after scaling)",
            1.0,
            vec![r(1e10), r(2.0), r(3.0), r(-5.0)],
            1e-12,
        ),
        (
            "roots spanning twelve decades",
            1.0,
            vec![r(1e-6), r(1e-2), r(1e2), r(1e6)],
            1e-12,
        ),
        (
            "roots spanning nine decades, mixed signs",
            1.0,
            vec![r(1e-4), r(3.0), r(-1e5), r(7e3)],
            1e-12,
        ),
        (
            "exact double root and a complex pair",
            1.0,
            vec![r(1.5), r(1.5), C::new(0.5, 2.0), C::new(0.5, -2.0)],
            1e-7,
        ),
        (
            "two complex pairs",
            1.0,
            vec![
                C::new(1.0, 1.0),
                C::new(1.0, -1.0),
                C::new(-2.0, 0.5),
                C::new(-2.0, -0.5),
            ],
            1e-13,
        ),
        (
            "small complex pair beside large real roots",
            1.0,
            vec![C::new(1e-3, 1e-3), C::new(1e-3, -1e-3), r(1e4), r(-2.0)],
            1e-10,
        ),
    ]
}

#[test]
fn roots_crate_fails_on_these_inputs_and_the_robust_path_does_not() {
    for (name, lead, want, rel) in hard_cases() {
        let p = from_roots(lead, &want);
        let c = p.coeffs();
        // the crate's answer, as real roots
        let crate_roots: Vec<f64> = match roots::find_roots_quartic(c[4], c[3], c[2], c[1], c[0]) {
            roots::Roots::No(a) => a.to_vec(),
            roots::Roots::One(a) => a.to_vec(),
            roots::Roots::Two(a) => a.to_vec(),
            roots::Roots::Three(a) => a.to_vec(),
            roots::Roots::Four(a) => a.to_vec(),
        };
        // the crate delivers real roots only: it "solves" the quartic only if it returns all four
        // roots correctly (here it either misses complex roots, or loses or invents real ones)
        let want_real: Vec<f64> = want.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
        let crate_ok = crate_roots.len() == 4
            && want_real.len() == 4
            && want_real.iter().all(|w| {
                crate_roots
                    .iter()
                    .any(|g| (g - w).abs() <= 1e-9 * w.abs().max(1.0))
            });
        assert!(
            !crate_ok,
            "{name}: roots 0.0.8 was expected to fail here (got {crate_roots:?}); update this test"
        );
        if want_real.len() == 4 || crate_roots.len() > want_real.len() {
            // a real failure, not just the missing complex roots: lost, invented or inaccurate roots
            let exact = crate_roots.len() == want_real.len()
                && want_real.iter().all(|w| {
                    crate_roots
                        .iter()
                        .any(|g| (g - w).abs() <= 1e-9 * w.abs().max(1.0))
                });
            assert!(!exact, "{name}: expected roots 0.0.8 to lose, invent or misplace a root, got {crate_roots:?}");
        }
        let ours = all_roots(&p);
        assert_ne!(
            ours.method,
            RootMethod::FastQuartic,
            "{name}: the fast path must have been rejected"
        );
        assert_matches(&ours.roots, &want, rel, 1e-300);
        assert!(
            ours.backward_error < 1e-14,
            "{name}: backward error {}",
            ours.backward_error
        );
    }
}

#[test]
fn tiny_leading_coefficient_uses_the_reversed_polynomial() {
    // 1e-12 x^4 + ...: roots 1e12-ish and three ordinary ones
    let want = vec![r(-5.0), r(1.0), r(2.0), r(3.0e12)];
    let p = from_roots(1.0, &want) * 1e-12;
    let ours = all_roots(&p);
    assert_matches(&ours.roots, &want, 1e-11, 1e-300);
}

#[test]
fn near_double_roots_are_resolved_to_sqrt_epsilon() {
    // separation 1e-7: the coefficients' rounding already moves them by ~1e-8
    let want = vec![r(1.0), r(1.0 + 1e-7), r(2.0), r(-3.0)];
    let ours = all_roots(&from_roots(1.0, &want));
    assert_matches(&ours.roots, &want, 1e-7, 1.0);
    assert!(ours.backward_error < 1e-14);
}

#[test]
fn degenerate_degrees_and_zero_roots() {
    assert!(all_roots(&Poly::constant(3.0)).roots.is_empty());
    assert_matches(
        &all_roots(&Poly::from_coeffs(&[2.0, -1.0])).roots,
        &[r(2.0)],
        1e-15,
        1.0,
    );
    // x^2 (x - 1)(x + 2): exact zero roots survive
    let p = from_roots(1.0, &[r(0.0), r(0.0), r(1.0), r(-2.0)]);
    assert_matches(
        &all_roots(&p).roots,
        &[r(0.0), r(0.0), r(1.0), r(-2.0)],
        1e-12,
        1.0,
    );
    // cubic (what beta12 = -1 leaves)
    let p = from_roots(0.3, &[r(1.2), C::new(-0.4, 0.9), C::new(-0.4, -0.9)]);
    assert_matches(
        &all_roots(&p).roots,
        &[r(1.2), C::new(-0.4, 0.9), C::new(-0.4, -0.9)],
        1e-13,
        1.0,
    );
}

proptest! {
    #![proptest_config(common::proptest_config(3000))]
    /// Random quartics with well-separated roots of random magnitude: the result (fast path or
    /// fallback) always matches, and the fast path agrees with the forced companion route.
    #[test]
    fn random_quartics_are_solved(
        lead in -3.0f64..3.0,
        mags in proptest::collection::vec(-4.0f64..4.0, 4),
        signs in proptest::collection::vec(any::<bool>(), 4),
        complex_pairs in 0usize..3,
        im in 0.1f64..2.0,
    ) {
        let lead = 10f64.powf(lead);
        let mut want: Vec<C> = mags.iter().zip(&signs).map(|(m, s)| r(if *s { 1.0 } else { -1.0 } * 10f64.powf(*m))).collect();
        for k in 0..complex_pairs {
            let z = C::new(want[2 * k].re, im * want[2 * k].re.abs());
            want[2 * k] = z;
            want[2 * k + 1] = z.conj();
        }
        // keep roots separated by at least 1% so the problem is well conditioned
        for i in 0..4 { for j in 0..i { prop_assume!((want[i] - want[j]).norm() > 1e-2 * want[i].norm().max(want[j].norm())); } }
        let p = from_roots(lead, &want);
        let ours = all_roots(&p);
        prop_assert!(ours.backward_error < 1e-13, "backward error {}", ours.backward_error);
        assert_matches(&ours.roots, &want, 1e-8, 1e-300);
        let comp = companion_only(&p);
        assert_matches(&comp.roots, &want, 1e-8, 1e-300);
    }
}

/// The cheap modulus used by the per-point gate (`sqrt(re^2 + im^2)`, hypot fallback) agrees
/// with `hypot` to rounding over the whole f64 range, including where the squares would over- or
/// underflow.
#[test]
fn cheap_modulus_matches_hypot_over_the_whole_range() {
    use roughgas::theory::polyroots::modulus;
    for e in (-320..=307).step_by(3) {
        for &(a, b) in &[(1.0, 0.0), (0.3, -0.7), (-2.5, 1e-9), (1e-20, 4.0)] {
            let z = C::new(a * 10f64.powi(e), b * 10f64.powi(e));
            let (m, h) = (modulus(z), z.norm());
            assert!(m.is_finite(), "modulus overflowed at {z}");
            assert!((m - h).abs() <= 2.0 * f64::EPSILON * h, "{z}: {m} vs {h}");
        }
    }
    assert_eq!(modulus(C::new(0.0, 0.0)), 0.0);
}

/// The fixed-capacity product refuses to drop terms beyond degree 4 (it would silently change
/// the polynomial otherwise).
#[test]
#[should_panic(expected = "capacity")]
fn product_beyond_capacity_is_refused() {
    let p = Poly::from_coeffs(&[0.0, 0.0, 1.0]); // x^2
    let q = Poly::from_coeffs(&[0.0, 0.0, 0.0, 1.0]); // x^3
    let _ = p * q;
}
