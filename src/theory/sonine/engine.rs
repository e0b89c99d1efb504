//! The collisional-moment engine (derivations/sonine.md §3): production rates of the moments
//! psi of species i by collisions with j, for Sonine distributions of both species, derived from
//! the collision rule.
//!
//! `P_ij[psi] = n_j sigma_ij^2 4 pi sqrt(2 s) E[u Theta(u) (psi(Y') - psi(Y)) (1 + phi_i)(1 + phi_j)]`
//! (eq. 3.5) with `Y` the scaled state, `Y' = D^{-1} A D Y` the rule (eq. 3.2), and the
//! expectation over independent `N(0, 1/2)` components (eqs. 3.6-3.8). The result is a table:
//! for every moment, one polynomial in the parameters `(p_i, p_j, q_i, q_j)` (eq. 3.3) per
//! term of the expansion in the cumulants (eq. 3.9), built once per mechanical parameter set and
//! evaluated cheaply at any temperatures.

use super::dims::{self, components, has_orientation};
use super::map::CollisionMap;
use super::mpoly::{expect_product, MPoly, Moments, ParamPoly, ParamPowers, NP, PAR, RHO, U};
use crate::collision::PairRule;
use crate::model::{Dimension, PairCoefficients, Species};
use std::sync::Arc;

/// Moments psi whose productions the engine derives (eq. 2.6).
pub const NPSI: usize = 6;
/// `c^2`.
pub const C2: usize = 0;
/// `w^2`.
pub const W2: usize = 1;
/// `c^4`.
pub const C4: usize = 2;
/// `w^4`.
pub const W4: usize = 3;
/// `c^2 w^2`.
pub const C2W2: usize = 4;
/// `B = (c.w)^2 - c^2 w^2/3`.
pub const B: usize = 5;

/// Number of cumulants per species (a20, a02, a11, b).
pub const NCUM: usize = 4;
/// Terms of the expansion (eq. 3.9): 1, phi_k^(i), phi_l^(j), phi_k^(i) phi_l^(j).
pub const NTERM: usize = 1 + 2 * NCUM + NCUM * NCUM;

/// The cumulants of one species (shared/conventions.md; eq. 2.1).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Cumulants {
    /// a20 = (4/15)<c^4> - 1.
    pub a20: f64,
    /// a02 = (4/15)<w^4> - 1.
    pub a02: f64,
    /// a11 = (4/9)<c^2 w^2> - 1.
    pub a11: f64,
    /// b = (4/5)<(c.w)^2 - c^2 w^2/3> (eq. 2.4).
    pub b: f64,
}

impl Cumulants {
    /// As an array in the engine's order.
    pub fn to_array(self) -> [f64; NCUM] {
        [self.a20, self.a02, self.a11, self.b]
    }
    /// From an array in the engine's order.
    pub fn from_array(a: [f64; NCUM]) -> Self {
        Cumulants {
            a20: a[0],
            a02: a[1],
            a11: a[2],
            b: a[3],
        }
    }
    /// Largest magnitude.
    pub fn max_abs(&self) -> f64 {
        self.to_array().iter().fold(0.0f64, |m, x| m.max(x.abs()))
    }
}

/// How the cumulants enter (sonine.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    /// Level 1: every balance linearised in the cumulants (eq. 4.4).
    Linear,
    /// Level 2: the bilinear terms of the collision integral and of the scaling kept (eq. 4.5).
    Quadratic,
}

/// Partial temperatures of the pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairTemps {
    /// T_i^tr.
    pub ti_tr: f64,
    /// T_i^rot.
    pub ti_rot: f64,
    /// T_j^tr.
    pub tj_tr: f64,
    /// T_j^rot.
    pub tj_rot: f64,
}

/// Derived production table of species i's moments by collisions with j. The polynomials do
/// not depend on the sizes (eq. 3.12): they are derived at unit diameters, and the sizes enter
/// only the prefactor, so [`MomentTable::for_sizes`] reuses them (shared, not copied) for other
/// diameters of the same pair.
#[derive(Debug, Clone)]
pub struct MomentTable {
    /// `table[psi][term]`.
    pub table: Arc<Vec<Vec<ParamPoly>>>,
    /// The distinct parameter monomials of the whole table (evaluated once per point).
    monomials: Arc<Vec<[i8; NP]>>,
    /// `(monomial index, psi * NTERM + term, coefficient)`: the table as one sparse matrix.
    entries: Arc<Vec<Entry>>,
    /// `n_j sigma_ij^{d_t - 1} |S^{d_t - 1}|` (eq. 11.3; 3D `n_j sigma_ij^2 4 pi`).
    prefactor: f64,
    /// Disks or spheres (eq. 11.1): what the table was derived for.
    dimension: Dimension,
    inv_m_i: f64,
    inv_m_j: f64,
    inv_inertia_i: f64,
    inv_inertia_j: f64,
}

