//! Production rates and the host HCS against published closed forms
//! (derivations/production-rates.md §3-§4).

use approx::assert_relative_eq;
use roughgas::theory::{host_hcs, HostState, PairRates, Temperatures};
use roughgas::{ImpurityProblem, PairCoefficients, Species};
use std::f64::consts::PI;

/// Huthmann & Zippelius (1997) / Luding et al. (1998), 3-D one-component gas:
/// dT_tr/dt = G[-A T^{3/2} + B T^{1/2} T_rot], dT_rot/dt = G[B T^{3/2} - C T^{1/2} T_rot],
/// G = (16/3) sqrt(pi) n sigma^2 / sqrt(m), eta = kappa (1+beta) / (2 (1+kappa)),
/// A = (1-alpha^2)/4 + eta(1-eta), B = eta^2/kappa, C = (eta/kappa)(1 - eta/kappa).
fn hz(alpha: f64, beta: f64, kappa: f64, t: f64, tr: f64) -> (f64, f64) {
    let g = 16.0 / 3.0 * PI.sqrt();
    let eta = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa));
    let a = (1.0 - alpha * alpha) / 4.0 + eta * (1.0 - eta);
    let b = eta * eta / kappa;
    let c = eta / kappa * (1.0 - eta / kappa);
    let dtr = g * (-a * t.powf(1.5) + b * t.sqrt() * tr);
    let drot = g * (b * t.powf(1.5) - c * t.sqrt() * tr);
    (-dtr / t, -drot / tr)
}

#[test]
fn one_component_limit_is_huthmann_zippelius() {
    for &(alpha, beta, kappa, t, tr) in &[
        (0.9, -0.5, 0.4, 1.0, 0.3),
        (0.5, 0.7, 0.1, 2.3, 4.0),
        (1.0, 1.0, 2.0 / 3.0, 0.7, 0.7),
        (0.7, 0.0, 0.25, 1.0, 5.0),
    ] {
        let sp = Species {
            mass: 1.0,
            sigma: 1.0,
            kappa,
        };
        let r = PairRates::new(&sp, &sp, &PairCoefficients { alpha, beta }, 1.0);
        let x = r.rates(
            Temperatures { tr: t, rot: tr },
            Temperatures { tr: t, rot: tr },
        );
        let (xt, xr) = hz(alpha, beta, kappa, t, tr);
        assert_relative_eq!(x.tr, xt, max_relative = 1e-13, epsilon = 1e-14);
        assert_relative_eq!(x.rot, xr, max_relative = 1e-13, epsilon = 1e-14);
    }
}

/// Garzo & Dufty (1999), smooth inelastic mixture, 3-D:
/// zeta_ij = (8 sqrt(pi)/3) n_j mu_ji sigma_ij^2 (2T_i/m_i + 2T_j/m_j)^{1/2} (1+alpha)
///           [1 - (mu_ji/2)(1+alpha)(1 + m_i T_j/(m_j T_i))],  mu_ji = m_j/(m_i+m_j).
#[test]
fn smooth_limit_is_the_garzo_dufty_mixture_rate_and_spin_is_untouched() {
    let si = Species {
        mass: 2.5,
        sigma: 1.3,
        kappa: 0.3,
    };
    let sj = Species {
        mass: 0.7,
        sigma: 0.9,
        kappa: 0.5,
    };
    for &(alpha, ti, tj) in &[(0.8, 1.7, 1.0), (0.3, 0.4, 2.0), (1.0, 1.0, 1.0)] {
        let r = PairRates::new(&si, &sj, &PairCoefficients { alpha, beta: -1.0 }, 1.3);
        let x = r.rates(
            Temperatures { tr: ti, rot: 0.8 },
            Temperatures { tr: tj, rot: 3.0 },
        );
        let mu_ji = sj.mass / (si.mass + sj.mass);
        let s = 0.5 * (si.sigma + sj.sigma);
        let gd = 8.0 * PI.sqrt() / 3.0
            * 1.3
            * mu_ji
            * s
            * s
            * (2.0 * ti / si.mass + 2.0 * tj / sj.mass).sqrt()
            * (1.0 + alpha)
            * (1.0 - 0.5 * mu_ji * (1.0 + alpha) * (1.0 + si.mass * tj / (sj.mass * ti)));
        assert_relative_eq!(x.tr, gd, max_relative = 1e-13, epsilon = 1e-13);
        assert_eq!(x.rot, 0.0, "beta = -1 decouples rotation exactly");
    }
}

