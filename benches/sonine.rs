//! Cost of the Sonine theory (derivations/sonine.md §9): table derivation, host and impurity
//! solves, a whole point (table re-derived, or resized for a size sweep at fixed mass, eq. 3.12).
//! `cargo bench --bench sonine`.

use criterion::{criterion_group, criterion_main, Criterion};
use roughgas::model::ImpurityProblem;
use roughgas::theory::sonine::host::{host_table, sonine_host_with_table};
use roughgas::theory::sonine::impurity::{impurity_table, sonine_impurity_with_table};
use roughgas::theory::sonine::{
    sonine_hcs_with_host_table, sonine_hcs_with_tables, Level, PairTemps,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).unwrap();
    let ht = host_table(&p);
    let it = impurity_table(&p);
    let host = *sonine_host_with_table(&p, &ht, Level::Quadratic)
        .hcs()
        .unwrap();
    let mut g = c.benchmark_group("sonine");
    g.sample_size(10);
    g.bench_function("derive_table", |b| b.iter(|| impurity_table(black_box(&p))));
    g.bench_function("table_terms_eval", |b| {
        let t = PairTemps {
            ti_tr: 0.7,
            ti_rot: 0.1,
            tj_tr: 1.0,
            tj_rot: 0.33,
        };
        b.iter(|| it.terms(black_box(&t)))
    });
    for level in [Level::Linear, Level::Quadratic] {
        g.bench_function(format!("host_solve_cached_table_{level:?}"), |b| {
            b.iter(|| sonine_host_with_table(black_box(&p), &ht, level))
        });
        g.bench_function(format!("impurity_solve_cached_tables_{level:?}"), |b| {
            b.iter(|| sonine_impurity_with_table(black_box(&p), &host, &it, level))
        });
    }
    g.bench_function("point_cached_host_table_Quadratic", |b| {
        b.iter(|| sonine_hcs_with_host_table(black_box(&p), &ht, Level::Quadratic))
    });
    // a size sweep at a fixed mass ratio: both tables cached, the pair's resized (eq. 3.12)
    g.bench_function("point_size_sweep_fixed_mass_Quadratic", |b| {
        let q = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.6).unwrap();
        b.iter(|| {
            let t = it.for_sizes(q.impurity.sigma, q.host.sigma, 1.0);
            sonine_hcs_with_tables(black_box(&q), &ht, Some(&t), Level::Quadratic)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
