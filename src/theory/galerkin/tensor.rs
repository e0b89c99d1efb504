//! The collision tensor of a pair of species, derived exactly from the one collision rule
//! (derivations/galerkin.md §3, eqs. 3.1-3.8).
//!
//! `T[A][B][psi] = n_j sigma_ij^2 int phi_A(i) phi_B(j) Theta(g.sigma_hat)(g.sigma_hat)
//! [psi(i') - psi(i)]`, A over species i's trial functions, B over species j's, psi over
//! species i's test functions: the production of `<psi>_i` is `sum_AB a_A b_B T[A][B][psi]`.
//! Both factors are Gaussians and the rule is linear, so each element is a closed form
//! ([`super::gauss::moment`], eq. 3.5).

use super::basis::{Basis, TestFn};
use super::correlated::CorrelatedElements;
use super::element::PairElements;
use super::gauss::{collision_map, moment_blocks, Blocks, M12, V12};
use super::merged::{moment_merged, Merged};
use super::orientation::{chi_form, M6};
use crate::collision::PairRule;
use rayon::prelude::*;

/// The full tensor of a pair (eq. 3.1), stored `[A][B][psi]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PairTensor {
    /// N_i.
    pub ni: usize,
    /// N_j.
    pub nj: usize,
    /// Values, `((A * nj) + B) * ni + psi`.
    pub data: Vec<f64>,
}

/// A test function of species i as Gaussian exponent and quadratic forms in the pair's
/// coordinates, before (`loss`) and after (`gain`, composed with the map L) the collision
/// (eq. 3.4): in the blocks of eq. 3.9 (`blocks`, `None` for an orientation test, whose form
/// chi couples v_x with omega_x) and as full matrices (for the correlated trials of eq. 8.1,
/// whose covariance leaves those blocks too; eq. 8.6). The quartic test of eq. 18.1 is a sum
/// of four such terms (eq. 18.5), each `(coefficient, exponent, forms)`.
struct TestForms {
    blocks: Option<[(Blocks, Vec<Blocks>); 2]>,
    merged: [Vec<(f64, Merged, Vec<Merged>)>; 2],
}

fn diag_block(first: usize, value: f64) -> M12 {
    let mut m = M12::zeros();
    for a in first..first + 3 {
        m[(a, a)] = value;
    }
    m
}

/// A form of species i's 6 coordinates as a form of the pair's 12 (species i first).
fn embed(a: &M6) -> M12 {
    let mut m = M12::zeros();
    m.fixed_view_mut::<6, 6>(0, 0).copy_from(a);
    m
}

impl TestForms {
    fn new(t: &TestFn, b: &Basis, l: &M12) -> Self {
        let q = diag_block(0, t.a * b.mass) + diag_block(3, t.b * b.inertia);
        let chi = embed(&chi_form(b.mass, b.inertia));
        let mut forms = Vec::new();
        if t.ex == 1 {
            forms.push(diag_block(0, 0.5 * b.mass));
        }
        if t.ey == 1 {
            forms.push(diag_block(3, 0.5 * b.inertia));
        }
        if t.ec == 1 {
            forms.push(chi);
            forms.push(chi);
        }
        let terms: Vec<(f64, M12, Vec<M12>)> = if t.ec == 2 {
            // eq. 18.5: exp(+-lambda chi) is the exponent Q -+ 2 lambda A_chi
            let lam2 = t.lambda * t.lambda;
            let k = 24.0;
            vec![
                (0.5 * k, q - chi * (2.0 * t.lambda), vec![]),
                (0.5 * k, q + chi * (2.0 * t.lambda), vec![]),
                (-k, q, vec![]),
                (-0.5 * k * lam2, q, vec![chi, chi]),
            ]
        } else {
            vec![(1.0, q, forms)]
        };
        let after = |m: &M12| l.transpose() * m * l;
        let side = |gain: bool| -> Vec<(f64, Merged, Vec<Merged>)> {
            terms
                .iter()
                .map(|(k, q, f)| {
                    let map = |m: &M12| merge(&if gain { after(m) } else { *m });
                    (*k, map(q), f.iter().map(map).collect())
                })
                .collect()
        };
        let merged = [side(true), side(false)];
        let blocks = (t.ec == 0).then(|| {
            let blocks = |m: &M12| Blocks::of(m).expect("L keeps the blocks of eq. 3.9");
            let (q, f) = (&terms[0].1, &terms[0].2);
            [
                (
                    blocks(&after(q)),
                    f.iter().map(|m| blocks(&after(m))).collect(),
                ),
                (blocks(q), f.iter().map(blocks).collect()),
            ]
        });
        TestForms { blocks, merged }
    }
}

fn merge(m: &M12) -> Merged {
    Merged::of(m).expect("L, chi and the trials keep the blocks of eq. 8.7")
}

/// A factor of the pair's covariance: block diagonal in the two species (eq. 8.6), in the
/// merged blocks of eq. 8.7.
fn pair_factor(fi: &M6, fj: &M6) -> Merged {
    let mut f = M12::zeros();
    f.fixed_view_mut::<6, 6>(0, 0).copy_from(fi);
    f.fixed_view_mut::<6, 6>(6, 6).copy_from(fj);
    merge(&f)
}

