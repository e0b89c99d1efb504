//! End of the transient, stationary mean and a correlation-aware standard error
//! (derivations/observables.md §2).
//!
//! * Transient: MSER (White 1997): the truncation `d` minimising
//!   `sum_{k>=d} (x_k - mean_d)^2 / (n - d)^2` over `d <= n/2` (eq. 2.1).
//! * Error bar: the larger of Flyvbjerg-Petersen blocking of the stationary part (the largest
//!   estimate over blocking levels with at least 16 blocks, eq. 2.2) and the integrated
//!   autocorrelation time with Sokal's automatic window (eq. 2.2b). Blocking alone runs out of
//!   levels when a short series is strongly correlated and then underestimates.
//! * Stationarity: the minimum must not sit at the search limit, at least 32 samples must remain,
//!   and the two halves of the stationary part must agree within 4 combined standard errors
//!   (eq. 2.3). Otherwise the estimate is flagged `stationary = false` with the reason.

use serde::Serialize;

/// A stationary estimate of a time-series mean.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Mean over the stationary part.
    pub mean: f64,
    /// Standard error of the mean, accounting for correlation.
    pub stderr: f64,
    /// Index of the first sample used.
    pub start: usize,
    /// Number of samples used.
    pub samples: usize,
    /// Whether the data look stationary.
    pub stationary: bool,
    /// Why not, when not.
    pub reason: Option<String>,
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Blocking standard error of the mean of `x` (eq. 2.2).
pub fn blocking_stderr(x: &[f64]) -> f64 {
    let mut data: Vec<f64> = x.to_vec();
    let mut best = 0.0f64;
    while data.len() >= 16 {
        let n = data.len() as f64;
        let m = mean(&data);
        let var = data.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
        best = best.max((var / n).sqrt());
        data = data.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
    }
    if best == 0.0 && x.len() > 1 {
        let m = mean(x);
        let n = x.len() as f64;
        best = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0) / n).sqrt();
    }
    best
}

