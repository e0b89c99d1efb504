//! The fast impurity route (derivations/sonine.md §9, eqs. 9.3-9.8) against the general one:
//! the host-contracted table is the contraction of the full table, its derivatives are those of
//! the table, and the reduced Newton iteration (cumulants eliminated, exact Jacobian, optional
//! warm start) gives the general route's outcome on random scenes at both levels.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::model::ImpurityProblem;
use roughgas::theory::sonine::contracted::{PER_PSI, T0_C2, T0_W2};
use roughgas::theory::sonine::engine::{C2, NCUM, NPSI, W2};
use roughgas::theory::sonine::host::host_table;
use roughgas::theory::sonine::impurity::{impurity_table, sonine_impurity_with_table};
use roughgas::theory::sonine::{
    sonine_host_with_table, sonine_impurity_contracted, sonine_impurity_reduced, HostContracted,
    Level, PairTemps, SonineImpurityState, TermValues,
};

fn random_problem(rng: &mut Xoshiro256PlusPlus) -> ImpurityProblem {
    let alpha = rng.random_range(0.75..1.0);
    ImpurityProblem::new(
        alpha,
        rng.random_range(-0.9..1.0),
        rng.random_range(0.6..1.0),
        rng.random_range(-0.9..1.0),
        rng.random_range(0.1..0.66),
        rng.random_range(0.1..0.66),
        10f64.powf(rng.random_range(-1.0..1.0)),
        10f64.powf(rng.random_range(-0.4..0.4)),
    )
    .unwrap()
}

/// Contract the general route's term values with the host's cumulants (eq. 9.4), slot by slot.
fn contract(tv: &TermValues, a2: [f64; NCUM], level: Level) -> Vec<f64> {
    let mut out = vec![0.0; T0_W2 + 1];
    for psi in 0..NPSI {
        let r = &tv.v[psi];
        out[psi * PER_PSI] = r[0] + (0..NCUM).map(|l| a2[l] * r[1 + NCUM + l]).sum::<f64>();
        for k in 0..NCUM {
            let bil: f64 = (0..NCUM)
                .map(|l| a2[l] * r[1 + 2 * NCUM + NCUM * k + l])
                .sum();
            out[psi * PER_PSI + 1 + k] =
                r[1 + k] + if level == Level::Quadratic { bil } else { 0.0 };
        }
    }
    out[T0_C2] = tv.v[C2][0];
    out[T0_W2] = tv.v[W2][0];
    out
}

fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

#[test]
fn contracted_table_and_its_derivatives_are_the_tables() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(91);
    let mut checked = 0;
    while checked < 4 {
        let p = random_problem(&mut rng);
        let ht = host_table(&p);
        let it = impurity_table(&p);
        for level in [Level::Linear, Level::Quadratic] {
            let Some(h) = sonine_host_with_table(&p, &ht, level).hcs().copied() else {
                continue;
            };
            checked += 1;
            let ct = HostContracted::new(&it, &h, level);
            let temps = |tt: f64, tr: f64| PairTemps {
                ti_tr: tt,
                ti_rot: h.theta * tr,
                tj_tr: 1.0,
                tj_rot: h.theta,
            };
            for _ in 0..3 {
                let (tt, tr) = (
                    10f64.powf(rng.random_range(-1.0..1.0)),
                    10f64.powf(rng.random_range(-1.0..1.0)),
                );
                let want = contract(&it.terms(&temps(tt, tr)), h.cumulants.to_array(), level);
                let got = ct.eval(tt, tr);
                let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                #[allow(clippy::needless_range_loop)]
                for k in 0..want.len() {
                    // both are sums of the same ~10^3 f64 products in another order: a few
                    // 1e-16 of the largest slot each
                    assert!(
                        (got.v[k] - want[k]).abs() <= 1e-12 * scale,
                        "slot {k}: {} vs {}",
                        got.v[k],
                        want[k]
                    );
                }
                // derivatives in ln tau against central differences: truncation h^2 f'''/6
                // ~ 2e-9 of the scale for h = 1e-4 (the slots are smooth in ln tau on O(1)
                // scales), rounding 1e-16/h ~ 1e-12: 1e-7 of the scale is 50 times both
                let h_ = 1e-4;
                let fd = |dt: f64, dr: f64| {
                    let up = contract(
                        &it.terms(&temps(tt * (dt * h_).exp(), tr * (dr * h_).exp())),
                        h.cumulants.to_array(),
                        level,
                    );
                    let dn = contract(
                        &it.terms(&temps(tt * (-dt * h_).exp(), tr * (-dr * h_).exp())),
                        h.cumulants.to_array(),
                        level,
                    );
                    up.iter()
                        .zip(&dn)
                        .map(|(u, d)| (u - d) / (2.0 * h_))
                        .collect::<Vec<_>>()
                };
                let (fx, fy) = (fd(1.0, 0.0), fd(0.0, 1.0));
                for k in 0..want.len() {
                    assert!(
                        (got.dx[k] - fx[k]).abs() <= 1e-7 * scale,
                        "d/dx slot {k}: {} vs {}",
                        got.dx[k],
                        fx[k]
                    );
                    assert!(
                        (got.dy[k] - fy[k]).abs() <= 1e-7 * scale,
                        "d/dy slot {k}: {} vs {}",
                        got.dy[k],
                        fy[k]
                    );
                }
            }
        }
    }
}

