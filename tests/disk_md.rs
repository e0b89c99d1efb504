//! Event-driven MD of hard disks (derivations/md.md §11): the one engine in the plane. Fast
//! versions run in the default suite; long ones are `#[ignore]`.

use roughgas::collision::Vec3;
use roughgas::md::{self, detector, init, Engine, MdSettings, RunOptions};
use roughgas::model::Dimension;
use roughgas::ImpurityProblem;

/// A disk problem: one alpha, beta for both pairs, kappa = 1/2 (uniform disks).
fn disks(alpha: f64, beta: f64, mass_ratio: f64, size_ratio: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, 0.5, 0.5, mass_ratio, size_ratio)
        .unwrap()
        .in_dimension(Dimension::Two)
        .unwrap()
}

/// Two-sided engine (all pairs collide): the tests of conservation need it.
fn mixture(hosts: usize, impurities: usize, packing: f64, cpp: f64, seed: u64) -> MdSettings {
    MdSettings {
        hosts,
        impurities,
        packing,
        collisions_per_particle: cpp,
        seed,
        impurity_mode: md::ImpurityMode::Mixture,
        ..MdSettings::default()
    }
}

/// Every particle exactly in the plane: r_z = v_z = 0 and omega = (0, 0, omega_z), bit for bit
/// (md.md eq. 11.2; the rule maps the plane into itself, production-rates.md §2.10).
fn assert_planar(e: &Engine) {
    for (i, (p, w)) in e.particles().iter().zip(&e.omega).enumerate() {
        assert!(
            p.r.z == 0.0 && p.v.z == 0.0 && w.x == 0.0 && w.y == 0.0,
            "particle {i} left the plane: r {:?} v {:?} omega {:?}",
            p.r,
            p.v,
            w
        );
    }
}

/// Step once and return the pair whose velocities changed (None for crossings, stale events,
/// grazing contacts).
fn step_pair(e: &mut Engine, before: &mut Vec<(Vec3, Vec3)>) -> Option<(usize, usize)> {
    before.clear();
    before.extend(e.particles().iter().zip(&e.omega).map(|(p, w)| (p.v, *w)));
    assert!(e.step(), "no pending events");
    let changed: Vec<usize> = (0..e.len())
        .filter(|&i| (e.particles()[i].v, e.omega[i]) != before[i])
        .collect();
    match changed[..] {
        [] => None,
        [i, j] => Some((i, j)),
        _ => panic!("one event changed {} particles", changed.len()),
    }
}

/// alpha = 1 with beta = +1 (perfectly rough) and -1 (smooth): total energy and momentum are
/// conserved over the run (round-off only), and so is the z angular momentum of every collision,
/// `I_i omega_i + I_j omega_j + m_j (r_ij x v_j)_z` about the centre of i (a periodic box has no
/// conserved total orbital angular momentum: a wrap moves a particle by L). Tolerances: the
/// round-off of ~1e4 collisions, ~1e-16 each, relative; a 2 % error in any of them fails.
fn check_conservation(beta: f64, collisions: u64) {
    let p = disks(1.0, beta, 1.5625, 1.25);
    let mut e = init::start(&p, &mixture(400, 100, 0.1, 0.0, 11)).unwrap();
    assert_eq!(e.dimension(), Dimension::Two);
    let (e0, p0) = (e.energy(), e.momentum());
    let scale = (2.0 * e0 * 500.0 * 1.5625).sqrt(); // |P| of all particles' thermal momenta
    let (m, inertia) = (e.mass, e.inertia);
    let mut before = Vec::new();
    let mut worst_l = 0.0f64;
    let mut spin_changes = 0;
    while e.collisions() < collisions {
        let Some((i, j)) = step_pair(&mut e, &mut before) else {
            continue;
        };
        let (si, sj) = (
            e.particles()[i].species() as usize,
            e.particles()[j].species() as usize,
        );
        let rij = e.separation(i, j);
        let l_of = |vj: Vec3, wi: Vec3, wj: Vec3| {
            inertia[si] * wi.z + inertia[sj] * wj.z + m[sj] * rij.cross(&vj).z
        };
        let l0 = l_of(before[j].0, before[i].1, before[j].1);
        let l1 = l_of(e.particles()[j].v, e.omega[i], e.omega[j]);
        // |L| of the pair is of order sigma sqrt(m T) ~ 1
        worst_l = worst_l.max((l1 - l0).abs());
        spin_changes += usize::from(e.omega[i] != before[i].1);
    }
    assert_planar(&e);
    let c = e.counts.collisions;
    assert!(c[1] > 0 && c[2] > 0, "all three pairs must collide: {c:?}");
    let rel = (e.energy() - e0).abs() / e0;
    assert!(rel < 1e-10, "beta = {beta}: relative energy change {rel:e}");
    let dp = (e.momentum() - p0).norm();
    assert!(
        dp < 1e-10 * scale,
        "beta = {beta}: momentum changed by {dp:e}"
    );
    assert!(
        worst_l < 1e-10,
        "beta = {beta}: a collision changed L_z by {worst_l:e}"
    );
    if beta == -1.0 {
        assert_eq!(spin_changes, 0, "smooth disks must keep their spins");
    } else {
        assert!(
            spin_changes > 1000,
            "rough disks must exchange spin: {spin_changes}"
        );
    }
}

