//! The collision tensor's elements through the marginals of the colliding particle for
//! correlated trial functions and the chi^2 tests (derivations/galerkin.md §12, eqs.
//! 12.1-12.7): the marginal reduction of §6.2 extended to the v-omega cross-covariance of the
//! orientation levels (eq. 8.1).
//!
//! At `sigma_hat = z` the seven coordinates a test of species i and the weight `u_+` see,
//! `(u, v'_z, omega'_z | v'_x, omega'_y, v'_y, omega'_x)`, fall into a normal 3 x 3 block and a
//! tangential 4 x 4 block (checked from the collision map L when the weights are derived).
//! Their covariance is linear in six groups: the four variances of the pair's trial functions
//! and the two species' cross-covariances `c = rho sqrt(T R/(m I))` (eq. 12.1). The tangential
//! block is invariant under rotations about `sigma_hat`, so it is a 2 x 2 Hermitian
//! covariance of `(v'_x + i v'_y, omega'_x + i omega'_y)` with a closed-form tilt (eq. 12.4);
//! `chi = A_n + A_t` splits across the blocks, so every test is a sum of products of block
//! expectations (eq. 12.6). The mirror reduction of eq. 8.6 is kept: i's member at `+rho`,
//! j's summed over both signs only where the side's covariance sees it. The quartic tests of
//! the second orientation level add the chi tilt `exp(+-lambda chi)` to both blocks (eq. 18.5).

use super::basis::{Basis, TestFn};
use super::gauss::{collision_map, normal_functional, INV_SQRT_2PI, M12, V12};
use crate::collision::PairRule;
use rank_one::PartnerDirection;

mod lanes;
mod rank_one;

/// A covariance entry as weights on the six groups (eq. 12.1): `T_i/m_i, R_i/I_i, T_j/m_j,
/// R_j/I_j, c_i, c_j`.
type Weights = [f64; 6];

/// The weights of `Cov(r.z, s.z)` (eq. 12.1).
fn weights(r: &V12, s: &V12) -> Weights {
    let mut w = [0.0; 6];
    for c in 0..12 {
        w[c / 3] += r[c] * s[c];
    }
    for a in 0..3 {
        w[4] += r[a] * s[3 + a] + r[3 + a] * s[a];
        w[5] += r[6 + a] * s[9 + a] + r[9 + a] * s[6 + a];
    }
    w
}

fn dot(w: &Weights, g: &[f64; 6]) -> f64 {
    w.iter().zip(g).map(|(a, b)| a * b).sum()
}

/// The seven coordinates (eq. 12.2): the normal block `u, v'_z, omega'_z` (0-2), the
/// tangential block `v'_x, omega'_y, v'_y, omega'_x` (3-6), as rows of L (or the identity).
const ROWS: [Option<usize>; 7] = [None, Some(2), Some(5), Some(0), Some(4), Some(1), Some(3)];

/// The covariance of one side (gain or loss) of eq. 3.5 as weights (eqs. 12.1-12.3).
#[derive(Debug, Clone, Copy)]
struct Marginals {
    /// `(u,u), (u,v), (u,w), (v,v), (v,w), (w,w)` of the normal block, `v = v'_z`,
    /// `w = omega'_z`.
    normal: [Weights; 6],
    /// `p = (v'_x, v'_x)`, `q = (omega'_x, omega'_x)`, `r = (v'_x, omega'_x)`,
    /// `t = (v'_x, omega'_y)` of the tangential block (eq. 12.3).
    tangential: [Weights; 4],
}

/// Two weight sets equal to rounding, relative to `scale`.
fn same(a: &Weights, b: &Weights, scale: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-14 * scale)
}