/// Same status; for an HCS the same temperatures and cumulants to 1e-10 relative (both routes
/// stop at max|F| <= 1e-12 on the same dimensionless residuals; the roots differ by the
/// residual over the Jacobian's smallest singular value, 1e-12 to 1e-11 on these scenes).
fn assert_same(fast: &SonineImpurityState, general: &SonineImpurityState, what: &str) {
    match (fast, general) {
        (SonineImpurityState::Hcs(f), SonineImpurityState::Hcs(g)) => {
            assert!(
                rel(f.tau_tr, g.tau_tr, 0.0) < 1e-10,
                "{what}: {f:?} vs {g:?}"
            );
            assert!(
                rel(f.tau_rot, g.tau_rot, 0.0) < 1e-10,
                "{what}: {f:?} vs {g:?}"
            );
            // the cumulants as a vector: relative to the largest (a cumulant much smaller than
            // the others is known only to the absolute precision of the root)
            let (a, b) = (f.cumulants.to_array(), g.cumulants.to_array());
            let scale = g.cumulants.max_abs().max(1e-3);
            for k in 0..NCUM {
                assert!(rel(a[k], b[k], scale) < 1e-10, "{what}: {f:?} vs {g:?}");
            }
            assert_eq!(f.trust, g.trust, "{what}");
        }
        (f, g) => assert_eq!(
            std::mem::discriminant(f),
            std::mem::discriminant(g),
            "{what}: {f:?} vs {g:?}"
        ),
    }
}

#[test]
fn reduced_route_is_the_general_route_on_random_scenes() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1712);
    let (mut hcs, mut by_reduced, mut other) = (0, 0, 0);
    for n in 0..24 {
        let p = random_problem(&mut rng);
        let ht = host_table(&p);
        let it = impurity_table(&p);
        for level in [Level::Linear, Level::Quadratic] {
            let Some(h) = sonine_host_with_table(&p, &ht, level).hcs().copied() else {
                continue;
            };
            let ct = HostContracted::new(&it, &h, level);
            let general = sonine_impurity_with_table(&p, &h, &it, level);
            let fast = sonine_impurity_contracted(&p, &ct, None);
            assert_same(&fast, &general, &format!("scene {n} {level:?} {p:?}"));
            match general {
                SonineImpurityState::Hcs(_) => {
                    hcs += 1;
                    if sonine_impurity_reduced(&p, &ct.contracted, None).is_some() {
                        by_reduced += 1;
                    }
                }
                _ => other += 1,
            }
        }
    }
    eprintln!("{hcs} HCS ({by_reduced} by the reduced route), {other} other outcomes");
    // the test must exercise the reduced route, not only its fallback
    assert!(
        hcs >= 20 && by_reduced * 10 >= hcs * 9,
        "{hcs} HCS, {by_reduced} by the reduced route, {other} other"
    );
}

