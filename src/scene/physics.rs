//! The `[physics]` section of a scene file: the eight reduced parameters of the impurity
//! problem, plus the shorthands `alpha`, `beta`, `kappa` that set both pairs / both species,
//! plus the binary-mixture keys `concentration`, `alpha11`, `beta11` (derivations/mixture.md).

use crate::error::{check_positive, check_range};
use crate::model::{kappa_allowed, Dimension, ImpurityProblem, MixtureProblem, PairCoefficients};
use crate::{Error, Result};

/// The mixture keys of a resolved scene: species 1 at number fraction `concentration`, with its
/// 11 coefficients (`None`: the 12 values, resolved when the problem is known).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SceneMixture {
    /// x1 in (0, 1).
    pub concentration: f64,
    /// alpha11, if given.
    pub alpha11: Option<f64>,
    /// beta11, if given.
    pub beta11: Option<f64>,
}

impl SceneMixture {
    /// The mixture problem over `p` (the 11 coefficients default to `p`'s 12 ones); the values
    /// were validated when the keys were read.
    pub fn problem(&self, p: &ImpurityProblem) -> Result<MixtureProblem> {
        let pair11 = PairCoefficients::new(
            "11",
            self.alpha11.unwrap_or(p.pair12.alpha),
            self.beta11.unwrap_or(p.pair12.beta),
        )?;
        MixtureProblem::new(*p, Some(pair11), self.concentration)
    }
}
use serde::{Deserialize, Serialize};

/// `[physics]`: every key optional; missing keys keep the base scene's value. A specific key
/// (`alpha12`) wins over its shorthand (`alpha`), exactly like the CLI flags.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhysicsSection {
    /// Shorthand: normal restitution of both pairs, [0, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Shorthand: tangential restitution of both pairs, [-1, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// Shorthand: reduced moment of inertia of both species, (0, 2/3].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa: Option<f64>,
    /// Host-host normal restitution, [0, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha22: Option<f64>,
    /// Host-host tangential restitution, [-1, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta22: Option<f64>,
    /// Impurity-host normal restitution, [0, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha12: Option<f64>,
    /// Impurity-host tangential restitution, [-1, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta12: Option<f64>,
    /// Impurity reduced moment of inertia, (0, 2/3].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa1: Option<f64>,
    /// Host reduced moment of inertia, (0, 2/3].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa2: Option<f64>,
    /// m1/m2 > 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// sigma1/sigma2 > 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub size_ratio: Option<f64>,
    /// Number fraction x1 = n1/(n1 + n2) of species 1, in (0, 1): the binary mixture
    /// (absent: the tracer limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub concentration: Option<f64>,
    /// Species 1 - species 1 normal restitution, [0, 1] (default: alpha12); needs `concentration`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha11: Option<f64>,
    /// Species 1 - species 1 tangential restitution, [-1, 1] (default: beta12); needs `concentration`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta11: Option<f64>,
    /// 2 (hard disks) or 3 (hard spheres, default). When it changes the dimension of the base
    /// scene, a kappa still at the base's default moves to the new dimension's default (2/5 ->
    /// 1/2 for disks), unless `kappa`/`kappa1`/`kappa2` is set (derivations/production-rates.md §2.10).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dimension: Option<u32>,
}

/// The allowed range of a physics key, as `(lo, hi, open_lo)`; `None` for "finite and > 0".
fn range_of(key: &str) -> Option<(f64, f64, bool)> {
    match key {
        "alpha" | "alpha22" | "alpha12" | "alpha11" => Some((0.0, 1.0, false)),
        "beta" | "beta22" | "beta12" | "beta11" => Some((-1.0, 1.0, false)),
        "kappa" | "kappa1" | "kappa2" => Some((0.0, 2.0 / 3.0, true)),
        _ => None,
    }
}

/// Validate one physics value of a sphere scene; `name` is how the user sees the key
/// (`physics.alpha12`, `--alpha12`), `key` its bare name (`alpha12`, `mass_ratio`).
pub fn check_key(name: &str, key: &str, value: f64) -> Result<f64> {
    check_key_in(Dimension::Three, name, key, value)
}

/// [`check_key`] in dimension `dim` (kappa's range follows the dimension and its error names it).
pub fn check_key_in(dim: Dimension, name: &str, key: &str, value: f64) -> Result<f64> {
    match range_of(key) {
        // kappa: allow the maximum written with a rounding error, as `Species::new` does.
        Some((lo, _, open)) if key.starts_with("kappa") => {
            check_range(name, value, lo, dim.kappa_max() + 1e-15, open)
                .map_err(|_| Error::invalid(name, value, kappa_allowed(dim)))
        }
        Some((lo, hi, open)) => check_range(name, value, lo, hi, open),
        None if key == "concentration" => {
            if value.is_finite() && value > 0.0 && value < 1.0 {
                Ok(value)
            } else {
                Err(Error::invalid(name, value, "(0, 1) (open interval)"))
            }
        }
        None => check_positive(name, value),
    }
}

