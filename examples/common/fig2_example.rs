//! The body shared by the fig2a/fig2b examples: the panel's specification exactly as
//! `roughgas figure fig2a|fig2b` builds it (`figures::plan::fig2_spec`), as a template to
//! copy and change field by field, then its data, CSV and SVG.

use roughgas::figures::plan::fig2_spec;
use roughgas::figures::runners::default_runners;
use roughgas::figures::{fig2, Simulators};

/// Compute and write the fig2 panel at `alpha` under the name `name` (`[OUT_DIR] [--quick]`,
/// default OUT_DIR plots/examples so that the shipped figures in plots/ stay as they are).
pub fn run(alpha: f64, name: &str) -> roughgas::Result<()> {
    let (out, quality) = crate::figure_example::out_and_quality();
    let (dsmc, md) = default_runners(); // MD in tracer mode
    let sims = Simulators {
        dsmc: Some(&dsmc),
        md: Some(&md),
    };
    #[allow(unused_mut)] // the fields below are the ones to change
    let mut spec = fig2_spec(alpha, quality, &sims, true);
    // For example:
    //   spec.sim_sizes = vec![0.5, 1.0, 2.0];          // DSMC sizes sigma1/sigma2
    //   spec.md_sizes = vec![0.5, 1.0];                // MD sizes
    //   spec.md_packings = None;                       // MD at volume fraction 0.02 only
    //   spec.until_stationary = None;                  // fixed run lengths (spec.dsmc, spec.md)
    //   spec.sonine = false;                           // Maxwellian theory lines only
    let data = fig2::compute(&spec, sims.dsmc, sims.md, false)?; // DATA
    let prov = roughgas::provenance::provenance(
        &format!("example {name}"),
        &fig2::scene(alpha, 1.0)?,
        &serde_json::json!({"spec": format!("{spec:?}")}),
        Some(1),
    );
    std::fs::create_dir_all(out.join("data")).map_err(|e| roughgas::Error::io(&out, e))?;
    data.to_csv(prov)
        .write(&out.join(format!("data/{name}.csv")))?;
    let svg = out.join(format!("{name}.svg"));
    fig2::figure(&data, alpha, name).write_svg(&svg)?; // RENDERING
    println!("wrote {}", svg.display());
    Ok(())
}
