//! The equal-density sweep's fast route (derivations/sonine.md §9, eqs. 9.12-9.14): the
//! mass-symbolic table contracted with a fixed host and interpolated in the mass ratio, against
//! the general route (the pair's table derived from the rule at each mass, contracted, and the
//! impurity solved on six unknowns). At random masses the interpolated contraction is the
//! contraction of the derived table, and a sweep point is the general route's outcome; the
//! route is really taken (its check passes), so a mutant with one interpolation node fewer (the
//! degree bound of eq. 9.12 broken) fails here.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use roughgas::model::{ImpurityProblem, Species};
use roughgas::theory::sonine::contracted::{PER_PSI, T0_C2, T0_W2};
use roughgas::theory::sonine::engine::{C2, NCUM, NPSI, W2};
use roughgas::theory::sonine::host::host_table;
use roughgas::theory::sonine::impurity::sonine_impurity_with_table;
use roughgas::theory::sonine::{
    sonine_hcs_with_host_table, sonine_host_with_table, sonine_impurity_contracted,
    sonine_impurity_reduced, HostContracted, Level, MassContracted, MassSymbolicTable, MomentTable,
    SonineImpurityState, SweepCache,
};

/// The moment row of a slot (`T0_C2`, `T0_W2` belong to `c^2`, `w^2`).
fn row_of(slot: usize) -> usize {
    match slot {
        T0_C2 => C2,
        T0_W2 => W2,
        s => s / PER_PSI,
    }
}