impl Marginals {
    /// The weights of the side whose species-i coordinates are the rows of `map`. `None`
    /// unless the blocks of eq. 12.2 hold (no weight between them) and the tangential block
    /// has the rotation-invariant form of eq. 12.3; checked, not assumed.
    fn new(map: &M12) -> Option<Self> {
        let e = normal_functional();
        let rows: Vec<V12> = ROWS
            .iter()
            .map(|r| match r {
                None => e,
                Some(r) => V12::from_fn(|c, _| map[(*r, c)]),
            })
            .collect();
        let w = |r: usize, s: usize| weights(&rows[r], &rows[s]);
        let scale = (0..7)
            .flat_map(|r| (0..7).map(move |s| (r, s)))
            .flat_map(|(r, s)| w(r, s))
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let zero = [0.0; 6];
        let blocks = (0..3).all(|r| (3..7).all(|s| same(&w(r, s), &zero, scale)));
        let neg = |a: Weights| a.map(|x| -x);
        // rotation about z: Cov(v_a, v_b) = p delta, Cov(omega_a, omega_b) = q delta,
        // Cov(v_a, omega_b) = r delta_ab + t eps_ab (eq. 12.3)
        let rotation = same(&w(5, 5), &w(3, 3), scale)
            && same(&w(4, 4), &w(6, 6), scale)
            && same(&w(3, 5), &zero, scale)
            && same(&w(4, 6), &zero, scale)
            && same(&w(5, 4), &w(3, 6), scale)
            && same(&w(5, 6), &neg(w(3, 4)), scale);
        (blocks && rotation).then(|| Marginals {
            normal: [w(0, 0), w(0, 1), w(0, 2), w(1, 1), w(1, 2), w(2, 2)],
            tangential: [w(3, 3), w(6, 6), w(3, 6), w(3, 4)],
        })
    }

    fn at(&self, g: &[f64; 6]) -> Covariance {
        Covariance {
            normal: self.normal.map(|w| dot(&w, g)),
            tangential: self.tangential.map(|w| dot(&w, g)),
        }
    }

    /// Whether the side sees group `c` at all.
    fn sees(&self, c: usize) -> bool {
        self.normal
            .iter()
            .chain(&self.tangential)
            .any(|w| w[c] != 0.0)
    }
}

/// [`Marginals`] at one trial pair.
#[derive(Debug, Clone, Copy)]
struct Covariance {
    normal: [f64; 6],
    tangential: [f64; 4],
}

/// Block expectations of one tilt (eqs. 12.4-12.5), each with its determinant factor:
/// `[1, x, y, x y, A, A^2]` (x, y the block's share of the energies, A its share of chi).
type Block = [f64; 6];

impl Covariance {
    /// The normal block `(u, v, w)` tilted by `exp(-(qa v^2 + qb w^2)/2)`: `E[u_+ f]` for
    /// `f = 1, x_n, y_n, x_n y_n, A_n, A_n^2`, `x_n = m v^2/2`, `y_n = I w^2/2`,
    /// `A_n = sqrt(m I) v w/2` (eq. 12.5, the closed form 3.7-3.8 in three dimensions).
    fn normal(&self, qa: f64, qb: f64, mass: f64, inertia: f64) -> Block {
        let (c, det) = tilt_normal(&self.normal, qa, qb);
        normal_moments(&c, 1.0 / det.sqrt(), mass, inertia)
    }

    /// The tangential block as the Hermitian covariance `[[p, r - i t], [r + i t, q]]` of
    /// `(P, W) = (v'_x + i v'_y, omega'_x + i omega'_y)` (halved), tilted by
    /// `exp(-(qa |P|^2 + qb |W|^2)/2)` (eq. 12.4): `E[f]` for `f = 1, x_t, y_t, x_t y_t, A_t,
    /// A_t^2`, `x_t = m |P|^2/2`, `y_t = I |W|^2/2`, `A_t = sqrt(m I) Re(P conj W)/2`.
    fn tangential(&self, qa: f64, qb: f64, mass: f64, inertia: f64) -> Block {
        let [p, q, r, t] = self.tangential;
        let delta = p * q - r * r - t * t;
        let det = 1.0 + p * qa + q * qb + qa * qb * delta;
        let inv = 1.0 / det;
        let (pt, qt, rt, tt) = (
            (p + qb * delta) * inv,
            (q + qa * delta) * inv,
            r * inv,
            t * inv,
        );
        let mi = mass * inertia;
        [
            1.0,
            mass * pt,
            inertia * qt,
            mi * (pt * qt + rt * rt + tt * tt),
            mi.sqrt() * rt,
            0.25 * mi * (2.0 * pt * qt + 6.0 * rt * rt - 2.0 * tt * tt),
        ]
        .map(|x| inv * x)
    }
}

