//! Event calendar: a complete 4-ary tournament tree over one "next event time" per particle
//! (derivations/md.md §4). Each internal node stores the winning (time, particle) pair itself,
//! so an update walks one cache line per level without indirection. `min()` is O(1),
//! `update(i)` O(log N); the tree is a pure function of the keys (ties go to the lower index),
//! so a rebuilt tree equals an updated one — needed for bit-identical resume.

/// A (time, particle) entry.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    key: f64,
    idx: u32,
}

const EMPTY: Entry = Entry {
    key: f64::INFINITY,
    idx: u32::MAX,
};

/// Four sibling entries in one 64-byte cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Group([Entry; 4]);

#[inline(always)]
fn win4(g: &Group) -> Entry {
    // entries are in index order: strict `<` sends ties to the lower index
    let a = if g.0[1].key < g.0[0].key {
        g.0[1]
    } else {
        g.0[0]
    };
    let b = if g.0[3].key < g.0[2].key {
        g.0[3]
    } else {
        g.0[2]
    };
    if b.key < a.key {
        b
    } else {
        a
    }
}

/// 4-ary tournament tree of `n` keys: level 0 holds the keys, level h+1 the winners of groups
/// of four at level h; each group of siblings is one cache line, so an update touches
/// log4(N) lines instead of log2(N). All levels live in one array (`start[h]` is the first
/// group of level h), so an update walks it without a second indirection or bounds checks
/// (md.md eq. 4.8).
#[derive(Debug, Clone)]
pub struct Calendar {
    groups: Vec<Group>,
    /// First group of each level; `start[levels]` is the end of the array.
    start: Vec<usize>,
    /// Number of levels (level 0: the keys; the last: the root alone).
    levels: usize,
    /// Keys at level 0 (a power of four, at least 4).
    width: usize,
}

impl Calendar {
    /// A calendar of `n` keys, all `+inf`.
    pub fn new(n: usize) -> Self {
        let mut width = 4usize;
        while width < n {
            width *= 4;
        }
        let mut start = vec![0];
        let mut w = width;
        loop {
            let end = start[start.len() - 1] + w.div_ceil(4);
            start.push(end);
            if w == 1 {
                break;
            }
            w /= 4;
        }
        let levels = start.len() - 1;
        let mut groups = super::pages::huge_vec(start[levels], Group([EMPTY; 4]));
        for i in 0..width {
            groups[i / 4].0[i % 4].idx = i as u32;
        }
        let mut c = Calendar {
            groups,
            start,
            levels,
            width,
        };
        c.rebuild();
        c
    }

    /// Key of particle `i`.
    #[inline(always)]
    pub fn key(&self, i: usize) -> f64 {
        self.groups[i >> 2].0[i & 3].key
    }

    /// Set the key of `i` without fixing the tree (call [`Calendar::rebuild`] afterwards).
    #[inline(always)]
    pub fn set_unsorted(&mut self, i: usize, key: f64) {
        self.groups[i >> 2].0[i & 3].key = key;
    }

    /// Rebuild all internal levels, O(N).
    pub fn rebuild(&mut self) {
        for h in 1..self.levels {
            let (lo, hi) = self.groups.split_at_mut(self.start[h]);
            let below = &lo[self.start[h - 1]..];
            for (q, g) in below.iter().enumerate() {
                hi[q >> 2].0[q & 3] = win4(g);
            }
        }
    }

    /// Set the key of `i` and fix its path to the root, O(log4 N); stops early once a node is
    /// unchanged (then every node above is unchanged too).
    #[inline]
    pub fn update(&mut self, i: usize, key: f64) {
        assert!(i < self.width, "calendar index {i} out of range");
        let g = self.groups.as_mut_ptr();
        // SAFETY: i < width (asserted), so at level h the entry q = i >> 2h is below
        // width >> 2h, the level's entry count (rounded up to whole groups, at least one), and
        // its group start[h] + (q >> 2) lies inside `groups`; `start` has `levels + 1` items
        unsafe {
            (*g.add(i >> 2)).0[i & 3].key = key;
            let mut q = i;
            for h in 1..self.levels {
                let below = *self.start.get_unchecked(h - 1);
                let w = win4(&*g.add(below + (q >> 2)));
                q >>= 2;
                let here = *self.start.get_unchecked(h);
                let slot = &mut (*g.add(here + (q >> 2))).0[q & 3];
                if *slot == w && w.idx != i as u32 {
                    return;
                }
                *slot = w;
            }
        }
    }

