//! The event-driven engine: straight flights, exact contact times, cell crossings, one
//! tournament-tree calendar with one pending event per particle (derivations/md.md §2-§4).
//!
//! Invariants (md.md §4): every particle `i` stores its earliest predicted collision
//! `(coll_t, coll_j, coll_cj)` — valid only while `counter[coll_j] == coll_cj` — and its next
//! cell crossing `cross_t`; the calendar key is the smaller of the two. When `j` changes it
//! re-predicts against all its neighbours, so an earlier `i`-`j` collision lands in `j`'s slot;
//! a stale slot is detected when it pops and `i` is re-predicted (lazy invalidation).
//!
//! Cells (md.md §3, eq. 3.1a): singly linked lists plus one occupancy bit per cell; scans
//! visit only occupied cells, in the order of a plain loop over all of them. Memory layout and
//! prefetching (md.md eq. 4.4) change no result: the trajectory is bit-identical to the
//! straightforward loops (`examples/md_speed.rs` prints a fingerprint of the state).

mod cells;
mod collide;
#[cfg(test)]
pub(crate) use collide::SQUEEZE_STREAK;
mod maintain;
mod predict;

use super::calendar::Calendar;
use super::pages;
use crate::collision::{PairRule, Vec3};
use crate::model::{ImpurityProblem, PairCoefficients};
use crate::util::prefetch::prefetch;
use std::time::Instant;

/// Marks "no particle".
pub const NONE: u32 = u32::MAX;
/// Internal species index of the host (species 2 in the conventions).
pub const HOST: u32 = 0;
/// Internal species index of the impurity (species 1 in the conventions).
pub const IMPURITY: u32 = 1;

/// One sphere: position at its own local time `t`, velocity, collision counter and species
/// packed in `tag`, and the next particle of its cell list. 64 bytes: one cache line, so a
/// cell scan touches one line per neighbour.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(64))]
pub struct Particle {
    /// Position at local time `t` (inside its cell up to round-off).
    pub r: Vec3,
    /// Velocity.
    pub v: Vec3,
    /// Local time of `r`.
    pub t: f64,
    /// Bit 31: species ([`HOST`] = 0, [`IMPURITY`] = 1); bits 0-30: collisions so far (lazy
    /// invalidation compares the whole word).
    pub tag: u32,
    /// Next particle in the same cell ([`NONE`] at the end).
    pub next: u32,
}

const COUNTER_MASK: u32 = 0x7fff_ffff;

impl Particle {
    /// Internal species index.
    #[inline(always)]
    pub fn species(&self) -> u32 {
        self.tag >> 31
    }
    /// Collision counter.
    #[inline(always)]
    pub fn counter(&self) -> u32 {
        self.tag & COUNTER_MASK
    }
    #[inline(always)]
    fn bump(&mut self) {
        self.tag = (self.tag & !COUNTER_MASK) | (self.tag.wrapping_add(1) & COUNTER_MASK);
    }
}

/// Pending events of one particle (32 bytes, aligned: two per cache line, one access per event).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct Slot {
    /// Earliest predicted collision time (`inf` if none).
    pub coll_t: f64,
    /// Next cell-crossing time.
    pub cross_t: f64,
    /// Partner of that collision ([`NONE`] if none).
    pub coll_j: u32,
    /// Partner's tag when predicted (valid while unchanged).
    pub coll_tag: u32,
    /// Cell coordinates (M <= 1024 cells per side).
    pub cc: [u16; 3],
    /// Crossing: `2 d + (1 if upwards)`.
    pub cross_d: u16,
}

/// Sampled stage timers of the event loop (one event in [`TIMED_EVERY`] is timed).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Collision prediction (cell scans).
    pub predict: f64,
    /// Calendar updates.
    pub calendar: f64,
    /// Collision rule and drift.
    pub collide: f64,
    /// Cell-list moves and crossing times.
    pub cells: f64,
    /// Number of timed events.
    pub timed: u64,
    /// The same timed seconds by event kind (md.md eq. 8.5): indexed by [`EventKind`].
    pub by_kind: [f64; EVENT_KINDS],
    /// Timed events of each kind.
    pub timed_by_kind: [u64; EVENT_KINDS],
}

/// Number of event kinds ([`EventKind`]).
pub const EVENT_KINDS: usize = 4;

