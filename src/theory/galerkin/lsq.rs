//! An over-determined (least-squares) Petrov-Galerkin impurity (derivations/galerkin.md §24):
//! the impurity's operator `(L^T + zeta D)` of eq. 5.2 over MORE tests than trials (the
//! tests of the basis plus extra families at shifted decay rates, eq. 24.1), rows
//! equilibrated (unit max norm or unit 2-norm, eq. 24.2), and the null vector taken in the
//! least-squares sense from nalgebra's SVD: the right singular vector of the smallest singular
//! value normalised by `sum c = 1`, or the constrained least-squares solution
//! `min |A c|, nu . c = 1` (eq. 24.3). Library only: no CLI, the default theory unchanged.

use super::basis::{Basis, Resolution, TestFn, TRANSLATION_RATIO};
use super::correlated::CorrelatedElements;
use super::host::{cumulants, moments, GalerkinHost};
use crate::collision::PairRule;
use crate::error::Result;
use crate::model::{ImpurityProblem, Species};

/// An extra family of tests (eq. 24.1): K (P + 1) tests each, at the grid's decay rates
/// (`Quartic`) or at the shifted ones `a'_p = 1/(T_p sqrt(r))`, `b'_k = 1/(R_k 10^(step/2))`
/// (r = 1.5 the translational ratio, step = D/(K - 1) the rotational grid's step in decades),
/// half way between the grid's rates in logarithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// `exp(-a' x - b' y)`.
    ShiftedIsotropic,
    /// `chi^2 exp(-a' x - b' y)` (as eq. 8.2 at the shifted rates; §9's second chi^2 set).
    ShiftedChi2,
    /// The quartic cosh test of eq. 18.1 at the shifted rates.
    ShiftedQuartic,
    /// The quartic cosh test of eq. 18.1 at the grid's rates (E = 2's level-2 tests; extra
    /// only for a basis of E = 1).
    Quartic,
}

impl Family {
    /// A short name for tables.
    pub fn label(self) -> &'static str {
        match self {
            Family::ShiftedIsotropic => "iso'",
            Family::ShiftedChi2 => "chi2'",
            Family::ShiftedQuartic => "q'",
            Family::Quartic => "q",
        }
    }
}

/// The row weighting of the over-determined operator (eq. 24.2): each row of `(L^T + zeta D)`
/// divided by its largest |entry| or by its 2-norm. The choice changes a least-squares answer
/// (not an exact null vector).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rows {
    /// Unit max-norm rows.
    MaxNorm,
    /// Unit 2-norm rows.
    TwoNorm,
}

/// A basis with extra tests (eq. 24.1): `basis.tests` is the basis's own N tests followed by
/// each family's K (P + 1); `ranges[f]` are the test indices of `families[f]`.
#[derive(Debug, Clone)]
pub struct ExtendedBasis {
    /// The basis, its tests extended.
    pub basis: Basis,
    /// The extra families, in order.
    pub families: Vec<Family>,
    /// Their test index ranges.
    pub ranges: Vec<std::ops::Range<usize>>,
}

impl ExtendedBasis {
    /// [`Basis::new`] at `(t_ref, r_ref)` with the tests of `families` appended.
    pub fn new(
        res: Resolution,
        species: &Species,
        t_ref: f64,
        r_ref: f64,
        families: &[Family],
    ) -> Result<Self> {
        let mut basis = Basis::new(res, species, t_ref, r_ref)?;
        let step = res.decades / (res.spin_nodes - 1) as f64;
        let shift_t = TRANSLATION_RATIO.sqrt();
        let shift_r = 10f64.powf(step / 2.0);
        let mut ranges = Vec::new();
        for &f in families {
            let start = basis.tests.len();
            let (rots, temps) = (basis.rots.clone(), basis.temps.clone());
            for r in &rots {
                for t in &temps {
                    let (a, b, ec) = match f {
                        Family::ShiftedIsotropic => (1.0 / (t * shift_t), 1.0 / (r * shift_r), 0),
                        Family::ShiftedChi2 => (1.0 / (t * shift_t), 1.0 / (r * shift_r), 1),
                        Family::ShiftedQuartic => (1.0 / (t * shift_t), 1.0 / (r * shift_r), 2),
                        Family::Quartic => (1.0 / t, 1.0 / r, 2),
                    };
                    basis.tests.push(TestFn {
                        ex: 0,
                        ey: 0,
                        ec,
                        a,
                        b,
                        lambda: if ec == 2 { (a * b).sqrt() } else { 0.0 },
                    });
                }
            }
            ranges.push(start..basis.tests.len());
        }
        Ok(ExtendedBasis {
            basis,
            families: families.to_vec(),
            ranges,
        })
    }

