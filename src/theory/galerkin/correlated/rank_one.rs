//! The impurity's operator with the partner's share of the tangential block as a rank-one
//! update (derivations/galerkin.md §13, eqs. 13.1-13.6): the contraction of eq. 12.7 with
//! the partner's spin temperatures summed inside the closed form.
//!
//! The partner enters species i's tangential coordinates only through its contact velocity,
//! `-v_j - (sigma_j/2) sigma_hat x omega_j`, so its share of the Hermitian covariance of
//! eq. 12.4 is `s w w^H` with one direction `w` and one scalar `s = T_j/m_j + lambda R_j/I_j`
//! (eq. 13.1; derived from the weights and checked, not assumed). The tilted covariance of
//! `h0 + s w w^H` is then `h0' + phi(s) y y^H` with `phi = s/(1 + s kappa)` and the
//! determinant `det0 (1 + s kappa)` (Sherman-Morrison, eq. 13.2), so every tangential block
//! value is `d (c_0 + c_1 phi + c_2 phi^2)/det0`, `d = 1/(1 + s kappa)` (eq. 13.3), and the
//! sum over the partner's spin temperatures at fixed `T_j` needs three sums
//! `mu_n = sum_l c_l d_l phi_l^n` (eq. 13.4). The normal block does not see `R_j` (checked):
//! evaluated once per partner translational temperature (eq. 13.5). `combine` is bilinear
//! in the two blocks, so the gain is `sum_q combine(n_q, sum_l c_ql t_ql)` (eq. 13.6).
//!
//! The normal blocks and the `mu` sums of a row run four tilts at a time ([`super::lanes`]),
//! the row compiled also for AVX and chosen where the processor has it: the same operations in
//! the same order, so the same numbers to the bit (galerkin.md §21).

use super::lanes::{self, Lane, L4};
use super::{combine, Block, CorrelatedElements, Marginals};
use crate::theory::galerkin::basis::Basis;
use crate::theory::galerkin::gauss::INV_SQRT_2PI;

/// The partner's share of the tangential block of the gain, `s w w^H` (eq. 13.1): `w =
/// (w1, w2)`, `w1` real, `w2 = w2r + i w2i`, `s = g_3 + lambda g_4`.
#[derive(Debug, Clone, Copy)]
pub(super) struct PartnerDirection {
    w1: f64,
    w2r: f64,
    w2i: f64,
    lambda: f64,
    /// The partner's share of the normal block `(u, v'_z, omega'_z)` of the gain and of the
    /// loss, `(T_j/m_j) n n^T` (eq. 13.5).
    normal: [[f64; 3]; 2],
}

/// The direction `n` of a rank-one share `n n^T` of the normal block on group `T_j/m_j`
/// (eq. 13.5; the partner's `v_z` enters u and, in the gain, `v'_z`): `None` unless it is
/// rank one to rounding.
fn normal_direction(side: &Marginals, scale: f64) -> Option<[f64; 3]> {
    let w = side.normal.map(|x| x[2]);
    if w[0] <= 1e-8 * scale || w[0].is_nan() {
        return None;
    }
    let u = w[0].sqrt();
    let (v, z) = (w[1] / u, w[2] / u);
    let small = |x: f64| x.abs() <= 1e-14 * scale;
    (small(w[3] - v * v) && small(w[4] - v * z) && small(w[5] - z * z)).then_some([u, v, z])
}

impl PartnerDirection {
    /// Derived from the gain's weights (eq. 12.1): `None` unless the partner's groups
    /// `T_j/m_j` and `R_j/I_j` enter the tangential block as one rank-one Hermitian matrix
    /// (the same for both groups up to the factor `lambda`), the normal block not through
    /// `R_j/I_j`, and neither block through `c_j`.
    pub(super) fn of(gain: &Marginals, loss: &Marginals) -> Option<Self> {
        let [p, q, r, t] = gain.tangential;
        let scale = gain
            .normal
            .iter()
            .chain(&gain.tangential)
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let small = |x: f64| x.abs() <= 1e-14 * scale;
        let (p2, q2, r2, t2) = (p[2], q[2], r[2], t[2]);
        if p2 <= 1e-8 * scale
            || p2.is_nan()
            || gain.sees(5)
            || !gain.normal.iter().all(|w| small(w[3]))
        {
            return None;
        }
        let lambda = p[3] / p2;
        let parallel = [(q, q2), (r, r2), (t, t2)]
            .iter()
            .all(|(w, w2)| small(w[3] - lambda * w2));
        // rank one: det of [[p2, r2 - i t2], [r2 + i t2, q2]] vanishes
        let rank_one = (p2 * q2 - r2 * r2 - t2 * t2).abs() <= 1e-14 * scale * scale;
        let w1 = p2.sqrt();
        let normal = [
            normal_direction(gain, scale)?,
            normal_direction(loss, scale)?,
        ];
        (parallel && rank_one).then_some(PartnerDirection {
            w1,
            w2r: r2 / w1,
            w2i: t2 / w1,
            lambda,
            normal,
        })
    }
}

