//! The sixth-degree Sonine form (derivations/sonine.md eqs. 2.7-2.10, 3.13, 4.6, 5.4, 6.4):
//! exact limits, beta = -1 decoupling, and the reduction to today's level 1.

use roughgas::model::ImpurityProblem;
use roughgas::theory::host_hcs;
use roughgas::theory::sonine::engine::{C2, C4, NPSI, W2};
use roughgas::theory::sonine::impurity::{
    impurity_table as impurity_table4, sonine_impurity_with_table,
};
use roughgas::theory::sonine::sixth::form::StateMoments;
use roughgas::theory::sonine::sixth::host::{
    host_table, host_table_quadratic, sixth_host_constrained,
};
use roughgas::theory::sonine::sixth::impurity::impurity_table;
use roughgas::theory::sonine::sixth::{sixth_host, sixth_impurity_with_table, Form};
use roughgas::theory::sonine::{sonine_host, Level, MomentTable, PairTemps, SonineImpurityState};

fn problem(alpha: f64, beta: f64, kappa: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, kappa, kappa, 1.0, 1.0).unwrap()
}

/// eq. 2.10: the derived Maxwellian averages give the moment relations quoted in §2
/// (<c^6> = (105/8)(1 + 3 a20 - a30), <c^4 w^2> = (45/8)(1 + a20 + 2 a11 - a21),
/// <B c^2> = (35/8)(b - bc), and their c <-> w mirrors), and the fourth-degree ones of eq. 2.5.
#[test]
fn state_moments_are_the_stated_relations() {
    let sm = StateMoments::derive(10);
    let a = [0.11, -0.07, 0.05, 0.3, -0.2, 0.13, 0.17, -0.09, 0.21, -0.15];
    let [a20, a02, a11, b, a30, a03, a21, a12, bc, bw] = a;
    let want = [
        1.5,
        1.5,
        3.75 * (1.0 + a20),
        3.75 * (1.0 + a02),
        2.25 * (1.0 + a11),
        1.25 * b,
        105.0 / 8.0 * (1.0 + 3.0 * a20 - a30),
        105.0 / 8.0 * (1.0 + 3.0 * a02 - a03),
        45.0 / 8.0 * (1.0 + a20 + 2.0 * a11 - a21),
        45.0 / 8.0 * (1.0 + a02 + 2.0 * a11 - a12),
        35.0 / 8.0 * (b - bc),
        35.0 / 8.0 * (b - bw),
    ];
    for (r, w) in want.iter().enumerate() {
        let got = sm.mean(r, &a);
        assert!(
            (got - w).abs() < 1e-12 * w.abs().max(1.0),
            "psi {r}: {got} vs {w}"
        );
    }
}

/// The linear table of the extended engine, restricted to the fourth-degree form, is the
/// linear part of today's table (an independent derivation path), at unequal species.
#[test]
fn fourth_degree_part_is_todays_table() {
    let p = ImpurityProblem::new(0.8, 0.3, 0.7, -0.4, 0.3, 0.45, 2.7, 1.4).unwrap();
    let t6 = impurity_table(&p, Form::Sixth);
    let t4 = MomentTable::derive(&p.impurity, &p.host, &p.pair12, 1.0);
    let (t1tr, t1rot, t2tr, t2rot) = (1.3, 0.7, 1.0, 0.4);
    let v6 = t6.terms(t1tr, t1rot, t2tr, t2rot);
    let v4 = t4.terms(&PairTemps {
        ti_tr: t1tr,
        ti_rot: t1rot,
        tj_tr: t2tr,
        tj_rot: t2rot,
    });
    for r in 0..NPSI {
        for k in 0..9 {
            // today's terms 1, phi_i (4), phi_j (4); the extended ones 1, phi_i (10), phi_j (10)
            let k6 = if k < 5 { k } else { k - 5 + 11 };
            let (x, y) = (v6.v[r][k6], v4.v[r][k]);
            assert!(
                (x - y).abs() < 1e-12 * y.abs().max(1.0),
                "psi {r} term {k}: {x} vs {y}"
            );
        }
    }
}

