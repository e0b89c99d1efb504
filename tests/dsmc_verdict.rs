//! The stationarity verdict on DSMC runs (derivations/observables.md §2) and runs that last
//! until stationary (derivations/dsmc.md §5.1).

use roughgas::dsmc::{
    continue_replica, simulate, DsmcReport, DsmcSettings, InitialState, ReplicaOptions, RunOptions,
    Stopped,
};
use roughgas::ImpurityProblem;

fn quiet() -> RunOptions {
    RunOptions {
        quiet: true,
        keep_series: true,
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

/// sigma1/sigma2 = 1.5, m1/m2 = 3.375 (equal density), alpha 0.9, beta -0.5: T1rot/T2rot
/// relaxes over ~400 collisions per particle to ~180 (issue 11; fig2a drew it as a cross at
/// 400 cpp, and at 4000 cpp the old verdict flipped with the seed).
fn heavy() -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 3.375, 1.5).unwrap()
}

/// The false verdict of issue 11 becomes `stationary: false` for every seed.
#[test]
fn short_run_of_a_heavy_impurity_is_not_stationary() {
    for seed in 1..=4 {
        let r = simulate(&heavy(), &settings(1000, 1000, 400.0, 4, seed), &quiet()).unwrap();
        assert!(
            !r.stationary && !r.tau_rot.stationary,
            "seed {seed}: {:?}",
            r.tau_rot
        );
        assert!(
            r.nonstationary.iter().any(|w| w.starts_with("tau_rot")),
            "{:?}",
            r.nonstationary
        );
    }
}

fn key(r: &DsmcReport) -> (u64, u64, [u64; 4]) {
    (
        r.collisions,
        r.candidates,
        [r.theta.mean, r.tau_tr.mean, r.tau_rot.mean, r.theta.stderr].map(f64::to_bits),
    )
}

/// `--until-stationary` on an identical impurity (stationary from the start): stops as
/// stationary, below the cap, with every ratio at the requested precision and 1 within 4
/// sigma; the same numbers on 1 and 2 threads.
#[test]
fn until_stationary_stops_at_the_requested_precision_reproducibly() {
    let p = ImpurityProblem::paper_scene();
    let s = DsmcSettings {
        until_stationary: true,
        target_stderr: 0.01,
        ..settings(1000, 1000, 20_000.0, 4, 3)
    };
    let on = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| simulate(&p, &s, &quiet()).unwrap())
    };
    let r = on(2);
    assert_eq!(r.stopped, Stopped::Stationary, "{:?}", r.nonstationary);
    assert!(r.stationary && r.collisions_per_particle < 20_000.0);
    for e in [&r.theta, &r.tau_tr, &r.tau_rot] {
        assert!(e.stationary && e.stderr <= 0.01 * e.mean, "{e:?}");
        assert!(e.correlation_time > 0.0 && e.replicas == 4);
    }
    for e in [&r.tau_tr, &r.tau_rot] {
        assert!((e.mean - 1.0).abs() < 4.0 * e.stderr, "{e:?}");
    }
    assert_eq!(key(&r), key(&on(1)));
}

/// A run reaching its cap first is `stationary: false` and says so.
#[test]
fn capped_run_is_not_stationary() {
    let s = DsmcSettings {
        until_stationary: true,
        ..settings(1000, 1000, 300.0, 2, 1)
    };
    let r = simulate(&heavy(), &s, &quiet()).unwrap();
    assert_eq!(r.stopped, Stopped::Cap);
    assert!(!r.stationary);
    // the last step may overshoot by its max(16, N2/16) candidates: < 0.13 collisions per particle
    assert!(r.collisions_per_particle >= 300.0 && r.collisions_per_particle < 300.13);
}

/// A replica continued in chunks is bit-identical to one run in one go (same particles, same
/// random stream, same samples).
#[test]
fn chunked_replica_equals_one_run() {
    let p = heavy();
    let s = settings(300, 200, 60.0, 1, 5);
    let init = InitialState::default();
    let o = ReplicaOptions::default();
    let whole = continue_replica(&p, &s, &init, 0, &o, &|| {}, None, 60);
    let a = continue_replica(&p, &s, &init, 0, &o, &|| {}, None, 17);
    let b = continue_replica(&p, &s, &init, 0, &o, &|| {}, Some(a), 41);
    let c = continue_replica(&p, &s, &init, 0, &o, &|| {}, Some(b), 60);
    assert_eq!(whole.series.len(), 61);
    assert_eq!(whole.series, c.series);
    assert_eq!(whole.rates, c.rates);
    assert_eq!(whole.host.accepted, c.host.accepted);
}

/// `--initial theory`: the first sample is exactly at the Maxwellian theory's HCS ratios.
#[test]
fn initial_theory_starts_at_the_theory_ratios() {
    let p = heavy();
    let s = DsmcSettings {
        initial_theory: true,
        ..settings(500, 500, 2.0, 1, 1)
    };
    let r = simulate(&p, &s, &quiet()).unwrap();
    let host = roughgas::theory::host_hcs(&p);
    let imp = roughgas::theory::impurity_hcs(&p);
    let o = &r.series[0];
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
    assert!(close(o.theta(), host.theta().unwrap()));
    assert!(close(o.tau_tr(), imp.tau_tr().unwrap()));
    assert!(close(o.tau_rot(), imp.tau_rot().unwrap()));
}

/// A long sampling interval no longer stalls (maintenance every collision per particle,
/// dsmc.md §3.1): the run ends at its length, and its physics (theta of the default scene)
/// agrees within 4 combined sigma with a run sampled every collision per particle.
#[test]
fn long_sample_interval_runs_to_its_length_with_the_same_physics() {
    let p = ImpurityProblem::paper_scene();
    let base = settings(1000, 0, 1200.0, 4, 7);
    let long = DsmcSettings {
        sample_interval: 20.0,
        ..base.clone()
    };
    let (a, b) = (
        simulate(&p, &base, &quiet()).unwrap(),
        simulate(&p, &long, &quiet()).unwrap(),
    );
    assert!(b.collisions_per_particle >= 1200.0 && b.collisions_per_particle < 1200.13);
    let comb = a.theta.stderr.hypot(b.theta.stderr);
    assert!(
        (a.theta.mean - b.theta.mean).abs() < 4.0 * comb,
        "{:?} {:?}",
        a.theta,
        b.theta
    );
    assert!(
        (b.zeta.mean / a.zeta.mean - 1.0).abs()
            < 4.0 * a.zeta.stderr.hypot(b.zeta.stderr) / a.zeta.mean
    );
}
