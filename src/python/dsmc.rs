//! `roughgas.dsmc(...)`: `roughgas dsmc --json` as a dict, with the time series (the
//! `--series` CSV's columns) as numpy arrays under "series".

use crate::cli::dsmc::{simulate, DsmcArgs};
use crate::python::conversions::{argv, csv_columns, parse, to_python};
use crate::python::errors::to_py;
use crate::python::interrupt::{stopped_by_another, watched, with_partial};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// DSMC of the host and tracer impurities in the scaled HCS (derivations/dsmc.md), compared
/// with the Maxwellian theory: the dict of `roughgas dsmc --json` with the same flags
/// (estimates {"mean", "stderr", "stationary", ...} of theta, zeta, tau_tr, tau_rot, the
/// collision frequencies and the cumulants; the stationarity verdict; "theory"; provenance),
/// plus "series": the replica-averaged time series as float64 arrays, the columns of the
/// CLI's --series CSV (time, theta, tau_tr, tau_rot, temperatures, cumulants, ..., zeta,
/// nu_host, nu_impurity; NaN for an empty field). With several size_ratios (one dict per
/// species under "tracers") there is no "series".
///
/// Keywords are the CLI's flags with `_` for `-`, same defaults (hosts=10000,
/// impurities=10000, collisions_per_particle=1000, replicas=4, seed=1): initial="theory" or
/// (theta, tau_tr, tau_rot); until_stationary=True runs in chunks until the ratios are
/// stationary with relative stderr <= target_stderr (default 0.01), collisions_per_particle
/// being the cap; concentration=x1 with particles=N runs the binary mixture; physics as in
/// hcs(). Same seed, same numbers, whatever the number of threads (rayon's pool).
///
/// The run releases the GIL. Ctrl-C stops it at its next safe point as the CLI's SIGINT
/// does: KeyboardInterrupt is raised with `.partial`, the dict of the result so far
/// ("interrupted": True, estimates from the samples taken); runs in other Python threads
/// stop too and raise the same (only the main thread receives Ctrl-C). Raises ValueError
/// naming the keyword and its range, as the CLI does.
#[pyfunction]
#[pyo3(signature = (**kwargs), text_signature = "(*, hosts=None, impurities=None, collisions_per_particle=None, replicas=None, seed=None, sample_interval=None, selection=None, initial=None, until_stationary=False, target_stderr=None, size_ratios=None, mass_law=None, particles=None, distributions=False, quiet=False, checkpoint=None, every=None, resume=None, scene=None, **physics)")]
pub fn dsmc(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
    let scene = crate::python::scene::SceneArg::take(kwargs)?;
    let args: DsmcArgs = parse(
        "dsmc",
        argv::<DsmcArgs>("dsmc", kwargs, &[], &["json", "series"], &scene.flags())?,
        &[],
    )?;
    let (result, signal) = watched(py, || simulate(&args, true));
    let run = match (result, signal) {
        (Err(_), Some(sig)) => return Err(sig),
        (r, sig) => (r.map_err(|e| to_py(e, &[]))?, sig),
    };
    let (run, signal) = run;
    let doc = run.json().map_err(|e| to_py(e, &[]))?;
    let out = to_python(py, &doc)?;
    if let Some(text) = run.series_csv().filter(|_| run.reports.len() == 1) {
        let text = String::from_utf8_lossy(&text);
        out.set_item("series", csv_columns(py, &text)?)?;
    }
    match signal {
        Some(sig) => Err(with_partial(py, sig, out)),
        // stopped by a Ctrl-C another thread's call received: not a whole run
        None if run.reports.iter().any(|r| r.interrupted) => Err(stopped_by_another(py, out)),
        None => Ok(out.unbind()),
    }
}
