//! Estimators on blocked histograms (derivations/observables.md §4): ratio means with
//! batch-means errors (eq. 4.3), the maximum-likelihood tail exponent (Hill) and decay rate
//! above a grid edge (eqs. 4.5-4.6), and their values for a Maxwellian, whose `c^2` and `w^2`
//! are Gamma(3/2, 1) variables (eq. 4.4).

use statrs::function::erf::erfc;
use std::f64::consts::PI;

/// A ratio `sum_b num_b / sum_b den_b` over blocks, with its batch-means standard error
/// (eq. 4.3): `se^2 = B/(B-1) sum_b (num_b - r den_b)^2 / (sum_b den_b)^2`, the delta-method
/// variance of a ratio of block sums. Blocks longer than the correlation time of the
/// summands make it correlation-aware. NaN mean for `sum den = 0`; NaN error for fewer than
/// two blocks.
pub fn ratio(blocks: impl Iterator<Item = (f64, f64)> + Clone) -> (f64, f64) {
    let (num, den, nb) = blocks
        .clone()
        .fold((0.0, 0.0, 0usize), |(a, b, n), (x, y)| {
            (a + x, b + y, n + 1)
        });
    if den == 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let r = num / den;
    if nb < 2 {
        return (r, f64::NAN);
    }
    let ss: f64 = blocks.map(|(x, y)| (x - r * y).powi(2)).sum();
    let b = nb as f64;
    (r, (b / (b - 1.0) * ss).sqrt() / den.abs())
}

/// Fewest blocks a blocking level of [`ratio_blocked`] may have.
pub const MIN_BLOCKS: usize = 16;

/// [`ratio`] over the blocks of several independent runs (`groups`, each in time order), its
/// error the largest over blocking levels (eq. 4.3b): the blocks of each run merged pairwise
/// level after level while at least [`MIN_BLOCKS`] remain in all (Flyvbjerg-Petersen), so a
/// correlation time longer than one block still shows.
pub fn ratio_blocked(groups: &[Vec<(f64, f64)>]) -> (f64, f64) {
    let mut g: Vec<Vec<(f64, f64)>> = groups.to_vec();
    let (r, mut err) = ratio(g.iter().flatten().copied());
    loop {
        if g.iter().all(|v| v.len() < 2) {
            return (r, err);
        }
        g = g
            .iter()
            .map(|v| {
                v.chunks(2)
                    .map(|c| c.iter().fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1)))
                    .collect()
            })
            .collect();
        if g.iter().map(Vec::len).sum::<usize>() < MIN_BLOCKS {
            return (r, err);
        }
        err = larger(err, ratio(g.iter().flatten().copied()).1);
    }
}

/// The larger of two error bars, ignoring a NaN one.
pub fn larger(a: f64, b: f64) -> f64 {
    if a.is_nan() {
        b
    } else if b.is_nan() {
        a
    } else {
        a.max(b)
    }
}

/// A maximum-likelihood tail fit above a threshold (eqs. 4.5-4.6).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TailFit {
    /// The estimate (exponent `k` of `P(x > y) ~ y^-k`, or rate `lambda` of `~ e^{-lambda y}`).
    pub value: f64,
    /// Its standard error: the larger of the independent-sample error `value/sqrt(n)` and the
    /// batch-means error (eq. 4.3) of the ratio that defines it.
    pub err: f64,
    /// Number of independent samples the error corresponds to, `(value/err)^2 <= n`.
    pub n_eff: f64,
}

/// Fit from per-block tail counts `m_b` and statistics `s_b` (sum of `ln(x/u)` for Hill, of
/// `x - u` for the rate) of the samples above the threshold: `value = sum m / sum s`.
pub fn tail_fit(groups: &[Vec<(f64, f64)>]) -> TailFit {
    let n: f64 = groups.iter().flatten().map(|(m, _)| m).sum();
    let (value, batch) = ratio_blocked(groups);
    let err = larger(value / n.sqrt(), batch);
    TailFit {
        value,
        err,
        n_eff: (value / err).powi(2),
    }
}