#[test]
fn interpolated_contraction_is_the_contraction_of_the_derived_table_at_random_masses() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2212);
    let mut checked = 0;
    while checked < 4 {
        // a random host (kappa_2, alpha_22, beta_22) and pair (kappa_1, alpha_12, beta_12)
        let alpha22 = rng.random_range(0.75..1.0);
        let p = ImpurityProblem::new(
            alpha22,
            rng.random_range(-0.9..1.0),
            rng.random_range(0.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(0.1..0.66),
            rng.random_range(0.1..0.66),
            1.0,
            1.0,
        )
        .unwrap();
        let ht = host_table(&p);
        let sym = MassSymbolicTable::derive(&p.impurity, &p.host, &p.pair12)
            .expect("the degree check of eq. 9.11 holds");
        for level in [Level::Linear, Level::Quadratic] {
            let Some(h) = sonine_host_with_table(&p, &ht, level).hcs().copied() else {
                continue;
            };
            checked += 1;
            let mc = MassContracted::new(&sym, &h, &p.host, level)
                .expect("the check of eq. 9.14 holds: the fast route is taken");
            for _ in 0..3 {
                // m1/m2 from 1e-3 to 1e3, any diameters and density
                let si = Species::new(
                    "1",
                    10f64.powf(rng.random_range(-3.0..3.0)),
                    10f64.powf(rng.random_range(-0.5..0.5)),
                    p.impurity.kappa,
                )
                .unwrap();
                let sj = p.host;
                let nj = rng.random_range(0.5..2.0);
                let derived = MomentTable::derive(&si, &sj, &p.pair12, nj);
                let want = HostContracted::new(&derived, &h, level);
                let got = mc.at(&si, &sj, nj);
                for _ in 0..3 {
                    let (tt, tr) = (
                        10f64.powf(rng.random_range(-1.0..1.0)),
                        10f64.powf(rng.random_range(-1.0..1.0)),
                    );
                    let (a, b) = (want.eval(tt, tr), got.eval(tt, tr));
                    for (va, vb, what) in [(&a.v, &b.v, "value"), (&a.dx, &b.dx, "d/dx")]
                        .into_iter()
                        .chain([(&a.dy, &b.dy, "d/dy")])
                    {
                        // relative to the largest slot of the moment's row: a slot that cancels
                        // to nearly zero is known only to the row's rounding in either route.
                        // The interpolation's own error is the derivation's rounding (1e-14 of
                        // a row's largest coefficient) times the Lebesgue constant (< 3) and
                        // the spread of L^4 (< 50); a node fewer is off at O(1e-3) or worse
                        let mut scale = [0.0f64; NPSI];
                        for (k, x) in va.iter().enumerate() {
                            scale[row_of(k)] = scale[row_of(k)].max(x.abs());
                        }
                        for k in 0..va.len() {
                            assert!(
                                (va[k] - vb[k]).abs() <= 1e-10 * scale[row_of(k)],
                                "{level:?} m1/m2 {} slot {k} {what}: {} vs {}",
                                si.mass / sj.mass,
                                va[k],
                                vb[k]
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Same status; for an HCS the same temperatures and cumulants to 1e-10 relative (both routes
/// stop at max|F| <= 1e-12 on the same dimensionless residuals; the roots differ by the residual
/// over the Jacobian's smallest singular value, 1e-12 to 1e-11 on these scenes, plus the
/// interpolation's rounding, ~1e-13 of the rates).
fn assert_same(fast: &SonineImpurityState, general: &SonineImpurityState, what: &str) {
    match (fast, general) {
        (SonineImpurityState::Hcs(f), SonineImpurityState::Hcs(g)) => {
            for (x, y) in [(f.tau_tr, g.tau_tr), (f.tau_rot, g.tau_rot)] {
                assert!((x - y).abs() <= 1e-10 * y.abs(), "{what}: {f:?} vs {g:?}");
            }
            let scale = g.cumulants.max_abs().max(1e-3);
            let (a, b) = (f.cumulants.to_array(), g.cumulants.to_array());
            for k in 0..NCUM {
                assert!(
                    (a[k] - b[k]).abs() <= 1e-10 * scale,
                    "{what}: {f:?} vs {g:?}"
                );
            }
            assert_eq!(f.trust, g.trust, "{what}");
        }
        (SonineImpurityState::NoConvergence(f), SonineImpurityState::NoConvergence(g)) => {
            // the continuation of eq. 6.3 on the interpolated and on the derived table: the same
            // steps, so the same lambda where it stopped, up to the tables' rounding
            assert!(
                (f.lambda - g.lambda).abs() <= 1e-6,
                "{what}: {f:?} vs {g:?}"
            );
        }
        (f, g) => assert_eq!(
            std::mem::discriminant(f),
            std::mem::discriminant(g),
            "{what}: {f:?} vs {g:?}"
        ),
    }
}

#[test]
fn equal_density_sweep_points_are_the_general_route() {
    // the scenes of sonine.md §8 (kappa 2/5, beta -0.5, m1/m2 = S^3) over fig2's range, and the
    // sizes where the general route does not converge (S 1.5 at alpha 0.9, S 1.25 at alpha 0.7
    // at level 1)
    let (mut hcs, mut no_convergence) = (0, 0);
    for alpha in [0.9, 0.7] {
        let scene = |s: f64| {
            ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
        };
        let base = scene(1.0);
        let ht = host_table(&base);
        let sym = MassSymbolicTable::derive(&base.impurity, &base.host, &base.pair12).unwrap();
        for level in [Level::Linear, Level::Quadratic] {
            let cache = SweepCache::new(&base, level, true, false, true);
            let host = sonine_host_with_table(&base, &ht, level);
            if let Some(h) = host.hcs() {
                assert!(
                    MassContracted::new(&sym, h, &base.host, level).is_some(),
                    "alpha {alpha} {level:?}: the fast route is taken"
                );
            }
            for s in [0.3, 0.45, 0.5, 0.8, 1.0, 1.25, 1.5, 2.5] {
                let p = scene(s);
                let want = sonine_hcs_with_host_table(&p, &ht, level);
                let got = cache.point(&p);
                assert_eq!(got.host, want.host, "alpha {alpha} S {s}: the host");
                assert_same(
                    &got.impurity,
                    &want.impurity,
                    &format!("alpha {alpha} S {s} {level:?}"),
                );
                hcs += matches!(want.impurity, SonineImpurityState::Hcs(_)) as usize;
                no_convergence +=
                    matches!(want.impurity, SonineImpurityState::NoConvergence(_)) as usize;
            }
        }
    }
    // S 1.5 at alpha 0.9 (both levels) and S 1.25 at alpha 0.7 (level 1) do not converge (§8)
    assert!(hcs >= 16 && no_convergence >= 3, "{hcs} {no_convergence}");
}

#[test]
fn sweep_points_at_random_masses_are_the_per_mass_route() {
    // random host and pair; the impurity's mass and size vary independently (a mass sweep, or a
    // size sweep with any mass law). Against the same solver on the table derived at each mass
    // (the per-point route: derive, contract, reduced route, general route if it fails), so
    // that only the interpolation differs: identical outcomes. Against the general route
    // (six unknowns) too, counted: where the truncated equations have two roots near the
    // rotational runaway the two solvers may pick different ones (sonine.md §9.15), which is
    // not the interpolation's doing and is not asserted here.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(77);
    let (mut hcs, mut by_fast_route, mut checked, mut other_root) = (0, 0, 0, 0);
    while checked < 4 {
        let (a22, b22) = (rng.random_range(0.8..1.0), rng.random_range(-0.6..1.0));
        let (a12, b12) = (rng.random_range(0.6..1.0), rng.random_range(-0.6..1.0));
        let (k1, k2) = (rng.random_range(0.1..0.66), rng.random_range(0.1..0.66));
        let problem = |m: f64, s: f64| ImpurityProblem::new(a22, b22, a12, b12, k1, k2, m, s);
        let base = problem(1.0, 1.0).unwrap();
        let ht = host_table(&base);
        let level = if checked % 2 == 0 {
            Level::Quadratic
        } else {
            Level::Linear
        };
        let Some(h) = sonine_host_with_table(&base, &ht, level).hcs().copied() else {
            continue;
        };
        checked += 1;
        let cache = SweepCache::new(&base, level, true, false, true);
        let sym = MassSymbolicTable::derive(&base.impurity, &base.host, &base.pair12).unwrap();
        let mc = MassContracted::new(&sym, &h, &base.host, level).expect("the check holds");
        for _ in 0..4 {
            let p = problem(
                10f64.powf(rng.random_range(-1.0..1.0)),
                10f64.powf(rng.random_range(-0.4..0.4)),
            )
            .unwrap();
            let derived = MomentTable::derive(&p.impurity, &p.host, &p.pair12, 1.0);
            let want =
                sonine_impurity_contracted(&p, &HostContracted::new(&derived, &h, level), None);
            let got = cache.point(&p);
            assert_eq!(got.host.hcs(), Some(&h));
            assert_same(&got.impurity, &want, &format!("{level:?} {p:?}"));
            hcs += matches!(want, SonineImpurityState::Hcs(_)) as usize;
            by_fast_route += sonine_impurity_reduced(&p, &mc.at(&p.impurity, &p.host, 1.0), None)
                .is_some() as usize;
            let general = sonine_impurity_with_table(&p, &h, &derived, level);
            other_root += (std::mem::discriminant(&general) != std::mem::discriminant(&want)
                || matches!((&general, &want), (SonineImpurityState::Hcs(g), SonineImpurityState::Hcs(w))
                    if (g.tau_rot - w.tau_rot).abs() > 1e-10 * w.tau_rot))
                as usize;
        }
    }
    eprintln!("{hcs} HCS, {by_fast_route} by the fast route, {other_root} where the general route differs");
    // the test must exercise the fast route (not only its fallback)
    assert!(hcs >= 8 && by_fast_route >= 8, "{hcs} {by_fast_route}");
}

#[test]
fn the_fast_route_serves_only_its_own_host_and_pair() {
    // a point of another host (alpha_22) or another pair (alpha_12, kappa_1) must not use the
    // cached contraction: it is the general route's answer for that point
    let base = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    let cache = SweepCache::new(&base, Level::Quadratic, true, false, true);
    for p in [
        ImpurityProblem::new(0.85, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).unwrap(),
        ImpurityProblem::new(0.9, -0.5, 0.8, -0.5, 0.4, 0.4, 0.125, 0.5).unwrap(),
        ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.3, 0.4, 0.125, 0.5).unwrap(),
    ] {
        let ht = host_table(&p);
        let want = sonine_hcs_with_host_table(&p, &ht, Level::Quadratic);
        let got = cache.point(&p);
        assert_eq!(got.host, want.host, "{p:?}");
        assert_same(&got.impurity, &want.impurity, &format!("{p:?}"));
        assert!(
            matches!(want.impurity, SonineImpurityState::Hcs(_)),
            "{p:?}"
        );
    }
    // and the general route's own fallback at a point of the base: same host table, the
    // impurity's table derived there
    let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).unwrap();
    let ht = host_table(&base);
    let h = *sonine_host_with_table(&base, &ht, Level::Quadratic)
        .hcs()
        .unwrap();
    let it = MomentTable::derive(&p.impurity, &p.host, &p.pair12, 1.0);
    let want = sonine_impurity_with_table(&p, &h, &it, Level::Quadratic);
    assert_same(&cache.point(&p).impurity, &want, "base point");
}
