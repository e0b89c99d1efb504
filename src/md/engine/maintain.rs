//! Whole-system quantities and the between-sample maintenance: energy, momentum, relabelling
//! in cell order, rescaling (derivations/md.md §4, eq. 4.3).

use super::{pages, Engine, NONE};
use crate::collision::Vec3;

impl Engine {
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

    /// Does particle `i` belong to the simulated fluid? Every particle in mixture mode, hosts
    /// only in tracer mode (md.md §9: the tracers do not act on it).
    #[inline]
    pub fn in_fluid(&self, i: usize) -> bool {
        !self.tracer || self.p[i].species() == super::HOST
    }

    /// Kinetic energy of the fluid (all particles, or the hosts in tracer mode): what the
    /// rescaling restores (eq. 4.2). Equals [`Engine::energy`] in mixture mode.
    pub fn fluid_energy(&self) -> f64 {
        if !self.tracer {
            return self.energy();
        }
        let mut e = 0.0;
        for (p, w) in self.p.iter().zip(&self.omega) {
            let s = p.species() as usize;
            if p.species() == super::HOST {
                e += 0.5 * (self.mass[s] * p.v.norm_squared() + self.inertia[s] * w.norm_squared());
            }
        }
        e
    }

    /// Momentum and mass of the fluid (see [`Engine::fluid_energy`]).
    pub fn fluid_momentum_mass(&self) -> (Vec3, f64) {
        let mut p = Vec3::zeros();
        let mut m = 0.0;
        for (i, q) in self.p.iter().enumerate() {
            if self.in_fluid(i) {
                let mi = self.mass[q.species() as usize];
                p += q.v * mi;
                m += mi;
            }
        }
        (p, m)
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
                if !(self.active[si][sj] && self.active[sj][si]) {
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
        self.rescale_flights(s, u);
        self.recross_all();
    }

    /// [`Engine::rescale`] followed by [`Engine::sort_by_cells`], with one calendar rebuild
    /// instead of two (the renumbering rebuilds it from the slots anyway): what the HCS driver
    /// does at every sample (md.md eq. 4.7).
    pub fn rescale_and_sort(&mut self, s: f64, u: Vec3) {
        self.rescale_flights(s, u);
        for i in 0..self.len() {
            self.predict_crossing(i);
        }
        self.sort_by_cells();
    }

    /// The flights and pair predictions of [`Engine::rescale`]; crossings and calendar stale.
    fn rescale_flights(&mut self, s: f64, u: Vec3) {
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
    }
}
