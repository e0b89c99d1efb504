//! Speed classes of the hosts for the class majorant (derivations/dsmc.md §2.4, eqs. 2.10-2.14).
//!
//! Every host sits in one of [`CLASSES`] classes by speed: class `k` holds `c_k <= |v| < c_{k+1}`
//! (`c_0 = 0`, `c_K = inf`), with the speed bound `b_k = c_{k+1}` (top class: the running
//! maximum speed, eq. 2.3). The hosts are kept in one permutation array sorted by class, so a
//! host moves between neighbouring classes by one swap with the boundary element (eq. 2.14),
//! and a host of class `k` is drawn uniformly from a contiguous slice.

use crate::collision::Vec3;

/// Number of speed classes `K`.
pub const CLASSES: usize = 6;

/// Class thresholds `c_1 .. c_{K-1}` in units of the thermal speed `sqrt(T/m)`: the thresholds
/// minimising the candidates per collision (eq. 2.13) for a Maxwellian.
pub const THRESHOLDS: [f64; CLASSES - 1] = [1.05, 1.5, 1.93, 2.42, 3.13];

/// Relative safety margin on the bounds: `|g| <= b_i + b_j` also after rounding.
const MARGIN: f64 = 1.0 + 1e-12;

/// Class membership and bounds of the hosts (eqs. 2.10-2.14).
#[derive(Debug, Clone)]
pub struct SpeedClasses {
    /// Squared thresholds `c_1^2 .. c_{K-1}^2` (stored units).
    c2: [f64; CLASSES - 1],
    /// Speed bound `b_k` of each class (eq. 2.11), with a `1e-12` relative margin.
    bound: [f64; CLASSES],
    /// Class `k` occupies `perm[start[k] .. start[k + 1]]`.
    start: [u32; CLASSES + 1],
    /// Host indices sorted by class.
    perm: Vec<u32>,
    /// Position of each host in `perm`.
    pos: Vec<u32>,
    /// Class of each host.
    class: Vec<u8>,
    /// Cumulative class weights `sum_{l <= k} n_l b_l` (eq. 2.12).
    cum: [f64; CLASSES],
    /// Bound on `max |v|^2` (the top class bound, eq. 2.3).
    vmax2: f64,
}

impl SpeedClasses {
    /// Classes of the velocities `v` with thresholds scaled by the thermal speed `sqrt(<v^2>/3)`.
    pub fn new(v: &[Vec3]) -> Self {
        let n = v.len();
        // host indices and class offsets are stored as u32
        assert!(
            n <= u32::MAX as usize,
            "SpeedClasses::new needs at most u32::MAX hosts"
        );
        let mut s = SpeedClasses {
            c2: [0.0; CLASSES - 1],
            bound: [0.0; CLASSES],
            start: [0; CLASSES + 1],
            perm: vec![0; n],
            pos: vec![0; n],
            class: vec![0; n],
            cum: [0.0; CLASSES],
            vmax2: 0.0,
        };
        s.sort(v);
        s
    }

    /// Re-fit the thresholds to the current thermal speed and re-sort every host (a counting
    /// sort, O(N)); used at start and after each rescaling of the velocities.
    ///
    /// Panics unless `v` has as many hosts as the classes were built for (the unchecked reads
    /// of [`SpeedClasses::draw`] rely on the class offsets staying within `perm`).
    pub fn sort(&mut self, v: &[Vec3]) {
        let n = v.len();
        assert_eq!(
            n,
            self.perm.len(),
            "SpeedClasses::sort needs the hosts it was built for"
        );
        let mean2 = v.iter().map(|x| x.norm_squared()).sum::<f64>() / n.max(1) as f64;
        let thermal2 = if mean2 > 0.0 && mean2.is_finite() {
            mean2 / 3.0
        } else {
            1.0
        };
        for (c2, t) in self.c2.iter_mut().zip(THRESHOLDS) {
            *c2 = t * t * thermal2;
        }
        for k in 0..CLASSES - 1 {
            self.bound[k] = self.c2[k].sqrt() * MARGIN;
        }
        let mut count = [0u32; CLASSES];
        self.vmax2 = 0.0;
        for (i, x) in v.iter().enumerate() {
            let q = x.norm_squared();
            self.vmax2 = self.vmax2.max(q);
            let k = self.class_of(q);
            self.class[i] = k as u8;
            count[k] += 1;
        }
        self.start[0] = 0;
        for (k, c) in count.iter().enumerate() {
            self.start[k + 1] = self.start[k] + c;
        }
        let mut next = self.start;
        for i in 0..n {
            let k = self.class[i] as usize;
            let p = next[k] as usize;
            next[k] += 1;
            self.perm[p] = i as u32;
            self.pos[i] = p as u32;
        }
        self.set_top_bound();
    }

