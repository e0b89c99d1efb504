//! The impurity's Sonine HCS on two unknowns (derivations/sonine.md §9, eqs. 9.6-9.8): the same
//! equations as [`super::impurity`] (eqs. 6.1, 4.2 with `xi_1 = zeta`), solved faster.
//!
//! At fixed temperature ratios the four fourth-degree balances are linear in the impurity's
//! cumulants at both levels (the host's are fixed; level 2's bilinear terms are products of one
//! impurity and one host cumulant, and `zeta (1 + a)` is linear), so the cumulants are eliminated
//! by the 4x4 linear solve `M a = -g` (eq. 9.6) and Newton runs on `x = ln tau_tr`,
//! `y = ln tau_rot` with the exact Jacobian (eq. 9.7): the derivatives of the contracted table
//! (eq. 9.5) and `da = -M^{-1} (dM a + dg)`. One table evaluation per Newton iterate instead of
//! seven. A root of the reduced equations is a root of the six (the eliminated balances hold to
//! rounding), checked with the same tolerance on the same dimensionless residuals (eq. 3.15).
//!
//! When this route does not converge, the general route ([`sonine_impurity_with_table`]: damped
//! Newton, then continuation) decides, so every status (`no_convergence` included) is the one the
//! general route gives (eq. 9.8).

use super::contracted::{ContractedTable, HostContracted, SlotValues, PER_PSI, T0_C2, T0_W2};
use super::engine::{Cumulants, Level, B, C2, C2W2, C4, W2, W4};
use super::impurity::{sonine_impurity_with_table, SonineImpurity, SonineImpurityState};
use super::newton::TOL;
use super::trust::Trust;
use crate::model::ImpurityProblem;
use crate::theory::impurity::impurity_hcs;
use crate::theory::rates::collision_frequency_12;
use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};

const MAX_ITER: usize = 60;

/// The reduced equations at one point.
struct Reduced {
    /// `(R1, R2)` of eq. 6.1, not yet divided by nu.
    r: Vector2<f64>,
    /// Their Jacobian in `(ln tau_tr, ln tau_rot)`.
    jac: Matrix2<f64>,
    /// The eliminated cumulants.
    a: Vector4<f64>,
    /// max |residual| / nu over all six equations.
    fmax: f64,
}

/// The fourth-degree balances as `g + M a` (eq. 9.6) from slot values `v` (the same formula
/// applied to derivatives gives `dg`, `dM`; `xi0` derivatives come with them).
fn balance_system(
    v: &[f64],
    zeta: f64,
    level: Level,
    derivative: bool,
) -> (Vector4<f64>, Matrix4<f64>) {
    let psis = [C4, W4, C2W2, B];
    // constants of eq. 4.2 with xi = zeta (zero in a derivative)
    let z = if derivative { 0.0 } else { zeta };
    let g_const = [7.5 * z, 7.5 * z, 4.5 * z, 0.0];
    let diag = match level {
        Level::Quadratic => [7.5 * z, 7.5 * z, 4.5 * z, 2.5 * z],
        Level::Linear => {
            // eq. 4.4: xi0 = -(2/3) P0[c^2], P0[w^2] (the impurity's own cumulant-free rates)
            let (t, r) = (-2.0 / 3.0 * v[T0_C2], -2.0 / 3.0 * v[T0_W2]);
            [7.5 * t, 7.5 * r, 2.25 * (t + r), 1.25 * (t + r)]
        }
    };
    let mut g = Vector4::zeros();
    let mut m = Matrix4::zeros();
    for (i, &psi) in psis.iter().enumerate() {
        g[i] = v[psi * PER_PSI] + g_const[i];
        for k in 0..4 {
            m[(i, k)] = v[psi * PER_PSI + 1 + k];
        }
        m[(i, i)] += diag[i];
    }
    (g, m)
}

fn production(v: &[f64], psi: usize, a: &Vector4<f64>) -> f64 {
    let b = psi * PER_PSI;
    v[b] + (0..4).map(|k| v[b + 1 + k] * a[k]).sum::<f64>()
}

