//! Which figure, at which quality, with which simulators: computes the data, writes
//! `OUT/NAME.svg` and `OUT/data/NAME.csv` (atomically), and says where the time went.

use super::build;
pub use super::build::Written;
pub use super::plan::{FigureName, Quality, Simulators};
use super::sim::{Cached, Simulator};
pub use super::theories::FigureTheory;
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
        for n in FigureName::every() {
            v.extend(generate_with(n, quality, &cached, out_dir, quiet, theory)?);
        }
        // where the time went, per figure (issue 22 item 5)
        let rows: Vec<_> = v
            .iter()
            .map(|w| (w.name, w.seconds, w.cpu_seconds))
            .collect();
        let threads = rayon::current_num_threads();
        let prov = serde_json::json!({"command": "figure all", "quality": format!("{quality:?}").to_lowercase(),
            "threads": threads, "version": env!("CARGO_PKG_VERSION")});
        let path = out_dir.join("data").join("timings.csv");
        super::timing::timings_csv(&rows, prov).write(&path)?;
        return Ok(v);
    }
    let ctx = build::Ctx::new(name, quality, sims, out_dir, quiet, theory);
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
