//! Interruption of a DSMC run (own test binary: the interrupt flag is process-global, so no
//! other test may run beside this one).

mod common;

use common::interrupt::{cli_interrupted_twice, lock, request_after};
use roughgas::dsmc::{simulate, DsmcSettings, RunOptions};
use roughgas::ImpurityProblem;

#[test]
fn interruption_stops_early_and_says_so() {
    let _g = lock();
    let p = ImpurityProblem::paper_scene();
    roughgas::interrupt::request();
    let r = simulate(
        &p,
        &DsmcSettings {
            hosts: 500,
            impurities: 100,
            collisions_per_particle: 100.0,
            replicas: 2,
            ..Default::default()
        },
        &RunOptions {
            quiet: true,
            ..Default::default()
        },
    );
    roughgas::interrupt::reset();
    let r = r.unwrap();
    assert!(r.interrupted);
    assert!(r.collisions_per_particle < 100.0);
}

/// `roughgas dsmc --json`, interrupted in the middle of its run by SIGINT delivered twice
/// within a millisecond (as `timeout -s INT` delivers it: to the process and to its group),
/// writes its partial result as complete JSON marked `"interrupted": true` and exits 3; before
/// the grace period, the second copy exited 130 with nothing written about 1 time in 8.
#[test]
fn cli_interrupted_twice_writes_the_partial_result_and_exits_3() {
    for _ in 0..3 {
        let v = cli_interrupted_twice(
            &[
                "dsmc",
                "--hosts",
                "2000",
                "--impurities",
                "200",
                "--collisions-per-particle",
                "100000",
                "--replicas",
                "2",
                "--json",
            ],
            1500,
        );
        assert!(v["collisions_per_particle"].as_f64().unwrap() < 100000.0);
    }
}

/// Interrupted in the middle of a run (issue 14): the report counts the collisions actually
/// done, not the last sample's time, says `stopped: interrupted`, and pools only replicas
/// long enough; likewise for `until_stationary`.
#[test]
fn interruption_mid_run_counts_what_was_done() {
    let _g = lock();
    use roughgas::dsmc::Stopped;
    let p = ImpurityProblem::paper_scene();
    for until in [false, true] {
        let stopper = request_after(400);
        let s = DsmcSettings {
            hosts: 20_000,
            impurities: 1000,
            collisions_per_particle: 100_000.0,
            sample_interval: 50.0,
            replicas: 1,
            until_stationary: until,
            ..Default::default()
        };
        let r = simulate(
            &p,
            &s,
            &RunOptions {
                quiet: true,
                ..Default::default()
            },
        )
        .unwrap();
        stopper.join().unwrap();
        roughgas::interrupt::reset();
        assert!(
            r.interrupted && r.stopped == Stopped::Interrupted,
            "{until}"
        );
        let done = r.host_collisions as f64 / 10_000.0;
        assert!(done > 0.0);
        assert_eq!(r.collisions_per_particle, done);
        assert_eq!(r.replicas_pooled + r.short_replicas, 1);
        assert!(!r.stationary);
    }
}
