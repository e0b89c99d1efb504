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

use super::calendar::Calendar;
use super::pages;
use crate::collision::{PairRule, Vec3};
use crate::model::ImpurityProblem;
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

/// The 9 cells that became neighbours after a crossing along axis `d` (eq. 3.3), in scan
/// order `k = 3 ka + kb`, with their occupancy and image shifts.
#[derive(Debug, Clone, Copy)]
struct Slab {
    cells: [usize; 9],
    mask: u32,
    /// Crossing axis d and the two others a = d+1, b = d+2 (mod 3).
    axes: [usize; 3],
    sd: f64,
    sa: [f64; 3],
    sb: [f64; 3],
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
}

/// One event in this many is timed stage by stage (timers cost ~20 ns each).
pub const TIMED_EVERY: u64 = 64;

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
}

/// The simulated system.
#[derive(Debug, Clone)]
pub struct Engine {
    /// Box edge L.
    pub l: f64,
    /// Cells per side M.
    pub m: usize,
    pub(crate) bnd: Vec<f64>,
    /// Particles (hosts first, then impurities).
    pub p: Vec<Particle>,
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

/// Hint the CPU to fetch the cache line of `x` (no-op off x86-64).
#[inline(always)]
pub(crate) fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch has no architectural effect; `x` is a valid reference
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            x as *const T as *const i8,
        );
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

#[inline(always)]
fn pair_index(si: u32, sj: u32) -> usize {
    (si + sj) as usize // 0: 22, 1: 12, 2: 11
}

