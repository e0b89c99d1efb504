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

use super::basis::{Basis, TestFn};
use super::gauss::{collision_map, normal_functional, u_plus_moment, M12};
use super::orientation::{quadratic_moment, tilted_covariance, M6};
use crate::collision::PairRule;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// The anisotropy eta of the uniaxial level (eq. 20.1), fixed a priori: its member's
/// orientation cumulant `-(12/5) eta^2 = -0.486` is 81 % of the bound -3/5, so that the
/// strongly anti-aligned impurity next to its runaway (b_1 -0.57 to -0.60 at E = 1, with
/// a11 > 0 loosening the bound to `-(3/5)(1 + a11)`) is reached by weights of one sign;
/// `T_par = 0.1 T`, `R_perp = 0.1 R`. Not chosen by comparison with any simulation.
pub const ANISOTROPY: f64 = 0.45;

/// The chiral coefficient c of the chiral level (eq. 20.8), fixed a priori by the same rule as
/// [`ANISOTROPY`]: the smallest variance of the member, `1 - c` in units of the isotropic one,
/// is 10 % (eta = 0.45: `T_par = 0.1 T`). Its member has `b = -(2/3) c^2 = -0.54`, `a11 = 4 c^2/9
/// = 0.36`.
pub const CHIRALITY: f64 = 0.9;

/// The kind of the axial level (eqs. 20.1, 20.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axial {
    /// Uniaxial variances of anisotropy eta in (0, 1/2) (eq. 20.1).
    Uniaxial(f64),
    /// An antisymmetric v-omega cross-covariance `<v_a omega_b> = c sqrt(T R/(m I)) eps_abk
    /// n_k`, c in (0, 1) (eq. 20.8).
    Chiral(f64),
}

impl Axial {
    /// Whether the elements are even in `mu = n . z` (eq. 20.4): the uniaxial member depends
    /// on n only through `n n^T`; the chiral one changes sign with n (eq. 20.9).
    pub fn even(&self) -> bool {
        matches!(self, Axial::Uniaxial(_))
    }

    /// The `mu` nodes and weights (weights summing to 1): [`AXIS_NODES`] on [0, 1] if even,
    /// twice as many on [-1, 1] else (eq. 20.4).
    pub fn nodes(&self, nodes: usize) -> Vec<(f64, f64)> {
        if self.even() {
            gauss_legendre_unit(nodes)
        } else {
            gauss_legendre_unit(2 * nodes)
                .into_iter()
                .map(|(x, w)| (2.0 * x - 1.0, w))
                .collect()
        }
    }

    /// Check the range (eqs. 20.1, 20.8).
    pub fn valid(&self) -> bool {
        match *self {
            Axial::Uniaxial(e) => e > 0.0 && e < 0.5,
            Axial::Chiral(c) => c > 0.0 && c < 1.0,
        }
    }
}

/// Gauss-Legendre nodes in `mu = n . z` over [0, 1] (eq. 20.4): the elements converge
/// geometrically, 6.2e-9 of a row's largest element at 8 against 12 (tests/uniax_elements.rs).
pub const AXIS_NODES: usize = 8;

/// 7 x 7 matrix of the marginal `(u, v'_i, omega'_i)` (eq. 20.5).
type M7 = SMatrix<f64, 7, 7>;
type V7 = SVector<f64, 7>;

/// One axial member of variances `tv = T/m`, `rv = R/I` (eqs. 20.1, 20.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Member {
    /// T/m.
    pub tv: f64,
    /// R/I.
    pub rv: f64,
    /// The kind and its parameter (eta, or c).
    pub kind: Axial,
}

