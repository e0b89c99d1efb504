//! Method settings of a DSMC run (scene-file section `[dsmc]`, CLI flags override).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// How candidate collisions are selected (derivations/dsmc.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Selection {
    /// Bird's no-time-counter majorant on |g| with the global bound `G22 = 2 vmax` (accept
    /// with `|g|/G`, eq. 2.4), then `sigma_hat` drawn exactly from its conditional density
    /// `~ Theta(g.sigma_hat) g.sigma_hat` (eq. 2.5). The fastest scheme measured (§2.4).
    #[default]
    Ntc,
    /// Class majorant: hosts in speed classes, pair bound `b_i + b_j >= |g|`, host `i` drawn
    /// with probability `~ b_i` (eqs. 2.10-2.14), then as [`Selection::Ntc`] (accept with
    /// `|g|/(b_i + b_j)`, `sigma_hat` from eq. 2.5); tracers use the global majorant of
    /// `Ntc`. 1.7 candidates per collision instead of 4.3, but slower per collision (§2.4).
    Classes,
    /// Majorant on `|g.sigma_hat|` with `sigma_hat` uniform on the sphere (eq. 2.6): the
    /// textbook form, about half as efficient; kept as an independent route for tests.
    Sphere,
}

/// Initial state of a run, as ratios at t = 0 (Maxwellians with these temperatures;
/// host T2tr = 1): `theta = T2rot/T2tr`, `tau_tr = T1tr/T2tr`, `tau_rot = T1rot/T2rot`.
/// Read from a table (`[dsmc.initial]`, missing ratios 1) or from a list of exactly three
/// ratios `[THETA, TAU_TR, TAU_ROT]`, as `--initial` takes them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InitialState {
    /// T2rot/T2tr at t = 0 (> 0).
    pub theta: f64,
    /// T1tr/T2tr at t = 0 (> 0).
    pub tau_tr: f64,
    /// T1rot/T2rot at t = 0 (> 0).
    pub tau_rot: f64,
}

impl Default for InitialState {
    /// Equal temperatures: all ratios 1.
    fn default() -> Self {
        InitialState {
            theta: 1.0,
            tau_tr: 1.0,
            tau_rot: 1.0,
        }
    }
}

/// The table form of [`InitialState`] (the derived reader, with its unknown-field errors).
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct InitialTable {
    theta: f64,
    tau_tr: f64,
    tau_rot: f64,
}

impl Default for InitialTable {
    fn default() -> Self {
        let d = InitialState::default();
        InitialTable {
            theta: d.theta,
            tau_tr: d.tau_tr,
            tau_rot: d.tau_rot,
        }
    }
}

