//! The body shared by the figure examples: `[OUT_DIR] [--quick]` (default OUT_DIR
//! plots/examples, so that the shipped figures in plots/ stay as they are), DSMC and MD with
//! their default settings, one figure generated and its files reported.

use roughgas::figures::runners::default_runners;
use roughgas::figures::{generate, FigureName, Quality, Simulators};
use std::path::PathBuf;

/// `[OUT_DIR] [--quick]` from the command line: the output folder (default plots/examples)
/// and the quality.
pub fn out_and_quality() -> (PathBuf, Quality) {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quality = if args.iter().any(|a| a == "--quick") {
        Quality::Quick
    } else {
        Quality::Full
    };
    let out = PathBuf::from(
        args.iter()
            .find(|a| !a.starts_with("--"))
            .cloned()
            .unwrap_or_else(|| "plots/examples".into()),
    );
    (out, quality)
}

/// Generate `name` as the command line asks.
#[allow(dead_code)] // the fig2 examples use only `out_and_quality`
pub fn run(name: FigureName) -> roughgas::Result<()> {
    let (out, quality) = out_and_quality();
    let (dsmc, md) = default_runners();
    let sims = Simulators {
        dsmc: Some(&dsmc),
        md: Some(&md),
    };
    for w in generate(name, quality, &sims, &out, false)? {
        println!(
            "wrote {} and {} ({:.1} s)",
            w.svg.display(),
            w.csv.display(),
            w.seconds
        );
    }
    Ok(())
}
