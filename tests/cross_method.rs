//! Three independent routes on the seed scene (alpha = 0.9, beta = -0.5, kappa = 2/5, size ratio
//! 1.25, mass ratio 1.25^3): DSMC (exact solution of the Boltzmann/Boltzmann-Lorentz equations),
//! MD at volume fraction 0.02 (no molecular chaos assumed) and the Maxwellian theory.
//!
//! DSMC and MD must agree within their error bars once the measured systematic difference of
//! MD at phi = 0.02 (finite density, and for tau_tr the O(phi) tracer artefact of md.md §9.3)
//! is taken out. Every window is `K sqrt(se_md^2 + se_dsmc^2 + se_delta^2)` around the measured
//! difference `delta` (`se_delta` its standard error); no percentages are chosen by hand.
//!
//! The differences were measured with the same sizes as the runs below, both started at the
//! theory's ratios:
//!
//! ```sh
//! roughgas md --size-ratio 1.25 --mass-ratio 1.953125 --hosts 2000 --impurities 2000 \
//!     --collisions-per-particle 6000 --seed 11 --initial theory --json
//! roughgas dsmc --size-ratio 1.25 --mass-ratio 1.953125 --hosts 2000 --impurities 2000 \
//!     --replicas 8 --collisions-per-particle 3000 --seed 11 --initial theory --json
//! ```
//!
//! MD: theta 0.32852 +- 0.00080, tau_tr 1.04570 +- 0.00053 (stationary, homogeneous); DSMC:
//! theta 0.32612 +- 0.00034, tau_tr 1.06109 +- 0.00028. So MD - DSMC = +0.0024 +- 0.0009 in
//! theta and -0.0154 +- 0.0006 in tau_tr ([`THETA_DELTA`], [`TAU_TR_DELTA`]). The same runs at
//! 4000 hosts (MD 3000, DSMC 4 x 2000
//! collisions per particle) gave theta 0.3286 +- 0.0007 vs 0.3254 +- 0.0005 and tau_tr
//! 1.0460 +- 0.0005 vs 1.0613 +- 0.0003; at phi = 0.005 (4000 hosts) the differences shrink
//! roughly in proportion to phi: theta +0.0005 +- 0.0009, tau_tr -0.0044 +- 0.0006.
//! tau_rot is not compared: the tracer artefact is +10 % at phi = 0.02 (md.md §9.3).

use roughgas::dsmc::{self, DsmcSettings};
use roughgas::md::{self, Initial, MdSettings};
use roughgas::observe::Estimate;
use roughgas::theory::impurity_hcs;
use roughgas::ImpurityProblem;

/// Standard errors in a window: a false alarm per comparison of 6e-5 for normal errors.
const K: f64 = 4.0;

/// Measured MD - DSMC difference of theta at phi = 0.02, 2000 hosts (mean, standard error).
const THETA_DELTA: (f64, f64) = (0.0024, 0.0009);
/// Measured MD - DSMC difference of tau_tr at phi = 0.02, 2000 hosts, tracer MD.
const TAU_TR_DELTA: (f64, f64) = (-0.0154, 0.0006);

fn seed_scene() -> ImpurityProblem {
    let s: f64 = 1.25;
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s.powi(3), s).unwrap()
}

/// `md - delta` and `dsmc` agree within `K` combined standard errors (the measured difference's
/// own error included), and that window is narrow enough to see a 2 % error in the quantity.
fn agree(name: &str, md: &Estimate, dsmc: &Estimate, (delta, se_delta): (f64, f64)) {
    assert!(md.stationary, "{name}: MD not stationary: {:?}", md.reason);
    assert!(
        dsmc.stationary,
        "{name}: DSMC not stationary: {:?}",
        dsmc.reason
    );
    let window = K * (md.stderr.powi(2) + dsmc.stderr.powi(2) + se_delta.powi(2)).sqrt();
    assert!(
        window < 0.02 * dsmc.mean.abs(),
        "{name}: window {window:.5} too wide to see a 2 % error in {:.4}",
        dsmc.mean
    );
    let diff = md.mean - delta - dsmc.mean;
    assert!(
        diff.abs() <= window,
        "{name}: MD {:.5} +- {:.5} (minus the measured {delta:+.5}) vs DSMC {:.5} +- {:.5}: \
         off by {diff:+.5}, window {window:.5}",
        md.mean,
        md.stderr,
        dsmc.mean,
        dsmc.stderr
    );
}

