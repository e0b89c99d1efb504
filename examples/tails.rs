//! Survival functions of c^2 and w^2 and <c^2|w^2> from DSMC `--distributions` in the six
//! scenes of issue 19 (roughgas::figures::tails). The run sizes are in
//! `roughgas::figures::tails::run_size`.
//!
//! `cargo run --release --example tails [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::Tails)
}
