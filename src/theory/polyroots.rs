//! All roots (complex included) of a low-degree real polynomial, robustly
//! (derivations/impurity-hcs.md §4).
//!
//! 1. **Fast path** (degree 4): `roots::find_roots_quartic` for the real roots, synthetic division
//!    for the rest; accepted only if every root passes the backward-error check
//!    `|p(z)| <= tol * sum_k |a_k| |z|^k` and the Vieta relations (sum and product of the roots)
//!    hold (eq. 4.1). `roots` 0.0.8 returns real roots only and silently loses or invents roots for
//!    tiny leading coefficients, roots spanning many decades and near double roots; those cases
//!    fail the check and fall through.
//! 2. **Fallback**: eigenvalues of the Parlett-Reinsch-balanced companion matrix by a real Schur
//!    decomposition with an iteration limit (`Schur::try_new`); the 2x2 blocks are solved here
//!    (nalgebra's `complex_eigenvalues` can return NaN for 2x2 blocks with real eigenvalues). When
//!    the leading coefficient is tiny the reversed polynomial is used (roots 1/z) (eq. 4.2).
//! 3. **Polish**: Newton steps on the original polynomial, kept only when they reduce |p(z)|.

use super::poly::{Poly, CAP};
use arrayvec::ArrayVec;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

/// Which route produced the roots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootMethod {
    /// `roots::find_roots_quartic` + deflation, accepted by the residual check.
    FastQuartic,
    /// Direct formula for degree <= 2.
    Direct,
    /// Balanced companion matrix (real Schur).
    Companion,
    /// Balanced companion matrix of the reversed polynomial (tiny leading coefficient).
    CompanionReversed,
}

/// At most `CAP - 1` roots, stored inline (no allocation on the per-point path).
pub type Roots = ArrayVec<Complex64, { CAP - 1 }>;

/// Roots of a polynomial.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyRoots {
    /// The roots (length = degree after removing exactly-zero leading coefficients).
    pub roots: Roots,
    /// Route used.
    pub method: RootMethod,
    /// Largest relative backward error `|p(z)| / sum |a_k||z|^k` over the roots.
    pub backward_error: f64,
}

/// Backward-error tolerance of the fast path.
const FAST_TOL: f64 = 1e-11;

/// Relative backward error of `z` as a root of `p` (eq. 4.1).
pub fn backward_error(p: &Poly, z: Complex64) -> f64 {
    if z.im == 0.0 {
        let scale = p.eval_abs(z.re.abs());
        return if scale == 0.0 {
            0.0
        } else {
            p.eval(z.re).abs() / scale
        };
    }
    let scale = p.eval_abs(modulus(z));
    if scale == 0.0 {
        0.0
    } else {
        modulus(p.eval_c(z)) / scale
    }
}

/// The largest of `errors`, NaN if any is NaN (`f64::max` would drop a NaN and report a
/// failed root as a perfect one); 0 for none.
pub fn worst_error(errors: impl IntoIterator<Item = f64>) -> f64 {
    errors.into_iter().fold(0.0, |worst, e| {
        if worst.is_nan() || e.is_nan() {
            f64::NAN
        } else {
            worst.max(e)
        }
    })
}

/// `|z|` as `sqrt(re^2 + im^2)`, falling back to `hypot` only when the squares would over- or
/// underflow (libm's hypot costs several times more on the per-point path).
#[inline]
pub fn modulus(z: Complex64) -> f64 {
    let n2 = z.norm_sqr();
    if n2.is_normal() && n2 < 1e300 {
        n2.sqrt()
    } else {
        z.norm()
    }
}

/// Newton polish of `z` on `p` (complex), at most `iters` steps, each kept only if it helps.
pub fn polish(p: &Poly, dp: &Poly, mut z: Complex64, iters: usize) -> Complex64 {
    if z.im == 0.0 {
        // real root: real arithmetic
        let mut x = z.re;
        let mut r = p.eval(x).abs();
        for _ in 0..iters {
            let d = dp.eval(x);
            if r == 0.0 || d == 0.0 {
                break;
            }
            let xn = x - p.eval(x) / d;
            let rn = p.eval(xn).abs();
            if rn.is_finite() && rn < r {
                (x, r) = (xn, rn);
            } else {
                break;
            }
        }
        return Complex64::new(x, 0.0);
    }
    let mut r = p.eval_c(z).norm_sqr();
    for _ in 0..iters {
        let d = dp.eval_c(z);
        if r == 0.0 || d.norm_sqr() == 0.0 {
            break;
        }
        let zn = z - p.eval_c(z) / d;
        let rn = p.eval_c(zn).norm_sqr();
        if rn.is_finite() && rn < r {
            z = zn;
            r = rn;
        } else {
            break;
        }
    }
    z
}

