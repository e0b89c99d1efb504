//! The stationary mean of a time series pooled over independent replicas, an error bar honest
//! at the measured correlation time, and a verdict on stationarity that tests the pooled
//! evidence (derivations/observables.md §2, eqs. 2.1-2.11).
//!
//! * Transient: MSER (White 1997) on the replica-averaged series (eq. 2.1).
//! * Relaxation time: the e-folding time of an exponential fitted to the replica-averaged
//!   series, when significant (eq. 2.4, `observe/relaxation.rs`).
//! * Correlation time: integrated autocorrelation time of the stationary part, pooled over
//!   replicas (eq. 2.5); for one run's coupled series, the window and the span test at the
//!   slowest of their times (eq. 2.5b, `observe/coupled.rs` through `Stationary`); the window
//!   at least three relaxation times of a significant transient, and the span test on that
//!   window (eq. 2.5c).
//! * Error bar: the largest of blocking of the averaged series, the pooled autocorrelation
//!   estimate, and (two or more replicas) the Student-t-scaled spread of replica means (eq. 2.6).
//! * Verdict (eqs. 2.7-2.11): enough samples; the transient ended in the first half; the
//!   stationary part spans [`MIN_CORRELATION_TIMES_POOLED`] correlation times pooled and
//!   [`MIN_CORRELATION_TIMES`] in each replica, and [`MIN_RELAXATION_TIMES`] relaxation
//!   times; no runaway; the fitted transient does not bias the mean by more than its error
//!   bar; halves and a rank trend test pass at the per-series level [`FALSE_ALARM`].

use super::estimate::Estimate;
use super::relaxation::{self, Relaxation};
use super::series::{
    block_means, blocking_stderr, integrated_time_window, mean, mser_truncation, stderr_of_mean,
};
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

/// Nominal false-alarm probability of the verdict on one stationary quantity (eq. 2.11),
/// shared by the three random tests (relaxation fit, halves, trend) by Bonferroni.
pub const FALSE_ALARM: f64 = 1e-3;
/// The stationary part must span this many integrated correlation times, pooled over
/// replicas (eq. 2.7): the relative error of the error bar is then `~ sqrt(11 tau/N) <= 0.33`.
pub const MIN_CORRELATION_TIMES_POOLED: f64 = 100.0;
/// ... and this many in each replica (eq. 2.7): the halves of each replica decorrelate.
pub const MIN_CORRELATION_TIMES: f64 = 10.0;
/// The stationary part must span this many relaxation times of a significant transient
/// (eq. 2.8): its amplitude has then decayed by `e^-3 = 5 %` within the part itself.
pub const MIN_RELAXATION_TIMES: f64 = 3.0;
/// The autocorrelation window spans at least this many relaxation times of a significant
/// decaying mode (eq. 2.5c): the mode's autocorrelation beyond is `e^-3 = 5 %` of its integral.
pub const RELAXATION_WINDOW: f64 = 3.0;
/// Minimum samples after the transient.
pub const MIN_SAMPLES: usize = 32;
/// Long series are block-averaged to at most this many points before analysis.
pub const MAX_POINTS: usize = 1 << 14;

/// Two-sided normal critical value for one of the three tests at the per-series level.
pub fn critical_z() -> f64 {
    Normal::standard().inverse_cdf(1.0 - FALSE_ALARM / 6.0)
}

/// Factor turning the spread of `r` replica means into a 68.3 % interval (Student t with
/// `r - 1` degrees of freedom, eq. 2.6c); 1 for many replicas.
pub fn student_factor(r: usize) -> f64 {
    if r < 2 {
        return f64::INFINITY;
    }
    let p = Normal::standard().cdf(1.0);
    StudentsT::new(0.0, 1.0, (r - 1) as f64)
        .expect("positive degrees of freedom")
        .inverse_cdf(p)
}

/// Analyse one time series with samples one time unit apart (eqs. 2.1-2.11).
pub fn analyze(x: &[f64]) -> Estimate {
    analyze_replicas(&[x], 1.0)
}

/// Most independent replicas of one DSMC or MD run (`--replicas`, both pooled here): one cap for
/// both, since a replica means the same in each (md's was 1024, dsmc's 100000: newuser19).
pub const MAX_REPLICAS: usize = 1024;

/// Analyse independent replicas of one quantity sampled every `interval` time units
/// (collisions per particle); series are cut to the shortest one (eqs. 2.1-2.11).
pub fn analyze_replicas(series: &[&[f64]], interval: f64) -> Estimate {
    match Stationary::of(series, interval) {
        Ok(s) => s.estimate(0.0, 0.0),
        Err(e) => e,
    }
}

