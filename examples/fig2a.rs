//! fig2a: T1tr/T2tr and T1rot/T2rot against sigma1/sigma2 for equal-density impurities
//! (m1/m2 = (sigma1/sigma2)^3), kappa = 2/5, beta = -0.5, alpha = 0.9: theory line, DSMC filled
//! and MD open symbols. Copy and change `alpha`, the sizes or the run sizes:
//!
//! `cargo run --release --example fig2a [-- OUT_DIR]`   (default OUT_DIR: plots/examples, so that the shipped figures in plots/ stay as they are)
use roughgas::figures::generate::{dsmc_size, fig2_sizes, md_size};
use roughgas::figures::runners::{DsmcRunner, MdRunner};
use roughgas::figures::{fig2, Quality};
use std::path::PathBuf;

fn main() -> roughgas::Result<()> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "plots/examples".into()),
    );
    let alpha = 0.9;
    let (theory_sizes, sim_sizes) = fig2_sizes(alpha, Quality::Full);
    let spec = fig2::Fig2Spec {
        alpha,
        theory_sizes,
        md_sizes: sim_sizes.iter().step_by(2).copied().collect(),
        sim_sizes,
        dsmc: Some(dsmc_size(Quality::Full)), // or RunSize { hosts, impurities, collisions_per_particle, replicas, seed }
        md: md_size(Quality::Full),
        until_stationary: None,
        sonine: false,
        md_packings: None,
    };
    let (dsmc, md) = (DsmcRunner::default(), MdRunner::default()); // MD at volume fraction 0.02
    let data = fig2::compute(&spec, Some(&dsmc), Some(&md), false)?; // DATA
    let prov = roughgas::provenance::provenance(
        "example fig2a",
        &fig2::scene(alpha, 1.0)?,
        &serde_json::json!({"spec": format!("{spec:?}")}),
        Some(1),
    );
    std::fs::create_dir_all(out.join("data")).map_err(|e| roughgas::Error::io(&out, e))?;
    data.to_csv(prov).write(&out.join("data/fig2a.csv"))?;
    fig2::figure(&data, alpha, "fig2a").write_svg(&out.join("fig2a.svg"))?; // RENDERING
    println!("wrote {}", out.join("fig2a.svg").display());
    Ok(())
}
