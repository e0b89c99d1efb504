//! Post-collision velocities and spins of two rough spheres (derivations/production-rates.md §2).
//!
//! With `sigma_hat` the unit vector from the centre of i to the centre of j, the contact-point
//! relative velocity is (eq. 2.1)
//!
//! `w_ij = v_i - v_j - sigma_hat x (sigma_i omega_i + sigma_j omega_j)/2`,
//!
//! and the rule imposes `sigma_hat . w_ij' = -alpha sigma_hat . w_ij`,
//! `sigma_hat x w_ij' = -beta sigma_hat x w_ij` (eq. 2.2). The impulse on i (eq. 2.4) is
//!
//! `J = -m_ij (1 + alpha) (sigma_hat . w) sigma_hat - m_t (1 + beta) w_t`,
//! `m_t = m_ij / (1 + M_j/kappa_i + M_i/kappa_j)`, `M_i = m_i/(m_i + m_j)`,
//!
//! and `v_i' = v_i + J/m_i`, `v_j' = v_j - J/m_j`,
//! `omega_i' = omega_i + (sigma_i/2) sigma_hat x J / I_i`,
//! `omega_j' = omega_j + (sigma_j/2) sigma_hat x J / I_j` (eq. 2.5).

use super::lanes::{Lane, V3};
use crate::model::{PairCoefficients, Species};
use nalgebra::Vector3;

/// Three-vector used for velocities, spins and unit vectors.
pub type Vec3 = Vector3<f64>;

/// Precomputed collision rule for a pair of species (i, j) with restitution (alpha, beta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairRule {
    /// Normal restitution alpha_ij.
    pub alpha: f64,
    /// Tangential restitution beta_ij.
    pub beta: f64,
    /// Reduced mass m_ij.
    pub m_ij: f64,
    /// Tangential effective mass m_t (eq. 2.4).
    pub m_t: f64,
    half_sigma_i: f64,
    half_sigma_j: f64,
    inv_m_i: f64,
    inv_m_j: f64,
    /// (sigma_i/2)/I_i = 2/(kappa_i m_i sigma_i)
    spin_i: f64,
    /// (sigma_j/2)/I_j
    spin_j: f64,
    /// m_ij (1 + alpha)
    c_n: f64,
    /// m_t (1 + beta)
    c_t: f64,
}

/// What a collision did, for diagnostics and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionOutcome {
    /// Impulse on particle i (particle j receives `-impulse`).
    pub impulse: Vec3,
    /// Normal component of the pre-collision contact velocity, `sigma_hat . w_ij` (> 0 approaching).
    pub w_n: f64,
    /// Squared tangential contact velocity before the collision, `|w_t|^2`.
    pub w_t2: f64,
    /// Total kinetic energy change (eq. 2.7), always <= 0.
    pub delta_energy: f64,
}

impl PairRule {
    /// Rule for species `i` hitting species `j` with the pair's coefficients.
    pub fn new(si: &Species, sj: &Species, pair: &PairCoefficients) -> Self {
        let m_ij = si.mass * sj.mass / (si.mass + sj.mass);
        let big_mi = si.mass / (si.mass + sj.mass);
        let big_mj = sj.mass / (si.mass + sj.mass);
        let m_t = m_ij / (1.0 + big_mj / si.kappa + big_mi / sj.kappa);
        PairRule {
            alpha: pair.alpha,
            beta: pair.beta,
            m_ij,
            m_t,
            half_sigma_i: 0.5 * si.sigma,
            half_sigma_j: 0.5 * sj.sigma,
            inv_m_i: 1.0 / si.mass,
            inv_m_j: 1.0 / sj.mass,
            spin_i: 2.0 / (si.kappa * si.mass * si.sigma),
            spin_j: 2.0 / (sj.kappa * sj.mass * sj.sigma),
            c_n: m_ij * (1.0 + pair.alpha),
            c_t: m_t * (1.0 + pair.beta),
        }
    }

    /// Contact-point relative velocity `w_ij` (eq. 2.1).
    #[inline(always)]
    pub fn contact_velocity(
        &self,
        sigma_hat: &Vec3,
        v_i: &Vec3,
        omega_i: &Vec3,
        v_j: &Vec3,
        omega_j: &Vec3,
    ) -> Vec3 {
        let big_omega = omega_i * self.half_sigma_i + omega_j * self.half_sigma_j;
        (v_i - v_j) - sigma_hat.cross(&big_omega)
    }

