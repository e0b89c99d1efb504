//! The continued row's kernel ([`super::continuation::continued_hcs`], eqs. 8.1-8.5, 8.10-8.12,
//! 8.16, 8.21-8.22) over four rows at once, a structure of arrays ([`L4`] lanes, a mask for the
//! lanes still on the fast path): four blocks of a sweep advanced in lockstep, so their
//! divisions and square roots issue as vector instructions (derivations/impurity-hcs.md
//! §8.27-8.28). Every lane performs the scalar kernel's IEEE operations in the same order, so a
//! lane the kernel accepts has the scalar kernel's answer bit for bit, and a lane it rejects
//! is one the scalar kernel rejects by the same test on the same numbers; the one case it does
//! not follow (the deflated quartic's last two roots complex, or a vanishing `q` in the
//! quadratic) is handed back for the scalar kernel. Only `exp` of a long Newton step and
//! Newton's stopping test inside its band (eq. 8.22) run lane by lane, as the scalar functions.

// the lanes index parallel arrays as the scalar code does (slots of a form, of a polynomial)
#![allow(clippy::needless_range_loop)]

use super::continuation::{
    Continued, JACOBIAN_REUSE, NEWTON_REACH, NEWTON_STEPS, RELIABLE_MARGIN, SHORT_STEP,
    STABLE_MARGIN, X_MARGIN, Y_AGREEMENT, Y_NEGATIVE_AGREEMENT,
};
use super::impurity::BalanceParts;
use super::quartic::TAU_ROT_RELIABLE;
use super::quartic_closed::{closed_coefficients, ClosedCoefficients};
use super::rates::PairRates;
use crate::model::{PairCoefficients, Species};
use crate::util::lanes::{L4, M4};

/// Four rows' inputs: their pairs' rate forms, `mu = m1/m2`, the host's `theta`, `zeta` and
/// each row's predicted start (eq. 8.11).
#[derive(Debug, Clone, Copy)]
pub struct LaneRows {
    /// K of each row.
    pub k: L4,
    /// 1/m_i.
    pub inv_m_i: L4,
    /// 1/m_j.
    pub inv_m_j: L4,
    /// eta_ij of the given lanes.
    pub eta: L4,
    /// The translational form c.
    pub c: [L4; 4],
    /// The rotational form d.
    pub d: [L4; 4],
    /// m1/m2.
    pub mu: L4,
    /// The host's theta.
    pub theta: L4,
    /// The host's zeta.
    pub zeta: L4,
    /// The start's tau_tr.
    pub tt: L4,
    /// The start's tau_rot.
    pub tr: L4,
    /// The start's spare root.
    pub spare: L4,
    /// The lanes whose rates are to be formed here from the species (spheres:
    /// [`LaneRows::set_species`]), the others' given ([`LaneRows::set`]).
    pub raw: M4,
    /// m_i, sigma_i, kappa_i, m_j, sigma_j, kappa_j, alpha_ij, beta_ij of the raw lanes.
    pub species: [L4; 8],
}