impl<'de> Deserialize<'de> for InitialState {
    /// A table, or a list of exactly three ratios: the derived reader took a list field by
    /// field, so `initial = [2.0, 3.0]` ran with tau_rot = 1, `[]` with equal temperatures and
    /// `[2, 3, 4, 5]` dropped the 5, all without a word (`--initial 2,3` is refused).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = InitialState;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table {theta, tau_tr, tau_rot} or a list of three ratios [THETA, TAU_TR, TAU_ROT]")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<InitialState, A::Error> {
                let t =
                    InitialTable::deserialize(serde::de::value::MapAccessDeserializer::new(map))?;
                Ok(InitialState {
                    theta: t.theta,
                    tau_tr: t.tau_tr,
                    tau_rot: t.tau_rot,
                })
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<InitialState, A::Error> {
                let mut v = Vec::with_capacity(3);
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                match v[..] {
                    [theta, tau_tr, tau_rot] => Ok(InitialState {
                        theta,
                        tau_tr,
                        tau_rot,
                    }),
                    _ => Err(serde::de::Error::invalid_length(
                        v.len(),
                        &"three ratios [THETA, TAU_TR, TAU_ROT]",
                    )),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl InitialState {
    /// Every ratio finite and > 0 (errors name `initial.<ratio>`).
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = INITIAL_RATIO_RANGE;
        for (name, v) in [
            ("initial.theta", self.theta),
            ("initial.tau_tr", self.tau_tr),
            ("initial.tau_rot", self.tau_rot),
        ] {
            crate::error::check_positive(name, v)?;
            if !(lo..=hi).contains(&v) {
                return Err(Error::invalid(
                    name,
                    v,
                    format!("a ratio in [{lo:e}, {hi:e}] (--initial THETA,TAU_TR,TAU_ROT)"),
                ));
            }
        }
        Ok(())
    }
}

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
    /// Collisions per host particle between samples; velocities are rescaled right after
    /// every sample (virtually, derivations/dsmc.md eq. 3.7; the stored ones, with the host
    /// drift removed, when their T2tr has left [1/2, 2]).
    pub sample_interval: f64,
    /// Candidate selection scheme.
    pub selection: Selection,
    /// Initial state (default: equal temperatures, all ratios 1).
    pub initial: Option<InitialState>,
    /// Start at the Maxwellian theory's HCS ratios (`--initial theory`, dsmc.md §3.2) when
    /// `initial` is not given.
    pub initial_theory: bool,
    /// Run in chunks until every reported ratio is stationary with relative standard error
    /// at most `target_stderr`; `collisions_per_particle` is then the cap (dsmc.md §5.1).
    pub until_stationary: bool,
    /// Relative standard error asked of every reported ratio by `until_stationary`.
    pub target_stderr: f64,
}

impl Default for DsmcSettings {
    fn default() -> Self {
        DsmcSettings {
            hosts: 10_000,
            impurities: 10_000,
            collisions_per_particle: 1000.0,
            replicas: 4,
            seed: 1,
            sample_interval: 1.0,
            selection: Selection::Ntc,
            initial: None,
            initial_theory: false,
            until_stationary: false,
            target_stderr: 0.01,
        }
    }
}

/// Largest particle count per species (indices are drawn with 32-bit arithmetic).
pub const MAX_PARTICLES: usize = u32::MAX as usize;
/// Smallest host count (dsmc.md §6): the finite-N bias of theta, measured at the default
/// scene, is about 5/N2 (+5 % at 100, +16 % at 30, +78 % at 10 hosts), and at N2 <= 4 the
/// zero-momentum gas is degenerate (theta runs away geometrically at N2 = 2).
pub const MIN_HOSTS: usize = 100;
/// Largest number of samples per replica: the analysis blocks series to 2^14 points anyway,
/// and a sample costs 160 bytes (observation and rates).
pub const MAX_SAMPLES: f64 = 1e6;
/// Bytes per particle of a replica (velocity, spin; plus the speed-class permutation).
pub const BYTES_PER_PARTICLE: usize = 56;
/// Bytes per sample of a replica (observation and interval rates).
pub const BYTES_PER_SAMPLE: usize = 160;
/// Range of each initial ratio (dsmc.md §3.2): the first collisions change the temperature
/// scale by about the ratio, and beyond 1e6 a single step (sized at the initial rate) holds
/// more collisions than the clock can follow (runs with 1e20 did not end).
pub const INITIAL_RATIO_RANGE: (f64, f64) = (1e-6, 1e6);

impl DsmcSettings {
    /// What the disks' DSMC (dsmc.md §9) cannot run with these settings, refused naming the
    /// flag: the speed classes (their tables are the spheres'). `roughgas dsmc` and a batch
    /// plan's DSMC points (before anything runs) ask it.
    pub fn check_dimension(&self, dimension: crate::model::Dimension) -> Result<()> {
        if !dimension.is_three() && self.selection == Selection::Classes {
            return Err(Error::invalid(
                "--selection",
                "classes",
                "ntc or sphere with --dimension 2 (the speed-class majorant is implemented for spheres only)",
            ));
        }
        Ok(())
    }

    /// The allowed `--hosts`, as the refusal states it: [`MIN_HOSTS`] to [`MAX_PARTICLES`], and
    /// no more than fit in [`crate::error::MAX_MEMORY_BYTES`] beside these `--replicas`,
    /// `--impurities` and samples (the tighter bound above about 1.5e8 particles a replica).
    fn hosts_range(&self) -> String {
        let samples = self.collisions_per_particle / self.sample_interval;
        let sample_bytes = match samples.is_finite() && samples >= 0.0 {
            true => (samples.min(MAX_SAMPLES) + 1.0) * BYTES_PER_SAMPLE as f64,
            false => 0.0,
        };
        let per_replica = (crate::error::MAX_MEMORY_BYTES / self.replicas.max(1) as f64
            - sample_bytes)
            / BYTES_PER_PARTICLE as f64;
        let fit = (per_replica.max(0.0).floor() as usize).saturating_sub(self.impurities);
        let gib = crate::error::MAX_MEMORY_BYTES / 1073741824.0;
        let memory = format!("the run must fit in {gib:.0} GiB: --replicas x ((--hosts + --impurities) x {BYTES_PER_PARTICLE} B + samples x {BYTES_PER_SAMPLE} B)");
        let beside = "these --replicas, --impurities and samples";
        crate::error::hosts_range(MIN_HOSTS, MAX_PARTICLES, fit, beside, &memory)
    }

