//! The impurity's balance polynomials in closed form for the continued sweep row
//! (derivations/impurity-hcs.md eq. 8.10): the coefficients of `L1, R1, L2, R2` and of the
//! quartic `Q = L1 R2 - L2 R1` written out from the rate forms, instead of the generic
//! polynomial algebra of [`super::quartic::ImpurityBalance::derive`] (eqs. 2.2-2.6), which
//! stays the full route's derivation and the reference this one is tested against
//! (`tests/sweep2_closed_form.rs`: the same coefficients to rounding, 3D and 2D).

use super::poly::{AffinePoly, Poly};
use super::quartic::ImpurityBalance;
use super::rates::PairRates;
use std::ops::{Add, Mul, Neg, Sub};

/// E1, E2 and Q of eqs. 2.4-2.6 from the pair's rate forms (eq. 8.10), at `mu = m1/m2` and
/// the host's `theta`, `zeta`; the same fields as [`ImpurityBalance::derive_with_rates`]
/// (equal to rounding: the sums are grouped differently).
/// The coefficients of eq. 8.10 in any number type with the float operations (`f64`, or four
/// lanes of them: `continuation_lanes`): one closed form for both kernels, the same operations
/// in the same order, so the lanes equal the scalar bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct ClosedCoefficients<T> {
    /// E1's left polynomial in x (degree 3).
    pub a: [T; 4],
    /// E1's right polynomial: `r1 x`.
    pub r1: T,
    /// E2's left polynomial: `b1 x + b3 x^3`.
    pub b1: T,
    pub b3: T,
    /// E2's right polynomial: `s0 + s1 x`.
    pub s0: T,
    pub s1: T,
    /// The quartic `Q = L1 R2 - L2 R1` (eq. 2.6).
    pub q: [T; 5],
}

/// [`ClosedCoefficients`] from the rate forms `k`, `c` (translational), `d` (rotational) at
/// `mu = m1/m2`, the host's `theta`, `zeta` (eq. 8.10: with T1tr = mu (x^2 - 1), T2tr = 1,
/// T1rot = theta y, T2rot = theta).
#[inline(always)]
pub fn closed_coefficients<T>(
    k: T,
    c: [T; 4],
    d: [T; 4],
    mu: T,
    theta: T,
    zeta: T,
) -> ClosedCoefficients<T>
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Neg<Output = T>,
{
    let a = [
        zeta * mu,
        k * (c[1] + c[3] * theta - c[0] * mu),
        -zeta * mu,
        k * c[0] * mu,
    ];
    let r1 = k * c[2] * theta;
    let (b1, b3) = (k * (d[1] + d[3] * theta - d[0] * mu), k * d[0] * mu);
    let (s0, s1) = (-zeta * theta, k * d[2] * theta);
    let q = [
        a[0] * s0,
        a[0] * s1 + a[1] * s0,
        a[1] * s1 + a[2] * s0 - b1 * r1,
        a[2] * s1 + a[3] * s0,
        a[3] * s1 - b3 * r1,
    ];
    ClosedCoefficients {
        a,
        r1,
        b1,
        b3,
        s0,
        s1,
        q,
    }
}

#[inline(always)]
pub fn closed_balance(mu: f64, rates: PairRates, theta: f64, zeta: f64) -> ImpurityBalance {
    let ClosedCoefficients {
        a,
        r1,
        b1,
        b3,
        s0,
        s1,
        q,
    } = closed_coefficients(rates.k, rates.tr, rates.rot, mu, theta, zeta);
    let quartic = Poly::from_coeffs(&q);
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