impl Engine {
    /// An engine with particles placed but no events predicted; see [`Engine::predict_all`].
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    pub fn new(
        problem: &ImpurityProblem,
        l: f64,
        m: usize,
        species: Vec<u32>,
        r: Vec<Vec3>,
        v: Vec<Vec3>,
        omega: Vec<Vec3>,
        impurity_collisions: bool,
    ) -> Self {
        let n = species.len();
        let sp = [problem.host, problem.impurity];
        let host_pair = problem.pair22;
        let imp_pair = problem.pair12;
        // 11 uses pair12's coefficients (task spec)
        let coef = |a: usize, b: usize| {
            if a == 0 && b == 0 {
                host_pair
            } else {
                imp_pair
            }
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
        let active = [[true, true], [true, impurity_collisions]];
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
            head: pages::huge_vec(m * m * m, NONE),
            occ: vec![0; (m * m * m).div_ceil(64)],
            cal: Calendar::new(n),
            t: 0.0,
            rules,
            sig2,
            active,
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

    #[inline(always)]
    pub(crate) fn cell_index(&self, c: [u16; 3]) -> usize {
        c[0] as usize + self.m * (c[1] as usize + self.m * c[2] as usize)
    }

    /// Put `i` at the head of the list of its cell `slot[i].cc`.
    #[inline(always)]
    fn link(&mut self, i: usize) {
        let c = self.cell_index(self.slot[i].cc);
        let h = self.head[c];
        self.p[i].next = h;
        self.head[c] = i as u32;
        self.occ[c >> 6] |= 1 << (c & 63);
    }

    /// Remove `i` from the list of its cell. The lists are singly linked: cells hold ~0.3-3
    /// particles at low density, so walking to `i` is cheaper than keeping back links.
    #[inline(always)]
    fn unlink(&mut self, i: usize) {
        let c = self.cell_index(self.slot[i].cc);
        let nx = self.p[i].next;
        let mut k = self.head[c];
        if k == i as u32 {
            self.head[c] = nx;
            if nx == NONE {
                self.occ[c >> 6] &= !(1 << (c & 63));
            }
            return;
        }
        while k != NONE {
            let pk = &mut self.p[k as usize];
            if pk.next == i as u32 {
                pk.next = nx;
                return;
            }
            k = pk.next;
        }
        debug_assert!(false, "particle {i} not in the list of its cell");
    }

    /// The particle preceding `i` in its cell list ([`NONE`] at the head); for checkpoints,
    /// which store the lists with back links.
    pub(crate) fn prev_of(&self, i: usize) -> u32 {
        let mut k = self.head[self.cell_index(self.slot[i].cc)];
        let mut prev = NONE;
        while k != NONE && k != i as u32 {
            prev = k;
            k = self.p[k as usize].next;
        }
        prev
    }

    /// Recompute the occupancy bitset from the cell heads.
    pub(crate) fn rebuild_occupancy(&mut self) {
        self.occ.iter_mut().for_each(|w| *w = 0);
        for (c, &h) in self.head.iter().enumerate() {
            if h != NONE {
                self.occ[c >> 6] |= 1 << (c & 63);
            }
        }
    }

    /// Occupancy of cells `x-1, x, x+1` (wrapped) of the x-row starting at cell index `row`,
    /// as bits 0, 1, 2. Inside the row the three bits are adjacent in the bitset and are read
    /// with one shift (two words when they straddle one).
    #[inline(always)]
    fn row3(&self, row: usize, x: u16) -> u32 {
        let x = x as usize;
        if x >= 1 && x + 1 < self.m {
            let p = row + x - 1;
            let (w, o) = (p >> 6, p & 63);
            let mut bits = self.occ[w] >> o;
            if o > 61 {
                bits |= self.occ[w + 1] << (64 - o);
            }
            (bits & 7) as u32
        } else {
            let (x0, x2) = if x == 0 { (self.m - 1, 1) } else { (x - 1, 0) };
            self.occupied(row + x0) | self.occupied(row + x) << 1 | self.occupied(row + x2) << 2
        }
    }

    /// Is cell `c` occupied (0 or 1)?
    #[inline(always)]
    fn occupied(&self, c: usize) -> u32 {
        ((self.occ[c >> 6] >> (c & 63)) & 1) as u32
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

    /// Next cell crossing of `i` (eq. 3.2); `i` must be at the current time.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn predict_crossing(&mut self, i: usize) {
        let p = &self.p[i];
        let c = self.slot[i].cc;
        let mut best = f64::INFINITY;
        let mut code = 0u16;
        // branch-free (the signs of the velocity components are random, so branches on them
        // mispredict half the time): the wall ahead, its time, `inf` when v_d = 0
        for d in 0..3 {
            let vd = p.v[d];
            let up = vd > 0.0;
            let dt = (self.bnd[c[d] as usize + up as usize] - p.r[d]) / vd;
            let dt = if vd != 0.0 { dt } else { f64::INFINITY };
            let take = dt < best;
            best = if take { dt } else { best };
            code = if take {
                (d as u16) << 1 | up as u16
            } else {
                code
            };
        }
        self.slot[i].cross_t = self.t + best.max(0.0);
        self.slot[i].cross_d = code;
    }

    /// Earliest contact of `i` with the particles of the list starting at `k` (eq. 2.2).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan_list(
        &self,
        i: usize,
        ri: &Vec3,
        vi: &Vec3,
        si: usize,
        mut k: u32,
        shift: &Vec3,
        best: &mut (f64, u32),
    ) {
        while k != NONE {
            let ku = k as usize;
            let pk = &self.p[ku];
            let sk = pk.species() as usize;
            let dr = pk.r + pk.v * (self.t - pk.t) + shift - ri;
            let dv = pk.v - vi;
            let b = dr.dot(&dv);
            let c = dr.norm_squared() - self.sig2[si][sk];
            let dv2 = dv.norm_squared();
            let disc = b * b - dv2 * c;
            // approaching (b < 0) and not missing (D >= 0), eq. 2.2
            if (ku != i) & self.active[si][sk] & (b < 0.0) & (disc >= 0.0) {
                let dt = if c <= 0.0 { 0.0 } else { c / (disc.sqrt() - b) };
                let te = self.t + dt;
                if te < best.0 {
                    *best = (te, k);
                }
            }
            k = pk.next;
        }
    }

    /// Wrapped cell coordinates and image shifts of `c - 1, c, c + 1`, with selects instead
    /// of branches: coordinate -1 wraps to M - 1 with shift -L, M wraps to 0 with shift +L.
    #[inline(always)]
    fn wrap3(&self, c: u16) -> ([usize; 3], [f64; 3]) {
        let (c, m) = (c as usize, self.m);
        let (first, last) = (c == 0, c + 1 == m);
        let lo = if first { m - 1 } else { c.wrapping_sub(1) };
        let hi = if last { 0 } else { c + 1 };
        let slo = if first { -self.l } else { 0.0 };
        let shi = if last { self.l } else { 0.0 };
        ([lo, c, hi], [slo, 0.0, shi])
    }

    /// Re-predict the earliest collision of `i` over its 27 neighbour cells. The occupancy
    /// bits of the 27 cells are gathered into one mask first and only occupied cells are
    /// visited, in the order dz, dy, dx (outer to inner) as a plain triple loop would.
    fn predict_full(&mut self, i: usize) {
        let (ri, vi, si) = (self.p[i].r, self.p[i].v, self.p[i].species() as usize);
        let c = self.slot[i].cc;
        let m = self.m;
        let [x, y, z] = [0, 1, 2].map(|d| {
            let (w, s) = self.wrap3(c[d]);
            [(w[0], s[0]), (w[1], s[1]), (w[2], s[2])]
        });
        let mut rows = [0usize; 9];
        let mut mask = 0u32;
        for kz in 0..3 {
            for ky in 0..3 {
                let row = m * (y[ky].0 + m * z[kz].0);
                rows[ky + 3 * kz] = row;
                mask |= self.row3(row, c[0]) << (3 * (ky + 3 * kz));
            }
        }
        // gather the heads first (independent loads) and prefetch their particles, so the
        // cache misses of the cells overlap instead of following one another
        let mut heads = [(NONE, 0u8); 27];
        let mut n = 0;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let h = self.head[rows[k / 3] + x[k % 3].0];
            prefetch(&self.p[h as usize]);
            heads[n] = (h, k as u8);
            n += 1;
        }
        let mut best = (f64::INFINITY, NONE);
        for &(h, k) in &heads[..n] {
            let k = k as usize;
            let (kx, ky, kz) = (k % 3, (k / 3) % 3, k / 9);
            let shift = Vec3::new(x[kx].1, y[ky].1, z[kz].1);
            self.scan_list(i, &ri, &vi, si, h, &shift, &mut best);
        }
        self.store_best(i, best);
    }

