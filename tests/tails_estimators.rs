//! The histograms and tail estimators of observables.md §4 on samples whose distributions are
//! known exactly: (a) Maxwellian c^2 and w^2 against the Gamma(3/2, 1) densities (statrs, an
//! independent route to eq. 4.4), (b) tail exponent and decay rate of Pareto and shifted
//! exponential samples, (c) <c^2 | w^2> of a product distribution (flat 3/2) and of a
//! correlated Gaussian one (linear in w^2). Each check is also run with the truth off by 2 %
//! and must then fail.

use rand::SeedableRng;
use rand_distr::{Distribution, Exp, StandardNormal};
use roughgas::collision::Vec3;
use roughgas::observe::distributions::{summarize, SpeciesDistributions};
use roughgas::observe::histogram::{edge, SpeciesHistogram, BINS};
use statrs::distribution::{ChiSquared, ContinuousCDF, Gamma};

type Rng = rand_xoshiro::Xoshiro256PlusPlus;

/// Blocks of `per_block` particles each from `draw` (one run: the blocks are independent).
fn blocks(
    seed: u64,
    nblocks: usize,
    per_block: usize,
    draw: impl Fn(&mut Rng) -> (f64, f64),
) -> SpeciesDistributions {
    let mut rng = Rng::seed_from_u64(seed);
    let hs: Vec<SpeciesHistogram> = (0..nblocks)
        .map(|_| {
            let mut h = SpeciesHistogram::new();
            for _ in 0..per_block {
                let (c2, w2) = draw(&mut rng);
                h.add_pair(c2, w2);
            }
            h
        })
        .collect();
    summarize(&[hs.iter().collect()]).expect("samples")
}

fn gauss3(rng: &mut Rng) -> Vec3 {
    let mut g = || -> f64 { StandardNormal.sample(rng) };
    Vec3::new(g(), g(), g())
}

/// Pearson's chi-square of the counts per grid bin against `prob` (probability of bin j),
/// over the bins expecting at least 20 samples, and the number of those bins.
fn pearson(d: &[f64], n: f64, prob: impl Fn(usize) -> f64) -> (f64, usize) {
    let mut chi2 = 0.0;
    let mut used = 0;
    for (j, dj) in d.iter().enumerate().take(BINS) {
        let dx = edge(j + 1) - edge(j);
        let e = n * prob(j);
        if e >= 20.0 {
            let o = dj * n * dx;
            chi2 += (o - e).powi(2) / e;
            used += 1;
        }
    }
    (chi2, used)
}

/// Critical value: the 1 - 1e-4 quantile of chi-square with `bins - 1` degrees of freedom
/// (the counts' total is fixed). A correct density passes with probability 1 - 1e-4.
fn critical(bins: usize) -> f64 {
    ChiSquared::new((bins - 1) as f64)
        .unwrap()
        .inverse_cdf(1.0 - 1e-4)
}

