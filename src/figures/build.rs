//! One builder per figure (called by [`super::generate`]): computes the figure's data at the
//! chosen quality and theories, renders it and writes `OUT/NAME.svg` and `OUT/data/NAME.csv`.

use super::chart::Figure;
use super::plan::{
    cost_spec, dsmc_size, fig2_dsmc_size, fig2_range, fig2_sizes, fig2_spec_in, map_dsmc_size,
    map_until_stationary, md_note, mixture_spec, run_json, seed_scene, settings, FigureName,
    Quality, Simulators, Used, FIG2_TARGET_STDERR, SEED_SIZE,
};
use super::sim::{Simulator, Source};
use super::table::Csv;
use super::theories::FigureTheory;
use super::timing::Clock;
use super::{accuracy_cost, branches, cumulants, fig2, mimicry, mixture, stability_map, transient};
use crate::model::{Dimension, ImpurityProblem};
use crate::{Error, Result};
use serde_json::json;
use std::path::{Path, PathBuf};

/// What every builder needs: the figure, quality, simulators, output folder and theories.
pub(super) struct Ctx<'a> {
    name: FigureName,
    quality: Quality,
    sims: &'a Simulators<'a>,
    out_dir: &'a Path,
    quiet: bool,
    theory: FigureTheory,
    dimension: Dimension,
    t0: Clock,
}

/// Figures whose drawing depends on `--theory`.
fn honours_theory(name: FigureName) -> bool {
    matches!(
        name,
        FigureName::Fig2a
            | FigureName::Fig2b
            | FigureName::Cumulants
            | FigureName::StabilityMap
            | FigureName::AccuracyVsCost
    )
}

impl<'a> Ctx<'a> {
    pub(super) fn new(
        name: FigureName,
        quality: Quality,
        sims: &'a Simulators<'a>,
        out_dir: &'a Path,
        quiet: bool,
        theory: FigureTheory,
        dimension: Dimension,
    ) -> Self {
        Ctx {
            name,
            quality,
            sims,
            out_dir,
            quiet,
            theory,
            dimension,
            t0: Clock::start(),
        }
    }

    fn quick(&self) -> bool {
        self.quality == Quality::Quick
    }

    /// The provenance record: `roughgas figure NAME [--quick] [--theory X]` reproduces it.
    fn prov(
        &self,
        problem: &ImpurityProblem,
        used: Used,
        extra: serde_json::Value,
    ) -> serde_json::Value {
        let theory = if honours_theory(self.name) {
            self.theory.flag()
        } else {
            ""
        };
        let quick = if self.quick() { " --quick" } else { "" };
        let dim = match self.dimension {
            Dimension::Three => "",
            Dimension::Two => " --dimension 2",
        };
        // a figure drawn without the simulations it has (not branches) says so, or its
        // reproduce line would run them and write another file
        let sims_left_out =
            self.sims.dsmc.is_none() && self.sims.md.is_none() && self.name != FigureName::Branches;
        let only = if sims_left_out { " --theory-only" } else { "" };
        let command = format!("figure {}{quick}{theory}{dim}{only}", self.name.stem());
        crate::provenance::provenance(
            &command,
            problem,
            &settings(self.quality, self.sims, used, extra),
            Some(dsmc_size(self.quality).seed),
        )
    }

