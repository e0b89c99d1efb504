//! The impurity's operator by the rank-one sums of §13 against the element-by-element
//! contraction of eq. 12.7 at the fine-rung basis the ladder reaches for a heavy impurity
//! (derivations/galerkin.md §19.9): there the answer is sensitive to rounding-level changes
//! of the operator's small elements, so agreement to a fraction of each row's largest element
//! is not enough; the two routes must give the same ratios.

mod common;

use common::galerkin_mc::*;
use roughgas::theory::galerkin::host::moments;
use roughgas::theory::galerkin::impurity::{galerkin_impurity_from, null_vector_of};
use roughgas::theory::galerkin::{galerkin_host, galerkin_impurity};

/// alpha 0.9, S 2.54 (mass S^3, equal density), the default ladder climbed as `hcs` climbs it
/// ((16, 4, 1), then (20, 5, 1) started at the coarse ratios, eq. 13.8). At the fine basis
/// the null vector of eq. 5.2 is formed from both contractions and its ratios compared:
/// within 3e-3 relative. Error estimate: one rounding on every element of the operator (or
/// the drift) moves tau by 2e-4 to 4e-3 at this basis (`galerkin_cost floor 20 5 1 0.9
/// 2.54`), and the rank-one sums with the closed form of eq. 12.5 agree with the element
/// contraction to 2.1e-4 (tau_tr) and 2.5e-4 (tau_rot); the power forms of eqs. 19.2-19.4
/// (gcost3, main 5e5ef4d) gave 1.0 % and 1.2 % here and fail. The rows themselves agree to
/// 1e-12 of their largest element in both (3e-14 measured), which is asserted too. A 2 %
/// error in either contraction's elements moves tau by far more than 3e-3.
#[test]
fn fine_rung_ratios_equal_the_element_contraction_for_a_heavy_impurity() {
    let p = scene(0.9, -0.5, 2.54024035731783);
    let coarse_host = galerkin_host(&p, res(16, 4, 1)).unwrap().unwrap();
    let coarse = galerkin_impurity(&p, &coarse_host, res(16, 4, 1))
        .unwrap()
        .unwrap();
    let host = galerkin_host(&p, res(20, 5, 1)).unwrap().unwrap();
    let start = Some((coarse.tau_tr, coarse.tau_rot));
    let imp = galerkin_impurity_from(&p, &host, res(20, 5, 1), start)
        .unwrap()
        .unwrap();
    let b = &imp.basis;
    let (fast, slow) = operator_both_ways(&p, &host, b, "alpha 0.9 S 2.54");
    let ratios = |l: &[f64]| {
        let m = moments(b, &null_vector_of(l, &host, b).unwrap());
        [2.0 / 3.0 * m[0], 2.0 / 3.0 * m[1] / host.theta]
    };
    let (tf, ts) = (ratios(&fast), ratios(&slow));
    for k in 0..2 {
        let rel = (tf[k] - ts[k]).abs() / ts[k];
        assert!(
            rel <= 3e-3,
            "ratio {k}: rank-one {} elements {} ({rel:.1e})",
            tf[k],
            ts[k]
        );
    }
}