/// Values of every term of every production at one temperature point (prefactor included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermValues {
    /// `v[psi][term]`.
    pub v: [[f64; NTERM]; NPSI],
}

/// Sum of `a_k b_k` over the components `ks` (eq. 11.1; spheres x, y, z).
fn dot_over(a: &[MPoly], b: &[MPoly], ks: &[usize]) -> MPoly {
    let mut s = MPoly::zero();
    for &k in ks {
        s.add_scaled(&a[k].mul(&b[k]), 1.0);
    }
    s
}

/// The six moments (eq. 2.6) of a sphere from its scaled velocity `c` and spin `w`.
pub fn moment_polys(c: &[MPoly], w: &[MPoly]) -> [MPoly; NPSI] {
    moment_polys_in(Dimension::Three, c, w)
}

/// The moments of eq. 2.6 in dimension `d` (eq. 11.6), sums over the components of eq. 11.1
/// (disks: x, z of the velocity, y of the spin); the orientation moment B only for spheres
/// (identically zero for disks, where b vanishes).
pub fn moment_polys_in(d: Dimension, c: &[MPoly], w: &[MPoly]) -> [MPoly; NPSI] {
    let k = components(d);
    let c2 = dot_over(c, c, k.velocity);
    let w2 = dot_over(w, w, k.spin);
    let c2w2 = c2.mul(&w2);
    let bb = if has_orientation(d) {
        let cw = dot_over(c, w, k.velocity);
        cw.mul(&cw).sub(&c2w2.scale(1.0 / 3.0))
    } else {
        MPoly::zero()
    };
    [c2.clone(), w2.clone(), c2.mul(&c2), w2.mul(&w2), c2w2, bb]
}

/// The Sonine correction polynomials phi_k of spheres (eq. 2.1): S2(c^2), S2(w^2),
/// S1(c^2) S1(w^2), (c.w)^2 - c^2 w^2/3, with S1(x) = 3/2 - x, S2(x) = x^2/2 - 5x/2 + 15/8.
pub fn correction_polys(c: &[MPoly], w: &[MPoly]) -> [MPoly; NCUM] {
    correction_polys_in(Dimension::Three, c, w)
}

/// The corrections phi_k of eq. 2.1 in dimension `d` (eq. 11.4): `S2(c^2)`, `S2(w^2)`,
/// `S1(c^2) S1(w^2)` with the Sonine polynomials of d_t components for c and of d_r for w, and
/// B for spheres only (zero for disks).
pub fn correction_polys_in(d: Dimension, c: &[MPoly], w: &[MPoly]) -> [MPoly; NCUM] {
    let k = components(d);
    let (dt, dr) = (d.d_t(), d.d_r());
    let c2 = dot_over(c, c, k.velocity);
    let w2 = dot_over(w, w, k.spin);
    let orientation = if has_orientation(d) {
        let cw = dot_over(c, w, k.velocity);
        cw.mul(&cw).sub(&c2.mul(&w2).scale(1.0 / 3.0))
    } else {
        MPoly::zero()
    };
    [
        dims::s2(&c2, dt),
        dims::s2(&w2, dr),
        dims::s1(&c2, dt).mul(&dims::s1(&w2, dr)),
        orientation,
    ]
}

/// The scaled pre-collision state in dimension `d` (eqs. 3.4, 11.1): [`scaled_state`] with the
/// components a disk does not have (y of the velocities, x and z of the spins) set to zero.
pub fn scaled_state_in(d: Dimension) -> [MPoly; 12] {
    let mut y = scaled_state();
    if !d.is_three() {
        let k = components(d);
        for block in 0..4 {
            let present = if block < 2 { k.velocity } else { k.spin };
            for comp in 0..3 {
                if !present.contains(&comp) {
                    y[3 * block + comp] = MPoly::zero();
                }
            }
        }
    }
    y
}