impl PairTensor {
    /// Derive the tensor of species i (basis `bi`) colliding with j (basis `bj`, density
    /// `n_j`) by the rule (eq. 3.5): by the marginals of the colliding particle (eqs. 6.2-6.6,
    /// [`PairElements`]) when the map allows it, else by [`Self::derive_general`]. Parallel
    /// over A, each element independent: the same numbers for any number of threads.
    pub fn derive(bi: &Basis, bj: &Basis, rule: &PairRule, sigma_ij: f64, n_j: f64) -> Self {
        let (ni, nj) = (bi.n(), bj.n());
        let mut data = vec![0.0; ni * nj * ni];
        if let Some(el) = PairElements::for_pair(bi, bj, rule, sigma_ij, n_j) {
            data.par_chunks_mut(ni).enumerate().for_each(|(ab, out)| {
                let g = PairElements::variances(bi, bj, ab / nj, ab % nj);
                el.elements(&g, out);
            });
        } else if let Some(el) = CorrelatedElements::new(bi, rule, sigma_ij, n_j) {
            // orientation levels (§8): the correlated marginals of eqs. 12.1-12.6; where the
            // elements do not see the partner's correlation its levels repeat level 0
            let level = bj.res.isotropic_n();
            let blind = el.partner_orientation_blind();
            data.par_chunks_mut(ni).enumerate().for_each(|(ab, out)| {
                if !(blind && ab % nj >= level) {
                    el.elements_dispatched(bi, bj, ab / nj, ab % nj, out);
                }
            });
            if blind {
                for a in 0..ni {
                    for b in level..nj {
                        let from = (a * nj + b % level) * ni;
                        data.copy_within(from..from + ni, (a * nj + b) * ni);
                    }
                }
            }
        } else {
            return Self::derive_general(bi, bj, rule, sigma_ij, n_j);
        }
        PairTensor { ni, nj, data }
    }

    /// [`Self::derive`] by the general block form (eqs. 3.5-3.9, [`moment_blocks`]).
    pub fn derive_general(
        bi: &Basis,
        bj: &Basis,
        rule: &PairRule,
        sigma_ij: f64,
        n_j: f64,
    ) -> Self {
        let (ni, nj) = (bi.n(), bj.n());
        let l = collision_map(rule);
        let tests: Vec<TestForms> = bi.tests.iter().map(|t| TestForms::new(t, bi, &l)).collect();
        let pre = n_j * sigma_ij * sigma_ij * 4.0 * std::f64::consts::PI;
        let mut data = vec![0.0; ni * nj * ni];
        data.par_chunks_mut(nj * ni)
            .enumerate()
            .for_each(|(a, block)| {
                let (ti, ri) = bi.temperatures(a);
                for bb in 0..nj {
                    let (tj, rj) = bj.temperatures(bb);
                    let var = V12::from_fn(|r, _| match r / 3 {
                        0 => ti / bi.mass,
                        1 => ri / bi.inertia,
                        2 => tj / bj.mass,
                        _ => rj / bj.inertia,
                    });
                    let correlated = bi.correlation(a) != 0.0 || bj.correlation(bb) != 0.0;
                    // the +-rho members (eq. 8.1): by the mirror symmetry through a plane
                    // containing sigma_hat (eq. 8.6) the sign of i's member can be fixed, and
                    // j's matters only if both are correlated
                    let factors: Vec<Merged> =
                        if bi.correlation(a) != 0.0 && bj.correlation(bb) != 0.0 {
                            vec![
                                pair_factor(&bi.factor(a, 1.0), &bj.factor(bb, 1.0)),
                                pair_factor(&bi.factor(a, 1.0), &bj.factor(bb, -1.0)),
                            ]
                        } else {
                            vec![pair_factor(&bi.factor(a, 1.0), &bj.factor(bb, 1.0))]
                        };
                    for (psi, t) in tests.iter().enumerate() {
                        let f = |s: usize| match (&t.blocks, correlated) {
                            (Some(blk), false) => {
                                let forms: Vec<&Blocks> = blk[s].1.iter().collect();
                                moment_blocks(&var, &blk[s].0, &forms).expect("Q >= 0 (eq. 3.6)")
                            }
                            _ => {
                                let term = |(k, q, f): &(f64, Merged, Vec<Merged>)| {
                                    let forms: Vec<&Merged> = f.iter().collect();
                                    let sum: f64 = factors
                                        .iter()
                                        .map(|fac| {
                                            moment_merged(fac, q, &forms)
                                                .expect("1 + F^T Q F > 0 (eqs. 3.6, 18.3)")
                                        })
                                        .sum();
                                    k * (sum / factors.len() as f64)
                                };
                                t.merged[s].iter().map(term).sum()
                            }
                        };
                        block[bb * ni + psi] = pre * (f(0) - f(1));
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
