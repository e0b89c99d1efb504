//! Which figure, at which quality, with which simulators: computes the data, writes
//! `OUT/NAME.svg` and `OUT/data/NAME.csv` (atomically), and says where the time went.

use super::build;
pub use super::build::Written;
pub use super::plan::{FigureName, Quality, Simulators};
use super::sim::{Cached, Simulator};
pub use super::theories::FigureTheory;
use crate::model::Dimension;
use crate::{Error, Result};
use std::path::Path;

/// Generate `name` (or all) into `out_dir`, drawing both theories where a figure has both.
pub fn generate(
    name: FigureName,
    quality: Quality,
    sims: &Simulators,
    out_dir: &Path,
    quiet: bool,
) -> Result<Vec<Written>> {
    generate_with(name, quality, sims, out_dir, quiet, FigureTheory::Both)
}

/// As [`generate`], with the theories to draw.
pub fn generate_with(
    name: FigureName,
    quality: Quality,
    sims: &Simulators,
    out_dir: &Path,
    quiet: bool,
    theory: FigureTheory,
) -> Result<Vec<Written>> {
    generate_in(
        Dimension::Three,
        name,
        quality,
        sims,
        out_dir,
        quiet,
        theory,
    )
}

/// The figures that draw the Galerkin theory (derivations/galerkin.md): fig2a, fig2b,
/// stability-map and accuracy-vs-cost (`--theory galerkin` or `all`); `--theory galerkin` elsewhere, and the
/// Galerkin theory for disks, are refused (exit 2). With `all` the other figures draw the
/// Maxwellian and Sonine theories.
fn check_galerkin(dimension: Dimension, name: FigureName, theory: FigureTheory) -> Result<()> {
    if !theory.galerkin() {
        return Ok(());
    }
    if dimension == Dimension::Two {
        return Err(Error::invalid(
            "--dimension",
            2,
            "3 with --theory galerkin or all (the Galerkin theory is 3D only)",
        ));
    }
    let draws = [
        FigureName::Fig2a,
        FigureName::Fig2b,
        FigureName::StabilityMap,
        FigureName::AccuracyVsCost,
    ];
    if theory == FigureTheory::Galerkin && !draws.contains(&name) {
        return Err(Error::invalid(
            "--theory",
            "galerkin",
            format!(
                "maxwellian, sonine, both or all for figure {} (the Galerkin theory is drawn by fig2a, fig2b, stability-map, accuracy-vs-cost)",
                name.stem()
            ),
        ));
    }
    Ok(())
}

/// As [`generate_with`], for disks or spheres: with disks only the figures of
/// [`FigureName::for_disks`] (file names `NAME-2d.svg`, `data/NAME-2d.csv`); `all` is those.
pub fn generate_in(
    dimension: Dimension,
    name: FigureName,
    quality: Quality,
    sims: &Simulators,
    out_dir: &Path,
    quiet: bool,
    theory: FigureTheory,
) -> Result<Vec<Written>> {
    if dimension == Dimension::Two
        && name != FigureName::All
        && !FigureName::for_disks().contains(&name)
    {
        return Err(Error::invalid(
            "--dimension",
            2,
            format!(
                "3 for figure {} (drawn for disks: {}, all)",
                name.stem(),
                FigureName::for_disks().map(|n| n.stem()).join(", ")
            ),
        ));
    }
    check_galerkin(dimension, name, theory)?;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    if name == FigureName::All {
        // figures share runs (fig2a and cumulants): compute each once
        let dsmc = sims.dsmc.map(Cached::new);
        let md = sims.md.map(Cached::new);
        let cached = Simulators {
            dsmc: dsmc.as_ref().map(|s| s as &dyn Simulator),
            md: md.as_ref().map(|s| s as &dyn Simulator),
        };
        let mut v = Vec::new();
        let names: Vec<FigureName> = match dimension {
            Dimension::Three => FigureName::every().to_vec(),
            Dimension::Two => FigureName::for_disks().to_vec(),
        };
        // the runs of both fig2 panels in one longest-first pool (issue 22 item 5: the cores
        // stay busy to the end instead of idling on each panel's slowest point); the panels
        // then draw from the cache, and each is charged its share of the pool's time
        let shares = prefetch_fig2(dimension, quality, &cached, quiet)?;
        for (k, &n) in names.iter().enumerate() {
            let mut w = match generate_in(dimension, n, quality, &cached, out_dir, quiet, theory) {
                Err(Error::Interrupted(why)) => {
                    return Err(interrupted_all(&v, &names[k..], why, out_dir, dimension))
                }
                r => r?,
            };
            if let Some((_, wall, cpu)) = shares.iter().find(|s| s.0 == n) {
                for w in &mut w {
                    w.seconds += wall;
                    w.cpu_seconds = w.cpu_seconds.zip(*cpu).map(|(a, b)| a + b);
                }
            }
            v.extend(w);
        }
        // where the time went, per figure (issue 22 item 5)
        let rows: Vec<_> = v
            .iter()
            .map(|w| (w.name, w.seconds, w.cpu_seconds))
            .collect();
        let threads = rayon::current_num_threads();
        let prov = serde_json::json!({"command": format!("figure all{}", theory.flag()), "quality": format!("{quality:?}").to_lowercase(),
            "threads": threads, "version": env!("CARGO_PKG_VERSION"), "dimension": dimension});
        super::timing::timings_csv(&rows, prov).write(&timings_path(out_dir, dimension))?;
        return Ok(v);
    }
    let ctx = build::Ctx::new(name, quality, sims, out_dir, quiet, theory, dimension);
    let written = match name {
        FigureName::Fig2a | FigureName::Fig2b => build::fig2(&ctx)?,
        FigureName::Branches => build::branches(&ctx)?,
        FigureName::Transient => build::transient(&ctx)?,
        FigureName::Cumulants => build::cumulants(&ctx)?,
        FigureName::Mixture => build::mixture(&ctx)?,
        FigureName::Mimicry => build::mimicry(&ctx)?,
        FigureName::Tails => build::tails(&ctx)?,
        FigureName::StabilityMap => build::stability_map(&ctx)?,
        FigureName::AccuracyVsCost => build::accuracy_cost(&ctx)?,
        FigureName::All => unreachable!("handled above"),
    };
    Ok(vec![written])
}

