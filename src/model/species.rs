//! A species of rough hard spheres (mass, diameter, reduced moment of inertia).

use crate::error::{check_positive, Error, Result};
use serde::{Deserialize, Serialize};

/// A species of inelastic rough hard spheres.
///
/// `kappa = 4 I / (m sigma^2)`, in `(0, 2/3]` (2/5 for a uniform sphere, 2/3 for a hollow shell).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Species {
    /// Mass m_i (> 0).
    pub mass: f64,
    /// Diameter sigma_i (> 0).
    pub sigma: f64,
    /// Reduced moment of inertia kappa_i in (0, 2/3].
    pub kappa: f64,
}

impl Species {
    /// Validated constructor; `label` names the species in error messages (e.g. `"1"`, `"2"`).
    pub fn new(label: &str, mass: f64, sigma: f64, kappa: f64) -> Result<Self> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !ok(mass) {
            check_positive(&format!("mass{label}"), mass)?;
        }
        if !ok(sigma) {
            check_positive(&format!("sigma{label}"), sigma)?;
        }
        Ok(Species {
            mass,
            sigma,
            kappa: check_kappa(label, kappa)?,
        })
    }

    /// Moment of inertia I = kappa m sigma^2 / 4.
    #[inline]
    pub fn inertia(&self) -> f64 {
        0.25 * self.kappa * self.mass * self.sigma * self.sigma
    }
}

/// kappa in (0, 2/3]; values within 1e-9 relative above 2/3 (a rounded 2/3) are taken as 2/3.
fn check_kappa(label: &str, kappa: f64) -> Result<f64> {
    const MAX: f64 = 2.0 / 3.0;
    if kappa.is_finite() && kappa > 0.0 && kappa <= MAX * (1.0 + 1e-9) {
        Ok(kappa.min(MAX))
    } else {
        Err(Error::invalid(format!("kappa{label}"), kappa, "(0, 2/3]"))
    }
}
