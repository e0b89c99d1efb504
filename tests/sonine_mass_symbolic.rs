//! The impurity-host table symbolic in the mass ratio (derivations/sonine.md §9.1, eqs.
//! 9.9-9.11) against the per-mass derivation from the rule, at random masses, kappas, alpha,
//! beta, diameters and temperatures; and the Sonine HCS from it against the per-point one.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::model::{ImpurityProblem, PairCoefficients, Species};
use roughgas::theory::sonine::engine::{NPSI, NTERM};
use roughgas::theory::sonine::host::host_table;
use roughgas::theory::sonine::{
    sonine_hcs_with_tables, Level, MassSymbolicTable, MomentTable, PairTemps, SonineImpurityState,
    SweepCache,
};

#[test]
fn mass_symbolic_table_is_the_derived_table_at_random_masses() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(919);
    for _ in 0..2 {
        let ki = rng.random_range(0.1..0.66);
        let kj = rng.random_range(0.1..0.66);
        let pair = PairCoefficients::new(
            "ij",
            rng.random_range(0.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .unwrap();
        let unit = |kappa: f64| Species::new("x", 1.0, 1.0, kappa).unwrap();
        let sym = MassSymbolicTable::derive(&unit(ki), &unit(kj), &pair)
            .expect("the degree check of eq. 9.11 holds");
        for _ in 0..4 {
            let si = Species::new(
                "i",
                10f64.powf(rng.random_range(-2.0..2.0)),
                10f64.powf(rng.random_range(-0.5..0.5)),
                ki,
            )
            .unwrap();
            let sj = Species::new("j", 10f64.powf(rng.random_range(-1.0..1.0)), 1.0, kj).unwrap();
            let nj = rng.random_range(0.5..2.0);
            assert!(sym.serves(&si, &sj, &pair));
            let want = MomentTable::derive(&si, &sj, &pair, nj);
            let got = sym.table_for(&si, &sj, nj);
            for _ in 0..3 {
                let t = PairTemps {
                    ti_tr: 10f64.powf(rng.random_range(-1.0..1.0)),
                    ti_rot: 10f64.powf(rng.random_range(-1.0..1.0)),
                    tj_tr: 10f64.powf(rng.random_range(-1.0..1.0)),
                    tj_rot: 10f64.powf(rng.random_range(-1.0..1.0)),
                };
                let (a, b) = (want.terms(&t), got.terms(&t));
                for psi in 0..NPSI {
                    // relative to the row's largest term: a term that cancels to nearly zero is
                    // known only to the row's rounding in either route
                    let scale = (0..NTERM).fold(0.0f64, |m, k| m.max(a.v[psi][k].abs()));
                    for k in 0..NTERM {
                        let d = (a.v[psi][k] - b.v[psi][k]).abs();
                        assert!(
                            d <= 1e-10 * scale,
                            "M_i {} psi {psi} term {k}: {} vs {} (scale {scale})",
                            si.mass / (si.mass + sj.mass),
                            a.v[psi][k],
                            b.v[psi][k]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn equal_density_sweep_from_the_mass_symbolic_table_is_the_per_point_answer() {
    // fig2a's scenes (kappa 2/5, beta -0.5, alpha 0.9, m1/m2 = S^3)
    let base = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    let ht = host_table(&base);
    let sym = MassSymbolicTable::derive(&base.impurity, &base.host, &base.pair12).unwrap();
    let caches = [Level::Linear, Level::Quadratic]
        .map(|level| SweepCache::new(&base, level, true, false, true));
    for s in [0.3, 0.5, 0.8, 1.25, 1.5, 2.5] {
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s * s * s, s).unwrap();
        let it = sym.table_for(&p.impurity, &p.host, 1.0);
        for level in [Level::Linear, Level::Quadratic] {
            let want = roughgas::theory::sonine::sonine_hcs_with_host_table(&p, &ht, level);
            let got = sonine_hcs_with_tables(&p, &ht, Some(&it), level);
            // and the sweep's whole route (host once, mass-symbolic table, reduced solve)
            let cached = caches[(level == Level::Quadratic) as usize].point(&p);
            assert_eq!(
                cached.host, want.host,
                "S {s}: the host is the per-point host"
            );
            for got in [got, cached] {
                match (&got.impurity, &want.impurity) {
                    (SonineImpurityState::Hcs(g), SonineImpurityState::Hcs(w)) => {
                        for (x, y) in [(g.tau_tr, w.tau_tr), (g.tau_rot, w.tau_rot)] {
                            assert!((x - y).abs() <= 1e-10 * y.abs(), "S {s}: {g:?} vs {w:?}");
                        }
                        let scale = w.cumulants.max_abs().max(1e-3);
                        for (x, y) in g.cumulants.to_array().iter().zip(w.cumulants.to_array()) {
                            assert!((x - y).abs() <= 1e-10 * scale, "S {s}: {g:?} vs {w:?}");
                        }
                    }
                    (g, w) => assert_eq!(
                        std::mem::discriminant(g),
                        std::mem::discriminant(w),
                        "S {s}: {g:?} vs {w:?}"
                    ),
                }
            }
        }
    }
}