#[test]
fn equal_density_scenes_of_the_note_are_the_general_route() {
    // the scenes of sonine.md §8 (kappa 2/5, beta -0.5, m1/m2 = S^3), including the ones where
    // the general route does not converge (S 1.5 at alpha 0.9, S 1.25 at alpha 0.7)
    let mut no_convergence = 0;
    for (alpha, s) in [
        (0.9, 0.3),
        (0.9, 0.5),
        (0.9, 1.25),
        (0.9, 1.5),
        (0.9, 2.5),
        (0.7, 0.5),
        (0.7, 1.25),
    ] {
        let p = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap();
        let ht = host_table(&p);
        let it = impurity_table(&p);
        for level in [Level::Linear, Level::Quadratic] {
            let Some(h) = sonine_host_with_table(&p, &ht, level).hcs().copied() else {
                continue;
            };
            let ct = HostContracted::new(&it, &h, level);
            let general = sonine_impurity_with_table(&p, &h, &it, level);
            let fast = sonine_impurity_contracted(&p, &ct, None);
            assert_same(&fast, &general, &format!("alpha {alpha} S {s} {level:?}"));
            no_convergence += matches!(general, SonineImpurityState::NoConvergence(_)) as usize;
            if let SonineImpurityState::NoConvergence(e) = fast {
                // the general route's own outcome, residual and lambda included (eq. 9.8)
                assert_eq!(SonineImpurityState::NoConvergence(e), general);
            }
        }
    }
    // S 1.5 at alpha 0.9 (both levels) and S 1.25 at alpha 0.7 (level 1) do not converge (§8)
    assert!(no_convergence >= 3, "{no_convergence}");
}

#[test]
fn warm_started_size_sweep_is_the_cold_answer() {
    // a size sweep at fixed mass reuses the pair's table (eq. 3.12) and the host; each point
    // starts from the previous point's solution
    for level in [Level::Linear, Level::Quadratic] {
        let p0 = ImpurityProblem::new(0.9, -0.5, 0.85, -0.3, 0.4, 0.3, 0.6, 1.0).unwrap();
        let ht = host_table(&p0);
        let it = impurity_table(&p0);
        let h = *sonine_host_with_table(&p0, &ht, level).hcs().unwrap();
        let ct = HostContracted::new(&it, &h, level);
        let mut guess = None;
        let mut warm_used = 0;
        for k in 0..16 {
            let s = 0.4 * 1.1f64.powi(k);
            let p = ImpurityProblem::new(0.9, -0.5, 0.85, -0.3, 0.4, 0.3, 0.6, s).unwrap();
            let cts = ct.for_sizes(p.impurity.sigma, p.host.sigma, 1.0);
            let warm = sonine_impurity_contracted(&p, &cts, guess);
            let general = sonine_impurity_with_table(
                &p,
                &h,
                &it.for_sizes(p.impurity.sigma, p.host.sigma, 1.0),
                level,
            );
            assert_same(&warm, &general, &format!("S {s} {level:?}"));
            if let SonineImpurityState::Hcs(i) = warm {
                warm_used += guess.is_some() as usize;
                guess = Some((i.tau_tr, i.tau_rot));
            }
        }
        assert!(warm_used >= 14, "{warm_used}");
    }
}

#[test]
fn sweep_cache_points_are_the_per_point_answers_and_ignore_pieces_of_other_pairs() {
    use roughgas::theory::sonine::{sonine_hcs, SweepCache};
    let base = ImpurityProblem::new(0.9, -0.5, 0.85, -0.3, 0.4, 0.3, 0.6, 1.0).unwrap();
    for level in [Level::Linear, Level::Quadratic] {
        // host and pair fixed (a size sweep at fixed mass): the contracted table is rescaled
        let cache = SweepCache::new(&base, level, true, true, false);
        let points = [
            ImpurityProblem::new(0.9, -0.5, 0.85, -0.3, 0.4, 0.3, 0.6, 0.45).unwrap(),
            ImpurityProblem::new(0.9, -0.5, 0.85, -0.3, 0.4, 0.3, 0.6, 2.2).unwrap(),
            // another mass, another pair, another host: the cached pieces must not be used
            ImpurityProblem::new(0.9, -0.5, 0.85, -0.3, 0.4, 0.3, 2.0, 1.3).unwrap(),
            ImpurityProblem::new(0.9, -0.5, 0.7, 0.2, 0.4, 0.3, 0.6, 1.3).unwrap(),
            ImpurityProblem::new(0.8, -0.5, 0.85, -0.3, 0.4, 0.3, 0.6, 1.3).unwrap(),
        ];
        for p in points {
            let got = cache.point(&p);
            let want = sonine_hcs(&p, level);
            assert_eq!(got.host, want.host, "{p:?}");
            assert_same(&got.impurity, &want.impurity, &format!("{level:?} {p:?}"));
            assert!(
                matches!(want.impurity, SonineImpurityState::Hcs(_)),
                "{p:?}"
            );
        }
    }
}
