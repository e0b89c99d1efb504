//! Physics checks of the DSMC verifier (derivations/dsmc.md). Fast versions run by default;
//! the long ones are `#[ignore]` (`cargo test --release --test dsmc -- --ignored`).

use roughgas::collision::Vec3;
use roughgas::dsmc::{
    run_replica, simulate, DsmcReport, DsmcSettings, Gas, InitialState, ReplicaOptions, RunOptions,
    Selection,
};
use roughgas::observe::Estimate;
use roughgas::theory::rates::{collision_frequency, collision_frequency_12};
use roughgas::theory::{host_hcs, PairRates, Temperatures};
use roughgas::ImpurityProblem;

fn quiet() -> RunOptions {
    RunOptions {
        quiet: true,
        ..Default::default()
    }
}

fn settings(n2: usize, n1: usize, cpp: f64, replicas: usize, seed: u64) -> DsmcSettings {
    DsmcSettings {
        hosts: n2,
        impurities: n1,
        collisions_per_particle: cpp,
        replicas,
        seed,
        ..Default::default()
    }
}

#[allow(clippy::too_many_arguments)]
fn problem(
    a22: f64,
    b22: f64,
    a12: f64,
    b12: f64,
    k1: f64,
    k2: f64,
    m: f64,
    s: f64,
) -> ImpurityProblem {
    ImpurityProblem::new(a22, b22, a12, b12, k1, k2, m, s).unwrap()
}

/// `|e - x| <= k stderr + abs_tol` with a stationary, precise estimate.
fn assert_near(name: &str, e: &Estimate, x: f64, k: f64, abs_tol: f64) {
    assert!(e.stationary, "{name} not stationary: {:?}", e.reason);
    assert!(
        e.stderr.is_finite() && e.stderr > 0.0,
        "{name}: stderr {}",
        e.stderr
    );
    assert!(
        (e.mean - x).abs() <= k * e.stderr + abs_tol,
        "{name} = {} +- {} but expected {x}",
        e.mean,
        e.stderr
    );
}

/// Largest number of flagged runs out of `n` compatible with a false-alarm rate `p`: the
/// `1 - 1e-3` quantile of Binomial(n, p) (a test that fails is then a rate above `p`, not bad
/// luck, with probability 0.999).
fn max_flags(n: u64, p: f64) -> u64 {
    use statrs::distribution::{Binomial, DiscreteCDF};
    let b = Binomial::new(p, n).unwrap();
    (0..=n).find(|&k| b.cdf(k) >= 1.0 - 1e-3).unwrap()
}

/// An impurity identical to the host is stationary from the start: over many seeds the
/// verdict flags at most the stated rate (5 %, binomial tolerance), and every run that is
/// declared stationary has both ratios 1 within 4 sigma. 1000 cpp of 4 replicas of 1000
/// hosts: the stationary part spans ~230 pooled correlation times of theta (~15 cpp), well
/// past the bound of observables.md eq. 2.7, so flags are false alarms of the random tests.
/// (0 of 30 seeds flagged, measured; rms of (tau - 1)/stderr 1.13 and 1.02.)
#[test]
fn impurity_identical_to_the_host_has_ratios_one() {
    let runs: Vec<(Selection, u64)> = (0..8)
        .map(|k| (Selection::Ntc, 100 + k))
        .chain((0..4).map(|k| (Selection::Classes, 200 + k)))
        .collect();
    let flagged = runs
        .iter()
        .filter(|(sel, seed)| !impurity_identical_to_the_host(*sel, *seed))
        .count() as u64;
    assert!(
        flagged <= max_flags(runs.len() as u64, 0.05),
        "{flagged} of {} runs of an identical impurity flagged",
        runs.len()
    );
}

/// The same over 100 seeds (about a minute): the flag rate is below 2 %.
#[test]
#[ignore = "long: about a minute"]
fn identical_impurity_flag_rate_over_many_seeds() {
    let flagged = (0..100)
        .filter(|k| !impurity_identical_to_the_host(Selection::Ntc, 1000 + k))
        .count() as u64;
    assert!(flagged <= max_flags(100, 0.02), "{flagged} of 100 flagged");
}

