//! The Maxwellian theory of hard disks (d_t = 2, d_r = 1), derived for general dimension
//! (derivations/production-rates.md §3.2, impurity-hcs.md §2.8, mixture.md §4.7): exact limits,
//! the 3D reduction of the general derivation, and agreement between independent routes.

use roughgas::model::{Dimension, ImpurityParams, MixtureProblem};
use roughgas::theory::impurity::{impurity_hcs, NoHcsReason};
use roughgas::theory::mimic::{
    common_coefficient_mass_ratio, common_coefficient_mass_ratio_in, mimic_checked, CrossCheck,
    Setting,
};
use roughgas::theory::mixture::{mixture_hcs, relax_mixture, MixtureRates, MixtureTemperatures};
use roughgas::theory::moments::CollisionMoments;
use roughgas::theory::{host_hcs, relax, HostState, PairRates, RatioState, Temperatures};
use roughgas::{ImpurityProblem, PairCoefficients, Species};

const D2: Dimension = Dimension::Two;

fn disks(alpha: f64, beta: f64, kappa: f64, size_ratio: f64, mass_ratio: f64) -> ImpurityProblem {
    ImpurityParams {
        alpha22: alpha,
        beta22: beta,
        alpha12: alpha,
        beta12: beta,
        kappa1: kappa,
        kappa2: kappa,
        mass_ratio,
        size_ratio,
        dimension: D2,
    }
    .build()
    .unwrap()
}

fn species(mass: f64, sigma: f64, kappa: f64) -> Species {
    Species { mass, sigma, kappa }
}

/// The general derivation (eqs. 3.17-3.24) evaluated at d_t = d_r = 3 with the two tangential spin
/// components of spheres is the closed 3D form (eqs. 3.12-3.13). Only rounding separates them
/// (Gamma functions to ~1e-15, a dozen operations): 1e-14 of the largest coefficient.
#[test]
fn general_derivation_at_three_dimensions_is_the_closed_form() {
    let m3 = CollisionMoments::general(3, 3, 2.0);
    assert_eq!(m3, CollisionMoments::of(Dimension::Three));
    let cases = [
        (
            species(1.0, 1.0, 0.4),
            species(1.0, 1.0, 0.4),
            0.9,
            -0.5,
            1.0,
        ),
        (
            species(2.7, 1.4, 0.2),
            species(1.0, 1.0, 0.6),
            0.7,
            0.3,
            1.3,
        ),
        (
            species(0.3, 0.6, 0.66),
            species(8.0, 2.0, 0.1),
            0.2,
            1.0,
            0.4,
        ),
        (
            species(1.0, 1.0, 0.5),
            species(5.0, 3.0, 0.3),
            1.0,
            -1.0,
            2.0,
        ),
    ];
    for (si, sj, alpha, beta, nj) in cases {
        let pair = PairCoefficients { alpha, beta };
        let closed = PairRates::new(&si, &sj, &pair, nj);
        let derived = PairRates::derived(&m3, &si, &sj, &pair, nj);
        assert!(
            (derived.k / closed.k - 1.0).abs() < 1e-14,
            "K {derived:?} {closed:?}"
        );
        assert_eq!(derived.eta, closed.eta);
        for (a, b) in [(derived.tr, closed.tr), (derived.rot, closed.rot)] {
            let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for k in 0..4 {
                assert!((a[k] - b[k]).abs() <= 1e-14 * scale, "{a:?} vs {b:?}");
            }
        }
    }
}

/// An impurity identical to the host has the host's temperatures: ratios 1 to rounding.
#[test]
fn identical_disk_impurity_has_ratios_one() {
    for (alpha, beta, kappa) in [
        (0.9, -0.5, 0.5),
        (0.7, 0.3, 1.0),
        (0.3, 0.9, 0.1),
        (1.0, 0.0, 0.5),
    ] {
        let h = impurity_hcs(&disks(alpha, beta, kappa, 1.0, 1.0));
        let (tt, tr) = (h.tau_tr().unwrap(), h.tau_rot().unwrap());
        assert!(
            (tt - 1.0).abs() < 1e-12 && (tr - 1.0).abs() < 1e-10,
            "{alpha} {beta} {kappa}: {tt} {tr}"
        );
    }
}

