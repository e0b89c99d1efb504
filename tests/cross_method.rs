//! Three independent routes on the seed scene (alpha = 0.9, beta = -0.5, kappa = 2/5, size ratio
//! 1.25, mass ratio 1.25^3): DSMC (exact solution of the Boltzmann/Boltzmann-Lorentz equations),
//! MD at volume fraction 0.02 (no molecular chaos assumed) and the Maxwellian theory.
//! DSMC and MD must agree within statistics plus the small density corrections of phi = 0.02;
//! both may differ from the theory by what the Maxwellian approximation misses.

use roughgas::dsmc::{self, DsmcSettings};
use roughgas::md::{self, MdSettings};
use roughgas::observe::Estimate;
use roughgas::theory::impurity_hcs;
use roughgas::ImpurityProblem;

fn seed_scene() -> ImpurityProblem {
    let s: f64 = 1.25;
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s.powi(3), s).unwrap()
}

/// |a - b| within `k` combined standard errors plus a relative allowance `rel`.
fn agree(name: &str, a: &Estimate, b: &Estimate, k: f64, rel: f64) {
    let tol = k * (a.stderr * a.stderr + b.stderr * b.stderr).sqrt() + rel * b.mean.abs();
    assert!(
        (a.mean - b.mean).abs() <= tol,
        "{name}: {:.4} +- {:.4} vs {:.4} +- {:.4} (tolerance {tol:.4})",
        a.mean,
        a.stderr,
        b.mean,
        b.stderr
    );
}

fn run(
    hosts_dsmc: usize,
    hosts_md: usize,
    impurities_md: usize,
    cpp: f64,
) -> (dsmc::DsmcReport, md::MdReport) {
    let p = seed_scene();
    let ds = DsmcSettings {
        hosts: hosts_dsmc,
        impurities: hosts_dsmc,
        collisions_per_particle: cpp,
        replicas: 2,
        seed: 7,
        ..Default::default()
    };
    let d = dsmc::simulate(
        &p,
        &ds,
        &dsmc::RunOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    let ms = MdSettings {
        hosts: hosts_md,
        impurities: impurities_md,
        collisions_per_particle: cpp,
        seed: 7,
        ..Default::default()
    };
    let m = md::simulate(
        &p,
        &ms,
        &md::RunOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(m.homogeneous, "MD box must stay homogeneous at this size");
    (d, m)
}

#[test]
fn dsmc_md_and_theory_agree_on_the_seed_scene_short() {
    let (d, m) = run(4000, 2000, 40, 120.0);
    let th = impurity_hcs(&seed_scene());
    // DSMC vs MD: statistics + 3 % for density corrections at phi = 0.02
    agree("theta (MD vs DSMC)", &m.theta, &d.theta, 4.0, 0.03);
    agree("tau_tr (MD vs DSMC)", &m.tau_tr, &d.tau_tr, 4.0, 0.05);
    // both vs the Maxwellian theory: theta is known to be ~5 % low for these parameters
    let t = th.host.theta().unwrap();
    assert!(
        (d.theta.mean / t - 1.0).abs() < 0.08,
        "DSMC theta {} vs theory {t}",
        d.theta.mean
    );
    assert!((d.tau_tr.mean / th.tau_tr().unwrap() - 1.0).abs() < 0.05);
    assert!((d.tau_rot.mean / th.tau_rot().unwrap() - 1.0).abs() < 0.15);
}

#[test]
#[ignore = "long: about a minute of CPU"]
fn dsmc_md_and_theory_agree_on_the_seed_scene_long() {
    let (d, m) = run(20000, 20000, 400, 400.0);
    agree("theta (MD vs DSMC)", &m.theta, &d.theta, 4.0, 0.02);
    agree("tau_tr (MD vs DSMC)", &m.tau_tr, &d.tau_tr, 4.0, 0.03);
    agree("tau_rot (MD vs DSMC)", &m.tau_rot, &d.tau_rot, 4.0, 0.05);
}
