//! The host's share of the heavy impurity's answer (derivations/galerkin.md §22): the
//! impurity's operator sees the host's trial Gaussians only through their (T, R), not through
//! their v-omega cross-covariance (eq. 22.1), so an impurity at E = 1 can be solved over a host
//! at any orientation level; and a heavy impurity (alpha 0.7, sigma1/sigma2 2, m1/m2 8) sees the
//! host essentially only through its cooling rate zeta: a host at E = 2 or a Gaussian host at
//! the same theta, zeta leave tau within 2e-4 and 1e-3, while tau_tr moves 2.2-2.8 times as
//! much as zeta (eq. 22.2).

use roughgas::collision::PairRule;
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::correlated::CorrelatedElements;
use roughgas::theory::galerkin::host::moments;
use roughgas::theory::galerkin::impurity::{lorentz_operator, null_vector};
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, Basis, GalerkinHost, Resolution,
};

fn scene(alpha: f64, s: f64) -> ImpurityProblem {
    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
}

fn res(spin_nodes: usize, laguerre: usize, orientation: usize) -> Resolution {
    Resolution {
        spin_nodes,
        laguerre,
        decades: 3.0,
        orientation,
    }
}

/// (tau_tr, tau_rot) of the impurity on the fixed basis `b` over `host` (eqs. 5.2-5.3).
fn taus(p: &ImpurityProblem, host: &GalerkinHost, b: &Basis) -> (f64, f64) {
    let a = null_vector(p, host, b).expect("a null vector");
    let mo = moments(b, &a);
    (2.0 / 3.0 * mo[0], 2.0 / 3.0 * mo[1] / host.theta)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Eq. 22.1: the weights of the impurity-host pair (eq. 12.1) vanish on the partner's
/// cross-covariance (derived from the collision map), and the impurity's operator over an E = 1
/// host equals the one over the same host with its orientation levels folded onto level 0
/// (E = 0 on the same grids, each (T_p, R_k)'s coefficients summed over the levels) to
/// rounding.
#[test]
fn the_impurity_sees_the_host_blind_to_its_orientation_levels() {
    let p = scene(0.7, 2.0);
    let host = galerkin_host(&p, res(8, 2, 1)).unwrap().unwrap();
    let rule = PairRule::new(&p.impurity, &p.host, &p.pair12);
    let imp = galerkin_impurity(&p, &host, res(8, 2, 1)).unwrap().unwrap();
    let el = CorrelatedElements::new(&imp.basis, &rule, 0.5 * (1.0 + 2.0), 1.0).unwrap();
    assert!(el.partner_orientation_blind());
    // the host folded onto level 0, same references (eq. 4.1)
    let (t_ref, r_ref) = (
        host.basis.temps[host.basis.centre.0],
        host.basis.rots[host.basis.centre.1],
    );
    let folded_basis = Basis::new(res(8, 2, 0), &p.host, t_ref, r_ref).unwrap();
    assert_eq!(folded_basis.temps, host.basis.temps);
    assert_eq!(folded_basis.rots, host.basis.rots);
    let level = host.basis.res.isotropic_n();
    let folded_a: Vec<f64> = (0..level)
        .map(|b| host.a.iter().skip(b).step_by(level).sum())
        .collect();
    let mut folded = host.clone();
    folded.basis = folded_basis;
    folded.a = folded_a;
    // the level-1 weights are not negligible: the folding changes the host's distribution
    let level1: f64 = host.a[level..].iter().map(|x| x.abs()).sum();
    assert!(level1 > 0.1, "level-1 weights {level1}");
    let (l1, l0) = (
        lorentz_operator(&p, &host, &imp.basis),
        lorentz_operator(&p, &folded, &imp.basis),
    );
    let scale = l1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = l1
        .iter()
        .zip(&l0)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    eprintln!(
        "folded: {:.1e} of the largest element, level-1 weights {level1:.2}",
        diff / scale
    );
    assert!(diff <= 1e-12 * scale, "{diff:e} of {scale:e}");
    // and the element-by-element contraction (eq. 12.7) agrees with the rank-one one (§13)
    let by_elements = el.contract_by_elements(&imp.basis, &host.basis, &host.a);
    let diff = l1
        .iter()
        .zip(&by_elements)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    eprintln!("by elements: {:.1e} of the largest element", diff / scale);
    assert!(diff <= 1e-10 * scale, "{diff:e} of {scale:e}");
}

/// Eq. 22.2 at alpha 0.7, sigma1/sigma2 2 (m1/m2 8), the impurity at (16, 4, 1) on the grid of
/// its own solve: a host at E = 2 moves tau_tr, tau_rot by < 2e-4 (measured 4e-5, 1e-4), a
/// Gaussian host at the E = 1 host's theta and zeta by < 1e-3 (measured 2e-4, 1e-4), a change of
/// zeta alone moves tau_tr 2.0-3.0 times as much (2.44 measured), one of theta alone (zeta
/// fixed) by < 0.1 times as much (4e-4): the heavy impurity's energy balance samples the host
/// through zeta. A 2 % error injected into the E = 2 host's tau_tr or into one side of the
/// zeta difference fails it (checked by hand).
#[test]
fn the_heavy_impurity_sees_the_host_through_its_cooling_rate() {
    let p = scene(0.7, 2.0);
    let h1 = galerkin_host(&p, res(16, 4, 1)).unwrap().unwrap();
    let h2 = galerkin_host(&p, res(16, 4, 2)).unwrap().unwrap();
    let imp = galerkin_impurity(&p, &h1, res(16, 4, 1)).unwrap().unwrap();
    let b = &imp.basis;
    let t1 = taus(&p, &h1, b);
    assert!(rel(t1.0, imp.tau_tr) < 1e-12, "{t1:?} {}", imp.tau_tr);
    let t2 = taus(&p, &h2, b);
    assert!(rel(t2.0, t1.0) < 2e-4, "E = 2 host: {t2:?} against {t1:?}");
    assert!(rel(t2.1, t1.1) < 2e-4, "E = 2 host: {t2:?} against {t1:?}");
    let g = taus(
        &p,
        &GalerkinHost::gaussian(&p, h1.theta, h1.zeta).unwrap(),
        b,
    );
    assert!(rel(g.0, t1.0) < 1e-3, "Gaussian host: {g:?} against {t1:?}");
    assert!(rel(g.1, t1.1) < 1e-3, "Gaussian host: {g:?} against {t1:?}");
    let at_zeta = |f: f64| {
        let mut h = h1.clone();
        h.zeta *= f;
        taus(&p, &h, b)
    };
    let (lo, hi) = (at_zeta(1.0 - 1e-3), at_zeta(1.0 + 1e-3));
    let gain = (hi.0 / lo.0).ln() / 2e-3;
    assert!((2.0..3.0).contains(&gain), "d ln tau_tr / d ln zeta {gain}");
    // and theta alone (a Gaussian host at +-1 % of theta, the same zeta) barely moves T1tr
    let (glo, ghi) = (
        taus(
            &p,
            &GalerkinHost::gaussian(&p, 0.99 * h1.theta, h1.zeta).unwrap(),
            b,
        ),
        taus(
            &p,
            &GalerkinHost::gaussian(&p, 1.01 * h1.theta, h1.zeta).unwrap(),
            b,
        ),
    );
    let gain_theta = (ghi.0 / glo.0).ln() / 2e-2;
    eprintln!(
        "E = 1 host {t1:?}; E = 2 host {:+.1e} {:+.1e}; Gaussian {:+.1e} {:+.1e}; gains zeta {gain:.3}, theta {gain_theta:.4}",
        t2.0 / t1.0 - 1.0,
        t2.1 / t1.1 - 1.0,
        g.0 / t1.0 - 1.0,
        g.1 / t1.1 - 1.0
    );
    assert!(
        gain_theta.abs() < 0.1,
        "d ln tau_tr / d ln theta {gain_theta}"
    );
}
