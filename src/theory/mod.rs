//! Multi-temperature Maxwellian theory of the host and the impurity (derivations/).

pub mod host;
pub mod poly;
pub mod rates;

pub use host::{host_hcs, HostHcs, HostState};
pub use rates::{PairRates, Rates, Temperatures};
