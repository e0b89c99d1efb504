//! The Sonine form extended to sixth degree (derivations/sonine.md §2, eqs. 2.7-2.10): the
//! correction polynomials phi_k, the moments psi whose balances fix them, and the Maxwellian
//! averages that turn `<psi>` into a linear function of the cumulants (derived by Gaussian
//! expectation here, not typed in).

use super::super::mpoly::{MPoly, NI, NV};
use statrs::function::gamma::gamma;
use std::f64::consts::PI;

/// The cumulants of the extended form, in this order (eq. 2.7): the fourth-degree ones of
/// eq. 2.1, then `a30` (S3(c^2)), `a03` (S3(w^2)), `a21` (S2(c^2) S1(w^2)), `a12`
/// (S1(c^2) S2(w^2)), then the sixth-degree orientation cumulants `bc` (B L1(c^2)) and
/// `bw` (B L1(w^2)), with `L1(x) = 7/2 - x` (eq. 2.8).
pub const NAMES: [&str; NC] = [
    "a20", "a02", "a11", "b", "a30", "a03", "a21", "a12", "bc", "bw",
];
/// Number of cumulants of the full sixth-degree form.
pub const NC: usize = 10;

/// Which cumulants are kept (the others are zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Form {
    /// The fourth-degree form of eq. 2.1 (today's levels), for the reduction check.
    Fourth,
    /// Plus the four isotropic sixth-degree cumulants a30, a03, a21, a12.
    SixthIsotropic,
    /// Plus the two sixth-degree orientation cumulants bc, bw as well.
    Sixth,
}

impl Form {
    /// Number of cumulants kept (the first `n` of [`NAMES`]).
    pub fn n(self) -> usize {
        match self {
            Form::Fourth => 4,
            Form::SixthIsotropic => 8,
            Form::Sixth => 10,
        }
    }
}

/// The moments psi (eq. 2.9): `c^2, w^2` (temperatures) and then one moment per cumulant, in
/// the order of [`NAMES`]: `c^4, w^4, c^2 w^2, B, c^6, w^6, c^4 w^2, c^2 w^4, B c^2, B w^2`.
/// `DEG[k] = (n, k)`: psi is of degree 2n in c and 2k in w (eq. 4.1).
pub const DEG: [(u8, u8); NC + 2] = [
    (1, 0),
    (0, 1),
    (2, 0),
    (0, 2),
    (1, 1),
    (1, 1),
    (3, 0),
    (0, 3),
    (2, 1),
    (1, 2),
    (2, 1),
    (1, 2),
];

fn dot3(a: &[MPoly], b: &[MPoly]) -> MPoly {
    let mut s = MPoly::zero();
    for k in 0..3 {
        s.add_scaled(&a[k].mul(&b[k]), 1.0);
    }
    s
}

struct Invariants {
    c2: MPoly,
    w2: MPoly,
    bb: MPoly,
}

fn invariants(c: &[MPoly], w: &[MPoly]) -> Invariants {
    let c2 = dot3(c, c);
    let w2 = dot3(w, w);
    let cw = dot3(c, w);
    let bb = cw.mul(&cw).sub(&c2.mul(&w2).scale(1.0 / 3.0));
    Invariants { c2, w2, bb }
}

/// The first `n` + 2 moments psi of eq. 2.9 of a species with scaled velocity `c`, spin `w`.
pub fn moment_polys(c: &[MPoly], w: &[MPoly], n: usize) -> Vec<MPoly> {
    let Invariants { c2, w2, bb } = invariants(c, w);
    let c4 = c2.mul(&c2);
    let w4 = w2.mul(&w2);
    let all = [
        c2.clone(),
        w2.clone(),
        c4.clone(),
        w4.clone(),
        c2.mul(&w2),
        bb.clone(),
        c4.mul(&c2),
        w4.mul(&w2),
        c4.mul(&w2),
        c2.mul(&w4),
        bb.mul(&c2),
        bb.mul(&w2),
    ];
    all[..n + 2].to_vec()
}

