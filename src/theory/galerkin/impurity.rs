//! The impurity's HCS: the Boltzmann-Lorentz equation is linear in the impurity's trial
//! coefficients once the host is solved, so its scaled HCS is the null vector of the projected
//! operator with the rescaling drift at the host's zeta (derivations/galerkin.md §5,
//! eqs. 5.1-5.4).

use super::axial::{AxialElements, AXIS_NODES};
use super::basis::{Basis, Resolution};
use super::correlated::CorrelatedElements;
use super::element::PairElements;
use super::host::{cumulants, moments, GalerkinHost};
use super::solve::lu_solve;
use super::tensor::PairTensor;
use crate::collision::PairRule;
use crate::error::Result;
use crate::model::ImpurityProblem;
use crate::theory::impurity::impurity_hcs;

/// The impurity's solved state.
#[derive(Debug, Clone)]
pub struct GalerkinImpurity {
    /// T1tr/T2tr.
    pub tau_tr: f64,
    /// T1rot/T2rot.
    pub tau_rot: f64,
    /// a20, a02, a11 of the impurity.
    pub cumulants: [f64; 3],
    /// Rotational energy share of the widest rotational temperature (eq. 2.7).
    pub edge_share: f64,
    /// Reference-temperature passes used (eq. 5.4).
    pub passes: usize,
    /// Whether the last pass's references are those its answer rounds to (a fixed point of
    /// eq. 5.4), not the pass cap.
    pub settled: bool,
    /// The final basis.
    pub basis: Basis,
    /// Trial coefficients.
    pub a: Vec<f64>,
}

/// Why the impurity has no Galerkin HCS.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum ImpurityFailure {
    /// beta12 = -1: the impurity's spins are never changed, no stationary spin distribution
    /// (eq. 5.5).
    RotationDecoupled,
    /// The projected operator's null vector has no positive temperatures (eq. 5.3): past the
    /// runaway.
    NoPositiveSolution,
    /// The linear system is singular.
    Singular,
}

/// A reference ratio rounded to 3 significant digits (eq. 5.4): references only place the
/// grids, and an impurity identical to the host gets exactly the host's grids.
fn reference(r: f64) -> f64 {
    let scale = 10f64.powf(r.log10().floor() - 2.0);
    (r / scale).round() * scale
}

/// The impurity's collision operator at the solved host, `L[A][psi]` row-major (eq. 5.1):
/// contracted with the host as it is summed (eq. 6.7), no N^3 tensor stored.
pub fn lorentz_operator(p: &ImpurityProblem, host: &GalerkinHost, basis: &Basis) -> Vec<f64> {
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    if basis.axial.is_some() {
        // uniaxial trials (§20): levels 0-1 by the correlated marginals element by element
        // (eq. 12.7; the quartic tests leave the rank-one form), the uniaxial rows by
        // eqs. 20.3-20.5
        let el = CorrelatedElements::new(basis, &rule, sigma12, 1.0)
            .expect("the rule keeps the blocks of eq. 12.2");
        let others = el.contract_by_elements(basis, &host.basis, &host.a);
        return AxialElements::new(basis, &rule, sigma12, 1.0, AXIS_NODES).operator(
            basis,
            &host.basis,
            &host.a,
            others,
        );
    }
    match PairElements::for_pair(basis, &host.basis, &rule, sigma12, 1.0) {
        Some(el) => el.contract_partner(basis, &host.basis, &host.a),
        None => match CorrelatedElements::new(basis, &rule, sigma12, 1.0) {
            // orientation levels: the correlated marginals, contracted as summed (eq. 12.7)
            Some(el) => el.contract_partner(basis, &host.basis, &host.a),
            None => PairTensor::derive(basis, &host.basis, &rule, sigma12, 1.0)
                .contract_partner(&host.a),
        },
    }
}

/// One solve at fixed references (eqs. 5.1-5.3): returns the coefficients.
pub fn null_vector(p: &ImpurityProblem, host: &GalerkinHost, basis: &Basis) -> Option<Vec<f64>> {
    null_vector_of(&lorentz_operator(p, host, basis), host, basis)
}

