//! The Sonine engine for hard disks (d_t = 2, d_r = 1; derivations/sonine.md §11) against a Monte
//! Carlo evaluation of the 2D collision integral (eq. 11.8): Maxwellian samples of disks in the
//! plane z = 0 (v = (v_x, v_y, 0), omega = (0, 0, omega_z)), sigma_hat uniform on the unit circle
//! of that plane, the project's `PairRule::collide`, importance weights = the 2D Sonine factors
//! written here from the conventions (S1, S2 with d/2 in place of 3/2). The engine derives in
//! another plane (x-z with the spin along y, eq. 11.1), so the check also tests the rule's
//! rotation invariance. Until the 2D Maxwellian rates of `theory::rates` exist, the level-0
//! (cumulant-free) terms are checked here against the same Monte Carlo with unit weights.
//! Tolerance: 4 standard errors, and the test asserts that 4 SE < 2 % of every checked value
//! (so an engine off by 2 % fails).

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::{Dimension, PairCoefficients, Species};
use roughgas::theory::sonine::engine::{C2, C2W2, C4, NPSI, W2, W4};
use roughgas::theory::sonine::{Cumulants, Level, MomentTable, PairTemps};
use std::f64::consts::PI;

/// The 2D Sonine polynomials (conventions.md, general dimension): S1(x) = d/2 - x,
/// S2(x) = x^2/2 - (d+2) x/2 + d(d+2)/8, with d = 2 for c^2 and d = 1 for w^2.
fn s1(x: f64, d: f64) -> f64 {
    d / 2.0 - x
}
fn s2(x: f64, d: f64) -> f64 {
    0.5 * x * x - 0.5 * (d + 2.0) * x + d * (d + 2.0) / 8.0
}
fn factor(c2: f64, w2: f64, a: &Cumulants) -> f64 {
    1.0 + a.a20 * s2(c2, 2.0) + a.a02 * s2(w2, 1.0) + a.a11 * s1(c2, 2.0) * s1(w2, 1.0)
}
/// The moments of eq. 2.6 for disks (no B: b vanishes identically).
fn psis(c2: f64, w2: f64) -> [f64; NPSI] {
    [c2, w2, c2 * c2, w2 * w2, c2 * w2, 0.0]
}

/// (mean, standard error) per moment.
type Estimates = [(f64, f64); NPSI];

fn normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng)
}
fn planar(rng: &mut Xoshiro256PlusPlus, sd: f64) -> Vec3 {
    Vec3::new(sd * normal(rng), sd * normal(rng), 0.0)
}
fn spin(rng: &mut Xoshiro256PlusPlus, sd: f64) -> Vec3 {
    Vec3::new(0.0, 0.0, sd * normal(rng))
}

/// (mean, standard error) of every production, with the Sonine weights of `ci`, `cj`
/// (`weighted`) and with unit weights (`maxwell`, the level-0 terms), from the same samples.
#[allow(clippy::too_many_arguments)]
fn monte_carlo(
    si: &Species,
    sj: &Species,
    pair: &PairCoefficients,
    nj: f64,
    t: &PairTemps,
    ci: &Cumulants,
    cj: &Cumulants,
    n: usize,
    seed: u64,
) -> (Estimates, Estimates) {
    let rule = PairRule::new(si, sj, pair);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let (sv_i, sv_j) = ((t.ti_tr / si.mass).sqrt(), (t.tj_tr / sj.mass).sqrt());
    let (sw_i, sw_j) = (
        (t.ti_rot / si.inertia()).sqrt(),
        (t.tj_rot / sj.inertia()).sqrt(),
    );
    let mut acc = [[0.0; NPSI]; 4]; // sums and sums of squares, weighted and unit
    for _ in 0..n {
        let (mut vi, mut wi) = (planar(&mut rng, sv_i), spin(&mut rng, sw_i));
        let (mut vj, mut wj) = (planar(&mut rng, sv_j), spin(&mut rng, sw_j));
        // sigma_hat uniform on the circle; E[Theta(g.s) h(s)] = E[h(sign(g.s) s)]/2
        let mut sh = planar(&mut rng, 1.0).normalize();
        let mut gn = sh.dot(&(vi - vj));
        if gn < 0.0 {
            sh = -sh;
            gn = -gn;
        }
        let c2 = |v: &Vec3, s: f64| v.norm_squared() / (2.0 * s * s);
        let (ci2, wi2) = (c2(&vi, sv_i), c2(&wi, sw_i));
        let wgt = factor(ci2, wi2, ci) * factor(c2(&vj, sv_j), c2(&wj, sw_j), cj);
        let before = psis(ci2, wi2);
        rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
        assert!(vi.z == 0.0 && wi.x == 0.0 && wi.y == 0.0, "left the plane");
        let after = psis(c2(&vi, sv_i), c2(&wi, sw_i));
        for k in 0..NPSI {
            let x = gn * (after[k] - before[k]);
            acc[0][k] += wgt * x;
            acc[1][k] += wgt * x * wgt * x;
            acc[2][k] += x;
            acc[3][k] += x * x;
        }
    }
    // the 2D prefactor n_j sigma_ij |S^1| = n_j sigma_ij 2 pi, times the 1/2 of the hemispheres
    let sigma_ij = 0.5 * (si.sigma + sj.sigma);
    let f = nj * sigma_ij * 2.0 * PI * 0.5;
    let stat = |s: &[f64; NPSI], q: &[f64; NPSI]| -> Estimates {
        std::array::from_fn(|k| {
            let m = s[k] / n as f64;
            let var = q[k] / n as f64 - m * m;
            (f * m, f * (var / n as f64).sqrt())
        })
    };
    (stat(&acc[0], &acc[1]), stat(&acc[2], &acc[3]))
}

