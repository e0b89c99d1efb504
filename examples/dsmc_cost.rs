//! Accuracy against cost of the DSMC verifier on the default scene: the standard error of
//! tau_tr = T1tr/T2tr against wall-clock seconds as N1, N2 and the run length vary.
//!
//! `cargo run --release --example dsmc_cost [OUT.csv]` (default `plots/examples/data/dsmc_cost.csv`; pass
//! `plots/data/dsmc_cost.csv` to replace the shipped data of the accuracy-vs-cost figure;
//! a few minutes on 2 cores). The first line is the `# provenance: ` comment, then a header row.

use roughgas::dsmc::{simulate, DsmcSettings, RunOptions};
use roughgas::ImpurityProblem;
use std::io::Write;

fn main() -> roughgas::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "plots/examples/data/dsmc_cost.csv".into());
    let p = ImpurityProblem::paper_scene();
    let base = DsmcSettings::default();
    let sizes = [
        (1_000, 1_000),
        (10_000, 1_000),
        (10_000, 10_000),
        (30_000, 30_000),
    ];
    let lengths = [100.0, 200.0, 400.0, 800.0];
    let threads = rayon::current_num_threads();
    let mut rows = Vec::new();
    for &(n2, n1) in &sizes {
        for &cpp in &lengths {
            if n2 >= 30_000 && cpp > 400.0 {
                continue; // keeps the whole chart within a few minutes
            }
            let s = DsmcSettings {
                hosts: n2,
                impurities: n1,
                collisions_per_particle: cpp,
                ..base.clone()
            };
            let r = simulate(
                &p,
                &s,
                &RunOptions {
                    quiet: true,
                    ..Default::default()
                },
            )?;
            let cpu: f64 = r.timings.total();
            eprintln!(
                "N2={n2:>6} N1={n1:>6} C={cpp:>5}: tau_tr = {:.5} +- {:.5} in {:.2} s wall ({:.3e} collisions/s)",
                r.tau_tr.mean,
                r.tau_tr.stderr,
                r.wall_seconds,
                r.collisions as f64 / r.wall_seconds
            );
            rows.push(format!(
                "{n2},{n1},{cpp},{},{threads},{},{cpu},{},{},{},{},{},{}",
                s.replicas,
                r.wall_seconds,
                r.collisions,
                r.tau_tr.mean,
                r.tau_tr.stderr,
                r.tau_rot.stderr,
                r.theta.stderr,
                r.stationary
            ));
        }
    }
    let prov = roughgas::provenance::provenance("example dsmc_cost", &p, &base, Some(base.seed));
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir).map_err(|e| roughgas::Error::io(dir, e))?;
    }
    let mut f = roughgas::io::AtomicFile::create(&out)?;
    let io = |e| roughgas::Error::io(&out, e);
    write!(f, "{}", roughgas::provenance::csv_comment(&prov)).map_err(io)?;
    writeln!(f, "hosts,impurities,collisions_per_particle,replicas,threads,wall_seconds,core_seconds,collisions,tau_tr_mean,tau_tr_stderr,tau_rot_stderr,theta_stderr,stationary").map_err(io)?;
    for r in rows {
        writeln!(f, "{r}").map_err(io)?;
    }
    f.commit()?;
    eprintln!("wrote {out}");
    Ok(())
}