/// One run; asserts the ratios when stationary; returns the verdict.
fn impurity_identical_to_the_host(selection: Selection, seed: u64) -> bool {
    let p = ImpurityProblem::paper_scene();
    let s = DsmcSettings {
        selection,
        ..settings(1000, 1000, 1000.0, 4, seed)
    };
    let r = simulate(&p, &s, &quiet()).unwrap();
    if !r.stationary {
        eprintln!("{selection:?} seed {seed}: {:?}", r.nonstationary);
        return false;
    }
    assert_near("tau_tr", &r.tau_tr, 1.0, 4.0, 0.0);
    assert_near("tau_rot", &r.tau_rot, 1.0, 4.0, 0.0);
    assert!(r.tau_tr.stderr < 0.01 && r.tau_rot.stderr < 0.01);
    // tracers and hosts see the same partners: same collision frequency
    let (a, b) = (&r.collision_frequency.host, &r.collision_frequency.impurity);
    assert!(
        (a.mean - b.mean).abs() < 4.0 * (a.stderr.powi(2) + b.stderr.powi(2)).sqrt(),
        "{a:?} {b:?}"
    );
    true
}

/// Elastic perfectly rough spheres (alpha = 1, beta = 1) of different mass, size and inertia:
/// from an unequal start the mixture relaxes to full equipartition.
fn elastic_rough_mixture() -> (ImpurityProblem, DsmcSettings) {
    let p = problem(1.0, 1.0, 1.0, 1.0, 0.2, 0.4, 2.0, 1.5);
    let s = DsmcSettings {
        initial: Some(InitialState {
            theta: 2.0,
            tau_tr: 0.5,
            tau_rot: 3.0,
        }),
        ..settings(2000, 2000, 200.0, 4, 5)
    };
    (p, s)
}

#[test]
fn elastic_rough_spheres_reach_equipartition() {
    let (p, s) = elastic_rough_mixture();
    let r = simulate(&p, &s, &quiet()).unwrap();
    assert_near("theta", &r.theta, 1.0, 4.0, 1e-3);
    assert_near("tau_tr", &r.tau_tr, 1.0, 4.0, 1e-3);
    assert_near("tau_rot", &r.tau_rot, 1.0, 4.0, 1e-3);
    // nothing cools
    assert!(
        r.zeta.mean.abs() < 4.0 * r.zeta.stderr + 1e-3,
        "zeta {:?}",
        r.zeta
    );
    // Elastic equilibrium is exactly Maxwellian as N2 -> infinity: every cumulant vanishes
    // (observables.md §1). At finite N2 the hosts are microcanonical (energy and momentum
    // fixed): uniform on a sphere of D = 6 N2 - 3 dimensions gives a20 = a02 = a11 = -2/(D+2)
    // and b = 0, so the allowance is 1/N2 (> 2/(D+2), room for the momentum constraint).
    let allowance = 1.0 / s.hosts as f64;
    for (who, c) in [
        ("host", &r.cumulants.host),
        ("impurity", &r.cumulants.impurity),
    ] {
        for (name, e) in [
            ("a20", &c.a20),
            ("a02", &c.a02),
            ("a11", &c.a11),
            ("b", &c.b),
        ] {
            assert_near(&format!("{who} {name}"), e, 0.0, 4.0, allowance);
            // a 2 % error in a normalisation (e.g. 3/5 in a20) shifts the cumulant by 0.02:
            // outside the window by another 4 sigma
            assert!(
                8.0 * e.stderr + allowance < 0.02,
                "{who} {name}: too noisy to see a 2 % normalisation error: {e:?}"
            );
        }
    }
}