fn assert_within(label: &str, exact: &[f64; NPSI], mc: &Estimates, rows: &[usize]) {
    for &k in rows {
        let (m, se) = mc[k];
        eprintln!(
            "{label} psi {k}: engine {:.6} MC {m:.6} +- {se:.6} ({:.2} %)",
            exact[k],
            100.0 * se / exact[k].abs()
        );
        assert!(
            (exact[k] - m).abs() <= 4.0 * se,
            "{label} psi {k}: engine {} vs MC {m} +- {se}",
            exact[k]
        );
        assert!(
            4.0 * se < 0.02 * exact[k].abs(),
            "{label} psi {k}: MC too noisy to detect 2 % ({m} +- {se}, engine {})",
            exact[k]
        );
    }
}

/// Engine against Monte Carlo at one disk scene; `inject` multiplies the engine's values (1.0 in
/// the suite; 1.02 / 0.98 by hand make the test fail, as recorded in sonine.md §11).
fn check(si: Species, sj: Species, pair: PairCoefficients, t: PairTemps, n: usize, seed: u64) {
    let inject = 1.0;
    let ci = Cumulants {
        a20: 0.1,
        a02: 0.15,
        a11: 0.1,
        b: 0.0,
    };
    let cj = Cumulants {
        a20: -0.05,
        a02: 0.12,
        a11: 0.08,
        b: 0.0,
    };
    let table = MomentTable::derive_in(Dimension::Two, &si, &sj, &pair, 1.3);
    assert_eq!(table.dimension(), Dimension::Two);
    let tv = table.terms(&t);
    let exact = tv
        .productions(&ci, &cj, Level::Quadratic)
        .map(|x| x * inject);
    let level0: [f64; NPSI] = std::array::from_fn(|k| tv.v[k][0] * inject);
    let (mc, mc0) = monte_carlo(&si, &sj, &pair, 1.3, &t, &ci, &cj, n, seed);
    // B does not exist for disks: its row is identically zero
    assert!(tv.v[5].iter().all(|&x| x == 0.0), "{:?}", tv.v[5]);
    let rows = [C2, W2, C4, W4, C2W2];
    assert_within("Sonine", &exact, &mc, &rows);
    assert_within("Maxwellian (level 0)", &level0, &mc0, &rows);
}

#[test]
fn disk_productions_agree_with_monte_carlo_unequal_species() {
    let si = Species::new_in(Dimension::Two, "i", 2.5, 1.4, 0.5).unwrap();
    let sj = Species::new_in(Dimension::Two, "j", 1.0, 1.0, 0.9).unwrap();
    let pair = PairCoefficients::new("ij", 0.8, 0.3).unwrap();
    let t = PairTemps {
        ti_tr: 1.7,
        ti_rot: 0.6,
        tj_tr: 1.0,
        tj_rot: 0.4,
    };
    check(si, sj, pair, t, 50_000_000, 1);
}

#[test]
fn disk_productions_agree_with_monte_carlo_light_rough() {
    let si = Species::new_in(Dimension::Two, "i", 0.3, 0.6, 1.0).unwrap();
    let sj = Species::new_in(Dimension::Two, "j", 1.0, 1.0, 0.5).unwrap();
    let pair = PairCoefficients::new("ij", 0.6, -0.5).unwrap();
    let t = PairTemps {
        ti_tr: 2.5,
        ti_rot: 2.0,
        tj_tr: 1.0,
        tj_rot: 0.5,
    };
    check(si, sj, pair, t, 20_000_000, 2);
}
