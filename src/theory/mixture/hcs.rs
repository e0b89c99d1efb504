//! The mixture's HCS: every real solution with positive temperatures of
//! `xi_1^tr = xi_1^rot = xi_2^tr = xi_2^rot`, classified, and the physical one
//! (derivations/mixture.md §2-§3).
//!
//! **Reduction to one variable** (eqs. 2.2-2.5). Unknowns `t = T1tr`, `a = T2rot`, `r = T1rot`
//! (T2tr = 1). At fixed t every speed factor is a constant, so the rate numerators are affine in
//! (a, r): the balance `xi_1^tr = xi_2^tr` is a *line* (2.3), `xi_2^tr = xi_2^rot` and
//! `xi_1^tr = xi_1^rot` are *conics* (2.4). The line meets the first conic in at most two points
//! (a closed-form quadratic), and the HCS are the zeros of the second conic on them, `F_±(t)` (2.5).
//!
//! **Every root** (eq. 2.6): `F_±` are scanned on a log grid of t ([`T_MIN`], [`T_MAX`],
//! [`PER_DECADE`] points per decade); sign changes are bisected to machine precision and local
//! minima of `|F|` without a sign change (double roots) are tried by Newton; every candidate is
//! polished by Newton on the original three balance equations and kept only if its residual is
//! below [`RESIDUAL_TOL`]. **Stability** (eq. 3.2): eigenvalues of the 3x3 Jacobian of the scaled
//! evolution (eq. 3.1). **Physical root** (eq. 3.3): the tracer's rule (impurity-hcs.md eq. 5.1-5.2).

use super::evolution::relax_mixture;
use super::rates::{MixtureRates, MixtureTemperatures};
use crate::model::MixtureProblem;
use crate::theory::poly::Poly;
use crate::theory::polyroots::all_roots;
use crate::theory::rates::{LinearForm, PairRates};
use crate::theory::{NoHcsReason, RatioState};
use nalgebra::{Matrix3, Vector3};
use num_complex::Complex64;
use serde::Serialize;

/// Smallest T1tr/T2tr scanned (times min(1, (m1/m2)^3)).
pub const T_MIN: f64 = 1e-14;
/// Largest T1tr/T2tr scanned (times max(1, (m1/m2)^3)).
pub const T_MAX: f64 = 1e14;
/// Grid points per decade of T1tr/T2tr.
pub const PER_DECADE: usize = 40;
/// Relative residual below which a polished point solves the balance equations.
pub const RESIDUAL_TOL: f64 = 1e-10;

/// One HCS solution of the mixture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MixtureBranch {
    /// theta = T2rot/T2tr.
    pub theta: f64,
    /// tau_tr = T1tr/T2tr.
    pub tau_tr: f64,
    /// tau_rot = T1rot/T2rot.
    pub tau_rot: f64,
    /// theta1 = T1rot/T1tr.
    pub theta1: f64,
    /// The common cooling rate zeta (units n2 sigma2^2 sqrt(T2tr/m2) for spheres,
    /// n2 sigma2 sqrt(T2tr/m2) for disks; conventions.md).
    pub zeta: f64,
    /// Eigenvalues of the 3x3 Jacobian of the scaled evolution (eq. 3.2), per host-host collision.
    pub eigenvalues: [Complex64; 3],
    /// All eigenvalues have negative real parts.
    pub stable: bool,
    /// Relative residual of the balance equations after polish.
    pub residual: f64,
    /// The physical root (at most one).
    pub physical: bool,
}

/// The mixture's HCS.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixtureHcs {
    /// Every real solution with positive temperatures, by increasing tau_tr.
    pub branches: Vec<MixtureBranch>,
    /// Index of the physical one.
    pub physical: Option<usize>,
    /// Why there is none.
    pub reason: Option<NoHcsReason>,
}

