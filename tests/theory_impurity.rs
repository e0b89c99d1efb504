//! The impurity's HCS (derivations/impurity-hcs.md): the derived quartic against direct
//! evaluation of the balance equations, exact limits, the stability analysis against finite
//! differences, the ill-conditioned corners, and the independent time-integration route.

use approx::assert_relative_eq;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::theory::impurity::{impurity_rates_at, jacobian, REAL_TOL};
use roughgas::theory::quartic::{impurity_rates, ImpurityBalance};
use roughgas::theory::{
    evolve, host_hcs, impurity_hcs, relax, HostState, NoHcsReason, RatioState, RootKind,
    Temperatures,
};
use roughgas::ImpurityProblem;
use std::f64::consts::PI;

fn random_problem(rng: &mut Xoshiro256PlusPlus) -> ImpurityProblem {
    ImpurityProblem::new(
        rng.random_range(0.2..1.0),
        rng.random_range(-0.95..1.0),
        rng.random_range(0.2..1.0),
        rng.random_range(-0.95..1.0),
        rng.random_range(0.05..0.66),
        rng.random_range(0.05..0.66),
        10f64.powf(rng.random_range(-1.5..1.5)),
        10f64.powf(rng.random_range(-0.5..0.5)),
    )
    .unwrap()
}

fn host_of(p: &ImpurityProblem) -> (f64, f64) {
    match host_hcs(p) {
        HostState::Hcs(h) => (h.theta, h.zeta),
        s => panic!("host has no HCS: {s:?}"),
    }
}

/// eq. 2.6 checked without using the derived polynomial's structure: at any x > 1, solve the
/// translational balance for y directly from the rate functions, then the rotational balance
/// there must equal -Q(x)/R1(x) with R1 also from the rate functions.
#[test]
fn derived_quartic_matches_direct_evaluation_of_the_balance_equations() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for _ in 0..500 {
        let p = random_problem(&mut rng);
        let (theta, zeta) = host_of(&p);
        let bal = ImpurityBalance::derive(&p, theta, zeta);
        let r = impurity_rates(&p);
        let mu = p.mass_ratio();
        let x: f64 = rng.random_range(1.001..6.0);
        let t1 = mu * (x * x - 1.0);
        let t2 = Temperatures {
            tr: 1.0,
            rot: theta,
        };
        // E1(y) = K v (c.T) - zeta T1tr and E2(y) = K v (d.T) - zeta T1rot, from the rate functions
        let e = |y: f64| {
            let (wt, wr) = r.weighted(
                Temperatures {
                    tr: t1,
                    rot: theta * y,
                },
                t2,
            );
            (wt - zeta * t1, wr - zeta * theta * y)
        };
        // direct R_k = E_k(y=1) - E_k(y=0), then Q = R2 E1 - R1 E2 at any y (eq. 2.6)
        let (e10, e20) = e(0.0);
        let (e11, e21) = e(1.0);
        let (r1, r2) = (e11 - e10, e21 - e20);
        let y: f64 = rng.random_range(0.01..50.0);
        let (e1, e2) = e(y);
        let q = bal.quartic.eval(x);
        let scale = bal.quartic.eval_abs(x)
            + (r2 * e1).abs()
            + (r1 * e2).abs()
            + (r2 * e10).abs()
            + (r1 * e20).abs();
        assert!(
            (q - (r2 * e1 - r1 * e2)).abs() < 1e-9 * scale,
            "Q(x) = {q}, R2 E1 - R1 E2 = {}",
            r2 * e1 - r1 * e2
        );
        // and the affine forms themselves reproduce the direct balances
        assert_relative_eq!(
            bal.e1.eval(x, y),
            e1,
            max_relative = 1e-9,
            epsilon = 1e-9 * (e10.abs() + (r1 * y).abs())
        );
        assert_relative_eq!(
            bal.e2.eval(x, y),
            e2,
            max_relative = 1e-9,
            epsilon = 1e-9 * (e20.abs() + (r2 * y).abs())
        );
        assert_eq!(bal.quartic.degree(), Some(4));
    }
}

