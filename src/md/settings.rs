//! Method settings of an MD run (scene-file section `[md]`, CLI flags override).

use crate::error::{check_positive, check_range, Error, Result};
use crate::model::{ImpurityProblem, PairCoefficients};
use serde::{Deserialize, Serialize};

/// How impurities act in MD (derivations/md.md §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum ImpurityMode {
    /// Tracer limit (Boltzmann-Lorentz counterpart): an impurity-host collision changes only
    /// the impurity, hosts never feel impurities, impurities never meet each other.
    #[default]
    Tracer,
    /// A finite-concentration mixture: every collision is two-sided.
    Mixture,
}

impl ImpurityMode {
    /// The name used in flags, scene files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            ImpurityMode::Tracer => "tracer",
            ImpurityMode::Mixture => "mixture",
        }
    }
}

/// Start temperatures of an MD run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Initial {
    /// All temperatures 1 (the transient is part of the run).
    #[default]
    Equal,
    /// The Maxwellian theory's HCS ratios: T2rot = theta, T1tr = tau_tr, T1rot = tau_rot theta
    /// (T2tr = 1), which shortens the transient of heavy impurities.
    Theory,
}

/// MD method settings (derivations/md.md §1-§6 say what each one controls).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MdSettings {
    /// Number of host particles N2 (>= 100).
    pub hosts: usize,
    /// Number of impurities N1 (>= 0).
    pub impurities: usize,
    /// Volume fraction of the box, phi in (0, 0.5] (eq. 1.1).
    pub packing: f64,
    /// Run length in collisions per host particle.
    pub collisions_per_particle: f64,
    /// Run seed.
    pub seed: u64,
    /// Independent replicas run in parallel and pooled (md.md §6.1); >= 2 seeds replica `r`
    /// with `replica_seed(seed, r)`.
    pub replicas: usize,
    /// Tracer limit (default) or finite-concentration mixture (md.md §9).
    pub impurity_mode: ImpurityMode,
    /// Mixture mode only: number fraction x1 = N1/(N1+N2) in (0, 1); N1 is derived from the
    /// hosts (`impurities` is then ignored; see [`MdSettings::resolve_concentration`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub concentration: Option<f64>,
    /// Switch impurity-impurity collisions off (11 pairs pass through each other); mixture
    /// mode only.
    pub no_impurity_collisions: bool,
    /// Mixture mode only: impurity-impurity normal restitution alpha11 in [0, 1] (absent:
    /// alpha12, md.md §9.8).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha11: Option<f64>,
    /// Mixture mode only: impurity-impurity tangential restitution beta11 in [-1, 1] (absent:
    /// beta12).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta11: Option<f64>,
    /// Run in chunks until every reported ratio is stationary with relative standard error
    /// <= `target_stderr`; `collisions_per_particle` is then the cap.
    pub until_stationary: bool,
    /// Relative standard error required by `until_stationary`, in (0, 1).
    pub target_stderr: f64,
    /// Start temperatures.
    pub initial: Initial,
    /// Sampling (and rescaling) interval in collisions per host particle.
    pub sample_every: f64,
    /// Cell edge in units of the largest interacting diameter (>= 1; eq. 3.1).
    pub cell_factor: f64,
    /// Shear-instability threshold: fraction of the translational kinetic energy held by the
    /// coarse-grained flow field above its homogeneous value (eq. 5.3).
    pub flow_threshold: f64,
    /// Clustering threshold: variance/mean of the coarse-grained particle counts (eq. 5.4);
    /// a homogeneous gas has about (1-phi)^4/(1+2 phi)^2.
    pub density_threshold: f64,
    /// Inelastic-collapse guard: this many consecutive collisions of one pair, each within
    /// `collapse_gap` mean free times of the previous one, stop the run (eq. 5.5).
    pub collapse_streak: u32,
    /// Time gap (in mean free times) below which consecutive collisions of a pair count as a streak.
    pub collapse_gap: f64,
}

impl Default for MdSettings {
    fn default() -> Self {
        MdSettings {
            hosts: 4000,
            impurities: 40,
            packing: 0.02,
            collisions_per_particle: 200.0,
            seed: 1,
            replicas: 1,
            impurity_mode: ImpurityMode::Tracer,
            concentration: None,
            no_impurity_collisions: false,
            alpha11: None,
            beta11: None,
            until_stationary: false,
            target_stderr: 0.01,
            initial: Initial::Equal,
            sample_every: 0.5,
            cell_factor: 2.0,
            flow_threshold: 0.02,
            density_threshold: 2.0,
            collapse_streak: 100,
            collapse_gap: 1e-6,
        }
    }
}

/// Fewest hosts of an MD run (md.md §5): with 2 hosts the run printed `homogeneous: true` at a
/// flow fraction of 0.13 (issue 14).
pub const MIN_HOSTS: usize = 100;