    fn need_dsmc(&self) -> Result<&'a dyn Simulator> {
        self.sims.dsmc.ok_or_else(|| {
            Error::InvalidInput(format!(
                "figure {} needs DSMC, which --theory-only leaves out (drop --theory-only)",
                self.name.stem()
            ))
        })
    }

    /// [`Error::Interrupted`] once an interruption was requested: the figure will not be
    /// written ([`Ctx::write`]), so a builder with stages left (the stability map's theories)
    /// stops at the next one instead of computing them for nothing.
    fn stop_if_interrupted(&self) -> Result<()> {
        if !crate::interrupt::requested() {
            return Ok(());
        }
        let stem = self.name.stem_in(self.dimension);
        let svg = self.out_dir.join(format!("{stem}.svg"));
        let csv = self.out_dir.join("data").join(format!("{stem}.csv"));
        // branches runs nothing, nor does any figure under --theory-only
        let ran = self.name != FigureName::Branches
            && (self.sims.dsmc.is_some() || self.sims.md.is_some());
        let why = match ran {
            true => "its runs stopped early",
            false => "the signal came while it was computed",
        };
        Err(Error::Interrupted(format!(
            "{stem} not written ({why}; {})",
            left_as_they_were(&[svg, csv])
        )))
    }

    /// Writes the figure and its CSV (each atomically), unless an interruption was requested:
    /// then the runs behind it stopped early and it is not written, so that an existing file
    /// is not replaced by a figure of unfinished runs ([`Error::Interrupted`], exit 3).
    fn write(&self, fig: &Figure, csv: &Csv) -> Result<Written> {
        self.stop_if_interrupted()?;
        let stem = self.name.stem_in(self.dimension);
        let svg = self.out_dir.join(format!("{stem}.svg"));
        let data = self.out_dir.join("data");
        std::fs::create_dir_all(&data).map_err(|e| Error::io(&data, e))?;
        let csvp = data.join(format!("{stem}.csv"));
        csv.write(&csvp)?;
        fig.write_svg(&svg)?;
        Ok(Written {
            name: self.name,
            svg,
            csv: csvp,
            seconds: self.t0.elapsed().0,
            cpu_seconds: self.t0.elapsed().1,
        })
    }
}

/// What an interrupted figure left of `paths`: the earlier files that are there ("X and Y left
/// as they were"), or that none was (a fresh folder holds no figure of an earlier run).
pub(super) fn left_as_they_were(paths: &[PathBuf]) -> String {
    let there: Vec<String> = paths
        .iter()
        .filter(|p| p.exists())
        .map(|p| p.display().to_string())
        .collect();
    match there.len() {
        0 => format!(
            "no earlier {} there, none written",
            paths
                .iter()
                .filter_map(|p| p.file_name())
                .map(|n| n.to_string_lossy())
                .collect::<Vec<_>>()
                .join(" or ")
        ),
        1 => format!("the earlier {} left as it was", there[0]),
        _ => format!("the earlier {} left as they were", there.join(" and ")),
    }
}

/// One written figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Figure.
    pub name: FigureName,
    /// SVG path.
    pub svg: PathBuf,
    /// CSV path.
    pub csv: PathBuf,
    /// Wall seconds spent on it.
    pub seconds: f64,
    /// CPU seconds of the process over it (every thread; None where not measurable).
    pub cpu_seconds: Option<f64>,
}

/// fig2a / fig2b.
pub(super) fn fig2(c: &Ctx) -> Result<Written> {
    let alpha = if c.name == FigureName::Fig2a {
        0.9
    } else {
        0.7
    };
    let spec = fig2_spec_in(c.dimension, alpha, c.quality, c.sims, c.theory.sonine());
    let mut data = fig2::compute(&spec, c.sims.dsmc, c.sims.md, c.quiet)?;
    let galerkin = c.theory.galerkin().then(super::theories::galerkin_ladder);
    if let Some(ladder) = &galerkin {
        if c.dimension != crate::model::Dimension::Three {
            return Err(galerkin_3d_only());
        }
        fig2::galerkin_rows(&mut data, &spec, ladder)?;
    }
    if !c.theory.maxwellian() {
        data.rows.retain(|r| r.source != Source::Theory);
    }
    if c.sims.dsmc.is_none() {
        data.notes.push("DSMC left out (--theory-only)".into());
    }
    data.notes.extend(md_note(c.sims, c.quality));
    let fig = fig2::figure_in(c.dimension, &data, alpha, c.name.stem());
    let sonine = c
        .theory
        .sonine()
        .then_some("level 2 (quadratic), gaps where not converged or trust poor");
    let used = Used::default().dsmc(spec.dsmc, spec.until_stationary).md(
        spec.md,
        spec.until_stationary,
        spec.md_packings,
    );
    // the record names only what ran: `--theory-only` has no DSMC sizes and no MD keys
    let ran = spec.dsmc.is_some() || spec.md.is_some();
    let mut settings = json!({"alpha": alpha,
        "mass_ratio": format!("size_ratio^{}", c.dimension.equal_density_exponent()),
        "until_stationary": spec.until_stationary.filter(|_| ran).map(|t| json!({"target_stderr": t})),
        "sonine": sonine});
    if spec.dsmc.is_some() {
        settings["sim_sizes"] = json!(spec.sim_sizes);
    }
    if spec.md.is_some() {
        settings["md_sizes"] = json!(spec.md_sizes);
        settings["md_packings_extrapolated_to_zero"] = json!(spec.md_packings.map(|(a, b)| [a, b]));
        settings["md_runaway_packings"] = fig2::runaway_json(&spec);
    }
    if spec.until_stationary.and(spec.md).is_some() {
        settings["md_light_tracers_per_host"] = json!(super::plan::FIG2_MD_LIGHT_TRACERS_PER_HOST);
    }
    if let Some(l) = galerkin {
        settings["galerkin"] = json!({"rungs": l,
            "tolerance": crate::theory::galerkin::convergence::TOLERANCE,
            "drawn": "certified points only; the CSV's stationary column is the certificate"});
    }
    let csv = data.to_csv(c.prov(&fig2::scene_in(c.dimension, alpha, 1.0)?, used, settings));
    c.write(&fig, &csv)
}

