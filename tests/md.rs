//! Physics tests of the event-driven MD verifier (derivations/md.md). Fast versions run in the
//! default suite; the long ones are `#[ignore]` (run with `cargo test --release -- --ignored`).

use roughgas::md::{self, init, Engine, MdSettings, RunOptions};
use roughgas::theory::host::host_hcs;
use roughgas::ImpurityProblem;

fn problem(alpha: f64, beta: f64) -> ImpurityProblem {
    // seed scene geometry: size ratio 1.25, mass ratio 1.25^3, kappa = 2/5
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

fn run_collisions(e: &mut Engine, collisions: u64) {
    while e.collisions() < collisions {
        assert!(e.step(), "no pending events");
    }
}

/// Elastic (alpha = 1) with beta = +1 (perfectly rough) or -1 (smooth): total energy,
/// translational + rotational, and linear momentum are conserved (md.md eq. 2.4).
fn check_conservation(beta: f64, collisions: u64) {
    let p = problem(1.0, beta);
    let s = settings(1500, 60, 0.05, 0.0, 11);
    let mut e = init::start(&p, &s).unwrap();
    let (e0, p0) = (e.energy(), e.momentum());
    let scale = (2.0 * e0 * (1500.0 + 60.0 * 1.95)).sqrt(); // ~ |P| of one particle's worth
    run_collisions(&mut e, collisions);
    let c = e.counts.collisions;
    assert!(c[1] > 0 && c[2] > 0, "all three pairs must collide: {c:?}");
    let rel = (e.energy() - e0).abs() / e0;
    assert!(
        rel < 1e-10,
        "beta = {beta}: relative energy change {rel:e} after {collisions} collisions"
    );
    let dp = (e.momentum() - p0).norm();
    assert!(
        dp < 1e-10 * scale,
        "beta = {beta}: momentum changed by {dp:e}"
    );
    if beta == -1.0 {
        // smooth: spins never change; rough: they do
        assert!(e.omega.iter().all(|w| w.norm() > 0.0));
    }
}

#[test]
fn elastic_rough_and_smooth_conserve_energy_and_momentum() {
    check_conservation(1.0, 30_000);
    check_conservation(-1.0, 30_000);
}

#[test]
#[ignore]
fn elastic_conservation_over_1e5_collisions() {
    check_conservation(1.0, 100_000);
    check_conservation(-1.0, 100_000);
}

#[test]
fn inelastic_collisions_dissipate_and_keep_momentum() {
    let p = problem(0.9, -0.5);
    let s = settings(1000, 20, 0.02, 0.0, 3);
    let mut e = init::start(&p, &s).unwrap();
    let (e0, p0) = (e.energy(), e.momentum());
    run_collisions(&mut e, 5000);
    assert!(
        e.energy() < 0.9 * e0,
        "energy must decrease: {} -> {}",
        e0,
        e.energy()
    );
    assert!((e.momentum() - p0).norm() < 1e-10 * (2.0 * e0 * 1000.0).sqrt());
}

/// No two spheres ever overlap: every pair distance checked at many instants.
#[test]
fn no_overlap_ever() {
    for (alpha, beta, packing) in [(1.0, -1.0, 0.2), (0.7, 0.3, 0.2), (0.9, -0.5, 0.02)] {
        let p = problem(alpha, beta);
        let s = settings(300, 20, packing, 0.0, 5);
        let mut e = init::start(&p, &s).unwrap();
        let mut worst = f64::INFINITY;
        for _ in 0..200 {
            for _ in 0..50 {
                assert!(e.step());
            }
            worst = worst.min(e.min_gap_ratio());
        }
        assert!(e.collisions() > 1000, "{}", e.collisions());
        assert!(
            worst > 1.0 - 1e-9,
            "alpha {alpha} beta {beta}: pair closer than contact: r/sigma = {worst}"
        );
    }
}

/// Collision frequency of elastic smooth spheres at phi = 0.02 is Boltzmann times the
/// Carnahan-Starling contact value g(sigma) = (1-phi/2)/(1-phi)^3 (Enskog, md.md eq. 2.5).
#[test]
fn collision_frequency_matches_enskog() {
    let phi = 0.02;
    let p = ImpurityProblem::new(1.0, -1.0, 1.0, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap();
    let n2 = 4000usize;
    let s = settings(n2, 0, phi, 0.0, 21);
    let mut e = init::start(&p, &s).unwrap();
    run_collisions(&mut e, 3 * n2 as u64); // melt the lattice, equilibrate g(r)
    let (c0, t0) = (e.collisions(), e.elapsed);
    run_collisions(&mut e, c0 + 60 * n2 as u64);
    let nu = 2.0 * (e.collisions() - c0) as f64 / (n2 as f64 * (e.elapsed - t0));
    let t_tr: f64 = e.p.iter().map(|q| q.v.norm_squared()).sum::<f64>() / (3.0 * n2 as f64);
    let n = n2 as f64 / e.l.powi(3);
    let boltzmann = roughgas::theory::rates::collision_frequency(n, 1.0, t_tr, 1.0);
    let enskog = boltzmann * md::run::enskog_contact(phi);
    // 1.2e5 collisions: relative statistical error ~ 0.3%; Enskog differs from Boltzmann by 5%
    assert!(
        (nu / enskog - 1.0).abs() < 0.015,
        "nu = {nu}, Enskog {enskog}, Boltzmann {boltzmann}"
    );
    assert!(
        (nu / boltzmann - 1.0) > 0.03,
        "nu = {nu} should exceed Boltzmann {boltzmann}"
    );
}

#[test]
fn same_seed_same_trajectory_other_seed_other_trajectory() {
    let p = problem(0.9, -0.5);
    let opts = RunOptions {
        quiet: true,
        keep_series: true,
        ..Default::default()
    };
    let a = md::simulate(&p, &settings(600, 12, 0.02, 8.0, 7), &opts).unwrap();
    let b = md::simulate(&p, &settings(600, 12, 0.02, 8.0, 7), &opts).unwrap();
    let c = md::simulate(&p, &settings(600, 12, 0.02, 8.0, 8), &opts).unwrap();
    assert_eq!(a.series, b.series);
    assert_eq!(a.events, b.events);
    assert_eq!(a.theta.mean.to_bits(), b.theta.mean.to_bits());
    assert_ne!(a.series, c.series);
}

/// A run of 2T straight equals T, checkpoint, resume to 2T: same samples bit for bit and the
/// same final checkpoint file byte for byte (md.md §6).
#[test]
fn checkpoint_resume_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let (full, half, resumed) = (
        dir.path().join("full.ck"),
        dir.path().join("half.ck"),
        dir.path().join("resumed.ck"),
    );
    let p = problem(0.9, -0.5);
    let s2 = settings(800, 16, 0.02, 10.0, 4);
    let s1 = MdSettings {
        collisions_per_particle: 5.0,
        ..s2.clone()
    };
    let o = |ck: &std::path::Path, resume: Option<&std::path::Path>| RunOptions {
        quiet: true,
        keep_series: true,
        checkpoint: Some((ck.to_path_buf(), 1e9)),
        resume: resume.map(|r| r.to_path_buf()),
    };
    let straight = md::simulate(&p, &s2, &o(&full, None)).unwrap();
    let first = md::simulate(&p, &s1, &o(&half, None)).unwrap();
    assert!(first.collisions < straight.collisions);
    std::fs::copy(&half, &resumed).unwrap();
    let second = md::simulate(&p, &s2, &o(&resumed, Some(&resumed))).unwrap();
    assert_eq!(straight.series, second.series);
    assert_eq!(
        (straight.collisions, straight.events, straight.crossings),
        (second.collisions, second.events, second.crossings)
    );
    assert_eq!(straight.theta.mean.to_bits(), second.theta.mean.to_bits());
    assert_eq!(
        std::fs::read(&full).unwrap(),
        std::fs::read(&resumed).unwrap(),
        "final states differ"
    );
    // a checkpoint cannot be resumed with other physics
    let other = problem(0.8, -0.5);
    let err = md::simulate(&other, &s2, &o(&half, Some(&half))).unwrap_err();
    assert!(
        err.is_usage() && err.to_string().contains("different"),
        "{err}"
    );
}

/// Host theta of the seed scene against the theory of the host HCS (Maxwellian approximation);
/// at phi = 0.02 the density correction to the ratio is small (md.md §7).
fn check_seed_scene(hosts: usize, cpp: f64, tol: f64) {
    let p = problem(0.9, -0.5);
    let theory = host_hcs(&p).theta().unwrap();
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = md::simulate(&p, &settings(hosts, hosts / 50, 0.02, cpp, 2), &opts).unwrap();
    assert!(r.homogeneous && r.failure.is_none(), "{:?}", r.failure);
    eprintln!(
        "MD theta {} +- {} vs theory {theory}; tau_tr {} tau_rot {}",
        r.theta.mean, r.theta.stderr, r.tau_tr.mean, r.tau_rot.mean
    );
    assert!(r.theta.stationary, "{:?}", r.theta.reason);
    let dev = (r.theta.mean / theory - 1.0).abs();
    assert!(
        dev < tol + 4.0 * r.theta.stderr / theory,
        "MD theta {} +- {} vs theory {theory}",
        r.theta.mean,
        r.theta.stderr
    );
    // the impurity is hotter than the host in translation (heavier, same alpha): tau_tr > 1
    assert!(r.tau_tr.mean > 1.0, "tau_tr {}", r.tau_tr.mean);
}

#[test]
fn seed_scene_host_theta_matches_theory_short() {
    check_seed_scene(2000, 150.0, 0.04);
}

#[test]
#[ignore]
fn seed_scene_host_theta_matches_theory_long() {
    check_seed_scene(20000, 300.0, 0.02);
}
