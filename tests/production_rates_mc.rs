//! Monte Carlo check of the closed-form production rates (derivations/production-rates.md
//! eqs. 3.10-3.13): Maxwellian pairs are sampled, collided with the project's own collision
//! rule (eq. 2.5) and weighted by the collision rate `Theta(g.sigma_hat) g.sigma_hat` (eq. 3.1).

mod common;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::collision::{PairRule, Vec3};
use roughgas::theory::{PairRates, Temperatures};
use roughgas::{PairCoefficients, Species};

struct Mc {
    tr: (f64, f64),
    rot: (f64, f64),
}

/// MC estimate (mean, stderr) of xi_ij^tr and xi_ij^rot with n_j = 1.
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
    let gauss = |rng: &mut Xoshiro256PlusPlus, s: f64| {
        let mut g = || -> f64 { StandardNormal.sample(rng) };
        Vec3::new(s * g(), s * g(), s * g())
    };
    let n01 = Normal::new(0.0, 1.0).unwrap();
    let (svi, svj) = ((ti.tr / si.mass).sqrt(), (tj.tr / sj.mass).sqrt());
    let (swi, swj) = (
        (ti.rot / si.inertia()).sqrt(),
        (tj.rot / sj.inertia()).sqrt(),
    );
    let sigma_ij = 0.5 * (si.sigma + sj.sigma);
    let (mut st, mut st2, mut sr, mut sr2) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..samples {
        let mut vi = gauss(&mut rng, svi);
        let mut vj = gauss(&mut rng, svj);
        let mut wi = gauss(&mut rng, swi);
        let mut wj = gauss(&mut rng, swj);
        let mut s = Vec3::new(
            n01.sample(&mut rng),
            n01.sample(&mut rng),
            n01.sample(&mut rng),
        );
        s /= s.norm();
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
        // xi = -(2/3) n_j sigma_ij^2 4 pi < Theta g_n dE > / T_i  (eq. 3.1 with n_j = 1)
        let f = -(2.0 / 3.0) * sigma_ij * sigma_ij * 4.0 * std::f64::consts::PI * gn;
        let xt = f * (e_tr1 - e_tr0) / ti.tr;
        let xr = f * (e_rot1 - e_rot0) / ti.rot;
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
    let exact = PairRates::new(&si, &sj, &pair, 1.0).rates(ti, tj);
    // power: a 2 % error of the rates' scale moves z by 2K (tests/common/mc.rs)
    common::mc::assert_rates_by_mc(
        (exact.tr, exact.rot),
        K,
        400_000,
        seed,
        |n, seed| {
            let mc = mc_rates(&si, &sj, &pair, ti, tj, n, seed);
            (mc.tr, mc.rot)
        },
        &format!("{si:?} {sj:?} {pair:?} {ti:?} {tj:?}"),
    );
}

#[test]
fn closed_form_rates_match_monte_carlo_for_unequal_species() {
    let cases = [
        (
            Species {
                mass: 1.0,
                sigma: 1.0,
                kappa: 0.4,
            },
            Species {
                mass: 1.0,
                sigma: 1.0,
                kappa: 0.4,
            },
            (0.9, -0.5),
            (1.0, 1.3),
            (1.0, 1.3),
        ),
        (
            Species {
                mass: 2.7,
                sigma: 1.4,
                kappa: 0.2,
            },
            Species {
                mass: 1.0,
                sigma: 1.0,
                kappa: 0.6,
            },
            (0.7, 0.3),
            (1.8, 0.6),
            (1.0, 2.2),
        ),
        (
            Species {
                mass: 0.3,
                sigma: 0.6,
                kappa: 0.66,
            },
            Species {
                mass: 1.0,
                sigma: 1.0,
                kappa: 0.1,
            },
            (0.5, 0.9),
            (0.4, 3.0),
            (1.0, 0.5),
        ),
        (
            Species {
                mass: 1.0,
                sigma: 1.0,
                kappa: 0.6,
            },
            Species {
                mass: 8.0,
                sigma: 2.0,
                kappa: 0.4,
            },
            (1.0, -0.2),
            (1.0, 1.0),
            (2.5, 0.3),
        ),
    ];
    for (k, (si, sj, (a, b), (tit, tir), (tjt, tjr))) in cases.into_iter().enumerate() {
        let pair = PairCoefficients { alpha: a, beta: b };
        let ti = Temperatures { tr: tit, rot: tir };
        let tj = Temperatures { tr: tjt, rot: tjr };
        check(si, sj, pair, ti, tj, 100 + k as u64);
        // both species of the pair
        check(sj, si, pair, tj, ti, 200 + k as u64);
    }
}
