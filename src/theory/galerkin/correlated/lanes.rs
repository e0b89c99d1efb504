//! The normal block's closed form (eq. 12.5) written once for a scalar and for four tilts at
//! a time (derivations/galerkin.md §21): [`Lane`] is `f64` or [`L4`] (both from
//! `util::lanes`, shared with the sweep's kernel), four independent `f64`s with every
//! operation elementwise, so each lane evaluates the same expression tree
//! with the same IEEE operations (+, -, *, /, sqrt, each correctly rounded; no fused
//! multiply-add) as the scalar: the numbers are the scalar's to the bit, only the compiler
//! may now use two-wide SSE2 (`sqrtpd`, `divpd`) across tilts.

pub(super) use crate::util::lanes::{LaneArith as Lane, L4};
use std::ops::Mul;

/// The last line of eq. 3.8 from its ingredients (`gauss::two_forms`, the same expression).
#[inline(always)]
fn two_forms<T: Lane>(m: [T; 3], al: [T; 2], t: [T; 2], cross: T, tr12: T) -> T
where
    f64: Mul<T, Output = T>,
{
    m[2] * al[0] * al[1]
        + m[1] * (al[0] * t[1] + al[1] * t[0] + 4.0 * cross)
        + m[0] * (t[0] * t[1] + 2.0 * tr12)
}

/// `E[u_+ f]` of the tilted normal block `C` (eq. 12.5, the closed form 3.7-3.8 in three
/// dimensions) for `f = 1, x_n, y_n, x_n y_n, A_n, A_n^2`, each times `pre` (the determinant
/// factor); `(hx, hy, ha) = (m/2, I/2, sqrt(m I)/2)`.
/// The scalar factors of [`normal_moments`], each formed as the scalar expression forms it
/// (left to right): `k, 2k, 8k` (k = 1/sqrt(2 pi)), `hx hy`, `h h`, `2 h h` (`h = ha/2`).
fn factors(hx: f64, hy: f64, ha: f64) -> [f64; 6] {
    let k = super::INV_SQRT_2PI;
    let h = 0.5 * ha;
    [k, 2.0 * k, 8.0 * k, hx * hy, h * h, 2.0 * h * h]
}

#[inline(always)]
pub(super) fn normal_moments<T: Lane>(c: &[T; 6], pre: T, (hx, hy, ha): (f64, f64, f64)) -> [T; 6]
where
    f64: Mul<T, Output = T>,
{
    let [k, k2, k8, hxhy, hh, hh2] = factors(hx, hy, ha);
    let [cuu, cuv, cuw, cvv, cvw, cww] = *c;
    // u-part b and residual covariance W (eq. 3.7)
    let (bv, bw) = (cuv / cuu, cuw / cuu);
    let (wvv, wvw, www) = (cvv - cuv * bv, cvw - cuv * bw, cww - cuw * bw);
    let s = cuu.sqrt();
    let m = [k * s, k2 * s * cuu, k8 * s * cuu * cuu];
    // b.A b and tr(A W) for x_n = hx v^2, y_n = hy w^2, A_n = ha v w
    let al = [hx * bv * bv, hy * bw * bw, ha * bv * bw];
    let tr = [hx * wvv, hy * www, ha * wvw];
    let one = |i: usize| m[1] * al[i] + m[0] * tr[i];
    let xy = two_forms(
        m,
        [al[0], al[1]],
        [tr[0], tr[1]],
        hxhy * bv * bw * wvw,
        hxhy * wvw * wvw,
    );
    // A W with A = (ha/2) [[0, 1], [1, 0]]: A b = (ha/2)(bw, bv)
    let aa = two_forms(
        m,
        [al[2], al[2]],
        [tr[2], tr[2]],
        hh * (bw * bw * wvv + 2.0 * bv * bw * wvw + bv * bv * www),
        hh2 * (wvw * wvw + wvv * www),
    );
    [
        pre * m[0],
        pre * one(0),
        pre * one(1),
        pre * xy,
        pre * one(2),
        pre * aa,
    ]
}

/// `correlated::tilt_normal` (eq. 12.5) at tilts `(qa, qb)` given lane by lane, the covariance
/// `S` the same for every lane: the same expression, the same operations.
#[inline(always)]
pub(super) fn tilt_normal<T: Lane>(normal: &[f64; 6], qa: T, qb: T) -> ([T; 6], T)
where
    f64: Mul<T, Output = T>,
{
    let one = T::splat(1.0);
    let [suu, suv, suw, svv, svw, sww] = normal.map(T::splat);
    let (m11, m22) = (one + qa * svv, one + qb * sww);
    let det = m11 * m22 - qa * qb * svw * svw;
    let (k11, k12, k22) = (qa * m22 / det, -qa * qb * svw / det, qb * m11 / det);
    (schur([suu, suv, suw, svv, svw, sww], k11, k12, k22), det)
}

/// The Schur complement of the tilted (v, w) block (eq. 12.5), lane by lane: the six entries
/// of `normal` less `a K bᵀ`, `K = [[k11, k12], [k12, k22]]` (`correlated::schur` is this at
/// `f64`).
#[inline(always)]
pub(super) fn schur<T: Lane>(normal: [T; 6], k11: T, k12: T, k22: T) -> [T; 6]
where
    f64: Mul<T, Output = T>,
{
    let [suu, suv, suw, svv, svw, sww] = normal;
    let kk = |a: (T, T), b: (T, T)| a.0 * (k11 * b.0 + k12 * b.1) + a.1 * (k12 * b.0 + k22 * b.1);
    let (su, sv, sw) = ((suv, suw), (svv, svw), (svw, sww));
    [
        suu - kk(su, su),
        suv - kk(su, sv),
        suw - kk(su, sw),
        svv - kk(sv, sv),
        svw - kk(sv, sw),
        sww - kk(sw, sw),
    ]
}
