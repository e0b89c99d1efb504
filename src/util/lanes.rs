//! Four `f64` lanes with every operation elementwise ([`L4`]) and their comparison masks
//! ([`M4`]): each lane performs exactly the IEEE operation the scalar code writes (+, -, *, /,
//! sqrt, each correctly rounded; no fused multiply-add, no re-association), so a kernel written
//! over `L4` gives each lane the scalar kernel's numbers to the bit, while the compiler may
//! issue the four lanes' operations as one vector instruction (in code compiled with AVX: one
//! `vdivpd ymm` for four divisions). derivations/impurity-hcs.md §8.27.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// `f64` or [`L4`]: the arithmetic a closed form needs, so one generic function is both the
/// scalar form and the four-lane form (the Galerkin normal block, derivations/galerkin.md §21;
/// the closed balance of impurity-hcs.md eq. 8.10 needs only the operators).
pub trait LaneArith:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
where
    f64: Mul<Self, Output = Self>,
{
    /// The correctly rounded square root of every lane.
    fn sqrt(self) -> Self;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
}

impl LaneArith for f64 {
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
}

impl LaneArith for L4 {
    #[inline(always)]
    fn sqrt(self) -> Self {
        L4::sqrt(self)
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        L4::splat(x)
    }
}

/// Four independent `f64` lanes (aligned as one 256-bit vector).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct L4(pub [f64; 4]);