/// `figure --theory galerkin|all` on disks: the Galerkin theory is 3D only.
pub(super) fn galerkin_3d_only() -> crate::Error {
    crate::Error::invalid(
        "--dimension",
        2,
        "3 with --theory galerkin or all (the Galerkin theory is 3D only)",
    )
}

/// branches (Maxwellian quartic only).
pub(super) fn branches(c: &Ctx) -> Result<Written> {
    let (lo, hi) = fig2_range(0.9);
    let sizes = fig2::log_grid(lo, hi, if c.quick() { 60 } else { 200 });
    let rows = branches::compute(0.9, &sizes)?;
    let fig = branches::figure(&rows, 0.9);
    let csv = branches::to_csv(
        &rows,
        c.prov(
            &fig2::scene(0.9, 1.0)?,
            Used::default(),
            json!({"alpha": 0.9, "sizes": [lo, hi, sizes.len()]}),
        ),
    );
    c.write(&fig, &csv)
}

/// transient (Maxwellian time integration and DSMC).
pub(super) fn transient(c: &Ctx) -> Result<Written> {
    let problem = seed_scene();
    let spec = transient::TransientSpec {
        problem,
        t_max: if c.quick() { 20.0 } else { 40.0 },
        theory_points: 400,
        sim_points: 60,
        dsmc: c.sims.dsmc.map(|_| dsmc_size(c.quality)),
    };
    let mut data = transient::compute(&spec, c.sims.dsmc)?;
    if c.sims.dsmc.is_none() {
        data.notes.push("DSMC left out (--theory-only)".into());
    }
    let fig = transient::figure(
        &data,
        &format!(
            "from equal temperatures: α = 0.9, β = −0.5, κ = 2/5, σ1/σ2 = {SEED_SIZE}, m1/m2 = {}",
            SEED_SIZE.powi(3)
        ),
    );
    let used = Used::default().dsmc(spec.dsmc, None);
    let csv = data.to_csv(c.prov(&problem, used, json!({"t_max": spec.t_max})));
    c.write(&fig, &csv)
}

/// cumulants (DSMC; the Sonine theory's lines unless `--theory maxwellian`).
pub(super) fn cumulants(c: &Ctx) -> Result<Written> {
    let dsmc = c.need_dsmc()?;
    let (_, sizes) = fig2_sizes(0.9, c.quality);
    let mut data = cumulants::compute(
        0.9,
        &sizes,
        fig2_dsmc_size(c.quality),
        (c.quality == Quality::Full).then_some(FIG2_TARGET_STDERR),
        dsmc,
        c.quiet,
    )?;
    if c.theory.sonine() {
        let (theory_sizes, _) = fig2_sizes(0.9, Quality::Quick);
        cumulants::sonine_rows(&mut data, 0.9, &theory_sizes)?;
    }
    let fig = cumulants::figure(&data, 0.9);
    let used = Used::default().dsmc(
        Some(fig2_dsmc_size(c.quality)),
        (c.quality == Quality::Full).then_some(FIG2_TARGET_STDERR),
    );
    let csv = data.to_csv(c.prov(
        &fig2::scene(0.9, 1.0)?,
        used,
        json!({"alpha": 0.9, "sizes": sizes}),
    ));
    c.write(&fig, &csv)
}