#[test]
fn identical_impurity_has_ratios_exactly_one() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
    for _ in 0..300 {
        let (a, b, k) = (
            rng.random_range(0.0..=1.0),
            rng.random_range(-0.999..=1.0),
            rng.random_range(0.01..=0.6666),
        );
        let p = ImpurityProblem::new(a, b, a, b, k, k, 1.0, 1.0).unwrap();
        let h = impurity_hcs(&p);
        assert_eq!(h.status(), "hcs", "{p:?}: {:?}", h.reason);
        assert!(
            (h.tau_tr().unwrap() - 1.0).abs() < 1e-12,
            "{p:?}: tau_tr {:?}",
            h.tau_tr()
        );
        assert!(
            (h.tau_rot().unwrap() - 1.0).abs() < 1e-12,
            "{p:?}: tau_rot {:?}",
            h.tau_rot()
        );
        // the physical root is x = sqrt(2) (eq. 2.2 with tau_tr = mu = 1)
        assert!((h.physical_branch().unwrap().root.re - 2f64.sqrt()).abs() < 1e-12);
    }
}

#[test]
fn elastic_perfectly_rough_mixture_is_in_equipartition() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(13);
    for _ in 0..200 {
        let p = ImpurityProblem::new(
            1.0,
            1.0,
            1.0,
            1.0,
            rng.random_range(0.01..0.66),
            rng.random_range(0.01..0.66),
            10f64.powf(rng.random_range(-3.0..3.0)),
            10f64.powf(rng.random_range(-1.0..1.0)),
        )
        .unwrap();
        let h = impurity_hcs(&p);
        assert_relative_eq!(h.host.theta().unwrap(), 1.0, epsilon = 1e-12);
        assert!(h.host.zeta().abs() < 1e-12);
        assert_relative_eq!(h.tau_tr().unwrap(), 1.0, max_relative = 1e-9);
        assert_relative_eq!(h.tau_rot().unwrap(), 1.0, max_relative = 1e-9);
    }
}

/// beta12 = -1: the impurity's spin decouples; tau_tr solves the smooth tracer balance
/// zeta_12^{GD}(tau) = zeta (Garzo-Dufty rate, independent bisection here).
#[test]
fn smooth_impurity_decouples_rotation_and_tau_tr_is_the_smooth_tracer_value() {
    for &(alpha12, mu, s) in &[(0.9, 1.0, 1.0), (0.7, 8.0, 2.0), (0.5, 0.05, 0.4)] {
        let p = ImpurityProblem::new(0.9, -0.5, alpha12, -1.0, 0.4, 0.4, mu, s).unwrap();
        let (_, zeta) = host_of(&p);
        let h = impurity_hcs(&p);
        assert_eq!(h.status(), "no_hcs");
        assert_eq!(h.reason, Some(NoHcsReason::ImpurityRotationDecoupled));
        assert!(h.tau_rot().is_none());
        let s12 = 0.5 * (1.0 + s);
        let mu21 = 1.0 / (1.0 + mu);
        let gd = |tau: f64| {
            8.0 * PI.sqrt() / 3.0
                * mu21
                * s12
                * s12
                * (2.0 * tau / mu + 2.0).sqrt()
                * (1.0 + alpha12)
                * (1.0 - 0.5 * mu21 * (1.0 + alpha12) * (1.0 + mu / tau))
                - zeta
        };
        let (mut lo, mut hi) = (1e-6f64, 1e6f64);
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if gd(mid) > 0.0 {
                hi = mid
            } else {
                lo = mid
            }
        }
        assert_relative_eq!(h.tau_tr().unwrap(), lo, max_relative = 1e-9);
        // and the time integration agrees, with tau_rot running away
        let end = evolve(&p, RatioState::equal(), &[2000.0]).unwrap()[0];
        assert_relative_eq!(end.tau_tr, lo, max_relative = 1e-6);
        assert!(
            end.tau_rot > 1e10,
            "tau_rot should grow without bound, got {}",
            end.tau_rot
        );
    }
}

