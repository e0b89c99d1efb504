//! Mimicry (derivations/mixture.md §4): the mass ratio m1/m2 at which species 1 has the host's
//! temperatures, `T1tr = T2tr` and, where the coefficients allow it, `T1rot = T2rot`
//! (Lasanta, Vega Reyes, Garzó, Santos, Phys. Fluids 31, 063306 (2019)).
//!
//! Route (eq. 4.5): the HCS (tracer quartic, or the mixture's three-ratio HCS at x1) gives
//! `tau_tr(m1/m2)`; `ln tau_tr` is scanned on a log grid of m1/m2 ([`MU_MIN`], [`MU_MAX`],
//! [`MU_PER_DECADE`]) and every sign change is bisected to `|d ln(m1/m2)| <` [`MU_TOL`].
//! Independent check: with common alpha, beta, kappa the two conditions coincide and reduce to
//! the closed condition (eq. 4.3, tracer) or (eq. 4.4, mixture), [`common_coefficient_mass_ratio`].

use crate::model::{Dimension, ImpurityProblem, MixtureProblem, PairCoefficients};
use crate::theory::impurity_hcs;
use crate::theory::mixture::mixture_hcs;
use serde::Serialize;

/// Smallest m1/m2 scanned.
pub const MU_MIN: f64 = 1e-4;
/// Largest m1/m2 scanned.
pub const MU_MAX: f64 = 1e4;
/// Grid points per decade of m1/m2.
pub const MU_PER_DECADE: usize = 8;
/// Bisection tolerance on ln(m1/m2).
pub const MU_TOL: f64 = 1e-14;
/// |tau_rot - 1| below which the rotational condition holds too.
pub const BOTH_TOL: f64 = 1e-8;

/// Which condition the mass ratio satisfies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MimicCondition {
    /// T1tr = T2tr and T1rot = T2rot (they coincide: common alpha, beta, kappa, eq. 4.2).
    Both,
    /// T1tr = T2tr only; T1rot/T2rot is what it is (reported).
    TauTrOnly,
    /// T1tr = T2tr; T1rot/T2rot does not exist (beta12 = -1: the impurity's spin never
    /// changes, only translation has an HCS, impurity-hcs.md eq. 2.8).
    RotationUndefined,
}

impl MimicCondition {
    /// Plain statement of what was solved.
    pub fn describe(&self) -> &'static str {
        match self {
            MimicCondition::Both => "T1tr = T2tr and T1rot = T2rot (both hold at this mass ratio)",
            MimicCondition::TauTrOnly => {
                "T1tr = T2tr solved; T1rot = T2rot does not hold at the same mass ratio (tau_rot reported)"
            }
            MimicCondition::RotationUndefined => {
                "T1tr = T2tr solved; T1rot/T2rot is undefined (beta12 = -1: the impurity's spin never changes)"
            }
        }
    }
}

/// Species 1's environment: a tracer, or a mixture at x1 with its 11 coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// Tracer limit (impurity-hcs.md).
    Tracer,
    /// Mixture at number fraction x1 (mixture.md).
    Mixture {
        /// x1 in (0, 1).
        x1: f64,
        /// 11 coefficients (None: the 12 values).
        pair11: Option<PairCoefficients>,
    },
}

/// One mimic mass ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mimic {
    /// m1/m2.
    pub mass_ratio: f64,
    /// T1tr/T2tr there (1 up to the bisection tolerance).
    pub tau_tr: f64,
    /// T1rot/T2rot there (`None` where it does not exist: beta12 = -1).
    pub tau_rot: Option<f64>,
    /// theta = T2rot/T2tr there (`None` where it does not exist: beta22 = -1).
    pub theta: Option<f64>,
    /// Which condition holds.
    pub condition: MimicCondition,
}

