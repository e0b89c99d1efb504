//! The impurity-host table contracted with a fixed host (derivations/sonine.md §9, eqs. 9.3-9.5).
//!
//! In a sweep the host is solved once; what the impurity's solve needs of the table is then a
//! function of its two temperature ratios only. With the host's temperatures (`T2tr = 1`,
//! `T2rot = theta`) and cumulants fixed, `q_j = p_j (b_j/a_j)^{1/2}` (eq. 3.3) and
//! `sqrt(2 s) = sqrt(2 a_j)/p_j`, so every parameter monomial `p_i^a p_j^b q_i^c q_j^d` of the table
//! times the prefactor is a constant times `p_i^a p_j^(b+d-1) q_i^c` (eq. 9.3), and the host's
//! cumulants `a^(2)` contract the 25 terms of eq. 3.9 into the five of a function linear in the
//! impurity's cumulants (eq. 9.4):
//!
//! `P[psi] = C0[psi] + sum_k a_k^(1) C1_k[psi]`, `C0 = T_0 + sum_l a_l^(2) T_l^(j)`,
//! `C1_k = T_k^(i) + sum_l a_l^(2) T_kl^(ij)` (level 2; level 1 drops `T_kl^(ij)`).
//!
//! The table is polynomial in the parameters, so its derivatives in `x = ln tau_tr`,
//! `y = ln tau_rot` are exact too (eq. 9.5): with `a_i ∝ tau_tr`, `b_i ∝ tau_rot` and
//! `s = a_i + a_j`, `d ln(p_i^a p_j^e q_i^c)/dx = (a - (a + e + c) p_i^2)/2` and `.../dy = c/2`.
//! One evaluation gives the values and both derivatives of all slots.
//!
//! [`ContractedTable`] is what the reduced route evaluates; [`HostContracted`] adds the full
//! table, for the general route. The contraction itself ([`contract_dense`]) is shared with the
//! contraction of the mass-symbolic table (`mass_contracted.rs`, eqs. 9.12-9.14).

use super::engine::{Entry, Level, MomentTable, NCUM, NPSI, NTERM};
use super::engine::{C2, W2};
use super::host::SonineHost;
use super::mpoly::NP;
use std::sync::Arc;

/// Slots per moment: the constant `C0` and the four coefficients `C1_k` (eq. 9.4).
pub const PER_PSI: usize = 1 + NCUM;
/// Slot of the impurity's cumulant-free `P[c^2]` (level 1 linearises with it, eq. 4.4).
pub const T0_C2: usize = NPSI * PER_PSI;
/// Slot of the impurity's cumulant-free `P[w^2]`.
pub const T0_W2: usize = T0_C2 + 1;
/// Number of slots.
pub const NSLOT: usize = T0_W2 + 1;

/// Largest exponent magnitude of the reduced monomials (the table's exponents fit 20, test
/// `table_exponents_fit_the_power_table`; `b + d - 1` stays within it).
const EMAX: usize = 24;

/// One reduced monomial `p_i^a p_j^e q_i^c`.
#[derive(Debug, Clone)]
pub(crate) struct Mono {
    pub(crate) exps: [i8; 3],
    /// `a/2`.
    ha: f64,
    /// `(a + e + c)/2`.
    hd: f64,
    /// `c/2`.
    hc: f64,
}

/// Where the entries of a contracted table are: slot by slot (each slot's entries in the order
/// of the monomials), so that an evaluation sums each slot in registers.
#[derive(Debug, Clone)]
pub(crate) struct SlotMajor {
    /// The monomial of every entry.
    pub(crate) mono_of: Arc<Vec<u32>>,
    /// Slot `s` has the entries `slot_start[s]..slot_start[s + 1]`.
    pub(crate) slot_start: [u32; NSLOT + 1],
}

impl SlotMajor {
    /// The entries of `slot`.
    pub(crate) fn range(&self, slot: usize) -> std::ops::Range<usize> {
        self.slot_start[slot] as usize..self.slot_start[slot + 1] as usize
    }
}

