//! Provenance carried by every JSON and CSV result: crate version, command, fully resolved
//! problem and method settings, seed, the resolved scene as TOML text, and a one-line shell
//! command that reproduces the result:
//!
//! ```text
//! printf '[physics]\nalpha22 = 0.9\n...' | roughgas dsmc --scene - --json
//! ```
//!
//! The scene text is exactly what `roughgas scene --print` would write for the resolved scene:
//! `[physics]` with all eight parameters spelled out, plus the method's section (`[dsmc]`,
//! `[md]`) when the command has one. Every CSV result (sweep, dsmc/md series, figure data)
//! carries the same record as its first line, `# provenance: {json}` ([`CSV_PREFIX`],
//! [`csv_comment`]). Figures are not computed from a scene: their reproduce line is the
//! `roughgas figure NAME [--quick]` command itself, and that of an example program's data
//! `cargo run --release --example NAME --`.

use crate::model::{ImpurityProblem, MixtureProblem};
use crate::scene::{PhysicsSection, TheorySection};
use crate::theory::sonine::Theory;
use serde::Serialize;
use serde_json::{json, Value};

/// Provenance record for a result of `command` (e.g. `"dsmc"`).
pub fn provenance(
    command: &str,
    problem: &ImpurityProblem,
    settings: &impl Serialize,
    seed: Option<u64>,
) -> Value {
    let extra: &[&str] = if matches!(command, "hcs" | "dsmc" | "md") {
        &["--json"]
    } else {
        &[]
    };
    provenance_with_args(command, problem, settings, seed, extra)
}

/// As [`provenance`], with extra CLI arguments appended to the reproduce command (for settings
/// that are not part of a scene, e.g. the range of a sweep: `&["--vary", "alpha", ...]`).
pub fn provenance_with_args(
    command: &str,
    problem: &ImpurityProblem,
    settings: &impl Serialize,
    seed: Option<u64>,
    extra_args: &[&str],
) -> Value {
    provenance_full(
        command,
        problem,
        None,
        Theory::Maxwellian,
        settings,
        seed,
        extra_args,
    )
}

/// The provenance of a result of the binary mixture `m` (its scene has `physics.concentration`,
/// `physics.alpha11`, `physics.beta11`): as [`provenance`], for every command.
pub fn provenance_mixture(
    command: &str,
    m: &MixtureProblem,
    settings: &impl Serialize,
    seed: Option<u64>,
) -> Value {
    let extra: &[&str] = if matches!(command, "hcs" | "dsmc" | "md" | "mimic") {
        &["--json"]
    } else {
        &[]
    };
    provenance_full(
        command,
        &m.base,
        Some(m),
        Theory::Maxwellian,
        settings,
        seed,
        extra,
    )
}

/// The general provenance record: the scene has `[physics]` (with the mixture keys when
/// `mixture` is given; `mixture.base` must be `problem`), `[theory]` when `theory` is not the
/// Maxwellian default, and the method's section; `extra_args` follow `--scene -`.
pub fn provenance_full(
    command: &str,
    problem: &ImpurityProblem,
    mixture: Option<&MixtureProblem>,
    theory: Theory,
    settings: &impl Serialize,
    seed: Option<u64>,
    extra_args: &[&str],
) -> Value {
    let scene = scene_toml_full(command, problem, mixture, theory, settings);
    let mut reproduce = if command.starts_with("figure") {
        format!("roughgas {command}")
    } else if let Some(example) = command.strip_prefix("example ") {
        format!("cargo run --release --example {example} --")
    } else {
        format!(
            "printf {} | roughgas {command} --scene -",
            shell_printf_format(&scene)
        )
    };
    for a in extra_args {
        reproduce.push(' ');
        reproduce.push_str(&shell_quote(a));
    }
    json!({
        "crate": "roughgas",
        "version": env!("CARGO_PKG_VERSION"),
        "command": command,
        "problem": problem,
        "settings": serde_json::to_value(settings).unwrap_or(Value::Null),
        "seed": seed,
        "scene": scene,
        "reproduce": reproduce,
    })
}

/// The resolved scene of a result as TOML: `[physics]` plus `[command]` when `command` is a
/// method with a scene section (`dsmc`, `md`) and `settings` is a table.
pub fn scene_toml(command: &str, problem: &ImpurityProblem, settings: &impl Serialize) -> String {
    scene_toml_full(command, problem, None, Theory::Maxwellian, settings)
}

/// As [`scene_toml`], with the mixture keys and the `[theory]` section (see [`provenance_full`]).
pub fn scene_toml_full(
    command: &str,
    problem: &ImpurityProblem,
    mixture: Option<&MixtureProblem>,
    theory: Theory,
    settings: &impl Serialize,
) -> String {
    use std::collections::BTreeMap;
    // One single-entry map per section keeps each struct's field order (as `scene --print`).
    let physics = BTreeMap::from([("physics", PhysicsSection::from_physics(problem, mixture))]);
    let mut text = toml::to_string(&physics).unwrap_or_default();
    let th = TheorySection::of(theory);
    if !th.is_empty() {
        text.push('\n');
        text.push_str(&toml::to_string(&BTreeMap::from([("theory", th)])).unwrap_or_default());
    }
    if matches!(command, "dsmc" | "md") {
        match toml::to_string(&BTreeMap::from([(command, settings)])) {
            Ok(t) if t.trim_start().starts_with(&format!("[{command}]")) => {
                text.push('\n');
                text.push_str(&t);
            }
            _ => text.push_str(&format!(
                "# settings of `{command}` are not representable as a TOML table\n"
            )),
        }
    }
    text
}

/// `text` as a single-quoted `printf` format that prints `text` exactly.
fn shell_printf_format(text: &str) -> String {
    let fmt = text
        .replace('\\', "\\\\")
        .replace('%', "%%")
        .replace('\n', "\\n");
    shell_quote(&fmt)
}

/// Single-quote `s` for a POSIX shell.
fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+".contains(c))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The one prefix of the provenance line of every CSV the tool writes.
pub const CSV_PREFIX: &str = "# provenance: ";

/// The provenance record as a CSV comment line (`# provenance: {...}`), to put above the
/// header row; read with e.g. `pandas.read_csv(f, comment="#")`.
pub fn csv_comment(provenance: &Value) -> String {
    format!("{CSV_PREFIX}{provenance}\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsmc::DsmcSettings;
    use crate::scene::Scene;

    #[test]
    fn scene_text_parses_back_to_the_same_problem_and_settings() {
        let p = ImpurityProblem::new(0.7, -0.5, 0.8, 0.3, 0.4, 0.5, 1.953125, 1.25).unwrap();
        let s = DsmcSettings {
            seed: 77,
            ..Default::default()
        };
        let v = provenance("dsmc", &p, &s, Some(77));
        let scene = Scene::parse(v["scene"].as_str().unwrap(), "prov").unwrap();
        assert_eq!(scene.problem, p);
        assert_eq!(scene.dsmc, s);
        assert!(v["reproduce"]
            .as_str()
            .unwrap()
            .ends_with("| roughgas dsmc --scene - --json"));
    }

    #[test]
    fn shell_quoting_escapes_quotes_and_percent() {
        assert_eq!(shell_quote("a'b"), "'a'\\''b'");
        assert_eq!(shell_printf_format("x = \"5%\"\n"), "'x = \"5%%\"\\n'");
    }
}
