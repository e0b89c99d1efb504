//! Derivation of the impurity's HCS polynomial from the production-rate forms
//! (derivations/impurity-hcs.md §2, eqs. 2.1-2.7).
//!
//! Units `T2tr = m2 = n2 = sigma2 = 1`. Unknowns: `tau_tr = T1tr/T2tr`, `y = tau_rot = T1rot/T2rot`.
//! The speed factor of the 12 rates is `v_12 = sqrt(T1tr/m1 + 1)`; taking it as the polynomial
//! variable,
//!
//! `x = sqrt(1 + tau_tr/mu)`, `mu = m1/m2`, so `T1tr = mu (x^2 - 1)`, `T1rot = theta y`, `T2rot = theta` (eq. 2.2),
//!
//! makes both HCS balances `xi_12^tr = zeta`, `xi_12^rot = zeta` polynomial in x and affine in y:
//!
//! `E1 = K x (c . T) - zeta T1tr = L1(x) + R1(x) y`  (eq. 2.4)
//! `E2 = K x (d . T) - zeta T1rot = L2(x) + R2(x) y` (eq. 2.5)
//!
//! and eliminating y gives the quartic `Q(x) = L1 R2 - L2 R1` (eq. 2.6). A physical root has x > 1
//! (T1tr > 0) and `y = -L1/R1 = -L2/R2 > 0` (eq. 2.7).

use super::poly::{AffinePoly, Poly};
use super::rates::PairRates;
use crate::model::ImpurityProblem;

/// The impurity's HCS balance equations and their eliminant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpurityBalance {
    /// Rate forms of the pair 12 (impurity i = 1 with host j = 2, n2 = 1).
    pub rates: PairRates,
    /// Host theta = T2rot/T2tr used.
    pub theta: f64,
    /// Host cooling rate zeta used.
    pub zeta: f64,
    /// mu = m1/m2.
    pub mu: f64,
    /// Translational balance E1 (eq. 2.4).
    pub e1: AffinePoly,
    /// Rotational balance E2 (eq. 2.5).
    pub e2: AffinePoly,
    /// Eliminant Q(x) = L1 R2 - L2 R1 (eq. 2.6).
    pub quartic: Poly,
}

/// Largest condition of a determination of y (eq. 2.7) that keeps about 4 significant digits
/// (impurity-hcs.md §4.4, [`ImpurityBalance::tau_rot_reliable`]).
pub const TAU_ROT_RELIABLE: f64 = 1e12;

/// The determinations of tau_rot = y at a root (eq. 2.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TauRot {
    /// From the better-conditioned balance.
    pub best: Option<f64>,
    /// `(-L1/R1, -L2/R2)`.
    pub both: (Option<f64>, Option<f64>),
}

/// `y = -L/R` from one balance `L + R y = 0` (eq. 2.7); `None` where R vanishes or y is not
/// finite.
#[inline]
fn y_from(l: f64, r: f64) -> Option<f64> {
    (r != 0.0).then(|| -l / r).filter(|y| y.is_finite())
}

/// Impurity-host rate forms (i = impurity, j = host, n2 = 1).
#[inline(always)]
pub fn impurity_rates(p: &ImpurityProblem) -> PairRates {
    PairRates::in_dimension(p.dimension, &p.impurity, &p.host, &p.pair12, 1.0)
}

impl ImpurityBalance {
    /// Derive E1, E2 and Q from the rate forms by substitution (eqs. 2.2-2.6).
    pub fn derive(p: &ImpurityProblem, theta: f64, zeta: f64) -> Self {
        Self::derive_with_rates(p, impurity_rates(p), theta, zeta)
    }

    /// As [`ImpurityBalance::derive`] with the pair's rate forms given (`impurity_rates(p)`,
    /// already at hand on the per-point path).
    pub fn derive_with_rates(p: &ImpurityProblem, rates: PairRates, theta: f64, zeta: f64) -> Self {
        let mu = p.mass_ratio();
        let x = Poly::x();
        // eq. 2.2: temperatures as affine forms in y with polynomial coefficients in x
        let t1_tr = Poly::constant(mu) * (x * x - Poly::constant(1.0));
        let t = [
            AffinePoly::from_poly(t1_tr),                 // T_i^tr = T1tr
            AffinePoly::from_poly(Poly::constant(1.0)),   // T_j^tr = T2tr
            AffinePoly::times_y(Poly::constant(theta)),   // T_i^rot = theta y
            AffinePoly::from_poly(Poly::constant(theta)), // T_j^rot = theta
        ];
        let form = |c: &[f64; 4]| (0..4).fold(AffinePoly::zero(), |acc, k| acc + t[k] * c[k]);
        let kx = x * rates.k; // K v_12 with v_12 = x (eq. 2.3)
        let e1 = form(&rates.tr).mul_poly(kx) - t[0] * zeta;
        let e2 = form(&rates.rot).mul_poly(kx) - t[2] * zeta;
        let quartic = e1.eliminate(&e2);
        ImpurityBalance {
            rates,
            theta,
            zeta,
            mu,
            e1,
            e2,
            quartic,
        }
    }