/// The distinct reduced monomials (eq. 9.3) of a table's monomials.
pub(crate) struct ReducedKeys {
    /// Sorted, distinct.
    pub(crate) keys: Vec<[i8; 3]>,
    /// The key index of every monomial of the table.
    key_id: Vec<usize>,
    /// `(b_j/a_j)^(d/2) x scale` of every monomial (`q_j = p_j (b_j/a_j)^{1/2}`, eq. 9.3).
    factor: Vec<f64>,
}

impl ReducedKeys {
    /// The reduced keys of `monomials` with the host's `ratio = (b_j/a_j)^{1/2}`, every
    /// monomial's constant factor multiplied by `scale` (`sqrt(2 a_j)`, or 1).
    pub(crate) fn new(monomials: &[[i8; NP]], ratio: f64, scale: f64) -> Self {
        let key_of = |e: &[i8; NP]| [e[0], e[1] + e[3] - 1, e[2]];
        let mut keys: Vec<[i8; 3]> = monomials.iter().map(key_of).collect();
        keys.sort_unstable();
        keys.dedup();
        let key_id = monomials
            .iter()
            .map(|e| keys.binary_search(&key_of(e)).expect("key listed"))
            .collect();
        let factor = monomials
            .iter()
            .map(|e| ratio.powi(e[3] as i32) * scale)
            .collect();
        ReducedKeys {
            keys,
            key_id,
            factor,
        }
    }
}

/// The host's `(b_j/a_j)^{1/2}` from the table's inverse scales (eq. 9.3).
pub(crate) fn host_ratio(theta: f64, inv_m_j: f64, inv_inertia_j: f64) -> f64 {
    (theta * inv_inertia_j / inv_m_j).sqrt()
}

/// Contract `entries` `(monomial, psi * NTERM + term, coefficient)` of a table whose monomials
/// have the reduced keys `rk` with the host's cumulants `a2` at `level` (eq. 9.4): the dense
/// key x slot matrix of `sum coefficient x factor x host weight`, in the entries' order.
pub(crate) fn contract_dense(
    rk: &ReducedKeys,
    entries: impl Iterator<Item = Entry>,
    a2: [f64; NCUM],
    level: Level,
) -> Vec<f64> {
    let mut dense = vec![0.0f64; rk.keys.len() * NSLOT];
    for (id, flat, c) in entries {
        let row = rk.key_id[id as usize] * NSLOT;
        let c = c * rk.factor[id as usize];
        let (psi, term) = (flat as usize / NTERM, flat as usize % NTERM);
        let base = row + psi * PER_PSI;
        if term == 0 {
            dense[base] += c;
            if psi == C2 {
                dense[row + T0_C2] += c;
            }
            if psi == W2 {
                dense[row + T0_W2] += c;
            }
        } else if term <= NCUM {
            dense[base + term] += c;
        } else if term <= 2 * NCUM {
            dense[base] += c * a2[term - 1 - NCUM];
        } else if level == Level::Quadratic {
            let kl = term - 1 - 2 * NCUM;
            dense[base + 1 + kl / NCUM] += c * a2[kl % NCUM];
        }
    }
    dense
}

/// A contracted table's reduced monomials, where its entries are, their values, and the exponent
/// ranges of `p_i, p_j, q_i`.
pub(crate) type ReducedEntries<T> = (Vec<Mono>, SlotMajor, Vec<T>, [(i8, i8); 3]);