impl LaneRows {
    /// Lane `l` set to one row's rates, problem constants and start.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn set(&mut self, l: usize, r: &PairRates, mu: f64, theta: f64, zeta: f64, s: Continued) {
        self.k.0[l] = r.k;
        self.inv_m_i.0[l] = r.inv_m_i;
        self.inv_m_j.0[l] = r.inv_m_j;
        self.eta.0[l] = r.eta;
        for i in 0..4 {
            self.c[i].0[l] = r.tr[i];
            self.d[i].0[l] = r.rot[i];
        }
        self.mu.0[l] = mu;
        self.theta.0[l] = theta;
        self.zeta.0[l] = zeta;
        self.tt.0[l] = s.tau_tr;
        self.tr.0[l] = s.tau_rot;
        self.spare.0[l] = s.spare;
        self.raw.set(l, false);
    }

    /// Lane `l` set to a row of spheres whose rate forms (`PairRates::new` with n_j = 1, as
    /// `impurity_rates` takes them in 3D) and `mu = m_i/m_j` the kernel forms in the lanes.
    #[inline(always)]
    pub fn set_species(
        &mut self,
        l: usize,
        (si, sj, pair): (&Species, &Species, &PairCoefficients),
        theta: f64,
        zeta: f64,
        s: Continued,
    ) {
        let v = [
            si.mass, si.sigma, si.kappa, sj.mass, sj.sigma, sj.kappa, pair.alpha, pair.beta,
        ];
        for (f, x) in self.species.iter_mut().zip(v) {
            f.0[l] = x;
        }
        self.theta.0[l] = theta;
        self.zeta.0[l] = zeta;
        self.tt.0[l] = s.tau_tr;
        self.tr.0[l] = s.tau_rot;
        self.spare.0[l] = s.spare;
        self.raw.set(l, true);
    }

    /// The raw lanes' rate forms and `mu` (`PairRates::new(si, sj, pair, 1.0)`, eqs. 3.4,
    /// 3.12-3.13, and `ImpurityProblem::mass_ratio`: the same operations), and `eta` of every
    /// lane.
    #[inline(always)]
    fn form_rates(&mut self) -> L4 {
        let [mi, sgi, ki, mj, sgj, kj, alpha, beta] = self.species;
        let msum = mi + mj;
        let (big_mi, big_mj) = (mi / msum, mj / msum);
        let sigma_ij = 0.5 * (sgi + sgj);
        let k =
            4.0 * (2.0 * std::f64::consts::PI).sqrt() / 3.0 * 1.0 * sigma_ij * sigma_ij * big_mj;
        let eta = (1.0 + beta) / (1.0 + big_mj / ki + big_mi / kj);
        let e2 = eta * eta;
        let a1 = 1.0 + alpha;
        let q = a1 * a1 + e2;
        let c = [
            2.0 * (a1 + eta) - q * big_mj,
            -q * big_mi,
            -e2 * big_mj / ki,
            -e2 * big_mi / kj,
        ];
        let inv_ki = 1.0 / ki;
        let d = [
            -e2 * big_mj * inv_ki,
            -e2 * big_mi * inv_ki,
            (2.0 * eta - e2 * big_mj / ki) * inv_ki,
            -e2 * big_mi / kj * inv_ki,
        ];
        let raw = self.raw;
        self.k = raw.select(k, self.k);
        self.inv_m_i = raw.select(1.0 / mi, self.inv_m_i);
        self.inv_m_j = raw.select(1.0 / mj, self.inv_m_j);
        for i in 0..4 {
            self.c[i] = raw.select(c[i], self.c[i]);
            self.d[i] = raw.select(d[i], self.d[i]);
        }
        self.mu = raw.select(mi / mj, self.mu);
        raw.select(eta, self.eta)
    }

    /// Every lane a harmless row (the lanes not set stay so, and are masked off).
    pub fn new() -> LaneRows {
        let one = L4::splat(1.0);
        LaneRows {
            k: one,
            inv_m_i: one,
            inv_m_j: one,
            eta: one,
            c: [one; 4],
            d: [one; 4],
            mu: one,
            theta: one,
            zeta: one,
            tt: one,
            tr: one,
            spare: one,
            raw: M4::splat(false),
            species: [one; 8],
        }
    }
}

impl Default for LaneRows {
    fn default() -> Self {
        Self::new()
    }
}

/// The lanes' balance equations at a point (`impurity::balance_parts`, the same operations).
#[derive(Clone, Copy)]
struct Parts {
    g: [L4; 2],
    scale: [L4; 2],
    forms: [L4; 2],
}

#[inline(always)]
fn parts(r: &LaneRows, tt: L4, tr: L4) -> Parts {
    let (theta, zeta) = (r.theta, r.zeta);
    let ti_rot = theta * tr;
    let t = [tt, L4::splat(1.0), ti_rot, theta];
    // speed: (ti.tr * inv_m_i + tj.tr * inv_m_j).sqrt() with tj.tr = 1
    let kv = r.k * (tt * r.inv_m_i + 1.0 * r.inv_m_j).sqrt();
    let zero = L4::splat(0.0);
    let (mut st, mut sr, mut at, mut ar) = (zero, zero, zero, zero);
    for k in 0..4 {
        let (ct, cr) = (r.c[k] * t[k], r.d[k] * t[k]);
        st = st + ct;
        sr = sr + cr;
        at = at + ct.abs();
        ar = ar + cr.abs();
    }
    let za = zeta.abs();
    Parts {
        g: [kv * st / tt - zeta, kv * sr / ti_rot - zeta],
        scale: [kv * at / tt + za, kv * ar / ti_rot + za],
        forms: [st, sr],
    }
}

