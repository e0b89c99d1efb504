//! Energy production rates xi_ij^tr, xi_ij^rot of a pair (i, j) in the multi-temperature
//! Maxwellian approximation (derivations/production-rates.md §3, eqs. 3.10-3.13).
//!
//! Both rates are written as a speed factor times a linear form in the four partial
//! temperatures `T = (T_i^tr, T_j^tr, T_i^rot, T_j^rot)`:
//!
//! `xi_ij^tr  T_i^tr  = K_ij v_ij  (c . T)`   (eq. 3.12)
//! `xi_ij^rot T_i^rot = K_ij v_ij  (d . T)`   (eq. 3.13)
//!
//! with `K_ij = (4 sqrt(2 pi)/3) n_j sigma_ij^2 M_j`, `v_ij = sqrt(T_i^tr/m_i + T_j^tr/m_j)`,
//! `eta_ij = (1 + beta_ij)/(1 + M_j/kappa_i + M_i/kappa_j)` and
//!
//! `c = (2(1+alpha+eta) - ((1+alpha)^2+eta^2) M_j, -((1+alpha)^2+eta^2) M_i, -eta^2 M_j/kappa_i, -eta^2 M_i/kappa_j)`
//! `d = (1/kappa_i) (-eta^2 M_j, -eta^2 M_i, 2 eta - eta^2 M_j/kappa_i, -eta^2 M_i/kappa_j)`.
//!
//! The same forms feed the polynomial algebra that derives the impurity quartic
//! ([`crate::theory::quartic`]), so a change of model here re-derives it.
//!
//! In any dimension (disks: d_t = 2, d_r = 1) the forms are assembled by [`PairRates::derived`]
//! from the collision moments the code evaluates ([`crate::theory::moments`], eqs. 3.17-3.24);
//! [`PairRates::in_dimension`] uses the closed 3D forms above for spheres (the derived ones
//! reproduce them to rounding, tested) and the derived forms for disks.

use super::moments::CollisionMoments;
use crate::model::{Dimension, PairCoefficients, Species};
use std::f64::consts::PI;

/// Partial temperatures of one species.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Temperatures {
    /// Translational temperature T^tr = m <v^2>/d_t (d_t = 3 for spheres, 2 for disks).
    pub tr: f64,
    /// Rotational temperature T^rot = I <omega^2>/d_r (d_r = 3 for spheres, 1 for disks).
    pub rot: f64,
}

/// Index of each temperature in a [`LinearForm`].
pub mod slot {
    /// T_i^tr
    pub const I_TR: usize = 0;
    /// T_j^tr
    pub const J_TR: usize = 1;
    /// T_i^rot
    pub const I_ROT: usize = 2;
    /// T_j^rot
    pub const J_ROT: usize = 3;
}

/// Coefficients of a linear form in `(T_i^tr, T_j^tr, T_i^rot, T_j^rot)`.
pub type LinearForm = [f64; 4];

/// The production-rate forms of a pair (i, j), eqs. 3.12-3.13.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairRates {
    /// K_ij = (4 sqrt(2 pi)/3) n_j sigma_ij^2 M_j.
    pub k: f64,
    /// 1/m_i (speed factor v_ij^2 = T_i^tr/m_i + T_j^tr/m_j).
    pub inv_m_i: f64,
    /// 1/m_j.
    pub inv_m_j: f64,
    /// eta_ij (eq. 3.4).
    pub eta: f64,
    /// Translational form c (eq. 3.12).
    pub tr: LinearForm,
    /// Rotational form d (eq. 3.13), already divided by kappa_i.
    pub rot: LinearForm,
}

/// Production rates of species i due to collisions with species j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// xi_ij^tr = -(1/T_i^tr)(dT_i^tr/dt)_coll.
    pub tr: f64,
    /// xi_ij^rot = -(1/T_i^rot)(dT_i^rot/dt)_coll.
    pub rot: f64,
}