/// (a) c^2 = m V^2/(2 T^tr) and w^2 = I omega^2/(2 T^rot) of an exact Maxwellian (through
/// `SpeciesHistogram::add`, the code's normalisation) are Gamma(3/2, 1) (eq. 4.4): Pearson's
/// chi-square per bin passes. The same counts fail against a density off by 2 %, in two
/// ways: a 2 % temperature error (x -> x/1.02) and a 2 % tilt (x 1.02 above the median,
/// / 1.02 below, renormalised). N = 2 10^6: a 2 % relative shift over bins holding most of
/// the mass adds ~ N (0.02)^2 ~ 800 to chi-square, against a critical value ~ 80.
#[test]
fn maxwellian_histograms_follow_the_gamma_three_halves_density() {
    let (m, inertia, t_tr, t_rot): (f64, f64, f64, f64) = (2.0, 0.3, 1.7, 0.4);
    let mut rng = Rng::seed_from_u64(11);
    let mut hs = Vec::new();
    for _ in 0..20 {
        let mut h = SpeciesHistogram::new();
        let v: Vec<Vec3> = (0..100_000)
            .map(|_| gauss3(&mut rng) * (t_tr / m).sqrt())
            .collect();
        let w: Vec<Vec3> = (0..100_000)
            .map(|_| gauss3(&mut rng) * (t_rot / inertia).sqrt())
            .collect();
        h.add(m, inertia, &v, &w, t_tr, t_rot);
        hs.push(h);
    }
    let d = summarize(&[hs.iter().collect()]).unwrap();
    let n = d.particle_samples;
    let gamma = Gamma::new(1.5, 1.0).unwrap();
    // differences of the cdf below the median, of the survival function above it (no
    // cancellation in either)
    let p_bin = |scale: f64| {
        move |j: usize| {
            let (a, b) = (edge(j) * scale, edge(j + 1) * scale);
            if a < 1.5 {
                gamma.cdf(b) - gamma.cdf(a)
            } else {
                gamma.sf(a) - gamma.sf(b)
            }
        }
    };
    let median = gamma.inverse_cdf(0.5);
    let tilt = |j: usize| {
        let raw = |j: usize| p_bin(1.0)(j) * if edge(j) >= median { 1.02 } else { 1.0 / 1.02 };
        let z: f64 = (0..BINS).map(raw).sum();
        raw(j) / z
    };
    for (name, marg) in [("c2", &d.c2), ("w2", &d.w2)] {
        let (chi2, bins) = pearson(&marg.density, n, p_bin(1.0));
        assert!(bins >= 30, "{bins}");
        assert!(
            chi2 < critical(bins),
            "{name}: chi2 {chi2} over {bins} bins"
        );
        let (bad_t, _) = pearson(&marg.density, n, p_bin(1.0 / 1.02));
        let (bad_tilt, _) = pearson(&marg.density, n, tilt);
        assert!(
            bad_t > critical(bins) && bad_tilt > critical(bins),
            "{name}: {bad_t} {bad_tilt}"
        );
        // the reported error bars are the Poisson ones here (independent blocks): pulls
        // against the exact density have a chi-square of about the number of bins
        let pulls: f64 = (0..BINS)
            .filter(|&j| n * p_bin(1.0)(j) >= 20.0)
            .map(|j| {
                let exact = p_bin(1.0)(j) / (edge(j + 1) - edge(j));
                ((marg.density[j] - exact) / marg.density_err[j]).powi(2)
            })
            .sum();
        assert!(
            pulls < critical(bins) && pulls > 0.3 * bins as f64,
            "{name}: pulls {pulls}"
        );
        // the code's own Maxwellian reference (eq. 4.4, erfc form) against statrs
        for j in 0..BINS {
            let exact = p_bin(1.0)(j) / (edge(j + 1) - edge(j));
            let rel = (marg.maxwellian_density[j] / exact - 1.0).abs();
            assert!(rel < 1e-8 || exact < 1e-250, "bin {j}: {rel}");
        }
        for j in 0..=BINS {
            let s = gamma.sf(edge(j));
            assert!(
                s < 1e-250 || (marg.maxwellian_survival[j] / s - 1.0).abs() < 1e-9,
                "{j}"
            );
        }
    }
}

