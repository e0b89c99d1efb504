//! The collision loops (derivations/dsmc.md §2): host-host pairs (Boltzmann) and tracer-host
//! pairs (Boltzmann-Lorentz), majorant selection with an exact bound, the one collision rule.
//!
//! Time is physical time in the current velocity units with `n2 = sigma2 = m2 = 1`. A species
//! with candidate rate `Lambda = c G` (eqs. 2.7, 2.8; `G` the current bound on relative
//! speeds) advances by `1/Lambda` per candidate, so any change of `G` inside a step is exact.

use super::classes::SpeedClasses;
use super::gas::Particles;
use super::rng::FastRng;
use crate::collision::{F64x2, PairRule, Vec3, V3};
use crate::model::ImpurityProblem;
use std::f64::consts::PI;

/// A candidate-selection scheme: which candidates collide, and along which `sigma_hat`.
pub trait Selector {
    /// Candidate rate per pair in units of `pi sigma_ij^2 G / V` (eq. 2.4 or 2.6).
    const CANDIDATE_FACTOR: f64;
    /// Given the relative velocity `g = v_i - v_j` and the bound `G >= |g|` (`g_bound2 = G^2`),
    /// return `Some((m, r))` with `sigma_hat = r m` (unit vector from i to j with
    /// `sigma_hat . g > 0`, `r = 1/|m|`) for an accepted collision, `None` for a rejected
    /// candidate.
    fn select(rng: &mut FastRng, g: &Vec3, g_bound: f64, g_bound2: f64) -> Option<(Vec3, f64)>;
}

/// No-time-counter selection (eqs. 2.4, 2.5): accept with probability `|g|/G` (tested as
/// `u^2 G^2 < g^2`, no square root), then draw `sigma_hat` with density `~ Theta(g.s)(g.s)`.
#[derive(Debug, Clone, Copy)]
pub struct Ntc;

impl Selector for Ntc {
    const CANDIDATE_FACTOR: f64 = 1.0;
    #[inline(always)]
    fn select(rng: &mut FastRng, g: &Vec3, _g_bound: f64, g_bound2: f64) -> Option<(Vec3, f64)> {
        let u = rng.open01();
        let g2 = g.norm_squared();
        if u * u * g_bound2 >= g2 {
            return None;
        }
        Some(rng.cosine_weighted_unnormalised(g, g2.sqrt()))
    }
}

/// Uniform-sphere selection (eq. 2.6): `s` uniform on the sphere, accept with probability
/// `|g.s|/G`, and use `sigma_hat = sign(g.s) s`.
#[derive(Debug, Clone, Copy)]
pub struct Sphere;

impl Selector for Sphere {
    const CANDIDATE_FACTOR: f64 = 2.0;
    #[inline(always)]
    fn select(rng: &mut FastRng, g: &Vec3, g_bound: f64, _g_bound2: f64) -> Option<(Vec3, f64)> {
        let u = rng.open01();
        let s = rng.unit_vector();
        let gs = g.dot(&s);
        if gs.abs() <= u * g_bound {
            None
        } else if gs > 0.0 {
            Some((s, 1.0))
        } else {
            Some((-s, 1.0))
        }
    }
}

/// Candidates and accepted collisions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Candidate pairs examined.
    pub candidates: u64,
    /// Collisions performed.
    pub accepted: u64,
    /// Roll-backs of the paired kernel (eq. 2.16): slots redrawn after a held collision raised
    /// the speed bound.
    pub rollbacks: u64,
}

/// Host-host collisions (pair 22).
#[derive(Debug, Clone, Copy)]
pub struct HostKernel {
    rule: PairRule,
    /// `Lambda22 / G22 = c pi sigma2^2 N2/2` (eq. 2.7).
    pub rate_per_bound: f64,
}

/// Tracer-host collisions (pair 12); hosts are left untouched.
#[derive(Debug, Clone, Copy)]
pub struct TracerKernel {
    rule: PairRule,
    /// `Lambda12 / G12 = c pi sigma12^2 N1` (eq. 2.8).
    pub rate_per_bound: f64,
}

impl HostKernel {
    /// Kernel for `n2` hosts with candidate factor `c` of the selector.
    pub fn new(p: &ImpurityProblem, n2: usize, c: f64) -> Self {
        let s = p.host.sigma;
        HostKernel {
            rule: PairRule::new(&p.host, &p.host, &p.pair22),
            rate_per_bound: c * PI * s * s * n2 as f64 / 2.0,
        }
    }

    /// Bound on host relative speeds: `G22 = 2 vmax2` (eq. 2.3).
    #[inline]
    pub fn bound(host: &Particles) -> f64 {
        2.0 * host.vmax2.sqrt()
    }

