//! A Monte Carlo check of a pair of closed-form rates, sized so that a 2 % error is seen
//! (shared by the 3D and 2D production-rate tests, derivations/production-rates.md §3).

/// Mean and standard error of the translational and rotational rate.
pub type McRates = ((f64, f64), (f64, f64));

/// Within `k` standard errors: `|z| < k` for both rates, with the run long enough that a 2 %
/// error of the rates' scale `|tr| + |rot|` moves z by `2k` (so it fails unless the noise goes
/// `k` sigma the other way). `mc(samples, seed)` runs the Monte Carlo; a pilot of `pilot`
/// samples sizes one longer run when needed (se ~ 1/sqrt(samples)).
pub fn assert_rates_by_mc(
    exact: (f64, f64),
    k: f64,
    pilot: usize,
    seed: u64,
    mc: impl Fn(usize, u64) -> McRates,
    what: &str,
) {
    let (tr, rot) = exact;
    let target = 0.02 * (tr.abs() + rot.abs()) / (2.0 * k);
    let mut r = mc(pilot, seed);
    let worst = r.0 .1.max(r.1 .1);
    if worst > target {
        let n = (pilot as f64 * (worst / target).powi(2) * 1.1).ceil() as usize;
        r = mc(n, seed + 1_000_000);
    }
    let ((mtr, str_), (mrot, srot)) = r;
    assert!(
        str_ <= target && srot <= target,
        "MC too noisy to see a 2 % error: {:?} (need {target})",
        r
    );
    let (z_tr, z_rot) = ((mtr - tr) / str_, (mrot - rot) / srot);
    assert!(
        z_tr.abs() < k && z_rot.abs() < k,
        "{what}: tr mc {mtr} +- {str_} exact {tr} (z {z_tr:.2}); rot mc {mrot} +- {srot} exact {rot} (z {z_rot:.2})"
    );
}

/// Sample means and their standard errors from running sums `s1 = sum x`, `s2 = sum x^2`
/// of `n` independent samples per entry.
pub fn mean_and_stderr(s1: &[f64], s2: &[f64], n: usize) -> Vec<(f64, f64)> {
    let nf = n as f64;
    s1.iter()
        .zip(s2)
        .map(|(a, b)| {
            let m = a / nf;
            (m, ((b / nf - m * m) / nf).sqrt())
        })
        .collect()
}