/// What a popped event was (md.md eq. 8.5): the per-kind cost of the sampled events.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A cell crossing (eqs. 3.2-3.3).
    Crossing = 0,
    /// A collision that changes both partners (host-host, or any pair in mixture mode).
    Collision = 1,
    /// A one-sided tracer collision (md.md §9): only the impurity changes.
    Tracer = 2,
    /// An invalidated prediction popped and re-predicted (lazy invalidation, §4).
    Stale = 3,
}

impl StageTimes {
    /// Sum of the sampled stage seconds.
    pub fn sampled(&self) -> f64 {
        self.predict + self.calendar + self.collide + self.cells
    }
}

/// One event in this many is timed stage by stage (timers cost ~20 ns each).
pub const TIMED_EVERY: u64 = 64;

/// A timed event longer than this is left out of the samples (md.md eq. 8.5): 60-170 times
/// the slowest kind's mean (a two-sided collision, 0.6-1.7 us at N2 = 1e4-1e5, md.md §8.5),
/// below a scheduler's time slice (~1-4 ms), whose one preempted sample among ~10^3 of a kind
/// moved that kind's mean by microseconds.
pub const TIMED_OUTLIER_SECONDS: f64 = 1e-4;

/// Event counts.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventCounts {
    /// Collisions of pairs 22, 12, 11.
    pub collisions: [u64; 3],
    /// Cell crossings.
    pub crossings: u64,
    /// Stale (invalidated) collision events popped.
    pub stale: u64,
    /// All popped events.
    pub events: u64,
    /// Approaching pairs found receding at contact (round-off; skipped).
    pub grazing: u64,
    /// Collisions in which an impurity changed a host (two-sided impurity-host collisions;
    /// always 0 in tracer mode, md.md §9).
    pub host_feedback: u64,
    /// Tracer collisions turned into pass-throughs because two hosts squeezed the tracer
    /// (md.md eq. 9.6; tracer mode only).
    pub squeezed: u64,
}

/// The simulated system.
#[derive(Debug, Clone)]
pub struct Engine {
    /// Box edge L (public as [`Engine::box_edge`]; short names inside the engine's hot loops).
    pub(crate) l: f64,
    /// Cells per side M (public as [`Engine::cells_per_side`]).
    pub(crate) m: usize,
    pub(crate) bnd: Vec<f64>,
    /// Particles (hosts first, then impurities; public as [`Engine::particles`]).
    pub(crate) p: Vec<Particle>,
    /// Spins.
    pub omega: Vec<Vec3>,
    pub(crate) slot: Vec<Slot>,
    /// Buffers reused by [`Engine::sort_by_cells`] (kept so that they stay on huge pages).
    spare_p: Vec<Particle>,
    spare_slot: Vec<Slot>,
    pub(crate) head: Vec<u32>,
    /// Occupancy bitset of the cells (bit c set iff `head[c] != NONE`), 1/32 of the heads'
    /// size, so empty cells are skipped without loading their heads (md.md §3).
    pub(crate) occ: Vec<u64>,
    pub(crate) cal: Calendar,
    /// Current time (reset to 0 at every rescaling, eq. 4.3).
    pub t: f64,
    rules: [[PairRule; 2]; 2],
    pub(crate) sig2: [[f64; 2]; 2],
    pub(crate) active: [[bool; 2]; 2],
    /// Tracer mode (md.md §9): impurity-host collisions change only the impurity.
    pub tracer: bool,
    /// Impurity contacts found by a host's scan in tracer mode, applied after it.
    offers: Vec<(u32, f64)>,
    /// Masses by internal species.
    pub mass: [f64; 2],
    /// Moments of inertia by internal species.
    pub inertia: [f64; 2],
    /// Event counts.
    pub counts: EventCounts,
    /// Sampled stage timers.
    pub stage: StageTimes,
    pub(crate) last_partner: Vec<u32>,
    pub(crate) last_t: Vec<f64>,
    pub(crate) streak: Vec<u32>,
    /// Collapse guard: gap (in time units) and streak length.
    pub(crate) gap_eps: f64,
    pub(crate) streak_limit: u32,
    /// The gap in mean free times (for messages).
    pub(crate) gap_mft: f64,
    /// Set when the collapse guard fires.
    pub collapse: Option<String>,
    /// Time elapsed in the current units, summed over rescaling segments.
    pub elapsed: f64,
    /// Measured cost of one `Instant::now()` (subtracted from the sampled stage timers).
    timer_cost: f64,
    /// Disks (md.md §11): the plane z = 0, an M x M x 1 cell grid whose z neighbours are the
    /// cell itself (masked out of the 3 x 3 x 3 stencil at set-up, eq. 11.3).
    pub(crate) planar: bool,
    /// Cell-index offsets of the 27 neighbours of a cell away from the box walls, in scan
    /// order `k = kx + 3 ky + 9 kz`, from the cell at (-1, -1, -1) (md.md eq. 8.4b).
    pub(crate) inner_off: [u32; 27],
}

