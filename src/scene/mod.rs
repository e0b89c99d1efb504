//! Scene files: the physical parameters and method settings of a run, as TOML.
//!
//! ```toml
//! [physics]          # the impurity problem (see `PhysicsSection`); shorthands alpha, beta, kappa
//! alpha = 0.9
//! beta = -0.5
//! size_ratio = 1.25
//! mass_ratio = 1.953125
//! concentration = 0.3  # binary mixture at x1 (absent: tracer); alpha11, beta11 default to the 12 values
//! alpha11 = 0.8
//! [theory]           # the theory of `hcs`, `sweep`, `mimic` (absent: maxwellian)
//! name = "sonine"
//! sonine_level = "quadratic"
//! [dsmc]             # `DsmcSettings`
//! hosts = 10000
//! [md]               # `MdSettings`
//! packing = 0.02
//! ```
//!
//! Every section and key is optional (missing ones keep the default scene). Unknown keys,
//! wrong types and out-of-range values are errors naming the key (`physics.alpha12`,
//! `dsmc.hosts`) or the line, and the allowed range. CLI flags override the file
//! ([`crate::cli::PhysicsArgs::scene`]). `-` as path reads the scene from standard input (used
//! by the one-line `reproduce` command of every result's provenance).

mod diagnose;
mod physics;

pub use diagnose::{describe as describe_toml_error, line_of};
pub use physics::{check_key, check_key_in, PhysicsSection, SceneMixture};

use crate::dsmc::DsmcSettings;
use crate::md::MdSettings;
use crate::model::{ImpurityProblem, MixtureProblem};
use crate::theory::sonine::{LevelName, Theory};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

/// A fully resolved scene: physics plus method settings.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Scene {
    /// The impurity problem (species 1 and 2, pairs 12 and 22).
    pub problem: ImpurityProblem,
    /// The binary mixture (`physics.concentration`, `alpha11`, `beta11`); `None`: tracer limit.
    pub mixture: Option<SceneMixture>,
    /// The theory (`[theory]`), for the theory commands.
    pub theory: Theory,
    /// DSMC settings.
    pub dsmc: DsmcSettings,
    /// MD settings.
    pub md: MdSettings,
}

/// `[theory]`: which theory gives the numbers of `hcs`, `sweep`, `mimic` and batch theory
/// points (derivations/sonine.md §10). Absent: the Maxwellian theory.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TheorySection {
    /// `maxwellian` (default) or `sonine`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// With `name = "sonine"`: `linear` or `quadratic` (default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sonine_level: Option<LevelName>,
}

impl TheorySection {
    /// The section of a theory (empty for the Maxwellian default, so tracer scenes print as before).
    pub fn of(t: Theory) -> Self {
        match t {
            Theory::Maxwellian => Self::default(),
            Theory::Sonine(l) => TheorySection {
                name: Some("sonine".into()),
                sonine_level: Some(l),
            },
        }
    }

    /// The theory this section names; errors name `theory.name` / `theory.sonine_level`.
    pub fn theory(&self) -> Result<Theory> {
        match (self.name.as_deref(), self.sonine_level) {
            (None | Some("maxwellian"), None) => Ok(Theory::Maxwellian),
            (Some("sonine"), l) => Ok(Theory::Sonine(l.unwrap_or_default())),
            (None | Some("maxwellian"), Some(_)) => Err(Error::given(
                "theory.sonine_level",
                "only with theory.name = \"sonine\"",
            )),
            (Some(other), _) => Err(Error::invalid("theory.name", other, "maxwellian or sonine")),
        }
    }

    /// True when the section is empty (not printed).
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// The file layout: four optional sections, nothing else.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneFile {
    /// `[physics]`.
    pub physics: PhysicsSection,
    /// `[theory]`.
    #[serde(skip_serializing_if = "TheorySection::is_empty")]
    pub theory: TheorySection,
    /// `[dsmc]`.
    pub dsmc: DsmcSettings,
    /// `[md]`.
    pub md: MdSettings,
}

/// Prefix a settings error's parameter name with its section: `hosts` / `--hosts` -> `dsmc.hosts`.
pub fn in_section(e: Error, section: &str) -> Error {
    match e {
        Error::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let bare = name.trim_start_matches("--").replace('-', "_");
            let name = if bare.starts_with(&format!("{section}.")) {
                bare
            } else {
                format!("{section}.{bare}")
            };
            Error::InvalidParameter {
                name,
                value,
                allowed,
            }
        }
        // A message that names flags (`--impurity-mode`) names the scene keys instead
        // (`md.impurity_mode`): a scene file has no flags.
        Error::InvalidInput(msg) => Error::InvalidInput(flags_as_keys(&msg, section)),
        other => other,
    }
}