    /// The selected test rows (eq. 24.2): the basis's own tests but psi = 1 (row 0, which is
    /// 0 = 0: number is conserved and has no drift), then those of the families in `use_`.
    pub fn rows(&self, use_: &[Family]) -> Vec<usize> {
        let mut rows: Vec<usize> = (1..self.basis.n()).collect();
        for (f, r) in self.families.iter().zip(&self.ranges) {
            if use_.contains(f) {
                rows.extend(r.clone());
            }
        }
        rows
    }
}

/// The impurity's operator `L[A][psi]` (eq. 5.1) over every test of `ext` (N x tests, row-major)
/// by the correlated marginals element by element (eq. 12.7), and the drift `D[psi][A]`
/// (eq. 3.2, tests x N).
pub fn operator_and_drift(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    ext: &ExtendedBasis,
) -> (Vec<f64>, Vec<f64>) {
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let el = CorrelatedElements::new(&ext.basis, &rule, sigma12, 1.0)
        .expect("the rule keeps the blocks of eq. 12.2");
    let l = el.contract_by_elements(&ext.basis, &host.basis, &host.a);
    (l, ext.basis.drift_matrix())
}

/// A least-squares null vector (eq. 24.3).
#[derive(Debug, Clone)]
pub struct LsqSolution {
    /// The right singular vector of the smallest singular value, normalised to `sum c = 1`.
    pub svd: Vec<f64>,
    /// The constrained least-squares solution `min |A c|` with `sum c = 1`.
    pub constrained: Vec<f64>,
    /// The two smallest singular values over the largest, ascending.
    pub sigma: [f64; 2],
    /// Rows x columns of the operator solved (the rows selected, before any padding).
    pub shape: (usize, usize),
}

/// The rows `row(psi)` of the tests `rows`, each scaled to unit max or 2-norm (eq. 24.2; a zero
/// row stays zero), in an `m x n` matrix (`m >= rows.len()`, zero rows past them).
pub fn weighted_rows(
    rows: &[usize],
    m: usize,
    n: usize,
    weighting: Rows,
    row: impl Fn(usize) -> Vec<f64>,
) -> nalgebra::DMatrix<f64> {
    let mut a = nalgebra::DMatrix::<f64>::zeros(m, n);
    for (i, &psi) in rows.iter().enumerate() {
        let r = row(psi);
        let scale = match weighting {
            Rows::MaxNorm => r.iter().fold(0.0f64, |s, x| s.max(x.abs())),
            Rows::TwoNorm => r.iter().map(|x| x * x).sum::<f64>().sqrt(),
        };
        if scale > 0.0 {
            for (c, x) in r.iter().enumerate() {
                a[(i, c)] = x / scale;
            }
        }
    }
    a
}

/// The least-squares null vector (eqs. 24.2-24.3) of `(L^T + zeta D)` over the tests `rows`,
/// each row weighted by `weighting`. `None` if the SVD does not converge or the normalisation
/// vanishes.
pub fn lsq_null_vector(
    l: &[f64],
    d: &[f64],
    zeta: f64,
    basis: &Basis,
    rows: &[usize],
    weighting: Rows,
) -> Option<LsqSolution> {
    let n = basis.n();
    let nt = basis.tests.len();
    // at least n rows: a square-plus-one-dependent system is padded by zero rows, so that the
    // SVD gives all n right singular vectors
    let m = rows.len().max(n);
    let a = weighted_rows(rows, m, n, weighting, |psi| {
        operator_row(l, d, zeta, n, nt, psi)
    });
    null_vectors_of(a, &basis.moment_functional(0, 0), rows.len())
}

