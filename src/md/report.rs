//! What an MD run returns: the same estimates as DSMC (through `crate::observe`), plus event
//! counts, homogeneity measures, the reason a run stopped early, and where the time went.

use super::detector::{Homogeneity, Limits};
use crate::counters::Counters;
use crate::observe::{Estimate, Observation};
use serde::Serialize;
use std::path::PathBuf;

/// Why a run ended (the JSON's `"stopped"`, md.md §5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stopped {
    /// Every ratio stationary within the target error (`--until-stationary`).
    Stationary,
    /// Ran its full length (the cap).
    Cap,
    /// Stopped by a signal.
    Interrupted,
    /// Stopped early by the inelastic-collapse guard (eq. 5.5) or an unresolved tracer squeeze
    /// (eq. 9.6).
    Collapse,
    /// Stopped early by the instability detector: a shear/vortex flow or clustering (eqs.
    /// 5.2-5.4).
    Instability,
    /// Stopped early by the stall guard: far more events per host collision than the density
    /// and cell size allow (eq. 4.5).
    Stalled,
    /// Stopped early: no event pending (every particle at rest).
    AtRest,
}

impl Stopped {
    /// The name in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Stopped::Stationary => "stationary",
            Stopped::Cap => "cap",
            Stopped::Interrupted => "interrupted",
            Stopped::Collapse => "collapse",
            Stopped::Instability => "instability",
            Stopped::Stalled => "stalled",
            Stopped::AtRest => "at_rest",
        }
    }
}

/// What stopped a run early: the kind (the report's `stopped`) and the message (`failure`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// Which guard fired; one of the early-stop kinds of [`Stopped`].
    pub kind: Stopped,
    /// What it saw.
    pub message: String,
}

impl Failure {
    /// A failure of `kind` (an early-stop kind of [`Stopped`]).
    pub fn new(kind: Stopped, message: impl Into<String>) -> Self {
        Failure {
            kind,
            message: message.into(),
        }
    }

    /// The failure a checkpoint's stored message describes: the checkpoint holds the message
    /// only (md.md §6), and each guard's message begins with its own words (the instability
    /// detector's `shear/vortex instability` / `clustering instability`, the collapse guards'
    /// `inelastic collapse` / `tracer squeeze`, the stall guard's `stalled`).
    pub fn from_message(message: String) -> Self {
        let starts = |p: &str| message.starts_with(p);
        let kind = if starts("inelastic collapse") || starts("tracer squeeze") {
            Stopped::Collapse
        } else if starts("shear/vortex instability") || starts("clustering instability") {
            Stopped::Instability
        } else if starts("stalled") {
            Stopped::Stalled
        } else {
            Stopped::AtRest
        };
        Failure { kind, message }
    }
}

/// How to run [`super::simulate`].
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// No progress bar.
    pub quiet: bool,
    /// Put the sampled time series into the report.
    pub keep_series: bool,
    /// Write a checkpoint to this file every so many seconds of wall time (and at the end).
    pub checkpoint: Option<(PathBuf, f64)>,
    /// Continue the trajectory stored in this checkpoint.
    pub resume: Option<PathBuf>,
    /// Show the progress bar in this group (runs side by side, e.g. `--zero-density`'s two
    /// packings), prefixed with `label`.
    pub progress: Option<(crate::io::MultiProgress, String)>,
}

/// One sample of the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Temperatures and cumulants (same observer as DSMC).
    pub observation: Observation,
    /// Coarse-grained homogeneity measures.
    pub homogeneity: Homogeneity,
    /// Time elapsed (sum of the rescaled segments, in units where the energy per particle is
    /// its initial value).
    pub elapsed: f64,
}

/// Cumulant estimates of both species: the observer's types (`observe/estimate.rs`), shared
/// with DSMC; the impurity's are not stationary with reason "no impurities" when N1 = 0.
pub use crate::observe::{CumulantEstimates, SpeciesCumulants};