#[test]
fn elastic_rough_collisions_conserve_energy_exactly() {
    let (p, s) = elastic_rough_mixture();
    let run = run_replica(
        &p,
        &DsmcSettings {
            collisions_per_particle: 20.0,
            ..s
        },
        &s.initial.unwrap(),
        0,
        &keep(),
        &|| {},
    );
    let (a, b) = run.states.unwrap();
    let energy = |g: &Gas| {
        let (v2, w2) = (
            g.host.v.iter().map(|x| x.norm_squared()).sum::<f64>(),
            g.host.omega.iter().map(|x| x.norm_squared()).sum::<f64>(),
        );
        0.5 * p.host.mass * v2 + 0.5 * p.host.inertia() * w2
    };
    // undo the rescaling: velocities were multiplied by exp(ln_scale)
    let e_b = energy(&b) * (-2.0 * b.ln_scale).exp();
    assert!(
        (e_b / energy(&a) - 1.0).abs() < 1e-9,
        "{} vs {}",
        e_b,
        energy(&a)
    );
    assert!(run.host.accepted > 0);
}

fn keep() -> ReplicaOptions {
    ReplicaOptions {
        keep_state: true,
        ..Default::default()
    }
}

#[test]
fn smooth_spheres_keep_their_spins() {
    // alpha = 1, beta = -1: no torque, so every spin only follows the common rescaling.
    for alpha in [1.0, 0.8] {
        let p = problem(alpha, -1.0, alpha, -1.0, 0.4, 0.3, 3.0, 0.7);
        let s = settings(500, 500, 30.0, 1, 9);
        let run = run_replica(&p, &s, &InitialState::default(), 0, &keep(), &|| {});
        assert!(run.host.accepted > 0 && run.tracer.accepted > 0);
        let (a, b) = run.states.unwrap();
        let f = b.ln_scale.exp();
        let check = |w0: &[Vec3], w1: &[Vec3]| {
            for (x, y) in w0.iter().zip(w1) {
                assert!(
                    (y - x * f).norm() <= 1e-12 * x.norm() * f,
                    "spin changed: {x} -> {y} (scale {f})"
                );
            }
        };
        check(&a.host.omega, &b.host.omega);
        check(&a.impurity.omega, &b.impurity.omega);
        if alpha == 1.0 {
            // elastic and smooth: both temperatures are conserved, so theta stays 1 in every
            // sample (to round-off; a trend test on round-off noise says nothing)
            let r = simulate(
                &p,
                &settings(500, 500, 100.0, 1, 9),
                &RunOptions {
                    keep_series: true,
                    ..quiet()
                },
            )
            .unwrap();
            assert_eq!(r.series.len(), 101);
            for o in &r.series {
                assert!((o.theta() - 1.0).abs() < 1e-9, "theta {}", o.theta());
            }
            assert!((r.theta.mean - 1.0).abs() < 1e-9);
        }
    }
}

#[test]
fn measured_collision_frequencies_are_the_boltzmann_values() {
    // In elastic equilibrium the distribution is exactly Maxwellian, so the Boltzmann values
    // nu = 4 sqrt(pi) n2 sigma2^2 sqrt(T2/m2) and nu12 (eq. 3.15 of production-rates.md) hold.
    // For the class majorant this checks its candidate rate (eq. 2.12), the only place where
    // the class weights enter the clock.
    for selection in [Selection::Ntc, Selection::Classes] {
        collision_frequencies_are_the_boltzmann_values(selection);
    }
}

fn collision_frequencies_are_the_boltzmann_values(selection: Selection) {
    let (p, s) = elastic_rough_mixture();
    let s = DsmcSettings {
        initial: None,
        selection,
        ..s
    };
    let r = simulate(&p, &s, &quiet()).unwrap();
    let nu = collision_frequency(1.0, 1.0, 1.0, 1.0);
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let nu12 = collision_frequency_12(1.0, sigma12, 1.0, p.impurity.mass, 1.0, 1.0);
    assert_near("nu host", &r.collision_frequency.host, nu, 4.0, 0.0);
    assert_near(
        "nu impurity",
        &r.collision_frequency.impurity,
        nu12,
        4.0,
        0.0,
    );
    assert!(r.collision_frequency.host.stderr < 0.003 * nu);
}