struct Sizes {
    hosts: usize,
    md_tracers: usize,
    md_cpp: f64,
    /// MD runs until every ratio is stationary at 1 % (md.md §6), `md_cpp` the cap.
    md_until_stationary: bool,
    dsmc_replicas: usize,
    dsmc_cpp: f64,
}

fn run(z: &Sizes) -> (dsmc::DsmcReport, md::MdReport) {
    let p = seed_scene();
    let ds = DsmcSettings {
        hosts: z.hosts,
        impurities: z.hosts,
        collisions_per_particle: z.dsmc_cpp,
        replicas: z.dsmc_replicas,
        seed: 7,
        initial_theory: true,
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
        hosts: z.hosts,
        impurities: z.md_tracers,
        packing: 0.02,
        collisions_per_particle: z.md_cpp,
        until_stationary: z.md_until_stationary,
        seed: 7,
        initial: Initial::Theory,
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
    assert!(
        d.stationary,
        "DSMC report not stationary: {:?}",
        d.nonstationary
    );
    // MD: only the compared estimates (theta, tau_tr) must be stationary, which `agree`
    // checks. tau_rot is not compared (the tracer artefact, module doc) and relaxes slowest: at
    // 3000 collisions per particle its stationary part spans 87-91 of the 100 pooled
    // correlation times in 2 of 5 realisations (seeds 8-12; theta and tau_tr stationary in all
    // 5), so a report-level verdict would test the seed, not the physics.
    (d, m)
}

/// The default-suite version. MD's theta is correlated over ~20 collisions per particle
/// (measured, beta = -0.5: slow spin relaxation) and tau_tr inherits tau_rot's 30-55 (the
/// slowest of its coupled series, observables.md eq. 2.5b), so a stationary verdict (100
/// correlation times, eq. 2.7) needs 3000-5500 collisions per particle of a single MD box:
/// a fixed 3000 passed or failed with the seed (seed 7 failed once md.md eq. 3.4b changed the
/// cell grid, 16 -> 18 cells a side: tau_tr's stationary part spanned 57 of its 100 pooled
/// correlation times). The box runs until stationary (capped at 8000; seed 7 stops at 6554):
/// ~20 s of CPU for a comparison that can see 2 %.
#[test]
fn dsmc_md_and_theory_agree_on_the_seed_scene_short() {
    let (d, m) = run(&Sizes {
        hosts: 2000,
        md_tracers: 200,
        md_cpp: 8000.0,
        md_until_stationary: true,
        dsmc_replicas: 8,
        dsmc_cpp: 1500.0,
    });
    agree("theta (MD vs DSMC)", &m.theta, &d.theta, THETA_DELTA);
    agree("tau_tr (MD vs DSMC)", &m.tau_tr, &d.tau_tr, TAU_TR_DELTA);
    // The Maxwellian theory misses the non-Maxwellian corrections, which lower theta here
    // (5 %, derivations/sonine.md §8): DSMC must resolve that sign.
    let t = impurity_hcs(&seed_scene()).host.theta().unwrap();
    assert!(
        d.theta.mean < t - K * d.theta.stderr,
        "DSMC theta {} +- {} vs Maxwellian theory {t}",
        d.theta.mean,
        d.theta.stderr
    );
}

#[test]
#[ignore = "long: several minutes of CPU"]
fn dsmc_md_and_theory_agree_on_the_seed_scene_long() {
    let (d, m) = run(&Sizes {
        hosts: 2000,
        md_tracers: 2000,
        md_cpp: 8000.0,
        md_until_stationary: false,
        dsmc_replicas: 8,
        dsmc_cpp: 3000.0,
    });
    agree("theta (MD vs DSMC)", &m.theta, &d.theta, THETA_DELTA);
    agree("tau_tr (MD vs DSMC)", &m.tau_tr, &d.tau_tr, TAU_TR_DELTA);
}