#[test]
fn elastic_rough_and_smooth_disks_conserve_energy_momentum_and_spin_z() {
    check_conservation(1.0, 5_000);
    check_conservation(-1.0, 5_000);
}

/// No two disks ever overlap and every disk stays in the plane, dense and dilute, elastic and
/// inelastic, two-sided and tracer: every pair distance checked at many instants.
#[test]
fn disks_never_overlap_and_stay_in_the_plane() {
    for (alpha, beta, packing, tracer) in [
        (1.0, -1.0, 0.4, false),
        (0.7, 0.3, 0.3, false),
        (0.9, -0.5, 0.02, false),
        (0.9, -0.5, 0.1, true),
    ] {
        let p = disks(alpha, beta, 0.25, 0.5);
        let s = MdSettings {
            impurity_mode: if tracer {
                md::ImpurityMode::Tracer
            } else {
                md::ImpurityMode::Mixture
            },
            ..mixture(300, 30, packing, 0.0, 5)
        };
        // the run's engine: with the collapse guard and the tracer squeeze (md.md eq. 9.6)
        let mut e = md::RunState::new(&p, &s).unwrap().engine;
        let mut worst = f64::INFINITY;
        for k in 1..=100 {
            // 30 collisions between checks (dilute boxes have ~7 crossings per collision)
            while e.collisions() < 30 * k {
                assert!(e.step());
            }
            worst = worst.min(e.min_gap_ratio());
            assert_planar(&e);
        }
        let c = e.counts.collisions;
        // pairs 22 and 12 (and 11 when two-sided; tracers pass through each other)
        assert!(
            c[0] > 0 && c[1] > 0 && (tracer || c[2] > 0),
            "{:?}",
            e.counts
        );
        assert!(
            worst > 1.0 - 1e-9,
            "alpha {alpha} beta {beta} packing {packing}: pair closer than contact: r/sigma = {worst}"
        );
    }
}

/// Temperatures of the two species (disks: T_tr = m <v^2>/2, T_rot = I <omega_z^2>).
fn temperatures(e: &Engine) -> [[f64; 2]; 2] {
    let mut sum = [[0.0; 2]; 2];
    let mut n = [0.0; 2];
    for (p, w) in e.particles().iter().zip(&e.omega) {
        let s = p.species() as usize;
        sum[s][0] += e.mass[s] * p.v.norm_squared() / 2.0;
        sum[s][1] += e.inertia[s] * w.norm_squared();
        n[s] += 1.0;
    }
    [0, 1].map(|s| [sum[s][0] / n[s], sum[s][1] / n[s]])
}

/// Mean and standard error of batch means (10 batches, each much longer than the correlation
/// time of a temperature ratio, ~1 collision per particle).
fn batch_mean(x: &[f64]) -> (f64, f64) {
    let b = x.len() / 10;
    let means: Vec<f64> = x
        .chunks_exact(b)
        .map(|c| c.iter().sum::<f64>() / b as f64)
        .collect();
    let k = means.len() as f64;
    let m = means.iter().sum::<f64>() / k;
    let var = means.iter().map(|y| (y - m).powi(2)).sum::<f64>() / (k - 1.0);
    (m, (var / k).sqrt())
}

