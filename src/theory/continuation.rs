//! The physical branch continued along a sweep: Newton on the balance equations from the
//! neighbouring row's solution, then a certificate that the solution reached is the branch
//! §5 chooses; anything not certified goes to the full route
//! ([`super::impurity::impurity_hcs_with_host`]). derivations/impurity-hcs.md §8.

use super::host::HostState;
use super::impurity::{
    balance_parts, in_verified_range, jacobian, jacobian_from_forms, BalanceParts, ImpurityHcs,
    RootKind, REAL_TOL,
};
use super::poly::Poly;
use super::polyroots::{modulus, quadratic};
use super::quartic::{impurity_rates, ImpurityBalance, TAU_ROT_RELIABLE};
use super::quartic_closed::closed_balance;
use crate::model::ImpurityProblem;
use num_complex::Complex64;

/// The certificate's margin around x = 1 (eq. 8.4): every other real root of the quartic
/// must lie outside `[1 - X_MARGIN, 1 + X_MARGIN]`, far beyond the full route's error in a
/// simple root (§4.1's gate accepts a backward error of 1e-11), so that the full route puts it
/// on the same side of x = 1 (`tau_tr` of the same sign).
pub const X_MARGIN: f64 = 1e-6;

/// Relative margin of the stability test (eq. 8.3): `det J > STABLE_MARGIN (tr J)^2`, so the
/// eigenvalue nearest zero is at least `STABLE_MARGIN |tr J|` from it, far above rounding.
pub const STABLE_MARGIN: f64 = 1e-9;

/// Agreement asked of eq. 2.7's `tau_rot` at the continued root with the continued `tau_rot`
/// (eq. 8.2): the full route's polish then starts on this root (its `on_root` test is 1e-6).
pub const Y_AGREEMENT: f64 = 1e-6;

/// The band of `|Im z| / max(|z|, 1)` around §4.3's [`REAL_TOL`] in which a root of the
/// deflated quartic is called neither real nor complex (eq. 8.5): a factor 10 either side.
pub const REAL_BAND: f64 = 10.0;

/// The agreement of the two determinations of `tau_rot` (eq. 2.7) asked at another real root
/// with x > 1 for it to count as not positive (eq. 8.5): ten times tighter than the full
/// route's 1e-6 (`classify`).
pub const Y_NEGATIVE_AGREEMENT: f64 = 1e-7;

/// The condition §4.4's reliability test may reach at another real root with x > 1 for the
/// certificate (eq. 8.12): ten times below the full route's [`TAU_ROT_RELIABLE`], so that the
/// full route, with its own coefficients (eq. 8.10) and its own root, finds it reliable too.
pub const RELIABLE_MARGIN: f64 = 10.0;

/// A Newton step in `ln tau` below which `exp` is replaced by its Taylor polynomial of degree
/// 4 (eq. 8.11): the remainder `du^5/120 < 1e-22` is far below an ulp.
pub const SHORT_STEP: f64 = 1e-4;

/// A row's continued HCS (eq. 8.1): the physical branch's `(tau_tr, tau_rot)` and a real
/// root of the quartic deflated by the physical one (the next row's Newton start for it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continued {
    /// T1tr/T2tr.
    pub tau_tr: f64,
    /// T1rot/T2rot.
    pub tau_rot: f64,
    /// A real root x of the deflated quartic (eq. 8.4), another branch than the physical one.
    pub spare: f64,
}

impl Continued {
    /// The state of a row the full route solved: its physical branch and another real root
    /// (`None` without an HCS or another real root: the next row takes the full route too).
    pub fn from_full(h: &ImpurityHcs) -> Option<Continued> {
        let k = h.physical?;
        let b = &h.branches[k];
        let spare = h
            .branches
            .iter()
            .enumerate()
            .find(|(i, o)| *i != k && o.root.im == 0.0 && o.kind != RootKind::Complex)?
            .1
            .root
            .re;
        Some(Continued {
            tau_tr: b.tau_tr?,
            tau_rot: b.tau_rot?,
            spare,
        })
    }
}

/// The start of a row's Newton iteration from the rows before it in its block (eqs. 8.1,
/// 8.11): the previous solution, the line through the two previous ones in log variables, or
/// the parabola through the three previous ones when all of `before` are given
/// (`before = [row k - 1, row k - 2]` for row k + 1, `prev` = row k).
#[inline(always)]
pub fn predict(prev: Continued, before: [Option<Continued>; 2]) -> Continued {
    match before {
        [Some(b), Some(b2)] => {
            // u_{k+1} = 3 u_k - 3 u_{k-1} + u_{k-2}, error O(h^3)
            let cube = |r: f64| r * r * r;
            Continued {
                tau_tr: b2.tau_tr * cube(prev.tau_tr / b.tau_tr),
                tau_rot: b2.tau_rot * cube(prev.tau_rot / b.tau_rot),
                spare: 3.0 * (prev.spare - b.spare) + b2.spare,
            }
        }
        [Some(b), None] => Continued {
            tau_tr: prev.tau_tr * (prev.tau_tr / b.tau_tr),
            tau_rot: prev.tau_rot * (prev.tau_rot / b.tau_rot),
            spare: 2.0 * prev.spare - b.spare,
        },
        _ => prev,
    }
}

