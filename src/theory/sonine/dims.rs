//! The Sonine engine's view of the dimension (derivations/sonine.md §11, eqs. 11.1-11.6): which
//! components of the scaled state exist, the measure of the sphere of collision directions, the
//! Sonine polynomials and the Maxwellian moments in general dimension. One engine for disks
//! (d_t = 2, d_r = 1) and spheres (d_t = d_r = 3): the table derivation, the balances and the
//! solvers read the dimension from here.

use super::mpoly::MPoly;
use crate::model::Dimension;
use std::f64::consts::PI;

/// The Cartesian components (x, y, z = sigma_hat) of the scaled velocity and spin that a species
/// has (eq. 11.1). Spheres: all three of each. Disks: the plane x-z, which contains
/// `sigma_hat = z` (so the velocity has the normal component z and one tangential x), and the
/// spin along y, perpendicular to that plane (production-rates.md §2.10, the rule maps this
/// subspace into itself).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Components {
    /// Velocity components (d_t of them).
    pub velocity: &'static [usize],
    /// Spin components (d_r of them).
    pub spin: &'static [usize],
}

/// The components of eq. 11.1.
pub const fn components(d: Dimension) -> Components {
    match d {
        Dimension::Three => Components {
            velocity: &[0, 1, 2],
            spin: &[0, 1, 2],
        },
        Dimension::Two => Components {
            velocity: &[0, 2],
            spin: &[1],
        },
    }
}

/// The measure of the unit sphere `S^{d-1}` of collision directions in `d` dimensions (eq. 11.2),
/// `2 pi^{d/2} / Gamma(d/2)`, by the recurrence `|S^{k+1}| = 2 pi |S^{k-1}| / k` from
/// `|S^0| = 2`, `|S^1| = 2 pi` (so that `d = 3` gives `4 pi` exactly, bit for bit `4.0 * PI`).
pub fn sphere_measure(d: u32) -> f64 {
    assert!(d >= 1, "sphere_measure: d >= 1");
    let (mut even, mut odd) = (2.0, 2.0 * PI); // |S^0|, |S^1|
    let mut k = 1u32;
    while k + 1 < d {
        // |S^{k+1}| from |S^{k-1}|
        let next = even * (2.0 * PI) / k as f64;
        even = odd;
        odd = next;
        k += 1;
    }
    if d == 1 {
        even
    } else {
        odd
    }
}

/// The prefactor `n_j sigma_ij^{d_t - 1} |S^{d_t - 1}|` of the production (eq. 11.3, eq. 3.5 in
/// 3D: `n_j sigma_ij^2 4 pi`; disks: `n_j sigma_ij 2 pi`), `sigma_ij = (sigma_i + sigma_j)/2`.
pub fn prefactor(d: Dimension, sigma_i: f64, sigma_j: f64, n_j: f64) -> f64 {
    let sigma_ij = 0.5 * (sigma_i + sigma_j);
    let mut f = n_j;
    for _ in 1..d.d_t() {
        f *= sigma_ij;
    }
    f * sphere_measure(d.d_t())
}

/// `S1(x) = d/2 - x` (eq. 11.4): the first Sonine (associated Laguerre `L_1^{(d/2 - 1)}`)
/// polynomial of a variable `x = c^2` with `d` Gaussian components of variance 1/2.
pub fn s1(x: &MPoly, d: u32) -> MPoly {
    MPoly::constant(d as f64 / 2.0).sub(x)
}

/// `S2(x) = x^2/2 - (d + 2) x/2 + d (d + 2)/8` (eq. 11.4; `d = 3`: `x^2/2 - 5x/2 + 15/8`).
pub fn s2(x: &MPoly, d: u32) -> MPoly {
    let d = d as f64;
    x.mul(x)
        .scale(0.5)
        .add(&x.scale(-(d + 2.0) / 2.0))
        .add(&MPoly::constant(d * (d + 2.0) / 8.0))
}

/// The Maxwellian moments that normalise the cumulants (eq. 11.5, conventions.md):
/// `<c^4> = d_t (d_t + 2)/4 (1 + a20)`, `<w^4> = d_r (d_r + 2)/4 (1 + a02)`,
/// `<c^2 w^2> = d_t d_r/4 (1 + a11)`, `<c^2> = d_t/2`, `<w^2> = d_r/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxwellMoments {
    /// `<c^2>`.
    pub c2: f64,
    /// `<w^2>`.
    pub w2: f64,
    /// `<c^4>` of the Maxwellian.
    pub c4: f64,
    /// `<w^4>` of the Maxwellian.
    pub w4: f64,
    /// `<c^2 w^2>` of the Maxwellian.
    pub c2w2: f64,
}

/// The moments of eq. 11.5 in dimension `d`.
pub fn maxwell_moments(d: Dimension) -> MaxwellMoments {
    let (t, r) = (d.d_t() as f64, d.d_r() as f64);
    MaxwellMoments {
        c2: t / 2.0,
        w2: r / 2.0,
        c4: t * (t + 2.0) / 4.0,
        w4: r * (r + 2.0) / 4.0,
        c2w2: t * r / 4.0,
    }
}

/// Whether the orientation term B (eq. 2.1) exists: not for disks, where `c . w = 0` and the
/// cumulant b vanishes identically (conventions.md).
pub const fn has_orientation(d: Dimension) -> bool {
    d.is_three()
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::function::gamma::gamma;

    #[test]
    fn sphere_measure_is_two_pi_to_the_half_d_over_gamma() {
        for d in 1..=8u32 {
            let closed = 2.0 * PI.powf(d as f64 / 2.0) / gamma(d as f64 / 2.0);
            assert!(
                (sphere_measure(d) - closed).abs() < 1e-13 * closed,
                "d = {d}"
            );
        }
        assert_eq!(sphere_measure(3), 4.0 * PI);
        assert_eq!(sphere_measure(2), 2.0 * PI);
    }

    #[test]
    fn prefactor_in_three_dimensions_is_bit_for_bit_the_old_one() {
        for &(a, b, n) in &[(1.0, 1.0, 1.0), (0.37, 2.9, 0.61), (1.7e-3, 13.1, 7.3)] {
            let s: f64 = 0.5 * (a + b);
            assert_eq!(prefactor(Dimension::Three, a, b, n), n * s * s * 4.0 * PI);
            assert_eq!(prefactor(Dimension::Two, a, b, n), n * s * 2.0 * PI);
        }
    }

    #[test]
    fn components_count_the_degrees_of_freedom() {
        for d in [Dimension::Two, Dimension::Three] {
            let c = components(d);
            assert_eq!(c.velocity.len() as u32, d.d_t());
            assert_eq!(c.spin.len() as u32, d.d_r());
            // the normal z is always a velocity component
            assert!(c.velocity.contains(&2));
        }
    }
}
