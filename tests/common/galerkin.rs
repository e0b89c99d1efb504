//! Galerkin test helpers.

use roughgas::theory::galerkin::Rung;

/// Largest relative change of theta, zeta, tau_tr, tau_rot between two rungs (eq. 6.1),
/// written out here (not the library's certificate) so that the tests of the certificate
/// compare it with an independent measure.
pub fn distance(a: &Rung, b: &Rung) -> f64 {
    [
        (a.theta, b.theta),
        (a.zeta, b.zeta),
        (a.tau_tr, b.tau_tr),
        (a.tau_rot, b.tau_rot),
    ]
    .iter()
    .map(|(x, y)| ((y.unwrap() - x.unwrap()) / y.unwrap()).abs())
    .fold(0.0, f64::max)
}