#[test]
fn initial_cooling_rates_are_the_maxwellian_production_rates() {
    // At t = 0 the state is Maxwellian, where the Maxwellian rates (eqs. 3.10-3.13 of
    // production-rates.md) are exact: the first short interval measures xi^tr and xi^rot.
    // One interval of 500 collisions scatters by ~13 % between replicas, so the estimate from
    // 150 replicas is compared with theory within its own standard error (and that error
    // must be small enough for the test to have power).
    let p = problem(0.7, 0.5, 0.7, 0.5, 0.4, 0.4, 1.0, 1.0);
    let theta0 = 1.5;
    let init = InitialState {
        theta: theta0,
        ..Default::default()
    };
    let s = DsmcSettings {
        sample_interval: 0.05,
        initial: Some(init),
        ..settings(20_000, 0, 0.05, 1, 3)
    };
    let t = Temperatures {
        tr: 1.0,
        rot: theta0,
    };
    let xi = PairRates::new(&p.host, &p.host, &p.pair22, 1.0).rates(t, t);
    let (mut zeta, mut d_rot, mut d_tr) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..150 {
        let run = run_replica(&p, &s, &init, r, &ReplicaOptions::default(), &|| {});
        zeta.push(run.rates[0].zeta);
        let (o0, o1) = (&run.series[0], &run.series[1]);
        d_rot.push((o1.host.t_rot / o0.host.t_rot).ln());
        d_tr.push((o1.host.t_tr / o0.host.t_tr).ln());
    }
    let n = zeta.len() as f64;
    // xi_tr: mean of the replicas' cooling rates and its standard error
    let m = zeta.iter().sum::<f64>() / n;
    let se = (zeta.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
    // xi_rot/xi_tr: ratio of the summed log-changes (a mean of per-replica ratios would be
    // biased by the ~13 % noise of each denominator), jackknife standard error
    let (sr, st) = (d_rot.iter().sum::<f64>(), d_tr.iter().sum::<f64>());
    let ratio = sr / st;
    let jack: Vec<f64> = (0..d_tr.len())
        .map(|k| (sr - d_rot[k]) / (st - d_tr[k]))
        .collect();
    let jm = jack.iter().sum::<f64>() / n;
    let rse = ((n - 1.0) / n * jack.iter().map(|a| (a - jm).powi(2)).sum::<f64>()).sqrt();
    for (name, m, se, theory) in [
        ("xi_tr", m, se, xi.tr),
        ("xi_rot/xi_tr", ratio, rse, xi.rot / xi.tr),
    ] {
        assert!(se < 0.02 * theory.abs(), "{name}: too noisy ({se})");
        assert!(
            (m - theory).abs() < 4.5 * se,
            "{name}: DSMC {m} +- {se}, theory {theory}"
        );
    }
}

#[test]
fn host_hcs_agrees_with_theory_and_cumulants_are_small_but_nonzero() {
    for selection in [Selection::Ntc, Selection::Classes] {
        host_hcs_agrees_with_theory(selection);
    }
}

fn host_hcs_agrees_with_theory(selection: Selection) {
    let p = ImpurityProblem::paper_scene();
    let s = DsmcSettings {
        selection,
        ..settings(4000, 0, 800.0, 4, 21)
    };
    let r = simulate(&p, &s, &quiet()).unwrap();
    let th = host_hcs(&p);
    assert!(
        r.theta.stationary && r.zeta.stationary,
        "{:?}",
        r.nonstationary
    );
    // Against a stored long-run DSMC value at the same size (not the Maxwellian theory, which
    // misses theta by 5 % here: a02 ~ 0.27), measured with
    // `roughgas dsmc --size-ratio 1.25 --mass-ratio 1.953125 --hosts 4000 --impurities 4000
    // --replicas 4 --collisions-per-particle 2000 --seed 11 --initial theory --json`
    // (the host does not feel the tracers): theta 0.32540 +- 0.00050, zeta 1.03271 +- 0.00081.
    // Window: 4 combined standard errors, which must be below 2 % of the value.
    for (name, e, stored, stored_se) in [
        ("theta", &r.theta, 0.32540, 0.00050),
        ("zeta", &r.zeta, 1.03271, 0.00081),
    ] {
        let window = 4.0 * (e.stderr.powi(2) + stored_se * stored_se).sqrt();
        assert!(
            window < 0.02 * stored,
            "{name}: window {window} cannot see 2 %"
        );
        assert!(
            (e.mean - stored).abs() < window,
            "{name} = {} +- {} vs long-run DSMC {stored} +- {stored_se} ({selection:?})",
            e.mean,
            e.stderr
        );
    }
    // the Maxwellian theory is high in theta, as known
    assert!(r.theta.mean < th.theta().unwrap() - 4.0 * r.theta.stderr);
    let c = &r.cumulants.host;
    for (name, e) in [("a20", &c.a20), ("a02", &c.a02), ("a11", &c.a11)] {
        assert!(e.mean.abs() < 0.5, "{name} = {} is not small", e.mean);
        assert!(
            e.mean.abs() > 5.0 * e.stderr,
            "{name} = {} +- {} is not resolved from 0",
            e.mean,
            e.stderr
        );
    }
}

#[test]
fn all_selection_schemes_solve_the_same_equation() {
    // Three independent selection routes (global NTC majorant, uniform-sphere majorant, speed
    // classes with pair bound b_i + b_j) must give the same physics within errors.
    let p = problem(0.8, 0.0, 0.8, 0.0, 0.4, 0.4, 2.0, 1.2);
    let run = |sel| {
        simulate(
            &p,
            &DsmcSettings {
                selection: sel,
                ..settings(2000, 2000, 300.0, 2, 4)
            },
            &quiet(),
        )
        .unwrap()
    };
    let (a, b, c) = (
        run(Selection::Ntc),
        run(Selection::Sphere),
        run(Selection::Classes),
    );
    // acceptance of the uniform-sphere scheme is half that of NTC (eq. 2.6 vs 2.4)
    let acc = |r: &DsmcReport| r.collisions as f64 / r.candidates as f64;
    assert!(
        (acc(&b) / acc(&a) - 0.5).abs() < 0.02,
        "{} {}",
        acc(&a),
        acc(&b)
    );
    // tracers use the global bound in both; host candidates per collision are
    // 2 <b>/<|g|> ~ 1.7 with classes (eq. 2.13) against 2 vmax/<|g|> ~ 4.2 (eq. 2.3)
    assert!(
        acc(&c) > 1.15 * acc(&a),
        "classes {} ntc {}",
        acc(&c),
        acc(&a)
    );
    let host_only = |sel| {
        let s = DsmcSettings {
            selection: sel,
            ..settings(2000, 0, 40.0, 1, 4)
        };
        let r = simulate(&p, &s, &quiet()).unwrap();
        r.candidates as f64 / r.collisions as f64
    };
    let (cn, cc) = (host_only(Selection::Ntc), host_only(Selection::Classes));
    assert!(
        cn > 3.5 && (1.5..1.9).contains(&cc),
        "ntc {cn}, classes {cc}"
    );
    for other in [&b, &c] {
        for (name, x, y) in [
            ("theta", &a.theta, &other.theta),
            ("zeta", &a.zeta, &other.zeta),
            ("tau_tr", &a.tau_tr, &other.tau_tr),
            ("tau_rot", &a.tau_rot, &other.tau_rot),
            ("a20", &a.cumulants.host.a20, &other.cumulants.host.a20),
            ("a02", &a.cumulants.host.a02, &other.cumulants.host.a02),
            (
                "nu host",
                &a.collision_frequency.host,
                &other.collision_frequency.host,
            ),
            (
                "nu12",
                &a.collision_frequency.impurity,
                &other.collision_frequency.impurity,
            ),
        ] {
            let comb = (x.stderr.powi(2) + y.stderr.powi(2)).sqrt();
            assert!(
                (x.mean - y.mean).abs() < 4.5 * comb,
                "{name}: {} +- {} vs {} +- {}",
                x.mean,
                x.stderr,
                y.mean,
                y.stderr
            );
        }
    }
}

#[test]
fn reported_temperatures_follow_the_scaled_hcs_convention() {
    // Stored velocities are rescaled only when T2tr leaves [1/2, 2] (eq. 3.7); in between the
    // rescaling is virtual. Either way each sample must report T2tr in units where it was 1
    // right after the previous sample, and ln_scale must grow by -ln(T2tr)/2 per sample, so
    // that T2tr exp(-2 ln_scale) is the unscaled temperature (conventions.md).
    let p = problem(0.6, 0.2, 0.6, 0.2, 0.4, 0.4, 1.0, 1.0);
    for selection in [Selection::Ntc, Selection::Classes] {
        let s = DsmcSettings {
            selection,
            sample_interval: 0.5,
            ..settings(500, 100, 60.0, 1, 8)
        };
        let run = run_replica(&p, &s, &InitialState::default(), 0, &keep(), &|| {});
        let ser = &run.series;
        assert!((ser[0].host.t_tr - 1.0).abs() < 1e-12);
        let mut cooled = 1.0;
        for w in ser.windows(2) {
            let (o0, o1) = (&w[0], &w[1]);
            let step = o1.ln_scale - o0.ln_scale + 0.5 * o0.host.t_tr.ln();
            assert!(
                step.abs() < 1e-12,
                "{selection:?}: ln_scale step off by {step}"
            );
            assert!(o1.host.t_tr < 1.0 && o1.host.t_tr > 0.5, "{}", o1.host.t_tr);
            cooled *= o1.host.t_tr;
        }
        // strong cooling: the stored state was really rescaled many times, and the final
        // stored state is the unscaled one times exp(ln_scale) of the gas
        assert!(cooled < 1e-5, "{cooled}");
        let (_, fin) = run.states.unwrap();
        let total = -0.5 * cooled.ln();
        assert!(
            fin.ln_scale > total - 1.0 && fin.ln_scale <= total + 1e-9,
            "stored scale {} of {total}",
            fin.ln_scale
        );
        let (v2, _) = fin.host.mean_squares();
        let t_st = p.host.mass * v2 / 3.0;
        assert!((0.25..=2.0).contains(&t_st), "stored T2tr = {t_st}");
    }
}

#[test]
fn centre_of_mass_drift_is_removed_and_would_corrupt_temperatures() {
    // Strong cooling: any centre-of-mass velocity is amplified by the rescaling (it does not
    // cool), so after a few collisions it dominates T2tr unless it is removed.
    let p = problem(0.5, 0.0, 0.5, 0.0, 0.4, 0.4, 1.0, 1.0);
    let s = settings(200, 50, 40.0, 1, 17);
    let init = InitialState::default();
    let with = run_replica(&p, &s, &init, 0, &keep(), &|| {});
    let without = run_replica(
        &p,
        &s,
        &init,
        0,
        &ReplicaOptions {
            remove_drift: false,
            keep_state: true,
            ..Default::default()
        },
        &|| {},
    );
    let drift_fraction = |g: &Gas| {
        let u = g.host.mean_velocity();
        let (v2, _) = g.host.mean_squares();
        u.norm_squared() / v2
    };
    let (gw, gwo) = (
        &with.states.as_ref().unwrap().1,
        &without.states.as_ref().unwrap().1,
    );
    assert!(
        drift_fraction(gw) < 1e-20,
        "drift left with removal: {}",
        drift_fraction(gw)
    );
    assert!(
        drift_fraction(gwo) > 0.5,
        "drift should dominate without removal: {}",
        drift_fraction(gwo)
    );
    let theta_end = |r: &roughgas::dsmc::ReplicaRun| r.series.last().unwrap().theta();
    assert!(
        theta_end(&without) < 0.5 * theta_end(&with),
        "theta {} vs {}",
        theta_end(&without),
        theta_end(&with)
    );
}

#[test]
fn same_seed_same_numbers_for_any_thread_count() {
    let p = ImpurityProblem::paper_scene();
    let s = settings(500, 300, 40.0, 3, 99);
    let on = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| simulate(&p, &s, &quiet()).unwrap())
    };
    let key = |r: &DsmcReport| {
        (
            r.collisions,
            r.candidates,
            [
                r.theta.mean,
                r.tau_tr.mean,
                r.tau_rot.mean,
                r.zeta.mean,
                r.cumulants.impurity.a11.mean,
            ]
            .map(f64::to_bits),
        )
    };
    let (a, b, c) = (on(1), on(2), on(2));
    assert_eq!(key(&a), key(&b));
    assert_eq!(key(&b), key(&c));
    let d = simulate(&p, &DsmcSettings { seed: 100, ..s }, &quiet()).unwrap();
    assert_ne!(
        key(&a).2,
        key(&d).2,
        "a different seed must give different numbers"
    );
}

