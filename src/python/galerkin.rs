//! The Galerkin theory from Python (derivations/galerkin.md §6.3): `roughgas.hcs(theory=
//! "galerkin")` solved without the GIL and stopped by Ctrl-C between the rungs of its ladder;
//! `roughgas.sweep(theory="galerkin")` in short chunks (a point costs tens of milliseconds at
//! E = 1, the default, milliseconds at E = 0, not the Maxwellian theory's nanoseconds).

use crate::cli::hcs::HcsArgs;
use crate::python::conversions::to_python;
use crate::python::errors::to_py;
use crate::python::interrupt::{watched, with_partial};
use crate::theory::galerkin::{certify, GalerkinPoint, HostLadder, Resolution, Rung};
use pyo3::prelude::*;

/// `p`'s point rung by rung, coarse to fine, looking at the library's interrupt flag before
/// each rung (`None`: interrupted). The same numbers as [`GalerkinPoint::solve`] without a
/// shared host: each rung's host is solved from `p` alone (eq. 4.2), its impurity on it
/// (eq. 5.2) from the previous rung's ratios (eq. 13.8), and the certificate compares the
/// last two (eq. 6.1).
fn interruptible_point(
    p: &crate::model::ImpurityProblem,
    ladder: &[Resolution],
) -> crate::Result<Option<GalerkinPoint>> {
    let mut rungs: Vec<Rung> = Vec::with_capacity(ladder.len());
    // each rung started at the last solved rung's ratios, as the whole ladder (eq. 13.8)
    let mut start = None;
    for r in ladder {
        if crate::interrupt::requested() {
            return Ok(None);
        }
        let solved =
            HostLadder::solve(p, std::slice::from_ref(r))?.impurity_rungs_from(p, start)?;
        for rung in &solved {
            if let (Some(a), Some(b)) = (rung.tau_tr, rung.tau_rot) {
                start = Some((a, b));
            }
        }
        rungs.extend(solved);
    }
    let certificate = certify(&rungs, crate::theory::galerkin::convergence::TOLERANCE);
    Ok(Some(GalerkinPoint { rungs, certificate }))
}

/// `roughgas.hcs(theory="galerkin", ...)`: the document of `hcs --theory galerkin --json`,
/// solved on a thread of its own without the GIL. Ctrl-C: the rung being solved runs to its
/// end (the solver has no safe point inside a rung), the finer rungs are not started, and
/// `KeyboardInterrupt` is raised with `.partial = None` (one rung without its certificate is
/// not an answer, eq. 6.1). A Ctrl-C after the last rung began: the document is complete and
/// comes as `.partial`.
pub fn hcs(py: Python<'_>, args: &HcsArgs) -> PyResult<Py<PyAny>> {
    let (result, signal) = watched(py, || -> crate::Result<_> {
        let p = crate::cli::hcs::galerkin_problem(args)?;
        let ladder = crate::cli::galerkin::resolutions(&args.theory)?;
        Ok(interruptible_point(&p, &ladder)?
            .map(|point| crate::hcs_report::galerkin_document(&p, &point)))
    });
    let doc = match (result, signal) {
        (Err(_), Some(sig)) => return Err(sig),
        (r, sig) => (r.map_err(|e| to_py(e, &[]))?, sig),
    };
    match doc {
        (Some(doc), None) => Ok(to_python(py, &doc)?.unbind()),
        (Some(doc), Some(sig)) => Err(with_partial(py, sig, to_python(py, &doc)?.into_any())),
        (None, Some(sig)) => Err(with_partial(py, sig, py.None().into_bound(py))),
        // the flag was raised by someone else than this call's watcher: a stop all the same
        (None, None) => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "interrupted before the Galerkin ladder's last rung",
        )),
    }
}