    /// Validate ranges (errors name the flag).
    pub fn validate(&self) -> Result<()> {
        if self.hosts < MIN_HOSTS || self.hosts > MAX_PARTICLES {
            return Err(Error::invalid(
                "hosts",
                self.hosts,
                format!("{} (below {MIN_HOSTS} the finite-N bias exceeds 5 % and tiny gases are degenerate)", self.hosts_range()),
            ));
        }
        if self.impurities > MAX_PARTICLES {
            return Err(Error::invalid(
                "impurities",
                self.impurities,
                format!("an integer in [0, {MAX_PARTICLES}]"),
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
        if !(1..=crate::observe::MAX_REPLICAS).contains(&self.replicas) {
            return Err(Error::invalid(
                "replicas",
                self.replicas,
                format!("an integer in [1, {}]", crate::observe::MAX_REPLICAS),
            ));
        }
        crate::error::check_positive("sample-interval", self.sample_interval)?;
        if self.sample_interval > self.collisions_per_particle {
            // the run would go on to its first sample, far past its length
            return Err(Error::invalid(
                "sample-interval",
                self.sample_interval,
                format!(
                    "at most collisions-per-particle = {} (the run's length, or with until-stationary its cap)",
                    crate::io::format::num(self.collisions_per_particle)
                ),
            ));
        }
        if self.collisions_per_particle / self.sample_interval > MAX_SAMPLES {
            return Err(Error::invalid(
                "sample-interval",
                self.sample_interval,
                format!("at least collisions-per-particle / {MAX_SAMPLES:e} (at most {MAX_SAMPLES:e} samples)"),
            ));
        }
        let samples = self.collisions_per_particle / self.sample_interval;
        if samples * 2.0 / self.hosts as f64 > self.collisions_per_particle * (1.0 + 1e-9) {
            return Err(Error::invalid(
                "sample-interval",
                self.sample_interval,
                format!(
                    "at least 2/N2 = {:e} (one host collision per sample on average)",
                    2.0 / self.hosts as f64
                ),
            ));
        }
        let bytes = self.replicas as f64
            * ((self.hosts + self.impurities) as f64 * BYTES_PER_PARTICLE as f64
                + (samples + 1.0) * BYTES_PER_SAMPLE as f64);
        crate::error::check_memory(
            bytes,
            self.hosts,
            self.impurities,
            &format!("--replicas x ((--hosts + --impurities) x {BYTES_PER_PARTICLE} B + samples x {BYTES_PER_SAMPLE} B)"),
        )?;
        if let Some(init) = &self.initial {
            init.validate()?;
        }
        crate::error::check_target_stderr("target-stderr", self.target_stderr)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_flag() {
        DsmcSettings::default().validate().unwrap();
        let bad = |s: DsmcSettings, flag: &str| {
            let e = s.validate().unwrap_err();
            assert!(e.is_usage() && e.to_string().contains(flag), "{e}");
        };
        bad(
            DsmcSettings {
                hosts: 1,
                ..Default::default()
            },
            "hosts",
        );
        bad(
            DsmcSettings {
                collisions_per_particle: 0.0,
                ..Default::default()
            },
            "collisions-per-particle",
        );
        bad(
            DsmcSettings {
                collisions_per_particle: f64::NAN,
                ..Default::default()
            },
            "collisions-per-particle",
        );
        bad(
            DsmcSettings {
                replicas: 0,
                ..Default::default()
            },
            "replicas",
        );
        bad(
            DsmcSettings {
                sample_interval: -1.0,
                ..Default::default()
            },
            "sample-interval",
        );
        let init = InitialState {
            theta: 0.0,
            ..Default::default()
        };
        bad(
            DsmcSettings {
                initial: Some(init),
                ..Default::default()
            },
            "initial.theta",
        );
    }

    #[test]
    fn scene_section_round_trips_and_rejects_unknown_keys() {
        let s: DsmcSettings =
            toml::from_str("hosts = 100\nselection = \"sphere\"\n[initial]\ntheta = 2.0\n")
                .unwrap();
        assert_eq!(s.hosts, 100);
        assert_eq!(s.selection, Selection::Sphere);
        assert_eq!(
            s.initial,
            Some(InitialState {
                theta: 2.0,
                tau_tr: 1.0,
                tau_rot: 1.0
            })
        );
        assert!(toml::from_str::<DsmcSettings>("hostz = 3").is_err());
    }
}
