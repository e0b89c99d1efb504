//! Monte Carlo check of the production rates of disks derived for general dimension
//! (derivations/production-rates.md §3.2, eqs. 3.23-3.24, d_t = 2, d_r = 1): Maxwellian pairs in
//! the plane (spins along z) are sampled, collided with the project's one collision rule
//! (eq. 2.5, embedded as in eq. 2.10) and weighted by the collision rate
//! `Theta(g.sigma_hat) g.sigma_hat` over the unit circle (eq. 3.1 in two dimensions).

mod common;

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::model::Dimension;
use roughgas::theory::{PairRates, Temperatures};
use roughgas::{PairCoefficients, Species};
use std::f64::consts::PI;

struct Mc {
    tr: (f64, f64),
    rot: (f64, f64),
}

/// MC estimate (mean, stderr) of xi_ij^tr and xi_ij^rot of disks with n_j = 1.
fn mc_rates(
    si: &Species,
    sj: &Species,
    pair: &PairCoefficients,
    ti: Temperatures,
    tj: Temperatures,
    samples: usize,
    seed: u64,
) -> Mc {
    let rule = PairRule::new(si, sj, pair);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let plane = |rng: &mut Xoshiro256PlusPlus, s: f64| {
        let (a, b): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
        Vec3::new(s * a, s * b, 0.0)
    };
    let spin = |rng: &mut Xoshiro256PlusPlus, s: f64| {
        let c: f64 = StandardNormal.sample(rng);
        Vec3::new(0.0, 0.0, s * c)
    };
    // T^tr = m <v^2>/2 (two components), T^rot = I <omega_z^2> (one): per-component variances
    let (svi, svj) = ((ti.tr / si.mass).sqrt(), (tj.tr / sj.mass).sqrt());
    let (swi, swj) = (
        (ti.rot / si.inertia()).sqrt(),
        (tj.rot / sj.inertia()).sqrt(),
    );
    let sigma_ij = 0.5 * (si.sigma + sj.sigma);
    let (mut st, mut st2, mut sr, mut sr2) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..samples {
        let mut vi = plane(&mut rng, svi);
        let mut vj = plane(&mut rng, svj);
        let mut wi = spin(&mut rng, swi);
        let mut wj = spin(&mut rng, swj);
        let phi = rng.random::<f64>() * 2.0 * PI;
        let s = Vec3::new(phi.cos(), phi.sin(), 0.0);
        let gn = s.dot(&(vi - vj));
        if gn <= 0.0 {
            continue;
        }
        let (e_tr0, e_rot0) = (
            0.5 * si.mass * vi.norm_squared(),
            0.5 * si.inertia() * wi.norm_squared(),
        );
        rule.collide(&s, &mut vi, &mut wi, &mut vj, &mut wj);
        let (e_tr1, e_rot1) = (
            0.5 * si.mass * vi.norm_squared(),
            0.5 * si.inertia() * wi.norm_squared(),
        );
        // (d/dt)(d/2 n_i T_i) = n_i n_j sigma_ij^{d_t-1} |S^1| <Theta g_n dE> (eq. 3.1, |S^1| = 2 pi):
        // xi^tr = -(2/2) sigma_ij 2 pi <..>/T^tr, xi^rot = -(2/1) sigma_ij 2 pi <..>/T^rot
        let f = -sigma_ij * 2.0 * PI * gn;
        let xt = f * (e_tr1 - e_tr0) / ti.tr;
        let xr = 2.0 * f * (e_rot1 - e_rot0) / ti.rot;
        st += xt;
        st2 += xt * xt;
        sr += xr;
        sr2 += xr * xr;
    }
    let n = samples as f64;
    let ms = |s: f64, s2: f64| (s / n, ((s2 / n - (s / n).powi(2)) / (n - 1.0)).sqrt());
    Mc {
        tr: ms(st, st2),
        rot: ms(sr, sr2),
    }
}

/// Standard errors in the window of each comparison.
const K: f64 = 4.0;

fn check(
    si: Species,
    sj: Species,
    pair: PairCoefficients,
    ti: Temperatures,
    tj: Temperatures,
    seed: u64,
) {
    let exact = PairRates::in_dimension(Dimension::Two, &si, &sj, &pair, 1.0).rates(ti, tj);
    // power: a 2 % error of the rates' scale moves z by 2K (tests/common/mc.rs)
    common::mc::assert_rates_by_mc(
        (exact.tr, exact.rot),
        K,
        300_000,
        seed,
        |n, seed| {
            let mc = mc_rates(&si, &sj, &pair, ti, tj, n, seed);
            (mc.tr, mc.rot)
        },
        &format!("{si:?} {sj:?} {pair:?} {ti:?} {tj:?}"),
    );
}

fn disk(mass: f64, sigma: f64, kappa: f64) -> Species {
    Species::new_in(Dimension::Two, "1", mass, sigma, kappa).unwrap()
}

#[test]
fn derived_disk_rates_match_monte_carlo_of_the_rule() {
    let cases = [
        (
            disk(1.0, 1.0, 0.5),
            disk(1.0, 1.0, 0.5),
            (0.9, -0.5),
            (1.0, 1.3),
            (1.0, 1.3),
        ),
        (
            disk(2.7, 1.4, 0.2),
            disk(1.0, 1.0, 0.9),
            (0.7, 0.3),
            (1.8, 0.6),
            (1.0, 2.2),
        ),
        (
            disk(0.3, 0.6, 1.0),
            disk(1.0, 1.0, 0.1),
            (0.5, 0.9),
            (0.4, 3.0),
            (1.0, 0.5),
        ),
    ];
    for (k, (si, sj, (a, b), (tit, tir), (tjt, tjr))) in cases.into_iter().enumerate() {
        let pair = PairCoefficients { alpha: a, beta: b };
        let ti = Temperatures { tr: tit, rot: tir };
        let tj = Temperatures { tr: tjt, rot: tjr };
        check(si, sj, pair, ti, tj, 300 + k as u64);
        check(sj, si, pair, tj, ti, 400 + k as u64);
    }
}
