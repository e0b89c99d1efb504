//! Event calendar: a bucketed calendar queue over one "next event time" per particle
//! (derivations/md.md §4, eqs. 4.5-4.7). Keys fall into buckets of width `Δ` by
//! `b = floor((key - origin)/Δ)` (monotone in the key); a window of `B` consecutive buckets
//! holds intrusive doubly linked lists, later keys wait in one overflow list and `+inf` keys
//! in none. `update(i)` is O(1); the smallest (key, index) pair is kept at hand and, when it
//! moves, is found again by skipping empty buckets with an occupancy bitset and scanning one
//! short list. The minimum is exact (ties go to the lower index) and a pure function of the
//! keys, so a rebuilt calendar pops the same events as an updated one (bit-identical resume)
//! and the event order equals that of the tournament tree it replaced.

use super::pages::huge_vec;
use crate::util::prefetch::prefetch_index;

/// Marks "no particle" / the end of a list.
const NIL: u32 = u32::MAX;
/// `bucket` of a particle with key `+inf` (in no list).
const PARKED: u32 = u32::MAX;

/// Key of one particle and its links (16 bytes: four per cache line).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
struct Node {
    key: f64,
    next: u32,
    prev: u32,
}

/// Pending events in the window per bucket near the front (eq. 4.6).
const PER_BUCKET: f64 = 1.0;
/// Window buckets per key (a power of two times N, eq. 4.6): the window spans about
/// `WINDOW_PER_KEY * PER_BUCKET` mean key offsets, so that few keys wait in the overflow.
const WINDOW_PER_KEY: usize = 8;

/// Bucketed calendar queue of `n` keys (eqs. 4.5-4.7).
#[derive(Debug, Clone)]
pub struct Calendar {
    node: Vec<Node>,
    /// List of each particle: a window bucket `< B`, `B` for the overflow, or [`PARKED`].
    bucket: Vec<u32>,
    /// List heads: `B` window buckets, then the overflow.
    head: Vec<u32>,
    /// Occupancy bits of the window buckets.
    occ: Vec<u64>,
    /// `log2 B`.
    shift: u32,
    /// Bucket width `Δ` as `1/Δ`, and the time of bucket 0.
    inv_width: f64,
    origin: f64,
    /// First bucket number of the window (a multiple of `B`).
    base: u64,
    /// No window bucket below this number is occupied (`base <= cur < base + B`).
    cur: u64,
    /// The smallest (key, index).
    top: (f64, u32),
}

impl Calendar {
    /// A calendar of `n` keys, all `+inf`.
    pub fn new(n: usize) -> Self {
        let b = (WINDOW_PER_KEY * n.max(1)).next_power_of_two();
        let mut c = Calendar {
            node: huge_vec(
                n,
                Node {
                    key: f64::INFINITY,
                    next: NIL,
                    prev: NIL,
                },
            ),
            bucket: huge_vec(n, PARKED),
            head: huge_vec(b + 1, NIL),
            occ: vec![0; b.div_ceil(64)],
            shift: b.trailing_zeros(),
            inv_width: 1.0,
            origin: 0.0,
            base: 0,
            cur: 0,
            top: (f64::INFINITY, 0),
        };
        c.rebuild();
        c
    }

    #[inline(always)]
    fn window(&self) -> u64 {
        1u64 << self.shift
    }

    /// Key of particle `i`.
    #[inline(always)]
    pub fn key(&self, i: usize) -> f64 {
        self.node[i].key
    }

    /// Set the key of `i` without fixing the lists (call [`Calendar::rebuild`] afterwards).
    #[inline(always)]
    pub fn set_unsorted(&mut self, i: usize, key: f64) {
        self.node[i].key = key;
    }