/// The bilinear terms of the quadratic table (eq. 3.14) between fourth-degree corrections are
/// today's engine's (checked there by Monte Carlo); same code path as the sixth-degree entries.
#[test]
fn fourth_degree_bilinear_terms_are_todays_table() {
    let p = ImpurityProblem::new(0.8, 0.3, 0.7, -0.4, 0.3, 0.45, 2.7, 1.4).unwrap();
    let t6 = roughgas::theory::sonine::sixth::impurity::impurity_table_quadratic(&p, Form::Sixth);
    let t4 = MomentTable::derive(&p.impurity, &p.host, &p.pair12, 1.0);
    let v6 = t6.terms(1.3, 0.7, 1.0, 0.4);
    let v4 = t4.terms(&PairTemps {
        ti_tr: 1.3,
        ti_rot: 0.7,
        tj_tr: 1.0,
        tj_rot: 0.4,
    });
    for r in 0..NPSI {
        for k in 0..4 {
            for l in 0..4 {
                let (x, y) = (v6.v[r][21 + 10 * k + l], v4.v[r][9 + 4 * k + l]);
                assert!(
                    (x - y).abs() < 1e-12 * y.abs().max(1.0),
                    "psi {r} ({k},{l}): {x} vs {y}"
                );
            }
        }
    }
}

/// alpha = 1 and beta = +1 conserve energy: the Maxwellian at the equipartition theta is exact,
/// every cumulant (fourth and sixth degree) is zero.
#[test]
fn elastic_perfectly_rough_host_is_maxwellian() {
    for kappa in [0.1, 0.4, 2.0 / 3.0] {
        let p = problem(1.0, 1.0, kappa);
        for form in [Form::SixthIsotropic, Form::Sixth] {
            let h = sixth_host(&p, form).expect("an HCS");
            let theta_m = host_hcs(&p).theta().unwrap();
            assert!(
                (h.theta - theta_m).abs() < 1e-12,
                "{} vs {theta_m}",
                h.theta
            );
            assert!(
                h.cumulants.iter().all(|a| a.abs() < 1e-12),
                "{:?}",
                h.cumulants
            );
            assert!(h.zeta.abs() < 1e-12, "zeta {}", h.zeta);
        }
    }
}

/// alpha = 1, beta = -1: rotation decoupled, and the translational cumulants a20, a30 are zero.
#[test]
fn elastic_smooth_host_is_maxwellian() {
    let h = sixth_host(&problem(1.0, -1.0, 0.4), Form::Sixth).expect("a solution");
    assert!(h.rotation_decoupled);
    assert!(
        h.cumulants.iter().all(|a| a.abs() < 1e-12),
        "{:?}",
        h.cumulants
    );
    assert!(h.zeta.abs() < 1e-12);
}

/// beta = -1: no rotational cumulant enters a translational production (the coefficients of
/// a02, a11, b, a03, a21, a12, bc, bw in P[c^2], P[c^4], P[c^6] vanish), and spins are untouched
/// (P[w^2] = P[w^4] = P[w^6] = 0); the translational solution does not depend on kappa.
#[test]
fn smooth_spheres_decouple_rotation() {
    let p = problem(0.7, -1.0, 0.4);
    let t = host_table(&p, Form::Sixth);
    let v = t.terms(1.0, 0.8, 1.0, 0.8);
    let scale = v.v[C4][0].abs();
    for r in [C2, C4, 6] {
        for k in [1, 2, 3, 5, 6, 7, 8, 9] {
            for term in [1 + k, 11 + k] {
                assert!(
                    v.v[r][term].abs() < 1e-12 * scale,
                    "psi {r} term {term}: {}",
                    v.v[r][term]
                );
            }
        }
    }
    for r in [W2, 3, 7] {
        assert!(
            v.v[r].iter().all(|x| x.abs() < 1e-12 * scale),
            "psi {r}: {:?}",
            v.v[r]
        );
    }
    let h1 = sixth_host(&p, Form::Sixth).unwrap();
    let h2 = sixth_host(&problem(0.7, -1.0, 0.2), Form::Sixth).unwrap();
    assert!(h1.rotation_decoupled && h2.rotation_decoupled);
    for k in 0..10 {
        assert!(
            (h1.cumulants[k] - h2.cumulants[k]).abs() < 1e-12,
            "{k}: {:?} {:?}",
            h1,
            h2
        );
        if k != 0 && k != 4 {
            assert_eq!(h1.cumulants[k], 0.0);
        }
    }
    assert!(h1.cumulants[4].abs() > 1e-4, "a30 {}", h1.cumulants[4]);
}

