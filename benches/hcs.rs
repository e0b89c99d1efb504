//! Cost of one full HCS solution (host + derived quartic + all roots + classification + polish)
//! per parameter point, on the fast path and across the seed figure's size range.
//!
//! `cargo bench --bench hcs`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use roughgas::theory::impurity_hcs;
use roughgas::ImpurityProblem;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = ImpurityProblem::paper_scene();
    let mut g = c.benchmark_group("hcs");
    g.throughput(Throughput::Elements(1));
    g.bench_function("seed_scene_one_point", |b| {
        b.iter(|| impurity_hcs(black_box(&p)))
    });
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

/// One mixture HCS point (derivations/mixture.md §2-§3: scan, bisection, polish, 3x3 eigenvalues)
/// at the seed scene and x1 = 0.1 and 0.5; and one mimic mass ratio (tracer, §4).
fn bench_mixture(c: &mut Criterion) {
    use roughgas::model::MixtureProblem;
    use roughgas::theory::mimic::{mimic_mass_ratios, Setting};
    use roughgas::theory::mixture::mixture_hcs;
    let b = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.953125, 1.25).unwrap();
    let mut g = c.benchmark_group("mixture_hcs");
    g.throughput(Throughput::Elements(1));
    for x1 in [0.1, 0.5] {
        let p = MixtureProblem::new(b, None, x1).unwrap();
        g.bench_function(format!("seed_scene_x1_{x1}"), |bb| {
            bb.iter(|| mixture_hcs(black_box(&p)))
        });
    }
    let m = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 2.0).unwrap();
    g.bench_function("mimic_tracer_size_ratio_2", |bb| {
        bb.iter(|| mimic_mass_ratios(black_box(&m), Setting::Tracer))
    });
    g.finish();
}

criterion_group!(benches, bench, bench_mixture);
criterion_main!(benches);
