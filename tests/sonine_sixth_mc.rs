//! The sixth-degree productions of the extended engine (derivations/sonine.md eq. 3.13) against a
//! Monte Carlo evaluation of the collision integral at nonzero sixth-degree cumulants of both
//! species: Maxwellian samples, importance weights `1 + phi_i + phi_j` (the linear table's
//! weight: eq. 3.13 drops `phi_i phi_j`), random sigma_hat, the project's collision rule.
//! Tolerance 4 standard errors; the sample size is such that a 2 % error fails (asserted), and
//! the sixth-degree cumulants' own contribution is asserted to exceed 4 SE (so a wrong sixth-
//! degree coefficient is visible).

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::{PairCoefficients, Species};
use roughgas::theory::sonine::sixth::{Form, SixthTable};
use std::f64::consts::PI;

const N: usize = 12;

fn s1(x: f64) -> f64 {
    1.5 - x
}
fn s2(x: f64) -> f64 {
    0.5 * x * x - 2.5 * x + 15.0 / 8.0
}
fn s3(x: f64) -> f64 {
    -x * x * x / 6.0 + 1.75 * x * x - 35.0 / 8.0 * x + 35.0 / 16.0
}
/// phi_k of eqs. 2.1 and 2.7, written out independently of the engine.
fn phis(c: &Vec3, w: &Vec3) -> [f64; 10] {
    let (c2, w2, cw) = (c.norm_squared(), w.norm_squared(), c.dot(w));
    let bb = cw * cw - c2 * w2 / 3.0;
    [
        s2(c2),
        s2(w2),
        s1(c2) * s1(w2),
        bb,
        s3(c2),
        s3(w2),
        s2(c2) * s1(w2),
        s1(c2) * s2(w2),
        bb * (3.5 - c2),
        bb * (3.5 - w2),
    ]
}
/// psi of eq. 2.9.
fn psis(c: &Vec3, w: &Vec3) -> [f64; N] {
    let (c2, w2, cw) = (c.norm_squared(), w.norm_squared(), c.dot(w));
    let bb = cw * cw - c2 * w2 / 3.0;
    [
        c2,
        w2,
        c2 * c2,
        w2 * w2,
        c2 * w2,
        bb,
        c2 * c2 * c2,
        w2 * w2 * w2,
        c2 * c2 * w2,
        c2 * w2 * w2,
        bb * c2,
        bb * w2,
    ]
}
fn weight(c: &Vec3, w: &Vec3, a: &[f64; 10]) -> f64 {
    phis(c, w).iter().zip(a).map(|(p, a)| p * a).sum()
}

fn gauss3(rng: &mut Xoshiro256PlusPlus, sd: f64) -> Vec3 {
    let mut g = || <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng);
    Vec3::new(sd * g(), sd * g(), sd * g())
}

struct Scene {
    si: Species,
    sj: Species,
    pair: PairCoefficients,
    t: [f64; 4],
}

/// (mean, standard error) of every production.
/// Weight: the linear table's `1 + phi_i + phi_j`.
fn monte_carlo(s: &Scene, ai: &[f64; 10], aj: &[f64; 10], n: usize, seed: u64) -> Vec<(f64, f64)> {
    let rule = PairRule::new(&s.si, &s.sj, &s.pair);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let sd = [
        (s.t[0] / s.si.mass).sqrt(),
        (s.t[1] / s.si.inertia()).sqrt(),
        (s.t[2] / s.sj.mass).sqrt(),
        (s.t[3] / s.sj.inertia()).sqrt(),
    ];
    let (mut m1, mut m2) = ([0.0; N], [0.0; N]);
    for _ in 0..n {
        let (mut vi, mut wi) = (gauss3(&mut rng, sd[0]), gauss3(&mut rng, sd[1]));
        let (mut vj, mut wj) = (gauss3(&mut rng, sd[2]), gauss3(&mut rng, sd[3]));
        let mut sh = gauss3(&mut rng, 1.0).normalize();
        let mut gn = sh.dot(&(vi - vj));
        if gn < 0.0 {
            sh = -sh;
            gn = -gn;
        }
        let sc = |v: &Vec3, s: f64| v / (s * 2f64.sqrt());
        let (ci, cwi) = (sc(&vi, sd[0]), sc(&wi, sd[1]));
        let (fi, fj) = (
            weight(&ci, &cwi, ai),
            weight(&sc(&vj, sd[2]), &sc(&wj, sd[3]), aj),
        );
        let wt = gn * (1.0 + fi + fj);
        let before = psis(&ci, &cwi);
        rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
        let after = psis(&sc(&vi, sd[0]), &sc(&wi, sd[1]));
        for k in 0..N {
            let x = wt * (after[k] - before[k]);
            m1[k] += x;
            m2[k] += x * x;
        }
    }
    let sigma_ij = 0.5 * (s.si.sigma + s.sj.sigma);
    let f = 1.3 * sigma_ij * sigma_ij * 4.0 * PI * 0.5;
    (0..N)
        .map(|k| {
            let m = m1[k] / n as f64;
            let var = m2[k] / n as f64 - m * m;
            (f * m, f * (var / n as f64).sqrt())
        })
        .collect()
}

