//! T1tr/T2tr, T1rot/T2rot and T2rot/T2tr against collisions per host particle from equal
//! temperatures: the theory's time integration as lines, DSMC (replica average) as symbols.
//! The run sizes are in `roughgas::figures::generate` (`dsmc_size`, `md_size`, `cost_spec`).
//!
//! `cargo run --release --example transient [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::Transient)
}
