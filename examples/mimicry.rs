//! The mimic mass ratio against sigma1/sigma2 for two coefficient sets, with DSMC at mimic
//! points (roughgas::figures::mimicry).
//! The run sizes are in `roughgas::figures::generate` (`dsmc_size`).
//!
//! `cargo run --release --example mimicry [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::Mimicry)
}
