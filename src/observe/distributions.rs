//! The `"distributions"` part of a DSMC or MD report (derivations/observables.md §4): the
//! marginal densities and survival functions of `c^2` and `w^2` of each species on the grid of
//! eq. 4.1, their tail fits (eqs. 4.5-4.6) and the conditional mean `<c^2 | w^2>` (eq. 4.7),
//! from the blocks of every replica that start at or after the moments' transient cut.

use super::estimate::{Estimate, SpeciesCumulants};
use super::histogram::{
    edge, Block, BlockedHistograms, Cells, SpeciesHistogram, BINS, BINS_PER_DECADE, CELLS,
    LOG10_MIN,
};
use super::tails::{
    larger, maxwellian_hill, maxwellian_rate, maxwellian_survival, ratio_blocked, tail_fit, TailFit,
};
use serde::Serialize;

/// The grid of eq. 4.1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Grid {
    /// `log10` of the lowest edge.
    pub log10_min: f64,
    /// Bins per decade.
    pub bins_per_decade: usize,
    /// The `BINS + 1` edges `x_j`; bin `j` is `[x_j, x_{j+1})`.
    pub edges: Vec<f64>,
}

impl Grid {
    /// The grid of eq. 4.1.
    pub fn new() -> Self {
        Grid {
            log10_min: LOG10_MIN,
            bins_per_decade: BINS_PER_DECADE,
            edges: (0..=BINS).map(edge).collect(),
        }
    }
}

impl Default for Grid {
    fn default() -> Self {
        Self::new()
    }
}

/// The measured distribution of one reduced energy (`c^2` or `w^2`) on the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Marginal {
    /// Mean of `x` over the samples in each bin (NaN, i.e. null, for an empty bin).
    pub mean_x: Vec<f64>,
    /// Density per bin, `n_j/(N dx_j)` (eq. 4.2).
    pub density: Vec<f64>,
    /// Its error: the larger of the Poisson and the batch-means errors (eq. 4.3).
    pub density_err: Vec<f64>,
    /// The Maxwellian's bin-averaged density, `(S_M(x_j) - S_M(x_{j+1}))/dx_j` (eq. 4.4).
    pub maxwellian_density: Vec<f64>,
    /// Survival function `P(x > x_j)` at every edge (eq. 4.2b).
    pub survival: Vec<f64>,
    /// Its error, as `density_err` (binomial instead of Poisson).
    pub survival_err: Vec<f64>,
    /// The Maxwellian's `S_M(x_j) = Q(3/2, x_j)` (eq. 4.4).
    pub maxwellian_survival: Vec<f64>,
    /// Fraction below the grid.
    pub underflow: f64,
    /// Fraction above the grid.
    pub overflow: f64,
    /// Tail fits above the grid edges nearest the top quantiles [`TAIL_QUANTILES`].
    pub tail: Vec<Tail>,
}

/// Top fractions at which the tails are fitted (eq. 4.5c).
pub const TAIL_QUANTILES: [f64; 2] = [1e-2, 1e-3];

/// Fewest samples above a threshold for a tail fit.
pub const MIN_TAIL: f64 = 20.0;

/// The tail of one variable above one threshold (eqs. 4.5-4.6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tail {
    /// Top fraction asked for.
    pub quantile: f64,
    /// Threshold `u`: the highest grid edge with at least that fraction above it.
    pub threshold: f64,
    /// Fraction of the samples above `u`.
    pub fraction: f64,
    /// Samples above `u`.
    pub n_tail: f64,
    /// Exponent `k` of `P(x > y) ~ y^-k` (Hill, eq. 4.5).
    pub exponent: TailFit,
    /// What `exponent` would be for a Maxwellian above the same `u` (eq. 4.5b).
    pub maxwellian_exponent: f64,
    /// Rate `lambda` of `P(x > y) ~ e^{-lambda y}` (eq. 4.6).
    pub rate: TailFit,
    /// What `rate` would be for a Maxwellian above the same `u` (eq. 4.6b).
    pub maxwellian_rate: f64,
}

/// `<c^2 | w^2>` per `w^2` bin (eq. 4.7); 3/2 for any product distribution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionalMean {
    /// Mean of `w^2` in each bin.
    pub w2: Vec<f64>,
    /// `<c^2 | w^2 in bin>`.
    pub mean: Vec<f64>,
    /// Its error: the larger of the independent-sample and batch-means errors (eq. 4.7b).
    pub err: Vec<f64>,
    /// Samples in each bin.
    pub count: Vec<f64>,
}