impl PhysicsSection {
    /// All eight specific keys of `p` (what `roughgas scene --print` writes).
    pub fn from_problem(p: &ImpurityProblem) -> Self {
        PhysicsSection {
            alpha22: Some(p.pair22.alpha),
            beta22: Some(p.pair22.beta),
            alpha12: Some(p.pair12.alpha),
            beta12: Some(p.pair12.beta),
            kappa1: Some(p.impurity.kappa),
            kappa2: Some(p.host.kappa),
            mass_ratio: Some(p.mass_ratio()),
            size_ratio: Some(p.size_ratio()),
            // spheres are the default: a sphere scene prints as it always did
            dimension: (!p.dimension.is_three()).then_some(p.dimension.number()),
            ..Default::default()
        }
    }

    /// The dimension this section selects over `base` (`{prefix}dimension` names errors).
    pub fn dimension_over(&self, base: Dimension, prefix: &str) -> Result<Dimension> {
        match self.dimension {
            Some(d) => Dimension::parse(&format!("{prefix}dimension"), d as f64),
            None => Ok(base),
        }
    }

    /// [`PhysicsSection::from_problem`] plus, for a mixture, its three keys spelled out
    /// (`alpha11`, `beta11` resolved): the `[physics]` of a resolved scene.
    pub fn from_physics(p: &ImpurityProblem, mixture: Option<&MixtureProblem>) -> Self {
        let mut s = Self::from_problem(p);
        if let Some(m) = mixture {
            s.concentration = Some(m.x1);
            s.alpha11 = Some(m.pair11.alpha);
            s.beta11 = Some(m.pair11.beta);
        }
        s
    }

    /// The mixture keys of this section over `base`'s: `Ok(None)` for the tracer;
    /// `alpha11`/`beta11` without `concentration` are an error naming `{prefix}alpha11`.
    pub fn mixture_over(
        &self,
        base: Option<SceneMixture>,
        prefix: &str,
    ) -> Result<Option<SceneMixture>> {
        for (key, v) in [
            ("concentration", self.concentration),
            ("alpha11", self.alpha11),
            ("beta11", self.beta11),
        ] {
            if let Some(v) = v {
                check_key(&format!("{prefix}{key}"), key, v)?;
            }
        }
        let Some(concentration) = self.concentration.or(base.map(|b| b.concentration)) else {
            if self.alpha11.is_some() || self.beta11.is_some() {
                let key = if self.alpha11.is_some() {
                    "alpha11"
                } else {
                    "beta11"
                };
                return Err(Error::given(
                    format!("{prefix}{key}"),
                    format!("only together with {prefix}concentration (the tracer has no 11 collisions)"),
                ));
            }
            return Ok(None);
        };
        Ok(Some(SceneMixture {
            concentration,
            alpha11: self.alpha11.or(base.and_then(|b| b.alpha11)),
            beta11: self.beta11.or(base.and_then(|b| b.beta11)),
        }))
    }

    /// `(key, value)` of every key that is set, in declaration order.
    pub fn entries(&self) -> Vec<(&'static str, f64)> {
        let all = [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("kappa", self.kappa),
            ("alpha22", self.alpha22),
            ("beta22", self.beta22),
            ("alpha12", self.alpha12),
            ("beta12", self.beta12),
            ("kappa1", self.kappa1),
            ("kappa2", self.kappa2),
            ("mass_ratio", self.mass_ratio),
            ("size_ratio", self.size_ratio),
            ("concentration", self.concentration),
            ("alpha11", self.alpha11),
            ("beta11", self.beta11),
        ];
        all.into_iter()
            .filter_map(|(k, v)| v.map(|v| (k, v)))
            .collect()
    }

