//! The sixth-degree cumulants of the host's HCS measured by a minimal direct simulation (the
//! project's DSMC reports only a20, a02, a11, b): derivations/sonine.md §8.2.
//!
//! A homogeneous host gas of N hard spheres, Bird's no-time-counter selection (a random pair,
//! a random sigma_hat, accepted with probability (g.sigma_hat)+/g_max), the project's one
//! collision rule ([`roughgas::collision::PairRule`]); velocities and spins rescaled together
//! now and then (the rule is linear, so the scaled state is unchanged). After `--relax`
//! collisions per particle the moments of c = v/sqrt(2T/m), w = omega/sqrt(2T^rot/I) are
//! sampled once per collision per particle and turned into the cumulants of eqs. 2.5 and 2.10;
//! error bars from 20 batch means. The fourth-degree cumulants and theta are there to compare
//! with the project's DSMC (a check of this simulation).
//!
//! `cargo run --release --example sonine_sixth_moments -- ALPHA [N] [COLLISIONS] [RELAX] [SEED]`
//! (beta = -0.5, kappa = 2/5; defaults N = 20000, 1500, 300, 1).

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::{PairCoefficients, Species};

const NAMES: [&str; 11] = [
    "theta", "a20", "a02", "a11", "b", "a30", "a03", "a21", "a12", "bc", "bw",
];

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| {
            s.parse()
                .expect("arguments: ALPHA [N] [COLLISIONS] [RELAX] [SEED]")
        })
        .collect();
    let alpha = *args.first().expect("ALPHA");
    let n = args.get(1).copied().unwrap_or(20000.0) as usize;
    let total = args.get(2).copied().unwrap_or(1500.0);
    let relax = args.get(3).copied().unwrap_or(300.0);
    let seed = args.get(4).copied().unwrap_or(1.0) as u64;
    let host = Species::new("2", 1.0, 1.0, 0.4).unwrap();
    let rule = PairRule::new(
        &host,
        &host,
        &PairCoefficients::new("22", alpha, -0.5).unwrap(),
    );
    let inertia = host.inertia();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut g = || <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng);
    let mut v: Vec<Vec3> = (0..n).map(|_| Vec3::new(g(), g(), g())).collect();
    let ws = (1.0 / inertia).sqrt();
    let mut om: Vec<Vec3> = (0..n)
        .map(|_| Vec3::new(ws * g(), ws * g(), ws * g()))
        .collect();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed);
    let mut gmax = 6.0f64;
    let mut collisions = 0u64;
    let mut samples: Vec<[f64; 11]> = Vec::new();
    let mut next_sample = relax;
    while (2.0 * collisions as f64 / n as f64) < total {
        let i = rng.random_range(0..n);
        let mut j = rng.random_range(0..n - 1);
        if j >= i {
            j += 1;
        }
        let sh = Vec3::new(
            <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng),
            <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng),
            <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng),
        )
        .normalize();
        let gn = sh.dot(&(v[i] - v[j]));
        if gn > gmax {
            gmax = gn;
        }
        if gn <= 0.0 || rng.random::<f64>() * gmax > gn {
            continue;
        }
        let (mut vi, mut wi, mut vj, mut wj) = (v[i], om[i], v[j], om[j]);
        rule.collide(&sh, &mut vi, &mut wi, &mut vj, &mut wj);
        (v[i], om[i], v[j], om[j]) = (vi, wi, vj, wj);
        collisions += 1;
        let s = 2.0 * collisions as f64 / n as f64;
        if collisions % (n as u64) == 0 {
            // remove the (round-off) flow velocity, which the rescaling would amplify, and
            // rescale v and omega by the same factor (scaled state unchanged)
            let u = v.iter().fold(Vec3::zeros(), |a, x| a + x) / n as f64;
            v.iter_mut().for_each(|x| *x -= u);
            let t = v.iter().map(|x| x.norm_squared()).sum::<f64>() / (3.0 * n as f64);
            let f = 1.0 / t.sqrt();
            v.iter_mut().for_each(|x| *x *= f);
            om.iter_mut().for_each(|x| *x *= f);
            // gmax stays: it bounds g at temperatures >= the rescaled one
        }
        if s >= next_sample {
            samples.push(measure(&v, &om, inertia));
            next_sample += 1.0;
        }
    }
    let nb = 20;
    assert!(
        samples.len() >= 2 * nb,
        "run longer: at least 40 samples after RELAX"
    );
    let per = samples.len() / nb;
    println!(
        "alpha {alpha}, beta -0.5, kappa 0.4: N {n}, {total} collisions per particle, {} samples after {relax}",
        samples.len()
    );
    for (k, name) in NAMES.iter().enumerate() {
        let batch: Vec<f64> = (0..nb)
            .map(|b| {
                samples[b * per..(b + 1) * per]
                    .iter()
                    .map(|r| r[k])
                    .sum::<f64>()
                    / per as f64
            })
            .collect();
        let mean = batch.iter().sum::<f64>() / nb as f64;
        let var = batch.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (nb - 1) as f64;
        println!("   {name:6} {mean:+.5} +- {:.5}", (var / nb as f64).sqrt());
    }
}

/// theta and the cumulants of eqs. 2.5, 2.10 from the particles.
fn measure(v: &[Vec3], om: &[Vec3], inertia: f64) -> [f64; 11] {
    let n = v.len() as f64;
    let u = v.iter().fold(Vec3::zeros(), |a, x| a + x) / n;
    let ttr = v.iter().map(|x| (x - u).norm_squared()).sum::<f64>() / (3.0 * n);
    let trot = inertia * om.iter().map(|x| x.norm_squared()).sum::<f64>() / (3.0 * n);
    let (sc, sw) = ((2.0 * ttr).sqrt(), (2.0 * trot / inertia).sqrt());
    let mut m = [0.0; 10];
    for (x, w) in v.iter().zip(om) {
        let c = (x - u) / sc;
        let w = w / sw;
        let (c2, w2, cw) = (c.norm_squared(), w.norm_squared(), c.dot(&w));
        let bb = cw * cw - c2 * w2 / 3.0;
        let t = [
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
        ];
        for k in 0..10 {
            m[k] += t[k] / n;
        }
    }
    let a20 = 4.0 / 15.0 * m[0] - 1.0;
    let a02 = 4.0 / 15.0 * m[1] - 1.0;
    let a11 = 4.0 / 9.0 * m[2] - 1.0;
    let b = 0.8 * m[3];
    // eq. 2.10 inverted
    [
        trot / ttr,
        a20,
        a02,
        a11,
        b,
        1.0 + 3.0 * a20 - 8.0 / 105.0 * m[4],
        1.0 + 3.0 * a02 - 8.0 / 105.0 * m[5],
        1.0 + a20 + 2.0 * a11 - 8.0 / 45.0 * m[6],
        1.0 + a02 + 2.0 * a11 - 8.0 / 45.0 * m[7],
        b - 8.0 / 35.0 * m[8],
        b - 8.0 / 35.0 * m[9],
    ]
}
