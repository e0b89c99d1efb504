//! The over-determined (least-squares) impurity of derivations/galerkin.md §24: the operator
//! of eq. 5.2 over more tests than trials (eq. 24.1), rows equilibrated (eq. 24.2), the null
//! vector by nalgebra's SVD or by constrained least squares (eq. 24.3). Checks: without extra
//! tests it is the square LU answer where that is well conditioned; alpha = 1, beta = +1 with
//! an unequal impurity is exact (energy equipartition, every test satisfied); an impurity
//! identical to an E = 2 host, how close to tau = 1.

mod common;

use common::galerkin_mc::{res, scene};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::impurity::null_vector_with;
use roughgas::theory::galerkin::lsq::{
    lsq_null_vector, summary, ExtendedBasis, Family, Rows, Summary,
};
use roughgas::theory::galerkin::{galerkin_host, Basis, GalerkinHost, Resolution};

const ALL: [Family; 3] = [
    Family::ShiftedChi2,
    Family::ShiftedQuartic,
    Family::ShiftedIsotropic,
];

/// The impurity with the families `ALL` appended ([`common::galerkin::extended_setup`]).
fn setup(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    r: Resolution,
    taus: (f64, f64),
) -> (ExtendedBasis, Vec<f64>, Vec<f64>) {
    common::galerkin::extended_setup(p, host, r, taus, &ALL)
}

/// Both least-squares answers (SVD, constrained) at both row weightings over `fams`.
fn answers(
    ext: &ExtendedBasis,
    host: &GalerkinHost,
    l: &[f64],
    d: &[f64],
    fams: &[Family],
) -> Vec<(String, Summary, [f64; 2])> {
    let rows = ext.rows(fams);
    let mut out = Vec::new();
    for w in [Rows::MaxNorm, Rows::TwoNorm] {
        let s = lsq_null_vector(l, d, host.zeta, &ext.basis, &rows, w).expect("an SVD");
        out.push((
            format!("{w:?} svd"),
            summary(&ext.basis, host, &s.svd),
            s.sigma,
        ));
        out.push((
            format!("{w:?} cls"),
            summary(&ext.basis, host, &s.constrained),
            s.sigma,
        ));
    }
    out
}

/// Without extra tests the operator over the basis's own tests but psi = 1 is (N - 1) x N, its
/// null vector exact (to rounding), so the least-squares answer is eq. 5.2's LU answer for any
/// row weighting: at alpha 0.9 S 1.5 (8, 2, 2), where E = 2's impurity is well conditioned
/// (galerkin.md §18.6: sane there), over the (8, 2, 1) host, both agree to 1e-8 in tau_tr,
/// tau_rot and 1e-6 in b (measured: galerkin.md §24.6). A 2 % error in either is 10^6 tolerances.
#[test]
fn without_extra_tests_it_is_the_square_lu_answer() {
    let p = scene(0.9, -0.5, 1.5);
    let host = galerkin_host(&p, res(8, 2, 1)).unwrap().unwrap();
    let (ext, l, d) = setup(&p, &host, res(8, 2, 2), (1.37, 560.0));
    let n = ext.basis.n();
    let nt = ext.basis.tests.len();
    assert_eq!(nt, 2 * n, "three extra families of N/3 tests each");
    let sq = Basis::new(
        res(8, 2, 2),
        &p.impurity,
        ext.basis.temps[ext.basis.centre.0],
        ext.basis.rots[ext.basis.centre.1],
    )
    .unwrap();
    let l_sq: Vec<f64> = (0..n)
        .flat_map(|c| l[c * nt..c * nt + n].to_vec())
        .collect();
    let lu = summary(
        &sq,
        &host,
        &null_vector_with(&l_sq, &d[..n * n], &host, &sq).unwrap(),
    );
    eprintln!("LU {lu:?}");
    assert!(lu.tau_tr > 1.3 && lu.tau_tr < 1.45, "{lu:?}");
    for (w, s, sigma) in answers(&ext, &host, &l, &d, &[]) {
        eprintln!("{w} {s:?} sigma {sigma:?}");
        assert!((s.tau_tr / lu.tau_tr - 1.0).abs() < 1e-8, "{w} {s:?}");
        assert!((s.tau_rot / lu.tau_rot - 1.0).abs() < 1e-8, "{w} {s:?}");
        assert!((s.b - lu.b).abs() < 1e-6, "{w} {s:?}");
        // an exact null vector: the smallest singular value at rounding, the next far above
        assert!(sigma[0] < 1e-12 && sigma[1] > 1e3 * sigma[0], "{sigma:?}");
    }
}