/// The rows a block's next row is continued from (eq. 8.1): the last three rows' solutions,
/// newest first, as far back as the last row the full route solved (included).
#[derive(Debug, Clone, Copy, Default)]
pub struct Trail {
    rows: [Option<Continued>; 3],
}

impl Trail {
    /// Nothing to continue from (a block's start, an invalid point).
    pub fn clear(&mut self) {
        self.rows = [None; 3];
    }

    /// The start predicted for the next row ([`predict`]), `None`: take the full route.
    #[inline(always)]
    pub fn start(&self) -> Option<Continued> {
        let [prev, b, b2] = self.rows;
        prev.map(|p| predict(p, [b, b.and(b2)]))
    }

    /// After a continued row.
    pub fn continued(&mut self, c: Continued) {
        self.rows = [Some(c), self.rows[0], self.rows[1]];
    }

    /// After a row the full route solved (its state, [`Continued::from_full`]).
    pub fn full(&mut self, c: Option<Continued>) {
        self.rows = [c, None, None];
    }
}

/// The HCS of `p` continued from `start` (eqs. 8.1-8.5): `Some` only when the polished
/// solution is certified to be the physical branch of §5, else `None` (the caller takes the
/// full route).
// `inline(always)`, as its stages: into each version of `Plan::tracer_rows` (baseline and
// x86-64-v3), whose target features reach inlined code only (impurity-hcs.md eq. 8.26)
#[inline(always)]
pub fn continued_hcs(p: &ImpurityProblem, host: HostState, start: Continued) -> Option<Continued> {
    // outside the verified ratios (§4.4) the full route's roots lose digits and it may say
    // unresolved: never continued there
    let HostState::Hcs(h) = host else {
        return None;
    };
    if !in_verified_range(p) {
        return None;
    }
    let (theta, zeta) = (h.theta, h.zeta);
    let r12 = impurity_rates(p);
    if r12.eta == 0.0 {
        return None;
    }
    let mu = p.mass_ratio();
    // eq. 8.1: Newton on the balance equations (1.1), to the full route's stopping residual
    // x = (1 + tt/mu)^(1/2) as the Jacobian at the solution computed it (eq. 8.16)
    let (tt, tr, j, x) = newton(&r12, mu, theta, zeta, start.tau_tr, start.tau_rot)?;
    // eq. 8.3: linearly stable (the Jacobian at the solution), with a margin
    let (trace, det) = (j[0][0] + j[1][1], j[0][0] * j[1][1] - j[0][1] * j[1][0]);
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(trace < 0.0 && det > STABLE_MARGIN * trace * trace) {
        return None;
    }
    // eq. 8.10: E1, E2, Q in closed form (the full route derives them by the generic algebra)
    let bal = closed_balance(mu, r12, theta, zeta);
    // eq. 8.2: both determinations of tau_rot (eq. 2.7) at this root agree with it, so the
    // full route's (the better of the two) does
    let agrees = |y: Option<f64>| y.is_some_and(|y| (y / tr - 1.0).abs() < Y_AGREEMENT);
    let (y1, y2) = bal.tau_rot_both(x);
    if !(agrees(y1) && agrees(y2)) {
        return None;
    }
    // eqs. 8.4-8.5: the other three roots, each certified not physical
    let (spare, pair) = other_roots(&bal.quartic, x, start.spare)?;
    // the three in turn as `all` would test them, with no closure or iterator (functions of
    // their own, outside the version of the kernel being compiled, eq. 8.26)
    let certified = other_not_physical(&bal, Complex64::new(spare, 0.0))
        && other_not_physical(&bal, pair[0])
        && other_not_physical(&bal, pair[1]);
    certified.then_some(Continued {
        tau_tr: tt,
        tau_rot: tr,
        spare,
    })
}

/// Newton steps allowed from the predicted start (eq. 8.1): from a neighbour's solution one or
/// two reach the stopping residual; more means the start was not close.
pub const NEWTON_STEPS: usize = 4;

/// Largest Newton step in `ln tau` accepted (eq. 8.1): the start must already be within 10 %.
pub const NEWTON_REACH: f64 = 0.1;

