//! The collision tensor's elements through the marginals of the colliding particle
//! (derivations/galerkin.md §6.2, eqs. 6.2-6.6): the same closed form as eqs. 3.6-3.8, but in
//! the seven coordinates the test function and the weight `u_+` actually see.
//!
//! A test function of species i depends only on i's post-collision (gain) or pre-collision
//! (loss) velocity and spin, and the weight only on `u = e.z`. With the impact direction at
//! `z` these seven coordinates fall into the blocks of eq. 3.9: `(u, v'_z)`, the tangential
//! pairs `(v'_x, omega'_y)` and `(v'_y, omega'_x)`, and `omega'_z`. Their joint covariance is
//! a fixed linear function of the four variances of the pair's trial functions
//! (`T_i/m_i, R_i/I_i, T_j/m_j, R_j/I_j`), derived from the collision map `L`, so each element
//! is a 2 x 2 closed form instead of four Cholesky factorisations (and the two tangential
//! blocks, mirror images, are evaluated once).

use super::basis::{Basis, TestFn};
use super::gauss::{collision_map, normal_functional, Blocks, M12, V12};
use crate::collision::PairRule;

/// `1/sqrt(2 pi)`.
const K: f64 = 0.398_942_280_401_432_7;

/// A covariance entry as weights on the four variance groups (eq. 6.2).
type Weights = [f64; 4];

fn weights(r: &V12, s: &V12) -> Weights {
    let mut w = [0.0; 4];
    for c in 0..12 {
        w[c / 3] += r[c] * s[c];
    }
    w
}

fn dot(w: &Weights, g: &[f64; 4]) -> f64 {
    w[0] * g[0] + w[1] * g[1] + w[2] * g[2] + w[3] * g[3]
}

/// The covariance of the seven coordinates of one side (gain or loss) of eq. 3.5 (eq. 6.2).
#[derive(Debug, Clone, Copy)]
struct Marginals {
    /// `(u,u), (u,v_z), (v_z,v_z)`.
    normal: [Weights; 3],
    /// `(v_x,v_x), (v_x,omega_y), (omega_y,omega_y)`.
    tangential: [Weights; 3],
    /// `(omega_z, omega_z)`.
    spin_z: Weights,
}

/// The rows of `map` (eq. 3.3) as 12-vectors.
fn row(map: &M12, r: usize) -> V12 {
    V12::from_fn(|c, _| map[(r, c)])
}

/// Two weight sets equal to rounding.
fn same(a: &Weights, b: &Weights) -> bool {
    let scale = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= 1e-14 * scale.max(1e-300))
}

impl Marginals {
    /// The marginals of `u` and of species i's coordinates after `map` (L for the gain, the
    /// identity for the loss). `None` unless the two tangential blocks are mirror images
    /// (equal variances, cross covariances equal up to sign; eq. 6.3).
    fn new(map: &M12) -> Option<Self> {
        let e = normal_functional();
        let (vz, vx, wy, vy, wx, wz) = (
            row(map, 2),
            row(map, 0),
            row(map, 4),
            row(map, 1),
            row(map, 3),
            row(map, 5),
        );
        let tangential = [weights(&vx, &vx), weights(&vx, &wy), weights(&wy, &wy)];
        let mirror = [weights(&vy, &vy), weights(&vy, &wx), weights(&wx, &wx)];
        let neg = mirror[1].map(|x| -x);
        let mirrored = same(&tangential[0], &mirror[0])
            && same(&tangential[2], &mirror[2])
            && (same(&tangential[1], &mirror[1]) || same(&tangential[1], &neg));
        mirrored.then_some(Marginals {
            normal: [weights(&e, &e), weights(&e, &vz), weights(&vz, &vz)],
            tangential,
            spin_z: weights(&wz, &wz),
        })
    }

    /// The covariance entries at the variances `g` (eq. 6.2).
    fn at(&self, g: &[f64; 4]) -> Covariance {
        Covariance {
            normal: self.normal.map(|w| dot(&w, g)),
            tangential: self.tangential.map(|w| dot(&w, g)),
            spin_z: dot(&self.spin_z, g),
        }
    }
}

/// [`Marginals`] evaluated at one pair of trial functions.
#[derive(Debug, Clone, Copy)]
struct Covariance {
    normal: [f64; 3],
    tangential: [f64; 3],
    spin_z: f64,
}

