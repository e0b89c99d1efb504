//! A species of rough hard spheres (mass, diameter, reduced moment of inertia).

use super::Dimension;
use crate::error::{check_positive, Error, Result};
use serde::{Deserialize, Serialize};

/// A species of inelastic rough hard spheres or disks.
///
/// `kappa = 4 I / (m sigma^2)`, in `(0, 2/3]` for spheres (2/5 for a uniform sphere, 2/3 for a
/// hollow shell) and in `(0, 1]` for disks (1/2 uniform disk, 1 ring); see [`Dimension`].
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
    /// Validated constructor for spheres; `label` names the species in error messages (e.g.
    /// `"1"`, `"2"`).
    pub fn new(label: &str, mass: f64, sigma: f64, kappa: f64) -> Result<Self> {
        Self::new_in(Dimension::Three, label, mass, sigma, kappa)
    }

    /// Validated constructor in dimension `dim` (kappa's range follows it).
    pub fn new_in(dim: Dimension, label: &str, mass: f64, sigma: f64, kappa: f64) -> Result<Self> {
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
            kappa: check_kappa(dim, label, kappa)?,
        })
    }

    /// Moment of inertia I = kappa m sigma^2 / 4.
    #[inline]
    pub fn inertia(&self) -> f64 {
        0.25 * self.kappa * self.mass * self.sigma * self.sigma
    }
}

/// kappa in (0, kappa_max] of the dimension (2/3 spheres, 1 disks); values within 1e-9
/// relative above the maximum (a rounded 2/3) are taken as the maximum. The error names the
/// dimension too: kappa 0.8 is a valid disk but not a valid sphere.
fn check_kappa(dim: Dimension, label: &str, kappa: f64) -> Result<f64> {
    let max = dim.kappa_max();
    if kappa.is_finite() && kappa > 0.0 && kappa <= max * (1.0 + 1e-9) {
        Ok(kappa.min(max))
    } else {
        Err(Error::invalid(
            format!("kappa{label}"),
            kappa,
            kappa_allowed(dim),
        ))
    }
}

/// The allowed range of kappa in `dim`, naming the dimension (shared by every kappa check).
pub fn kappa_allowed(dim: Dimension) -> String {
    match dim {
        Dimension::Three => "(0, 2/3] for spheres (dimension 3; disks, dimension 2: (0, 1])".into(),
        Dimension::Two => "(0, 1] for disks (dimension 2)".into(),
    }
}
