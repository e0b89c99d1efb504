//! Multi-temperature Maxwellian theory of the host and the impurity (derivations/).
//!
//! * [`rates`]: production rates of a pair (production-rates.md §3).
//! * [`moments`]: the angular and Gaussian moments of the rates in d_t dimensions (production-rates.md §3.2).
//! * [`host`]: the host's HCS (production-rates.md §4).
//! * [`poly`], [`quartic`]: the polynomial algebra and the derived impurity quartic (impurity-hcs.md §2).
//! * [`polyroots`]: all roots, robustly (impurity-hcs.md §4).
//! * [`impurity`]: classification, stability, the physical branch (impurity-hcs.md §3, §5).
//! * [`continuation`]: the physical branch continued along a sweep, certified (impurity-hcs.md §8).
//! * [`sonine`]: the Sonine (cumulant) theory beyond the Maxwellian (sonine.md).
//! * [`galerkin`]: a Galerkin theory converging with resolution (galerkin.md).
//! * [`evolution`]: time integration of the scaled equations (impurity-hcs.md §6).
//! * [`mixture`]: a binary mixture at finite concentration (mixture.md §1-§3).
//! * [`mimic`]: the mass ratio at which an impurity mimics the host (mixture.md §4).

pub mod continuation;
pub mod continuation_lanes;
pub mod evolution;
pub mod galerkin;
pub mod host;
pub mod impurity;
pub mod mimic;
pub mod mixture;
pub mod moments;
pub mod poly;
pub mod polyroots;
pub mod quartic;
pub mod quartic_closed;
pub mod rates;
pub mod sonine;

pub use evolution::{evolve, relax, RatioState};
pub use host::{host_hcs, HostHcs, HostState};
pub use impurity::{impurity_hcs, Branch, ImpurityHcs, NoHcsReason, RootKind};
pub use rates::{PairRates, Rates, Temperatures};