impl PairRates {
    /// Forms for species i colliding with species j at number density `n_j` (eqs. 3.4, 3.12, 3.13).
    pub fn new(si: &Species, sj: &Species, pair: &PairCoefficients, n_j: f64) -> Self {
        let (alpha, beta) = (pair.alpha, pair.beta);
        let msum = si.mass + sj.mass;
        let (big_mi, big_mj) = (si.mass / msum, sj.mass / msum);
        let sigma_ij = 0.5 * (si.sigma + sj.sigma);
        let k = 4.0 * (2.0 * PI).sqrt() / 3.0 * n_j * sigma_ij * sigma_ij * big_mj;
        let eta = (1.0 + beta) / (1.0 + big_mj / si.kappa + big_mi / sj.kappa);
        let e2 = eta * eta;
        let a1 = 1.0 + alpha;
        let q = a1 * a1 + e2;
        let tr = [
            2.0 * (a1 + eta) - q * big_mj,
            -q * big_mi,
            -e2 * big_mj / si.kappa,
            -e2 * big_mi / sj.kappa,
        ];
        let ki = 1.0 / si.kappa;
        let rot = [
            -e2 * big_mj * ki,
            -e2 * big_mi * ki,
            (2.0 * eta - e2 * big_mj / si.kappa) * ki,
            -e2 * big_mi / sj.kappa * ki,
        ];
        PairRates {
            k,
            inv_m_i: 1.0 / si.mass,
            inv_m_j: 1.0 / sj.mass,
            eta,
            tr,
            rot,
        }
    }

    /// The forms in the problem's dimension: the closed 3D forms (eqs. 3.12-3.13) for spheres,
    /// the derived forms (eqs. 3.23-3.24) for disks.
    #[inline(always)]
    pub fn in_dimension(
        dim: Dimension,
        si: &Species,
        sj: &Species,
        pair: &PairCoefficients,
        n_j: f64,
    ) -> Self {
        match dim {
            Dimension::Three => Self::new(si, sj, pair, n_j),
            Dimension::Two => Self::derived(&CollisionMoments::of(dim), si, sj, pair, n_j),
        }
    }

    /// The forms derived from the collision rule's mean energy changes for general dimension
    /// (eqs. 3.23-3.24): with the moments `p_n` (normal), `p_t` (tangential), `p_0` (flux) and
    /// n_perp spin components, `r = p_t/p_n`, `r_0 = n_perp p_0/p_n`,
    ///
    /// `K = (p_n/d_t) n_j sigma_ij^{d_t-1} M_j`,
    /// `c = (2(1+alpha + eta r) - q_r M_j, -q_r M_i, -eta^2 r_0 M_j/kappa_i, -eta^2 r_0 M_i/kappa_j)`,
    /// `d = (d_t/(d_r kappa_i)) (-eta^2 r M_j, -eta^2 r M_i, 2 eta r_0 - eta^2 r_0 M_j/kappa_i, -eta^2 r_0 M_i/kappa_j)`,
    ///
    /// `q_r = (1+alpha)^2 + eta^2 r`.
    pub fn derived(
        m: &CollisionMoments,
        si: &Species,
        sj: &Species,
        pair: &PairCoefficients,
        n_j: f64,
    ) -> Self {
        let (alpha, beta) = (pair.alpha, pair.beta);
        let msum = si.mass + sj.mass;
        let (big_mi, big_mj) = (si.mass / msum, sj.mass / msum);
        let sigma_ij = 0.5 * (si.sigma + sj.sigma);
        let (d_t, d_r) = (f64::from(m.d_t), f64::from(m.d_r));
        let k = m.normal / d_t * n_j * sigma_ij.powi(m.d_t as i32 - 1) * big_mj;
        let r = m.tangential / m.normal;
        let r0 = m.n_perp * m.flux / m.normal;
        let eta = (1.0 + beta) / (1.0 + big_mj / si.kappa + big_mi / sj.kappa);
        let e2 = eta * eta;
        let a1 = 1.0 + alpha;
        let q = a1 * a1 + e2 * r;
        let tr = [
            2.0 * (a1 + eta * r) - q * big_mj,
            -q * big_mi,
            -e2 * r0 * big_mj / si.kappa,
            -e2 * r0 * big_mi / sj.kappa,
        ];
        let ki = d_t / (d_r * si.kappa);
        let rot = [
            -e2 * r * big_mj * ki,
            -e2 * r * big_mi * ki,
            (2.0 * eta * r0 - e2 * r0 * big_mj / si.kappa) * ki,
            -e2 * r0 * big_mi / sj.kappa * ki,
        ];
        PairRates {
            k,
            inv_m_i: 1.0 / si.mass,
            inv_m_j: 1.0 / sj.mass,
            eta,
            tr,
            rot,
        }
    }