/// The reduced monomials with at least one entry, their entries `entry(key, slot)` for the slots
/// where `entry` gives one (slot-major), and the exponent ranges of `p_i, p_j, q_i`.
pub(crate) fn monomials_with<T>(
    keys: &[[i8; 3]],
    mut entry: impl FnMut(usize, usize) -> Option<T>,
) -> ReducedEntries<T> {
    let mut monos: Vec<Mono> = Vec::with_capacity(keys.len());
    let mut per_slot: Vec<Vec<(u32, T)>> = (0..NSLOT).map(|_| Vec::new()).collect();
    let mut ranges = [(0i8, 0i8); 3];
    for (k, key) in keys.iter().enumerate() {
        let id = monos.len() as u32;
        let mut any = false;
        for (slot, list) in per_slot.iter_mut().enumerate() {
            if let Some(c) = entry(k, slot) {
                list.push((id, c));
                any = true;
            }
        }
        if !any {
            continue;
        }
        let (a, e, cc) = (key[0] as f64, key[1] as f64, key[2] as f64);
        monos.push(Mono {
            exps: *key,
            ha: 0.5 * a,
            hd: 0.5 * (a + e + cc),
            hc: 0.5 * cc,
        });
        for (r, &x) in ranges.iter_mut().zip(key.iter()) {
            r.0 = r.0.min(x);
            r.1 = r.1.max(x);
        }
    }
    assert!(
        ranges
            .iter()
            .all(|r| r.0 as isize >= -(EMAX as isize) && r.1 as usize <= EMAX),
        "reduced exponents {ranges:?} beyond {EMAX}"
    );
    let mut slot_start = [0u32; NSLOT + 1];
    let mut mono_of = Vec::new();
    let mut values = Vec::new();
    for (slot, list) in per_slot.into_iter().enumerate() {
        for (id, c) in list {
            mono_of.push(id);
            values.push(c);
        }
        slot_start[slot + 1] = mono_of.len() as u32;
    }
    let layout = SlotMajor {
        mono_of: Arc::new(mono_of),
        slot_start,
    };
    (monos, layout, values, ranges)
}

/// The impurity-host table at a fixed host (eqs. 9.3-9.4): what the reduced route evaluates.
#[derive(Debug, Clone)]
pub struct ContractedTable {
    pub(crate) monos: Arc<Vec<Mono>>,
    /// Where the entries are.
    pub(crate) layout: SlotMajor,
    /// The coefficient of every entry.
    pub(crate) coefs: Arc<Vec<f64>>,
    /// `n_j sigma_ij^2 4 pi`.
    pub(crate) prefactor: f64,
    pub(crate) inv_m_i: f64,
    pub(crate) inv_inertia_i: f64,
    pub(crate) a_j: f64,
    pub(crate) theta: f64,
    /// Ranges of the exponents (lo, hi) of p_i, p_j, q_i.
    pub(crate) ranges: [(i8, i8); 3],
    /// The level the contraction was made at.
    pub level: Level,
    /// The host it was contracted with.
    pub host: SonineHost,
}

/// The contracted table with the full table kept for the general route.
#[derive(Debug, Clone)]
pub struct HostContracted {
    /// The contracted table.
    pub contracted: ContractedTable,
    /// The full table (the general route falls back to it).
    pub table: MomentTable,
}

/// Values and derivatives in `x = ln tau_tr`, `y = ln tau_rot` of every slot at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotValues {
    /// Values.
    pub v: [f64; NSLOT],
    /// d/dx.
    pub dx: [f64; NSLOT],
    /// d/dy.
    pub dy: [f64; NSLOT],
}

impl HostContracted {
    /// Contract the impurity-host `table` with the host's Sonine solution at `level` (eq. 9.4).
    pub fn new(table: &MomentTable, host: &SonineHost, level: Level) -> Self {
        let (monomials, entries, prefactor, inv) = table.compiled();
        let [inv_m_i, inv_m_j, inv_inertia_i, inv_inertia_j] = inv;
        let a_j = inv_m_j;
        let root2aj = (2.0 * a_j).sqrt();
        let ratio = host_ratio(host.theta, inv_m_j, inv_inertia_j);
        let rk = ReducedKeys::new(monomials, ratio, root2aj);
        // dense accumulation key x slot, in the table's entry order (eq. 9.4)
        let dense = contract_dense(
            &rk,
            entries.iter().copied(),
            host.cumulants.to_array(),
            level,
        );
        let (monos, layout, coefs, ranges) = monomials_with(&rk.keys, |k, slot| {
            let c = dense[k * NSLOT + slot];
            (c != 0.0).then_some(c)
        });
        HostContracted {
            contracted: ContractedTable {
                monos: Arc::new(monos),
                layout,
                coefs: Arc::new(coefs),
                prefactor,
                inv_m_i,
                inv_inertia_i,
                a_j,
                theta: host.theta,
                ranges,
                level,
                host: *host,
            },
            table: table.clone(),
        }
    }