/// Elastic perfectly rough disks (alpha = 1, beta = +1) relax to equipartition: started with the
/// impurities' spins 4 times too hot and the hosts' spins 4 times too cold, theta = T2rot/T2tr,
/// tau_tr = T1tr/T2tr and tau_rot = T1rot/T2rot all go to 1, for an impurity of other mass
/// (m1/m2 = 0.25) and size (sigma1/sigma2 = 0.5). Snapshots every collision per particle after 10
/// of relaxation (measured: the ratios are at 1 within noise after ~3), 250 snapshots. The
/// standard error of batch means is ~0.4 % (measured, N1 = N2 = 4000; the test requires it below
/// 0.5 %); each ratio must be within 1.5 % of 1 (>= 3 standard errors), so that a 2 % error
/// either way fails.
#[test]
fn elastic_rough_disks_reach_equipartition() {
    let p = disks(1.0, 1.0, 0.25, 0.5);
    let (n2, n1) = (4000usize, 4000usize);
    let mut e = init::start(&p, &mixture(n2, n1, 0.05, 0.0, 3)).unwrap();
    for (q, w) in e.particles().to_vec().iter().zip(e.omega.iter_mut()) {
        *w *= if q.species() == 1 { 2.0 } else { 0.5 };
    }
    let per = (n2 + n1) as u64 / 2;
    let run_to = |e: &mut Engine, c: u64| {
        while e.collisions() < c {
            assert!(e.step());
        }
    };
    run_to(&mut e, 10 * per);
    let mut ratios = [vec![], vec![], vec![]];
    for k in 1..=250 {
        run_to(&mut e, (10 + k) * per);
        let [[t2, r2], [t1, r1]] = temperatures(&e);
        ratios[0].push(r2 / t2);
        ratios[1].push(t1 / t2);
        ratios[2].push(r1 / r2);
    }
    assert_planar(&e);
    for (name, x) in ["theta", "tau_tr", "tau_rot"].iter().zip(&ratios) {
        let (m, se) = batch_mean(x);
        assert!(
            se < 0.005,
            "{name}: standard error {se} too large to resolve 2 %"
        );
        assert!(
            (m - 1.0).abs() < 0.015,
            "{name} = {m} +- {se}, equipartition gives 1"
        );
    }
}

/// The collision frequency of elastic smooth disks at phi = 0.05 is Enskog's,
/// `nu = 2 n sigma sqrt(pi T/m) chi(phi)` with Henderson's `chi = (1 - 7 phi/16)/(1 - phi)^2`
/// (md.md eq. 11.5; chi = 1.084 here). 1.2e5 collisions give a relative statistical error of
/// ~0.3 %; the tolerance 1 % (3 standard errors) fails a 2 % error, and Boltzmann (chi = 1) is
/// 8 % off.
#[test]
fn disk_collision_frequency_is_enskog_with_henderson_chi() {
    let phi = 0.05;
    let p = disks(1.0, -1.0, 1.0, 1.0);
    let n2 = 4000usize;
    let mut e = init::start(&p, &mixture(n2, 0, phi, 0.0, 21)).unwrap();
    let run_to = |e: &mut Engine, c: u64| {
        while e.collisions() < c {
            assert!(e.step());
        }
    };
    run_to(&mut e, 3 * n2 as u64); // melt the lattice, equilibrate g(r)
    let (c0, t0) = (e.collisions(), e.elapsed);
    run_to(&mut e, c0 + 60 * n2 as u64);
    let nu = 2.0 * (e.collisions() - c0) as f64 / (n2 as f64 * (e.elapsed - t0));
    let t_tr = temperatures(&e)[0][0]; // m = 1; conserved exactly (smooth, elastic)
    let n = n2 as f64 / (e.box_edge() * e.box_edge());
    let boltzmann = 2.0 * n * (std::f64::consts::PI * t_tr).sqrt();
    let chi = md::state::disk_contact(phi);
    assert!((chi - (1.0 - 7.0 * phi / 16.0) / (1.0 - phi).powi(2)).abs() < 1e-15);
    let enskog = boltzmann * chi;
    assert!(
        (nu / enskog - 1.0).abs() < 0.01,
        "nu = {nu}, Enskog {enskog}, Boltzmann {boltzmann}"
    );
    assert!(
        nu / boltzmann - 1.0 > 0.05,
        "nu = {nu} must exceed Boltzmann {boltzmann}"
    );
}

