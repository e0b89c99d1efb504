//! Honest error bars for one run's coupled series (derivations/observables.md eq. 2.5b): a
//! ratio whose autocorrelation has a small slow tail that follows a slower partner (tau_tr
//! following tau_rot at the rotational runaway, eq. 2.13) gets its autocorrelation bar from a
//! window of at least five times the partner's integrated time, and the span test on it; a
//! series without a slow partner keeps its bar.

use rand::{RngExt, SeedableRng};
use roughgas::observe::{analyze_coupled, analyze_replicas, integrated_time_window, Estimate};

/// AR(1) `x_t = phi x_{t-1} + e_t`, uniform innovations of variance 1/12, started in its
/// stationary state (a warm-up of 20 / (1 - phi) steps); tau_int = (1 + phi) / (2 (1 - phi)).
fn ar1(n: usize, phi: f64, rng: &mut rand_xoshiro::Xoshiro256PlusPlus) -> Vec<f64> {
    let warm = (20.0 / (1.0 - phi)) as usize;
    let mut x = 0.0;
    let v: Vec<f64> = (0..n + warm)
        .map(|_| {
            x = phi * x + (rng.random::<f64>() - 0.5);
            x
        })
        .collect();
    v[warm..].to_vec()
}

/// The phi of an AR(1) of integrated time `tau`.
fn phi_of(tau: f64) -> f64 {
    (2.0 * tau - 1.0) / (2.0 * tau + 1.0)
}

/// Samples per series: the measured runs' 8675 (observables.md eq. 2.13).
const N: usize = 8675;
/// The slow partner (tau_rot's part): tau_int 150 samples.
const TAU_SLOW: f64 = 150.0;
/// The ratio's fast noise: tau_int 2 samples.
const TAU_FAST: f64 = 2.0;
/// The slow part's share of the ratio's variance. With it, tau_int(W) of the ratio is
/// (1 - w) 2 + w (1/2 + sum_{t <= W} phi^t) = 6.3 at W = 30 and 27 at W = 1000, the measured
/// ACF of tau_tr at the runaway (observables.md eq. 2.13: 6.3 at 30, 32.7 at 1000). A fast
/// part of tau 5 cannot give 6.3 at W = 30 beside a slow part of tau >> 30: the slow part
/// alone contributes w x 27 there.
const SLOW_SHARE: f64 = 0.17;

/// One run: the ratio `r = fast + c s` and its slow partner `s` (both of mean 0).
fn coupled_pair(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let (pf, ps) = (phi_of(TAU_FAST), phi_of(TAU_SLOW));
    let fast = ar1(n, pf, &mut rng);
    let slow = ar1(n, ps, &mut rng);
    // variances of the AR(1)s: (1/12) / (1 - phi^2); c sizes the slow share
    let (vf, vs) = (1.0 / (1.0 - pf * pf), 1.0 / (1.0 - ps * ps));
    let c = (SLOW_SHARE / (1.0 - SLOW_SHARE) * vf / vs).sqrt();
    let r = fast.iter().zip(&slow).map(|(f, s)| f + c * s).collect();
    (r, slow)
}

/// `sqrt(mean (mean - 0)^2) / sqrt(mean stderr^2)` over the estimates: 1 when the bars are
/// honest (eq. 2.13's sd/rms with the truth known).
fn honesty(es: &[Estimate]) -> f64 {
    let n = es.len() as f64;
    let err2 = es.iter().map(|e| e.mean * e.mean).sum::<f64>() / n;
    let se2 = es.iter().map(|e| e.stderr * e.stderr).sum::<f64>() / n;
    (err2 / se2).sqrt()
}

const SEEDS: u64 = 160;

