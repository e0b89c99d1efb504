//! Python values to and from the command line's: keyword arguments become the flags they are
//! named after (so the defaults, ranges and checks are the CLI's own), JSON documents become
//! dicts and lists, CSV tables become dicts of numpy arrays.

use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Keywords whose words are the CLI's value names with `-` written `_` (`size_ratio`).
const WORD_KEYWORDS: &[&str] = &[
    "vary",
    "mass_law",
    "selection",
    "impurity_mode",
    "theory",
    "sonine_level",
];

/// One value as the text of a flag: floats as their shortest round-trip decimal (parsed back
/// bit for bit), lists and tuples comma separated, paths as `os.fspath` gives them.
fn flag_text(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!("{key}: a number, not a bool")));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(v.str()?.to_string());
    }
    if v.is_instance_of::<PyFloat>() {
        let x: f64 = v.extract()?;
        return Ok(ryu::Buffer::new().format(x).to_string());
    }
    if v.is_instance_of::<PyString>() {
        let s: String = v.extract()?;
        return Ok(if WORD_KEYWORDS.contains(&key) {
            s.replace('_', "-")
        } else {
            s
        });
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let parts = v
            .try_iter()?
            .map(|x| flag_text(key, &x?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(parts.join(","));
    }
    if let Ok(p) = v.extract::<std::path::PathBuf>() {
        return Ok(p.to_string_lossy().into_owned());
    }
    if let Ok(x) = v.extract::<f64>() {
        // numpy scalars and other numbers
        return Ok(ryu::Buffer::new().format(x).to_string());
    }
    Err(PyTypeError::new_err(format!(
        "{key}: a number, a word, a list or a path, not {}",
        v.get_type().name()?
    )))
}

/// The command line of `kwargs`: `size_ratio=2.0` -> `--size-ratio=2`, `quiet=True` ->
/// `--quiet` (`False` and `None`: the flag is left out, its default applies); `renames` maps
/// keywords to flags (`start` -> `from`); `refused` keywords raise `TypeError` (`json`, `out`:
/// the result is returned). `extra` flags are appended (e.g. `--json`).
pub fn argv(
    function: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
    renames: &[(&str, &str)],
    refused: &[&str],
    extra: &[String],
) -> PyResult<Vec<String>> {
    let mut out = Vec::new();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let key: String = k.extract()?;
            if refused.contains(&key.as_str()) {
                return Err(PyTypeError::new_err(format!(
                    "roughgas.{function}() takes no keyword '{key}' (the result is returned, not written)"
                )));
            }
            if v.is_none() {
                continue;
            }
            let flag = renames
                .iter()
                .find(|(kw, _)| *kw == key)
                .map_or_else(|| key.replace('_', "-"), |(_, f)| f.to_string());
            if v.is_instance_of::<PyBool>() {
                if v.extract::<bool>()? {
                    out.push(format!("--{flag}"));
                }
                continue;
            }
            out.push(format!("--{flag}={}", flag_text(&key, &v)?));
        }
    }
    out.extend(extra.iter().cloned());
    Ok(out)
}

/// Parse `argv` into the CLI's arguments of one subcommand, `T`.
pub fn parse<T: clap::Args>(
    function: &str,
    argv: Vec<String>,
    renames: &[(&str, &str)],
) -> PyResult<T> {
    #[derive(clap::Parser)]
    #[command(no_binary_name = true)]
    struct Wrap<T: clap::Args> {
        #[command(flatten)]
        inner: T,
    }
    use clap::Parser;
    Wrap::<T>::try_parse_from(argv)
        .map(|w| w.inner)
        .map_err(|e| crate::python::errors::from_clap(e, function, renames))
}

/// A JSON document as Python objects (objects -> dict, arrays -> list, null -> None).
pub fn to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, v).map_err(PyErr::from)
}

/// A CSV table (lines starting `#` skipped, then a header) as a dict of numpy arrays, one per
/// column: float64 where every field is a number or empty (empty -> NaN), else an array of
/// str. Numbers parse back exactly (the CSV writes the shortest round-trip decimal).
pub fn csv_columns<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let out = PyDict::new(py);
    let Some(header) = lines.next() else {
        return Ok(out);
    };
    let names: Vec<&str> = header.split(',').collect();
    let mut cols: Vec<Vec<&str>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (k, f) in line.split(',').enumerate().take(names.len()) {
            cols[k].push(f);
        }
    }
    let numpy = py.import("numpy")?;
    for (name, col) in names.iter().zip(&cols) {
        let nums: Option<Vec<f64>> = col
            .iter()
            .map(|f| {
                if f.is_empty() {
                    Some(f64::NAN)
                } else {
                    f.parse::<f64>().ok()
                }
            })
            .collect();
        match nums {
            Some(v) => out.set_item(*name, PyArray1::from_vec(py, v))?,
            None => out.set_item(*name, numpy.call_method1("asarray", (col.clone(),))?)?,
        }
    }
    Ok(out)
}