/// (tau_tr, tau_rot, theta) of the physical HCS at mass ratio `mu`, if there is one; also
/// the translational HCS of a smooth impurity-host pair (beta12 = -1: tau_rot `None`, and
/// theta `None` for a smooth host too), where T1tr = T2tr is still a condition (eq. 4.3: the
/// translational rates factor as the rough ones do). It was `None` there, so `mimic --beta
/// -1` found no root and said the closed condition disagreed.
pub fn ratios_at(
    base: &ImpurityProblem,
    setting: Setting,
    mu: f64,
) -> Option<(f64, Option<f64>, Option<f64>)> {
    let mut p = *base;
    p.impurity.mass = mu * p.host.mass;
    match setting {
        Setting::Tracer => {
            let h = impurity_hcs(&p);
            match h.tau_rot() {
                Some(tr) => Some((h.tau_tr()?, Some(tr), Some(h.host.theta()?))),
                None => Some((h.tau_tr_only?, None, h.host.theta())),
            }
        }
        Setting::Mixture { x1, pair11 } => {
            let m = MixtureProblem::new(p, pair11, x1).ok()?;
            let b = *mixture_hcs(&m).physical_branch()?;
            Some((b.tau_tr, Some(b.tau_rot), Some(b.theta)))
        }
    }
}

/// Every mimic mass ratio in [`MU_MIN`], [`MU_MAX`] (eq. 4.5), by increasing m1/m2; empty when
/// tau_tr never crosses 1 there (no solution). `base.impurity.mass` is ignored.
///
/// A grid point where the HCS solver has no physical branch does not cut the scan: the sign of
/// `ln tau_tr` is compared across it, and a bracket is kept only if its bisected point has
/// `|ln tau_tr| <` [`ROOT_TOL`] (so a bracket across a region without HCS gives no false root).
/// With common coefficients the closed condition (eq. 4.4) is a second route: when the scan
/// has no root within [`CHECK_TOL`] of it, the closed form's neighbourhood is bracketed and
/// bisected too (see [`mimic_checked`] for the run-time comparison of the two routes).
pub fn mimic_mass_ratios(base: &ImpurityProblem, setting: Setting) -> Vec<Mimic> {
    let f = |lmu: f64| ratios_at(base, setting, lmu.exp()).map(|r| r.0.ln());
    let n = ((MU_MAX / MU_MIN).log10() * MU_PER_DECADE as f64).round() as usize;
    let (l0, dl) = (MU_MIN.ln(), (MU_MAX / MU_MIN).ln() / n as f64);
    let mut out = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..=n {
        let l = l0 + dl * k as f64;
        let Some(vv) = f(l) else { continue };
        if let Some((lp, vp)) = prev {
            if vp == 0.0 || vp.signum() != vv.signum() {
                push_root(base, setting, &f, lp, vp, l, &mut out);
            }
        }
        prev = Some((l, vv));
    }
    if common_coefficients(base, setting) {
        let closed =
            common_coefficient_mass_ratio_in(base.dimension, base.size_ratio(), x1_of(setting));
        if !out.iter().any(|m| agrees(m.mass_ratio, closed)) {
            // bracket the closed form's root by widening steps in ln mu
            let lc = closed.ln();
            for w in [1e-6, 1e-4, 1e-2, 0.1, dl] {
                if let (Some(va), Some(_)) = (f(lc - w), f(lc + w)) {
                    let before = out.len();
                    push_root(base, setting, &f, lc - w, va, lc + w, &mut out);
                    if out.len() > before {
                        break;
                    }
                }
            }
            out.sort_by(|a, b| a.mass_ratio.total_cmp(&b.mass_ratio));
            out.dedup_by(|a, b| agrees(a.mass_ratio, b.mass_ratio));
        }
    }
    out
}

/// Relative agreement of two mass ratios from the two routes: the bisection on the HCS is
/// limited by the HCS solver's residual (`RESIDUAL_TOL` 1e-10 relative in tau_tr) divided by
/// `d ln tau_tr / d ln mu` (about 0.2 at the tested points, so ~5e-10), the closed form's
/// bisection by [`MU_TOL`]; 1e-8 leaves a factor 20.
pub const CHECK_TOL: f64 = 1e-8;

/// `|ln tau_tr|` below which a bisected bracket is a root (the solver's residual, 1e-10,
/// times a margin of 100).
pub const ROOT_TOL: f64 = 1e-8;

fn agrees(a: f64, b: f64) -> bool {
    (a / b - 1.0).abs() < CHECK_TOL
}

