//! End of the transient, stationary mean and a correlation-aware standard error
//! (derivations/observables.md §2).
//!
//! * Transient: MSER (White 1997): the truncation `d` minimising
//!   `sum_{k>=d} (x_k - mean_d)^2 / (n - d)^2` over `d <= n/2` (eq. 2.1).
//! * Error bar: Flyvbjerg-Petersen blocking of the stationary part; the largest estimate over
//!   blocking levels with at least 16 blocks (eq. 2.2) — conservative for correlated data.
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
    let se = blocking_stderr(tail);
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
        let (sa, sb) = (blocking_stderr(a), blocking_stderr(b));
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

/// Combine independent replica estimates: mean of means; standard error from the spread of the
/// replica means when there are at least 4, else from the individual error bars.
pub fn combine_replicas(est: &[Estimate]) -> Estimate {
    let r = est.len();
    assert!(r > 0, "combine_replicas needs at least one estimate");
    if r == 1 {
        return est[0].clone();
    }
    let rf = r as f64;
    let m = est.iter().map(|e| e.mean).sum::<f64>() / rf;
    let from_bars = (est.iter().map(|e| e.stderr * e.stderr).sum::<f64>()).sqrt() / rf;
    let se = if r >= 4 {
        let var = est.iter().map(|e| (e.mean - m) * (e.mean - m)).sum::<f64>() / (rf - 1.0);
        (var / rf).sqrt().max(from_bars * 0.5)
    } else {
        from_bars
    };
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
