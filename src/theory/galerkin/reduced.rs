//! The impurity on a well-conditioned (orthogonalised) trial span (derivations/galerkin.md
//! §25): the trials' expectation matrix `G[psi][A] = E_A[psi]` (eq. 24.9, rows at unit max
//! norm) has a cluster of near-null combinations of trials that no test sees; its SVD
//! `G = U S V^T` keeps the right singular vectors `V_r` with `s_k > eps s_max` (eq. 25.1), and
//! the null-vector problem of eq. 5.2 (normalisation `sum c = 1`) is solved in the reduced
//! coordinates `c = V_r y`: square, with the tests reduced the same way (`U_r^T W A V_r`,
//! r x r, eq. 25.2), or in the least-squares sense over all the tests (`A V_r`, eq. 25.3).
//! The operator, the row weighting and the two null vectors are those of [`super::lsq`].
//! Library only: no CLI, the default theory unchanged. Measured a negative result (§25.7): the
//! heavy impurity's answer moves with the cut, and the cut costs the exact limits.

use super::basis::Basis;
use super::lsq::{
    expectation_matrix, null_vectors_of, operator_row, weighted_rows, LsqSolution, Rows,
};
use nalgebra::DMatrix;

/// The cut of eq. 25.1, fixed before any measurement: `sqrt(machine epsilon)` = 2^-26. Below
/// it the tests' Gram matrix of the trials, `G^T G`, is singular to its own rounding
/// (`eps_mach s_max^2`): such combinations are not determined by any test.
pub const EPS_RULE: f64 = 1.490_116_119_384_765_6e-8;

/// The SVD of the trials' expectation matrix over a set of tests (eq. 25.1).
#[derive(Debug, Clone)]
pub struct TrialSpan {
    /// The tests of G (indices into `basis.tests`).
    pub tests: Vec<usize>,
    /// Their row divisors (the largest |E_A[psi]| of each row).
    pub scale: Vec<f64>,
    /// Singular values over the largest, descending.
    pub sigma: Vec<f64>,
    /// Left singular vectors (tests x min(tests, N)), columns in the order of `sigma`.
    u: DMatrix<f64>,
    /// Right singular vectors (N x min(tests, N)), columns in the order of `sigma`.
    v: DMatrix<f64>,
}

impl TrialSpan {
    /// G over `tests` and its SVD; `None` if the SVD does not converge.
    pub fn new(basis: &Basis, tests: &[usize]) -> Option<Self> {
        let (g, scale) = expectation_matrix(basis, tests);
        let svd = g.try_svd(true, true, f64::EPSILON, 0)?;
        let s = &svd.singular_values;
        let mut order: Vec<usize> = (0..s.len()).collect();
        order.sort_by(|&i, &j| s[j].total_cmp(&s[i]));
        let (u0, v_t) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
        let u = DMatrix::from_fn(u0.nrows(), order.len(), |i, k| u0[(i, order[k])]);
        let v = DMatrix::from_fn(v_t.ncols(), order.len(), |a, k| v_t[(order[k], a)]);
        let smax = s[order[0]];
        Some(TrialSpan {
            tests: tests.to_vec(),
            scale,
            sigma: order.iter().map(|&i| s[i] / smax).collect(),
            u,
            v,
        })
    }

    /// The kept dimension r at the cut `eps` (eq. 25.1).
    pub fn kept(&self, eps: f64) -> usize {
        self.sigma.iter().filter(|&&s| s > eps).count()
    }

    /// `V_r` (N x r).
    pub fn v_r(&self, r: usize) -> DMatrix<f64> {
        self.v.columns(0, r).into_owned()
    }

    /// `U_r` (tests x r).
    pub fn u_r(&self, r: usize) -> DMatrix<f64> {
        self.u.columns(0, r).into_owned()
    }
}

/// The impurity's operator of eq. 5.2 over `basis.tests`: `l` N x tests (row-major, eq. 5.1),
/// `d` tests x N (eq. 3.2), at the host's `zeta` ([`super::lsq::operator_and_drift`]).
#[derive(Debug, Clone, Copy)]
pub struct Operator<'a> {
    /// `L[A][psi]`.
    pub l: &'a [f64],
    /// `D[psi][A]`.
    pub d: &'a [f64],
    /// The host's cooling rate.
    pub zeta: f64,
    /// The impurity's basis (its tests those of the rows of `l`, `d`).
    pub basis: &'a Basis,
}

impl Operator<'_> {
    fn row(&self, psi: usize) -> Vec<f64> {
        let (n, nt) = (self.basis.n(), self.basis.tests.len());
        operator_row(self.l, self.d, self.zeta, n, nt, psi)
    }
}

/// A reduced solve: the null vectors mapped back to the trials (`c = V_r y`, `sum c = 1`), the
/// reduced operator's two smallest singular values over its largest, its shape (rows x r).
pub type ReducedSolution = LsqSolution;

/// The null vectors in the reduced coordinates of `b` (rows x r) mapped back by `v_r`.
fn mapped(b: DMatrix<f64>, v_r: &DMatrix<f64>, basis: &Basis, rows: usize) -> Option<LsqSolution> {
    let nu = basis.moment_functional(0, 0);
    let nu_r: Vec<f64> = (0..v_r.ncols())
        .map(|k| (0..v_r.nrows()).map(|a| v_r[(a, k)] * nu[a]).sum())
        .collect();
    let m = b.nrows().max(b.ncols());
    let b = if m > b.nrows() {
        b.resize_vertically(m, 0.0)
    } else {
        b
    };
    let sol = null_vectors_of(b, &nu_r, rows)?;
    let back = |y: &[f64]| -> Vec<f64> {
        (0..v_r.nrows())
            .map(|a| (0..v_r.ncols()).map(|k| v_r[(a, k)] * y[k]).sum())
            .collect()
    };
    Some(LsqSolution {
        svd: back(&sol.svd),
        constrained: back(&sol.constrained),
        ..sol
    })
}

/// Eq. 25.2: the square reduced problem `U_r^T W A_T V_r` (r x r), `A_T` the rows of
/// `(L^T + zeta D)` over the span's tests (the row psi = 1, 0 = 0, included: it adds
/// nothing), `W` G's row divisors (so each reduced test is the same combination of tests in G
/// and in A), `r` at the cut `eps`.
pub fn reduced_square(op: &Operator, span: &TrialSpan, eps: f64) -> Option<ReducedSolution> {
    let n = op.basis.n();
    let r = span.kept(eps);
    let mut a = DMatrix::<f64>::zeros(span.tests.len(), n);
    for (i, &psi) in span.tests.iter().enumerate() {
        for (c, x) in op.row(psi).iter().enumerate() {
            a[(i, c)] = x / span.scale[i];
        }
    }
    let v_r = span.v_r(r);
    let b = span.u_r(r).transpose() * a * &v_r;
    mapped(b, &v_r, op.basis, r)
}

/// Eq. 25.3: the least-squares reduced problem `W_A A_rows V_r` (rows x r) over the tests
/// `rows` (psi = 1 left out, as eq. 24.2), each row at unit max or 2-norm (`weighting`, eq.
/// 24.2), `r` at the cut `eps` of `span`.
pub fn reduced_lsq(
    op: &Operator,
    span: &TrialSpan,
    eps: f64,
    rows: &[usize],
    weighting: Rows,
) -> Option<ReducedSolution> {
    let n = op.basis.n();
    let r = span.kept(eps);
    let a = weighted_rows(rows, rows.len(), n, weighting, |psi| op.row(psi));
    let v_r = span.v_r(r);
    mapped(a * &v_r, &v_r, op.basis, rows.len())
}
