//! Batch plans (TOML): a base scene, a grid (cartesian product) and/or a list of points, each
//! computed by one or more methods.
//!
//! ```toml
//! scene = "fig2a.toml"            # optional base scene file, relative to the plan's folder
//! methods = ["theory", "dsmc"]    # methods run at every grid point (default ["theory"])
//! theory = "sonine"               # theory of the `theory` points: maxwellian (default) or sonine
//! sonine_level = "quadratic"      # with theory = "sonine": linear or quadratic (default)
//! # theory = "galerkin" (3D tracer; derivations/galerkin.md §6.3) with, optionally,
//! # galerkin_orientation = 1 (the default, galerkin.md §17; 0: the isotropic level),
//! # galerkin_spin_nodes = 20, galerkin_laguerre = 5 (defaults at E = 1; 12, 3 at E = 0),
//! # galerkin_decades = 3.0
//! mass_law = "equal-density"      # optional: mass_ratio = size_ratio^3 unless a point sets it
//! output = "fig2.jsonl"           # optional; --out wins; default PLAN.jsonl
//!
//! [base.physics]                  # overrides of the base scene (scene-file layout)
//! beta = -0.5
//! [base.dsmc]
//! hosts = 2000
//!
//! [grid]                          # every combination; first key varies slowest
//! size_ratio = [1.0, 1.25, 1.5]
//! alpha = [0.9, 0.7]
//! [grid.dsmc]
//! seed = [1, 2]
//!
//! [[point]]                       # explicit points (in addition to the grid)
//! methods = ["md"]
//! physics = { alpha = 0.8 }
//! md = { hosts = 1000 }
//! ```
//! Every point is resolved and validated before anything runs: a bad value anywhere is an
//! error naming the plan key (`grid.alpha`, `point[2].physics.kappa1`) and nothing is written.

use super::point::{Method, Point};
use crate::dsmc::DsmcSettings;
use crate::md::MdSettings;
use crate::scene::{PhysicsSection, Scene};
use crate::theory::sonine::{LevelName, Theory};
use crate::{Error, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

/// Largest plan (points after the grid product): beyond this, resolving alone takes minutes.
pub const MAX_POINTS: usize = 1_000_000;

/// How the impurity mass follows its size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MassLaw {
    /// Same material density as the host: mass_ratio = size_ratio^3.
    EqualDensity,
}

/// The plan key `theory`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TheoryName {
    /// Multi-temperature Maxwellian (the default).
    Maxwellian,
    /// Sonine (cumulant) theory (derivations/sonine.md).
    Sonine,
    /// Galerkin theory with its certificate (derivations/galerkin.md; 3D tracer only).
    Galerkin,
}

#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Overrides {
    physics: PhysicsSection,
    dsmc: toml::Table,
    md: toml::Table,
}

#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct GridSpec {
    alpha: Option<Vec<f64>>,
    beta: Option<Vec<f64>>,
    kappa: Option<Vec<f64>>,
    alpha22: Option<Vec<f64>>,
    beta22: Option<Vec<f64>>,
    alpha12: Option<Vec<f64>>,
    beta12: Option<Vec<f64>>,
    kappa1: Option<Vec<f64>>,
    kappa2: Option<Vec<f64>>,
    mass_ratio: Option<Vec<f64>>,
    size_ratio: Option<Vec<f64>>,
    dsmc: BTreeMap<String, Vec<toml::Value>>,
    md: BTreeMap<String, Vec<toml::Value>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct PointSpec {
    method: Option<Method>,
    methods: Option<Vec<Method>>,
    physics: PhysicsSection,
    dsmc: toml::Table,
    md: toml::Table,
}

#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct PlanFile {
    scene: Option<PathBuf>,
    methods: Option<Vec<Method>>,
    theory: Option<TheoryName>,
    sonine_level: Option<LevelName>,
    galerkin_spin_nodes: Option<usize>,
    galerkin_laguerre: Option<usize>,
    galerkin_decades: Option<f64>,
    galerkin_orientation: Option<usize>,
    mass_law: Option<MassLaw>,
    output: Option<PathBuf>,
    base: Overrides,
    grid: Option<GridSpec>,
    point: Vec<PointSpec>,
}

/// A parsed, fully resolved and validated plan.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Every point, in plan order, duplicates (same key) removed.
    pub points: Vec<Point>,
    /// `output` from the plan, relative to the plan's folder.
    pub output: Option<PathBuf>,
    /// The theory of its `theory` points (`theory`, `sonine_level`, or the command line's).
    pub theory: Theory,
}

