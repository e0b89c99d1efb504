//! Paired execution of NTC collisions (derivations/dsmc.md §2.5, eqs. 2.15-2.16): accepted
//! collisions are held until a second one on other particles is accepted, then carried out
//! together in the two lanes of [`F64x2`]; a held collision that raises the speed bound rolls
//! the clock back to just after its own slot. One driver ([`scan`]) holds the scheme; a
//! [`Population`] says what a candidate is, when two candidates conflict, and how collisions
//! are carried out — hosts among hosts ([`HostKernel::advance_paired`]) and tracers against
//! frozen hosts ([`TracerKernel::advance_paired`]).

use super::gas::Particles;
use super::kernel::{host_count, outcome, store, tracer_counts, HostKernel, Tally, TracerKernel};
use super::rng::FastRng;
use crate::collision::{F64x2, Vec3, V3};
use crate::util::prefetch::prefetch_index;

/// `2^-106`: the acceptance test `u^2 G^2 < g^2` with `u = k 2^-53` is `k^2 (G^2 2^-106) < g^2`.
const TWO_M106: f64 = 1.0 / (1u128 << 106) as f64;

/// What the paired driver needs from a population of candidate pairs.
trait Population {
    /// The next candidate pair (independent uniform indices).
    fn draw(&self, rng: &mut FastRng) -> (usize, usize);
    /// Prefetch the velocities of a pair drawn one slot ahead.
    fn prefetch(&self, pair: (usize, usize));
    /// Whether [`Population::conflicts`] is worth a one-register pre-test first (several
    /// comparisons), with the bits [`Population::key`] (`k mod 64`) of the held pair.
    const PRETEST: bool;
    /// Bits of the pre-test.
    fn key(i: usize, j: usize) -> u64;
    /// Whether candidate (i, j) needs the held pair's new velocities.
    fn conflicts(i: usize, j: usize, hi: usize, hj: usize) -> bool;
    /// The relative velocity of candidate (i, j).
    fn g(&self, i: usize, j: usize) -> Vec3;
    /// Speed bound `G` for the running bound `vmax2` of the moving particles (eq. 2.3, 2.8).
    fn bound(&self, vmax2: f64) -> f64;
    /// Carry out one collision; returns the larger new squared speed of the moving particles.
    fn carry_out_one(&mut self, rng: &mut FastRng, i: usize, j: usize) -> f64;
    /// Carry out two non-conflicting collisions in the two lanes, directions drawn in slot
    /// order; `b` is stored only if `a` leaves `vmax2` standing. Returns both new maxima.
    fn carry_out_two(
        &mut self,
        rng: &mut FastRng,
        a: (usize, usize),
        b: (usize, usize),
        vmax2: f64,
    ) -> (f64, f64);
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

/// The NTC acceptance test of candidate (i, j) (eq. 2.4): `u^2 G^2 < g^2` with `u` in (0, 1]
/// drawn as `k 2^-53`, so `g_b2 = G^2 2^-106` ([`TWO_M106`]).
#[inline(always)]
fn accepts<P: Population>(pop: &P, rng: &mut FastRng, g_b2: f64, i: usize, j: usize) -> bool {
    let g = pop.g(i, j);
    let u = rng.open01_times_2_53();
    u * u * g_b2 < g.norm_squared()
}

/// Scan candidates (clock `b`, count `cand`, `(step, g_b2)` of the current bound) until one is
/// accepted (`true`), meets the held pair `(hi, hj)` with pre-test bits `hmask`, or time runs
/// out (indices `usize::MAX`). Each slot's pair was drawn one slot ahead (`next`); the next
/// slot's pair is drawn and prefetched at once, so its loads overlap this slot's test. This
/// loop makes no calls, so the generator's state and the clock stay in registers.
#[inline(always)]
fn next_event<P: Population>(
    pop: &P,
    rng: &mut FastRng,
    b: &mut f64,
    cand: &mut f64,
    (step, g_b2): (f64, f64),
    (hi, hj, hmask): (usize, usize, u64),
    next: &mut (usize, usize),
) -> (usize, usize, bool) {
    loop {
        // a NaN clock (a degenerate state) must end the scan, as `while b > 0` does in the
        // sequential kernels; the replica then reports the state
        if b.is_nan() || *b <= 0.0 {
            return (usize::MAX, usize::MAX, false);
        }
        *b -= step;
        *cand += 1.0;
        let (i, j) = *next;
        *next = pop.draw(rng);
        pop.prefetch(*next);
        let meets_held = if P::PRETEST {
            (hmask & P::key(i, j)) != 0 && P::conflicts(i, j, hi, hj)
        } else {
            P::conflicts(i, j, hi, hj)
        };
        if meets_held {
            return (i, j, false);
        }
        if accepts(pop, rng, g_b2, i, j) {
            return (i, j, true);
        }
    }
}

/// The paired NTC scan (eq. 2.16) over time `dt` plus the carried `budget`, with candidate rate
/// `rate_per_bound * G`; `vmax2` is the running speed bound of the moving particles.
#[inline(always)]
fn scan<P: Population>(
    pop: &mut P,
    rng_out: &mut FastRng,
    vmax2: &mut f64,
    rate_per_bound: f64,
    budget: &mut f64,
    dt: f64,
    tally: &mut Tally,
) {
    let mut vmax = *vmax2;
    let mut g_b = pop.bound(vmax);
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
    // `hmask` holds its `P::key` (0: none held), a one-register pre-test for conflicts
    let (mut hi, mut hj, mut hb, mut hc) = (usize::MAX, usize::MAX, 0.0, 0.0f64);
    let mut hmask = 0u64;
    // the pair of the next slot (independent of everything before it)
    let mut next = pop.draw(rng);
    macro_rules! raise {
        ($m:expr) => {{
            vmax = $m;
            g_b = pop.bound(vmax);
            g_b2 = g_b * g_b * TWO_M106;
            step = 1.0 / (rate_per_bound * g_b);
        }};
    }
    loop {
        let (i, j, accepted) = next_event(
            pop,
            rng,
            &mut b,
            &mut cand,
            (step, g_b2),
            (hi, hj, hmask),
            &mut next,
        );
        if !accepted {
            // out of time, or this candidate needs the held pair's new velocities: the held
            // collision, if any, is carried out alone
            if hi == usize::MAX {
                break;
            }
            let m2 = pop.carry_out_one(rng, hi, hj);
            acc += 1;
            (hi, hj, hmask) = (usize::MAX, usize::MAX, 0);
            if m2 > vmax {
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
            if !accepts(pop, rng, g_b2, i, j) {
                continue;
            }
        }
        if hi == usize::MAX {
            (hi, hj, hb, hc) = (i, j, b, cand);
            hmask = P::key(i, j);
            continue;
        }
        let (m2a, m2b) = pop.carry_out_two(rng, (hi, hj), (i, j), vmax);
        (hi, hj, hmask) = (usize::MAX, usize::MAX, 0);
        acc += 1;
        if m2a > vmax {
            // the second slot (and those between) used the old bound: redraw them
            raise!(m2a);
            b = hb;
            cand = hc;
            rollbacks += 1;
            continue;
        }
        acc += 1;
        if m2b > vmax {
            raise!(m2b);
        }
    }
    *vmax2 = vmax;
    *budget = b;
    tally.candidates += cand as u64;
    tally.accepted += acc;
    tally.rollbacks += rollbacks;
    *rng_out = local_rng;
}

/// Hosts among hosts: a candidate conflicts when it shares a host with the held pair.
struct HostPairs<'a> {
    kernel: &'a HostKernel,
    v: &'a mut [Vec3],
    w: &'a mut [Vec3],
    n: u32,
}

impl Population for HostPairs<'_> {
    const PRETEST: bool = true;
    #[inline(always)]
    fn draw(&self, rng: &mut FastRng) -> (usize, usize) {
        rng.two_indices(self.n, self.n)
    }
    #[inline(always)]
    fn prefetch(&self, pair: (usize, usize)) {
        prefetch_index(self.v, pair.0);
        prefetch_index(self.v, pair.1);
    }
    #[inline(always)]
    fn key(i: usize, j: usize) -> u64 {
        (1u64 << (i & 63)) | (1u64 << (j & 63))
    }
    #[inline(always)]
    fn conflicts(i: usize, j: usize, hi: usize, hj: usize) -> bool {
        (i == hi) | (i == hj) | (j == hi) | (j == hj)
    }
    #[inline(always)]
    fn g(&self, i: usize, j: usize) -> Vec3 {
        // SAFETY: (all unchecked accesses of HostPairs) indices come from two_indices(n, n),
        // n = v.len() = w.len().
        unsafe { self.v.get_unchecked(i) - self.v.get_unchecked(j) }
    }
    #[inline(always)]
    fn bound(&self, vmax2: f64) -> f64 {
        2.0 * vmax2.sqrt()
    }
    #[inline(always)]
    fn carry_out_one(&mut self, rng: &mut FastRng, i: usize, j: usize) -> f64 {
        let g = self.g(i, j);
        let (m, r) = rng.cosine_weighted_unnormalised(&g, g.norm_squared().sqrt());
        // SAFETY: indices from two_indices(n, n), n = v.len() = w.len() (asserted in
        // advance_paired, the only constructor of HostPairs; the fields are private).
        unsafe {
            let o = outcome(&self.kernel.rule, self.v, self.w, i, j, &m, r);
            store(self.v, self.w, i, j, &o)
        }
    }
    #[inline(always)]
    fn carry_out_two(
        &mut self,
        rng: &mut FastRng,
        a: (usize, usize),
        b: (usize, usize),
        vmax2: f64,
    ) -> (f64, f64) {
        let (v, w) = (&mut *self.v, &mut *self.w);
        // SAFETY: called with indices from two_indices(n, n), n = v.len() = w.len() (asserted
        // in advance_paired).
        let at = |x: &[Vec3], k: usize| unsafe { *x.get_unchecked(k) };
        // the unit vectors first, so that the particles are loaded after the generator's
        // loops and stay in registers
        let (pa, pb) = (rng.unit_vector(), rng.unit_vector());
        let mut vi = V3::pack(&at(v, a.0), &at(v, b.0));
        let mut vj = V3::pack(&at(v, a.1), &at(v, b.1));
        let (m, r) = lane_directions(rng, &(vi - vj), pa, pb);
        let mut wi = V3::pack(&at(w, a.0), &at(w, b.0));
        let mut wj = V3::pack(&at(w, a.1), &at(w, b.1));
        self.kernel
            .rule
            .collide_lanes(&m, r, &mut vi, &mut wi, &mut vj, &mut wj);
        let (via, vib) = vi.unpack();
        let (vja, vjb) = vj.unpack();
        let (wia, wib) = wi.unpack();
        let (wja, wjb) = wj.unpack();
        // SAFETY: as for `at` above.
        let m2a = unsafe { store(v, w, a.0, a.1, &(via, wia, vja, wja)) };
        if m2a > vmax2 {
            return (m2a, 0.0);
        }
        // SAFETY: as for `at` above.
        (m2a, unsafe { store(v, w, b.0, b.1, &(vib, wib, vjb, wjb)) })
    }
}

