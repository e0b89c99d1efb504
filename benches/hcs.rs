//! Cost of one full HCS solution (host + derived quartic + all roots + classification + polish)
//! per parameter point, on the fast path and across the seed figure's size range.
//!
//! `cargo bench --bench hcs`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use roughgas::theory::impurity_hcs;
use roughgas::ImpurityProblem;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = ImpurityProblem::seed_default();
    let mut g = c.benchmark_group("hcs");
    g.throughput(Throughput::Elements(1));
    g.bench_function("seed_scene_one_point", |b| b.iter(|| impurity_hcs(black_box(&p))));
    // equal-density impurities, size ratio 0.5..3 (fig. 2a): mixture of fast path and fallback
    let pts: Vec<ImpurityProblem> = (0..256)
        .map(|k| {
            let s = 0.5 + 2.5 * k as f64 / 255.0;
            ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
        })
        .collect();
    g.throughput(Throughput::Elements(pts.len() as u64));
    g.bench_function("fig2a_sweep_256_points", |b| {
        b.iter(|| {
            for p in &pts {
                black_box(impurity_hcs(black_box(p)));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
