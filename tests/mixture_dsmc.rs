//! DSMC of a binary mixture (src/dsmc/mixture.rs, derivations/mixture.md §5).

use roughgas::dsmc::mixture::{simulate_mixture, MixtureDsmcSettings, MixtureGas};
use roughgas::model::{ImpurityProblem, MixtureProblem};
use roughgas::observe::Estimate;
use roughgas::theory::mixture::{
    mixture_hcs, rates::pair_collision_frequencies, MixtureTemperatures,
};

fn within(e: &Estimate, want: f64, k: f64) {
    assert!(e.stationary, "{e:?}");
    assert!(
        (e.mean - want).abs() <= k * e.stderr,
        "{:.5} +- {:.5} vs {want}",
        e.mean,
        e.stderr
    );
}

/// Runs long enough for the pooled verdict (>= 100 correlation times of ~7 collisions per
/// particle over the replicas, observables.md eq. 2.7).
fn short(particles: usize, c: f64) -> MixtureDsmcSettings {
    MixtureDsmcSettings {
        particles,
        collisions_per_particle: c,
        replicas: 4,
        seed: 7,
        sample_interval: 1.0,
    }
}

/// Identical species at x1 = 0.5: by symmetry every ratio is exactly 1 and theta1 = theta,
/// whatever the distribution; 4 standard errors. And a mixture of identical species is the
/// one-component gas, so theta is the host's: against the stored long-run tracer-DSMC value
/// at this scene (tests/dsmc.rs, theta 0.32540 +- 0.00050), a window of
/// 4 sqrt(se^2 + se_stored^2), asserted below 2 % so that a 2 % error in the mixture DSMC's
/// theta (equal in both species, invisible to the ratios) fails.
#[test]
fn identical_species_have_ratios_one() {
    let b = ImpurityProblem::paper_scene();
    let p = MixtureProblem::new(b, None, 0.5).unwrap();
    let r = simulate_mixture(&p, &short(2000, 600.0)).unwrap();
    within(&r.tau_tr, 1.0, 4.0);
    within(&r.tau_rot, 1.0, 4.0);
    let d = r.theta1.mean - r.theta.mean;
    let se = (r.theta1.stderr.powi(2) + r.theta.stderr.powi(2)).sqrt();
    assert!(d.abs() <= 4.0 * se, "{d} vs {se}");
    let (stored, stored_se) = (0.32540, 0.00050);
    let window = 4.0 * (r.theta.stderr.powi(2) + stored_se * stored_se).sqrt();
    assert!(
        window < 0.02 * stored,
        "window {window} too wide to see 2 %"
    );
    assert!(r.theta.stationary, "{:?}", r.theta);
    assert!(
        (r.theta.mean - stored).abs() < window,
        "theta {} +- {} vs the one-component gas's {stored} +- {stored_se}",
        r.theta.mean,
        r.theta.stderr
    );
}

/// alpha = beta = 1 (energy conserved): equipartition of all four temperatures (exact), for
/// unequal species at x1 = 0.3, starting away from it would need an initial state, so here the
/// run starts at equipartition and must stay there.
#[test]
fn elastic_perfectly_rough_mixture_stays_in_equipartition() {
    let b = ImpurityProblem::new(1.0, 1.0, 1.0, 1.0, 0.3, 0.5, 3.0, 1.7).unwrap();
    let p = MixtureProblem::new(b, None, 0.3).unwrap();
    let r = simulate_mixture(&p, &short(2000, 100.0)).unwrap();
    for e in [&r.theta, &r.theta1, &r.tau_tr, &r.tau_rot] {
        within(e, 1.0, 4.0);
    }
}

/// Measured collision counts per pair type equal the Boltzmann values (eq. 1.4) in an
/// equilibrium mixture (elastic, perfectly rough: the Maxwellian at equal temperatures is
/// stationary): expected counts N_i nu_ij t/(1 + delta_ij) with n_j -> (N_j - delta_ij)/V,
/// Poisson errors, 4 sigma (at most 1 % here, so a 2 % error in a rate fails).
#[test]
fn collision_frequencies_per_pair_are_the_boltzmann_values() {
    let b = ImpurityProblem::new(1.0, 1.0, 1.0, 1.0, 0.4, 0.4, 2.5, 1.6).unwrap();
    let p = MixtureProblem::new(b, None, 0.4).unwrap();
    let (n1, n2) = (800usize, 1200usize);
    let mut gas = MixtureGas::new(&p, n1, n2, 3);
    // the finite system's temperatures are the sampled ones (a few % from 1 at N = 2000), and
    // constant in equilibrium up to O(1/N) fluctuations: use their mean over the run
    let (mut s1, mut s2, mut ns) = (0.0, 0.0, 0.0);
    while gas.collisions.iter().sum::<u64>() < 1_500_000 {
        for _ in 0..10_000 {
            gas.step();
        }
        let (m1, m2) = gas.moments();
        (s1, s2, ns) = (s1 + m1.t_tr, s2 + m2.t_tr, ns + 1.0);
    }
    let t = MixtureTemperatures {
        t1: roughgas::theory::Temperatures {
            tr: s1 / ns,
            rot: 1.0,
        },
        t2: roughgas::theory::Temperatures {
            tr: s2 / ns,
            rot: 1.0,
        },
    };
    let q = MixtureProblem::new(b, None, n1 as f64 / (n1 + n2) as f64).unwrap();
    let nu = pair_collision_frequencies(&q, t);
    let v = n2 as f64; // volume (n2 = 1)
    let expect = [
        // 11: pairs N1 (N1 - 1)/2, nu_11 is per particle at density N1/V
        nu[0] * (n1 as f64 - 1.0) / n1 as f64 * n1 as f64 * gas.time / 2.0,
        nu[1] * n1 as f64 * gas.time,
        nu[3] * (n2 as f64 - 1.0) / v * n2 as f64 * gas.time / 2.0,
    ];
    for (k, want) in expect.iter().enumerate() {
        let c = gas.collisions[k] as f64;
        assert!(
            (c - want).abs() <= 4.0 * c.sqrt(),
            "pair {k}: {c} vs {want}"
        );
    }
}

/// Mixture DSMC vs the mixture theory at the seed scene (sigma1/sigma2 = 1.25, m1/m2 = 1.953125,
/// alpha 0.9, beta -0.5) at x1 = 0.5. Window: the Maxwellian theory's own error, set from the
/// tracer route at the same scene (tracer DSMC vs quartic: theta 5.4 % low, tau_tr 0.6 %, tau_rot 1.7 %),
/// so 8 % for the two thetas and 3 % for tau_tr and tau_rot, plus 4 standard errors.
#[test]
fn mixture_dsmc_agrees_with_the_mixture_theory_within_its_known_accuracy() {
    let b = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.953125, 1.25).unwrap();
    let p = MixtureProblem::new(b, None, 0.5).unwrap();
    let r = simulate_mixture(&p, &short(2000, 600.0)).unwrap();
    let th = *mixture_hcs(&p).physical_branch().unwrap();
    for (e, want, rel) in [
        (&r.theta, th.theta, 0.08),
        (&r.theta1, th.theta1, 0.08),
        (&r.tau_tr, th.tau_tr, 0.03),
        (&r.tau_rot, th.tau_rot, 0.03),
    ] {
        assert!(e.stationary);
        assert!(
            (e.mean - want).abs() <= rel * want + 4.0 * e.stderr,
            "{:.5} +- {:.5} vs theory {want:.5}",
            e.mean,
            e.stderr
        );
    }
}