    /// Advance the hosts by physical time `dt` (plus the carried `budget`, eq. 2.9).
    #[inline(never)]
    pub fn advance<S: Selector>(
        &self,
        host: &mut Particles,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let n = host.v.len() as u32;
        debug_assert!(n >= 2);
        let (v, w) = (&mut host.v[..], &mut host.omega[..]);
        let mut vmax2 = host.vmax2;
        let mut g_b = 2.0 * vmax2.sqrt();
        let mut g_b2 = g_b * g_b;
        let mut step = 1.0 / (self.rate_per_bound * g_b);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let (i, j) = rng.distinct_pair(n);
            // SAFETY: distinct_pair returns indices < n = v.len() = w.len().
            let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
            if let Some((sm, sr)) = S::select(rng, &g, g_b, g_b2) {
                let o = outcome(&self.rule, v, w, i, j, &sm, sr);
                let m = store(v, w, i, j, &o);
                acc += 1;
                if m > vmax2 {
                    vmax2 = m;
                    g_b = 2.0 * vmax2.sqrt();
                    g_b2 = g_b * g_b;
                    step = 1.0 / (self.rate_per_bound * g_b);
                }
            }
        }
        host.vmax2 = vmax2;
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

/// Hint the processor to fetch (the first cache line of) `v[k]` into L1.
#[inline(always)]
fn prefetch(v: &[Vec3], k: usize) {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse"))]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: k < v.len() (an index from two_indices); prefetching never faults and
        // touches no data.
        unsafe {
            let p = v.as_ptr().add(k) as *const i8;
            _mm_prefetch::<_MM_HINT_T0>(p);
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse")))]
    let _ = (v, k);
}

/// eq. 2.5 in both lanes for relative velocities `g`, given the uniform unit vectors `pa`, `pb`
/// (drawn by the caller, before it loads the particles): `m = g + |g| p` and `r = 1/|m|`
/// (`sigma_hat = r m`, production-rates.md eq. 2.9). A lane with `p = -g/|g|` (probability
/// zero; rounding can come close) gets a new `p`.
#[inline(always)]
fn lane_directions(
    rng: &mut FastRng,
    g: &V3<F64x2>,
    mut pa: Vec3,
    mut pb: Vec3,
) -> (V3<F64x2>, F64x2) {
    let gn = g.norm_squared().sqrt();
    let (m, m2) = loop {
        let m = *g + V3::pack(&pa, &pb).scale(gn);
        let m2 = m.norm_squared();
        let (l2, g2) = (m2.to_array(), (gn * gn).to_array());
        let (ok_a, ok_b) = (l2[0] > 1e-20 * g2[0], l2[1] > 1e-20 * g2[1]);
        if ok_a && ok_b {
            break (m, m2);
        }
        if !ok_a {
            pa = rng.unit_vector();
        }
        if !ok_b {
            pb = rng.unit_vector();
        }
    };
    (m, m2.sqrt().recip())
}

/// Post-collision `(v_i, omega_i, v_j, omega_j)` of one pair.
type Outcome = (Vec3, Vec3, Vec3, Vec3);

/// The collision of hosts (i, j) along `sigma_hat = r m` by `rule`, not yet stored.
#[inline(always)]
fn outcome(
    rule: &PairRule,
    v: &[Vec3],
    w: &[Vec3],
    i: usize,
    j: usize,
    m: &Vec3,
    r: f64,
) -> Outcome {
    // SAFETY: callers pass indices < v.len() = w.len() (from distinct_pair / two_indices /
    // the class draw).
    let (mut vi, mut vj, mut wi, mut wj) = unsafe {
        (
            *v.get_unchecked(i),
            *v.get_unchecked(j),
            *w.get_unchecked(i),
            *w.get_unchecked(j),
        )
    };
    rule.collide_scaled(m, r, &mut vi, &mut wi, &mut vj, &mut wj);
    (vi, wi, vj, wj)
}

/// Store an outcome of hosts (i, j); returns the larger squared speed it produced.
#[inline(always)]
fn store(v: &mut [Vec3], w: &mut [Vec3], i: usize, j: usize, o: &Outcome) -> f64 {
    // SAFETY: as for `outcome`.
    unsafe {
        *v.get_unchecked_mut(i) = o.0;
        *w.get_unchecked_mut(i) = o.1;
        *v.get_unchecked_mut(j) = o.2;
        *w.get_unchecked_mut(j) = o.3;
    }
    o.0.norm_squared().max(o.2.norm_squared())
}

impl HostKernel {
    /// `sigma_hat = r m` for the pair (i, j) by eq. 2.5 (unnormalised, see
    /// [`FastRng::cosine_weighted_unnormalised`]).
    #[inline(always)]
    fn direction(rng: &mut FastRng, v: &[Vec3], i: usize, j: usize) -> (Vec3, f64) {
        // SAFETY (all unchecked accesses below): indices come from distinct_pair(n), n = len.
        let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
        rng.cosine_weighted_unnormalised(&g, g.norm_squared().sqrt())
    }

    /// One held collision carried out alone; returns the larger new squared speed.
    #[inline(always)]
    fn carry_out_one(
        &self,
        v: &mut [Vec3],
        w: &mut [Vec3],
        rng: &mut FastRng,
        i: usize,
        j: usize,
    ) -> f64 {
        let (m, r) = Self::direction(rng, v, i, j);
        let o = outcome(&self.rule, v, w, i, j, &m, r);
        store(v, w, i, j, &o)
    }

    /// Two collisions on four distinct hosts, one in each lane of [`F64x2`]: the directions
    /// are drawn in slot order (a, then b) and both rules run as one (eq. 2.16). `b` is stored
    /// only if `a` leaves the bound `vmax2` standing. Returns the larger new squared speeds of
    /// a and of b.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn carry_out_two(
        &self,
        v: &mut [Vec3],
        w: &mut [Vec3],
        rng: &mut FastRng,
        a: (usize, usize),
        b: (usize, usize),
        vmax2: f64,
    ) -> (f64, f64) {
        // SAFETY (all unchecked accesses): the indices came from two_indices(n, n), n = len.
        let at = |x: &[Vec3], k: usize| unsafe { *x.get_unchecked(k) };
        // eq. 2.5 in both lanes: m = g + |g| p, r = 1/|m| (the unit vectors first, so that the
        // particles are loaded after the generator's loops and stay in registers)
        let (pa, pb) = (rng.unit_vector(), rng.unit_vector());
        let mut vi = V3::pack(&at(v, a.0), &at(v, b.0));
        let mut vj = V3::pack(&at(v, a.1), &at(v, b.1));
        let (m, r) = lane_directions(rng, &(vi - vj), pa, pb);
        let mut wi = V3::pack(&at(w, a.0), &at(w, b.0));
        let mut wj = V3::pack(&at(w, a.1), &at(w, b.1));
        self.rule
            .collide_lanes(&m, r, &mut vi, &mut wi, &mut vj, &mut wj);
        let (via, vib) = vi.unpack();
        let (vja, vjb) = vj.unpack();
        let (wia, wib) = wi.unpack();
        let (wja, wjb) = wj.unpack();
        let put = |x: &mut [Vec3], k: usize, val: Vec3| unsafe { *x.get_unchecked_mut(k) = val };
        put(v, a.0, via);
        put(v, a.1, vja);
        put(w, a.0, wia);
        put(w, a.1, wja);
        let m2a = via.norm_squared().max(vja.norm_squared());
        if m2a > vmax2 {
            return (m2a, 0.0);
        }
        put(v, b.0, vib);
        put(v, b.1, vjb);
        put(w, b.0, wib);
        put(w, b.1, wjb);
        (m2a, vib.norm_squared().max(vjb.norm_squared()))
    }

    /// [`HostKernel::advance`] with NTC selection, carrying out accepted collisions two at a
    /// time (derivations/dsmc.md eq. 2.16). An accepted candidate is held until a second one on
    /// two other hosts is accepted; the two directions are then drawn in slot order and both
    /// rules run in one straight stretch of code, so the processor overlaps their dependency
    /// chains. A candidate that meets a held host first carries the held collision out. A held
    /// collision that raises the speed bound rolls the clock back to just after its own slot
    /// (later slots were drawn with the old bound), so the result is the sequential NTC scheme.
    #[inline(never)]
    pub fn advance_paired(
        &self,
        host: &mut Particles,
        rng_out: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let n = host.v.len() as u32;
        debug_assert!(n >= 2);
        let (v, w) = (&mut host.v[..], &mut host.omega[..]);
        // i and j are drawn independently (i = j has g = 0 and is always rejected), so the
        // candidate rate carries the factor n/(n-1) (eq. 2.15)
        let rate_per_bound = self.rate_per_bound * (n as f64 / (n as f64 - 1.0));
        // 2^-106: the acceptance test u^2 G^2 < g^2 with u = k 2^-53 is k^2 (G^2 2^-106) < g^2
        const TWO_M106: f64 = 1.0 / (1u128 << 106) as f64;
        let mut vmax2 = host.vmax2;
        let mut g_b = 2.0 * vmax2.sqrt();
        let mut g_b2 = g_b * g_b * TWO_M106;
        let mut step = 1.0 / (rate_per_bound * g_b);
        let mut b = *budget + dt;
        // candidates counted in f64 (exact below 2^53) to leave the integer registers to the
        // generator and the indices
        let mut cand = 0.0f64;
        let (mut acc, mut rollbacks) = (0u64, 0u64);
        // a local copy, so that the generator's state can stay in registers between carry-outs
        let mut local_rng = rng_out.clone();
        let rng = &mut local_rng;
        // the held candidate (hi = usize::MAX: none), and the clock just after its slot;
        // `hmask` has bits hi mod 64 and hj mod 64 set (0: none held), a one-register pre-test
        let (mut hi, mut hj, mut hb, mut hc) = (usize::MAX, usize::MAX, 0.0, 0.0f64);
        let mut hmask = 0u64;
        let bit = |k: usize| 1u64 << (k & 63);
        // the pair of the next slot (independent of everything before it, eq. 2.16)
        let mut next = rng.two_indices(n, n);
        macro_rules! raise {
            ($m:expr) => {{
                vmax2 = $m;
                g_b = 2.0 * vmax2.sqrt();
                g_b2 = g_b * g_b * TWO_M106;
                step = 1.0 / (rate_per_bound * g_b);
            }};
        }
        loop {
            // Scan candidates until one is accepted, meets a held host, or time runs out. This
            // inner loop makes no calls, so the generator's state and the clock stay in
            // registers.
            let (i, j, accepted) = loop {
                // a NaN clock (a degenerate state) must end the scan, as `while b > 0` does
                // in the sequential kernel; the replica then reports the state
                if b.is_nan() || b <= 0.0 {
                    break (usize::MAX, usize::MAX, false);
                }
                b -= step;
                cand += 1.0;
                // this slot's pair was drawn one slot ahead; draw the next slot's pair now and
                // prefetch its velocities, so their loads overlap this slot's test
                let (i, j) = next;
                next = rng.two_indices(n, n);
                prefetch(v, next.0);
                prefetch(v, next.1);
                if (hmask & (bit(i) | bit(j))) != 0
                    && ((i == hi) | (i == hj) | (j == hi) | (j == hj))
                {
                    break (i, j, false);
                }
                // SAFETY: two_indices returns indices < n = v.len() = w.len().
                let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
                let u = rng.open01_times_2_53();
                if u * u * g_b2 < g.norm_squared() {
                    break (i, j, true);
                }
            };
            if !accepted {
                // out of time, or this candidate needs the held hosts' new velocities: the
                // held collision, if any, is carried out alone
                if hi == usize::MAX {
                    break;
                }
                let m2 = self.carry_out_one(v, w, rng, hi, hj);
                acc += 1;
                hi = usize::MAX;
                hj = usize::MAX;
                hmask = 0;
                if m2 > vmax2 {
                    raise!(m2);
                    if cand != hc {
                        // later slots were drawn with the old bound: redraw them
                        b = hb;
                        cand = hc;
                        rollbacks += 1;
                        continue;
                    }
                }
                if i == usize::MAX {
                    continue;
                }
                // test the waiting candidate against the new velocities
                let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
                let u = rng.open01_times_2_53();
                if u * u * g_b2 >= g.norm_squared() {
                    continue;
                }
            }
            if hi == usize::MAX {
                (hi, hj, hb, hc) = (i, j, b, cand);
                hmask = bit(i) | bit(j);
                continue;
            }
            let (m2a, m2b) = self.carry_out_two(v, w, rng, (hi, hj), (i, j), vmax2);
            hi = usize::MAX;
            hj = usize::MAX;
            hmask = 0;
            acc += 1;
            if m2a > vmax2 {
                // the second slot (and those between) used the old bound: redraw them
                raise!(m2a);
                b = hb;
                cand = hc;
                rollbacks += 1;
                continue;
            }
            acc += 1;
            if m2b > vmax2 {
                raise!(m2b);
            }
        }
        host.vmax2 = vmax2;
        *budget = b;
        tally.candidates += cand as u64;
        tally.accepted += acc;
        tally.rollbacks += rollbacks;
        *rng_out = local_rng;
    }
}

/// Host-host collisions with the class majorant (eqs. 2.10-2.14).
#[derive(Debug, Clone, Copy)]
pub struct ClassKernel {
    rule: PairRule,
    /// `Lambda22 / W = pi sigma2^2 N2 / (N2 - 1)` (eq. 2.12).
    pub rate_per_weight: f64,
}

impl ClassKernel {
    /// Kernel for `n2 >= 2` hosts.
    pub fn new(p: &ImpurityProblem, n2: usize) -> Self {
        let s = p.host.sigma;
        ClassKernel {
            rule: PairRule::new(&p.host, &p.host, &p.pair22),
            rate_per_weight: PI * s * s * n2 as f64 / (n2 as f64 - 1.0),
        }
    }

