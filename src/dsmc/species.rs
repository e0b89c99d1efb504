//! The species a DSMC run carries besides the host (derivations/dsmc.md §8): one driver for
//! the tracer limit, several tracers in one host, and the binary mixture.
//!
//! A species is either a **one-sided tracer** (it collides only with the host, at the
//! Boltzmann-Lorentz rate, and never changes it, eq. 8.1) or **back-reacting** (it collides
//! with every species including itself, both partners recoil, eq. 8.2). Tracers never act
//! back, so one host gas carries any number of them at once, each with its own estimates and
//! verdict (eq. 8.4); a back-reacting species changes the host and runs alone (the binary
//! mixture).

use crate::model::{ImpurityProblem, MixtureProblem, PairCoefficients};
use crate::{Error, Result};

/// The species of a run: `problems[k]` is species `k`'s impurity problem (its species and
/// pair 12 with the host; host and pair 22 shared by all); `pair11` makes the one species
/// back-reacting, with this 11 restitution (the binary mixture).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeciesSet {
    /// One impurity problem per species, all with the same host and pair 22.
    pub problems: Vec<ImpurityProblem>,
    /// `Some`: the (single) species is back-reacting with these 11 coefficients.
    pub pair11: Option<PairCoefficients>,
}

impl SpeciesSet {
    /// The tracer limit: one one-sided tracer species.
    pub fn tracer(p: &ImpurityProblem) -> Self {
        SpeciesSet {
            problems: vec![*p],
            pair11: None,
        }
    }

    /// Several one-sided tracer species in one host (eq. 8.4); errors name `--size-ratios`
    /// when the problems do not share the host.
    pub fn tracers(problems: Vec<ImpurityProblem>) -> Result<Self> {
        let s = SpeciesSet {
            problems,
            pair11: None,
        };
        s.validate()?;
        Ok(s)
    }

    /// The binary mixture: species 1 back-reacting (eq. 8.2). The concentration is the
    /// run's own `N1/(N1 + N2)` (settings), not stored here.
    pub fn mixture(m: &MixtureProblem) -> Self {
        SpeciesSet {
            problems: vec![m.base],
            pair11: Some(m.pair11),
        }
    }

    /// The host's problem (species 0's, which every species shares the host with).
    pub fn first(&self) -> &ImpurityProblem {
        &self.problems[0]
    }

    /// Number of species besides the host.
    pub fn len(&self) -> usize {
        self.problems.len()
    }

    /// True when there is no species (never, after [`SpeciesSet::validate`]).
    pub fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// True for the binary mixture (a back-reacting species).
    pub fn back_reacting(&self) -> bool {
        self.pair11.is_some()
    }

    /// At least one species; all share the host and pair 22; a back-reacting species alone.
    pub fn validate(&self) -> Result<()> {
        let Some(first) = self.problems.first() else {
            return Err(Error::invalid(
                "--size-ratios",
                "empty",
                "at least one tracer species",
            ));
        };
        for p in &self.problems[1..] {
            if p.host != first.host || p.pair22 != first.pair22 || p.dimension != first.dimension {
                return Err(Error::invalid(
                    "--size-ratios",
                    "species with different hosts",
                    "tracer species that share one host (species 2 and pair 22)",
                ));
            }
        }
        if self.pair11.is_some() && self.problems.len() > 1 {
            return Err(Error::invalid(
                "--concentration",
                "with several species",
                "one back-reacting species (the binary mixture); tracers share a host only in the tracer limit",
            ));
        }
        Ok(())
    }

    /// The mixture problem at concentration `x1` (`None` for tracers).
    pub fn mixture_at(&self, x1: f64) -> Option<MixtureProblem> {
        self.pair11.map(|pair11| MixtureProblem {
            base: *self.first(),
            pair11,
            x1,
        })
    }
}