/// Cost of one `Instant::now()` call, measured.
fn timer_cost() -> f64 {
    let t0 = Instant::now();
    let mut last = t0;
    for _ in 0..1000 {
        last = std::hint::black_box(Instant::now());
    }
    (last - t0).as_secs_f64() / 1000.0
}

#[inline(always)]
fn pair_index(si: u32, sj: u32) -> usize {
    (si + sj) as usize // 0: 22, 1: 12, 2: 11
}
impl Engine {
    /// An engine with particles placed but no events predicted; see [`Engine::predict_all`].
    /// `pair11`: the impurity-impurity coefficients when impurities collide with each other
    /// (mixture mode), `None` when they pass through each other.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    pub fn new(
        problem: &ImpurityProblem,
        l: f64,
        m: usize,
        species: Vec<u32>,
        r: Vec<Vec3>,
        v: Vec<Vec3>,
        omega: Vec<Vec3>,
        pair11: Option<PairCoefficients>,
        tracer: bool,
    ) -> Self {
        let n = species.len();
        let sp = [problem.host, problem.impurity];
        // pair 11 collides only when given (mixture mode with impurity collisions)
        let impurity_collisions = pair11.is_some();
        let pair11 = pair11.unwrap_or(problem.pair12);
        let coef = |a: usize, b: usize| match (a, b) {
            (0, 0) => problem.pair22,
            (1, 1) => pair11,
            _ => problem.pair12,
        };
        let rules = [
            [
                PairRule::new(&sp[0], &sp[0], &coef(0, 0)),
                PairRule::new(&sp[0], &sp[1], &coef(0, 1)),
            ],
            [
                PairRule::new(&sp[1], &sp[0], &coef(1, 0)),
                PairRule::new(&sp[1], &sp[1], &coef(1, 1)),
            ],
        ];
        let mut sig2 = [[0.0; 2]; 2];
        for a in 0..2 {
            for b in 0..2 {
                let s = 0.5 * (sp[a].sigma + sp[b].sigma);
                sig2[a][b] = s * s;
            }
        }
        // active[i][j]: does i see j? Tracer mode: hosts see only hosts, impurities only hosts
        let active = if tracer {
            [[true, false], [true, false]]
        } else {
            [[true, true], [true, impurity_collisions]]
        };
        let planar = !problem.dimension.is_three();
        // cells along z: M for spheres, one layer for disks (md.md eq. 11.3)
        let cells = if planar { m * m } else { m * m * m };
        let w = l / m as f64;
        let mut bnd: Vec<f64> = (0..=m).map(|k| k as f64 * w).collect();
        bnd[m] = l;
        let mut e = Engine {
            l,
            m,
            bnd,
            p: {
                let mut p = Vec::with_capacity(n);
                pages::advise(&mut p);
                p.extend((0..n).map(|i| Particle {
                    r: r[i],
                    v: v[i],
                    t: 0.0,
                    tag: species[i] << 31,
                    next: NONE,
                }));
                p
            },
            omega,
            slot: pages::huge_vec(
                n,
                Slot {
                    coll_t: f64::INFINITY,
                    cross_t: f64::INFINITY,
                    coll_j: NONE,
                    coll_tag: 0,
                    cc: [0; 3],
                    cross_d: 0,
                },
            ),
            spare_p: Vec::new(),
            spare_slot: Vec::new(),
            head: pages::huge_vec(cells, NONE),
            occ: vec![0; cells.div_ceil(64)],
            cal: Calendar::new(n),
            t: 0.0,
            rules,
            sig2,
            active,
            tracer,
            offers: Vec::new(),
            mass: [sp[0].mass, sp[1].mass],
            inertia: [sp[0].inertia(), sp[1].inertia()],
            counts: EventCounts::default(),
            stage: StageTimes::default(),
            last_partner: vec![NONE; n],
            last_t: vec![f64::NEG_INFINITY; n],
            streak: vec![0; n],
            gap_eps: 0.0,
            streak_limit: u32::MAX,
            gap_mft: 0.0,
            collapse: None,
            elapsed: 0.0,
            timer_cost: timer_cost(),
            planar,
            inner_off: {
                let dz = if planar { 0 } else { m * m };
                std::array::from_fn(|k| ((k % 3) + (k / 3 % 3) * m + (k / 9) * dz) as u32)
            },
        };
        for i in 0..n {
            let mut c = [0u16; 3];
            for d in 0..3 {
                let k = (e.p[i].r[d] / w).floor();
                c[d] = (k.max(0.0) as usize).min(m - 1) as u16;
            }
            e.slot[i].cc = c;
            e.link(i);
        }
        e
    }

    /// Box edge L.
    pub fn box_edge(&self) -> f64 {
        self.l
    }

    /// Cells per side M.
    pub fn cells_per_side(&self) -> usize {
        self.m
    }

    /// Positions, velocities and bookkeeping of the particles (hosts first, then impurities);
    /// a particle's position `r` holds at its own time `t`: at the engine's time it is
    /// `r + v (t_now - t)`.
    pub fn particles(&self) -> &[Particle] {
        &self.p
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.p.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.p.is_empty()
    }

    /// Set the collapse guard (eq. 5.5).
    pub fn set_collapse_guard(&mut self, gap: f64, mean_free_time: f64, streak: u32) {
        self.gap_mft = gap;
        self.gap_eps = gap * mean_free_time;
        self.streak_limit = streak;
    }

    /// Bring particle `i` to the current time.
    #[inline(always)]
    pub fn drift(&mut self, i: usize) {
        let p = &mut self.p[i];
        p.r += p.v * (self.t - p.t);
        p.t = self.t;
    }

    /// Position of `i` at the current time (not stored).
    #[inline(always)]
    pub fn position(&self, i: usize) -> Vec3 {
        let p = &self.p[i];
        p.r + p.v * (self.t - p.t)
    }

    /// Time of the next event.
    pub fn next_time(&self) -> f64 {
        self.cal.min_key()
    }

    /// Process one event. Returns false when no event is pending (everything at rest).
    #[inline]
    pub fn step(&mut self) -> bool {
        self.counts.events += 1;
        if self.counts.events % TIMED_EVERY == 0 {
            self.step_impl::<true>()
        } else {
            self.step_impl::<false>()
        }
    }

    #[inline(always)]
    fn lap<const TIMED: bool>(clock: &mut Option<Instant>, acc: &mut f64, overhead: f64) {
        if TIMED {
            let now = Instant::now();
            if let Some(t0) = clock {
                *acc += ((now - *t0).as_secs_f64() - overhead).max(0.0);
            }
            *clock = Some(now);
        }
    }

    /// A crossing of `i` along axis `D` (`up`): move it to the neighbour cell (wrapping at the
    /// box wall), predict its next crossing and scan the slab that became adjacent (eqs. 3.2-3.3).
    #[inline(always)]
    fn cross<const D: usize, const TIMED: bool>(
        &mut self,
        i: usize,
        up: bool,
        clk: &mut Option<Instant>,
        st: &mut StageTimes,
    ) {
        self.counts.crossings += 1;
        self.drift(i);
        let mut c = self.slot[i].cc;
        // the direction is random (a select, not a branch); wrapping is rare
        let x = c[D] as i32 + if up { 1 } else { -1 };
        if x == self.m as i32 {
            c[D] = 0;
            self.p[i].r[D] -= self.l;
        } else if x < 0 {
            c[D] = self.m as u16 - 1;
            self.p[i].r[D] += self.l;
        } else {
            c[D] = x as u16;
        }
        // start fetching the new cell's head and the slab's particles, then move lists
        prefetch(&self.head[self.cell_index(c)]);
        let slab = self.slab_along::<D>(c, up);
        self.unlink(i);
        self.slot[i].cc = c;
        self.link(i);
        self.predict_crossing(i);
        Self::lap::<TIMED>(clk, &mut st.cells, self.timer_cost);
        if self.tracer {
            self.predict_slab::<D, true>(i, &slab);
        } else {
            self.predict_slab::<D, false>(i, &slab);
        }
        Self::lap::<TIMED>(clk, &mut st.predict, self.timer_cost);
        let k = self.key(i);
        self.cal.update(i, k);
        Self::lap::<TIMED>(clk, &mut st.calendar, self.timer_cost);
    }

    #[inline(always)]
    fn step_impl<const TIMED: bool>(&mut self) -> bool {
        let mut clk: Option<Instant> = if TIMED { Some(Instant::now()) } else { None };
        let mut st = self.stage;
        let before = if TIMED { st.sampled() } else { 0.0 };
        let kind;
        let i = self.cal.min();
        let te = self.cal.min_key();
        if !te.is_finite() {
            return false;
        }
        // i's calendar path is rewritten at the end of the event: start fetching it now
        self.cal.prefetch_path(i);
        // take i out of the tree now: the root is then the next event unless this one makes
        // an earlier one, and its data (a cache miss at N >= 1e4) is fetched while this event
        // runs; i's final update (below) then mostly stops at the first level. The tree is a
        // function of the keys only, so it ends as before (md.md eq. 8.3a)
        self.cal.update(i, f64::INFINITY);
        let next = self.cal.min();
        prefetch(&self.slot[next]);
        prefetch(&self.p[next]);
        self.cal.prefetch_path(next);
        self.elapsed += te - self.t;
        self.t = te;
        if self.slot[i].cross_t <= self.slot[i].coll_t {
            // one dispatch on the crossing axis; everything below it has the axis as a constant
            let code = self.slot[i].cross_d;
            let up = code & 1 == 1;
            match code >> 1 {
                0 => self.cross::<0, TIMED>(i, up, &mut clk, &mut st),
                1 => self.cross::<1, TIMED>(i, up, &mut clk, &mut st),
                _ => self.cross::<2, TIMED>(i, up, &mut clk, &mut st),
            }
            kind = EventKind::Crossing;
        } else {
            let j = self.slot[i].coll_j as usize;
            self.cal.prefetch_path(j);
            prefetch(&self.omega[i]);
            prefetch(&self.omega[j]);
            prefetch(&self.slot[j]);
            if self.p[j].tag != self.slot[i].coll_tag {
                kind = EventKind::Stale;
                self.counts.stale += 1;
                self.drift(i);
                self.predict_full(i);
                Self::lap::<TIMED>(&mut clk, &mut st.predict, self.timer_cost);
                let k = self.key(i);
                self.cal.update(i, k);
                Self::lap::<TIMED>(&mut clk, &mut st.calendar, self.timer_cost);
            } else if self.tracer && self.p[i].species() == IMPURITY {
                // a tracer event: only the impurity changes (md.md §9)
                kind = EventKind::Tracer;
                self.collide_tracer(i, j);
                Self::lap::<TIMED>(&mut clk, &mut st.collide, self.timer_cost);
                self.predict_full(i);
                Self::lap::<TIMED>(&mut clk, &mut st.predict, self.timer_cost);
                self.predict_crossing(i);
                Self::lap::<TIMED>(&mut clk, &mut st.cells, self.timer_cost);
                let ki = self.key(i);
                self.cal.update(i, ki);
                Self::lap::<TIMED>(&mut clk, &mut st.calendar, self.timer_cost);
            } else {
                kind = EventKind::Collision;
                self.collide(i, j);
                Self::lap::<TIMED>(&mut clk, &mut st.collide, self.timer_cost);
                if self.tracer {
                    self.predict_full_offer::<true>(i);
                    self.predict_full_offer::<true>(j);
                } else {
                    self.predict_full(i);
                    self.predict_full(j);
                }
                Self::lap::<TIMED>(&mut clk, &mut st.predict, self.timer_cost);
                self.predict_crossing(i);
                self.predict_crossing(j);
                Self::lap::<TIMED>(&mut clk, &mut st.cells, self.timer_cost);
                let (ki, kj) = (self.key(i), self.key(j));
                self.cal.update(i, ki);
                self.cal.update(j, kj);
                Self::lap::<TIMED>(&mut clk, &mut st.calendar, self.timer_cost);
            }
        }
        if TIMED {
            let took = st.sampled() - before;
            // a timed event the thread was preempted in measures the scheduler, not the
            // engine: dropped whole (md.md eq. 8.5)
            if took <= TIMED_OUTLIER_SECONDS {
                st.timed += 1;
                st.by_kind[kind as usize] += took;
                st.timed_by_kind[kind as usize] += 1;
                self.stage = st;
            }
        }
        true
    }
}