/// Tracers against frozen hosts: only the tracer moves, so a candidate conflicts only when it
/// has the held tracer (two tracers may share a host, whose copy each uses).
struct TracerPairs<'a> {
    kernel: &'a TracerKernel,
    v1: &'a mut [Vec3],
    w1: &'a mut [Vec3],
    v2: &'a [Vec3],
    w2: &'a [Vec3],
    n1: u32,
    n2: u32,
    /// `sqrt(vmax2)` of the hosts.
    vh: f64,
}

impl TracerPairs<'_> {
    /// The tracer side of the collision of tracer i with (a copy of) host j along `r m`.
    #[inline(always)]
    fn outcome(&self, i: usize, j: usize, m: &Vec3, r: f64) -> (Vec3, Vec3) {
        // SAFETY: (all unchecked accesses of TracerPairs) i < n1 = v1.len() = w1.len() and
        // j < n2 = v2.len() = w2.len(), from two_indices(n1, n2).
        let at = |x: &[Vec3], k: usize| unsafe { *x.get_unchecked(k) };
        let (mut vi, mut wi) = (at(self.v1, i), at(self.w1, i));
        let (mut vj, mut wj) = (at(self.v2, j), at(self.w2, j));
        self.kernel
            .rule
            .collide_scaled(m, r, &mut vi, &mut wi, &mut vj, &mut wj);
        (vi, wi)
    }

    /// Store tracer i's new state; returns its squared speed.
    #[inline(always)]
    fn store(&mut self, i: usize, vi: Vec3, wi: Vec3) -> f64 {
        // SAFETY: i < n1 = v1.len() = w1.len() (two_indices; asserted in advance_paired).
        unsafe {
            *self.v1.get_unchecked_mut(i) = vi;
            *self.w1.get_unchecked_mut(i) = wi;
        }
        vi.norm_squared()
    }
}

