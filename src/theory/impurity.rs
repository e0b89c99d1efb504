//! The impurity's HCS: every root of the quartic, classified, and the physical branch
//! (derivations/impurity-hcs.md §3-§5).
//!
//! **Rule for the physical branch** (eq. 5.1): a root is *physical* when it is real, gives
//! `tau_tr > 0` and `tau_rot > 0`, and is a linearly stable fixed point of the scaled evolution
//! equations (both eigenvalues of the 2x2 Jacobian, eq. 3.3, have negative real parts). If several
//! roots qualify, the one reached by the time integration from equal temperatures is chosen
//! (eq. 5.2). If none qualifies, the outcome is a typed [`NoHcsReason`], never a NaN.

use super::host::{host_hcs, HostState};
use super::poly::CAP;
use super::polyroots::{all_roots, modulus, RootMethod};
use super::quartic::{impurity_rates, ImpurityBalance};
use super::rates::{PairRates, Temperatures};
use crate::model::ImpurityProblem;
use arrayvec::ArrayVec;
use num_complex::Complex64;
use serde::Serialize;

/// A root is treated as real when `|Im z| <= REAL_TOL |z|`: near a double root (where two
/// branches meet) the imaginary part is only determined to about sqrt(eps); the Newton polish on
/// the original balance equations then decides (impurity-hcs.md §4.3).
pub const REAL_TOL: f64 = 1e-7;

/// Mass and size ratios (m1/m2, sigma1/sigma2) inside which a "no positive root" verdict is
/// trusted: `[1/RATIO_VERIFIED, RATIO_VERIFIED]` (impurity-hcs.md §4.4). Outside, the quartic's
/// coefficients lose tau_rot to rounding (seen from m1/m2 ~ 9e19 on), and the verdict is reported as
/// [`NoHcsReason::Unresolved`] rather than as physics; positive roots that polish onto the
/// balance equations are reported at any ratio.
pub const RATIO_VERIFIED: f64 = 1e15;

/// Classification of one root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootKind {
    /// Complex root: no real temperatures.
    Complex,
    /// Real, but `tau_tr <= 0` or `tau_rot <= 0` (or x < 0: the spurious sign of the speed).
    NonPositive,
    /// Real, positive temperatures, linearly unstable fixed point.
    Unstable,
    /// Real, positive temperatures, linearly stable fixed point.
    Stable,
}

impl RootKind {
    /// The name the JSON uses (`"non_positive"`), for the human roots table too.
    pub fn name(self) -> &'static str {
        match self {
            RootKind::Complex => "complex",
            RootKind::NonPositive => "non_positive",
            RootKind::Unstable => "unstable",
            RootKind::Stable => "stable",
        }
    }
}

/// One root of the impurity polynomial with what it means.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Branch {
    /// The root x = sqrt(1 + tau_tr/mu) of the quartic (eq. 2.2).
    pub root: Complex64,
    /// Classification.
    pub kind: RootKind,
    /// tau_tr = T1tr/T2tr for real roots.
    pub tau_tr: Option<f64>,
    /// tau_rot = T1rot/T2rot for real roots (eq. 2.7).
    pub tau_rot: Option<f64>,
    /// Linear stability (real, positive roots only).
    pub stable: Option<bool>,
    /// Eigenvalues of the Jacobian of the scaled evolution equations (eq. 3.3), in units of
    /// n2 sigma2^2 sqrt(T2tr/m2), real positive roots only.
    pub eigenvalues: Option<[Complex64; 2]>,
    /// Relative residual of the original balance equations `max |xi_12 - zeta| / zeta` after polish.
    pub residual: Option<f64>,
    /// The physical branch (at most one branch is marked).
    pub physical: bool,
}

/// Why the impurity has no HCS.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoHcsReason {
    /// `beta22 = -1` and `beta12 > -1`: the host's spin never relaxes (theta unbounded), and it
    /// keeps feeding the impurity's spin through the rough 12 collisions.
    HostRotationDecoupled,
    /// `beta12 = -1`: the impurity's spin is never touched, so T1rot stays at its initial value
    /// while the host cools (tau_rot unbounded), or keeps its initial ratio if nothing cools.
    ImpurityRotationDecoupled,
    /// No real root has both temperatures positive.
    NoPositiveRoot,
    /// Positive roots exist, but every one is linearly unstable.
    NoStableRoot,
    /// Double precision cannot decide: the polynomial's coefficients or roots are not finite
    /// (parameters so extreme that the rates overflow), or a root with `T1tr > 0` has a
    /// `tau_rot` lost to cancellation that no polish on the balance equations recovers
    /// (impurity-hcs.md §4.4). Not a statement about the physics.
    Unresolved,
}

