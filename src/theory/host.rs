//! Homogeneous cooling state of the host (derivations/production-rates.md §4, eqs. 4.1-4.4).
//!
//! In the HCS `xi_22^tr = xi_22^rot = zeta`. With `T2tr = 1`, `theta = T2rot/T2tr`, the balance
//! `xi^tr = xi^rot` is the quadratic (eq. 4.2), derived from the rate forms by
//! [`crate::theory::poly`]; it has exactly one positive root when `beta22 > -1` (eq. 4.3).

use crate::model::ImpurityProblem;
use crate::theory::poly::Poly;
use crate::theory::rates::{slot, PairRates, Temperatures};
use serde::Serialize;

/// The host's HCS, or why it has none.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum HostState {
    /// A proper HCS with finite theta.
    Hcs(HostHcs),
    /// `beta22 = -1`: spin decoupled from translation. If `alpha22 < 1` the translational
    /// temperature decays while the rotational one is frozen, so theta grows without bound;
    /// if `alpha22 = 1` nothing cools and theta keeps its initial value.
    RotationDecoupled {
        /// Cooling rate of the translational temperature (0 when alpha22 = 1).
        zeta: f64,
    },
}

/// The host's HCS values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HostHcs {
    /// theta = T2rot/T2tr.
    pub theta: f64,
    /// Cooling rate zeta in units of n2 sigma2^2 sqrt(T2tr/m2).
    pub zeta: f64,
    /// Relaxation rate of ln theta towards its HCS value (eq. 4.4), > 0: always stable.
    pub relaxation: f64,
}

impl HostState {
    /// Cooling rate (of T2tr).
    pub fn zeta(&self) -> f64 {
        match self {
            HostState::Hcs(h) => h.zeta,
            HostState::RotationDecoupled { zeta } => *zeta,
        }
    }
    /// theta if finite.
    pub fn theta(&self) -> Option<f64> {
        match self {
            HostState::Hcs(h) => Some(h.theta),
            HostState::RotationDecoupled { .. } => None,
        }
    }
}

/// Rate forms of the host-host pair at `n2 = 1`.
pub fn host_rates(p: &ImpurityProblem) -> PairRates {
    PairRates::in_dimension(p.dimension, &p.host, &p.host, &p.pair22, 1.0)
}

/// The balance polynomial `theta (c . T) - (d . T)` in theta, with `T2tr = 1`, `T2rot = theta` (eq. 4.2).
pub fn host_balance(r: &PairRates) -> Poly {
    // T as polynomials in theta: (1, 1, theta, theta).
    let t = [
        Poly::constant(1.0),
        Poly::constant(1.0),
        Poly::x(),
        Poly::x(),
    ];
    let form = |c: &[f64; 4]| {
        let mut s = Poly::zero();
        for k in 0..4 {
            s = s + t[k] * c[k];
        }
        s
    };
    form(&r.tr) * Poly::x() - form(&r.rot)
}

/// Solve the host's HCS (eqs. 4.2-4.4).
pub fn host_hcs(p: &ImpurityProblem) -> HostState {
    let r = host_rates(p);
    let one = Temperatures { tr: 1.0, rot: 1.0 };
    if r.eta == 0.0 {
        let zeta = r.rates(one, one).tr;
        return HostState::RotationDecoupled { zeta };
    }
    let q = host_balance(&r);
    let (a, b, c) = (q.coeff(2), q.coeff(1), q.coeff(0));
    // a < 0, c > 0 (product of roots -c/a > 0? no: c/a < 0), so exactly one positive root.
    // Stable quadratic formula (no cancellation): theta = 2c / (-b + sign... )
    let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let theta = if b >= 0.0 {
        -(b + disc) / (2.0 * a)
    } else {
        2.0 * c / (disc - b)
    };
    let t = Temperatures {
        tr: 1.0,
        rot: theta,
    };
    let rates = r.rates(t, t);
    // d ln theta / dt = xi^tr - xi^rot; derivative w.r.t. ln theta (eq. 4.4).
    let kv = r.k * r.speed(t, t);
    let dtr = kv * (r.tr[slot::I_ROT] + r.tr[slot::J_ROT]) * theta;
    let drot = kv * (-(r.rot[slot::I_TR] + r.rot[slot::J_TR]) / theta);
    let relaxation = -(dtr - drot);
    HostState::Hcs(HostHcs {
        theta,
        zeta: 0.5 * (rates.tr + rates.rot),
        relaxation,
    })
}