/// The box of disks: the area fraction phi = N pi sigma^2 / (4 L^2) (md.md eq. 11.1), tracers
/// taking no area, a 2D cell grid.
#[test]
fn disk_box_is_the_area_fraction() {
    let p = disks(0.9, -0.5, 0.25, 0.5);
    let s = mixture(1000, 100, 0.02, 0.0, 1);
    let l = init::box_length(&p, &s);
    let area = std::f64::consts::PI / 4.0 * (1000.0 + 100.0 * 0.25);
    assert!((area / (l * l) / 0.02 - 1.0).abs() < 1e-12);
    let tracer = MdSettings {
        impurity_mode: md::ImpurityMode::Tracer,
        ..s.clone()
    };
    let lt = init::box_length(&p, &tracer);
    assert!((std::f64::consts::PI / 4.0 * 1000.0 / (lt * lt) / 0.02 - 1.0).abs() < 1e-12);
    let e = init::start(&p, &s).unwrap();
    assert_eq!(e.box_edge(), l);
    assert_planar(&e);
}

/// A clustered box of disks: all in a strip a quarter of the box wide. The detector's 2D grid
/// sees density variance/mean ~ 3 N/bins >> 1 and says so; a uniform one is homogeneous
/// (variance/mean within 4 noise of Poisson's 1).
#[test]
fn detector_sees_a_clustered_box_of_disks() {
    use rand::{RngExt, SeedableRng};
    let p = disks(0.9, -0.5, 1.0, 1.0);
    let n = 4096;
    let l = 400.0;
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(9);
    let mut box_of = |width: f64| {
        let r: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.random::<f64>() * width, rng.random::<f64>() * l, 0.0))
            .collect();
        let v: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, 0.0))
            .collect();
        let w = vec![Vec3::zeros(); n];
        Engine::new(&p, l, 40, vec![0; n], r, v, w, None, false)
    };
    let uniform = detector::measure(&box_of(l));
    assert_eq!(uniform.bins_per_side, 8); // sqrt(4096/64), a 2D grid
    assert!((uniform.density_noise - (2.0f64 / 64.0).sqrt()).abs() < 1e-15);
    assert!(
        (uniform.density_ratio - 1.0).abs() < 4.0 * uniform.density_noise,
        "{uniform:?}"
    );
    assert_eq!(uniform.violation(0.02, 2.0), None);
    let strip = detector::measure(&box_of(l / 4.0));
    assert!(strip.density_ratio > 100.0, "{strip:?}");
    let why = strip
        .violation(0.02, 2.0)
        .expect("a cluster must be flagged");
    assert!(
        why.contains("clustering instability") && why.contains("8^2 bins"),
        "{why}"
    );
}

/// A real clustering run: inelastic disks (alpha = 0.7) in a box of L ~ 14 mean free paths
/// (N = 1000 at phi = 0.02) leave the homogeneous state within 100 collisions per particle, and
/// the run reports `homogeneous: false` and stops (md.md eq. 11.7), while elastic disks in the
/// same box stay homogeneous.
#[test]
fn inelastic_disks_cluster_and_the_run_says_so() {
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    let s = MdSettings {
        impurities: 0,
        ..mixture(1000, 0, 0.02, 100.0, 1)
    };
    let r = md::simulate(&disks(0.7, -0.5, 1.0, 1.0), &s, &opts).unwrap();
    assert!(
        !r.homogeneous,
        "alpha 0.7 disks must cluster: {:?}",
        r.instability
    );
    assert_eq!(r.stopped, md::Stopped::Instability);
    let elastic = md::simulate(&disks(1.0, -0.5, 1.0, 1.0), &s, &opts).unwrap();
    assert!(elastic.homogeneous, "{:?}", elastic.instability);
}

/// Tracer mode in the plane: the hosts' trajectory does not depend on the tracers (one-sided
/// collisions), and the run reports finite ratios.
#[test]
fn disk_tracers_do_not_act_on_the_hosts() {
    let p = disks(0.9, -0.5, 0.25, 0.5);
    let tracer = |impurities: usize| MdSettings {
        impurity_mode: md::ImpurityMode::Tracer,
        ..mixture(500, impurities, 0.02, 0.0, 4)
    };
    // init::start sets the collapse guard: without it the squeeze rule (md.md eq. 9.6) never
    // fired here and a tracer trapped between two closing hosts bounced forever at one instant
    let mut a = init::start(&p, &tracer(0)).unwrap();
    let mut b = init::start(&p, &tracer(50)).unwrap();
    while a.n22() < 5000 {
        assert!(a.step());
    }
    while b.n22() < 5000 {
        assert!(b.step());
    }
    assert!(b.counts.collisions[1] > 100, "{:?}", b.counts);
    assert_eq!(b.counts.host_feedback, 0);
    for i in 0..500 {
        assert_eq!(a.particles()[i].v, b.particles()[i].v, "host {i}");
    }
    assert_planar(&b);
}