impl NoHcsReason {
    /// Plain-language explanation.
    pub fn describe(&self) -> &'static str {
        match self {
            NoHcsReason::HostRotationDecoupled => {
                "beta22 = -1: the host's spin is decoupled, T2rot/T2tr grows without bound (or stays at its initial value if alpha22 = 1), so there is no HCS for the impurity's rotation"
            }
            NoHcsReason::ImpurityRotationDecoupled => {
                "beta12 = -1: the impurity's spin is decoupled, T1rot stays at its initial value while the host cools, so T1rot/T2rot has no HCS value (tau_tr is the smooth-sphere value)"
            }
            NoHcsReason::NoPositiveRoot => {
                "no real root of the quartic has T1tr > 0 and T1rot > 0: the impurity's energy exchange with the host cannot keep pace with the host's cooling, so a temperature ratio grows without bound"
            }
            NoHcsReason::NoStableRoot => "every positive fixed point of the scaled equations is linearly unstable",
            NoHcsReason::Unresolved => {
                "undecided in double precision: the parameters are so extreme that the HCS polynomial overflows or its root loses T1rot/T2rot to cancellation (this says nothing about the physics; see derivations/impurity-hcs.md §4.4)"
            }
        }
    }
}

/// The impurity's HCS solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImpurityHcs {
    /// The host's state.
    pub host: HostState,
    /// Every root of the HCS polynomial (4 for the quartic; 3 when beta12 = -1; none if the
    /// host has no HCS).
    pub branches: ArrayVec<Branch, { CAP - 1 }>,
    /// Index of the physical branch.
    pub physical: Option<usize>,
    /// Why there is no HCS, when there is none.
    pub reason: Option<NoHcsReason>,
    /// Translational ratio when only translation has an HCS (beta12 = -1).
    pub tau_tr_only: Option<f64>,
    /// Route that produced the roots.
    pub method: Option<RootMethod>,
    /// Coefficients of the HCS polynomial in x, lowest degree first.
    pub polynomial: ArrayVec<f64, CAP>,
    /// How many real roots have positive temperatures.
    pub positive_roots: usize,
}

impl ImpurityHcs {
    /// The physical branch.
    pub fn physical_branch(&self) -> Option<&Branch> {
        self.physical.map(|k| &self.branches[k])
    }
    /// T1tr/T2tr of the HCS (also when only translation has one).
    pub fn tau_tr(&self) -> Option<f64> {
        self.physical_branch()
            .and_then(|b| b.tau_tr)
            .or(self.tau_tr_only)
    }
    /// T1rot/T2rot of the HCS.
    pub fn tau_rot(&self) -> Option<f64> {
        self.physical_branch().and_then(|b| b.tau_rot)
    }
    /// `"hcs"` or `"no_hcs"`.
    pub fn status(&self) -> &'static str {
        if self.physical.is_some() {
            "hcs"
        } else {
            "no_hcs"
        }
    }
}

/// Production rates of the impurity at ratios (theta, tau_tr, tau_rot), T2tr = 1 (eq. 3.1).
#[inline]
pub fn impurity_rates_at(r12: &PairRates, theta: f64, tau_tr: f64, tau_rot: f64) -> super::Rates {
    r12.rates(
        Temperatures {
            tr: tau_tr,
            rot: theta * tau_rot,
        },
        Temperatures {
            tr: 1.0,
            rot: theta,
        },
    )
}

/// Jacobian of `F = (zeta - xi_12^tr, zeta - xi_12^rot)` with respect to `(ln tau_tr, ln tau_rot)`
/// at fixed theta (eq. 3.3); the host block decouples and is always stable (eq. 3.4).
pub fn jacobian(r: &PairRates, mu: f64, theta: f64, tau_tr: f64, tau_rot: f64) -> [[f64; 2]; 2] {
    let t = [tau_tr, 1.0, theta * tau_rot, theta];
    let s_t: f64 = (0..4).map(|k| r.tr[k] * t[k]).sum();
    let s_r: f64 = (0..4).map(|k| r.rot[k] * t[k]).sum();
    jacobian_from_forms(r, mu, theta, tau_tr, tau_rot, s_t, s_r).0
}