/// Everything measured for one species.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeciesDistributions {
    /// Particle-samples pooled (`N`).
    pub particle_samples: f64,
    /// Blocks pooled (over all replicas).
    pub blocks: usize,
    /// Snapshots pooled (over all replicas).
    pub samples: usize,
    /// Series index of the first sample used (the latest of the moments' cuts, rounded up
    /// to the next block start).
    pub cut: usize,
    /// Distribution of `c^2`.
    pub c2: Marginal,
    /// Distribution of `w^2`.
    pub w2: Marginal,
    /// `<c^2 | w^2>`.
    pub c2_given_w2: ConditionalMean,
}

/// The `"distributions"` key of a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Distributions {
    /// The grid.
    pub grid: Grid,
    /// Host (species 2).
    pub host: Option<SpeciesDistributions>,
    /// Impurity (species 1); absent without impurities.
    pub impurity: Option<SpeciesDistributions>,
}

/// [`pool`] from the latest transient cut of the estimates the moments of each species
/// are reported with: theta and the host's a20, a02, a11 for the host; tau_tr, tau_rot and
/// the impurity's a20, a02, a11 for the impurity (observables.md §4: the same samples).
pub fn after_moments(
    replicas: &[&BlockedHistograms],
    theta: &Estimate,
    tau_tr: &Estimate,
    tau_rot: &Estimate,
    c: &SpeciesCumulants,
) -> Distributions {
    let cut = |e: &[&Estimate]| e.iter().map(|e| e.start).max().unwrap_or(0);
    let (h, i) = (&c.host, &c.impurity);
    pool(
        replicas,
        cut(&[theta, &h.a20, &h.a02, &h.a11]),
        cut(&[tau_tr, tau_rot, &i.a20, &i.a02, &i.a11]),
    )
}

/// Pool the blocks of `replicas` at or after the series index `host_cut` (host) and
/// `impurity_cut` (impurity).
pub fn pool(
    replicas: &[&BlockedHistograms],
    host_cut: usize,
    impurity_cut: usize,
) -> Distributions {
    let species = |cut: usize, pick: fn(&Block) -> &SpeciesHistogram| {
        let used: Vec<Vec<&Block>> = replicas
            .iter()
            .map(|r| {
                r.blocks
                    .iter()
                    .filter(|b| b.first >= cut && pick(b).n > 0.0)
                    .collect()
            })
            .collect();
        let all = || used.iter().flatten();
        let first = all().map(|b| b.first).min()?;
        let groups: Vec<Vec<&SpeciesHistogram>> = used
            .iter()
            .map(|v| v.iter().map(|b| pick(b)).collect())
            .collect();
        let mut d = summarize(&groups)?;
        d.samples = all().map(|b| b.len).sum();
        d.cut = first;
        Some(d)
    };
    Distributions {
        grid: Grid::new(),
        host: species(host_cut, |b| &b.host),
        impurity: species(impurity_cut, |b| &b.impurity),
    }
}

/// Blocks of independent runs (`groups`, each in time order) of one species.
type Groups<'a> = [Vec<&'a SpeciesHistogram>];