    /// The class of a host with `|v|^2 = q`: the number of thresholds `c_m^2 <= q` (eq. 2.10).
    #[inline(always)]
    pub fn class_of(&self, q: f64) -> usize {
        let mut k = 0;
        for c2 in &self.c2 {
            k += (q >= *c2) as usize;
        }
        k
    }

    /// Speed bound of host `i` (eq. 2.11).
    #[inline(always)]
    pub fn bound_of(&self, i: usize) -> f64 {
        // checked: i comes from the caller
        let k = self.class[i] as usize;
        // SAFETY: class values are < CLASSES by construction (`class` is private and only
        // written by `sort`/`relocate` with values from `class_of`, which are < CLASSES).
        unsafe { *self.bound.get_unchecked(k) }
    }

    /// Number of hosts classified.
    pub fn len(&self) -> usize {
        self.class.len()
    }

    /// True when no host is classified.
    pub fn is_empty(&self) -> bool {
        self.class.is_empty()
    }

    /// Speed bound of class `k`.
    #[inline(always)]
    pub fn bound(&self, k: usize) -> f64 {
        self.bound[k]
    }

    /// Class of host `i`.
    pub fn class(&self, i: usize) -> usize {
        self.class[i] as usize
    }

    /// Number of hosts in class `k`.
    pub fn count(&self, k: usize) -> usize {
        (self.start[k + 1] - self.start[k]) as usize
    }

    /// Hosts of class `k`.
    pub fn members(&self, k: usize) -> &[u32] {
        &self.perm[self.start[k] as usize..self.start[k + 1] as usize]
    }

    /// Total weight `W = sum_k n_k b_k` (eq. 2.12).
    #[inline(always)]
    pub fn weight(&self) -> f64 {
        self.cum[CLASSES - 1]
    }

    /// Replace the speed bound by the exact `max |v|^2 = q` (from a pass over the hosts).
    pub fn set_vmax2(&mut self, q: f64) {
        self.vmax2 = q;
        self.set_top_bound();
    }

    /// The current bound on `max |v|^2`.
    pub fn vmax2(&self) -> f64 {
        self.vmax2
    }

    /// Draw a host with probability `b_i / W` (eq. 2.12) from a uniform `x` in `[0, 1)` (class)
    /// and 32 random bits `r` (member, exact multiply-shift with rejection, eq. 4.2). `None`
    /// only when rounding lands on an empty class (probability ~1e-16; the caller then treats
    /// the candidate as rejected, which is exact: the rate is not exceeded).
    #[inline(always)]
    pub fn draw(&self, x: f64, r: u32, rng: &mut super::rng::FastRng) -> Option<(usize, usize)> {
        let t = x * self.weight();
        let mut k = 0;
        for c in &self.cum[..CLASSES - 1] {
            k += (t >= *c) as usize;
        }
        // SAFETY: k <= CLASSES - 1 (a count of CLASSES - 1 comparisons), and `start` has
        // CLASSES + 1 entries.
        let (a, b) = unsafe {
            (
                *self.start.get_unchecked(k),
                *self.start.get_unchecked(k + 1),
            )
        };
        let n = b - a;
        if n == 0 {
            return None;
        }
        let m = rng.below(r, n);
        // SAFETY: a + m < b <= start[CLASSES] = perm.len(): the offsets are private, monotone
        // and end at the host count (`sort` asserts it equals perm.len(); `relocate` moves
        // only inner offsets, by one swap each).
        Some((
            unsafe { *self.perm.get_unchecked((a + m) as usize) } as usize,
            k,
        ))
    }