/// Collision counts per pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairCounts {
    /// Host-host.
    pub n22: u64,
    /// Impurity-host.
    pub n12: u64,
    /// Impurity-impurity.
    pub n11: u64,
    /// Collisions in which an impurity changed a host (0 in tracer mode, md.md §9).
    pub host_feedback: u64,
    /// Tracer collisions turned into pass-throughs in a squeeze between two hosts (md.md
    /// eq. 9.6; 0 in mixture mode).
    pub squeeze_passes: u64,
}

/// Homogeneity summary over the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Instability {
    /// Largest flow fraction seen (eq. 5.2); null before the first fluid sample.
    pub flow_fraction_max: Option<f64>,
    /// Largest density variance/mean seen (eq. 5.4); null before the first fluid sample.
    pub density_ratio_max: Option<f64>,
    /// Limits applied at the last sample (eq. 5.5).
    pub limits: Limits,
    /// Coarse bins per side.
    pub bins_per_side: usize,
    /// Set when the detector is too coarse to prove homogeneity (2 bins per side, N < 1728 =
    /// 64 x 3^3; disks N < 576 = 64 x 3^2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warning: Option<String>,
}

/// Result of an MD run.
#[derive(Debug, Clone, Serialize)]
pub struct MdReport {
    /// T1tr/T2tr.
    pub tau_tr: Estimate,
    /// T1rot/T2rot.
    pub tau_rot: Estimate,
    /// T2rot/T2tr.
    pub theta: Estimate,
    /// All estimates stationary and the gas homogeneous.
    pub stationary: bool,
    /// Total collisions.
    pub collisions: u64,
    /// Collisions per pair.
    pub collisions_by_pair: PairCounts,
    /// Clock reached, in collisions per host particle.
    pub collisions_per_particle: f64,
    /// All events (collisions, cell crossings, invalidated predictions).
    pub events: u64,
    /// Cell crossings.
    pub crossings: u64,
    /// Invalidated collision predictions popped.
    pub stale_events: u64,
    /// Wall time of this process's part of the run.
    pub wall_seconds: f64,
    /// Collisions per second of wall time (event loop only).
    pub collisions_per_second: f64,
    /// Cumulant estimates.
    pub cumulants: SpeciesCumulants,
    /// Volume fraction.
    pub packing: f64,
    /// Box edge in host diameters.
    pub box_length: f64,
    /// Cells per side.
    pub cells_per_side: usize,
    /// N2.
    pub hosts: usize,
    /// N1.
    pub impurities: usize,
    /// Independent replicas pooled (md.md §6.1): counts and timings are their sums, the
    /// collision rate is per core (all collisions over all replicas' event-loop seconds).
    pub replicas: usize,
    /// False when the instability detector fired (the averages are then marked not stationary).
    pub homogeneous: bool,
    /// Homogeneity measures.
    pub instability: Instability,
    /// Why the run stopped early (instability or inelastic collapse), if it did.
    pub failure: Option<String>,
    /// Largest |1 - s| over the rescaling factors s applied (0 when nothing cools, eq. 4.2).
    pub max_rescale: f64,
    /// Where the time went (seconds per stage; `events:*` split the event loop by the shares
    /// of 1 in 64 timed events, md/run.rs `add_stage_timings`).
    pub timings: Counters,
    /// The event loop's time per collision split by event kind: how many events of each kind
    /// a collision costs and what one costs (md.md eq. 8.5).
    pub event_costs: EventCosts,
    /// Stopped by Ctrl-C / SIGTERM.
    pub interrupted: bool,
    /// Why the run ended: `stationary` (`--until-stationary` reached its target), `cap` (ran
    /// its `collisions_per_particle`), `interrupted`, or the guard that stopped it early
    /// (`collapse`, `instability`, `stalled`, `at_rest`; `failure` says what it saw).
    pub stopped: Stopped,
    /// Samples (only with `keep_series`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub series: Vec<Sample>,
    /// Distributions of c^2 and w^2 over the stationary part (`--distributions`,
    /// observables.md §4); absent (not in the JSON) otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distributions: Option<crate::observe::Distributions>,
}