/// Sonine (associated Laguerre, index 1/2) polynomials of eq. 2.1 and eq. 2.7:
/// `S1 = 3/2 - x`, `S2 = x^2/2 - 5x/2 + 15/8`, `S3 = -x^3/6 + 7x^2/4 - 35x/8 + 35/16`.
fn sonine(order: usize, x: &MPoly) -> MPoly {
    let x2 = x.mul(x);
    match order {
        1 => MPoly::constant(1.5).sub(x),
        2 => x2
            .scale(0.5)
            .add(&x.scale(-2.5))
            .add(&MPoly::constant(15.0 / 8.0)),
        _ => x2
            .mul(x)
            .scale(-1.0 / 6.0)
            .add(&x2.scale(7.0 / 4.0))
            .add(&x.scale(-35.0 / 8.0))
            .add(&MPoly::constant(35.0 / 16.0)),
    }
}

/// The first `n` correction polynomials phi_k of eqs. 2.1 and 2.7, in the order of [`NAMES`].
/// The orientation terms carry the Laguerre polynomial of index 5/2, `L1(x) = 7/2 - x`, the one
/// orthogonal under `x^{5/2} e^{-x}` (B is an l = 2 harmonic times c^2 w^2), so that they are
/// orthogonal to B and every cumulant of eq. 2.1 keeps its moment definition (eq. 2.8).
pub fn correction_polys(c: &[MPoly], w: &[MPoly], n: usize) -> Vec<MPoly> {
    let Invariants { c2, w2, bb } = invariants(c, w);
    let l1 = |x: &MPoly| MPoly::constant(3.5).sub(x);
    let all = [
        sonine(2, &c2),
        sonine(2, &w2),
        sonine(1, &c2).mul(&sonine(1, &w2)),
        bb.clone(),
        sonine(3, &c2),
        sonine(3, &w2),
        sonine(2, &c2).mul(&sonine(1, &w2)),
        sonine(1, &c2).mul(&sonine(2, &w2)),
        bb.mul(&l1(&c2)),
        bb.mul(&l1(&w2)),
    ];
    all[..n].to_vec()
}

/// `E[p]` over independent `N(0, 1/2)` variables (all integration variables; no parameters).
pub fn gaussian_mean(p: &MPoly) -> f64 {
    let m = |n: i8| {
        if n % 2 != 0 {
            0.0
        } else {
            gamma((n as f64 + 1.0) / 2.0) / PI.sqrt()
        }
    };
    p.terms
        .iter()
        .map(|(e, c)| {
            debug_assert!(e[NI..NV].iter().all(|&x| x == 0));
            c * e[..NI].iter().map(|&n| m(n)).product::<f64>()
        })
        .sum()
}

/// Maxwellian averages of the form with `n` cumulants (eq. 2.10): `<psi_r> = m0[r] +
/// sum_k a_k m[r][k]` exactly (f is linear in the cumulants), `m0[r] = E_M[psi_r]`,
/// `m[r][k] = E_M[psi_r phi_k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateMoments {
    /// `E_M[psi_r]`.
    pub m0: Vec<f64>,
    /// `E_M[psi_r phi_k]`.
    pub m: Vec<Vec<f64>>,
}

impl StateMoments {
    /// Derive by Gaussian expectation.
    pub fn derive(n: usize) -> Self {
        let c: Vec<MPoly> = (0..3).map(|k| MPoly::var(k, 1.0)).collect();
        let w: Vec<MPoly> = (3..6).map(|k| MPoly::var(k, 1.0)).collect();
        let psi = moment_polys(&c, &w, n);
        let phi = correction_polys(&c, &w, n);
        StateMoments {
            m0: psi.iter().map(gaussian_mean).collect(),
            m: psi
                .iter()
                .map(|p| phi.iter().map(|f| gaussian_mean(&p.mul(f))).collect())
                .collect(),
        }
    }
    /// `<psi_r>` at cumulants `a`.
    pub fn mean(&self, r: usize, a: &[f64]) -> f64 {
        self.m0[r] + self.m[r].iter().zip(a).map(|(m, a)| m * a).sum::<f64>()
    }
}