/// Bisect `f` on `[lp, l]` (sign change from `vp`) and push the root if it is one.
fn push_root(
    base: &ImpurityProblem,
    setting: Setting,
    f: &impl Fn(f64) -> Option<f64>,
    lp: f64,
    vp: f64,
    l: f64,
    out: &mut Vec<Mimic>,
) {
    let Some(lm) = bisect(f, lp, vp, l) else {
        return;
    };
    let Some((tt, tr, th)) = ratios_at(base, setting, lm.exp()) else {
        return;
    };
    if tt.ln().abs() >= ROOT_TOL {
        return;
    }
    let condition = match tr {
        Some(tr) if (tr - 1.0).abs() < BOTH_TOL => MimicCondition::Both,
        Some(_) => MimicCondition::TauTrOnly,
        None => MimicCondition::RotationUndefined,
    };
    out.push(Mimic {
        mass_ratio: lm.exp(),
        tau_tr: tt,
        tau_rot: tr,
        theta: th,
        condition,
    });
}

/// Bisection in ln mu; a midpoint without a physical HCS is nudged (by 1e-3 of the bracket,
/// up to four times each way) before the bracket is given up.
fn bisect(f: &impl Fn(f64) -> Option<f64>, mut a: f64, fa: f64, mut b: f64) -> Option<f64> {
    if fa == 0.0 {
        return Some(a);
    }
    let sa = fa.signum();
    while b - a > MU_TOL {
        let mid = 0.5 * (a + b);
        let (m, fm) = (0..=8)
            .map(|k| {
                let j = ((k + 1) / 2) as f64 * if k % 2 == 0 { -1.0 } else { 1.0 };
                mid + j * 1e-3 * (b - a)
            })
            .find_map(|m| f(m).map(|v| (m, v)))?;
        if fm == 0.0 {
            return Some(m);
        }
        if fm.signum() == sa {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

fn x1_of(s: Setting) -> f64 {
    match s {
        Setting::Tracer => 0.0,
        Setting::Mixture { x1, .. } => x1,
    }
}

/// The two routes compared at run time (eq. 4.3-4.5): with common coefficients, the closed
/// condition's mass ratio and whether the HCS bisection found it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum CrossCheck {
    /// Coefficients not common: the closed condition does not apply.
    NotApplicable,
    /// A bisected root agrees with the closed form to [`CHECK_TOL`].
    Agree {
        /// The closed condition's m1/m2.
        closed_form: f64,
        /// |mu_bisected / mu_closed - 1|.
        relative_difference: f64,
    },
    /// No bisected root within [`CHECK_TOL`] of the closed form: one route is wrong.
    Disagree {
        /// The closed condition's m1/m2.
        closed_form: f64,
        /// The nearest bisected root, if any.
        nearest: Option<f64>,
    },
}

impl CrossCheck {
    /// One line for the human output.
    pub fn describe(&self) -> String {
        match *self {
            CrossCheck::NotApplicable => "closed condition (mixture.md eq. 4.3-4.4) not applicable: coefficients differ between pairs or species".into(),
            CrossCheck::Agree { closed_form, relative_difference } => format!(
                "check: closed condition (mixture.md eq. 4.3-4.4) gives m1/m2 = {}, agrees with the HCS route (relative difference {relative_difference:.1e} < {CHECK_TOL:e})",
                crate::io::format::num(closed_form)
            ),
            CrossCheck::Disagree { closed_form, nearest } => format!(
                "WARNING: the two routes DISAGREE: closed condition (mixture.md eq. 4.3-4.4) gives m1/m2 = {}, the HCS route {}",
                crate::io::format::sig(closed_form, 10),
                nearest.map_or("found no root".to_string(), |m| format!("m1/m2 = {}", crate::io::format::sig(m, 10)))
            ),
        }
    }
}

/// The mimic mass ratios and the run-time comparison with the closed condition.
pub fn mimic_checked(base: &ImpurityProblem, setting: Setting) -> (Vec<Mimic>, CrossCheck) {
    let sols = mimic_mass_ratios(base, setting);
    (sols.clone(), cross_check(base, setting, &sols))
}

/// Compare `sols` with the closed condition (common coefficients only).
pub fn cross_check(base: &ImpurityProblem, setting: Setting, sols: &[Mimic]) -> CrossCheck {
    if !common_coefficients(base, setting) {
        return CrossCheck::NotApplicable;
    }
    let closed =
        common_coefficient_mass_ratio_in(base.dimension, base.size_ratio(), x1_of(setting));
    let nearest = sols.iter().map(|m| m.mass_ratio).min_by(|a, b| {
        (a / closed - 1.0)
            .abs()
            .total_cmp(&(b / closed - 1.0).abs())
    });
    match nearest {
        Some(m) if agrees(m, closed) => CrossCheck::Agree {
            closed_form: closed,
            relative_difference: (m / closed - 1.0).abs(),
        },
        _ => CrossCheck::Disagree {
            closed_form: closed,
            nearest,
        },
    }
}

/// All pairs share alpha and beta and both species share kappa (mimicry conditions coincide, eq. 4.2).
pub fn common_coefficients(base: &ImpurityProblem, setting: Setting) -> bool {
    let p11 = match setting {
        Setting::Mixture {
            pair11: Some(c), ..
        } => c,
        _ => base.pair12,
    };
    base.pair12 == base.pair22 && p11 == base.pair22 && base.impurity.kappa == base.host.kappa
}

/// The closed mimicry condition of spheres for common coefficients (eqs. 4.3-4.4):
/// [`common_coefficient_mass_ratio_in`] with [`Dimension::Three`].
pub fn common_coefficient_mass_ratio(size_ratio: f64, x1: f64) -> f64 {
    common_coefficient_mass_ratio_in(Dimension::Three, size_ratio, x1)
}

/// The closed mimicry condition for common coefficients (eqs. 4.3-4.4, 4.7): equal temperatures
/// are an HCS iff both species' collision-rate factors are equal; with the pair frequency
/// proportional to `sigma_ij^{d_t-1}` (written `A(s) = s^2` for spheres, `s` for disks),
/// `x1 A(s1) / sqrt(2 mu) + x2 A(s12) / sqrt(mu (1 + mu)) = x2 / sqrt 2 + x1 A(s12) sqrt(mu / (1 + mu))`
/// (densities x1, x2 = 1 - x1; x1 = 0 gives `mu (1 + mu) = 2 A(s12)^2`), solved for mu = m1/m2
/// (the left side minus the right falls monotonically in mu, so the root is unique).
pub fn common_coefficient_mass_ratio_in(dim: Dimension, size_ratio: f64, x1: f64) -> f64 {
    let s12 = 0.5 * (1.0 + size_ratio);
    let x2 = 1.0 - x1;
    let (a1, a12) = match dim {
        Dimension::Three => (size_ratio * size_ratio, s12 * s12),
        Dimension::Two => (size_ratio, s12),
    };
    if x1 == 0.0 {
        let a12_sq = match dim {
            Dimension::Three => s12.powi(4),
            Dimension::Two => s12 * s12,
        };
        return 0.5 * (-1.0 + (1.0 + 8.0 * a12_sq).sqrt());
    }
    let g = |mu: f64| {
        x1 * a1 / (2.0 * mu).sqrt() + x2 * a12 / (mu * (1.0 + mu)).sqrt()
            - x2 / 2f64.sqrt()
            - x1 * a12 * (mu / (1.0 + mu)).sqrt()
    };
    let (mut a, mut b) = (1e-12f64.ln(), 1e12f64.ln());
    while b - a > MU_TOL {
        let m = 0.5 * (a + b);
        if g(m.exp()) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    (0.5 * (a + b)).exp()
}

/// The mimic mass ratio along sigma1/sigma2 (the `mimicry` figure): `(size_ratio, first
/// solution)` for each size ratio that has one.
pub fn mimic_curve(base: &ImpurityProblem, setting: Setting, sizes: &[f64]) -> Vec<(f64, Mimic)> {
    sizes
        .iter()
        .filter_map(|&s| {
            let mut p = *base;
            p.impurity.sigma = s * p.host.sigma;
            Some((s, *mimic_mass_ratios(&p, setting).first()?))
        })
        .collect()
}