    /// Prefetch the groups on the path of `i` below the top levels (which stay cached), ahead
    /// of an [`Calendar::update`] of `i`.
    #[inline(always)]
    pub fn prefetch_path(&self, i: usize) {
        let top = self.levels.saturating_sub(3);
        for h in 0..top {
            crate::util::prefetch::prefetch_index(&self.groups, self.start[h] + (i >> (2 * h + 2)));
        }
    }

    #[inline(always)]
    fn root(&self) -> Entry {
        self.groups[self.groups.len() - 1].0[0]
    }

    /// Index with the smallest key.
    #[inline(always)]
    pub fn min(&self) -> usize {
        self.root().idx as usize
    }

    /// The smallest key.
    #[inline(always)]
    pub fn min_key(&self) -> f64 {
        self.root().key
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn tracks_the_minimum_under_random_updates_and_equals_a_rebuild() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
        for n in [1usize, 2, 3, 7, 100, 1000] {
            let mut c = Calendar::new(n);
            let mut keys = vec![f64::INFINITY; n];
            for step in 0..5000 {
                // mostly pop-and-push-later, like the event loop, plus random updates
                let i = if step % 2 == 0 {
                    c.min()
                } else {
                    rng.random_range(0..n)
                };
                let k = if rng.random::<f64>() < 0.1 {
                    0.5
                } else {
                    rng.random::<f64>()
                };
                keys[i] = k;
                c.update(i, k);
                let m = c.min();
                let best = keys.iter().cloned().fold(f64::INFINITY, f64::min);
                assert_eq!(keys[m], best);
                assert_eq!(c.min_key(), best);
                // ties go to the lowest index
                assert_eq!(m, keys.iter().position(|&x| x == best).unwrap());
            }
            let mut d = c.clone();
            d.rebuild();
            assert_eq!(d.groups, c.groups);
        }
    }

    /// The event loop takes the popped particle out first (key +inf, md.md eq. 8.3a) and gives
    /// it its new key at the end of the event, with other updates in between: the tree must
    /// end exactly as with the one direct update, and the root in between must be the
    /// runner-up (the smallest of the other keys, ties to the lower index).
    #[test]
    fn taking_the_minimum_out_and_back_equals_a_direct_update() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
        for n in [2usize, 5, 64, 1000] {
            let mut direct = Calendar::new(n);
            let mut keys = vec![f64::INFINITY; n];
            for (i, k) in keys.iter_mut().enumerate() {
                // a few exact ties, to exercise the index order
                *k = (rng.random::<f64>() * 50.0).floor();
                direct.update(i, *k);
            }
            let mut staged = direct.clone();
            for _ in 0..3000 {
                let i = direct.min();
                staged.update(i, f64::INFINITY);
                let others = (0..n).filter(|&k| k != i);
                let best = others
                    .clone()
                    .map(|k| keys[k])
                    .fold(f64::INFINITY, f64::min);
                if best.is_finite() {
                    assert_eq!(staged.min_key(), best);
                    assert_eq!(
                        staged.min(),
                        others.clone().find(|&k| keys[k] == best).unwrap()
                    );
                }
                // the event: a new key for i and, half the time, for a partner
                let partner = rng.random_range(0..n);
                let (ki, kp) = (
                    keys[i] + (rng.random::<f64>() * 20.0).floor(),
                    keys[partner] + (rng.random::<f64>() * 20.0).floor(),
                );
                let with_partner = partner != i && rng.random::<bool>();
                for c in [&mut direct, &mut staged] {
                    c.update(i, ki);
                    if with_partner {
                        c.update(partner, kp);
                    }
                }
                keys[i] = ki;
                if with_partner {
                    keys[partner] = kp;
                }
                assert_eq!(staged.groups, direct.groups);
            }
        }
    }
}
