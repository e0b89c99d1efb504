//! The engine of §3 for the sixth-degree form (derivations/sonine.md eqs. 3.13-3.14): productions
//! of the moments psi of eq. 2.9 with the cumulants of both species, derived from the rule.
//!
//! `P_ij[psi] = n_j sigma_ij^2 4 pi sqrt(2 s) E[u Theta(u) (psi(Y') - psi(Y)) (1 + phi_i + phi_j)]`:
//! eq. 3.5 with the bilinear terms `phi_i phi_j` dropped (level 1, eq. 4.4), so that a row has
//! `1 + 2 n` terms (eq. 3.13); [`SixthTable::derive_quadratic`] adds the `n^2` bilinear ones
//! (eq. 3.14). Same map, scaled state and Gaussian moments as [`crate::theory::sonine::engine`].

use super::super::engine::{post_collision_state, scaled_state};
use super::super::mpoly::{expect_product, MPoly, Moments, ParamPoly, NP};
use super::form::{correction_polys, moment_polys, Form};
use crate::model::{PairCoefficients, Species};
use std::f64::consts::PI;

/// Production table of species i's moments by collisions with j (eq. 3.13): the linear terms,
/// and with [`SixthTable::derive_quadratic`] also the bilinear ones (eq. 3.14).
#[derive(Debug, Clone)]
pub struct SixthTable {
    /// The form the table was derived for.
    pub form: Form,
    /// `table[psi][term]`, terms `1, phi_k^(i) (k < n), phi_l^(j) (l < n)` and, if the table is
    /// quadratic, `phi_k^(i) phi_l^(j)` at `1 + 2n + n k + l`.
    pub table: Vec<Vec<ParamPoly>>,
    /// Whether the bilinear terms are in the table.
    pub quadratic: bool,
    prefactor: f64,
    inv_m: [f64; 2],
    inv_inertia: [f64; 2],
}

/// Values of every term at one temperature point, `v[psi][term]` (prefactor included).
#[derive(Debug, Clone, PartialEq)]
pub struct SixthTerms {
    /// Number of cumulants per species.
    pub n: usize,
    /// Whether the bilinear terms are present (level 2).
    pub quadratic: bool,
    /// `v[psi][term]`.
    pub v: Vec<Vec<f64>>,
}

impl SixthTable {
    /// Derive from the rule (unit diameters, eq. 3.12), species `si` colliding with `sj` at
    /// density `n_j`.
    pub fn derive(
        si: &Species,
        sj: &Species,
        pair: &PairCoefficients,
        n_j: f64,
        form: Form,
    ) -> Self {
        Self::derive_with(si, sj, pair, n_j, form, false)
    }

    /// As [`SixthTable::derive`] with the bilinear terms `E[d phi_k^(i) phi_l^(j)]` as well
    /// (eq. 3.14: the exact production of the form, level 2).
    pub fn derive_quadratic(
        si: &Species,
        sj: &Species,
        pair: &PairCoefficients,
        n_j: f64,
        form: Form,
    ) -> Self {
        Self::derive_with(si, sj, pair, n_j, form, true)
    }

    fn derive_with(
        si: &Species,
        sj: &Species,
        pair: &PairCoefficients,
        n_j: f64,
        form: Form,
        quadratic: bool,
    ) -> Self {
        let n = form.n();
        let (ui, uj) = (Species { sigma: 1.0, ..*si }, Species { sigma: 1.0, ..*sj });
        let y = scaled_state();
        let (ci_post, wi_post) = post_collision_state(si, sj, pair, &y);
        let gain = moment_polys(&ci_post, &wi_post, n);
        let loss = moment_polys(&y[0..3], &y[6..9], n);
        let phi_i = correction_polys(&y[0..3], &y[6..9], n);
        let phi_j = correction_polys(&y[3..6], &y[9..12], n);
        // highest total degree of psi (6) + of phi (6) + the weight's u
        let mom = Moments::new(6 + 12 + 4);
        let one = MPoly::constant(1.0);
        let table = (0..n + 2)
            .map(|k| {
                let d = gain[k].sub(&loss[k]).pruned();
                let mut row: Vec<ParamPoly> = std::iter::once(&one)
                    .chain(phi_i.iter())
                    .chain(phi_j.iter())
                    .map(|p| expect_product(&[&d, p], &mom))
                    .collect();
                if quadratic {
                    for pi in &phi_i {
                        let dp = d.mul(pi).pruned();
                        for pj in &phi_j {
                            row.push(expect_product(&[&dp, pj], &mom));
                        }
                    }
                }
                row
            })
            .collect();
        let sigma_ij = 0.5 * (si.sigma + sj.sigma);
        SixthTable {
            form,
            table,
            quadratic,
            prefactor: n_j * sigma_ij * sigma_ij * 4.0 * PI,
            inv_m: [1.0 / si.mass, 1.0 / sj.mass],
            inv_inertia: [1.0 / ui.inertia(), 1.0 / uj.inertia()],
        }
    }