/// The scaled pre-collision state `Y` (eq. 3.4): `c_i, c_j, w_i, w_j`, with
/// `c_iz = p_i u + p_j rho`, `c_jz = -p_j u + p_i rho`.
pub fn scaled_state() -> [MPoly; 12] {
    let v = |k: usize| MPoly::var(k, 1.0);
    let ciz = MPoly::var(U, 1.0)
        .times_param(PAR, 1)
        .add(&MPoly::var(RHO, 1.0).times_param(PAR + 1, 1));
    let cjz = MPoly::var(U, -1.0)
        .times_param(PAR + 1, 1)
        .add(&MPoly::var(RHO, 1.0).times_param(PAR, 1));
    [
        v(2),
        v(3),
        ciz,
        v(4),
        v(5),
        cjz,
        v(6),
        v(7),
        v(8),
        v(9),
        v(10),
        v(11),
    ]
}

/// The post-collision scaled variables of species i, `(c_i', w_i')`, as polynomials in the
/// pre-collision scaled state `y` ([`scaled_state`]): `Z = A diag(P) Y` is the post-collision
/// physical state over sqrt(2 s) (eq. 3.2), with A the rule at unit diameters (eqs. 3.1, 3.12),
/// and `c_i' = Z_v_i / p_i`, `w_i' = Z_omega_i / q_i`. Shared by this table and the
/// sixth-degree one (`sixth::table`).
pub fn post_collision_state(
    si: &Species,
    sj: &Species,
    pair: &PairCoefficients,
    y: &[MPoly; 12],
) -> (Vec<MPoly>, Vec<MPoly>) {
    let (ui, uj) = (Species { sigma: 1.0, ..*si }, Species { sigma: 1.0, ..*sj });
    let map = CollisionMap::from_rule(&PairRule::new(&ui, &uj, pair));
    let z: Vec<MPoly> = (0..12)
        .map(|r| {
            let mut s = MPoly::zero();
            for (c, yc) in y.iter().enumerate() {
                let a = map.a[r][c];
                if a != 0.0 {
                    s.add_scaled(&yc.clone().times_param(PAR + c / 3, 1), a);
                }
            }
            s.pruned()
        })
        .collect();
    let ci_post = (0..3).map(|k| z[k].clone().times_param(PAR, -1)).collect();
    let wi_post = (6..9)
        .map(|k| z[k].clone().times_param(PAR + 2, -1))
        .collect();
    (ci_post, wi_post)
}

impl MomentTable {
    /// Derive the table for spheres `si` colliding with `sj` at density `n_j` (eqs. 3.1-3.9),
    /// the rule taken at unit diameters (eq. 3.12: the scaled dynamics do not depend on them).
    pub fn derive(si: &Species, sj: &Species, pair: &PairCoefficients, n_j: f64) -> Self {
        Self::derive_in(Dimension::Three, si, sj, pair, n_j)
    }

    /// As [`MomentTable::derive`] in dimension `d` (eqs. 11.1-11.6): the same rule on the state
    /// of eq. 11.1, the moments and corrections of eqs. 11.4-11.6, the prefactor of eq. 11.3.
    pub fn derive_in(
        d: Dimension,
        si: &Species,
        sj: &Species,
        pair: &PairCoefficients,
        n_j: f64,
    ) -> Self {
        let y = scaled_state_in(d);
        let (ci_post, wi_post) = post_collision_state(si, sj, pair, &y);
        let gain = moment_polys_in(d, &ci_post, &wi_post);
        let loss = moment_polys_in(d, &y[0..3], &y[6..9]);
        let phi_i = correction_polys_in(d, &y[0..3], &y[6..9]);
        let phi_j = correction_polys_in(d, &y[3..6], &y[9..12]);
        let mut nmax = 0usize;
        let deg = |p: &MPoly| {
            p.terms
                .keys()
                .map(|e| e[..PAR].iter().map(|&x| x as usize).sum::<usize>())
                .max()
                .unwrap_or(0)
        };
        for p in gain.iter().chain(loss.iter()) {
            nmax = nmax.max(deg(p));
        }
        let mom = Moments::new(nmax + 8 + 2);
        let one = MPoly::constant(1.0);
        // phi_k^(i) phi_l^(j), multiplied out once for all six moments
        let phi_ij: Vec<MPoly> = phi_i
            .iter()
            .flat_map(|pi| phi_j.iter().map(move |pj| pi.mul(pj).pruned()))
            .collect();
        let table: Vec<Vec<ParamPoly>> = (0..NPSI)
            .map(|k| {
                let d = gain[k].sub(&loss[k]).pruned();
                let mut row = Vec::with_capacity(NTERM);
                row.push(expect_product(&[&d, &one], &mom));
                for p in &phi_i {
                    row.push(expect_product(&[&d, p], &mom));
                }
                for p in &phi_j {
                    row.push(expect_product(&[&d, p], &mom));
                }
                for q in &phi_ij {
                    row.push(expect_product(&[&d, q], &mom));
                }
                row
            })
            .collect();
        let mut t = Self::from_polys(table, si, sj, n_j);
        if !d.is_three() {
            t.dimension = d;
            t = t.for_sizes(si.sigma, sj.sigma, n_j);
        }
        t
    }