/// beta12 -> -1 is a singular limit: the impurity's spin can only cool at a rate ~ eta_12 v_12,
/// so to keep pace with the host's cooling v_12 must grow like 1/eta_12: tau_tr ~ (1+beta12)^-2
/// (not the smooth value), and the leading coefficient of the quartic vanishes. The solver must
/// follow the branch accurately all the way.
#[test]
fn nearly_smooth_impurity_follows_the_singular_branch_accurately() {
    let mut prev: Option<(f64, f64)> = None;
    for k in 2..=12 {
        let eps = 10f64.powi(-k);
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -1.0 + eps, 0.4, 0.4, 2.0, 1.3).unwrap();
        let h = impurity_hcs(&p);
        assert_eq!(h.status(), "hcs", "beta12 = -1 + {eps}: {:?}", h.reason);
        let b = h.physical_branch().unwrap();
        assert!(
            b.residual.unwrap() < 1e-10,
            "beta12 = -1 + {eps}: residual {:?}",
            b.residual
        );
        let (tt, tr) = (h.tau_tr().unwrap(), h.tau_rot().unwrap());
        if let Some((ptt, ptr)) = prev {
            assert!(
                tt > ptt && tr > ptr,
                "both ratios grow as the coupling vanishes"
            );
            if k >= 6 {
                // asymptotic scaling tau_tr ~ eps^-2: a factor 100 per decade
                assert_relative_eq!(tt / ptt, 100.0, max_relative = 0.02);
            }
        }
        prev = Some((tt, tr));
    }
    // moderate coupling: the time integration confirms the branch
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.9, 0.4, 0.4, 2.0, 1.3).unwrap();
    let h = impurity_hcs(&p);
    let end = relax(&p, RatioState::equal(), 1e5).unwrap();
    assert!(end.converged, "{end:?}");
    assert_relative_eq!(end.state.tau_tr, h.tau_tr().unwrap(), max_relative = 1e-6);
    assert_relative_eq!(end.state.tau_rot, h.tau_rot().unwrap(), max_relative = 1e-6);
}