    /// Apply the collision in place. `sigma_hat` is the unit vector from i to j; the caller
    /// guarantees `sigma_hat . (v_i - v_j) > 0` (approaching pair). Returns what happened.
    #[inline(always)]
    pub fn collide(
        &self,
        sigma_hat: &Vec3,
        v_i: &mut Vec3,
        omega_i: &mut Vec3,
        v_j: &mut Vec3,
        omega_j: &mut Vec3,
    ) -> CollisionOutcome {
        self.collide_scaled(sigma_hat, 1.0, v_i, omega_i, v_j, omega_j)
    }

    /// [`PairRule::collide`] with `sigma_hat = r m` given as a vector `m` and its inverse length
    /// `r = 1/|m|` (derivations/production-rates.md eq. 2.9). Every product with `m` is formed
    /// before `r` is needed, so a caller that has just started computing `r` (a square root
    /// and a division) overlaps them with the rule's arithmetic.
    #[inline(always)]
    pub fn collide_scaled(
        &self,
        m: &Vec3,
        r: f64,
        v_i: &mut Vec3,
        omega_i: &mut Vec3,
        v_j: &mut Vec3,
        omega_j: &mut Vec3,
    ) -> CollisionOutcome {
        let (mut vi, mut wi) = (V3::from(*v_i), V3::from(*omega_i));
        let (mut vj, mut wj) = (V3::from(*v_j), V3::from(*omega_j));
        let (impulse, w_n, w_t) =
            self.collide_lanes(&V3::from(*m), r, &mut vi, &mut wi, &mut vj, &mut wj);
        (*v_i, *omega_i, *v_j, *omega_j) = (vi.into(), wi.into(), vj.into(), wj.into());
        let w_t2 = w_t.norm_squared();
        CollisionOutcome {
            impulse: impulse.into(),
            w_n,
            w_t2,
            delta_energy: self.energy_change(w_n, w_t2),
        }
    }

    /// The rule of [`PairRule::collide_scaled`] (eq. 2.9) over any [`Lane`] type: `f64`, or
    /// [`crate::collision::F64x2`] for two independent collisions at once. Returns the impulse
    /// on i, `w_n` and `w_t` (callers that do not use them pay nothing for them).
    #[inline(always)]
    pub fn collide_lanes<L: Lane>(
        &self,
        m: &V3<L>,
        r: L,
        v_i: &mut V3<L>,
        omega_i: &mut V3<L>,
        v_j: &mut V3<L>,
        omega_j: &mut V3<L>,
    ) -> (V3<L>, L, V3<L>) {
        // eq. 2.9: with g = v_i - v_j, Omega = (sigma_i omega_i + sigma_j omega_j)/2,
        //   w   = g - r (m x Omega),          w_n = r (m . g),
        //   w_t = g - r (m x Omega) - r^2 (m . g) m,
        //   J   = -c_t g + c_t r (m x Omega) + (c_t - c_n) r^2 (m . g) m,
        //   sigma_hat x w = r (m x g) - r^2 m x (m x Omega).
        let s = L::splat;
        let g = *v_i - *v_j;
        let big_omega = omega_i.scale(s(self.half_sigma_i)) + omega_j.scale(s(self.half_sigma_j));
        let m_omega = m.cross(&big_omega);
        let mg = m.dot(&g);
        let m_g = m.cross(&g);
        let m_m_omega = m.cross(&m_omega);
        let r2 = r * r;
        let ct_r = s(self.c_t) * r;
        let b = s(self.c_t - self.c_n) * (r2 * mg);
        // eq. 2.4
        let impulse = m_omega.scale(ct_r) + m.scale(b) - g.scale(s(self.c_t));
        // sigma_hat x J = -m_t (1 + beta) sigma_hat x w: only the tangential impulse has a torque.
        // Proportional to c_t, so that beta = -1 leaves the spins exactly unchanged.
        let torque_dir = m_m_omega.scale(s(self.c_t) * r2) - m_g.scale(ct_r);
        *v_i = *v_i + impulse.scale(s(self.inv_m_i));
        *v_j = *v_j - impulse.scale(s(self.inv_m_j));
        *omega_i = *omega_i + torque_dir.scale(s(self.spin_i));
        *omega_j = *omega_j + torque_dir.scale(s(self.spin_j));
        let w_n = r * mg;
        let w_t = g - m_omega.scale(r) - m.scale(r2 * mg);
        (impulse, w_n, w_t)
    }

    /// Closed-form kinetic energy change of a collision (eq. 2.7):
    /// `dE = -(m_ij/2)(1 - alpha^2) w_n^2 - (m_t/2)(1 - beta^2) |w_t|^2`.
    #[inline(always)]
    pub fn energy_change(&self, w_n: f64, w_t2: f64) -> f64 {
        -0.5 * self.m_ij * (1.0 - self.alpha * self.alpha) * w_n * w_n
            - 0.5 * self.m_t * (1.0 - self.beta * self.beta) * w_t2
    }
}