/// (b) Tail estimators on exact tails. w^2 Pareto with P(x > y) = y^-3 (y >= 1): the Hill
/// exponent above any threshold >= 1 is exactly 3 (eq. 4.5); c^2 = 0.5 + Exp(1.3): the decay
/// rate above any threshold >= 0.5 is exactly 1.3 (eq. 4.6). The check is |estimate - truth|
/// < 4 err. N = 10^7 in 40 blocks: about 1.2 10^5 samples above the top-1 % threshold, so
/// err = k/sqrt(n_tail) ~ 0.3 % of the value and a truth off by 2 % (~ 7 err) is rejected
/// there (asserted); above the top-0.1 % threshold (err ~ 1 %) only the right truth is checked.
#[test]
fn tail_exponent_and_rate_of_exact_tails() {
    let exp = Exp::new(1.3).unwrap();
    let d = blocks(12, 40, 250_000, |r| {
        let u: f64 = rand::RngExt::random(r);
        (0.5 + exp.sample(r), (1.0 - u).powf(-1.0 / 3.0))
    });
    for t in &d.w2.tail {
        let e = &t.exponent;
        assert!(
            t.threshold >= 1.0 && (e.value - 3.0).abs() < 4.0 * e.err,
            "{t:?}"
        );
        // the error is the independent-sample one here: k / sqrt(n_tail)
        assert!((e.err / (3.0 / t.n_tail.sqrt()) - 1.0).abs() < 0.3, "{t:?}");
    }
    for t in &d.c2.tail {
        let e = &t.rate;
        assert!(
            t.threshold >= 0.5 && (e.value - 1.3).abs() < 4.0 * e.err,
            "{t:?}"
        );
    }
    let (w, c) = (&d.w2.tail[0], &d.c2.tail[0]);
    assert!(w.quantile == 1e-2 && c.quantile == 1e-2);
    assert!(
        (w.exponent.value - 3.0 * 1.02).abs() > 4.0 * w.exponent.err,
        "{w:?}"
    );
    assert!(
        (w.exponent.value - 3.0 / 1.02).abs() > 4.0 * w.exponent.err,
        "{w:?}"
    );
    assert!(
        (c.rate.value - 1.3 * 1.02).abs() > 4.0 * c.rate.err,
        "{c:?}"
    );
    assert!(
        (c.rate.value - 1.3 / 1.02).abs() > 4.0 * c.rate.err,
        "{c:?}"
    );
}

/// Chi-square of `<c^2 | w^2>` per w^2 bin against `truth(mean w^2 of the bin)` over the bins
/// holding at least 200 samples, and the number of those bins.
fn conditional_chi2(d: &SpeciesDistributions, truth: impl Fn(f64) -> f64) -> (f64, usize) {
    let c = &d.c2_given_w2;
    let mut chi2 = 0.0;
    let mut used = 0;
    for j in 0..BINS {
        if c.count[j] >= 200.0 {
            chi2 += ((c.mean[j] - truth(c.w2[j])) / c.err[j]).powi(2);
            used += 1;
        }
    }
    (chi2, used)
}

/// (c) <c^2 | w^2> (eq. 4.7). A product of Maxwellians: 3/2 in every bin. A correlated
/// Gaussian, V ~ N(0, 1), omega = V + eta with eta ~ N(0, 1) independent: E[V | omega] =
/// omega/2, Cov[V | omega] = 1/2, so with c^2 = V^2/2 (T^tr = 1) and w^2 = omega^2/4
/// (T^rot = 2) E[c^2 | omega] = omega^2/8 + 3/4 = w^2/2 + 3/4, linear, so its bin average is
/// exact at the bin's mean w^2. Both pass a chi-square of the pulls at the 1 - 1e-4 quantile
/// and fail it with the truth off by 2 %.
#[test]
fn conditional_mean_of_product_and_correlated_distributions() {
    let gamma = |r: &mut Rng| 0.5 * gauss3(r).norm_squared();
    let flat = blocks(13, 40, 50_000, |r| (gamma(r), gamma(r)));
    let (chi2, bins) = conditional_chi2(&flat, |_| 1.5);
    assert!(
        bins >= 25 && chi2 < critical(bins + 1),
        "{chi2} over {bins}"
    );
    let (bad, _) = conditional_chi2(&flat, |_| 1.5 * 1.02);
    assert!(bad > critical(bins + 1), "{bad}");
    let corr = blocks(14, 40, 50_000, |r| {
        let v = gauss3(r);
        let w = v + gauss3(r);
        (0.5 * v.norm_squared(), 0.25 * w.norm_squared())
    });
    let truth = |w2: f64| 0.5 * w2 + 0.75;
    let (chi2, bins) = conditional_chi2(&corr, truth);
    assert!(
        bins >= 25 && chi2 < critical(bins + 1),
        "{chi2} over {bins}"
    );
    let (bad, _) = conditional_chi2(&corr, |w2| 1.02 * truth(w2));
    assert!(bad > critical(bins + 1), "{bad}");
}
