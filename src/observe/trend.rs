//! A rank test for a monotone trend left in the "stationary" part of a series
//! (derivations/dsmc.md §5, eq. 5.2): Mann-Kendall on block means.
//!
//! The drift test of [`crate::observe::analyze`] compares the halves of the stationary part
//! against their blocking errors; a series that grows without bound (e.g. exponentially)
//! inflates those errors as fast as the difference and can pass. Ranks are immune to that:
//! `S = sum_{k<l} sign(b_l - b_k)` over `B` block means, `Var S = B(B-1)(2B+5)/18` for
//! exchangeable blocks; `|S|/sqrt(Var S) > z_max` flags a trend.

/// Mann-Kendall z-score of the means of `blocks` equal blocks of `x` (0 if too short).
pub fn trend_z(x: &[f64], blocks: usize) -> f64 {
    let b = blocks.max(2);
    let len = x.len() / b;
    if len == 0 {
        return 0.0;
    }
    let means: Vec<f64> = x
        .chunks_exact(len)
        .take(b)
        .map(|c| c.iter().sum::<f64>() / len as f64)
        .collect();
    let mut s = 0i64;
    for k in 0..b {
        for l in k + 1..b {
            s += (means[l] > means[k]) as i64 - (means[l] < means[k]) as i64;
        }
    }
    let bf = b as f64;
    let var = bf * (bf - 1.0) * (2.0 * bf + 5.0) / 18.0;
    s as f64 / var.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::analyze_with_trend;
    use rand::{RngExt, SeedableRng};

    /// 16 increasing block means: S = 16 * 15 / 2 = 120, Var S = 16 * 15 * 37 / 18.
    #[test]
    fn monotone_blocks_give_the_largest_score() {
        let up: Vec<f64> = (0..160).map(|k| k as f64).collect();
        let z = 120.0 / (16.0f64 * 15.0 * 37.0 / 18.0).sqrt();
        assert!((trend_z(&up, 16) - z).abs() < 1e-12);
        let down: Vec<f64> = up.iter().rev().copied().collect();
        assert!((trend_z(&down, 16) + z).abs() < 1e-12);
        assert_eq!(trend_z(&[1.0; 100], 16), 0.0, "ties count zero");
        assert_eq!(trend_z(&up[..10], 16), 0.0, "shorter than the blocks");
        // at least two blocks: 1 block means 2
        assert!((trend_z(&[0.0, 1.0], 1) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn exponential_growth_is_a_trend_and_noise_is_not() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
        let noise: Vec<f64> = (0..2000).map(|_| rng.random::<f64>()).collect();
        assert!(trend_z(&noise, 16).abs() < 4.0);
        assert!(analyze_with_trend(&noise).stationary);
        let growth: Vec<f64> = (0..2000)
            .map(|k| (k as f64 / 50.0).exp() * (1.0 + 0.5 * noise[k]))
            .collect();
        assert!(trend_z(&growth, 16) > 5.0);
        let e = analyze_with_trend(&growth);
        assert!(!e.stationary, "{e:?}");
    }
}