    /// Current candidate rate `Lambda22` (eq. 2.12).
    #[inline]
    pub fn rate(&self, classes: &SpeedClasses) -> f64 {
        self.rate_per_weight * classes.weight()
    }

    /// Advance the hosts by physical time `dt` (plus the carried `budget`, eq. 2.9): draw `i`
    /// with probability `b_i / W` and `j` uniform among all hosts (`j = i`: rejected), accept
    /// with probability `|g| / (b_i + b_j)` (eq. 2.12), then `sigma_hat` as in eq. 2.5.
    #[inline(never)]
    pub fn advance(
        &self,
        host: &mut Particles,
        classes: &mut SpeedClasses,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let n = host.v.len() as u32;
        debug_assert!(n >= 2);
        let (v, w) = (&mut host.v[..], &mut host.omega[..]);
        let mut step = 1.0 / self.rate(classes);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let x = rng.uniform01();
            let r = rng.next_u64();
            let Some((i, ki)) = classes.draw(x, r as u32, rng) else {
                continue;
            };
            let j = rng.below((r >> 32) as u32, n) as usize;
            if i == j {
                continue;
            }
            // SAFETY: draw returns i < n; below returns j < n; v.len() = w.len() = n.
            let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
            let bound = classes.bound(ki) + classes.bound_of(j);
            let u = rng.open01();
            let g2 = g.norm_squared();
            if u * u * (bound * bound) >= g2 {
                continue;
            }
            let (sm, sr) = rng.cosine_weighted_unnormalised(&g, g2.sqrt());
            let o = outcome(&self.rule, v, w, i, j, &sm, sr);
            store(v, w, i, j, &o);
            acc += 1;
            let ci = classes.update(i, o.0.norm_squared());
            let cj = classes.update(j, o.2.norm_squared());
            if ci | cj {
                classes.refresh();
                step = 1.0 / self.rate(classes);
            }
        }
        host.vmax2 = host.vmax2.max(classes.vmax2());
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

impl TracerKernel {
    /// Kernel for `n1` tracers with candidate factor `c` of the selector.
    pub fn new(p: &ImpurityProblem, n1: usize, c: f64) -> Self {
        let s12 = 0.5 * (p.impurity.sigma + p.host.sigma);
        TracerKernel {
            rule: PairRule::new(&p.impurity, &p.host, &p.pair12),
            rate_per_bound: c * PI * s12 * s12 * n1 as f64,
        }
    }