/// One quantity after eqs. 2.1-2.5: its replicas (block-averaged), the transient cut and fit,
/// and the pooled statistics of the stationary part at Sokal's window. [`Stationary::estimate`]
/// then makes the error bar and the verdict, given the slowest integrated time of the series
/// coupled to it (eq. 2.5b, `observe/coupled.rs`).
pub(crate) struct Stationary {
    /// Replicas, block-averaged, cut to the shortest.
    xs: Vec<Vec<f64>>,
    /// Their average.
    y: Vec<f64>,
    /// Samples per block (eq. 2.1).
    block: usize,
    /// Time between (blocked) samples.
    dt: f64,
    /// The cut (eqs. 2.1-2.2), in blocked samples.
    d: usize,
    fit: Relaxation,
    /// `(tau, c0, mean, stderr)` at Sokal's window (eqs. 2.5-2.6).
    stats: (f64, f64, f64, f64),
    /// Sokal's window of `stats`, in (blocked) samples.
    window: usize,
}

impl Stationary {
    /// Eqs. 2.1-2.6 of the replicas `series` sampled every `interval`; an estimate of nothing
    /// (`Err`) without samples or with non-finite ones.
    pub(crate) fn of(series: &[&[f64]], interval: f64) -> Result<Stationary, Estimate> {
        let r = series.len();
        let n = series.iter().map(|s| s.len()).min().unwrap_or(0);
        if r == 0 || n == 0 {
            return Err(Estimate::missing("no samples"));
        }
        if series.iter().any(|s| s[..n].iter().any(|v| !v.is_finite())) {
            return Err(Estimate::missing("non-finite samples"));
        }
        let b = n.div_ceil(MAX_POINTS);
        let xs: Vec<Vec<f64>> = series.iter().map(|s| block_means(&s[..n], b)).collect();
        let nb = xs[0].len();
        let rf = r as f64;
        let y: Vec<f64> = (0..nb)
            .map(|k| xs.iter().map(|x| x[k]).sum::<f64>() / rf)
            .collect();
        let d0 = mser_truncation(&y);
        let (stats0, w0) = pooled_stats(&xs, &y, d0, 0);
        let (tau0, c00, _, se0) = stats0;
        // eq. 2.4: the transient, from the whole averaged series
        let fit = relaxation::fit(&y, c00 / rf, tau0, FALSE_ALARM / 3.0);
        // eq. 2.2: cut on until the fitted mode has fallen below the error bar
        let d = if fit.significant && !fit.growing && fit.amplitude.abs() > se0 && se0 > 0.0 {
            let k = (fit.time * (fit.amplitude.abs() / se0).ln()).ceil() as usize;
            d0.max(k.min(nb / 2))
        } else {
            d0
        };
        let (stats, window) = if d == d0 {
            ((tau0, c00, mean(&y[d..]), se0), w0)
        } else {
            pooled_stats(&xs, &y, d, 0)
        };
        Ok(Stationary {
            xs,
            y,
            block: b,
            dt: interval * b as f64,
            d,
            fit,
            stats,
            window,
        })
    }

    /// The window floor this series' own transient sets (eq. 2.5c), in time units: three
    /// times the fitted relaxation time T of a significant decaying mode (the part of that
    /// mode's autocorrelation beyond 3T is e^-3 = 5 % of its integral), 0 without one.
    /// Stationary fluctuations relax by the modes the transient shows, so a window shorter
    /// than 3T cuts the slow end of the autocorrelation off (measured in 2.13c).
    pub(crate) fn relaxation_window(&self) -> f64 {
        if self.fit.significant && !self.fit.growing && self.correlation_time() > 0.0 {
            RELAXATION_WINDOW * self.fit.time * self.dt
        } else {
            0.0
        }
    }

    /// The integrated correlation time at Sokal's window (eq. 2.5), in time units, as a
    /// partner of coupled series (eq. 2.5b): 0 for a series constant to rounding (standard
    /// deviation at most 1e-12 of its mean, the floor of the halves test 2.10), which has no
    /// fluctuations to pass on (the spins of smooth elastic spheres, beta = -1: theta and tau_rot
    /// move only by rounding, with an arbitrary correlation time).
    pub(crate) fn correlation_time(&self) -> f64 {
        let (tau, c0, m, _) = self.stats;
        if c0.sqrt() <= 1e-12 * m.abs() {
            0.0
        } else {
            tau * self.dt
        }
    }