/// Rewrite every `--flag-name` in `msg` as `section.flag_name`.
fn flags_as_keys(msg: &str, section: &str) -> String {
    let mut out = String::with_capacity(msg.len() + 16);
    let mut rest = msg;
    while let Some(i) = rest.find("--") {
        out.push_str(&rest[..i]);
        let tail = &rest[i + 2..];
        let n = tail
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .unwrap_or(tail.len());
        if n == 0 {
            out.push_str("--");
        } else {
            out.push_str(section);
            out.push('.');
            out.push_str(&tail[..n].replace('-', "_"));
        }
        rest = &tail[n..];
    }
    out.push_str(rest);
    out
}

impl Scene {
    /// Resolve a parsed file over the default scene, validating every value.
    pub fn from_file(file: SceneFile) -> Result<Scene> {
        let problem = file
            .physics
            .resolve_over(&ImpurityProblem::paper_scene(), "physics.")?;
        let mixture = file.physics.mixture_over(None, "physics.")?;
        let theory = file.theory.theory()?;
        file.dsmc.validate().map_err(|e| in_section(e, "dsmc"))?;
        file.md.validate().map_err(|e| in_section(e, "md"))?;
        Ok(Scene {
            problem,
            mixture,
            theory,
            dsmc: file.dsmc,
            md: file.md,
        })
    }

    /// The binary mixture of this scene (`None`: tracer limit).
    pub fn mixture_problem(&self) -> Option<MixtureProblem> {
        // the keys were validated when read, and the problem's 12 pair is valid
        self.mixture.and_then(|m| m.problem(&self.problem).ok())
    }

    /// Parse scene text; `origin` (a path, `<stdin>`) prefixes error messages. Counts may be
    /// written as integral floats (`hosts = 1e4`), and `md.sample_interval` is an alias of
    /// `md.sample_every` (the name `dsmc` uses); see [`normalise_settings`].
    pub fn parse(text: &str, origin: &str) -> Result<Scene> {
        let describe = |e: &toml::de::Error| {
            Error::InvalidInput(diagnose::describe(
                origin,
                text,
                e.span(),
                &whole_number_message(e.message()),
            ))
        };
        let file: SceneFile = match toml::from_str(text) {
            Ok(f) => f,
            Err(e) => {
                // retry with counts as integers and aliases resolved; if that changed nothing,
                // report the first error (it has the line)
                let mut table = match text.parse::<toml::Table>() {
                    Ok(t) => t,
                    Err(_) => return Err(describe(&e)),
                };
                both_names_given(&table, text, origin)?;
                let aliased = normalise_scene_table(&mut table);
                let Some(aliased) = aliased else {
                    return Err(describe(&e));
                };
                // parse the normalised text; its error is reported with the key as the user
                // wrote it (an alias stays the alias) and its line in the user's text
                let normal = toml::to_string(&table).unwrap_or_default();
                toml::from_str::<SceneFile>(&normal).map_err(|e2| {
                    let at = e2.span().map(|s| diagnose::line_of(&normal, s.start));
                    let section = at.and_then(|l| diagnose::section_at(&normal, l));
                    let key = at.and_then(|l| diagnose::key_at(&normal, l)).map(|k| {
                        section
                            .as_deref()
                            .and_then(|sec| aliased.get(&(sec.to_string(), k.clone())))
                            .cloned()
                            .unwrap_or(k)
                    });
                    let line = key
                        .as_deref()
                        .and_then(|k| diagnose::line_of_key(text, section.as_deref(), k));
                    let mut msg = format!("{origin}: ");
                    if let Some(l) = line {
                        msg.push_str(&format!("line {l}: "));
                    }
                    match (&section, &key) {
                        (Some(sec), Some(k)) => msg.push_str(&format!("`{sec}.{k}`: ")),
                        (None, Some(k)) => msg.push_str(&format!("`{k}`: ")),
                        _ => {}
                    }
                    msg.push_str(&whole_number_message(e2.message()));
                    Error::InvalidInput(msg)
                })?
            }
        };
        Scene::from_file(file).map_err(|e| match e {
            e @ Error::InvalidParameter { .. } => Error::InvalidInput(format!("{origin}: {e}")),
            other => other,
        })
    }

