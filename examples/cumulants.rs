//! Velocity cumulants a20, a02, a11 of host and impurity from DSMC against sigma1/sigma2
//! (fig2a's scene): how far from Maxwellian the distributions are.
//! The run sizes are in `roughgas::figures::generate` (`dsmc_size`, `md_size`, `cost_spec`).
//!
//! `cargo run --release --example cumulants [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::Cumulants)
}