/// The tangential block of one tilt as the coefficients of eq. 13.3: block value `k` at the
/// partner's `s` is `d (c[k][0] + c[k][1] phi + c[k][2] phi^2)`, `d = 1/(1 + s kappa)`,
/// `phi = s d` (the `1/det0` folded into `c`).
#[cfg(test)]
#[derive(Debug, Clone, Copy, Default)]
struct RankOneTilt {
    c: [[f64; 3]; 6],
    kappa: f64,
}

/// eqs. 13.2-13.3 for species i's own share `h0 = [p, q, r, t]` of the tangential block
/// (eq. 12.4) tilted by `(qa, qb)`.
#[cfg(test)]
fn rank_one_tilt(
    h0: [f64; 4],
    w: &PartnerDirection,
    qa: f64,
    qb: f64,
    mass: f64,
    inertia: f64,
) -> RankOneTilt {
    let (c, kappa) = rank_one_tilt_lanes(h0, w, qa, qb, mass, inertia);
    RankOneTilt { c, kappa }
}

/// [`rank_one_tilt`] over [`Lane`]s (`f64`, or four tilts at a time, galerkin.md §23.3): the
/// coefficients `c` and `kappa`, every lane the same expression tree with the same IEEE
/// operations (row scalars splatted; `delta`, `mi` and `sqrt(mi)` formed as scalars as
/// before), so the numbers of one tilt at a time to the bit
/// (`four_tilt_rank_one_coefficients_equal_the_scalar_ones`).
#[inline(always)]
fn rank_one_tilt_lanes<T: Lane>(
    h0: [f64; 4],
    w: &PartnerDirection,
    qa: T,
    qb: T,
    mass: f64,
    inertia: f64,
) -> ([[T; 3]; 6], T)
where
    f64: std::ops::Mul<T, Output = T>,
{
    let [p, q, r, t] = h0;
    let (delta, mi, quarter_mi) = tilt_scalars(h0, mass, inertia);
    let one = T::splat(1.0);
    let (p_, q_, r_, t_, delta_) = (
        T::splat(p),
        T::splat(q),
        T::splat(r),
        T::splat(t),
        T::splat(delta),
    );
    let inv = one / (one + p_ * qa + q_ * qb + qa * qb * delta_);
    let (pt, qt, rt, tt) = (
        (p_ + qb * delta_) * inv,
        (q_ + qa * delta_) * inv,
        r_ * inv,
        t_ * inv,
    );
    // y = (1 + h0 Q)^{-1} w, (1 + h0 Q)^{-1} = inv [[1 + q qb, -(r - i t) qb],
    // [-(r + i t) qa, 1 + p qa]]
    let (w1, w2r, w2i) = (T::splat(w.w1), T::splat(w.w2r), T::splat(w.w2i));
    let y1r = inv * ((one + q_ * qb) * w1 - qb * (r_ * w2r + t_ * w2i));
    let y1i = -inv * qb * (r_ * w2i - t_ * w2r);
    let y2r = inv * ((one + p_ * qa) * w2r - qa * r_ * w1);
    let y2i = inv * ((one + p_ * qa) * w2i - qa * t_ * w1);
    // kappa = w^H Q y (real: Q >= 0 and h0 Hermitian)
    let kappa = qa * w1 * y1r + qb * (w2r * y2r + w2i * y2i);
    // y y^H: |y1|^2, |y2|^2, y2 conj(y1) = yr + i yt
    let (y11, y22) = (y1r * y1r + y1i * y1i, y2r * y2r + y2i * y2i);
    let (yr, yt) = (y2r * y1r + y2i * y1i, y2i * y1r - y2r * y1i);
    // p' = pt + phi y11, q' = qt + phi y22, r' = rt + phi yr, t' = tt + phi yt in the block
    // values of eq. 12.4
    let pq = [pt * qt, pt * y22 + qt * y11, y11 * y22];
    let rr = [rt * rt, 2.0 * rt * yr, yr * yr];
    let ttt = [tt * tt, 2.0 * tt * yt, yt * yt];
    let zero = T::splat(0.0);
    let xy = |n: usize| mi * (pq[n] + rr[n] + ttt[n]);
    let chi2 = |n: usize| quarter_mi * (2.0 * pq[n] + 6.0 * rr[n] - 2.0 * ttt[n]);
    let c = [
        [one, zero, zero],
        [mass * pt, mass * y11, zero],
        [inertia * qt, inertia * y22, zero],
        [xy(0), xy(1), xy(2)],
        [mi.sqrt() * rt, mi.sqrt() * yr, zero],
        [chi2(0), chi2(1), chi2(2)],
    ];
    // every coefficient times inv (written out: no array map, which the compiler left as a
    // call outside the AVX row)
    let scaled = |r: [T; 3]| [inv * r[0], inv * r[1], inv * r[2]];
    let c = [
        scaled(c[0]),
        scaled(c[1]),
        scaled(c[2]),
        scaled(c[3]),
        scaled(c[4]),
        scaled(c[5]),
    ];
    (c, kappa)
}

