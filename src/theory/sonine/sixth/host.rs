//! The host's HCS with the sixth-degree form at the table's level (derivations/sonine.md §5,
//! eq. 5.4): unknowns `ln theta` and the cumulants of the form; `xi^tr = xi^rot` and the
//! balances (4.6).

use super::super::newton::{continuation, newton, NoConvergence};
use super::super::trust::Trust;
use super::balances::{balances, rates, rates0};
use super::form::{Form, StateMoments};
use super::table::SixthTable;
use crate::model::ImpurityProblem;
use crate::theory::host::{host_hcs, HostState};
use serde::Serialize;

/// A host solution of the extended form.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SixthHost {
    /// theta = T2rot/T2tr (1 when rotation is decoupled, irrelevant there).
    pub theta: f64,
    /// Cooling rate (units of n2 sigma2^2 sqrt(T2tr/m2)).
    pub zeta: f64,
    /// The cumulants in the order of [`super::form::NAMES`] (the form's first n).
    pub cumulants: Vec<f64>,
    /// Trust (eq. 7.1) from the largest |cumulant|.
    pub trust: Trust,
    /// beta22 = -1: only the translational cumulants (a20, a30) have balances (eq. 5.3).
    pub rotation_decoupled: bool,
}

/// The host's table for `form` (derive once per host).
pub fn host_table(p: &ImpurityProblem, form: Form) -> SixthTable {
    SixthTable::derive(&p.host, &p.host, &p.pair22, 1.0, form)
}

/// The host's table with the bilinear terms (level 2).
pub fn host_table_quadratic(p: &ImpurityProblem, form: Form) -> SixthTable {
    SixthTable::derive_quadratic(&p.host, &p.host, &p.pair22, 1.0, form)
}

/// Solve with the cumulants of index `fixed_zero` held at zero (their balances dropped): the
/// reduction check of the extended form to the fourth-degree one.
pub fn sixth_host_constrained(
    p: &ImpurityProblem,
    table: &SixthTable,
    fixed_zero: &[usize],
) -> Result<SixthHost, NoConvergence> {
    let n = table.form.n();
    let sm = StateMoments::derive(n);
    let free: Vec<usize> = (0..n).filter(|k| !fixed_zero.contains(k)).collect();
    let full = |x: &[f64]| {
        let mut a = vec![0.0; n];
        for (i, &k) in free.iter().enumerate() {
            a[k] = x[i];
        }
        a
    };
    match host_hcs(p) {
        HostState::RotationDecoupled { .. } => {
            // eq. 5.3: translational cumulants a20 (and a30) only, theta irrelevant
            let tr: Vec<usize> = free.iter().copied().filter(|&k| k == 0 || k == 4).collect();
            let f = |x: &[f64]| {
                let mut a = vec![0.0; n];
                for (i, &k) in tr.iter().enumerate() {
                    a[k] = x[i];
                }
                let tv = table.terms(1.0, 1.0, 1.0, 1.0);
                let xi = rates(&tv, &a, &a, 1.0);
                let r = balances(&tv, &sm, xi, rates0(&tv), &a, &a, 1.0);
                Some(tr.iter().map(|&k| r[k]).collect())
            };
            let x = newton(&f, &vec![0.0; tr.len()]).map_err(|residual| NoConvergence {
                residual,
                lambda: 1.0,
            })?;
            let mut a = vec![0.0; n];
            for (i, &k) in tr.iter().enumerate() {
                a[k] = x[i];
            }
            let tv = table.terms(1.0, 1.0, 1.0, 1.0);
            Ok(SixthHost {
                theta: 1.0,
                zeta: rates(&tv, &a, &a, 1.0).0,
                trust: Trust::from_max(max_abs(&a)),
                cumulants: a,
                rotation_decoupled: true,
            })
        }
        HostState::Hcs(h) => {
            let f = |x: &[f64], lambda: f64| {
                let theta = x[0].exp();
                let a = full(&x[1..]);
                let tv = table.terms(1.0, theta, 1.0, theta);
                let xi = rates(&tv, &a, &a, lambda);
                let r = balances(&tv, &sm, xi, rates0(&tv), &a, &a, lambda);
                let v: Vec<f64> = std::iter::once(xi.0 - xi.1)
                    .chain(free.iter().map(|&k| r[k]))
                    .collect();
                v.iter().all(|z| z.is_finite()).then_some(v)
            };
            let mut x0 = vec![0.0; free.len() + 1];
            x0[0] = h.theta.ln();
            let x = continuation(&f, &x0)?;
            let theta = x[0].exp();
            let a = full(&x[1..]);
            let tv = table.terms(1.0, theta, 1.0, theta);
            let xi = rates(&tv, &a, &a, 1.0);
            Ok(SixthHost {
                theta,
                zeta: 0.5 * (xi.0 + xi.1),
                trust: Trust::from_max(max_abs(&a)),
                cumulants: a,
                rotation_decoupled: false,
            })
        }
    }
}

/// Solve the host's HCS of the extended form at the level of `table` (eq. 5.4).
pub fn sixth_host_with_table(
    p: &ImpurityProblem,
    table: &SixthTable,
) -> Result<SixthHost, NoConvergence> {
    sixth_host_constrained(p, table, &[])
}

/// As [`sixth_host_with_table`], deriving the table.
pub fn sixth_host(p: &ImpurityProblem, form: Form) -> Result<SixthHost, NoConvergence> {
    sixth_host_with_table(p, &host_table(p, form))
}

pub(crate) fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}
