//! Histograms of the reduced energies `c^2 = m V^2/(2 T^tr)` and `w^2 = I omega^2/(2 T^rot)` of
//! one species on a fixed logarithmic grid (derivations/observables.md §4, eq. 4.1), kept in
//! blocks of consecutive samples so that the part of a run after the moments' transient cut can
//! be pooled afterwards and its error bars taken from the spread of the blocks (eq. 4.3).
//!
//! Per grid cell the accumulator keeps the count, the sum of `x` and the sum of `ln x` (the
//! tail estimators of `observe/tails.rs` need nothing else, eqs. 4.5-4.6, at any grid edge as
//! threshold), and per `w^2` cell the sums of `c^2` and `c^4` (the conditional mean, eq. 4.7).

use crate::collision::Vec3;

/// `log10` of the lowest grid edge (eq. 4.1).
pub const LOG10_MIN: f64 = -3.0;
/// Grid cells per decade (eq. 4.1).
pub const BINS_PER_DECADE: usize = 10;
/// Number of grid bins between `10^LOG10_MIN` and `10^(LOG10_MIN + BINS/BINS_PER_DECADE)`
/// (`10^-3` to `10^3`); cell 0 is the underflow `[0, 10^-3)`, cell `BINS + 1` the overflow.
pub const BINS: usize = 60;
/// Cells: underflow, the `BINS` bins, overflow.
pub const CELLS: usize = BINS + 2;

/// Edge `x_j = 10^(LOG10_MIN + j/BINS_PER_DECADE)`, `j = 0..=BINS` (eq. 4.1): bin `j` of the
/// grid (cell `j + 1`) is `[x_j, x_{j+1})`.
pub fn edge(j: usize) -> f64 {
    10f64.powf(LOG10_MIN + j as f64 / BINS_PER_DECADE as f64)
}

/// The cell of `x` given `ln x` (underflow for `x < x_0`, also for `x = 0` and NaN).
#[inline]
fn cell_of_ln(ln_x: f64) -> usize {
    let t = (ln_x * std::f64::consts::LOG10_E - LOG10_MIN) * BINS_PER_DECADE as f64;
    if t >= 0.0 {
        ((t as usize) + 1).min(CELLS - 1)
    } else {
        0
    }
}

/// Count, `sum x` and `sum ln x` per cell of one variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Cells {
    /// Samples per cell.
    pub count: Vec<f64>,
    /// Sum of `x` per cell.
    pub sum: Vec<f64>,
    /// Sum of `ln x` per cell (0 in the underflow cell, where it is not needed).
    pub sum_ln: Vec<f64>,
}

impl Default for Cells {
    fn default() -> Self {
        Cells {
            count: vec![0.0; CELLS],
            sum: vec![0.0; CELLS],
            sum_ln: vec![0.0; CELLS],
        }
    }
}

impl Cells {
    /// Add `x` (with its `ln`), returning its cell.
    #[inline]
    fn add(&mut self, x: f64) -> usize {
        let l = x.ln();
        let k = cell_of_ln(l);
        self.count[k] += 1.0;
        self.sum[k] += x;
        if k > 0 {
            self.sum_ln[k] += l;
        }
        k
    }

    fn merge(&mut self, o: &Cells) {
        for (a, b) in [
            (&mut self.count, &o.count),
            (&mut self.sum, &o.sum),
            (&mut self.sum_ln, &o.sum_ln),
        ] {
            a.iter_mut().zip(b).for_each(|(a, b)| *a += b);
        }
    }
}

/// The histograms of one species over some samples (eqs. 4.1, 4.7).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpeciesHistogram {
    /// Particle-samples added.
    pub n: f64,
    /// Cells of `c^2`.
    pub c2: Cells,
    /// Cells of `w^2`.
    pub w2: Cells,
    /// Per `w^2` cell: sum of `c^2`.
    pub c2_by_w2: Vec<f64>,
    /// Per `w^2` cell: sum of `c^4`.
    pub c4_by_w2: Vec<f64>,
}

