//! The impurity-host table contracted with a fixed host, symbolic in the mass ratio
//! (derivations/sonine.md §9, eqs. 9.12-9.14): what a point of an equal-density sweep needs.
//!
//! The contraction with the host (eq. 9.4) is linear in the table's coefficients, and the
//! coefficients are interpolated in `M_i` (eq. 9.10). So contraction and interpolation commute:
//! contracting the mass-symbolic table's node values gives the node values of the contracted
//! coefficients. All the monomials `p_i^a p_j^b q_i^c q_j^d` that one reduced monomial
//! `p_i^a p_j^e q_i^c` (eq. 9.3) gathers have the same `a`, `c`, hence the same vanishing order
//! `nu` (eq. 9.10), so every contracted coefficient is
//!
//! `sqrt(2 a_j) M_j^nu R(M_i) / L(M_i)^4`, `R` of degree `<= 8 - nu <= 7` (eq. 9.12),
//!
//! with `R` at the nodes the contraction of the node values (eq. 9.13); the host's
//! `(b_j/a_j)^{1/2}` does not depend on its mass at unit diameter (`I_j = kappa_j m_j/4`). A point
//! costs one barycentric sum per contracted coefficient (`NODES` products) instead of building
//! the full table (every coefficient of every term) and contracting it. Checked when made
//! (eq. 9.14): at the check masses of eq. 9.11 the interpolated contraction must equal the
//! contraction of the table derived there from the rule, coefficient by coefficient; else
//! [`MassContracted::new`] returns `None` and the caller takes the per-point route.

use super::contracted::{
    contract_dense, host_ratio, monomials_with, ContractedTable, HostContracted, Mono, ReducedKeys,
    SlotMajor, NSLOT, PER_PSI, T0_C2, T0_W2,
};
use super::engine::{prefactor, Level, C2, W2};
use super::host::SonineHost;
use super::mass_symbolic::{nu_of, MassNodes, MassSymbolicTable, CHECK_TOL, DEGREE, NODES};
use super::mpoly::HashMap;
use crate::model::Species;
use std::sync::Arc;

/// The contracted table as a function of the mass ratio, for one host solution (eqs. 9.12-9.13).
#[derive(Debug, Clone)]
pub struct MassContracted {
    nodes: MassNodes,
    monos: Arc<Vec<Mono>>,
    /// Where the entries are.
    layout: SlotMajor,
    /// `nu` of every entry's monomial (eq. 9.12).
    nu: Vec<u8>,
    /// `R` of every entry at each node (eq. 9.13), node by node (a point's sum over the nodes
    /// is then `NODES` passes over contiguous vectors).
    values: [Vec<f64>; NODES],
    ranges: [(i8, i8); 3],
    level: Level,
    host: SonineHost,
}

impl MassContracted {
    /// Contract the mass-symbolic table's node values with the host's Sonine solution `host`
    /// (species `host_species`) at `level` (eq. 9.13) and check the result at the check masses
    /// (eq. 9.14); `None` if the check fails.
    pub fn new(
        sym: &MassSymbolicTable,
        host: &SonineHost,
        host_species: &Species,
        level: Level,
    ) -> Option<Self> {
        let (monomials, entries, node_values) = sym.node_values();
        let unit = Species {
            sigma: 1.0,
            ..*host_species
        };
        let ratio = host_ratio(host.theta, 1.0 / unit.mass, 1.0 / unit.inertia());
        let rk = ReducedKeys::new(monomials, ratio, 1.0);
        let a2 = host.cumulants.to_array();
        let dense: Vec<Vec<f64>> = (0..NODES)
            .map(|k| {
                let at_node = entries
                    .iter()
                    .zip(node_values)
                    .map(|(&(id, flat), v)| (id, flat, v[k]));
                contract_dense(&rk, at_node, a2, level)
            })
            .collect();
        let (monos, layout, flat, ranges) = monomials_with(&rk.keys, |key, slot| {
            let v: [f64; NODES] = std::array::from_fn(|k| dense[k][key * NSLOT + slot]);
            v.iter().any(|&x| x != 0.0).then_some(v)
        });
        let nu = layout
            .mono_of
            .iter()
            .map(|&m| {
                let e = monos[m as usize].exps;
                nu_of(e[0], e[2]) as u8
            })
            .collect();
        let values = std::array::from_fn(|k| flat.iter().map(|v| v[k]).collect());
        let mc = MassContracted {
            nodes: sym.nodes(),
            monos: Arc::new(monos),
            layout,
            nu,
            values,
            ranges,
            level,
            host: *host,
        };
        let checked = sym.checks().iter().all(|(m, direct)| {
            let (a, b) = sym.check_species(*m);
            let want = HostContracted::new(direct, host, level).contracted;
            agrees(&want, &mc.at(&a, &b, 1.0), 1.0 - m)
        });
        checked.then_some(mc)
    }