/// [`jacobian`] given the forms `S_t = c.T`, `S_r = d.T` at the point (eq. 3.3), as
/// [`balance_and_jacobian`] has them from the residual (the same operations: bit-identical).
#[inline]
pub fn jacobian_from_forms(
    r: &PairRates,
    mu: f64,
    theta: f64,
    tau_tr: f64,
    tau_rot: f64,
    s_t: f64,
    s_r: f64,
) -> ([[f64; 2]; 2], f64) {
    let x = (1.0 + tau_tr / mu).sqrt();
    let k = r.k;
    let t1r = theta * tau_rot;
    let j11 = -k * (s_t / (2.0 * mu * x) + x * r.tr[0] - x * s_t / tau_tr);
    let j12 = -k * x * r.tr[2] * t1r / tau_tr;
    let j21 = -k * (tau_tr * s_r / (2.0 * mu * x * t1r) + x * r.rot[0] * tau_tr / t1r);
    let j22 = -k * x * (r.rot[2] - s_r / t1r);
    ([[j11, j12], [j21, j22]], x)
}

fn eigen2(j: &[[f64; 2]; 2]) -> [Complex64; 2] {
    super::polyroots::quadratic(
        1.0,
        -(j[0][0] + j[1][1]),
        j[0][0] * j[1][1] - j[0][1] * j[1][0],
    )
}

/// Residual of the balance equations (1.1), each relative to the scale of its own terms,
/// `K v sum_k |c_k T_k| / T1` (and zeta): the natural rounding floor (impurity-hcs.md §4.3).
pub fn balance_residual(r: &PairRates, theta: f64, zeta: f64, tt: f64, tr: f64) -> ([f64; 2], f64) {
    let (g, rel, _) = balance_terms(r, theta, zeta, tt, tr);
    (g, rel)
}

/// [`balance_residual`] and [`jacobian`] at one point from one evaluation of the forms
/// `c.T`, `d.T` (bit-identical to the two calls; impurity-hcs.md eq. 8.11), and the speed
/// variable `x = (1 + tau_tr/mu)^(1/2)` of eq. 2.2 the Jacobian uses (the same float as that
/// expression evaluated anew, eq. 8.16).
pub fn balance_and_jacobian(
    r: &PairRates,
    mu: f64,
    theta: f64,
    zeta: f64,
    tt: f64,
    tr: f64,
) -> ([f64; 2], f64, [[f64; 2]; 2], f64) {
    let (g, rel, [st, sr]) = balance_terms(r, theta, zeta, tt, tr);
    let (j, x) = jacobian_from_forms(r, mu, theta, tt, tr, st, sr);
    (g, rel, j, x)
}

/// The residual of [`balance_residual`], its relative size, and the forms `[c.T, d.T]`.
#[inline]
fn balance_terms(
    r: &PairRates,
    theta: f64,
    zeta: f64,
    tt: f64,
    tr: f64,
) -> ([f64; 2], f64, [f64; 2]) {
    let b = balance_parts(r, theta, zeta, tt, tr);
    (b.g, b.rel(), b.forms)
}

/// The balance equations (1.1) at one point before the division of the relative residual:
/// the residual `g`, the scales it is relative to, and the forms `[c.T, d.T]` (what
/// [`balance_residual`] computes, the same operations).
#[derive(Debug, Clone, Copy)]
pub struct BalanceParts {
    /// `xi_12^tr - zeta`, `xi_12^rot - zeta`.
    pub g: [f64; 2],
    /// `K v sum_k |c_k T_k| / T1tr + |zeta|` and the same with d over T1rot (§4.3).
    pub scale: [f64; 2],
    /// `S_t = c.T`, `S_r = d.T`.
    pub forms: [f64; 2],
}

impl BalanceParts {
    /// The relative residual `max_i |g_i| / scale_i` of [`balance_residual`].
    #[inline]
    pub fn rel(&self) -> f64 {
        (self.g[0].abs() / self.scale[0]).max(self.g[1].abs() / self.scale[1])
    }
}

