//! Physics tests of the event-driven MD verifier (derivations/md.md). Fast versions run in the
//! default suite; the long ones are `#[ignore]` (run with `cargo test --release -- --ignored`).

use roughgas::md::{self, init, Engine, MdSettings, RunOptions};
use roughgas::theory::host::host_hcs;
use roughgas::theory::impurity_hcs;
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
        // these tests are about the two-sided engine (all pairs collide, energy conserved)
        impurity_mode: md::ImpurityMode::Mixture,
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
    let omega0 = e.omega.clone();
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
        // smooth: spins never change, bit for bit (no sorting happens in this loop)
        assert_eq!(e.omega, omega0);
    } else {
        assert!(e.omega.iter().zip(&omega0).filter(|(a, b)| a != b).count() > 100);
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
    let t_tr: f64 = e
        .particles()
        .iter()
        .map(|q| q.v.norm_squared())
        .sum::<f64>()
        / (3.0 * n2 as f64);
    let n = n2 as f64 / e.box_edge().powi(3);
    let boltzmann = roughgas::theory::rates::collision_frequency(n, 1.0, t_tr, 1.0);
    let enskog = boltzmann * md::state::enskog_contact(phi);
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
        ..Default::default()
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
    // corrupt files: truncated, one bit flipped in the particle data, another format version,
    // another kind of file; each its own clear error, no panic (io/checkpoint_file.rs framing)
    let good = std::fs::read(&half).unwrap();
    let bad = dir.path().join("bad.ck");
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    let mut other_version = good.clone();
    other_version[7] = b'2';
    let mut dsmc_magic = good.clone();
    dsmc_magic[..7].copy_from_slice(b"RGDSCKP");
    for (what, bytes, says) in [
        ("truncated", good[..good.len() / 3].to_vec(), "truncated"),
        ("bit-flipped", flipped, "checksum"),
        ("version", other_version, "format version 2"),
        ("magic", dsmc_magic, "not a roughgas MD checkpoint"),
    ] {
        std::fs::write(&bad, &bytes).unwrap();
        let err = md::simulate(&p, &s2, &o(&resumed, Some(&bad))).unwrap_err();
        assert!(
            err.is_usage() && err.to_string().contains(says),
            "{what}: {err}"
        );
    }
    // a checkpoint cannot be resumed with other physics
    let other = problem(0.8, -0.5);
    let err = md::simulate(&other, &s2, &o(&half, Some(&half))).unwrap_err();
    assert!(
        err.is_usage() && err.to_string().contains("different"),
        "{err}"
    );
}

/// Seed scene against the Maxwellian-approximation theory (host HCS and impurity quartic).
/// At phi = 0.02 the density correction to a temperature ratio is small (the Enskog factor
/// cancels at leading order); the remaining gap is mostly the Maxwellian approximation, which
/// MD (like DSMC) does not make: theta ~5% and tau_rot ~8% below it, tau_tr within 1%
/// (md.md §7). Tolerances: theta 7%, tau_tr 3%, tau_rot 12%, each plus 4 standard errors.
/// The impurity spin temperature relaxes slowly at beta = -0.5, so with 40 impurities tau_rot
/// is too noisy for the short test (only its ordering is checked there).
fn check_seed_scene(hosts: usize, cpp: f64, check_tau_rot: bool) {
    let p = problem(0.9, -0.5);
    let theta_th = host_hcs(&p).theta().unwrap();
    let imp = impurity_hcs(&p);
    let (tau_tr_th, tau_rot_th) = (imp.tau_tr().unwrap(), imp.tau_rot().unwrap());
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = md::simulate(&p, &settings(hosts, hosts / 50, 0.02, cpp, 2), &opts).unwrap();
    eprintln!(
        "MD theta {} +- {} (theory {theta_th}); tau_tr {} +- {} ({tau_tr_th}); tau_rot {} +- {} ({tau_rot_th})",
        r.theta.mean, r.theta.stderr, r.tau_tr.mean, r.tau_tr.stderr, r.tau_rot.mean, r.tau_rot.stderr
    );
    assert!(r.homogeneous && r.failure.is_none(), "{:?}", r.failure);
    let mut checks = vec![
        ("theta", &r.theta, theta_th, 0.07),
        ("tau_tr", &r.tau_tr, tau_tr_th, 0.03),
    ];
    if check_tau_rot {
        checks.push(("tau_rot", &r.tau_rot, tau_rot_th, 0.12));
    }
    for (name, e, th, tol) in checks {
        // the short run spans too few correlation times for the verdict (observables.md
        // eq. 2.7), which it rightly reports; only the long run must be stationary
        if check_tau_rot {
            assert!(e.stationary, "{name}: {:?}", e.reason);
        }
        assert!(
            (e.mean - th).abs() < tol * th + 4.0 * e.stderr,
            "{name}: MD {} +- {} vs theory {th}",
            e.mean,
            e.stderr
        );
    }
    // the ordering the theory predicts: heavier impurity hotter in translation and rotation
    assert!(r.tau_tr.mean > 1.0 && r.tau_rot.mean > 1.5);
}

