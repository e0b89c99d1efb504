//! The impurity on an orthogonalised trial span (derivations/galerkin.md §25): the trials'
//! expectation matrix G (eq. 24.9) by SVD, its right singular vectors above the cut eps of eq.
//! 25.1 kept, the null vector of eq. 5.2 solved in those coordinates, square with the tests
//! reduced the same way (eq. 25.2) or in the least-squares sense over the basis's tests (eq.
//! 25.3). Checks: with eps -> 0 it is the square SVD answer of eq. 24.3 where that is well
//! conditioned; alpha = 1, beta = +1 with an unequal impurity is exact; an impurity identical
//! to the host, how close to tau = 1 (hosts at E = 1 and E = 2).

mod common;

use common::galerkin_mc::{res, scene};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::lsq::{
    lsq_null_vector, operator_and_drift, summary, ExtendedBasis, Rows, Summary,
};
use roughgas::theory::galerkin::reduced::{
    reduced_lsq, reduced_square, Operator, TrialSpan, EPS_RULE,
};
use roughgas::theory::galerkin::{galerkin_host, GalerkinHost, Resolution};

/// The impurity with the basis's own tests only ([`common::galerkin::extended_setup`]).
fn setup(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    r: Resolution,
    taus: (f64, f64),
) -> (ExtendedBasis, Vec<f64>, Vec<f64>) {
    common::galerkin::extended_setup(p, host, r, taus, &[])
}

/// The reduced answers at the cut `eps`: (a) square, (b) least squares over the basis's tests
/// (unit max-norm rows), each by SVD and by constrained least squares; with the kept dimension
/// and the reduced operator's two smallest singular values over its largest.
fn reduced(
    ext: &ExtendedBasis,
    host: &GalerkinHost,
    l: &[f64],
    d: &[f64],
    eps: f64,
) -> Vec<(String, Summary, usize, [f64; 2])> {
    let n = ext.basis.n();
    let op = Operator {
        l,
        d,
        zeta: host.zeta,
        basis: &ext.basis,
    };
    let own: Vec<usize> = (0..n).collect();
    let span = TrialSpan::new(&ext.basis, &own).expect("an SVD of G");
    let r = span.kept(eps);
    let a = reduced_square(&op, &span, eps).expect("a reduced square solve");
    let b = reduced_lsq(&op, &span, eps, &ext.rows(&[]), Rows::MaxNorm).expect("a reduced lsq");
    let mut out = Vec::new();
    for (name, s) in [("(a)", &a), ("(b)", &b)] {
        for (solver, c) in [("svd", &s.svd), ("cls", &s.constrained)] {
            out.push((
                format!("{name} {solver}"),
                summary(&ext.basis, host, c),
                r,
                s.sigma,
            ));
        }
    }
    out
}

/// With eps -> 0 (every right singular vector of G kept, r = N) the reduced square problem is
/// an orthogonal transform of the row-weighted square one, and the least-squares one is the
/// square one itself: both reproduce the square E = 2 SVD answer of eq. 24.3 at alpha 0.9 S 1.5
/// (12, 3, 2) over the (12, 3, 1) host, where E = 2 is well conditioned (galerkin.md §24.7:
/// sigma_2 6e-9), to 1e-8 in tau_tr, tau_rot and 1e-6 in b (measured: galerkin.md §25.3). A 2 %
/// error in the reduced tau_tr is 10^6 tolerances (injected by hand: fails).
#[test]
fn without_a_cut_it_is_the_square_svd_answer() {
    let p = scene(0.9, -0.5, 1.5);
    let host = galerkin_host(&p, res(12, 3, 1)).unwrap().unwrap();
    let (ext, l, d) = setup(&p, &host, res(12, 3, 2), (1.37, 560.0));
    let sq = lsq_null_vector(&l, &d, host.zeta, &ext.basis, &ext.rows(&[]), Rows::MaxNorm)
        .expect("an SVD");
    let sq = summary(&ext.basis, &host, &sq.svd);
    eprintln!("square svd {sq:?}");
    assert!(sq.tau_tr > 1.3 && sq.tau_tr < 1.45, "{sq:?}");
    for (w, s, r, sigma) in reduced(&ext, &host, &l, &d, 0.0) {
        eprintln!("{w} r {r} {s:?} sigma {sigma:?}");
        assert_eq!(r, ext.basis.n());
        assert!((s.tau_tr / sq.tau_tr - 1.0).abs() < 1e-8, "{w} {s:?}");
        assert!((s.tau_rot / sq.tau_rot - 1.0).abs() < 1e-8, "{w} {s:?}");
        assert!((s.b - sq.b).abs() < 1e-6, "{w} {s:?}");
    }
}