/// The parts of [`balance_residual`] at `(tt, tr)` ([`BalanceParts`]).
#[inline]
pub fn balance_parts(r: &PairRates, theta: f64, zeta: f64, tt: f64, tr: f64) -> BalanceParts {
    let ti = Temperatures {
        tr: tt,
        rot: theta * tr,
    };
    let tj = Temperatures {
        tr: 1.0,
        rot: theta,
    };
    let t = [ti.tr, tj.tr, ti.rot, tj.rot];
    let kv = r.k * r.speed(ti, tj);
    let (mut st, mut sr, mut at, mut ar) = (0.0, 0.0, 0.0, 0.0);
    for ((tk, ctr), crot) in t.iter().zip(&r.tr).zip(&r.rot) {
        st += ctr * tk;
        sr += crot * tk;
        at += (ctr * tk).abs();
        ar += (crot * tk).abs();
    }
    BalanceParts {
        g: [kv * st / ti.tr - zeta, kv * sr / ti.rot - zeta],
        scale: [kv * at / ti.tr + zeta.abs(), kv * ar / ti.rot + zeta.abs()],
        forms: [st, sr],
    }
}

/// Newton polish of (tau_tr, tau_rot) on the original balance equations, in log variables,
/// with backtracking (impurity-hcs.md §4.3). Near beta12 = -1 the value of tau_rot given by
/// eq. 2.7 can be off by orders of magnitude (cancellation), so steps of up to e^20 are allowed.
/// Returns the polished pair and the relative residual (see `balance_residual`).
pub fn polish_on_balance(
    r: &PairRates,
    mu: f64,
    theta: f64,
    zeta: f64,
    mut tt: f64,
    mut tr: f64,
) -> (f64, f64, f64) {
    let (mut g, mut rel) = balance_residual(r, theta, zeta, tt, tr);
    for _ in 0..60 {
        // also stops on a NaN residual (a NaN compares false)
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(rel > 2.0 * f64::EPSILON) {
            break;
        }
        let j = jacobian(r, mu, theta, tt, tr); // dF/du with F = -g
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det == 0.0 || !det.is_finite() {
            break;
        }
        // Newton: dg/du = -J, so du = J^{-1} g
        let du0 = ((g[0] * j[1][1] - g[1] * j[0][1]) / det).clamp(-20.0, 20.0);
        let du1 = ((j[0][0] * g[1] - j[1][0] * g[0]) / det).clamp(-20.0, 20.0);
        let mut lambda = 1.0;
        let mut improved = false;
        for _ in 0..30 {
            let (nt, nr) = (tt * (lambda * du0).exp(), tr * (lambda * du1).exp());
            let (ng, nrel) = balance_residual(r, theta, zeta, nt, nr);
            if nrel.is_finite() && nrel < rel {
                (tt, tr, g, rel) = (nt, nr, ng, nrel);
                improved = true;
                break;
            }
            lambda *= 0.5;
        }
        if !improved {
            break;
        }
    }
    (tt, tr, rel)
}

/// Solve the impurity's HCS (host first, then the quartic, its roots, their classification).
pub fn impurity_hcs(p: &ImpurityProblem) -> ImpurityHcs {
    let host = host_hcs(p);
    impurity_hcs_with_host(p, host)
}

/// As [`impurity_hcs`], with the host state given.
pub fn impurity_hcs_with_host(p: &ImpurityProblem, host: HostState) -> ImpurityHcs {
    let r12 = impurity_rates(p);
    let mu = p.mass_ratio();
    let mut out = ImpurityHcs {
        host,
        branches: ArrayVec::new(),
        physical: None,
        reason: None,
        tau_tr_only: None,
        method: None,
        polynomial: ArrayVec::new(),
        positive_roots: 0,
    };
    let (theta, zeta) = match host {
        HostState::Hcs(h) => (h.theta, h.zeta),
        HostState::RotationDecoupled { zeta } => {
            if r12.eta != 0.0 {
                out.reason = Some(NoHcsReason::HostRotationDecoupled);
                return out;
            }
            // fully smooth: rotation irrelevant for translation; theta is arbitrary (use 1)
            (1.0, zeta)
        }
    };
    let bal = ImpurityBalance::derive_with_rates(p, r12, theta, zeta);
    if r12.eta == 0.0 {
        rotation_decoupled(&mut out, &bal, &r12, mu, theta);
        return out;
    }
    if !bal.quartic.coeffs().iter().all(|c| c.is_finite()) {
        out.reason = Some(NoHcsReason::Unresolved);
        return out;
    }
    let roots = all_roots(&bal.quartic);
    out.method = Some(roots.method);
    if !roots
        .roots
        .iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
    {
        out.reason = Some(NoHcsReason::Unresolved);
        return out;
    }
    out.polynomial = bal.quartic.coeffs()[..=bal.quartic.degree().unwrap_or(0)]
        .iter()
        .copied()
        .collect();
    let mut undecided = false;
    for z in roots.roots {
        let (b, lost) = classify(&bal, &r12, mu, theta, zeta, z);
        undecided |= lost;
        out.branches.push(b);
    }
    choose_physical(p, &mut out, undecided);
    out
}

