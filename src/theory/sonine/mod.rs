//! Sonine (cumulant) theory of the host and the impurity beyond the Maxwellian
//! (derivations/sonine.md).
//!
//! * [`mpoly`]: sparse polynomials and Gaussian expectations (§3).
//! * [`dims`]: the dimension (disks or spheres) as the engine sees it (§11).
//! * [`map`]: the collision rule as a linear map, derived from [`crate::collision::PairRule`] (eq. 3.1).
//! * [`engine`]: the collisional-moment tables (§3).
//! * [`contracted`]: the impurity-host table contracted with a fixed host, with exact
//!   derivatives (§9).
//! * [`mass_symbolic`]: the impurity-host table symbolic in the mass ratio (§9.1).
//! * [`mass_contracted`]: that table contracted with a fixed host, symbolic in the mass ratio
//!   (§9, eqs. 9.12-9.14).
//! * [`balances`]: the moment balances of the scaled state (§4).
//! * [`host`]: the host's Sonine HCS (§5).
//! * [`impurity`]: the impurity's Sonine HCS, tracer limit (§6).
//! * [`impurity_fast`]: the impurity's solve on two unknowns, cumulants eliminated (§9).
//! * [`newton`]: damped Newton and continuation (§6).
//! * [`sixth`]: the form extended with the sixth-degree cumulants (§2 eq. 2.7, §8.2).
//! * [`sweep`]: one point of a sweep from cached tables and host (§9).
//! * [`trust`]: where the expansion is trusted (§7).
//! * [`report`]: the outcome as JSON, and the choice of theory (§10).

pub mod balances;
pub mod contracted;
pub mod dims;
pub mod engine;
pub mod host;
pub mod impurity;
pub mod impurity_fast;
pub mod map;
pub mod mass_contracted;
pub mod mass_symbolic;
pub mod mpoly;
pub mod newton;
pub mod report;
pub mod sixth;
pub mod sweep;
pub mod trust;

pub use contracted::{ContractedTable, HostContracted};
pub use engine::{Cumulants, Level, MomentTable, PairTemps, TermValues};
pub use host::{sonine_host, sonine_host_with_table, SonineHost, SonineHostState};
pub use impurity::{
    sonine_hcs, sonine_hcs_with_host_table, sonine_hcs_with_tables, SonineHcs, SonineImpurity,
    SonineImpurityState,
};
pub use impurity_fast::{sonine_impurity_contracted, sonine_impurity_reduced};
pub use mass_contracted::MassContracted;
pub use mass_symbolic::MassSymbolicTable;
pub use report::{LevelName, Theory};
pub use sweep::SweepCache;
pub use trust::Trust;
