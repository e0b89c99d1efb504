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

/// The impurity's extended basis on the grid at the host's references times `(tau_tr,
/// tau_rot)`, with `families` of extra tests appended (galerkin.md eq. 24.1; none: the basis's
/// own tests), and its operator and drift over every test (shared by tests/e2ls_checks.rs and
/// tests/e2orth_checks.rs).
pub fn extended_setup(
    p: &roughgas::model::ImpurityProblem,
    host: &roughgas::theory::galerkin::GalerkinHost,
    r: roughgas::theory::galerkin::Resolution,
    taus: (f64, f64),
    families: &[roughgas::theory::galerkin::lsq::Family],
) -> (
    roughgas::theory::galerkin::lsq::ExtendedBasis,
    Vec<f64>,
    Vec<f64>,
) {
    use roughgas::theory::galerkin::lsq::{operator_and_drift, ExtendedBasis};
    let (t, rr) = (
        host.basis.temps[host.basis.centre.0] * taus.0,
        host.basis.rots[host.basis.centre.1] * taus.1,
    );
    let ext = ExtendedBasis::new(r, &p.impurity, t, rr, families).unwrap();
    let (l, d) = operator_and_drift(p, host, &ext);
    (ext, l, d)
}