/// Choices made on the command line, overriding the plan's keys: the theory, and the dimension
/// of every point (`--dimension`, applied over the base scene before `[base.physics]`, so a
/// plan's own `physics.dimension` still wins where it sets one).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TheoryOverride {
    /// `--theory`.
    pub theory: Option<TheoryName>,
    /// `--sonine-level`.
    pub level: Option<LevelName>,
    /// `--dimension`.
    pub dimension: Option<u32>,
    /// `--galerkin-spin-nodes`, `--galerkin-laguerre`, `--galerkin-decades`,
    /// `--galerkin-orientation`.
    pub galerkin: (Option<usize>, Option<usize>, Option<f64>, Option<usize>),
}

/// The theory of a plan: the command line's choice over the plan's keys. A level without the
/// Sonine theory is an error naming the key (or flag) that gave it.
fn resolve_theory(file: &PlanFile, cli: TheoryOverride, origin: &str) -> Result<Theory> {
    let name = cli.theory.or(file.theory).unwrap_or(TheoryName::Maxwellian);
    let level = cli.level.or(file.sonine_level);
    match (name, level) {
        (TheoryName::Sonine, l) => Ok(Theory::Sonine(l.unwrap_or_default())),
        (TheoryName::Maxwellian | TheoryName::Galerkin, None) => Ok(Theory::Maxwellian),
        (TheoryName::Maxwellian | TheoryName::Galerkin, Some(_)) => {
            let why =
                "only with the Sonine theory (plan key `theory = \"sonine\"` or --theory sonine)";
            if cli.level.is_some() {
                Err(Error::given("--sonine-level", why))
            } else {
                Err(in_file(origin, Error::given("sonine_level", why)))
            }
        }
    }
}

impl Plan {
    /// `plan-<hash>` of the ordered point keys: identical for the same work in the same order,
    /// whatever the plan file's formatting; written into every output line (`"plan"`), so that
    /// lines of another plan in the same output are detected.
    pub fn hash(&self) -> String {
        let mut text = String::new();
        for p in &self.points {
            text.push_str(&p.key);
            text.push('\n');
        }
        format!("plan-{:016x}", super::point::fnv1a64(text.as_bytes()))
    }
}

/// One dimension of the grid: a key and its values.
struct Axis {
    /// `alpha`, `dsmc.seed`, ...
    name: String,
    values: Vec<toml::Value>,
}

impl GridSpec {
    fn axes(self) -> Result<Vec<Axis>> {
        let phys = [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("kappa", self.kappa),
            ("alpha22", self.alpha22),
            ("beta22", self.beta22),
            ("alpha12", self.alpha12),
            ("beta12", self.beta12),
            ("kappa1", self.kappa1),
            ("kappa2", self.kappa2),
            ("mass_ratio", self.mass_ratio),
            ("size_ratio", self.size_ratio),
        ];
        let mut axes = Vec::new();
        for (k, v) in phys {
            let Some(v) = v else { continue };
            // an empty axis makes an empty product: an error, not one point
            if v.is_empty() {
                return Err(Error::invalid(
                    format!("grid.{k}"),
                    "[]",
                    "a non-empty list of values",
                ));
            }
            axes.push(Axis {
                name: k.into(),
                values: v.into_iter().map(toml::Value::Float).collect(),
            });
        }
        for (section, table) in [("dsmc", self.dsmc), ("md", self.md)] {
            for (k, v) in table {
                let name = format!("{section}.{k}");
                if v.is_empty() {
                    return Err(Error::invalid(
                        format!("grid.{name}"),
                        "[]",
                        "a non-empty list of values",
                    ));
                }
                axes.push(Axis { name, values: v });
            }
        }
        Ok(axes)
    }
}

