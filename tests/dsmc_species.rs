//! The one DSMC driver with several species (derivations/dsmc.md §8): tracer species sharing
//! one host (issue 22.3) and the back-reacting species of a mixture (issue 21.5).

use roughgas::dsmc::{
    simulate, simulate_species, Checkpointing, DsmcReport, DsmcSettings, RunOptions, SpeciesSet,
    Stopped,
};
use roughgas::model::{ImpurityProblem, MixtureProblem};
use roughgas::observe::Estimate;

fn quiet() -> RunOptions {
    RunOptions {
        quiet: true,
        ..Default::default()
    }
}

/// The paper scene with impurity size `s` at the host's material density (m1/m2 = s^3).
fn sized(s: f64) -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
}

fn settings(hosts: usize, impurities: usize, c: f64, seed: u64) -> DsmcSettings {
    DsmcSettings {
        hosts,
        impurities,
        collisions_per_particle: c,
        replicas: 2,
        seed,
        ..Default::default()
    }
}

fn run(set: &SpeciesSet, s: &DsmcSettings) -> Vec<DsmcReport> {
    simulate_species(set, s, &quiet(), &Checkpointing::default()).unwrap()
}

/// `|a - b| <= 4 sqrt(se_a^2 + se_b^2)`, with that window below 2 % of `b` (asserted, so the
/// check fails when either is off by 2 %).
fn agree(what: &str, a: &Estimate, b: &Estimate) {
    assert!(a.stationary && b.stationary, "{what}: {a:?} / {b:?}");
    let w = 4.0 * (a.stderr.powi(2) + b.stderr.powi(2)).sqrt();
    assert!(w < 0.02 * b.mean.abs(), "{what}: window {w} cannot see 2 %");
    assert!(
        (a.mean - b.mean).abs() <= w,
        "{what}: {} +- {} vs {} +- {}",
        a.mean,
        a.stderr,
        b.mean,
        b.stderr
    );
}

/// A tracer identical to the host gives ratios exactly 1 (the Boltzmann-Lorentz equation of a
/// copy of the host is the host's Boltzmann equation), also among other tracer species; two
/// species with the same parameters in one host agree. Error bars: the run's own standard
/// errors, 4 sigma. The twins see the same host, so their errors are positively correlated
/// and the variance of their difference is below the sum used here: conservative, and the
/// window is still asserted below 2 %.
///
/// tau_rot has a correlation time of ~10 collisions per particle against ~1 for tau_tr, so
/// the default suite checks tau_tr (and the host), the long version (`--ignored`) tau_rot too.
#[test]
fn identical_tracer_among_others_has_ratios_one_and_twins_agree() {
    // 1500 (was 800): tau_tr is stationary only once the run spans 100 of its slowest coupled
    // series' times pooled (observables.md eq. 2.5b), here the host's theta (~18 cpp)
    identical_tracer_case(1500.0, false);
}

#[test]
#[ignore = "long: 3000 collisions per particle, with tau_rot"]
fn identical_tracer_among_others_has_ratios_one_and_twins_agree_long() {
    identical_tracer_case(3000.0, true);
}

fn identical_tracer_case(c: f64, rot: bool) {
    let set = SpeciesSet::tracers(vec![sized(1.0), sized(0.5), sized(1.0), sized(0.5)]).unwrap();
    let r = run(&set, &settings(2000, 4000, c, 11));
    assert_eq!(r.len(), 4);
    let one = Estimate {
        mean: 1.0,
        stderr: 0.0,
        stationary: true,
        ..Estimate::missing("exact")
    };
    for k in [0, 2] {
        agree(&format!("species {k} tau_tr"), &r[k].tau_tr, &one);
        if rot {
            agree(&format!("species {k} tau_rot"), &r[k].tau_rot, &one);
        }
    }
    // twins unlike the host: species 1 and 3 (sigma1/sigma2 = 0.5)
    agree("twins tau_tr", &r[3].tau_tr, &r[1].tau_tr);
    agree(
        "twins nu impurity",
        &r[3].collision_frequency.impurity,
        &r[1].collision_frequency.impurity,
    );
    if rot {
        agree("twins tau_rot", &r[3].tau_rot, &r[1].tau_rot);
    }
    // one host: the host estimates of every species are the same numbers
    assert_eq!(r[0].theta, r[1].theta);
    assert_eq!(r[0].zeta, r[2].zeta);
    assert_eq!(r[0].collisions_per_particle, r[1].collisions_per_particle);
}

/// Each species of a shared host equals, in distribution, its own single-tracer run
/// (independent seeds): ratios and the impurity collision frequency within 4 combined standard
/// errors. With the same seed the first species is not bit-identical to its single run (the
/// species draw from one generator per replica), so independent seeds are used on purpose.
/// The default suite checks tau_tr and the collision frequency; `--ignored`, tau_rot too.
#[test]
fn each_species_of_a_shared_host_equals_its_single_run() {
    // 2000 (was 300): tau_tr is stationary only once the run spans 100 of its slowest coupled
    // series' times pooled (observables.md eq. 2.5b): theta's, and tau_rot's at 1.25
    shared_vs_single_case(2000.0, false);
}

#[test]
#[ignore = "long: 3000 collisions per particle, with tau_rot"]
fn each_species_of_a_shared_host_equals_its_single_run_long() {
    shared_vs_single_case(3000.0, true);
}