    /// Record that host `i` now has `|v|^2 = q`: raise the speed bound if needed and move the
    /// host to its class by swaps across the class boundaries (eq. 2.14). Returns true when
    /// the weights changed: the caller must then call [`SpeedClasses::refresh`] before the
    /// next [`SpeedClasses::draw`].
    #[inline(always)]
    pub fn update(&mut self, i: usize, q: f64) -> bool {
        let mut changed = false;
        if q > self.vmax2 {
            self.vmax2 = q;
            self.bound[CLASSES - 1] = q.sqrt() * MARGIN;
            changed = true;
        }
        let new = self.class_of(q);
        let old = self.class[i] as usize; // checked: i comes from the caller
        if new != old {
            self.relocate(i, old, new);
            changed = true;
        }
        changed
    }

    /// Recompute the cumulative weights (eq. 2.12) after [`SpeedClasses::update`]s.
    #[inline(always)]
    pub fn refresh(&mut self) {
        let mut acc = 0.0;
        for k in 0..CLASSES {
            acc += (self.start[k + 1] - self.start[k]) as f64 * self.bound[k];
            self.cum[k] = acc;
        }
    }

    #[inline]
    fn relocate(&mut self, i: usize, old: usize, new: usize) {
        let mut p = self.pos[i] as usize;
        let mut a = old;
        while a < new {
            // swap with the last member of class a, then shrink class a by one
            let last = self.start[a + 1] as usize - 1;
            self.swap(p, last);
            self.start[a + 1] -= 1;
            p = last;
            a += 1;
        }
        while a > new {
            // swap with the first member of class a, then grow class a - 1 by one
            let first = self.start[a] as usize;
            self.swap(p, first);
            self.start[a] += 1;
            p = first;
            a -= 1;
        }
        self.class[i] = new as u8;
    }

    #[inline(always)]
    fn swap(&mut self, p: usize, q: usize) {
        let (x, y) = (self.perm[p], self.perm[q]);
        self.perm[p] = y;
        self.perm[q] = x;
        self.pos[y as usize] = p as u32;
        self.pos[x as usize] = q as u32;
    }

    /// Top class bound from `vmax2`, then the cumulative weights (eq. 2.12).
    fn set_top_bound(&mut self) {
        self.bound[CLASSES - 1] = self.vmax2.sqrt() * MARGIN;
        self.refresh();
    }

