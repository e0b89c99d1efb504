//! DSMC throughput: accepted collisions per second on one core (criterion reports it as
//! "elem/s"). Target (issue 3): >= 1e7 accepted collisions/s per core at N2 = 1e4; the
//! mixture through the one driver (issue 21.5) within a factor 2 of the tracer mode
//! (`mixture_x1=0.5` against `host+tracers_ntc`, same particle count); three tracer species
//! in one host (`host+3x tracers`, issue 22.3).
//!
//! `cargo bench --bench dsmc`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use roughgas::dsmc::{
    simulate, simulate_species, Checkpointing, DsmcSettings, RunOptions, Selection, SpeciesSet,
};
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
    // the mixture at x1 = 0.5 (N1 = N2 = 1e4, 11, 12 and 22 collisions) and three tracer
    // species in one host: all accepted collisions (11 included) per second
    let s = settings(10_000, 10_000, 20.0, Selection::Ntc);
    let mixture = roughgas::model::MixtureProblem::new(p, None, 0.5).unwrap();
    let shared = SpeciesSet::tracers(
        [0.5, 1.0, 1.25]
            .iter()
            .map(|&x| ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, x * x * x, x).unwrap())
            .collect(),
    )
    .unwrap();
    for (name, set, n1) in [
        ("mixture_x1=0.5_ntc", SpeciesSet::mixture(&mixture), 10_000),
        ("host+3x tracers_ntc", shared, 10_000 / 3),
    ] {
        let s = DsmcSettings {
            impurities: n1,
            ..s.clone()
        };
        let go = || simulate_species(&set, &s, &opts, &Checkpointing::default()).unwrap();
        let r = pool.install(go);
        let collisions = r[0].host_collisions
            + r.iter().map(|x| x.impurity_collisions).sum::<u64>()
            + r[0].mixture.as_ref().map_or(0, |m| m.collisions_11);
        g.throughput(Throughput::Elements(collisions));
        g.bench_with_input(BenchmarkId::new(name, 10_000), &s, |b, _| {
            b.iter(|| pool.install(go))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
