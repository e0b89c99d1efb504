//! Constant normal and tangential restitution coefficients of a pair of species.

use crate::error::{check_range, Result};
use serde::{Deserialize, Serialize};

/// Restitution coefficients of a pair (ij).
///
/// `alpha` in [0, 1] (1 elastic); `beta` in [-1, 1] (-1 perfectly smooth, +1 perfectly rough).
/// Some codes use `et = -beta`: convert at the boundary, never inside the model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairCoefficients {
    /// Normal restitution coefficient alpha_ij.
    pub alpha: f64,
    /// Tangential restitution coefficient beta_ij.
    pub beta: f64,
}

impl PairCoefficients {
    /// Validated constructor; `label` names the pair in error messages (e.g. `"12"`, `"22"`).
    pub fn new(label: &str, alpha: f64, beta: f64) -> Result<Self> {
        if !(0.0..=1.0).contains(&alpha) {
            check_range(&format!("alpha{label}"), alpha, 0.0, 1.0, false)?;
        }
        if !(-1.0..=1.0).contains(&beta) {
            check_range(&format!("beta{label}"), beta, -1.0, 1.0, false)?;
        }
        Ok(PairCoefficients { alpha, beta })
    }
}
