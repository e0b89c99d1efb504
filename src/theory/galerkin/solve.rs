//! Dense linear algebra helpers of the Galerkin solvers: nalgebra's LU with partial
//! pivoting and its solve, written out operation for operation (derivations/galerkin.md §21)
//! so that it can be compiled for AVX where the processor has it. Every floating-point
//! operation is nalgebra 0.35's, in its order (the pivot by the first largest |x| of the
//! column, `l = a * (1/pivot)`, `a_kc = (-u_k) l + a_kc` column by column, the triangular
//! solves by the same column updates), each correctly rounded and none fused: the numbers are
//! nalgebra's `DMatrix::lu().solve()` to the bit (checked by `lu_equals_nalgebras_to_the_bit`).

/// Solve `J s = r` for row-major `J` (n x n); `None` if singular.
pub fn lu_solve(j: &[f64], n: usize, r: &[f64]) -> Option<Vec<f64>> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the processor has AVX (checked)
        return unsafe { lu_solve_avx(j, n, r) };
    }
    lu_solve_in(j, n, r)
}

/// [`lu_solve_in`] compiled for AVX: the same operations, four lanes a register.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn lu_solve_avx(j: &[f64], n: usize, r: &[f64]) -> Option<Vec<f64>> {
    lu_solve_in(j, n, r)
}

/// `y = (-u) x + y` elementwise (nalgebra's `axpy(-u, x, 1)`: `(a x) 1 + 1 y`, the factors 1
/// exact; `y + a x` is the same correctly rounded sum).
#[inline(always)]
fn axpy(u: f64, x: &[f64], y: &mut [f64]) {
    let a = -u;
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * *x;
    }
}

#[inline(always)]
fn lu_solve_in(j: &[f64], n: usize, r: &[f64]) -> Option<Vec<f64>> {
    if n == 0 {
        return Some(Vec::new());
    }
    // column-major, as `DMatrix::from_row_slice`
    let mut a = vec![0.0; n * n];
    for (row, jr) in j.chunks_exact(n).enumerate() {
        for (col, &x) in jr.iter().enumerate() {
            a[col * n + row] = x;
        }
    }
    let mut swaps: Vec<(usize, usize)> = Vec::new();
    for i in 0..n {
        // `icamax`: the first row of the largest |x| at or below the diagonal
        let col = &a[i * n..(i + 1) * n];
        let (mut the_max, mut the_i) = (col[i].abs(), 0);
        for (k, x) in col[i + 1..].iter().enumerate() {
            let v = x.abs();
            if v > the_max {
                the_max = v;
                the_i = k + 1;
            }
        }
        let piv = the_i + i;
        let diag = a[i * n + piv];
        if diag == 0.0 {
            continue;
        }
        if piv != i {
            swaps.push((i, piv));
            for c in 0..i {
                a.swap(c * n + i, c * n + piv);
            }
            a.swap(i * n + i, i * n + piv);
        }
        // `gauss_step(_swap)`: the multipliers, then the columns right of i
        let inv_diag = 1.0 / diag;
        for x in &mut a[i * n + i + 1..(i + 1) * n] {
            *x *= inv_diag;
        }
        for k in i + 1..n {
            if piv != i {
                a.swap(k * n + i, k * n + piv);
            }
            let (left, right) = a.split_at_mut(k * n);
            let u = right[i];
            axpy(u, &left[i * n + i + 1..(i + 1) * n], &mut right[i + 1..n]);
        }
    }
    let mut b = r.to_vec();
    for &(i, p) in &swaps {
        b.swap(i, p);
    }
    // unit lower triangle (`coeff = b_i / 1`, exact)
    for i in 0..n - 1 {
        let (head, tail) = b.split_at_mut(i + 1);
        axpy(head[i], &a[i * n + i + 1..(i + 1) * n], tail);
    }
    // upper triangle
    for i in (0..n).rev() {
        let diag = a[i * n + i];
        if diag == 0.0 {
            return None;
        }
        let coeff = b[i] / diag;
        b[i] = coeff;
        axpy(coeff, &a[i * n..i * n + i], &mut b[..i]);
    }
    b.iter().all(|x| x.is_finite()).then_some(b)
}

/// max |x|.
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// nalgebra's own LU solve, as `lu_solve` was before §21.
    fn by_nalgebra(j: &[f64], n: usize, r: &[f64]) -> Option<Vec<f64>> {
        let m = DMatrix::from_row_slice(n, n, j);
        let s = m.lu().solve(&DVector::from_column_slice(r))?;
        s.iter()
            .all(|x| x.is_finite())
            .then(|| s.iter().copied().collect())
    }

    /// The written-out LU (on this processor's path, AVX or not, and on the plain path)
    /// equals nalgebra's to the bit: random dense systems of sizes 1-97 with entries over
    /// nine decades and either sign (pivoting at almost every step), one with exact ties in
    /// |x| and a zero column (pivot order and the singular answer), and a Galerkin-like
    /// ill-conditioned system.
    #[test]
    fn lu_equals_nalgebras_to_the_bit() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(21);
        let mut cases: Vec<(Vec<f64>, usize)> = Vec::new();
        for n in [1, 2, 3, 5, 8, 17, 40, 64, 97] {
            let m: Vec<f64> = (0..n * n)
                .map(|_| {
                    let e: f64 = rng.random_range(-4.5..4.5);
                    let s = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    s * 10f64.powf(e)
                })
                .collect();
            cases.push((m, n));
        }
        // ties in |x| and a zero column: singular
        let mut tie = vec![1.0, -1.0, 2.0, -2.0, 1.0, 3.0, 2.0, 2.0, -2.0];
        cases.push((tie.clone(), 3));
        tie.iter_mut().skip(1).step_by(3).for_each(|x| *x = 0.0);
        cases.push((tie, 3));
        // Hilbert-like, ill-conditioned
        let n = 12;
        cases.push((
            (0..n * n)
                .map(|k| 1.0 / ((k / n + k % n) as f64 + 1.0))
                .collect(),
            n,
        ));
        for (m, n) in &cases {
            let r: Vec<f64> = (0..*n).map(|k| (k as f64 * 0.37).sin() + 0.1).collect();
            let want = by_nalgebra(m, *n, &r);
            let bits = |x: &Option<Vec<f64>>| {
                x.as_ref()
                    .map(|v| v.iter().map(|y| y.to_bits()).collect::<Vec<_>>())
            };
            assert_eq!(bits(&lu_solve(m, *n, &r)), bits(&want), "n {n}");
            assert_eq!(bits(&lu_solve_in(m, *n, &r)), bits(&want), "n {n}, plain");
        }
        // the singular case answers None on both
        assert!(by_nalgebra(&cases[10].0, 3, &[1.0, 2.0, 3.0]).is_none());
    }
}
