//! The impurity's balance polynomials in closed form for the continued sweep row
//! (derivations/impurity-hcs.md eq. 8.10): the coefficients of `L1, R1, L2, R2` and of the
//! quartic `Q = L1 R2 - L2 R1` written out from the rate forms, instead of the generic
//! polynomial algebra of [`super::quartic::ImpurityBalance::derive`] (eqs. 2.2-2.6), which
//! stays the full route's derivation and the reference this one is tested against
//! (`tests/sweep2_closed_form.rs`: the same coefficients to rounding, 3D and 2D).

use super::poly::{AffinePoly, Poly};
use super::quartic::ImpurityBalance;
use super::rates::PairRates;

/// E1, E2 and Q of eqs. 2.4-2.6 from the pair's rate forms (eq. 8.10), at `mu = m1/m2` and
/// the host's `theta`, `zeta`; the same fields as [`ImpurityBalance::derive_with_rates`]
/// (equal to rounding: the sums are grouped differently).
#[inline(always)]
pub fn closed_balance(mu: f64, rates: PairRates, theta: f64, zeta: f64) -> ImpurityBalance {
    let (k, c, d) = (rates.k, rates.tr, rates.rot);
    // eq. 8.10: with T1tr = mu (x^2 - 1), T2tr = 1, T1rot = theta y, T2rot = theta
    let a = [
        zeta * mu,
        k * (c[1] + c[3] * theta - c[0] * mu),
        -zeta * mu,
        k * c[0] * mu,
    ];
    let r1 = k * c[2] * theta;
    let (b1, b3) = (k * (d[1] + d[3] * theta - d[0] * mu), k * d[0] * mu);
    let (s0, s1) = (-zeta * theta, k * d[2] * theta);
    let quartic = Poly::from_coeffs(&[
        a[0] * s0,
        a[0] * s1 + a[1] * s0,
        a[1] * s1 + a[2] * s0 - b1 * r1,
        a[2] * s1 + a[3] * s0,
        a[3] * s1 - b3 * r1,
    ]);
    ImpurityBalance {
        rates,
        theta,
        zeta,
        mu,
        e1: AffinePoly {
            l: Poly::from_coeffs(&a),
            r: Poly::from_coeffs(&[0.0, r1]),
        },
        e2: AffinePoly {
            l: Poly::from_coeffs(&[0.0, b1, 0.0, b3]),
            r: Poly::from_coeffs(&[s0, s1]),
        },
        quartic,
    }
}