/// Survival function of a Maxwellian's `c^2` (or `w^2`) in 3D, `Q(3/2, x)` (eq. 4.4):
/// `erfc(sqrt x) + 2 sqrt(x/pi) e^-x`.
pub fn maxwellian_survival(x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    erfc(x.sqrt()) + 2.0 * (x / PI).sqrt() * (-x).exp()
}

/// Density of a Maxwellian's `c^2` in 3D, `2 sqrt(x/pi) e^-x` (eq. 4.4).
pub fn maxwellian_density(x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    2.0 * (x / PI).sqrt() * (-x).exp()
}

/// What the Hill estimator converges to above `u` for a Maxwellian (eq. 4.5b):
/// `S(u) / int_u^inf S(x)/x dx`, the integral as `int_0^inf S(u e^t) dt` by Simpson's rule.
pub fn maxwellian_hill(u: f64) -> f64 {
    let top = (1.0 + 60.0 / u).ln();
    let n = 4000;
    let h = top / n as f64;
    let f = |t: f64| maxwellian_survival(u * t.exp());
    let mut s = f(0.0) + f(top);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    maxwellian_survival(u) / (s * h / 3.0)
}

/// What the decay-rate estimator converges to above `u` for a Maxwellian (eq. 4.6b):
/// `S(u) / int_u^inf S = S(u) / ((3/2 - u) S(u) + 2 u^{3/2} e^-u / sqrt(pi))`.
pub fn maxwellian_rate(u: f64) -> f64 {
    let s = maxwellian_survival(u);
    s / ((1.5 - u) * s + 2.0 * u.powf(1.5) * (-u).exp() / PI.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Maxwellian references against their definitions: the density is minus the
    /// derivative of the survival function, the mean of Gamma(3/2) is 3/2 (the rate's
    /// integral at u = 0), and the Hill limit matches a direct quadrature of S(x)/x.
    #[test]
    fn maxwellian_references_are_consistent() {
        for x in [0.01, 0.3, 1.0, 2.5, 7.0, 15.0] {
            let h = 1e-5 * x;
            let d = -(maxwellian_survival(x + h) - maxwellian_survival(x - h)) / (2.0 * h);
            assert!((d / maxwellian_density(x) - 1.0).abs() < 1e-7, "x {x}");
        }
        assert!((maxwellian_rate(0.0) - 1.0 / 1.5).abs() < 1e-15);
        // rate -> 1 - 1/(2u) + ... for large u (S ~ 2 sqrt(u/pi) e^-u (1 + 1/(2u)))
        let u = 30.0;
        assert!((maxwellian_rate(u) - (1.0 - 0.5 / u)).abs() < 1.0 / u / u);
        // direct trapezoid on a fine linear grid
        let u = 2.0;
        let (mut s, h) = (0.0, 1e-4);
        let mut x = u;
        while x < u + 60.0 {
            s += 0.5 * h * (maxwellian_survival(x) / x + maxwellian_survival(x + h) / (x + h));
            x += h;
        }
        let k = maxwellian_survival(u) / s;
        assert!((maxwellian_hill(u) / k - 1.0).abs() < 1e-6, "{k}");
    }

    /// The batch-means ratio error of independent blocks against its exact value: blocks
    /// (num, den) = (r den + e_b, den) with den = 1 and e_b = +-1 give se = sqrt(B/(B-1) B)/B.
    #[test]
    fn ratio_error_of_known_blocks() {
        let b: Vec<(f64, f64)> = (0..10)
            .map(|i| (2.0 + if i % 2 == 0 { 1.0 } else { -1.0 }, 1.0))
            .collect();
        let (r, se) = ratio(b.iter().copied());
        assert_eq!(r, 2.0);
        assert!((se - (10.0f64 / 9.0 * 10.0).sqrt() / 10.0).abs() < 1e-15);
        assert!(ratio(std::iter::once((1.0, 0.0))).0.is_nan());
    }
}