/// alpha = 1, beta = +1: the uncorrelated Maxwellian at equal temperatures is an exact null
/// vector of every row (zeta = 0, detailed balance; galerkin.md §4, §24.6). An unequal impurity
/// (m1/m2 8, S 2) at E = 2 over the (12, 3, 1) host, the grid at the host's references (the
/// Maxwellian one trial): without a cut it is exact (measured <= 2e-12, bound 1e-9); at the
/// rule's cut (eq. 25.1; r = 139 of 144) the Maxwellian is not in the reduced span, and the
/// answers miss it by |tau_tr - 1| <= 5e-8, |tau_rot - 1| 6e-7 to 1.5e-6, |b| <= 3e-5
/// (measured: galerkin.md §25.3), asserted |tau - 1| < 1e-5 (a 2 % error fails it), |b| <
/// 1e-4, and the largest |tau_rot - 1| over the solvers > 1e-7 (the cut costs exactness).
#[test]
fn elastic_perfectly_rough_limit_on_the_reduced_span() {
    let p = scene(1.0, 1.0, 2.0);
    let host = galerkin_host(&p, res(12, 3, 1)).unwrap().unwrap();
    assert!(host.zeta.abs() < 1e-9 && (host.theta - 1.0).abs() < 1e-9);
    let (ext, l, d) = setup(&p, &host, res(12, 3, 2), (1.0, 1.0));
    for (eps, tol, tol_b) in [(0.0, 1e-9, 1e-9), (EPS_RULE, 1e-5, 1e-4)] {
        let mut worst: f64 = 0.0;
        for (w, s, r, sigma) in reduced(&ext, &host, &l, &d, eps) {
            eprintln!(
                "eps {eps:.1e} {w} r {r}: tau_tr-1 {:.2e} tau_rot-1 {:.2e} b {:.2e} edge {:.2e} sigma {:.2e} {:.2e}",
                s.tau_tr - 1.0,
                s.tau_rot - 1.0,
                s.b,
                s.edge,
                sigma[0],
                sigma[1]
            );
            assert!((s.tau_tr - 1.0).abs() < tol, "{w} {s:?}");
            assert!((s.tau_rot - 1.0).abs() < tol, "{w} {s:?}");
            assert!(s.b.abs() < tol_b, "{w} {s:?}");
            worst = worst.max((s.tau_rot - 1.0).abs());
        }
        if eps > 0.0 {
            assert!(
                worst > 1e-7,
                "the cut removed nothing the answer needs? {worst:e}"
            );
        }
    }
}

/// An impurity identical to the host (alpha 0.8, beta -0.2, on the host's grids): the exact
/// answer is tau_tr = tau_rot = 1 and the host's b (eq. 5.2). Hosts at (12, 3, 2) (impurity at
/// E = 2) and at (12, 3, 1) (impurity at E = 1). Without a cut the host's coefficients are the
/// answer to the host's Newton residual (measured <= 5e-13, bound 1e-9). At the rule's cut
/// (r = 139 of 144, 93 of 96) they are not in the reduced span: measured |tau_tr - 1| <= 4.2e-7,
/// |tau_rot - 1| up to 1.1e-5 (E = 2) and 3.5e-5 (E = 1), |b - b_host| up to 2.8e-5
/// (galerkin.md §25.3); asserted |tau_tr - 1| < 1e-5 and |tau_rot - 1| < 1e-3 (a 2 % error
/// fails both), and the largest |tau_rot - 1| over the solvers > 1e-6: the reduced impurity is
/// not exact to 1e-6 (one of §25's criteria, failed).
#[test]
fn identical_impurity_on_the_reduced_span() {
    let p = scene(0.8, -0.2, 1.0);
    for e in [2, 1] {
        let host = galerkin_host(&p, res(12, 3, e)).unwrap().unwrap();
        let (ext, l, d) = setup(&p, &host, res(12, 3, e), (1.0, 1.0));
        assert_eq!(ext.basis.temps, host.basis.temps);
        assert_eq!(ext.basis.rots, host.basis.rots);
        let bh = host.basis.orientation_cumulant(&host.a);
        assert!(bh < -0.02, "the host is anti-aligned: {bh}");
        for (eps, tol_tr, tol_rot) in [(0.0, 1e-9, 1e-9), (EPS_RULE, 1e-5, 1e-3)] {
            let mut worst: f64 = 0.0;
            for (w, s, r, sigma) in reduced(&ext, &host, &l, &d, eps) {
                eprintln!(
                    "E {e} eps {eps:.1e} {w} r {r}: tau_tr-1 {:.2e} tau_rot-1 {:.2e} b-bh {:.2e} edge {:.2e} sigma {:.2e} {:.2e}",
                    s.tau_tr - 1.0,
                    s.tau_rot - 1.0,
                    s.b - bh,
                    s.edge,
                    sigma[0],
                    sigma[1]
                );
                assert!((s.tau_tr - 1.0).abs() < tol_tr, "E {e} {w} {s:?}");
                assert!((s.tau_rot - 1.0).abs() < tol_rot, "E {e} {w} {s:?}");
                if eps == 0.0 {
                    assert!((s.b - bh).abs() < 1e-9, "E {e} {w} {s:?} {bh}");
                }
                worst = worst.max((s.tau_rot - 1.0).abs());
            }
            if eps > 0.0 {
                assert!(worst > 1e-6, "E {e}: exact to 1e-6 after all? {worst:e}");
            }
        }
    }
}