#[test]
fn a_scene_without_stationary_state_is_reported_as_such() {
    // beta12 = -1: tracer spins never change in collisions while the host's rotational
    // temperature decays, so tau_rot grows without bound in the scaled HCS.
    let p = problem(0.9, -0.5, 0.9, -1.0, 0.4, 0.4, 1.0, 1.0);
    let r = simulate(&p, &settings(1000, 500, 150.0, 2, 8), &quiet()).unwrap();
    assert!(!r.stationary);
    assert!(!r.tau_rot.stationary);
    assert!(
        r.nonstationary.iter().any(|w| w.starts_with("tau_rot")),
        "{:?}",
        r.nonstationary
    );
    let why = r.tau_rot.reason.as_deref().unwrap_or("");
    assert!(
        ["growing exponential", "trend", "drift", "relaxation"]
            .iter()
            .any(|w| why.contains(w)),
        "{why}"
    );
}

#[test]
fn transient_series_starts_at_the_requested_state() {
    let p = ImpurityProblem::paper_scene();
    let init = InitialState {
        theta: 0.2,
        tau_tr: 3.0,
        tau_rot: 0.5,
    };
    let s = DsmcSettings {
        sample_interval: 0.25,
        ..settings(300, 300, 5.0, 2, 1)
    };
    let r = simulate(
        &p,
        &s,
        &RunOptions {
            keep_series: true,
            initial: Some(init),
            ..quiet()
        },
    )
    .unwrap();
    assert_eq!(r.series.len(), 21);
    let o = &r.series[0];
    assert_eq!(o.time, 0.0);
    for (x, y) in [
        (o.theta(), 0.2),
        (o.tau_tr(), 3.0),
        (o.tau_rot(), 0.5),
        (o.host.t_tr, 1.0),
    ] {
        assert!((x - y).abs() < 1e-12, "{x} vs {y}");
    }
    for (k, o) in r.series.iter().enumerate() {
        assert!(
            (o.time - 0.25 * k as f64).abs() < 0.05,
            "sample {k} at {}",
            o.time
        );
    }
}

