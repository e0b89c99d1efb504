//! Event prediction: exact contact times over the neighbour cells and cell-crossing times
//! (derivations/md.md §2-§3, eqs. 2.2, 3.2-3.3).

use super::cells::Slab;
use super::{Engine, HOST, NONE};

/// Relative squared-distance margin below which an impurity does not re-collide with the host
/// it has just hit (tracer mode, md.md eq. 9.3): far above round-off (~1e-14), far below any
/// real approach from outside.
pub(super) const TOUCH: f64 = 1e-9;
use crate::collision::Vec3;
use crate::util::prefetch::prefetch;

impl Engine {
    /// Next cell crossing of `i` (eq. 3.2); `i` must be at the current time.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    pub(super) fn predict_crossing(&mut self, i: usize) {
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
    pub(super) fn scan_list(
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

    /// Re-predict the earliest collision of `i` over its 27 neighbour cells. The occupancy
    /// bits of the 27 cells are gathered into one mask first and only occupied cells are
    /// visited, in the order dz, dy, dx (outer to inner) as a plain triple loop would.
    pub(super) fn predict_full(&mut self, i: usize) {
        self.predict_full_offer::<false>(i)
    }

    /// [`Engine::predict_full`]; with `OFFER` in tracer mode a host also offers the impurities
    /// it meets their contact with it (md.md §9, eq. 9.4), since an impurity's slot must learn
    /// of a host whose flight changed.
    pub(super) fn predict_full_offer<const OFFER: bool>(&mut self, i: usize) {
        let c = self.slot[i].cc;
        let m = self.m as u16;
        let inner = |x: u16| x >= 1 && x + 1 < m;
        // a cell away from the box walls (most of them) has no wrapped neighbour and no image
        // shift: fixed offsets (same arithmetic, so the same result as the general path)
        if inner(c[0]) & inner(c[1]) & (self.planar || inner(c[2])) {
            self.predict_full_inner::<OFFER>(i);
        } else {
            self.predict_full_wrapped::<OFFER>(i);
        }
    }

    /// [`Engine::predict_full_offer`] for a cell with no neighbour across a box wall.
    fn predict_full_inner<const OFFER: bool>(&mut self, i: usize) {
        let c = self.slot[i].cc;
        let m = self.m;
        let (x, y, z) = (c[0] as usize, c[1] as usize, c[2] as usize);
        let mut mask = 0u32;
        // the x-rows of the 3 x 3 (y, z) neighbours, starting at x - 1: three adjacent bits
        let first = x - 1 + m * (y + m * z);
        let dz = if self.planar { 0 } else { m * m };
        for kz in 0..3 {
            for ky in 0..3 {
                let p = first + ky * m + kz * dz - m - dz;
                let (w, o) = (p >> 6, p & 63);
                let mut bits = self.occ[w] >> o;
                if o > 61 {
                    bits |= self.occ[w + 1] << (64 - o);
                }
                mask |= ((bits & 7) as u32) << (3 * (ky + 3 * kz));
            }
        }
        if self.planar {
            mask &= 0o777 << 9;
        }
        let mut heads = [NONE; 27];
        let mut n = 0;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            // offsets from a table instead of k % 3, k / 3 % 3, k / 9 (eq. 8.4b)
            let h = self.head[first - m - dz + self.inner_off[k] as usize];
            prefetch(&self.p[h as usize]);
            heads[n] = h;
            n += 1;
        }
        self.scan_heads::<OFFER>(i, &heads[..n], |_| Vec3::zeros());
    }

