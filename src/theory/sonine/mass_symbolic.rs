//! The impurity-host table symbolic in the mass ratio (derivations/sonine.md §9.1, eqs. 9.9-9.11).
//!
//! In contact-velocity variables the rule's map has the entries `M_j (1 + alpha)`,
//! `M_j tau_t (1 + beta)`, `M_i tau_t (1 + beta)` and these over `kappa_i`, `kappa_j`
//! (eq. 3.12), with `M_i = m_i/(m_i + m_j)`, `M_j = 1 - M_i` and
//! `1/tau_t = L(M_i) = 1 + M_j/kappa_i + M_i/kappa_j`: every entry has degree <= 1 in `M_i` and in
//! `tau_t`. The moments are of degree <= 4 in the post-collision state, so every coefficient of the
//! table is a polynomial of degree <= 4 in `M_i` and <= 4 in `tau_t`, and
//! `L(M_i)^4 x coefficient` is a polynomial of degree <= 8 in `M_i` alone (eq. 9.9; the masses
//! enter nothing else: the scales `1/m`, `1/I` of eq. 3.3 are set per mass, outside the
//! polynomials).
//!
//! Vanishing order (eq. 9.10). Every non-identity entry of the rows of species i (its velocity
//! and spin changes, impulse over `m_i` or `I_i`) carries `m_ij/m_i = M_j` or `m_t/m_i = M_j tau_t`,
//! so a gain moment minus its loss is a sum of `M_j^n` (n = 1..4) times one factor
//! `Delta` per power; each `Delta` divides by one `p_i` or one `q_i` (eq. 3.2) and nothing else
//! does. A coefficient whose monomial has `p_i^(-k) q_i^(-l)` therefore vanishes like
//! `M_j^nu`, `nu = max(1, k + l)`. Interpolating `L^4 x coefficient / M_j^nu` instead of
//! `L^4 x coefficient` keeps the small coefficients of a heavy impurity (`M_j -> 0`) to relative
//! precision (otherwise they are known only to the rounding of their values at the other nodes).
//!
//! Derived, not typed: the table is derived from the rule (`MomentTable::derive`) at the nine
//! Chebyshev nodes of `M_i` in (0, 1); a new mass ratio costs one barycentric interpolation of
//! every coefficient (eq. 9.10). The degree claim is checked when the symbolic table is made: at
//! two further masses the interpolated table must equal the derived one (eq. 9.11); if it does not,
//! [`MassSymbolicTable::derive`] returns `None` and the caller derives per point.

use super::engine::{MomentTable, NPSI, NTERM};
use super::mpoly::{HashMap, ParamPoly, NP};
use crate::model::{PairCoefficients, Species};
use std::f64::consts::PI;
use std::sync::Arc;

/// Degree in `M_i` of `L^4 x coefficient` (eq. 9.9).
pub const DEGREE: usize = 8;
/// Interpolation nodes: `L^4 x coefficient / M_j^nu` has degree `<= DEGREE - nu <= DEGREE - 1`
/// (`nu >= 1`, eq. 9.10), so `DEGREE` nodes are exact; one fewer fails the check of eq. 9.11
/// (tests/sonine_sweep_mass.rs).
pub const NODES: usize = DEGREE;

/// Check masses of eq. 9.11 (not nodes; the last one a heavy impurity, m_i/m_j = 999).
const CHECK: [f64; 3] = [0.137, 0.71, 0.999];

/// Relative tolerance of the check (eq. 9.11): the derivation's own rounding is ~1e-14 of a
/// row's largest coefficient and barycentric interpolation at Chebyshev nodes amplifies it by
/// the Lebesgue constant (< 3 for eight nodes) and by the spread of `L^4` over (0, 1); with one
/// node fewer (degree 6) the interpolation is off by ~1e-6 relative (tests/sonine_sweep_mass.rs).
pub const CHECK_TOL: f64 = 1e-10;

/// The impurity-host table as a function of the mass ratio, for fixed `kappa_i`, `kappa_j`,
/// `alpha_ij`, `beta_ij` (eqs. 9.9-9.11).
#[derive(Debug, Clone)]
pub struct MassSymbolicTable {
    kappa_i: f64,
    kappa_j: f64,
    pair: PairCoefficients,
    nodes: MassNodes,
    /// Distinct parameter monomials.
    monomials: Arc<Vec<[i8; NP]>>,
    /// `(monomial, psi * NTERM + term)`, sorted.
    slots: Vec<(u32, u32)>,
    /// `L(M_k)^4 x coefficient / M_j^nu` at the nodes, per slot entry (eq. 9.10).
    values: Vec<[f64; NODES]>,
    /// The tables derived from the rule at the check masses of eq. 9.11 (`m_i = M`,
    /// `m_j = 1 - M`, unit diameters, `n_j = 1`), for checks of what is built from this table.
    checks: Vec<(f64, MomentTable)>,
}