/// Most replicas of one MD run (the same cap as DSMC's).
pub use crate::observe::MAX_REPLICAS;

/// Most impurities per host (md.md §9.4).
pub const MAX_IMPURITIES_PER_HOST: usize = 10;

/// Largest allowed volume fraction (well below random close packing; the start is an fcc lattice).
pub const MAX_PACKING: f64 = 0.5;
/// Bytes a particle of one replica holds (state, events, cell lists): the resident size grew by
/// 303 B a host (10^5 -> 2·10^5 hosts) and 358 B a tracer (10^6 tracers beside 10^5 hosts),
/// measured with `/usr/bin/time -f %M` on `roughgas md ... --collisions-per-particle 0.5`. The
/// replicas together may hold [`crate::error::MAX_MEMORY_BYTES`] (as DSMC's): a larger run was
/// killed by the system for want of memory (`--hosts 10000000 --impurities 100000000`), with no
/// message.
pub const BYTES_PER_PARTICLE: usize = 384;

/// Most hosts of an MD run (and most impurities, `--concentration`); the memory bound
/// ([`BYTES_PER_PARTICLE`]) is the tighter one above about 2.2e7 particles a replica.
pub const MAX_HOSTS: usize = 1 << 26;

impl MdSettings {
    /// The allowed `--hosts`, as the refusals state it: [`MIN_HOSTS`] to [`MAX_HOSTS`], and no
    /// more than fit in [`crate::error::MAX_MEMORY_BYTES`] beside these `--replicas` and
    /// `--impurities` (the tighter bound above about 2.2e7 particles a replica).
    fn hosts_range(&self) -> String {
        let per_replica = crate::error::MAX_MEMORY_BYTES
            / (self.replicas.max(1) as f64 * BYTES_PER_PARTICLE as f64);
        let fit = (per_replica.floor() as usize).saturating_sub(self.impurities);
        let gib = crate::error::MAX_MEMORY_BYTES / 1073741824.0;
        let memory = format!("the run must fit in {gib:.0} GiB: --replicas x (--hosts + --impurities) x {BYTES_PER_PARTICLE} B");
        let beside = "these --replicas and --impurities";
        crate::error::hosts_range(MIN_HOSTS, MAX_HOSTS, fit, beside, &memory)
    }

    /// With a `concentration`, set `impurities = round(x1 N2 / (1 - x1))` (at least 1).
    pub fn resolve_concentration(&mut self) -> Result<()> {
        if let Some(x) = self.concentration {
            if self.impurity_mode != ImpurityMode::Mixture {
                return Err(Error::InvalidInput(
                    "--concentration needs --impurity-mode mixture (a tracer has no concentration)"
                        .into(),
                ));
            }
            if !(x.is_finite() && x > 0.0 && x < 1.0) {
                return Err(Error::invalid(
                    "concentration",
                    x,
                    "a number fraction N1/(N1+N2) in (0, 1)",
                ));
            }
            let n1 = (x / (1.0 - x) * self.hosts as f64).round().max(1.0);
            if n1 > (1u64 << 26) as f64 {
                return Err(Error::invalid(
                    "concentration",
                    x,
                    "a value giving at most 67108864 impurities for these --hosts",
                ));
            }
            self.impurities = n1 as usize;
        }
        Ok(())
    }

    /// The number fraction of impurities actually simulated: N1/(N1+N2) in mixture mode, 0 in
    /// tracer mode (the tracer limit, md.md §9).
    pub fn simulated_concentration(&self) -> f64 {
        match self.impurity_mode {
            ImpurityMode::Tracer => 0.0,
            ImpurityMode::Mixture => self.impurities as f64 / (self.impurities + self.hosts) as f64,
        }
    }

    /// The impurity-impurity coefficients of a mixture run whose impurities collide
    /// (`alpha11`, `beta11`, each defaulting to the 12 value), `None` otherwise (tracer mode,
    /// or `no_impurity_collisions`).
    pub fn pair11(&self, problem: &ImpurityProblem) -> Option<PairCoefficients> {
        (self.impurity_mode == ImpurityMode::Mixture && !self.no_impurity_collisions).then(|| {
            PairCoefficients {
                alpha: self.alpha11.unwrap_or(problem.pair12.alpha),
                beta: self.beta11.unwrap_or(problem.pair12.beta),
            }
        })
    }