    /// The file form: every physics key spelled out (no shorthands), every setting.
    pub fn to_file(&self) -> SceneFile {
        SceneFile {
            physics: PhysicsSection::from_physics(&self.problem, self.mixture_problem().as_ref()),
            theory: TheorySection::of(self.theory),
            dsmc: self.dsmc.clone(),
            md: self.md.clone(),
        }
    }

    /// The scene as TOML; [`Scene::parse`] of this text gives back `self` exactly.
    pub fn to_toml(&self) -> String {
        // Serialising plain numbers, bools and strings into TOML cannot fail.
        toml::to_string(&self.to_file())
            .unwrap_or_else(|e| format!("# scene not representable as TOML: {e}\n"))
    }
}

/// Normalise the `[dsmc]` and `[md]` sections of a parsed scene file: `None` if nothing
/// changed, else the aliases that were renamed, as `(section, stored key) -> alias written`.
fn normalise_scene_table(t: &mut toml::Table) -> Option<BTreeMap<(String, String), String>> {
    let mut changed = false;
    let mut aliased = BTreeMap::new();
    for (section, defaults) in [
        ("dsmc", toml::Value::try_from(DsmcSettings::default())),
        ("md", toml::Value::try_from(MdSettings::default())),
    ] {
        let (Some(toml::Value::Table(d)), Ok(toml::Value::Table(defaults))) =
            (t.get_mut(section), defaults)
        else {
            continue;
        };
        for (alias, key) in applicable_aliases(&defaults, d) {
            aliased.insert((section.to_string(), key.to_string()), alias.to_string());
        }
        changed |= normalise_settings_table(&defaults, d);
    }
    changed.then_some(aliased)
}

/// Settings keys that are aliases: (alias, key). `md.sample_interval` is the name both
/// simulators' flags use (`--sample-interval`); the stored key is `sample_every`. An alias
/// applies only to a settings type that has `key` and not `alias` (`[dsmc]` stores
/// `sample_interval` itself, so there it is no alias).
const ALIASES: [(&str, &str); 1] = [("sample_interval", "sample_every")];

/// A settings section that gives a key under both its names (`md.sample_interval` and
/// `md.sample_every`): an error naming both, instead of the deserialiser's "unknown field"
/// for the alias.
fn both_names_given(t: &toml::Table, text: &str, origin: &str) -> Result<()> {
    for (section, defaults) in [
        ("dsmc", toml::Value::try_from(DsmcSettings::default())),
        ("md", toml::Value::try_from(MdSettings::default())),
    ] {
        let (Some(toml::Value::Table(d)), Ok(toml::Value::Table(defaults))) =
            (t.get(section), defaults)
        else {
            continue;
        };
        for (alias, key) in ALIASES {
            let applies = defaults.contains_key(key) && !defaults.contains_key(alias);
            if applies && d.contains_key(alias) && d.contains_key(key) {
                let line = diagnose::line_of_key(text, Some(section), alias)
                    .map_or(String::new(), |l| format!("line {l}: "));
                return Err(Error::InvalidInput(format!(
                    "{origin}: {line}`{section}.{alias}`: the same setting as `{section}.{key}`, which is given too: give one of them"
                )));
            }
        }
    }
    Ok(())
}

/// The aliases that `table` uses and the settings type with `defaults` resolves.
fn applicable_aliases(
    defaults: &toml::Table,
    table: &toml::Table,
) -> Vec<(&'static str, &'static str)> {
    ALIASES
        .into_iter()
        .filter(|(alias, key)| {
            defaults.contains_key(*key)
                && !defaults.contains_key(*alias)
                && table.contains_key(*alias)
                && !table.contains_key(*key)
        })
        .collect()
}

/// Normalise a settings table (a scene's or a plan's `[dsmc]`/`[md]` overrides) against the
/// settings type's `defaults`: an integral float (`1e4`, `2000.0`) where the default is an
/// integer becomes that integer, and aliased keys get their stored name (unless both are
/// given, which the deserialiser then reports). True if anything changed.
pub fn normalise_settings<T: Serialize>(defaults: &T, table: &mut toml::Table) -> bool {
    let Ok(toml::Value::Table(d)) = toml::Value::try_from(defaults) else {
        return false;
    };
    normalise_settings_table(&d, table)
}

