//! The Sonine theory of hard disks (d_t = 2, d_r = 1; derivations/sonine.md §11): exact limits,
//! the published smooth-disk a2, identical impurity, the decoupled spin, and the sub-space of the
//! disk state in the engine. The productions themselves are checked by Monte Carlo in
//! tests/disk_sonine_mc.rs.

use roughgas::model::{Dimension, ImpurityProblem, PairCoefficients, Species};
use roughgas::theory::sonine::engine::{post_collision_state, scaled_state_in, C2, C4, W2, W4};
use roughgas::theory::sonine::{
    sonine_hcs, sonine_host, Level, MomentTable, SonineHostState, SonineImpurityState,
};

fn disks(alpha: f64, beta: f64, kappa: f64) -> ImpurityProblem {
    let mut p = ImpurityProblem::new(alpha, beta, alpha, beta, 0.5, 0.5, 1.0, 1.0).unwrap();
    p.dimension = Dimension::Two;
    // kappa of a disk may exceed the sphere's 2/3 (a ring: 1)
    p.host = Species::new_in(Dimension::Two, "2", 1.0, 1.0, kappa).unwrap();
    p.impurity = Species::new_in(Dimension::Two, "1", 1.0, 1.0, kappa).unwrap();
    p
}

/// van Noije & Ernst (1998), the first Sonine approximation of smooth hard spheres in d
/// dimensions: a2 = 16 (1 - alpha)(1 - 2 alpha^2) / (9 + 24 d - (41 - 8 d) alpha
/// + 30 (1 - alpha) alpha^2) (d = 3: 81 - 17 alpha, the 3D test's form; d = 2: 57 - 25 alpha).
fn van_noije_ernst(alpha: f64, d: f64) -> f64 {
    16.0 * (1.0 - alpha) * (1.0 - 2.0 * alpha * alpha)
        / (9.0 + 24.0 * d - (41.0 - 8.0 * d) * alpha + 30.0 * (1.0 - alpha) * alpha * alpha)
}

#[test]
fn smooth_disks_give_the_published_two_dimensional_a2() {
    for alpha in [0.0, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99] {
        for kappa in [0.2, 0.5, 1.0] {
            match sonine_host(&disks(alpha, -1.0, kappa), Level::Linear) {
                SonineHostState::RotationDecoupled { a20, .. } => {
                    let want = van_noije_ernst(alpha, 2.0);
                    assert!(
                        (a20 - want).abs() < 1e-10,
                        "alpha {alpha} kappa {kappa}: {a20} vs {want}"
                    );
                }
                other => panic!("expected rotation decoupled, got {other:?}"),
            }
        }
    }
}

#[test]
fn elastic_perfectly_rough_disks_are_maxwellian_with_equipartition() {
    for level in [Level::Linear, Level::Quadratic] {
        for kappa in [0.1, 0.5, 1.0] {
            let h = *sonine_host(&disks(1.0, 1.0, kappa), level)
                .hcs()
                .expect("an HCS");
            // alpha = beta = 1 conserves energy and the equipartition Maxwellian is stationary
            assert!((h.theta - 1.0).abs() < 1e-12, "theta {}", h.theta);
            assert!(h.cumulants.max_abs() < 1e-12, "{:?}", h.cumulants);
            assert!(h.zeta.abs() < 1e-12, "zeta {}", h.zeta);
        }
    }
}

#[test]
fn elastic_smooth_disks_conserve_translational_energy() {
    for level in [Level::Linear, Level::Quadratic] {
        match sonine_host(&disks(1.0, -1.0, 0.5), level) {
            SonineHostState::RotationDecoupled { zeta, a20 } => {
                assert!(zeta.abs() < 1e-12 && a20.abs() < 1e-12, "{zeta} {a20}");
            }
            other => panic!("expected rotation decoupled, got {other:?}"),
        }
    }
}

#[test]
fn identical_disk_impurity_is_the_host() {
    for level in [Level::Linear, Level::Quadratic] {
        for (alpha, beta) in [(0.9, -0.5), (0.7, 0.3), (0.8, 0.9)] {
            let s = sonine_hcs(&disks(alpha, beta, 0.5), level);
            let h = *s.host.hcs().expect("host HCS");
            let SonineImpurityState::Hcs(i) = s.impurity else {
                panic!("{:?}", s.impurity)
            };
            assert!(
                (i.tau_tr - 1.0).abs() < 1e-11 && (i.tau_rot - 1.0).abs() < 1e-11,
                "alpha {alpha} beta {beta}: {} {}",
                i.tau_tr,
                i.tau_rot
            );
            let (a, b) = (i.cumulants.to_array(), h.cumulants.to_array());
            for k in 0..4 {
                assert!((a[k] - b[k]).abs() < 1e-11, "cumulant {k}: {a:?} vs {b:?}");
            }
            // disks have no orientation cumulant
            assert_eq!((h.cumulants.b, i.cumulants.b), (0.0, 0.0));
            assert!(h.cumulants.max_abs() > 1e-3, "cumulants should not vanish");
        }
    }
}

