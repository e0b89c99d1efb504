//! Method settings of an MD run (scene-file section `[md]`, CLI flags override).

use crate::error::{check_positive, check_range, Error, Result};
use serde::{Deserialize, Serialize};

/// MD method settings (derivations/md.md §1-§6 say what each one controls).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MdSettings {
    /// Number of host particles N2 (>= 2).
    pub hosts: usize,
    /// Number of impurities N1 (>= 0).
    pub impurities: usize,
    /// Volume fraction of the box, phi in (0, 0.5] (eq. 1.1).
    pub packing: f64,
    /// Run length in collisions per host particle.
    pub collisions_per_particle: f64,
    /// Run seed.
    pub seed: u64,
    /// Switch impurity-impurity collisions off (11 pairs pass through each other).
    pub no_impurity_collisions: bool,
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
            no_impurity_collisions: false,
            sample_every: 0.5,
            cell_factor: 2.0,
            flow_threshold: 0.02,
            density_threshold: 2.0,
            collapse_streak: 100,
            collapse_gap: 1e-6,
        }
    }
}

/// Largest allowed volume fraction (well below random close packing; the start is an fcc lattice).
pub const MAX_PACKING: f64 = 0.5;

impl MdSettings {
    /// Validate ranges (errors name the flag).
    pub fn validate(&self) -> Result<()> {
        if self.hosts < 2 {
            return Err(Error::invalid("hosts", self.hosts, "an integer >= 2"));
        }
        if self.hosts > 1 << 26 {
            return Err(Error::invalid("hosts", self.hosts, "<= 67108864"));
        }
        if self.impurities > 1 << 26 {
            return Err(Error::invalid("impurities", self.impurities, "<= 67108864"));
        }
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
        check_range("sample-every", self.sample_every, 0.0, 1e6, true)?;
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
        bad(&|s| s.sample_every = 0.0, "sample-every");
        assert!(MdSettings::default().validate().is_ok());
    }
}