impl SpeciesHistogram {
    /// An empty histogram.
    pub fn new() -> Self {
        SpeciesHistogram {
            c2_by_w2: vec![0.0; CELLS],
            c4_by_w2: vec![0.0; CELLS],
            ..Default::default()
        }
    }

    /// Add one snapshot of a species of mass `mass` and moment of inertia `inertia` with
    /// peculiar velocities `v`, spins `omega` and the snapshot's own temperatures `t_tr`,
    /// `t_rot` (the normalisation of the cumulants, observables.md §1). Nothing is added for
    /// an empty species or a non-positive temperature.
    pub fn add(
        &mut self,
        mass: f64,
        inertia: f64,
        v: &[Vec3],
        omega: &[Vec3],
        t_tr: f64,
        t_rot: f64,
    ) {
        if v.is_empty() || !(t_tr > 0.0 && t_rot > 0.0) {
            return;
        }
        let (a, b) = (0.5 * mass / t_tr, 0.5 * inertia / t_rot);
        for (vi, wi) in v.iter().zip(omega) {
            self.add_pair(a * vi.norm_squared(), b * wi.norm_squared());
        }
    }

    /// Add one particle with reduced energies `c2`, `w2`.
    #[inline]
    pub fn add_pair(&mut self, c2: f64, w2: f64) {
        self.n += 1.0;
        self.c2.add(c2);
        let k = self.w2.add(w2);
        self.c2_by_w2[k] += c2;
        self.c4_by_w2[k] += c2 * c2;
    }

    /// Add the counts and sums of `o`.
    pub fn merge(&mut self, o: &SpeciesHistogram) {
        self.n += o.n;
        self.c2.merge(&o.c2);
        self.w2.merge(&o.w2);
        for (a, b) in [
            (&mut self.c2_by_w2, &o.c2_by_w2),
            (&mut self.c4_by_w2, &o.c4_by_w2),
        ] {
            a.iter_mut().zip(b).for_each(|(a, b)| *a += b);
        }
    }
}

/// Blocks of consecutive samples of one replica: the histograms of host and impurity per
/// block. At most `2 MAX_BLOCKS` blocks are kept; when full, neighbours are merged and the
/// block length doubles (eq. 4.2), so the memory stays bounded however long the run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BlockedHistograms {
    /// Samples per block.
    pub block_len: usize,
    /// The blocks, in time order.
    pub blocks: Vec<Block>,
}

/// One block: samples `first .. first + len` of the series (series index, 0 at t = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// Series index of the block's first sample.
    pub first: usize,
    /// Samples in the block.
    pub len: usize,
    /// Host histograms.
    pub host: SpeciesHistogram,
    /// Impurity histograms.
    pub impurity: SpeciesHistogram,
}

/// Blocks kept are between `MAX_BLOCKS` and `2 MAX_BLOCKS` once the run is long enough
/// (eq. 4.2): a transient cut at most half-way leaves at least `MAX_BLOCKS / 2` for the
/// error bars.
pub const MAX_BLOCKS: usize = 64;

/// One species' snapshot: mass, moment of inertia, velocities, spins, `T^tr`, `T^rot`.
pub type Snapshot<'a> = (f64, f64, &'a [Vec3], &'a [Vec3], f64, f64);

impl BlockedHistograms {
    /// No samples yet.
    pub fn new() -> Self {
        BlockedHistograms {
            block_len: 1,
            blocks: Vec::new(),
        }
    }