/// Engine productions (and the part due to the sixth-degree cumulants alone).
/// Engine productions (linear table) and the part due to the sixth-degree cumulants alone.
fn engine(s: &Scene, ai: &[f64; 10], aj: &[f64; 10]) -> (Vec<f64>, Vec<f64>) {
    let table = SixthTable::derive(&s.si, &s.sj, &s.pair, 1.3, Form::Sixth);
    let tv = table.terms(s.t[0], s.t[1], s.t[2], s.t[3]);
    let six =
        |a: &[f64; 10]| -> Vec<f64> { (0..10).map(|k| if k < 4 { 0.0 } else { a[k] }).collect() };
    let full: Vec<f64> = (0..N).map(|r| tv.production(r, ai, aj, 1.0)).collect();
    let sixth = (0..N)
        .map(|r| tv.production(r, &six(ai), &six(aj), 1.0) - tv.v[r][0])
        .collect();
    (full, sixth)
}

const AI: [f64; 10] = [0.05, 0.1, 0.05, -0.1, -0.08, 0.12, 0.1, -0.1, 0.08, -0.1];
const AJ: [f64; 10] = [-0.03, 0.08, 0.04, 0.06, 0.06, -0.1, -0.08, 0.1, -0.06, 0.08];

fn check(s: Scene, n: usize, seed: u64, sharp: &[usize]) {
    let (exact, sixth) = engine(&s, &AI, &AJ);
    let mc = monte_carlo(&s, &AI, &AJ, n, seed);
    for k in 0..N {
        eprintln!(
            "psi {k}: engine {:.6} (sixth-degree part {:.6}) MC {:.6} +- {:.6} ({:.2} %)",
            exact[k],
            sixth[k],
            mc[k].0,
            mc[k].1,
            100.0 * mc[k].1 / exact[k].abs()
        );
    }
    for k in 0..N {
        let (m, se) = mc[k];
        assert!(
            (exact[k] - m).abs() <= 4.0 * se,
            "psi {k}: engine {} vs MC {m} +- {se}",
            exact[k]
        );
    }
    for &k in sharp {
        let (m, se) = mc[k];
        assert!(
            4.0 * se < 0.02 * exact[k].abs(),
            "psi {k}: MC too noisy to detect 2 % ({m} +- {se}, engine {})",
            exact[k]
        );
        assert!(
            sixth[k].abs() > 4.0 * se,
            "psi {k}: the sixth-degree cumulants' part {} is below 4 SE {se}",
            sixth[k]
        );
    }
}

#[test]
fn sixth_degree_productions_agree_with_monte_carlo() {
    let s = Scene {
        si: Species::new("i", 2.5, 1.4, 0.4).unwrap(),
        sj: Species::new("j", 1.0, 1.0, 0.25).unwrap(),
        pair: PairCoefficients::new("ij", 0.8, 0.3).unwrap(),
        t: [1.7, 0.6, 1.0, 0.4],
    };
    check(s, 40_000_000, 11, &[2, 3, 4, 8, 9]);
}

/// The same at 2e8 samples, sharp also for `c^6`, `w^6` and `B c^2` (about a minute).
#[test]
#[ignore]
fn sixth_degree_productions_agree_with_monte_carlo_long() {
    let s = Scene {
        si: Species::new("i", 0.3, 0.6, 0.6).unwrap(),
        sj: Species::new("j", 1.0, 1.0, 0.4).unwrap(),
        pair: PairCoefficients::new("ij", 0.6, -0.5).unwrap(),
        t: [2.5, 2.0, 1.0, 0.5],
    };
    check(s, 200_000_000, 12, &[2, 3, 4, 6, 7, 8, 9, 10]);
}