/// The distinct monomials, the entries `(monomial, psi * NTERM + term)` and their node values.
pub(crate) type NodeValues<'a> = (&'a [[i8; NP]], &'a [(u32, u32)], &'a [[f64; NODES]]);

/// `(psi * NTERM + term, monomial exponents)`.
type SlotKey = (u32, [i8; NP]);

/// The vanishing order in `M_j` of a coefficient of the monomial `e` (eq. 9.10).
fn nu(e: &[i8; NP]) -> i32 {
    nu_of(e[0], e[2])
}

/// The vanishing order in `M_j` of a coefficient whose monomial has `p_i^a q_i^c` (eq. 9.10).
pub(crate) fn nu_of(a: i8, c: i8) -> i32 {
    ((-a).max(0) + (-c).max(0)).max(1) as i32
}

fn big_l(m_i: f64, kappa_i: f64, kappa_j: f64) -> f64 {
    1.0 + (1.0 - m_i) / kappa_i + m_i / kappa_j
}

/// The impurity and host at unit diameters with masses `m`, `1 - m` (`M_i = m`).
fn unit_pair(m: f64, kappa_i: f64, kappa_j: f64) -> (Species, Species) {
    let unit = |mass: f64, kappa: f64| Species {
        mass,
        sigma: 1.0,
        kappa,
    };
    (unit(m, kappa_i), unit(1.0 - m, kappa_j))
}

/// The interpolation in `M_i` of eq. 9.10: the Chebyshev nodes of the first kind in (0, 1), their
/// barycentric weights, and `L(M_i)` of the pair's kappas.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MassNodes {
    /// The nodes `M_k`.
    pub(crate) nodes: [f64; NODES],
    weights: [f64; NODES],
    kappa_i: f64,
    kappa_j: f64,
}

impl MassNodes {
    fn chebyshev(kappa_i: f64, kappa_j: f64) -> Self {
        let nodes: [f64; NODES] = std::array::from_fn(|k| {
            0.5 - 0.5 * ((2 * k + 1) as f64 * PI / (2 * NODES) as f64).cos()
        });
        // barycentric weights of the Chebyshev points of the first kind
        let weights: [f64; NODES] = std::array::from_fn(|k| {
            let t = (2 * k + 1) as f64 * PI / (2 * NODES) as f64;
            (if k % 2 == 0 { 1.0 } else { -1.0 }) * t.sin()
        });
        MassNodes {
            nodes,
            weights,
            kappa_i,
            kappa_j,
        }
    }

    /// Barycentric weights at `M_i = m` (second kind, divided by `L(m)^4`; at a node, that node
    /// alone): `sum_k w_k v_k` of the node values `v_k = L^4 x coefficient / M_j^nu` is
    /// `coefficient / M_j^nu` (eq. 9.10).
    pub(crate) fn weights_at(&self, m: f64) -> [f64; NODES] {
        let l4 = big_l(m, self.kappa_i, self.kappa_j).powi(4);
        let mut w = [0.0; NODES];
        match self.nodes.iter().position(|&x| x == m) {
            Some(k) => w[k] = 1.0 / l4,
            None => {
                let raw: [f64; NODES] =
                    std::array::from_fn(|k| self.weights[k] / (m - self.nodes[k]));
                let total: f64 = raw.iter().sum();
                for k in 0..NODES {
                    w[k] = raw[k] / (total * l4);
                }
            }
        }
        w
    }
}

impl MassSymbolicTable {
    /// Derive the table at the nodes and check the interpolation at two further masses
    /// (eq. 9.11); `None` if the check fails. The masses and diameters of `si`, `sj` are ignored.
    pub fn derive(si: &Species, sj: &Species, pair: &PairCoefficients) -> Option<Self> {
        let nodes = MassNodes::chebyshev(si.kappa, sj.kappa);
        let at_mass = |m: f64| {
            let (a, b) = unit_pair(m, si.kappa, sj.kappa);
            MomentTable::derive(&a, &b, pair, 1.0)
        };
        let mut acc: HashMap<SlotKey, [f64; NODES]> = HashMap::default();
        for (k, &m) in nodes.nodes.iter().enumerate() {
            let l4 = big_l(m, si.kappa, sj.kappa).powi(4);
            let t = at_mass(m);
            for (psi, row) in t.table.iter().enumerate() {
                for (term, p) in row.iter().enumerate() {
                    for (e, c) in &p.terms {
                        acc.entry(((psi * NTERM + term) as u32, *e))
                            .or_insert([0.0; NODES])[k] = c * l4 / (1.0 - m).powi(nu(e));
                    }
                }
            }
        }
        let mut items: Vec<(SlotKey, [f64; NODES])> = acc.into_iter().collect();
        items.sort_by_key(|x| (x.0 .1, x.0 .0));
        let mut index: HashMap<[i8; NP], u32> = HashMap::default();
        let mut monomials = Vec::new();
        let mut slots = Vec::with_capacity(items.len());
        let mut values = Vec::with_capacity(items.len());
        for ((slot, e), v) in items {
            let id = *index.entry(e).or_insert_with(|| {
                monomials.push(e);
                (monomials.len() - 1) as u32
            });
            slots.push((id, slot));
            values.push(v);
        }
        let sym = MassSymbolicTable {
            kappa_i: si.kappa,
            kappa_j: sj.kappa,
            pair: *pair,
            nodes,
            monomials: Arc::new(monomials),
            slots,
            values,
            checks: Vec::new(),
        };
        let mut checks = Vec::with_capacity(CHECK.len());
        for m in CHECK {
            let (a, b) = sym.check_species(m);
            let direct = at_mass(m);
            if !sym.agrees_with(&direct, &sym.table_for(&a, &b, 1.0)) {
                return None;
            }
            checks.push((m, direct));
        }
        Some(MassSymbolicTable { checks, ..sym })
    }