/// A mask over four lanes (the result of an elementwise comparison): each lane all ones
/// (set) or zero, as a vector compare leaves it, so masks combine and select as vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M4(pub [u64; 4]);

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for L4 {
            type Output = L4;
            #[inline(always)]
            fn $f(self, o: L4) -> L4 {
                let (a, b) = (self.0, o.0);
                L4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
        impl $tr<f64> for L4 {
            type Output = L4;
            #[inline(always)]
            fn $f(self, o: f64) -> L4 {
                let a = self.0;
                L4([a[0] $op o, a[1] $op o, a[2] $op o, a[3] $op o])
            }
        }
        impl $tr<L4> for f64 {
            type Output = L4;
            #[inline(always)]
            fn $f(self, o: L4) -> L4 {
                let b = o.0;
                L4([self $op b[0], self $op b[1], self $op b[2], self $op b[3]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for L4 {
    type Output = L4;
    #[inline(always)]
    fn neg(self) -> L4 {
        let a = self.0;
        L4([-a[0], -a[1], -a[2], -a[3]])
    }
}

macro_rules! compare {
    ($f:ident, $op:tt) => {
        /// The elementwise comparison (IEEE: false where either side is NaN, except `ne`).
        #[inline(always)]
        pub fn $f(self, o: L4) -> M4 {
            let (a, b) = (self.0, o.0);
            M4([
                lane(a[0] $op b[0]),
                lane(a[1] $op b[1]),
                lane(a[2] $op b[2]),
                lane(a[3] $op b[3]),
            ])
        }
    };
}

/// A mask lane: all ones or zero.
#[inline(always)]
fn lane(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

impl L4 {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> L4 {
        L4([x; 4])
    }

    /// The correctly rounded square root of every lane.
    #[inline(always)]
    pub fn sqrt(self) -> L4 {
        let a = self.0;
        L4([a[0].sqrt(), a[1].sqrt(), a[2].sqrt(), a[3].sqrt()])
    }

    /// `|x|` of every lane.
    #[inline(always)]
    pub fn abs(self) -> L4 {
        let a = self.0;
        L4([a[0].abs(), a[1].abs(), a[2].abs(), a[3].abs()])
    }

    /// [`f64::max`] of every lane (a NaN side gives the other).
    #[inline(always)]
    pub fn max(self, o: L4) -> L4 {
        let (a, b) = (self.0, o.0);
        L4([
            a[0].max(b[0]),
            a[1].max(b[1]),
            a[2].max(b[2]),
            a[3].max(b[3]),
        ])
    }

    /// [`f64::signum`] of every lane.
    #[inline(always)]
    pub fn signum(self) -> L4 {
        let a = self.0;
        L4([a[0].signum(), a[1].signum(), a[2].signum(), a[3].signum()])
    }

    /// Which lanes are finite.
    #[inline(always)]
    pub fn is_finite(self) -> M4 {
        self.abs().lt(L4::splat(f64::INFINITY))
    }

    compare!(lt, <);
    compare!(le, <=);
    compare!(gt, >);
    compare!(ge, >=);
    compare!(eq, ==);
    compare!(ne, !=);
}

impl M4 {
    /// Every lane `b`.
    #[inline(always)]
    pub fn splat(b: bool) -> M4 {
        M4([lane(b); 4])
    }
    /// Whether lane `l` is set.
    #[inline(always)]
    pub fn get(self, l: usize) -> bool {
        self.0[l] != 0
    }
    /// Set or clear lane `l`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, b: bool) {
        self.0[l] = lane(b);
    }
    /// Whether every lane is set.
    #[inline(always)]
    pub fn all(self) -> bool {
        let m = self.0;
        m[0] & m[1] & m[2] & m[3] != 0
    }
    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        let m = self.0;
        m[0] | m[1] | m[2] | m[3] != 0
    }
    /// `a` where set, else `b`, lane by lane (a choice of bits: no arithmetic).
    #[inline(always)]
    pub fn select(self, a: L4, b: L4) -> L4 {
        let (m, a, b) = (self.0, a.0.map(f64::to_bits), b.0.map(f64::to_bits));
        L4([
            f64::from_bits((a[0] & m[0]) | (b[0] & !m[0])),
            f64::from_bits((a[1] & m[1]) | (b[1] & !m[1])),
            f64::from_bits((a[2] & m[2]) | (b[2] & !m[2])),
            f64::from_bits((a[3] & m[3]) | (b[3] & !m[3])),
        ])
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] & b[0], a[1] & b[1], a[2] & b[2], a[3] & b[3]])
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] | b[0], a[1] | b[1], a[2] | b[2], a[3] | b[3]])
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        let a = self.0;
        M4([!a[0], !a[1], !a[2], !a[3]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane is the scalar operation, bit for bit, on values that round (and on NaN,
    /// infinities, signed zeros for max, signum and the comparisons).
    #[test]
    fn lanes_are_the_scalar_operations() {
        let xs = [0.1, -3.7e-5, 1e300, f64::NAN];
        let ys = [0.3, 7.0, -1e-300, 2.0];
        let (a, b) = (L4(xs), L4(ys));
        let bits = |l: L4| l.0.map(f64::to_bits);
        for k in 0..4 {
            let (x, y) = (xs[k], ys[k]);
            assert_eq!(bits(a + b)[k], (x + y).to_bits());
            assert_eq!(bits(a - b)[k], (x - y).to_bits());
            assert_eq!(bits(a * b)[k], (x * y).to_bits());
            assert_eq!(bits(a / b)[k], (x / y).to_bits());
            assert_eq!(bits(2.5 * a)[k], (2.5 * x).to_bits());
            assert_eq!(bits(a.sqrt())[k], x.sqrt().to_bits());
            assert_eq!(bits(a.max(b))[k], x.max(y).to_bits());
            assert_eq!(bits(a.signum())[k], x.signum().to_bits());
            assert_eq!(a.lt(b).get(k), x < y);
            assert_eq!(a.ne(b).get(k), x != y);
            assert_eq!(a.is_finite().get(k), x.is_finite());
        }
        let m = a.lt(b);
        assert_eq!(m.0.map(|b| b != 0), [true, true, false, false]);
        assert!(m.any() && !m.all() && (!m | m).all());
        assert_eq!(
            bits(m.select(a, b)),
            [xs[0], xs[1], ys[2], ys[3]].map(f64::to_bits)
        );
    }
}