/// Extreme masses and kappa near 0: every physical root satisfies the original balance
/// equations to rounding, and agrees with the fallback solver forced on the same quartic.
#[test]
fn ill_conditioned_corners_stay_accurate() {
    for &mu in &[1e-3f64, 1e-2, 0.3, 3.0, 1e2, 1e3] {
        for &k1 in &[1e-4, 1e-2, 0.4] {
            for &b12 in &[-0.999_999, -0.9, 0.0, 0.99] {
                let s = mu.powf(1.0 / 3.0);
                let p = ImpurityProblem::new(0.8, -0.3, 0.8, b12, k1, 0.4, mu, s).unwrap();
                let h = impurity_hcs(&p);
                assert_eq!(h.status(), "hcs", "{p:?}: {:?}", h.reason);
                let b = h.physical_branch().unwrap();
                assert!(
                    b.residual.unwrap() < 1e-10,
                    "{p:?}: residual {:?}",
                    b.residual
                );
                let (theta, zeta) = host_of(&p);
                let bal = ImpurityBalance::derive(&p, theta, zeta);
                let forced = roughgas::theory::polyroots::companion_only(&bal.quartic);
                let x = b.root.re;
                let nearest = forced
                    .roots
                    .iter()
                    .map(|z| (z.re - x).abs() + z.im.abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    nearest <= 1e-6 * x,
                    "{p:?}: physical root {x} not among companion roots {:?}",
                    forced.roots
                );
            }
        }
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(14);
    for _ in 0..200 {
        let p = random_problem(&mut rng);
        let (theta, zeta) = host_of(&p);
        let r = impurity_rates(&p);
        let (tt, tr) = (
            10f64.powf(rng.random_range(-1.0..2.0)),
            10f64.powf(rng.random_range(-1.0..2.0)),
        );
        let j = jacobian(&r, p.mass_ratio(), theta, tt, tr);
        let f = |lt: f64, lr: f64| {
            let x = impurity_rates_at(&r, theta, lt.exp(), lr.exp());
            [zeta - x.tr, zeta - x.rot]
        };
        let h = 1e-6;
        let (lt, lr) = (tt.ln(), tr.ln());
        let (a, b) = (f(lt + h, lr), f(lt - h, lr));
        let (c, d) = (f(lt, lr + h), f(lt, lr - h));
        for k in 0..2 {
            let scale = j[k][0].abs() + j[k][1].abs() + 1e-3;
            assert!(((a[k] - b[k]) / (2.0 * h) - j[k][0]).abs() < 1e-6 * scale);
            assert!(((c[k] - d[k]) / (2.0 * h) - j[k][1]).abs() < 1e-6 * scale);
        }
    }
}

/// Two independent routes: the classified quartic and the time integration from equal
/// temperatures land on the same HCS (eq. 6.3); stable roots attract, and their eigenvalues
/// set the approach.
#[test]
fn time_integration_converges_to_the_physical_branch() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(15);
    let mut checked = 0;
    for _ in 0..60 {
        let mut p = random_problem(&mut rng);
        // moderate masses and coupling relax within a few thousand collisions
        p.impurity.mass = 10f64.powf(rng.random_range(-0.7..0.7));
        p.pair12.beta = rng.random_range(-0.7..1.0);
        let h = impurity_hcs(&p);
        assert_eq!(h.status(), "hcs");
        let end = relax(&p, RatioState::equal(), 1e5).unwrap();
        assert!(end.converged, "{p:?} did not converge: {end:?}");
        assert_relative_eq!(end.state.tau_tr, h.tau_tr().unwrap(), max_relative = 1e-7);
        assert_relative_eq!(end.state.tau_rot, h.tau_rot().unwrap(), max_relative = 1e-7);
        assert_relative_eq!(
            end.state.theta,
            h.host.theta().unwrap(),
            max_relative = 1e-7
        );
        let b = h.physical_branch().unwrap();
        assert!(b.eigenvalues.unwrap().iter().all(|e| e.re < 0.0));
        assert!(b.root.im.abs() <= REAL_TOL * b.root.norm());
        checked += 1;
    }
    assert_eq!(checked, 60);
}