#[test]
fn host_theta_is_the_closed_form_and_elastic_limits_are_exact() {
    // theta = h + sqrt(1 + h^2), h = (A - C)/(2B) in the HZ notation (eq. 4.3)
    for &(alpha, beta, kappa) in &[
        (0.9, -0.5, 0.4),
        (0.7, -0.5, 0.4),
        (0.5, 0.9, 0.1),
        (0.95, 0.0, 2.0 / 3.0),
        (0.2, -0.99, 0.05),
    ] {
        let p = ImpurityProblem::new(alpha, beta, alpha, beta, kappa, kappa, 1.0, 1.0).unwrap();
        let HostState::Hcs(h) = host_hcs(&p) else {
            panic!("host HCS expected")
        };
        let eta = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa));
        let a = (1.0 - alpha * alpha) / 4.0 + eta * (1.0 - eta);
        let b = eta * eta / kappa;
        let c = eta / kappa * (1.0 - eta / kappa);
        let hh = (a - c) / (2.0 * b);
        let theta = hh + (1.0 + hh * hh).sqrt();
        assert_relative_eq!(h.theta, theta, max_relative = 1e-9);
        // zeta = G (A - B theta) in units n sigma^2 sqrt(T/m)
        assert_relative_eq!(
            h.zeta,
            16.0 / 3.0 * PI.sqrt() * (a - b * theta),
            max_relative = 1e-9,
            epsilon = 1e-12
        );
        assert!(h.relaxation > 0.0);
        // relaxation (eq. 4.4) = -d(xi^tr - xi^rot)/d ln theta at the root, with T^tr = 1:
        // central finite difference of the published HZ rates (truncation error ~ dl^2 = 1e-10)
        let f = |lt: f64| {
            let (xt, xr) = hz(alpha, beta, kappa, 1.0, lt.exp());
            xt - xr
        };
        let dl = 1e-5;
        let fd = -(f(theta.ln() + dl) - f(theta.ln() - dl)) / (2.0 * dl);
        assert_relative_eq!(h.relaxation, fd, max_relative = 1e-6);
        assert!(
            f(theta.ln()).abs() < 1e-9 * (1.0 + fd.abs()),
            "theta is a root"
        );
    }
    // elastic, perfectly rough: equipartition, no cooling
    let p = ImpurityProblem::new(1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 1.0, 1.0).unwrap();
    let HostState::Hcs(h) = host_hcs(&p) else {
        panic!()
    };
    assert_relative_eq!(h.theta, 1.0, epsilon = 1e-14);
    assert!(h.zeta.abs() < 1e-14);
    // smooth host: spin decoupled, typed outcome (no NaN)
    let p = ImpurityProblem::new(0.9, -1.0, 0.9, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap();
    match host_hcs(&p) {
        HostState::RotationDecoupled { zeta } => assert_relative_eq!(
            zeta,
            5.0 / 12.0 * (1.0 - 0.81) * 16.0 / 5.0 * PI.sqrt(),
            max_relative = 1e-12
        ),
        s => panic!("expected RotationDecoupled, got {s:?}"),
    }
}

#[test]
fn energy_balance_of_the_rates_matches_the_mean_collisional_loss() {
    // d/dt (3/2)(T_tr + T_rot) at theta: with alpha = 1 the loss is (1 - beta^2)/4 G T^{3/2}
    // per unit of theta-free scaling at T_rot = T_tr (from eq. 2.7 averaged, production-rates.md eq. 3.16).
    for &(beta, kappa) in &[(0.0, 0.4), (0.5, 0.2), (-0.3, 0.6)] {
        let sp = Species {
            mass: 1.0,
            sigma: 1.0,
            kappa,
        };
        let r = PairRates::new(&sp, &sp, &PairCoefficients { alpha: 1.0, beta }, 1.0);
        let t = Temperatures { tr: 1.0, rot: 1.0 };
        let x = r.rates(t, t);
        let total = -(x.tr + x.rot); // d(T_tr + T_rot)/dt at T = 1
        let g = 16.0 / 3.0 * PI.sqrt();
        assert_relative_eq!(total, -g * (1.0 - beta * beta) / 4.0, max_relative = 1e-12);
    }
}