impl Covariance {
    /// [`Self::normal`] tilted also by the quartic test's `exp(l v w)` (eq. 18.5): the 2 x 2
    /// tilt `Q = [[qa, -l], [-l, qb]]` on `(v, w)`, indefinite (the test is bounded, so the
    /// tilted covariance stays positive definite).
    fn normal_chi(&self, qa: f64, qb: f64, l: f64, mass: f64, inertia: f64) -> Block {
        let (c, det) = tilt_normal_chi(&self.normal, qa, qb, l);
        normal_moments(&c, 1.0 / det.sqrt(), mass, inertia)
    }

    /// [`Self::tangential`] tilted also by `exp(l Re(P conj W))` (eq. 18.5): the Hermitian
    /// tilt `[[qa, -l], [-l, qb]]`, so `det = 1 + p qa + q qb + (qa qb - l^2) Delta - 2 r l` and
    /// the tilted `r` is `(r + l Delta)/det`.
    fn tangential_chi(&self, qa: f64, qb: f64, l: f64, mass: f64, inertia: f64) -> Block {
        let [p, q, r, t] = self.tangential;
        let delta = p * q - r * r - t * t;
        let det = 1.0 + p * qa + q * qb + (qa * qb - l * l) * delta - 2.0 * r * l;
        let inv = 1.0 / det;
        let (pt, qt, rt, tt) = (
            (p + qb * delta) * inv,
            (q + qa * delta) * inv,
            (r + l * delta) * inv,
            t * inv,
        );
        let mi = mass * inertia;
        [
            1.0,
            mass * pt,
            inertia * qt,
            mi * (pt * qt + rt * rt + tt * tt),
            mi.sqrt() * rt,
            0.25 * mi * (2.0 * pt * qt + 6.0 * rt * rt - 2.0 * tt * tt),
        ]
        .map(|x| inv * x)
    }
}

/// [`tilt_normal`] for the general symmetric tilt `Q = [[qa, -l], [-l, qb]]` on `(v, w)`
/// (eq. 18.5): `C = S - S_{., vw} K S_{vw, .}`, `K = (1 + Q S_vw)^{-1} Q`, and `det(1 + Q S_vw)`.
fn tilt_normal_chi(normal: &[f64; 6], qa: f64, qb: f64, l: f64) -> ([f64; 6], f64) {
    let [_, _, _, svv, svw, sww] = *normal;
    // M = 1 + Q S_vw
    let (m11, m12) = (1.0 + qa * svv - l * svw, qa * svw - l * sww);
    let (m21, m22) = (qb * svw - l * svv, 1.0 + qb * sww - l * svw);
    let det = m11 * m22 - m12 * m21;
    // K = M^{-1} Q (symmetric)
    let (k11, k12, k22) = (
        (m22 * qa + m12 * l) / det,
        (-m22 * l - m12 * qb) / det,
        (m21 * l + m11 * qb) / det,
    );
    (schur(normal, k11, k12, k22), det)
}

/// The tilted normal block `C = S - S_{., vw} K S_{vw, .}` for the symmetric 2 x 2 `K =
/// [[k11, k12], [k12, k22]]` on (v, w) (eqs. 12.5, 18.5), `S = [uu, uv, uw, vv, vw, ww]`.
#[inline(always)]
fn schur(normal: &[f64; 6], k11: f64, k12: f64, k22: f64) -> [f64; 6] {
    lanes::schur(*normal, k11, k12, k22)
}

/// The normal block's covariance `S = [uu, uv, uw, vv, vw, ww]` tilted by
/// `exp(-(qa v^2 + qb w^2)/2)` (eq. 12.5): `C = S - S_{., vw} K S_{vw, .}`, `K = D (1 + D S D)^{-1}
/// D`, `D = diag(sqrt qa, sqrt qb)`, and `det(1 + D S_vw D)`.
fn tilt_normal(normal: &[f64; 6], qa: f64, qb: f64) -> ([f64; 6], f64) {
    let [_, _, _, svv, svw, sww] = *normal;
    let (m11, m22) = (1.0 + qa * svv, 1.0 + qb * sww);
    let det = m11 * m22 - qa * qb * svw * svw;
    let (k11, k12, k22) = (qa * m22 / det, -qa * qb * svw / det, qb * m11 / det);
    (schur(normal, k11, k12, k22), det)
}