impl Population for TracerPairs<'_> {
    const PRETEST: bool = false;
    #[inline(always)]
    fn draw(&self, rng: &mut FastRng) -> (usize, usize) {
        rng.two_indices(self.n1, self.n2)
    }
    #[inline(always)]
    fn prefetch(&self, pair: (usize, usize)) {
        prefetch_index(self.v1, pair.0);
        prefetch_index(self.v2, pair.1);
    }
    #[inline(always)]
    fn key(i: usize, _j: usize) -> u64 {
        1u64 << (i & 63)
    }
    #[inline(always)]
    fn conflicts(i: usize, _j: usize, hi: usize, _hj: usize) -> bool {
        i == hi
    }
    #[inline(always)]
    fn g(&self, i: usize, j: usize) -> Vec3 {
        // SAFETY: i < n1 = v1.len(), j < n2 = v2.len() (two_indices; asserted in advance_paired).
        unsafe { self.v1.get_unchecked(i) - self.v2.get_unchecked(j) }
    }
    #[inline(always)]
    fn bound(&self, vmax2: f64) -> f64 {
        vmax2.sqrt() + self.vh
    }
    #[inline(always)]
    fn carry_out_one(&mut self, rng: &mut FastRng, i: usize, j: usize) -> f64 {
        let g = self.g(i, j);
        let (m, r) = rng.cosine_weighted_unnormalised(&g, g.norm_squared().sqrt());
        let (vi, wi) = self.outcome(i, j, &m, r);
        self.store(i, vi, wi)
    }
    #[inline(always)]
    fn carry_out_two(
        &mut self,
        rng: &mut FastRng,
        a: (usize, usize),
        c: (usize, usize),
        vmax2: f64,
    ) -> (f64, f64) {
        // SAFETY: tracer indices < n1 = v1.len() = w1.len(), host indices < n2 = v2.len() =
        // w2.len() (two_indices; asserted in advance_paired).
        let at = |x: &[Vec3], k: usize| unsafe { *x.get_unchecked(k) };
        let (pa, pc) = (rng.unit_vector(), rng.unit_vector());
        let mut vi = V3::pack(&at(self.v1, a.0), &at(self.v1, c.0));
        let mut vj = V3::pack(&at(self.v2, a.1), &at(self.v2, c.1));
        let (m, r) = lane_directions(rng, &(vi - vj), pa, pc);
        let mut wi = V3::pack(&at(self.w1, a.0), &at(self.w1, c.0));
        let mut wj = V3::pack(&at(self.w2, a.1), &at(self.w2, c.1));
        self.kernel
            .rule
            .collide_lanes(&m, r, &mut vi, &mut wi, &mut vj, &mut wj);
        let (via, vic) = vi.unpack();
        let (wia, wic) = wi.unpack();
        let m2a = self.store(a.0, via, wia);
        if m2a > vmax2 {
            return (m2a, 0.0);
        }
        (m2a, self.store(c.0, vic, wic))
    }
}

