//! The figures' DSMC adapter with one host for several points (dsmc.md §8.3): each point is
//! exactly the driver's report of its species (same seed, same numbers), and the cache
//! serves a shared point to a later single request without running it again.

use roughgas::dsmc::{simulate_species, Checkpointing, InitialState, RunOptions, SpeciesSet};
use roughgas::figures::runners::DsmcRunner;
use roughgas::figures::sim::{hcs_start, Cached, RunSize, SimRequest, Simulator};
use roughgas::model::ImpurityProblem;

fn sized(s: f64) -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
}

#[test]
fn shared_points_are_the_drivers_species_reports_and_are_cached() {
    let problems = vec![sized(0.5), sized(1.0), sized(1.25)];
    let req = SimRequest {
        size: RunSize {
            hosts: 500,
            impurities: 300,
            collisions_per_particle: 30.0,
            replicas: 2,
            seed: 9,
        },
        keep_series: false,
        initial: Some(hcs_start(&problems[0])),
        until_stationary: None,
        md_packings: None,
    };
    let runner = DsmcRunner::default();
    let cached = Cached::new(&runner);
    let points = cached.run_shared(&problems, &req).unwrap();
    let start = hcs_start(&problems[0]);
    let direct = simulate_species(
        &SpeciesSet::tracers(problems.clone()).unwrap(),
        &runner.settings(&req),
        &RunOptions {
            quiet: true,
            keep_series: false,
            initial: Some(InitialState {
                theta: start.theta,
                tau_tr: 1.0,
                tau_rot: 1.0,
            }),
        },
        &Checkpointing::default(),
    )
    .unwrap();
    assert_eq!(points.len(), 3);
    for (p, d) in points.iter().zip(&direct) {
        assert_eq!(p.tau_tr.mean, d.tau_tr.mean);
        assert_eq!(p.tau_rot.stderr, d.tau_rot.stderr);
        assert_eq!(p.theta.mean, d.theta.mean);
        assert_eq!(p.collisions_per_particle, d.collisions_per_particle);
        assert!(p.cpu_seconds > 0.0);
    }
    // a later single request of a shared point comes from the cache, bit for bit
    let again = cached.run(&problems[1], &req).unwrap();
    assert_eq!(again.tau_tr.mean, points[1].tau_tr.mean);
    assert_eq!(again.cpu_seconds, points[1].cpu_seconds);
}
