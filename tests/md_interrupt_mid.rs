//! Interruption in the middle of a sampling interval (own test binary: the interrupt flag is
//! process-global).

mod common;

use common::interrupt::{lock, request_after};
use roughgas::md::{self, MdSettings, RunOptions};
use roughgas::ImpurityProblem;

fn problem(alpha: f64, beta: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, 0.4, 0.4, 1.25f64.powi(3), 1.25).unwrap()
}

fn settings(hosts: usize, impurities: usize, packing: f64, cpp: f64, seed: u64) -> MdSettings {
    MdSettings {
        hosts,
        impurities,
        packing,
        collisions_per_particle: cpp,
        seed,
        ..MdSettings::default()
    }
}

/// An interruption in the middle of a sampling interval (issue 15): the run stops between two
/// samples, writes its checkpoint, and resuming it to a later length gives the same samples,
/// bit for bit, as one uninterrupted run of that length.
#[test]
fn interruption_mid_interval_checkpoints_and_resumes_bit_identically() {
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    let p = problem(0.9, -0.5);
    let long = MdSettings {
        sample_every: 200.0,
        ..settings(4000, 400, 0.02, 1000.0, 3)
    };
    let stopper = request_after(400);
    let with_ck = |resume: bool| RunOptions {
        quiet: true,
        keep_series: true,
        checkpoint: Some((ck.clone(), 1e9)),
        resume: resume.then(|| ck.clone()),
        ..Default::default()
    };
    let first = md::simulate(&p, &long, &with_ck(false)).unwrap();
    stopper.join().unwrap();
    roughgas::interrupt::reset();
    assert!(first.interrupted && first.collisions_per_particle < 1000.0);
    let clock = first.collisions_per_particle;
    let last_sample = first.series.last().unwrap().observation.time;
    assert!(
        clock > last_sample,
        "stopped mid-interval: clock {clock}, last sample {last_sample}"
    );
    let to = MdSettings {
        collisions_per_particle: clock.ceil() + 2.0,
        ..long.clone()
    };
    let resumed = md::simulate(&p, &to, &with_ck(true)).unwrap();
    let straight = md::simulate(
        &p,
        &to,
        &RunOptions {
            quiet: true,
            keep_series: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!resumed.interrupted);
    assert_eq!(resumed.collisions_per_particle, to.collisions_per_particle);
    assert_eq!(resumed.series, straight.series);
    assert_eq!(resumed.collisions, straight.collisions);
}
