//! Where the Maxwellian theory has an HCS for the impurity, over (beta, sigma1/sigma2) for
//! equal-density impurities at alpha = 0.9 and 0.7, plus (with DSMC) the theory-vs-DSMC deviation
//! on a coarse grid. `cargo run --release --example stability_map [-- OUT_DIR] [--quick]`

#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    figure_example::run(roughgas::figures::FigureName::StabilityMap)
}
