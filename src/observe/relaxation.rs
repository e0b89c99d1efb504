//! The transient's relaxation time measured from the data (derivations/observables.md eq. 2.4):
//! least-squares fit of `y(t) = c + a exp(-t/T)` (a decay) or `c + a exp(+t/T)` (a runaway) to
//! the replica-averaged series, on a geometric grid of `T`, with a significance test against a
//! constant that accounts for the correlation of the noise.

use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Fitted exponential mode of a series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxation {
    /// e-folding time in samples.
    pub time: f64,
    /// Amplitude `a` (value of the mode at `t = 0`, or at the last sample for a runaway).
    pub amplitude: f64,
    /// Stationary value `c` of the fit.
    pub limit: f64,
    /// `exp(+t/T)` fitted better than any decay.
    pub growing: bool,
    /// Explained sum of squares over `2 tau_int` times the noise variance (eq. 2.4b).
    pub statistic: f64,
    /// The mode is significant at the level asked.
    pub significant: bool,
}

impl Relaxation {
    /// Mean of the fitted mode over samples `[d, n)`: the bias a transient still present there
    /// gives the stationary mean.
    pub fn bias_over(&self, d: usize, n: usize) -> f64 {
        if !self.significant || n <= d {
            return 0.0;
        }
        let s: f64 = (d..n).map(|k| self.mode(k as f64, n)).sum();
        s / (n - d) as f64
    }

    fn mode(&self, t: f64, n: usize) -> f64 {
        if self.growing {
            self.amplitude * ((t - (n - 1) as f64) / self.time).exp()
        } else {
            self.amplitude * (-t / self.time).exp()
        }
    }
}

/// Grid points of `T` per factor e.
const GRID_PER_E: f64 = 6.0;