/// `figure all`'s per-figure times: OUT/data/timings.csv (timings-2d.csv for disks).
fn timings_path(out_dir: &Path, dimension: Dimension) -> std::path::PathBuf {
    out_dir.join("data").join(match dimension {
        Dimension::Three => "timings.csv",
        Dimension::Two => "timings-2d.csv",
    })
}

/// The error of an interrupted `figure all`: which figures were written whole before the
/// signal, and which were not (their files left as they were), and that `timings` was not
/// written (an earlier run's, if there, is left: it is not this run's).
fn interrupted_all(
    written: &[Written],
    left: &[FigureName],
    why: String,
    out_dir: &Path,
    dimension: Dimension,
) -> Error {
    let timings = &timings_path(out_dir, dimension);
    let list = |v: Vec<String>| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    // the files' stems (`fig2a-2d` for disks), as the first part of the message names them
    let done = list(written.iter().map(|w| w.name.stem_in(dimension)).collect());
    let rest = list(left.iter().map(|n| n.stem_in(dimension)).collect());
    let name = timings.file_name().unwrap_or_default().to_string_lossy();
    let timings = match timings.exists() {
        true => format!(
            "{name} not written: {} is an earlier run's, left as it was",
            timings.display()
        ),
        false => format!("no {name}"),
    };
    Error::Interrupted(format!(
        "{why}; written before the signal: {done}; not written: {rest} ({timings})"
    ))
}

/// Run the simulations of fig2a and fig2b through `sims` (caching simulators) in one pool,
/// longest first (fig2::run_tasks); returns each panel's share of the pool's wall and CPU
/// seconds, in proportion to the CPU seconds its points report.
fn prefetch_fig2(
    dimension: Dimension,
    quality: Quality,
    sims: &Simulators,
    quiet: bool,
) -> Result<Vec<(FigureName, f64, Option<f64>)>> {
    let panels = [(FigureName::Fig2a, 0.9), (FigureName::Fig2b, 0.7)];
    let specs: Vec<_> = panels
        .iter()
        .map(|&(_, alpha)| super::plan::fig2_spec_in(dimension, alpha, quality, sims, false))
        .collect();
    let mut tasks = Vec::new();
    let mut owner = Vec::new();
    for (k, spec) in specs.iter().enumerate() {
        let t = super::fig2::tasks(spec, sims.dsmc, sims.md)?;
        owner.extend(std::iter::repeat_n(k, t.len()));
        tasks.extend(t);
    }
    let clock = super::timing::Clock::start();
    let done = super::fig2::run_tasks(&tasks, quiet)?;
    let (wall, cpu) = clock.elapsed();
    let mut charged = [0.0; 2];
    for (k, points) in owner.iter().zip(&done) {
        charged[*k] += points.iter().map(|p| p.cpu_seconds).sum::<f64>();
    }
    let all: f64 = charged.iter().sum();
    Ok(panels
        .iter()
        .zip(charged)
        .map(|(&(name, _), c)| {
            let f = if all > 0.0 { c / all } else { 0.5 };
            (name, f * wall, cpu.map(|x| f * x))
        })
        .collect())
}