/// `continuation::converged` lane by lane: the division-free decision where it is decided
/// (eq. 8.22), else the scalar test itself for that lane.
#[inline(always)]
fn converged(b: &Parts) -> M4 {
    const C: f64 = 2.0 * f64::EPSILON;
    let band = 1.0 / (1u64 << 40) as f64;
    let mut known = M4::splat(true);
    let mut yes = M4::splat(true);
    for i in 0..2 {
        let (a, s) = (b.g[i].abs(), b.scale[i]);
        let normal = a.is_finite() & s.is_finite() & s.ge(L4::splat(1e-290));
        let cs = C * s;
        let below = a.le(cs * (1.0 - band));
        let above = a.gt(cs * (1.0 + band));
        known = known & normal & (below | above);
        yes = yes & below;
    }
    if known.all() {
        return yes;
    }
    let mut out = yes;
    for l in 0..4 {
        if !known.get(l) {
            out.set(
                l,
                super::continuation::converged(&BalanceParts {
                    g: [b.g[0].0[l], b.g[1].0[l]],
                    scale: [b.scale[0].0[l], b.scale[1].0[l]],
                    forms: [b.forms[0].0[l], b.forms[1].0[l]],
                }),
            );
        }
    }
    out
}

/// `impurity::jacobian_from_forms` lane by lane (the same operations): J (eq. 3.3) and x.
#[inline(always)]
fn jacobian(r: &LaneRows, tt: L4, tr: L4, st: L4, sr: L4) -> ([[L4; 2]; 2], L4) {
    let mu = r.mu;
    let x = (1.0 + tt / mu).sqrt();
    let nk = -r.k;
    let t1r = r.theta * tr;
    let j11 = nk * (st / (2.0 * mu * x) + x * r.c[0] - x * st / tt);
    let j12 = nk * x * r.c[2] * t1r / tt;
    let j21 = nk * (tt * sr / (2.0 * mu * x * t1r) + x * r.d[0] * tt / t1r);
    let j22 = nk * x * (r.d[2] - sr / t1r);
    ([[j11, j12], [j21, j22]], x)
}

/// `continuation::step_exp` lane by lane: the Taylor polynomial below [`SHORT_STEP`], else
/// libm's `exp` of that lane (the scalar's function).
#[inline(always)]
fn step_exp(du: L4, active: M4) -> L4 {
    let taylor = 1.0 + du * (1.0 + du * (0.5 + du * (1.0 / 6.0 + du * (1.0 / 24.0))));
    let short = du.abs().lt(L4::splat(SHORT_STEP));
    let mut out = taylor;
    if !(short | !active).all() {
        for l in 0..4 {
            if active.get(l) && !short.get(l) {
                out.0[l] = du.0[l].exp();
            }
        }
    }
    out
}

/// `Poly::eval` over five coefficients (Horner from the top, from 0).
#[inline(always)]
fn eval(c: &[L4; 5], x: L4) -> L4 {
    let mut acc = L4::splat(0.0);
    for k in (0..5).rev() {
        acc = acc * x + c[k];
    }
    acc
}

/// `Poly::eval_with_derivative` over five coefficients: `(p, p', sum |c_k| |x|^k)`.
#[inline(always)]
fn eval_with_derivative(c: &[L4; 5], x: L4) -> (L4, L4, L4) {
    let zero = L4::splat(0.0);
    let (mut p, mut d, mut a) = (zero, zero, zero);
    let ax = x.abs();
    for k in (0..5).rev() {
        d = d * x + p;
        p = p * x + c[k];
        a = a * ax + c[k].abs();
    }
    (p, d, a)
}

/// `max(scale, |x p'(x)|) / |p(x)|`, the condition of §4.4 (`tau_rot_condition_below`'s
/// `cond`; a function, not a closure: a closure is compiled on its own, outside the kernel's
/// versions, eq. 8.26).
#[inline(always)]
fn condition(p: &[L4; 5], x: L4) -> L4 {
    let (v, d, scale) = eval_with_derivative(p, x);
    scale.max((x * d).abs()) / v.abs()
}

/// The closed-form balance of eq. 8.10 (`quartic_closed::closed_balance`, the same
/// operations): E1 = (l1, r1), E2 = (l2, r2) and Q, five coefficients each.
struct Balance {
    l1: [L4; 5],
    r1: [L4; 5],
    l2: [L4; 5],
    r2: [L4; 5],
    q: [L4; 5],
}

#[inline(always)]
fn closed_balance(r: &LaneRows) -> Balance {
    // the scalar kernel's closed form (quartic_closed.rs), over lanes
    let ClosedCoefficients {
        a,
        r1,
        b1,
        b3,
        s0,
        s1,
        q,
    } = closed_coefficients(r.k, r.c, r.d, r.mu, r.theta, r.zeta);
    let zero = L4::splat(0.0);
    Balance {
        l1: [a[0], a[1], a[2], a[3], zero],
        r1: [zero, r1, zero, zero, zero],
        l2: [zero, b1, zero, b3, zero],
        r2: [s0, s1, zero, zero, zero],
        q,
    }
}

