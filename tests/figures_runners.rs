//! The DSMC and MD adapters behind the figures report exactly what the methods measure (same
//! seed, same numbers: field by field against the method's own report), and for an impurity
//! identical to the host the ratios they return are 1 within the statistical scatter of a
//! short run (swapping tau_tr/theta or host/impurity in the mapping would fail this).

use roughgas::figures::runners::{DsmcRunner, MdRunner};
use roughgas::figures::sim::{hcs_start, RunSize, SimRequest, Simulator, Source};
use roughgas::model::ImpurityProblem;

#[test]
fn dsmc_adapter_maps_the_report_and_identical_impurity_has_unit_ratios() {
    let p = ImpurityProblem::paper_scene();
    let size = RunSize {
        hosts: 2000,
        impurities: 2000,
        collisions_per_particle: 150.0,
        replicas: 2,
        seed: 7,
    };
    let start = hcs_start(&p);
    let runner = DsmcRunner::default();
    let req = SimRequest {
        size,
        keep_series: true,
        initial: Some(start),
        until_stationary: None,
        md_packings: None,
    };
    let r = runner.run(&p, &req).unwrap();
    let initial = roughgas::dsmc::InitialState {
        theta: start.theta,
        tau_tr: 1.0,
        tau_rot: 1.0,
    };
    let direct = roughgas::dsmc::simulate(
        &p,
        &runner.settings(&req),
        &roughgas::dsmc::RunOptions {
            quiet: true,
            keep_series: true,
            initial: Some(initial),
        },
    )
    .unwrap();
    assert_eq!(r.source, Source::Dsmc);
    assert_eq!(
        (r.tau_tr.mean, r.tau_tr.stderr, r.tau_tr.stationary),
        (
            direct.tau_tr.mean,
            direct.tau_tr.stderr,
            direct.tau_tr.stationary
        )
    );
    assert_eq!(
        (r.tau_rot.mean, r.theta.mean),
        (direct.tau_rot.mean, direct.theta.mean)
    );
    assert_eq!(
        r.impurity.unwrap().a02.mean,
        direct.cumulants.impurity.a02.mean
    );
    assert_eq!(r.host.unwrap().a11.mean, direct.cumulants.host.a11.mean);
    assert_eq!(r.series.len(), direct.series.len());
    for v in [r.tau_tr, r.tau_rot] {
        assert!((v.mean - 1.0).abs() < 0.05, "identical impurity: {v:?}");
    }
    // the host starts at the theory's theta; the Maxwellian theta is within a few per cent
    assert!(
        (r.theta.mean / start.theta - 1.0).abs() < 0.1,
        "theta {} vs {}",
        r.theta.mean,
        start.theta
    );
    assert!(r.cpu_seconds > 0.0);
}

#[test]
fn md_adapter_maps_the_report_and_identical_impurity_has_unit_ratios() {
    let p = ImpurityProblem::paper_scene();
    let size = RunSize {
        hosts: 1000,
        impurities: 200,
        collisions_per_particle: 60.0,
        replicas: 1,
        seed: 3,
    };
    let runner = MdRunner::default();
    let req = SimRequest {
        size,
        keep_series: false,
        initial: None,
        until_stationary: None,
        md_packings: None,
    };
    let r = runner.run(&p, &req).unwrap();
    let direct = roughgas::md::simulate(
        &p,
        &runner.settings(&req),
        &roughgas::md::RunOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(r.source, Source::Md);
    assert_eq!(
        (r.tau_tr.mean, r.tau_rot.mean, r.theta.mean),
        (direct.tau_tr.mean, direct.tau_rot.mean, direct.theta.mean)
    );
    assert_eq!(
        r.tau_tr.stationary,
        direct.tau_tr.stationary && direct.homogeneous && direct.failure.is_none()
    );
    for v in [r.tau_tr, r.tau_rot] {
        assert!((v.mean - 1.0).abs() < 0.2, "identical impurity: {v:?}");
    }
    assert!(r.cpu_seconds > 0.0);
}
