//! The host's HCS in the Galerkin representation: the stationary scaled Boltzmann equation,
//! quadratic in the trial coefficients, solved by Newton's method (derivations/galerkin.md §4,
//! eqs. 4.1-4.4).

use super::basis::{Basis, Resolution};
use super::solve::{lu_solve, max_abs};
use super::tensor::PairTensor;
use crate::collision::PairRule;
use crate::error::Result;
use crate::model::ImpurityProblem;
use crate::theory::host::{host_hcs, HostState};

/// The host's solved state.
#[derive(Debug, Clone)]
pub struct GalerkinHost {
    /// Basis (references 1 and the Maxwellian theory's theta, eq. 4.1).
    pub basis: Basis,
    /// The host-host tensor.
    pub tensor: PairTensor,
    /// Trial coefficients.
    pub a: Vec<f64>,
    /// Cooling rate zeta (units n2 sigma2^2 sqrt(T2tr/m2)).
    pub zeta: f64,
    /// theta = T2rot/T2tr.
    pub theta: f64,
    /// Cumulants a20, a02, a11 of the solution (eq. 2.9).
    pub cumulants: [f64; 3],
    /// Share of the rotational energy carried by the widest rotational temperature (eq. 2.7).
    pub edge_share: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final max |residual|.
    pub residual: f64,
}

impl GalerkinHost {
    /// A Gaussian host at `theta`, `zeta`: all weight on the one trial function of a (2, 1, 0)
    /// basis at references 1 and `theta`, not a solved HCS. The impurity never reads the
    /// host-host tensor (eq. 5.1), which is left empty; galerkin.md §22 uses it to measure how
    /// much of the impurity's answer depends on the host's shape (eq. 22.1).
    pub fn gaussian(p: &ImpurityProblem, theta: f64, zeta: f64) -> Result<GalerkinHost> {
        let r = Resolution {
            spin_nodes: 2,
            laguerre: 1,
            decades: 3.0,
            orientation: 0,
        };
        let basis = Basis::new(r, &p.host, 1.0, theta)?;
        let a = basis.maxwellian();
        Ok(GalerkinHost {
            edge_share: basis.edge_share(&a),
            basis,
            tensor: PairTensor {
                ni: 0,
                nj: 0,
                data: Vec::new(),
            },
            a,
            zeta,
            theta,
            cumulants: [0.0; 3],
            iterations: 0,
            residual: 0.0,
        })
    }
}

/// Why the host has no Galerkin HCS.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum HostFailure {
    /// beta22 = -1: spins untouched, no stationary spin distribution (eq. 4.5).
    RotationDecoupled,
    /// Newton's method did not reach the tolerance: 60 iterations, or the third step along
    /// which no backtracking factor >= 1e-4 decreased the residual (galerkin.md eq. 17.3).
    NoConvergence {
        /// Last max |residual|.
        residual: f64,
    },
}

/// Moments of a species' solution: (<x>, <y>, <x^2>, <y^2>, <x y>), host units (eq. 2.5).
pub fn moments(b: &Basis, a: &[f64]) -> [f64; 5] {
    let dot = |f: Vec<f64>| f.iter().zip(a).map(|(x, y)| x * y).sum::<f64>();
    [
        dot(b.moment_functional(1, 0)),
        dot(b.moment_functional(0, 1)),
        dot(b.moment_functional(2, 0)),
        dot(b.moment_functional(0, 2)),
        dot(b.moment_functional(1, 1)),
    ]
}

/// a20, a02, a11 from the moments (conventions; eq. 2.8).
pub fn cumulants(m: &[f64; 5]) -> [f64; 3] {
    let (tx, ty) = (m[0] / 1.5, m[1] / 1.5);
    [
        4.0 / 15.0 * m[2] / (tx * tx) - 1.0,
        4.0 / 15.0 * m[3] / (ty * ty) - 1.0,
        4.0 / 9.0 * m[4] / (tx * ty) - 1.0,
    ]
}

/// Residual of the host equations (eq. 4.2) at `(a, zeta)`.
fn residual(b: &Basis, t: &PairTensor, d: &[f64], a: &[f64], zeta: f64) -> Vec<f64> {
    let n = b.n();
    let norm = b.moment_functional(0, 0);
    let xm = b.moment_functional(1, 0);
    let prod = t.production(a, a);
    let mut r = vec![0.0; n + 1];
    for psi in 0..n {
        let da: f64 = (0..n).map(|c| d[psi * n + c] * a[c]).sum();
        r[psi] = prod[psi] + zeta * da;
    }
    r[FIXED] = norm.iter().zip(a).map(|(x, y)| x * y).sum::<f64>() - 1.0;
    r[n] = xm.iter().zip(a).map(|(x, y)| x * y).sum::<f64>() - 1.5;
    r
}

/// The test psi = 1 (0 = 0 in eq. 4.2), whose row is replaced by the normalisation.
const FIXED: usize = 0;

