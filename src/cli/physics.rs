//! The physical flags shared by every command (`--alpha22 ... --size-ratio`).

use crate::model::ImpurityProblem;
use crate::scene::{check_key_in, PhysicsSection, Scene};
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
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: Option<f64>,
    /// Tangential restitution of both pairs, in [-1, 1] (-1 smooth, +1 perfectly rough). Default -0.5.
    #[arg(long, allow_hyphen_values = true)]
    pub beta: Option<f64>,
    /// Reduced moment of inertia of both species, in (0, 2/3] (disks: (0, 1]). Default 0.4
    /// (uniform sphere; disks 0.5, uniform disk).
    #[arg(long, allow_hyphen_values = true)]
    pub kappa: Option<f64>,
    /// Host-host normal restitution alpha22, in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub alpha22: Option<f64>,
    /// Host-host tangential restitution beta22, in [-1, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub beta22: Option<f64>,
    /// Impurity-host normal restitution alpha12, in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub alpha12: Option<f64>,
    /// Impurity-host tangential restitution beta12, in [-1, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub beta12: Option<f64>,
    /// Impurity reduced moment of inertia kappa1, in (0, 2/3] (disks: (0, 1]).
    #[arg(long, allow_hyphen_values = true)]
    pub kappa1: Option<f64>,
    /// Host reduced moment of inertia kappa2, in (0, 2/3] (disks: (0, 1]).
    #[arg(long, allow_hyphen_values = true)]
    pub kappa2: Option<f64>,
    /// Mass ratio m1/m2, > 0. Default 1.
    #[arg(long, allow_hyphen_values = true)]
    pub mass_ratio: Option<f64>,
    /// Size ratio sigma1/sigma2, > 0. Default 1.
    #[arg(long, allow_hyphen_values = true)]
    pub size_ratio: Option<f64>,
    /// 2 (hard disks: d_t = 2, d_r = 1, spin along z, kappa in (0, 1], default 1/2) or 3 (hard
    /// spheres, default). Equal density then means m1/m2 = (sigma1/sigma2)^2.
    #[arg(long, value_name = "2|3", allow_hyphen_values = true)]
    pub dimension: Option<u32>,
}

impl PhysicsArgs {
    /// Set the number flag `--{flag}` (its long name: `size-ratio`) to `v`, the value clap's
    /// parser gives for it (`f64::from_str` of the flag's text); `false` if `flag` is not one
    /// of these args' number flags. The Python module's keyword fast path (no clap parse per
    /// call); that these are exactly the clap command's `f64` flags is tested.
    pub fn set_number(&mut self, flag: &str, v: f64) -> bool {
        let slot = match flag {
            "alpha" => &mut self.alpha,
            "beta" => &mut self.beta,
            "kappa" => &mut self.kappa,
            "alpha22" => &mut self.alpha22,
            "beta22" => &mut self.beta22,
            "alpha12" => &mut self.alpha12,
            "beta12" => &mut self.beta12,
            "kappa1" => &mut self.kappa1,
            "kappa2" => &mut self.kappa2,
            "mass-ratio" => &mut self.mass_ratio,
            "size-ratio" => &mut self.size_ratio,
            _ => return false,
        };
        *slot = Some(v);
        true
    }

    /// The flags as a `[physics]` section (shorthands kept as shorthands).
    pub fn section(&self) -> PhysicsSection {
        PhysicsSection {
            alpha: self.alpha,
            beta: self.beta,
            kappa: self.kappa,
            alpha22: self.alpha22,
            beta22: self.beta22,
            alpha12: self.alpha12,
            beta12: self.beta12,
            kappa1: self.kappa1,
            kappa2: self.kappa2,
            mass_ratio: self.mass_ratio,
            size_ratio: self.size_ratio,
            dimension: self.dimension,
            ..Default::default()
        }
    }

    /// Resolve the flags over `base` (the default scene, or a scene file's parameters).
    /// Each given flag is validated on its own, so errors name the flag (`--alpha`, `--mass-ratio`).
    pub fn resolve_over(&self, base: &ImpurityProblem) -> Result<ImpurityProblem> {
        let section = self.section();
        let dim = section.dimension_over(base.dimension, "--")?;
        for (key, value) in section.entries() {
            check_key_in(dim, &format!("--{}", key.replace('_', "-")), key, value)?;
        }
        section.resolve_over(base, "--")
    }

    /// Resolve over the scene file given by `--scene`, or over the built-in default scene.
    pub fn resolve(&self) -> Result<ImpurityProblem> {
        Ok(self.scene()?.problem)
    }

    /// The scene of `--scene` (or the default scene) with the physical flags applied over it.
    /// Method commands then apply their own flags over `scene.dsmc` / `scene.md`.
    pub fn scene(&self) -> Result<Scene> {
        let mut scene = crate::scene::load(self.scene.as_deref())?;
        scene.problem = self.resolve_over(&scene.problem)?;
        Ok(scene)
    }
}

/// Flags of the binary-mixture theory (derivations/mixture.md): with `--concentration` the
/// commands solve the mixture at that number fraction instead of the tracer limit.
#[derive(Debug, Clone, Default, Args, Serialize)]
pub struct MixtureArgs {
    /// Number fraction x1 = n1/(n1 + n2) of species 1, in (0, 1): the binary mixture with 11,
    /// 12 and 22 collisions instead of the tracer limit (absent: tracer).
    #[arg(long, allow_hyphen_values = true)]
    pub concentration: Option<f64>,
    /// Species 1 - species 1 normal restitution alpha11, in [0, 1] (default: alpha12). Needs --concentration.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha11: Option<f64>,
    /// Species 1 - species 1 tangential restitution beta11, in [-1, 1] (default: beta12). Needs --concentration.
    #[arg(long, allow_hyphen_values = true)]
    pub beta11: Option<f64>,
}