impl Balance {
    /// `ImpurityBalance::tau_rot_both`: `-L/R` of each balance and whether it is a value
    /// (`y_from`: R nonzero, the quotient finite).
    #[inline(always)]
    fn tau_rot_both(&self, x: L4) -> ([L4; 2], M4) {
        let (l1, r1) = (eval(&self.l1, x), eval(&self.r1, x));
        let (l2, r2) = (eval(&self.l2, x), eval(&self.r2, x));
        let (y1, y2) = (-l1 / r1, -l2 / r2);
        let zero = L4::splat(0.0);
        let some = r1.ne(zero) & y1.is_finite() & r2.ne(zero) & y2.is_finite();
        ([y1, y2], some)
    }

    /// `ImpurityBalance::tau_rot_condition_below(x, limit)` (both balances' conditions formed:
    /// the scalar's `||` decides the same on pure values).
    #[inline(always)]
    fn condition_below(&self, x: L4, limit: f64) -> M4 {
        let lim = L4::splat(limit);
        let c1 = condition(&self.l1, x).max(condition(&self.r1, x));
        let c2 = condition(&self.l2, x).max(condition(&self.r2, x));
        c1.lt(lim) | c2.lt(lim)
    }

    /// `continuation::other_not_physical` at real roots `x` (Im z = 0 exactly: the band tests
    /// do not apply, eq. 8.22).
    #[inline(always)]
    fn not_physical(&self, x: L4) -> M4 {
        let below = x.lt(L4::splat(1.0 - X_MARGIN));
        if below.all() {
            return below;
        }
        let above = x.gt(L4::splat(1.0 + X_MARGIN));
        let ([y1, y2], some) = self.tau_rot_both(x);
        let zero = L4::splat(0.0);
        let negative = some
            & y1.lt(zero)
            & y2.lt(zero)
            & (y1 - y2)
                .abs()
                .le(Y_NEGATIVE_AGREEMENT * y1.abs().max(y2.abs()));
        // the condition (two Horner passes with derivative per balance) only where asked
        let asked = above & negative & !below;
        let reliable = if asked.any() {
            self.condition_below(x, TAU_ROT_RELIABLE / RELIABLE_MARGIN)
        } else {
            M4::splat(false)
        };
        below | (asked & reliable)
    }
}