/// `E[u_+ f]` of the tilted normal block `C` (eq. 12.5, the closed form 3.7-3.8 in three
/// dimensions) for `f = 1, x_n, y_n, x_n y_n, A_n, A_n^2`, each times `pre` (the determinant
/// factor).
fn normal_moments(c: &[f64; 6], pre: f64, mass: f64, inertia: f64) -> Block {
    lanes::normal_moments(c, pre, halves(mass, inertia))
}

/// `(m/2, I/2, sqrt(m I)/2)`: the forms' factors of eq. 12.5.
fn halves(mass: f64, inertia: f64) -> (f64, f64, f64) {
    (0.5 * mass, 0.5 * inertia, 0.5 * (mass * inertia).sqrt())
}

/// A test by its kind (eq. 12.6).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    One,
    X,
    Y,
    Xy,
    Chi2,
    /// The quartic test of eq. 18.1 with its `(lambda, l)` (eqs. 18.1, 18.3).
    Quartic(f64, f64),
}

/// The tests of species i by their distinct tilts `(a m_i, b I_i)`: both blocks depend on a
/// test only through its tilt (eq. 12.6), so each distinct tilt is evaluated once.
#[derive(Debug, Clone)]
struct Tests {
    rates: Vec<(f64, f64)>,
    /// Per test: (index in `rates`, kind).
    index: Vec<(usize, Kind)>,
}

impl Tests {
    fn new(tests: &[TestFn], mass: f64, inertia: f64) -> Self {
        let mut rates: Vec<(f64, f64)> = Vec::new();
        let index = tests
            .iter()
            .map(|t| {
                let key = (t.a * mass, t.b * inertia);
                let i = match rates.iter().position(|&r| r == key) {
                    Some(i) => i,
                    None => {
                        rates.push(key);
                        rates.len() - 1
                    }
                };
                let kind = match (t.ex, t.ey, t.ec) {
                    (0, 0, 0) => Kind::One,
                    (1, 0, 0) => Kind::X,
                    (0, 1, 0) => Kind::Y,
                    (1, 1, 0) => Kind::Xy,
                    (0, 0, 1) => Kind::Chi2,
                    (0, 0, 2) => Kind::Quartic(t.lambda, t.chi_tilt(mass, inertia)),
                    _ => unreachable!("the tests of eqs. 2.4, 8.2, 18.1"),
                };
                (i, kind)
            })
            .collect();
        Tests { rates, index }
    }

    /// Whether a quartic test (eq. 18.1) is among them: its chi tilt leaves the diagonal
    /// tilts the rank-one form of §13 is written for.
    fn has_quartic(&self) -> bool {
        self.index
            .iter()
            .any(|(_, k)| matches!(k, Kind::Quartic(..)))
    }
}

/// The element of one test from the block expectations (eq. 12.6): `x = x_n + x_t`,
/// `y = y_n + y_t`, `chi = A_n + A_t`, the blocks independent.
fn combine(kind: Kind, n: &Block, t: &Block) -> f64 {
    match kind {
        Kind::One => n[0] * t[0],
        Kind::X => n[1] * t[0] + n[0] * t[1],
        Kind::Y => n[2] * t[0] + n[0] * t[2],
        Kind::Xy => n[3] * t[0] + n[1] * t[2] + n[2] * t[1] + n[0] * t[3],
        Kind::Chi2 => n[5] * t[0] + 2.0 * n[4] * t[4] + n[0] * t[5],
        Kind::Quartic(..) => unreachable!("the quartic test needs its chi tilts (eq. 18.5)"),
    }
}