/// The synthetic model of eq. 2.13 over 160 seeds of 8675 samples. main's rule (the ratio's
/// window from its own Sokal time, eq. 2.5) gives bars too small: Sokal's window stops near
/// W = 36, where tau_int(W) = 7.1 against 27, and blocking (2.6a, 16 blocks of 540 samples,
/// 3.6 slow times) recovers only part of it (measured here: 1.17; the DSMC runs of eq. 2.13,
/// whose blocking had not reached its plateau, 1.53). On the same seeds the errors are the
/// same, so the ratio of the two rules' honesty is that of their rms bars: the coupled rule's
/// must be larger by more than 10 % (measured 18 %; its noise, the bars' own averaged over
/// 160 seeds, is 0.024; main's rule gives exactly 1). The coupled rule (eq. 2.5b) must be
/// honest: the numerator of `honesty` is a mean of 160 squared normal errors, relative sd
/// sqrt(2/160) = 0.11 of the square, 0.056 of the ratio; the bars' own noise (2.6b at W = 750
/// over N = 8675: relative sd sqrt(2(2W+1)/N) = 0.59 of tau per bar) averages to 0.047 of the
/// mean square, 0.024 of the ratio; the dropped tail beyond 5 tau (e^-5) is 0.5 %. Bound:
/// 1 +- 0.2 (3 sigma of the two combined, 0.061). The slow partner keeps its own rule (its
/// window is already 5x its own time): honest within 1 +- 0.3 (its per-run bar is noisier,
/// W = 5 x 150 being its own window).
#[test]
fn coupled_ratio_bars_are_honest_where_the_own_window_is_not() {
    let (mut new_r, mut old_r, mut new_s) = (Vec::new(), Vec::new(), Vec::new());
    for seed in 0..SEEDS {
        let (r, s) = coupled_pair(N, seed);
        let (_, imp) = analyze_coupled(&[], &[vec![r.clone()], vec![s.clone()]], 1.0, false);
        new_r.push(imp[0].clone());
        new_s.push(imp[1].clone());
        old_r.push(analyze_replicas(&[&r], 1.0));
        // the slowest series is its own slowest partner: eq. 2.5 exactly, unless the ratio
        // shows a significant transient whose 3T floors the window of both (eq. 2.5c; a
        // chance fit of these stationary series, seed 9)
        if imp[0].relaxation_time == 0.0 {
            assert_eq!(imp[1], analyze_replicas(&[&s], 1.0), "seed {seed}");
        }
    }
    let (h_new, h_old, h_s) = (honesty(&new_r), honesty(&old_r), honesty(&new_s));
    eprintln!("honesty: coupled rule {h_new:.3}, own window {h_old:.3}, slow partner {h_s:.3}");
    assert!(
        h_old / h_new > 1.1,
        "the coupled bars should exceed the own-window ones: {h_old} / {h_new}"
    );
    assert!((h_new - 1.0).abs() < 0.2, "coupled rule: {h_new}");
    assert!((h_s - 1.0).abs() < 0.3, "slow partner: {h_s}");
}

/// eq. 2.7 on the slowest coupled time: 4000 samples span ~27 slow times (< 100 pooled), so
/// the ratio is never stationary, and (but for another reason found first, eqs. 2.7-2.8)
/// says so naming the coupled series, although its own (Sokal) time of ~12 samples is spanned
/// ~300 times: alone (main's rule) it passes the span test. To pass, the partner's estimated
/// time (relative sd sqrt(2(2W+1)/N) = 0.87) would have to be 70 % low: at most 2 of 8.
#[test]
fn a_ratio_is_not_stationary_before_spanning_its_slowest_partner() {
    let mut named = 0;
    for seed in 0..8 {
        let (r, s) = coupled_pair(4000, 1000 + seed);
        let (_, imp) = analyze_coupled(&[], &[vec![r.clone()], vec![s]], 1.0, false);
        assert!(!imp[0].stationary, "seed {seed}: {:?}", imp[0]);
        let why = imp[0].reason.as_deref().unwrap_or_default();
        named += why.starts_with("too short for its correlation time (the slowest of its coupled")
            as usize;
        let alone = analyze_replicas(&[&r], 1.0);
        assert!(
            !alone
                .reason
                .as_deref()
                .unwrap_or_default()
                .starts_with("too short"),
            "{alone:?}"
        );
    }
    assert!(named >= 6, "{named} of 8 named the coupled span");
}