    /// Advance the tracers by physical time `dt` against the (frozen) hosts (eq. 2.9).
    #[inline(never)]
    pub fn advance<S: Selector>(
        &self,
        imp: &mut Particles,
        host: &Particles,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let (n1, n2) = (imp.v.len() as u32, host.v.len() as u32);
        if n1 == 0 {
            return;
        }
        let (v1, w1) = (&mut imp.v[..], &mut imp.omega[..]);
        let (v2, w2) = (&host.v[..], &host.omega[..]);
        let vh = host.vmax2.sqrt();
        let mut vmax1 = imp.vmax2;
        let mut g_b = vmax1.sqrt() + vh;
        let mut g_b2 = g_b * g_b;
        let mut step = 1.0 / (self.rate_per_bound * g_b);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let (i, j) = rng.two_indices(n1, n2);
            // SAFETY: two_indices returns i < n1 = v1.len() = w1.len(), j < n2 = v2.len() = w2.len().
            let g = unsafe { v1.get_unchecked(i) - v2.get_unchecked(j) };
            if let Some((sm, sr)) = S::select(rng, &g, g_b, g_b2) {
                // The host partner is a copy: the Boltzmann-Lorentz host never feels the tracer.
                let (mut vi, mut wi, mut vj, mut wj) = unsafe {
                    (
                        *v1.get_unchecked(i),
                        *w1.get_unchecked(i),
                        *v2.get_unchecked(j),
                        *w2.get_unchecked(j),
                    )
                };
                self.rule
                    .collide_scaled(&sm, sr, &mut vi, &mut wi, &mut vj, &mut wj);
                unsafe {
                    *v1.get_unchecked_mut(i) = vi;
                    *w1.get_unchecked_mut(i) = wi;
                }
                acc += 1;
                let m = vi.norm_squared();
                if m > vmax1 {
                    vmax1 = m;
                    g_b = vmax1.sqrt() + vh;
                    g_b2 = g_b * g_b;
                    step = 1.0 / (self.rate_per_bound * g_b);
                }
            }
        }
        imp.vmax2 = vmax1;
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

impl TracerKernel {
    /// The tracer side of the collision of tracer i with (a copy of) host j along `r m`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn outcome(
        &self,
        v1: &[Vec3],
        w1: &[Vec3],
        v2: &[Vec3],
        w2: &[Vec3],
        i: usize,
        j: usize,
        m: &Vec3,
        r: f64,
    ) -> (Vec3, Vec3) {
        // SAFETY (all unchecked accesses of the paired tracer kernel): i < n1 = v1.len() =
        // w1.len() and j < n2 = v2.len() = w2.len(), from two_indices(n1, n2).
        let at = |x: &[Vec3], k: usize| unsafe { *x.get_unchecked(k) };
        let (mut vi, mut wi, mut vj, mut wj) = (at(v1, i), at(w1, i), at(v2, j), at(w2, j));
        self.rule
            .collide_scaled(m, r, &mut vi, &mut wi, &mut vj, &mut wj);
        (vi, wi)
    }