/// The row `psi` of `(L^T + zeta D)` (eq. 5.2): `l` is N x tests (row-major, eq. 5.1), `d`
/// tests x N (eq. 3.2).
pub fn operator_row(l: &[f64], d: &[f64], zeta: f64, n: usize, nt: usize, psi: usize) -> Vec<f64> {
    (0..n)
        .map(|c| l[c * nt + psi] + zeta * d[psi * n + c])
        .collect()
}

/// Both null vectors of eq. 24.3 of a weighted operator `a` (at least as many rows as
/// columns, `rows` of them selected, the rest zero padding) normalised by the functional
/// `nu` (`nu . c = 1`): the right singular vector of the smallest singular value, and the
/// constrained least-squares solution. `None` if the SVD does not converge or the
/// normalisation vanishes.
pub fn null_vectors_of(a: nalgebra::DMatrix<f64>, nu: &[f64], rows: usize) -> Option<LsqSolution> {
    let n = a.ncols();
    let svd = a.try_svd(false, true, f64::EPSILON, 0)?;
    let v_t = svd.v_t.as_ref()?;
    let s = &svd.singular_values;
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&i, &j| s[i].total_cmp(&s[j]));
    let smax = s[order[s.len() - 1]];
    let dot = |i: usize| (0..n).map(|c| v_t[(i, c)] * nu[c]).sum::<f64>();
    let i0 = order[0];
    let norm0 = dot(i0);
    if norm0 == 0.0 || !norm0.is_finite() {
        return None;
    }
    let svd_c: Vec<f64> = (0..n).map(|c| v_t[(i0, c)] / norm0).collect();
    // constrained: A^T A c = mu nu, c = V S^-2 V^T nu / (nu^T V S^-2 V^T nu); a singular value
    // below the rounding of the largest is taken at that floor
    let floor = smax * f64::EPSILON * n as f64;
    let mut c = vec![0.0; n];
    for &i in &order {
        let w = dot(i) / s[i].max(floor).powi(2);
        for (k, x) in c.iter_mut().enumerate() {
            *x += w * v_t[(i, k)];
        }
    }
    let total: f64 = c.iter().zip(nu).map(|(x, y)| x * y).sum();
    if total == 0.0 || !total.is_finite() {
        return None;
    }
    c.iter_mut().for_each(|x| *x /= total);
    Some(LsqSolution {
        svd: svd_c,
        constrained: c,
        sigma: [s[order[0]] / smax, s[order[1]] / smax],
        shape: (rows, n),
    })
}

/// The trials' expectations of the tests `tests`, `G[psi][A] = E_A[psi]` (eq. 24.9), each row
/// divided by its largest |entry| (a zero row stays zero); returns G and the row divisors.
pub fn expectation_matrix(basis: &Basis, tests: &[usize]) -> (nalgebra::DMatrix<f64>, Vec<f64>) {
    let n = basis.n();
    let mut g = nalgebra::DMatrix::<f64>::zeros(tests.len(), n);
    let mut scale = vec![1.0; tests.len()];
    for (i, &psi) in tests.iter().enumerate() {
        let row: Vec<f64> = (0..n)
            .map(|a| basis.test_expectation(a, &basis.tests[psi]))
            .collect();
        let m = row.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        if m > 0.0 {
            scale[i] = m;
        }
        for (a, x) in row.iter().enumerate() {
            g[(i, a)] = x / scale[i];
        }
    }
    (g, scale)
}