    /// tau_tr = mu (x^2 - 1) for a root x.
    #[inline]
    pub fn tau_tr(&self, x: f64) -> f64 {
        self.mu * (x * x - 1.0)
    }

    /// Both determinations of y (eq. 2.7): `-L1/R1` and `-L2/R2` (`None` where R vanishes).
    #[inline(always)]
    pub fn tau_rot_both(&self, x: f64) -> (Option<f64>, Option<f64>) {
        (
            y_from(self.e1.l.eval(x), self.e1.r.eval(x)),
            y_from(self.e2.l.eval(x), self.e2.r.eval(x)),
        )
    }

    /// tau_rot = y from whichever balance determines it best (eq. 2.7); `None` if neither does.
    pub fn tau_rot(&self, x: f64) -> Option<f64> {
        self.tau_rot_all(x).best
    }

    /// Both determinations of y at a root x and the better-conditioned one, from a single
    /// evaluation of L1, R1, L2, R2 (eq. 2.7). "Better" = the equation whose y-coefficient is
    /// larger relative to the scale of its terms, `|R| / (sum |l_k| |x|^k + sum |r_k| |x|^k)`.
    pub fn tau_rot_all(&self, x: f64) -> TauRot {
        let (l1, r1, l2, r2) = (
            self.e1.l.eval(x),
            self.e1.r.eval(x),
            self.e2.l.eval(x),
            self.e2.r.eval(x),
        );
        let both = (y_from(l1, r1), y_from(l2, r2));
        let ax = x.abs();
        let (s1, s2) = (self.e1.r.eval_abs(ax), self.e2.r.eval_abs(ax));
        // relative size of the y-coefficient in each equation
        let w1 = if s1 > 0.0 {
            r1.abs() / (self.e1.l.eval_abs(ax) + s1)
        } else {
            0.0
        };
        let w2 = if s2 > 0.0 {
            r2.abs() / (self.e2.l.eval_abs(ax) + s2)
        } else {
            0.0
        };
        let best = if w1 >= w2 && r1 != 0.0 {
            both.0
        } else if r2 != 0.0 {
            both.1
        } else {
            None
        };
        TauRot { best, both }
    }

    /// Whether at least one determination of y at the root x (eq. 2.7) keeps about 4
    /// significant digits (impurity-hcs.md §4.4): for its L and R, the larger of the
    /// cancellation in their sums (scale / |value|) and their sensitivity to a rounding of x
    /// (|x p'(x)| / |p(x)|) stays below 1e12. Only called when a root's tau_rot is in doubt.
    #[inline(never)]
    pub fn tau_rot_reliable(&self, x: f64) -> bool {
        self.tau_rot_condition(x) < TAU_ROT_RELIABLE
    }

    /// Whether [`Self::tau_rot_condition`] at x is below `limit`: the same decision (also
    /// for NaN conditions: `min(c1, c2) < limit` iff `c1 < limit` or `c2 < limit`), with the
    /// second balance's condition evaluated only when the first's does not pass (the continued
    /// row's test of another root, impurity-hcs.md eqs. 8.12, 8.22).
    #[inline(always)]
    pub fn tau_rot_condition_below(&self, x: f64, limit: f64) -> bool {
        let cond = |p: &Poly| {
            let (v, d, scale) = p.eval_with_derivative(x);
            scale.max((x * d).abs()) / v.abs()
        };
        cond(&self.e1.l).max(cond(&self.e1.r)) < limit
            || cond(&self.e2.l).max(cond(&self.e2.r)) < limit
    }

    /// The condition of the better determination of y at x that [`Self::tau_rot_reliable`]
    /// compares with [`TAU_ROT_RELIABLE`] (§4.4): `min` over the two balances of the `max`
    /// over its L and R of `max(scale, |x p'(x)|) / |p(x)|`.
    #[inline]
    pub fn tau_rot_condition(&self, x: f64) -> f64 {
        let cond = |p: &Poly| {
            let (v, d, scale) = p.eval_with_derivative(x);
            scale.max((x * d).abs()) / v.abs()
        };
        let c1 = cond(&self.e1.l).max(cond(&self.e1.r));
        let c2 = cond(&self.e2.l).max(cond(&self.e2.r));
        c1.min(c2)
    }
}