/// The drift matrix `D[psi][A]` of `basis` (eq. 3.2) from the unit basis of its resolution
/// (eq. 13.7): `D[psi][A] = E_A[(x d_x + y d_y) psi]` is dimensionless but for the powers of
/// x, y and chi^2 in psi (the decay rates of the tests are the grid's inverse temperatures),
/// and it does not see m, I (x, y, chi are energies), so `D = (T_ref/T_1)^(ex + ec)
/// (R_ref/R_1)^(ey + ec) D_1` with `D_1` the basis of the same resolution and the same grid
/// placement at `T_1 = 1`, m = I = 1, computed once per (resolution, placement) in the process
/// (it was a third of an E = 1 pass, single-threaded). The placement is the spin node of
/// `R_ref`, which eq. 14.1 moves with `R_ref/T_ref`: the unit basis takes `R_1 = 10^(k0 step)`,
/// which puts its `R_1` at the same node `k0` (checked; else the drift is formed directly).
pub fn drift_of(basis: &Basis) -> Vec<f64> {
    use std::sync::{Arc, Mutex};
    if basis.axial.is_some() {
        // a uniaxial level shares its resolution with E = 2 but not its trials (eq. 20.1)
        return basis.drift_matrix();
    }
    type Cache = Vec<((Resolution, usize), (f64, Arc<Vec<f64>>))>;
    static UNIT: Mutex<Cache> = Mutex::new(Vec::new());
    let res = basis.res;
    let k0 = basis.centre.1;
    let key = (res, k0);
    let cached = UNIT
        .lock()
        .ok()
        .and_then(|c| c.iter().find(|(r, _)| *r == key).map(|(_, d)| d.clone()));
    let unit = cached.or_else(|| {
        let one = crate::model::Species {
            mass: 1.0,
            sigma: 2.0,
            kappa: 1.0,
        };
        let step = res.decades / (res.spin_nodes - 1) as f64;
        let r_1 = 10f64.powf(step * k0 as f64);
        let b1 = Basis::new(res, &one, 1.0, r_1).ok()?;
        // the same placement (eq. 14.1 on the unit references), or no cache
        if b1.centre != basis.centre {
            return None;
        }
        let d = (b1.rots[k0], Arc::new(b1.drift_matrix()));
        if let Ok(mut c) = UNIT.lock() {
            c.push((key, d.clone()));
        }
        Some(d)
    });
    let Some((r_1, unit)) = unit else {
        return basis.drift_matrix();
    };
    let (t_ref, r_ref) = (basis.temps[basis.centre.0], basis.rots[k0]);
    let r_ratio = r_ref / r_1;
    let n = basis.n();
    let mut d = unit.to_vec();
    for (row, t) in d.chunks_mut(n).zip(&basis.tests) {
        let scale = t_ref.powi(i32::from(t.ex + t.ec)) * r_ratio.powi(i32::from(t.ey + t.ec));
        row.iter_mut().for_each(|x| *x *= scale);
    }
    d
}

/// The null vector of eq. 5.2 for a given operator `l` ([`lorentz_operator`]).
pub fn null_vector_of(l: &[f64], host: &GalerkinHost, basis: &Basis) -> Option<Vec<f64>> {
    null_vector_with(l, &drift_of(basis), host, basis)
}

/// The matrix of eq. 5.2, `(L^T + zeta D)` with the row psi = 1 replaced by the
/// normalisation, row-major (for [`null_vector_with`] and a measured condition).
pub fn system_matrix(l: &[f64], d: &[f64], host: &GalerkinHost, basis: &Basis) -> Vec<f64> {
    let n = basis.n();
    let mut m = vec![0.0; n * n];
    for psi in 0..n {
        for c in 0..n {
            m[psi * n + c] = l[c * n + psi] + host.zeta * d[psi * n + c];
        }
    }
    // the test psi = 1 (row 0) gives 0 = 0: replaced by the normalisation
    let norm = basis.moment_functional(0, 0);
    m[..n].copy_from_slice(&norm);
    m
}

