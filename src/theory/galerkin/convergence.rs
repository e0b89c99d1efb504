//! The convergence report: answers along a ladder of resolutions and the certificate
//! (derivations/galerkin.md §6, eq. 6.1). Never a silent number: the last answer is certified
//! only if it moved by less than the tolerance from the previous resolution.

use super::basis::Resolution;
use super::host::galerkin_host;
use super::impurity::galerkin_impurity;
use crate::error::Result;
use crate::model::ImpurityProblem;
use serde::Serialize;

/// One rung of the ladder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rung {
    /// The resolution.
    pub resolution: Resolution,
    /// theta, zeta, tau_tr, tau_rot (NaN-free: `None` where the solve failed).
    pub theta: Option<f64>,
    /// Host cooling rate.
    pub zeta: Option<f64>,
    /// T1tr/T2tr.
    pub tau_tr: Option<f64>,
    /// T1rot/T2rot.
    pub tau_rot: Option<f64>,
}

/// The certificate of eq. 6.1.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Certificate {
    /// The largest relative change of the reported quantities from the previous rung is below
    /// the tolerance.
    Converged {
        /// That change.
        last_change: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// It is not (or a rung failed, or there is only one rung).
    NotConverged {
        /// The last change (`None` if it could not be formed).
        last_change: Option<f64>,
        /// The tolerance.
        tolerance: f64,
    },
}

/// Largest relative change between two rungs over the quantities both report (eq. 6.1).
fn change(a: &Rung, b: &Rung) -> Option<f64> {
    let pairs = [
        (a.theta, b.theta),
        (a.zeta, b.zeta),
        (a.tau_tr, b.tau_tr),
        (a.tau_rot, b.tau_rot),
    ];
    let mut m = 0.0f64;
    let mut any = false;
    for (x, y) in pairs {
        match (x, y) {
            (Some(x), Some(y)) => {
                m = m.max(((y - x) / y).abs());
                any = true;
            }
            (None, None) => {}
            _ => return None,
        }
    }
    any.then_some(m)
}

/// Certify the last rung of a ladder against the previous one (eq. 6.1).
pub fn certify(rungs: &[Rung], tolerance: f64) -> Certificate {
    let last_change = match rungs {
        [.., a, b] => change(a, b),
        _ => None,
    };
    match last_change {
        Some(c) if c < tolerance => Certificate::Converged {
            last_change: c,
            tolerance,
        },
        _ => Certificate::NotConverged {
            last_change,
            tolerance,
        },
    }
}

/// Solve the host (and the impurity when `impurity` is true) at every resolution of `ladder`.
pub fn ladder(p: &ImpurityProblem, ladder: &[Resolution], impurity: bool) -> Result<Vec<Rung>> {
    let mut rungs = Vec::with_capacity(ladder.len());
    for &res in ladder {
        let mut rung = Rung {
            resolution: res,
            theta: None,
            zeta: None,
            tau_tr: None,
            tau_rot: None,
        };
        if let Ok(h) = galerkin_host(p, res)? {
            rung.theta = Some(h.theta);
            rung.zeta = Some(h.zeta);
            if impurity {
                if let Ok(i) = galerkin_impurity(p, &h, res)? {
                    rung.tau_tr = Some(i.tau_tr);
                    rung.tau_rot = Some(i.tau_rot);
                }
            }
        }
        rungs.push(rung);
    }
    Ok(rungs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rung(theta: f64, tau: Option<f64>) -> Rung {
        Rung {
            resolution: Resolution {
                spin_nodes: 8,
                laguerre: 1,
                decades: 4.0,
                orientation: 0,
            },
            theta: Some(theta),
            zeta: Some(1.0),
            tau_tr: tau,
            tau_rot: tau,
        }
    }

    #[test]
    fn certificate_needs_two_rungs_and_a_small_last_change() {
        let tol = 1e-3;
        assert!(matches!(
            certify(&[rung(1.0, None)], tol),
            Certificate::NotConverged {
                last_change: None,
                ..
            }
        ));
        // 0.05 % change: converged; 2 % change: not, with the change reported
        match certify(&[rung(1.0, Some(2.0)), rung(1.0005, Some(2.0))], tol) {
            Certificate::Converged { last_change, .. } => {
                assert!((last_change - 0.0005 / 1.0005).abs() < 1e-12)
            }
            c => panic!("{c:?}"),
        }
        match certify(&[rung(1.0, Some(2.0)), rung(1.0, Some(2.04))], tol) {
            Certificate::NotConverged {
                last_change: Some(c),
                ..
            } => assert!((c - 0.04 / 2.04).abs() < 1e-12),
            c => panic!("{c:?}"),
        }
        // a rung that lost the impurity cannot certify
        assert!(matches!(
            certify(&[rung(1.0, Some(2.0)), rung(1.0, None)], tol),
            Certificate::NotConverged {
                last_change: None,
                ..
            }
        ));
    }
}