/// One kind of event's share of the event loop (md.md eq. 8.5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EventCost {
    /// Events of this kind per collision (of all pairs) in the loop.
    pub events_per_collision: f64,
    /// Event-loop wall time of one event of this kind, nanoseconds.
    pub ns_per_event: f64,
}

/// The event loop's cost per collision split by event kind (md.md eq. 8.5): `ns_per_collision`
/// = sum over kinds of `events_per_collision x ns_per_event` (to rounding). A kind is null
/// when none of its events was among the timed ones (e.g. `tracer` in a hosts-only run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct EventCosts {
    /// Event-loop wall time per collision, nanoseconds (1e9 / `collisions_per_second`); null
    /// when the loop made no collision.
    pub ns_per_collision: Option<f64>,
    /// Cell crossings (eqs. 3.2-3.3).
    pub crossing: Option<EventCost>,
    /// Collisions changing both partners.
    pub collision: Option<EventCost>,
    /// One-sided tracer collisions (md.md §9).
    pub tracer: Option<EventCost>,
    /// Invalidated predictions popped (§4).
    pub stale: Option<EventCost>,
}

/// One trajectory's event loop, for [`EventCosts::of`].
pub struct LoopEvents<'a> {
    /// The engine's sampled stage times (1 event in 64 timed).
    pub stage: &'a crate::md::engine::StageTimes,
    /// Event-loop wall seconds.
    pub seconds: f64,
    /// Events popped in the loop.
    pub events: u64,
    /// Of them, cell crossings.
    pub crossings: u64,
    /// Of them, stale predictions.
    pub stale: u64,
}

impl EventCosts {
    /// From each trajectory's event loop and the loop's collisions over all of them (eq. 8.5):
    /// a kind's seconds are its share of the timed events' seconds times the loop's seconds;
    /// its events are counted (crossings, stale) or, for the collision events, the rest split
    /// between two-sided and tracer collisions in the ratio of the timed ones.
    pub fn of<'a>(runs: impl Iterator<Item = LoopEvents<'a>>, loop_collisions: u64) -> EventCosts {
        use crate::md::engine::{EventKind, EVENT_KINDS};
        let mut seconds = [0.0; EVENT_KINDS];
        let mut events = [0.0; EVENT_KINDS];
        let mut loop_seconds = 0.0;
        for r in runs {
            loop_seconds += r.seconds;
            let st = r.stage;
            let sampled = st.sampled();
            if st.timed == 0 || sampled <= 0.0 {
                continue;
            }
            for (s, b) in seconds.iter_mut().zip(st.by_kind) {
                *s += b / sampled * r.seconds;
            }
            let (c, t) = (
                st.timed_by_kind[EventKind::Collision as usize] as f64,
                st.timed_by_kind[EventKind::Tracer as usize] as f64,
            );
            let rest = r.events.saturating_sub(r.crossings + r.stale) as f64;
            events[EventKind::Crossing as usize] += r.crossings as f64;
            events[EventKind::Stale as usize] += r.stale as f64;
            if c + t > 0.0 {
                events[EventKind::Collision as usize] += rest * c / (c + t);
                events[EventKind::Tracer as usize] += rest * t / (c + t);
            }
        }
        let per = |k: EventKind| {
            let k = k as usize;
            (events[k] > 0.0 && seconds[k] > 0.0 && loop_collisions > 0).then(|| EventCost {
                events_per_collision: events[k] / loop_collisions as f64,
                ns_per_event: seconds[k] / events[k] * 1e9,
            })
        };
        EventCosts {
            ns_per_collision: (loop_collisions > 0 && loop_seconds > 0.0)
                .then(|| loop_seconds / loop_collisions as f64 * 1e9),
            crossing: per(EventKind::Crossing),
            collision: per(EventKind::Collision),
            tracer: per(EventKind::Tracer),
            stale: per(EventKind::Stale),
        }
    }
}