impl Covariance {
    /// Both blocks of every distinct tilt into `scratch` (eqs. 12.4-12.5): the normal block four
    /// tilts at a time ([`lanes`], galerkin.md §21; the numbers of [`Self::normal`] to the bit),
    /// the remainder and the tangential block one tilt at a time.
    #[inline(always)]
    fn blocks(&self, tests: &Tests, mass: f64, inertia: f64, scratch: &mut Vec<(Block, Block)>) {
        scratch.clear();
        let h = halves(mass, inertia);
        for chunk in tests.rates.chunks(4) {
            if let [r0, r1, r2, r3] = *chunk {
                let qa = lanes::L4([r0.0, r1.0, r2.0, r3.0]);
                let qb = lanes::L4([r0.1, r1.1, r2.1, r3.1]);
                let (c, det) = lanes::tilt_normal(&self.normal, qa, qb);
                let one = lanes::L4([1.0; 4]);
                let n = lanes::normal_moments(&c, one / lanes::Lane::sqrt(det), h);
                for (l, &(qa, qb)) in chunk.iter().enumerate() {
                    scratch.push((n.map(|x| x.0[l]), self.tangential(qa, qb, mass, inertia)));
                }
            } else {
                scratch.extend(chunk.iter().map(|&(qa, qb)| {
                    (
                        self.normal(qa, qb, mass, inertia),
                        self.tangential(qa, qb, mass, inertia),
                    )
                }));
            }
        }
    }

    /// `E[u_+ psi]` for every test, `+=` into `out` scaled by `weight` (eqs. 12.4-12.6).
    #[inline(always)]
    fn moments(
        &self,
        tests: &Tests,
        mass: f64,
        inertia: f64,
        weight: f64,
        scratch: &mut Vec<(Block, Block)>,
        out: &mut [f64],
    ) {
        self.blocks(tests, mass, inertia, scratch);
        for (o, &(i, kind)) in out.iter_mut().zip(&tests.index) {
            let (n, t) = &scratch[i];
            if let Kind::Quartic(lambda, l) = kind {
                // eq. 18.5: the cosh by its two chi tilts, less the l = 0 terms
                let (qa, qb) = tests.rates[i];
                let tilt = |l: f64| {
                    self.normal_chi(qa, qb, l, mass, inertia)[0]
                        * self.tangential_chi(qa, qb, l, mass, inertia)[0]
                };
                let lam2 = lambda * lambda;
                let v = 0.5 * (tilt(l) + tilt(-l))
                    - combine(Kind::One, n, t)
                    - 0.5 * lam2 * combine(Kind::Chi2, n, t);
                *o += weight * 24.0 * v;
                continue;
            }
            *o += weight * combine(kind, n, t);
        }
    }
}

/// The elements of one pair's tensor (eq. 3.5) by the marginals, for correlated trial
/// functions and chi^2 tests (eqs. 12.1-12.7).
#[derive(Debug, Clone)]
pub struct CorrelatedElements {
    gain: Marginals,
    loss: Marginals,
    /// The partner's share of the gain's tangential block as a rank-one direction (eq. 13.1),
    /// where the weights have that form.
    partner: Option<PartnerDirection>,
    tests: Tests,
    mass: f64,
    inertia: f64,
    /// `4 pi n_j sigma_ij^2` (eq. 3.5).
    prefactor: f64,
}

impl CorrelatedElements {
    /// The weights of the pair (species i's basis `bi`) under `rule` (eq. 12.1). `None` if
    /// the map does not keep the blocks of eq. 12.2 or their rotation-invariant form
    /// (eq. 12.3): the caller then uses the merged form ([`super::merged`]).
    pub fn new(bi: &Basis, rule: &PairRule, sigma_ij: f64, n_j: f64) -> Option<Self> {
        let l = collision_map(rule);
        let gain = Marginals::new(&l)?;
        let loss = Marginals::new(&M12::identity())?;
        Some(CorrelatedElements {
            partner: PartnerDirection::of(&gain, &loss),
            gain,
            loss,
            tests: Tests::new(&bi.tests, bi.mass, bi.inertia),
            mass: bi.mass,
            inertia: bi.inertia,
            prefactor: n_j * sigma_ij * sigma_ij * 4.0 * std::f64::consts::PI,
        })
    }