/// beta12 = -1 (impurity-hcs.md eq. 2.8): R1 = 0, so `E1 = L1(x)` alone fixes tau_tr (a
/// cubic); every root is listed with its 1-D stability `d(zeta - xi_tr)/d ln tau_tr < 0`,
/// the first stable one is the translational HCS, and the reason is
/// [`NoHcsReason::ImpurityRotationDecoupled`] (tau_rot does not exist).
#[inline(never)]
fn rotation_decoupled(
    out: &mut ImpurityHcs,
    bal: &ImpurityBalance,
    r12: &PairRates,
    mu: f64,
    theta: f64,
) {
    let roots = all_roots(&bal.e1.l);
    out.method = Some(roots.method);
    out.polynomial = bal.e1.l.coeffs()[..=bal.e1.l.degree().unwrap_or(0)]
        .iter()
        .copied()
        .collect();
    let mut best: Option<f64> = None;
    for z in roots.roots {
        let real = z.im.abs() <= REAL_TOL * modulus(z).max(1.0);
        let (tau_tr, stable) = if real && z.re > 1.0 {
            let tt = bal.tau_tr(z.re);
            let j = jacobian(r12, mu, theta, tt, 1.0)[0][0];
            (Some(tt), Some(j < 0.0))
        } else {
            (real.then(|| bal.tau_tr(z.re)), None)
        };
        if stable == Some(true) && best.is_none() {
            best = tau_tr;
        }
        out.branches.push(Branch {
            root: if real { Complex64::new(z.re, 0.0) } else { z },
            kind: match (real, stable) {
                (false, _) => RootKind::Complex,
                (true, Some(true)) => RootKind::Stable,
                (true, Some(false)) => RootKind::Unstable,
                (true, None) => RootKind::NonPositive,
            },
            tau_tr,
            tau_rot: None,
            stable,
            eigenvalues: None,
            residual: None,
            physical: false,
        });
    }
    out.tau_tr_only = best;
    out.reason = Some(NoHcsReason::ImpurityRotationDecoupled);
}

/// The physical branch among the classified roots (impurity-hcs.md §5): the only stable one,
/// else (several) the one time integration reaches; with none, the reason: a positive root
/// that is unstable ([`NoHcsReason::NoStableRoot`]), a root the polish could not decide or a
/// point outside the verified range ([`NoHcsReason::Unresolved`]), else
/// [`NoHcsReason::NoPositiveRoot`].
#[inline]
fn choose_physical(p: &ImpurityProblem, out: &mut ImpurityHcs, undecided: bool) {
    let stable: ArrayVec<usize, { CAP - 1 }> = (0..out.branches.len())
        .filter(|&k| out.branches[k].kind == RootKind::Stable)
        .collect();
    out.positive_roots = out
        .branches
        .iter()
        .filter(|b| matches!(b.kind, RootKind::Stable | RootKind::Unstable))
        .count();
    let chosen = match stable.len() {
        0 => None,
        1 => Some(stable[0]),
        _ => Some(select_by_evolution(p, &out.branches, &stable)),
    };
    match chosen {
        Some(k) => {
            out.branches[k].physical = true;
            out.physical = Some(k);
        }
        None => {
            out.reason = Some(if out.positive_roots > 0 {
                NoHcsReason::NoStableRoot
            } else if undecided || !in_verified_range(p) {
                NoHcsReason::Unresolved
            } else {
                NoHcsReason::NoPositiveRoot
            });
        }
    }
}

