//! Trial Gaussians with an axis n, anti-aligned by construction (derivations/galerkin.md
//! §20): uniaxial (eqs. 20.1-20.7) and chiral (eqs. 20.8-20.9). Uniaxial: for an axis n, v and omega independent Gaussians with
//! `Var v_n = (1 - 2 eta) T/m`, `Var v_perp = (1 + eta) T/m`, `Var omega_n = (1 + 4 eta) R/I`,
//! `Var omega_perp = (1 - 2 eta) R/I`, so that v prefers the plane perpendicular to the axis
//! along which omega prefers to point: orientation cumulant `b = -(12/5) eta^2 < 0` for one
//! member (eq. 20.2), down to the bound -3/5 as eta -> 1/2. Chiral: v and omega isotropic
//! Gaussians marginally, cross-covariance `<v_a omega_b> = c sqrt(T R/(m I)) eps_abk n_k`,
//! i.e. `<v x omega> || n`: `b = -(2/3) c^2`, `a11 = 4 c^2/9` (eq. 20.8).
//!
//! The member at a fixed axis singles out n; the impurity's problem is linear and everything
//! else in it (host, tests, rule, drift) is rotation invariant, so its elements at a fixed
//! axis equal those of the member averaged over n (eq. 20.3). At `sigma_hat = z` the element
//! then depends on n only through `mu = n . z` and is even in it: a Gauss-Legendre average
//! over `mu` in [0, 1] (eq. 20.4) of the closed form of §3 in the 7 coordinates
//! `(u, v'_i, omega'_i)` the weight and a test of species i see (eq. 20.5).

use super::axial_trial::species_forms;
pub use super::axial_trial::{
    gauss_legendre_unit, Axial, Member, ANISOTROPY, AXIS_NODES, CHIRALITY,
};
use super::basis::{Basis, TestFn};
use super::gauss::{collision_map, normal_functional, u_plus_moment, M12};
use super::orientation::{tilted_covariance, M6};
use crate::collision::PairRule;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// 7 x 7 matrix of the marginal `(u, v'_i, omega'_i)` (eq. 20.5).
type M7 = SMatrix<f64, 7, 7>;
type V7 = SVector<f64, 7>;

/// One test as terms `(coefficient, tilt index, forms)` over the distinct tilts
/// `(a, b, l)` of the tests, `exp(-a x - b y + l sum_a v_a omega_a)` (eqs. 2.4, 8.2, 18.5).
#[derive(Debug, Clone)]
struct TestTerms {
    tilts: Vec<[f64; 3]>,
    terms: Vec<Vec<(f64, usize, Vec<usize>)>>,
}

impl TestTerms {
    fn new(tests: &[TestFn], mass: f64, inertia: f64) -> Self {
        let mut tilts: Vec<[f64; 3]> = Vec::new();
        let mut at = |key: [f64; 3]| match tilts.iter().position(|&t| t == key) {
            Some(i) => i,
            None => {
                tilts.push(key);
                tilts.len() - 1
            }
        };
        // forms: 0 = x, 1 = y, 2 = chi
        let terms = tests
            .iter()
            .map(|t| {
                let q = [t.a, t.b, 0.0];
                if t.ec == 2 {
                    // eq. 18.5: 24 [(e^{l} + e^{-l})/2 - 1 - lambda^2 chi^2/2]
                    let l = t.chi_tilt(mass, inertia);
                    let lam2 = t.lambda * t.lambda;
                    let zero = at(q);
                    vec![
                        (12.0, at([q[0], q[1], l]), vec![]),
                        (12.0, at([q[0], q[1], -l]), vec![]),
                        (-24.0, zero, vec![]),
                        (-12.0 * lam2, zero, vec![2, 2]),
                    ]
                } else {
                    let mut f = Vec::new();
                    f.extend(std::iter::repeat_n(0, t.ex as usize));
                    f.extend(std::iter::repeat_n(1, t.ey as usize));
                    f.extend(std::iter::repeat_n(2, 2 * t.ec as usize));
                    vec![(1.0, at(q), f)]
                }
            })
            .collect();
        TestTerms { tilts, terms }
    }
}

