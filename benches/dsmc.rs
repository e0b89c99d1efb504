//! DSMC throughput: accepted collisions per second on one core (criterion reports it as
//! "elem/s"). Target (issue 3): >= 1e7 accepted collisions/s per core at N2 = 1e4.
//!
//! `cargo bench --bench dsmc`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use roughgas::dsmc::{simulate, DsmcSettings, RunOptions, Selection};
use roughgas::ImpurityProblem;

fn settings(n2: usize, n1: usize, cpp: f64, selection: Selection) -> DsmcSettings {
    DsmcSettings {
        hosts: n2,
        impurities: n1,
        collisions_per_particle: cpp,
        replicas: 1,
        seed: 3,
        selection,
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let p = ImpurityProblem::paper_scene();
    let opts = RunOptions {
        quiet: true,
        ..Default::default()
    };
    // one replica => one core
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = c.benchmark_group("dsmc_one_core");
    g.sample_size(10);
    for (name, n2, n1, sel) in [
        ("host_ntc", 10_000, 0, Selection::Ntc),
        ("host_sphere", 10_000, 0, Selection::Sphere),
        ("host_classes", 10_000, 0, Selection::Classes),
        ("host+tracers_ntc", 10_000, 10_000, Selection::Ntc),
        ("host_ntc_n2=1e6", 1_000_000, 0, Selection::Ntc), // 2 collisions per particle: L2/L3-miss regime
    ] {
        let cpp = if n2 > 100_000 { 2.0 } else { 20.0 };
        let s = settings(n2, n1, cpp, sel);
        // accepted collisions of one run (deterministic for the seed)
        let collisions = pool.install(|| simulate(&p, &s, &opts)).unwrap().collisions;
        g.throughput(Throughput::Elements(collisions));
        g.bench_with_input(BenchmarkId::new(name, n2), &s, |b, s| {
            b.iter(|| pool.install(|| simulate(&p, s, &opts)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