impl HostKernel {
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
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        // the unchecked accesses of HostPairs rely on these sizes
        let n = host_count(host, "HostKernel::advance_paired");
        // i and j are drawn independently (i = j has g = 0 and is always rejected), so the
        // candidate rate carries the factor n/(n-1) (eq. 2.15)
        let rate_per_bound = self.rate_per_bound * (n as f64 / (n as f64 - 1.0));
        let mut pop = HostPairs {
            kernel: self,
            v: &mut host.v[..],
            w: &mut host.omega[..],
            n,
        };
        scan(
            &mut pop,
            rng,
            &mut host.vmax2,
            rate_per_bound,
            budget,
            dt,
            tally,
        );
    }
}

impl TracerKernel {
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
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        // the unchecked accesses of TracerPairs rely on these sizes
        let (n1, n2) = tracer_counts(imp, host, "TracerKernel::advance_paired");
        if n1 == 0 {
            return;
        }
        let mut pop = TracerPairs {
            kernel: self,
            v1: &mut imp.v[..],
            w1: &mut imp.omega[..],
            v2: &host.v[..],
            w2: &host.omega[..],
            n1,
            n2,
            vh: host.vmax2.sqrt(),
        };
        let rate = self.rate_per_bound;
        scan(&mut pop, rng, &mut imp.vmax2, rate, budget, dt, tally);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsmc::kernel::{Ntc, Selector};
    use crate::model::ImpurityProblem;
    use crate::observe::maxwellian::Maxwellian;