/// The Jacobian of [`residual`] at `(a, zeta)` (eq. 4.3), row-major (n+1) x (n+1): row =
/// equation, column = unknown (a_C, then zeta). Its two contractions of the tensor are
/// independent and formed side by side (rayon::join: each by the same code, so the same
/// numbers for any number of threads; galerkin.md eq. 17.2).
fn jacobian(b: &Basis, t: &PairTensor, d: &[f64], a: &[f64], zeta: f64, j: &mut Vec<f64>) {
    let n = b.n();
    let norm = b.moment_functional(0, 0);
    let xm = b.moment_functional(1, 0);
    let m = n + 1;
    j.clear();
    j.resize(m * m, 0.0);
    // l1[C][psi] = sum_B T[C][B][psi] a_B, l2[C][psi] = sum_A a_A T[A][C][psi]
    let (l1, l2) = rayon::join(|| t.contract_partner(a), || t.contract_self(a));
    for psi in 0..n {
        if psi == FIXED {
            continue;
        }
        for c in 0..n {
            j[psi * m + c] = l1[c * n + psi] + l2[c * n + psi] + zeta * d[psi * n + c];
        }
        j[psi * m + n] = (0..n).map(|c| d[psi * n + c] * a[c]).sum();
    }
    for c in 0..n {
        j[FIXED * m + c] = norm[c];
        j[n * m + c] = xm[c];
    }
}

/// Solve the host's HCS at resolution `res` (eqs. 4.1-4.3): Newton's method from the
/// Maxwellian theory's HCS (eq. 2.6), with backtracking on max |residual|.
pub fn galerkin_host(
    p: &ImpurityProblem,
    res: Resolution,
) -> Result<std::result::Result<GalerkinHost, HostFailure>> {
    if p.dimension != crate::model::Dimension::Three {
        return Err(crate::Error::invalid(
            "dimension",
            2,
            "3 (the Galerkin theory is 3D only)",
        ));
    }
    let (theta0, zeta0) = match host_hcs(p) {
        HostState::Hcs(h) => (h.theta, h.zeta),
        HostState::RotationDecoupled { .. } => return Ok(Err(HostFailure::RotationDecoupled)),
    };
    let basis = Basis::new(res, &p.host, 1.0, theta0)?;
    let rule = PairRule::new(&p.host, &p.host, &p.pair22);
    let tensor = PairTensor::derive(&basis, &basis, &rule, p.host.sigma, 1.0);
    Ok(solve_host(basis, tensor, zeta0))
}

/// Most Newton iterations of [`solve_host`].
const MAX_ITERATIONS: usize = 60;

/// Backtracking stops below this factor lambda, taking the step whether or not it decreased
/// the residual (a stall, eq. 17.3).
const MIN_STEP: f64 = 1e-4;

/// The stall that ends the solve as [`HostFailure::NoConvergence`] (eq. 17.3): the residual is
/// then wandering at its floating-point floor above the tolerance 1e-12 (measured at
/// (24, 5, 1): 1e-12 to 5e-11 at alpha 0.7 and 0.5, where 60 iterations took 15-20 s before
/// failing; alpha 0.9 stalls twice and then converges, iteration 14; no stall at the default
/// rungs (16, 4, 1), (20, 5, 1) at alpha 0.9, 0.7, 0.5).
const MAX_STALLS: usize = 3;

/// Newton's method on eqs. 4.2 for a derived tensor (eq. 4.3), backtracking on max |residual|;
/// the third step along which no lambda >= 1e-4 decreased the residual ends the solve as
/// [`HostFailure::NoConvergence`] (galerkin.md eq. 17.3). The Jacobian's contractions run side
/// by side and the accepted trial's residual is kept (eq. 17.2): the same iterates as before.
pub fn solve_host(
    basis: Basis,
    tensor: PairTensor,
    zeta0: f64,
) -> std::result::Result<GalerkinHost, HostFailure> {
    let n = basis.n();
    let d = basis.drift_matrix();
    let mut a = basis.maxwellian();
    let mut zeta = zeta0;
    let mut jac = Vec::new();
    let mut r = residual(&basis, &tensor, &d, &a, zeta);
    let mut rn = max_abs(&r);
    let mut iterations = 0;
    let mut stalls = 0;
    let tol = 1e-12;
    while rn > tol && iterations < MAX_ITERATIONS {
        iterations += 1;
        jacobian(&basis, &tensor, &d, &a, zeta, &mut jac);
        let Some(step) = lu_solve(&jac, n + 1, &r) else {
            return Err(HostFailure::NoConvergence { residual: rn });
        };
        // backtracking on max |residual| (halving lambda); the accepted trial's residual is
        // the next iterate's, kept (the same arithmetic as recomputing it: eq. 17.2)
        let mut lam = 1.0;
        loop {
            let at: Vec<f64> = a.iter().zip(&step).map(|(x, s)| x - lam * s).collect();
            let zt = zeta - lam * step[n];
            let rt = residual(&basis, &tensor, &d, &at, zt);
            let rtn = max_abs(&rt);
            if rtn < rn || lam < MIN_STEP {
                if rtn >= rn {
                    // eq. 17.3: a stall, no decrease along Newton's direction
                    stalls += 1;
                    if stalls >= MAX_STALLS {
                        return Err(HostFailure::NoConvergence { residual: rn });
                    }
                }
                a = at;
                zeta = zt;
                r = rt;
                rn = rtn;
                break;
            }
            lam *= 0.5;
        }
    }
    if rn > tol || !zeta.is_finite() {
        return Err(HostFailure::NoConvergence { residual: rn });
    }
    let m = moments(&basis, &a);
    let theta = m[1] / m[0];
    Ok(GalerkinHost {
        cumulants: cumulants(&m),
        edge_share: basis.edge_share(&a),
        theta,
        zeta,
        a,
        basis,
        tensor,
        iterations,
        residual: rn,
    })
}
