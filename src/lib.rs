//! # roughgas
//!
//! Kinetic theory of granular gases of inelastic rough hard spheres, with simulation verifiers.
//! First job: an impurity (species 1, tracer) in a host granular gas (species 2) in the
//! homogeneous cooling state (HCS).
//!
//! Stages, one folder each:
//! * [`model`]: species, restitution coefficients, the impurity problem (validated).
//! * [`collision`]: the one collision rule, shared by DSMC and MD.
//! * [`theory`]: production rates, host HCS, impurity quartic, roots, stability, time integration.
//! * [`observe`]: temperatures, cumulants, stationarity and error bars (shared by DSMC and MD).
//! * [`counters`]: where the time went.
//!
//! ## Layers
//!
//! Modules import downward only and form no cycle (checked by `python3 .ci/layers.py`, which
//! also checks the submodules of `md/`, `dsmc/`, `observe/` and `theory/` for cycles). From
//! the bottom up; a module may import only from lower lines:
//!
//! 0. [`error`], [`counters`], [`interrupt`], `util`: leaves (the error type, timers, Ctrl-C
//!    flag, cache prefetch);
//! 1. [`io`] (atomic files, formatting, progress), [`model`] (validated parameters);
//! 2. [`collision`]: the one collision rule;
//! 3. [`observe`]: temperatures, cumulants, stationarity, error bars;
//! 4. [`theory`]: the Maxwellian and Sonine theories;
//! 5. [`dsmc`], [`md`]: the verifiers (independent of each other; they use the theory only
//!    for `--initial theory`);
//! 6. [`scene`]: scene files (the settings of the verifiers);
//! 7. [`provenance`]: the record of a result (holds the resolved scene);
//! 8. [`hcs_report`]: the JSON of a theory result;
//! 9. [`figures`], [`batch`] (independent of each other);
//! 10. [`cli`]: one file per subcommand; then `main.rs`.
//!
//! Notation follows `shared/conventions.md`; equations are numbered in `derivations/`.

pub mod batch;
pub mod cli;
pub mod collision;
pub mod counters;
pub mod dsmc;
pub mod error;
pub mod figures;
pub mod hcs_report;
pub mod interrupt;
pub mod io;
pub mod md;
pub mod model;
pub mod observe;
pub mod provenance;
pub mod scene;
pub mod theory;
mod util;

pub use error::{Error, Result};
pub use model::{ImpurityProblem, PairCoefficients, Species};
