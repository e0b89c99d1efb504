//! Event-driven molecular dynamics of rough inelastic hard spheres (hosts and impurities) in a
//! periodic box, the verifier of the kinetic theory beyond molecular chaos (derivations/md.md).
//! Disks are the same engine in the plane z = 0 (`problem.dimension`, md.md §11): an M x M x 1
//! cell grid with the z neighbours masked out of the stencils, set up once in `Engine::new`.
//!
//! * [`init`]: box, fcc start, Maxwellian velocities and spins (§1).
//! * [`engine`]: flights, contact times, the shared collision rule, cells (§2-§4); split into
//!   cells, prediction, collision and maintenance submodules.
//! * [`state`]: the run state (what a checkpoint holds) and the sampling step (§4-§5).
//! * [`calendar`]: tournament tree with one pending event per particle (§4).
//! * [`detector`]: flow-field energy and density fluctuations; collapse guard (§5).
//! * [`run`]: sampling through `crate::observe`, rescaling, interruption ([`simulate`], §4, §6).
//! * `pool`: from the trajectories (one, or replicas run in parallel) to the report, pooled
//!   through `observe::analyze_replicas` (§6.1); why a run stopped (§5.1).
//! * [`checkpoint`]: bit-identical resume (§6).
//! * [`extrapolate`]: tracer estimates at two packings extrapolated to phi -> 0 (§9.7).

pub mod calendar;
pub mod checkpoint;
pub mod detector;
pub mod engine;
#[cfg(test)]
mod engine_tests;
pub mod extrapolate;
pub mod init;
mod pages;
mod pool;
mod report;
pub mod run;
mod settings;
pub mod state;

pub use engine::Engine;
pub use report::{
    CumulantEstimates, EventCost, EventCosts, Failure, Instability, MdReport, PairCounts,
    RunOptions, Sample, SpeciesCumulants, Stopped,
};
pub use run::{simulate, simulate_sampling};
pub use settings::{ImpurityMode, Initial, MdSettings, BYTES_PER_PARTICLE, MAX_PACKING};
pub use state::RunState;