/// All roots of `p` (degree <= 4 = `CAP - 1`). Exactly-zero leading coefficients lower the degree; the zero
/// polynomial and constants have no roots.
pub fn all_roots(p: &Poly) -> PolyRoots {
    let deg = p.degree().unwrap_or(0);
    if deg == 0 {
        return PolyRoots {
            roots: Roots::new(),
            method: RootMethod::Direct,
            backward_error: 0.0,
        };
    }
    let dp = p.derivative();
    let mut out = if deg <= 2 {
        PolyRoots {
            roots: direct(p, deg),
            method: RootMethod::Direct,
            backward_error: 0.0,
        }
    } else if deg == 4 {
        fast_quartic(p).unwrap_or_else(|| companion_roots(p, deg))
    } else {
        companion_roots(p, deg)
    };
    if out.method == RootMethod::FastQuartic && out.backward_error <= 4.0 * f64::EPSILON {
        // every root already checked at rounding level by the gate (eq. 4.1): nothing to polish
        return out;
    }
    let mut worst = 0.0;
    for z in out.roots.iter_mut() {
        let mut be = backward_error(p, *z);
        if be > 4.0 * f64::EPSILON {
            *z = polish(p, &dp, *z, 3);
            be = backward_error(p, *z);
        }
        worst = worst_error([worst, be]);
    }
    out.backward_error = worst;
    out
}

/// Real-coefficient quadratic/linear roots without cancellation.
fn direct(p: &Poly, deg: usize) -> Roots {
    let mut out = Roots::new();
    if deg == 1 {
        out.push(Complex64::new(-p.coeff(0) / p.coeff(1), 0.0));
    } else {
        out.extend(quadratic(p.coeff(2), p.coeff(1), p.coeff(0)));
    }
    out
}

/// Roots of `a x^2 + b x + c` (a != 0), stable in both the real and complex cases.
#[inline(always)]
pub fn quadratic(a: f64, b: f64, c: f64) -> [Complex64; 2] {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        if q == 0.0 {
            return [Complex64::new(0.0, 0.0); 2];
        }
        [Complex64::new(q / a, 0.0), Complex64::new(c / q, 0.0)]
    } else {
        let re = -b / (2.0 * a);
        let im = (-disc).sqrt() / (2.0 * a).abs();
        [Complex64::new(re, im), Complex64::new(re, -im)]
    }
}

/// Fast path for degree 4 (eq. 4.1); `None` when the result fails the checks.
fn fast_quartic(p: &Poly) -> Option<PolyRoots> {
    let (a4, a3, a2, a1, a0) = (p.coeff(4), p.coeff(3), p.coeff(2), p.coeff(1), p.coeff(0));
    let mut zs = Roots::new();
    match roots::find_roots_quartic(a4, a3, a2, a1, a0) {
        roots::Roots::Four(r) => zs.extend(r.map(|x| Complex64::new(x, 0.0))),
        roots::Roots::Two([r1, r2]) => {
            zs.extend([r1, r2].map(|x| Complex64::new(x, 0.0)));
            // deflate: p / (x - r1)(x - r2) = a4 x^2 + b x + c
            let (s, q) = (r1 + r2, r1 * r2);
            let b = a3 + a4 * s;
            let c = a2 + b * s - a4 * q;
            zs.extend(quadratic(a4, b, c));
        }
        _ => return None,
    };
    if !zs.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        return None;
    }
    let worst = worst_error(zs.iter().map(|&z| backward_error(p, z)));
    // a NaN error fails too
    if worst.is_nan() || worst > FAST_TOL {
        return None;
    }
    // Vieta: sum = -a3/a4, product = a0/a4 (relative to the scales of the terms)
    let sum: Complex64 = zs.iter().sum();
    let abs_sum: f64 = zs.iter().map(|&z| modulus(z)).sum();
    if modulus(sum + a3 / a4) > 1e-9 * abs_sum.max(1e-300) {
        return None;
    }
    let prod: Complex64 = zs.iter().product();
    let abs_prod: f64 = zs.iter().map(|&z| modulus(z)).product();
    if modulus(prod - a0 / a4) > 1e-9 * abs_prod.max(1e-300) {
        return None;
    }
    Some(PolyRoots {
        roots: zs,
        method: RootMethod::FastQuartic,
        backward_error: worst,
    })
}

