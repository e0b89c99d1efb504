//! Elementary estimators on sampled series (derivations/observables.md §2): MSER truncation,
//! Flyvbjerg-Petersen blocking, the integrated autocorrelation time pooled over replicas, and
//! block averaging of long series.

/// Mean of `x` (NaN for an empty slice).
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Blocking standard error of the mean of `x` (eq. 2.6a): the largest estimate over
/// blocking levels with at least 16 blocks; the naive error when there is no such level.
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

/// Integrated autocorrelation time, in samples, of equally long series pooled (eq. 2.5):
/// `C(t)` the autocovariance at lag `t` about each series' own mean, averaged over the
/// series; `tau = 1/2 + sum_{t=1..W} C(t)/C(0)` with Sokal's window, the first `W >= 5 tau`.
/// Returns `(tau, C(0))`; `tau >= 1/2`. Series shorter than 2 give `(0.5, 0)`.
pub fn integrated_time(series: &[&[f64]]) -> (f64, f64) {
    let (tau, c0, _) = integrated_time_window(series, 0);
    (tau.max(0.5), c0)
}

/// [`integrated_time`] with the window at least `min_window` lags (eq. 2.5b: `5 tau*`, the
/// slowest integrated time among the coupled series), at most `n - 1`; `min_window = 0` is
/// Sokal's window (eq. 2.5) exactly. Returns `(tau, C(0), W)`, `W` the window used, `tau`
/// not floored at 1/2 (a wide window's sum is corrected before it is floored, eq. 2.5b).
pub fn integrated_time_window(series: &[&[f64]], min_window: usize) -> (f64, f64, usize) {
    let n = series.iter().map(|s| s.len()).min().unwrap_or(0);
    if n < 2 {
        return (0.5, 0.0, 0);
    }
    let dev: Vec<Vec<f64>> = series
        .iter()
        .map(|s| {
            let m = mean(&s[..n]);
            s[..n].iter().map(|v| v - m).collect()
        })
        .collect();
    let nf = n as f64;
    let r = dev.len() as f64;
    let cov = |t: usize| {
        dev.iter()
            .map(|d| {
                d[..n - t]
                    .iter()
                    .zip(&d[t..])
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
            })
            .sum::<f64>()
            / (nf * r)
    };
    let c0 = cov(0);
    if c0 <= 0.0 || !c0.is_finite() {
        return (0.5, c0.max(0.0), 0);
    }
    let mut tau = 0.5;
    let mut window = n - 1;
    for t in 1..n {
        tau += cov(t) / c0;
        if t as f64 >= 5.0 * tau && t >= min_window {
            window = t;
            break;
        }
    }
    (tau, c0, window)
}

/// Standard error of the mean of `x` from its integrated autocorrelation time (eq. 2.6b):
/// `se^2 = 2 tau c0 / (n - 2 tau)` (the `n - 2 tau` undoes, to first order, the bias of `c0`
/// from subtracting the mean of correlated data). Never below the naive error.
pub fn autocorrelation_stderr(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let (tau, c0) = integrated_time(&[x]);
    let dof = (n as f64 - 2.0 * tau).max(1.0);
    (2.0 * tau * c0 / dof).sqrt()
}

/// The error bar of the mean of one series: the larger of eqs. 2.6a and 2.6b.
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