    /// The same contraction at other diameters (eq. 3.12: only the prefactor changes).
    pub fn for_sizes(&self, sigma_i: f64, sigma_j: f64, n_j: f64) -> Self {
        let table = self.table.for_sizes(sigma_i, sigma_j, n_j);
        let prefactor = table.compiled().2;
        HostContracted {
            contracted: ContractedTable {
                prefactor,
                ..self.contracted.clone()
            },
            table,
        }
    }

    /// Number of stored coefficients (for the note's cost accounting).
    pub fn len(&self) -> usize {
        self.contracted.len()
    }

    /// Whether empty (never, for a derived table).
    pub fn is_empty(&self) -> bool {
        self.contracted.is_empty()
    }

    /// Values and derivatives of every slot at `tau_tr`, `tau_rot` (eqs. 9.3-9.5).
    pub fn eval(&self, tau_tr: f64, tau_rot: f64) -> SlotValues {
        self.contracted.eval(tau_tr, tau_rot)
    }
}

impl ContractedTable {
    /// Number of stored coefficients.
    pub fn len(&self) -> usize {
        self.coefs.len()
    }

    /// Whether empty (never, for a derived table).
    pub fn is_empty(&self) -> bool {
        self.coefs.is_empty()
    }

    /// Values and derivatives of every slot at `tau_tr`, `tau_rot` (eqs. 9.3-9.5).
    pub fn eval(&self, tau_tr: f64, tau_rot: f64) -> SlotValues {
        let a_i = tau_tr * self.inv_m_i;
        let b_i = self.theta * tau_rot * self.inv_inertia_i;
        let s = a_i + self.a_j;
        let x = [(a_i / s).sqrt(), (self.a_j / s).sqrt(), (b_i / s).sqrt()];
        let p2 = a_i / s;
        let mut pw = [[0.0f64; 2 * EMAX + 1]; 3];
        for k in 0..3 {
            let (lo, hi) = self.ranges[k];
            let t = &mut pw[k];
            t[EMAX] = 1.0;
            for n in 1..=hi.max(0) as usize {
                t[EMAX + n] = t[EMAX + n - 1] * x[k];
            }
            let inv = 1.0 / x[k];
            for n in 1..=(-lo).max(0) as usize {
                t[EMAX - n] = t[EMAX - n + 1] * inv;
            }
        }
        let mut out = SlotValues {
            v: [0.0; NSLOT],
            dx: [0.0; NSLOT],
            dy: [0.0; NSLOT],
        };
        let at = |k: usize, n: i8| pw[k][(EMAX as isize + n as isize) as usize];
        // every monomial's value and derivatives once, then each slot summed in registers (in
        // the monomials' order)
        let vals: Vec<[f64; 3]> = self
            .monos
            .iter()
            .map(|m| {
                let val = at(0, m.exps[0]) * at(1, m.exps[1]) * at(2, m.exps[2]);
                [val, val * (m.ha - m.hd * p2), val * m.hc]
            })
            .collect();
        let f = self.prefactor;
        for slot in 0..NSLOT {
            let range = self.layout.range(slot);
            let (mut v, mut dx, mut dy) = (0.0, 0.0, 0.0);
            for (&m, &c) in self.layout.mono_of[range.clone()]
                .iter()
                .zip(&self.coefs[range])
            {
                let x = &vals[m as usize];
                v += c * x[0];
                dx += c * x[1];
                dy += c * x[2];
            }
            out.v[slot] = v * f;
            out.dx[slot] = dx * f;
            out.dy[slot] = dy * f;
        }
        out
    }
}
