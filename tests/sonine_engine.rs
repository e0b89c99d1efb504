//! The collisional-moment engine against the Maxwellian rates (derivations/sonine.md §3, eq. 3.10).

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::model::{PairCoefficients, Species};
use roughgas::theory::rates::{PairRates, Temperatures};
use roughgas::theory::sonine::engine::{C2, W2};
use roughgas::theory::sonine::{Cumulants, Level, MomentTable, PairTemps};

#[test]
fn maxwellian_xi_rates_are_reproduced_to_1e12() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
    let t0 = std::time::Instant::now();
    for _ in 0..4 {
        let si = Species::new(
            "i",
            10f64.powf(rng.random_range(-1.0..1.0)),
            10f64.powf(rng.random_range(-0.5..0.5)),
            rng.random_range(0.1..0.66),
        )
        .unwrap();
        let sj = Species::new(
            "j",
            10f64.powf(rng.random_range(-1.0..1.0)),
            10f64.powf(rng.random_range(-0.5..0.5)),
            rng.random_range(0.1..0.66),
        )
        .unwrap();
        let pair = PairCoefficients::new(
            "ij",
            rng.random_range(0.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .unwrap();
        let nj = rng.random_range(0.5..2.0);
        let table = MomentTable::derive(&si, &sj, &pair, nj);
        let rates = PairRates::new(&si, &sj, &pair, nj);
        for _ in 0..5 {
            let t = PairTemps {
                ti_tr: 10f64.powf(rng.random_range(-1.0..1.0)),
                ti_rot: 10f64.powf(rng.random_range(-1.0..1.0)),
                tj_tr: 10f64.powf(rng.random_range(-1.0..1.0)),
                tj_rot: 10f64.powf(rng.random_range(-1.0..1.0)),
            };
            let tv = table.terms(&t);
            let z = Cumulants::default();
            let xi_tr = -2.0 / 3.0 * tv.production(C2, &z, &z, Level::Quadratic);
            let xi_rot = -2.0 / 3.0 * tv.production(W2, &z, &z, Level::Quadratic);
            let r = rates.rates(
                Temperatures {
                    tr: t.ti_tr,
                    rot: t.ti_rot,
                },
                Temperatures {
                    tr: t.tj_tr,
                    rot: t.tj_rot,
                },
            );
            let scale = r.tr.abs().max(r.rot.abs());
            assert!(
                (xi_tr - r.tr).abs() <= 1e-12 * scale,
                "tr {xi_tr} vs {}",
                r.tr
            );
            assert!(
                (xi_rot - r.rot).abs() <= 1e-12 * scale,
                "rot {xi_rot} vs {}",
                r.rot
            );
        }
    }
    eprintln!("4 tables in {:?}", t0.elapsed());
}

#[test]
fn map_is_the_rule() {
    use roughgas::collision::PairRule;
    use roughgas::theory::sonine::map::{apply_rule, CollisionMap};
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let si = Species::new("i", 2.3, 1.7, 0.3).unwrap();
    let sj = Species::new("j", 0.4, 0.8, 0.6).unwrap();
    let pair = PairCoefficients::new("ij", 0.7, 0.2).unwrap();
    let rule = PairRule::new(&si, &sj, &pair);
    let map = CollisionMap::from_rule(&rule);
    for _ in 0..100 {
        let x: [f64; 12] = std::array::from_fn(|_| rng.random_range(-3.0..3.0));
        let (a, b) = (map.apply(&x), apply_rule(&rule, &x));
        for k in 0..12 {
            assert!(
                (a[k] - b[k]).abs() < 1e-12 * (1.0 + b[k].abs()),
                "{k}: {} vs {}",
                a[k],
                b[k]
            );
        }
    }
}

#[test]
fn table_exponents_fit_the_power_table() {
    use roughgas::theory::sonine::mpoly::PMAX;
    let si = Species::new("i", 2.3, 1.7, 0.3).unwrap();
    let sj = Species::new("j", 0.4, 0.8, 0.6).unwrap();
    let pair = PairCoefficients::new("ij", 0.7, 0.2).unwrap();
    let table = MomentTable::derive(&si, &sj, &pair, 1.0);
    let (mut lo, mut hi, mut n) = (0i8, 0i8, 0usize);
    for row in table.table.iter() {
        for p in row {
            n += p.terms.len();
            for (e, _) in &p.terms {
                lo = lo.min(*e.iter().min().unwrap());
                hi = hi.max(*e.iter().max().unwrap());
            }
        }
    }
    eprintln!("exponents {lo}..{hi}, {n} terms");
    assert!(-(lo as i32) <= PMAX as i32 && hi as i32 <= PMAX as i32);
}

#[test]
fn compiled_table_is_the_table() {
    let si = Species::new("i", 2.3, 1.7, 0.3).unwrap();
    let sj = Species::new("j", 0.4, 0.8, 0.6).unwrap();
    let pair = PairCoefficients::new("ij", 0.7, 0.2).unwrap();
    let table = MomentTable::derive(&si, &sj, &pair, 1.0);
    let t = PairTemps {
        ti_tr: 3.0,
        ti_rot: 0.2,
        tj_tr: 1.0,
        tj_rot: 7.0,
    };
    let (a, b) = (table.terms(&t), table.terms_direct(&t));
    for k in 0..a.v.len() {
        for m in 0..a.v[k].len() {
            let (x, y) = (a.v[k][m], b.v[k][m]);
            assert!(
                (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
                "{k} {m}: {x} vs {y}"
            );
        }
    }
}

/// sonine.md eq. 3.12: the scaled collision dynamics do not depend on the diameters, so the
/// table of a pair at other diameters is the same polynomials with the prefactor
/// `n_j sigma_ij^2 4 pi`: `for_sizes` of one derivation gives bit for bit what `derive` at the
/// new diameters gives, at nonzero cumulants of both species and both levels. (That the
/// unit-diameter derivation is right at any diameter is checked against the Maxwellian rates at
/// random diameters above and against Monte Carlo in sonine_engine_mc.rs.)
#[test]
fn table_at_other_diameters_is_the_same_polynomials() {
    let pair = PairCoefficients::new("ij", 0.8, -0.3).unwrap();
    let a_i = Species::new("i", 2.3, 1.7, 0.3).unwrap();
    let a_j = Species::new("j", 0.4, 0.8, 0.6).unwrap();
    let b_i = Species { sigma: 0.55, ..a_i };
    let b_j = Species { sigma: 2.1, ..a_j };
    let from_a = MomentTable::derive(&a_i, &a_j, &pair, 1.3).for_sizes(b_i.sigma, b_j.sigma, 0.7);
    let direct = MomentTable::derive(&b_i, &b_j, &pair, 0.7);
    let t = PairTemps {
        ti_tr: 1.7,
        ti_rot: 0.4,
        tj_tr: 0.9,
        tj_rot: 2.2,
    };
    let ci = Cumulants {
        a20: 0.05,
        a02: -0.2,
        a11: 0.1,
        b: 0.07,
    };
    let cj = Cumulants {
        a20: -0.03,
        a02: 0.3,
        a11: -0.05,
        b: -0.1,
    };
    for level in [Level::Linear, Level::Quadratic] {
        let p = from_a.terms(&t).productions(&ci, &cj, level);
        let q = direct.terms(&t).productions(&ci, &cj, level);
        assert_eq!(p, q, "{level:?}");
        assert!(p.iter().all(|v| v.is_finite() && *v != 0.0));
    }
    // and the prefactor is what moves: sigma_ij^2 n_j
    let same = MomentTable::derive(&a_i, &a_j, &pair, 1.3);
    let r = |s: &MomentTable| s.terms(&t).productions(&ci, &cj, Level::Quadratic)[C2];
    let ratio = r(&direct) / r(&same);
    let want = (0.7 * (0.5f64 * (0.55 + 2.1)).powi(2)) / (1.3 * (0.5f64 * (1.7 + 0.8)).powi(2));
    assert!((ratio / want - 1.0).abs() < 1e-13, "{ratio} vs {want}");
}
