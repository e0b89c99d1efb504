//! Disks across methods (issue 20 checks; derivations/dsmc.md §9, md.md §11, sonine.md §11):
//! 2D DSMC against the 2D Maxwellian theory where it should hold (elastic normal restitution,
//! slightly rough: the distribution is close to a Maxwellian, so the theory's own Sonine
//! correction bounds its error), the 2D Sonine host theta against 2D DSMC at alpha 0.9, and
//! (long, ignored) tracer MD at phi -> 0 against 2D DSMC.
//!
//! Every tolerance is a budget of named errors: 4 DSMC standard errors, the DSMC finite-N bias
//! (dsmc.md: relative ~5/N2 for theta), and the theory's error estimate; each test also asserts
//! that its budget is below 2 % of the value, so a 2 % error of either side fails it.

use roughgas::dsmc::{simulate, DsmcSettings, RunOptions};
use roughgas::model::{Dimension, ImpurityParams};
use roughgas::observe::Estimate;
use roughgas::theory::sonine::{sonine_hcs, Level, SonineHostState, SonineImpurityState};
use roughgas::theory::{host_hcs, impurity_hcs};
use roughgas::ImpurityProblem;

fn disks(alpha: f64, beta: f64, size_ratio: f64) -> ImpurityProblem {
    ImpurityParams {
        alpha22: alpha,
        beta22: beta,
        alpha12: alpha,
        beta12: beta,
        mass_ratio: size_ratio * size_ratio,
        size_ratio,
        ..ImpurityParams::paper_scene_in(Dimension::Two)
    }
    .build()
    .unwrap()
}

fn dsmc(
    p: &ImpurityProblem,
    hosts: usize,
    impurities: usize,
    cpp: f64,
    seed: u64,
) -> roughgas::dsmc::DsmcReport {
    let s = DsmcSettings {
        hosts,
        impurities,
        collisions_per_particle: cpp,
        replicas: 4,
        seed,
        ..Default::default()
    };
    simulate(
        p,
        &s,
        &RunOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap()
}

/// `|dsmc - theory| <= 4 stderr + bias + model`, with the budget below 2 % of the value.
fn within(name: &str, e: &Estimate, theory: f64, bias: f64, model: f64) {
    assert!(e.stationary, "{name}: DSMC not stationary ({:?})", e.reason);
    let budget = 4.0 * e.stderr + bias + model;
    assert!(
        budget < 0.02 * theory.abs(),
        "{name}: budget {budget} cannot resolve 2 % of {theory}"
    );
    assert!(
        (e.mean - theory).abs() <= budget,
        "{name}: DSMC {} +- {} vs theory {theory} (budget {budget}: bias {bias}, model {model})",
        e.mean,
        e.stderr
    );
}

/// Elastic normal restitution, beta = 0.9 (only the tangential part dissipates, weakly): the
/// 2D Maxwellian theory's error is estimated by its distance to the 2D Sonine theory (level 2),
/// whose cumulants here are ~0.01 (trust good); budget = 4 sigma + 5/N2 + 2 |Sonine - Maxwellian|.
#[test]
fn disk_dsmc_agrees_with_the_maxwellian_theory_near_the_elastic_limit() {
    let p = disks(1.0, 0.9, 1.25);
    let (n2, n1) = (4000, 4000);
    let r = dsmc(&p, n2, n1, 400.0, 3);
    let theta = host_hcs(&p).theta().unwrap();
    let h = impurity_hcs(&p);
    let s = sonine_hcs(&p, Level::Quadratic);
    let (SonineHostState::Hcs(sh), SonineImpurityState::Hcs(si)) = (&s.host, &s.impurity) else {
        panic!("Sonine theory of disks without an HCS at alpha 1, beta 0.9");
    };
    let bias = 5.0 / n2 as f64;
    within(
        "theta",
        &r.theta,
        theta,
        bias * theta,
        2.0 * (sh.theta - theta).abs(),
    );
    let (tt, tr) = (h.tau_tr().unwrap(), h.tau_rot().unwrap());
    within(
        "tau_tr",
        &r.tau_tr,
        tt,
        bias * tt,
        2.0 * (si.tau_tr - tt).abs(),
    );
    within(
        "tau_rot",
        &r.tau_rot,
        tr,
        bias * tr,
        2.0 * (si.tau_rot - tr).abs(),
    );
}

/// The 2D Sonine host theta (level 2, trust good, sonine.md §11) against host-only 2D DSMC at
/// alpha 0.9, beta -0.5, kappa 1/2. Budget: 4 sigma + 5/N2 + the model allowance 0.7 % that the
/// README claims for the fourth-degree theory of disks at this scene (measured: +0.48 %,
/// derivations/sonine.md §11). The Maxwellian theory (+5.7 %) fails this budget, as it should.
#[test]
fn disk_sonine_host_theta_agrees_with_dsmc_at_alpha_0_9() {
    let p = disks(0.9, -0.5, 1.0);
    let n2 = 10_000;
    let r = dsmc(&p, n2, 0, 2000.0, 5);
    let s = sonine_hcs(&p, Level::Quadratic);
    let SonineHostState::Hcs(sh) = &s.host else {
        panic!("no Sonine host HCS for disks at alpha 0.9");
    };
    assert_eq!(sh.trust, roughgas::theory::sonine::Trust::Good);
    within(
        "theta",
        &r.theta,
        sh.theta,
        5.0 / n2 as f64 * sh.theta,
        0.007 * sh.theta,
    );
    let m = host_hcs(&p).theta().unwrap();
    assert!(
        (r.theta.mean - m).abs() > 4.0 * r.theta.stderr + 0.007 * m,
        "the Maxwellian theta {m} should be resolved as wrong here"
    );
}

/// Tracer MD of disks extrapolated to phi -> 0 (md.md §9.7, §11) against 2D DSMC at
/// sigma1/sigma2 = 0.5 and 1.25 (alpha 0.9, beta -0.5, kappa 1/2, m1/m2 = s^2): within 4 joint
/// standard errors. Long (minutes): `cargo test --release --test disk_cross_method -- --ignored`.
/// Its resolution is MD's error bar (~1 % on tau_tr at this length), stated, not 2 %.
#[test]
#[ignore]
fn disk_tracer_md_at_zero_density_agrees_with_dsmc() {
    for s in [0.5, 1.25] {
        let p = disks(0.9, -0.5, s);
        let d = dsmc(&p, 10_000, 2000, 600.0, 11);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .args(["md", "--dimension", "2", "--alpha", "0.9", "--beta", "-0.5"])
            .args([
                "--size-ratio",
                &s.to_string(),
                "--mass-ratio",
                &(s * s).to_string(),
            ])
            .args(["--hosts", "1000", "--impurities", "1000", "--replicas", "2"])
            .args(["--collisions-per-particle", "500", "--packing", "0.01"])
            .args(["--zero-density", "0.0025", "--json", "--quiet"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for (q, e) in [("tau_tr", &d.tau_tr), ("tau_rot", &d.tau_rot)] {
            let m = &v["zero_density"][q];
            let (mm, ms) = (m["mean"].as_f64().unwrap(), m["stderr"].as_f64().unwrap());
            let joint = (ms * ms + e.stderr * e.stderr).sqrt();
            assert!(
                (mm - e.mean).abs() <= 4.0 * joint,
                "s = {s} {q}: MD(phi->0) {mm} +- {ms} vs DSMC {} +- {}",
                e.mean,
                e.stderr
            );
        }
    }
}