/// [`super::continuation::continued_hcs`] after its first tests (the host has an HCS, the
/// ratios are in the verified range: the caller's), for the lanes set in `live`: the lanes
/// accepted, the lanes this kernel does not follow (`redo`: other roots complex, or a
/// vanishing `q` in the quadratic; the caller runs the scalar kernel on them) and the
/// answers. A lane in neither mask is one the scalar kernel rejects, by the same test on the
/// same numbers (`eta = 0` among them): the full route's row.
#[inline(always)]
pub fn continued_lanes(rows: &mut LaneRows, live: M4) -> (M4, M4, [Continued; 4]) {
    let eta = if rows.raw.any() {
        rows.form_rates()
    } else {
        rows.eta
    };
    let r = &*rows;
    let zero = L4::splat(0.0);
    let live = live & eta.ne(zero);
    let mut redo = M4::splat(false);
    let (mut tt, mut tr) = (r.tt, r.tr);
    let mut b = parts(r, tt, tr);
    // per lane: still stepping, finished (converged) with its values held
    let mut active = live;
    let mut done = M4::splat(false);
    let (mut dtt, mut dtr) = (tt, tr);
    let mut dforms = b.forms;
    let mut reuse = M4::splat(false);
    let mut jr = [[zero; 2]; 2];
    let mut last_reuse = M4::splat(false);
    let mut last_j = [[zero; 2]; 2];
    for step in 0..=NEWTON_STEPS {
        let conv = converged(&b) & active;
        if conv.any() {
            dtt = conv.select(tt, dtt);
            dtr = conv.select(tr, dtr);
            dforms = [
                conv.select(b.forms[0], dforms[0]),
                conv.select(b.forms[1], dforms[1]),
            ];
            let rj = conv & last_reuse;
            for i in 0..2 {
                for j in 0..2 {
                    jr[i][j] = rj.select(last_j[i][j], jr[i][j]);
                }
            }
            reuse = reuse | rj;
            done = done | conv;
            active = active & !conv;
        }
        if !active.any() {
            break;
        }
        let (j, _) = jacobian(r, tt, tr, b.forms[0], b.forms[1]);
        let g = b.g;
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let du0 = (g[0] * j[1][1] - g[1] * j[0][1]) / det;
        let du1 = (j[0][0] * g[1] - j[1][0] * g[0]) / det;
        let reach = L4::splat(NEWTON_REACH);
        let near = du0.abs().le(reach) & du1.abs().le(reach);
        active = if step == NEWTON_STEPS {
            M4::splat(false)
        } else {
            active & near
        };
        if !active.any() {
            break;
        }
        tt = active.select(tt * step_exp(du0, active), tt);
        tr = active.select(tr * step_exp(du1, active), tr);
        last_reuse = du0.abs().max(du1.abs()).le(L4::splat(JACOBIAN_REUSE));
        last_j = j;
        b = parts(r, tt, tr);
    }
    let (tt, tr) = (dtt, dtr);
    let ok = done & tt.is_finite() & tr.is_finite() & tt.gt(zero) & tr.gt(zero);
    // J and x at the solution (eqs. 8.16, 8.21)
    let (jf, xf) = jacobian(r, tt, tr, dforms[0], dforms[1]);
    let xr = (1.0 + tt / r.mu).sqrt();
    let mut jm = jf;
    for i in 0..2 {
        for j in 0..2 {
            jm[i][j] = reuse.select(jr[i][j], jf[i][j]);
        }
    }
    let x = reuse.select(xr, xf);
    // eq. 8.3
    let trace = jm[0][0] + jm[1][1];
    let det = jm[0][0] * jm[1][1] - jm[0][1] * jm[1][0];
    let mut ok = ok & trace.lt(zero) & det.gt(STABLE_MARGIN * trace * trace);
    if !ok.any() {
        return answers(ok, redo, tt, tr, zero);
    }
    // eq. 8.10, eq. 8.2
    let bal = closed_balance(r);
    let ([y1, y2], some) = bal.tau_rot_both(x);
    let agree = L4::splat(Y_AGREEMENT);
    ok = ok & some & (y1 / tr - 1.0).abs().lt(agree) & (y2 / tr - 1.0).abs().lt(agree);
    // eq. 8.4: `continuation::other_roots`
    let a = bal.q;
    let mut finite = r.spare.is_finite();
    for c in &a {
        finite = finite & c.is_finite();
    }
    ok = ok & a[4].ne(zero) & finite;
    if !ok.any() {
        return answers(ok, redo, tt, tr, zero);
    }
    let b3 = a[4];
    let b2 = a[3] + x * b3;
    let b1 = a[2] + x * b2;
    let b0 = a[1] + x * b1;
    let cubic = [b0, b1, b2, b3, zero];
    let mut z = r.spare;
    let mut stepping = ok;
    let mut conv = M4::splat(false);
    for _ in 0..12 {
        let (v, d, _) = eval_with_derivative(&cubic, z);
        let step = v / d;
        ok = ok & (step.is_finite() | !stepping);
        stepping = stepping & ok;
        z = stepping.select(z - step, z);
        let now = stepping & step.abs().le(4.0 * f64::EPSILON * z.abs());
        conv = conv | now;
        stepping = stepping & !now;
        if !stepping.any() {
            break;
        }
    }
    let (v, _, scale) = eval_with_derivative(&cubic, z);
    ok = ok & conv & !v.abs().gt(1e-12 * scale);
    // the quadratic b3 x^2 + c1 x + c0 (`polyroots::quadratic`, its real roots)
    let c1 = b2 + z * b3;
    let c0 = b1 + z * c1;
    let disc = c1 * c1 - 4.0 * b3 * c0;
    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
    let real = disc.ge(zero) & q.ne(zero);
    redo = ok & !real;
    ok = ok & real;
    if !ok.any() {
        return answers(ok, redo, tt, tr, z);
    }
    let (p0, p1) = (q / b3, c0 / q);
    // eq. 8.5 at the three (the scalar's `&&` of pure tests: the same decision)
    ok = ok & bal.not_physical(z);
    if ok.any() {
        ok = ok & bal.not_physical(p0);
    }
    if ok.any() {
        ok = ok & bal.not_physical(p1);
    }
    answers(ok, redo, tt, tr, z)
}

/// The kernel's answer: the mask and each lane's solution.
#[inline(always)]
fn answers(ok: M4, redo: M4, tt: L4, tr: L4, spare: L4) -> (M4, M4, [Continued; 4]) {
    let mut c = [Continued {
        tau_tr: 0.0,
        tau_rot: 0.0,
        spare: 0.0,
    }; 4];
    for (l, c) in c.iter_mut().enumerate() {
        *c = Continued {
            tau_tr: tt.0[l],
            tau_rot: tr.0[l],
            spare: spare.0[l],
        };
    }
    (ok, redo, c)
}