/// The test functions of species i by their distinct decay rates: the normal block depends on
/// a test only through `a`, the `omega_z` block only through `b` (eq. 6.6), so both are
/// evaluated once per distinct rate.
#[derive(Debug, Clone)]
struct Tests {
    /// Distinct `a m_i`.
    qa: Vec<f64>,
    /// Distinct `b I_i`.
    qb: Vec<f64>,
    /// Per test: (index in `qa`, index in `qb`, ex, ey).
    index: Vec<(usize, usize, u8, u8)>,
}

impl Tests {
    fn new(tests: &[TestFn], mass: f64, inertia: f64) -> Self {
        let mut qa: Vec<f64> = Vec::new();
        let mut qb: Vec<f64> = Vec::new();
        let find = |v: &mut Vec<f64>, x: f64| match v.iter().position(|&y| y == x) {
            Some(i) => i,
            None => {
                v.push(x);
                v.len() - 1
            }
        };
        let index = tests
            .iter()
            .map(|t| {
                let ia = find(&mut qa, t.a * mass);
                let ib = find(&mut qb, t.b * inertia);
                (ia, ib, t.ex, t.ey)
            })
            .collect();
        Tests { qa, qb, index }
    }
}

/// The normal block `(u, v_z)` tilted by `exp(-qa v_z^2/2)` (eq. 6.4): `sqrt(h)`,
/// `E[u_+]` and `E[u_+ x_z]` (before the determinant).
#[derive(Debug, Clone, Copy, Default)]
struct Normal {
    root_h: f64,
    g0: f64,
    xn: f64,
}

/// The `omega_z` block tilted by `exp(-qb omega_z^2/2)`: `sqrt(h_s)` and `<y_z>`.
#[derive(Debug, Clone, Copy, Default)]
struct SpinZ {
    root_h: f64,
    yz: f64,
}

impl Covariance {
    fn normal(&self, qa: f64, mass: f64) -> Normal {
        let [suu, suv, svv] = self.normal;
        let h = 1.0 + qa * svv;
        let cuu = suu - qa * suv * suv / h;
        let (cuv, cvv) = (suv / h, svv / h);
        let s = cuu.sqrt();
        Normal {
            root_h: h.sqrt(),
            g0: K * s,
            xn: 0.5 * mass * K * (s * cvv + cuv * cuv / s),
        }
    }

    fn spin_z(&self, qb: f64, inertia: f64) -> SpinZ {
        let hs = 1.0 + qb * self.spin_z;
        SpinZ {
            root_h: hs.sqrt(),
            yz: 0.5 * inertia * self.spin_z / hs,
        }
    }

    /// `E[u_+ psi]` for every test (eqs. 6.4-6.6), into `out` (`+=` scaled by `weight`).
    fn moments(
        &self,
        tests: &Tests,
        mass: f64,
        inertia: f64,
        weight: f64,
        scratch: &mut (Vec<Normal>, Vec<SpinZ>),
        out: &mut [f64],
    ) {
        let (normals, spins) = scratch;
        normals.clear();
        normals.extend(tests.qa.iter().map(|&qa| self.normal(qa, mass)));
        spins.clear();
        spins.extend(tests.qb.iter().map(|&qb| self.spin_z(qb, inertia)));
        let [p, r, q] = self.tangential;
        let delta = p * q - r * r;
        for (o, &(ia, ib, ex, ey)) in out.iter_mut().zip(&tests.index) {
            let (qa, qb) = (tests.qa[ia], tests.qb[ib]);
            let (nb, sz) = (&normals[ia], &spins[ib]);
            // tangential (v, omega) tilted by exp(-(qa v^2 + qb omega^2)/2) (eq. 6.5)
            let det = 1.0 + p * qa + q * qb + qa * qb * delta;
            // the determinants (eq. 3.6): normal, two mirror tangential blocks, omega_z
            let pre = 1.0 / (nb.root_h * sz.root_h * det);
            let val = match (ex, ey) {
                (0, 0) => nb.g0,
                _ => {
                    let inv = 1.0 / det;
                    let (c00, c01, c11) = ((p + qb * delta) * inv, r * inv, (q + qa * delta) * inv);
                    let xt = 0.5 * mass * c00;
                    let yt = 0.5 * inertia * c11;
                    let y = 2.0 * yt + sz.yz;
                    match (ex, ey) {
                        (1, 0) => nb.xn + nb.g0 * 2.0 * xt,
                        (0, 1) => nb.g0 * y,
                        _ => {
                            let xy_t = 0.25 * mass * inertia * (c00 * c11 + 2.0 * c01 * c01);
                            nb.xn * y + nb.g0 * (2.0 * xt * y - 2.0 * xt * yt + 2.0 * xy_t)
                        }
                    }
                }
            };
            *o += weight * pre * val;
        }
    }
}

