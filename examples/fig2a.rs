//! fig2a: T1tr/T2tr and T1rot/T2rot against sigma1/sigma2 for equal-density impurities
//! (m1/m2 = (sigma1/sigma2)^3), kappa = 2/5, beta = -0.5, alpha = 0.9: Maxwellian and Sonine
//! theory lines, DSMC filled and MD open symbols, as `roughgas figure fig2a` draws them.
//! Copy and change `alpha` or the fields of the specification (examples/common/fig2_example.rs):
//!
//! `cargo run --release --example fig2a [-- OUT_DIR] [--quick]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)

#[path = "common/fig2_example.rs"]
mod fig2_example;
#[path = "common/figure_example.rs"]
mod figure_example;

fn main() -> roughgas::Result<()> {
    fig2_example::run(0.9, "fig2a")
}
