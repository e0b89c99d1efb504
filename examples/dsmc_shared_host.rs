//! What one host for many tracers saves (derivations/dsmc.md §8.3): CPU seconds of N separate
//! single-tracer runs against one run of the N tracer species in one host, side by side
//! (A/B alternated, `ROUNDS` times), at fig2's scene (alpha 0.9, beta -0.5, equal density).
//!
//! Two comparisons:
//! * fixed length (`--collisions-per-particle C` for every run): the same samples per
//!   species, so the same error bars (printed); the shared run saves N - 1 host gases;
//! * until stationary at a target standard error (fig2's rule): every species meets the
//!   target in both, but the shared run lasts as long as its slowest species.
//!
//! `cargo run --release --example dsmc_shared_host -- [HOSTS TRACERS C ROUNDS]`
//! (default `4000 1000 400 2`; fig2's run is `4000 4000`). CPU seconds are the runs' summed
//! per-stage core-seconds (`timings`), which do not depend on the machine's load as wall
//! time does.

use roughgas::dsmc::{
    simulate, simulate_species, Checkpointing, DsmcReport, DsmcSettings, InitialState, RunOptions,
    SpeciesSet,
};
use roughgas::ImpurityProblem;

fn scene(s: f64) -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
}

fn opts(theta: f64) -> RunOptions {
    RunOptions {
        quiet: true,
        keep_series: false,
        initial: Some(InitialState {
            theta,
            tau_tr: 1.0,
            tau_rot: 1.0,
        }),
    }
}

fn cpu(r: &DsmcReport) -> f64 {
    r.timings.total()
}

fn main() -> roughgas::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, d: f64| a.get(k).and_then(|x| x.parse().ok()).unwrap_or(d);
    let (hosts, tracers, c, rounds) = (
        arg(0, 4000.0) as usize,
        arg(1, 1000.0) as usize,
        arg(2, 400.0),
        arg(3, 2.0) as usize,
    );
    // fig2's small sizes, whose runs are of similar length (338-761 collisions per particle)
    let sizes = [0.5, 0.7, 1.0, 1.25];
    let theta = roughgas::theory::host_hcs(&scene(1.0))
        .theta()
        .unwrap_or(1.0);
    let set = SpeciesSet::tracers(sizes.iter().map(|&s| scene(s)).collect())?;
    for until in [false, true] {
        let s = DsmcSettings {
            hosts,
            impurities: tracers,
            collisions_per_particle: if until { 40_000.0 } else { c },
            replicas: 4,
            seed: 1,
            until_stationary: until,
            target_stderr: 0.01,
            ..Default::default()
        };
        let mode = if until {
            "until stationary (target 0.01, cap 40000)".to_string()
        } else {
            format!("fixed length {c}")
        };
        println!("== {mode}: N2 = {hosts}, N1 = {tracers} per species, sizes {sizes:?}");
        let (mut sep_cpu, mut shared_cpu) = (0.0, 0.0);
        for round in 0..rounds {
            // A: separate runs
            let sep: Vec<DsmcReport> = sizes
                .iter()
                .map(|&x| simulate(&scene(x), &s, &opts(theta)))
                .collect::<roughgas::Result<_>>()?;
            // B: one shared host
            let shared = simulate_species(&set, &s, &opts(theta), &Checkpointing::default())?;
            let a: f64 = sep.iter().map(cpu).sum();
            let b = cpu(&shared[0]);
            sep_cpu += a;
            shared_cpu += b;
            println!("round {round}: separate {a:.2} CPU-s, shared {b:.2} CPU-s");
            if round == 0 {
                for (k, &x) in sizes.iter().enumerate() {
                    println!(
                        "  size {x}: tau_tr {:.5} +- {:.5} / {:.5} +- {:.5}, tau_rot {:.4} +- {:.4} / {:.4} +- {:.4}, collisions/particle {:.0} / {:.0}",
                        sep[k].tau_tr.mean, sep[k].tau_tr.stderr,
                        shared[k].tau_tr.mean, shared[k].tau_tr.stderr,
                        sep[k].tau_rot.mean, sep[k].tau_rot.stderr,
                        shared[k].tau_rot.mean, shared[k].tau_rot.stderr,
                        sep[k].collisions_per_particle, shared[k].collisions_per_particle,
                    );
                }
            }
        }
        println!(
            "total: separate {sep_cpu:.2} CPU-s, shared {shared_cpu:.2} CPU-s, shared/separate = {:.3}",
            shared_cpu / sep_cpu
        );
    }
    Ok(())
}