/// The honesty check of eq. 25.1 at (16, 4, 2), the grid of the default (16, 4, 1) impurity,
/// over the (16, 4, 1) host: the reduced square answer (eq. 25.2) at eps/10, eps, 10 eps. At
/// the heavy scene alpha 0.7 S 2.0 it moves with the cut (measured tau_tr 30.317, 31.395,
/// 30.503: 3.5 % apart; galerkin.md §25.4), asserted > 1 %; at the control alpha 0.9 S 1.5
/// it does not (1.36989, 1.36973, 1.36934: 0.04 %; least squares 0.003 %), asserted < 0.1 % (a
/// 2 % error injected into one of them fails it).
#[test]
fn the_heavy_answer_moves_with_the_cut_the_control_does_not() {
    let spread = |alpha: f64, s: f64| -> (f64, f64) {
        let p = scene(alpha, -0.5, s);
        let host = galerkin_host(&p, res(16, 4, 1)).unwrap().unwrap();
        let i1 = roughgas::theory::galerkin::galerkin_impurity(&p, &host, res(16, 4, 1))
            .unwrap()
            .unwrap();
        let (t, rr) = (
            i1.basis.temps[i1.basis.centre.0],
            i1.basis.rots[i1.basis.centre.1],
        );
        let ext = ExtendedBasis::new(res(16, 4, 2), &p.impurity, t, rr, &[]).unwrap();
        let (l, d) = operator_and_drift(&p, &host, &ext);
        let rel = |v: &[f64]| {
            let (lo, hi) = v
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            hi / lo - 1.0
        };
        let (mut sq, mut ls) = (Vec::new(), Vec::new());
        for eps in [EPS_RULE / 10.0, EPS_RULE, EPS_RULE * 10.0] {
            let out = reduced(&ext, &host, &l, &d, eps);
            sq.push(out[0].1.tau_tr);
            ls.push(out[3].1.tau_tr);
        }
        eprintln!("alpha {alpha} S {s}: (a) svd {sq:?}, (b) cls {ls:?}");
        (rel(&sq), rel(&ls))
    };
    let (heavy, _) = spread(0.7, 2.0);
    assert!(
        heavy > 0.01,
        "the heavy answer is determined after all? {heavy:e}"
    );
    let (ca, cb) = spread(0.9, 1.5);
    assert!(
        ca < 1e-3 && cb < 1e-3,
        "the control moves with the cut: {ca:e} {cb:e}"
    );
}

/// The same identical impurity (alpha 0.8, beta -0.2, host at (12, 3, 2)) in the least-squares
/// reduced solve over the basis's tests and the three extra families of eq. 24.1 ("(b+)" of
/// galerkin.md §25.4, the span from G over all 6K(P + 1) tests): the host was solved without
/// the extra rows, so its coefficients do not satisfy them (§24.6), and at the rule's cut the
/// answer misses tau = 1 by |tau_tr - 1| 3.6e-5, |tau_rot - 1| 7.5e-3 (measured: galerkin.md
/// §25.3), asserted 5e-3 < |tau_rot - 1| < 1e-2 (a 2 % error either way fails it).
#[test]
fn identical_impurity_with_the_extra_tests() {
    use roughgas::theory::galerkin::lsq::Family;
    let p = scene(0.8, -0.2, 1.0);
    let host = galerkin_host(&p, res(12, 3, 2)).unwrap().unwrap();
    let all = [
        Family::ShiftedChi2,
        Family::ShiftedQuartic,
        Family::ShiftedIsotropic,
    ];
    let (t, rr) = (
        host.basis.temps[host.basis.centre.0],
        host.basis.rots[host.basis.centre.1],
    );
    let ext = ExtendedBasis::new(res(12, 3, 2), &p.impurity, t, rr, &all).unwrap();
    let (l, d) = operator_and_drift(&p, &host, &ext);
    let op = Operator {
        l: &l,
        d: &d,
        zeta: host.zeta,
        basis: &ext.basis,
    };
    let tests: Vec<usize> = (0..ext.basis.tests.len()).collect();
    let span = TrialSpan::new(&ext.basis, &tests).unwrap();
    let b = reduced_lsq(&op, &span, EPS_RULE, &ext.rows(&all), Rows::MaxNorm).unwrap();
    let s = summary(&ext.basis, &host, &b.constrained);
    eprintln!(
        "(b+) r {}: tau_tr-1 {:.2e} tau_rot-1 {:.2e} b {:.3} edge {:.2e}",
        span.kept(EPS_RULE),
        s.tau_tr - 1.0,
        s.tau_rot - 1.0,
        s.b,
        s.edge
    );
    let dev = (s.tau_rot - 1.0).abs();
    assert!(dev > 5e-3 && dev < 1e-2, "{s:?}");
}