/// The elements of one pair's tensor (eq. 3.5) by the marginals (eqs. 6.2-6.6).
#[derive(Debug, Clone)]
pub struct PairElements {
    gain: Marginals,
    loss: Marginals,
    tests: Tests,
    mass: f64,
    inertia: f64,
    /// `4 pi n_j sigma_ij^2` (eq. 3.5).
    prefactor: f64,
}

impl PairElements {
    /// The marginals of the pair with species i's basis `bi` under `rule` (eq. 6.2), for the
    /// isotropic trial and test functions of eqs. 2.1-2.4. `None` if the map does not keep the
    /// blocks of eq. 3.9 or its tangential blocks are not mirror images: the caller then uses
    /// the general form ([`super::gauss::moment_blocks`]).
    pub fn new(bi: &Basis, rule: &PairRule, sigma_ij: f64, n_j: f64) -> Option<Self> {
        if bi.res.orientation > 0 {
            return None;
        }
        let l = collision_map(rule);
        Blocks::of(&l)?;
        Some(PairElements {
            gain: Marginals::new(&l)?,
            loss: Marginals::new(&M12::identity())?,
            tests: Tests::new(&bi.tests, bi.mass, bi.inertia),
            mass: bi.mass,
            inertia: bi.inertia,
            prefactor: n_j * sigma_ij * sigma_ij * 4.0 * std::f64::consts::PI,
        })
    }

    /// [`Self::new`] for the pair of bases `bi`, `bj`: `None` also when either carries
    /// orientation levels (§8: correlated trials and chi^2 tests leave the isotropic
    /// marginals of eqs. 6.2-6.6; the caller then uses the general form).
    pub fn for_pair(
        bi: &Basis,
        bj: &Basis,
        rule: &PairRule,
        sigma_ij: f64,
        n_j: f64,
    ) -> Option<Self> {
        if bj.res.orientation > 0 {
            return None;
        }
        Self::new(bi, rule, sigma_ij, n_j)
    }

    /// The variances of the trial pair `(A, B)`: `T_i/m_i, R_i/I_i, T_j/m_j, R_j/I_j`.
    pub fn variances(bi: &Basis, bj: &Basis, a: usize, b: usize) -> [f64; 4] {
        let (ti, ri) = bi.temperatures(a);
        let (tj, rj) = bj.temperatures(b);
        [ti / bi.mass, ri / bi.inertia, tj / bj.mass, rj / bj.inertia]
    }

    fn scratch() -> (Vec<Normal>, Vec<SpinZ>) {
        (Vec::new(), Vec::new())
    }

    /// `T[A][B][psi]` for every test at the variances `g` of the pair (eq. 3.5), into `out`.
    pub fn elements(&self, g: &[f64; 4], out: &mut [f64]) {
        let mut scratch = Self::scratch();
        out.iter_mut().for_each(|o| *o = 0.0);
        let (m, i, pre) = (self.mass, self.inertia, self.prefactor);
        self.gain
            .at(g)
            .moments(&self.tests, m, i, pre, &mut scratch, out);
        self.loss
            .at(g)
            .moments(&self.tests, m, i, -pre, &mut scratch, out);
    }