/// Apply `over` on top of `base` settings (partial table), then validate.
fn overlay<T: Serialize + DeserializeOwned + Clone>(
    base: &T,
    over: &toml::Table,
    what: &str,
) -> Result<T> {
    if over.is_empty() {
        return Ok(base.clone());
    }
    let mut t = match toml::Value::try_from(base) {
        Ok(toml::Value::Table(t)) => t,
        _ => toml::Table::new(),
    };
    let mut over = over.clone();
    crate::scene::normalise_settings(base, &mut over);
    let over = &over;
    for (k, v) in over {
        t.insert(k.clone(), v.clone());
    }
    toml::Value::Table(t.clone()).try_into::<T>().map_err(|e| {
        // Name the offending key: the first one that fails on its own.
        let culprit = over.iter().find(|(k, v)| {
            let mut one = t.clone();
            one.insert((*k).clone(), (*v).clone());
            for (other, _) in over.iter().filter(|(o, _)| o != k) {
                one.remove(other);
            }
            toml::Value::Table(one).try_into::<T>().is_err()
        });
        match culprit {
            Some((k, _)) => Error::InvalidInput(format!(
                "{what}.{k}: {}",
                crate::scene::whole_number_message(e.message())
            )),
            None => Error::InvalidInput(format!(
                "{what}: {}",
                crate::scene::whole_number_message(e.message())
            )),
        }
    })
}

/// Name settings errors with their plan key (`grid.dsmc.hosts`).
fn named(e: Error, prefix: &str) -> Error {
    match e {
        Error::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let bare = name.trim_start_matches("--").replace('-', "_");
            Error::InvalidParameter {
                name: format!("{prefix}{bare}"),
                value,
                allowed,
            }
        }
        other => other,
    }
}

/// Apply one layer of overrides to a scene. `prefix` names the layer in errors (`grid.`,
/// `point[2].`); `physics_prefix` its physics keys (`grid.`, `point[2].physics.`).
fn apply(scene: &Scene, o: &Overrides, prefix: &str, physics_prefix: &str) -> Result<Scene> {
    let problem = o.physics.resolve_over(&scene.problem, physics_prefix)?;
    let dsmc: DsmcSettings = overlay(&scene.dsmc, &o.dsmc, &format!("{prefix}dsmc"))?;
    dsmc.validate()
        .map_err(|e| named(e, &format!("{prefix}dsmc.")))?;
    let md: MdSettings = overlay(&scene.md, &o.md, &format!("{prefix}md"))?;
    md.validate()
        .map_err(|e| named(e, &format!("{prefix}md.")))?;
    let mixture = o.physics.mixture_over(scene.mixture, physics_prefix)?;
    Ok(Scene {
        problem,
        mixture,
        theory: scene.theory,
        dsmc,
        md,
    })
}

fn toml_to_json(v: &toml::Value) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

impl Plan {
    /// Read and resolve a plan file.
    pub fn load(path: &Path) -> Result<Plan> {
        Plan::load_with(path, TheoryOverride::default())
    }