#[test]
#[ignore = "long: about a minute"]
fn long_default_scene_meets_the_one_percent_target_and_matches_theory() {
    let p = ImpurityProblem::paper_scene();
    let s = DsmcSettings::default();
    let r = simulate(&p, &s, &quiet()).unwrap();
    assert!(r.stationary, "{:?}", r.nonstationary);
    assert!(r.tau_tr.stderr < 0.01 * r.tau_tr.mean && r.tau_rot.stderr < 0.01 * r.tau_rot.mean);
    assert_near("tau_tr", &r.tau_tr, 1.0, 4.0, 0.0);
    let th = host_hcs(&p);
    assert!((r.zeta.mean / th.zeta() - 1.0).abs() < 0.01);
}

/// A heavy impurity relaxes over many collisions: 60 collisions per particle from far off
/// must not be called stationary (0.2 s: in the default suite).
#[test]
fn heavy_impurity_in_a_short_run_is_not_stationary() {
    let p = problem(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 200.0, 1.0);
    let s = DsmcSettings {
        initial: Some(InitialState {
            theta: 1.0,
            tau_tr: 20.0,
            tau_rot: 20.0,
        }),
        ..settings(2000, 2000, 60.0, 2, 2)
    };
    let r = simulate(&p, &s, &quiet()).unwrap();
    assert!(
        !r.stationary,
        "heavy impurity reported stationary: {:?}",
        r.tau_tr
    );
}

