//! The impurity problem: a host gas (species 2) and a tracer impurity (species 1).

use super::{Dimension, PairCoefficients, Species};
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
    /// Disks or spheres (default spheres); serialised as 2 or 3.
    #[serde(default)]
    pub dimension: Dimension,
}

/// The reduced parameters of an [`ImpurityProblem`] by name, defaulting to the seed paper's
/// scene (alpha = 0.9, beta = -0.5, kappa = 2/5, equal masses and sizes): set the ones that
/// differ and [`build`](ImpurityParams::build) it, which validates each one.
///
/// ```
/// use roughgas::model::ImpurityParams;
/// // fig2a's point at sigma1/sigma2 = 1/2: an equal-density impurity, m1/m2 = (sigma1/sigma2)^3
/// let p = ImpurityParams { size_ratio: 0.5, mass_ratio: 0.125, ..ImpurityParams::default() }
///     .build()?;
/// assert_eq!((p.size_ratio(), p.mass_ratio()), (0.5, 0.125));
/// assert_eq!(p.pair12.alpha, 0.9);
/// // a value out of range is refused, naming it
/// let bad = ImpurityParams { beta12: 1.5, ..ImpurityParams::default() }.build();
/// assert!(bad.unwrap_err().to_string().contains("beta12"));
/// # Ok::<(), roughgas::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpurityParams {
    /// Host-host normal restitution alpha22, in [0, 1].
    pub alpha22: f64,
    /// Host-host tangential restitution beta22, in [-1, 1].
    pub beta22: f64,
    /// Impurity-host normal restitution alpha12, in [0, 1].
    pub alpha12: f64,
    /// Impurity-host tangential restitution beta12, in [-1, 1].
    pub beta12: f64,
    /// Impurity's reduced moment of inertia kappa1, in (0, 2/3].
    pub kappa1: f64,
    /// Host's reduced moment of inertia kappa2, in (0, 2/3].
    pub kappa2: f64,
    /// m1/m2 (> 0).
    pub mass_ratio: f64,
    /// sigma1/sigma2 (> 0).
    pub size_ratio: f64,
    /// Disks (2) or spheres (3, default); kappa's range follows it.
    #[serde(default)]
    pub dimension: Dimension,
}

impl Default for ImpurityParams {
    fn default() -> Self {
        ImpurityParams {
            alpha22: 0.9,
            beta22: -0.5,
            alpha12: 0.9,
            beta12: -0.5,
            kappa1: 0.4,
            kappa2: 0.4,
            mass_ratio: 1.0,
            size_ratio: 1.0,
            dimension: Dimension::Three,
        }
    }
}

impl ImpurityParams {
    /// These parameters in dimension `dim`.
    pub fn with_dimension(mut self, dim: Dimension) -> Self {
        self.dimension = dim;
        self
    }

    /// The seed paper's scene for disks or spheres: kappa = 1/2 (uniform disk) or 2/5.
    pub fn paper_scene_in(dim: Dimension) -> Self {
        ImpurityParams {
            kappa1: dim.kappa_default(),
            kappa2: dim.kappa_default(),
            dimension: dim,
            ..Self::default()
        }
    }

    /// The validated problem (errors name the parameter as the CLI flag does).
    pub fn build(&self) -> Result<ImpurityProblem> {
        let mass_ratio = check_positive("mass-ratio", self.mass_ratio)?;
        let size_ratio = check_positive("size-ratio", self.size_ratio)?;
        let d = self.dimension;
        Ok(ImpurityProblem {
            host: Species::new_in(d, "2", 1.0, 1.0, self.kappa2)?,
            impurity: Species::new_in(d, "1", mass_ratio, size_ratio, self.kappa1)?,
            pair22: PairCoefficients::new("22", self.alpha22, self.beta22)?,
            pair12: PairCoefficients::new("12", self.alpha12, self.beta12)?,
            dimension: d,
        })
    }
}

impl ImpurityProblem {
    /// Build from reduced parameters, validating each one (errors name the CLI flag). The
    /// positional form of [`ImpurityParams::build`], kept for its many call sites; new code
    /// names the parameters with [`ImpurityParams`].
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
        ImpurityParams {
            alpha22,
            beta22,
            alpha12,
            beta12,
            kappa1,
            kappa2,
            mass_ratio,
            size_ratio,
            dimension: Dimension::Three,
        }
        .build()
    }

    /// The same problem in dimension `dim`, revalidated (kappa's range follows the dimension).
    pub fn in_dimension(&self, dim: Dimension) -> Result<Self> {
        self.params().with_dimension(dim).build()
    }

    /// The named parameters of this problem (the inverse of [`ImpurityParams::build`]).
    pub fn params(&self) -> ImpurityParams {
        ImpurityParams {
            alpha22: self.pair22.alpha,
            beta22: self.pair22.beta,
            alpha12: self.pair12.alpha,
            beta12: self.pair12.beta,
            kappa1: self.impurity.kappa,
            kappa2: self.host.kappa,
            mass_ratio: self.mass_ratio(),
            size_ratio: self.size_ratio(),
            dimension: self.dimension,
        }
    }

    /// The seed paper's scene, the default of every command: alpha = 0.9, beta = -0.5, kappa = 2/5,
    /// equal masses and sizes.
    pub fn paper_scene() -> Self {
        ImpurityParams::default()
            .build()
            .expect("default scene is valid")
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

    /// Whether a simulation of tracers in this host can run: `Err` naming `beta22` for a
    /// smooth host (beta22 = -1) with rough tracers (beta12 > -1). A smooth host's spins keep
    /// their energy while its translation cools, so theta = T2rot/T2tr grows without bound
    /// (impurity-hcs.md: no HCS), a rough tracer takes ever more energy from those spins, and
    /// in the HCS's rescaled units its collisions per host collision grow without bound: a
    /// run's cost has no bound (DSMC at its defaults ran over ten minutes; MD at 1000 hosts
    /// took 77 s to 400 collisions per particle, theta 3.6e9). Hosts alone, smooth tracers
    /// (beta12 = -1) and a back-reacting mixture are not refused.
    pub fn check_tracers_have_a_host_hcs(&self) -> Result<()> {
        if self.pair22.beta == -1.0 && self.pair12.beta > -1.0 {
            return Err(crate::Error::invalid(
                "beta22",
                self.pair22.beta,
                format!(
                    "> -1 for a run with rough tracers (beta12 = {} > -1): a smooth host's spins \
                     keep their energy while its translation cools, so theta and the tracers it \
                     heats grow without bound (no HCS) and so does the run's work; use \
                     --beta12 -1, --impurities 0 or a mixture (--concentration)",
                    self.pair12.beta
                ),
            ));
        }
        Ok(())
    }
}

impl Default for ImpurityProblem {
    fn default() -> Self {
        Self::paper_scene()
    }
}