/// Newton on the balance equations (1.1) in `u = (ln tau_tr, ln tau_rot)` from `(tt, tr)`
/// (eqs. 8.1, 8.11): full steps `du = J^-1 g` (the step of `polish_on_balance`, without its
/// backtracking), at most [`NEWTON_STEPS`], each below [`NEWTON_REACH`], until the relative
/// residual is at most 2 eps, the full route's stopping test; with the Jacobian (eq. 3.3)
/// there, each point's residual and Jacobian from one evaluation of the rate forms, and
/// `x = (1 + tau_tr/mu)^(1/2)` at the solution (eq. 8.16). `None` if it is not reached.
#[inline(always)]
pub fn newton(
    r: &super::rates::PairRates,
    mu: f64,
    theta: f64,
    zeta: f64,
    mut tt: f64,
    mut tr: f64,
) -> Option<(f64, f64, [[f64; 2]; 2], f64)> {
    let mut b = balance_parts(r, theta, zeta, tt, tr);
    // the Jacobian where the last step was taken from, stands for the solution's (eq. 8.21)
    let mut last_j = None;
    for step in 0..=NEWTON_STEPS {
        if converged(&b) {
            let ok = tt.is_finite() && tr.is_finite() && tt > 0.0 && tr > 0.0;
            let (j, x) = match last_j {
                // x as jacobian_from_forms computes it (eq. 8.16)
                Some(j) => (j, (1.0 + tt / mu).sqrt()),
                None => jacobian_from_forms(r, mu, theta, tt, tr, b.forms[0], b.forms[1]),
            };
            return ok.then_some((tt, tr, j, x));
        }
        let (j, _) = jacobian_from_forms(r, mu, theta, tt, tr, b.forms[0], b.forms[1]);
        let g = b.g;
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let du0 = (g[0] * j[1][1] - g[1] * j[0][1]) / det;
        let du1 = (j[0][0] * g[1] - j[1][0] * g[0]) / det;
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if step == NEWTON_STEPS || !(du0.abs() <= NEWTON_REACH && du1.abs() <= NEWTON_REACH) {
            return None;
        }
        (tt, tr) = (tt * step_exp(du0), tr * step_exp(du1));
        last_j = (du0.abs().max(du1.abs()) <= JACOBIAN_REUSE).then_some(j);
        b = balance_parts(r, theta, zeta, tt, tr);
    }
    None
}

/// The largest last Newton step after which the Jacobian where it started stands for the
/// solution's in the stability test (eq. 8.21): `J` moves by ~1e-12 of its terms, a thousandth
/// of the test's margin [`STABLE_MARGIN`].
pub const JACOBIAN_REUSE: f64 = 1e-12;

/// Half-width of the band around `2 eps scale` in which [`converged`] divides (eq. 8.22).
const CONVERGED_BAND: f64 = 1.0 / (1u64 << 40) as f64;

/// The full route's stopping test `max_i |g_i| / scale_i <= 2 eps` ([`BalanceParts::rel`]),
/// the same decision without the divisions (eq. 8.22): with `c = 2 eps` a power of two,
/// `c scale` is exact, and `|g| <= c scale (1 - 2^-40)` (computed) implies the rounded
/// quotient is at most c, `|g| > c scale (1 + 2^-40)` that it exceeds c; in the band between,
/// or for a scale that is not normal and finite, the quotient itself decides.
#[inline]
pub fn converged(b: &BalanceParts) -> bool {
    const C: f64 = 2.0 * f64::EPSILON;
    let decide = |g: f64, s: f64| {
        let a = g.abs();
        if !(a.is_finite() && s.is_finite() && s >= 1e-290) {
            return None;
        }
        let cs = C * s;
        if a <= cs * (1.0 - CONVERGED_BAND) {
            Some(true)
        } else if a > cs * (1.0 + CONVERGED_BAND) {
            Some(false)
        } else {
            None
        }
    };
    match (decide(b.g[0], b.scale[0]), decide(b.g[1], b.scale[1])) {
        (Some(d0), Some(d1)) => d0 && d1,
        _ => b.rel() <= C,
    }
}

/// `exp(du)` for a Newton step in `ln tau` (eq. 8.11): below [`SHORT_STEP`] its Taylor
/// polynomial of degree 4 (remainder below 1e-22 relative), else `exp`.
#[inline]
fn step_exp(du: f64) -> f64 {
    if du.abs() < SHORT_STEP {
        1.0 + du * (1.0 + du * (0.5 + du * (1.0 / 6.0 + du * (1.0 / 24.0))))
    } else {
        du.exp()
    }
}

