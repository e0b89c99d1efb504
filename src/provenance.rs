//! Provenance carried by every JSON and CSV result: crate version, command, fully resolved
//! problem and method settings, seed — enough to reproduce the number with one command.

use crate::model::ImpurityProblem;
use serde::Serialize;
use serde_json::{json, Value};

/// Provenance record for a result of `command` (e.g. `"dsmc"`).
pub fn provenance(
    command: &str,
    problem: &ImpurityProblem,
    settings: &impl Serialize,
    seed: Option<u64>,
) -> Value {
    json!({
        "crate": "roughgas",
        "version": env!("CARGO_PKG_VERSION"),
        "command": command,
        "problem": problem,
        "settings": serde_json::to_value(settings).unwrap_or(Value::Null),
        "seed": seed,
    })
}
