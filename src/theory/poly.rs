//! A small univariate polynomial algebra over f64 (fixed capacity, `Copy`, no allocation), and
//! polynomials that are affine in a second unknown, `L(x) + R(x) y`
//! (derivations/impurity-hcs.md §2). Used to *derive* the host quadratic and the impurity
//! quartic from the production-rate forms instead of hand-expanded coefficient formulas.

use num_complex::Complex64;
use std::ops::{Add, Mul, Neg, Sub};

/// Maximum number of coefficients (degree <= 4): the impurity quartic (eq. 2.6) is the highest
/// degree any derivation here produces. Fixed-length loops over `CAP` coefficients (no degree
/// scans) are what make the per-point cost small (issue: <= 1 us per HCS point).
pub const CAP: usize = 5;

/// `sum_k c[k] x^k`, lowest degree first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly {
    c: [f64; CAP],
}

impl Poly {
    /// The zero polynomial.
    pub const fn zero() -> Self {
        Poly { c: [0.0; CAP] }
    }
    /// A constant.
    pub fn constant(a: f64) -> Self {
        let mut p = Self::zero();
        p.c[0] = a;
        p
    }
    /// The variable x.
    pub fn x() -> Self {
        Self::from_coeffs(&[0.0, 1.0])
    }
    /// From coefficients, lowest degree first (at most [`CAP`]).
    #[inline(always)]
    pub fn from_coeffs(c: &[f64]) -> Self {
        assert!(c.len() <= CAP, "polynomial capacity exceeded");
        let mut p = Self::zero();
        p.c[..c.len()].copy_from_slice(c);
        p
    }
    /// Coefficient of x^k (0 beyond the capacity).
    #[inline]
    pub fn coeff(&self, k: usize) -> f64 {
        if k < CAP {
            self.c[k]
        } else {
            0.0
        }
    }
    /// All coefficients, lowest degree first.
    pub fn coeffs(&self) -> &[f64; CAP] {
        &self.c
    }
    /// Degree, ignoring exact zeros (`None` for the zero polynomial).
    pub fn degree(&self) -> Option<usize> {
        (0..CAP).rev().find(|&k| self.c[k] != 0.0)
    }
    /// Evaluate at real, finite x (Horner over all [`CAP`] coefficients: leading zeros add
    /// exact zeros, so no degree scan is needed).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
    }
    /// `(p(x), p'(x), sum_k |c_k| |x|^k)` in one Horner pass (finite x).
    #[inline(always)]
    pub fn eval_with_derivative(&self, x: f64) -> (f64, f64, f64) {
        let (mut p, mut d, mut a) = (0.0, 0.0, 0.0);
        let ax = x.abs();
        for &c in self.c.iter().rev() {
            d = d * x + p;
            p = p * x + c;
            a = a * ax + c.abs();
        }
        (p, d, a)
    }
    /// Evaluate at complex, finite z (Horner).
    #[inline]
    pub fn eval_c(&self, z: Complex64) -> Complex64 {
        let (mut re, mut im) = (0.0, 0.0);
        for &a in self.c.iter().rev() {
            (re, im) = (re * z.re - im * z.im + a, re * z.im + im * z.re);
        }
        Complex64::new(re, im)
    }
    /// `sum_k |c_k| |z|^k`: the scale of the terms, for backward-error checks.
    #[inline]
    pub fn eval_abs(&self, r: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &a| acc * r + a.abs())
    }
    /// Derivative.
    pub fn derivative(&self) -> Self {
        let mut p = Self::zero();
        for k in 1..CAP {
            p.c[k - 1] = self.c[k] * k as f64;
        }
        p
    }
    /// Substitute `x -> q(x)` (composition p(q(x))).
    pub fn compose(&self, q: &Poly) -> Self {
        self.c
            .iter()
            .rev()
            .fold(Poly::zero(), |acc, &a| acc * *q + Poly::constant(a))
    }
}

impl Add for Poly {
    type Output = Poly;
    fn add(mut self, o: Poly) -> Poly {
        for k in 0..CAP {
            self.c[k] += o.c[k];
        }
        self
    }
}
impl Sub for Poly {
    type Output = Poly;
    fn sub(mut self, o: Poly) -> Poly {
        for k in 0..CAP {
            self.c[k] -= o.c[k];
        }
        self
    }
}
impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self * -1.0
    }
}
impl Mul<f64> for Poly {
    type Output = Poly;
    fn mul(mut self, a: f64) -> Poly {
        for k in 0..CAP {
            self.c[k] *= a;
        }
        self
    }
}
impl Mul for Poly {
    type Output = Poly;
    /// Full product into `2 CAP - 1` slots (branch-free), then a check that nothing beyond the
    /// capacity is non-zero.
    #[inline]
    fn mul(self, o: Poly) -> Poly {
        let mut full = [0.0; 2 * CAP - 1];
        for i in 0..CAP {
            for j in 0..CAP {
                full[i + j] += self.c[i] * o.c[j];
            }
        }
        // (NaN only arises as 0 * inf, which already poisons the kept coefficients)
        assert!(
            full[CAP..].iter().all(|&a| a == 0.0 || a.is_nan()),
            "polynomial capacity exceeded in product"
        );
        let mut p = Poly::zero();
        p.c.copy_from_slice(&full[..CAP]);
        p
    }
}