    /// As [`Plan::load`], with the theory chosen on the command line.
    pub fn load_with(path: &Path, theory: TheoryOverride) -> Result<Plan> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::InvalidInput(format!("{origin}: {e}")))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Plan::parse_with(&text, &origin, &dir, theory)
    }

    /// Parse plan text; relative paths inside are taken relative to `dir`.
    pub fn parse(text: &str, origin: &str, dir: &Path) -> Result<Plan> {
        Plan::parse_with(text, origin, dir, TheoryOverride::default())
    }

    /// As [`Plan::parse`], with the theory chosen on the command line.
    pub fn parse_with(
        text: &str,
        origin: &str,
        dir: &Path,
        cli_theory: TheoryOverride,
    ) -> Result<Plan> {
        // the line and the plan key (`grid.alpah`, `point[1].physics.alpah`), as a scene's
        let file: PlanFile = toml::from_str(text).map_err(|e| {
            Error::InvalidInput(crate::scene::describe_toml_error(
                origin,
                text,
                e.span(),
                e.message(),
            ))
        })?;
        let in_plan = |e: Error| Error::InvalidInput(format!("{origin}: {e}"));
        let theory = resolve_theory(&file, cli_theory, origin)?;
        let galerkin = resolve_galerkin(&file, cli_theory, origin)?;
        let mut scene0 = match &file.scene {
            Some(p) => {
                let path = dir.join(p);
                // a file that cannot be read is the plan's key, not a `--scene` flag
                std::fs::metadata(&path).map_err(|e| {
                    Error::InvalidInput(format!(
                        "{origin}: `scene` = \"{}\": cannot read {}: {e}",
                        p.display(),
                        path.display()
                    ))
                })?;
                crate::scene::load(Some(&path))?
            }
            None => Scene::default(),
        };
        if let Some(d) = cli_theory.dimension {
            scene0.problem = PhysicsSection {
                dimension: Some(d),
                ..Default::default()
            }
            .resolve_over(&scene0.problem, "--")?;
        }
        let base = apply(&scene0, &file.base, "base.", "base.physics.").map_err(in_plan)?;
        let methods = file.methods.clone().unwrap_or_else(|| vec![Method::Theory]);
        if methods.is_empty() {
            return Err(in_file(
                origin,
                Error::invalid("methods", "[]", "a non-empty list of theory, dsmc, md"),
            ));
        }
        let has_grid = file.grid.is_some();
        let mut specs = match file.grid {
            Some(grid) => grid_scenes(grid, &base, &methods, origin)?,
            None => Vec::new(),
        };
        specs.extend(list_scenes(&file.point, &base, &methods).map_err(in_plan)?);
        if !has_grid && file.point.is_empty() {
            specs.push(Spec {
                scene: base.clone(),
                sets_mass: false,
                label: BTreeMap::new(),
                methods: methods.clone(),
                what: "base".into(),
            });
        }
        let mut points = Vec::new();
        for spec in specs {
            let scene = with_mass_law(file.mass_law, spec.scene, spec.sets_mass, &spec.what)
                .map_err(|e| if spec.what == "grid" { e } else { in_plan(e) })?;
            for &m in &spec.methods {
                if m != Method::Theory && scene.mixture.is_some() {
                    // the key as the plan spells it (a grid has no concentration axis: a
                    // grid point's comes from the base)
                    let key = match spec.what.as_str() {
                        "grid" | "base" => "base.physics.concentration".to_string(),
                        point => format!("{point}physics.concentration"),
                    };
                    let e = Error::given(
                        key,
                        format!("only with methods = [\"theory\"] (a batch runs {} of the tracer only; run `roughgas {}` on the mixture instead)", m.name(), m.command()),
                    );
                    return Err(Error::InvalidInput(format!("{origin}: {e}")));
                }
                // as `roughgas dsmc --dimension 2 --selection classes` refuses it (exit 2): a
                // batch ran the plan and recorded every such point as an error line, exit 0
                if m == Method::Dsmc {
                    scene
                        .dsmc
                        .check_dimension(scene.problem.dimension)
                        .map_err(|e| match e {
                            Error::InvalidParameter { value, allowed, .. } => {
                                // the layers a point's dsmc.selection can come from
                                let name = match spec.what.as_str() {
                                    "base" => "base.dsmc.selection".to_string(),
                                    "grid" => {
                                        "grid.dsmc.selection (or base.dsmc.selection)".to_string()
                                    }
                                    point => {
                                        format!("{point}dsmc.selection (or base.dsmc.selection)")
                                    }
                                };
                                let allowed = allowed.replace("--dimension 2", "dimension = 2");
                                in_file(
                                    origin,
                                    Error::InvalidParameter {
                                        name,
                                        value,
                                        allowed,
                                    },
                                )
                            }
                            e => in_file(origin, e),
                        })?;
                }
                // as `roughgas dsmc --initial theory` refuses a scene without a Maxwellian HCS
                // (exit 2): a batch recorded every such point as an error line and exited 0
                if m == Method::Dsmc && scene.dsmc.initial_theory && scene.dsmc.initial.is_none() {
                    if let Err(Error::InvalidParameter { allowed, .. }) = crate::dsmc::initial_state(
                        &scene.problem,
                        &scene.dsmc,
                        &crate::dsmc::RunOptions::default(),
                    ) {
                        let name = match spec.what.as_str() {
                            "base" | "grid" => "base.dsmc.initial_theory".to_string(),
                            point => {
                                format!("{point}dsmc.initial_theory (or base.dsmc.initial_theory)")
                            }
                        };
                        let at = match spec.what.as_str() {
                            "grid" => format!("grid point ({}), ", label_text(&spec.label)),
                            _ => String::new(),
                        };
                        let allowed = allowed.replace(
                            "ratios THETA,TAU_TR,TAU_ROT",
                            "false, or ratios in dsmc.initial",
                        );
                        return Err(Error::InvalidInput(format!(
                            "{origin}: {at}{}",
                            Error::invalid(name, "true", allowed)
                        )));
                    }
                }
                // as `roughgas dsmc` / `md` refuse it (exit 2 naming beta22): a batch recorded
                // every such point as an error line and exited 0
                let tracers = match m {
                    Method::Dsmc => scene.dsmc.impurities > 0,
                    Method::Md => {
                        scene.md.impurities > 0
                            && scene.md.impurity_mode == crate::md::ImpurityMode::Tracer
                    }
                    Method::Theory => false,
                };
                if tracers {
                    scene.problem.check_tracers_have_a_host_hcs().map_err(|e| {
                        let at = match spec.what.as_str() {
                            "grid" => format!("grid point ({})", label_text(&spec.label)),
                            w => w.trim_end_matches('.').to_string(),
                        };
                        Error::InvalidInput(format!("{origin}: {at}, method {}: {e}", m.name()))
                    })?;
                }
                // as `roughgas hcs --theory sonine --concentration X` refuses it (exit 2): a
                // batch recorded every such point as an error line and exited 0
                if m == Method::Theory
                    && matches!(theory, Theory::Sonine(_))
                    && scene.mixture.is_some()
                {
                    let key = match spec.what.as_str() {
                        "grid" | "base" => "base.physics.concentration".to_string(),
                        point => format!("{point}physics.concentration"),
                    };
                    let given = if cli_theory.theory.is_some() {
                        "--theory sonine"
                    } else {
                        "theory = \"sonine\""
                    };
                    return Err(in_file(
                        origin,
                        Error::given(
                            key,
                            format!("not with {given} (the Sonine theory is built for the tracer limit)"),
                        ),
                    ));
                }
                let point =
                    Point::with_theory(points.len(), m, scene.clone(), spec.label.clone(), theory);
                points.push(match galerkin {
                    Some(ladder) if m == Method::Theory => {
                        // a grid has no dimension or concentration axis: a grid point's
                        // comes from the base (it said `grid physics.dimension`, no key)
                        let what = match spec.what.as_str() {
                            "base" | "grid" => "base.",
                            w => w,
                        };
                        let flag = cli_theory.dimension.is_some();
                        let theory_flag = cli_theory.theory.is_some();
                        check_galerkin_scene(&scene, what, flag, theory_flag).map_err(
                            |e| match e {
                                // a flag is the command line's, not the file's
                                Error::InvalidParameter { ref name, .. }
                                    if name.starts_with("--") =>
                                {
                                    e
                                }
                                e => in_file(origin, e),
                            },
                        )?;
                        point.with_galerkin(ladder)
                    }
                    _ => point,
                });
            }
        }
        // Identical work once, at its first position.
        let mut seen = HashSet::new();
        points.retain(|p| seen.insert(p.key.clone()));
        for (i, p) in points.iter_mut().enumerate() {
            p.index = i;
        }
        Ok(Plan {
            points,
            output: file.output.map(|o| dir.join(o)),
            theory,
        })
    }
}