/// The row's scalars of [`rank_one_tilt_lanes`], formed as the scalar expression formed them:
/// `delta = p q - r^2 - t^2`, `mi = m I`, `0.25 mi` (the left factor of `0.25 mi (..)`).
fn tilt_scalars([p, q, r, t]: [f64; 4], mass: f64, inertia: f64) -> (f64, f64, f64) {
    let mi = mass * inertia;
    (p * q - r * r - t * t, mi, 0.25 * mi)
}

/// The normal block `(u, v'_z, omega'_z)` when `omega'_z` is independent of `(u, v'_z)` (no
/// cross-covariance: a level-0 row, eq. 13.5): `(u, v)` is eq. 6.4 tilted by `qa`, `w` a
/// Gaussian tilted by `qb`, and the block values of eq. 12.5 are products,
/// `[N_1 W_1, N_x W_1, N_1 W_y, N_x W_y, 0, N_x W_y]` (`A_n^2 = x_n y_n`). Returns the
/// `(u, v)` factors `[N_1, N_x]` per distinct `qa`; the `w` factors `[W_1, W_y]` per distinct
/// `qb` are [`SpinZFactors`].
fn split_normal(normal: &[f64; 6], qas: &[f64], mass: f64) -> Vec<[f64; 2]> {
    let [suu, suv, _, svv, _, _] = *normal;
    let k = INV_SQRT_2PI;
    qas.iter()
        .map(|&qa| {
            let h = 1.0 + qa * svv;
            let (cuu, cuv, cvv) = (suu - qa * suv * suv / h, suv / h, svv / h);
            let s = cuu.sqrt();
            let f = 1.0 / h.sqrt();
            [f * k * s, f * 0.5 * mass * k * (s * cvv + cuv * cuv / s)]
        })
        .collect()
}

/// The `omega'_z` factors `[W_1, W_y]` of [`split_normal`] per distinct `qb` at the variance
/// `sww`, kept for the last `sww` it was asked for: where the partner does not enter
/// `omega'_z` (the gain's weight on `T_j/m_j` there is 0) every partner temperature asks for
/// the same `sww` to the bit and gets the same factors without recomputing them (galerkin.md
/// §21).
#[derive(Debug, Default)]
struct SpinZFactors {
    sww: Option<u64>,
    w: Vec<[f64; 2]>,
}

impl SpinZFactors {
    fn at(&mut self, sww: f64, qbs: &[f64], inertia: f64) -> &[[f64; 2]] {
        if self.sww != Some(sww.to_bits()) {
            self.w = qbs
                .iter()
                .map(|&qb| {
                    let f = 1.0 / (1.0 + qb * sww);
                    let sf = f.sqrt();
                    [sf, sf * 0.5 * inertia * sww * f]
                })
                .collect();
            self.sww = Some(sww.to_bits());
        }
        &self.w
    }
}

/// The normal block of one tilt with the partner's share as a rank-one update (eq. 13.5):
/// species i's own share `S0` tilted (`C0`, `det0`), `y = (1 + S0 Q)^{-1} n`, `kappa = n.Q y`;
/// at the partner's `g = T_j/m_j` the tilted covariance is `C0 + phi y y^T`, `phi = g/(1 + g
/// kappa)`, and the determinant `det0 (1 + g kappa)`.
#[derive(Debug, Clone, Copy)]
struct NormalTilt {
    c0: [f64; 6],
    y: [f64; 3],
    kappa: f64,
    det0: f64,
}

impl NormalTilt {
    fn new(own: &[f64; 6], n: &[f64; 3], qa: f64, qb: f64) -> Self {
        let (c0, det0) = super::tilt_normal(own, qa, qb);
        let [_, suv, suw, svv, svw, sww] = *own;
        // (v, w) rows of (1 + S0 Q) y = n, Q = diag(0, qa, qb); then the u row
        let yv = ((1.0 + sww * qb) * n[1] - svw * qb * n[2]) / det0;
        let yw = ((1.0 + svv * qa) * n[2] - svw * qa * n[1]) / det0;
        let yu = n[0] - (suv * qa * yv + suw * qb * yw);
        NormalTilt {
            c0,
            y: [yu, yv, yw],
            kappa: qa * n[1] * yv + qb * n[2] * yw,
            det0,
        }
    }
}

/// The [`NormalTilt`]s of one side of a row, four tilts a lane group (the last group padded
/// with copies of the last tilt, whose values are not used), with `y y^T` formed once.
#[derive(Debug, Default)]
struct NormalTilts {
    c0: Vec<[L4; 6]>,
    yy: Vec<[L4; 6]>,
    kappa: Vec<L4>,
    det0: Vec<L4>,
    n: usize,
}

