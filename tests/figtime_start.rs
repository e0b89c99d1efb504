//! A start of fig2's DSMC at the theory's HCS (`figures::sim::theory_start`, dsmc.md eq. 5.4)
//! instead of tau = 1, measured as a lever (not used by the figures: at 0.3 % it is not proven
//! unbiased). It must not bias the answer: near the rotational runaway heavy
//! impurities relax critically slowly, so a run started close to a theory's value could look
//! stationary while still drifting. Checked at sigma1/sigma2 = 2, alpha = 0.9 (tau_rot ~ 2e4,
//! 2570 collisions per particle from tau = 1 at fig2's size):
//! - the runs from tau = 1 and from the theory agree within 3 combined standard errors, and the
//!   test has the power to see a 2 % bias (3 combined errors < 2 % of the value, asserted);
//! - a deliberately wrong start (the theory x1.5) is seen as a transient (a significant
//!   relaxation mode, observables.md 2.4) and still ends on the same values.
//!
//! The default suite runs 1500 hosts + 1500 tracers until stationary with errors <= 0.4 %; the
//! ignored test runs fig2's own size and target (1 %) at the ten heavy points of fig2a and fig2b.

use roughgas::figures::runners::DsmcRunner;
use roughgas::figures::sim::{hcs_start, theory_start, RunSize, SimPoint, SimRequest, Simulator};
use roughgas::model::ImpurityProblem;
use roughgas::theory::evolution::RatioState;

fn run(p: &ImpurityProblem, size: RunSize, target: f64, initial: RatioState) -> SimPoint {
    DsmcRunner::default()
        .run(
            p,
            &SimRequest {
                size,
                keep_series: false,
                initial: Some(initial),
                until_stationary: Some(target),
                md_packings: None,
            },
        )
        .unwrap()
}

/// z = 3 combined standard errors: the verdict's z of 3.59 per test (observables.md 2.10)
/// rounded down, so a true difference of 3 sigma fails half of the time at most while a pure
/// fluctuation passes in 99.7 % of seeds.
const Z: f64 = 3.0;

/// `a` and `b` agree within Z combined errors; returns the tolerance relative to the mean.
fn agree(what: &str, a: &roughgas::figures::sim::Value, b: &roughgas::figures::sim::Value) -> f64 {
    let tol = Z * (a.stderr.powi(2) + b.stderr.powi(2)).sqrt();
    assert!(
        (a.mean - b.mean).abs() <= tol,
        "{what}: {} ± {} against {} ± {}",
        a.mean,
        a.stderr,
        b.mean,
        b.stderr
    );
    tol / a.mean.abs()
}

fn check(alpha: f64, size_ratio: f64, size: RunSize, target: f64, power: bool) {
    let p = roughgas::figures::fig2::scene(alpha, size_ratio).unwrap();
    let from_one = run(&p, size, target, hcs_start(&p));
    let theory = theory_start(&p);
    assert!(
        theory.tau_rot > 10.0,
        "the theory start is used: {theory:?}"
    );
    let from_theory = run(&p, size, target, theory);
    let wrong = RatioState {
        tau_tr: 1.5 * theory.tau_tr,
        tau_rot: 1.5 * theory.tau_rot,
        ..theory
    };
    let from_wrong = run(&p, size, target, wrong);
    for r in [&from_one, &from_theory, &from_wrong] {
        assert!(r.tau_tr.stationary && r.tau_rot.stationary, "{r:?}");
    }
    let where_ = format!("alpha {alpha}, sigma1/sigma2 {size_ratio}");
    for (q, a, b, c) in [
        (
            "tau_tr",
            &from_one.tau_tr,
            &from_theory.tau_tr,
            &from_wrong.tau_tr,
        ),
        (
            "tau_rot",
            &from_one.tau_rot,
            &from_theory.tau_rot,
            &from_wrong.tau_rot,
        ),
    ] {
        let rel = agree(&format!("{where_} {q}, from 1 vs from the theory"), a, b);
        agree(&format!("{where_} {q}, from the theory vs x1.5"), b, c);
        if power {
            // a 2 % bias would be seen
            assert!(rel < 0.02, "{where_} {q}: tolerance {rel} of the value");
        }
    }
    // the wrong start is measured as a transient, not taken for the stationary state
    assert!(
        from_wrong.relaxation_time > 0.0,
        "{where_}: the x1.5 start showed no transient: {from_wrong:?}"
    );
}

#[test]
fn theory_start_does_not_bias_a_heavy_impurity() {
    let size = RunSize {
        hosts: 1500,
        impurities: 1500,
        collisions_per_particle: 40_000.0,
        replicas: 4,
        seed: 3,
    };
    // target 0.4 %: 3 combined errors of two runs <= 1.7 % < 2 %
    check(0.9, 2.0, size, 0.004, true);
}

#[test]
#[ignore = "fig2's size at ten heavy points: ~3 CPU-minutes"]
fn theory_start_does_not_bias_the_heavy_points_of_fig2() {
    let size = roughgas::figures::plan::fig2_dsmc_size(roughgas::figures::plan::Quality::Full);
    for alpha in [0.9, 0.7] {
        for s in [1.4, 1.5, 1.7, 2.0, 2.5] {
            check(alpha, s, size, 0.01, false);
        }
    }
}

#[test]
fn theory_start_is_the_galerkin_hcs_in_3d_and_the_host_start_for_disks() {
    let p = roughgas::figures::fig2::scene(0.9, 1.5).unwrap();
    let g = theory_start(&p);
    // theory_start is E = 0 (its measured level; the default is E = 1 since galerkin.md §17)
    let ladder = roughgas::theory::galerkin::resolutions(None, None, None, Some(0)).unwrap();
    let f = roughgas::theory::galerkin::GalerkinPoint::solve(&p, &ladder, None).unwrap();
    let f = f.finest();
    assert_eq!(
        (Some(g.theta), Some(g.tau_tr), Some(g.tau_rot)),
        (f.theta, f.tau_tr, f.tau_rot)
    );
    let d = roughgas::figures::fig2::scene_in(roughgas::model::Dimension::Two, 0.9, 1.5).unwrap();
    assert_eq!(theory_start(&d), hcs_start(&d));
}