    #[inline(always)]
    fn store_best(&mut self, i: usize, best: (f64, u32)) {
        let tag = if best.1 == NONE {
            0
        } else {
            self.p[best.1 as usize].tag
        };
        let sl = &mut self.slot[i];
        sl.coll_t = best.0;
        sl.coll_j = best.1;
        sl.coll_tag = tag;
    }

    /// The slab of 9 cells that became neighbours when a particle entered cell `c` moving
    /// along `d` (`up`), with their occupancy (eq. 3.3).
    fn slab(&self, c: [u16; 3], d: usize, up: bool) -> Slab {
        match d {
            0 => self.slab_along::<0>(c, up),
            1 => self.slab_along::<1>(c, up),
            _ => self.slab_along::<2>(c, up),
        }
    }

    /// [`Engine::slab`] for a crossing along axis `D` (a constant, so that the axis
    /// bookkeeping folds away).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn slab_along<const D: usize>(&self, c: [u16; 3], up: bool) -> Slab {
        let d = D;
        let (a, b) = ((D + 1) % 3, (D + 2) % 3);
        let (cd, sdd) = self.wrap3(c[d]);
        let (xd, sd) = if up { (cd[2], sdd[2]) } else { (cd[0], sdd[0]) };
        let (ca, sa) = self.wrap3(c[a]);
        let (cb, sb) = self.wrap3(c[b]);
        let wa = [(ca[0], sa[0]), (ca[1], sa[1]), (ca[2], sa[2])];
        let wb = [(cb[0], sb[0]), (cb[1], sb[1]), (cb[2], sb[2])];
        // cell index strides of the three axes
        let stride = [1, self.m, self.m * self.m];
        let base = xd * stride[d];
        let mut cells = [0usize; 9];
        let mut mask = 0u32;
        for ka in 0..3 {
            for kb in 0..3 {
                let k = 3 * ka + kb; // da outer, db inner
                cells[k] = base + wa[ka].0 * stride[a] + wb[kb].0 * stride[b];
            }
        }
        // occupancy bits in scan order k = 3 ka + kb: along x (d = 0) one bit per cell; for
        // d = 1 the x axis is b (rows of three bits); for d = 2 it is a (bits spread by 3)
        match d {
            0 => {
                for (k, &cell) in cells.iter().enumerate() {
                    mask |= self.occupied(cell) << k;
                }
            }
            1 => {
                for ka in 0..3 {
                    let row = cells[3 * ka] - wb[0].0;
                    mask |= self.row3(row, c[0]) << (3 * ka);
                }
            }
            _ => {
                for kb in 0..3 {
                    let row = cells[kb] - wa[0].0;
                    let r = self.row3(row, c[0]);
                    mask |= ((r & 1) | ((r & 2) << 2) | ((r & 4) << 4)) << kb;
                }
            }
        }
        Slab {
            cells,
            mask,
            axes: [d, a, b],
            sd,
            sa: wa.map(|w| w.1),
            sb: wb.map(|w| w.1),
        }
    }

    /// Prefetch the heads of the occupied cells of a slab (ahead of [`Engine::predict_slab`]).
    #[inline(always)]
    fn prefetch_slab(&self, slab: &Slab) {
        let mut mask = slab.mask;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            prefetch(&self.head[slab.cells[k]]);
        }
    }

    /// After `i` entered a new cell, scan the 9 cells of `slab` (eq. 3.3; built by
    /// [`Engine::slab`] for the new cell before `i` moved between the lists, which does not
    /// change the slab's occupancy) and keep the earlier of them and the stored prediction.
    fn predict_slab(&mut self, i: usize, slab: &Slab) {
        let (ri, vi, si) = (self.p[i].r, self.p[i].v, self.p[i].species() as usize);
        let mut best = (self.slot[i].coll_t, self.slot[i].coll_j);
        let before_t = best.0;
        let before = best.1;
        let [d, a, b] = slab.axes;
        let mut mask = slab.mask;
        let mut heads = [(NONE, 0u8); 9];
        let mut n = 0;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let h = self.head[slab.cells[k]];
            prefetch(&self.p[h as usize]);
            heads[n] = (h, k as u8);
            n += 1;
        }
        for &(h, k) in &heads[..n] {
            let k = k as usize;
            let mut shift = Vec3::zeros();
            shift[d] = slab.sd;
            shift[a] = slab.sa[k / 3];
            shift[b] = slab.sb[k % 3];
            self.scan_list(i, &ri, &vi, si, h, &shift, &mut best);
        }
        if best.1 != before || best.0 != before_t {
            self.store_best(i, best);
        }
    }

    #[inline(always)]
    fn key(&self, i: usize) -> f64 {
        self.slot[i].coll_t.min(self.slot[i].cross_t)
    }

    /// Predict every particle's events from scratch and rebuild the calendar.
    pub fn predict_all(&mut self) {
        for i in 0..self.len() {
            self.drift(i);
        }
        for i in 0..self.len() {
            self.predict_full(i);
            self.predict_crossing(i);
            let k = self.key(i);
            self.cal.set_unsorted(i, k);
        }
        self.cal.rebuild();
    }

    /// Recompute every crossing and rebuild the calendar (after a Galilean shift, eq. 4.3).
    pub(crate) fn recross_all(&mut self) {
        for i in 0..self.len() {
            self.predict_crossing(i);
            let k = self.key(i);
            self.cal.set_unsorted(i, k);
        }
        self.cal.rebuild();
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

    #[inline(always)]
    fn step_impl<const TIMED: bool>(&mut self) -> bool {
        let mut clk: Option<Instant> = if TIMED { Some(Instant::now()) } else { None };
        let mut st = self.stage;
        let i = self.cal.min();
        let te = self.cal.min_key();
        if !te.is_finite() {
            return false;
        }
        // i's calendar path is rewritten at the end of the event: start fetching it now
        self.cal.prefetch_path(i);
        self.elapsed += te - self.t;
        self.t = te;
        if self.slot[i].cross_t <= self.slot[i].coll_t {
            self.counts.crossings += 1;
            self.drift(i);
            let code = self.slot[i].cross_d;
            let (d, up) = ((code >> 1) as usize, code & 1 == 1);
            let mut c = self.slot[i].cc;
            // the direction is random (a select, not a branch); wrapping is rare
            let x = c[d] as i32 + if up { 1 } else { -1 };
            if x == self.m as i32 {
                c[d] = 0;
                self.p[i].r[d] -= self.l;
            } else if x < 0 {
                c[d] = self.m as u16 - 1;
                self.p[i].r[d] += self.l;
            } else {
                c[d] = x as u16;
            }
            // start fetching the new cell's head and the slab's heads, then move lists
            prefetch(&self.head[self.cell_index(c)]);
            let slab = self.slab(c, d, up);
            self.prefetch_slab(&slab);
            self.unlink(i);
            self.slot[i].cc = c;
            self.link(i);
            self.predict_crossing(i);
            Self::lap::<TIMED>(&mut clk, &mut st.cells, self.timer_cost);
            self.predict_slab(i, &slab);
            Self::lap::<TIMED>(&mut clk, &mut st.predict, self.timer_cost);
            let k = self.key(i);
            self.cal.update(i, k);
            Self::lap::<TIMED>(&mut clk, &mut st.calendar, self.timer_cost);
        } else {
            let j = self.slot[i].coll_j as usize;
            self.cal.prefetch_path(j);
            prefetch(&self.omega[i]);
            prefetch(&self.omega[j]);
            prefetch(&self.slot[j]);
            if self.p[j].tag != self.slot[i].coll_tag {
                self.counts.stale += 1;
                self.drift(i);
                self.predict_full(i);
                Self::lap::<TIMED>(&mut clk, &mut st.predict, self.timer_cost);
                let k = self.key(i);
                self.cal.update(i, k);
                Self::lap::<TIMED>(&mut clk, &mut st.calendar, self.timer_cost);
            } else {
                self.collide(i, j);
                Self::lap::<TIMED>(&mut clk, &mut st.collide, self.timer_cost);
                self.predict_full(i);
                self.predict_full(j);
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
            st.timed += 1;
            self.stage = st;
        }
        true
    }

    /// Minimum-image separation from `i` to `j` at the current time.
    #[inline]
    pub fn separation(&self, i: usize, j: usize) -> Vec3 {
        let mut dr = self.position(j) - self.position(i);
        for d in 0..3 {
            dr[d] -= self.l * (dr[d] / self.l).round();
        }
        dr
    }

    /// Separation from `i` to `j` computed exactly as the cell scan of `i` computes it (same
    /// image shift from the cell coordinates, same operation order), so the approach test here
    /// and in the prediction agree bit for bit; both particles must be at the current time.
    #[inline]
    fn contact_separation(&self, i: usize, j: usize) -> Vec3 {
        let (ci, cj) = (self.slot[i].cc, self.slot[j].cc);
        let mut shift = Vec3::zeros();
        for d in 0..3 {
            let diff = cj[d] as i64 - ci[d] as i64;
            if diff > 1 {
                shift[d] = -self.l;
            } else if diff < -1 {
                shift[d] = self.l;
            }
        }
        self.p[j].r + shift - self.p[i].r
    }

    /// Apply the one collision rule to the touching pair (i, j) (eq. 2.3).
    fn collide(&mut self, i: usize, j: usize) {
        self.drift(i);
        self.drift(j);
        let dr = self.contact_separation(i, j);
        let (si, sj) = (self.p[i].species(), self.p[j].species());
        let (mut vi, mut vj) = (self.p[i].v, self.p[j].v);
        let (mut wi, mut wj) = (self.omega[i], self.omega[j]);
        if dr.dot(&(vj - vi)) >= 0.0 {
            // receding at contact (a grazing prediction whose sign flipped by round-off since it
            // was made): nothing happens; the caller re-predicts both with the same arithmetic
            self.counts.grazing += 1;
            return;
        }
        let sigma_hat = dr / dr.norm();
        self.rules[si as usize][sj as usize]
            .collide(&sigma_hat, &mut vi, &mut wi, &mut vj, &mut wj);
        self.p[i].v = vi;
        self.p[j].v = vj;
        self.omega[i] = wi;
        self.omega[j] = wj;
        self.p[i].bump();
        self.p[j].bump();
        self.counts.collisions[pair_index(si, sj)] += 1;
        // collapse guard (eq. 5.5): a particle taking part in many collisions in a row, each
        // within gap_eps of its previous one (same partner or alternating partners)
        for (a, b) in [(i, j), (j, i)] {
            if self.t - self.last_t[a] < self.gap_eps {
                self.streak[a] += 1;
                if self.streak[a] >= self.streak_limit && self.collapse.is_none() {
                    self.collapse = Some(format!(
                        "inelastic collapse: particle {a} (last partner {b}) had {} collisions in a row with time gaps below {:.1e} (collapse-gap {} mean free times)",
                        self.streak[a], self.gap_eps, self.gap_mft
                    ));
                }
            } else {
                self.streak[a] = 0;
            }
            self.last_partner[a] = b as u32;
            self.last_t[a] = self.t;
        }
    }

    /// Host-host collisions so far.
    pub fn n22(&self) -> u64 {
        self.counts.collisions[0]
    }

    /// Total collisions so far.
    pub fn collisions(&self) -> u64 {
        self.counts.collisions.iter().sum()
    }

    /// Total kinetic energy, translational + rotational.
    pub fn energy(&self) -> f64 {
        let mut e = 0.0;
        for (p, w) in self.p.iter().zip(&self.omega) {
            let s = p.species() as usize;
            e += 0.5 * (self.mass[s] * p.v.norm_squared() + self.inertia[s] * w.norm_squared());
        }
        e
    }

    /// Total linear momentum.
    pub fn momentum(&self) -> Vec3 {
        self.p
            .iter()
            .map(|p| p.v * self.mass[p.species() as usize])
            .sum()
    }

    /// The smallest `|r_ij| / sigma_ij` over all pairs at the current time, O(N^2) (tests).
    pub fn min_gap_ratio(&self) -> f64 {
        let mut best = f64::INFINITY;
        for i in 0..self.len() {
            for j in i + 1..self.len() {
                let (si, sj) = (self.p[i].species() as usize, self.p[j].species() as usize);
                if !self.active[si][sj] {
                    continue;
                }
                let r2 = self.separation(i, j).norm_squared();
                best = best.min((r2 / self.sig2[si][sj]).sqrt());
            }
        }
        best
    }

    /// Renumber the particles in cell order (concatenated cell lists), so that neighbours are
    /// close in memory (md.md §4). Pure relabelling: the trajectory is unchanged except for the
    /// calendar's tie-breaking between exactly equal event times.
    pub fn sort_by_cells(&mut self) {
        let n = self.len();
        let mut order = Vec::with_capacity(n);
        for c in 0..self.head.len() {
            let mut k = self.head[c];
            while k != NONE {
                order.push(k);
                k = self.p[k as usize].next;
            }
        }
        debug_assert_eq!(order.len(), n);
        let mut inv = vec![NONE; n];
        for (new, &old) in order.iter().enumerate() {
            inv[old as usize] = new as u32;
        }
        let map = |x: u32| if x == NONE { NONE } else { inv[x as usize] };
        if self.spare_p.capacity() < n {
            self.spare_p = Vec::with_capacity(n);
            pages::advise(&mut self.spare_p);
            self.spare_slot = Vec::with_capacity(n);
            pages::advise(&mut self.spare_slot);
        }
        let mut p = std::mem::take(&mut self.spare_p);
        p.clear();
        p.extend(order.iter().map(|&o| {
            let mut q = self.p[o as usize];
            q.next = map(q.next);
            q
        }));
        let mut slot = std::mem::take(&mut self.spare_slot);
        slot.clear();
        slot.extend(order.iter().map(|&o| {
            let mut q = self.slot[o as usize];
            q.coll_j = map(q.coll_j);
            q
        }));
        self.omega = order.iter().map(|&o| self.omega[o as usize]).collect();
        self.last_partner = order
            .iter()
            .map(|&o| map(self.last_partner[o as usize]))
            .collect();
        self.last_t = order.iter().map(|&o| self.last_t[o as usize]).collect();
        self.streak = order.iter().map(|&o| self.streak[o as usize]).collect();
        for h in self.head.iter_mut() {
            *h = map(*h);
        }
        self.spare_p = std::mem::replace(&mut self.p, p);
        self.spare_slot = std::mem::replace(&mut self.slot, slot);
        for i in 0..n {
            let k = self.key(i);
            self.cal.set_unsorted(i, k);
        }
        self.cal.rebuild();
    }

    /// Rescale velocities and spins by `s` and subtract the mass-weighted mean velocity `u`
    /// (applied before scaling), resetting the clock to 0 (eq. 4.3). Pair predictions depend on
    /// relative velocities only and are mapped `t -> (t - t0)/s`; crossings are recomputed.
    pub fn rescale(&mut self, s: f64, u: Vec3) {
        let t0 = self.t;
        let inv = 1.0 / s;
        for i in 0..self.len() {
            self.drift(i);
            let p = &mut self.p[i];
            p.t = 0.0;
            p.v = (p.v - u) * s;
            self.omega[i] *= s;
            self.slot[i].coll_t = (self.slot[i].coll_t - t0) * inv;
            self.last_t[i] = (self.last_t[i] - t0) * inv;
        }
        self.t = 0.0;
        self.recross_all();
    }
}