/// An error of a plan key, the file named before it ("p.toml: invalid use of `sonine_level`:
/// ..."), outside the key's backticks, as a scene file's errors are.
fn in_file(origin: &str, e: Error) -> Error {
    Error::InvalidInput(format!("{origin}: {e}"))
}

/// The Galerkin ladder of a plan (`theory = "galerkin"` with `galerkin_*` keys, the flags
/// over the keys; derivations/galerkin.md §6); `None` for another theory, where a `galerkin_*`
/// key or flag is an error naming it.
fn resolve_galerkin(
    file: &PlanFile,
    cli: TheoryOverride,
    origin: &str,
) -> Result<Option<[crate::theory::galerkin::Resolution; 2]>> {
    let name = cli.theory.or(file.theory).unwrap_or(TheoryName::Maxwellian);
    let (k, p, d, e) = cli.galerkin;
    let given = [
        (
            "spin_nodes",
            k.is_some(),
            file.galerkin_spin_nodes.map(|v| v.to_string()),
        ),
        (
            "laguerre",
            p.is_some(),
            file.galerkin_laguerre.map(|v| v.to_string()),
        ),
        (
            "decades",
            d.is_some(),
            file.galerkin_decades.map(|v| v.to_string()),
        ),
        (
            "orientation",
            e.is_some(),
            file.galerkin_orientation.map(|v| v.to_string()),
        ),
    ];
    // the name of a key as the user wrote it: the flag if given, else the plan key
    // the name of a key as the user wrote it: the flag if given, else the plan key (whose
    // error then names the file before it, outside the backticks)
    let named = |key: &str, flag: bool, e: fn(String) -> Error| {
        if flag {
            e(format!("--galerkin-{}", key.replace('_', "-")))
        } else {
            in_file(origin, e(format!("galerkin_{key}")))
        }
    };
    if name != TheoryName::Galerkin {
        for (key, flag, v) in given {
            if flag || v.is_some() {
                return Err(named(key, flag, |n| {
                    Error::given(
                        n,
                        "only with the Galerkin theory (plan key `theory = \"galerkin\"` or --theory galerkin)",
                    )
                }));
            }
        }
        return Ok(None);
    }
    let ladder = crate::theory::galerkin::resolutions(
        k.or(file.galerkin_spin_nodes),
        p.or(file.galerkin_laguerre),
        d.or(file.galerkin_decades),
        e.or(file.galerkin_orientation),
    )
    .map_err(|e| match e {
        Error::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let key = name.trim_start_matches("--galerkin-").replace('-', "_");
            let flag = given.iter().any(|(k, f, _)| *k == key && *f);
            let e = Error::InvalidParameter {
                name: if flag {
                    name
                } else {
                    format!("galerkin_{key}")
                },
                value,
                allowed,
            };
            if flag {
                e
            } else {
                in_file(origin, e)
            }
        }
        other => other,
    })?;
    Ok(Some(ladder))
}

