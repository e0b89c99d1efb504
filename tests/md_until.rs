//! `--until-stationary`, `--target-stderr` and `--initial theory` of the MD verifier
//! (derivations/md.md §4, eqs. 1.3, 4.6).

use roughgas::md::{self, Initial, MdSettings, RunOptions, Stopped};
use roughgas::theory::{host_hcs, impurity_hcs};
use roughgas::ImpurityProblem;

fn seed_scene() -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.25f64.powi(3), 1.25).unwrap()
}

fn quiet() -> RunOptions {
    RunOptions {
        quiet: true,
        keep_series: true,
        ..Default::default()
    }
}

/// With a reachable target the run stops early, says why, and every ratio meets the target;
/// with the same target but a cap too short it runs to the cap and is reported not stationary.
#[test]
fn until_stationary_stops_at_the_target_or_reports_the_cap() {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    // the verdict needs >= 100 correlation times (~12 collisions per particle for theta,
    // observables.md eq. 2.7): a cap of 4000 is reachable, one of 10 is not
    let s = MdSettings {
        hosts: 1000,
        impurities: 1000,
        collisions_per_particle: 4000.0,
        until_stationary: true,
        target_stderr: 0.02,
        ..MdSettings::default()
    };
    let r = md::simulate(&p, &s, &quiet()).unwrap();
    assert_eq!(r.stopped, Stopped::Stationary, "{:?}", r.theta.reason);
    assert!(r.stationary && r.collisions_per_particle < 4000.0);
    for e in [&r.theta, &r.tau_tr, &r.tau_rot] {
        assert!(e.stationary && e.stderr <= 0.02 * e.mean.abs(), "{e:?}");
    }
    let capped = MdSettings {
        collisions_per_particle: 10.0,
        ..s
    };
    let r = md::simulate(&p, &capped, &quiet()).unwrap();
    assert_eq!(r.stopped, Stopped::Cap);
    assert!(!r.stationary);
    assert_eq!(r.collisions_per_particle, 10.0);
}

/// `--initial theory` starts at the theory's HCS ratios: the start sample's T2rot/T2tr and
/// T1tr/T2tr, T1rot/T2rot equal theta, tau_tr, tau_rot up to the sampling noise of N
/// Maxwellian draws (relative sd sqrt(2/(3N)) per temperature; 5 sigma of both temperatures).
#[test]
fn initial_theory_starts_at_the_theory_ratios() {
    let p = seed_scene();
    let s = MdSettings {
        hosts: 4000,
        impurities: 4000,
        collisions_per_particle: 0.5,
        initial: Initial::Theory,
        ..MdSettings::default()
    };
    let r = md::simulate(&p, &s, &quiet()).unwrap();
    let o = &r.series[0].observation;
    let theta = host_hcs(&p).theta().unwrap();
    let imp = impurity_hcs(&p);
    let tol = 5.0 * (2.0 * 2.0 / (3.0 * 4000.0f64)).sqrt();
    for (name, got, want) in [
        ("theta", o.theta(), theta),
        ("tau_tr", o.tau_tr(), imp.tau_tr().unwrap()),
        ("tau_rot", o.tau_rot(), imp.tau_rot().unwrap()),
    ] {
        assert!((got / want - 1.0).abs() < tol, "{name}: {got} vs {want}");
    }
    // the default start is equal temperatures
    let eq = md::simulate(
        &p,
        &MdSettings {
            initial: Initial::Equal,
            ..s
        },
        &quiet(),
    )
    .unwrap();
    let o = &eq.series[0].observation;
    assert!((o.tau_tr() - 1.0).abs() < tol && (o.theta() - 1.0).abs() < tol);
}

/// MD theta against a stored long-run DSMC value of the seed scene (alpha 0.9, beta -0.5,
/// kappa 2/5; DSMC theta = 0.3247 +- 0.0003, issue 15), not against the Maxwellian theory.
/// MD at phi = 0.02 sits measurably above DSMC (finite density): with the sizes of this test,
/// `roughgas md --size-ratio 1.25 --mass-ratio 1.953125 --hosts 4000 --impurities 4000
/// --collisions-per-particle 3000 --seed 11 --initial theory --json` gives theta =
/// 0.3286 +- 0.0007, so MD - DSMC = +0.0039 +- 0.0008 (the same DSMC at 4000 hosts, 4 x 2000
/// collisions per particle: 0.3254 +- 0.0005; tests/cross_method.rs compares the two live).
/// The window is 4 combined standard errors (this run's, the stored value's and the measured
/// difference's) around that difference; run until the relative error is 0.35 %, so that the
/// window (~1.7 %) is below a 2 % error in theta.
#[test]
fn md_theta_matches_long_run_dsmc() {
    let (dsmc, dsmc_err): (f64, f64) = (0.3247, 0.0003);
    let (delta, delta_err): (f64, f64) = (0.0039, 0.0008);
    let s = MdSettings {
        hosts: 4000,
        impurities: 0,
        collisions_per_particle: 4000.0,
        until_stationary: true,
        target_stderr: 0.0035,
        ..MdSettings::default()
    };
    let r = md::simulate(&seed_scene(), &s, &quiet()).unwrap();
    assert_eq!(r.stopped, Stopped::Stationary, "{:?}", r.theta);
    let e = &r.theta;
    let tol = 4.0 * (e.stderr.powi(2) + dsmc_err.powi(2) + delta_err.powi(2)).sqrt();
    assert!(tol < 0.02 * dsmc, "tolerance {tol} too wide to see 2 %");
    assert!(
        (e.mean - delta - dsmc).abs() < tol,
        "MD theta {} +- {} minus the measured {delta} vs DSMC {dsmc} (tolerance {tol})",
        e.mean,
        e.stderr
    );
}