    /// The host this contraction belongs to.
    pub fn host(&self) -> &SonineHost {
        &self.host
    }

    /// The level it was made at.
    pub fn level(&self) -> Level {
        self.level
    }

    /// Number of contracted coefficients (each `NODES` node values).
    pub fn len(&self) -> usize {
        self.nu.len()
    }

    /// Whether empty (never, for a derived table).
    pub fn is_empty(&self) -> bool {
        self.nu.is_empty()
    }

    /// The contracted table of `si` colliding with the host `sj` at density `n_j` (eq. 9.12):
    /// every coefficient interpolated at `M_i = m_i/(m_i + m_j)`. The kappas, `alpha_12`,
    /// `beta_12` must be the mass-symbolic table's and `sj` the host this was made with (up to
    /// its mass and diameter).
    pub fn at(&self, si: &Species, sj: &Species, n_j: f64) -> ContractedTable {
        let m = si.mass / (si.mass + sj.mass);
        let w = self.nodes.weights_at(m);
        let m_j = 1.0 - m;
        let a_j = 1.0 / sj.mass;
        let root2aj = (2.0 * a_j).sqrt();
        let scale: [f64; DEGREE + 1] = std::array::from_fn(|n| root2aj * m_j.powi(n as i32));
        // sum_k w_k R_k, node by node over contiguous vectors (vectorised), then the scale
        let mut coefs = self.values[0]
            .iter()
            .map(|v| w[0] * v)
            .collect::<Vec<f64>>();
        for (wk, col) in w.iter().zip(&self.values).skip(1) {
            for (c, v) in coefs.iter_mut().zip(col) {
                *c += wk * v;
            }
        }
        for (c, &nu) in coefs.iter_mut().zip(&self.nu) {
            *c *= scale[nu as usize];
        }
        let ui = Species { sigma: 1.0, ..*si };
        ContractedTable {
            monos: self.monos.clone(),
            layout: self.layout.clone(),
            coefs: Arc::new(coefs),
            prefactor: prefactor(si.sigma, sj.sigma, n_j),
            inv_m_i: 1.0 / si.mass,
            inv_inertia_i: 1.0 / ui.inertia(),
            a_j,
            theta: self.host.theta,
            ranges: self.ranges,
            level: self.level,
            host: self.host,
        }
    }
}

/// The moment row of a slot (`T0_C2`, `T0_W2` belong to `c^2`, `w^2`).
fn row_of(slot: usize) -> usize {
    match slot {
        T0_C2 => C2,
        T0_W2 => W2,
        s => s / PER_PSI,
    }
}

/// Two contracted tables at the same mass agree (eq. 9.14): every coefficient divided by
/// `M_j^nu` (so a heavy impurity's small coefficients count at their own precision) to
/// [`CHECK_TOL`] of the largest such value of its moment row; a coefficient missing from one
/// counts as zero, a NaN fails.
fn agrees(direct: &ContractedTable, interpolated: &ContractedTable, m_j: f64) -> bool {
    let mut diff: HashMap<([i8; 3], u32), f64> = HashMap::default();
    let mut scale = [0.0f64; NSLOT];
    let mut add = |t: &ContractedTable, sign: f64, scale: &mut [f64; NSLOT]| {
        for slot in 0..NSLOT {
            let range = t.layout.range(slot);
            for (&m, &c) in t.layout.mono_of[range.clone()].iter().zip(&t.coefs[range]) {
                let e = t.monos[m as usize].exps;
                let r = c * m_j.powi(-nu_of(e[0], e[2]));
                if sign > 0.0 {
                    let row = &mut scale[row_of(slot)];
                    *row = row.max(r.abs());
                }
                *diff.entry((e, slot as u32)).or_insert(0.0) += sign * r;
            }
        }
    };
    add(direct, 1.0, &mut scale);
    add(interpolated, -1.0, &mut scale);
    diff.iter()
        .all(|((_, slot), d)| d.abs() <= CHECK_TOL * scale[row_of(*slot as usize)])
}