#[test]
fn time_integration_diverges_where_the_theory_has_no_hcs() {
    // smooth host, rough impurity-host pair: theta grows without bound
    let p = ImpurityProblem::new(0.9, -1.0, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    let h = impurity_hcs(&p);
    assert_eq!(
        (h.status(), h.reason),
        ("no_hcs", Some(NoHcsReason::HostRotationDecoupled))
    );
    assert!(h.tau_tr().is_none() && h.tau_rot().is_none());
    let r = relax(&p, RatioState::equal(), 1e5).unwrap();
    assert!(!r.converged);
    assert_eq!(r.diverging, Some("theta"));
    // smooth impurity-host pair, rough host: tau_rot grows without bound
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap();
    let r = relax(&p, RatioState::equal(), 1e5).unwrap();
    assert_eq!(r.diverging, Some("tau_rot"));
}

#[test]
fn every_branch_is_reported_and_classified() {
    let p = ImpurityProblem::paper_scene();
    let h = impurity_hcs(&p);
    assert_eq!(h.branches.len(), 4);
    assert_eq!(h.branches.iter().filter(|b| b.physical).count(), 1);
    for b in &h.branches {
        match b.kind {
            RootKind::Complex => assert!(b.tau_tr.is_none() && b.stable.is_none()),
            RootKind::NonPositive => {
                assert!(b.stable.is_none());
                let (tt, tr) = (b.tau_tr.unwrap(), b.tau_rot.unwrap_or(-1.0));
                assert!(b.root.re <= 0.0 || tt <= 0.0 || tr <= 0.0);
            }
            RootKind::Stable | RootKind::Unstable => {
                assert!(b.tau_tr.unwrap() > 0.0 && b.tau_rot.unwrap() > 0.0)
            }
        }
        // every reported root is a root of the reported polynomial
        let poly = roughgas::theory::poly::Poly::from_coeffs(&h.polynomial);
        assert!(roughgas::theory::polyroots::backward_error(&poly, b.root) < 1e-10);
    }
}

/// Very heavy impurities (m1/m2 = 1e9..1e18, equal size): the root of the quartic gives
/// tau_rot only to a few digits or with the wrong sign (cancellation in eq. 2.7 and in the
/// coefficients), and the solution must come from the polish on the balance equations
/// (impurity-hcs.md §4.4). Checked independently: the rates at the reported ratios equal zeta,
/// and the ratios follow the heavy-impurity power laws tau_tr ~ mu^3, tau_rot ~ mu^4 (the
/// prefactors settle to 1e-6 over six decades). The code before session 2 reported
/// "no positive root" at 1e12, 1e14 and 1e16.
#[test]
fn very_heavy_impurities_are_solved_on_the_balance_equations() {
    let mut prefactors = vec![];
    for k in 9..=18 {
        let mu = 10f64.powi(k);
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, mu, 1.0).unwrap();
        let h = impurity_hcs(&p);
        let (tt, tr) = match (h.tau_tr(), h.tau_rot()) {
            (Some(a), Some(b)) => (a, b),
            _ => panic!("mu = 1e{k}: {:?} ({:?})", h.status(), h.reason),
        };
        let (theta, zeta) = host_of(&p);
        let x = impurity_rates_at(&impurity_rates(&p), theta, tt, tr);
        assert_relative_eq!(x.tr, zeta, max_relative = 1e-9);
        assert_relative_eq!(x.rot, zeta, max_relative = 1e-9);
        prefactors.push((k, tt / mu.powi(3), tr / mu.powi(4)));
    }
    let (_, a, b) = *prefactors.last().unwrap();
    for &(_, pa, pb) in prefactors.iter().filter(|q| q.0 >= 12) {
        assert_relative_eq!(pa, a, max_relative = 1e-6);
        assert_relative_eq!(pb, b, max_relative = 1e-6);
    }
}

/// Beyond the representable range (sigma1/sigma2 = 1e100, 1e300: the rates overflow; m1/m2 =
/// 1e25, 1e300: tau_rot is lost to rounding) the outcome is the typed `Unresolved`, never a
/// panic (the code before session 2 panicked at sigma1/sigma2 = 1e300), never a NaN root, and
/// never a physical-sounding "no positive root"; the CLI prints no NaN.
#[test]
fn beyond_double_precision_the_verdict_is_unresolved_not_physics() {
    use roughgas::theory::NoHcsReason;
    for (mu, s) in [
        (1.0, 1e100),
        (1.0, 1e300),
        (1e25, 1.0),
        (1e300, 1.0),
        (1e300, 1e-300),
    ] {
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, mu, s).unwrap();
        let h = impurity_hcs(&p);
        assert_eq!(h.reason, Some(NoHcsReason::Unresolved), "mu {mu} size {s}");
        assert!(h.physical.is_none());
        for b in h.branches.iter() {
            assert!(b.root.re.is_finite() && b.root.im.is_finite(), "{b:?}");
        }
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_roughgas"))
            .args([
                "hcs",
                "--mass-ratio",
                &mu.to_string(),
                "--size-ratio",
                &s.to_string(),
            ])
            .output()
            .unwrap();
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
        assert!(text.contains("undecided in double precision"), "{text}");
    }
}