/// Total energy per pair of species, `sum_i n_i (d_t T_i^tr xi_i^tr + d_r T_i^rot xi_i^rot)`:
/// zero at alpha = 1, beta = +-1 for ANY temperatures (eq. 3.26), so every coefficient of both
/// forms and the factor d_t/d_r are tested. Rounding: 1e-13 of the terms' size.
#[test]
fn elastic_disks_conserve_energy_at_any_temperatures() {
    let (dt, dr) = (2.0, 1.0);
    for beta in [1.0, -1.0] {
        let pair = PairCoefficients { alpha: 1.0, beta };
        for (si, sj, ti, tj, ni, nj) in [
            (
                species(1.0, 1.0, 0.5),
                species(1.0, 1.0, 0.5),
                (1.0, 0.3),
                (1.6, 0.9),
                1.0,
                1.0,
            ),
            (
                species(2.7, 1.4, 0.2),
                species(1.0, 1.0, 0.9),
                (1.8, 0.6),
                (1.0, 2.2),
                0.4,
                1.0,
            ),
            (
                species(0.3, 0.6, 1.0),
                species(1.0, 1.0, 0.1),
                (0.4, 3.0),
                (1.0, 0.5),
                2.0,
                0.7,
            ),
        ] {
            let ti = Temperatures {
                tr: ti.0,
                rot: ti.1,
            };
            let tj = Temperatures {
                tr: tj.0,
                rot: tj.1,
            };
            let (a, b) = (
                PairRates::in_dimension(D2, &si, &sj, &pair, nj).weighted(ti, tj),
                PairRates::in_dimension(D2, &sj, &si, &pair, ni).weighted(tj, ti),
            );
            let terms = [ni * dt * a.0, ni * dr * a.1, nj * dt * b.0, nj * dr * b.1];
            let scale: f64 = terms.iter().map(|t| t.abs()).sum();
            assert!(scale > 0.1, "nothing exchanged: {terms:?}");
            assert!(
                terms.iter().sum::<f64>().abs() < 1e-13 * scale,
                "beta {beta}: {terms:?}"
            );
            if beta == -1.0 {
                assert!(a.1 == 0.0 && b.1 == 0.0, "smooth: spin must not change");
            }
        }
    }
    // the HCS of elastic rough disks is equilibrium: zeta = 0, theta = 1, tau = 1 for any
    // impurity (equipartition)
    for (s, m) in [(0.5, 0.25), (2.0, 7.0), (1.25, 0.3)] {
        let p = disks(1.0, 1.0, 0.5, s, m);
        let HostState::Hcs(h) = host_hcs(&p) else {
            panic!("no host HCS")
        };
        assert!(
            h.zeta.abs() < 1e-13 && (h.theta - 1.0).abs() < 1e-12,
            "{h:?}"
        );
        let i = impurity_hcs(&p);
        assert!(
            (i.tau_tr().unwrap() - 1.0).abs() < 1e-10 && (i.tau_rot().unwrap() - 1.0).abs() < 1e-10
        );
    }
}

/// Smooth disks (beta = -1): rotation decoupled; the host's cooling rate is the smooth-disk
/// value zeta = sqrt(pi) (1 - alpha^2) n sigma sqrt(T/m) (van Noije & Ernst 1998; Brey, Dufty,
/// Santos 1997, d = 2), an independent check of the 2D K and speed factor.
#[test]
fn smooth_disks_decouple_rotation() {
    for alpha in [0.9, 0.7, 0.3] {
        let p = disks(alpha, -1.0, 0.5, 1.5, 2.25);
        let HostState::RotationDecoupled { zeta } = host_hcs(&p) else {
            panic!("beta22 = -1 must decouple the host's spin")
        };
        let expected = std::f64::consts::PI.sqrt() * (1.0 - alpha * alpha);
        assert!(
            (zeta / expected - 1.0).abs() < 1e-14,
            "{zeta} vs {expected}"
        );
        let mut q = p;
        q.pair22.beta = -0.5;
        let h = impurity_hcs(&q);
        assert_eq!(h.reason, Some(NoHcsReason::ImpurityRotationDecoupled));
        // tau_tr is that of smooth disks: it does not depend on the rotational temperatures
        let r12 = PairRates::in_dimension(D2, &q.impurity, &q.host, &q.pair12, 1.0);
        assert!(r12.tr[2] == 0.0 && r12.tr[3] == 0.0 && r12.rot == [0.0; 4]);
        assert!(h.tau_tr_only.is_some());
    }
}

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a / b - 1.0).abs() < tol
}

