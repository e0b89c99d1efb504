//! The Sonine theory extended with the sixth-degree cumulants (derivations/sonine.md §2 eqs.
//! 2.7-2.10, §3 eqs. 3.13-3.14, §4 eq. 4.6, §8.2): level 1 (linear in all cumulants) or level 2
//! (bilinear terms kept), chosen by the table ([`SixthTable::derive`] or `derive_quadratic`).
//!
//! * [`form`]: the correction polynomials, the moments and their Maxwellian averages.
//! * [`table`]: the linear production table, derived from the rule.
//! * [`balances`]: the moment balances of the scaled state.
//! * [`host`], [`impurity`]: the HCS of the host and of the impurity (tracer limit).

pub mod balances;
pub mod form;
pub mod host;
pub mod impurity;
pub mod table;

pub use form::{Form, NAMES};
pub use host::{sixth_host, sixth_host_with_table, SixthHost};
pub use impurity::{sixth_impurity_with_table, SixthImpurity, SixthImpurityFailure};
pub use table::SixthTable;
