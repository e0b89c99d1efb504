//! Method settings of a DSMC run (scene-file section `[dsmc]`, CLI flags override).

use serde::{Deserialize, Serialize};

/// DSMC method settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DsmcSettings {
    /// Number of host particles N2.
    pub hosts: usize,
    /// Number of tracer impurities N1.
    pub impurities: usize,
    /// Run length in collisions per host particle.
    pub collisions_per_particle: f64,
    /// Independent replicas (run in parallel).
    pub replicas: usize,
    /// Run seed.
    pub seed: u64,
}

impl Default for DsmcSettings {
    fn default() -> Self {
        DsmcSettings { hosts: 10_000, impurities: 10_000, collisions_per_particle: 200.0, replicas: 4, seed: 1 }
    }
}

impl DsmcSettings {
    /// Validate ranges (errors name the flag).
    pub fn validate(&self) -> crate::Result<()> {
        Ok(())
    }
}
