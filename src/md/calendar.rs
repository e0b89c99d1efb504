//! Event calendar: a complete binary tournament tree over one "next event time" per particle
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

#[inline(always)]
fn win(a: Entry, b: Entry) -> Entry {
    // `a` always covers lower indices than `b`: ties go to `a`
    if b.key < a.key {
        b
    } else {
        a
    }
}

/// Tournament tree of `n` keys.
#[derive(Debug, Clone)]
pub struct Calendar {
    size: usize,
    /// `node[k]`, `1 <= k < 2 size`; leaves at `size + i`.
    node: Vec<Entry>,
}

impl Calendar {
    /// A calendar of `n` keys, all `+inf`.
    pub fn new(n: usize) -> Self {
        let size = n.max(2).next_power_of_two();
        let mut node = vec![
            Entry {
                key: f64::INFINITY,
                idx: 0
            };
            2 * size
        ];
        for i in 0..size {
            node[size + i].idx = i as u32;
        }
        let mut c = Calendar { size, node };
        c.rebuild();
        c
    }

    /// Key of particle `i`.
    #[inline(always)]
    pub fn key(&self, i: usize) -> f64 {
        self.node[self.size + i].key
    }

    /// Set the key of `i` without fixing the tree (call [`Calendar::rebuild`] afterwards).
    #[inline(always)]
    pub fn set_unsorted(&mut self, i: usize, key: f64) {
        self.node[self.size + i].key = key;
    }

    /// Rebuild all internal nodes, O(N).
    pub fn rebuild(&mut self) {
        for k in (1..self.size).rev() {
            self.node[k] = win(self.node[2 * k], self.node[2 * k + 1]);
        }
    }

    /// Set the key of `i` and fix its path to the root, O(log N); stops early once a node is
    /// unchanged (then every node above is unchanged too).
    #[inline]
    pub fn update(&mut self, i: usize, key: f64) {
        let mut c = self.size + i;
        self.node[c].key = key;
        let mut cur = self.node[c];
        while c > 1 {
            let sib = self.node[c ^ 1];
            let w = if c & 1 == 0 {
                win(cur, sib)
            } else {
                win(sib, cur)
            };
            c >>= 1;
            let old = self.node[c];
            if old == w && old.idx != i as u32 {
                return;
            }
            self.node[c] = w;
            cur = w;
        }
    }

    /// Index with the smallest key.
    #[inline(always)]
    pub fn min(&self) -> usize {
        self.node[1].idx as usize
    }

    /// The smallest key.
    #[inline(always)]
    pub fn min_key(&self) -> f64 {
        self.node[1].key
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
            assert_eq!(d.node, c.node);
        }
    }
}
