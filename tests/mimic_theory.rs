//! Mimicry (derivations/mixture.md §4).

use approx::assert_relative_eq;
use roughgas::model::{ImpurityProblem, PairCoefficients};
use roughgas::theory::impurity_hcs;
use roughgas::theory::mimic::{
    common_coefficient_mass_ratio, mimic_mass_ratios, ratios_at, MimicCondition, Setting,
};

fn common(size_ratio: f64) -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, size_ratio).unwrap()
}

/// An impurity of the host's size mimics it at the host's mass, and nowhere else.
#[test]
fn equal_sizes_mimic_at_equal_masses() {
    let s = mimic_mass_ratios(&common(1.0), Setting::Tracer);
    assert_eq!(s.len(), 1);
    assert_relative_eq!(s[0].mass_ratio, 1.0, max_relative = 1e-10);
    assert_eq!(s[0].condition, MimicCondition::Both);
}

/// The solution really gives tau_tr = 1 per the theory (recomputed by the quartic at the
/// returned mass ratio), and with common coefficients tau_rot = 1 too (eq. 4.2); the bracketed
/// root equals the closed condition mu (1 + mu) = 2 sigma12^4 (eq. 4.3), an independent route.
#[test]
fn mimic_mass_ratio_gives_equal_temperatures_and_the_closed_form() {
    for s in [0.5, 1.5, 2.0, 3.0] {
        let base = common(s);
        let sol = mimic_mass_ratios(&base, Setting::Tracer);
        assert_eq!(sol.len(), 1, "sigma ratio {s}");
        let m = sol[0];
        let mut p = base;
        p.impurity.mass = m.mass_ratio;
        let h = impurity_hcs(&p);
        assert_relative_eq!(h.tau_tr().unwrap(), 1.0, max_relative = 1e-10);
        assert_relative_eq!(h.tau_rot().unwrap(), 1.0, max_relative = 1e-9);
        assert_eq!(m.condition, MimicCondition::Both);
        assert_relative_eq!(
            m.mass_ratio,
            common_coefficient_mass_ratio(s, 0.0),
            max_relative = 1e-10
        );
        // Lasanta et al. (2019), abstract: the smaller sphere must have the larger particle mass
        // density, i.e. m1/m2 > (sigma1/sigma2)^3 for sigma1 < sigma2 and < for sigma1 > sigma2
        let density_ratio = m.mass_ratio / s.powi(3);
        assert!(if s < 1.0 {
            density_ratio > 1.0
        } else {
            density_ratio < 1.0
        });
    }
}

/// At finite concentration (common coefficients) the mixture's bracketed mimic mass ratio is the
/// closed condition (eq. 4.4), and all four temperatures are equal there.
#[test]
fn mixture_mimicry_is_the_closed_condition() {
    for (s, x1) in [(0.5, 0.3), (2.0, 0.1), (1.5, 0.7)] {
        let setting = Setting::Mixture { x1, pair11: None };
        let sol = mimic_mass_ratios(&common(s), setting);
        assert_eq!(sol.len(), 1);
        assert_relative_eq!(
            sol[0].mass_ratio,
            common_coefficient_mass_ratio(s, x1),
            max_relative = 1e-9
        );
        let (tt, tr, _) = ratios_at(&common(s), setting, sol[0].mass_ratio).unwrap();
        assert_relative_eq!(tt, 1.0, max_relative = 1e-10);
        assert_relative_eq!(tr.unwrap(), 1.0, max_relative = 1e-8);
    }
}

/// Unequal coefficients: T1tr = T2tr is solved, and T1rot/T2rot differs from 1 there (reported).
#[test]
fn unequal_coefficients_solve_the_translational_condition_only() {
    let mut base = common(1.5);
    base.pair12 = PairCoefficients::new("12", 0.8, 0.0).unwrap();
    let sol = mimic_mass_ratios(&base, Setting::Tracer);
    assert!(!sol.is_empty());
    for m in sol {
        assert_eq!(m.condition, MimicCondition::TauTrOnly);
        assert_relative_eq!(m.tau_tr, 1.0, max_relative = 1e-10);
        assert!((m.tau_rot.unwrap() - 1.0).abs() > 1e-3);
    }
}