/// A Galerkin theory point's scene: the 3D tracer only (derivations/galerkin.md §4).
/// `theory_flag`: the theory is the command line's `--theory galerkin`, not the plan key.
fn check_galerkin_scene(
    scene: &Scene,
    what: &str,
    dimension_flag: bool,
    theory_flag: bool,
) -> Result<()> {
    let theory = if theory_flag {
        "--theory galerkin"
    } else {
        "theory = \"galerkin\""
    };
    if scene.problem.dimension != crate::model::Dimension::Three {
        return Err(Error::invalid(
            if dimension_flag {
                "--dimension".to_string()
            } else {
                format!("{what}physics.dimension")
            },
            2,
            format!("3 with {theory} (the Galerkin theory is 3D only)"),
        ));
    }
    if scene.mixture.is_some() {
        return Err(Error::given(
            format!("{what}physics.concentration"),
            format!("not with {theory} (the Galerkin theory is built for the tracer limit)"),
        ));
    }
    Ok(())
}

/// A resolved scene of the plan before the mass law and the methods make points of it.
struct Spec {
    scene: Scene,
    /// The entry sets `mass_ratio` itself (the mass law does not apply).
    sets_mass: bool,
    label: BTreeMap<String, Value>,
    methods: Vec<Method>,
    /// `grid`, `point[i].`, `base`: names the entry in errors.
    what: String,
}

