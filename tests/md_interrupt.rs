//! Interruption of an MD run (own test binary: the interrupt flag is process-global).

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
