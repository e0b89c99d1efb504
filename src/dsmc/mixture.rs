//! The binary mixture at finite concentration through the one driver (derivations/dsmc.md
//! §8, mixture.md §5): species 1 back-reacting (11, 12 and 22 collisions, both partners
//! recoil), run by [`super::simulate_species`] with its until-stationary verdict, series,
//! initial states, checkpoints and timings. This module keeps the settings by total particle
//! count (`--particles N`, `N1 = round(x1 N)`) and the four-ratio report of the figures.

use super::{simulate_species, Checkpointing, DsmcSettings, RunOptions, SpeciesSet};
use crate::model::MixtureProblem;
use crate::observe::Estimate;
use crate::{Error, Result};
use serde::Serialize;

/// Settings of a mixture run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MixtureDsmcSettings {
    /// Total particles N = N1 + N2 (N1 = round(x1 N), both >= 2).
    pub particles: usize,
    /// Run length in host-host collisions per host particle.
    pub collisions_per_particle: f64,
    /// Independent replicas.
    pub replicas: usize,
    /// Run seed.
    pub seed: u64,
    /// Host collisions per host particle between samples.
    pub sample_interval: f64,
}

impl Default for MixtureDsmcSettings {
    fn default() -> Self {
        MixtureDsmcSettings {
            particles: 20_000,
            collisions_per_particle: 1000.0,
            replicas: 4,
            seed: 1,
            sample_interval: 1.0,
        }
    }
}

/// Result of a mixture run: the four ratios with error bars, and per-pair collision counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixtureDsmcReport {
    /// N1, N2.
    pub n1: usize,
    /// Host particles.
    pub n2: usize,
    /// x1 actually simulated, N1/N.
    pub concentration: f64,
    /// theta = T2rot/T2tr.
    pub theta: Estimate,
    /// theta1 = T1rot/T1tr.
    pub theta1: Estimate,
    /// tau_tr = T1tr/T2tr.
    pub tau_tr: Estimate,
    /// tau_rot = T1rot/T2rot.
    pub tau_rot: Estimate,
    /// Collisions of each pair type [11, 12, 22], all replicas.
    pub collisions: [u64; 3],
    /// Candidates drawn, all replicas.
    pub candidates: u64,
}

/// N1 and N2 for a total N at x1 (N1 = round(x1 N)); errors name `--particles`/`--concentration`.
pub fn split_particles(particles: usize, x1: f64) -> Result<(usize, usize)> {
    let n1 = (x1 * particles as f64).round() as usize;
    let n2 = particles.saturating_sub(n1);
    if n1 < 2 || n2 < 2 {
        return Err(Error::invalid(
            "--particles",
            particles,
            format!("large enough that round(x1 N) >= 2 and N - round(x1 N) >= 2 at --concentration {x1}"),
        ));
    }
    Ok((n1, n2))
}

/// x1 of a run with `n2` hosts and `n1` particles of species 1: `N1/(N1 + N2)`.
pub fn concentration_of(n2: usize, n1: usize) -> f64 {
    n1 as f64 / (n1 + n2) as f64
}

impl MixtureDsmcSettings {
    /// The driver's settings: `N2` hosts and `N1` particles of species 1 at `x1`.
    pub fn settings(&self, x1: f64) -> Result<DsmcSettings> {
        let (n1, n2) = split_particles(self.particles, x1)?;
        Ok(DsmcSettings {
            hosts: n2,
            impurities: n1,
            collisions_per_particle: self.collisions_per_particle,
            replicas: self.replicas,
            seed: self.seed,
            sample_interval: self.sample_interval,
            ..Default::default()
        })
    }
}

/// Run the mixture DSMC (dsmc.md §8): `settings.replicas` replicas in parallel, the run's own
/// `x1 = N1/N`.
pub fn simulate_mixture(p: &MixtureProblem, s: &MixtureDsmcSettings) -> Result<MixtureDsmcReport> {
    let settings = s.settings(p.x1)?;
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let set = SpeciesSet::mixture(p);
    let r = simulate_species(&set, &settings, &opts, &Checkpointing::default())?.remove(0);
    let m = r
        .mixture
        .clone()
        .ok_or_else(|| Error::Simulation("a mixture run without mixture results".into()))?;
    Ok(MixtureDsmcReport {
        n1: m.n1,
        n2: m.n2,
        concentration: m.concentration,
        theta: r.theta,
        theta1: m.theta1,
        tau_tr: r.tau_tr,
        tau_rot: r.tau_rot,
        collisions: [m.collisions_11, r.impurity_collisions, r.host_collisions],
        candidates: r.candidates,
    })
}
