//! Interruption of an MD run (own test binary: the interrupt flag is process-global).

mod common;

use common::interrupt::{cli_interrupted_twice, lock};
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

/// An interruption request stops the run at the next safe point with `interrupted = true`.
#[test]
fn interruption_stops_and_reports() {
    let _g = lock();
    let p = problem(0.9, -0.5);
    roughgas::interrupt::request();
    let r = md::simulate(
        &p,
        &settings(400, 8, 0.02, 50.0, 1),
        &RunOptions {
            quiet: true,
            ..Default::default()
        },
    );
    roughgas::interrupt::reset();
    let r = r.unwrap();
    assert!(r.interrupted);
    assert!(r.collisions_per_particle < 50.0);
}

/// `roughgas md --json` interrupted in the middle of its run (SIGINT twice, as a process-group
/// signal arrives) prints its partial result as JSON marked `"interrupted": true`, exit 3.
#[test]
fn cli_interrupted_twice_writes_the_partial_result_and_exits_3() {
    let v = cli_interrupted_twice(
        &[
            "md",
            "--hosts",
            "2000",
            "--impurities",
            "20",
            "--collisions-per-particle",
            "100000",
            "--json",
        ],
        1500,
    );
    assert!(v["collisions_per_particle"].as_f64().unwrap() < 100000.0);
}