    /// `L[A][psi] = sum_B T[A][B][psi] c_B` (eq. 5.1) without forming the tensor (eq. 6.7):
    /// the gain summed over B; the loss, which does not see the partner's spin
    /// (`R_j/I_j` has no weight in it), summed over the partner's translational temperatures
    /// only, with `c` summed over the partner's spins first. Row-major `[A][psi]`; parallel
    /// over A, each row summed sequentially: the same numbers for any number of threads.
    pub fn contract_partner(&self, bi: &Basis, bj: &Basis, c: &[f64]) -> Vec<f64> {
        use rayon::prelude::*;
        let ni = bi.n();
        let spin_blind = [self.loss.normal, self.loss.tangential]
            .iter()
            .flatten()
            .chain([&self.loss.spin_z])
            .all(|w| w[3] == 0.0);
        // the partner's trial functions grouped by T_j/m_j (the loss's only dependence on B)
        let mut groups: Vec<(usize, f64)> = Vec::new();
        if spin_blind {
            for (b, &cb) in c.iter().enumerate() {
                let key = PairElements::variances(bi, bj, 0, b)[2];
                match groups
                    .iter_mut()
                    .find(|(g, _)| PairElements::variances(bi, bj, 0, *g)[2] == key)
                {
                    Some((_, w)) => *w += cb,
                    None => groups.push((b, cb)),
                }
            }
        } else {
            groups.extend(c.iter().copied().enumerate());
        }
        let (m, i, pre) = (self.mass, self.inertia, self.prefactor);
        let mut out = vec![0.0; ni * ni];
        out.par_chunks_mut(ni).enumerate().for_each(|(a, dst)| {
            let mut scratch = Self::scratch();
            for (b, &cb) in c.iter().enumerate() {
                if cb != 0.0 {
                    let g = Self::variances(bi, bj, a, b);
                    self.gain
                        .at(&g)
                        .moments(&self.tests, m, i, pre * cb, &mut scratch, dst);
                }
            }
            for &(b, w) in &groups {
                if w != 0.0 {
                    let g = Self::variances(bi, bj, a, b);
                    self.loss
                        .at(&g)
                        .moments(&self.tests, m, i, -pre * w, &mut scratch, dst);
                }
            }
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PairCoefficients;
    use crate::theory::galerkin::{tensor::PairTensor, Resolution};

    /// eqs. 6.2-6.6 reproduce the general closed form (eqs. 3.6-3.9) element by element to
    /// rounding, for an unequal pair and every test function (the general form is itself
    /// checked against Monte Carlo, gauss.rs and tests/galerkin_theory.rs).
    #[test]
    fn marginal_elements_equal_the_general_form() {
        let (si, sj) = super::super::unequal_pair();
        let res = Resolution {
            spin_nodes: 5,
            laguerre: 2,
            decades: 3.0,
            orientation: 0,
        };
        let bi = Basis::new(res, &si, 1.2, 0.7).unwrap();
        let bj = Basis::new(res, &sj, 1.0, 0.3).unwrap();
        for (alpha, beta) in [(0.7, 0.4), (0.9, -0.5), (1.0, 1.0)] {
            let rule = PairRule::new(&si, &sj, &PairCoefficients { alpha, beta });
            let general = PairTensor::derive_general(&bi, &bj, &rule, 1.15, 0.8);
            let fast = PairElements::new(&bi, &rule, 1.15, 0.8).unwrap();
            let scale = general.data.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let mut el = vec![0.0; bi.n()];
            for a in 0..bi.n() {
                for b in 0..bj.n() {
                    fast.elements(&PairElements::variances(&bi, &bj, a, b), &mut el);
                    let row = &general.data[(a * bj.n() + b) * bi.n()..][..bi.n()];
                    for (x, y) in el.iter().zip(row) {
                        assert!((x - y).abs() < 1e-13 * scale, "{alpha} {beta}: {x} {y}");
                    }
                }
            }
        }
    }

    /// With orientation levels (galerkin.md §8) the isotropic marginals do not apply: the fast
    /// path must decline, and `PairTensor::derive` (then by the correlated marginals of §12)
    /// must equal the general (merged) form to rounding, for a correlated basis on either side.
    #[test]
    fn correlated_bases_take_the_general_form() {
        let (si, sj) = super::super::unequal_pair();
        let res = |orientation| Resolution {
            spin_nodes: 3,
            laguerre: 1,
            decades: 2.0,
            orientation,
        };
        let rule = PairRule::new(
            &si,
            &sj,
            &PairCoefficients {
                alpha: 0.8,
                beta: 0.2,
            },
        );
        for (ei, ej) in [(1, 1), (1, 0), (0, 1)] {
            let bi = Basis::new(res(ei), &si, 1.2, 0.7).unwrap();
            let bj = Basis::new(res(ej), &sj, 1.0, 0.3).unwrap();
            assert!(PairElements::for_pair(&bi, &bj, &rule, 1.15, 0.8).is_none());
            let derived = PairTensor::derive(&bi, &bj, &rule, 1.15, 0.8);
            let general = PairTensor::derive_general(&bi, &bj, &rule, 1.15, 0.8);
            // the correlated marginals of §12 (correlated.rs), equal to rounding
            let scale = general.data.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in derived.data.iter().zip(&general.data) {
                assert!((x - y).abs() < 1e-12 * scale, "E = ({ei}, {ej}): {x} {y}");
            }
        }
        let b0 = Basis::new(res(0), &si, 1.2, 0.7).unwrap();
        assert!(PairElements::for_pair(&b0, &b0, &rule, 1.15, 0.8).is_some());
    }
}