#[test]
fn seed_scene_host_theta_matches_theory_short() {
    check_seed_scene(2000, 150.0, false);
}

#[test]
#[ignore]
fn seed_scene_host_theta_matches_theory_long() {
    check_seed_scene(20000, 300.0, true);
}

fn smooth(alpha: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -1.0, alpha, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap()
}

/// Strongly inelastic (alpha = 0.2): a box of 8000 spheres at phi = 0.05 (L = 44, ~20 mean free
/// paths) becomes inhomogeneous within a few collisions per particle and the run stops with a
/// message; 500 spheres at phi = 0.02 (L = 23, ~4 mean free paths) stay homogeneous for 40
/// (md.md §5).
#[test]
fn instability_detector_fires_on_large_box_and_not_on_small() {
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let big = md::simulate(&smooth(0.2), &settings(8000, 0, 0.05, 40.0, 1), &opts).unwrap();
    assert!(!big.homogeneous);
    let why = big.failure.clone().unwrap();
    assert!(why.contains("instability"), "{why}");
    assert!(
        big.collisions_per_particle < 40.0,
        "the run must stop early"
    );
    assert!(
        !big.stationary && !big.theta.stationary,
        "contaminated averages must not be reported as valid"
    );
    let small = md::simulate(&smooth(0.2), &settings(500, 0, 0.02, 40.0, 1), &opts).unwrap();
    assert!(
        small.homogeneous && small.failure.is_none(),
        "{:?}",
        small.failure
    );
    assert_eq!(small.collisions_per_particle, 40.0);
}

/// Nearly sticky spheres (alpha = 0.1) at phi = 0.3 collapse: the guard stops the run at once
/// with a message instead of hanging (md.md eq. 5.5).
#[test]
fn inelastic_collapse_is_detected_not_hung() {
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = md::simulate(&smooth(0.1), &settings(1000, 0, 0.3, 50.0, 1), &opts).unwrap();
    let why = r.failure.clone().expect("collapse must be reported");
    assert!(why.contains("inelastic collapse"), "{why}");
    assert!(!r.stationary);
}

/// With impurity-impurity collisions switched off, no 11 collision ever happens; with them on,
/// they do (same seed).
#[test]
fn impurity_collisions_switch() {
    let p = problem(0.9, -0.5);
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let mut s = settings(400, 100, 0.05, 6.0, 2);
    let on = md::simulate(&p, &s, &opts).unwrap();
    s.no_impurity_collisions = true;
    let off = md::simulate(&p, &s, &opts).unwrap();
    assert!(on.collisions_by_pair.n11 > 0);
    assert_eq!(off.collisions_by_pair.n11, 0);
    assert!(off.collisions_by_pair.n12 > 0);
}