    /// Choose the bucket width from the keys (eq. 4.6), place every key, find the minimum;
    /// O(N + B).
    pub fn rebuild(&mut self) {
        let n = self.node.len();
        let (mut lo, mut sum, mut finite) = (f64::INFINITY, 0.0, 0usize);
        for nd in &self.node {
            if nd.key.is_finite() {
                lo = lo.min(nd.key);
                finite += 1;
            }
        }
        for nd in &self.node {
            if nd.key.is_finite() {
                sum += nd.key - lo;
            }
        }
        // mean offset of the keys from the earliest / keys = spacing of the keys at the front
        // for an exponential-like spread (eq. 4.6)
        let width = PER_BUCKET * sum / (finite.max(1) as f64 * finite.max(1) as f64);
        self.inv_width = if width > 0.0 && width.is_finite() {
            1.0 / width
        } else {
            1.0
        };
        self.origin = if lo.is_finite() { lo } else { 0.0 };
        self.base = 0;
        self.cur = 0;
        self.head.iter_mut().for_each(|h| *h = NIL);
        self.occ.iter_mut().for_each(|w| *w = 0);
        // insert in decreasing index so that each list runs in increasing index (the order
        // does not matter for the result, only for the scans' memory access)
        for i in (0..n).rev() {
            self.bucket[i] = PARKED;
            let k = self.node[i].key;
            self.insert(i, k);
        }
        self.find_top();
    }

    /// Bucket number of `key` (eq. 4.5), clamped to `cur`; `key` finite.
    #[inline(always)]
    fn bucket_number(&self, key: f64) -> u64 {
        let x = (key - self.origin) * self.inv_width;
        // `x as i64` saturates (x >= 2^63) and maps NaN to 0; the clamp sends negative ones to
        // `cur`: the map stays monotone
        (x as i64).max(self.cur as i64) as u64
    }

    /// Link `i` (in no list) into the list of `key`.
    #[inline(always)]
    fn insert(&mut self, i: usize, key: f64) {
        self.node[i].key = key;
        if key == f64::INFINITY {
            return;
        }
        let b = self.bucket_number(key);
        let w = self.window();
        let slot = if b < self.base.saturating_add(w) {
            let s = (b - self.base) as usize;
            self.occ[s >> 6] |= 1 << (s & 63);
            s
        } else {
            w as usize
        };
        let h = self.head[slot];
        self.node[i].next = h;
        self.node[i].prev = NIL;
        if h != NIL {
            self.node[h as usize].prev = i as u32;
        }
        self.head[slot] = i as u32;
        self.bucket[i] = slot as u32;
    }

    /// Unlink `i` from its list.
    #[inline(always)]
    fn remove(&mut self, i: usize) {
        let slot = self.bucket[i];
        if slot == PARKED {
            return;
        }
        let Node { next, prev, .. } = self.node[i];
        if next != NIL {
            self.node[next as usize].prev = prev;
        }
        if prev != NIL {
            self.node[prev as usize].next = next;
        } else {
            let s = slot as usize;
            self.head[s] = next;
            if next == NIL && s < self.head.len() - 1 {
                self.occ[s >> 6] &= !(1 << (s & 63));
            }
        }
        self.bucket[i] = PARKED;
    }

    /// Set the key of `i`, O(1) (eq. 4.7).
    #[inline]
    pub fn update(&mut self, i: usize, key: f64) {
        self.remove(i);
        self.insert(i, key);
        let (tk, ti) = self.top;
        if key < tk || (key == tk && (i as u32) < ti) {
            self.top = (key, i as u32);
        } else if i as u32 == ti {
            self.find_top();
        }
    }

    /// Find the smallest (key, index): the first occupied window bucket at or after `cur`,
    /// else the overflow moved into the next window (eq. 4.7).
    fn find_top(&mut self) {
        loop {
            let w = self.window() as usize;
            let mut s = (self.cur - self.base) as usize;
            while s < w {
                let word = self.occ[s >> 6] >> (s & 63);
                if word != 0 {
                    s += word.trailing_zeros() as usize;
                    self.cur = self.base + s as u64;
                    self.top = self.list_min(self.head[s]);
                    return;
                }
                s = (s | 63) + 1;
            }
            // the window is empty: move the overflow's earliest window in
            if !self.next_window() {
                // every key is +inf: the lowest index, as the tree had it
                self.top = (f64::INFINITY, 0);
                return;
            }
        }
    }

