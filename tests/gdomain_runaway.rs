//! The Galerkin theory at the heavy, runaway end of fig2 (derivations/galerkin.md §14): the
//! spin grid reaches down to the impurity's own translational temperature (eq. 14.1), so the
//! answer converges with resolution there, and the default certificate at E = 1, (20, 5, 1)
//! against (16, 4, 1) (§14.3), certifies it without certifying a rung farther than its
//! tolerance from a finer one.
//!
//! One host ladder (alpha 0.9, beta -0.5, kappa 2/5) serves every impurity of a test, solved
//! once; impurities m1/m2 = S^3.

mod common;
use common::galerkin::distance;

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::{
    certify, resolutions, Basis, Certificate, HostLadder, Resolution,
};

fn scene(alpha: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
}

fn res(spin_nodes: usize, laguerre: usize) -> Resolution {
    Resolution {
        spin_nodes,
        laguerre,
        decades: 3.0,
        orientation: 1,
    }
}

/// The rule of eq. 14.1 on the grid itself: a species with `R_ref <= 10 T_ref` keeps the grid
/// of eq. 2.1 (one decade below `R_ref`); one spinning 50x faster than it translates gets a
/// grid reaching down to its translational temperature (within one grid step); at 1000x the
/// depth is capped at D - 1 decades, keeping one decade above `R_ref` for the tail.
#[test]
fn spin_grid_reaches_down_to_the_translational_temperature() {
    let s = scene(0.9, 2.0).impurity;
    let r = res(16, 4);
    let step = 10f64.powf(r.decades / 15.0);
    let bottom_top = |t: f64, rr: f64| {
        let b = Basis::new(r, &s, t, rr).unwrap();
        (b.rots[0], *b.rots.last().unwrap(), b.rots[b.centre.1])
    };
    let (lo, hi, c) = bottom_top(2.0, 20.0);
    assert_eq!(c, 20.0);
    assert!((lo / 2.0 - 1.0).abs() < 0.3 && (hi / 2e3 - 1.0).abs() < 0.3);
    let (lo, _, c) = bottom_top(2.0, 100.0);
    assert_eq!(c, 100.0);
    assert!(
        lo <= 2.0 * step && lo >= 2.0 / step,
        "bottom {lo} not at T_ref 2"
    );
    let (lo, hi, _) = bottom_top(2.0, 2000.0);
    assert!((lo / 20.0 - 1.0).abs() < 0.3 && (hi / 2e4 - 1.0).abs() < 0.3);
}

/// At alpha 0.9, sigma1/sigma2 1.7 and 2.0 (past the runaway, T1rot/T1tr ~ 240-490) the
/// impurity's answer converges with resolution: the changes between the rungs (12, 3, 1),
/// (16, 4, 1), (20, 5, 1), (24, 5, 1) shrink (measured 2.9e-3, 6.7e-4, 1.8e-6 at S 1.7;
/// 5.2e-3, 3.5e-4, 4.2e-4 at S 2.0, the last step in K only, §14.2), and the default
/// certificate (20, 5, 1) against (16, 4, 1) converges, its answer within half the tolerance
/// of (24, 5, 1) (the change and the distance are both ~4e-4 there: a bound by the tolerance,
/// not by the change, is what the finer rungs can resolve). Before eq. 14.1 the first change
/// at S 2.0 was 1.2e-2 (one decade below R_ref). A 2 % error in the certified rung's tau_rot
/// makes its change ~2e-2 > the tolerance 5e-3 and fails the certificate (asserted below; and
/// by hand, x 1.02 on the (20, 5) rung's tau_rot in galerkin_impurity: fails).
#[test]
fn runaway_answer_converges_and_is_certified_honestly() {
    let [coarse, fine] = resolutions(None, None, None, Some(1)).unwrap();
    assert_eq!(
        (coarse, fine),
        (res(16, 4), res(20, 5)),
        "default ladder at E = 1"
    );
    let ladder = [res(12, 3), coarse, fine, res(24, 5)];
    let hosts = HostLadder::solve(&scene(0.9, 1.7), &ladder).unwrap();
    for s in [1.7, 2.0] {
        let rungs = hosts.impurity_rungs(&scene(0.9, s)).unwrap();
        let d: Vec<f64> = rungs.windows(2).map(|w| distance(&w[0], &w[1])).collect();
        // a convergence order: the step from (12, 3) to (16, 4) moves the answer at least 3x
        // more than the certified step and than the step beyond it
        assert!(
            d[0] > 3.0 * d[1] && d[0] > 3.0 * d[2],
            "S {s}: changes {d:?} do not shrink"
        );
        let change = match certify(&rungs[1..3], 5e-3) {
            Certificate::Converged { last_change, .. } => last_change,
            c => panic!("S {s}: not certified: {c:?}"),
        };
        // certified: within the tolerance of the finer rung (24, 5, 1), and by a margin (the
        // finer rungs themselves agree to ~6e-4: (24, 5, 1) and (20, 6, 1) at S 2.0, §14.3)
        let error = distance(&rungs[2], &rungs[3]);
        assert!(
            error < 5e-3 / 2.0 && change < 5e-3 / 2.0,
            "S {s}: change {change:.2e}, distance {error:.2e} to (24, 5, 1)"
        );
        // the certificate refuses an answer 2 % off
        let mut off = rungs[1..3].to_vec();
        off[1].tau_rot = off[1].tau_rot.map(|t| t * 1.02);
        assert!(matches!(
            certify(&off, 5e-3),
            Certificate::NotConverged { .. }
        ));
    }
}

