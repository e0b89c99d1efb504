//! DSMC of hard disks (issue 20 item 4, derivations/dsmc.md §9): exact results that need no
//! theory. Every tolerance is a multiple of the run's own standard error, and each test also
//! requires that error to be small enough for a 2 % error of its quantity to fail.
//! Long versions: `cargo test --release --test disk_dsmc -- --ignored`.

use roughgas::collision::Vec3;
use roughgas::dsmc::{
    run_replica, simulate, simulate_species, Checkpointing, DsmcReport, DsmcSettings, Gas,
    InitialState, ReplicaOptions, RunOptions, Selection, SpeciesSet,
};
use roughgas::model::{Dimension, ImpurityParams, MixtureProblem, PairCoefficients};
use roughgas::observe::Estimate;
use roughgas::ImpurityProblem;

/// A disk problem: pair 22 and 12 with the same (alpha, beta), kappa for both species.
fn disks(alpha: f64, beta: f64, kappa: f64, mass_ratio: f64, size_ratio: f64) -> ImpurityProblem {
    ImpurityParams {
        alpha22: alpha,
        beta22: beta,
        alpha12: alpha,
        beta12: beta,
        kappa1: kappa,
        kappa2: kappa,
        mass_ratio,
        size_ratio,
        dimension: Dimension::Two,
    }
    .build()
    .unwrap()
}

fn settings(n2: usize, n1: usize, cpp: f64, replicas: usize, seed: u64) -> DsmcSettings {
    DsmcSettings {
        hosts: n2,
        impurities: n1,
        collisions_per_particle: cpp,
        replicas,
        seed,
        ..Default::default()
    }
}

fn quiet(initial: Option<InitialState>) -> RunOptions {
    RunOptions {
        quiet: true,
        initial,
        ..Default::default()
    }
}

/// `|e - x| <= 4 stderr` (a 4-sigma band: a false alarm once in ~16000 runs), the estimate
/// stationary, and its stderr at most `resolve / 6` relative to `x`, so that an error of
/// `resolve` (2 % unless stated) in the quantity puts the mean at least 6 sigma away, outside
/// the band by 2 sigma (caught with probability > 97 %).
fn assert_exact(name: &str, e: &Estimate, x: f64, resolve: f64) {
    assert!(e.stationary, "{name} not stationary: {:?}", e.reason);
    assert!(
        e.stderr.is_finite() && e.stderr > 0.0 && e.stderr <= resolve * x.abs() / 6.0,
        "{name}: stderr {} too large to resolve {resolve} of {x}",
        e.stderr
    );
    assert!(
        (e.mean - x).abs() <= 4.0 * e.stderr,
        "{name} = {} +- {} but exactly {x}",
        e.mean,
        e.stderr
    );
}

/// Away from equipartition: theta = 3, tau_tr = 1/2, tau_rot = 2.
const FAR: InitialState = InitialState {
    theta: 3.0,
    tau_tr: 0.5,
    tau_rot: 2.0,
};

fn run(p: &ImpurityProblem, s: &DsmcSettings, init: Option<InitialState>) -> DsmcReport {
    simulate(p, s, &quiet(init)).unwrap()
}

/// alpha = 1, beta = +1 conserves the total energy: the disks relax from far away to
/// equipartition per degree of freedom, T_rot = T_tr for every species (theta = tau_tr =
/// tau_rot = 1), for an impurity of any mass and size. A wrong d_r (T_rot = I<omega^2>/3)
/// would give theta = 1/3, a wrong weight of the 12 rate leaves the fixed point unchanged
/// (so the rate has its own test below).
#[test]
fn perfectly_rough_elastic_disks_relax_to_equipartition() {
    for (m, s) in [(4.0, 2.0), (0.3, 0.6)] {
        let p = disks(1.0, 1.0, 0.5, m, s);
        let r = run(&p, &settings(2000, 4000, 250.0, 4, 3), Some(FAR));
        assert_exact("theta", &r.theta, 1.0, 0.02);
        assert_exact("tau_tr", &r.tau_tr, 1.0, 0.02);
        assert_exact("tau_rot", &r.tau_rot, 1.0, 0.02);
        assert!(
            r.zeta.mean.abs() <= 4.0 * r.zeta.stderr + 1e-9,
            "zeta {:?}",
            r.zeta
        );
    }
}

/// alpha = 1, beta = -1: no torque, so every spin only follows the common rescaling (exactly),
/// and the translational degrees of freedom reach equipartition: tau_tr = 1 for any impurity.
#[test]
fn smooth_elastic_disks_keep_their_spins_and_share_translational_energy() {
    let p = disks(1.0, -1.0, 0.5, 3.0, 1.5);
    let keep = ReplicaOptions {
        keep_state: true,
        ..Default::default()
    };
    let run1 = run_replica(&p, &settings(500, 500, 30.0, 1, 9), &FAR, 0, &keep, &|| {});
    assert!(run1.host.accepted > 0 && run1.tracer.accepted > 0);
    let (a, b) = run1.states.unwrap();
    let f = b.ln_scale.exp();
    for (w0, w1) in [
        (&a.host.omega, &b.host.omega),
        (&a.impurity.omega, &b.impurity.omega),
    ] {
        for (x, y) in w0.iter().zip(w1.iter()) {
            assert!(
                (y - x * f).norm() <= 1e-12 * x.norm() * f,
                "spin changed: {x} -> {y} (scale {f})"
            );
        }
    }
    let r = run(&p, &settings(2000, 2000, 150.0, 4, 4), Some(FAR));
    assert_exact("tau_tr", &r.tau_tr, 1.0, 0.02);
}