/// Standard error of the mean of `x` from the integrated autocorrelation time (eq. 2.2b):
/// `tau = 1/2 + sum_{t=1..W} rho(t)` with Sokal's window, the first `W >= 5 tau`, and
/// `se^2 = 2 tau c0 / (n - 2 tau)` (`c0` the variance about the sample mean; `n - 2 tau`
/// undoes, to first order, the bias of `c0` from subtracting the mean of correlated data).
/// Never below the naive error (`tau >= 1/2`).
pub fn autocorrelation_stderr(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let m = mean(x);
    let d: Vec<f64> = x.iter().map(|v| v - m).collect();
    let nf = n as f64;
    let c0 = d.iter().map(|v| v * v).sum::<f64>() / nf;
    if c0 == 0.0 {
        return 0.0;
    }
    let mut tau = 0.5;
    for t in 1..n {
        let ct = d[..n - t]
            .iter()
            .zip(&d[t..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / nf;
        tau += ct / c0;
        if t as f64 >= 5.0 * tau {
            break;
        }
    }
    let tau = tau.max(0.5);
    let dof = (nf - 2.0 * tau).max(1.0);
    (2.0 * tau * c0 / dof).sqrt()
}

/// The error bar of the mean of `x`: the larger of eqs. 2.2 and 2.2b.
pub fn stderr_of_mean(x: &[f64]) -> f64 {
    blocking_stderr(x).max(autocorrelation_stderr(x))
}

/// MSER truncation point (eq. 2.1) over `d in [0, n/2]`.
pub fn mser_truncation(x: &[f64]) -> usize {
    let n = x.len();
    if n < 4 {
        return 0;
    }
    // suffix sums for O(n)
    let mut s1 = vec![0.0; n + 1];
    let mut s2 = vec![0.0; n + 1];
    for k in (0..n).rev() {
        s1[k] = s1[k + 1] + x[k];
        s2[k] = s2[k + 1] + x[k] * x[k];
    }
    let mut best = (f64::INFINITY, 0);
    for d in 0..=n / 2 {
        let m = (n - d) as f64;
        let ss = (s2[d] - s1[d] * s1[d] / m).max(0.0);
        let v = ss / (m * m);
        if v < best.0 {
            best = (v, d);
        }
    }
    best.1
}

/// Analyse one time series (eqs. 2.1-2.3).
pub fn analyze(x: &[f64]) -> Estimate {
    let n = x.len();
    if n == 0 || x.iter().any(|v| !v.is_finite()) {
        return Estimate {
            mean: f64::NAN,
            stderr: f64::NAN,
            start: 0,
            samples: 0,
            stationary: false,
            reason: Some(if n == 0 {
                "no samples".into()
            } else {
                "non-finite samples".into()
            }),
        };
    }
    let d = mser_truncation(x);
    let tail = &x[d..];
    let m = mean(tail);
    let se = stderr_of_mean(tail);
    let mut reason = None;
    if tail.len() < 32 {
        reason = Some(format!(
            "only {} samples after the transient (need 32)",
            tail.len()
        ));
    } else if d >= n / 2 && n >= 8 {
        reason = Some("the transient did not end within the first half of the run".into());
    } else {
        let h = tail.len() / 2;
        let (a, b) = (&tail[..h], &tail[h..]);
        let (ma, mb) = (mean(a), mean(b));
        let (sa, sb) = (stderr_of_mean(a), stderr_of_mean(b));
        let comb = (sa * sa + sb * sb).sqrt();
        if (ma - mb).abs() > 4.0 * comb.max(1e-12 * m.abs()) {
            reason = Some(format!(
                "drift: halves of the stationary part differ by {:.3e} (> 4 combined standard errors {:.3e})",
                (ma - mb).abs(),
                comb
            ));
        }
    }
    Estimate {
        mean: m,
        stderr: se,
        start: d,
        samples: tail.len(),
        stationary: reason.is_none(),
        reason,
    }
}

/// Combine independent replica estimates: mean of means; standard error the larger of the
/// spread of the replica means and the combined individual error bars (observables.md §2).
pub fn combine_replicas(est: &[Estimate]) -> Estimate {
    let r = est.len();
    assert!(r > 0, "combine_replicas needs at least one estimate");
    if r == 1 {
        return est[0].clone();
    }
    let rf = r as f64;
    let m = est.iter().map(|e| e.mean).sum::<f64>() / rf;
    let from_bars = (est.iter().map(|e| e.stderr * e.stderr).sum::<f64>()).sqrt() / rf;
    // the spread of the replica means is the one estimate that needs no model of the correlation
    // within a run; use the larger of the two (conservative: short runs with few replicas were
    // seen to give blocking errors several times too small)
    let var = est.iter().map(|e| (e.mean - m) * (e.mean - m)).sum::<f64>() / (rf - 1.0);
    let se = (var / rf).sqrt().max(from_bars);
    let bad: Vec<&Estimate> = est.iter().filter(|e| !e.stationary).collect();
    Estimate {
        mean: m,
        stderr: se,
        start: est.iter().map(|e| e.start).max().unwrap_or(0),
        samples: est.iter().map(|e| e.samples).sum(),
        stationary: bad.is_empty(),
        reason: bad.first().map(|e| {
            format!(
                "{} of {r} replicas not stationary: {}",
                bad.len(),
                e.reason.clone().unwrap_or_default()
            )
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn ar1(n: usize, phi: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut x = 0.0;
        (0..n)
            .map(|_| {
                let e: f64 = rng.random::<f64>() - 0.5;
                x = phi * x + e;
                x
            })
            .collect()
    }

    #[test]
    fn blocking_error_covers_true_error_of_correlated_series() {
        // AR(1) with phi = 0.9: true stderr of the mean ~ sigma_e/(1-phi)/sqrt(n).
        let n = 1 << 14;
        let sigma_e = (1.0f64 / 12.0).sqrt();
        let truth = sigma_e / (1.0 - 0.9) / (n as f64).sqrt();
        let se = blocking_stderr(&ar1(n, 0.9, 7));
        assert!(
            se > 0.6 * truth && se < 1.4 * truth,
            "se {se} truth {truth}"
        );
        // naive stderr underestimates by ~ sqrt((1+phi)/(1-phi)) = 4.4
        let x = ar1(n, 0.9, 7);
        let m = mean(&x);
        let naive =
            (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n as f64 - 1.0) / n as f64).sqrt();
        assert!(se > 3.0 * naive);
    }

    /// eq. 2.2b against the exact answer for AR(1): `var(mean) ~ sigma^2/n (1+phi)/(1-phi)`.
    /// Short, strongly correlated series (n = 150, tau_int = 9.5 and 19.5 samples, the
    /// situation of theta in a 300-collision DSMC or MD run) are where blocking alone falls
    /// short (median 0.57 and 0.39 of the truth, measured) and the halves test of eq. 2.3 then
    /// flags stationary data as drifting (7 % and 25 % of series).
    #[test]
    fn error_bars_of_short_correlated_series_cover_the_truth() {
        for (phi, max_flag_rate, min_ratio) in [(0.9, 0.05, 0.7), (0.95, 0.12, 0.55)] {
            let n = 150;
            let runs = 400;
            let (mut means, mut ses, mut flags) = (Vec::new(), Vec::new(), 0);
            for r in 0..runs {
                // start in the stationary state: first value at the stationary variance
                let mut x = ar1(n + 200, phi, 100 + r);
                x.drain(..200);
                means.push(mean(&x));
                ses.push(stderr_of_mean(&x));
                let h = n / 2;
                let comb = stderr_of_mean(&x[..h]).hypot(stderr_of_mean(&x[h..]));
                if (mean(&x[..h]) - mean(&x[h..])).abs() > 4.0 * comb {
                    flags += 1;
                }
            }
            let truth = (means.iter().map(|m| m * m).sum::<f64>() / runs as f64).sqrt();
            ses.sort_by(f64::total_cmp);
            let median = ses[runs as usize / 2];
            assert!(
                median > min_ratio * truth && median < 1.3 * truth,
                "phi {phi}: median se {median}, true {truth}"
            );
            let blocking_median = {
                let mut b: Vec<f64> = (0..runs)
                    .map(|r| {
                        let mut x = ar1(n + 200, phi, 100 + r);
                        x.drain(..200);
                        blocking_stderr(&x)
                    })
                    .collect();
                b.sort_by(f64::total_cmp);
                b[runs as usize / 2]
            };
            assert!(
                median > 1.2 * blocking_median,
                "phi {phi}: no gain over blocking"
            );
            assert!(
                (flags as f64) < max_flag_rate * runs as f64,
                "phi {phi}: {flags} of {runs} stationary series flagged"
            );
        }
    }

    #[test]
    fn transient_is_cut_and_drift_is_flagged() {
        let mut x = ar1(4000, 0.5, 3);
        for (k, v) in x.iter_mut().enumerate().take(500) {
            *v += 5.0 * (-(k as f64) / 60.0).exp();
        }
        let e = analyze(&x);
        assert!(e.stationary, "{:?}", e.reason);
        assert!(e.start > 100 && e.start < 1500, "start {}", e.start);
        assert!(e.mean.abs() < 4.0 * e.stderr + 0.02);
        // a slow monotone relaxation is not stationary
        let y: Vec<f64> = ar1(4000, 0.5, 4)
            .iter()
            .enumerate()
            .map(|(k, v)| 0.01 * v + (k as f64 / 4000.0))
            .collect();
        assert!(!analyze(&y).stationary);
    }
}