fn shared_vs_single_case(c: f64, rot: bool) {
    // tau_rot at 1.25 is too noisy for 2 % in 3000 collisions (near the rotational runaway):
    // the long version compares 0.5 and 0.7
    let sizes = if rot { [0.5, 0.7] } else { [0.5, 1.25] };
    let set = SpeciesSet::tracers(sizes.iter().map(|&s| sized(s)).collect()).unwrap();
    let shared = run(&set, &settings(2000, 2000, c, 5));
    for (k, &s) in sizes.iter().enumerate() {
        let single = simulate(&sized(s), &settings(2000, 2000, c, 6), &quiet()).unwrap();
        let a = &shared[k];
        agree(&format!("{s}: tau_tr"), &a.tau_tr, &single.tau_tr);
        if rot {
            agree(&format!("{s}: tau_rot"), &a.tau_rot, &single.tau_rot);
        }
        agree(
            &format!("{s}: nu impurity"),
            &a.collision_frequency.impurity,
            &single.collision_frequency.impurity,
        );
    }
}

/// `until_stationary` with several species: the run goes on until every species has passed
/// its verdict (dsmc.md eq. 8.5), so each reports `stationary` at the target, at one common
/// run length; a single-species run of the fastest species alone stops no later.
#[test]
fn shared_host_runs_until_every_species_is_stationary() {
    let set = SpeciesSet::tracers(vec![sized(0.5), sized(1.25)]).unwrap();
    let s = DsmcSettings {
        until_stationary: true,
        target_stderr: 0.01,
        ..settings(1000, 1000, 3000.0, 2)
    };
    let r = run(&set, &s);
    for x in &r {
        assert_eq!(x.stopped, Stopped::Stationary, "{:?}", x.nonstationary);
        for e in [&x.theta, &x.tau_tr, &x.tau_rot] {
            assert!(e.stationary && e.relative_stderr() <= 0.01, "{e:?}");
        }
        assert_eq!(x.collisions_per_particle, r[0].collisions_per_particle);
    }
    let alone = simulate(&sized(0.5), &s, &quiet()).unwrap();
    assert!(alone.collisions_per_particle <= r[0].collisions_per_particle);
}

/// The mixture at small x1 is the tracer limit plus O(x1): the difference of the two DSMCs
/// (mixture at x1 = 0.02 against the tracer DSMC with the same host count) must equal the
/// difference the mixture theory predicts between x1 = 0.02 and x1 -> 0, within 4 combined
/// standard errors (asserted below 2 %, so a 2 % error in the mixture DSMC fails).
///
/// The default suite checks tau_tr; `--ignored`, theta and tau_rot too (3000 collisions).
#[test]
fn mixture_at_small_concentration_is_the_tracer_dsmc() {
    // 2000 (was 300): tau_tr is stationary only once the run spans 100 of its slowest coupled
    // series' times pooled (observables.md eq. 2.5b), tau_rot's at 1.25 (~30 cpp)
    small_concentration_case(2000.0, false);
}

#[test]
#[ignore = "long: 3000 collisions per particle, with tau_rot"]
fn mixture_at_small_concentration_is_the_tracer_dsmc_long() {
    small_concentration_case(3000.0, true);
}

fn small_concentration_case(c: f64, rot: bool) {
    // tau_rot at 1.25 is too noisy for 2 % in 3000 collisions: the long version is at 0.7
    let b = sized(if rot { 0.7 } else { 1.25 });
    let m = MixtureProblem::new(b, None, 0.02).unwrap();
    let s = roughgas::dsmc::mixture::MixtureDsmcSettings {
        particles: 20_000,
        collisions_per_particle: c,
        replicas: 2,
        seed: 3,
        sample_interval: 1.0,
    };
    let mix = simulate_species(
        &SpeciesSet::mixture(&m),
        &s.settings(m.x1).unwrap(),
        &quiet(),
        &Checkpointing::default(),
    )
    .unwrap()
    .remove(0);
    let x1 = mix.mixture.as_ref().unwrap().concentration;
    let n2 = mix.mixture.as_ref().unwrap().n2;
    let tracer = simulate(&b, &settings(n2, 4000, c, 4), &quiet()).unwrap();
    let th_mix = *roughgas::theory::mixture::mixture_hcs(&MixtureProblem { x1, ..m })
        .physical_branch()
        .unwrap();
    let th_tr = roughgas::theory::impurity_hcs(&b);
    let th_host = roughgas::theory::host_hcs(&b);
    for (name, a, t, shift) in [
        (
            "tau_tr",
            &mix.tau_tr,
            &tracer.tau_tr,
            th_mix.tau_tr - th_tr.tau_tr().unwrap(),
        ),
        (
            "tau_rot",
            &mix.tau_rot,
            &tracer.tau_rot,
            th_mix.tau_rot - th_tr.tau_rot().unwrap(),
        ),
        (
            "theta",
            &mix.theta,
            &tracer.theta,
            th_mix.theta - th_host.theta().unwrap(),
        ),
    ] {
        if name != "tau_tr" && !rot {
            continue;
        }
        let shifted = Estimate {
            mean: t.mean + shift,
            ..t.clone()
        };
        agree(&format!("mixture x1 = {x1} {name}"), a, &shifted);
    }
}
