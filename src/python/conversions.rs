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
    if let Some(i) = index(key, v)? {
        // numpy integers and other integer types (`operator.index`): their exact digits, not
        // the float below (`dimension=np.int64(2)` was "2.0", refused; `seed=np.int64(2**62
        // + 1)` was rounded to 2**62 without a word)
        return Ok(i);
    }
    if let Ok(x) = v.extract::<f64>() {
        // numpy floats and other numbers
        return Ok(ryu::Buffer::new().format(x).to_string());
    }
    Err(PyTypeError::new_err(format!(
        "{key}: a number, a word, a list or a path, not {}",
        v.get_type().name()?
    )))
}

/// The digits of an integer that is not a Python `int` (a numpy integer): `operator.index(v)`
/// where the type defines `__index__`; numpy's bool (which is not Python's) is refused as a
/// bool is. `None` for anything else.
fn index(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if v.get_type().name()?.to_cow()?.starts_with("bool") {
        return Err(PyTypeError::new_err(format!("{key}: a number, not a bool")));
    }
    if !v.hasattr("__index__")? {
        return Ok(None);
    }
    match v.call_method0("__index__") {
        Ok(i) if i.is_instance_of::<PyInt>() => Ok(Some(i.str()?.to_string())),
        _ => Ok(None),
    }
}

/// The command line of `kwargs`: `size_ratio=2.0` -> `--size-ratio=2`, `quiet=True` ->
/// `--quiet` (`False` and `None`: the flag is left out, its default applies); `renames` maps
/// keywords to flags (`start` -> `from`); `refused` keywords raise `TypeError` (`json`, `out`:
/// the result is returned). `extra` flags are appended (e.g. `--json`).
pub fn argv<T: clap::Args + 'static>(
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
                // a bool is a switch's presence; for a flag that takes a value (`alpha=True`)
                // it is an error, not a flag without its value or (False) a silent default
                if with_command::<T, _>(|c| takes_value(c, &flag)) {
                    return Err(PyTypeError::new_err(format!(
                        "roughgas.{function}(): {key} takes a value, not {} (True and False are for switches such as quiet=True)",
                        if v.extract::<bool>()? { "True" } else { "False" }
                    )));
                }
                if v.extract::<bool>()? {
                    out.push(format!("--{flag}"));
                }
                continue;
            }
            if (v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>())
                && !with_command::<T, _>(|c| takes_list(c, &flag))
            {
                // `size_ratio=[2.0]` ran as 2.0 and `size_ratio=[2.0, 3.0]` was "invalid
                // float literal '2.0,3.0'": only a flag of comma-separated values takes a list
                return Err(PyTypeError::new_err(format!(
                    "roughgas.{function}(): {key} takes one value, not a {}",
                    v.get_type().name()?
                )));
            }
            out.push(format!("--{flag}={}", flag_text(&key, &v)?));
        }
    }
    out.extend(extra.iter().cloned());
    Ok(out)
}