impl MixtureArgs {
    /// As [`PhysicsArgs::set_number`] for `--concentration`, `--alpha11`, `--beta11`.
    pub fn set_number(&mut self, flag: &str, v: f64) -> bool {
        let slot = match flag {
            "concentration" => &mut self.concentration,
            "alpha11" => &mut self.alpha11,
            "beta11" => &mut self.beta11,
            _ => return false,
        };
        *slot = Some(v);
        true
    }

    /// Apply `--concentration`, `--alpha11`, `--beta11` over the scene's mixture keys
    /// (`physics.concentration`, ...), validated, errors naming the flags.
    pub fn apply(&self, scene: &mut Scene) -> Result<()> {
        let flags = PhysicsSection {
            concentration: self.concentration,
            alpha11: self.alpha11,
            beta11: self.beta11,
            ..Default::default()
        };
        scene.mixture = flags.mixture_over(scene.mixture, "--")?;
        Ok(())
    }

    /// The scene of `physics` (file and flags) with these flags applied, and its mixture
    /// (`None`: tracer limit).
    pub fn scene(
        &self,
        physics: &PhysicsArgs,
    ) -> Result<(Scene, Option<crate::model::MixtureProblem>)> {
        let mut scene = physics.scene()?;
        self.apply(&mut scene)?;
        let m = match scene.mixture {
            Some(k) => Some(k.problem(&scene.problem)?),
            None => None,
        };
        Ok((scene, m))
    }

    /// The 11 coefficients (each defaulting to the 12 value), validated, naming the flags.
    pub fn pair11(&self, base: &ImpurityProblem) -> Result<Option<crate::model::PairCoefficients>> {
        if self.alpha11.is_none() && self.beta11.is_none() {
            return Ok(None);
        }
        let alpha = self.alpha11.unwrap_or(base.pair12.alpha);
        let beta = self.beta11.unwrap_or(base.pair12.beta);
        crate::model::PairCoefficients::new("11", alpha, beta)
            .map(Some)
            .map_err(|e| match e {
                crate::Error::InvalidParameter {
                    name,
                    value,
                    allowed,
                } => crate::Error::InvalidParameter {
                    name: format!("--{name}"),
                    value,
                    allowed,
                },
                other => other,
            })
    }

    /// The mixture at `--concentration` over `base`, or `None` (tracer) when it is absent;
    /// `--alpha11`/`--beta11` without `--concentration` are an error.
    pub fn resolve(&self, base: &ImpurityProblem) -> Result<Option<crate::model::MixtureProblem>> {
        let pair11 = self.pair11(base)?;
        match self.concentration {
            None => {
                if pair11.is_some() {
                    return Err(crate::Error::given(
                        if self.alpha11.is_some() {
                            "--alpha11"
                        } else {
                            "--beta11"
                        },
                        "only together with --concentration (the tracer has no 11 collisions)",
                    ));
                }
                Ok(None)
            }
            Some(x1) => crate::model::MixtureProblem::new(*base, pair11, x1)
                .map(Some)
                .map_err(|_| {
                    crate::Error::invalid("--concentration", x1, "(0, 1) (open interval)")
                }),
        }
    }
}

/// The number setters are exactly clap's `f64` flags, giving what clap parses.
#[cfg(test)]
mod set_number_tests {
    use super::*;
    use clap::{CommandFactory, FromArgMatches, Parser};

    #[derive(Parser)]
    #[command(no_binary_name = true)]
    struct Both {
        #[command(flatten)]
        physics: PhysicsArgs,
        #[command(flatten)]
        mixture: MixtureArgs,
    }

    /// Every long flag of the command whose values are `f64` has a setter, and nothing else
    /// has one; each setter gives the args clap parses from `--flag=text` (a float, an
    /// integer, a negative number, an exponent).
    #[test]
    fn setters_are_clap_s_number_flags_and_agree_with_its_parse() {
        let cmd = Both::command();
        let mut numbers = 0;
        for arg in cmd.get_arguments() {
            let Some(flag) = arg.get_long() else { continue };
            let is_f64 = arg.get_value_parser().type_id() == std::any::TypeId::of::<f64>();
            let (mut p, mut m) = (PhysicsArgs::default(), MixtureArgs::default());
            let set = p.set_number(flag, 0.5) | m.set_number(flag, 0.5);
            assert_eq!(set, is_f64, "--{flag}");
            if !is_f64 {
                continue;
            }
            numbers += 1;
            for text in ["0.3", "2", "-1", "1e-3", "0.1234567890123456789"] {
                let parsed = Both::from_arg_matches(
                    &Both::command()
                        .try_get_matches_from([format!("--{flag}={text}")])
                        .unwrap(),
                )
                .unwrap();
                let (mut p, mut m) = (PhysicsArgs::default(), MixtureArgs::default());
                let v: f64 = text.parse().unwrap();
                assert!(p.set_number(flag, v) || m.set_number(flag, v));
                assert_eq!(
                    format!("{p:?}"),
                    format!("{:?}", parsed.physics),
                    "--{flag}={text}"
                );
                assert_eq!(
                    format!("{m:?}"),
                    format!("{:?}", parsed.mixture),
                    "--{flag}={text}"
                );
            }
        }
        assert_eq!(numbers, 14);
    }
}