/// tails (distributions of c^2 and w^2 from DSMC `--distributions`, observables.md §4).
pub(super) fn tails(c: &Ctx) -> Result<Written> {
    c.need_dsmc()?;
    let data = super::tails::compute(c.quality, c.quiet)?;
    let extra = super::tails::settings_json(c.quality);
    let csv = super::tails::csv(
        &data,
        c.prov(&fig2::scene(0.9, 1.0)?, Used::default(), extra),
    );
    c.write(&super::tails::figure(&data), &csv)
}

/// mixture (finite-concentration theory, mixture DSMC and MD).
pub(super) fn mixture(c: &Ctx) -> Result<Written> {
    let mut spec = mixture_spec(c.quality, c.sims);
    spec.dimension = c.dimension;
    if c.dimension == Dimension::Two {
        // a box of disks clusters past ~14-20 mean free paths (md.md §11): fig2's disk MD box
        let (hosts, (packing, _)) = super::plan::FIG2_MD_DISKS;
        if let Some(md) = spec.md.as_mut() {
            md.hosts = md.hosts.min(hosts);
            md.packing = packing;
        }
    }
    let mut data = mixture::compute(&spec, c.quiet)?;
    if spec.dsmc.is_none() {
        data.notes.push("DSMC left out (--theory-only)".into());
    }
    if spec.md.is_none() {
        data.notes.push("MD left out (--theory-only)".into());
    }
    let fig = mixture::figure_in(c.dimension, &data);
    // the mixture's own DSMC and MD settings are in the figure's record
    let csv = data.to_csv(c.prov(
        &mixture::scene_in(c.dimension)?,
        Used::default(),
        mixture_settings(&spec),
    ));
    c.write(&fig, &csv)
}

/// The mixture figure's record: its own DSMC and MD settings, and the concentrations of only
/// the simulations that ran (`--theory-only`: neither).
fn mixture_settings(spec: &mixture::MixtureSpec) -> serde_json::Value {
    let mut s = json!({"dsmc": spec.dsmc, "md": spec.md,
        "pairs": "alpha = 0.9, beta = -0.5 for 11, 12 and 22"});
    if spec.dsmc.is_some() {
        s["dsmc_x1"] = json!(spec.dsmc_x1);
    }
    if spec.md.is_some() {
        s["md_x1"] = json!(spec.md_x1);
    }
    s
}

/// mimicry (mimic mass ratio; DSMC at mimic points).
pub(super) fn mimicry(c: &Ctx) -> Result<Written> {
    let sizes = fig2::log_grid(0.3, 3.0, if c.quick() { 24 } else { 80 });
    let sim_sizes = [0.5, 1.5, 2.0, 3.0];
    let dsmc = c.sims.dsmc.map(|s| (s, dsmc_size(c.quality)));
    let mut data = mimicry::compute_in(c.dimension, &sizes, &sim_sizes, dsmc, c.quiet)?;
    if dsmc.is_none() {
        data.notes.push("DSMC left out (--theory-only)".into());
    }
    let fig = mimicry::figure_in(c.dimension, &data);
    let used = Used::default().dsmc(dsmc.map(|d| d.1), None);
    let mut settings = json!({"sets": mimicry::SET_LABELS});
    if dsmc.is_some() {
        settings["sim_sizes"] = json!(sim_sizes);
    }
    let csv = data.to_csv(c.prov(&mimicry::set_in(c.dimension, 0, 1.0, 1.0)?, used, settings));
    c.write(&fig, &csv)
}

/// The fine (theory) and coarse (deviation) grids of the stability map.
fn map_grids(quality: Quality, dimension: Dimension) -> (stability_map::Grid, stability_map::Grid) {
    stability_map::grids(quality == Quality::Quick, dimension)
}