    /// Move the overflow's earliest window in (eq. 4.7); false when the overflow is empty.
    #[cold]
    #[inline(never)]
    fn next_window(&mut self) -> bool {
        let w = self.window() as usize;
        let mut k = self.head[w];
        if k == NIL {
            self.cur = self.base + self.window() - 1;
            return false;
        }
        let mut first = u64::MAX;
        while k != NIL {
            first = first.min(self.bucket_number(self.node[k as usize].key));
            k = self.node[k as usize].next;
        }
        self.base = first >> self.shift << self.shift;
        self.cur = first;
        let mut k = std::mem::replace(&mut self.head[w], NIL);
        while k != NIL {
            let nx = self.node[k as usize].next;
            self.bucket[k as usize] = PARKED;
            let key = self.node[k as usize].key;
            self.insert(k as usize, key);
            k = nx;
        }
        true
    }

    /// Smallest (key, index) of the list starting at `k` (not empty).
    #[inline(always)]
    fn list_min(&self, mut k: u32) -> (f64, u32) {
        let mut best = (f64::INFINITY, NIL);
        while k != NIL {
            let nd = &self.node[k as usize];
            if nd.key < best.0 || (nd.key == best.0 && k < best.1) {
                best = (nd.key, k);
            }
            k = nd.next;
        }
        best
    }

    /// Prefetch the node of `i` ahead of an [`Calendar::update`] of `i`.
    #[inline(always)]
    pub fn prefetch_path(&self, i: usize) {
        prefetch_index(&self.node, i);
    }

    /// Index with the smallest key.
    #[inline(always)]
    pub fn min(&self) -> usize {
        self.top.1 as usize
    }

    /// The smallest key.
    #[inline(always)]
    pub fn min_key(&self) -> f64 {
        self.top.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The lexicographically smallest (key, index), by brute force.
    fn brute(keys: &[f64]) -> (f64, usize) {
        let best = keys.iter().cloned().fold(f64::INFINITY, f64::min);
        let i = keys.iter().position(|&x| x == best).unwrap_or(0);
        (best, i)
    }

    #[test]
    fn tracks_the_minimum_under_random_updates_and_equals_a_rebuild() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
        for n in [1usize, 2, 3, 7, 100, 1000] {
            let mut c = Calendar::new(n);
            let mut keys = vec![f64::INFINITY; n];
            let mut now = 0.0;
            for step in 0..20000 {
                // mostly pop-and-push-later, like the event loop (keys never before the
                // current minimum), plus random updates; some ties, some +inf, some far
                // beyond the window (overflow), and now and then a rebuild
                let i = if step % 2 == 0 {
                    c.min()
                } else {
                    rng.random_range(0..n)
                };
                let u = rng.random::<f64>();
                let k = if u < 0.1 {
                    now + 0.5
                } else if u < 0.13 {
                    f64::INFINITY
                } else if u < 0.16 {
                    now + 1e3 * rng.random::<f64>()
                } else {
                    now + rng.random::<f64>()
                };
                keys[i] = k;
                c.update(i, k);
                let (best, bi) = brute(&keys);
                assert_eq!(c.min_key(), best, "n {n} step {step}");
                if best.is_finite() {
                    // ties go to the lowest index
                    assert_eq!(c.min(), bi, "n {n} step {step}");
                    now = best;
                }
                if step % 997 == 0 {
                    let mut d = c.clone();
                    d.rebuild();
                    assert_eq!((d.min(), d.min_key()), (c.min(), c.min_key()));
                }
            }
        }
    }

    #[test]
    fn a_key_before_the_current_bucket_is_still_the_minimum() {
        // keys are never earlier than the current minimum in the engine, but the order must
        // not depend on that: such a key is clamped into the current bucket
        let mut c = Calendar::new(4);
        for (i, k) in [10.0, 11.0, 12.0, 13.0].into_iter().enumerate() {
            c.set_unsorted(i, k);
        }
        c.rebuild();
        c.update(0, 12.5);
        assert_eq!((c.min(), c.min_key()), (1, 11.0));
        c.update(3, 1.0);
        assert_eq!((c.min(), c.min_key()), (3, 1.0));
        c.update(3, f64::INFINITY);
        c.update(1, f64::INFINITY);
        assert_eq!((c.min(), c.min_key()), (2, 12.0));
        for i in 0..4 {
            c.update(i, f64::INFINITY);
        }
        assert_eq!(c.min_key(), f64::INFINITY);
    }
}