/// alpha = 1, beta = +1: energy is conserved in every collision and the Maxwellian at equal
/// temperatures, uncorrelated, is an exact stationary state for any masses and sizes (zeta =
/// 0, every test's production vanishes by detailed balance, the extra tests' too): an unequal
/// impurity (m1/m2 8, S 2) at E = 2 over the (4, 2, 1) host with all extra families has tau =
/// 1 and b = 0 to 1e-9 for every weighting and solver (measured: galerkin.md §24.6). A 2 %
/// error is 10^7 tolerances.
#[test]
fn elastic_perfectly_rough_limit_is_exact_over_the_extra_tests() {
    let p = scene(1.0, 1.0, 2.0);
    let host = galerkin_host(&p, res(4, 2, 1)).unwrap().unwrap();
    assert!(host.zeta.abs() < 1e-9 && (host.theta - 1.0).abs() < 1e-9);
    let (ext, l, d) = setup(&p, &host, res(4, 2, 2), (1.0, 1.0));
    for (w, s, sigma) in answers(&ext, &host, &l, &d, &ALL) {
        eprintln!("{w} {s:?} sigma {sigma:?}");
        assert!((s.tau_tr - 1.0).abs() < 1e-9, "{w} {s:?}");
        assert!((s.tau_rot - 1.0).abs() < 1e-9, "{w} {s:?}");
        assert!(s.b.abs() < 1e-9, "{w} {s:?}");
        assert!(sigma[0] < 1e-12, "{sigma:?}");
    }
}

/// An impurity identical to the host (alpha 0.8, beta -0.2, on the host's grids) over the E = 2
/// host at (8, 2, 2). Without extra tests the host's coefficients solve the impurity's E = 2
/// rows to the host's Newton residual, and the least-squares null vector (row-equilibrated SVD)
/// is tau = 1 to 1e-9 (measured <= 6e-14 for both weightings and both solvers; the unequilibrated
/// LU of eq. 5.2 gets only 6.5e-4 at (4, 2, 2), galerkin.md §18.5). With the extra families the
/// host's coefficients do not satisfy the extra rows (the host was solved without them), and the
/// least-squares answer is not the host's: measured |tau_rot - 1| 2e-3 to 0.11 over the
/// weightings and solvers with all three families (galerkin.md §24.6), asserted > 1e-3 (the
/// over-determined problem misses the exact limit, the §24 verdict) and < 0.5. A 2 % error
/// in the square answer is 10^7 tolerances.
#[test]
fn identical_impurity_over_an_e2_host() {
    let p = scene(0.8, -0.2, 1.0);
    let host = galerkin_host(&p, res(8, 2, 2)).unwrap().unwrap();
    let (ext, l, d) = setup(&p, &host, res(8, 2, 2), (1.0, 1.0));
    assert_eq!(ext.basis.temps, host.basis.temps);
    assert_eq!(ext.basis.rots, host.basis.rots);
    let bh = host.basis.orientation_cumulant(&host.a);
    assert!(bh < -0.02, "the host is anti-aligned: {bh}");
    for (w, s, sigma) in answers(&ext, &host, &l, &d, &[]) {
        eprintln!("square {w}: {s:?}, sigma {sigma:?}");
        assert!((s.tau_tr - 1.0).abs() < 1e-9, "{w} {s:?}");
        assert!((s.tau_rot - 1.0).abs() < 1e-9, "{w} {s:?}");
        assert!((s.b - bh).abs() < 1e-9, "{w} {s:?} {bh}");
    }
    for (w, s, sigma) in answers(&ext, &host, &l, &d, &ALL) {
        eprintln!("all extras {w}: {s:?}, sigma {sigma:?}");
        let dev = (s.tau_rot - 1.0).abs();
        assert!(dev > 1e-3 && dev < 0.5, "{w} {s:?}");
    }
}