impl NormalTilts {
    fn new(tilts: &[NormalTilt]) -> Self {
        let n = tilts.len();
        let groups = n.div_ceil(4);
        let zero = [L4::splat(0.0); 6];
        let mut t = NormalTilts {
            c0: vec![zero; groups],
            yy: vec![zero; groups],
            kappa: vec![L4::splat(0.0); groups],
            det0: vec![L4::splat(0.0); groups],
            n,
        };
        for k in 0..4 * groups {
            let x = &tilts[k.min(n - 1)];
            let (g, l) = (k / 4, k % 4);
            let [yu, yv, yw] = x.y;
            let yy = [yu * yu, yu * yv, yu * yw, yv * yv, yv * yw, yw * yw];
            for (j, &v) in yy.iter().enumerate() {
                t.c0[g][j].0[l] = x.c0[j];
                t.yy[g][j].0[l] = v;
            }
            t.kappa[g].0[l] = x.kappa;
            t.det0[g].0[l] = x.det0;
        }
        t
    }

    /// The block values of every tilt at the partner's `g = T_j/m_j`, times `weight`, added
    /// into `out`: the closed form of eq. 12.5 at the tilted block `C0 + phi y y^T` (the power
    /// forms of eqs. 19.2-19.4 are not used: galerkin.md §19.9), four tilts at a time, each
    /// lane the scalar's operations (lanes.rs).
    #[inline(always)]
    fn add_at(&self, g: f64, h: (f64, f64, f64), weight: f64, out: &mut [Block]) {
        let (one, gl) = (L4::splat(1.0), L4::splat(g));
        for (grp, o4) in out.chunks_mut(4).enumerate() {
            let d = one / (one + gl * self.kappa[grp]);
            let phi = gl * d;
            let (c0, yy) = (&self.c0[grp], &self.yy[grp]);
            let c = [
                c0[0] + phi * yy[0],
                c0[1] + phi * yy[1],
                c0[2] + phi * yy[2],
                c0[3] + phi * yy[3],
                c0[4] + phi * yy[4],
                c0[5] + phi * yy[5],
            ];
            let b = lanes::normal_moments(&c, (d / self.det0[grp]).sqrt(), h);
            for (l, o) in o4.iter_mut().enumerate() {
                for (o, v) in o.iter_mut().zip(&b) {
                    *o += weight * v.0[l];
                }
            }
        }
        debug_assert!(out.len() <= 4 * self.c0.len() && out.len() == self.n);
    }
}

/// The distinct `qa` and `qb` of the tilts and each tilt's pair of indices.
fn tilt_axes(rates: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>, Vec<(usize, usize)>) {
    let (mut qas, mut qbs) = (Vec::<f64>::new(), Vec::<f64>::new());
    let find = |v: &mut Vec<f64>, x: f64| match v.iter().position(|&y| y == x) {
        Some(i) => i,
        None => {
            v.push(x);
            v.len() - 1
        }
    };
    let index = rates
        .iter()
        .map(|&(qa, qb)| (find(&mut qas, qa), find(&mut qbs, qb)))
        .collect();
    (qas, qbs, index)
}

/// The normal blocks of one side at one trial pair (the partner's `g = T_j/m_j`) for every
/// tilt, times `weight`, added into `out`: by [`split_normal`] where `omega'_z` is independent
/// of `(u, v'_z)` (`own`, species i's share, has no cross-covariance), else from the tilts'
/// rank-one forms (eq. 13.5).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn normal_blocks(
    own: &[f64; 6],
    n: &[f64; 3],
    g: f64,
    tilts: &NormalTilts,
    axes: &(Vec<f64>, Vec<f64>, Vec<(usize, usize)>),
    spin_z: &mut SpinZFactors,
    (mass, inertia): (f64, f64),
    weight: f64,
    out: &mut [Block],
) {
    if own[2] == 0.0 && own[4] == 0.0 {
        let mut normal = *own;
        normal
            .iter_mut()
            .zip(n_outer(n))
            .for_each(|(s, w)| *s += g * w);
        let uv = split_normal(&normal, &axes.0, mass);
        let w = spin_z.at(normal[5], &axes.1, inertia);
        for (o, &(ia, ib)) in out.iter_mut().zip(&axes.2) {
            let ([n1, nx], [w1, wy]) = (uv[ia], w[ib]);
            let b = [n1 * w1, nx * w1, n1 * wy, nx * wy, 0.0, nx * wy];
            o.iter_mut().zip(b).for_each(|(o, v)| *o += weight * v);
        }
    } else {
        tilts.add_at(g, super::halves(mass, inertia), weight, out);
    }
}

/// `n n^T` as the six entries `uu, uv, uw, vv, vw, ww`.
fn n_outer(n: &[f64; 3]) -> [f64; 6] {
    [
        n[0] * n[0],
        n[0] * n[1],
        n[0] * n[2],
        n[1] * n[1],
        n[1] * n[2],
        n[2] * n[2],
    ]
}

/// One partner translational temperature (eq. 13.4): `g3 = T_j/m_j`, its spin temperatures as
/// `(s_l, c_ql)` (eq. 13.1, zero coefficients left out) and the sum of their coefficients (the
/// loss).
struct PartnerTemperature {
    g3: f64,
    spins: Vec<(f64, f64)>,
    total: f64,
}

