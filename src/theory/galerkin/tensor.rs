//! The collision tensor of a pair of species, derived from the one collision rule by the fixed
//! quadrature of [`super::quadrature`] (derivations/galerkin.md eqs. 3.2, 4.4).
//!
//! `T[A][B][psi] = n_j sigma_ij^2 int phi_A(i) phi_B(j) Theta(g.sigma_hat)(g.sigma_hat)
//! [psi(i') - psi(i)]`, A over species i's trial functions, B over species j's, psi over
//! species i's test functions: the production of `<psi>_i` is `sum_AB a_A b_B T[A][B][psi]`.

use super::basis::Basis;
use super::quadrature::{pair_point, point_set, test_change, Side};
use crate::collision::PairRule;
use rayon::prelude::*;

/// The full tensor of a pair (eq. 3.2), stored `[A][B][psi]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PairTensor {
    /// N_i.
    pub ni: usize,
    /// N_j.
    pub nj: usize,
    /// Values, `((A * nj) + B) * ni + psi`.
    pub data: Vec<f64>,
}

/// Prefactor `n_j sigma_ij^2 (int Lambda_k)(int Lambda_l) / Q` of the rule's points (eq. 4.4).
fn prefactor(i: Side, j: Side, k: usize, l: usize, n_j: f64, sigma_ij: f64, q: usize) -> f64 {
    n_j * sigma_ij * sigma_ij * i.basis.hat_mass(k) * j.basis.hat_mass(l) / q as f64
}

impl PairTensor {
    /// Derive the tensor of species i colliding with j (density `n_j`) by the rule (eq. 4.4),
    /// with Q = `i.basis.res.points` points per pair of hats. Parallel over i's hats, each
    /// block summed in a fixed order: independent of the number of threads.
    pub fn derive(i: Side, j: Side, rule: &PairRule, n_j: f64) -> Self {
        let (bi, bj) = (i.basis, j.basis);
        let (ni, nj) = (bi.n(), bj.n());
        let (npi, npj) = (bi.np(), bj.np());
        let sigma_ij = 0.5 * (i.species.sigma + j.species.sigma);
        let q = bi.res.points;
        let mut data = vec![0.0; ni * nj * ni];
        data.par_chunks_mut(npi * nj * ni)
            .enumerate()
            .for_each(|(k, block)| {
                let mut li = vec![0.0; npi];
                let mut lj = vec![0.0; npj];
                let mut dpsi = vec![(0usize, 0.0f64); 4 * npi];
                for l in 0..bj.k() {
                    let pre = prefactor(i, j, k, l, n_j, sigma_ij, q);
                    for cp in &point_set(q, (k * bj.k() + l) * q) {
                        let pt = pair_point(i, j, rule, k, l, cp);
                        bi.laguerre_at(pt.xi, &mut li);
                        bj.laguerre_at(pt.xj, &mut lj);
                        let m = test_change(bi, &pt, &mut dpsi);
                        let w = pre * pt.weight;
                        for (p, lp) in li.iter().enumerate() {
                            for (qq, lq) in lj.iter().enumerate() {
                                let c = w * lp * lq;
                                let base = (p * nj + l * npj + qq) * ni;
                                for &(s, v) in &dpsi[..m] {
                                    block[base + s] += c * v;
                                }
                            }
                        }
                    }
                }
            });
        PairTensor { ni, nj, data }
    }

    /// The production `P[psi] = sum_AB a_A b_B T[A][B][psi]` (eq. 3.2).
    pub fn production(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.ni];
        for (ia, &aa) in a.iter().enumerate() {
            if aa == 0.0 {
                continue;
            }
            for (ib, &bb) in b.iter().enumerate() {
                let c = aa * bb;
                if c == 0.0 {
                    continue;
                }
                let row = &self.data[(ia * self.nj + ib) * self.ni..][..self.ni];
                out.iter_mut().zip(row).for_each(|(o, t)| *o += c * t);
            }
        }
        out
    }

    /// `L[A][psi] = sum_B T[A][B][psi] b_B`: the linear operator on species i at fixed j (eq. 5.1).
    pub fn contract_partner(&self, b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.ni * self.ni];
        for ia in 0..self.ni {
            let dst = &mut out[ia * self.ni..][..self.ni];
            for (ib, &bb) in b.iter().enumerate() {
                let row = &self.data[(ia * self.nj + ib) * self.ni..][..self.ni];
                dst.iter_mut().zip(row).for_each(|(o, t)| *o += bb * t);
            }
        }
        out
    }

    /// `M[B][psi] = sum_A a_A T[A][B][psi]` (the other slot, for the host's Jacobian, eq. 3.5).
    pub fn contract_self(&self, a: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.nj * self.ni];
        for (ia, &aa) in a.iter().enumerate() {
            if aa == 0.0 {
                continue;
            }
            for ib in 0..self.nj {
                let row = &self.data[(ia * self.nj + ib) * self.ni..][..self.ni];
                let dst = &mut out[ib * self.ni..][..self.ni];
                dst.iter_mut().zip(row).for_each(|(o, t)| *o += aa * t);
            }
        }
        out
    }
}

/// The operator `L[A][psi]` of species i colliding with a fixed partner j whose trial
/// coefficients are `b` (eq. 5.1), computed point by point (the partner's Laguerre sum first),
/// without forming the full tensor: cost K_i K_j Q points instead of the tensor's (P+1)^2-fold
/// accumulation. Equals `PairTensor::derive(..).contract_partner(b)` up to rounding.
pub fn contracted_operator(i: Side, j: Side, rule: &PairRule, n_j: f64, b: &[f64]) -> Vec<f64> {
    let (bi, bj) = (i.basis, j.basis);
    let ni = bi.n();
    let (npi, npj) = (bi.np(), bj.np());
    let sigma_ij = 0.5 * (i.species.sigma + j.species.sigma);
    let q = bi.res.points;
    let mut out = vec![0.0; ni * ni];
    out.par_chunks_mut(npi * ni)
        .enumerate()
        .for_each(|(k, block)| {
            let mut li = vec![0.0; npi];
            let mut lj = vec![0.0; npj];
            let mut dpsi = vec![(0usize, 0.0f64); 4 * npi];
            for l in 0..bj.k() {
                let bl = &b[l * npj..(l + 1) * npj];
                if bl.iter().all(|&c| c == 0.0) {
                    continue;
                }
                let pre = prefactor(i, j, k, l, n_j, sigma_ij, q);
                for cp in &point_set(q, (k * bj.k() + l) * q) {
                    let pt = pair_point(i, j, rule, k, l, cp);
                    bi.laguerre_at(pt.xi, &mut li);
                    bj.laguerre_at(pt.xj, &mut lj);
                    let wj: f64 = lj.iter().zip(bl).map(|(x, y)| x * y).sum();
                    let m = test_change(bi, &pt, &mut dpsi);
                    let w = pre * pt.weight * wj;
                    for (p, lp) in li.iter().enumerate() {
                        let c = w * lp;
                        let base = p * ni;
                        for &(s, v) in &dpsi[..m] {
                            block[base + s] += c * v;
                        }
                    }
                }
            }
        });
    out
}

/// Convenience: the basis of both sides for a one-species (host-host) tensor.
pub fn self_side<'a>(basis: &'a Basis, species: &'a crate::model::Species) -> Side<'a> {
    Side { basis, species }
}
