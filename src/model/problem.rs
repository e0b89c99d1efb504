//! The impurity problem: a host gas (species 2) and a tracer impurity (species 1).

use super::{PairCoefficients, Species};
use crate::error::{check_positive, Result};
use serde::{Deserialize, Serialize};

/// An impurity (species 1) in a host granular gas (species 2), tracer limit.
///
/// Reduced units: `host.mass = 1`, `host.sigma = 1`; the impurity has `mass = m1/m2`,
/// `sigma = sigma1/sigma2`. Impurity-impurity collisions are neglected and the host is
/// unaffected by the impurity (Boltzmann-Lorentz equation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpurityProblem {
    /// Host species (species 2).
    pub host: Species,
    /// Impurity species (species 1).
    pub impurity: Species,
    /// Host-host restitution (pair 22).
    pub pair22: PairCoefficients,
    /// Impurity-host restitution (pair 12).
    pub pair12: PairCoefficients,
}

impl ImpurityProblem {
    /// Build from reduced parameters, validating each one (errors name the CLI flag).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        alpha22: f64,
        beta22: f64,
        alpha12: f64,
        beta12: f64,
        kappa1: f64,
        kappa2: f64,
        mass_ratio: f64,
        size_ratio: f64,
    ) -> Result<Self> {
        let mass_ratio = check_positive("mass-ratio", mass_ratio)?;
        let size_ratio = check_positive("size-ratio", size_ratio)?;
        Ok(ImpurityProblem {
            host: Species::new("2", 1.0, 1.0, kappa2)?,
            impurity: Species::new("1", mass_ratio, size_ratio, kappa1)?,
            pair22: PairCoefficients::new("22", alpha22, beta22)?,
            pair12: PairCoefficients::new("12", alpha12, beta12)?,
        })
    }

    /// The seed paper's scene, the default of every command: alpha = 0.9, beta = -0.5, kappa = 2/5,
    /// equal masses and sizes.
    pub fn paper_scene() -> Self {
        Self::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).expect("default scene is valid")
    }

    /// m1/m2.
    #[inline]
    pub fn mass_ratio(&self) -> f64 {
        self.impurity.mass / self.host.mass
    }

    /// sigma1/sigma2.
    #[inline]
    pub fn size_ratio(&self) -> f64 {
        self.impurity.sigma / self.host.sigma
    }
}

impl Default for ImpurityProblem {
    fn default() -> Self {
        Self::paper_scene()
    }
}