/// Fit the mode to `y` (samples at t = 0, 1, ...). `noise_var` is the variance of one sample
/// of `y` about its stationary value, `tau` its integrated autocorrelation time (samples);
/// the mode is `significant` when the explained sum of squares over `2 tau noise_var` exceeds
/// the `1 - level` quantile of chi-square with 3 degrees of freedom (two linear parameters and
/// the best of the grid of `T`, eq. 2.4b).
pub fn fit(y: &[f64], noise_var: f64, tau: f64, level: f64) -> Relaxation {
    let n = y.len();
    let none = Relaxation {
        time: 0.0,
        amplitude: 0.0,
        limit: if n > 0 {
            super::series::mean(y)
        } else {
            f64::NAN
        },
        growing: false,
        statistic: 0.0,
        significant: false,
    };
    if n < 8 {
        return none;
    }
    let nf = n as f64;
    let ym = super::series::mean(y);
    let (t_min, t_max) = (0.5f64, 100.0 * nf);
    let steps = ((t_max / t_min).ln() * GRID_PER_E).ceil() as usize;
    let mut best = none;
    let mut best_ess = 0.0;
    for growing in [false, true] {
        for j in 0..=steps {
            let time = t_min * (j as f64 / GRID_PER_E).exp();
            // e_k = exp(-k/T) (decay) or exp((k - n + 1)/T) (runaway), by recurrence
            let r = (-1.0 / time).exp();
            let basis = |f: &mut dyn FnMut(usize, f64)| {
                let mut ek = 1.0;
                for i in 0..n {
                    let k = if growing { n - 1 - i } else { i };
                    f(k, ek);
                    ek *= r;
                }
            };
            let mut sum = 0.0;
            basis(&mut |_, ek| sum += ek);
            let em = sum / nf;
            let (mut see, mut sey) = (0.0, 0.0);
            basis(&mut |k, ek| {
                let de = ek - em;
                see += de * de;
                sey += de * (y[k] - ym);
            });
            if see <= 0.0 {
                continue;
            }
            let a = sey / see;
            let ess = a * a * see; // explained sum of squares
            if ess > best_ess {
                best_ess = ess;
                best = Relaxation {
                    time,
                    amplitude: a,
                    limit: ym - a * em,
                    growing,
                    statistic: 0.0,
                    significant: false,
                };
            }
        }
    }
    let scale = 2.0 * tau.max(0.5) * noise_var;
    best.statistic = if scale > 0.0 {
        best_ess / scale
    } else if best_ess > 0.0 {
        f64::INFINITY
    } else {
        0.0
    };
    let crit = ChiSquared::new(3.0)
        .expect("3 degrees of freedom")
        .inverse_cdf(1.0 - level);
    best.significant = best.statistic > crit;
    if !best.significant {
        return Relaxation {
            statistic: best.statistic,
            ..none
        };
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bias a fitted mode leaves over `[d, n)` is the mean of the mode there, in closed form
    /// for both a decay `a exp(-t/T)` and a runaway `a exp((t - (n-1))/T)` (found by cargo
    /// mutants: the runaway branch was untested).
    #[test]
    fn bias_over_is_the_mean_of_the_mode() {
        let (a, time, n, d) = (0.3, 7.0, 50usize, 10usize);
        for growing in [false, true] {
            let r = Relaxation {
                time,
                amplitude: a,
                limit: 1.0,
                growing,
                statistic: 100.0,
                significant: true,
            };
            let exact: f64 = (d..n)
                .map(|k| {
                    let t = k as f64;
                    if growing {
                        a * ((t - (n - 1) as f64) / time).exp()
                    } else {
                        a * (-t / time).exp()
                    }
                })
                .sum::<f64>()
                / (n - d) as f64;
            // geometric series in closed form, an independent route
            let q: f64 = if growing {
                (1.0 / time).exp()
            } else {
                (-1.0 / time).exp()
            };
            let first = if growing {
                a * ((d as f64 - (n - 1) as f64) / time).exp()
            } else {
                a * (-(d as f64) / time).exp()
            };
            let closed = first * (q.powi((n - d) as i32) - 1.0) / (q - 1.0) / (n - d) as f64;
            assert!((exact - closed).abs() < 1e-12);
            assert!(
                (r.bias_over(d, n) - closed).abs() < 1e-12,
                "growing {growing}"
            );
            let quiet = Relaxation {
                significant: false,
                ..r
            };
            assert_eq!(quiet.bias_over(d, n), 0.0);
        }
    }
    use rand::{RngExt, SeedableRng};

    /// Calibration of the fit statistic (eq. 2.4b): for white noise of variance v (tau = 1/2)
    /// the explained sum of squares of the best mode is of the order of a few v (a maximum over
    /// the grid of chi-square(1)-like variables), so the statistic ESS / (2 tau v) averages a
    /// few units over 40 seeds (3.6 measured; asserted between 1 and 10). A scale off by an order of magnitude
    /// (found by cargo mutants: `2 tau v` as `2 tau + v`, 13 times too large) fails it.
    #[test]
    fn the_fit_statistic_of_white_noise_is_of_order_one() {
        let v = 1.0 / 12.0;
        let mean_stat = (0..40u64)
            .map(|seed| {
                let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
                let y: Vec<f64> = (0..2000).map(|_| rng.random::<f64>()).collect();
                fit(&y, v, 0.5, 1e-3).statistic
            })
            .sum::<f64>()
            / 40.0;
        assert!(
            (1.0..10.0).contains(&mean_stat),
            "mean statistic {mean_stat}"
        );
    }

    #[test]
    fn recovers_the_time_of_an_exponential_approach() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        // white noise of variance 1/12 * 0.01; grid spacing is a factor e^(1/6) = 1.18
        let y: Vec<f64> = (0..2000)
            .map(|k| 1.0 - 0.8 * (-(k as f64) / 150.0).exp() + 0.1 * (rng.random::<f64>() - 0.5))
            .collect();
        let r = fit(&y, 0.01 / 12.0, 0.5, 1e-3);
        assert!(r.significant && !r.growing);
        assert!((r.time / 150.0 - 1.0).abs() < 0.2, "T {}", r.time);
        assert!((r.limit - 1.0).abs() < 0.01);
    }

    #[test]
    fn a_runaway_is_growing_and_noise_is_not_significant() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(4);
        let noise: Vec<f64> = (0..1000).map(|_| rng.random::<f64>() - 0.5).collect();
        let r = fit(&noise, 1.0 / 12.0, 0.5, 1e-3);
        assert!(!r.significant, "{r:?}");
        let g: Vec<f64> = noise
            .iter()
            .enumerate()
            .map(|(k, v)| (k as f64 / 100.0).exp() + v)
            .collect();
        let r = fit(&g, 1.0 / 12.0, 0.5, 1e-3);
        assert!(r.significant && r.growing, "{r:?}");
    }
}