    /// Speed factor `v_ij = sqrt(T_i^tr/m_i + T_j^tr/m_j)` (eq. 3.9).
    #[inline]
    pub fn speed(&self, ti: Temperatures, tj: Temperatures) -> f64 {
        (ti.tr * self.inv_m_i + tj.tr * self.inv_m_j).sqrt()
    }

    /// `K_ij v_ij (c . T)` and `K_ij v_ij (d . T)`: the rates times T_i^tr and T_i^rot.
    #[inline]
    pub fn weighted(&self, ti: Temperatures, tj: Temperatures) -> (f64, f64) {
        let t = [ti.tr, tj.tr, ti.rot, tj.rot];
        let kv = self.k * self.speed(ti, tj);
        (kv * dot(&self.tr, &t), kv * dot(&self.rot, &t))
    }

    /// xi_ij^tr and xi_ij^rot (eqs. 3.10, 3.11). `ti.rot` must be > 0 for the rotational rate
    /// to be finite; with `ti.rot == 0` the rotational rate is reported as `f64::INFINITY` sign-aware.
    #[inline]
    pub fn rates(&self, ti: Temperatures, tj: Temperatures) -> Rates {
        let (wt, wr) = self.weighted(ti, tj);
        Rates {
            tr: wt / ti.tr,
            rot: wr / ti.rot,
        }
    }
}

#[inline]
fn dot(a: &LinearForm, b: &LinearForm) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// Host-host collision frequency per particle, `nu = 4 sqrt(pi) n sigma^2 sqrt(T^tr/m)`
/// (eq. 3.14): the clock "collisions per particle" advances at this rate.
#[inline]
pub fn collision_frequency(n: f64, sigma: f64, t_tr: f64, mass: f64) -> f64 {
    4.0 * PI.sqrt() * n * sigma * sigma * (t_tr / mass).sqrt()
}

/// Host-host collision frequency per particle in the problem's dimension: eq. 3.14 for spheres,
/// `nu = p_0 sqrt(2) n sigma^{d_t-1} sqrt(T^tr/m)` in general (eq. 3.25; disks `2 sqrt(pi) n sigma sqrt(T/m)`).
pub fn collision_frequency_in(dim: Dimension, n: f64, sigma: f64, t_tr: f64, mass: f64) -> f64 {
    match dim {
        Dimension::Three => collision_frequency(n, sigma, t_tr, mass),
        Dimension::Two => {
            let m = CollisionMoments::of(dim);
            m.flux * n * sigma.powi(m.d_t as i32 - 1) * (2.0 * t_tr / mass).sqrt()
        }
    }
}

/// Impurity-host collision frequency per impurity particle in the problem's dimension: eq. 3.15
/// for spheres, `nu_12 = p_0 n_2 sigma_12^{d_t-1} sqrt(T_1^tr/m_1 + T_2^tr/m_2)` in general
/// (eq. 3.25 with the pair's relative-velocity variance; disks `sqrt(2 pi) n2 sigma12 sqrt(...)`).
pub fn collision_frequency_12_in(
    dim: Dimension,
    n2: f64,
    sigma12: f64,
    t1_tr: f64,
    m1: f64,
    t2_tr: f64,
    m2: f64,
) -> f64 {
    match dim {
        Dimension::Three => collision_frequency_12(n2, sigma12, t1_tr, m1, t2_tr, m2),
        Dimension::Two => {
            let m = CollisionMoments::of(dim);
            m.flux * n2 * sigma12.powi(m.d_t as i32 - 1) * (t1_tr / m1 + t2_tr / m2).sqrt()
        }
    }
}

/// Impurity-host collision frequency per impurity particle (eq. 3.15):
/// `nu_12 = 2 sqrt(2 pi) n_2 sigma_12^2 sqrt(T_1^tr/m_1 + T_2^tr/m_2)`.
#[inline]
pub fn collision_frequency_12(
    n2: f64,
    sigma12: f64,
    t1_tr: f64,
    m1: f64,
    t2_tr: f64,
    m2: f64,
) -> f64 {
    2.0 * (2.0 * PI).sqrt() * n2 * sigma12 * sigma12 * (t1_tr / m1 + t2_tr / m2).sqrt()
}
