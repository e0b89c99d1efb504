//! The cost levers of galerkin.md §13 that are not the operator itself: the drift matrix from
//! the unit basis of a resolution (eq. 13.7) and the references started at the coarser rung's
//! ratios (eq. 13.8). (The operator's rank-one form, eqs. 13.1-13.6, is checked against the
//! merged general form element by element in `correlated.rs`'s unit test.)

use roughgas::model::{ImpurityProblem, Species};
use roughgas::theory::galerkin::impurity::{drift_of, galerkin_impurity_from};
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, resolutions, Basis, HostLadder, Resolution,
};

/// eq. 13.7: `D = T_ref^(ex+ec) (R_ref/R_1)^(ey+ec) D_1` reproduces the drift matrix formed
/// directly, for an unequal species, references far from 1 (and grids placed differently by
/// eq. 14.1) and orientation levels (every
/// kind of test: 1, x, y, x y, exponentials, chi^2). Tolerance: each entry is a difference of
/// up to three expectations of size `max |row|` (eq. 8.5), each good to ~1e-15 relative; 1e-12
/// of the row's largest entry leaves a 10^3 margin, and a 2 % error in a scale factor is
/// 2·10^10 tolerances.
#[test]
fn drift_from_the_unit_basis_equals_the_direct_one() {
    let species = Species {
        mass: 3.375,
        sigma: 1.5,
        kappa: 0.4,
    };
    // R_ref/T_ref of 132, 0.37, 6.4 and 40: the spin grid reaches 2, 1, 1 and 1.6 decades below
    // R_ref (eq. 14.1), so the unit basis must take the same placement
    for (orientation, t_ref, r_ref) in [
        (1, 1.37, 181.0),
        (1, 0.3, 0.11),
        (0, 2.2, 14.1),
        (1, 0.5, 20.0),
        (0, 0.5, 20.0),
    ] {
        let res = Resolution {
            spin_nodes: 10,
            laguerre: 3,
            decades: 3.0,
            orientation,
        };
        let basis = Basis::new(res, &species, t_ref, r_ref).unwrap();
        let (direct, unit) = (basis.drift_matrix(), drift_of(&basis));
        let n = basis.n();
        for (psi, (a, b)) in direct.chunks(n).zip(unit.chunks(n)).enumerate() {
            let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in a.iter().zip(b) {
                assert!(
                    (x - y).abs() <= 1e-12 * scale,
                    "E {orientation}, test {psi}: {x} {y}"
                );
            }
        }
    }
}

fn scene(alpha: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s).unwrap()
}

/// eq. 13.8: a rung's answer is a fixed point of the reference iteration (eq. 5.4), so started
/// at its own ratios the iteration takes one pass and returns the same numbers bit for bit;
/// and the certified point of the default ladder at E = 1 (each rung started at the previous
/// rung's ratios) equals each rung solved on its own from the Maxwellian theory's references,
/// near the runaway (alpha 0.9, S 1.4) and at alpha 0.7, S 1.25 (issue 19's scenes).
#[test]
fn warm_started_rungs_reach_the_same_fixed_point() {
    let ladder = resolutions(None, None, None, Some(1)).unwrap();
    for (alpha, s) in [(0.9, 1.4), (0.7, 1.25)] {
        let p = scene(alpha, s);
        let hosts = HostLadder::solve(&p, &ladder).unwrap();
        let rungs = hosts.impurity_rungs(&p).unwrap();
        for (res, rung) in ladder.iter().zip(&rungs) {
            let host = galerkin_host(&p, *res).unwrap().unwrap();
            let alone = galerkin_impurity(&p, &host, *res).unwrap().unwrap();
            assert_eq!(
                (rung.tau_tr, rung.tau_rot),
                (Some(alone.tau_tr), Some(alone.tau_rot)),
                "alpha {alpha} S {s} {res:?}"
            );
            let again =
                galerkin_impurity_from(&p, &host, *res, Some((alone.tau_tr, alone.tau_rot)))
                    .unwrap()
                    .unwrap();
            assert_eq!(again.passes, 1, "alpha {alpha} S {s} {res:?}");
            assert_eq!((again.tau_tr, again.tau_rot), (alone.tau_tr, alone.tau_rot));
        }
    }
}