impl CorrelatedElements {
    /// `L[A][psi] = sum_B T[A][B][psi] c_B` (eq. 5.1) by eqs. 13.1-13.6, `None` where the
    /// weights do not have the rank-one form or a quartic test's chi tilt is among the tests
    /// (eq. 18.5; the caller then contracts element by element, eq. 12.7). Row-major
    /// `[A][psi]`; parallel over A, each row summed in a fixed order: the same numbers for any
    /// number of threads.
    pub(super) fn contract_rank_one(&self, bi: &Basis, bj: &Basis, c: &[f64]) -> Option<Vec<f64>> {
        // the same operations with AVX's four-wide registers where the processor has them
        // (no fused multiply-add: each lane's numbers are the two-wide SSE2 path's to the
        // bit, galerkin.md §21)
        #[cfg(target_arch = "x86_64")]
        let avx = std::arch::is_x86_feature_detected!("avx");
        #[cfg(not(target_arch = "x86_64"))]
        let avx = false;
        self.contract_rank_one_with(bi, bj, c, avx)
    }

    /// [`Self::contract_rank_one`] with the rows compiled for AVX (`avx`, only where the
    /// processor has it) or not: the same numbers (`avx_rows_equal_the_plain_rows`).
    pub(super) fn contract_rank_one_with(
        &self,
        bi: &Basis,
        bj: &Basis,
        c: &[f64],
        avx: bool,
    ) -> Option<Vec<f64>> {
        use rayon::prelude::*;
        let w = self.partner.as_ref()?;
        if self.tests.has_quartic() {
            return None;
        }
        // the loss sees of the partner only T_j/m_j, and in the normal block only
        let loss = &self.loss;
        if loss.sees(3) || loss.sees(5) || loss.tangential.iter().any(|x| x[2] != 0.0) {
            return None;
        }
        let ni = bi.n();
        let (np, kj, level) = (bj.np(), bj.res.spin_nodes, bj.res.isotropic_n());
        // the partner's orientation levels summed first (eq. 12.3), by (l, q): b = l np + q
        let cs: Vec<f64> = (0..level)
            .map(|b| c.iter().skip(b).step_by(level).sum())
            .collect();
        // per partner translational temperature q: (s_l, c_ql) over its spin temperatures
        // (eq. 13.1) and their sum (the loss)
        let partners: Vec<PartnerTemperature> = (0..np)
            .map(|q| {
                let g3 = bj.temps[q] / bj.mass;
                let spins: Vec<(f64, f64)> = (0..kj)
                    .map(|l| (g3 + w.lambda * bj.rots[l] / bj.inertia, cs[l * np + q]))
                    .filter(|&(_, cw)| cw != 0.0)
                    .collect();
                let total = spins.iter().map(|&(_, cw)| cw).sum();
                PartnerTemperature { g3, spins, total }
            })
            .collect();
        let axes = tilt_axes(&self.tests.rates);
        let row = Row {
            el: self,
            bi,
            w,
            partners: &partners,
            axes: &axes,
        };
        let mut out = vec![0.0; ni * ni];
        out.par_chunks_mut(ni).enumerate().for_each(|(a, dst)| {
            #[cfg(target_arch = "x86_64")]
            if avx {
                // SAFETY: the caller asks for AVX only where the processor has it
                unsafe { rank_one_row_avx(&row, a, dst) };
                return;
            }
            rank_one_row(&row, a, dst)
        });
        Some(out)
    }
}

/// What every row of [`CorrelatedElements::contract_rank_one`] reads.
struct Row<'a> {
    el: &'a CorrelatedElements,
    bi: &'a Basis,
    w: &'a PartnerDirection,
    partners: &'a [PartnerTemperature],
    axes: &'a (Vec<f64>, Vec<f64>, Vec<(usize, usize)>),
}

/// [`rank_one_row`] compiled for AVX: the same operations, four lanes a register.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn rank_one_row_avx(row: &Row, a: usize, dst: &mut [f64]) {
    rank_one_row(row, a, dst)
}

