//! Cell lists, occupancy bits and neighbour slabs (derivations/md.md §3, eqs. 3.1-3.3).

use super::{Engine, NONE};
use crate::util::prefetch::prefetch;

/// The 9 cells that became neighbours after a crossing along axis `d` (eq. 3.3): the heads
/// of the occupied ones in scan order `k = 3 ka + kb` (gathered, and their first particles
/// prefetched, before the crossing particle moves between lists, which does not touch them),
/// with the image shifts.
#[derive(Debug, Clone, Copy)]
pub(super) struct Slab {
    /// Heads of the occupied cells and their place `k` in the slab.
    pub(super) heads: [(u32, u8); 9],
    /// Number of occupied cells.
    pub(super) n: usize,
    pub(super) sd: f64,
    pub(super) sa: [f64; 3],
    pub(super) sb: [f64; 3],
}

impl Engine {
    #[inline(always)]
    pub(crate) fn cell_index(&self, c: [u16; 3]) -> usize {
        c[0] as usize + self.m * (c[1] as usize + self.m * c[2] as usize)
    }

    /// Put `i` at the head of the list of its cell `slot[i].cc`.
    #[inline(always)]
    pub(super) fn link(&mut self, i: usize) {
        let c = self.cell_index(self.slot[i].cc);
        let h = self.head[c];
        self.p[i].next = h;
        self.head[c] = i as u32;
        self.occ[c >> 6] |= 1 << (c & 63);
    }

    /// Remove `i` from the list of its cell. The lists are singly linked: cells hold ~0.3-3
    /// particles at low density, so walking to `i` is cheaper than keeping back links.
    #[inline(always)]
    pub(super) fn unlink(&mut self, i: usize) {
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
    pub(super) fn row3(&self, row: usize, x: u16) -> u32 {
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
    pub(super) fn occupied(&self, c: usize) -> u32 {
        ((self.occ[c >> 6] >> (c & 63)) & 1) as u32
    }

    /// Wrapped cell coordinates and image shifts of `c - 1, c, c + 1`, with selects instead
    /// of branches: coordinate -1 wraps to M - 1 with shift -L, M wraps to 0 with shift +L.
    #[inline(always)]
    pub(super) fn wrap3(&self, c: u16) -> ([usize; 3], [f64; 3]) {
        let (c, m) = (c as usize, self.m);
        let (first, last) = (c == 0, c + 1 == m);
        let lo = if first { m - 1 } else { c.wrapping_sub(1) };
        let hi = if last { 0 } else { c + 1 };
        let slo = if first { -self.l } else { 0.0 };
        let shi = if last { self.l } else { 0.0 };
        ([lo, c, hi], [slo, 0.0, shi])
    }

    /// [`Engine::wrap3`] along axis `d`; for disks the z axis has one cell and no image, so its
    /// three neighbours are the cell itself with no shift (md.md eq. 11.3; the duplicates are
    /// masked out of the stencils).
    #[inline(always)]
    pub(super) fn wrap_axis(&self, c: u16, d: usize) -> ([usize; 3], [f64; 3]) {
        if self.planar && d == 2 {
            ([0; 3], [0.0; 3])
        } else {
            self.wrap3(c)
        }
    }

    /// Disks or spheres (md.md §11).
    pub fn dimension(&self) -> crate::model::Dimension {
        if self.planar {
            crate::model::Dimension::Two
        } else {
            crate::model::Dimension::Three
        }
    }

    /// The slab of 9 cells that became neighbours when a particle entered cell `c` moving
    /// along axis `D` (`up`), with the heads of its occupied cells (eq. 3.3); `D` is a constant,
    /// so that the axis bookkeeping folds away.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    pub(super) fn slab_along<const D: usize>(&self, c: [u16; 3], up: bool) -> Slab {
        let d = D;
        let (a, b) = ((D + 1) % 3, (D + 2) % 3);
        let (cd, sdd) = self.wrap3(c[d]);
        let (xd, sd) = if up { (cd[2], sdd[2]) } else { (cd[0], sdd[0]) };
        let (ca, sa) = self.wrap_axis(c[a], a);
        let (cb, sb) = self.wrap_axis(c[b], b);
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
        if self.planar {
            // disks cross only along x or y (v_z = 0); keep the z offset 0 of the slab: kb = 1
            // for d = 0 (b = z), ka = 1 for d = 1 (a = z) (eq. 11.3)
            mask &= if d == 0 { 0b010_010_010 } else { 0b000_111_000 };
        }
        let mut heads = [(NONE, 0u8); 9];
        let mut n = 0;
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let h = self.head[cells[k]];
            prefetch(&self.p[h as usize]);
            heads[n] = (h, k as u8);
            n += 1;
        }
        Slab {
            heads,
            n,
            sd,
            sa: wa.map(|w| w.1),
            sb: wb.map(|w| w.1),
        }
    }
}