fn normalise_settings_table(d: &toml::Table, table: &mut toml::Table) -> bool {
    let mut changed = false;
    for (alias, key) in applicable_aliases(d, table) {
        if let Some(v) = table.remove(alias) {
            table.insert(key.to_string(), v);
            changed = true;
        }
    }
    for (k, v) in table.iter_mut() {
        if let (Some(toml::Value::Integer(_)), toml::Value::Float(x)) = (d.get(k), &*v) {
            // below 2^63 every integral float converts exactly
            if x.fract() == 0.0 && x.abs() < 9.2e18 {
                *v = toml::Value::Integer(*x as i64);
                changed = true;
            }
        }
    }
    changed
}

/// A TOML type error about an integer made plain: "expected usize" -> "expected a whole number".
pub fn whole_number_message(message: &str) -> String {
    let mut m = message.trim().to_string();
    for t in ["usize", "u64", "u32", "i64"] {
        m = m.replace(
            &format!("expected {t}"),
            "expected a whole number >= 0 (e.g. 1000 or 1e3)",
        );
    }
    m
}

/// Load a scene file (`-` reads standard input), or the built-in default scene when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Scene> {
    let Some(p) = path else {
        return Ok(Scene::default());
    };
    let (text, origin) = if p.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s).map_err(|e| {
            Error::InvalidInput(format!("--scene -: cannot read standard input: {e}"))
        })?;
        (s, "<stdin>".to_string())
    } else {
        let origin = p.display().to_string();
        let bytes =
            std::fs::read(p).map_err(|e| Error::InvalidInput(format!("--scene {origin}: {e}")))?;
        let s = String::from_utf8(bytes).map_err(|e| {
            Error::InvalidInput(format!(
                "{origin}: not UTF-8 text (byte {}): scene files are TOML",
                e.utf8_error().valid_up_to()
            ))
        })?;
        (s, origin)
    };
    Scene::parse(&text, &origin)
}

/// Header written above `roughgas scene --print` output.
pub const PRINT_HEADER: &str = "# roughgas scene (TOML). Every key is optional; flags override the file.\n\
# [physics]: alpha22, beta22, alpha12, beta12 (alpha in [0, 1], beta in [-1, 1]: -1 smooth, +1 rough),\n\
# kappa1, kappa2 in (0, 2/3], mass_ratio = m1/m2 > 0, size_ratio = sigma1/sigma2 > 0;\n\
# shorthands alpha, beta, kappa set both pairs / both species. Species 1 = impurity, 2 = host.\n\
# dimension = 2 for hard disks (kappa in (0, 1], default 1/2) or 3 for spheres (the default).\n";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_round_trips_through_toml() {
        let s = Scene::default();
        let text = s.to_toml();
        assert_eq!(Scene::parse(&text, "t").unwrap(), s);
        let with_header = format!("{PRINT_HEADER}{text}");
        assert_eq!(Scene::parse(&with_header, "t").unwrap(), s);
    }

    #[test]
    fn a_rule_between_keys_names_the_keys_not_the_flags() {
        let e = Scene::parse("[md]\nno_impurity_collisions = true\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("md.no_impurity_collisions"), "{e}");
        assert!(e.contains("md.impurity_mode mixture"), "{e}");
        assert!(!e.contains("--"), "{e}");
        assert_eq!(flags_as_keys("a -- b --x-y.", "md"), "a -- b md.x_y.");
    }

    #[test]
    fn empty_file_is_the_default_scene() {
        assert_eq!(Scene::parse("", "t").unwrap(), Scene::default());
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_key_and_line() {
        let e = Scene::parse("[physics]\nalpha = 0.9\nalfa = 0.8\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("physics.alfa"), "{e}");
        let e = Scene::parse("[dsmc]\nhosts = \"many\"\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("dsmc.hosts"), "{e}");
        let e = Scene::parse("[dmsc]\nhosts = 3\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("dmsc"), "{e}");
        let e = Scene::parse("[physics]\nalpha12 = 1.5\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("physics.alpha12") && e.contains("[0, 1]") && e.contains("s.toml"),
            "{e}"
        );
    }

    #[test]
    fn integers_are_accepted_for_real_keys_and_nan_is_rejected() {
        let s = Scene::parse("[physics]\nalpha = 1\nbeta = 1\n", "t").unwrap();
        assert_eq!(s.problem.pair12.alpha, 1.0);
        assert_eq!(s.problem.pair22.beta, 1.0);
        let e = Scene::parse("[physics]\nmass_ratio = nan\n", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("physics.mass_ratio"), "{e}");
        let e = Scene::parse("[physics]\nsize_ratio = inf\n", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("physics.size_ratio"), "{e}");
    }
}
