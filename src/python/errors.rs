//! The library's errors as Python exceptions: a bad parameter or input is a `ValueError` whose
//! message is the command line's, the parameter named as the keyword argument the caller wrote
//! (`--size-ratio` -> `size_ratio`, `--from` -> `start`).

use crate::Error;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::PyErr;

/// The keyword spelling of every `--flag` in `text`: `--mass-ratio` -> `mass_ratio`; the
/// flags in `renames`, pairs (keyword, flag) such as `("start", "from")`, are renamed.
pub fn keyword_spelling(text: &str, renames: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("--") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        let len = after
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .unwrap_or(after.len());
        let flag = &after[..len];
        if flag.is_empty() || !flag.starts_with(|c: char| c.is_ascii_alphabetic()) {
            out.push_str("--");
        } else {
            match renames.iter().find(|(_, f)| *f == flag) {
                Some((k, _)) => out.push_str(k),
                None => out.push_str(&flag.replace('-', "_")),
            }
        }
        rest = &after[len..];
    }
    out.push_str(rest);
    out
}

/// The Python exception of a library error raised by a call whose keywords rename `renames`.
pub fn to_py(e: Error, renames: &[(&str, &str)]) -> PyErr {
    let e = crate::cli::as_flags(e);
    let msg = crate::python::scene::dict_origin(&keyword_spelling(&e.to_string(), renames));
    match e {
        Error::InvalidParameter { .. } | Error::InvalidInput(_) => PyValueError::new_err(msg),
        Error::Io { .. } => PyOSError::new_err(msg),
        _ => PyRuntimeError::new_err(msg),
    }
}

/// The Python exception of a keyword clap refused: an unknown keyword is a `TypeError`, a bad
/// value (a word outside the choices, a count that is not whole) a `ValueError`. `own`: the
/// message in the project's form ([`crate::cli::clap_value_error`]), when there is one.
pub fn from_clap(
    e: clap::Error,
    own: Option<String>,
    function: &str,
    renames: &[(&str, &str)],
) -> PyErr {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    // a missing keyword: its name, not clap's `stop <TO>` (the flag and its value name)
    let missing = match (e.kind(), e.get(ContextKind::InvalidArg)) {
        (ErrorKind::MissingRequiredArgument, Some(ContextValue::Strings(args))) => Some(
            args.iter()
                .map(|a| {
                    let flag = a.split_whitespace().next().unwrap_or(a);
                    format!("`{}`", keyword_spelling(flag, renames))
                })
                .collect::<Vec<_>>()
                .join(", "),
        ),
        _ => None,
    };
    if let Some(names) = missing {
        return PyTypeError::new_err(format!(
            "roughgas.{function}(): missing required keyword argument {names}"
        ));
    }
    let first = own.unwrap_or_else(|| {
        e.render()
            .to_string()
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with("Usage:") && !l.contains("--help"))
            .map(|l| l.trim().trim_start_matches("error: ").to_string())
            .collect::<Vec<_>>()
            .join(" ")
    });
    let msg = format!(
        "roughgas.{function}(): {}",
        keyword_spelling(&first, renames)
    );
    match e.kind() {
        ErrorKind::UnknownArgument => PyTypeError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

#[cfg(test)]
mod tests {
    use super::keyword_spelling;

    #[test]
    fn flags_become_keywords() {
        assert_eq!(
            keyword_spelling("invalid value 3 for `--size-ratio`: allowed > 0", &[]),
            "invalid value 3 for `size_ratio`: allowed > 0"
        );
        assert_eq!(
            keyword_spelling(
                "--from (--vary size-ratio sets size_ratio)",
                &[("start", "from")]
            ),
            "start (vary size-ratio sets size_ratio)"
        );
        assert_eq!(keyword_spelling("a -- b --1", &[]), "a -- b --1");
    }
}
