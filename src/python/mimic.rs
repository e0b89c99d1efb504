//! `roughgas.mimic(...)`: `roughgas mimic --json` as a dict, or a curve's CSV columns as
//! numpy arrays.

use crate::cli::mimic::{curve_csv, document, MimicArgs};
use crate::python::conversions::{argv, csv_columns, parse, to_python};
use crate::python::errors::to_py;
use crate::python::interrupt::{stopped_by_another, watched, with_partial};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Keyword -> flag renames of mimic (`from` is a Python keyword).
const RENAMES: &[(&str, &str)] = &[("start", "from"), ("stop", "to")];

/// Mimicry (derivations/mixture.md §4): the mass ratio m1/m2 at which species 1 has the
/// host's temperatures, tracer or mixture (concentration=x1). Without start/stop: at the
/// size ratio of the physics keywords, the dict of `roughgas mimic --json` (status,
/// mass_ratio, tau_tr, tau_rot, condition, cross_check, solutions, ...). With start and
/// stop (sigma1/sigma2 > 0) and points (>= 2): the curve, a dict of numpy arrays, one per
/// column of the CLI's CSV (float64, NaN for an empty field; the words "condition" and
/// "cross_check" as str arrays). mass_ratio is what is solved for: not accepted. A curve is
/// computed without the GIL; Ctrl-C stops it between two points: KeyboardInterrupt with
/// `.partial`, the dict of the points done (the same rows as the CLI's first rows).
#[pyfunction]
#[pyo3(signature = (**kwargs), text_signature = "(*, start=None, stop=None, points=21, log=False, concentration=None, alpha11=None, beta11=None, scene=None, **physics)")]
pub fn mimic(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
    let scene = crate::python::scene::SceneArg::take(kwargs)?;
    let args: MimicArgs = parse(
        "mimic",
        argv::<MimicArgs>("mimic", kwargs, RENAMES, &["json", "out"], &scene.flags())?,
        RENAMES,
    )?;
    let err = |e| to_py(e, RENAMES);
    if args.from.is_none() && args.to.is_none() {
        let doc = document(&args).map_err(err)?;
        return Ok(to_python(py, &doc)?.unbind());
    }
    // on a thread of its own without the GIL, stopped between two rows by Ctrl-C (a curve of
    // 10^5 points takes tens of seconds)
    let (text, signal) = watched(py, || curve_csv(&args));
    let text = match (text, signal) {
        (Err(_), Some(sig)) => return Err(sig),
        (t, sig) => (t.map_err(err)?, sig),
    };
    let (text, signal) = text;
    let out = csv_columns(py, &text)?;
    let rows = out.values().iter().next().map_or(Ok(0), |c| c.len())?;
    match signal {
        Some(sig) => Err(with_partial(py, sig, out.into_any())),
        // stopped by a Ctrl-C another thread's call received: not the whole curve
        None if (rows as u64) < args.points => Err(stopped_by_another(py, out.into_any())),
        None => Ok(out.into_any().unbind()),
    }
}