#[test]
fn smooth_disk_spins_decouple_from_the_collisions() {
    // beta = -1: the spin is untouched, so P[w^2] = P[w^4] = 0 identically and no rotational
    // cumulant (a02, a11) enters the translational productions; a02, a11 of a decoupled spin
    // are not fixed by the collisions (the theory reports zeta and a20 only).
    let s1 = Species::new_in(Dimension::Two, "1", 1.7, 1.3, 0.8).unwrap();
    let s2 = Species::new_in(Dimension::Two, "2", 1.0, 1.0, 0.5).unwrap();
    let pair = PairCoefficients::new("12", 0.8, -1.0).unwrap();
    let t = MomentTable::derive_in(Dimension::Two, &s1, &s2, &pair, 1.0);
    let v = t
        .terms(&roughgas::theory::sonine::PairTemps {
            ti_tr: 1.3,
            ti_rot: 0.7,
            tj_tr: 1.0,
            tj_rot: 2.1,
        })
        .v;
    let big = v[C4][0].abs();
    assert!(big > 1.0);
    for (w2, w4) in v[W2].iter().zip(&v[W4]) {
        assert!(w2.abs() < 1e-13 * big && w4.abs() < 1e-13 * big);
    }
    // the terms of a02 (index 2 for i, 6 for j) and a11 (3, 7) in P[c^2], P[c^4]
    for row in [C2, C4] {
        for term in [2, 3, 6, 7] {
            assert!(
                v[row][term].abs() < 1e-12 * big,
                "row {row} term {term}: {}",
                v[row][term]
            );
        }
    }
}

#[test]
fn the_disk_state_stays_in_its_plane() {
    // eq. 11.1: the rule maps the disk state (velocity in x-z, spin along y) into itself, so the
    // post-collision components a disk lacks are identically zero polynomials.
    let s1 = Species::new_in(Dimension::Two, "1", 0.4, 0.7, 1.0).unwrap();
    let s2 = Species::new_in(Dimension::Two, "2", 1.0, 1.0, 0.5).unwrap();
    let pair = PairCoefficients::new("12", 0.7, 0.4).unwrap();
    let y = scaled_state_in(Dimension::Two);
    let (c, w) = post_collision_state(&s1, &s2, &pair, &y);
    for p in [&c[1], &w[0], &w[2]] {
        assert!(p.terms.values().all(|&x| x == 0.0), "{p:?}");
    }
    assert!(!c[0].terms.is_empty() && !c[2].terms.is_empty() && !w[1].terms.is_empty());
}

#[test]
fn level_zero_smooth_disks_cool_at_the_maxwellian_rate() {
    // the Maxwellian cooling rate of smooth hard particles in d dimensions,
    // zeta = sqrt(2) pi^{(d-1)/2} / (d Gamma(d/2)) (1 - alpha^2) n sigma^{d-1} sqrt(2T/m)
    // (3D: (4/3) sqrt(pi)(1 - alpha^2); disks: sqrt(pi)(1 - alpha^2)), in units n sigma^{d-1}
    // sqrt(T/m): the engine's cumulant-free xi^tr = -P[c^2] at n = sigma = m = T = 1
    let s = Species::new_in(Dimension::Two, "2", 1.0, 1.0, 0.5).unwrap();
    for alpha in [0.3, 0.7, 0.9] {
        let pair = PairCoefficients::new("22", alpha, -1.0).unwrap();
        let t = MomentTable::derive_in(Dimension::Two, &s, &s, &pair, 1.0);
        let v = t
            .terms(&roughgas::theory::sonine::PairTemps {
                ti_tr: 1.0,
                ti_rot: 1.0,
                tj_tr: 1.0,
                tj_rot: 1.0,
            })
            .v;
        let want = std::f64::consts::PI.sqrt() * (1.0 - alpha * alpha);
        assert!(
            (-v[C2][0] - want).abs() < 1e-12 * want,
            "{} vs {want}",
            -v[C2][0]
        );
    }
}
