//! Interruption of a DSMC run (own test binary: the interrupt flag is process-global, so no
//! other test may run beside this one).

use roughgas::dsmc::{simulate, DsmcSettings, RunOptions};
use roughgas::ImpurityProblem;

#[test]
fn interruption_stops_early_and_says_so() {
    let p = ImpurityProblem::seed_default();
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