    /// Validate every set key (errors name `{prefix}{key}` and the allowed range), then resolve
    /// over `base`: specific key, else shorthand, else `base`.
    pub fn resolve_over(&self, base: &ImpurityProblem, prefix: &str) -> Result<ImpurityProblem> {
        let dim = self.dimension_over(base.dimension, prefix)?;
        for (key, value) in self.entries() {
            check_key_in(dim, &format!("{prefix}{key}"), key, value)?;
        }
        // the mixture keys are not part of the tracer problem (see `mixture_over`)
        let pick = |specific: Option<f64>, shorthand: Option<f64>, default: f64| {
            specific.or(shorthand).unwrap_or(default)
        };
        // a kappa at the base dimension's default follows a change of dimension (the field doc)
        let base_kappa = |k: f64| {
            if dim != base.dimension && k == base.dimension.kappa_default() {
                dim.kappa_default()
            } else {
                k
            }
        };
        let kappa1 = pick(self.kappa1, self.kappa, base_kappa(base.impurity.kappa));
        let kappa2 = pick(self.kappa2, self.kappa, base_kappa(base.host.kappa));
        // a change of dimension that puts a kappa set before (the scene's) out of range is
        // the dimension's error: the kappa flag or key was not given here
        if dim != base.dimension {
            for (key, own, v) in [
                ("kappa1", self.kappa1.or(self.kappa), kappa1),
                ("kappa2", self.kappa2.or(self.kappa), kappa2),
            ] {
                if own.is_none() && check_key_in(dim, key, key, v).is_err() {
                    return Err(Error::invalid(
                        format!("{prefix}dimension"),
                        dim.number(),
                        format!(
                            "{} with the {key} = {v} set before it (the scene's); for {} (dimension {}) give {prefix}{key} (or {prefix}kappa) in {} too",
                            base.dimension.number(),
                            dim.particles(),
                            dim.number(),
                            dim.kappa_range()
                        ),
                    ));
                }
            }
        }
        crate::model::ImpurityParams {
            alpha22: pick(self.alpha22, self.alpha, base.pair22.alpha),
            beta22: pick(self.beta22, self.beta, base.pair22.beta),
            alpha12: pick(self.alpha12, self.alpha, base.pair12.alpha),
            beta12: pick(self.beta12, self.beta, base.pair12.beta),
            kappa1,
            kappa2,
            mass_ratio: pick(self.mass_ratio, None, base.mass_ratio()),
            size_ratio: pick(self.size_ratio, None, base.size_ratio()),
            dimension: dim,
        }
        .build()
        .map_err(|e| rename_model_error(e, prefix))
    }
}

/// The model names parameters `alpha12`, `kappa1`, `mass-ratio`; map to scene keys
/// (`physics.alpha12`, `physics.mass_ratio`). Only reached if a check above was skipped.
fn rename_model_error(e: Error, prefix: &str) -> Error {
    match e {
        Error::InvalidParameter {
            name,
            value,
            allowed,
        } => Error::InvalidParameter {
            name: format!("{prefix}{}", name.replace('-', "_")),
            value,
            allowed,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specific_key_wins_over_shorthand_and_missing_keys_keep_base() {
        let s = PhysicsSection {
            alpha: Some(0.7),
            alpha12: Some(0.8),
            ..Default::default()
        };
        let p = s
            .resolve_over(&ImpurityProblem::paper_scene(), "physics.")
            .unwrap();
        assert_eq!(p.pair22.alpha, 0.7);
        assert_eq!(p.pair12.alpha, 0.8);
        assert_eq!(p.pair12.beta, -0.5);
        assert_eq!(p.mass_ratio(), 1.0);
    }

    #[test]
    fn out_of_range_names_the_key_and_range() {
        for (s, key) in [
            (
                PhysicsSection {
                    alpha: Some(1.5),
                    ..Default::default()
                },
                "physics.alpha",
            ),
            (
                PhysicsSection {
                    beta12: Some(-1.01),
                    ..Default::default()
                },
                "physics.beta12",
            ),
            (
                PhysicsSection {
                    kappa2: Some(0.0),
                    ..Default::default()
                },
                "physics.kappa2",
            ),
            (
                PhysicsSection {
                    kappa: Some(0.7),
                    ..Default::default()
                },
                "physics.kappa",
            ),
            (
                PhysicsSection {
                    mass_ratio: Some(-1.0),
                    ..Default::default()
                },
                "physics.mass_ratio",
            ),
            (
                PhysicsSection {
                    size_ratio: Some(f64::NAN),
                    ..Default::default()
                },
                "physics.size_ratio",
            ),
            (
                PhysicsSection {
                    alpha22: Some(f64::INFINITY),
                    ..Default::default()
                },
                "physics.alpha22",
            ),
        ] {
            let e = s
                .resolve_over(&ImpurityProblem::paper_scene(), "physics.")
                .unwrap_err();
            let msg = e.to_string();
            assert!(msg.contains(&format!("`{key}`")), "{msg}");
            assert!(msg.contains("allowed"), "{msg}");
        }
    }

    #[test]
    fn kappa_two_thirds_is_allowed() {
        let s = PhysicsSection {
            kappa: Some(2.0 / 3.0),
            ..Default::default()
        };
        let p = s
            .resolve_over(&ImpurityProblem::paper_scene(), "physics.")
            .unwrap();
        assert_eq!(p.host.kappa, 2.0 / 3.0);
    }
}