    /// The estimate (eqs. 2.6-2.11) when the slowest integrated time among the series coupled
    /// to this one is `slowest` time units (eq. 2.5b; 0 or this series' own time: eq. 2.5).
    /// A slower partner widens the window of the autocorrelation bar (2.6b) to `5 slowest`,
    /// and the span test (2.7) counts `slowest` (at least). `floor` (time units) is the
    /// largest [`Stationary::relaxation_window`] among the coupled series, this one included
    /// (eq. 2.5c): the window is at least `floor`, and the span test counts at least
    /// `floor / 5` (the stationary part spans 20 windows pooled, as 100 tau at Sokal's W = 5 tau).
    pub(crate) fn estimate(&self, slowest: f64, floor: f64) -> Estimate {
        let (xs, y, d, fit) = (&self.xs, &self.y, self.d, &self.fit);
        let r = xs.len();
        let len = y.len() - d;
        let slow = slowest / self.dt;
        let floor = (floor.max(self.relaxation_window()) / self.dt).ceil() as usize;
        let floor = floor.min(len.saturating_sub(1));
        let widened = slow > self.stats.0;
        // the floor binds only beyond Sokal's own window (else eq. 2.5 or 2.5b exactly)
        let floor = if floor > self.window { floor } else { 0 };
        let (tau, c0, m, se) = if widened || floor > 0 {
            let by_partner = if widened {
                (5.0 * slow).ceil() as usize
            } else {
                0
            };
            pooled_stats(xs, y, d, by_partner.max(floor)).0
        } else {
            self.stats
        };
        let span_tau = tau.max(slow).max(floor as f64 / 5.0);
        let by_floor = floor as f64 / 5.0 > tau.max(slow);
        let reason = verdict(
            y,
            d,
            len,
            r,
            (tau, span_tau, by_floor),
            c0,
            se,
            fit,
            self.dt,
        );
        Estimate {
            mean: m,
            stderr: se,
            start: d * self.block,
            samples: r * len * self.block,
            stationary: reason.is_none(),
            reason,
            relaxation_time: if fit.significant {
                fit.time * self.dt
            } else {
                0.0
            },
            correlation_time: tau * self.dt,
            replicas: r,
        }
    }
}

/// `(tau, c0, mean, stderr)` of the stationary parts `[d, n)` of the replicas `xs` and of
/// their average `y` (eqs. 2.5-2.6), the window at least `min_window` lags (eq. 2.5b; 0:
/// Sokal's, eq. 2.5).
fn pooled_stats(
    xs: &[Vec<f64>],
    y: &[f64],
    d: usize,
    min_window: usize,
) -> ((f64, f64, f64, f64), usize) {
    let r = xs.len();
    let rf = r as f64;
    let tails: Vec<&[f64]> = xs.iter().map(|x| &x[d..]).collect();
    let len = y.len() - d;
    let (tau, c0, w) = integrated_time_window(&tails, min_window);
    // eq. 2.5b: each lag's covariance about the replica's own mean is low by the variance of
    // that mean, 2 tau c0 / L, so the sum over a window of W lags is low by a relative
    // (2W + 1 - 2 tau) / L beyond what L - 2 tau undoes (eq. 2.6b); at a window widened to 5x
    // a slow partner's time this is no longer small (17 % of tau at W = 750, L = 8675), and
    // it is undone to first order. At Sokal's own window (eq. 2.5, W ~ 5 tau) it is ~8 tau / L
    // (<= 8 % at the span bound of eq. 2.7) and left as it was.
    let tau = if min_window > 0 {
        let low = (2.0 * w as f64 + 1.0 - 2.0 * tau) / len as f64;
        tau / (1.0 - low).max(0.5)
    } else {
        tau
    }
    .max(0.5);
    let m = mean(&y[d..]);
    let se_ac = (2.0 * tau * c0 / (rf * (len as f64 - 2.0 * tau).max(1.0))).sqrt();
    // one replica at Sokal's window: (a) and (b) of the single series too; at a window widened
    // by eq. 2.5b the own window's (b) is the bar known to be short, so only blocking is (a)
    let se_block = if r == 1 && min_window == 0 {
        stderr_of_mean(&y[d..])
    } else {
        blocking_stderr(&y[d..])
    };
    let se_spread = if r >= 2 {
        let means: Vec<f64> = tails.iter().map(|t| mean(t)).collect();
        let var = means.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (rf - 1.0);
        (var / rf).sqrt() * student_factor(r)
    } else {
        0.0
    };
    ((tau, c0, m, se_ac.max(se_block).max(se_spread)), w)
}