/// stability-map: theory classes; deviation of the Maxwellian, Sonine and/or Galerkin theory
/// from DSMC (the Galerkin theory at orientation level [`map_galerkin::MAP_ORIENTATION`]).
pub(super) fn stability_map(c: &Ctx) -> Result<Written> {
    use super::map_galerkin;
    let (fine, coarse) = map_grids(c.quality, c.dimension);
    let galerkin = match c.theory.galerkin() {
        true if c.dimension != Dimension::Three => return Err(galerkin_3d_only()),
        true => Some(map_galerkin::map_ladder(map_galerkin::MAP_ORIENTATION)?),
        false => None,
    };
    let mut theory = Vec::new();
    let mut deviation = Vec::new();
    // each stage polls the interrupt: the theories do not, and a signal during the DSMC runs
    // otherwise waited for the Sonine and Galerkin cells of both panels (`figure
    // stability-map --quick --theory all`, SIGINT at 2 s: 6.1 s to exit)
    for alpha in [0.9, 0.7] {
        c.stop_if_interrupted()?;
        theory.push((alpha, stability_map::theory_map(alpha, &fine)?));
        if let Some(d) = c.sims.dsmc {
            let size = map_dsmc_size(c.quality);
            let until = map_until_stationary(c.quality);
            let mut cells =
                stability_map::deviation_map_until(alpha, &coarse, size, until, d, c.quiet)?;
            if c.theory.sonine() {
                c.stop_if_interrupted()?;
                stability_map::add_sonine(&mut cells)?;
            }
            if let Some(l) = &galerkin {
                c.stop_if_interrupted()?;
                map_galerkin::add_galerkin(&mut cells, l)?;
            }
            deviation.push((alpha, cells));
        }
    }
    let notes = galerkin.as_ref().map(map_galerkin::resolution_note);
    let fig = stability_map::figure_galerkin(
        &theory,
        &deviation,
        c.theory.maxwellian(),
        notes.as_deref(),
    );
    let mut extra = json!({"fine": fine, "coarse": coarse});
    if c.theory.sonine() {
        extra["sonine"] = json!("level 2 (quadratic) on the coarse grid");
    }
    if let Some(l) = galerkin {
        extra["galerkin"] = json!({"rungs": l,
            "tolerance": crate::theory::galerkin::convergence::TOLERANCE,
            "grid": "coarse",
            "note": map_galerkin::resolution_note(&l).join("; "),
            "drawn": "deviation at certified cells only; not_converged and failed cells as their own classes"});
    }
    let mut csv = stability_map::to_csv(
        &theory,
        &deviation,
        c.prov(
            &stability_map::scene_in(c.dimension, 0.9, -0.5, 1.0)?,
            Used::default().dsmc(
                c.sims.dsmc.map(|_| map_dsmc_size(c.quality)),
                map_until_stationary(c.quality),
            ),
            extra,
        ),
    );
    if c.sims.dsmc.is_none() {
        csv.notes
            .push("DSMC left out (--theory-only): deviation map left out".into());
    }
    c.write(&fig, &csv)
}

/// accuracy-vs-cost: DSMC and MD runs; the theories' cost per point and deviation.
pub(super) fn accuracy_cost(c: &Ctx) -> Result<Written> {
    let dsmc = c.need_dsmc()?;
    let mut spec = cost_spec(c.quality, c.sims);
    spec.theory = c.theory;
    let rows = accuracy_cost::compute(&spec, dsmc, c.sims.md, c.quiet)?;
    let fig = accuracy_cost::figure(&rows, &format!("σ1/σ2 = {SEED_SIZE}, α = 0.9, β = −0.5"));
    let mut csv = accuracy_cost::to_csv(
        &rows,
        c.prov(
            &spec.problem,
            // the method settings of the reference (longest) DSMC run; every run's size below
            Used::default().dsmc(spec.dsmc.last().copied(), None),
            json!({"dsmc_runs": spec.dsmc.iter().map(run_json).collect::<Vec<_>>(),
                "md_runs": spec.md.iter().map(run_json).collect::<Vec<_>>()}),
        ),
    );
    csv.notes.extend(md_note(c.sims, c.quality));
    c.write(&fig, &csv)
}
