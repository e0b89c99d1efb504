//! Cost per collision of the MD engine at phi = 0.02 (derivations/md.md §8):
//! `cargo bench --bench md`. Throughput is in collisions; each iteration runs 10^4 collisions
//! and then restores the initial energy and zero momentum by one rescaling (eq. 4.2), as the
//! HCS driver does (hosts only, mass 1).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use roughgas::md::{init, MdSettings};
use roughgas::ImpurityProblem;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("md_collisions");
    g.sample_size(10);
    let smooth = ImpurityProblem::new(1.0, -1.0, 1.0, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap();
    let rough = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    for (name, p) in [("elastic_smooth", smooth), ("rough_a0.9_b-0.5", rough)] {
        for hosts in [10_000usize, 100_000] {
            let s = MdSettings {
                hosts,
                impurities: 0,
                packing: 0.02,
                ..MdSettings::default()
            };
            let mut e = init::start(&p, &s).unwrap();
            let e0 = e.energy();
            // melt the lattice: 2 collisions per particle
            let warm = hosts as u64;
            while e.collisions() < warm {
                e.step();
            }
            let batch = 10_000u64;
            g.throughput(Throughput::Elements(batch));
            g.bench_with_input(BenchmarkId::new(name, hosts), &hosts, |b, _| {
                b.iter(|| {
                    let target = e.collisions() + batch;
                    while e.collisions() < target {
                        e.step();
                    }
                    // initial energy and zero momentum, as the HCS driver (eq. 4.2)
                    let sc = (e0 / e.energy()).sqrt();
                    let u = e.momentum() / hosts as f64;
                    if (sc - 1.0).abs() > 1e-12 || u.norm() > 1e-12 {
                        e.rescale(sc, u);
                    }
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
