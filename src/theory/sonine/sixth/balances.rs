//! The moment balances of the scaled state for the extended form (derivations/sonine.md
//! eq. 4.6): eq. 4.1 for every psi of eq. 2.9, linearised as level 1 (eq. 4.4) or, with a
//! quadratic table, with the products `xi <psi>` kept (level 2, eq. 4.5).

use super::form::{StateMoments, DEG};
use super::table::SixthTerms;

/// Residuals `P[psi_r] + (n_r xi^tr + k_r xi^rot) m0_r + (n_r xi0^tr + k_r xi0^rot) sum_k m_rk a_k`
/// for `r = 2 .. n + 2` (eq. 4.6): `xi` the decay rates of the species' temperatures (with their
/// cumulant corrections), `xi0` their cumulant-free parts, `a` the species' cumulants, `aj` the
/// partner's, `lambda` the continuation factor of the productions' corrections. With a quadratic
/// table (level 2) the scaling term is `(n_r xi^tr + k_r xi^rot) <psi_r>` as it stands.
#[allow(clippy::too_many_arguments)]
pub fn balances(
    tv: &SixthTerms,
    sm: &StateMoments,
    xi: (f64, f64),
    xi0: (f64, f64),
    a: &[f64],
    aj: &[f64],
    lambda: f64,
) -> Vec<f64> {
    (2..tv.n + 2)
        .map(|r| {
            let (n, k) = (DEG[r].0 as f64, DEG[r].1 as f64);
            let corr: f64 = sm.m[r].iter().zip(a).map(|(m, a)| m * a).sum();
            let scaling = if tv.quadratic {
                (n * xi.0 + k * xi.1) * (sm.m0[r] + corr)
            } else {
                (n * xi.0 + k * xi.1) * sm.m0[r] + (n * xi0.0 + k * xi0.1) * corr
            };
            tv.production(r, a, aj, lambda) + scaling
        })
        .collect()
}

/// `(xi^tr, xi^rot) = -(2/3) (P[c^2], P[w^2])` (eq. 4.3), with the corrections.
pub fn rates(tv: &SixthTerms, a: &[f64], aj: &[f64], lambda: f64) -> (f64, f64) {
    (
        -2.0 / 3.0 * tv.production(0, a, aj, lambda),
        -2.0 / 3.0 * tv.production(1, a, aj, lambda),
    )
}

/// The cumulant-free rates (eq. 4.4's xi0).
pub fn rates0(tv: &SixthTerms) -> (f64, f64) {
    (-2.0 / 3.0 * tv.v[0][0], -2.0 / 3.0 * tv.v[1][0])
}
