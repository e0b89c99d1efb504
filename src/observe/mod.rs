//! Measurement shared by DSMC and MD: temperatures, cumulants, time series, stationarity and
//! correlation-aware error bars. Definitions follow `../shared/conventions.md` (see also
//! derivations/observables.md).

mod coupled;
pub mod distributions;
mod estimate;
pub mod histogram;
pub mod maxwellian;
mod moments;
pub mod record;
mod relaxation;
mod series;
mod series_csv;
mod stationarity;
pub mod tails;
mod trend;

pub use coupled::analyze_coupled;
pub use distributions::Distributions;
pub use estimate::{CumulantEstimates, Estimate, SpeciesCumulants};
pub use histogram::BlockedHistograms;
pub use moments::{Cumulants, Observation, SpeciesMoments};
pub use relaxation::{fit as fit_relaxation, Relaxation};
pub use series::{
    autocorrelation_stderr, blocking_stderr, integrated_time, integrated_time_window,
    mser_truncation,
};
pub use series_csv::{write_series, OBSERVATION_COLUMNS};
/// [`analyze`] (which includes the trend test, observables.md eq. 2.11), kept under this name
/// for callers; an alias here so that `trend` (a leaf) does not import `stationarity`.
pub use stationarity::analyze as analyze_with_trend;
pub use stationarity::{
    analyze, analyze_replicas, combine_replicas, critical_z, student_factor, FALSE_ALARM,
    MAX_REPLICAS, MIN_CORRELATION_TIMES, MIN_CORRELATION_TIMES_POOLED, MIN_RELAXATION_TIMES,
    MIN_SAMPLES,
};
pub use trend::trend_z;