    /// Whether neither side sees the partner's cross-covariance `c_j` (derived: the weights of
    /// eq. 12.1 on it vanish for the rule's map, eq. 12.3), so that the elements depend on the
    /// partner only through `(T_j, R_j)` and its orientation levels repeat level 0.
    pub fn partner_orientation_blind(&self) -> bool {
        !self.gain.sees(5) && !self.loss.sees(5)
    }

    /// The six groups of the trial pair `(A, B)` (eq. 12.1), j's member at `sign_j`.
    fn groups(bi: &Basis, bj: &Basis, a: usize, b: usize, sign_j: f64) -> [f64; 6] {
        let (ti, ri) = bi.temperatures(a);
        let (tj, rj) = bj.temperatures(b);
        let g = [ti / bi.mass, ri / bi.inertia, tj / bj.mass, rj / bj.inertia];
        [
            g[0],
            g[1],
            g[2],
            g[3],
            bi.correlation(a) * (g[0] * g[1]).sqrt(),
            sign_j * bj.correlation(b) * (g[2] * g[3]).sqrt(),
        ]
    }

    /// One side at the trial pair, summed over j's members where the side sees them (the
    /// mirror reduction of eq. 8.6: i's member fixed at `+rho`), `+=` `weight` times it.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn side(
        &self,
        side: &Marginals,
        bi: &Basis,
        bj: &Basis,
        a: usize,
        b: usize,
        weight: f64,
        scratch: &mut Vec<(Block, Block)>,
        out: &mut [f64],
    ) {
        let (m, i) = (self.mass, self.inertia);
        let both = bi.correlation(a) != 0.0 && bj.correlation(b) != 0.0 && side.sees(5);
        if both {
            for sign in [1.0, -1.0] {
                let g = Self::groups(bi, bj, a, b, sign);
                side.at(&g)
                    .moments(&self.tests, m, i, 0.5 * weight, scratch, out);
            }
        } else {
            let g = Self::groups(bi, bj, a, b, 1.0);
            side.at(&g).moments(&self.tests, m, i, weight, scratch, out);
        }
    }

    /// [`Self::elements`], compiled also for AVX and run so where the processor has it (the
    /// same operations: the same numbers to the bit, galerkin.md §21).
    pub fn elements_dispatched(&self, bi: &Basis, bj: &Basis, a: usize, b: usize, out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the processor has AVX (checked)
            unsafe { self.elements_avx(bi, bj, a, b, out) };
            return;
        }
        self.elements(bi, bj, a, b, out)
    }

    /// [`Self::elements`] compiled for AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn elements_avx(&self, bi: &Basis, bj: &Basis, a: usize, b: usize, out: &mut [f64]) {
        self.elements(bi, bj, a, b, out)
    }

    /// `T[A][B][psi]` for every test (eq. 3.5), into `out`.
    #[inline(always)]
    pub fn elements(&self, bi: &Basis, bj: &Basis, a: usize, b: usize, out: &mut [f64]) {
        let mut scratch = Vec::new();
        out.iter_mut().for_each(|o| *o = 0.0);
        let pre = self.prefactor;
        self.side(&self.gain, bi, bj, a, b, pre, &mut scratch, out);
        self.side(&self.loss, bi, bj, a, b, -pre, &mut scratch, out);
    }

    /// `L[A][psi] = sum_B T[A][B][psi] c_B` (eq. 5.1) without forming the tensor: by the
    /// rank-one form of the partner's share (§13, eqs. 13.1-13.6) where the weights have it
    /// (checked; every rule of the crate), else [`Self::contract_by_elements`].
    pub fn contract_partner(&self, bi: &Basis, bj: &Basis, c: &[f64]) -> Vec<f64> {
        self.contract_rank_one(bi, bj, c)
            .unwrap_or_else(|| self.contract_by_elements(bi, bj, c))
    }

    /// [`Self::contract_partner`] element by element (eq. 12.7, as eq. 6.7), without the
    /// rank-one form of §13: the gain summed over B as it is evaluated; the loss, which sees of the
    /// partner only `T_j/m_j` (checked: no weight on `R_j/I_j` or `c_j`), once per partner
    /// translational temperature with `c` summed over the rest first. Row-major `[A][psi]`;
    /// parallel over A, each row summed sequentially: the same numbers for any number of
    /// threads.
    pub fn contract_by_elements(&self, bi: &Basis, bj: &Basis, c: &[f64]) -> Vec<f64> {
        use rayon::prelude::*;
        let ni = bi.n();
        // the gain: the partner's orientation levels summed first where it does not see c_j
        let gains: Vec<(usize, f64)> = if self.gain.sees(5) {
            c.iter().copied().enumerate().collect()
        } else {
            let level = bj.res.isotropic_n();
            (0..level)
                .map(|b| (b, c.iter().skip(b).step_by(level).sum()))
                .collect()
        };
        let spin_blind = !self.loss.sees(3) && !self.loss.sees(5);
        let mut groups: Vec<(usize, f64)> = Vec::new();
        if spin_blind {
            for (b, &cb) in c.iter().enumerate() {
                let key = bj.temperatures(b).0;
                match groups
                    .iter_mut()
                    .find(|(g, _)| bj.temperatures(*g).0 == key)
                {
                    Some((_, w)) => *w += cb,
                    None => groups.push((b, cb)),
                }
            }
        } else {
            groups.extend(c.iter().copied().enumerate());
        }
        let pre = self.prefactor;
        // one row per trial A, one column per test (N of them, or more for the
        // over-determined tests of galerkin.md §24)
        let nt = bi.tests.len();
        let mut out = vec![0.0; ni * nt];
        out.par_chunks_mut(nt).enumerate().for_each(|(a, dst)| {
            let mut scratch = Vec::new();
            for &(b, cb) in &gains {
                if cb != 0.0 {
                    self.side(&self.gain, bi, bj, a, b, pre * cb, &mut scratch, dst);
                }
            }
            for &(b, w) in &groups {
                if w != 0.0 {
                    // the loss does not see c_j: one member
                    self.side(&self.loss, bi, bj, a, b, -pre * w, &mut scratch, dst);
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

    /// The normal blocks four tilts at a time (`Covariance::blocks`, galerkin.md §21) equal the
    /// one-tilt closed form (`Covariance::normal`) to the bit, on both sides, for every trial
    /// pair of two correlated bases and a tilt count that leaves a remainder group; and the
    /// elements compiled for AVX equal the plain ones to the bit.
    #[test]
    fn four_tilt_blocks_equal_the_one_tilt_form() {
        let (si, sj) = super::super::unequal_pair();
        let mut remainder = false;
        for (k, p) in [(4, 2), (5, 2), (3, 1)] {
            let res = Resolution {
                spin_nodes: k,
                laguerre: p,
                decades: 3.0,
                orientation: 1,
            };
            let bi = Basis::new(res, &si, 1.2, 0.7).unwrap();
            let bj = Basis::new(res, &sj, 1.0, 0.3).unwrap();
            let pair = PairCoefficients {
                alpha: 0.7,
                beta: 0.4,
            };
            let rule = PairRule::new(&si, &sj, &pair);
            let el = CorrelatedElements::new(&bi, &rule, 1.15, 0.8).unwrap();
            remainder |= el.tests.rates.len() % 4 != 0;
            let (m, i) = (el.mass, el.inertia);
            let mut scratch = Vec::new();
            let (mut plain, mut fast) = (vec![0.0; bi.n()], vec![0.0; bi.n()]);
            for a in 0..bi.n() {
                for b in 0..bj.n() {
                    for side in [&el.gain, &el.loss] {
                        let cov = side.at(&CorrelatedElements::groups(&bi, &bj, a, b, 1.0));
                        cov.blocks(&el.tests, m, i, &mut scratch);
                        for (&(qa, qb), (n, _)) in el.tests.rates.iter().zip(&scratch) {
                            let want = cov.normal(qa, qb, m, i);
                            assert_eq!(n.map(f64::to_bits), want.map(f64::to_bits), "A {a} B {b}");
                        }
                    }
                    el.elements(&bi, &bj, a, b, &mut plain);
                    el.elements_dispatched(&bi, &bj, a, b, &mut fast);
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&plain), bits(&fast), "A {a} B {b}");
                }
            }
        }
        assert!(remainder, "a tilt count that leaves a remainder group");
    }

    /// eqs. 12.1-12.6 reproduce the merged general form (eqs. 3.6-3.8, 8.7; itself checked
    /// against the 12 x 12 form and a Monte Carlo of the collision integral) element by
    /// element to rounding, for an unequal pair at three (alpha, beta), bases with and
    /// without orientation levels on either side: every kind of trial pair (both
    /// correlated, only i, only j, neither) and every test (isotropic and chi^2). The
    /// tolerance 1e-12 of the largest element is rounding in ~10^2 operations of O(1)
    /// conditioning; a 2 % error in any block term is 10^10 tolerances.
    #[test]
    fn correlated_elements_equal_the_merged_form() {
        let (si, sj) = super::super::unequal_pair();
        let res = |orientation| Resolution {
            spin_nodes: 4,
            laguerre: 2,
            decades: 3.0,
            orientation,
        };
        let mut kinds = [false; 4];
        for (ei, ej) in [(1, 1), (1, 0), (0, 1)] {
            let bi = Basis::new(res(ei), &si, 1.2, 0.7).unwrap();
            let bj = Basis::new(res(ej), &sj, 1.0, 0.3).unwrap();
            for (alpha, beta) in [(0.7, 0.4), (0.9, -0.5), (1.0, 1.0)] {
                let rule = PairRule::new(&si, &sj, &PairCoefficients { alpha, beta });
                let general = PairTensor::derive_general(&bi, &bj, &rule, 1.15, 0.8);
                let fast = CorrelatedElements::new(&bi, &rule, 1.15, 0.8).unwrap();
                let scale = general.data.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let mut el = vec![0.0; bi.n()];
                for a in 0..bi.n() {
                    for b in 0..bj.n() {
                        let kind = 2 * usize::from(bi.correlation(a) != 0.0)
                            + usize::from(bj.correlation(b) != 0.0);
                        kinds[kind] = true;
                        fast.elements(&bi, &bj, a, b, &mut el);
                        let row = &general.data[(a * bj.n() + b) * bi.n()..][..bi.n()];
                        for (psi, (x, y)) in el.iter().zip(row).enumerate() {
                            assert!(
                                (x - y).abs() < 1e-12 * scale,
                                "E ({ei}, {ej}), {alpha} {beta}, A {a} B {b} psi {psi}: {x} {y}"
                            );
                        }
                    }
                }
                // both contractions (eqs. 12.7 and 13.1-13.6) equal the tensor's; coefficients
                // of either sign, as the host's
                let c: Vec<f64> = (0..bj.n())
                    .map(|b| (0.3 + 0.1 * b as f64) * if b % 3 == 1 { -1.0 } else { 1.0 })
                    .collect();
                assert!(fast.partner.is_some(), "the rank-one form (eq. 13.1) holds");
                let full_l = general.contract_partner(&c);
                let lscale = full_l.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for fast_l in [
                    fast.contract_rank_one(&bi, &bj, &c).unwrap(),
                    fast.contract_by_elements(&bi, &bj, &c),
                ] {
                    for (x, y) in fast_l.iter().zip(&full_l) {
                        assert!((x - y).abs() < 1e-12 * lscale, "L: {x} {y}");
                    }
                }
            }
        }
        assert_eq!(kinds, [true; 4], "every kind of trial pair");
        // derived, not assumed: the partner's isotropic v-omega correlation is invisible to
        // species i's coordinates and u (eq. 12.3); the merged form above carries it in full
        let rule = PairRule::new(
            &si,
            &sj,
            &PairCoefficients {
                alpha: 0.7,
                beta: 0.4,
            },
        );
        let bi = Basis::new(res(1), &si, 1.2, 0.7).unwrap();
        let fast = CorrelatedElements::new(&bi, &rule, 1.15, 0.8).unwrap();
        assert!(fast.partner_orientation_blind());
        assert!(fast.gain.sees(4) && !fast.loss.sees(3));
    }
}
