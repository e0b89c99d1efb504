//! Moment balances of the scaled state (derivations/sonine.md §4, eqs. 4.1-4.5; general
//! dimension §11, eqs. 11.5-11.7).
//!
//! With `c = v/sqrt(2 T^tr/m)`, `w = omega/sqrt(2 T^rot/I)` and `dT^X/dt = -xi^X T^X`, a scaled
//! moment of degree (2n, 2k) in (c, w) obeys `d<psi>/dt = P[psi] + (n xi^tr + k xi^rot) <psi>`
//! (eq. 4.1); stationarity with `<c^4> = (15/4)(1+a20)`, `<w^4> = (15/4)(1+a02)`,
//! `<c^2 w^2> = (9/4)(1+a11)`, `<B> = (5/4) b` (eq. 2.5) gives eqs. 4.2; in dimension d the
//! Maxwellian moments of eq. 11.5 replace 15/4, 9/4, and for disks b = 0 identically (eq. 11.7).

use super::dims::{has_orientation, maxwell_moments};
use super::engine::{Cumulants, Level, B, C2, C2W2, C4, NPSI, W2, W4};
use crate::model::Dimension;

/// Translational and rotational energy production rates (`xi = -(2/3) P[c^2]`, eq. 4.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xi {
    /// xi^tr.
    pub tr: f64,
    /// xi^rot.
    pub rot: f64,
}

impl Xi {
    /// `xi^tr = -(2/d_t) P[c^2]`, `xi^rot = -(2/d_r) P[w^2]` (eqs. 4.3, 11.5: `<c^2> = d_t/2`,
    /// `<w^2> = d_r/2` exactly) from the productions `p` (3D: -2/3 for both).
    pub fn of_productions(d: Dimension, p: &[f64; NPSI]) -> Self {
        let (t, r) = rate_factors(d);
        Xi {
            tr: t * p[C2],
            rot: r * p[W2],
        }
    }
}

/// `(-2/d_t, -2/d_r)`: the factors turning `P[c^2]`, `P[w^2]` into `xi^tr`, `xi^rot` (eq. 11.5).
#[inline]
pub fn rate_factors(d: Dimension) -> (f64, f64) {
    (-2.0 / d.d_t() as f64, -2.0 / d.d_r() as f64)
}

/// `xi (1 + a)` at level 2; linearised `xi + xi0 a` at level 1 (eq. 4.4).
#[inline]
fn times_one_plus(xi: f64, xi0: f64, a: f64, level: Level) -> f64 {
    match level {
        Level::Quadratic => xi * (1.0 + a),
        Level::Linear => xi + xi0 * a,
    }
}

/// Residuals of the four fourth-degree balances of spheres (eq. 4.2): `prod` the productions
/// `P[psi]`, `xi` the decay rates of the species' temperatures, `xi0` their cumulant-free parts
/// (used only by the linearisation of level 1).
pub fn fourth_degree(prod: &[f64; NPSI], xi: Xi, xi0: Xi, a: &Cumulants, level: Level) -> [f64; 4] {
    fourth_degree_in(Dimension::Three, prod, xi, xi0, a, level)
}

/// As [`fourth_degree`] in dimension `d` (eq. 11.7): the coefficients `2 <c^4>_M`, `2 <w^4>_M`,
/// `<c^2 w^2>_M` of eq. 11.5 (3D: 15/2, 15/2, 9/4, bit for bit); for disks the fourth residual
/// is b itself (B and b vanish identically, so the balance is the identity b = 0).
pub fn fourth_degree_in(
    d: Dimension,
    prod: &[f64; NPSI],
    xi: Xi,
    xi0: Xi,
    a: &Cumulants,
    level: Level,
) -> [f64; 4] {
    let m = maxwell_moments(d);
    let both = xi.tr + xi.rot;
    let both0 = xi0.tr + xi0.rot;
    // <B> = (5/4) b is already linear in b: level 1 keeps only xi0 b.
    let b_residual = if has_orientation(d) {
        prod[B]
            + match level {
                Level::Quadratic => both * 1.25 * a.b,
                Level::Linear => both0 * 1.25 * a.b,
            }
    } else {
        a.b
    };
    [
        prod[C4] + 2.0 * m.c4 * times_one_plus(xi.tr, xi0.tr, a.a20, level),
        prod[W4] + 2.0 * m.w4 * times_one_plus(xi.rot, xi0.rot, a.a02, level),
        prod[C2W2] + m.c2w2 * times_one_plus(both, both0, a.a11, level),
        b_residual,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_dimensional_coefficients_are_the_typed_ones() {
        let m = maxwell_moments(Dimension::Three);
        assert_eq!((2.0 * m.c4, 2.0 * m.w4, m.c2w2), (7.5, 7.5, 2.25));
        assert_eq!(rate_factors(Dimension::Three), (-2.0 / 3.0, -2.0 / 3.0));
        let m = maxwell_moments(Dimension::Two);
        assert_eq!((2.0 * m.c4, 2.0 * m.w4, m.c2w2), (4.0, 1.5, 0.5));
        assert_eq!(rate_factors(Dimension::Two), (-1.0, -2.0));
    }
}
