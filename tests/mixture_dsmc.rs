//! DSMC of a binary mixture (src/dsmc/mixture.rs, derivations/mixture.md §5).

use roughgas::dsmc::mixture::{simulate_mixture, MixtureDsmcSettings};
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
/// stationary). The driver's clock is the 22 count, so the test is on the ratios
/// C11/C22 = N1 nu11/(N2 nu22) and C12/C22 = 2 N1 nu12/(N2 nu22) (dsmc.md eq. 8.2: a particle
/// sees partners at density N_j/V, V = N2), at T1 = T2. Error: Poisson on the counts plus the
/// run's own tau_tr error (nu12 ~ sqrt(T1/m1 + T2/m2) moves by at most half of it), 4 sigma;
/// at most 1 % here (asserted), so a 2 % error in a rate fails.
#[test]
fn collision_frequencies_per_pair_are_the_boltzmann_values() {
    let b = ImpurityProblem::new(1.0, 1.0, 1.0, 1.0, 0.4, 0.4, 2.5, 1.6).unwrap();
    let p = MixtureProblem::new(b, None, 0.4).unwrap();
    let r = simulate_mixture(&p, &short(2000, 300.0)).unwrap();
    let (n1, n2) = (r.n1 as f64, r.n2 as f64);
    let q = MixtureProblem::new(b, None, r.concentration).unwrap();
    let one = roughgas::theory::Temperatures { tr: 1.0, rot: 1.0 };
    let nu = pair_collision_frequencies(&q, MixtureTemperatures { t1: one, t2: one });
    let [c11, c12, c22] = r.collisions.map(|c| c as f64);
    for (name, got, c, want) in [
        ("11", c11 / c22, c11, n1 * nu[0] / (n2 * nu[3])),
        ("12", c12 / c22, c12, 2.0 * n1 * nu[1] / (n2 * nu[3])),
    ] {
        let rel = 4.0 * (1.0 / c + 1.0 / c22 + (0.5 * r.tau_tr.stderr).powi(2)).sqrt();
        assert!(rel < 0.01, "pair {name}: tolerance {rel} cannot see 2 %");
        assert!(
            (got / want - 1.0).abs() <= rel,
            "pair {name}: C/C22 = {got} vs {want} (tolerance {rel})"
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
