//! The integrals that turn the collision rule's energy changes into Maxwellian production rates
//! in d_t translational dimensions (derivations/production-rates.md §3.2, eqs. 3.17-3.22).
//!
//! - half-range angular moments over the unit sphere S^{d_t-1} (eq. 3.17),
//!   `b_k = ∫ dsigma Theta(g_hat.sigma) (g_hat.sigma)^k = pi^{(d_t-1)/2} Gamma((k+1)/2) / Gamma((k+d_t)/2)`;
//! - Gaussian speed moments of the relative velocity g ~ N(0, v^2 1_{d_t}) (eq. 3.18),
//!   `<g^p> / v^p = 2^{p/2} Gamma((d_t+p)/2) / Gamma(d_t/2)`;
//! - the number of spin components that enter the tangential contact velocity through
//!   `sigma_hat x Omega` (eq. 3.19), read off the embedding of the collision rule: the trace of
//!   `|sigma_hat x e_a|^2` over the spin basis e_a (2 for spheres, 1 for disks whose spin is along z).
//!
//! Every number is evaluated here (Gamma functions from `statrs`), none is typed.

use crate::collision::Vec3;
use crate::model::Dimension;
use statrs::function::gamma::gamma;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Half-range angular moment `b_k` over S^{d-1} (eq. 3.17), for a unit vector g_hat.
pub fn half_range_moment(d: u32, k: u32) -> f64 {
    let (d, k) = (f64::from(d), f64::from(k));
    PI.powf(0.5 * (d - 1.0)) * gamma(0.5 * (k + 1.0)) / gamma(0.5 * (k + d))
}

/// Gaussian speed moment `<g^p> / v^p` of g ~ N(0, v^2 1_d) in d dimensions (eq. 3.18).
pub fn gaussian_speed_moment(d: u32, p: u32) -> f64 {
    let (d, p) = (f64::from(d), f64::from(p));
    2f64.powf(0.5 * p) * gamma(0.5 * (d + p)) / gamma(0.5 * d)
}

/// Spin components entering `sigma_hat x Omega` (eq. 3.19): `sum_a |sigma_hat x e_a|^2` over the
/// spin basis of the embedding (spheres: x, y, z; disks: z only), at a contact normal in the
/// plane of motion. Rotation invariance makes the sum independent of the normal chosen.
pub fn tangential_spin_components(dim: Dimension) -> f64 {
    let normal = Vec3::new(1.0, 0.0, 0.0);
    let basis: &[Vec3] = match dim {
        Dimension::Two => &[Vec3::new(0.0, 0.0, 1.0)],
        Dimension::Three => &[
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
    };
    basis.iter().map(|e| normal.cross(e).norm_squared()).sum()
}

/// The weights of the Maxwellian average of `Theta(g_n) g_n ΔE` (eqs. 3.20-3.22), per `v^3`
/// (normal and tangential) and per `v` (spin), for the speed factor `v = v_ij` of eq. 3.9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionMoments {
    /// Translational degrees of freedom d_t.
    pub d_t: u32,
    /// Rotational degrees of freedom d_r.
    pub d_r: u32,
    /// Spin components in the tangential contact velocity, n_perp (eq. 3.19).
    pub n_perp: f64,
    /// `<Theta g_n g_n^2> / v^3 = b_3 <g^3>/v^3` (eq. 3.20).
    pub normal: f64,
    /// `<Theta g_n g_t^2> / v^3 = (b_1 - b_3) <g^3>/v^3` (eq. 3.20).
    pub tangential: f64,
    /// `<Theta g_n> / v = b_1 <g>/v` (eq. 3.21): also the collision frequency per `n sigma^{d_t-1} v`.
    pub flux: f64,
}