/// Means of consecutive blocks of `b` samples (a trailing partial block is dropped).
pub fn block_means(x: &[f64], b: usize) -> Vec<f64> {
    if b <= 1 {
        return x.to_vec();
    }
    x.chunks_exact(b).map(mean).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    pub(crate) fn ar1(n: usize, phi: f64, seed: u64) -> Vec<f64> {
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
        let x = ar1(n, 0.9, 7);
        let se = blocking_stderr(&x);
        assert!(
            se > 0.6 * truth && se < 1.4 * truth,
            "se {se} truth {truth}"
        );
        // naive stderr underestimates by ~ sqrt((1+phi)/(1-phi)) = 4.4
        let m = mean(&x);
        let naive =
            (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n as f64 - 1.0) / n as f64).sqrt();
        assert!(se > 3.0 * naive);
    }

    /// AR(1): tau_int = (1 + phi)/(2(1 - phi)) = 9.5 samples at phi = 0.9. Pooled over 32
    /// series of 20000 samples the relative spread of the estimate is about
    /// sqrt(2(2W+1)/N) = sqrt(22 tau/640000) = 1.8 % (W ~ 5 tau), and Sokal's window drops a
    /// tail sum_{t>W} phi^t = 0.06 (-0.7 %): 4 sigma + the tail = 8 %. A window of 5 + tau
    /// instead of 5 tau (a cargo-mutants survivor of the 32 % window this test had) stops at
    /// t = 13 and gives tau = 7.2, -24 %.
    #[test]
    fn pooled_integrated_time_of_ar1_is_right() {
        let xs: Vec<Vec<f64>> = (0..32).map(|s| ar1(20_000, 0.9, 40 + s)).collect();
        let refs: Vec<&[f64]> = xs.iter().map(|v| v.as_slice()).collect();
        let (tau, _) = integrated_time(&refs);
        assert!((tau / 9.5 - 1.0).abs() < 0.08, "tau {tau}");
    }

    /// White noise: tau_int = 1/2 exactly, so the autocorrelation error is the naive one
    /// (relative spread of the estimate ~ sqrt(2(2W+1)/N) ~ 3 % at N = 10^4; 20 % allowed).
    #[test]
    fn white_noise_has_the_naive_error_and_short_series_are_handled() {
        let x = ar1(10_000, 0.0, 11);
        let n = x.len() as f64;
        let m = mean(&x);
        let naive = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
        let (tau, c0) = integrated_time(&[&x]);
        assert!(
            (tau - 0.5).abs() < 0.1 && (c0 * 12.0 - 1.0).abs() < 0.05,
            "{tau} {c0}"
        );
        for se in [
            autocorrelation_stderr(&x),
            blocking_stderr(&x),
            stderr_of_mean(&x),
        ] {
            assert!((se / naive - 1.0).abs() < 0.2, "{se} vs {naive}");
        }
        assert_eq!(integrated_time(&[&[1.0]]), (0.5, 0.0));
        assert_eq!(autocorrelation_stderr(&[1.0]), 0.0);
        assert_eq!(blocking_stderr(&[3.0; 40]), 0.0);
        // fewer than 16 samples: the naive error sqrt(var/n), var = 1 and n = 3 for {0, 1, 2}
        let few = [0.0, 1.0, 2.0];
        assert!((blocking_stderr(&few) - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }

    /// MSER cuts an initial offset: 100 samples shifted by 10 standard deviations before 900
    /// of noise are cut (the truncation point is the end of the offset, within a few samples),
    /// and pure noise is not cut by more than a few samples.
    #[test]
    fn mser_cuts_the_initial_offset() {
        let mut x = ar1(1000, 0.0, 12);
        for v in x.iter_mut().take(100) {
            *v += 3.0;
        }
        let d = mser_truncation(&x);
        assert!((100..110).contains(&d), "cut at {d}");
        // eq. 2.1 is a variance, so a series at an offset (as every temperature ratio is) is cut
        // where it is cut at zero mean (found by cargo mutants: `s1 * s1 / m` as `s1 / s1 / m`
        // passes at zero mean and cuts nothing here)
        let shifted: Vec<f64> = x.iter().map(|v| v + 10.0).collect();
        let ds = mser_truncation(&shifted);
        assert!(
            (100..110).contains(&ds) && ds.abs_diff(d) <= 2,
            "{ds} vs {d}"
        );
        assert!(mser_truncation(&ar1(1000, 0.0, 13)) < 100);
        assert_eq!(mser_truncation(&[5.0, 1.0, 1.0]), 0, "too short to cut");
    }

    #[test]
    fn block_means_drop_the_partial_block() {
        assert_eq!(block_means(&[1.0, 3.0, 5.0, 7.0, 9.0], 2), vec![2.0, 6.0]);
        assert_eq!(block_means(&[1.0, 2.0], 1), vec![1.0, 2.0]);
    }
}
