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
/// log4(N) lines instead of log2(N).
#[derive(Debug, Clone)]
pub struct Calendar {
    levels: Vec<Vec<Group>>,
}

impl Calendar {
    /// A calendar of `n` keys, all `+inf`.
    pub fn new(n: usize) -> Self {
        let mut width = 4usize;
        while width < n {
            width *= 4;
        }
        let mut levels = Vec::new();
        let mut w = width;
        loop {
            levels.push(super::pages::huge_vec(w.div_ceil(4), Group([EMPTY; 4])));
            if w == 1 {
                break;
            }
            w /= 4;
        }
        for i in 0..width {
            levels[0][i / 4].0[i % 4].idx = i as u32;
        }
        let mut c = Calendar { levels };
        c.rebuild();
        c
    }

    /// Key of particle `i`.
    #[inline(always)]
    pub fn key(&self, i: usize) -> f64 {
        self.levels[0][i >> 2].0[i & 3].key
    }

    /// Set the key of `i` without fixing the tree (call [`Calendar::rebuild`] afterwards).
    #[inline(always)]
    pub fn set_unsorted(&mut self, i: usize, key: f64) {
        self.levels[0][i >> 2].0[i & 3].key = key;
    }

    /// Rebuild all internal levels, O(N).
    pub fn rebuild(&mut self) {
        for h in 1..self.levels.len() {
            let (lo, hi) = self.levels.split_at_mut(h);
            let below = &lo[h - 1];
            let this = &mut hi[0];
            for (q, g) in below.iter().enumerate() {
                this[q >> 2].0[q & 3] = win4(g);
            }
        }
    }

    /// Set the key of `i` and fix its path to the root, O(log4 N); stops early once a node is
    /// unchanged (then every node above is unchanged too).
    #[inline]
    pub fn update(&mut self, i: usize, key: f64) {
        self.levels[0][i >> 2].0[i & 3].key = key;
        let mut q = i;
        for h in 1..self.levels.len() {
            let w = win4(&self.levels[h - 1][q >> 2]);
            q >>= 2;
            let slot = &mut self.levels[h][q >> 2].0[q & 3];
            if *slot == w && w.idx != i as u32 {
                return;
            }
            *slot = w;
        }
    }

    /// Prefetch the groups on the path of `i` below the top levels (which stay cached), ahead
    /// of an [`Calendar::update`] of `i`.
    #[inline(always)]
    pub fn prefetch_path(&self, i: usize) {
        let top = self.levels.len().saturating_sub(3);
        for h in 0..top {
            crate::util::prefetch::prefetch(&self.levels[h][i >> (2 * h + 2)]);
        }
    }

    #[inline(always)]
    fn root(&self) -> Entry {
        self.levels[self.levels.len() - 1][0].0[0]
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
            assert_eq!(d.levels, c.levels);
        }
    }
}