/// The 7 rows `(u, v'_i, omega'_i)` of one side in the pair's 12 coordinates (eq. 20.5):
/// `u = e . z` and the rows of species i of `map` (L for the gain, 1 for the loss).
fn side_rows(map: &M12) -> SMatrix<f64, 7, 12> {
    let e = normal_functional();
    SMatrix::from_fn(|r, c| if r == 0 { e[c] } else { map[(r - 1, c)] })
}

/// How one side sees the partner's isotropic covariance `[[t 1, c 1], [c 1, r 1]]` (derived
/// from the rows): whether through `r` and through `c` at all.
fn partner_sight(rows: &SMatrix<f64, 7, 12>) -> (bool, bool) {
    let rv = rows.fixed_view::<7, 3>(0, 6).into_owned();
    let rw = rows.fixed_view::<7, 3>(0, 9).into_owned();
    let cross = rv * rw.transpose() + rw * rv.transpose();
    let scale = rows.iter().fold(0.0f64, |m, x| m.max(x.abs())).powi(2);
    let nz = |m: &SMatrix<f64, 7, 7>| m.iter().any(|x| x.abs() > 1e-14 * scale);
    (nz(&(rw * rw.transpose())), nz(&cross))
}

/// The elements of the impurity's operator on its uniaxial trials (eqs. 20.3-20.5).
#[derive(Debug, Clone)]
pub struct AxialElements {
    /// The two sides' rows, gain (L) then loss (1), with how they see the partner.
    sides: [(SMatrix<f64, 7, 12>, (bool, bool), f64); 2],
    tests: TestTerms,
    /// x, y, chi of species i on the 7 coordinates (zero on u).
    forms: [M7; 3],
    /// Gauss-Legendre nodes per half of [-1, 1] in `mu` (eq. 20.4).
    nodes: usize,
    /// `4 pi n_j sigma_ij^2` (eq. 3.5).
    prefactor: f64,
}

impl AxialElements {
    /// The elements of species i (basis `bi`, its tests) against any partner under `rule`,
    /// with `nodes` Gauss-Legendre nodes in `mu` (eq. 20.4).
    pub fn new(bi: &Basis, rule: &PairRule, sigma_ij: f64, n_j: f64, nodes: usize) -> Self {
        let l = collision_map(rule);
        let sides = [(l, 1.0), (M12::identity(), -1.0)].map(|(m, sign)| {
            let rows = side_rows(&m);
            (rows, partner_sight(&rows), sign)
        });
        let embed = |a: &M6| {
            let mut m = M7::zeros();
            m.fixed_view_mut::<6, 6>(1, 1).copy_from(a);
            m
        };
        let [x, y, chi] = species_forms(bi.mass, bi.inertia);
        AxialElements {
            sides,
            tests: TestTerms::new(&bi.tests, bi.mass, bi.inertia),
            forms: [embed(&x), embed(&y), embed(&chi)],
            nodes,
            prefactor: n_j * sigma_ij * sigma_ij * 4.0 * std::f64::consts::PI,
        }
    }

    /// The partner's members as `(factor, weight)`, grouped by what a side sees of them
    /// (eq. 20.5): by `(T_j, R_j)` or `T_j` alone where it does not see the cross-covariance
    /// (the weights summed over j's orientation levels), else every member at both signs.
    fn partner(bj: &Basis, c: &[f64], sight: (bool, bool)) -> Vec<(M6, f64)> {
        let (sees_r, sees_c) = sight;
        if sees_c {
            return (0..bj.n())
                .flat_map(|b| {
                    let w = if bj.correlation(b) == 0.0 {
                        [1.0, 0.0]
                    } else {
                        [0.5, 0.5]
                    };
                    [
                        (bj.factor(b, 1.0), w[0] * c[b]),
                        (bj.factor(b, -1.0), w[1] * c[b]),
                    ]
                })
                .filter(|(_, w)| *w != 0.0)
                .collect();
        }
        let mut groups: Vec<((f64, f64), f64)> = Vec::new();
        for (b, &cb) in c.iter().enumerate() {
            let (t, r) = bj.temperatures(b);
            let key = (t, if sees_r { r } else { 1.0 });
            match groups.iter_mut().find(|(k, _)| *k == key) {
                Some((_, w)) => *w += cb,
                None => groups.push((key, cb)),
            }
        }
        let m6 =
            |t: f64, r: f64| super::orientation::species_factor(t / bj.mass, r / bj.inertia, 0.0);
        groups
            .into_iter()
            .filter(|(_, w)| *w != 0.0)
            .map(|((t, r), w)| (m6(t, r), w))
            .collect()
    }