    /// Disks or spheres: the dimension the table was derived for.
    pub fn dimension(&self) -> Dimension {
        self.dimension
    }

    /// The table of species `si` colliding with `sj` at density `n_j` from its polynomials
    /// `table[psi][term]` (unit diameters, eq. 3.12): compiled, with the scales of eq. 3.3.
    pub(crate) fn from_polys(
        table: Vec<Vec<ParamPoly>>,
        si: &Species,
        sj: &Species,
        n_j: f64,
    ) -> Self {
        let (ui, uj) = (Species { sigma: 1.0, ..*si }, Species { sigma: 1.0, ..*sj });
        let (monomials, entries) = compile(&table);
        MomentTable {
            table: Arc::new(table),
            monomials: Arc::new(monomials),
            entries: Arc::new(entries),
            prefactor: 0.0,
            dimension: Dimension::Three,
            inv_m_i: 1.0 / si.mass,
            inv_m_j: 1.0 / sj.mass,
            // the unit-diameter inertia: q^2 = T^rot / (I(sigma = 1) s), eq. 3.12
            inv_inertia_i: 1.0 / ui.inertia(),
            inv_inertia_j: 1.0 / uj.inertia(),
        }
        .for_sizes(si.sigma, sj.sigma, n_j)
    }

    /// The same pair (masses, kappas, alpha, beta) at diameters `sigma_i`, `sigma_j` and density
    /// `n_j`: the polynomials are shared, only the prefactor `n_j sigma_ij^{d_t-1} |S^{d_t-1}|`
    /// changes (eqs. 3.12, 11.3). Exact: `derive` at those diameters gives bit for bit the same
    /// table.
    pub fn for_sizes(&self, sigma_i: f64, sigma_j: f64, n_j: f64) -> Self {
        MomentTable {
            prefactor: dims::prefactor(self.dimension, sigma_i, sigma_j, n_j),
            ..self.clone()
        }
    }

    /// The parameters `(p_i, p_j, q_i, q_j)` (eq. 3.3) and `sqrt(2 s)` at temperatures `t`.
    pub fn parameters(&self, t: &PairTemps) -> ([f64; NP], f64) {
        let ai = t.ti_tr * self.inv_m_i;
        let aj = t.tj_tr * self.inv_m_j;
        let bi = t.ti_rot * self.inv_inertia_i;
        let bj = t.tj_rot * self.inv_inertia_j;
        let s = ai + aj;
        (
            [
                (ai / s).sqrt(),
                (aj / s).sqrt(),
                (bi / s).sqrt(),
                (bj / s).sqrt(),
            ],
            (2.0 * s).sqrt(),
        )
    }

    /// Every term of every production at temperatures `t` (eq. 3.9): each distinct parameter
    /// monomial is evaluated once, then the sparse coefficient matrix is applied.
    pub fn terms(&self, t: &PairTemps) -> TermValues {
        let (x, root2s) = self.parameters(t);
        let pw = ParamPowers::new(x);
        let f = self.prefactor * root2s;
        let mv: Vec<f64> = self.monomials.iter().map(|e| pw.monomial(e)).collect();
        let mut flat = [0.0; NPSI * NTERM];
        for &(m, slot, c) in self.entries.iter() {
            flat[slot as usize] += c * mv[m as usize];
        }
        TermValues {
            v: std::array::from_fn(|k| std::array::from_fn(|m| f * flat[k * NTERM + m])),
        }
    }

