//! Cost of the Sonine theory (derivations/sonine.md §9): table derivation, host and impurity
//! solves, a whole point (table re-derived, or resized for a size sweep at fixed mass, eq. 3.12).
//! `cargo bench --bench sonine`.

use criterion::{criterion_group, criterion_main, Criterion};
use roughgas::model::ImpurityProblem;
use roughgas::theory::sonine::host::{host_table, sonine_host_with_table};
use roughgas::theory::sonine::impurity::{impurity_table, sonine_impurity_with_table};
use roughgas::theory::sonine::{
    sonine_hcs_with_host_table, sonine_hcs_with_tables, sonine_impurity_contracted, HostContracted,
    Level, PairTemps,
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
    for level in [Level::Linear, Level::Quadratic] {
        let h = *sonine_host_with_table(&p, &ht, level).hcs().unwrap();
        g.bench_function(format!("contract_table_{level:?}"), |b| {
            b.iter(|| HostContracted::new(black_box(&it), &h, level))
        });
        let ct = HostContracted::new(&it, &h, level);
        g.bench_function(format!("contracted_eval_{level:?}"), |b| {
            b.iter(|| ct.eval(black_box(0.7), black_box(0.3)))
        });
        // the sweep case (sonine.md §9): host solution and both tables cached (the pair's
        // contracted with the host, eq. 9.4), a new impurity solve per iteration (eqs. 9.6-9.7)
        g.bench_function(format!("point_cached_tables_{level:?}"), |b| {
            b.iter(|| sonine_impurity_contracted(black_box(&p), &ct, None))
        });
    }
    // a size sweep at fixed mass (eq. 3.12) with warm starts: the neighbouring point's solution
    // (S = 0.5 from S = 0.49) as the initial guess
    {
        let h = *sonine_host_with_table(&p, &ht, Level::Quadratic)
            .hcs()
            .unwrap();
        let ct = HostContracted::new(&it, &h, Level::Quadratic);
        let prev = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.49).unwrap();
        let cprev = ct.for_sizes(prev.impurity.sigma, prev.host.sigma, 1.0);
        let guess = match sonine_impurity_contracted(&prev, &cprev, None) {
            roughgas::theory::sonine::SonineImpurityState::Hcs(i) => Some((i.tau_tr, i.tau_rot)),
            _ => None,
        };
        g.bench_function("sweep_point_warm", |b| {
            b.iter(|| {
                let c = ct.for_sizes(p.impurity.sigma, p.host.sigma, 1.0);
                sonine_impurity_contracted(black_box(&p), &c, guess)
            })
        });
        g.bench_function("maxwellian_impurity_hcs", |b| {
            b.iter(|| roughgas::theory::impurity::impurity_hcs(black_box(&p)))
        });
    }
    // an equal-density sweep (fig2a/b, `sweep --mass-law`): the pair's table from the
    // mass-symbolic one (sonine.md §9.1), then contracted and solved
    {
        let sym =
            roughgas::theory::sonine::MassSymbolicTable::derive(&p.impurity, &p.host, &p.pair12)
                .unwrap();
        g.bench_function("derive_mass_symbolic_table", |b| {
            b.iter(|| {
                roughgas::theory::sonine::MassSymbolicTable::derive(
                    black_box(&p.impurity),
                    &p.host,
                    &p.pair12,
                )
            })
        });
        g.bench_function("mass_symbolic_table_for", |b| {
            b.iter(|| sym.table_for(black_box(&p.impurity), &p.host, 1.0))
        });
        // the host-contracted table symbolic in the mass ratio (eqs. 9.12-9.14): made once per
        // host, interpolated per point
        let mc =
            roughgas::theory::sonine::MassContracted::new(&sym, &host, &p.host, Level::Quadratic)
                .unwrap();
        g.bench_function("derive_mass_contracted_Quadratic", |b| {
            b.iter(|| {
                roughgas::theory::sonine::MassContracted::new(
                    black_box(&sym),
                    &host,
                    &p.host,
                    Level::Quadratic,
                )
            })
        });
        g.bench_function("mass_contracted_at_Quadratic", |b| {
            b.iter(|| mc.at(black_box(&p.impurity), &p.host, 1.0))
        });
        for level in [Level::Linear, Level::Quadratic] {
            let cache = roughgas::theory::sonine::SweepCache::new(&p, level, true, false, true);
            g.bench_function(format!("point_equal_density_sweep_{level:?}"), |b| {
                b.iter(|| cache.point(black_box(&p)))
            });
            // the same in CPU seconds of this thread (the machine is shared: wall time counts
            // the other jobs' turns too)
            g.bench_function(format!("cpu_point_equal_density_sweep_{level:?}"), |b| {
                b.iter_custom(|n| cpu(n, || cache.point(black_box(&p))))
            });
            // the route before eqs. 9.12-9.14: the full table interpolated (9.10), contracted
            // (9.4), then the reduced route
            let h = *sonine_host_with_table(&p, &ht, level).hcs().unwrap();
            g.bench_function(
                format!("cpu_point_equal_density_via_full_table_{level:?}"),
                |b| {
                    b.iter_custom(|n| {
                        cpu(n, || {
                            let t = sym.table_for(black_box(&p.impurity), &p.host, 1.0);
                            sonine_impurity_contracted(
                                &p,
                                &HostContracted::new(&t, &h, level),
                                None,
                            )
                        })
                    })
                },
            );
            // a size sweep at fixed mass (host and pair's table contracted once)
            let fixed = roughgas::theory::sonine::SweepCache::new(&p, level, true, true, false);
            g.bench_function(format!("cpu_point_size_sweep_fixed_mass_{level:?}"), |b| {
                b.iter_custom(|n| cpu(n, || fixed.point(black_box(&p))))
            });
        }
        // a size sweep at fixed mass through the sweep's cache (host, pair table contracted
        // once; each point rescales it, eq. 3.12, and solves by the reduced route)
        let fixed =
            roughgas::theory::sonine::SweepCache::new(&p, Level::Quadratic, true, true, false);
        let q = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.6).unwrap();
        g.bench_function("point_size_sweep_fixed_mass_cache_Quadratic", |b| {
            b.iter(|| fixed.point(black_box(&q)))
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

/// CPU time of this thread for `n` calls of `f` (`CLOCK_THREAD_CPUTIME_ID`).
fn cpu<T>(n: u64, mut f: impl FnMut() -> T) -> std::time::Duration {
    let now = || {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes the timespec it is given
        unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
        std::time::Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
    };
    let t0 = now();
    for _ in 0..n {
        black_box(f());
    }
    now() - t0
}

criterion_group!(benches, bench);
criterion_main!(benches);
