//! Measurement shared by DSMC and MD: temperatures, cumulants, time series, stationarity and
//! block-averaged error bars. Definitions follow `../shared/conventions.md` (see also
//! derivations/observables.md).

mod moments;
mod stationarity;
mod trend;

pub use moments::{Cumulants, Observation, SpeciesMoments};
pub use stationarity::{analyze, combine_replicas, Estimate};
pub use trend::{analyze_with_trend, trend_z};
