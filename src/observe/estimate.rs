//! The result of analysing a time series: a stationary mean, its error bar, the measured
//! relaxation and correlation times and the verdict (derivations/observables.md §2), and the
//! per-species cumulant estimates both simulators report.

use serde::Serialize;

/// A stationary estimate of a time-series mean.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Mean over the stationary part.
    pub mean: f64,
    /// Standard error of the mean, accounting for correlation (eq. 2.6).
    pub stderr: f64,
    /// Index of the first sample used (in the series as given).
    pub start: usize,
    /// Number of samples used, summed over the pooled replicas.
    pub samples: usize,
    /// Whether the data look stationary (eqs. 2.7-2.11).
    pub stationary: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    /// e-folding time of the transient fitted to the data (eq. 2.4), in the series' time unit
    /// (collisions per particle for DSMC and MD); 0 when the data show no significant transient.
    pub relaxation_time: f64,
    /// Integrated autocorrelation time of the stationary part (eq. 2.5), same unit.
    pub correlation_time: f64,
    /// Replicas pooled into this estimate.
    pub replicas: usize,
}

impl Estimate {
    /// No estimate (NaN mean and error, not stationary) for the reason `why`.
    pub fn missing(why: &str) -> Estimate {
        Estimate {
            mean: f64::NAN,
            stderr: f64::NAN,
            start: 0,
            samples: 0,
            stationary: false,
            reason: Some(why.into()),
            relaxation_time: f64::NAN,
            correlation_time: f64::NAN,
            replicas: 0,
        }
    }

    /// The times of the estimate for people: `relaxation time 14.0158, correlation time 1.15788
    /// collisions/particle`; a relaxation time of 0 (no significant transient) is `none` (the
    /// DSMC table printed "relaxation time 0").
    pub fn times_text(&self) -> String {
        use crate::io::format::or_na;
        let relaxation = if self.relaxation_time == 0.0 {
            "none (no significant transient)".to_string()
        } else {
            or_na(Some(self.relaxation_time))
        };
        format!(
            "relaxation time {relaxation}, correlation time {} collisions/particle",
            or_na(Some(self.correlation_time))
        )
    }

    /// `stderr / |mean|` (infinite for a zero or non-finite mean).
    pub fn relative_stderr(&self) -> f64 {
        if self.mean.is_finite() && self.mean != 0.0 {
            self.stderr / self.mean.abs()
        } else {
            f64::INFINITY
        }
    }
}

/// Cumulant estimates of one species (observables.md eqs. 1.3-1.6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CumulantEstimates {
    /// Kurtosis-type cumulant of the velocity.
    pub a20: Estimate,
    /// Kurtosis-type cumulant of the angular velocity.
    pub a02: Estimate,
    /// Velocity-spin correlation.
    pub a11: Estimate,
    /// Spin-velocity orientation correlation (eq. 1.6).
    pub b: Estimate,
}

impl CumulantEstimates {
    /// Every cumulant missing for the reason `why`.
    pub fn missing(why: &str) -> Self {
        CumulantEstimates {
            a20: Estimate::missing(why),
            a02: Estimate::missing(why),
            a11: Estimate::missing(why),
            b: Estimate::missing(why),
        }
    }
}

/// Cumulants of host and impurity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeciesCumulants {
    /// Host (species 2).
    pub host: CumulantEstimates,
    /// Impurity (species 1).
    pub impurity: CumulantEstimates,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_stderr_is_stderr_over_the_magnitude_and_infinite_without_a_mean() {
        let mut e = Estimate::missing("x");
        assert!(e.mean.is_nan() && e.stderr.is_nan() && !e.stationary);
        assert_eq!(
            (e.samples, e.replicas, e.reason.as_deref()),
            (0, 0, Some("x"))
        );
        assert_eq!(e.relative_stderr(), f64::INFINITY);
        e.stderr = 0.1;
        for (mean, rel) in [(2.0, 0.05), (-2.0, 0.05), (0.0, f64::INFINITY)] {
            e.mean = mean;
            assert_eq!(e.relative_stderr(), rel, "mean {mean}");
        }
        e.mean = f64::INFINITY;
        assert_eq!(e.relative_stderr(), f64::INFINITY);
        let c = CumulantEstimates::missing("y");
        for x in [&c.a20, &c.a02, &c.a11, &c.b] {
            assert_eq!(x.reason.as_deref(), Some("y"));
        }
    }
}