/// sigma1/sigma2 2.5 at alpha 0.9, the one accuracy target missed before eq. 14.1 (tau_tr
/// +1.19 % at (12, 3, 1), not converged): at the default ladder the answer is certified and
/// within issue 19's targets of fig2a's DSMC, tau_tr 59.596 +- 0.096 (1 %) and tau_rot
/// 183608 +- 475 (2 %), each tolerance widened by two DSMC standard errors (measured +0.81 %
/// and +1.05 %, §14.3). A 2 % error in either quantity fails it.
#[test]
fn heaviest_fig2a_size_within_the_targets() {
    let [coarse, fine] = resolutions(None, None, None, Some(1)).unwrap();
    let hosts = HostLadder::solve(&scene(0.9, 2.5), &[coarse, fine]).unwrap();
    let rungs = hosts.impurity_rungs(&scene(0.9, 2.5)).unwrap();
    assert!(
        matches!(certify(&rungs, 5e-3), Certificate::Converged { .. }),
        "{rungs:?}"
    );
    let (tr, rot) = (rungs[1].tau_tr.unwrap(), rungs[1].tau_rot.unwrap());
    let (dsmc_tr, err_tr) = (59.596, 0.096);
    let (dsmc_rot, err_rot) = (183608.0, 475.0);
    assert!(
        (tr / dsmc_tr - 1.0).abs() < 0.01 + 2.0 * err_tr / dsmc_tr,
        "tau_tr {tr} vs DSMC {dsmc_tr}"
    );
    assert!(
        (rot / dsmc_rot - 1.0).abs() < 0.02 + 2.0 * err_rot / dsmc_rot,
        "tau_rot {rot} vs DSMC {dsmc_rot}"
    );
}

/// The evidence table of §14.3 (66 s in release at load 7): at every DSMC size of fig2a
/// (alpha 0.9) and fig2b (alpha 0.7) the default certificate at E = 1 converges and its answer
/// is within the tolerance of the finer rung (20, 6, 1) (measured: within 1e-3 everywhere).
#[test]
#[ignore]
fn every_fig2_size_is_certified_within_the_tolerance_of_a_finer_rung() {
    let [coarse, fine] = resolutions(None, None, None, Some(1)).unwrap();
    for alpha in [0.9, 0.7] {
        let hosts = HostLadder::solve(&scene(alpha, 1.0), &[coarse, fine, res(20, 6)]).unwrap();
        for s in [0.3, 0.5, 0.7, 1.25, 1.4, 1.5, 1.7, 2.0, 2.5] {
            let rungs = hosts.impurity_rungs(&scene(alpha, s)).unwrap();
            assert!(
                matches!(certify(&rungs[..2], 5e-3), Certificate::Converged { .. }),
                "alpha {alpha} S {s}: {rungs:?}"
            );
            let error = distance(&rungs[1], &rungs[2]);
            assert!(error < 5e-3, "alpha {alpha} S {s}: distance {error:.2e}");
        }
    }
}