    /// `n` hosts with Maxwellian velocities at `T^tr = 1` and spins at `T^rot = t_rot`, zero
    /// total momentum, and the exact speed bound.
    fn hosts(p: &ImpurityProblem, n: usize, t_rot: f64, seed: u64) -> Particles {
        let mut rng = FastRng::new(seed);
        let m = Maxwellian::new(p.host.mass, p.host.inertia(), 1.0, t_rot);
        let mut normal = || rng.standard_normal();
        let mut v: Vec<Vec3> = (0..n).map(|_| m.velocity(&mut normal)).collect();
        let omega = (0..n).map(|_| m.spin(&mut normal)).collect();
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

    /// What the kernel comparisons look at: collisions, translational and rotational energy
    /// and `sum v^4` of the moving particles.
    fn observe(h: &Particles, t: &Tally) -> [f64; 4] {
        let e_tr = h.v.iter().map(|x| x.norm_squared()).sum::<f64>();
        let e_rot = h.omega.iter().map(|x| x.norm_squared()).sum::<f64>();
        let c4 = h.v.iter().map(|x| x.norm_squared().powi(2)).sum::<f64>();
        [t.accepted as f64, e_tr, e_rot, c4]
    }

    /// `runs` sequential and paired runs (`run(paired, r)`: the moving particles and tally of
    /// run `r`) have the same distribution of [`observe`]: every mean agrees within 4.5
    /// combined standard errors (two-sided false-alarm rate 7e-6 per observable); the paired
    /// speed bound stays a bound. Returns the paired mean `E_tr` and the roll-backs.
    fn assert_same_distribution(
        runs: u64,
        mut run: impl FnMut(bool, u64) -> (Particles, Tally),
    ) -> (f64, u64) {
        let (mut seq, mut par) = (vec![Vec::new(); 4], vec![Vec::new(); 4]);
        let mut rollbacks = 0;
        for r in 0..runs {
            let (a, ta) = run(false, r);
            let (b, tb) = run(true, r);
            rollbacks += tb.rollbacks;
            assert!(b.vmax2 >= b.v.iter().map(|x| x.norm_squared()).fold(0.0, f64::max));
            for (q, x) in observe(&a, &ta).into_iter().enumerate() {
                seq[q].push(x);
            }
            for (q, x) in observe(&b, &tb).into_iter().enumerate() {
                par[q].push(x);
            }
        }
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
        (mean_se(&par[1]).0, rollbacks)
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
        let runs = 200000;
        let (e1, rollbacks) = assert_same_distribution(runs, |paired, r| {
            let (mut a, mut t, mut b) = (start.clone(), Tally::default(), 0.0);
            if paired {
                let mut rng = FastRng::new(28_000_000 + r);
                k.advance_paired(&mut a, &host, &mut rng, &mut b, dt, &mut t);
            } else {
                let mut rng = FastRng::new(17_000_000 + r);
                k.advance::<Ntc>(&mut a, &host, &mut rng, &mut b, dt, &mut t);
            }
            (a, t)
        });
        assert!(
            rollbacks > runs / 2,
            "the roll-back must run often here: {rollbacks}"
        );
        let e0 = observe(&start, &Tally::default())[1];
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
        let runs = 40000;
        let (e1, rollbacks) = assert_same_distribution(runs, |paired, r| {
            let (mut a, mut t, mut b) = (start.clone(), Tally::default(), 0.0);
            if paired {
                let mut rng = FastRng::new(900_000 + r);
                k.advance_paired(&mut a, &mut rng, &mut b, dt, &mut t);
            } else {
                let mut rng = FastRng::new(1000 + r);
                k.advance::<Ntc>(&mut a, &mut rng, &mut b, dt, &mut t);
            }
            (a, t)
        });
        assert!(
            rollbacks > runs,
            "the roll-back must run often here: {rollbacks}"
        );
        // energy flows from spins to translation here, so the test has power
        let e0 = observe(&start, &Tally::default())[1];
        assert!(e1 > 1.3 * e0, "{e0} -> {e1}");
    }
}
