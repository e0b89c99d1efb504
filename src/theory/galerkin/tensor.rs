//! The collision tensor of a pair of species, derived exactly from the one collision rule
//! (derivations/galerkin.md §3, eqs. 3.1-3.8).
//!
//! `T[A][B][psi] = n_j sigma_ij^2 int phi_A(i) phi_B(j) Theta(g.sigma_hat)(g.sigma_hat)
//! [psi(i') - psi(i)]`, A over species i's trial functions, B over species j's, psi over
//! species i's test functions: the production of `<psi>_i` is `sum_AB a_A b_B T[A][B][psi]`.
//! Both factors are Gaussians and the rule is linear, so each element is a closed form
//! ([`super::gauss::moment`], eq. 3.5).

use super::basis::{Basis, TestFn};
use super::element::PairElements;
use super::gauss::{collision_map, moment_blocks, Blocks, M12, V12};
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
/// (eq. 3.4).
struct TestForms {
    q: [Blocks; 2],
    forms: [Vec<Blocks>; 2],
}

fn diag_block(first: usize, value: f64) -> M12 {
    let mut m = M12::zeros();
    for a in first..first + 3 {
        m[(a, a)] = value;
    }
    m
}

impl TestForms {
    fn new(t: &TestFn, b: &Basis, l: &M12) -> Self {
        let q = diag_block(0, t.a * b.mass) + diag_block(3, t.b * b.inertia);
        let mut forms = Vec::new();
        if t.ex == 1 {
            forms.push(diag_block(0, 0.5 * b.mass));
        }
        if t.ey == 1 {
            forms.push(diag_block(3, 0.5 * b.inertia));
        }
        let after = |m: &M12| l.transpose() * m * l;
        let blocks = |m: &M12| Blocks::of(m).expect("L keeps the blocks of eq. 3.9");
        TestForms {
            q: [blocks(&after(&q)), blocks(&q)],
            forms: [
                forms.iter().map(|m| blocks(&after(m))).collect(),
                forms.iter().map(blocks).collect(),
            ],
        }
    }
}

impl PairTensor {
    /// Derive the tensor of species i (basis `bi`) colliding with j (basis `bj`, density
    /// `n_j`) by the rule (eq. 3.5): by the marginals of the colliding particle (eqs. 6.2-6.6,
    /// [`PairElements`]) when the map allows it, else by [`Self::derive_general`]. Parallel
    /// over A, each element independent: the same numbers for any number of threads.
    pub fn derive(bi: &Basis, bj: &Basis, rule: &PairRule, sigma_ij: f64, n_j: f64) -> Self {
        let Some(el) = PairElements::new(bi, rule, sigma_ij, n_j) else {
            return Self::derive_general(bi, bj, rule, sigma_ij, n_j);
        };
        let (ni, nj) = (bi.n(), bj.n());
        let mut data = vec![0.0; ni * nj * ni];
        data.par_chunks_mut(ni).enumerate().for_each(|(ab, out)| {
            let g = PairElements::variances(bi, bj, ab / nj, ab % nj);
            el.elements(&g, out);
        });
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
                    for (psi, t) in tests.iter().enumerate() {
                        let f = |s: usize| {
                            let forms: Vec<&Blocks> = t.forms[s].iter().collect();
                            moment_blocks(&var, &t.q[s], &forms).expect("Q >= 0 (eq. 3.6)")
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