    /// `L[A][psi] = sum_B T[A][B][psi] c_B` for the uniaxial trial `member` of species i and
    /// every test (eqs. 20.3-20.5), the partner's coefficients `c` on basis `bj`.
    pub fn row(&self, member: &Member, bj: &Basis, c: &[f64]) -> Vec<f64> {
        let nodes = member.kind.nodes(self.nodes);
        let nt = self.tests.terms.len();
        let mut out = vec![0.0; nt];
        let partners: Vec<Vec<(M6, f64)>> = self
            .sides
            .iter()
            .map(|(_, sight, _)| Self::partner(bj, c, *sight))
            .collect();
        let mut e = V7::zeros();
        e[0] = 1.0;
        let mut tilted: Vec<(M7, f64)> = Vec::with_capacity(self.tests.tilts.len());
        let mut vals = vec![0.0; nt];
        for &(mu, wq) in &nodes {
            let n = [(1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu];
            let (ci, _) = member.covariance(&n);
            for ((rows, _, sign), group) in self.sides.iter().zip(&partners) {
                for (fj, w) in group {
                    let mut sigma = M12::zeros();
                    sigma.fixed_view_mut::<6, 6>(0, 0).copy_from(&ci);
                    sigma
                        .fixed_view_mut::<6, 6>(6, 6)
                        .copy_from(&(fj * fj.transpose()));
                    let m: M7 = rows * sigma * rows.transpose();
                    let f = m.cholesky().expect("the marginal is non-degenerate").l();
                    tilted.clear();
                    tilted.extend(self.tests.tilts.iter().map(|&[qa, qb, l]| {
                        let mut q = self.forms[0] * (2.0 * qa) + self.forms[1] * (2.0 * qb);
                        for a in 0..3 {
                            q[(1 + a, 4 + a)] = -l;
                            q[(4 + a, 1 + a)] = -l;
                        }
                        tilted_covariance(&f, &q).expect("the tilted marginal is a Gaussian")
                    }));
                    for (v, terms) in vals.iter_mut().zip(&self.tests.terms) {
                        *v = terms
                            .iter()
                            .map(|(k, ti, fs)| {
                                let (c, d) = &tilted[*ti];
                                let forms: Vec<&M7> = fs.iter().map(|&i| &self.forms[i]).collect();
                                k * u_plus_moment(c, *d, &forms, &e)
                            })
                            .sum();
                    }
                    let weight = sign * wq * w * self.prefactor;
                    out.iter_mut()
                        .zip(&vals)
                        .for_each(|(o, v)| *o += weight * v);
                }
            }
        }
        out
    }

    /// The impurity's operator `L[A][psi]` (eq. 5.1) of a basis with uniaxial trials
    /// ([`Basis::with_uniaxial`]): the rows of levels 0 and 1 from `others` (the correlated
    /// marginals of §12, which every row of `bi` is given to), the uniaxial rows by
    /// [`Self::row`]. Parallel over the uniaxial trials, each row summed sequentially.
    pub fn operator(&self, bi: &Basis, bj: &Basis, c: &[f64], mut others: Vec<f64>) -> Vec<f64> {
        let n = bi.n();
        let kind = bi
            .axial
            .expect("a basis with an axial level (eqs. 20.1, 20.8)");
        let first = 2 * bi.res.isotropic_n();
        others[first * n..]
            .par_chunks_mut(n)
            .enumerate()
            .for_each(|(k, dst)| {
                let (t, r) = bi.temperatures(first + k);
                let member = Member::new(t / bi.mass, r / bi.inertia, kind);
                dst.copy_from_slice(&self.row(&member, bj, c));
            });
        others
    }
}