fn reduced(ct: &ContractedTable, x: &Vector2<f64>, nu_of: &dyn Fn(f64) -> f64) -> Option<Reduced> {
    let (tau_tr, tau_rot) = (x[0].exp(), x[1].exp());
    let zeta = ct.host.zeta;
    let sv: SlotValues = ct.eval(tau_tr, tau_rot);
    let (g, m) = balance_system(&sv.v, zeta, ct.level, false);
    let lu = m.lu();
    let a = lu.solve(&(-g))?;
    let mut jac = Matrix2::zeros();
    let mut r = Vector2::zeros();
    for (row, psi) in [C2, W2].into_iter().enumerate() {
        r[row] = -2.0 / 3.0 * production(&sv.v, psi, &a) - zeta;
    }
    for (col, d) in [&sv.dx, &sv.dy].into_iter().enumerate() {
        let (dg, dm) = balance_system(d, zeta, ct.level, true);
        let da = lu.solve(&(-(dm * a + dg)))?;
        for (row, psi) in [C2, W2].into_iter().enumerate() {
            let b = psi * PER_PSI;
            jac[(row, col)] = -2.0 / 3.0
                * (production(d, psi, &a) + (0..4).map(|k| sv.v[b + 1 + k] * da[k]).sum::<f64>());
        }
    }
    let r4 = g + m * a;
    let nu = nu_of(tau_tr);
    let fmax = r
        .iter()
        .chain(r4.iter())
        .fold(0.0f64, |s, z| s.max(z.abs()))
        / nu;
    (fmax.is_finite() && a.iter().all(|z| z.is_finite())).then_some(Reduced { r, jac, a, fmax })
}

/// Damped Newton on the reduced equations (backtracking on the six residuals' max, as
/// [`super::newton::newton`]); `None` if it does not converge.
fn reduced_newton(
    ct: &ContractedTable,
    x0: [f64; 2],
    nu_of: &dyn Fn(f64) -> f64,
) -> Option<(Vector2<f64>, Vector4<f64>)> {
    let mut x = Vector2::new(x0[0], x0[1]);
    let mut cur = reduced(ct, &x, nu_of)?;
    for _ in 0..MAX_ITER {
        if cur.fmax <= TOL {
            return Some((x, cur.a));
        }
        let dx = cur.jac.lu().solve(&(-cur.r))?;
        let mut step = 1.0;
        let mut accepted = false;
        while step > 1e-4 {
            let xn = x + dx * step;
            if let Some(n) = reduced(ct, &xn, nu_of) {
                if n.fmax < cur.fmax || n.fmax <= TOL {
                    x = xn;
                    cur = n;
                    accepted = true;
                    break;
                }
            }
            step *= 0.5;
        }
        if !accepted {
            return (cur.fmax <= 1e3 * TOL).then_some((x, cur.a));
        }
    }
    (cur.fmax <= 1e3 * TOL).then_some((x, cur.a))
}

/// The impurity's Sonine HCS with the host-contracted table `ct` (host solved, table cached):
/// the reduced route of eqs. 9.6-9.7 from the Maxwellian physical branch, or from `guess`
/// (`(tau_tr, tau_rot)` of a neighbouring point of a sweep) when given; if it does not converge,
/// the general route decides (eq. 9.8). Same outcome as [`sonine_impurity_with_table`] with
/// `ct.contracted.host`, `ct.table`, `ct.contracted.level` (tests/sonine_fast.rs).
pub fn sonine_impurity_contracted(
    p: &ImpurityProblem,
    ct: &HostContracted,
    guess: Option<(f64, f64)>,
) -> SonineImpurityState {
    sonine_impurity_reduced(p, &ct.contracted, guess).unwrap_or_else(|| {
        sonine_impurity_with_table(p, &ct.contracted.host, &ct.table, ct.contracted.level)
    })
}

/// The reduced route alone: `None` when its Newton iteration does not converge (then the general
/// route must decide, eq. 9.8); the statuses that precede any iteration (`no_maxwellian_hcs`,
/// `no_host_hcs`) are those of the general route.
pub fn sonine_impurity_reduced(
    p: &ImpurityProblem,
    ct: &ContractedTable,
    guess: Option<(f64, f64)>,
) -> Option<SonineImpurityState> {
    let maxwell = impurity_hcs(p);
    let Some((tau_tr0, tau_rot0)) = maxwell
        .physical_branch()
        .and_then(|b| Some((b.tau_tr?, b.tau_rot?)))
    else {
        return Some(SonineImpurityState::NoMaxwellianHcs);
    };
    if maxwell.host.theta().is_none() {
        return Some(SonineImpurityState::NoHostHcs);
    }
    let mu = p.mass_ratio();
    let sigma12 = 0.5 * (p.impurity.sigma + p.host.sigma);
    let nu_of = |tau_tr: f64| collision_frequency_12(1.0, sigma12, tau_tr, mu, 1.0, 1.0);
    let cold = [tau_tr0.ln(), tau_rot0.ln()];
    let (x, a) = guess
        .filter(|g| g.0 > 0.0 && g.1 > 0.0 && g.0.is_finite() && g.1.is_finite())
        .and_then(|g| reduced_newton(ct, [g.0.ln(), g.1.ln()], &nu_of))
        .or_else(|| reduced_newton(ct, cold, &nu_of))?;
    let cumulants = Cumulants::from_array([a[0], a[1], a[2], a[3]]);
    Some(SonineImpurityState::Hcs(SonineImpurity {
        tau_tr: x[0].exp(),
        tau_rot: x[1].exp(),
        cumulants,
        trust: Trust::from_max(cumulants.max_abs().max(ct.host.cumulants.max_abs())),
    }))
}