/// The roots of `q / (x - r)` (the quartic deflated by its root `r`, eq. 8.4): a real root of
/// the cubic by Newton from `guess`, and the two roots of the quadratic left after it.
/// `None` if Newton does not converge or the cubic's backward error exceeds 1e-12.
#[inline(always)]
pub fn other_roots(q: &Poly, r: f64, guess: f64) -> Option<(f64, [Complex64; 2])> {
    let a = q.coeffs();
    if a[4] == 0.0 || !a.iter().all(|c| c.is_finite()) || !guess.is_finite() {
        return None;
    }
    // synthetic division: q = (x - r) (b3 x^3 + b2 x^2 + b1 x + b0) + remainder
    let b3 = a[4];
    let b2 = a[3] + r * b3;
    let b1 = a[2] + r * b2;
    let b0 = a[1] + r * b1;
    let cubic = Poly::from_coeffs(&[b0, b1, b2, b3]);
    let mut z = guess;
    let mut converged = false;
    for _ in 0..12 {
        let (v, d, _) = cubic.eval_with_derivative(z);
        let step = v / d;
        if !step.is_finite() {
            return None;
        }
        z -= step;
        if step.abs() <= 4.0 * f64::EPSILON * z.abs() {
            converged = true;
            break;
        }
    }
    let (v, _, scale) = cubic.eval_with_derivative(z);
    if !converged || v.abs() > 1e-12 * scale {
        return None;
    }
    // and the quadratic b3 x^2 + c1 x + c0 = cubic / (x - z)
    let c1 = b2 + z * b3;
    let c0 = b1 + z * c1;
    Some((z, quadratic(b3, c1, c0)))
}

/// Whether the full route classifies the root `z` of the deflated quartic as not physical
/// (eq. 8.5), with margins: complex (|Im z| well above §4.3's tolerance), real with x well
/// below 1 (`tau_tr < 0`), or real with x well above 1 and both determinations of `tau_rot`
/// (eq. 2.7) negative, agreeing and reliable (§4.4), so the full route does not polish it.
#[inline(always)]
fn other_not_physical(bal: &ImpurityBalance, z: Complex64) -> bool {
    // a root with Im z = 0 exactly passes neither band test whatever its modulus (eq. 8.22)
    if z.im != 0.0 {
        let m = modulus(z).max(1.0);
        if z.im.abs() > REAL_BAND * REAL_TOL * m {
            return true;
        }
        if z.im.abs() >= REAL_TOL / REAL_BAND * m {
            return false;
        }
    }
    let x = z.re;
    if x < 1.0 - X_MARGIN {
        return true;
    }
    if x <= 1.0 + X_MARGIN {
        return false;
    }
    // eq. 8.12: reliable with a margin (the condition last: eq. 8.22)
    match bal.tau_rot_both(x) {
        (Some(y1), Some(y2)) => {
            y1 < 0.0
                && y2 < 0.0
                && (y1 - y2).abs() <= Y_NEGATIVE_AGREEMENT * y1.abs().max(y2.abs())
                && bal.tau_rot_condition_below(x, TAU_ROT_RELIABLE / RELIABLE_MARGIN)
        }
        _ => false,
    }
}

/// The condition number of the balance equations at `(tau_tr, tau_rot)` for the polish's
/// stopping test (eq. 8.7): `kappa = max_i sum_j |(J^-1)_ij| S_j`, with `J` the Jacobian of
/// eq. 3.3 and `S_j` the scale the relative residual divides by (`K v sum_k |c_k T_k| / T1 +
/// zeta`, the same for d). A solution with relative residual `r` lies within about
/// `r kappa` of the exact one in `ln tau_tr` and `ln tau_rot`.
pub fn balance_condition(
    r: &super::rates::PairRates,
    mu: f64,
    theta: f64,
    zeta: f64,
    tau_tr: f64,
    tau_rot: f64,
) -> f64 {
    let t = [tau_tr, 1.0, theta * tau_rot, theta];
    let kv = r.k * (tau_tr * r.inv_m_i + r.inv_m_j).sqrt();
    let at: f64 = (0..4).map(|k| (r.tr[k] * t[k]).abs()).sum();
    let ar: f64 = (0..4).map(|k| (r.rot[k] * t[k]).abs()).sum();
    let s = [kv * at / t[0] + zeta.abs(), kv * ar / t[2] + zeta.abs()];
    let j = jacobian(r, mu, theta, tau_tr, tau_rot);
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv = [
        [j[1][1] / det, -j[0][1] / det],
        [-j[1][0] / det, j[0][0] / det],
    ];
    (0..2)
        .map(|i| inv[i][0].abs() * s[0] + inv[i][1].abs() * s[1])
        .fold(0.0, f64::max)
}
