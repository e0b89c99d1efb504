//! The impurity's Sonine HCS in the tracer limit (derivations/sonine.md §6): Boltzmann-Lorentz
//! moment balances of species 1 against the host's Sonine distribution. Unknowns
//! `ln tau_tr, ln tau_rot, a20, a02, a11, b` of species 1; equations `xi_1^tr = xi_1^rot = zeta`
//! (eq. 6.1) and the fourth-degree balances (eq. 4.2) with `xi_1 = zeta`.

use super::balances::{fourth_degree_in, rate_factors, Xi};
use super::engine::{Cumulants, Level, MomentTable, PairTemps, C2, NPSI, W2};
use super::host::{SonineHost, SonineHostState};
use super::newton::{continuation, NoConvergence};
use super::trust::Trust;
use crate::model::ImpurityProblem;
use crate::theory::impurity::impurity_hcs;
use crate::theory::rates::collision_frequency_12;
use serde::Serialize;

/// The impurity's Sonine HCS values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SonineImpurity {
    /// tau_tr = T1tr/T2tr.
    pub tau_tr: f64,
    /// tau_rot = T1rot/T2rot.
    pub tau_rot: f64,
    /// The impurity's cumulants.
    pub cumulants: Cumulants,
    /// Trust in the expansion (the larger of the impurity's and the host's cumulants).
    pub trust: Trust,
}

/// Outcome of the impurity's Sonine theory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SonineImpurityState {
    /// A solution continued from the Maxwellian physical branch.
    Hcs(SonineImpurity),
    /// The Maxwellian theory has no physical branch to continue from (see its reason).
    NoMaxwellianHcs,
    /// The host has no Sonine HCS.
    NoHostHcs,
    /// Newton with continuation did not converge.
    NoConvergence(NoConvergence),
}

/// The impurity-host moment table in `p`'s dimension (derived once per mechanical parameter set).
pub fn impurity_table(p: &ImpurityProblem) -> MomentTable {
    MomentTable::derive_in(p.dimension, &p.impurity, &p.host, &p.pair12, 1.0)
}

/// Solve the impurity's Sonine HCS at `level`, given the host's Sonine solution at the same level
/// and the impurity table (eqs. 6.1-6.3). Continuation (sonine.md §6): at lambda = 0 the equations
/// are the Maxwellian ones (host theta, zeta Maxwellian, no corrections), at lambda = 1 the full
/// Sonine balances. In the table's dimension (eq. 11.7); for disks the Maxwellian start of
/// `theory::impurity_hcs` is only a homotopy start until that theory is dimension-aware: the
/// lambda = 1 equations are the disks' (sonine.md §11).
pub fn sonine_impurity_with_table(
    p: &ImpurityProblem,
    host: &SonineHost,
    table: &MomentTable,
    level: Level,
) -> SonineImpurityState {
    let maxwell = impurity_hcs(p);
    let Some((tau_tr0, tau_rot0)) = maxwell
        .physical_branch()
        .and_then(|b| Some((b.tau_tr?, b.tau_rot?)))
    else {
        return SonineImpurityState::NoMaxwellianHcs;
    };
    let Some(h0) = maxwell.host.theta() else {
        return SonineImpurityState::NoHostHcs;
    };
    let zeta0 = maxwell.host.zeta();
    let mu = p.mass_ratio();
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let d = table.dimension();
    let (kt, kr) = rate_factors(d);
    let f = |x: &[f64], lambda: f64| {
        let (tau_tr, tau_rot) = (x[0].exp(), x[1].exp());
        let theta = h0 + lambda * (host.theta - h0);
        let zeta = zeta0 + lambda * (host.zeta - zeta0);
        let a1 = Cumulants::from_array([x[2], x[3], x[4], x[5]]);
        let a2 = Cumulants::from_array(host.cumulants.to_array().map(|a| lambda * a));
        let tv = table.terms(&PairTemps {
            ti_tr: tau_tr,
            ti_rot: theta * tau_rot,
            tj_tr: 1.0,
            tj_rot: theta,
        });
        let full = tv.productions(&a1, &a2, level);
        let pr: [f64; NPSI] = std::array::from_fn(|k| tv.v[k][0] + lambda * (full[k] - tv.v[k][0]));
        // xi_1 = zeta in the HCS; level 1 linearises zeta (1 + a) with the impurity's own
        // cumulant-free rates, as the host does (eq. 4.4), so an identical impurity is the host.
        let xi = Xi {
            tr: zeta,
            rot: zeta,
        };
        let xi0 = Xi {
            tr: kt * tv.v[C2][0],
            rot: kr * tv.v[W2][0],
        };
        let r4 = fourth_degree_in(d, &pr, xi, xi0, &a1, level);
        // dimensionless: divide by the impurity's collision frequency (eq. 3.15; for disks the
        // same scale with sigma12 in place of sigma12^2, eq. 11.3: only the residuals' unit)
        let mut nu = collision_frequency_12(1.0, sigma12, tau_tr, mu, 1.0, 1.0);
        if !d.is_three() {
            nu /= sigma12;
        }
        let v: Vec<f64> = [
            kt * pr[C2] - zeta,
            kr * pr[W2] - zeta,
            r4[0],
            r4[1],
            r4[2],
            r4[3],
        ]
        .iter()
        .map(|r| r / nu)
        .collect();
        v.iter().all(|z| z.is_finite()).then_some(v)
    };
    let x0 = [tau_tr0.ln(), tau_rot0.ln(), 0.0, 0.0, 0.0, 0.0];
    match continuation(&f, &x0) {
        Ok(x) => {
            let cumulants = Cumulants::from_array([x[2], x[3], x[4], x[5]]);
            SonineImpurityState::Hcs(SonineImpurity {
                tau_tr: x[0].exp(),
                tau_rot: x[1].exp(),
                cumulants,
                trust: Trust::from_max(cumulants.max_abs().max(host.cumulants.max_abs())),
            })
        }
        Err(e) => SonineImpurityState::NoConvergence(e),
    }
}

/// Host and impurity of the Sonine theory for one problem (the library entry point for CLI and
/// figures).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SonineHcs {
    /// Level of the expansion.
    pub level: Level,
    /// The host.
    pub host: SonineHostState,
    /// The impurity.
    pub impurity: SonineImpurityState,
}

/// Solve host and impurity (derives both tables).
pub fn sonine_hcs(p: &ImpurityProblem, level: Level) -> SonineHcs {
    let host_table = super::host::host_table(p);
    sonine_hcs_with_host_table(p, &host_table, level)
}

/// As [`sonine_hcs`] with the host's table given (cache it across a sweep that keeps the host).
pub fn sonine_hcs_with_host_table(
    p: &ImpurityProblem,
    host_table: &MomentTable,
    level: Level,
) -> SonineHcs {
    sonine_hcs_with_tables(p, host_table, None, level)
}

/// As [`sonine_hcs`] with the host's table and, optionally, the impurity's table given (a sweep
/// over alpha22 or beta22 keeps the impurity-host table).
pub fn sonine_hcs_with_tables(
    p: &ImpurityProblem,
    host_table: &MomentTable,
    impurity_table_given: Option<&MomentTable>,
    level: Level,
) -> SonineHcs {
    let host = super::host::sonine_host_with_table(p, host_table, level);
    let impurity = match host.hcs() {
        Some(h) => match impurity_table_given {
            Some(t) => sonine_impurity_with_table(p, h, t, level),
            None => sonine_impurity_with_table(p, h, &impurity_table(p), level),
        },
        None => SonineImpurityState::NoHostHcs,
    };
    SonineHcs {
        level,
        host,
        impurity,
    }
}