    /// The table from its polynomials and their compiled form (`monomials`; `entries`
    /// `(monomial, psi * NTERM + term, coefficient)`), made elsewhere (`mass_symbolic.rs`).
    pub(crate) fn from_compiled(
        table: Vec<Vec<ParamPoly>>,
        monomials: Arc<Vec<[i8; NP]>>,
        entries: Vec<Entry>,
        si: &Species,
        sj: &Species,
        n_j: f64,
    ) -> Self {
        let (ui, uj) = (Species { sigma: 1.0, ..*si }, Species { sigma: 1.0, ..*sj });
        MomentTable {
            table: Arc::new(table),
            monomials,
            entries: Arc::new(entries),
            prefactor: 0.0,
            dimension: Dimension::Three,
            inv_m_i: 1.0 / si.mass,
            inv_m_j: 1.0 / sj.mass,
            inv_inertia_i: 1.0 / ui.inertia(),
            inv_inertia_j: 1.0 / uj.inertia(),
        }
        .for_sizes(si.sigma, sj.sigma, n_j)
    }

    /// The compiled table (distinct monomials, sparse entries), the prefactor `n_j sigma_ij^2 4 pi`
    /// and the inverse scales `1/m_i, 1/m_j, 1/I_i, 1/I_j` (unit diameters) of eq. 3.3, for the
    /// host-contracted table of `contracted.rs`.
    pub(crate) fn compiled(&self) -> (&[[i8; NP]], &[Entry], f64, [f64; 4]) {
        (
            &self.monomials,
            &self.entries,
            self.prefactor,
            [
                self.inv_m_i,
                self.inv_m_j,
                self.inv_inertia_i,
                self.inv_inertia_j,
            ],
        )
    }

    /// Every term by evaluating each polynomial of the table separately (reference for
    /// [`MomentTable::terms`]).
    pub fn terms_direct(&self, t: &PairTemps) -> TermValues {
        let (x, root2s) = self.parameters(t);
        let pw = ParamPowers::new(x);
        let f = self.prefactor * root2s;
        let mut v = [[0.0; NTERM]; NPSI];
        for (k, row) in self.table.iter().enumerate() {
            for (m, p) in row.iter().enumerate() {
                v[k][m] = f * p.eval(&pw);
            }
        }
        TermValues { v }
    }
}

/// The prefactor `n_j sigma_ij^2 4 pi` of eq. 3.5 for spheres (`sigma_ij = (sigma_i +
/// sigma_j)/2`; eq. 11.3 at d_t = 3, bit for bit).
pub(crate) fn prefactor(sigma_i: f64, sigma_j: f64, n_j: f64) -> f64 {
    dims::prefactor(Dimension::Three, sigma_i, sigma_j, n_j)
}

/// One coefficient of the compiled table: (monomial index, psi * NTERM + term, coefficient).
pub(crate) type Entry = (u32, u32, f64);

/// The table as distinct monomials and a sparse coefficient list sorted by monomial.
fn compile(table: &[Vec<ParamPoly>]) -> (Vec<[i8; NP]>, Vec<Entry>) {
    let mut index: super::mpoly::HashMap<[i8; NP], u32> = Default::default();
    let mut monomials = Vec::new();
    let mut entries = Vec::new();
    for (k, row) in table.iter().enumerate() {
        for (m, p) in row.iter().enumerate() {
            for (e, c) in &p.terms {
                let id = *index.entry(*e).or_insert_with(|| {
                    monomials.push(*e);
                    (monomials.len() - 1) as u32
                });
                entries.push((id, (k * NTERM + m) as u32, *c));
            }
        }
    }
    entries.sort_by_key(|t| (t.0, t.1));
    (monomials, entries)
}

impl TermValues {
    /// Production `P_ij[psi]` (eq. 3.9) with the cumulants `ci` of species i and `cj` of j;
    /// `Level::Linear` drops the bilinear terms.
    pub fn production(&self, psi: usize, ci: &Cumulants, cj: &Cumulants, level: Level) -> f64 {
        let (a, b) = (ci.to_array(), cj.to_array());
        let r = &self.v[psi];
        let mut s = r[0];
        for k in 0..NCUM {
            s += a[k] * r[1 + k] + b[k] * r[1 + NCUM + k];
        }
        if level == Level::Quadratic {
            for k in 0..NCUM {
                for l in 0..NCUM {
                    s += a[k] * b[l] * r[1 + 2 * NCUM + NCUM * k + l];
                }
            }
        }
        s
    }
    /// All six productions.
    pub fn productions(&self, ci: &Cumulants, cj: &Cumulants, level: Level) -> [f64; NPSI] {
        std::array::from_fn(|k| self.production(k, ci, cj, level))
    }
}
