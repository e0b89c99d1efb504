//! `md --replicas R --until-stationary` (derivations/md.md eq. 6.1a): the replicas run in
//! lockstep chunks and one pooled verdict stops them all. Every test takes the interrupt lock
//! (one of them interrupts, and the flag is process-global).

mod common;

use common::interrupt::{lock, request_after};
use roughgas::md::{self, MdReport, MdSettings, RunOptions, Stopped};
use roughgas::ImpurityProblem;

fn problem() -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap()
}

fn quiet() -> RunOptions {
    RunOptions {
        quiet: true,
        ..Default::default()
    }
}

/// A small scene run until stationary with a loose target.
fn until(replicas: usize, impurities: usize, target: f64, cap: f64) -> MdSettings {
    MdSettings {
        hosts: 400,
        impurities,
        collisions_per_particle: cap,
        until_stationary: true,
        target_stderr: target,
        replicas,
        seed: 7,
        ..MdSettings::default()
    }
}

/// The report's numbers: everything but the timings.
fn numbers(r: &MdReport) -> serde_json::Value {
    let mut v = serde_json::to_value(r).unwrap();
    let o = v.as_object_mut().unwrap();
    for k in [
        "timings",
        "wall_seconds",
        "collisions_per_second",
        "event_costs",
    ] {
        o.remove(k);
    }
    v
}

fn in_pool(threads: usize, p: &ImpurityProblem, s: &MdSettings) -> MdReport {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| md::simulate(p, s, &quiet()).unwrap())
}

/// The sample counts at which the until-stationary check runs (md.md §4): after the first
/// sample (2 samples with the start one), then max(k + 10 collisions per particle, k + 10 %).
fn checks(sample_every: f64, up_to: u64) -> Vec<u64> {
    let mut k = 2u64;
    let mut out = Vec::new();
    while k <= up_to {
        out.push(k);
        k = (k + (10.0 / sample_every).ceil() as u64).max(k + k / 10);
    }
    out
}

/// Whether a fixed-length report passes the until-stationary verdict: every ratio stationary
/// with relative stderr <= target, the gas homogeneous.
fn passes(r: &MdReport, target: f64) -> bool {
    r.homogeneous
        && [&r.theta, &r.tau_tr, &r.tau_rot]
            .iter()
            .all(|e| e.stationary && e.stderr <= target * e.mean.abs())
}

/// The stop is at a check point of the chunk rule, where the fixed-length run of that length
/// (the plain path, each replica its own trajectory) passes the verdict and gives the same
/// numbers, while the fixed-length run to the check before does not pass.
fn stops_at_the_first_passing_check(s: &MdSettings, r: &MdReport) {
    let p = problem();
    assert_eq!(r.stopped, Stopped::Stationary, "{:?}", r.tau_rot);
    assert!(r.stationary && r.collisions_per_particle < s.collisions_per_particle);
    let k = (r.collisions_per_particle / s.sample_every).round() as u64 + 1;
    let ks = checks(s.sample_every, k);
    assert_eq!(
        ks.last(),
        Some(&k),
        "stop at {k} samples, not a check: {ks:?}"
    );
    let fixed = |k: u64| MdSettings {
        until_stationary: false,
        collisions_per_particle: (k - 1) as f64 * s.sample_every,
        ..s.clone()
    };
    let same = md::simulate(&p, &fixed(k), &quiet()).unwrap();
    assert!(passes(&same, s.target_stderr));
    for (a, b) in [
        (&same.theta, &r.theta),
        (&same.tau_tr, &r.tau_tr),
        (&same.tau_rot, &r.tau_rot),
    ] {
        assert_eq!(a, b);
    }
    assert_eq!(same.collisions, r.collisions);
    assert_eq!(same.events, r.events);
    if ks.len() >= 2 {
        let before = md::simulate(&p, &fixed(ks[ks.len() - 2]), &quiet()).unwrap();
        assert!(!passes(&before, s.target_stderr), "{:?}", before.tau_rot);
    }
}

/// (a) Two replicas until stationary: the same numbers with 1 and with 2 threads, the stop at
/// the first check where the pooled verdict passes, the replicas' trajectories those of the
/// plain replicated run.
#[test]
fn replicas_until_stationary_are_thread_count_independent_and_stop_at_the_pooled_verdict() {
    let _g = lock();
    let p = problem();
    let s = until(2, 400, 0.03, 3000.0);
    let one = in_pool(1, &p, &s);
    let two = in_pool(2, &p, &s);
    assert_eq!(numbers(&one), numbers(&two));
    assert_eq!(one.replicas, 2);
    assert_eq!(one.theta.replicas, 2);
    stops_at_the_first_passing_check(&s, &one);
}

/// (b) One replica is the single trajectory's loop, unchanged: its stop is the first check at
/// which the plain fixed-length run passes, with the same numbers.
#[test]
fn one_replica_until_stationary_is_the_single_trajectory_loop() {
    let _g = lock();
    let s = until(1, 400, 0.03, 3000.0);
    let r = md::simulate(&problem(), &s, &quiet()).unwrap();
    assert_eq!(r.replicas, 1);
    stops_at_the_first_passing_check(&s, &r);
}

/// (c) Host-only, two replicas: a loose target stops before the cap with "stationary"; an
/// impossible one runs to the cap, reported not stationary, its error bar the reason.
#[test]
fn pooled_verdict_stops_a_stationary_host_run_or_reports_the_cap() {
    let _g = lock();
    let p = problem();
    let s = until(2, 0, 0.02, 2000.0);
    let r = md::simulate(&p, &s, &quiet()).unwrap();
    assert_eq!(r.stopped, Stopped::Stationary, "{:?}", r.theta);
    assert!(r.stationary && r.collisions_per_particle < 2000.0);
    assert!(r.theta.stationary && r.theta.stderr <= 0.02 * r.theta.mean);
    let hard = MdSettings {
        target_stderr: 1e-4,
        collisions_per_particle: 60.0,
        ..s
    };
    let r = md::simulate(&p, &hard, &quiet()).unwrap();
    assert_eq!(r.stopped, Stopped::Cap);
    assert!(!r.stationary);
    assert_eq!(r.collisions_per_particle, 60.0);
    assert!(r.theta.stderr > 1e-4 * r.theta.mean, "{:?}", r.theta);
}

/// An interruption stops every replica: the run reports "interrupted", short of the cap.
#[test]
fn interruption_stops_every_replica() {
    let _g = lock();
    let s = MdSettings {
        hosts: 2000,
        ..until(2, 200, 1e-4, 1e5)
    };
    let stopper = request_after(700);
    let r = md::simulate(&problem(), &s, &quiet());
    stopper.join().unwrap();
    roughgas::interrupt::reset();
    let r = r.unwrap();
    assert!(r.interrupted);
    assert_eq!(r.stopped, Stopped::Interrupted);
    assert!(r.collisions_per_particle < 1e5);
}

/// The command line takes `--replicas 2 --until-stationary` (refused before, md.md eq. 6.1)
/// and says where it stopped.
#[test]
fn cli_runs_replicas_until_stationary() {
    let _g = lock();
    let v = common::cli::run(&[
        "md",
        "--hosts",
        "400",
        "--impurities",
        "0",
        "--replicas",
        "2",
        "--until-stationary",
        "--target-stderr",
        "0.03",
        "--collisions-per-particle",
        "2000",
        "--json",
        "--quiet",
    ])
    .json();
    assert_eq!(v["replicas"], 2);
    assert_eq!(v["stopped"], "stationary");
    assert_eq!(v["stationary"], true);
    assert!(v["collisions_per_particle"].as_f64().unwrap() < 2000.0);
}