impl CollisionMoments {
    /// The moments of a dimension (eqs. 3.17-3.21), evaluated once per process.
    pub fn of(dim: Dimension) -> Self {
        static CACHE: [OnceLock<CollisionMoments>; 2] = [OnceLock::new(), OnceLock::new()];
        let slot = usize::from(dim.is_three());
        *CACHE[slot]
            .get_or_init(|| Self::general(dim.d_t(), dim.d_r(), tangential_spin_components(dim)))
    }

    /// The moments for any d_t, d_r and number of tangential spin components (so that the
    /// general derivation can be evaluated at d_t = d_r = 3 against the closed 3D forms).
    pub fn general(d_t: u32, d_r: u32, n_perp: f64) -> Self {
        let (b1, b3) = (half_range_moment(d_t, 1), half_range_moment(d_t, 3));
        let (g1, g3) = (gaussian_speed_moment(d_t, 1), gaussian_speed_moment(d_t, 3));
        CollisionMoments {
            d_t,
            d_r,
            n_perp,
            normal: b3 * g3,
            tangential: (b1 - b3) * g3,
            flux: b1 * g1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Midpoint quadrature of the half-range integral in polar angle (S^{d-1} measure
    /// |S^{d-2}| sin^{d-2}), 2e5 nodes: error ~ 1e-11, far below the 1e-9 tolerance.
    fn quadrature(d: u32, k: u32) -> f64 {
        let n = 200_000;
        let h = 0.5 * PI / n as f64;
        let area_sdm2 = 2.0 * PI.powf(0.5 * (d as f64 - 1.0)) / gamma(0.5 * (d as f64 - 1.0));
        (0..n)
            .map(|i| {
                let t = (i as f64 + 0.5) * h;
                t.cos().powi(k as i32) * t.sin().powi(d as i32 - 2) * h
            })
            .sum::<f64>()
            * area_sdm2
    }

    #[test]
    fn half_range_moments_match_quadrature_and_the_3d_values() {
        for d in [2, 3, 4] {
            for k in [0, 1, 2, 3] {
                let (a, q) = (half_range_moment(d, k), quadrature(d, k));
                assert!((a / q - 1.0).abs() < 1e-9, "d {d} k {k}: {a} vs {q}");
            }
        }
        // eq. 3.5: the hemisphere integrals of spheres (statrs Gamma: a few ulp, 1e-14)
        assert!((half_range_moment(3, 1) / PI - 1.0).abs() < 1e-14);
        assert!((half_range_moment(3, 3) / (PI / 2.0) - 1.0).abs() < 1e-14);
        // disks: int cos = 2, int cos^3 = 4/3 over (-pi/2, pi/2)
        assert!((half_range_moment(2, 1) / 2.0 - 1.0).abs() < 1e-14);
        assert!((half_range_moment(2, 3) / (4.0 / 3.0) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn speed_moments_match_the_chi_distribution_by_quadrature() {
        // <g^p>/v^p = int r^{p+d-1} e^{-r^2/2} dr / int r^{d-1} e^{-r^2/2} dr, midpoint on [0, 40]
        for d in [2u32, 3] {
            for p in [1u32, 3] {
                let n = 400_000;
                let h = 40.0 / n as f64;
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..n {
                    let r = (i as f64 + 0.5) * h;
                    let w = r.powi(d as i32 - 1) * (-0.5 * r * r).exp();
                    num += w * r.powi(p as i32);
                    den += w;
                }
                let a = gaussian_speed_moment(d, p);
                assert!((a / (num / den) - 1.0).abs() < 1e-9, "d {d} p {p}");
            }
        }
        // eq. 3.6
        let c = (2.0 / PI).sqrt();
        assert!((gaussian_speed_moment(3, 1) / (2.0 * c) - 1.0).abs() < 1e-14);
        assert!((gaussian_speed_moment(3, 3) / (8.0 * c) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn tangential_spin_components_are_two_for_spheres_and_one_for_disks() {
        assert_eq!(tangential_spin_components(Dimension::Three), 2.0);
        assert_eq!(tangential_spin_components(Dimension::Two), 1.0);
    }
}
