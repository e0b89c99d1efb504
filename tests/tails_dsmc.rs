//! `--distributions` on real DSMC runs (observables.md §4): (d) the host's spin tail at
//! alpha 0.9 is heavier than a Maxwellian's (issue 19: <w^4> x1.3, <w^6> x2.5 of Gaussian),
//! while with beta = -1 (spins never change, observables.md §4 control) the spin histogram
//! stays that of the initial Maxwellian sampler; and the option does not change any other
//! number of the run.

use roughgas::dsmc::{simulate_sampling, Checkpointing, DsmcReport, DsmcSettings, RunOptions};
use roughgas::observe::distributions::SpeciesDistributions;
use roughgas::ImpurityProblem;
use statrs::distribution::{ChiSquared, ContinuousCDF};

fn host_run(alpha: f64, beta: f64, distributions: bool) -> DsmcReport {
    let mut p = ImpurityProblem::paper_scene();
    p.pair22.alpha = alpha;
    p.pair22.beta = beta;
    let s = DsmcSettings {
        hosts: 5000,
        impurities: 0,
        collisions_per_particle: 200.0,
        replicas: 2,
        seed: 7,
        ..Default::default()
    };
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    simulate_sampling(&p, &s, &opts, &Checkpointing::default(), distributions).unwrap()
}

fn host(r: &DsmcReport) -> &SpeciesDistributions {
    r.distributions.as_ref().unwrap().host.as_ref().unwrap()
}

/// (d) alpha 0.9, beta -0.5: above the top-1 % edge of w^2 the Hill exponent is far below
/// the Maxwellian's at the same edge (measured 3.3 +- 0.05 against 6.8 at N2 = 10^4; the test
/// asks for 10 error bars) and the decay rate below the Maxwellian's, while c^2's exponent is
/// within 25 % of its Maxwellian value (measured ~6 % off: translation is nearly Gaussian).
/// Error bars are the blocked ones of eq. 4.3b, so the margins are in independent units.
#[test]
fn host_spin_tail_is_heavier_than_gaussian_at_alpha_09() {
    let r = host_run(0.9, -0.5, true);
    let h = host(&r);
    assert!(
        h.samples >= 64 && h.blocks >= 16,
        "{} {}",
        h.samples,
        h.blocks
    );
    let w = &h.w2.tail[0];
    assert_eq!(w.quantile, 1e-2);
    assert!(
        w.exponent.value + 10.0 * w.exponent.err < w.maxwellian_exponent,
        "{w:?}"
    );
    assert!(
        w.rate.value + 10.0 * w.rate.err < w.maxwellian_rate,
        "{w:?}"
    );
    let c = &h.c2.tail[0];
    assert!(
        (c.exponent.value / c.maxwellian_exponent - 1.0).abs() < 0.25,
        "{c:?}"
    );
    // the same run without the histograms: every other number bit for bit
    let plain = host_run(0.9, -0.5, false);
    assert!(plain.distributions.is_none());
    assert_eq!(plain.theta.mean.to_bits(), r.theta.mean.to_bits());
    assert_eq!(plain.zeta.mean.to_bits(), r.zeta.mean.to_bits());
    assert_eq!(
        plain.cumulants.host.a02.mean.to_bits(),
        r.cumulants.host.a02.mean.to_bits()
    );
    assert_eq!(plain.collisions, r.collisions);
}

/// Control: alpha = 1, beta = -1 (elastic and smooth) conserves energy and leaves every spin
/// untouched, so w^2 keeps the initial sampler's Maxwellian (the code's own sampler against
/// eq. 4.4). Every sample of a replica then holds the same N2 spins, so the pooled density
/// carries only 2 x 5000 independent spins: Pearson's chi-square is taken with those counts
/// (density x dx x 10^4 per bin), threshold the 1 - 1e-4 quantile of chi-square with
/// (bins - 1) degrees of freedom. The alpha 0.9 spin density fails the same test.
#[test]
fn smooth_elastic_host_keeps_a_maxwellian_spin_histogram() {
    let r = host_run(1.0, -1.0, true);
    let h = host(&r);
    let snapshots = h.samples as f64;
    // independent spins: N2 per replica
    let n_indep = 2.0 * 5000.0;
    let mut chi2 = 0.0;
    let mut bins = 0;
    let g = &roughgas::observe::distributions::Grid::new().edges;
    for j in 0..g.len() - 1 {
        let dx = g[j + 1] - g[j];
        let e = h.w2.maxwellian_density[j] * dx * n_indep;
        if e >= 20.0 {
            let o = h.w2.density[j] * dx * n_indep;
            chi2 += (o - e).powi(2) / e;
            bins += 1;
        }
    }
    let crit = ChiSquared::new((bins - 1) as f64)
        .unwrap()
        .inverse_cdf(1.0 - 1e-4);
    assert!(snapshots >= 64.0 && bins >= 20, "{snapshots} {bins}");
    assert!(chi2 < crit, "chi2 {chi2} over {bins} bins");
    // and alpha 0.9's spin density fails the same test by far
    let hot = host_run(0.9, -0.5, true);
    let hh = host(&hot);
    let bad: f64 = (0..g.len() - 1)
        .map(|j| {
            let dx = g[j + 1] - g[j];
            let e = hh.w2.maxwellian_density[j] * dx * n_indep;
            if e >= 20.0 {
                (hh.w2.density[j] * dx * n_indep - e).powi(2) / e
            } else {
                0.0
            }
        })
        .sum();
    assert!(bad > crit, "{bad}");
}