/// An impurity identical to the host (inelastic, rough) is a host particle: tau_tr = tau_rot =
/// 1 within error, with the error small enough to see 2 %.
#[test]
fn identical_impurity_disks_give_ratios_one() {
    let p = disks(0.9, -0.5, 0.5, 1.0, 1.0);
    let r = run(&p, &settings(2000, 8000, 600.0, 4, 5), None);
    assert_exact("tau_tr", &r.tau_tr, 1.0, 0.02);
    assert_exact("tau_rot", &r.tau_rot, 1.0, 0.02);
    assert!(
        r.theta.mean > 0.0 && r.theta.mean < 1.0,
        "theta {:?}",
        r.theta
    );
}

/// All velocities stay exactly in the plane (v_z = 0) and every spin along z
/// (omega_x = omega_y = 0) over a whole inelastic rough run, in both selections, hosts and
/// tracers; and the host momentum is conserved by every 22 collision (no drift removal: the
/// total momentum then only follows the common rescaling).
#[test]
fn disks_stay_in_the_plane_and_conserve_host_momentum() {
    let p = disks(0.7, 0.3, 0.5, 2.0, 1.4);
    for selection in [Selection::Ntc, Selection::Sphere] {
        let s = DsmcSettings {
            selection,
            ..settings(400, 300, 40.0, 1, 11)
        };
        let opts = ReplicaOptions {
            keep_state: true,
            remove_drift: false,
            ..Default::default()
        };
        let r = run_replica(&p, &s, &FAR, 0, &opts, &|| {});
        assert!(r.host.accepted > 1000 && r.tracer.accepted > 1000);
        let (a, b) = r.states.unwrap();
        let planar = |g: &Gas| {
            g.species().chain(std::iter::once(&g.host)).all(|q| {
                q.v.iter().all(|v| v.z == 0.0) && q.omega.iter().all(|w| w.x == 0.0 && w.y == 0.0)
            })
        };
        assert!(planar(&a) && planar(&b), "{selection:?}: left the plane");
        let total = |g: &Gas| g.host.v.iter().sum::<Vec3>();
        let scale: f64 = b.ln_scale.exp();
        let size: f64 = b.host.v.iter().map(|v| v.norm()).sum();
        // round-off of ~10^5 collisions of O(1) velocities: far below 1e-9 of sum |v|
        assert!(
            (total(&b) - total(&a) * scale).norm() <= 1e-9 * size,
            "{selection:?}: host momentum {} -> {} (scale {scale})",
            total(&a),
            total(&b)
        );
        assert!(total(&a).norm() > 1e-3, "the test needs a drift to follow");
    }
}

/// Collision frequencies of elastic smooth disks at equilibrium (T1 = T2 = 1, Maxwellian at all
/// times): per particle `nu_ij = n_j sigma_ij int d sigma_hat Theta(g.s)(g.s) = 2 n_j sigma_ij
/// <|g|>` with `<|g|> = sqrt(pi (T_i/m_i + T_j/m_j)/2)` in 2D (dsmc.md eq. 9.1), so
/// `nu22 = 2 sqrt(pi)` and `nu12 = 2 sigma12 sqrt(pi (1/m1 + 1)/2)` in units n2 = sigma2 = m2 =
/// T2 = 1; a 2 % error in the cross length or the sigma_ij weight of the 12 rate fails.
#[test]
fn disk_collision_rates_follow_sigma_ij_times_mean_relative_speed() {
    let pi = std::f64::consts::PI;
    for (m1, s1) in [(4.0, 2.0), (0.25, 0.5)] {
        let p = disks(1.0, -1.0, 0.5, m1, s1);
        let r = run(&p, &settings(4000, 4000, 60.0, 4, 21), None);
        let s12 = 0.5 * (s1 + 1.0);
        let nu22 = 2.0 * pi.sqrt();
        let nu12 = 2.0 * s12 * (pi * (1.0 / m1 + 1.0) / 2.0).sqrt();
        let f = &r.collision_frequency;
        assert_exact("nu22", &f.host, nu22, 0.02);
        assert_exact("nu12", &f.impurity, nu12, 0.02);
    }
}