/// The null vector of eq. 5.2 for a given operator `l` and drift matrix `d` (eq. 3.2).
pub fn null_vector_with(
    l: &[f64],
    d: &[f64],
    host: &GalerkinHost,
    basis: &Basis,
) -> Option<Vec<f64>> {
    let n = basis.n();
    let m = system_matrix(l, d, host, basis);
    let mut rhs = vec![0.0; n];
    rhs[0] = 1.0;
    lu_solve(&m, n, &rhs)
}

/// Solve the impurity's HCS at resolution `res` given the solved host (eqs. 5.1-5.4). The
/// references start at the Maxwellian theory's ratios times the host's references and move
/// to the solution's until they stop changing at 3 significant digits (at most 4 passes;
/// eq. 5.4).
pub fn galerkin_impurity(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    res: Resolution,
) -> Result<std::result::Result<GalerkinImpurity, ImpurityFailure>> {
    galerkin_impurity_from(p, host, res, None)
}

/// [`galerkin_impurity`] with the references started at the ratios `start = (tau_tr,
/// tau_rot)` of a coarser rung of the same point (eq. 13.8) instead of the Maxwellian
/// theory's: the iteration of eq. 5.4 then needs one pass where the coarser rung's ratios
/// round as this rung's do. The answer is the same wherever both starts reach the same
/// fixed point of eq. 5.4.
pub fn galerkin_impurity_from(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    res: Resolution,
    start: Option<(f64, f64)>,
) -> Result<std::result::Result<GalerkinImpurity, ImpurityFailure>> {
    galerkin_impurity_with(p, host, start, |t, r| Basis::new(res, &p.impurity, t, r))
}

/// [`galerkin_impurity_from`] with the basis at references `(T_ref, R_ref)` built by `basis`
/// (e.g. [`Basis::with_axial`], galerkin.md §20): the passes of eq. 5.4 unchanged.
pub fn galerkin_impurity_with(
    p: &ImpurityProblem,
    host: &GalerkinHost,
    start: Option<(f64, f64)>,
    basis: impl Fn(f64, f64) -> Result<Basis>,
) -> Result<std::result::Result<GalerkinImpurity, ImpurityFailure>> {
    let make = basis;
    if p.pair12.beta == -1.0 {
        return Ok(Err(ImpurityFailure::RotationDecoupled));
    }
    let maxwellian = || {
        let m = impurity_hcs(p);
        (m.tau_tr(), m.tau_rot())
    };
    let start = match start {
        Some((a, b)) if a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite() => (Some(a), Some(b)),
        _ => maxwellian(),
    };
    let (mut t_tr, mut r_rot) = match start {
        (Some(a), Some(b)) => (reference(a), reference(b)),
        _ => (1.0, 1.0),
    };
    let (h_tr, h_rot) = (
        host.basis.temps[host.basis.centre.0],
        host.basis.rots[host.basis.centre.1],
    );
    let mut passes = 0;
    loop {
        passes += 1;
        let basis = make(t_tr * h_tr, r_rot * h_rot)?;
        let Some(a) = null_vector(p, host, &basis) else {
            return Ok(Err(ImpurityFailure::Singular));
        };
        let mo = moments(&basis, &a);
        let tau_tr = 2.0 / 3.0 * mo[0];
        let tau_rot = 2.0 / 3.0 * mo[1] / (host.theta * 1.0);
        if !(tau_tr > 0.0 && tau_rot > 0.0 && tau_tr.is_finite() && tau_rot.is_finite()) {
            return Ok(Err(ImpurityFailure::NoPositiveSolution));
        }
        // the next references: the solution's ratios times the host's references, so an
        // impurity identical to the host keeps the host's grids
        let (nt, nr) = (reference(tau_tr), reference(tau_rot));
        let settled = nt == t_tr && nr == r_rot;
        if settled || passes >= 4 {
            return Ok(Ok(GalerkinImpurity {
                settled,
                tau_tr,
                tau_rot,
                cumulants: cumulants(&mo),
                edge_share: basis.edge_share(&a),
                passes,
                basis,
                a,
            }));
        }
        t_tr = nt;
        r_rot = nr;
    }
}
