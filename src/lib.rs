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
//! also checks the submodules of `md/`, `dsmc/`, `observe/`, `theory/`, `figures/` and `cli/`
//! for cycles). From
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
//! 10. [`cli`]: one file per subcommand; then `main.rs`;
//! 11. `python` (feature `python`): the Python module, over the CLI's argument types.
//!
//! Notation follows `derivations/conventions.md`; equations are numbered in `derivations/`.
//!
//! ## Cargo features
//!
//! All on by default (the `roughgas` binary needs them); a program that only wants the theory
//! and the simulations depends on `roughgas = { version = "0.1", default-features = false }`,
//! which links none of clap, indicatif and plotters:
//! * `cli`: the command line ([`cli`] and the binary; clap); turns on `figures` and `progress`;
//! * `figures`: the SVG figures ([`figures`]; plotters);
//! * `progress`: progress bars on a terminal (indicatif); without it [`io::progress_bar`] is
//!   silent;
//! * `python` (off by default): the Python module `roughgas` (pyo3, numpy), built by
//!   `pip install .` (pyproject.toml); turns on `cli`.
//!
//! ## Example
//!
//! The default scene (the seed paper's: alpha = 0.9, beta = -0.5, kappa = 2/5) has an impurity
//! identical to the host, so both of its temperature ratios are exactly 1
//! (derivations/impurity-hcs.md §5); a heavier, larger impurity of the same material is hotter
//! than the host (non-equipartition):
//!
//! ```
//! use roughgas::model::{ImpurityParams, ImpurityProblem};
//! use roughgas::theory::{host_hcs, impurity_hcs};
//!
//! let same = ImpurityProblem::paper_scene();
//! let hcs = impurity_hcs(&same);
//! let (tau_tr, tau_rot) = (hcs.tau_tr().unwrap(), hcs.tau_rot().unwrap());
//! assert!((tau_tr - 1.0).abs() < 1e-12 && (tau_rot - 1.0).abs() < 1e-12);
//! // the host rotates colder than it translates: theta = T2rot/T2tr < 1 at beta = -0.5
//! let theta = host_hcs(&same).theta().unwrap();
//! assert!(theta > 0.0 && theta < 1.0);
//!
//! // twice the diameter at the host's density: m1/m2 = (sigma1/sigma2)^3 = 8
//! let heavy = ImpurityParams { size_ratio: 2.0, mass_ratio: 8.0, ..Default::default() }.build()?;
//! assert!(impurity_hcs(&heavy).tau_tr().unwrap() > 1.0);
//! # Ok::<(), roughgas::Error>(())
//! ```

pub mod batch;
#[cfg(feature = "cli")]
pub mod cli;
pub mod collision;
pub mod counters;
pub mod dsmc;
pub mod error;
#[cfg(feature = "figures")]
pub mod figures;
pub mod hcs_report;
pub mod interrupt;
pub mod io;
pub mod md;
pub mod model;
pub mod observe;
pub mod provenance;
#[cfg(feature = "python")]
mod python;
pub mod scene;
pub mod theory;
mod util;

pub use error::{Error, Result};
pub use model::{ImpurityParams, ImpurityProblem, PairCoefficients, Species};