/// The quartic's physical root against the time integration of eq. 6.1 from equal temperatures
/// (two independent routes): the integration stops at |dy/ds| < 1e-9 with relaxation rates
/// >~ 1e-2, so its state is within ~1e-7 of the fixed point; 1e-5 relative.
#[test]
fn quartic_matches_time_integration_for_disks() {
    for alpha in [0.9, 0.7] {
        for s in [0.5, 1.25, 1.5] {
            let p = disks(alpha, -0.5, 0.5, s, s * s);
            let h = impurity_hcs(&p);
            assert_eq!(
                h.polynomial.len(),
                5,
                "the 2D eliminant is a quartic: {:?}",
                h.polynomial
            );
            let (tt, tr) = (h.tau_tr().unwrap(), h.tau_rot().unwrap());
            let theta = host_hcs(&p).theta().unwrap();
            let r = relax(&p, RatioState::equal(), 1e6).unwrap();
            assert!(r.converged, "{alpha} {s}: {r:?}");
            for (a, b) in [
                (r.state.theta, theta),
                (r.state.tau_tr, tt),
                (r.state.tau_rot, tr),
            ] {
                assert!(
                    near(a, b, 1e-5),
                    "alpha {alpha} s {s}: integration {a} vs quartic {b}"
                );
            }
        }
    }
}

/// The mixture at x1 -> 0 is the tracer (mixture.md §1): at x1 = 1e-7 the back-reaction and
/// the 11 collisions shift the ratios by O(x1 * tau) < 1e-4; and its own time integration
/// reaches its HCS.
#[test]
fn mixture_of_disks_tends_to_the_tracer() {
    for (alpha, s) in [(0.9, 0.5), (0.7, 1.5), (0.9, 1.25)] {
        let p = disks(alpha, -0.5, 0.5, s, s * s);
        let t = impurity_hcs(&p);
        let m = MixtureProblem::new(p, None, 1e-7).unwrap();
        let b = *mixture_hcs(&m).physical_branch().unwrap();
        assert!(
            near(b.tau_tr, t.tau_tr().unwrap(), 1e-4)
                && near(b.tau_rot, t.tau_rot().unwrap(), 1e-4),
            "{b:?} vs {t:?}"
        );
        let m = MixtureProblem::new(p, None, 0.5).unwrap();
        let b = *mixture_hcs(&m).physical_branch().unwrap();
        let r = relax_mixture(&m, RatioState::equal(), 1e6).unwrap();
        assert!(r.converged);
        assert!(
            near(r.state.tau_tr, b.tau_tr, 1e-5)
                && near(r.state.tau_rot, b.tau_rot, 1e-5)
                && near(r.state.theta, b.theta, 1e-5)
        );
        // the rates of the mixture are in the 2D dimension: rotation exchange of equal disks is
        // the host's
        let eq = MixtureRates::new(
            &MixtureProblem::new(disks(alpha, -0.5, 0.5, 1.0, 1.0), None, 0.5).unwrap(),
        );
        let th = host_hcs(&p).theta().unwrap();
        let r = eq.rates(MixtureTemperatures::from_ratios(th, 1.0, 1.0));
        assert!(near(r.s1.tr, r.s2.tr, 1e-14) && near(r.s1.tr, r.s1.rot, 1e-12));
    }
}

/// Mimicry of disks by two routes (mixture.md eq. 4.7): the HCS bisection and the closed
/// condition mu (1 + mu) = 2 sigma12^2 (tracer) agree to the run-time tolerance 1e-8; the 2D
/// closed form is not the 3D one.
#[test]
fn mimicry_of_disks_two_routes_agree() {
    for s in [0.5, 1.25, 2.0] {
        let p = disks(0.9, -0.5, 0.5, s, 1.0);
        for setting in [
            Setting::Tracer,
            Setting::Mixture {
                x1: 0.5,
                pair11: None,
            },
        ] {
            let (sols, check) = mimic_checked(&p, setting);
            assert!(!sols.is_empty());
            match check {
                CrossCheck::Agree {
                    relative_difference,
                    ..
                } => assert!(relative_difference < 1e-8),
                other => panic!("s {s}: {other:?}"),
            }
        }
        let s12 = 0.5 * (1.0 + s);
        let mu = common_coefficient_mass_ratio_in(D2, s, 0.0);
        assert!((mu * (1.0 + mu) / (2.0 * s12 * s12) - 1.0).abs() < 1e-14);
        assert!(!near(mu, common_coefficient_mass_ratio(s, 0.0), 0.02));
    }
}