/// Row `a` of eqs. 13.1-13.6 (`dst`, zeroed on entry), summed in a fixed order.
#[inline(always)]
fn rank_one_row(row: &Row, a: usize, dst: &mut [f64]) {
    let Row {
        el,
        bi,
        w,
        partners,
        axes,
    } = *row;
    let (m, i) = (el.mass, el.inertia);
    let rates = &el.tests.rates;
    let nt = rates.len();
    let pre = el.prefactor;
    let (ti, ri) = bi.temperatures(a);
    let (g1, g2) = (ti / bi.mass, ri / bi.inertia);
    let group = |g3: f64| [g1, g2, g3, 0.0, bi.correlation(a) * (g1 * g2).sqrt(), 0.0];
    let own = el.gain.at(&group(0.0)).tangential;
    // eqs. 13.2-13.3 four tilts at a time (the last group padded with copies of the last
    // tilt, whose values are not used; galerkin.md §23.3)
    // (a loop, not an iterator's map: the compiler left the map's fold outside the AVX row)
    let mut tilts: Vec<([[f64; 3]; 6], f64)> = Vec::with_capacity(nt);
    let mut kappa: Vec<L4> = Vec::with_capacity(nt.div_ceil(4));
    for g in 0..nt.div_ceil(4) {
        let rate = |l: usize| rates[(4 * g + l).min(nt - 1)];
        let qa = L4([rate(0).0, rate(1).0, rate(2).0, rate(3).0]);
        let qb = L4([rate(0).1, rate(1).1, rate(2).1, rate(3).1]);
        let (c, k) = rank_one_tilt_lanes(own, w, qa, qb, m, i);
        for l in 0..(nt - 4 * g).min(4) {
            let lane = |r: [L4; 3]| [r[0].0[l], r[1].0[l], r[2].0[l]];
            let c = [
                lane(c[0]),
                lane(c[1]),
                lane(c[2]),
                lane(c[3]),
                lane(c[4]),
                lane(c[5]),
            ];
            tilts.push((c, k.0[l]));
        }
        kappa.push(k);
    }
    // species i's own shares of the two normal blocks and their tilts (eq. 13.5)
    let own_normal = [
        el.gain.at(&group(0.0)).normal,
        el.loss.at(&group(0.0)).normal,
    ];
    let split = own_normal.iter().all(|s| s[2] == 0.0 && s[4] == 0.0);
    // (loops, not an array's map, whose closure the compiler left outside the AVX row)
    let mut normal_tilts = [NormalTilts::default(), NormalTilts::default()];
    if !split {
        for (side, nts) in normal_tilts.iter_mut().enumerate() {
            let mut t: Vec<NormalTilt> = Vec::with_capacity(nt);
            for &(qa, qb) in rates {
                t.push(NormalTilt::new(&own_normal[side], &w.normal[side], qa, qb));
            }
            *nts = NormalTilts::new(&t);
        }
    }
    let mut spin_z = [SpinZFactors::default(), SpinZFactors::default()];
    let mi = (m, i);
    // eq. 13.4's sums, one array per power (contiguous over the tilts)
    let nt4 = 4 * nt.div_ceil(4);
    let (mut mu0, mut mu1, mut mu2) = (vec![0.0; nt4], vec![0.0; nt4], vec![0.0; nt4]);
    let mut normal: Vec<Block> = vec![[0.0; 6]; nt];
    let mut loss_normal: Vec<Block> = vec![[0.0; 6]; nt];
    let mut tangential_sums: Vec<Block> = vec![[0.0; 6]; nt];
    for PartnerTemperature { g3, spins, total } in partners {
        // eq. 13.4: mu_n = sum_l c_l d_l phi_l^n, four tilts at a time with the sums
        // in registers, each summed over l in order (as one tilt at a time); then eq. 13.6's
        // tangential block of each tilt from its mu, four tilts at a time (§23.3)
        mu0.iter_mut().for_each(|x| *x = 0.0);
        mu1.iter_mut().for_each(|x| *x = 0.0);
        mu2.iter_mut().for_each(|x| *x = 0.0);
        let one = L4::splat(1.0);
        for (grp, kap) in kappa.iter().enumerate() {
            let zero = L4::splat(0.0);
            let (mut m0, mut m1, mut m2) = (zero, zero, zero);
            for &(s, cw) in spins {
                let s = L4::splat(s);
                let d = one / (one + s * *kap);
                let phi = s * d;
                let w0 = L4::splat(cw) * d;
                let w1 = w0 * phi;
                m0 = m0 + w0;
                m1 = m1 + w1;
                m2 = m2 + w1 * phi;
            }
            let k = 4 * grp;
            mu0[k..k + 4].copy_from_slice(&m0.0);
            mu1[k..k + 4].copy_from_slice(&m1.0);
            mu2[k..k + 4].copy_from_slice(&m2.0);
        }
        normal.iter_mut().for_each(|x| *x = [0.0; 6]);
        let (own, n, nts) = (&own_normal[0], &w.normal[0], &normal_tilts[0]);
        let sz = &mut spin_z[0];
        normal_blocks(own, n, *g3, nts, axes, sz, mi, 1.0, &mut normal);
        if *total != 0.0 {
            let (own, n, nts) = (&own_normal[1], &w.normal[1], &normal_tilts[1]);
            let sz = &mut spin_z[1];
            normal_blocks(own, n, *g3, nts, axes, sz, mi, *total, &mut loss_normal);
        }
        // eq. 13.6: the gain at this partner temperature, summed over its spins
        // each tilt's tangential block once (two tests share a tilt)
        for (k, t) in tangential_sums.iter_mut().enumerate() {
            let (x0, x1, x2) = (mu0[k], mu1[k], mu2[k]);
            *t = tilts[k].0.map(|ck| ck[0] * x0 + ck[1] * x1 + ck[2] * x2);
        }
        for (o, &(k, kind)) in dst.iter_mut().zip(&el.tests.index) {
            *o += pre * combine(kind, &normal[k], &tangential_sums[k]);
        }
    }
    // the loss: species i's own tangential block, the partner's normal ones summed
    let own_loss = el.loss.at(&group(0.0));
    let mut tangential: Vec<Block> = Vec::with_capacity(nt);
    for &(qa, qb) in rates {
        tangential.push(own_loss.tangential(qa, qb, m, i));
    }
    for (o, &(k, kind)) in dst.iter_mut().zip(&el.tests.index) {
        *o -= pre * combine(kind, &loss_normal[k], &tangential[k]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::PairRule;
    use crate::model::PairCoefficients;
    use crate::theory::galerkin::Resolution;

    /// The tests' pair: the impurity's level-1 basis of (K, P) = (`spin_nodes`, `laguerre`)
    /// at references 1.3, 7.0, the host's at 1.0, 0.4 (`unequal_pair`), and the impurity's
    /// correlated elements against the host at alpha, beta -0.5.
    fn level_one_pair(
        spin_nodes: usize,
        laguerre: usize,
        alpha: f64,
    ) -> (Basis, Basis, CorrelatedElements) {
        let (imp, host) = crate::theory::galerkin::unequal_pair();
        let res = Resolution {
            spin_nodes,
            laguerre,
            decades: 3.0,
            orientation: 1,
        };
        let bi = Basis::new(res, &imp, 1.3, 7.0).unwrap();
        let bj = Basis::new(res, &host, 1.0, 0.4).unwrap();
        let pair = PairCoefficients { alpha, beta: -0.5 };
        let rule = PairRule::new(&imp, &host, &pair);
        let el = CorrelatedElements::new(&bi, &rule, 1.15, 1.0).unwrap();
        (bi, bj, el)
    }

    /// The four-lane normal blocks (galerkin.md §21) equal the one-tilt closed form of eq.
    /// 12.5 (`normal_moments`, as the operator formed them before) to the bit, on both sides
    /// of level-1 rows at three partner temperatures; and the operator's rows compiled for
    /// AVX equal the plain rows to the bit (where the processor has AVX), for host
    /// coefficients of either sign.
    #[test]
    fn avx_rows_equal_the_plain_rows() {
        let (bi, bj, el) = level_one_pair(8, 2, 0.7);
        let w = el.partner.unwrap();
        // the blocks: every level-1 row's own share, both sides
        let (m, i) = (el.mass, el.inertia);
        let mut rows = 0;
        for a in (0..bi.n()).filter(|&a| bi.correlation(a) != 0.0) {
            let (ti, ri) = bi.temperatures(a);
            let (g1, g2) = (ti / bi.mass, ri / bi.inertia);
            let g = [g1, g2, 0.0, 0.0, bi.correlation(a) * (g1 * g2).sqrt(), 0.0];
            for (side, marg) in [&el.gain, &el.loss].into_iter().enumerate() {
                let own = marg.at(&g).normal;
                let tilts: Vec<NormalTilt> = el
                    .tests
                    .rates
                    .iter()
                    .map(|&(qa, qb)| NormalTilt::new(&own, &w.normal[side], qa, qb))
                    .collect();
                let four = NormalTilts::new(&tilts);
                for g3 in [0.3, 1.0, 4.5] {
                    let mut got = vec![[0.0; 6]; tilts.len()];
                    four.add_at(g3, super::super::halves(m, i), 0.7, &mut got);
                    for (t, got) in tilts.iter().zip(&got) {
                        // the one-tilt form of eq. 13.5 with eq. 12.5, as before §21
                        let d = 1.0 / (1.0 + g3 * t.kappa);
                        let phi = g3 * d;
                        let [yu, yv, yw] = t.y;
                        let y2 = [yu * yu, yu * yv, yu * yw, yv * yv, yv * yw, yw * yw];
                        let mut c = t.c0;
                        c.iter_mut().zip(y2).for_each(|(c, y)| *c += phi * y);
                        let b = super::super::normal_moments(&c, (d / t.det0).sqrt(), m, i);
                        let want = b.map(|v| 0.0 + 0.7 * v);
                        assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "row {a}");
                    }
                }
            }
            rows += 1;
        }
        assert!(rows > 0);
        // the whole operator, AVX rows against plain rows
        let c: Vec<f64> = (0..bj.n())
            .map(|k| {
                if k % 3 == 0 {
                    -0.2
                } else {
                    1.0 / (1.0 + k as f64)
                }
            })
            .collect();
        let plain = el.contract_rank_one_with(&bi, &bj, &c, false).unwrap();
        assert!(plain.iter().all(|x| x.is_finite()) && plain.iter().any(|&x| x != 0.0));
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            let avx = el.contract_rank_one_with(&bi, &bj, &c, true).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&avx), bits(&plain));
        }
    }
    /// The scalar form of eqs. 13.2-13.3 as the operator evaluated it before galerkin.md §23.3
    /// (kept as the reference): species i's own share `h0 = [p, q, r, t]` of the tangential block
    /// (eq. 12.4) tilted by `(qa, qb)`.
    fn rank_one_tilt_before(
        h0: [f64; 4],
        w: &PartnerDirection,
        qa: f64,
        qb: f64,
        mass: f64,
        inertia: f64,
    ) -> RankOneTilt {
        let [p, q, r, t] = h0;
        let delta = p * q - r * r - t * t;
        let inv = 1.0 / (1.0 + p * qa + q * qb + qa * qb * delta);
        let (pt, qt, rt, tt) = (
            (p + qb * delta) * inv,
            (q + qa * delta) * inv,
            r * inv,
            t * inv,
        );
        // y = (1 + h0 Q)^{-1} w, (1 + h0 Q)^{-1} = inv [[1 + q qb, -(r - i t) qb],
        // [-(r + i t) qa, 1 + p qa]]
        let (w1, w2r, w2i) = (w.w1, w.w2r, w.w2i);
        let y1r = inv * ((1.0 + q * qb) * w1 - qb * (r * w2r + t * w2i));
        let y1i = -inv * qb * (r * w2i - t * w2r);
        let y2r = inv * ((1.0 + p * qa) * w2r - qa * r * w1);
        let y2i = inv * ((1.0 + p * qa) * w2i - qa * t * w1);
        // kappa = w^H Q y (real: Q >= 0 and h0 Hermitian)
        let kappa = qa * w1 * y1r + qb * (w2r * y2r + w2i * y2i);
        // y y^H: |y1|^2, |y2|^2, y2 conj(y1) = yr + i yt
        let (y11, y22) = (y1r * y1r + y1i * y1i, y2r * y2r + y2i * y2i);
        let (yr, yt) = (y2r * y1r + y2i * y1i, y2i * y1r - y2r * y1i);
        let mi = mass * inertia;
        // p' = pt + phi y11, q' = qt + phi y22, r' = rt + phi yr, t' = tt + phi yt in the block
        // values of eq. 12.4
        let pq = [pt * qt, pt * y22 + qt * y11, y11 * y22];
        let rr = [rt * rt, 2.0 * rt * yr, yr * yr];
        let ttt = [tt * tt, 2.0 * tt * yt, yt * yt];
        let c = [
            [1.0, 0.0, 0.0],
            [mass * pt, mass * y11, 0.0],
            [inertia * qt, inertia * y22, 0.0],
            [0, 1, 2].map(|n| mi * (pq[n] + rr[n] + ttt[n])),
            [mi.sqrt() * rt, mi.sqrt() * yr, 0.0],
            [0, 1, 2].map(|n| 0.25 * mi * (2.0 * pq[n] + 6.0 * rr[n] - 2.0 * ttt[n])),
        ]
        .map(|row| row.map(|x| inv * x));
        RankOneTilt { c, kappa }
    }

    /// The four-tilt coefficients of eqs. 13.2-13.3 (galerkin.md §23.3) equal the scalar form
    /// the operator used before, tilt by tilt, to the bit: own shares with and without the
    /// cross-covariance (level-1 and level-0 rows), the tilts of a basis's tests (so a 2 %
    /// error in any coefficient fails).
    #[test]
    fn four_tilt_rank_one_coefficients_equal_the_scalar_ones() {
        let (bi, _, el) = level_one_pair(7, 3, 0.9);
        let w = el.partner.unwrap();
        let (m, i) = (el.mass, el.inertia);
        let rates = &el.tests.rates;
        assert!(rates.len() > 8);
        let (mut checked, mut nonzero) = (0, 0);
        for a in [0, 5, bi.n() / 2 + 3, bi.n() - 1] {
            let (ti, ri) = bi.temperatures(a);
            let (g1, g2) = (ti / bi.mass, ri / bi.inertia);
            let g = [g1, g2, 0.0, 0.0, bi.correlation(a) * (g1 * g2).sqrt(), 0.0];
            let own = el.gain.at(&g).tangential;
            for chunk in rates.chunks(4) {
                let rate = |l: usize| chunk[l.min(chunk.len() - 1)];
                let qa = L4([0, 1, 2, 3].map(|l| rate(l).0));
                let qb = L4([0, 1, 2, 3].map(|l| rate(l).1));
                let (c4, k4) = rank_one_tilt_lanes(own, &w, qa, qb, m, i);
                for (l, &(qa, qb)) in chunk.iter().enumerate() {
                    let want = rank_one_tilt_before(own, &w, qa, qb, m, i);
                    let got = rank_one_tilt(own, &w, qa, qb, m, i);
                    let lane = c4.map(|r| r.map(|x| x.0[l].to_bits()));
                    let bits = |t: &RankOneTilt| t.c.map(|r| r.map(f64::to_bits));
                    assert_eq!(lane, bits(&want), "row {a}");
                    assert_eq!(bits(&got), bits(&want), "row {a}");
                    assert_eq!(k4.0[l].to_bits(), want.kappa.to_bits());
                    if want.c[3][0] != 0.0 && want.kappa != 0.0 {
                        nonzero += 1;
                    }
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 4 * rates.len());
        // the tilts are not trivial: kappa and the x y coefficient seen at most of them
        assert!(2 * nonzero > checked, "{nonzero} of {checked}");
    }
}
