//! The continued row's cheaper decisions (derivations/impurity-hcs.md eqs. 8.21-8.22) against
//! the operations they stand for: Newton's stopping test without its divisions is the same
//! decision as the relative residual's; the lazy reliability test is the same decision as the
//! condition's minimum; the Jacobian Newton returns for the stability test (eq. 8.3), taken
//! where its last step started when that step was short, is the solution's to far below the
//! test's margin.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::model::{Dimension, ImpurityParams, ImpurityProblem};
use roughgas::theory::continuation::{converged, newton, predict, Continued, STABLE_MARGIN};
use roughgas::theory::host_hcs;
use roughgas::theory::impurity::{impurity_hcs_with_host, jacobian, BalanceParts};
use roughgas::theory::quartic::impurity_rates;
use roughgas::theory::quartic_closed::closed_balance;

const STOP: f64 = 2.0 * f64::EPSILON;

/// The benchmark's equal-density problem at size ratio `s` (m1/m2 = s^d_t).
fn equal_density(s: f64, dim: Dimension) -> ImpurityProblem {
    let d_t = match dim {
        Dimension::Three => 3,
        Dimension::Two => 2,
    };
    ImpurityParams {
        mass_ratio: s.powi(d_t),
        size_ratio: s,
        dimension: dim,
        ..ImpurityParams::default()
    }
    .build()
    .expect("valid")
}

/// `converged` is `rel() <= 2 eps` on residuals at and around the threshold (within a few ulp,
/// 1e-12 and 1e-9 relative, where a division-free test with a margin would go wrong), across
/// magnitudes, and on the non-finite and tiny scales where it must fall back to the quotient.
#[test]
fn stopping_test_without_divisions_is_the_quotients() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(235);
    let mut parts = Vec::new();
    let deltas: Vec<f64> = (-8..=8)
        .map(|k| f64::from(k) * f64::EPSILON)
        .chain([
            1e-12, -1e-12, 1e-9, -1e-9, 0.02, -0.02, 0.5, -0.5, -1.0, 3.0,
        ])
        .collect();
    for _ in 0..4000 {
        let s = 10f64.powf(rng.random_range(-300.0..300.0));
        let s2 = 10f64.powf(rng.random_range(-20.0..20.0)) * s;
        let pick = |rng: &mut Xoshiro256PlusPlus, s: f64| {
            let d = deltas[rng.random_range(0..deltas.len())];
            let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            sign * STOP * s * (1.0 + d)
        };
        let g = [pick(&mut rng, s), pick(&mut rng, s2)];
        parts.push(BalanceParts {
            g,
            scale: [s, s2],
            forms: [0.0; 2],
        });
    }
    // the fallbacks: NaN, infinite, zero and subnormal parts
    let odd = [f64::NAN, f64::INFINITY, 0.0, 1e-310, -1e-300, 1.0];
    for &a in &odd {
        for &b in &odd {
            parts.push(BalanceParts {
                g: [a, STOP * 0.5],
                scale: [b, 1.0],
                forms: [0.0; 2],
            });
            parts.push(BalanceParts {
                g: [1e-320, a],
                scale: [1.0, b],
                forms: [0.0; 2],
            });
        }
    }
    let mut discriminating = 0;
    for b in &parts {
        assert_eq!(converged(b), b.rel() <= STOP, "{b:?}");
        // the set would see a threshold 2 % off
        discriminating += usize::from((b.rel() <= STOP) != (b.rel() <= 1.02 * STOP));
    }
    assert!(discriminating > 100, "{discriminating}");
}

