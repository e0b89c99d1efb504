//! The Sonine theory's outcome as JSON and status words (derivations/sonine.md §10): the
//! `"sonine"` and `"cumulants"` objects of `hcs --theory sonine --json`, shared by `hcs`,
//! `sweep`, `batch` and the figures, and [`Theory`], the choice of theory a run makes.

use super::engine::{Cumulants, Level};
use super::host::SonineHostState;
use super::impurity::{SonineHcs, SonineImpurityState};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// Which theory gives the numbers of a theory point (`theory` / `sonine_level` in a batch plan,
/// `--theory` / `--sonine-level` on the command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize)]
pub enum Theory {
    /// Multi-temperature Maxwellian (production-rates.md, impurity-hcs.md).
    #[default]
    Maxwellian,
    /// Sonine expansion at this level (sonine.md §4).
    Sonine(LevelName),
}

/// [`Level`] with the names of plans and flags (`linear`, `quadratic`), ordered and hashable.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum LevelName {
    /// Level 1 (eq. 4.4).
    Linear,
    /// Level 2 (eq. 4.5), the default.
    #[default]
    Quadratic,
}

impl From<LevelName> for Level {
    fn from(l: LevelName) -> Level {
        match l {
            LevelName::Linear => Level::Linear,
            LevelName::Quadratic => Level::Quadratic,
        }
    }
}

impl LevelName {
    /// `linear` / `quadratic`.
    pub fn as_str(self) -> &'static str {
        match self {
            LevelName::Linear => "linear",
            LevelName::Quadratic => "quadratic",
        }
    }
}

impl Theory {
    /// `maxwellian` / `sonine`.
    pub fn name(self) -> &'static str {
        match self {
            Theory::Maxwellian => "maxwellian",
            Theory::Sonine(_) => "sonine",
        }
    }
    /// The flags that select this theory on `roughgas hcs` (empty for the Maxwellian default).
    pub fn cli_args(self) -> Vec<&'static str> {
        match self {
            Theory::Maxwellian => vec![],
            Theory::Sonine(l) => vec!["--theory", "sonine", "--sonine-level", l.as_str()],
        }
    }
}

fn cum_json(c: &Cumulants) -> Value {
    json!({"a20": c.a20, "a02": c.a02, "a11": c.a11, "b": c.b})
}

/// Status word of the host's Sonine outcome.
pub fn host_status(h: &SonineHostState) -> &'static str {
    match h {
        SonineHostState::Hcs(_) => "hcs",
        SonineHostState::RotationDecoupled { .. } => "rotation_decoupled",
        SonineHostState::NoConvergence(_) => "no_convergence",
    }
}

/// Status word of the impurity's Sonine outcome.
pub fn impurity_status(i: &SonineImpurityState) -> &'static str {
    match i {
        SonineImpurityState::Hcs(_) => "hcs",
        SonineImpurityState::NoMaxwellianHcs => "no_maxwellian_hcs",
        SonineImpurityState::NoHostHcs => "no_host_hcs",
        SonineImpurityState::NoConvergence(_) => "no_convergence",
    }
}

/// The `"sonine"` and `"cumulants"` objects added to `hcs --theory sonine --json`.
pub fn sonine_json(s: &SonineHcs) -> (Value, Value) {
    let host = match &s.host {
        SonineHostState::Hcs(h) => {
            json!({"status": "hcs", "theta": h.theta, "zeta": h.zeta, "trust": h.trust})
        }
        SonineHostState::RotationDecoupled { zeta, a20 } => {
            json!({"status": "rotation_decoupled", "theta": null, "zeta": zeta, "a20": a20})
        }
        SonineHostState::NoConvergence(e) => {
            json!({"status": "no_convergence", "residual": e.residual, "lambda": e.lambda})
        }
    };
    let imp = match &s.impurity {
        SonineImpurityState::Hcs(i) => {
            json!({"status": "hcs", "tau_tr": i.tau_tr, "tau_rot": i.tau_rot, "trust": i.trust})
        }
        SonineImpurityState::NoConvergence(e) => {
            json!({"status": "no_convergence", "residual": e.residual, "lambda": e.lambda})
        }
        other => json!({"status": impurity_status(other)}),
    };
    let cumulants = json!({
        "host": s.host.hcs().map(|h| cum_json(&h.cumulants)),
        "impurity": match &s.impurity { SonineImpurityState::Hcs(i) => Some(cum_json(&i.cumulants)), _ => None },
    });
    (
        json!({"level": s.level, "host": host, "impurity": imp}),
        cumulants,
    )
}