/// With the sixth-degree cumulants forced to zero the extended level is today's level 1
/// (theta and cumulants to 1e-12), rough and smooth.
#[test]
fn reduces_to_level_one_without_sixth_degree_cumulants() {
    for (alpha, beta) in [(0.9, -0.5), (0.7, 0.3), (0.8, 0.9)] {
        let p = problem(alpha, beta, 0.4);
        let want = *sonine_host(&p, Level::Linear).hcs().unwrap();
        for form in [Form::Fourth, Form::Sixth] {
            let t = host_table(&p, form);
            let zero: Vec<usize> = (4..form.n()).collect();
            let h = sixth_host_constrained(&p, &t, &zero).unwrap();
            assert!(
                (h.theta - want.theta).abs() < 1e-12,
                "{form:?}: {} vs {}",
                h.theta,
                want.theta
            );
            assert!((h.zeta - want.zeta).abs() < 1e-12);
            for (x, y) in h.cumulants.iter().zip(want.cumulants.to_array()) {
                assert!(
                    (x - y).abs() < 1e-12,
                    "{form:?}: {:?} vs {:?}",
                    h.cumulants,
                    want.cumulants
                );
            }
            assert!(h.cumulants[4..].iter().all(|a| *a == 0.0));
        }
    }
}

/// Level 2 (bilinear terms kept): with the sixth-degree cumulants forced to zero the extended
/// level is today's level 2 (to 1e-12).
#[test]
fn reduces_to_level_two_without_sixth_degree_cumulants() {
    for (alpha, beta) in [(0.9, -0.5), (0.8, 0.9)] {
        let p = problem(alpha, beta, 0.4);
        let want = *sonine_host(&p, Level::Quadratic).hcs().unwrap();
        for form in [Form::Fourth, Form::SixthIsotropic] {
            let t = host_table_quadratic(&p, form);
            let zero: Vec<usize> = (4..form.n()).collect();
            let h = sixth_host_constrained(&p, &t, &zero).unwrap();
            assert!(
                (h.theta - want.theta).abs() < 1e-12,
                "{form:?}: {} vs {}",
                h.theta,
                want.theta
            );
            for (x, y) in h.cumulants.iter().zip(want.cumulants.to_array()) {
                assert!(
                    (x - y).abs() < 1e-12,
                    "{form:?}: {:?} vs {:?}",
                    h.cumulants,
                    want.cumulants
                );
            }
        }
    }
}

/// The impurity of the fourth-degree form is today's level-1 impurity (independent code path).
#[test]
fn fourth_degree_impurity_is_todays_level_one() {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).unwrap();
    let host = sixth_host(&p, Form::Fourth).unwrap();
    let got = sixth_impurity_with_table(&p, &host, &impurity_table(&p, Form::Fourth)).unwrap();
    let h4 = *sonine_host(&p, Level::Linear).hcs().unwrap();
    let SonineImpurityState::Hcs(want) =
        sonine_impurity_with_table(&p, &h4, &impurity_table4(&p), Level::Linear)
    else {
        panic!("no level-1 impurity");
    };
    assert!((got.tau_tr - want.tau_tr).abs() < 1e-10 * want.tau_tr);
    assert!((got.tau_rot - want.tau_rot).abs() < 1e-10 * want.tau_rot);
    for (x, y) in got.cumulants.iter().zip(want.cumulants.to_array()) {
        assert!(
            (x - y).abs() < 1e-10,
            "{:?} vs {:?}",
            got.cumulants,
            want.cumulants
        );
    }
}

/// An impurity identical to the host has the host's temperatures and cumulants.
#[test]
fn identical_impurity_is_the_host() {
    let p = problem(0.9, -0.5, 0.4);
    for form in [Form::SixthIsotropic, Form::Sixth] {
        let host = sixth_host(&p, form).unwrap();
        let imp = sixth_impurity_with_table(&p, &host, &impurity_table(&p, form)).unwrap();
        assert!(
            (imp.tau_tr - 1.0).abs() < 1e-11 && (imp.tau_rot - 1.0).abs() < 1e-11,
            "{imp:?}"
        );
        for (x, y) in imp.cumulants.iter().zip(&host.cumulants) {
            assert!(
                (x - y).abs() < 1e-10,
                "{:?} vs {:?}",
                imp.cumulants,
                host.cumulants
            );
        }
    }
}
