//! The default certificate at orientation level E = 1 (derivations/galerkin.md §12.10): the
//! ladder built by `resolutions(K, P, D, E)` compares (20, 5, 1) with (16, 4, 1) (§14.3; was
//! (16, 4, 1) with (12, 3, 1)), and its change must bound the distance of the certified answer
//! to a finer resolution, (20, 6, 1).

mod common;
use common::galerkin::distance;

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::{certify, ladder, resolutions, Certificate, Resolution};

fn scene(alpha: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
}

/// The ladder's defaults: E = 0 keeps (8, 2) -> (12, 3); E = 1 takes (16, 4) -> (20, 5), and
/// is the level of an unset E (galerkin.md §17); explicit K, P are honoured at either level.
#[test]
fn default_ladder_depends_on_the_orientation_level() {
    let kp = |r: &Resolution| (r.spin_nodes, r.laguerre, r.orientation);
    let [c, f] = resolutions(None, None, None, Some(0)).unwrap();
    assert_eq!((kp(&c), kp(&f)), ((8, 2, 0), (12, 3, 0)));
    let [c, f] = resolutions(None, None, None, None).unwrap();
    assert_eq!((kp(&c), kp(&f)), ((16, 4, 1), (20, 5, 1)));
    let [c, f] = resolutions(None, None, None, Some(1)).unwrap();
    assert_eq!((kp(&c), kp(&f)), ((16, 4, 1), (20, 5, 1)));
    let [c, f] = resolutions(Some(12), Some(3), None, Some(1)).unwrap();
    assert_eq!((kp(&c), kp(&f)), ((8, 2, 1), (12, 3, 1)));
}

/// At alpha 0.7, sigma1/sigma2 0.7 (fig2b) the default E = 1 certificate converges and its
/// change (1.5e-4 measured at (20, 5, 1) against (16, 4, 1), §14.3; 7.1e-4 at the former
/// (16, 4, 1) against (12, 3, 1), §12.10) bounds the distance of the certified answer to the
/// finer rung (20, 6, 1): the bound is asserted, not the numbers. A 2 % error in the certified rung's
/// answer would make the change ~2e-2 > the tolerance 5e-3 and fail the first assertion
/// (checked by hand: tau_rot of the fine rung x 1.02).
#[test]
fn default_oriented_certificate_bounds_the_distance_to_a_finer_rung() {
    let p = scene(0.7, 0.7);
    let [coarse, fine] = resolutions(None, None, None, Some(1)).unwrap();
    let finer = Resolution {
        laguerre: fine.laguerre + 1,
        ..fine
    };
    let rungs = ladder(&p, &[coarse, fine, finer], true).unwrap();
    let (certified, reference) = (rungs[..2].to_vec(), &rungs[2]);
    let change = match certify(&certified, 5e-3) {
        Certificate::Converged { last_change, .. } => last_change,
        c => panic!("not certified: {c:?}"),
    };
    let error = distance(&certified[1], reference);
    assert!(
        change >= error,
        "certificate change {change:.2e} < distance to (16, 5, 1) {error:.2e}"
    );
}
