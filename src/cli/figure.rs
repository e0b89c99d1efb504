//! `roughgas figure NAME [--quick] [--out-dir DIR]`: compute a figure's data, write
//! `OUT/NAME.svg` and `OUT/data/NAME.csv` (see [`crate::figures`]). Full quality goes to
//! `plots/` by default, `--quick` to `plots/quick/`, so a quick run never replaces the shipped
//! full-quality figures.

use crate::figures::runners::{DsmcRunner, MdRunner};
use crate::figures::{generate_in, FigureName, FigureTheory, Quality, Simulators};
use crate::Result;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `roughgas figure`.
#[derive(Debug, Args)]
pub struct FigureArgs {
    /// Which figure (`all` for every one).
    #[arg(value_enum)]
    pub name: FigureName,
    /// CI-sized runs: fewer points, small and short DSMC and MD runs (the quick figures do
    /// contain MD points). `figure all --quick` takes about 8 s wall, 10 CPU-s on the idle
    /// 2-core machine (session 22; 33 s in issue 21).
    #[arg(long)]
    pub quick: bool,
    /// Output folder (SVGs; CSVs go to OUT/data). Default: plots, or plots/quick with --quick.
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Theory only: leave out DSMC and MD (figures that need DSMC are refused).
    #[arg(long)]
    pub theory_only: bool,
    /// Which theory lines to draw: both (default: Maxwellian and Sonine), maxwellian, sonine,
    /// galerkin (fig2a, fig2b, stability-map, accuracy-vs-cost only; certified points only,
    /// derivations/galerkin.md §6; the lines and the map at E = 1, accuracy-vs-cost at E = 0
    /// and 1) or all
    /// (the three). Honoured by fig2a,
    /// fig2b (theory lines), cumulants (Sonine lines), stability-map (the deviation panels of
    /// each theory against DSMC) and accuracy-vs-cost (each theory's point: cost per point and
    /// deviation); branches, transient, mixture, mimicry and tails draw the same whatever
    /// maxwellian, sonine, both or all says, and refuse galerkin (exit 2).
    #[arg(long, value_enum, default_value_t)]
    pub theory: FigureTheory,
    /// 2 for hard disks (kappa 1/2, m1/m2 = (sigma1/sigma2)^2; files NAME-2d.svg, data/NAME-2d.csv)
    /// or 3 for spheres (default). Disks: fig2a, fig2b, stability-map, mixture, mimicry, all.
    #[arg(long, value_name = "2|3", allow_hyphen_values = true)]
    pub dimension: Option<u32>,
    /// No progress bars, no summary lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Where figures go without `--out-dir`: `plots` (full quality), `plots/quick` (`--quick`).
pub fn default_out_dir(quality: Quality) -> PathBuf {
    match quality {
        Quality::Full => PathBuf::from("plots"),
        Quality::Quick => PathBuf::from("plots/quick"),
    }
}

/// Run `roughgas figure`.
pub fn run(args: &FigureArgs) -> Result<()> {
    crate::interrupt::install();
    let quality = if args.quick {
        Quality::Quick
    } else {
        Quality::Full
    };
    let (dsmc, md) = (DsmcRunner::default(), MdRunner::default());
    let sims = if args.theory_only {
        Simulators::default()
    } else {
        Simulators {
            dsmc: Some(&dsmc),
            md: Some(&md),
        }
    };
    let out_dir = args
        .out_dir
        .clone()
        .unwrap_or_else(|| default_out_dir(quality));
    // a folder, or a path whose nearest existing part is a folder (it is created): a file
    // there failed at the first write with "File exists (os error 17)", exit 1
    if let Some(file) = out_dir
        .ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.exists())
        .filter(|a| !a.is_dir())
    {
        return Err(crate::Error::invalid(
            "--out-dir",
            out_dir.display(),
            format!(
                "a folder (or one to create), not inside the file {}",
                file.display()
            ),
        ));
    }
    // the CSVs go to OUT/data: a file there failed at the first CSV with "File exists (os error
    // 17)", exit 1
    let data = out_dir.join("data");
    if data.exists() && !data.is_dir() {
        return Err(crate::Error::invalid(
            "--out-dir",
            out_dir.display(),
            format!(
                "a folder whose data/ (the CSVs) is a folder or absent, not the file {}",
                data.display()
            ),
        ));
    }
    let dimension = match args.dimension {
        Some(d) => crate::model::Dimension::parse("--dimension", d as f64)?,
        None => crate::model::Dimension::Three,
    };
    let written = generate_in(
        dimension,
        args.name,
        quality,
        &sims,
        &out_dir,
        args.quiet,
        args.theory,
    )?;
    // every file is written and whole: a signal that came after the last write stopped
    // nothing, so the exit status is 0 (it was 3 with no word of why)
    super::whole_despite_late_signal("every file was written: they are complete");
    if args.quiet {
        return Ok(());
    }
    let cpu = |c: Option<f64>| c.map_or("?".to_string(), |c| format!("{c:.1}"));
    for w in &written {
        eprintln!(
            "{}: wrote {} and {} in {:.1} s wall, {} s CPU",
            w.name.stem(),
            w.svg.display(),
            w.csv.display(),
            w.seconds,
            cpu(w.cpu_seconds)
        );
    }
    if args.name == FigureName::All {
        // per-figure time, also in OUT/data/timings.csv
        eprintln!("{:<18} {:>10} {:>10}", "figure", "wall s", "CPU s");
        for w in &written {
            eprintln!(
                "{:<18} {:>10.1} {:>10}",
                w.name.stem(),
                w.seconds,
                cpu(w.cpu_seconds)
            );
        }
        let wall: f64 = written.iter().map(|w| w.seconds).sum();
        let total: Option<f64> = written.iter().map(|w| w.cpu_seconds).sum();
        eprintln!("{:<18} {:>10.1} {:>10}", "total", wall, cpu(total));
    }
    Ok(())
}
