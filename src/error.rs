//! Typed errors of the library. The CLI maps [`Error::is_usage`] errors to exit status 2.

use thiserror::Error;

/// Every fallible operation of `roughgas` returns this error.
#[derive(Debug, Error)]
pub enum Error {
    /// A physical or numerical parameter is outside its allowed range (or not finite).
    #[error("{}", invalid_text(.name, .value, .allowed))]
    InvalidParameter {
        /// Name of the parameter as the user sees it (flag or scene key, e.g. `alpha12`).
        name: String,
        /// The offending value, as text; [`GIVEN`] for a flag or key that is refused whatever
        /// its value (it is not allowed in this combination).
        value: String,
        /// The allowed range, e.g. `[0, 1]`.
        allowed: String,
    },
    /// Input that is malformed as a whole (a scene file with an unknown key, a bad plan, ...).
    #[error("{0}")]
    InvalidInput(String),
    /// A simulation could not proceed (e.g. inelastic collapse); the message says why.
    #[error("simulation stopped: {0}")]
    Simulation(String),
    /// Numerical failure of an algorithm that should not fail (reported, never a NaN).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// File-system error, with the path.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// JSON (de)serialisation error.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Stopped by Ctrl-C/SIGTERM before a result could be written whole (a figure drawn from
    /// interrupted runs is not written, so an existing file is not replaced by one); the
    /// message says what was and was not written. The CLI exits with status 3.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

/// The value of an [`Error::InvalidParameter`] whose parameter is refused whatever its value
/// (`--alpha11` without `--concentration`): it reads "invalid use of `--alpha11`: only
/// together with --concentration (...)", not "invalid value given for ...: allowed only ...".
pub const GIVEN: &str = "given";

fn invalid_text(name: &str, value: &str, allowed: &str) -> String {
    if value == GIVEN {
        format!("invalid use of `{name}`: {allowed}")
    } else {
        format!("invalid value {value} for `{name}`: allowed {allowed}")
    }
}

impl Error {
    /// An [`Error::InvalidParameter`] for a parameter that is not allowed in this combination
    /// whatever its value; `why` says when it is (`only together with --concentration`).
    pub fn given(name: impl Into<String>, why: impl Into<String>) -> Self {
        Error::invalid(name, GIVEN, why)
    }

    /// Build an [`Error::InvalidParameter`].
    pub fn invalid(
        name: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        // a number whose plain form is long (Rust prints 1e300 with 301 digits, 1e-320 with
        // 320 zeros) is written in scientific form, the same value
        let value = value.to_string();
        let value = match value.parse::<f64>() {
            Ok(x) if value.len() > 24 => format!("{x:e}"),
            _ => value,
        };
        Error::InvalidParameter {
            name: name.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// Wrap an I/O error with the path it concerns.
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }

    /// True for errors caused by the user's input (CLI exit status 2).
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            Error::InvalidParameter { .. } | Error::InvalidInput(_)
        )
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Check that `value` is finite and lies in `[lo, hi]` (closed) or `(lo, hi]` when `open_lo`.
pub fn check_range(name: &str, value: f64, lo: f64, hi: f64, open_lo: bool) -> Result<f64> {
    let ok = value.is_finite() && if open_lo { value > lo } else { value >= lo } && value <= hi;
    if ok {
        Ok(value)
    } else {
        let allowed = if open_lo {
            format!("({lo}, {hi}]")
        } else {
            format!("[{lo}, {hi}]")
        };
        Err(Error::invalid(name, value, allowed))
    }
}

/// Check that a relative standard error `value` lies in the open interval (0, 1) (the target of
/// `--until-stationary`, the same range for DSMC and MD).
pub fn check_target_stderr(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 && value < 1.0 {
        Ok(value)
    } else {
        Err(Error::invalid(
            name,
            value,
            "a relative standard error in (0, 1)",
        ))
    }
}

/// Check that `value` is finite and strictly positive.
pub fn check_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, "a finite number > 0"))
    }
}

/// Memory all replicas of a simulation together may hold, 8 GiB (DSMC's and MD's bound).
pub const MAX_MEMORY_BYTES: f64 = 8.0 * 1024.0 * 1024.0 * 1024.0;

/// The allowed `--hosts` of a simulation as its refusal states it: `[min, max]`, and at most
/// `fit` (the hosts that fit in [`MAX_MEMORY_BYTES`] beside `beside`, e.g. "these --replicas
/// and --impurities"), with `memory` saying how the bytes are counted. DSMC's and MD's one text.
pub fn hosts_range(min: usize, max: usize, fit: usize, beside: &str, memory: &str) -> String {
    match fit {
        f if f >= max => format!("an integer in [{min}, {max}] ({memory})"),
        f if f >= min => format!(
            "an integer in [{min}, {f}] (at most {max}, and at most {f} beside {beside}: {memory})"
        ),
        _ => format!("an integer in [{min}, {max}], but none fits beside {beside} ({memory})"),
    }
}

/// Check that a simulation's `bytes` fit in [`MAX_MEMORY_BYTES`]; the refusal names the larger
/// of `--hosts` and `--impurities` (`--impurities 100000000` is not `--hosts 100`'s fault),
/// with `formula` saying how `bytes` were counted.
pub fn check_memory(bytes: f64, hosts: usize, impurities: usize, formula: &str) -> Result<()> {
    if bytes <= MAX_MEMORY_BYTES {
        return Ok(());
    }
    let (flag, value) = match impurities > hosts {
        true => ("impurities", impurities),
        false => ("hosts", hosts),
    };
    Err(Error::invalid(
        flag,
        value,
        format!(
            "a size that fits in {:.0} GiB: {formula} would need {:.1} GiB",
            MAX_MEMORY_BYTES / 1073741824.0,
            bytes / 1073741824.0
        ),
    ))
}