/// The first failed condition of eqs. 2.7-2.11, in samples of the (blocked) series, `dt` time
/// units (collisions per particle for DSMC and MD) apart: the reason names its times in those
/// units, the unit of the report's `relaxation_time` and `correlation_time`.
#[allow(clippy::too_many_arguments)]
fn verdict(
    y: &[f64],
    d: usize,
    len: usize,
    r: usize,
    (tau, span_tau, by_floor): (f64, f64, bool),
    c0: f64,
    se: f64,
    fit: &Relaxation,
    dt: f64,
) -> Option<String> {
    let n = y.len();
    let time = |samples: f64| crate::io::format::num(samples * dt);
    if len < MIN_SAMPLES {
        return Some(format!(
            "only {} after the transient (need {MIN_SAMPLES})",
            crate::io::format::count(len, "sample")
        ));
    }
    if d >= n / 2 && n >= 8 {
        return Some("the transient did not end within the first half of the run".into());
    }
    // eq. 2.8: a runaway is the most telling reason, so it comes first
    if fit.significant && fit.growing {
        return Some(format!(
            "still changing: fitted best by a growing exponential exp(t/T), T = {} collisions per particle (a runaway, or a transient much longer than the run; fit statistic {:.1})",
            time(fit.time), fit.statistic
        ));
    }
    // eq. 2.7, on the slowest integrated time of the coupled series (eq. 2.5b)
    let (span, pooled) = (len as f64 / span_tau, (r * len) as f64 / span_tau);
    if span < MIN_CORRELATION_TIMES || pooled < MIN_CORRELATION_TIMES_POOLED {
        let of = if by_floor {
            " (a fifth of its window of three relaxation times, eq. 2.5c)"
        } else if span_tau > tau {
            " (the slowest of its coupled series', eq. 2.5b)"
        } else {
            ""
        };
        return Some(format!(
            "too short for its correlation time{of}, {} collisions per particle: the stationary part spans {span:.1} correlation times per replica and {pooled:.1} pooled (need {MIN_CORRELATION_TIMES} and {MIN_CORRELATION_TIMES_POOLED})",
            time(span_tau)
        ));
    }
    // eq. 2.8-2.9
    if fit.significant {
        let spans = len as f64 / fit.time;
        if spans < MIN_RELAXATION_TIMES {
            return Some(format!(
                "too short for its relaxation time, {} collisions per particle: the stationary part spans {spans:.2} relaxation times (need {MIN_RELAXATION_TIMES})",
                time(fit.time)
            ));
        }
        let bias = fit.bias_over(d, n);
        if bias.abs() > se {
            return Some(format!(
                "the fitted transient still shifts the mean by {bias:.3e} (> its standard error {se:.3e})"
            ));
        }
    }
    let z = critical_z();
    // eq. 2.10: halves of the averaged stationary part
    let tail = &y[d..];
    let h = len / 2;
    let (ma, mb) = (mean(&tail[..h]), mean(&tail[h..]));
    let var_half = |k: usize| 2.0 * tau * c0 / (r as f64 * (k as f64 - 2.0 * tau).max(1.0));
    let comb = (var_half(h) + var_half(len - h)).sqrt();
    let scale = 1e-12 * mean(tail).abs();
    if (ma - mb).abs() > z * comb.max(scale) {
        return Some(format!(
            "drift: halves of the stationary part differ by {:.3e} (> {z:.2} combined standard errors {comb:.3e})",
            (ma - mb).abs()
        ));
    }
    // eq. 2.11: rank trend test on 16 block means, its variance inflated for the correlation
    // of neighbouring blocks
    let blocks = 16;
    let block_len = (len / blocks) as f64;
    let zt = super::trend::trend_z(tail, blocks);
    let inflate = (1.0 + 2.0 * tau / block_len.max(1.0)).sqrt();
    if zt.abs() > z * inflate {
        return Some(format!(
            "monotone trend in the stationary part (Mann-Kendall z = {zt:.1} on {blocks} block means, > {:.2})",
            z * inflate
        ));
    }
    None
}