    /// Add sample `k` of the series (consecutive calls give consecutive `k`).
    pub fn add_sample(&mut self, k: usize, host: Snapshot, impurity: Snapshot) {
        let full = self.blocks.last().is_none_or(|b| b.len >= self.block_len);
        if full {
            if self.blocks.len() >= 2 * MAX_BLOCKS {
                self.halve();
            }
            if self.blocks.last().is_none_or(|b| b.len >= self.block_len) {
                self.blocks.push(Block {
                    first: k,
                    len: 0,
                    host: SpeciesHistogram::new(),
                    impurity: SpeciesHistogram::new(),
                });
            }
        }
        let b = self.blocks.last_mut().expect("a block");
        let (m, i, v, w, tt, tr) = host;
        b.host.add(m, i, v, w, tt, tr);
        let (m, i, v, w, tt, tr) = impurity;
        b.impurity.add(m, i, v, w, tt, tr);
        b.len += 1;
    }

    /// Merge neighbouring blocks pairwise, doubling the block length.
    fn halve(&mut self) {
        let old = std::mem::take(&mut self.blocks);
        let mut it = old.into_iter();
        while let Some(mut a) = it.next() {
            if let Some(b) = it.next() {
                a.host.merge(&b.host);
                a.impurity.merge(&b.impurity);
                a.len += b.len;
            }
            self.blocks.push(a);
        }
        self.block_len *= 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every grid edge lands in the cell it opens, values just below it in the one before;
    /// zero, NaN and values below the grid underflow, values above it overflow.
    #[test]
    fn cells_follow_the_grid_edges() {
        let cell = |x: f64| cell_of_ln(x.ln());
        for j in 0..BINS {
            let x = edge(j);
            assert_eq!(cell(x * (1.0 + 1e-12)), j + 1, "edge {j}");
            assert_eq!(cell(x * (1.0 - 1e-12)), j, "below edge {j}");
        }
        assert_eq!(cell(0.0), 0);
        assert_eq!(cell(f64::NAN), 0);
        assert_eq!(cell(edge(BINS) * 1.001), CELLS - 1);
        assert_eq!(cell(1e300), CELLS - 1);
        assert!((edge(30) - 1.0).abs() < 1e-15 && (edge(BINS) - 1e3).abs() < 1e-9);
    }

    /// Blocks stay between MAX_BLOCKS and 2 MAX_BLOCKS, cover the samples in order without
    /// gaps, and their merged sums are those of all samples.
    #[test]
    fn blocks_are_bounded_contiguous_and_lossless() {
        let mut h = BlockedHistograms::new();
        let v = [Vec3::new(1.0, 0.5, 0.0), Vec3::new(0.2, 0.0, 3.0)];
        let w = [Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.1, 0.1, 0.1)];
        let n = 1000;
        for k in 1..=n {
            h.add_sample(
                k,
                (2.0, 0.1, &v, &w, 1.0, 0.5),
                (1.0, 1.0, &[], &[], 0.0, 0.0),
            );
        }
        assert!((MAX_BLOCKS..=2 * MAX_BLOCKS).contains(&h.blocks.len()));
        let mut next = 1;
        let mut all = SpeciesHistogram::new();
        for b in &h.blocks {
            assert_eq!(b.first, next);
            next += b.len;
            all.merge(&b.host);
            assert_eq!(b.impurity.n, 0.0);
        }
        assert_eq!(next, n + 1);
        assert_eq!(all.n, 2.0 * n as f64);
        let mut one = SpeciesHistogram::new();
        one.add(2.0, 0.1, &v, &w, 1.0, 0.5);
        // c^2 = m v^2/(2 T^tr): 1.25 and 9.04; w^2 = I omega^2/(2 T^rot): 0.4 and 0.003
        assert!((one.c2.sum.iter().sum::<f64>() - (1.25 + 9.04)).abs() < 1e-12);
        assert!((one.w2.sum.iter().sum::<f64>() - (0.4 + 0.003)).abs() < 1e-12);
        for k in 0..CELLS {
            assert!((all.c2.count[k] - n as f64 * one.c2.count[k]).abs() < 1e-9);
            assert!((all.c2_by_w2[k] - n as f64 * one.c2_by_w2[k]).abs() < 1e-6);
        }
    }
}