/// Relative variance of a partial temperature measured on `n` particles, from the sample's own
/// kurtosis cumulant `a` (a20 or a02): `var(c^2)/<c^2>^2 = (5/3)(1 + a) - 1` (observables.md
/// eq. 1.3), so `2/(3n)` for a Maxwellian.
fn temperature_rel_var(n: usize, a: f64) -> f64 {
    ((5.0 / 3.0) * (1.0 + a) - 1.0) / n as f64
}

/// Same initial state, same clock (collisions per host particle): at early times the
/// distribution is still nearly Maxwellian, so the theory's evolution must be followed.
///
/// Window per sample and ratio: `D + K sqrt(s^2 + s_D^2)`, with `s` the sampling error of that
/// sample (temperature_rel_var of numerator and denominator, the covariance a11 for theta,
/// divided by the replicas), `K = 4`, and `D` the Maxwellian approximation's own deviation in
/// this window, measured with this test's settings at 10^5 hosts + 10^5 impurities, 8 replicas,
/// seed 99: largest |DSMC/theory - 1| over the 13 samples D = 0.0036 (theta), 0.0043 (tau_tr),
/// 0.0057 (tau_rot), each with s_D = 0.0013. The window is then 1.1-1.3 %, and
/// `2 D + K sqrt(s^2 + s_D^2) < 2 %`: an error of 2 % fails whatever the sign of the
/// Maxwellian deviation it adds to.
#[test]
fn early_transient_follows_the_maxwellian_time_integration() {
    let p = problem(0.8, 0.2, 0.7, 0.0, 0.4, 0.3, 2.0, 1.3);
    let init = InitialState {
        theta: 2.0,
        tau_tr: 0.5,
        tau_rot: 2.0,
    };
    let (n, replicas) = (100_000, 8);
    let s = DsmcSettings {
        sample_interval: 0.25,
        ..settings(n, n, 3.0, replicas, 6)
    };
    let r = simulate(
        &p,
        &s,
        &RunOptions {
            keep_series: true,
            initial: Some(init),
            ..quiet()
        },
    )
    .unwrap();
    let times: Vec<f64> = r.series.iter().map(|o| o.time).collect();
    let start = roughgas::theory::RatioState {
        theta: 2.0,
        tau_tr: 0.5,
        tau_rot: 2.0,
    };
    let th = roughgas::theory::evolve(&p, start, &times).unwrap();
    assert_eq!(th.len(), 13);
    let (s_d, k) = (0.0013, 4.0);
    let rf = replicas as f64;
    for (o, t) in r.series.iter().zip(&th) {
        let (h, i) = (&o.host.cumulants, &o.impurity.cumulants);
        let (h_tr, h_rot) = (temperature_rel_var(n, h.a20), temperature_rel_var(n, h.a02));
        let (i_tr, i_rot) = (temperature_rel_var(n, i.a20), temperature_rel_var(n, i.a02));
        let theta_var = h_tr + h_rot - 2.0 * h.a11 / n as f64;
        for (name, x, y, var, d_max) in [
            ("theta", o.theta(), t.theta, theta_var, 0.0036),
            ("tau_tr", o.tau_tr(), t.tau_tr, i_tr + h_tr, 0.0043),
            ("tau_rot", o.tau_rot(), t.tau_rot, i_rot + h_rot, 0.0057),
        ] {
            let window = d_max + k * (var / rf + s_d * s_d).sqrt();
            assert!(
                window + d_max < 0.02,
                "{name}: window {window} cannot see 2 %"
            );
            assert!(
                (x / y - 1.0).abs() < window,
                "{name} at t = {:.2}: DSMC {x} theory {y} (window {window:.4})",
                o.time
            );
        }
    }
    assert!(
        r.series.last().unwrap().theta() < 1.4,
        "the window must cover a real transient"
    );
}