    /// Check every invariant against the velocities `v` (tests): `perm`/`pos` are inverse
    /// permutations, each host lies in the slice of its class, its speed is in the class range
    /// and below the class bound, and the weights match the counts.
    pub fn check(&self, v: &[Vec3]) -> Result<(), String> {
        let n = v.len();
        if self.perm.len() != n || self.start[CLASSES] as usize != n {
            return Err("sizes".into());
        }
        for (p, &i) in self.perm.iter().enumerate() {
            if self.pos[i as usize] as usize != p {
                return Err(format!("pos[{i}] != {p}"));
            }
        }
        for (i, x) in v.iter().enumerate() {
            let k = self.class[i] as usize;
            let p = self.pos[i];
            if p < self.start[k] || p >= self.start[k + 1] {
                return Err(format!("host {i} outside the slice of class {k}"));
            }
            let q = x.norm_squared();
            if self.class_of(q) != k {
                return Err(format!("host {i} with |v|^2 = {q} in class {k}"));
            }
            if q.sqrt() > self.bound[k] || q > self.vmax2 {
                return Err(format!("host {i}: |v| = {} above its bound", q.sqrt()));
            }
        }
        let mut acc = 0.0;
        for k in 0..CLASSES {
            acc += self.count(k) as f64 * self.bound[k];
            if (self.cum[k] - acc).abs() > 1e-12 * acc {
                return Err(format!("weight of class {k}"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::gas::Gas;
    use super::super::kernel::{ClassKernel, Tally};
    use super::super::rng::FastRng;
    use super::super::settings::InitialState;
    use super::*;
    use crate::model::ImpurityProblem;

    #[test]
    fn class_lists_stay_consistent_through_collisions_and_rescalings() {
        // Strongly inelastic rough hosts: speeds change a lot per collision and the gas cools,
        // so hosts move across every class boundary, the top bound is raised, and the
        // rescaling re-sorts. After every step each host must be in exactly its class.
        let p = ImpurityProblem::new(0.6, 0.3, 0.6, 0.3, 0.4, 0.4, 1.0, 1.0).unwrap();
        let mut rng = FastRng::new(5);
        let init = InitialState::default();
        let mut gas = Gas::new(
            p.dimension,
            &p.host,
            &p.impurity,
            300,
            0,
            &init,
            true,
            &mut rng,
        );
        let mut cl = SpeedClasses::new(&gas.host.v);
        cl.check(&gas.host.v).unwrap();
        let start: Vec<usize> = (0..300).map(|i| cl.class(i)).collect();
        let k = ClassKernel::new(&p, 300);
        let (mut tally, mut budget) = (Tally::default(), 0.0);
        let mut moved = 0;
        for step in 0..400 {
            let dt = 20.0 / k.rate(&cl);
            k.advance(
                &mut gas.host,
                &mut cl,
                &mut rng,
                &mut budget,
                dt,
                &mut tally,
            );
            cl.check(&gas.host.v).unwrap();
            assert!(gas.host.vmax2 >= cl.vmax2());
            moved += (0..300).filter(|&i| cl.class(i) != start[i]).count();
            if step % 40 == 39 {
                gas.rescale(p.host.mass, None, true);
                cl.sort(&gas.host.v);
                cl.check(&gas.host.v).unwrap();
                gas.host.refresh_bound();
                cl.set_vmax2(gas.host.vmax2);
                cl.check(&gas.host.v).unwrap();
            }
        }
        assert!(tally.accepted > 3000, "{tally:?}");
        assert!(moved > 10_000, "hosts hardly changed class: {moved}");
        // every class was populated at some point with Maxwellian-like speeds
        assert!(
            (0..CLASSES).all(|k| cl.count(k) > 0),
            "{:?}",
            (0..CLASSES).map(|k| cl.count(k)).collect::<Vec<_>>()
        );
        let total: usize = (0..CLASSES).map(|k| cl.members(k).len()).sum();
        assert_eq!(total, 300);
    }

    #[test]
    fn hosts_are_drawn_with_probability_proportional_to_their_bound() {
        // eq. 2.12: P(i) = b_i / W. Twelve hosts spread over all classes.
        let v: Vec<Vec3> = (0..12)
            .map(|i| Vec3::new(0.0, 0.2 * 1.35f64.powi(i), 0.0))
            .collect();
        let cl = SpeedClasses::new(&v);
        cl.check(&v).unwrap();
        assert!((0..CLASSES).all(|k| cl.count(k) > 0));
        let mut rng = FastRng::new(3);
        let draws = 1_200_000;
        let mut c = [0usize; 12];
        for _ in 0..draws {
            let x = rng.uniform01();
            let r = rng.next_u64() as u32;
            let (i, k) = cl.draw(x, r, &mut rng).unwrap();
            assert_eq!(k, cl.class(i));
            c[i] += 1;
        }
        for (i, &ci) in c.iter().enumerate() {
            let pr = cl.bound_of(i) / cl.weight();
            let sd = (draws as f64 * pr * (1.0 - pr)).sqrt();
            assert!(
                (ci as f64 - draws as f64 * pr).abs() < 5.0 * sd,
                "host {i}: {ci} draws, expected {}",
                draws as f64 * pr
            );
        }
    }
}
