//! A binary mixture against its concentration x1 at the fig2a scene: mixture theory, mixture
//! DSMC and mixture MD (roughgas::figures::mixture).
//! The run sizes are in `roughgas::figures::generate` (`mixture_spec`).
//!
//! `cargo run --release --example mixture [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::Mixture)
}
