//! The physical flags shared by every command (`--alpha22 ... --size-ratio`).

use crate::model::ImpurityProblem;
use crate::Result;
use clap::Args;
use serde::Serialize;

/// Physical parameters of the impurity problem. Precedence: built-in default scene, then the
/// shorthands `--alpha`, `--beta`, `--kappa` (both pairs / both species), then the specific flags.
#[derive(Debug, Clone, Default, Args, Serialize)]
pub struct PhysicsArgs {
    /// Scene file (TOML) with physical parameters and method settings; flags override it.
    #[arg(long, value_name = "FILE.toml")]
    pub scene: Option<std::path::PathBuf>,
    /// Normal restitution of both pairs (22 and 12), in [0, 1]. Default 0.9.
    #[arg(long, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// Tangential restitution of both pairs, in [-1, 1] (-1 smooth, +1 perfectly rough). Default -0.5.
    #[arg(long, allow_negative_numbers = true)]
    pub beta: Option<f64>,
    /// Reduced moment of inertia of both species, in (0, 2/3]. Default 0.4 (uniform sphere).
    #[arg(long, allow_negative_numbers = true)]
    pub kappa: Option<f64>,
    /// Host-host normal restitution alpha22, in [0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub alpha22: Option<f64>,
    /// Host-host tangential restitution beta22, in [-1, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub beta22: Option<f64>,
    /// Impurity-host normal restitution alpha12, in [0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub alpha12: Option<f64>,
    /// Impurity-host tangential restitution beta12, in [-1, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub beta12: Option<f64>,
    /// Impurity reduced moment of inertia kappa1, in (0, 2/3].
    #[arg(long, allow_negative_numbers = true)]
    pub kappa1: Option<f64>,
    /// Host reduced moment of inertia kappa2, in (0, 2/3].
    #[arg(long, allow_negative_numbers = true)]
    pub kappa2: Option<f64>,
    /// Mass ratio m1/m2, > 0. Default 1.
    #[arg(long, allow_negative_numbers = true)]
    pub mass_ratio: Option<f64>,
    /// Size ratio sigma1/sigma2, > 0. Default 1.
    #[arg(long, allow_negative_numbers = true)]
    pub size_ratio: Option<f64>,
}

impl PhysicsArgs {
    /// Resolve the flags over `base` (the default scene, or a scene file's parameters).
    pub fn resolve_over(&self, base: &ImpurityProblem) -> Result<ImpurityProblem> {
        let pick = |specific: Option<f64>, shorthand: Option<f64>, default: f64| {
            specific.or(shorthand).unwrap_or(default)
        };
        ImpurityProblem::new(
            pick(self.alpha22, self.alpha, base.pair22.alpha),
            pick(self.beta22, self.beta, base.pair22.beta),
            pick(self.alpha12, self.alpha, base.pair12.alpha),
            pick(self.beta12, self.beta, base.pair12.beta),
            pick(self.kappa1, self.kappa, base.impurity.kappa),
            pick(self.kappa2, self.kappa, base.host.kappa),
            pick(self.mass_ratio, None, base.mass_ratio()),
            pick(self.size_ratio, None, base.size_ratio()),
        )
    }

    /// Resolve over the scene file given by `--scene`, or over the built-in default scene.
    pub fn resolve(&self) -> Result<ImpurityProblem> {
        let scene = crate::scene::load(self.scene.as_deref())?;
        self.resolve_over(&scene.problem)
    }
}