/// A series without a slow partner keeps its bar. (a) Alone, or beside faster partners, it
/// is eq. 2.5 exactly (the same estimate, bit for bit). (b) The host's theta beside a slow
/// impurity ratio of a tracer run is not coupled to it (a tracer never acts on the host): the
/// same bits; in a mixture (the impurity acts back) it is.
/// (c) Coupled to an independent slow series (no slow tail of its own), a fast AR(1) (tau 2)
/// gets the wide window W = 750 and so a noisier bar, but no larger one: the bar's square is
/// 2 tau c0 / N with tau at W = 750 unbiased to first order (eq. 2.5b) and of the window's own
/// variance, relative sd sqrt(2(2W + 1)/N) = 0.59 per run at N = 8675, i.e. 0.047 for the mean
/// over 160 seeds. So the mean of se_new^2 / se_old^2 is 1 within 0.2 (3 sigma, and the
/// ~8 tau / N = 0.2 % bias of the own window plus the blocking floor of se_old, 2.6a), the
/// scatter of se_new / se_old at most 0.4 (half 0.59, and a third more for the approximations
/// of Sokal's formula), and the bars are not too small: honesty above 0.7 (3.5 x 0.056 below
/// the 1/sqrt(1.2) the largest allowed inflation gives) and below 1.2.
#[test]
fn a_series_without_a_slow_partner_keeps_its_bar() {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(77);
    let fast = ar1(N, phi_of(TAU_FAST), &mut rng);
    let faster = ar1(N, 0.0, &mut rng);
    let slow = ar1(N, phi_of(TAU_SLOW), &mut rng);
    let alone = analyze_replicas(&[&fast], 1.0);
    let (_, imp) = analyze_coupled(&[], &[vec![fast.clone()], vec![faster]], 1.0, false);
    assert_eq!(imp[0], alone);
    let (host, imp) = analyze_coupled(&[vec![fast.clone()]], &[vec![slow.clone()]], 1.0, false);
    assert_eq!(host[0], alone, "tracer run: the host is not coupled");
    assert_eq!(imp[0], analyze_replicas(&[&slow], 1.0));
    let (host, _) = analyze_coupled(&[vec![fast.clone()]], &[vec![slow]], 1.0, true);
    assert!(
        host[0].correlation_time > alone.correlation_time,
        "mixture: the host is coupled"
    );

    let (mut ratio2, mut ratio, mut new) = (Vec::new(), Vec::new(), Vec::new());
    for seed in 0..SEEDS {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5000 + seed);
        let fast = ar1(N, phi_of(TAU_FAST), &mut rng);
        let slow = ar1(N, phi_of(TAU_SLOW), &mut rng);
        let old = analyze_replicas(&[&fast], 1.0);
        let (_, imp) = analyze_coupled(&[], &[vec![fast], vec![slow]], 1.0, false);
        ratio.push(imp[0].stderr / old.stderr);
        ratio2.push((imp[0].stderr / old.stderr).powi(2));
        new.push(imp[0].clone());
    }
    let n = SEEDS as f64;
    let mean2 = ratio2.iter().sum::<f64>() / n;
    let m = ratio.iter().sum::<f64>() / n;
    let sd = (ratio.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0)).sqrt();
    let h = honesty(&new);
    eprintln!("uncoupled fast series: mean (se ratio)^2 {mean2:.3}, sd of se ratio {sd:.3}, honesty {h:.3}");
    assert!((mean2 - 1.0).abs() < 0.2, "mean squared bar ratio {mean2}");
    assert!(sd < 0.4, "scatter of the bar ratio {sd}");
    assert!(h > 0.7 && h < 1.2, "honesty {h}");
}

/// eq. 2.5b's window: at least `min_window` lags, eq. 2.5 exactly at 0 (and whenever Sokal's
/// own window is longer); for AR(1) of phi = 0.9 (tau 9.5) at W = 200 the sum is the full
/// tau within its noise (pooled over 16 series of 20000: sd sqrt(2(2W+1)/N) tau = 0.6,
/// 2.1 allowed), where a window stopped at Sokal's W ~ 48 has the same mean: an honest series
/// gains nothing but noise from the wider window.
#[test]
fn the_window_is_at_least_the_minimum() {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
    let xs: Vec<Vec<f64>> = (0..16).map(|_| ar1(20_000, 0.9, &mut rng)).collect();
    let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
    let own = integrated_time_window(&refs, 0);
    assert_eq!((own.0, own.1), roughgas::observe::integrated_time(&refs));
    assert_eq!(
        integrated_time_window(&refs, 20),
        own,
        "shorter than Sokal's"
    );
    assert!(own.2 < 200, "{own:?}");
    let wide = integrated_time_window(&refs, 200);
    assert!(
        wide.0 != own.0 && (wide.0 - 9.5).abs() < 2.1,
        "{wide:?} vs {own:?}"
    );
    assert_eq!(wide.2, 200);
    assert_eq!(wide.1, own.1);
}