impl MixtureHcs {
    /// The physical branch.
    pub fn physical_branch(&self) -> Option<&MixtureBranch> {
        self.physical.map(|k| &self.branches[k])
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

/// An affine function `c + ka a + kr r` of (a, r) = (T2rot, T1rot).
#[derive(Debug, Clone, Copy, Default)]
struct Aff {
    c: f64,
    ka: f64,
    kr: f64,
}

impl std::ops::Add for Aff {
    type Output = Aff;
    fn add(self, o: Aff) -> Aff {
        Aff {
            c: self.c + o.c,
            ka: self.ka + o.ka,
            kr: self.kr + o.kr,
        }
    }
}

impl Aff {
    fn eval(&self, a: f64, r: f64) -> f64 {
        self.c + self.ka * a + self.kr * r
    }
    fn abs_eval(&self, a: f64, r: f64) -> f64 {
        self.c.abs() + (self.ka * a).abs() + (self.kr * r).abs()
    }
}

/// Which unknown a rotational slot holds.
#[derive(Clone, Copy)]
enum Rot {
    A,
    R,
}

/// `kv (f . T)` with `T = (ti_tr, tj_tr, rot_i, rot_j)` as an affine function of (a, r) (eq. 2.2).
fn form(f: &LinearForm, kv: f64, ti_tr: f64, tj_tr: f64, ri: Rot, rj: Rot) -> Aff {
    let mut out = Aff {
        c: kv * (f[0] * ti_tr + f[1] * tj_tr),
        ..Aff::default()
    };
    for (coef, slot) in [(f[2], ri), (f[3], rj)] {
        match slot {
            Rot::A => out.ka += kv * coef,
            Rot::R => out.kr += kv * coef,
        }
    }
    out
}

/// The rate numerators at fixed t (eq. 2.2): `tr1 = xi_1^tr T1tr`, `rot1 = xi_1^rot T1rot`,
/// `tr2 = xi_2^tr T2tr`, `rot2 = xi_2^rot T2rot`, affine in (a, r).
struct Numerators {
    tr1: Aff,
    rot1: Aff,
    tr2: Aff,
    rot2: Aff,
}

fn speed(r: &PairRates, ti: f64, tj: f64) -> f64 {
    (ti * r.inv_m_i + tj * r.inv_m_j).sqrt()
}

fn numerators(m: &MixtureRates, t: f64) -> Numerators {
    let k11 = m.r11.k * speed(&m.r11, t, t);
    let k12 = m.r12.k * speed(&m.r12, t, 1.0);
    let k21 = m.r21.k * speed(&m.r21, 1.0, t);
    let k22 = m.r22.k * speed(&m.r22, 1.0, 1.0);
    Numerators {
        tr1: form(&m.r11.tr, k11, t, t, Rot::R, Rot::R)
            + form(&m.r12.tr, k12, t, 1.0, Rot::R, Rot::A),
        rot1: form(&m.r11.rot, k11, t, t, Rot::R, Rot::R)
            + form(&m.r12.rot, k12, t, 1.0, Rot::R, Rot::A),
        tr2: form(&m.r22.tr, k22, 1.0, 1.0, Rot::A, Rot::A)
            + form(&m.r21.tr, k21, 1.0, t, Rot::A, Rot::R),
        rot2: form(&m.r22.rot, k22, 1.0, 1.0, Rot::A, Rot::A)
            + form(&m.r21.rot, k21, 1.0, t, Rot::A, Rot::R),
    }
}

/// The (at most two) real points of the line (2.3) on the conic `a tr2 = rot2` (2.4),
/// sorted by a, each with `F = (r tr1 - t rot1)/(|r tr1| + |t rot1|)` (2.5).
fn branch_values(m: &MixtureRates, t: f64) -> [Option<(f64, f64, f64)>; 2] {
    let n = numerators(m, t);
    // line: tr1 - t tr2 = 0
    let line = Aff {
        c: n.tr1.c - t * n.tr2.c,
        ka: n.tr1.ka - t * n.tr2.ka,
        kr: n.tr1.kr - t * n.tr2.kr,
    };
    // parametrise the line by u: a = a0 + a1 u, r = r0 + r1 u
    let (a0, a1, r0, r1) = if line.kr.abs() >= line.ka.abs() {
        if line.kr == 0.0 {
            return [None, None];
        }
        (0.0, 1.0, -line.c / line.kr, -line.ka / line.kr)
    } else {
        (-line.c / line.ka, -line.kr / line.ka, 0.0, 1.0)
    };
    // conic a tr2(a, r) - rot2(a, r) along the line: q2 u^2 + q1 u + q0
    let (tr2, rot2) = (&n.tr2, &n.rot2);
    let tr2_0 = tr2.c + tr2.ka * a0 + tr2.kr * r0;
    let tr2_1 = tr2.ka * a1 + tr2.kr * r1;
    let rot2_0 = rot2.c + rot2.ka * a0 + rot2.kr * r0;
    let rot2_1 = rot2.ka * a1 + rot2.kr * r1;
    let q2 = a1 * tr2_1;
    let q1 = a0 * tr2_1 + a1 * tr2_0 - rot2_1;
    let q0 = a0 * tr2_0 - rot2_0;
    let mut us: [Option<f64>; 2] = [None, None];
    if q2 == 0.0 {
        if q1 != 0.0 {
            us[0] = Some(-q0 / q1);
        }
    } else {
        let disc = q1 * q1 - 4.0 * q2 * q0;
        if disc >= 0.0 {
            let s = disc.sqrt();
            let qq = -0.5 * (q1 + q1.signum() * s);
            us[0] = Some(qq / q2);
            us[1] = if qq != 0.0 { Some(q0 / qq) } else { Some(0.0) };
        }
    }
    let mut pts: [Option<(f64, f64, f64)>; 2] = [None, None];
    for (k, u) in us.iter().enumerate() {
        if let Some(u) = *u {
            let (a, r) = (a0 + a1 * u, r0 + r1 * u);
            // no sign restriction here: the scan must see F continuous where a branch leaves
            // the positive quadrant; non-positive solutions are dropped after the polish
            if a.is_finite() && r.is_finite() {
                let lhs = r * n.tr1.eval(a, r);
                let rhs = t * n.rot1.eval(a, r);
                let scale = r * n.tr1.abs_eval(a, r) + t * n.rot1.abs_eval(a, r);
                if scale > 0.0 {
                    pts[k] = Some((a, r, (lhs - rhs) / scale));
                }
            }
        }
    }
    if let (Some(p), Some(q)) = (pts[0], pts[1]) {
        if q.0 < p.0 {
            pts.swap(0, 1);
        }
    } else if pts[0].is_none() {
        pts.swap(0, 1);
    }
    pts
}

/// Relative residuals of the three balances (eq. 2.1) at (t, a, r) = (T1tr, T2rot, T1rot).
fn residual(m: &MixtureRates, t: f64, a: f64, r: f64) -> [f64; 3] {
    let n = numerators(m, t);
    let (x1t, x1r) = (n.tr1.eval(a, r) / t, n.rot1.eval(a, r) / r);
    let (x2t, x2r) = (n.tr2.eval(a, r), n.rot2.eval(a, r) / a);
    let s1t = n.tr1.abs_eval(a, r) / t;
    let s1r = n.rot1.abs_eval(a, r) / r;
    let s2t = n.tr2.abs_eval(a, r);
    let s2r = n.rot2.abs_eval(a, r) / a;
    [
        (x1t - x2t) / (s1t + s2t),
        (x2t - x2r) / (s2t + s2r),
        (x1t - x1r) / (s1t + s1r),
    ]
}

fn norm(g: &[f64; 3]) -> f64 {
    g.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Newton on the three balances in log variables (eq. 2.7), forward-difference Jacobian, with
/// backtracking. Returns (t, a, r, residual).
fn polish(m: &MixtureRates, t: f64, a: f64, r: f64) -> (f64, f64, f64, f64) {
    let mut u = [t.ln(), a.ln(), r.ln()];
    let f = |u: &[f64; 3]| residual(m, u[0].exp(), u[1].exp(), u[2].exp());
    let mut g = f(&u);
    let mut res = norm(&g);
    for _ in 0..60 {
        if res.is_nan() || res <= 1e-15 {
            break;
        }
        let mut jac = Matrix3::zeros();
        for k in 0..3 {
            let h = 1e-7 * (1.0 + u[k].abs());
            let mut up = u;
            up[k] += h;
            let gp = f(&up);
            for i in 0..3 {
                jac[(i, k)] = (gp[i] - g[i]) / h;
            }
        }
        let Some(du) = jac.lu().solve(&Vector3::new(-g[0], -g[1], -g[2])) else {
            break;
        };
        let mut lambda = 1.0;
        let mut improved = false;
        for _ in 0..30 {
            let un = [
                u[0] + lambda * du[0].clamp(-5.0, 5.0),
                u[1] + lambda * du[1].clamp(-5.0, 5.0),
                u[2] + lambda * du[2].clamp(-5.0, 5.0),
            ];
            let gn = f(&un);
            let rn = norm(&gn);
            if rn.is_finite() && rn < res {
                (u, g, res) = (un, gn, rn);
                improved = true;
                break;
            }
            lambda *= 0.5;
        }
        if !improved {
            break;
        }
    }
    (u[0].exp(), u[1].exp(), u[2].exp(), res)
}

/// Jacobian of the scaled evolution (eq. 3.1) in `y = (ln theta, ln tau_tr, ln tau_rot)` by
/// central differences (step 1e-5: truncation ~1e-10 relative).
pub fn mixture_jacobian(m: &MixtureRates, s: RatioState) -> Matrix3<f64> {
    let y = [s.theta.ln(), s.tau_tr.ln(), s.tau_rot.ln()];
    let mut j = Matrix3::zeros();
    for k in 0..3 {
        let h = 1e-5;
        let (mut yp, mut ym) = (y, y);
        yp[k] += h;
        ym[k] -= h;
        let (fp, fm) = (m.scaled_rhs(&yp), m.scaled_rhs(&ym));
        for i in 0..3 {
            j[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    j
}

/// Eigenvalues of a 3x3 matrix from its characteristic cubic (eq. 3.2), by the project's
/// polynomial root finder (nalgebra's `complex_eigenvalues` can return NaN for 2x2 blocks with
/// real eigenvalues, see polyroots.rs).
pub fn eigenvalues3(j: &Matrix3<f64>) -> [Complex64; 3] {
    let tr = j.trace();
    let minors = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)] + j[(0, 0)] * j[(2, 2)]
        - j[(0, 2)] * j[(2, 0)]
        + j[(1, 1)] * j[(2, 2)]
        - j[(1, 2)] * j[(2, 1)];
    let det = j.determinant();
    // det(lambda - J) = lambda^3 - tr lambda^2 + minors lambda - det
    let roots = all_roots(&Poly::from_coeffs(&[-det, minors, -tr, 1.0])).roots;
    let mut out = [Complex64::new(f64::NAN, 0.0); 3];
    for (k, z) in roots.iter().take(3).enumerate() {
        out[k] = *z;
    }
    out.sort_by(|a, b| a.re.total_cmp(&b.re));
    out
}

/// Solve the mixture's HCS (eqs. 2.1-3.3).
pub fn mixture_hcs(p: &MixtureProblem) -> MixtureHcs {
    let m = MixtureRates::new(p);
    let mut out = MixtureHcs {
        branches: Vec::new(),
        physical: None,
        reason: None,
    };
    if m.rotation2_decoupled() {
        out.reason = Some(NoHcsReason::HostRotationDecoupled);
        return out;
    }
    if m.rotation1_decoupled() {
        out.reason = Some(NoHcsReason::ImpurityRotationDecoupled);
        return out;
    }
    let samples = sample_branches(&m, p.base.mass_ratio());
    let candidates = bracket_roots(&m, &samples);
    out.branches = polished_branches(&m, candidates);
    if !out.branches.iter().any(|b| b.stable) {
        // second route (eq. 3.3): the state the scaled evolution reaches from equal
        // temperatures, polished, in case the scan missed the attracting root
        if let Some(c) = relaxed_candidate(p) {
            out.branches = polished_branches(
                &m,
                out.branches
                    .iter()
                    .map(|b| (b.tau_tr, b.theta, b.tau_rot * b.theta))
                    .chain(std::iter::once(c))
                    .collect(),
            );
        }
    }
    choose_physical(p, &mut out);
    out
}

/// `(t, a, r)` = (T1tr, T2rot, T1rot) at the fixed point the scaled evolution reaches from
/// equal temperatures (eq. 3.3), if it converges.
fn relaxed_candidate(p: &MixtureProblem) -> Option<(f64, f64, f64)> {
    let e = relax_mixture(p, RatioState::equal(), 1e4).ok()?;
    let s = e.state;
    e.converged
        .then_some((s.tau_tr, s.theta, s.tau_rot * s.theta))
}

/// A sample of `F_±` (eq. 2.5) at `ln t`: `None` where the line misses the conic.
type Sample = (f64, [Option<f64>; 2]);

/// `F_±` on the log grid of `t` (eq. 2.6), widened for a heavy species 1 (tau_tr grows like
/// `(m1/m2)^3`, impurity-hcs.md §4.4), plus the edges where the line stops meeting the conic
/// (the two labels merge there, so a root between an edge and the next grid point is seen as
/// a sign change from the edge value), found by bisection on the number of intersections.
fn sample_branches(m: &MixtureRates, mass_ratio: f64) -> Vec<Sample> {
    let mu3 = mass_ratio.powi(3);
    let (t_lo, t_hi) = (T_MIN * mu3.min(1.0), T_MAX * mu3.max(1.0));
    let decades = (t_hi / t_lo).log10();
    let npts = (decades * PER_DECADE as f64).round() as usize + 1;
    let lt0 = t_lo.ln();
    let dlt = (t_hi / t_lo).ln() / (npts - 1) as f64;
    let mut samples: Vec<Sample> = Vec::with_capacity(npts + 8);
    let f_of = |lt: f64| {
        let v = branch_values(m, lt.exp());
        [v[0].map(|x| x.2), v[1].map(|x| x.2)]
    };
    let exists = |v: &[Option<f64>; 2]| v[0].is_some() as u8 + v[1].is_some() as u8;
    for k in 0..npts {
        let lt = lt0 + dlt * k as f64;
        let v = f_of(lt);
        if let Some(&(lp, vp)) = samples.last() {
            if exists(&vp) != exists(&v) {
                // bisect on the number of intersection points; keep the side with more
                let (mut l0, mut l1) = (lp, lt);
                let n0 = exists(&vp);
                for _ in 0..60 {
                    let lm = 0.5 * (l0 + l1);
                    if exists(&f_of(lm)) == n0 {
                        l0 = lm;
                    } else {
                        l1 = lm;
                    }
                }
                let (le, ve) = if exists(&vp) > exists(&v) {
                    (l0, f_of(l0))
                } else {
                    (l1, f_of(l1))
                };
                samples.push((le, ve));
            }
        }
        samples.push((lt, v));
    }
    samples
}

/// Candidate roots `(t, a, r)` on each label (eq. 2.6): exact zeros, bisected sign changes,
/// and local minima of `|F|` below 1e-2 without a sign change (near-double roots, left to
/// the polish).
fn bracket_roots(m: &MixtureRates, samples: &[Sample]) -> Vec<(f64, f64, f64)> {
    let mut candidates: Vec<(f64, f64, f64)> = Vec::new();
    for lab in 0..2 {
        let mut prev: Option<(f64, f64)> = None;
        let mut prev2: Option<(f64, f64)> = None;
        for &(lt, v) in samples {
            let Some(fv) = v[lab] else {
                (prev, prev2) = (None, None);
                continue;
            };
            if fv == 0.0 {
                if let Some((a, r, _)) = branch_values(m, lt.exp())[lab] {
                    candidates.push((lt.exp(), a, r));
                }
            } else if let Some((lp, fp)) = prev {
                if fp != 0.0 && fp.signum() != fv.signum() {
                    if let Some(c) = bisect(m, lab, lp, fp, lt) {
                        candidates.push(c);
                    }
                } else if let Some((_, fpp)) = prev2 {
                    // local minimum of |F| without a sign change: a near-double root
                    if fp.abs() < fpp.abs() && fp.abs() < fv.abs() && fp.abs() < 1e-2 {
                        if let Some((a, r, _)) = branch_values(m, lp.exp())[lab] {
                            candidates.push((lp.exp(), a, r));
                        }
                    }
                }
            }
            prev2 = prev;
            prev = Some((lt, fv));
        }
    }
    candidates
}

/// Every candidate with positive temperatures, polished by Newton on the three balances
/// (eq. 2.7) and kept when its residual is below [`RESIDUAL_TOL`], duplicates (1e-7) merged,
/// with its stability (eq. 3.2); sorted by tau_tr.
fn polished_branches(m: &MixtureRates, candidates: Vec<(f64, f64, f64)>) -> Vec<MixtureBranch> {
    let mut branches: Vec<MixtureBranch> = Vec::new();
    for (t, a, r) in candidates {
        if !(a > 0.0 && r > 0.0) {
            continue; // non-positive temperatures: not a state of the gas (eq. 2.6)
        }
        let (t, a, r, res) = polish(m, t, a, r);
        if res.is_nan() || res >= RESIDUAL_TOL {
            continue;
        }
        let dup = branches
            .iter()
            .any(|b| (b.tau_tr / t - 1.0).abs() < 1e-7 && (b.theta / a - 1.0).abs() < 1e-7);
        if dup {
            continue;
        }
        let s = RatioState {
            theta: a,
            tau_tr: t,
            tau_rot: r / a,
        };
        let ev = eigenvalues3(&mixture_jacobian(m, s));
        let rates = m.rates(MixtureTemperatures::from_ratios(a, t, r / a));
        branches.push(MixtureBranch {
            theta: a,
            tau_tr: t,
            tau_rot: r / a,
            theta1: r / t,
            zeta: rates.s2.tr,
            eigenvalues: ev,
            stable: ev.iter().all(|z| z.re < 0.0),
            residual: res,
            physical: false,
        });
    }
    branches.sort_by(|x, y| x.tau_tr.total_cmp(&y.tau_tr));
    branches
}

/// The physical root (eq. 3.3): the only stable one, else the one time integration reaches;
/// with none, why: no solution at all, or none stable.
fn choose_physical(p: &MixtureProblem, out: &mut MixtureHcs) {
    let stable: Vec<usize> = (0..out.branches.len())
        .filter(|&k| out.branches[k].stable)
        .collect();
    let chosen = match stable.len() {
        0 => None,
        1 => Some(stable[0]),
        _ => Some(select_by_evolution(p, &out.branches, &stable)),
    };
    if let Some(k) = chosen {
        out.branches[k].physical = true;
        out.physical = Some(k);
    } else {
        out.reason = Some(if out.branches.is_empty() {
            NoHcsReason::NoPositiveRoot
        } else {
            NoHcsReason::NoStableRoot
        });
    }
}

/// Bisection of F on one label between ln t = `l0` (value `f0`) and `l1` (eq. 2.6). The branch
/// is followed by continuity, not by its label: where one intersection of the line and the
/// conic runs off to infinity (the quadratic's leading coefficient changes sign), the other
/// one takes label 0 for a moment, so at each midpoint the point nearest in `a` to the last
/// one on the branch is taken.
fn bisect(
    m: &MixtureRates,
    lab: usize,
    mut l0: f64,
    f0: f64,
    mut l1: f64,
) -> Option<(f64, f64, f64)> {
    let s0 = f0.signum();
    let mut a_last = branch_values(m, l0.exp())[lab]?.0;
    let mut last = None;
    for _ in 0..64 {
        let lm = 0.5 * (l0 + l1);
        if lm == l0 || lm == l1 {
            break;
        }
        let (a, r, fm) = branch_values(m, lm.exp())
            .into_iter()
            .flatten()
            .min_by(|p, q| (p.0 - a_last).abs().total_cmp(&(q.0 - a_last).abs()))?;
        a_last = a;
        last = Some((lm.exp(), a, r));
        if fm == 0.0 {
            break;
        }
        if fm.signum() == s0 {
            l0 = lm;
        } else {
            l1 = lm;
        }
    }
    last
}

/// Several stable roots: the one the scaled evolution reaches from equal temperatures (eq. 3.3);
/// the closest to equipartition if the integration does not converge.
fn select_by_evolution(p: &MixtureProblem, branches: &[MixtureBranch], stable: &[usize]) -> usize {
    let dist = |b: &MixtureBranch, s: RatioState| {
        (b.theta / s.theta).ln().abs()
            + (b.tau_tr / s.tau_tr).ln().abs()
            + (b.tau_rot / s.tau_rot).ln().abs()
    };
    let target = relax_mixture(p, RatioState::equal(), 1e4)
        .ok()
        .filter(|e| e.converged)
        .map_or(RatioState::equal(), |e| e.state);
    *stable
        .iter()
        .min_by(|&&a, &&b| dist(&branches[a], target).total_cmp(&dist(&branches[b], target)))
        .expect("non-empty")
}

/// The physical HCS along x1 (the `mixture` figure's theory lines): `(x1, branch)` for each x1
/// in `x1s` that has one.
pub fn mixture_curve(
    base: &crate::model::ImpurityProblem,
    pair11: Option<crate::model::PairCoefficients>,
    x1s: &[f64],
) -> Vec<(f64, MixtureBranch)> {
    x1s.iter()
        .filter_map(|&x1| {
            let p = MixtureProblem::new(*base, pair11, x1).ok()?;
            Some((x1, *mixture_hcs(&p).physical_branch()?))
        })
        .collect()
}