    /// [`Engine::predict_full_offer`] for a cell next to a box wall (wrapped neighbours with
    /// image shifts).
    fn predict_full_wrapped<const OFFER: bool>(&mut self, i: usize) {
        let c = self.slot[i].cc;
        let m = self.m;
        let [x, y, z] = [0, 1, 2].map(|d| {
            let (w, s) = self.wrap_axis(c[d], d);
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
        if self.planar {
            // disks: the 3 x 3 stencil of the plane, kz = 1 (its z neighbours are the cell
            // itself, eq. 11.3), so no neighbour is counted three times
            mask &= 0o777 << 9;
        }
        // gather the heads first (independent loads) and prefetch their particles, so the
        // cache misses of the cells overlap instead of following one another
        let mut heads = [NONE; 27];
        let mut ks = [0u8; 27];
        let mut n = 0;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let h = self.head[rows[k / 3] + x[k % 3].0];
            prefetch(&self.p[h as usize]);
            heads[n] = h;
            ks[n] = k as u8;
            n += 1;
        }
        self.scan_heads::<OFFER>(i, &heads[..n], |q| {
            let k = ks[q] as usize;
            let (kx, ky, kz) = (k % 3, (k / 3) % 3, k / 9);
            Vec3::new(x[kx].1, y[ky].1, z[kz].1)
        });
    }

    /// Scan the lists starting at `heads` (the `q`-th with image shift `shift(q)`) for the
    /// earliest contact of `i` and store it (and, with `OFFER`, apply the offers).
    #[inline(always)]
    fn scan_heads<const OFFER: bool>(
        &mut self,
        i: usize,
        heads: &[u32],
        shift: impl Fn(usize) -> Vec3,
    ) {
        let (ri, vi, si) = (self.p[i].r, self.p[i].v, self.p[i].species() as usize);
        let mut best = (f64::INFINITY, NONE);
        for (q, &h) in heads.iter().enumerate() {
            let shift = shift(q);
            if self.tracer {
                self.scan_list_tracer::<OFFER>(i, &ri, &vi, si, h, &shift, &mut best);
            } else {
                self.scan_list(i, &ri, &vi, si, h, &shift, &mut best);
            }
        }
        self.store_best(i, best);
        if OFFER {
            self.apply_offers(i);
        }
    }

    /// Earliest contact of `i` in tracer mode (md.md §9, eqs. 9.2-9.4): hosts see only hosts
    /// (same arithmetic as [`Engine::scan_list`]), impurities see only hosts, and an
    /// impurity-host pair counts only from outside (`c > 0`; for the host it has just hit,
    /// `c > TOUCH sigma12^2`, so that round-off at the contact it leaves cannot re-trigger it).
    /// With `OFFER`, a host `i` records its contacts with impurities in `self.offers`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn scan_list_tracer<const OFFER: bool>(
        &mut self,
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
            let next = pk.next;
            let meets = (b < 0.0) & (disc >= 0.0);
            if sk == HOST as usize {
                if si == HOST as usize {
                    if (ku != i) & meets {
                        let dt = if c <= 0.0 { 0.0 } else { c / (disc.sqrt() - b) };
                        let te = self.t + dt;
                        if te < best.0 {
                            *best = (te, k);
                        }
                    }
                } else {
                    let just_hit = self.last_partner[i] == k;
                    let outside = (c > 0.0) & (!just_hit | (c > TOUCH * self.sig2[si][sk]));
                    if meets & outside {
                        let te = self.t + c / (disc.sqrt() - b);
                        if te < best.0 {
                            *best = (te, k);
                        }
                    }
                }
            } else if OFFER && si == HOST as usize {
                let just_hit = self.last_partner[ku] == i as u32;
                let outside = (c > 0.0) & (!just_hit | (c > TOUCH * self.sig2[si][sk]));
                if meets & outside {
                    self.offers.push((k, self.t + c / (disc.sqrt() - b)));
                }
            }
            k = next;
        }
    }

    /// Give the impurities offered by host `i` their contact with it when it is earlier than
    /// what they hold (tracer mode, md.md eq. 9.4); the host's own state is not touched.
    fn apply_offers(&mut self, i: usize) {
        let tag = self.p[i].tag;
        while let Some((k, te)) = self.offers.pop() {
            let ku = k as usize;
            if te < self.slot[ku].coll_t {
                let sl = &mut self.slot[ku];
                sl.coll_t = te;
                sl.coll_j = i as u32;
                sl.coll_tag = tag;
                let key = self.key(ku);
                self.cal.update(ku, key);
            }
        }
    }

    #[inline(always)]
    pub(super) fn store_best(&mut self, i: usize, best: (f64, u32)) {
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

    /// After `i` entered a new cell, scan the 9 cells of `slab` (eq. 3.3; built by
    /// [`Engine::slab_along`] for the new cell along axis `D` before `i` moved between the
    /// lists, which does not change the slab's cells) and keep the earlier of them and the
    /// stored prediction.
    pub(super) fn predict_slab<const D: usize, const OFFER: bool>(
        &mut self,
        i: usize,
        slab: &Slab,
    ) {
        let (ri, vi, si) = (self.p[i].r, self.p[i].v, self.p[i].species() as usize);
        let mut best = (self.slot[i].coll_t, self.slot[i].coll_j);
        let before_t = best.0;
        let before = best.1;
        let (a, b) = ((D + 1) % 3, (D + 2) % 3);
        for &(h, k) in &slab.heads[..slab.n] {
            let k = k as usize;
            let mut shift = Vec3::zeros();
            shift[D] = slab.sd;
            shift[a] = slab.sa[k / 3];
            shift[b] = slab.sb[k % 3];
            if self.tracer {
                self.scan_list_tracer::<OFFER>(i, &ri, &vi, si, h, &shift, &mut best);
            } else {
                self.scan_list(i, &ri, &vi, si, h, &shift, &mut best);
            }
        }
        if best.1 != before || best.0 != before_t {
            self.store_best(i, best);
        }
        if OFFER {
            self.apply_offers(i);
        }
    }

    #[inline(always)]
    pub(super) fn key(&self, i: usize) -> f64 {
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
}