    /// Every term at temperatures `(T_i^tr, T_i^rot, T_j^tr, T_j^rot)` (eq. 3.3).
    pub fn terms(&self, ti_tr: f64, ti_rot: f64, tj_tr: f64, tj_rot: f64) -> SixthTerms {
        let ai = ti_tr * self.inv_m[0];
        let aj = tj_tr * self.inv_m[1];
        let bi = ti_rot * self.inv_inertia[0];
        let bj = tj_rot * self.inv_inertia[1];
        let s = ai + aj;
        let x: [f64; NP] = [ai / s, aj / s, bi / s, bj / s].map(f64::sqrt);
        let pw = Powers::new(x);
        let f = self.prefactor * (2.0 * s).sqrt();
        SixthTerms {
            n: self.form.n(),
            quadratic: self.quadratic,
            v: self
                .table
                .iter()
                .map(|row| row.iter().map(|p| f * pw.eval(p)).collect())
                .collect(),
        }
    }
}

/// Largest parameter exponent magnitude of the sixth-degree tables (the bilinear terms reach
/// beyond the fourth-degree engine's [`super::super::mpoly::PMAX`]).
const PMAX6: usize = 40;

/// Powers `x^n`, `|n| <= PMAX6`, of the four parameters.
struct Powers {
    pw: Vec<[f64; 2 * PMAX6 + 1]>,
}

impl Powers {
    fn new(x: [f64; NP]) -> Self {
        let pw = x
            .iter()
            .map(|&x| {
                let mut p = [0.0; 2 * PMAX6 + 1];
                p[PMAX6] = 1.0;
                for n in 1..=PMAX6 {
                    p[PMAX6 + n] = p[PMAX6 + n - 1] * x;
                    p[PMAX6 - n] = p[PMAX6 - n + 1] / x;
                }
                p
            })
            .collect();
        Powers { pw }
    }
    fn eval(&self, p: &ParamPoly) -> f64 {
        let g = |k: usize, n: i8| self.pw[k][(PMAX6 as isize + n as isize) as usize];
        p.terms
            .iter()
            .map(|(e, c)| c * g(0, e[0]) * g(1, e[1]) * g(2, e[2]) * g(3, e[3]))
            .sum()
    }
}

impl SixthTerms {
    /// `P[psi_r]` with the cumulants `ai` (species i) and `aj` (species j), corrections scaled
    /// by `lambda` (continuation): linear, plus the bilinear terms if the table has them.
    pub fn production(&self, r: usize, ai: &[f64], aj: &[f64], lambda: f64) -> f64 {
        let row = &self.v[r];
        let n = self.n;
        let mut s = 0.0;
        for k in 0..n {
            s += ai[k] * row[1 + k] + aj[k] * row[1 + n + k];
        }
        if row.len() > 1 + 2 * n {
            for k in 0..n {
                for l in 0..n {
                    s += ai[k] * aj[l] * row[1 + 2 * n + n * k + l];
                }
            }
        }
        row[0] + lambda * s
    }

    /// `P[psi_r]` without the bilinear terms (level 1, eq. 4.4), whatever the table holds.
    pub fn production_linear(&self, r: usize, ai: &[f64], aj: &[f64], lambda: f64) -> f64 {
        let row = &self.v[r];
        let n = self.n;
        let mut s = 0.0;
        for k in 0..n {
            s += ai[k] * row[1 + k] + aj[k] * row[1 + n + k];
        }
        row[0] + lambda * s
    }
}
