//! The host's Sonine HCS (derivations/sonine.md §5): unknowns theta, a20, a02, a11, b; the
//! second-degree balance `xi^tr = xi^rot` (eq. 5.1) and the four fourth-degree balances (eq. 4.2).

use super::balances::{fourth_degree_in, Xi};
use super::engine::{Cumulants, Level, MomentTable, PairTemps, NPSI};
use super::newton::{continuation, newton, NoConvergence};
use super::trust::Trust;
use crate::model::{Dimension, ImpurityProblem};
use crate::theory::host::{host_hcs, HostState};
use serde::Serialize;

/// The host's Sonine HCS values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SonineHost {
    /// theta = T2rot/T2tr.
    pub theta: f64,
    /// Cooling rate in units of n2 sigma2^2 sqrt(T2tr/m2).
    pub zeta: f64,
    /// The host's cumulants.
    pub cumulants: Cumulants,
    /// Trust in the expansion.
    pub trust: Trust,
}

/// Outcome of the host's Sonine theory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SonineHostState {
    /// A solution.
    Hcs(SonineHost),
    /// beta22 = -1: spins decoupled; only the translational cumulant a20 has a balance (eq. 5.3).
    RotationDecoupled {
        /// Cooling rate of T2tr.
        zeta: f64,
        /// a20 of the translational distribution.
        a20: f64,
    },
    /// Newton with continuation did not converge.
    NoConvergence(NoConvergence),
}

impl SonineHostState {
    /// The solution, if there is one with a finite theta.
    pub fn hcs(&self) -> Option<&SonineHost> {
        match self {
            SonineHostState::Hcs(h) => Some(h),
            _ => None,
        }
    }
}

/// The host's moment table in `p`'s dimension (derived once per host; cache it across a sweep).
pub fn host_table(p: &ImpurityProblem) -> MomentTable {
    MomentTable::derive_in(p.dimension, &p.host, &p.host, &p.pair22, 1.0)
}

fn temps(theta: f64) -> PairTemps {
    PairTemps {
        ti_tr: 1.0,
        ti_rot: theta,
        tj_tr: 1.0,
        tj_rot: theta,
    }
}

/// Productions of the host with cumulants `a`, corrections scaled by `lambda` (continuation),
/// and their cumulant-free part.
fn host_productions(
    table: &MomentTable,
    theta: f64,
    a: &Cumulants,
    level: Level,
    lambda: f64,
) -> ([f64; NPSI], [f64; NPSI]) {
    let tv = table.terms(&temps(theta));
    let full = tv.productions(a, a, level);
    let p0: [f64; NPSI] = std::array::from_fn(|k| tv.v[k][0]);
    (
        std::array::from_fn(|k| p0[k] + lambda * (full[k] - p0[k])),
        p0,
    )
}

fn xi_of(p: &[f64; NPSI], d: Dimension) -> Xi {
    Xi::of_productions(d, p)
}

/// Solve the host's Sonine HCS at `level` with a precomputed `table` (eqs. 5.1-5.2), in the
/// table's dimension (eq. 11.7). The start is the Maxwellian host of `theory::host_hcs` (for
/// disks, until that is dimension-aware, only a guess: the solver's lambda = 0 end is the
/// engine's own level-0 root, sonine.md §11).
pub fn sonine_host_with_table(
    p: &ImpurityProblem,
    table: &MomentTable,
    level: Level,
) -> SonineHostState {
    let d = table.dimension();
    let xi_of = |p: &[f64; NPSI]| xi_of(p, d);
    let fourth_degree = |pr: &[f64; NPSI], xi, xi0, a: &Cumulants, level| {
        fourth_degree_in(d, pr, xi, xi0, a, level)
    };
    let maxwell = host_hcs(p);
    match maxwell {
        HostState::RotationDecoupled { .. } => {
            // eq. 5.3: translation alone; theta irrelevant (spins untouched), take 1.
            let f = |x: &[f64]| {
                let a = Cumulants {
                    a20: x[0],
                    ..Default::default()
                };
                let (pr, p0) = host_productions(table, 1.0, &a, level, 1.0);
                let r = fourth_degree(&pr, xi_of(&pr), xi_of(&p0), &a, level);
                Some(vec![r[0]])
            };
            match newton(&f, &[0.0]) {
                Ok(x) => {
                    let a = Cumulants {
                        a20: x[0],
                        ..Default::default()
                    };
                    let (pr, _) = host_productions(table, 1.0, &a, level, 1.0);
                    SonineHostState::RotationDecoupled {
                        zeta: xi_of(&pr).tr,
                        a20: x[0],
                    }
                }
                Err(residual) => SonineHostState::NoConvergence(NoConvergence {
                    residual,
                    lambda: 1.0,
                }),
            }
        }
        HostState::Hcs(h) => {
            let f = |x: &[f64], lambda: f64| {
                let theta = x[0].exp();
                let a = Cumulants::from_array([x[1], x[2], x[3], x[4]]);
                let (pr, p0) = host_productions(table, theta, &a, level, lambda);
                let (xi, xi0) = (xi_of(&pr), xi_of(&p0));
                let r = fourth_degree(&pr, xi, xi0, &a, level);
                let v = vec![xi.tr - xi.rot, r[0], r[1], r[2], r[3]];
                v.iter().all(|z| z.is_finite()).then_some(v)
            };
            match continuation(&f, &[h.theta.ln(), 0.0, 0.0, 0.0, 0.0]) {
                Ok(x) => {
                    let theta = x[0].exp();
                    let a = Cumulants::from_array([x[1], x[2], x[3], x[4]]);
                    let (pr, _) = host_productions(table, theta, &a, level, 1.0);
                    let xi = xi_of(&pr);
                    SonineHostState::Hcs(SonineHost {
                        theta,
                        zeta: 0.5 * (xi.tr + xi.rot),
                        cumulants: a,
                        trust: Trust::from_max(a.max_abs()),
                    })
                }
                Err(e) => SonineHostState::NoConvergence(e),
            }
        }
    }
}

/// Solve the host's Sonine HCS (derives the table).
pub fn sonine_host(p: &ImpurityProblem, level: Level) -> SonineHostState {
    sonine_host_with_table(p, &host_table(p), level)
}