/// Polish from the ladder of starting values `y0 = 1e3, 1e9, ..., 1e63` (impurity-hcs.md §4.4);
/// the first that solves the balance equations (residual < 1e-10) on this root's tau_tr.
#[cold]
#[inline(never)]
fn polish_ladder(
    r12: &PairRates,
    mu: f64,
    theta: f64,
    zeta: f64,
    tt: f64,
) -> Option<(f64, f64, f64)> {
    [
        1e3, 1e9, 1e15, 1e21, 1e27, 1e33, 1e39, 1e45, 1e51, 1e57, 1e63,
    ]
    .into_iter()
    .map(|y0| polish_on_balance(r12, mu, theta, zeta, tt, y0))
    .find(|p| p.2 < 1e-10 && on_root(p.0, tt))
}

/// A polish stayed on the root with `tau_tr = tt` (else it converged to another branch).
#[inline]
fn on_root(polished_tt: f64, tt: f64) -> bool {
    (polished_tt / tt - 1.0).abs() < 1e-6
}

/// Whether both ratios lie in `[1/RATIO_VERIFIED, RATIO_VERIFIED]`.
#[inline(always)]
pub fn in_verified_range(p: &ImpurityProblem) -> bool {
    let ok = |r: f64| (1.0 / RATIO_VERIFIED..=RATIO_VERIFIED).contains(&r);
    ok(p.mass_ratio()) && ok(p.size_ratio())
}

fn classify(
    bal: &ImpurityBalance,
    r12: &PairRates,
    mu: f64,
    theta: f64,
    zeta: f64,
    z: Complex64,
) -> (Branch, bool) {
    let real = z.im.abs() <= REAL_TOL * modulus(z).max(1.0);
    let mut b = Branch {
        root: z,
        kind: RootKind::Complex,
        tau_tr: None,
        tau_rot: None,
        stable: None,
        eigenvalues: None,
        residual: None,
        physical: false,
    };
    if !real {
        return (b, false);
    }
    let x = z.re;
    b.root = Complex64::new(x, 0.0);
    let tt = bal.tau_tr(x);
    b.tau_tr = Some(tt);
    b.kind = RootKind::NonPositive;
    if !(x > 0.0 && tt > 0.0) {
        // tau_rot only for information: the root is unphysical anyway
        let (y1, y2) = bal.tau_rot_both(x);
        b.tau_rot = y1.or(y2);
        return (b, false);
    }
    let y = bal.tau_rot_all(x);
    let tr = y.best;
    b.tau_rot = tr;
    // eq. 2.7 can lose tau_rot to cancellation (beta12 -> -1): when its two determinations
    // disagree in sign, try a ladder of starting values; a polish must stay on this root's
    // tau_tr (else it has converged to another branch)
    let same_root = |p: &(f64, f64, f64)| on_root(p.0, tt);
    let ladder = || polish_ladder(r12, mu, theta, zeta, tt);
    let reliability = std::cell::OnceCell::new(); // computed at most once, only when in doubt
    let reliable = || *reliability.get_or_init(|| bal.tau_rot_reliable(x));
    let mut laddered = false;
    let mut polished = match (tr, y.both) {
        (Some(tr), _) if tr > 0.0 => {
            Some(polish_on_balance(r12, mu, theta, zeta, tt, tr)).filter(same_root)
        }
        // both determinations negative and agreeing to 1e-6: two independent equations
        // give the same unphysical y, so it is not rounding; otherwise the full test (§4.4)
        (_, (Some(y1), Some(y2)))
            if y1 <= 0.0
                && y2 <= 0.0
                && ((y1 - y2).abs() <= 1e-6 * y1.abs().max(y2.abs()) || reliable()) =>
        {
            None
        }
        _ => {
            laddered = true;
            ladder()
        }
    };
    // a T1tr > 0 root whose tau_rot double precision may have lost (§4.4): eq. 2.7 may be
    // wrong by orders of magnitude, so restart from the ladder; if nothing polishes, undecided
    let mut undecided = false;
    if !polished.is_some_and(|p| p.2 <= 1e-6) {
        let positive = tr.is_some_and(|t| t > 0.0);
        undecided = positive || !reliable();
        if undecided && !laddered {
            polished = ladder().or(polished);
        }
    }
    let Some((tt, tr, res)) = polished else {
        return (b, undecided);
    };
    if res > 1e-6 {
        // not a solution of the balance equations after all
        b.residual = Some(res);
        return (b, undecided);
    }
    let x = (1.0 + tt / mu).sqrt();
    b.root = Complex64::new(x, 0.0);
    b.tau_tr = Some(tt);
    b.tau_rot = Some(tr);
    b.residual = Some(res);
    let ev = eigen2(&jacobian(r12, mu, theta, tt, tr));
    let stable = ev.iter().all(|e| e.re < 0.0);
    b.eigenvalues = Some(ev);
    b.stable = Some(stable);
    b.kind = if stable {
        RootKind::Stable
    } else {
        RootKind::Unstable
    };
    (b, false)
}