/// A grid point's values as errors name them: `alpha = 0.9, size_ratio = 2`.
fn label_text(label: &BTreeMap<String, Value>) -> String {
    label
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `mass_ratio = size_ratio^d_t` (^3 spheres, ^2 disks) under the equal-density law, unless the entry sets the mass.
fn with_mass_law(law: Option<MassLaw>, scene: Scene, sets_mass: bool, what: &str) -> Result<Scene> {
    match law {
        Some(MassLaw::EqualDensity) if !sets_mass => {
            let m = PhysicsSection {
                mass_ratio: Some(crate::io::format::exact_power(
                    scene.problem.size_ratio(),
                    scene.problem.dimension.equal_density_exponent(),
                )),
                ..Default::default()
            };
            Ok(Scene {
                problem: m.resolve_over(&scene.problem, &format!("{what} mass_law: physics."))?,
                ..scene
            })
        }
        _ => Ok(scene),
    }
}

/// The grid: the cartesian product of the axes, first key slowest, each over `base`.
fn grid_scenes(
    grid: GridSpec,
    base: &Scene,
    methods: &[Method],
    origin: &str,
) -> Result<Vec<Spec>> {
    let in_plan = |e: Error| Error::InvalidInput(format!("{origin}: {e}"));
    let axes = grid.axes().map_err(in_plan)?;
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .unwrap_or(usize::MAX);
    if total.saturating_mul(methods.len()) > MAX_POINTS {
        return Err(in_plan(Error::invalid(
            "grid",
            format!("{total} scenes x {} methods", methods.len()),
            format!("at most {MAX_POINTS} points per plan (split it into several plans)"),
        )));
    }
    let mut specs = Vec::with_capacity(total);
    for flat in 0..total {
        let (o, label) = grid_overrides(&axes, flat).map_err(in_plan)?;
        let desc = label
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ");
        let scene = apply(base, &o, "grid.", "grid.")
            .map_err(|e| Error::InvalidInput(format!("{origin}: grid point ({desc}): {e}")))?;
        specs.push(Spec {
            scene,
            sets_mass: o.physics.mass_ratio.is_some(),
            label,
            methods: methods.to_vec(),
            what: "grid".into(),
        });
    }
    Ok(specs)
}

/// The overrides and label of grid point `flat` (mixed radix over the axes, last fastest).
fn grid_overrides(axes: &[Axis], flat: usize) -> Result<(Overrides, BTreeMap<String, Value>)> {
    let mut rest = flat;
    let mut o = Overrides::default();
    let mut label = BTreeMap::new();
    let mut table = toml::Table::new();
    for a in axes.iter().rev() {
        let v = &a.values[rest % a.values.len()];
        rest /= a.values.len();
        label.insert(a.name.clone(), toml_to_json(v));
        let (section, key) = a
            .name
            .split_once('.')
            .unwrap_or(("physics", a.name.as_str()));
        let t = table
            .entry(section)
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let toml::Value::Table(t) = t {
            t.insert(key.to_string(), v.clone());
        }
    }
    if let Some(toml::Value::Table(p)) = table.remove("physics") {
        o.physics = toml::Value::Table(p)
            .try_into()
            .map_err(|e| Error::InvalidInput(format!("grid: {e}")))?;
    }
    if let Some(toml::Value::Table(t)) = table.remove("dsmc") {
        o.dsmc = t;
    }
    if let Some(toml::Value::Table(t)) = table.remove("md") {
        o.md = t;
    }
    Ok((o, label))
}

/// The explicit `[[point]]` list, each over `base`.
fn list_scenes(list: &[PointSpec], base: &Scene, methods: &[Method]) -> Result<Vec<Spec>> {
    let mut specs = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let prefix = format!("point[{i}].");
        let o = Overrides {
            physics: p.physics.clone(),
            dsmc: p.dsmc.clone(),
            md: p.md.clone(),
        };
        let scene = apply(base, &o, &prefix, &format!("{prefix}physics."))?;
        let ms = match (&p.method, &p.methods) {
            (Some(m), None) => vec![*m],
            (None, Some(ms)) if !ms.is_empty() => ms.clone(),
            (None, None) => methods.to_vec(),
            _ => {
                return Err(Error::invalid(
                    format!("{prefix}methods"),
                    "[] or both method and methods",
                    "one of `method` or a non-empty `methods`",
                ))
            }
        };
        let mut label = BTreeMap::new();
        label.insert("point".to_string(), Value::from(i));
        for (k, v) in p.physics.entries() {
            label.insert(k.to_string(), Value::from(v));
        }
        specs.push(Spec {
            scene,
            sets_mass: p.physics.mass_ratio.is_some(),
            label,
            methods: ms,
            what: prefix,
        });
    }
    Ok(specs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(t: &str) -> Result<Plan> {
        Plan::parse(t, "plan.toml", Path::new("."))
    }

    /// `--dimension 2` puts every point in the plane, kappa at the disk default and the mass
    /// law at ^2; a plan's own `physics.dimension` wins.
    #[test]
    fn command_line_dimension_applies_to_every_point() {
        let cli = TheoryOverride {
            dimension: Some(2),
            ..Default::default()
        };
        let text = "mass_law = \"equal-density\"\n[grid]\nsize_ratio = [1.25, 2.0]\n";
        let p = Plan::parse_with(text, "plan.toml", Path::new("."), cli).unwrap();
        for pt in &p.points {
            let q = &pt.scene.problem;
            assert_eq!(q.dimension, crate::model::Dimension::Two);
            assert_eq!(q.host.kappa, 0.5);
            assert_eq!(q.mass_ratio(), q.size_ratio() * q.size_ratio());
        }
        let own = "[base.physics]\ndimension = 3\n";
        let p = Plan::parse_with(own, "plan.toml", Path::new("."), cli).unwrap();
        assert_eq!(
            p.points[0].scene.problem.dimension,
            crate::model::Dimension::Three
        );
        assert_eq!(p.points[0].scene.problem.host.kappa, 0.4);
    }

    #[test]
    fn grid_is_the_cartesian_product_with_methods_and_mass_law() {
        let p = parse(
            "methods = [\"theory\", \"dsmc\"]\nmass_law = \"equal-density\"\n[grid]\nsize_ratio = [1.0, 1.25, 2.0]\nalpha = [0.9, 0.7]\n",
        )
        .unwrap();
        assert_eq!(p.points.len(), 12);
        let mut combos = HashSet::new();
        for pt in &p.points {
            let s = pt.scene.problem.size_ratio();
            assert_eq!(pt.scene.problem.mass_ratio(), s * s * s);
            assert_eq!(pt.scene.problem.pair22.alpha, pt.scene.problem.pair12.alpha);
            combos.insert((
                pt.method,
                s.to_bits(),
                pt.scene.problem.pair12.alpha.to_bits(),
            ));
        }
        assert_eq!(combos.len(), 12);
        assert!(p.points.iter().enumerate().all(|(i, pt)| pt.index == i));
    }

    #[test]
    fn settings_axes_and_points_overlay_the_base() {
        let p = parse(
            "methods = [\"dsmc\"]\n[base.dsmc]\nhosts = 500\n[grid.dsmc]\nseed = [1, 2, 3]\n[[point]]\nmethod = \"md\"\nmd = { hosts = 640 }\nphysics = { alpha = 0.5 }\n",
        )
        .unwrap();
        assert_eq!(p.points.len(), 4);
        assert!(p.points[..3].iter().all(|pt| pt.scene.dsmc.hosts == 500));
        let seeds: Vec<u64> = p.points[..3].iter().map(|pt| pt.scene.dsmc.seed).collect();
        assert_eq!(seeds, vec![1, 2, 3]);
        let md = &p.points[3];
        assert_eq!(
            (md.method, md.scene.md.hosts, md.scene.problem.pair12.alpha),
            (Method::Md, 640, 0.5)
        );
        assert_eq!(md.scene.md.packing, MdSettings::default().packing);
    }

    #[test]
    fn theory_key_makes_sonine_points_with_their_own_keys() {
        let mx = parse("methods = [\"theory\", \"dsmc\"]\n[grid]\nalpha = [0.9]\n").unwrap();
        let so =
            parse("methods = [\"theory\", \"dsmc\"]\ntheory = \"sonine\"\n[grid]\nalpha = [0.9]\n")
                .unwrap();
        assert_eq!(so.theory, Theory::Sonine(LevelName::Quadratic));
        assert_eq!(so.points[0].theory, so.theory);
        assert_ne!(mx.points[0].key, so.points[0].key);
        assert_eq!(
            mx.points[1].key, so.points[1].key,
            "dsmc does not read the theory"
        );
        assert_ne!(mx.hash(), so.hash());
        let l1 = parse("theory = \"sonine\"\nsonine_level = \"linear\"\n").unwrap();
        assert_eq!(l1.points[0].theory, Theory::Sonine(LevelName::Linear));
        // the command line wins over the plan
        let cli = TheoryOverride {
            theory: Some(TheoryName::Maxwellian),
            level: None,
            dimension: None,
            galerkin: (None, None, None, None),
        };
        let back =
            Plan::parse_with("theory = \"sonine\"\n", "plan.toml", Path::new("."), cli).unwrap();
        assert_eq!(back.theory, Theory::Maxwellian);
    }

    #[test]
    fn duplicates_are_run_once() {
        let p = parse("[grid]\nalpha = [0.9, 0.9, 0.8]\n").unwrap();
        assert_eq!(p.points.len(), 2);
    }

    #[test]
    fn bad_plans_name_the_key() {
        for (t, key) in [
            ("[grid]\nalpha = [0.9, 1.5]\n", "grid.alpha"),
            ("[grid]\nalfa = [0.9]\n", "alfa"),
            ("[grid.dsmc]\nseed = []\n", "grid.dsmc.seed"),
            ("[grid.dsmc]\nhostz = [1]\n", "hostz"),
            ("methods = [\"bogus\"]\n", "bogus"),
            ("methods = []\n", "methods"),
            (
                "[[point]]\nphysics = { kappa1 = 0.0 }\n",
                "point[0].physics.kappa1",
            ),
            (
                "[base.physics]\nsize_ratio = -2\n",
                "base.physics.size_ratio",
            ),
            ("[[point]]\nmethods = []\n", "point[0].methods"),
            ("[grid]\nsize_ratio = [\"big\"]\n", "line 2"),
            ("theory = \"sonin\"\n", "sonin"),
            ("sonine_level = \"linear\"\n", "sonine_level"),
            ("theory = \"sonine\"\nsonine_level = \"cubic\"\n", "cubic"),
        ] {
            let e = parse(t).unwrap_err();
            assert!(e.is_usage(), "{t}: {e}");
            assert!(e.to_string().contains(key), "{t}: {e}");
        }
    }
}
