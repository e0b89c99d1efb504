//! The Galerkin host's Newton solve (src/theory/galerkin/host.rs, derivations/galerkin.md §4,
//! eqs. 17.2-17.3) at the default orientation level E = 1: an exact limit, the DSMC host, and
//! the stated failure where the residual's floor lies above the tolerance.

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::{galerkin_host, HostFailure, Resolution};

fn rung(spin_nodes: usize, laguerre: usize) -> Resolution {
    Resolution {
        spin_nodes,
        laguerre,
        decades: 3.0,
        orientation: 1,
    }
}

fn host(alpha: f64, beta: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, beta, alpha, beta, 0.4, 0.4, 1.0, 1.0).unwrap()
}

/// alpha 1, beta +1 (elastic, perfectly rough) conserves energy: zeta = 0 and the Gaussian at
/// equipartition (theta = 1) is the HCS, which the E = 1 basis holds exactly (eq. 2.6), so
/// Newton's fixed point is theta = 1, zeta = 0 to the solve's tolerance (residual 1e-12; 1e-9
/// leaves three decades for the conditioning). A 2 % error in theta is 2 x 10^7 tolerances
/// (checked by hand: theta x 1.02 in solve_host fails it).
#[test]
fn elastic_rough_host_is_at_equipartition() {
    let p = host(1.0, 1.0);
    let h = galerkin_host(&p, rung(16, 4)).unwrap().unwrap();
    assert!((h.theta - 1.0).abs() < 1e-9, "theta {}", h.theta);
    assert!(h.zeta.abs() < 1e-9, "zeta {}", h.zeta);
}

/// The default fine rung (20, 5, 1) against the host's DSMC at alpha 0.9, beta -0.5: theta
/// 0.3246 +- 0.0004 (galerkin.md §11, 20000 hosts until stationary). Tolerance 0.6 %: the
/// theory's measured distance at E = 1 (+0.22 % at (12, 3, 1), §11; the rungs (16, 4, 1) to
/// (24, 5, 1) within 3e-4 of each other, §14.3) plus three DSMC standard errors (0.37 %). A
/// 2 % error fails it (checked by hand: theta x 1.02 in solve_host), and so does E = 0's
/// (12, 3) host at alpha 0.7 (+1.6 %, §11) were it used at this tolerance.
#[test]
fn default_fine_rung_host_matches_dsmc_at_alpha_0_9() {
    let p = host(0.9, -0.5);
    let h = galerkin_host(&p, rung(20, 5)).unwrap().unwrap();
    let dsmc = 0.3246;
    assert!(
        (h.theta / dsmc - 1.0).abs() < 6e-3,
        "theta {} against DSMC {dsmc}",
        h.theta
    );
}

/// alpha 0.7 at (24, 5, 1): the residual wanders at its floating-point floor (2e-12 to 2e-11,
/// above the tolerance 1e-12) once Newton has converged quadratically; the solve ends at the
/// third stall (eq. 17.3) as NoConvergence stating that residual, not after 60 iterations.
/// ~3-5 CPU-s (the (24, 5, 1) tensor and a dozen Newton steps): ignored by default.
#[test]
#[ignore = "a (24, 5, 1) host: ~3-5 CPU-s"]
fn stalled_host_fails_stating_its_floor_residual() {
    let p = host(0.7, -0.5);
    match galerkin_host(&p, rung(24, 5)).unwrap() {
        Err(HostFailure::NoConvergence { residual }) => {
            assert!(residual > 1e-12 && residual < 1e-10, "{residual}")
        }
        other => panic!("{other:?}"),
    }
}