/// `(num, den)` of every block, grouped by run.
fn per_block(g: &Groups, f: impl Fn(&SpeciesHistogram) -> (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    g.iter().map(|v| v.iter().map(|h| f(h)).collect()).collect()
}

/// Sum of `f` over all blocks.
fn sum(g: &Groups, f: impl Fn(&SpeciesHistogram) -> f64) -> f64 {
    g.iter().flatten().map(|h| f(h)).sum()
}

/// Densities, survival functions, tails and the conditional mean of the blocks `g` of one
/// species (eqs. 4.2-4.7); `None` without samples.
pub fn summarize(g: &Groups) -> Option<SpeciesDistributions> {
    let n = sum(g, |h| h.n);
    if n == 0.0 {
        return None;
    }
    let mut c = ConditionalMean {
        w2: Vec::new(),
        mean: Vec::new(),
        err: Vec::new(),
        count: Vec::new(),
    };
    for k in 1..=BINS {
        let count = sum(g, |h| h.w2.count[k]);
        let s2 = sum(g, |h| h.c2_by_w2[k]);
        let s4 = sum(g, |h| h.c4_by_w2[k]);
        let (m, batch) = ratio_blocked(&per_block(g, |h| (h.c2_by_w2[k], h.w2.count[k])));
        let iid = ((s4 / count - (s2 / count).powi(2)).max(0.0) / count).sqrt();
        c.w2.push(sum(g, |h| h.w2.sum[k]) / count);
        c.mean.push(m);
        c.err.push(if count > 1.0 {
            larger(iid, batch)
        } else {
            f64::NAN
        });
        c.count.push(count);
    }
    Some(SpeciesDistributions {
        particle_samples: n,
        blocks: g.iter().map(Vec::len).sum(),
        samples: 0,
        cut: 0,
        c2: marginal(g, |h| &h.c2),
        w2: marginal(g, |h| &h.w2),
        c2_given_w2: c,
    })
}

/// One variable's densities, survival function and tails (eqs. 4.2-4.6).
fn marginal(g: &Groups, var: fn(&SpeciesHistogram) -> &Cells) -> Marginal {
    let n = sum(g, |h| h.n);
    let above = |b: &Cells, j: usize| b.count[j + 1..].iter().sum::<f64>();
    let mut m = Marginal {
        mean_x: Vec::new(),
        density: Vec::new(),
        density_err: Vec::new(),
        maxwellian_density: Vec::new(),
        survival: Vec::new(),
        survival_err: Vec::new(),
        maxwellian_survival: Vec::new(),
        underflow: sum(g, |h| var(h).count[0]) / n,
        overflow: sum(g, |h| var(h).count[CELLS - 1]) / n,
        tail: Vec::new(),
    };
    for j in 0..BINS {
        let k = j + 1;
        let (lo, hi) = (edge(j), edge(j + 1));
        let dx = hi - lo;
        let c = sum(g, |h| var(h).count[k]);
        let (d, batch) = ratio_blocked(&per_block(g, |h| (var(h).count[k], h.n * dx)));
        m.mean_x.push(sum(g, |h| var(h).sum[k]) / c);
        m.density.push(d);
        m.density_err
            .push(larger(c.max(1.0).sqrt() / (n * dx), batch));
        m.maxwellian_density
            .push((maxwellian_survival(lo) - maxwellian_survival(hi)) / dx);
    }
    for j in 0..=BINS {
        let p = sum(g, |h| above(var(h), j)) / n;
        let (_, batch) = ratio_blocked(&per_block(g, |h| (above(var(h), j), h.n)));
        m.survival.push(p);
        m.survival_err.push(larger(
            (p * (1.0 - p)).max(1.0 / n).sqrt() / n.sqrt(),
            batch,
        ));
        m.maxwellian_survival.push(maxwellian_survival(edge(j)));
    }
    for q in TAIL_QUANTILES {
        if let Some(t) = tail(g, var, q, n) {
            m.tail.push(t);
        }
    }
    m
}

/// Hill exponent and decay rate above the highest edge with at least the fraction `q` of
/// the `n` samples above it (eqs. 4.5-4.6); `None` with fewer than [`MIN_TAIL`] there.
fn tail(g: &Groups, var: fn(&SpeciesHistogram) -> &Cells, q: f64, n: f64) -> Option<Tail> {
    let above = |j: usize| sum(g, |h| var(h).count[j + 1..].iter().sum::<f64>());
    let j = (0..=BINS).rev().find(|&j| above(j) >= q * n)?;
    let n_tail = above(j);
    if n_tail < MIN_TAIL {
        return None;
    }
    let u = edge(j);
    let hill = per_block(g, |h| {
        let b = var(h);
        let m: f64 = b.count[j + 1..].iter().sum();
        (m, b.sum_ln[j + 1..].iter().sum::<f64>() - m * u.ln())
    });
    let rate = per_block(g, |h| {
        let b = var(h);
        let m: f64 = b.count[j + 1..].iter().sum();
        (m, b.sum[j + 1..].iter().sum::<f64>() - m * u)
    });
    Some(Tail {
        quantile: q,
        threshold: u,
        fraction: n_tail / n,
        n_tail,
        exponent: tail_fit(&hill),
        maxwellian_exponent: maxwellian_hill(u),
        rate: tail_fit(&rate),
        maxwellian_rate: maxwellian_rate(u),
    })
}
