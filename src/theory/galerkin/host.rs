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

/// Why the host has no Galerkin HCS.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum HostFailure {
    /// beta22 = -1: spins untouched, no stationary spin distribution (eq. 4.5).
    RotationDecoupled,
    /// Newton's method did not reach the tolerance.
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

/// Residual of the host equations (eq. 4.2) and its Jacobian (eq. 4.3) at `(a, zeta)`.
fn residual(
    b: &Basis,
    t: &PairTensor,
    d: &[f64],
    a: &[f64],
    zeta: f64,
    jac: Option<&mut Vec<f64>>,
) -> Vec<f64> {
    let n = b.n();
    let norm = b.moment_functional(0, 0);
    let xm = b.moment_functional(1, 0);
    let prod = t.production(a, a);
    let mut r = vec![0.0; n + 1];
    for psi in 0..n {
        let da: f64 = (0..n).map(|c| d[psi * n + c] * a[c]).sum();
        r[psi] = prod[psi] + zeta * da;
    }
    let fixed = 0; // the test psi = 1: 0 = 0, replaced by the normalisation
    r[fixed] = norm.iter().zip(a).map(|(x, y)| x * y).sum::<f64>() - 1.0;
    r[n] = xm.iter().zip(a).map(|(x, y)| x * y).sum::<f64>() - 1.5;
    if let Some(j) = jac {
        // j row-major (n+1) x (n+1): row = equation, column = unknown (a_C, then zeta)
        let m = n + 1;
        j.clear();
        j.resize(m * m, 0.0);
        let l1 = t.contract_partner(a); // [C][psi]: sum_B T[C][B][psi] a_B
        let l2 = t.contract_self(a); // [C][psi]: sum_A a_A T[A][C][psi]
        for psi in 0..n {
            if psi == fixed {
                continue;
            }
            for c in 0..n {
                j[psi * m + c] = l1[c * n + psi] + l2[c * n + psi] + zeta * d[psi * n + c];
            }
            j[psi * m + n] = (0..n).map(|c| d[psi * n + c] * a[c]).sum();
        }
        for c in 0..n {
            j[fixed * m + c] = norm[c];
            j[n * m + c] = xm[c];
        }
    }
    r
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

/// Newton's method on eqs. 4.2 for a derived tensor (eq. 4.3).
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
    let mut r = residual(&basis, &tensor, &d, &a, zeta, Some(&mut jac));
    let mut rn = max_abs(&r);
    let mut iterations = 0;
    let tol = 1e-12;
    while rn > tol && iterations < 60 {
        iterations += 1;
        let Some(step) = lu_solve(&jac, n + 1, &r) else {
            return Err(HostFailure::NoConvergence { residual: rn });
        };
        let mut lam = 1.0;
        loop {
            let at: Vec<f64> = a.iter().zip(&step).map(|(x, s)| x - lam * s).collect();
            let zt = zeta - lam * step[n];
            let rt = residual(&basis, &tensor, &d, &at, zt, None);
            let rtn = max_abs(&rt);
            if rtn < rn || lam < 1e-4 {
                a = at;
                zeta = zt;
                break;
            }
            lam *= 0.5;
        }
        r = residual(&basis, &tensor, &d, &a, zeta, Some(&mut jac));
        rn = max_abs(&r);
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
