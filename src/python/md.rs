//! `roughgas.md(...)`: `roughgas md --json` as a dict, with the sampled series (the
//! `--series` CSV's columns) as numpy arrays under "series".

use crate::cli::md::{simulate_with_series_of_one, simulate_zero_density, MdArgs};
use crate::python::conversions::{argv, csv_columns, parse, to_python};
use crate::python::errors::to_py;
use crate::python::interrupt::{stopped_by_another, watched, with_partial};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Event-driven molecular dynamics of rough inelastic spheres in a periodic box
/// (derivations/md.md): the dict of `roughgas md --json` with the same flags (estimates with
/// error bars, verdicts, cumulants, homogeneity, "theory"), plus "series": the sampled time
/// series as float64 arrays, the columns of the CLI's --series CSV (NaN for an empty field);
/// with replicas >= 2 (independent trajectories pooled, as the CLI's --replicas, also with
/// until_stationary) there is no "series", as the CLI's --series needs one replica.
/// Keywords are the CLI's flags with `_` for `-`, same defaults (hosts=4000, impurities=40,
/// packing=0.02, collisions_per_particle=200); physics as in hcs(). With `zero_density=LOW`
/// the dict of `md --zero-density LOW --json`: "zero_density" (theta, tau_tr, tau_rot
/// extrapolated to phi -> 0 from `packing` and LOW, md.md eq. 9.7, or None unless both runs
/// finished), "runs" (the two reports), "theory", "provenance"; no "series".
///
/// The run releases the GIL. Ctrl-C stops it at its next safe point as the CLI's SIGINT
/// does: KeyboardInterrupt is raised with `.partial`, the dict of the result so far
/// ("interrupted": True); runs in other Python threads stop too and raise the same (only
/// the main thread receives Ctrl-C). A run that fails (the CLI prints its report, then exits 1) raises
/// RuntimeError with the report as `.report`. Bad input raises ValueError naming the keyword.
#[pyfunction]
#[pyo3(signature = (**kwargs), text_signature = "(*, hosts=None, impurities=None, packing=None, collisions_per_particle=None, seed=None, replicas=None, impurity_mode=None, no_impurity_collisions=False, until_stationary=False, target_stderr=None, initial=None, sample_interval=None, cell_factor=None, distributions=False, quiet=False, checkpoint=None, every=None, resume=None, concentration=None, alpha11=None, beta11=None, zero_density=None, scene=None, **physics)")]
pub fn md(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
    let scene = crate::python::scene::SceneArg::take(kwargs)?;
    let args: MdArgs = parse(
        "md",
        argv::<MdArgs>("md", kwargs, &[], &["json", "series"], &scene.flags())?,
        &[],
    )?;
    if args.zero_density.is_some() {
        return zero_density(py, &args);
    }
    // the series of a single run; with replicas (R >= 2) none: asking for it made every
    // md(replicas=2) a ValueError ("replicas above 1 does not take ... series")
    let (result, signal) = watched(py, || simulate_with_series_of_one(&args));
    let run = match (result, signal.is_some()) {
        (Err(_), true) => return Err(signal.unwrap_or_else(|| PyRuntimeError::new_err(""))),
        (r, _) => r.map_err(|e| to_py(e, &[]))?,
    };
    let out = to_python(py, &run.json)?;
    if run.settings.replicas <= 1 {
        let text = run.series_csv().map_err(|e| to_py(e, &[]))?;
        out.set_item("series", csv_columns(py, &String::from_utf8_lossy(&text))?)?;
    }
    if let Some(sig) = signal {
        return Err(with_partial(py, sig, out));
    }
    if run.report.interrupted {
        // stopped by a Ctrl-C another thread's call received: not a whole run
        return Err(stopped_by_another(py, out));
    }
    if let Some(f) = &run.report.failure {
        let e = to_py(crate::Error::Simulation(f.clone()), &[]);
        let _ = e.value(py).setattr("report", out);
        return Err(e);
    }
    Ok(out.unbind())
}

/// `md(zero_density=LOW)`: the CLI's pair of runs (side by side) and their extrapolation, the
/// same document; interruption and failure as for one run (`.partial`, `.report`).
fn zero_density(py: Python<'_>, args: &MdArgs) -> PyResult<Py<PyAny>> {
    let (result, signal) = watched(py, || simulate_zero_density(args));
    let run = match (result, signal.is_some()) {
        (Err(_), true) => return Err(signal.unwrap_or_else(|| PyRuntimeError::new_err(""))),
        (r, _) => r.map_err(|e| to_py(e, &[]))?,
    };
    let out = to_python(py, &run.json)?;
    if let Some(sig) = signal {
        return Err(with_partial(py, sig, out));
    }
    if run.interrupted() {
        return Err(stopped_by_another(py, out));
    }
    if let Some(f) = run.failure() {
        let e = to_py(crate::Error::Simulation(f.clone()), &[]);
        let _ = e.value(py).setattr("report", out);
        return Err(e);
    }
    Ok(out.unbind())
}
