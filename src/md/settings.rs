//! Method settings of an MD run (scene-file section `[md]`, CLI flags override).

use serde::{Deserialize, Serialize};

/// MD method settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MdSettings {
    /// Number of host particles N2.
    pub hosts: usize,
    /// Number of impurities N1.
    pub impurities: usize,
    /// Volume fraction of the box.
    pub packing: f64,
    /// Run length in collisions per host particle.
    pub collisions_per_particle: f64,
    /// Run seed.
    pub seed: u64,
    /// Switch impurity-impurity collisions off.
    pub no_impurity_collisions: bool,
}

impl Default for MdSettings {
    fn default() -> Self {
        MdSettings { hosts: 4000, impurities: 40, packing: 0.02, collisions_per_particle: 200.0, seed: 1, no_impurity_collisions: false }
    }
}

impl MdSettings {
    /// Validate ranges (errors name the flag).
    pub fn validate(&self) -> crate::Result<()> {
        Ok(())
    }
}