/// Several stable positive roots: choose the one the scaled evolution reaches from equal
/// temperatures (eq. 5.2); fall back to the one closest to equipartition in log distance.
fn select_by_evolution(p: &ImpurityProblem, branches: &[Branch], stable: &[usize]) -> usize {
    let dist = |b: &Branch, tt: f64, tr: f64| {
        (b.tau_tr.unwrap_or(1.0) / tt).ln().abs() + (b.tau_rot.unwrap_or(1.0) / tr).ln().abs()
    };
    let closest_to = |tt: f64, tr: f64| {
        *stable
            .iter()
            .min_by(|&&a, &&b| dist(&branches[a], tt, tr).total_cmp(&dist(&branches[b], tt, tr)))
            .expect("non-empty")
    };
    if let Ok(end) = super::evolution::relax(p, super::evolution::RatioState::equal(), 1e4) {
        if end.converged {
            return closest_to(end.state.tau_tr, end.state.tau_rot);
        }
    }
    closest_to(1.0, 1.0)
}

/// The branch-selection rule (impurity-hcs.md §5) on constructed root sets: paths that no
/// physical scene reaches (a scan of 2e6 random points always gave exactly one stable root).
#[cfg(test)]
mod selection_tests {
    use super::*;

    fn branch(kind: RootKind, tau_tr: f64, tau_rot: f64) -> Branch {
        Branch {
            root: Complex64::new(1.5, 0.0),
            kind,
            tau_tr: Some(tau_tr),
            tau_rot: Some(tau_rot),
            stable: Some(kind == RootKind::Stable),
            eigenvalues: None,
            residual: Some(0.0),
            physical: false,
        }
    }

    /// The paper scene's real result, with its branches replaced by `bs`, re-chosen.
    fn choose(bs: &[Branch]) -> ImpurityHcs {
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.953125, 1.25).unwrap();
        let mut out = impurity_hcs(&p);
        out.branches.clear();
        out.physical = None;
        out.reason = None;
        for b in bs {
            out.branches.push(*b);
        }
        choose_physical(&p, &mut out, false);
        out
    }

    #[test]
    fn only_unstable_positive_roots_give_no_stable_root() {
        let out = choose(&[
            branch(RootKind::Unstable, 2.0, 3.0),
            branch(RootKind::Complex, 1.0, 1.0),
        ]);
        assert_eq!(out.physical, None);
        assert_eq!(out.reason, Some(NoHcsReason::NoStableRoot));
        assert_eq!(out.positive_roots, 1);
        assert!(out.branches.iter().all(|b| !b.physical));
    }

    #[test]
    fn no_positive_root_is_said_so() {
        let out = choose(&[
            branch(RootKind::NonPositive, -1.0, 2.0),
            branch(RootKind::Complex, 1.0, 1.0),
        ]);
        assert_eq!(out.physical, None);
        assert_eq!(out.reason, Some(NoHcsReason::NoPositiveRoot));
        assert_eq!(out.positive_roots, 0);
    }

    /// Two stable roots: the one the scaled evolution from equal temperatures reaches (the
    /// scene's true HCS, 1.0671 / 2.624) is chosen over a decoy far from it, in either order.
    #[test]
    fn several_stable_roots_choose_the_one_time_integration_reaches() {
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.953125, 1.25).unwrap();
        let real = impurity_hcs(&p);
        let (tt, tr) = (real.tau_tr().unwrap(), real.tau_rot().unwrap());
        let truth = branch(RootKind::Stable, tt, tr);
        let decoy = branch(RootKind::Stable, 1.05, 2.3);
        for order in [[truth, decoy], [decoy, truth]] {
            let out = choose(&order);
            let k = out.physical.expect("a physical branch");
            assert_eq!(out.branches[k].tau_tr, Some(tt), "{order:?}");
            assert_eq!(out.branches.iter().filter(|b| b.physical).count(), 1);
            assert_eq!(out.reason, None);
        }
    }
}
