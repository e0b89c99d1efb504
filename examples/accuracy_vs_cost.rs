//! Relative error of T1tr/T2tr and T1rot/T2rot against CPU seconds for DSMC and MD as
//! their sizes and run lengths vary (fig2a's scene at sigma1/sigma2 = 1/2), with the theory's cost
//! per point and its deviation from the converged DSMC run.
//! The run sizes are in `roughgas::figures::generate` (`dsmc_size`, `md_size`, `cost_spec`).
//!
//! `cargo run --release --example accuracy_vs_cost [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::AccuracyVsCost)
}