/// `L(x) + R(x) y`: a polynomial in x that is affine in a second unknown y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffinePoly {
    /// Part free of y.
    pub l: Poly,
    /// Coefficient of y.
    pub r: Poly,
}

impl AffinePoly {
    /// `p(x)` with no y.
    pub fn from_poly(p: Poly) -> Self {
        AffinePoly {
            l: p,
            r: Poly::zero(),
        }
    }
    /// `p(x) y`.
    pub fn times_y(p: Poly) -> Self {
        AffinePoly {
            l: Poly::zero(),
            r: p,
        }
    }
    /// The zero form.
    pub fn zero() -> Self {
        Self::from_poly(Poly::zero())
    }
    /// Multiply by a polynomial in x.
    pub fn mul_poly(self, p: Poly) -> Self {
        AffinePoly {
            l: self.l * p,
            r: self.r * p,
        }
    }
    /// Evaluate at (x, y).
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.l.eval(x) + self.r.eval(x) * y
    }
    /// Eliminate y between two affine equations `L1 + R1 y = 0`, `L2 + R2 y = 0`:
    /// the resultant `L1 R2 - L2 R1` (derivations/impurity-hcs.md eq. 2.6).
    pub fn eliminate(&self, other: &AffinePoly) -> Poly {
        self.l * other.r - other.l * self.r
    }
}

impl Add for AffinePoly {
    type Output = AffinePoly;
    fn add(self, o: AffinePoly) -> AffinePoly {
        AffinePoly {
            l: self.l + o.l,
            r: self.r + o.r,
        }
    }
}
impl Sub for AffinePoly {
    type Output = AffinePoly;
    fn sub(self, o: AffinePoly) -> AffinePoly {
        AffinePoly {
            l: self.l - o.l,
            r: self.r - o.r,
        }
    }
}
impl Mul<f64> for AffinePoly {
    type Output = AffinePoly;
    fn mul(self, a: f64) -> AffinePoly {
        AffinePoly {
            l: self.l * a,
            r: self.r * a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_and_composition_agree_with_evaluation() {
        let p = Poly::from_coeffs(&[1.0, -2.0, 0.5]);
        let q = Poly::from_coeffs(&[-1.0, 0.0, 3.0]);
        for &x in &[-1.3, 0.0, 0.7, 2.9] {
            assert!(((p * q).eval(x) - p.eval(x) * q.eval(x)).abs() < 1e-12);
            assert!((p.compose(&q).eval(x) - p.eval(q.eval(x))).abs() < 1e-12);
            assert!(((p + q).eval(x) - (p.eval(x) + q.eval(x))).abs() < 1e-12);
        }
        assert_eq!((p * q).degree(), Some(4));
        assert_eq!(p.derivative().coeffs()[..2], [-2.0, 1.0]);
        for &x in &[-1.3, 0.0, 0.7, 2.9] {
            let (v, d, a) = (p * q).eval_with_derivative(x);
            assert!((v - (p * q).eval(x)).abs() < 1e-12);
            assert!((d - (p * q).derivative().eval(x)).abs() < 1e-12);
            assert!((a - (p * q).eval_abs(x.abs())).abs() < 1e-12);
        }
    }

    #[test]
    fn elimination_vanishes_on_common_solution() {
        // L1 + R1 y = 0 and L2 + R2 y = 0 share (x, y) = (2, 3).
        let e1 = AffinePoly {
            l: Poly::from_coeffs(&[0.0, -3.0]),
            r: Poly::from_coeffs(&[0.0, 1.0]),
        }; // -3x + x y
        let e2 = AffinePoly {
            l: Poly::from_coeffs(&[-6.0]),
            r: Poly::from_coeffs(&[1.0, 0.5]),
        }; // -6 + (1 + x/2) y
        assert!(e1.eval(2.0, 3.0).abs() < 1e-14 && e2.eval(2.0, 3.0).abs() < 1e-14);
        assert!(e1.eliminate(&e2).eval(2.0).abs() < 1e-12);
    }
}
