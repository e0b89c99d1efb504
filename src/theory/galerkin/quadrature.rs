//! The fixed deterministic quadrature rule of the pair collision integrals
//! (derivations/galerkin.md §4).
//!
//! Points: the Halton sequence in the first 12 prime bases (eq. 4.1; a low-discrepancy
//! sequence with no seed: the answer is a function of Q only). Each point is mapped (eq. 4.2) to two
//! velocities (normals by the inverse distribution function, scaled by `(T_ref^tr/m)^{1/2}`), two spin magnitudes (s drawn
//! from the hat's triangular density by its inverse distribution function) and two uniform
//! spin directions; `sigma_hat` is `sign(g_z) z` with weight `2 pi |g_z|` (eq. 4.3: the
//! integrand is invariant under a common rotation, and the two hemispheres of `+-z` give one
//! approaching pair).

use super::basis::Basis;
use crate::collision::{PairRule, Vec3};
use crate::model::Species;
use statrs::function::erf::erf_inv;
use std::f64::consts::PI;

/// Dimension of the rule: 6 normals, 2 x (hat position + 2 direction angles).
pub const DIM: usize = 12;

/// A point of the rule mapped to the parts that do not depend on the pair of hats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanonicalPoint {
    /// Standard normals of particle i's velocity.
    pub ni: Vec3,
    /// Standard normals of particle j's velocity.
    pub nj: Vec3,
    /// Uniform for particle i's position inside its hat.
    pub ri: f64,
    /// Uniform for particle j's.
    pub rj: f64,
    /// Direction of omega_i.
    pub di: Vec3,
    /// Direction of omega_j.
    pub dj: Vec3,
}

/// Bases of the Halton sequence (eq. 4.1): the first 12 primes, the smallest (best
/// distributed) for the velocities.
pub const BASES: [u64; DIM] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];

/// Radical inverse of `n` in base `b`.
#[inline]
fn radical_inverse(mut n: u64, b: u64) -> f64 {
    let inv = 1.0 / b as f64;
    let (mut f, mut r) = (inv, 0.0);
    while n > 0 {
        r += (n % b) as f64 * f;
        n /= b;
        f *= inv;
    }
    r
}

/// Points `offset + 1 ..= offset + q` of the Halton sequence (eq. 4.1), mapped (eq. 4.2): normals by the
/// inverse distribution function `2^{1/2} erf^{-1}(2t - 1)`, directions by `z = 2t - 1` and an
/// azimuth. Each pair of hats takes its own consecutive segment of the one sequence (eq. 4.4),
/// so the union over pairs is the sequence's first `K_i K_j Q` points.
pub fn point_set(q: usize, offset: usize) -> Vec<CanonicalPoint> {
    let clamp = |t: f64| t.clamp(1e-16, 1.0 - 1e-16);
    (offset + 1..=offset + q)
        .map(|n| {
            let t: [f64; DIM] = std::array::from_fn(|d| clamp(radical_inverse(n as u64, BASES[d])));
            let nrm = |t: f64| std::f64::consts::SQRT_2 * erf_inv(2.0 * t - 1.0);
            let dir = |a: f64, b: f64| {
                let z = 2.0 * a - 1.0;
                let s = (1.0 - z * z).max(0.0).sqrt();
                Vec3::new(s * (2.0 * PI * b).cos(), s * (2.0 * PI * b).sin(), z)
            };
            CanonicalPoint {
                ni: Vec3::new(nrm(t[0]), nrm(t[2]), nrm(t[4])),
                nj: Vec3::new(nrm(t[1]), nrm(t[3]), nrm(t[5])),
                ri: t[6],
                rj: t[9],
                di: dir(t[7], t[8]),
                dj: dir(t[10], t[11]),
            }
        })
        .collect()
}

/// s inside hat `k`, from a uniform `r`, by the inverse distribution function of the hat's
/// (normalised) triangular density (eq. 4.2).
#[inline]
pub fn hat_position(b: &Basis, k: usize, r: f64) -> f64 {
    let h = b.h;
    let last = b.k() - 1;
    if k == 0 {
        b.node(1) - h * (1.0 - r).sqrt()
    } else if k == last {
        b.node(last - 1) + h * r.sqrt()
    } else if r < 0.5 {
        b.node(k - 1) + h * (2.0 * r).sqrt()
    } else {
        b.node(k + 1) - h * (2.0 * (1.0 - r)).sqrt()
    }
}

/// A species' mechanical parameters and basis, for the quadrature.
#[derive(Debug, Clone, Copy)]
pub struct Side<'a> {
    /// The basis.
    pub basis: &'a Basis,
    /// The species.
    pub species: &'a Species,
}

/// One evaluated quadrature point of a pair of hats: particle i before and after, particle j
/// before, and the weight `2 pi |g_z|` (eq. 4.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairPoint {
    /// x of i before.
    pub xi: f64,
    /// s of i before.
    pub ui: f64,
    /// x of i after.
    pub xi_post: f64,
    /// s of i after.
    pub ui_post: f64,
    /// x of j before.
    pub xj: f64,
    /// `2 pi |g.z|`.
    pub weight: f64,
}

/// Evaluate one point for hats `k` (species i) and `l` (species j) with the collision rule.
#[inline]
pub fn pair_point(
    i: Side,
    j: Side,
    rule: &PairRule,
    k: usize,
    l: usize,
    p: &CanonicalPoint,
) -> PairPoint {
    let (bi, bj) = (i.basis, j.basis);
    let (mi, mj) = (i.species.mass, j.species.mass);
    let (ii, ij) = (i.species.inertia(), j.species.inertia());
    let ui = hat_position(bi, k, p.ri);
    let uj = hat_position(bj, l, p.rj);
    let mut vi = p.ni * (bi.t_tr / mi).sqrt();
    let mut vj = p.nj * (bj.t_tr / mj).sqrt();
    let mut wi = p.di * (ui.exp_m1() * (2.0 * bi.t_rot / ii).sqrt());
    let mut wj = p.dj * (uj.exp_m1() * (2.0 * bj.t_rot / ij).sqrt());
    let xi = 0.5 * mi * vi.norm_squared() / bi.t_tr;
    let xj = 0.5 * mj * vj.norm_squared() / bj.t_tr;
    let gz = vi.z - vj.z;
    let sh = Vec3::new(0.0, 0.0, if gz >= 0.0 { 1.0 } else { -1.0 });
    rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
    let xi_post = 0.5 * mi * vi.norm_squared() / bi.t_tr;
    let ui_post = (0.5 * ii * wi.norm_squared() / bi.t_rot).sqrt().ln_1p();
    PairPoint {
        xi,
        ui,
        xi_post,
        ui_post,
        xj,
        weight: 2.0 * PI * gz.abs(),
    }
}

/// The change of every test function of species i at a point (eq. 3.2): at most 4 (P + 1)
/// entries `(psi index, psi(post) - psi(pre))`, written into `out`; returns how many.
#[inline]
pub fn test_change(b: &Basis, pt: &PairPoint, out: &mut [(usize, f64)]) -> usize {
    let np = b.np();
    let mut n = 0;
    for (x, u, sign) in [(pt.xi_post, pt.ui_post, 1.0), (pt.xi, pt.ui, -1.0)] {
        for (k, lam) in b.hats_at(u) {
            if lam == 0.0 {
                continue;
            }
            let mut xp = sign * lam;
            for pp in 0..np {
                out[n] = (b.idx(k, pp), xp);
                n += 1;
                xp *= x;
            }
        }
    }
    n
}