    /// [`TracerKernel::advance`] with NTC selection, carrying out accepted collisions two at a
    /// time (derivations/dsmc.md §2.5, eq. 2.16, for tracers): the hosts are frozen during a
    /// tracer step, so two collisions commute when their *tracers* differ; a candidate on the
    /// held tracer carries the held collision out first, and a held collision that raises the
    /// tracer speed bound rolls the clock back to just after its slot.
    #[inline(never)]
    pub fn advance_paired(
        &self,
        imp: &mut Particles,
        host: &Particles,
        rng_out: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let (n1, n2) = (imp.v.len() as u32, host.v.len() as u32);
        if n1 == 0 {
            return;
        }
        let (v1, w1) = (&mut imp.v[..], &mut imp.omega[..]);
        let (v2, w2) = (&host.v[..], &host.omega[..]);
        const TWO_M106: f64 = 1.0 / (1u128 << 106) as f64;
        let vh = host.vmax2.sqrt();
        let mut vmax1 = imp.vmax2;
        let mut g_b = vmax1.sqrt() + vh;
        let mut g_b2 = g_b * g_b * TWO_M106;
        let mut step = 1.0 / (self.rate_per_bound * g_b);
        let mut b = *budget + dt;
        let mut cand = 0.0f64;
        let (mut acc, mut rollbacks) = (0u64, 0u64);
        let mut local_rng = rng_out.clone();
        let rng = &mut local_rng;
        // the held candidate (hi = usize::MAX: none) and the clock just after its slot
        let (mut hi, mut hj, mut hb, mut hc) = (usize::MAX, usize::MAX, 0.0, 0.0f64);
        let mut next = rng.two_indices(n1, n2);
        macro_rules! raise {
            ($m:expr) => {{
                vmax1 = $m;
                g_b = vmax1.sqrt() + vh;
                g_b2 = g_b * g_b * TWO_M106;
                step = 1.0 / (self.rate_per_bound * g_b);
            }};
        }
        let carry_out_one = |v1: &mut [Vec3], w1: &mut [Vec3], rng: &mut FastRng, i, j| {
            let g = unsafe { v1.get_unchecked(i) - v2.get_unchecked(j) };
            let (m, r) = rng.cosine_weighted_unnormalised(&g, g.norm_squared().sqrt());
            let (vi, wi) = self.outcome(v1, w1, v2, w2, i, j, &m, r);
            unsafe {
                *v1.get_unchecked_mut(i) = vi;
                *w1.get_unchecked_mut(i) = wi;
            }
            vi.norm_squared()
        };
        loop {
            let (i, j, accepted) = loop {
                if b.is_nan() || b <= 0.0 {
                    break (usize::MAX, usize::MAX, false);
                }
                b -= step;
                cand += 1.0;
                let (i, j) = next;
                next = rng.two_indices(n1, n2);
                prefetch(v1, next.0);
                prefetch(v2, next.1);
                if i == hi {
                    break (i, j, false);
                }
                let g = unsafe { v1.get_unchecked(i) - v2.get_unchecked(j) };
                let u = rng.open01_times_2_53();
                if u * u * g_b2 < g.norm_squared() {
                    break (i, j, true);
                }
            };
            if !accepted {
                if hi == usize::MAX {
                    break;
                }
                let m2 = carry_out_one(v1, w1, rng, hi, hj);
                acc += 1;
                hi = usize::MAX;
                if m2 > vmax1 {
                    raise!(m2);
                    if cand != hc {
                        b = hb;
                        cand = hc;
                        rollbacks += 1;
                        continue;
                    }
                }
                if i == usize::MAX {
                    continue;
                }
                let g = unsafe { v1.get_unchecked(i) - v2.get_unchecked(j) };
                let u = rng.open01_times_2_53();
                if u * u * g_b2 >= g.norm_squared() {
                    continue;
                }
            }
            if hi == usize::MAX {
                (hi, hj, hb, hc) = (i, j, b, cand);
                continue;
            }
            // two tracer collisions on different tracers, one per lane
            let (a, c) = ((hi, hj), (i, j));
            hi = usize::MAX;
            let at = |x: &[Vec3], k: usize| unsafe { *x.get_unchecked(k) };
            let (pa, pc) = (rng.unit_vector(), rng.unit_vector());
            let mut vi = V3::pack(&at(v1, a.0), &at(v1, c.0));
            let mut vj = V3::pack(&at(v2, a.1), &at(v2, c.1));
            let (m, r) = lane_directions(rng, &(vi - vj), pa, pc);
            let mut wi = V3::pack(&at(w1, a.0), &at(w1, c.0));
            let mut wj = V3::pack(&at(w2, a.1), &at(w2, c.1));
            self.rule
                .collide_lanes(&m, r, &mut vi, &mut wi, &mut vj, &mut wj);
            let (via, vic) = vi.unpack();
            let (wia, wic) = wi.unpack();
            unsafe {
                *v1.get_unchecked_mut(a.0) = via;
                *w1.get_unchecked_mut(a.0) = wia;
            }
            acc += 1;
            let m2a = via.norm_squared();
            if m2a > vmax1 {
                // the second slot (and those between) used the old bound: redraw them
                raise!(m2a);
                b = hb;
                cand = hc;
                rollbacks += 1;
                continue;
            }
            unsafe {
                *v1.get_unchecked_mut(c.0) = vic;
                *w1.get_unchecked_mut(c.0) = wic;
            }
            acc += 1;
            let m2c = vic.norm_squared();
            if m2c > vmax1 {
                raise!(m2c);
            }
        }
        imp.vmax2 = vmax1;
        *budget = b;
        tally.candidates += cand as u64;
        tally.accepted += acc;
        tally.rollbacks += rollbacks;
        *rng_out = local_rng;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` hosts with Maxwellian velocities at `T^tr = 1` and spins at `T^rot = t_rot`, zero
    /// total momentum, and the exact speed bound.
    fn hosts(p: &ImpurityProblem, n: usize, t_rot: f64, seed: u64) -> Particles {
        let mut rng = FastRng::new(seed);
        let (sv, sw) = (
            (1.0 / p.host.mass).sqrt(),
            (t_rot / p.host.inertia()).sqrt(),
        );
        let mut g = |s: f64| {
            Vec3::new(
                s * rng.standard_normal(),
                s * rng.standard_normal(),
                s * rng.standard_normal(),
            )
        };
        let mut v: Vec<Vec3> = (0..n).map(|_| g(sv)).collect();
        let omega = (0..n).map(|_| g(sw)).collect();
        let u = v.iter().sum::<Vec3>() / n as f64;
        v.iter_mut().for_each(|x| *x -= u);
        let mut h = Particles {
            v,
            omega,
            vmax2: 0.0,
        };
        h.refresh_bound();
        h
    }

    /// Mean and standard error of the mean.
    fn mean_se(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
        (m, (var / n).sqrt())
    }

    /// eq. 2.16 for tracers: as for the hosts, with few tracers (so that candidates often meet
    /// the held tracer) whose spins are far hotter than their translation (so that the
    /// roll-back runs: ~0.7 per run). A version that keeps the second collision instead of
    /// rolling back fails by 6 standard errors at 40,000 runs.
    #[test]
    fn paired_tracer_kernel_is_the_sequential_ntc_scheme() {
        let p = ImpurityProblem::new(0.7, 0.9, 0.7, 0.9, 0.4, 0.3, 2.0, 1.3).unwrap();
        let (n1, n2) = (4, 50);
        let host = hosts(&p, n2, 1.0, 2);
        let mut start = hosts(&p, n1, 25.0, 3);
        // tracer masses differ from the host's: rescale the Maxwellian to T1tr = 1, T1rot = 25
        let (sv, sw) = (
            (p.host.mass / p.impurity.mass).sqrt(),
            (p.host.inertia() / p.impurity.inertia()).sqrt(),
        );
        start.v.iter_mut().for_each(|x| *x *= sv);
        start.omega.iter_mut().for_each(|x| *x *= sw);
        start.refresh_bound();
        let k = TracerKernel::new(&p, n1, Ntc::CANDIDATE_FACTOR);
        // about four collisions per tracer
        let g = start.vmax2.sqrt() + host.vmax2.sqrt();
        let dt = 4.0 * n1 as f64 / (k.rate_per_bound * g);
        let observe = |t: &Particles, c: &Tally| {
            let e_tr = t.v.iter().map(|x| x.norm_squared()).sum::<f64>();
            let e_rot = t.omega.iter().map(|x| x.norm_squared()).sum::<f64>();
            let c4 = t.v.iter().map(|x| x.norm_squared().powi(2)).sum::<f64>();
            [c.accepted as f64, e_tr, e_rot, c4]
        };
        let runs = 200000;
        let (mut seq, mut par) = (vec![Vec::new(); 4], vec![Vec::new(); 4]);
        let mut rollbacks = 0;
        for r in 0..runs {
            let (mut a, mut ta, mut ba) = (start.clone(), Tally::default(), 0.0);
            let mut rng = FastRng::new(17_000_000 + r);
            k.advance::<Ntc>(&mut a, &host, &mut rng, &mut ba, dt, &mut ta);
            let (mut b, mut tb, mut bb) = (start.clone(), Tally::default(), 0.0);
            let mut rng = FastRng::new(28_000_000 + r);
            k.advance_paired(&mut b, &host, &mut rng, &mut bb, dt, &mut tb);
            rollbacks += tb.rollbacks;
            assert!(b.vmax2 >= b.v.iter().map(|x| x.norm_squared()).fold(0.0, f64::max));
            for (q, x) in observe(&a, &ta).into_iter().enumerate() {
                seq[q].push(x);
            }
            for (q, x) in observe(&b, &tb).into_iter().enumerate() {
                par[q].push(x);
            }
        }
        assert!(
            rollbacks > runs / 2,
            "the roll-back must run often here: {rollbacks}"
        );
        for (q, name) in ["collisions", "E_tr", "E_rot", "sum v^4"]
            .iter()
            .enumerate()
        {
            let ((ms, ss), (mp, sp)) = (mean_se(&seq[q]), mean_se(&par[q]));
            let comb = (ss * ss + sp * sp).sqrt();
            assert!(
                (ms - mp).abs() < 4.5 * comb,
                "{name}: sequential {ms} +- {ss}, paired {mp} +- {sp}"
            );
        }
        let (e0, e1) = (observe(&start, &Tally::default())[1], mean_se(&par[1]).0);
        assert!(e1 > 1.2 * e0, "{e0} -> {e1}");
    }

    /// eq. 2.16: carrying out accepted collisions in pairs, with the roll-back, is the
    /// sequential NTC scheme. From one fixed state with a small population (so that
    /// candidates often meet a held host) and spins far hotter than the translation (so that
    /// collisions keep raising the speed bound and the roll-back runs), the two kernels must
    /// give the same distribution of the number of collisions, of the translational and
    /// rotational energies, and of the fourth moment of the velocities after a fixed time.
    #[test]
    fn paired_kernel_is_the_sequential_ntc_scheme() {
        let p = ImpurityProblem::new(0.7, 0.9, 0.7, 0.9, 0.4, 0.4, 1.0, 1.0).unwrap();
        let n = 60;
        let start = hosts(&p, n, 25.0, 1);
        let k = HostKernel::new(&p, n, Ntc::CANDIDATE_FACTOR);
        // about two collisions per host
        let dt = 2.0 * (n as f64 / 2.0) / (k.rate_per_bound * HostKernel::bound(&start));
        let observe = |h: &Particles, t: &Tally| {
            let e_tr = h.v.iter().map(|x| x.norm_squared()).sum::<f64>();
            let e_rot = h.omega.iter().map(|x| x.norm_squared()).sum::<f64>();
            let c4 = h.v.iter().map(|x| x.norm_squared().powi(2)).sum::<f64>();
            [t.accepted as f64, e_tr, e_rot, c4]
        };
        let runs = 40000;
        let mut seq = vec![Vec::new(); 4];
        let mut par = vec![Vec::new(); 4];
        let mut rollbacks = 0;
        for r in 0..runs {
            let (mut a, mut ta, mut ba) = (start.clone(), Tally::default(), 0.0);
            let mut rng = FastRng::new(1000 + r);
            k.advance::<Ntc>(&mut a, &mut rng, &mut ba, dt, &mut ta);
            let (mut b, mut tb, mut bb) = (start.clone(), Tally::default(), 0.0);
            let mut rng = FastRng::new(900_000 + r);
            k.advance_paired(&mut b, &mut rng, &mut bb, dt, &mut tb);
            rollbacks += tb.rollbacks;
            assert!(b.vmax2 >= b.v.iter().map(|x| x.norm_squared()).fold(0.0, f64::max));
            for (q, x) in observe(&a, &ta).into_iter().enumerate() {
                seq[q].push(x);
            }
            for (q, x) in observe(&b, &tb).into_iter().enumerate() {
                par[q].push(x);
            }
        }
        assert!(
            rollbacks > runs,
            "the roll-back must run often here: {rollbacks}"
        );
        for (q, name) in ["collisions", "E_tr", "E_rot", "sum v^4"]
            .iter()
            .enumerate()
        {
            let ((ms, ss), (mp, sp)) = (mean_se(&seq[q]), mean_se(&par[q]));
            let comb = (ss * ss + sp * sp).sqrt();
            assert!(
                (ms - mp).abs() < 4.5 * comb,
                "{name}: sequential {ms} +- {ss}, paired {mp} +- {sp}"
            );
        }
        // energy flows from spins to translation here, so the test has power
        let (e0, e1) = (observe(&start, &Tally::default())[1], mean_se(&par[1]).0);
        assert!(e1 > 1.3 * e0, "{e0} -> {e1}");
    }
}