/// `a 1 + b n n^T` and its symmetric square root `sqrt(a) 1 + (sqrt(a + b) - sqrt(a)) n n^T`.
fn axial(a: f64, b: f64, n: &[f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let (sa, sb) = (a.sqrt(), (a + b).sqrt() - a.sqrt());
    let m = |d: f64, o: f64| {
        std::array::from_fn(|r| {
            std::array::from_fn(|c| d * f64::from(u8::from(r == c)) + o * n[r] * n[c])
        })
    };
    (m(a, b), m(sa, sb))
}

impl Member {
    /// The member (eqs. 20.1, 20.8).
    pub fn new(tv: f64, rv: f64, kind: Axial) -> Self {
        Member { tv, rv, kind }
    }

    /// The variances along and across the axis: `(v_n, v_perp, omega_n, omega_perp)`
    /// (eq. 20.1; isotropic for the chiral member).
    pub fn variances(&self) -> [f64; 4] {
        let e = match self.kind {
            Axial::Uniaxial(e) => e,
            Axial::Chiral(_) => 0.0,
        };
        [
            self.tv * (1.0 - 2.0 * e),
            self.tv * (1.0 + e),
            self.rv * (1.0 + 4.0 * e),
            self.rv * (1.0 - 2.0 * e),
        ]
    }

    /// The covariance of `(v, omega)` at axis `n` and a factor `F F^T` of it (eqs. 20.1,
    /// 20.8): the symmetric square root for the uniaxial member, Cholesky for the chiral one.
    pub fn covariance(&self, n: &[f64; 3]) -> (M6, M6) {
        let [vn, vp, wn, wp] = self.variances();
        let (cv, fv) = axial(vp, vn - vp, n);
        let (cw, fw) = axial(wp, wn - wp, n);
        let (mut c, mut f) = (M6::zeros(), M6::zeros());
        for r in 0..3 {
            for k in 0..3 {
                c[(r, k)] = cv[r][k];
                f[(r, k)] = fv[r][k];
                c[(3 + r, 3 + k)] = cw[r][k];
                f[(3 + r, 3 + k)] = fw[r][k];
            }
        }
        if let Axial::Chiral(cc) = self.kind {
            // <v_a omega_b> = c sqrt(tv rv) eps_abk n_k (eq. 20.8)
            let s = cc * (self.tv * self.rv).sqrt();
            for a in 0..3 {
                for b in 0..3 {
                    let k = 3 - a - b;
                    if a == b {
                        continue;
                    }
                    let eps = if (a + 1) % 3 == b { 1.0 } else { -1.0 };
                    c[(a, 3 + b)] = s * eps * n[k];
                    c[(3 + b, a)] = s * eps * n[k];
                }
            }
            f = c
                .cholesky()
                .expect("|c| < 1: positive definite (eq. 20.8)")
                .l();
        }
        (c, f)
    }

    /// `E[x^n y^m chi^nc exp(-a x - b y + l sum_a v_a omega_a)]` (eqs. 8.4, 18.3) under the
    /// member: the same at every axis (the functions are isotropic), taken at `n = z`; at
    /// most three forms.
    #[allow(clippy::too_many_arguments)]
    pub fn tilted(
        &self,
        mass: f64,
        inertia: f64,
        n: u8,
        m: u8,
        nc: usize,
        da: f64,
        db: f64,
        l: f64,
    ) -> f64 {
        let (_, f) = self.covariance(&[0.0, 0.0, 1.0]);
        let [x, y, chi] = species_forms(mass, inertia);
        let mut q = x * (2.0 * da) + y * (2.0 * db);
        for a in 0..3 {
            q[(a, 3 + a)] = -l;
            q[(3 + a, a)] = -l;
        }
        let mut forms = Vec::new();
        forms.extend(std::iter::repeat_n(&x, n as usize));
        forms.extend(std::iter::repeat_n(&y, m as usize));
        forms.extend(std::iter::repeat_n(&chi, nc));
        let (c, det_sqrt) = tilted_covariance(&f, &q).expect("the tilted member is a Gaussian");
        quadratic_moment(&c, &forms) / det_sqrt
    }
}

/// `x = m v^2/2`, `y = I omega^2/2` and `chi = sqrt(m I) v . omega/2` as forms on `(v, omega)`.
fn species_forms(mass: f64, inertia: f64) -> [M6; 3] {
    use super::orientation::{chi_form, energy_form};
    [
        energy_form(0, mass),
        energy_form(3, inertia),
        chi_form(mass, inertia),
    ]
}

/// Gauss-Legendre nodes and weights on [0, 1], weights summing to 1 (Newton on the Legendre
/// polynomial from the Chebyshev guesses; exact for polynomials of degree `2 n - 1`).
pub fn gauss_legendre_unit(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let pn = if n == 0 { 1.0 } else { p1 };
                dp = n as f64 * (x * pn - p0) / (x * x - 1.0);
                let dx = pn / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (1.0 + x), 0.5 * w)
        })
        .collect()
}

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

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss-Legendre on [0, 1] integrates mu^k exactly to degree 2 n - 1 (a 2 % error in a
    /// weight is 10^12 tolerances).
    #[test]
    fn gauss_legendre_is_exact_for_polynomials() {
        for n in [1, 2, 4, 6, 9] {
            let nodes = gauss_legendre_unit(n);
            for k in 0..2 * n {
                let s: f64 = nodes.iter().map(|(x, w)| w * x.powi(k as i32)).sum();
                assert!((s - 1.0 / (k + 1) as f64).abs() < 1e-14, "{n} {k}: {s}");
            }
        }
    }

    /// One member: `<chi^2> = (3/4) T R (1 - 4 eta^2)`, `<x y> = <x><y>`, so `b = -(12/5)
    /// eta^2` (eq. 20.2), `a20 = (4/5) eta^2`, `a02 = (16/5) eta^2` (eq. 20.2), at any axis
    /// (a 2 % error in any is > 10^9 tolerances).
    #[test]
    fn member_moments_are_the_closed_forms() {
        let (mass, inertia, t, r, eta) = (1.7, 0.3, 1.2, 4.0, 0.45);
        let mb = Member::new(t / mass, r / inertia, Axial::Uniaxial(eta));
        let e = |n, m, nc| mb.tilted(mass, inertia, n, m, nc, 0.0, 0.0, 0.0);
        let (x, y, xy, c2) = (e(1, 0, 0), e(0, 1, 0), e(1, 1, 0), e(0, 0, 2));
        assert!((x - 1.5 * t).abs() < 1e-13 && (y - 1.5 * r).abs() < 1e-12);
        assert!((xy - x * y).abs() < 1e-12 * xy);
        let b = 1.8 * (c2 - xy / 3.0) / (x * y);
        assert!((b + 2.4 * eta * eta).abs() < 1e-12, "{b}");
        let a20 = 4.0 / 15.0 * e(2, 0, 0) / (t * t) - 1.0;
        let a02 = 4.0 / 15.0 * e(0, 2, 0) / (r * r) - 1.0;
        assert!((a20 - 0.8 * eta * eta).abs() < 1e-12, "{a20}");
        assert!((a02 - 3.2 * eta * eta).abs() < 1e-12, "{a02}");
        // the covariance at another axis is a rotation of the one at z: same traces
        let n = [0.6, 0.0, 0.8];
        let (c, f) = mb.covariance(&n);
        assert!((f * f.transpose() - c).norm() < 1e-12 * c.norm());
        let (cz, _) = mb.covariance(&[0.0, 0.0, 1.0]);
        assert!((c.trace() - cz.trace()).abs() < 1e-12 * c.trace());
    }

    /// The chiral member (eq. 20.8): `<chi^2> = (T R/4)(3 - 2 c^2)`, `<x y> = (T R/4)(9 +
    /// 4 c^2)`, so `b = -(2/3) c^2`, `a11 = 4 c^2/9`, marginals Gamma(3/2) (a20 = a02 = 0);
    /// the factor reproduces the covariance at a tilted axis (a 2 % error is > 10^9
    /// tolerances).
    #[test]
    fn chiral_member_moments_are_the_closed_forms() {
        let (mass, inertia, t, r, cc) = (1.7, 0.3, 1.2, 4.0, 0.9);
        let mb = Member::new(t / mass, r / inertia, Axial::Chiral(cc));
        let e = |n, m, nc| mb.tilted(mass, inertia, n, m, nc, 0.0, 0.0, 0.0);
        let (x, y, xy, c2) = (e(1, 0, 0), e(0, 1, 0), e(1, 1, 0), e(0, 0, 2));
        assert!((x - 1.5 * t).abs() < 1e-12 && (y - 1.5 * r).abs() < 1e-12);
        assert!((c2 - 0.25 * t * r * (3.0 - 2.0 * cc * cc)).abs() < 1e-12 * c2);
        assert!((xy - 0.25 * t * r * (9.0 + 4.0 * cc * cc)).abs() < 1e-12 * xy);
        let b = 1.8 * (c2 - xy / 3.0) / (x * y);
        assert!((b + 2.0 / 3.0 * cc * cc).abs() < 1e-12, "{b}");
        assert!((4.0 / 9.0 * xy / (x * y) - 1.0 - 4.0 * cc * cc / 9.0).abs() < 1e-12);
        let a20 = 4.0 / 15.0 * e(2, 0, 0) / (t * t) - 1.0;
        let a02 = 4.0 / 15.0 * e(0, 2, 0) / (r * r) - 1.0;
        assert!(a20.abs() < 1e-12 && a02.abs() < 1e-12, "{a20} {a02}");
        let (c, f) = mb.covariance(&[0.6, 0.0, 0.8]);
        assert!((f * f.transpose() - c).norm() < 1e-12 * c.norm());
        // <v x omega> = c sqrt(tv rv) (eps_abk eps_abl n_l) = 2 c sqrt(tv rv) n
        let s = cc * (mb.tv * mb.rv).sqrt();
        let cross_z = c[(0, 4)] - c[(1, 3)];
        assert!((cross_z - 2.0 * s * 0.8).abs() < 1e-12, "{cross_z}");
    }
}