/// Combine estimates whose series are no longer at hand: mean of means; standard error the
/// larger of the Student-t-scaled spread of the means and the combined error bars; not
/// stationary when more than half of the replicas are flagged (eq. 2.12). Prefer
/// [`analyze_replicas`], which tests the pooled series.
pub fn combine_replicas(est: &[Estimate]) -> Estimate {
    let r = est.len();
    assert!(r > 0, "combine_replicas needs at least one estimate");
    if r == 1 {
        return est[0].clone();
    }
    let rf = r as f64;
    let m = est.iter().map(|e| e.mean).sum::<f64>() / rf;
    let from_bars = (est.iter().map(|e| e.stderr * e.stderr).sum::<f64>()).sqrt() / rf;
    let var = est.iter().map(|e| (e.mean - m) * (e.mean - m)).sum::<f64>() / (rf - 1.0);
    let se = ((var / rf).sqrt() * student_factor(r)).max(from_bars);
    let bad: Vec<&Estimate> = est.iter().filter(|e| !e.stationary).collect();
    let stationary = 2 * bad.len() <= r;
    let max_of = |f: fn(&Estimate) -> f64| est.iter().map(f).fold(0.0, f64::max);
    Estimate {
        mean: m,
        stderr: se,
        start: est.iter().map(|e| e.start).max().unwrap_or(0),
        samples: est.iter().map(|e| e.samples).sum(),
        stationary,
        reason: (!stationary).then(|| {
            format!(
                "{} of {r} replicas not stationary: {}",
                bad.len(),
                bad[0].reason.clone().unwrap_or_default()
            )
        }),
        relaxation_time: max_of(|e| e.relaxation_time),
        correlation_time: max_of(|e| e.correlation_time),
        replicas: est.iter().map(|e| e.replicas.max(1)).sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use statrs::distribution::{Binomial, DiscreteCDF};

    /// The halves test (eq. 2.10) at its calibrated size, over 40 seeds: white noise
    /// (tau_int = 1/2) with a bump in its third quarter (neither a trend nor an exponential)
    /// whose halves differ by `k` combined standard errors sqrt(2 c0 / h) is flagged as a drift
    /// with probability P(|k + N(0,1)| > z), z = 3.59: 0.92 at k = 5, 0.14 at k = 2.5. Bounds
    /// (binomial, 40 seeds): at least 28 of 40 at k = 5 (expected 36.8, sd 1.7), at most 14 at
    /// k = 2.5 (expected 5.5, sd 2.2). A variance inflated 2.5-fold (found by cargo mutants:
    /// `2 tau c0` could become `(2 + tau) c0` unnoticed) flags k = 5 with probability 0.33
    /// (expected 13, sd 3), far below 28.
    #[test]
    fn halves_test_flags_drifts_at_its_calibrated_rate() {
        let n = 4000;
        let c0 = 1.0 / 12.0;
        let comb = (2.0 * c0 / (n / 2) as f64).sqrt();
        let flagged = |k: f64| -> usize {
            (0..40u64)
                .filter(|&seed| {
                    // the second half's mean is half the bump
                    let total = 2.0 * k * comb;
                    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
                    let y: Vec<f64> = (0..n)
                        .map(|i| {
                            let bump = if (n / 2..3 * n / 4).contains(&i) {
                                total
                            } else {
                                0.0
                            };
                            // offset 1: a relative floor on the error (`scale`) must stay negligible
                            1.0 + bump + rng.random::<f64>() - 0.5
                        })
                        .collect();
                    analyze(&y)
                        .reason
                        .as_deref()
                        .is_some_and(|r| r.starts_with("drift"))
                })
                .count()
        };
        let (five, half) = (flagged(5.0), flagged(2.5));
        assert!(five >= 28, "k = 5 flagged in {five} of 40");
        assert!(half <= 14, "k = 2.5 flagged in {half} of 40");
    }

    /// Replicas whose means differ by more than their noise allows: the error bar is at
    /// least the Student-t spread of the replica means (eq. 2.6), here sd 0.129 / sqrt(4) x
    /// t-factor, far above the 1e-3 noise of each series (found by cargo mutants: a variance
    /// of the means summed as (v - m) + (v - m), i.e. zero, went unnoticed).
    #[test]
    fn the_error_bar_includes_the_spread_of_replica_means() {
        let series: Vec<Vec<f64>> = (0..4u64)
            .map(|k| {
                let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(k);
                (0..2000)
                    .map(|_| 1.0 + 0.1 * k as f64 + 1e-3 * (rng.random::<f64>() - 0.5))
                    .collect()
            })
            .collect();
        let refs: Vec<&[f64]> = series.iter().map(|s| s.as_slice()).collect();
        let e = analyze_replicas(&refs, 1.0);
        let spread = (0.05f64 / 3.0).sqrt() / 2.0 * student_factor(4);
        assert!((e.mean - 1.15).abs() < 1e-3, "{e:?}");
        assert!(e.stderr >= spread * (1.0 - 1e-3), "{} < {spread}", e.stderr);
    }

    /// The pooled span (eq. 2.7) counts correlation times, len / tau: white noise (tau = 1/2)
    /// of 80 samples spans about 160 > 100 and passes, in at least 17 of 20 seeds (each check
    /// has a 0.1 % false-alarm rate; tau's estimate scatters by about 15 % at this length), and a
    /// span counted as len x tau (40, found by cargo mutants) would fail them all.
    #[test]
    fn short_white_noise_spans_enough_correlation_times() {
        let passed = (0..20u64)
            .filter(|&seed| {
                let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
                let y: Vec<f64> = (0..80).map(|_| rng.random::<f64>()).collect();
                analyze(&y).stationary
            })
            .count();
        assert!(passed >= 17, "{passed} of 20");
    }

    /// Pooled, 8 short replicas of 40 white-noise samples span 8 x 40 / (1/2) = 640
    /// correlation times (eq. 2.7 asks 100 pooled, 10 each): they pass as often as one series
    /// of 80 (above), not flagged as too short (found by cargo mutants: a pooled span counted
    /// as (R + len) / tau, here ~ 96, went unnoticed).
    #[test]
    fn short_replicas_pool_their_correlation_times() {
        let passed = (0..20u64)
            .filter(|&seed| {
                let xs: Vec<Vec<f64>> = (0..8u64)
                    .map(|k| {
                        let mut rng =
                            rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(40 * seed + k);
                        (0..40).map(|_| rng.random::<f64>()).collect()
                    })
                    .collect();
                let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
                analyze_replicas(&refs, 1.0).stationary
            })
            .count();
        assert!(passed >= 17, "{passed} of 20");
    }

    /// Long series are averaged in blocks of `b` samples (eq. 2.1), but `start` and `samples`
    /// are reported in samples: the used part runs from `start` to the end of each replica, so
    /// `start + samples / replicas` is the series length to within one block (found by cargo
    /// mutants: `start` was never checked with blocks larger than one sample).
    #[test]
    fn start_and_samples_are_counted_in_samples_when_blocked() {
        let n = 3 * MAX_POINTS + 7;
        let b = n.div_ceil(MAX_POINTS);
        let series = |seed: u64| -> Vec<f64> {
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
            (0..n)
                .map(|k| {
                    1.0 + 2.0 * (-(k as f64) / 2000.0).exp() + 0.05 * (rng.random::<f64>() - 0.5)
                })
                .collect()
        };
        let (a, c) = (series(1), series(2));
        let e = analyze_replicas(&[&a, &c], 1.0);
        assert!(b > 1 && e.start > 4 * b, "{e:?}");
        assert_eq!(e.start % b, 0, "{e:?}");
        let end = e.start + e.samples / 2;
        assert!(
            end <= n && n - end < b,
            "start {} + used {} vs {n}",
            e.start,
            e.samples / 2
        );
        // the transient is cut: the mean is the limit 1 within a few errors of the tail noise
        assert!((e.mean - 1.0).abs() < 0.01, "{e:?}");
    }

    /// AR(1) noise with unit-variance-uniform innovations; starts in the stationary state.
    fn ar1(n: usize, phi: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut x = 0.0;
        let v: Vec<f64> = (0..n + 20 * (1.0 / (1.0 - phi)) as usize)
            .map(|_| {
                x = phi * x + (rng.random::<f64>() - 0.5);
                x
            })
            .collect();
        v[v.len() - n..].to_vec()
    }

    /// Largest flag count compatible with a false-alarm rate `p` over `n` trials: the
    /// `1 - 1e-4` quantile of Binomial(n, p).
    fn max_flags(n: u64, p: f64) -> u64 {
        let b = Binomial::new(p, n).unwrap();
        (0..=n).find(|&k| b.cdf(k) >= 1.0 - 1e-4).unwrap()
    }

    /// The false-alarm bound: stationary AR(1) series (tau_int = 9.5 samples, 4000 samples,
    /// 420 correlation times) are flagged at a rate below 1 % (the nominal rate of the three
    /// random tests is FALSE_ALARM = 0.1 %; the rest is left for the estimated tau and c0),
    /// both alone and pooled over 4 replicas; the error bar is honest: the rms of
    /// (mean - 0)/stderr is 1 within 25 % (the error bar itself is uncertain by <= 33 % at the
    /// span bound, eq. 2.7, and by ~10 % here).
    #[test]
    fn stationary_series_are_rarely_flagged_and_error_bars_are_honest() {
        let trials = 300u64;
        for r in [1usize, 4] {
            let (mut flags, mut z2) = (0u64, 0.0);
            for t in 0..trials {
                let xs: Vec<Vec<f64>> = (0..r)
                    .map(|k| ar1(4000, 0.9, 1000 * t + k as u64))
                    .collect();
                let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
                let e = analyze_replicas(&refs, 1.0);
                flags += !e.stationary as u64;
                z2 += (e.mean / e.stderr).powi(2);
            }
            let rms = (z2 / trials as f64).sqrt();
            assert!(
                flags <= max_flags(trials, 0.01),
                "{r} replicas: {flags} of {trials} stationary series flagged"
            );
            assert!(rms > 0.75 && rms < 1.25, "{r} replicas: rms z {rms}");
        }
    }

    /// Eq. 2.5c on a two-timescale autocorrelation (observables.md 2.13c): a fast AR(1)
    /// (phi 0.6, 90 % of the variance) plus a small slow AR(1) of time T = 100 samples (10 %),
    /// seen relaxing from 2 (17 slow sd) in a transient, 8000 samples (~75 T after the cut).
    /// tau_int = 1.85 + 9.95 = 11.8 samples; Sokal's window (eq. 2.5) stops at W ~ 18 with
    /// tau ~ 3.5 (a bar 1.8x short alone); blocking (the largest level with >= 16 blocks,
    /// <= 2.6 T) makes up part, and main's bar is still short: rms z 1.28 measured, outside
    /// the bound. The window floored at 3 T with the bias correction of 2.5b(i): 1.14, within
    /// rms z = 1 +- 3 / sqrt(2 M) for M = 200 series (the sd of an rms of M standard normals is
    /// ~ 1 / sqrt(2 M), 0.05). Injecting a 2 % error (the truth 1.02 for 1, ~1 standard error)
    /// gives 1.53 and fails.
    #[test]
    fn a_slow_mode_seen_in_the_transient_widens_the_window() {
        let (m, n, slow_t) = (200u64, 8000usize, 100.0f64);
        let (phi_f, phi_s) = (0.6f64, (-1.0 / slow_t).exp());
        let mut z2 = 0.0;
        for seed in 0..m {
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7000 + seed);
            let (mut f, mut s) = (0.0f64, 2.0f64);
            for _ in 0..50 {
                f = phi_f * f + rng.random::<f64>() - 0.5;
            }
            let x: Vec<f64> = (0..n)
                .map(|_| {
                    f = phi_f * f + rng.random::<f64>() - 0.5;
                    s = phi_s * s + 0.0588 * (rng.random::<f64>() - 0.5);
                    1.0 + f + s
                })
                .collect();
            let e = analyze(&x);
            z2 += ((e.mean - 1.0) / e.stderr).powi(2);
        }
        let rms = (z2 / m as f64).sqrt();
        let tol = 3.0 / (2.0 * m as f64).sqrt();
        assert!((rms - 1.0).abs() < tol, "rms z {rms} (tolerance {tol})");
    }

    /// Issue 11 item 3 (MD, sigma1/sigma2 = 1.2): a ratio still rising from 1.5 towards 1.98
    /// with correlation time ~100 samples, run for 200 samples: passes the old halves test,
    /// must be flagged. Likewise a ratio relaxing over 1000 samples from 1 towards 13.8 seen
    /// for 400 samples (fig2a at 1.4), with 5 % noise of correlation time 20.
    #[test]
    fn slow_drifts_of_issue_11_are_not_stationary() {
        for seed in 0..50 {
            let noise = ar1(200, 0.99, seed);
            let x: Vec<f64> = noise
                .iter()
                .enumerate()
                .map(|(k, v)| 1.98 - 0.6 * (-(k as f64) / 300.0).exp() + 0.05 * v)
                .collect();
            let e = analyze(&x);
            assert!(!e.stationary, "seed {seed}: {e:?}");
            let noise = ar1(400, 0.95, 100 + seed);
            let x: Vec<f64> = noise
                .iter()
                .enumerate()
                .map(|(k, v)| {
                    let m = 13.8 - 12.8 * (-(k as f64) / 1000.0).exp();
                    m * (1.0 + 0.05 * v)
                })
                .collect();
            let e = analyze_replicas(&[&x, &x.iter().map(|v| v * 1.01).collect::<Vec<_>>()], 1.0);
            assert!(!e.stationary, "seed {seed}: {e:?}");
        }
    }

    /// A converged run with a transient: the relaxation time is measured (within the grid
    /// step and the noise, 25 %), the transient is cut and the mean is right within 4 sigma.
    #[test]
    fn transient_is_measured_and_cut() {
        let mut flagged = 0;
        for seed in 0..20 {
            let xs: Vec<Vec<f64>> = (0..4)
                .map(|k| {
                    ar1(4000, 0.5, 50 * seed + k)
                        .iter()
                        .enumerate()
                        .map(|(t, v)| v + 5.0 * (-(t as f64) / 60.0).exp())
                        .collect()
                })
                .collect();
            let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
            let e = analyze_replicas(&refs, 0.5);
            flagged += !e.stationary as u64;
            assert!(e.mean.abs() < 4.0 * e.stderr, "{e:?}");
            // times in the series' unit: 0.5 per sample
            assert!((e.relaxation_time / 30.0 - 1.0).abs() < 0.25, "{e:?}");
            assert!(e.start as f64 > 3.0 * 60.0, "{e:?}");
        }
        assert!(flagged <= max_flags(20, 0.01));
    }

    /// The transient fit sees the noise of the replica average, variance c0/R (eq. 2.4b), not
    /// that of one replica: 16 replicas of white noise (variance 1/12) with a transient
    /// 0.4 exp(-t/60). Its explained sum of squares ~ 0.4^2 x 60/2 = 4.8 over 2 x 1/2 x
    /// (1/12)/16 gives a fit statistic ~ 900 (significant, chi-square(3) quantile ~ 18); with
    /// the noise variance taken R^2 = 256 times too large (found by cargo mutants: `c0 * R`
    /// for `c0 / R`) it is ~ 3.5, and the transient goes unseen. Relaxation time within 25 %
    /// (grid step 18 % and noise, as above), every seed.
    #[test]
    fn transient_fit_uses_the_noise_of_the_replica_average() {
        for seed in 0..6u64 {
            let xs: Vec<Vec<f64>> = (0..16u64)
                .map(|k| {
                    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(100 * seed + k);
                    (0..4000)
                        .map(|t| rng.random::<f64>() - 0.5 + 0.4 * (-(t as f64) / 60.0).exp())
                        .collect()
                })
                .collect();
            let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
            let e = analyze_replicas(&refs, 1.0);
            assert!((e.relaxation_time / 60.0 - 1.0).abs() < 0.25, "{e:?}");
            assert!(e.start > 60, "{e:?}");
        }
    }

    #[test]
    fn runaway_is_not_stationary() {
        let noise = ar1(2000, 0.5, 9);
        let g: Vec<f64> = noise
            .iter()
            .enumerate()
            .map(|(k, v)| (k as f64 / 50.0).exp() * (1.0 + 0.5 * v))
            .collect();
        let e = analyze(&g);
        assert!(!e.stationary);
        // named as what it is (eq. 2.8), and a runaway is not cut like a decaying transient
        // (eq. 2.2 cuts only for a decay; found by cargo mutants: `significant && !growing &&
        // |a| > se` as `(significant && !growing) || |a| > se` cut the runaway too)
        let why = e.reason.as_deref().unwrap_or_default();
        assert!(why.starts_with("still changing"), "{e:?}");
        assert_eq!(e.start, mser_truncation(&g), "{e:?}");
        // its growth time in the series' time unit, as relaxation_time is (it was in samples
        // of the blocked series): samples 0.5 apart, exp(k/50) grows by e in 25 units
        let e = analyze_replicas(&[&g], 0.5);
        let why = e.reason.as_deref().unwrap_or_default();
        let t: f64 = why
            .split("T = ")
            .nth(1)
            .and_then(|t| t.split(" collisions per particle").next())
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("no T in {why}"));
        assert!((t / 25.0 - 1.0).abs() < 0.25, "{why}");
    }

    fn est(mean: f64, stderr: f64, stationary: bool) -> Estimate {
        Estimate {
            mean,
            stderr,
            start: 3,
            samples: 100,
            stationary,
            reason: (!stationary).then(|| "drift".into()),
            relaxation_time: 1.0,
            correlation_time: 2.0,
            replicas: 1,
        }
    }

    #[test]
    fn combine_replicas_pools_means_errors_and_verdicts() {
        // spread of {1, 2, 3}: sd 1, se 1/sqrt(3), times t_2(0.8413) = 1.3213
        let e = combine_replicas(&[
            est(1.0, 0.01, true),
            est(2.0, 0.01, true),
            est(3.0, 0.01, false),
        ]);
        assert_eq!(e.mean, 2.0);
        assert!(
            (e.stderr - 1.3213 / 3f64.sqrt()).abs() < 1e-3,
            "{}",
            e.stderr
        );
        assert!(e.stationary, "one of three flagged is not a majority");
        assert_eq!((e.samples, e.replicas, e.start), (300, 3, 3));
        // identical means: the combined bars, sqrt(3) 0.3 / 3
        let e = combine_replicas(&[
            est(1.0, 0.3, false),
            est(1.0, 0.3, false),
            est(1.0, 0.3, true),
        ]);
        assert!((e.stderr - 0.3 / 3f64.sqrt()).abs() < 1e-12);
        assert!(!e.stationary && e.reason.unwrap().starts_with("2 of 3"));
        assert_eq!(
            combine_replicas(&[est(5.0, 1.0, false)]),
            est(5.0, 1.0, false)
        );
    }

    #[test]
    fn missing_and_non_finite_input_is_no_estimate() {
        assert_eq!(analyze(&[]).reason.as_deref(), Some("no samples"));
        assert_eq!(
            analyze_replicas(&[], 1.0).reason.as_deref(),
            Some("no samples")
        );
        let e = analyze(&[1.0, f64::NAN, 2.0]);
        assert!(!e.stationary && e.mean.is_nan());
        assert_eq!(e.reason.as_deref(), Some("non-finite samples"));
        assert_eq!(student_factor(1), f64::INFINITY);
        assert_eq!(student_factor(0), f64::INFINITY);
        let short = analyze(&[1.0; 10]);
        assert!(!short.stationary && short.reason.unwrap().starts_with("only"));
    }

    #[test]
    fn student_factor_is_t_quantile() {
        assert!((student_factor(2) - 1.8373).abs() < 1e-3);
        assert!((student_factor(1000) - 1.0).abs() < 2e-3);
        assert!((critical_z() - 3.5877).abs() < 1e-3);
    }
}
