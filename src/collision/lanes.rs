//! Number types the collision rule is written over: `f64` for one collision, [`F64x2`] for two
//! independent collisions carried out at once (DSMC, derivations/dsmc.md eq. 2.16). Every
//! lane operation is the IEEE operation of `f64`, so a collision gives bit-identical results
//! in either form.

use super::Vec3;
use std::ops::{Add, Mul, Sub};

/// Arithmetic the rule needs.
pub trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// Every lane equal to `x`.
    fn splat(x: f64) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
}

/// Two `f64` lanes: an SSE2 register on x86-64 (SSE2 is part of the x86-64 baseline), a pair
/// of `f64` elsewhere.
#[derive(Debug, Clone, Copy)]
pub struct F64x2(imp::Repr);

impl Lane for F64x2 {
    #[inline(always)]
    fn splat(x: f64) -> F64x2 {
        F64x2(imp::splat(x))
    }
}

impl Add for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn add(self, o: F64x2) -> F64x2 {
        F64x2(imp::add(self.0, o.0))
    }
}

impl Sub for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn sub(self, o: F64x2) -> F64x2 {
        F64x2(imp::sub(self.0, o.0))
    }
}

impl Mul for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn mul(self, o: F64x2) -> F64x2 {
        F64x2(imp::mul(self.0, o.0))
    }
}

impl F64x2 {
    /// Lanes `(a, b)`.
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> F64x2 {
        F64x2(imp::new(a, b))
    }
    /// The two lanes.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 2] {
        imp::to_array(self.0)
    }
    /// Lane-wise square root.
    #[inline(always)]
    pub fn sqrt(self) -> F64x2 {
        F64x2(imp::sqrt(self.0))
    }
    /// Lane-wise `1/x`.
    #[inline(always)]
    pub fn recip(self) -> F64x2 {
        F64x2(imp::div(imp::splat(1.0), self.0))
    }
    /// Lane-wise `if self > o { self } else { o }` (so `o` when either is NaN).
    #[inline(always)]
    pub fn max(self, o: F64x2) -> F64x2 {
        F64x2(imp::max(self.0, o.0))
    }
}

// SAFETY (every `unsafe` below): these SSE2 intrinsics only need the `sse2` target feature,
// which this module is compiled with (the cfg); they touch no memory.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use std::arch::x86_64::*;
    pub type Repr = __m128d;
    #[inline(always)]
    pub fn splat(x: f64) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_set1_pd(x) }
    }
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_set_pd(b, a) }
    }
    #[inline(always)]
    pub fn to_array(x: Repr) -> [f64; 2] {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { [_mm_cvtsd_f64(x), _mm_cvtsd_f64(_mm_unpackhi_pd(x, x))] }
    }
    #[inline(always)]
    pub fn add(a: Repr, b: Repr) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_add_pd(a, b) }
    }
    #[inline(always)]
    pub fn sub(a: Repr, b: Repr) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_sub_pd(a, b) }
    }
    #[inline(always)]
    pub fn mul(a: Repr, b: Repr) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_mul_pd(a, b) }
    }
    #[inline(always)]
    pub fn div(a: Repr, b: Repr) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_div_pd(a, b) }
    }
    #[inline(always)]
    pub fn sqrt(a: Repr) -> Repr {
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_sqrt_pd(a) }
    }
    #[inline(always)]
    pub fn max(a: Repr, b: Repr) -> Repr {
        // maxpd returns its second operand unless the first is greater: `a > b ? a : b`
        // SAFETY: an SSE2 intrinsic (enabled: this module's cfg) on registers only
        unsafe { _mm_max_pd(a, b) }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub type Repr = [f64; 2];
    #[inline(always)]
    pub fn splat(x: f64) -> Repr {
        [x, x]
    }
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Repr {
        [a, b]
    }
    #[inline(always)]
    pub fn to_array(x: Repr) -> [f64; 2] {
        x
    }
    #[inline(always)]
    pub fn add(a: Repr, b: Repr) -> Repr {
        [a[0] + b[0], a[1] + b[1]]
    }
    #[inline(always)]
    pub fn sub(a: Repr, b: Repr) -> Repr {
        [a[0] - b[0], a[1] - b[1]]
    }
    #[inline(always)]
    pub fn mul(a: Repr, b: Repr) -> Repr {
        [a[0] * b[0], a[1] * b[1]]
    }
    #[inline(always)]
    pub fn div(a: Repr, b: Repr) -> Repr {
        [a[0] / b[0], a[1] / b[1]]
    }
    #[inline(always)]
    pub fn sqrt(a: Repr) -> Repr {
        [a[0].sqrt(), a[1].sqrt()]
    }
    #[inline(always)]
    pub fn max(a: Repr, b: Repr) -> Repr {
        let m = |x: f64, y: f64| if x > y { x } else { y };
        [m(a[0], b[0]), m(a[1], b[1])]
    }
}

/// A three-vector with components of lane type `L`; the same component formulas as
/// `nalgebra`'s `Vector3`, so `V3<f64>` and `Vec3` agree bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V3<L> {
    /// x component.
    pub x: L,
    /// y component.
    pub y: L,
    /// z component.
    pub z: L,
}

impl<L: Lane> V3<L> {
    /// From components.
    #[inline(always)]
    pub fn new(x: L, y: L, z: L) -> Self {
        V3 { x, y, z }
    }
    /// `a . b`.
    #[inline(always)]
    pub fn dot(&self, o: &V3<L>) -> L {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// `a x b`.
    #[inline(always)]
    pub fn cross(&self, o: &V3<L>) -> V3<L> {
        V3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// `|a|^2`.
    #[inline(always)]
    pub fn norm_squared(&self) -> L {
        self.dot(self)
    }
    /// `a s`.
    #[inline(always)]
    pub fn scale(&self, s: L) -> V3<L> {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<L: Lane> Add for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn add(self, o: V3<L>) -> V3<L> {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<L: Lane> Sub for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn sub(self, o: V3<L>) -> V3<L> {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl From<Vec3> for V3<f64> {
    #[inline(always)]
    fn from(v: Vec3) -> Self {
        V3::new(v.x, v.y, v.z)
    }
}

impl From<V3<f64>> for Vec3 {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl V3<F64x2> {
    /// Lane 0 from `a`, lane 1 from `b`.
    #[inline(always)]
    pub fn pack(a: &Vec3, b: &Vec3) -> Self {
        V3::new(
            F64x2::new(a.x, b.x),
            F64x2::new(a.y, b.y),
            F64x2::new(a.z, b.z),
        )
    }
    /// The two lanes as vectors.
    #[inline(always)]
    pub fn unpack(&self) -> (Vec3, Vec3) {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        (Vec3::new(x[0], y[0], z[0]), Vec3::new(x[1], y[1], z[1]))
    }
}