    /// Validate ranges (errors name the flag).
    pub fn validate(&self) -> Result<()> {
        for (flag, set) in [("alpha11", self.alpha11), ("beta11", self.beta11)] {
            if set.is_some() && self.impurity_mode != ImpurityMode::Mixture {
                return Err(Error::InvalidInput(format!(
                    "--{flag} needs --impurity-mode mixture (tracers never meet each other)"
                )));
            }
            if set.is_some() && self.no_impurity_collisions {
                return Err(Error::InvalidInput(format!(
                    "--{flag} and --no-impurity-collisions contradict each other (impurities that pass through each other have no 11 restitution)"
                )));
            }
        }
        if let Some(a) = self.alpha11 {
            check_range("alpha11", a, 0.0, 1.0, false)?;
        }
        if let Some(b) = self.beta11 {
            check_range("beta11", b, -1.0, 1.0, false)?;
        }
        if self.no_impurity_collisions && self.impurity_mode == ImpurityMode::Tracer {
            return Err(Error::InvalidInput(
                "--no-impurity-collisions is meaningful only with --impurity-mode mixture (tracers never collide with each other)".into(),
            ));
        }
        if let Some(x) = self.concentration {
            if !(x.is_finite() && x > 0.0 && x < 1.0) {
                return Err(Error::invalid(
                    "concentration",
                    x,
                    "a number fraction N1/(N1+N2) in (0, 1)",
                ));
            }
            if self.impurity_mode != ImpurityMode::Mixture {
                return Err(Error::InvalidInput(
                    "--concentration needs --impurity-mode mixture (a tracer has no concentration)"
                        .into(),
                ));
            }
        }
        if !(1..=MAX_REPLICAS).contains(&self.replicas) {
            return Err(Error::invalid(
                "replicas",
                self.replicas,
                format!("an integer in [1, {MAX_REPLICAS}]"),
            ));
        }
        if self.hosts < MIN_HOSTS {
            return Err(Error::invalid(
                "hosts",
                self.hosts,
                format!("{}: fewer hosts make a box of a few mean free paths whose flow and density the instability detector cannot judge (md.md §5)", self.hosts_range()),
            ));
        }
        if self.hosts > MAX_HOSTS {
            return Err(Error::invalid("hosts", self.hosts, self.hosts_range()));
        }
        if self.impurities > MAX_IMPURITIES_PER_HOST * self.hosts {
            return Err(Error::invalid(
                "impurities",
                self.impurities,
                format!("an integer in [0, {MAX_IMPURITIES_PER_HOST} x --hosts = {}]: the clock counts host collisions and the impurities share the hosts' cell lists, so more impurities per host make every host collision cost more (md.md §9.4)", MAX_IMPURITIES_PER_HOST * self.hosts),
            ));
        }
        let bytes = self.replicas as f64
            * (self.hosts + self.impurities) as f64
            * BYTES_PER_PARTICLE as f64;
        crate::error::check_memory(
            bytes,
            self.hosts,
            self.impurities,
            &format!("--replicas x (--hosts + --impurities) x {BYTES_PER_PARTICLE} B"),
        )?;
        if !(self.packing.is_finite() && self.packing > 0.0 && self.packing <= MAX_PACKING) {
            return Err(Error::invalid(
                "packing",
                self.packing,
                format!("(0, {MAX_PACKING}]"),
            ));
        }
        if !(self.collisions_per_particle.is_finite()
            && self.collisions_per_particle > 0.0
            && self.collisions_per_particle <= 1e9)
        {
            return Err(Error::invalid(
                "collisions-per-particle",
                self.collisions_per_particle,
                "(0, 1e9]",
            ));
        }
        // named by the flag --help shows (`--sample-interval`, scene key `md.sample_interval`; the
        // old name `sample_every` is a hidden alias of both)
        check_range("sample-interval", self.sample_every, 0.0, 1e6, true)?;
        crate::error::check_target_stderr("target-stderr", self.target_stderr)?;
        check_range("cell-factor", self.cell_factor, 1.0, 100.0, false)?;
        check_positive("flow-threshold", self.flow_threshold)?;
        check_positive("density-threshold", self.density_threshold)?;
        if self.collapse_streak < 2 {
            return Err(Error::invalid(
                "collapse-streak",
                self.collapse_streak,
                "an integer >= 2",
            ));
        }
        check_range("collapse-gap", self.collapse_gap, 0.0, 1.0, true)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_name_the_key() {
        let bad = |f: &dyn Fn(&mut MdSettings), key: &str| {
            let mut s = MdSettings::default();
            f(&mut s);
            let e = s.validate().unwrap_err();
            assert!(e.is_usage());
            assert!(e.to_string().contains(key), "{e} should name {key}");
        };
        bad(&|s| s.packing = 0.8, "packing");
        bad(&|s| s.packing = 0.0, "packing");
        bad(&|s| s.packing = f64::NAN, "packing");
        bad(&|s| s.hosts = 0, "hosts");
        bad(
            &|s| s.collisions_per_particle = -1.0,
            "collisions-per-particle",
        );
        bad(&|s| s.cell_factor = 0.5, "cell-factor");
        bad(&|s| s.sample_every = 0.0, "sample-interval");
        assert!(MdSettings::default().validate().is_ok());
    }
}
