//! Dense linear algebra helpers of the Galerkin solvers (nalgebra's LU).

use nalgebra::{DMatrix, DVector};

/// Solve `J s = r` for row-major `J` (n x n); `None` if singular.
pub fn lu_solve(j: &[f64], n: usize, r: &[f64]) -> Option<Vec<f64>> {
    let m = DMatrix::from_row_slice(n, n, j);
    let s = m.lu().solve(&DVector::from_column_slice(r))?;
    s.iter()
        .all(|x| x.is_finite())
        .then(|| s.iter().copied().collect())
}

/// max |x|.
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}