/// Fallback: balanced companion matrix, real Schur with an iteration limit (eq. 4.2).
fn companion_roots(p: &Poly, deg: usize) -> PolyRoots {
    let c: Vec<f64> = (0..=deg).map(|k| p.coeff(k)).collect();
    let max = c.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    // exact zero roots
    let zeros = c.iter().take_while(|&&a| a == 0.0).count();
    let c = &c[zeros..];
    let n = c.len() - 1;
    let reversed = n > 0 && c[n].abs() < 1e-6 * max && c[0].abs() > c[n].abs();
    let coeffs: Vec<f64> = if reversed {
        c.iter().rev().copied().collect()
    } else {
        c.to_vec()
    };
    let mut roots: Roots = (0..zeros).map(|_| Complex64::new(0.0, 0.0)).collect();
    if n > 0 {
        let lead = coeffs[n];
        let mut m = DMatrix::<f64>::zeros(n, n);
        for k in 0..n {
            m[(0, k)] = -coeffs[n - 1 - k] / lead;
        }
        for k in 1..n {
            m[(k, k - 1)] = 1.0;
        }
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
        let eig = schur_eigenvalues(m).unwrap_or_else(|| durand_kerner(&coeffs));
        for z in eig {
            roots.push(if reversed {
                Complex64::new(1.0, 0.0) / z
            } else {
                z
            });
        }
    }
    PolyRoots {
        roots,
        method: if reversed {
            RootMethod::CompanionReversed
        } else {
            RootMethod::Companion
        },
        backward_error: 0.0,
    }
}

/// Eigenvalues from the real Schur form, solving 2x2 blocks directly.
fn schur_eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex64>> {
    let n = m.nrows();
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 500)?;
    let (_, t) = schur.unpack();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            // eigenvalues of [[a, b], [c, d]]: x^2 - (a+d) x + (ad - bc)
            out.extend_from_slice(&quadratic(1.0, -(a + d), a * d - b * c));
            i += 2;
        } else {
            out.push(Complex64::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    if out.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Some(out)
    } else {
        None
    }
}

/// Last resort if the Schur iteration does not converge: Durand-Kerner simultaneous iteration.
fn durand_kerner(c: &[f64]) -> Vec<Complex64> {
    let n = c.len() - 1;
    let lead = c[n];
    let p = Poly::from_coeffs(&c.iter().map(|a| a / lead).collect::<Vec<_>>());
    let r = 1.0 + c[..n].iter().fold(0.0f64, |m, a| m.max((a / lead).abs()));
    let mut z: Vec<Complex64> = (0..n)
        .map(|k| Complex64::from_polar(r, 0.4 + 2.0 * std::f64::consts::PI * k as f64 / n as f64))
        .collect();
    for _ in 0..500 {
        let mut change = 0.0f64;
        for i in 0..n {
            let mut den = Complex64::new(1.0, 0.0);
            for j in 0..n {
                if i != j {
                    den *= z[i] - z[j];
                }
            }
            let dz = p.eval_c(z[i]) / den;
            z[i] -= dz;
            change = change.max(dz.norm() / z[i].norm().max(1e-300));
        }
        if change < 1e-15 {
            break;
        }
    }
    z
}

/// Force the companion route (for tests and comparisons).
pub fn companion_only(p: &Poly) -> PolyRoots {
    let deg = p.degree().unwrap_or(0);
    let mut out = companion_roots(p, deg);
    let dp = p.derivative();
    for z in out.roots.iter_mut() {
        *z = polish(p, &dp, *z, 3);
    }
    out.backward_error = worst_error(out.roots.iter().map(|&z| backward_error(p, z)));
    out
}

#[cfg(test)]
mod worst_error_tests {
    use super::*;

    /// A NaN backward error (a root that failed) is never reported as a perfect one.
    #[test]
    fn worst_error_propagates_nan_wherever_it_is() {
        assert_eq!(worst_error([]), 0.0);
        assert_eq!(worst_error([1e-16, 3e-12, 2e-14]), 3e-12);
        assert!(worst_error([f64::NAN, 1.0]).is_nan());
        assert!(worst_error([1.0, f64::NAN]).is_nan());
        assert!(worst_error([1.0, f64::NAN, 2.0]).is_nan());
        // and the root gate: a NaN root of a quartic fails the fast path's check
        let p = Poly::from_coeffs(&[1.0, 0.0, 0.0, 0.0, 1.0]);
        assert!(backward_error(&p, Complex64::new(f64::NAN, 0.0)).is_nan());
    }
}