/// `tau_rot_condition_below(x, limit)` is `tau_rot_condition(x) < limit` at the quartic's
/// real roots (the spare root near x = 1.03 of eq. 8.12 among them) and on a grid of x, along
/// the benchmark's sweep in 3D and 2D, with the limit at the certificate's 1e11 and just
/// above and below the condition itself (1 % either side: a condition 2 % off in the balance
/// that gives the minimum flips one of them).
#[test]
fn lazy_reliability_test_is_the_conditions() {
    for dim in [Dimension::Three, Dimension::Two] {
        for i in 0..400 {
            let p = equal_density(0.5 + 3.7 * f64::from(i) / 399.0, dim);
            let host = host_hcs(&p);
            let Some(theta) = host.theta() else { continue };
            let bal = closed_balance(p.mass_ratio(), impurity_rates(&p), theta, host.zeta());
            let h = impurity_hcs_with_host(&p, host);
            let xs = h
                .branches
                .iter()
                .filter(|b| b.root.im == 0.0)
                .map(|b| b.root.re)
                .chain((0..30).map(|k| 0.3 * 100f64.powf(f64::from(k) / 29.0)));
            for x in xs {
                let c = bal.tau_rot_condition(x);
                for limit in [1e11, 1.01 * c, 0.99 * c, c] {
                    assert_eq!(
                        bal.tau_rot_condition_below(x, limit),
                        c < limit,
                        "{dim:?} row {i} x {x} limit {limit}"
                    );
                }
            }
        }
    }
}

/// The Jacobian Newton returns is the solution's for the stability test (eq. 8.21): the same
/// x as (1 + tau_tr/mu)^(1/2), and where the Jacobian of the last step's start stands in
/// (that step at most 1e-12 in ln tau), trace and determinant within 1e-2 of the test's
/// margin (STABLE_MARGIN = 1e-9 relative to |J|, |J|^2) of the solution's. Estimate: the
/// entries of J (eq. 3.3) are sums of terms in tau_tr^a tau_rot^b x^c with |a|, |b|, |c| <= 2,
/// so a step of 1e-12 moves each by ~4e-12 of the terms (~|J| on this sweep): trace by
/// ~1e-11 |J| at most, the determinant by ~1e-11 |J|^2; the predicted starts' steps are
/// ~1e-14, so ~1e-13 is expected. A Jacobian 2 % off moves them by ~2e-2.
#[test]
fn reused_jacobian_is_the_solutions() {
    for dim in [Dimension::Three, Dimension::Two] {
        // two stretches of the benchmark's grid (10^6 points over [0.5, 4]), each continued
        // from Newton's own previous solutions as Plan::tracer_rows does (eqs. 8.1, 8.11)
        for first in [0u32, 600_000] {
            let n = 10_000;
            let (mut rows, mut reused) = (Vec::<Continued>::new(), 0);
            for k in first..first + n {
                let p = equal_density(0.5 + 3.5 * f64::from(k) / 999_999.0, dim);
                let host = host_hcs(&p);
                let (theta, zeta) = (host.theta().expect("host HCS"), host.zeta());
                let (r, mu) = (impurity_rates(&p), p.mass_ratio());
                let m = rows.len();
                let s = match m {
                    0 => Continued::from_full(&impurity_hcs_with_host(&p, host)).expect("HCS"),
                    1 => rows[0],
                    2 => predict(rows[1], [Some(rows[0]), None]),
                    _ => predict(rows[m - 1], [Some(rows[m - 2]), Some(rows[m - 3])]),
                };
                let (tt, tr, j, x) =
                    newton(&r, mu, theta, zeta, s.tau_tr, s.tau_rot).expect("converged");
                rows.push(Continued {
                    tau_tr: tt,
                    tau_rot: tr,
                    spare: 0.0,
                });
                assert_eq!(x, (1.0 + tt / mu).sqrt());
                let js = jacobian(&r, mu, theta, tt, tr);
                reused += usize::from(j != js);
                let size = j
                    .iter()
                    .flatten()
                    .chain(js.iter().flatten())
                    .fold(0.0, |m: f64, v| m.max(v.abs()));
                let (t, ts) = (j[0][0] + j[1][1], js[0][0] + js[1][1]);
                let det = |j: [[f64; 2]; 2]| j[0][0] * j[1][1] - j[0][1] * j[1][0];
                let at = format!("{dim:?} row {k}");
                assert!(
                    (t - ts).abs() <= 1e-2 * STABLE_MARGIN * size,
                    "{at}: trace {t} {ts}"
                );
                assert!(
                    (det(j) - det(js)).abs() <= 1e-2 * STABLE_MARGIN * size * size,
                    "{at}: det {} {}",
                    det(j),
                    det(js)
                );
            }
            // the path is taken (most rows: one short step from the parabola's start)
            assert!(reused > n as usize / 2, "{dim:?} from {first}: {reused}");
        }
    }
}