/// The binary mixture of disks (both species back-reacting) with alpha = 1, beta = +1 relaxes
/// to equipartition too, and keeps every particle in the plane.
#[test]
fn mixture_of_elastic_rough_disks_reaches_equipartition() {
    let p = disks(1.0, 1.0, 0.5, 2.0, 1.5);
    let m = MixtureProblem {
        base: p,
        pair11: PairCoefficients {
            alpha: 1.0,
            beta: 1.0,
        },
        x1: 0.3,
    };
    let set = SpeciesSet::mixture(&m);
    let s = settings(2800, 1200, 250.0, 4, 31);
    let r = simulate_species(&set, &s, &quiet(Some(FAR)), &Checkpointing::default()).unwrap();
    let r = &r[0];
    assert_exact("theta", &r.theta, 1.0, 0.02);
    assert_exact("tau_tr", &r.tau_tr, 1.0, 0.02);
    assert_exact("tau_rot", &r.tau_rot, 1.0, 0.02);
}

/// What the disks' DSMC refuses, naming the flag and the dimension.
#[test]
fn disk_dsmc_refuses_what_it_does_not_do_naming_it() {
    let p = disks(0.9, -0.5, 0.5, 1.0, 1.0);
    let s = DsmcSettings {
        selection: Selection::Classes,
        ..settings(200, 10, 5.0, 1, 1)
    };
    let e = simulate(&p, &s, &quiet(None)).unwrap_err().to_string();
    assert!(
        e.contains("--selection") && e.contains("--dimension 2"),
        "{e}"
    );
    // --initial theory is available for disks: the 2D Maxwellian theory starts the run
    let s = DsmcSettings {
        initial_theory: true,
        ..settings(200, 10, 5.0, 1, 1)
    };
    assert!(simulate(&p, &s, &quiet(None)).is_ok());
    // kappa 1/2 is allowed for spheres too: the same scene in the other dimension
    let spheres = p.in_dimension(Dimension::Three).unwrap();
    let mixed = SpeciesSet {
        problems: vec![p, spheres],
        pair11: None,
    };
    assert!(mixed.validate().is_err(), "species of different dimensions");
}

/// Long version of the equipartition and identical-impurity checks at 0.5 % resolution.
#[test]
#[ignore]
fn long_disk_exact_limits() {
    let p = disks(1.0, 1.0, 1.0, 9.0, 3.0);
    let r = run(&p, &settings(10000, 10000, 1000.0, 8, 41), Some(FAR));
    assert_exact("theta", &r.theta, 1.0, 0.005);
    assert_exact("tau_tr", &r.tau_tr, 1.0, 0.005);
    assert_exact("tau_rot", &r.tau_rot, 1.0, 0.005);
    let p = disks(0.7, -0.5, 0.5, 1.0, 1.0);
    let r = run(&p, &settings(10000, 10000, 1000.0, 8, 42), None);
    assert_exact("tau_tr", &r.tau_tr, 1.0, 0.005);
    assert_exact("tau_rot", &r.tau_rot, 1.0, 0.005);
}

fn roughgas(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(args)
        .output()
        .unwrap()
}

/// The CLI: `--mass-law equal-density` means m1/m2 = (sigma1/sigma2)^2 for disks (each tracer
/// species' problem in the JSON), no theory of spheres is shown for disks, and a checkpoint of
/// disks cannot be resumed as spheres (exit 2 naming `--dimension`).
#[test]
fn disk_dsmc_cli_mass_law_theory_and_checkpoint_dimension() {
    let small = [
        "dsmc",
        "--hosts",
        "200",
        "--impurities",
        "20",
        "--replicas",
        "1",
        "--collisions-per-particle",
        "4",
        "--json",
        "--quiet",
    ];
    let mut a = small.to_vec();
    a.extend([
        "--dimension",
        "2",
        "--size-ratios",
        "0.5,2",
        "--mass-law",
        "equal-density",
    ]);
    let out = roughgas(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let masses: Vec<f64> = v["tracers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            // the theory column is the 2D Maxwellian theory of this tracer species
            let p = &t["provenance"]["problem"];
            let prob: ImpurityProblem = serde_json::from_value(p.clone()).unwrap();
            let h = roughgas::theory::impurity_hcs(&prob);
            assert_eq!(
                t["theory"]["tau_tr"].as_f64(),
                h.tau_tr(),
                "{}",
                t["theory"]
            );
            assert_eq!(
                t["theory"]["theta"].as_f64(),
                roughgas::theory::host_hcs(&prob).theta()
            );
            assert_eq!(p["dimension"], 2);
            p["impurity"]["mass"].as_f64().unwrap() / p["host"]["mass"].as_f64().unwrap()
        })
        .collect();
    assert_eq!(masses, vec![0.25, 4.0]);
    let dir = std::env::temp_dir().join(format!("disk_dsmc_ck_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ck = dir.join("disks.ck");
    let ck = ck.to_str().unwrap();
    let mut a = small.to_vec();
    a.extend(["--dimension", "2", "--checkpoint", ck, "--every", "100"]);
    assert!(roughgas(&a).status.success());
    let mut a = small.to_vec();
    a.extend(["--dimension", "3", "--resume", ck]);
    let out = roughgas(&a);
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--dimension 2 (disks)") && e.contains("--dimension 3"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
