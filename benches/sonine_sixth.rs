//! Cost of the sixth-degree Sonine form (derivations/sonine.md §3.13-3.14, §8.2): table
//! derivation (linear and quadratic, isotropic and full form), one evaluation, host and impurity
//! solves with cached tables. `cargo bench --bench sonine_sixth`.

use criterion::{criterion_group, criterion_main, Criterion};
use roughgas::model::ImpurityProblem;
use roughgas::theory::sonine::sixth::host::{host_table, host_table_quadratic};
use roughgas::theory::sonine::sixth::impurity::{impurity_table, impurity_table_quadratic};
use roughgas::theory::sonine::sixth::{sixth_host_with_table, sixth_impurity_with_table, Form};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).unwrap();
    let mut g = c.benchmark_group("sonine_sixth");
    g.sample_size(10);
    for form in [Form::SixthIsotropic, Form::Sixth] {
        g.bench_function(format!("derive_linear_table_{form:?}"), |b| {
            b.iter(|| impurity_table(black_box(&p), form))
        });
        g.bench_function(format!("derive_quadratic_table_{form:?}"), |b| {
            b.iter(|| impurity_table_quadratic(black_box(&p), form))
        });
        for quadratic in [false, true] {
            let (ht, it) = if quadratic {
                (
                    host_table_quadratic(&p, form),
                    impurity_table_quadratic(&p, form),
                )
            } else {
                (host_table(&p, form), impurity_table(&p, form))
            };
            let host = sixth_host_with_table(&p, &ht).unwrap();
            let level = if quadratic { "L2" } else { "L1" };
            g.bench_function(format!("table_terms_eval_{form:?}_{level}"), |b| {
                b.iter(|| it.terms(black_box(0.7), 0.1, 1.0, 0.33))
            });
            g.bench_function(format!("host_solve_cached_table_{form:?}_{level}"), |b| {
                b.iter(|| sixth_host_with_table(black_box(&p), &ht))
            });
            g.bench_function(
                format!("impurity_solve_cached_tables_{form:?}_{level}"),
                |b| b.iter(|| sixth_impurity_with_table(black_box(&p), &host, &it)),
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