    /// The unit-diameter impurity and host of the check mass `m` (`m_i = m`, `m_j = 1 - m`).
    pub(crate) fn check_species(&self, m: f64) -> (Species, Species) {
        unit_pair(m, self.kappa_i, self.kappa_j)
    }

    /// The tables derived from the rule at the check masses (eq. 9.11), with their `M_i`.
    pub(crate) fn checks(&self) -> &[(f64, MomentTable)] {
        &self.checks
    }

    /// The interpolation in `M_i` (nodes and weights).
    pub(crate) fn nodes(&self) -> MassNodes {
        self.nodes
    }

    /// The distinct parameter monomials, the entries `(monomial, psi * NTERM + term)` and their
    /// values `L^4 x coefficient / M_j^nu` at the nodes (eq. 9.10).
    pub(crate) fn node_values(&self) -> NodeValues<'_> {
        (&self.monomials, &self.slots, &self.values)
    }

    /// Whether this symbolic table serves the pair (same kappas, alpha, beta).
    pub fn serves(&self, si: &Species, sj: &Species, pair: &PairCoefficients) -> bool {
        self.kappa_i == si.kappa && self.kappa_j == sj.kappa && self.pair == *pair
    }

    /// Coefficients of two tables agree row by row to [`CHECK_TOL`] of the row's largest
    /// coefficient (both tables' monomial sets: a coefficient missing from one counts as zero).
    fn agrees_with(&self, direct: &MomentTable, interpolated: &MomentTable) -> bool {
        for psi in 0..NPSI {
            let mut scale = 0.0f64;
            let mut diff: HashMap<(usize, [i8; NP]), f64> = HashMap::default();
            for term in 0..NTERM {
                for (e, c) in &direct.table[psi][term].terms {
                    scale = scale.max(c.abs());
                    *diff.entry((term, *e)).or_insert(0.0) += c;
                }
                for (e, c) in &interpolated.table[psi][term].terms {
                    *diff.entry((term, *e)).or_insert(0.0) -= c;
                }
            }
            // a NaN difference fails too
            if !diff.values().all(|d| d.abs() <= CHECK_TOL * scale) {
                return false;
            }
        }
        true
    }

    /// The table of `si` colliding with `sj` at density `n_j` (eq. 9.10): every coefficient
    /// interpolated at `M_i = m_i/(m_i + m_j)`; the scales and the prefactor are those of
    /// `MomentTable::derive` (the kappas must be this table's, see [`MassSymbolicTable::serves`]).
    pub fn table_for(&self, si: &Species, sj: &Species, n_j: f64) -> MomentTable {
        let m = si.mass / (si.mass + sj.mass);
        let w = self.nodes.weights_at(m);
        let m_j = 1.0 - m;
        let pow_mj: [f64; 9] = std::array::from_fn(|n| m_j.powi(n as i32));
        let mut table: Vec<Vec<ParamPoly>> = (0..NPSI)
            .map(|_| (0..NTERM).map(|_| ParamPoly::default()).collect())
            .collect();
        let mut entries = Vec::with_capacity(self.slots.len());
        for (&(id, slot), v) in self.slots.iter().zip(&self.values) {
            let e = self.monomials[id as usize];
            let c: f64 = (0..NODES).map(|k| w[k] * v[k]).sum::<f64>() * pow_mj[nu(&e) as usize];
            entries.push((id, slot, c));
            let (psi, term) = (slot as usize / NTERM, slot as usize % NTERM);
            table[psi][term]
                .terms
                .push((self.monomials[id as usize], c));
        }
        for row in &mut table {
            for p in row.iter_mut() {
                p.terms.sort_by_key(|t| t.0);
            }
        }
        MomentTable::from_compiled(table, self.monomials.clone(), entries, si, sj, n_j)
    }
}