/// The keyword fast path: when every keyword is a number flag of the physics or mixture args
/// (`size_ratio=2.0`, `alpha=0.8`; None: left out) with a float or int value, the args clap
/// would parse, built without clap: `template` (clap's parse of no flags) with each number set
/// by [`crate::cli::PhysicsArgs::set_number`] to `f64::from_str` of the flag's text (the
/// parse clap's `f64` flags use; a float's text is its shortest round-trip decimal, so
/// that is the float itself). `None` (the caller parses with clap) for anything else: other
/// keywords, words, lists, bools, numpy scalars. The values are then validated by the same
/// library checks as the CLI's (ranges, messages naming the flag).
pub fn number_args(
    kwargs: Option<&Bound<'_, PyDict>>,
    physics: &mut crate::cli::PhysicsArgs,
    mixture: &mut crate::cli::physics::MixtureArgs,
) -> PyResult<bool> {
    let Some(kw) = kwargs else {
        return Ok(true);
    };
    let mut flag = String::new();
    for (k, v) in kw.iter() {
        if v.is_none() {
            continue;
        }
        let x = if v.is_exact_instance_of::<PyFloat>() {
            v.extract::<f64>()?
        } else if v.is_exact_instance_of::<PyInt>() {
            match v.str()?.to_cow()?.parse::<f64>() {
                Ok(x) => x,
                Err(_) => return Ok(false),
            }
        } else {
            return Ok(false);
        };
        let Ok(key) = k.cast::<PyString>() else {
            return Ok(false);
        };
        flag.clear();
        flag.extend(
            key.to_cow()?
                .chars()
                .map(|c| if c == '_' { '-' } else { c }),
        );
        if !(physics.set_number(&flag, x) || mixture.set_number(&flag, x)) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The CLI's argument types of one subcommand, `T`, as a command of their own.
#[derive(clap::Parser)]
#[command(no_binary_name = true)]
struct Wrap<T: clap::Args> {
    #[command(flatten)]
    inner: T,
}

/// `f` on the clap command of `T` (one subcommand's arguments), built once per type and
/// kept (building it costs more than parsing a call's keywords).
fn with_command<T: clap::Args + 'static, R>(f: impl FnOnce(&mut clap::Command) -> R) -> R {
    use clap::CommandFactory;
    use std::any::TypeId;
    use std::sync::{Mutex, OnceLock};
    static COMMANDS: OnceLock<Mutex<rustc_hash::FxHashMap<TypeId, clap::Command>>> =
        OnceLock::new();
    let mut commands = COMMANDS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let command = commands.entry(TypeId::of::<T>()).or_insert_with(|| {
        let mut c = Wrap::<T>::command();
        c.build();
        c
    });
    f(command)
}

/// Whether the long flag `flag` of `command` takes a value (`--alpha 0.8`) rather than being
/// a switch (`--quiet`). Unknown flags: false (clap then reports them by name).
fn takes_value(command: &clap::Command, flag: &str) -> bool {
    command
        .get_arguments()
        .find(|a| a.get_long() == Some(flag))
        .is_some_and(|a| a.get_action().takes_values())
}

/// Whether the long flag `flag` of `command` takes comma-separated values (`--size-ratios
/// 0.5,2`, `--initial THETA,TAU_TR,TAU_ROT`), so that a Python list or tuple is its value.
/// Unknown flags: true (clap then reports them by name).
fn takes_list(command: &clap::Command, flag: &str) -> bool {
    command
        .get_arguments()
        .find(|a| a.get_long() == Some(flag))
        .is_none_or(|a| {
            a.get_value_delimiter().is_some()
                || a.get_value_names()
                    .is_some_and(|n| n.iter().any(|n| n.as_str().contains(',')))
        })
}

/// Parse `argv` into the CLI's arguments of one subcommand, `T` (its clap command kept, see
/// [`with_command`]).
pub fn parse<T: clap::Args + 'static>(
    function: &str,
    argv: Vec<String>,
    renames: &[(&str, &str)],
) -> PyResult<T> {
    use clap::FromArgMatches;
    // a refused value is named as the project's own errors name it (the flag, its range),
    // found in the subcommand's command while it is at hand
    let matches = with_command::<T, _>(|command| {
        command.try_get_matches_from_mut(argv).map_err(|e| {
            let own = crate::cli::clap_value_error(&e, command);
            crate::python::errors::from_clap(e, own, function, renames)
        })
    })?;
    Wrap::<T>::from_arg_matches(&matches)
        .map(|w| w.inner)
        .map_err(|e| crate::python::errors::from_clap(e, None, function, renames))
}

/// A JSON document as Python objects (objects -> dict, arrays -> list, null -> None, integers
/// -> int, other numbers -> float), built directly (as `pythonize` would, without its
/// serializer's round trip).
pub fn to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => (*b).into_bound_py_any(py)?,
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(to_python(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(m) => {
            let dict = PyDict::new(py);
            for (k, x) in m {
                dict.set_item(key(py, k), to_python(py, x)?)?;
            }
            dict.into_any()
        }
    })
}

/// A dict key as an interned Python string, made once per distinct key (the documents' keys
/// are the schema's few hundred names; their hashes are kept, so inserting and looking them
/// up costs less than fresh strings). At most [`MAX_KEYS`] are kept; beyond, keys are new
/// strings.
fn key<'py>(py: Python<'py>, k: &str) -> Bound<'py, PyString> {
    use std::sync::{Mutex, OnceLock};
    static KEYS: OnceLock<Mutex<rustc_hash::FxHashMap<String, Py<PyString>>>> = OnceLock::new();
    let mut keys = KEYS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(s) = keys.get(k) {
        return s.bind(py).clone();
    }
    let s = PyString::intern(py, k);
    if keys.len() < MAX_KEYS {
        keys.insert(k.to_owned(), s.clone().unbind());
    }
    s
}

/// Keys kept by [`key`].
const MAX_KEYS: usize = 4096;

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
