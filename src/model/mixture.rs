//! A binary mixture at finite concentration (derivations/mixture.md §1).

use super::{ImpurityProblem, PairCoefficients};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Two species of rough spheres at number fraction `x1 = n1/(n1 + n2)` of species 1, every pair
/// (11, 12, 22) colliding with its own coefficients (derivations/mixture.md §1).
///
/// Reduced units as for the tracer problem: `m2 = sigma2 = 1`, and `n2 = 1`, so `n1 = x1/(1 - x1)`
/// (rates and the cooling rate stay in units of n2 sigma2^2 sqrt(T2tr/m2), as in the tracer limit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MixtureProblem {
    /// The two species and the 12 and 22 pairs (the tracer problem's fields).
    pub base: ImpurityProblem,
    /// Species 1 - species 1 restitution (pair 11).
    pub pair11: PairCoefficients,
    /// Number fraction of species 1, in (0, 1).
    pub x1: f64,
}

impl MixtureProblem {
    /// Build from the tracer problem, the 11 coefficients (`None`: the 12 values) and `x1`,
    /// validated (errors name `--concentration`).
    pub fn new(base: ImpurityProblem, pair11: Option<PairCoefficients>, x1: f64) -> Result<Self> {
        if !(x1.is_finite() && x1 > 0.0 && x1 < 1.0) {
            return Err(Error::invalid(
                "concentration",
                x1,
                "(0, 1) (open interval)",
            ));
        }
        Ok(MixtureProblem {
            base,
            pair11: pair11.unwrap_or(base.pair12),
            x1,
        })
    }

    /// Number density of species 1 in units of n2: `x1/(1 - x1)`.
    #[inline]
    pub fn n1(&self) -> f64 {
        self.x1 / (1.0 - self.x1)
    }

    /// The same mixture with the species' labels swapped (x1 -> 1 - x1, 11 <-> 22), in the
    /// reduced units of the new species 2 (the old species 1).
    pub fn swapped(&self) -> Self {
        let b = &self.base;
        let (m, s) = (b.impurity.mass, b.impurity.sigma);
        let mut imp = b.host;
        imp.mass /= m;
        imp.sigma /= s;
        let mut host = b.impurity;
        host.mass = 1.0;
        host.sigma = 1.0;
        MixtureProblem {
            base: ImpurityProblem {
                host,
                impurity: imp,
                pair22: self.pair11,
                pair12: b.pair12,
                dimension: b.dimension,
            },
            pair11: b.pair22,
            x1: 1.0 - self.x1,
        }
    }
}