/// What a solution says of the impurity (eqs. 5.3, 2.7, 2.8, observables.md eq. 1.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// T1tr/T2tr.
    pub tau_tr: f64,
    /// T1rot/T2rot.
    pub tau_rot: f64,
    /// The impurity's a11.
    pub a11: f64,
    /// The impurity's orientation cumulant b.
    pub b: f64,
    /// The widest rotational node's share of <y> (eq. 2.7).
    pub edge: f64,
}

/// [`Summary`] of coefficients `c` on `basis` over `host`.
pub fn summary(basis: &Basis, host: &GalerkinHost, c: &[f64]) -> Summary {
    let mo = moments(basis, c);
    Summary {
        tau_tr: 2.0 / 3.0 * mo[0],
        tau_rot: 2.0 / 3.0 * mo[1] / host.theta,
        a11: cumulants(&mo)[2],
        b: basis.orientation_cumulant(c),
        edge: basis.edge_share(c),
    }
}

/// The least-squares answer with the balances kept exact (eq. 24.4): the normalisation
/// `sum c = 1` and the rows psi = x and psi = y of eq. 5.2 (the translational and rotational
/// energy balances, which fix tau_tr and tau_rot in the square theory) as equality constraints,
/// every other selected row (weighted by `weighting`) in the least-squares sense. Null-space
/// method: `c = c_p + Z y`, `Z` an orthonormal basis of the constraints' null space (the last
/// N - 3 columns of the Householder QR of `[C^T | 1]`), `y` from nalgebra's SVD solve with the
/// numerical-rank cut `max(rows, N) eps sigma_max` (no tuned regularisation). Returns the
/// coefficients and the two smallest singular values over the largest of the reduced
/// operator.
pub fn lsq_balances_exact(
    l: &[f64],
    d: &[f64],
    zeta: f64,
    basis: &Basis,
    rows: &[usize],
    weighting: Rows,
) -> Option<(Vec<f64>, [f64; 2])> {
    use nalgebra::{DMatrix, DVector};
    let n = basis.n();
    let nt = basis.tests.len();
    let row = |psi: usize| operator_row(l, d, zeta, n, nt, psi);
    // psi = x is test (k 0, p 1), psi = y is test (k 1, p 0) (eq. 2.4)
    let (ix, iy) = (basis.idx(0, 1), basis.idx(1, 0));
    let nu = basis.moment_functional(0, 0);
    let (rx, ry) = (row(ix), row(iy));
    let c_mat = DMatrix::from_fn(3, n, |i, j| [nu[j], rx[j], ry[j]][i]);
    let e = DVector::from_column_slice(&[1.0, 0.0, 0.0]);
    // the minimum-norm particular solution
    let cp = c_mat.clone().svd(true, true).solve(&e, 0.0).ok()?;
    // the constraints' null space
    let mut aug = DMatrix::<f64>::zeros(n, n + 3);
    for j in 0..n {
        for i in 0..3 {
            aug[(j, i)] = c_mat[(i, j)];
        }
        aug[(j, 3 + j)] = 1.0;
    }
    let q = aug.qr().q();
    let z = q.columns(3, n - 3).into_owned();
    let rest: Vec<usize> = rows
        .iter()
        .copied()
        .filter(|&r| r != ix && r != iy)
        .collect();
    let m = rest.len();
    let a = weighted_rows(&rest, m, n, weighting, row);
    let b = &a * &z;
    let rhs = -(&a * &cp);
    let svd = b.svd(true, true);
    let s = &svd.singular_values;
    let mut sorted: Vec<f64> = s.iter().copied().collect();
    sorted.sort_by(f64::total_cmp);
    let smax = *sorted.last()?;
    let cut = smax * f64::EPSILON * m.max(n) as f64;
    let y = svd.solve(&rhs, cut).ok()?;
    let c = cp + z * y;
    let c: Vec<f64> = c.iter().copied().collect();
    c.iter()
        .all(|x| x.is_finite())
        .then_some((c, [sorted[0] / smax, sorted[1] / smax]))
}
