//! The impurity in the tracer limit with the sixth-degree form, at the table's level
//! (derivations/sonine.md §6, eq. 6.4): unknowns `ln tau_tr, ln tau_rot` and the impurity's
//! cumulants; equations `xi_1^tr = xi_1^rot = zeta` (eq. 6.1) and the balances (4.6) with
//! `xi_1 = zeta`.

use super::super::newton::{continuation, NoConvergence};
use super::super::trust::Trust;
use super::balances::{balances, rates, rates0};
use super::form::{Form, StateMoments};
use super::host::{max_abs, SixthHost};
use super::table::SixthTable;
use crate::model::ImpurityProblem;
use crate::theory::impurity::impurity_hcs;
use crate::theory::rates::collision_frequency_12;
use serde::Serialize;

/// An impurity solution of the extended form.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SixthImpurity {
    /// T1tr/T2tr.
    pub tau_tr: f64,
    /// T1rot/T2rot.
    pub tau_rot: f64,
    /// The impurity's cumulants (order of [`super::form::NAMES`]).
    pub cumulants: Vec<f64>,
    /// Trust from the larger of the impurity's and the host's cumulants (eq. 7.1).
    pub trust: Trust,
}

/// Why there is no impurity solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SixthImpurityFailure {
    /// The Maxwellian theory has no physical branch to continue from.
    NoMaxwellianHcs,
    /// Newton with continuation did not converge.
    NoConvergence(NoConvergence),
}

/// The impurity-host table for `form`.
pub fn impurity_table(p: &ImpurityProblem, form: Form) -> SixthTable {
    SixthTable::derive(&p.impurity, &p.host, &p.pair12, 1.0, form)
}

/// The impurity-host table with the bilinear terms (level 2).
pub fn impurity_table_quadratic(p: &ImpurityProblem, form: Form) -> SixthTable {
    SixthTable::derive_quadratic(&p.impurity, &p.host, &p.pair12, 1.0, form)
}

/// Solve the impurity (eqs. 6.1, 4.6) given the host's solution of the same form. Continuation
/// as in §6: lambda scales every correction and moves theta, zeta from the Maxwellian host.
pub fn sixth_impurity_with_table(
    p: &ImpurityProblem,
    host: &SixthHost,
    table: &SixthTable,
) -> Result<SixthImpurity, SixthImpurityFailure> {
    let n = table.form.n();
    let sm = StateMoments::derive(n);
    let maxwell = impurity_hcs(p);
    let (Some((tau_tr0, tau_rot0)), Some(h0)) = (
        maxwell
            .physical_branch()
            .and_then(|b| Some((b.tau_tr?, b.tau_rot?))),
        maxwell.host.theta(),
    ) else {
        return Err(SixthImpurityFailure::NoMaxwellianHcs);
    };
    let zeta0 = maxwell.host.zeta();
    let mu = p.mass_ratio();
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let f = |x: &[f64], lambda: f64| {
        let (tau_tr, tau_rot) = (x[0].exp(), x[1].exp());
        let theta = h0 + lambda * (host.theta - h0);
        let zeta = zeta0 + lambda * (host.zeta - zeta0);
        let a1 = &x[2..];
        let a2: Vec<f64> = host.cumulants.iter().map(|a| lambda * a).collect();
        let tv = table.terms(tau_tr, theta * tau_rot, 1.0, theta);
        let xi = rates(&tv, a1, &a2, lambda);
        let r = balances(&tv, &sm, (zeta, zeta), rates0(&tv), a1, &a2, lambda);
        let nu = collision_frequency_12(1.0, sigma12, tau_tr, mu, 1.0, 1.0);
        let v: Vec<f64> = [xi.0 - zeta, xi.1 - zeta]
            .into_iter()
            .chain(r)
            .map(|r| r / nu)
            .collect();
        v.iter().all(|z| z.is_finite()).then_some(v)
    };
    let mut x0 = vec![0.0; n + 2];
    x0[0] = tau_tr0.ln();
    x0[1] = tau_rot0.ln();
    let x = continuation(&f, &x0).map_err(SixthImpurityFailure::NoConvergence)?;
    let cumulants = x[2..].to_vec();
    Ok(SixthImpurity {
        tau_tr: x[0].exp(),
        tau_rot: x[1].exp(),
        trust: Trust::from_max(max_abs(&cumulants).max(max_abs(&host.cumulants))),
        cumulants,
    })
}
