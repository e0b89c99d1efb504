//! stability-map — over the plane (beta, sigma1/sigma2), equal-density impurities
//! (m1/m2 = (sigma1/sigma2)^3, beta22 = beta12 = beta, kappa = 2/5), at alpha = 0.9 and 0.7:
//! where the impurity has an HCS in the theory, where the quartic has more than one positive
//! root (derivations/impurity-hcs.md §5), and the relative deviation between theory and DSMC on a
//! coarse grid — so a user sees where the Maxwellian theory can be trusted — and the same
//! deviation for the Sonine theory (derivations/sonine.md, level 2), with the cells where it does
//! not converge or its trust is poor (sonine.md §7) marked as such; with `figure --theory
//! galerkin|all` the same deviation for the Galerkin theory with its certificate per cell
//! (solved by [`super::map_galerkin`], galerkin.md §6.3), drawn as a deviation only where the
//! cell's certificate holds, `not_converged` and `failed` cells in classes of their own. The
//! coarse grid's DSMC runs the cells of one beta as tracer species of one host, at full quality
//! until every cell's verdict has passed, with a cap ([`deviation_map_until`], dsmc.md §8.5).

use super::chart::{palette, Axis, Cell, Figure, LegendAt, Panel, Series};
use super::sim::{RunSize, SimRequest, Simulator};
use super::table::{flag, num, opt, Csv};
use crate::model::{Dimension, ImpurityProblem};
use crate::theory::impurity_hcs;
use crate::Result;
use plotters::style::RGBColor;

/// The problem at (alpha, beta, size).
pub fn scene(alpha: f64, beta: f64, size_ratio: f64) -> Result<ImpurityProblem> {
    scene_in(Dimension::Three, alpha, beta, size_ratio)
}

/// [`scene`] for disks or spheres: kappa the dimension's default, m1/m2 = (sigma1/sigma2)^d_t.
pub fn scene_in(dim: Dimension, alpha: f64, beta: f64, size_ratio: f64) -> Result<ImpurityProblem> {
    crate::model::ImpurityParams {
        alpha22: alpha,
        beta22: beta,
        alpha12: alpha,
        beta12: beta,
        kappa1: dim.kappa_default(),
        kappa2: dim.kappa_default(),
        mass_ratio: size_ratio.powi(dim.equal_density_exponent()),
        size_ratio,
        dimension: dim,
    }
    .build()
}

/// A cell of the map, centred at (beta, size_ratio).
#[derive(Debug, Clone, PartialEq)]
pub struct MapCell {
    /// alpha22 = alpha12.
    pub alpha: f64,
    /// beta22 = beta12 (cell centre).
    pub beta: f64,
    /// sigma1/sigma2 (cell centre).
    pub size_ratio: f64,
    /// Cell extent in beta.
    pub beta_range: (f64, f64),
    /// Cell extent in sigma1/sigma2.
    pub size_range: (f64, f64),
    /// The theory has an HCS (a physical branch).
    pub hcs: bool,
    /// Number of real roots with positive temperatures.
    pub positive_roots: usize,
    /// Theory tau_tr.
    pub tau_tr: Option<f64>,
    /// Theory tau_rot.
    pub tau_rot: Option<f64>,
    /// DSMC tau_tr (mean, stderr), when simulated.
    pub dsmc_tau_tr: Option<(f64, f64)>,
    /// DSMC tau_rot (mean, stderr), when simulated.
    pub dsmc_tau_rot: Option<(f64, f64)>,
    /// DSMC runs were stationary.
    pub dsmc_stationary: Option<bool>,
    /// Why the cell's DSMC run stopped (`stationary`, `cap`, `length`), when simulated.
    pub dsmc_stopped: Option<String>,
    /// Length of the cell's DSMC run, collisions per host particle, when simulated.
    pub dsmc_collisions_per_particle: Option<f64>,
    /// The Sonine theory at this cell, when computed ([`add_sonine`]).
    pub sonine: Option<SonineCell>,
    /// The Galerkin theory at this cell, when computed ([`super::map_galerkin::add_galerkin`]).
    pub galerkin: Option<GalerkinCell>,
    /// Disks or spheres (the grid's).
    pub dimension: Dimension,
}

/// The Sonine theory (level 2) at a cell.
#[derive(Debug, Clone, PartialEq)]
pub struct SonineCell {
    /// Impurity status: `hcs`, `no_convergence`, `no_host_hcs`, `no_maxwellian_hcs`
    /// (the words of `hcs --theory sonine`).
    pub status: &'static str,
    /// Trust of the solution (None without one).
    pub trust: Option<crate::theory::sonine::Trust>,
    /// tau_tr.
    pub tau_tr: Option<f64>,
    /// tau_rot.
    pub tau_rot: Option<f64>,
}

/// The Galerkin theory at a cell: the finest rung's ratios and the certificate.
#[derive(Debug, Clone, PartialEq)]
pub struct GalerkinCell {
    /// converged / not_converged / failed (eq. 6.1).
    pub status: crate::theory::galerkin::PointStatus,
    /// The certificate's largest relative change from the coarser rung (None: not formed).
    pub change: Option<f64>,
    /// The quantity that change is of (`theta`, `zeta`, `tau_tr`, `tau_rot`; hcs --json's
    /// `largest_change_in`; None: not formed).
    pub change_in: Option<&'static str>,
    /// T1tr/T2tr at the finest rung.
    pub tau_tr: Option<f64>,
    /// T1rot/T2rot at the finest rung.
    pub tau_rot: Option<f64>,
}

impl GalerkinCell {
    /// The cell of a solved point.
    pub fn of(g: &crate::theory::galerkin::GalerkinPoint) -> Self {
        let f = g.finest();
        GalerkinCell {
            status: g.status(),
            change: g.change(),
            change_in: g.changed_most(),
            tau_tr: f.tau_tr,
            tau_rot: f.tau_rot,
        }
    }
}

/// Relative deviation `max(|th - DSMC| / DSMC)` over the ratios that exist on both sides.
fn max_deviation(
    tau_tr: Option<f64>,
    tau_rot: Option<f64>,
    dsmc_tr: Option<(f64, f64)>,
    dsmc_rot: Option<(f64, f64)>,
) -> Option<f64> {
    let d = |th: Option<f64>, s: Option<(f64, f64)>| Some(((th? - s?.0) / s?.0).abs());
    match (d(tau_tr, dsmc_tr), d(tau_rot, dsmc_rot)) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    }
}

impl MapCell {
    /// max(|theory - DSMC| / DSMC) over tau_tr and tau_rot, when both exist.
    pub fn deviation(&self) -> Option<f64> {
        max_deviation(
            self.tau_tr,
            self.tau_rot,
            self.dsmc_tau_tr,
            self.dsmc_tau_rot,
        )
    }
    /// The same for the Sonine theory (None where it has no solution).
    pub fn sonine_deviation(&self) -> Option<f64> {
        let s = self.sonine.as_ref()?;
        max_deviation(s.tau_tr, s.tau_rot, self.dsmc_tau_tr, self.dsmc_tau_rot)
    }
}

/// Grid of the map: `n_beta` x `n_size` nodes over `beta_range` (both ends included, so with
/// [-1, 1] the smooth limit beta = -1 has its own column) and sizes in [size_min, size_max] (log-spaced);
/// each node stands for the cell reaching half-way to its neighbours.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Grid {
    /// Nodes along beta (>= 2).
    pub n_beta: usize,
    /// Nodes along sigma1/sigma2 (>= 2).
    pub n_size: usize,
    /// Smallest size.
    pub size_min: f64,
    /// Largest size.
    pub size_max: f64,
    /// Smallest and largest beta (nodes include both).
    pub beta_range: (f64, f64),
    /// Disks or spheres.
    pub dimension: Dimension,
}

/// Nodes `a..=b` (`n` of them, log-spaced if `log`) and the cell edges around each.
fn nodes(a: f64, b: f64, n: usize, log: bool) -> Vec<(f64, f64, f64)> {
    let n = n.max(2);
    let f = |k: f64| {
        if log {
            a * (b / a).powf(k / (n - 1) as f64)
        } else {
            a + (b - a) * k / (n - 1) as f64
        }
    };
    (0..n)
        .map(|k| {
            let kf = k as f64;
            let lo = if k == 0 { f(0.0) } else { f(kf - 0.5) };
            let hi = if k + 1 == n { f(kf) } else { f(kf + 0.5) };
            // the node itself as the exact decimal (-0.08, not -0.08000000000000007)
            let node = if log {
                f(kf)
            } else {
                crate::io::format::linear_point(a, b, (n - 1) as u64, k as u64)
            };
            (lo, hi, node)
        })
        .collect()
}

/// The fine (theory) and coarse (deviation) grids of the figure (`quick`: `figure --quick`).
pub fn grids(quick: bool, dimension: Dimension) -> (Grid, Grid) {
    // no node exactly at sigma1/sigma2 = 1 (ratios exactly 1 sit on a bin edge)
    let (nf, nc) = if quick { (41, 3) } else { (120, 6) };
    let fine = Grid {
        n_beta: nf,
        n_size: nf,
        size_min: 0.1,
        size_max: 100.0,
        beta_range: (-1.0, 1.0),
        dimension,
    };
    // interior betas only: beta = -1 (no HCS) is shown by the fine theory map
    let coarse = Grid {
        n_beta: nc,
        n_size: nc,
        size_min: 0.3,
        size_max: 3.0,
        beta_range: (-0.8, 1.0),
        dimension,
    };
    (fine, coarse)
}

/// One cell of the map: `(beta extent, size extent, beta, size)`.
pub type GridCell = ((f64, f64), (f64, f64), f64, f64);

impl Grid {
    /// Cells `(beta extent, size extent, beta, size)`, beta fastest.
    pub fn cells(&self) -> Vec<GridCell> {
        let mut v = Vec::new();
        for (s0, s1, s) in nodes(self.size_min, self.size_max, self.n_size, true) {
            for (b0, b1, b) in nodes(self.beta_range.0, self.beta_range.1, self.n_beta, false) {
                v.push(((b0, b1), (s0, s1), b, s));
            }
        }
        v
    }
}

/// The theory map on `grid` at `alpha`.
pub fn theory_map(alpha: f64, grid: &Grid) -> Result<Vec<MapCell>> {
    grid.cells()
        .into_iter()
        .map(|(br, sr, beta, size)| {
            let h = impurity_hcs(&scene_in(grid.dimension, alpha, beta, size)?);
            Ok(MapCell {
                alpha,
                beta,
                size_ratio: size,
                beta_range: br,
                size_range: sr,
                hcs: h.physical.is_some(),
                positive_roots: h.positive_roots,
                tau_tr: h.tau_tr(),
                tau_rot: h.tau_rot(),
                dsmc_tau_tr: None,
                dsmc_tau_rot: None,
                dsmc_stationary: None,
                dsmc_stopped: None,
                dsmc_collisions_per_particle: None,
                sonine: None,
                galerkin: None,
                dimension: grid.dimension,
            })
        })
        .collect()
}

/// Solve the Sonine theory (level 2) at every cell (the host and the mass-symbolic pair table
/// once per (alpha, beta), sonine.md §9.1).
pub fn add_sonine(cells: &mut [MapCell]) -> Result<()> {
    use crate::theory::sonine::{self, report::impurity_status, Level, SonineImpurityState};
    let mut host: Option<(u64, u64, sonine::SweepCache)> = None;
    for c in cells.iter_mut() {
        let p = scene_in(c.dimension, c.alpha, c.beta, c.size_ratio)?;
        let key = (c.alpha.to_bits(), c.beta.to_bits());
        if host.as_ref().is_none_or(|h| (h.0, h.1) != key) {
            let cache = sonine::SweepCache::new(&p, Level::Quadratic, true, false, true);
            host = Some((key.0, key.1, cache));
        }
        let cache = &host.as_ref().expect("host cache just set").2;
        let h = cache.point(&p);
        c.sonine = Some(match &h.impurity {
            SonineImpurityState::Hcs(i) => SonineCell {
                status: "hcs",
                trust: Some(i.trust),
                tau_tr: Some(i.tau_tr),
                tau_rot: Some(i.tau_rot),
            },
            other => SonineCell {
                status: impurity_status(other),
                trust: None,
                tau_tr: None,
                tau_rot: None,
            },
        });
    }
    Ok(())
}

/// The coarse map with theory and DSMC at every cell centre, each DSMC run of the fixed
/// length `size` ([`deviation_map_until`] without a target).
pub fn deviation_map(
    alpha: f64,
    grid: &Grid,
    size: RunSize,
    sim: &dyn Simulator,
    quiet: bool,
) -> Result<Vec<MapCell>> {
    deviation_map_until(alpha, grid, size, None, sim, quiet)
}

/// The coarse map with theory and DSMC at every cell centre. The tracers never act on the host,
/// so the cells of one beta (one host: alpha22, beta22 and kappa2 are the row's) are tracer
/// species of ONE host gas (`Simulator::run_shared`, dsmc.md §8.3), `size.impurities` tracers
/// of each; with `until_stationary` the row runs in chunks until every cell's verdict has
/// passed at that relative standard error, `size.collisions_per_particle` the cap (dsmc.md
/// eq. 8.5): a cell that passed is latched stationary, a cell that did not by the cap is
/// reported `cap`, not stationary (dsmc.md §8.5). A row whose shared run fails (a degenerate
/// state) is run cell by cell, and a cell whose own run fails is recorded not stationary.
pub fn deviation_map_until(
    alpha: f64,
    grid: &Grid,
    size: RunSize,
    until_stationary: Option<f64>,
    sim: &dyn Simulator,
    quiet: bool,
) -> Result<Vec<MapCell>> {
    let mut cells = theory_map(alpha, grid)?;
    let pb = crate::io::progress_bar(
        cells.len() as u64,
        &format!("stability map α={alpha} DSMC"),
        quiet,
    );
    // the rows: the cells of each beta, in size order
    let mut rows: Vec<Vec<usize>> = Vec::new();
    for (k, c) in cells.iter().enumerate() {
        match rows.iter_mut().find(|r| cells[r[0]].beta == c.beta) {
            Some(r) => r.push(k),
            None => rows.push(vec![k]),
        }
    }
    let runs = super::sim::par_points(&rows, |row| {
        let problems = row
            .iter()
            .map(|&k| scene_in(grid.dimension, alpha, cells[k].beta, cells[k].size_ratio))
            .collect::<Result<Vec<_>>>()?;
        let req = SimRequest {
            size,
            keep_series: false,
            // the row's host, at its theoretical theta; every tracer from the host's temperatures
            initial: Some(super::sim::hcs_start(&problems[0])),
            until_stationary,
            md_packings: None,
        };
        let r = match sim.run_shared(&problems, &req) {
            Ok(points) => points.into_iter().map(Some).collect(),
            // a run that cannot reach a steady state (e.g. a ratio running away) is recorded
            // as not stationary, not as a failure of the figure: each cell on its own
            Err(crate::Error::Simulation(_)) => problems
                .iter()
                .map(|p| match sim.run(p, &req) {
                    Ok(r) => Ok(Some(r)),
                    Err(crate::Error::Simulation(_)) => Ok(None),
                    Err(e) => Err(e),
                })
                .collect::<Result<Vec<_>>>()?,
            Err(e) => return Err(e),
        };
        pb.inc(row.len() as u64);
        Ok(r)
    })?;
    for (row, points) in rows.iter().zip(runs) {
        for (&k, r) in row.iter().zip(points) {
            let c = &mut cells[k];
            match r {
                Some(r) => {
                    c.dsmc_tau_tr = Some((r.tau_tr.mean, r.tau_tr.stderr));
                    c.dsmc_tau_rot = Some((r.tau_rot.mean, r.tau_rot.stderr));
                    c.dsmc_stationary = Some(cell_stationary(&r));
                    c.dsmc_collisions_per_particle = Some(r.collisions_per_particle);
                    c.dsmc_stopped = r.stopped;
                }
                None => c.dsmc_stationary = Some(false),
            }
        }
    }
    pb.finish_and_clear();
    Ok(cells)
}

/// A cell's DSMC verdict: its species passed the until-stationary verdict (`stationary`,
/// latched by the driver at the chunk where it passed, dsmc.md eq. 8.5), or else both its
/// ratios are stationary by eq. 2.5b (a fixed-length run, or a cell at the cap whose ratios are
/// stationary with bars wider than the target).
fn cell_stationary(r: &super::sim::SimPoint) -> bool {
    r.stopped.as_deref() == Some("stationary") || (r.tau_tr.stationary && r.tau_rot.stationary)
}

/// Theory classes of the map: no HCS, several positive roots, else the HCS value of
/// T1rot/T2rot in bins (upper limits), so the map also shows where the ratios explode.
pub const CLASSES: [(&str, RGBColor); 8] = [
    ("no HCS in theory", RGBColor(90, 90, 90)),
    ("HCS, several positive roots", palette::ORANGE),
    ("HCS, T1rot/T2rot < 0.1", RGBColor(247, 251, 255)),
    ("0.1 – 1", RGBColor(198, 219, 239)),
    ("1 – 10", RGBColor(107, 174, 214)),
    ("10 – 10³", RGBColor(49, 130, 189)),
    ("10³ – 10⁵", RGBColor(8, 81, 156)),
    ("> 10⁵", RGBColor(8, 48, 107)),
];
const TAU_BINS: [f64; 5] = [0.1, 1.0, 10.0, 1e3, 1e5];

/// Class index of a cell (into [`CLASSES`]).
pub fn class_of(c: &MapCell) -> usize {
    if !c.hcs {
        return 0;
    }
    if c.positive_roots > 1 {
        return 1;
    }
    let t = c.tau_rot.unwrap_or(f64::NAN);
    2 + TAU_BINS
        .iter()
        .position(|&b| t < b)
        .unwrap_or(TAU_BINS.len())
}

/// Deviation bins: upper limits and colours (light to dark), then the special classes.
pub const DEVIATION_BINS: [(f64, &str, RGBColor); 4] = [
    (0.02, "theory vs DSMC < 2 %", RGBColor(199, 233, 192)),
    (0.05, "2 – 5 %", RGBColor(116, 196, 118)),
    (0.15, "5 – 15 %", RGBColor(253, 174, 97)),
    (f64::INFINITY, "> 15 %", RGBColor(215, 48, 39)),
];

/// Deviation class: bin index, or 4 = no HCS in the theory, 5 = DSMC not stationary,
/// 6 = not simulated.
pub fn deviation_class(c: &MapCell) -> usize {
    if c.dsmc_stationary.is_none() {
        return 6;
    }
    if !c.hcs {
        return 4;
    }
    if c.dsmc_stationary == Some(false) {
        return 5;
    }
    match c.deviation() {
        None => 4,
        Some(d) => DEVIATION_BINS.iter().position(|b| d < b.0).unwrap_or(3),
    }
}

/// Sonine deviation class: a bin of [`DEVIATION_BINS`], or 5 = DSMC not stationary,
/// 6 = not simulated / not solved, 7 = the Sonine theory does not converge (no HCS from the
/// Maxwellian branch, or no host HCS), 8 = converged but trust poor (sonine.md §7).
pub fn sonine_class(c: &MapCell) -> usize {
    let Some(s) = &c.sonine else { return 6 };
    if c.dsmc_stationary.is_none() {
        return 6;
    }
    if s.status != "hcs" {
        return 7;
    }
    if s.trust == Some(crate::theory::sonine::Trust::Poor) {
        return 8;
    }
    if c.dsmc_stationary == Some(false) {
        return 5;
    }
    match c.sonine_deviation() {
        None => 7,
        Some(d) => DEVIATION_BINS.iter().position(|b| d < b.0).unwrap_or(3),
    }
}

/// The note of a deviation panel whose grey cells include runs stopped by the until-stationary
/// cap (a cell that did not pass its verdict within the cap is said to be such, not only grey).
fn cap_note(cells: &[MapCell]) -> Option<String> {
    let caps: Vec<f64> = cells
        .iter()
        .filter(|c| c.dsmc_stationary == Some(false) && c.dsmc_stopped.as_deref() == Some("cap"))
        .filter_map(|c| c.dsmc_collisions_per_particle)
        .collect();
    let cap = caps.iter().copied().fold(0.0, f64::max);
    (!caps.is_empty()).then(|| {
        format!(
            "{} cell(s) not stationary by the cap of {cap:.0} collisions per particle",
            caps.len()
        )
    })
}

/// Colours of the Sonine theory's own failure classes.
pub const SONINE_NO_CONVERGENCE: RGBColor = RGBColor(60, 30, 90);
/// Trust poor.
pub const SONINE_POOR: RGBColor = RGBColor(190, 160, 220);

fn rect(c: &MapCell) -> Cell {
    Cell {
        x0: c.beta_range.0,
        x1: c.beta_range.1,
        y0: c.size_range.0,
        y1: c.size_range.1,
    }
}

fn axes(grid_cells: &[MapCell]) -> (Axis, Axis) {
    let b0 = grid_cells
        .iter()
        .map(|c| c.beta_range.0)
        .fold(f64::INFINITY, f64::min);
    let b1 = grid_cells
        .iter()
        .map(|c| c.beta_range.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let (b0, b1) = if b0 < b1 { (b0, b1) } else { (-1.0, 1.0) };
    let lo = grid_cells
        .iter()
        .map(|c| c.size_range.0)
        .fold(f64::INFINITY, f64::min);
    let hi = grid_cells
        .iter()
        .map(|c| c.size_range.1)
        .fold(0.0, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.5, 2.0)
    };
    (
        Axis::linear("β = β22 = β12", (b0, b1)),
        // the mass law of the cells' dimension (disks: (σ1/σ2)², not ³)
        Axis::log(
            format!(
                "σ1/σ2, {}",
                grid_cells
                    .first()
                    .map_or(Dimension::Three, |c| c.dimension)
                    .equal_density_label()
            ),
            (lo, hi),
        ),
    )
}

fn cells_of(cells: &[MapCell], class: impl Fn(&MapCell) -> bool) -> Vec<Cell> {
    cells.iter().filter(|c| class(c)).map(rect).collect()
}

/// The Sonine theory's deviation panel of one alpha.
fn sonine_panel(alpha: f64, cells: &[MapCell]) -> Panel {
    let (x, y) = axes(cells);
    let mut series = Vec::new();
    for (k, (_, name, color)) in DEVIATION_BINS.iter().enumerate() {
        let rects = cells_of(cells, |c| sonine_class(c) == k);
        if !rects.is_empty() {
            series.push(Series::cells(
                name.replace("theory", "Sonine"),
                *color,
                rects,
            ));
        }
    }
    for (k, name, color) in [
        (7, "Sonine: no convergence", SONINE_NO_CONVERGENCE),
        (8, "Sonine: trust poor (|cumulant| > 1)", SONINE_POOR),
        (5, "DSMC not stationary", palette::LIGHT_GREY),
    ] {
        let rects = cells_of(cells, |c| sonine_class(c) == k);
        if !rects.is_empty() {
            series.push(Series::cells(name, color, rects));
        }
    }
    series.push(Series::note("level 2; max over T1tr/T2tr and T1rot/T2rot"));
    series.extend(cap_note(cells).map(Series::note));
    Panel {
        title: format!(
            "{}α = {alpha}: relative deviation Sonine theory vs DSMC",
            disks_prefix(cells)
        ),
        x,
        y,
        series,
        legend: LegendAt::UpperRight,
    }
}

impl MapCell {
    /// max(|Galerkin - DSMC| / DSMC) over tau_tr and tau_rot, at a certified cell only.
    pub fn galerkin_deviation(&self) -> Option<f64> {
        let g = self.galerkin.as_ref()?;
        if g.status != crate::theory::galerkin::PointStatus::Converged {
            return None;
        }
        max_deviation(g.tau_tr, g.tau_rot, self.dsmc_tau_tr, self.dsmc_tau_rot)
    }
}

/// Galerkin deviation class: a bin of [`DEVIATION_BINS`] (certified cells), or 5 = DSMC not
/// stationary, 6 = not simulated / not solved, 7 = failed (no answer at the finest rung),
/// 8 = not converged (an answer the certificate does not certify).
pub fn galerkin_class(c: &MapCell) -> usize {
    let Some(g) = &c.galerkin else { return 6 };
    if c.dsmc_stationary.is_none() {
        return 6;
    }
    match g.status {
        crate::theory::galerkin::PointStatus::Failed => return 7,
        crate::theory::galerkin::PointStatus::NotConverged => return 8,
        crate::theory::galerkin::PointStatus::Converged => {}
    }
    if c.dsmc_stationary == Some(false) {
        return 5;
    }
    match c.galerkin_deviation() {
        None => 7,
        Some(d) => DEVIATION_BINS.iter().position(|b| d < b.0).unwrap_or(3),
    }
}

/// Colour of the cells where the Galerkin theory has no answer.
pub const GALERKIN_FAILED: RGBColor = RGBColor(20, 20, 20);
/// Colour of the cells where it has an answer that is not certified.
pub const GALERKIN_NOT_CONVERGED: RGBColor = RGBColor(140, 90, 30);

/// The Galerkin theory's deviation panel of one alpha, with `notes` (its resolution).
pub fn galerkin_panel(alpha: f64, cells: &[MapCell], notes: &[String]) -> Panel {
    let (x, y) = axes(cells);
    let mut series = Vec::new();
    for (k, (_, name, color)) in DEVIATION_BINS.iter().enumerate() {
        let rects = cells_of(cells, |c| galerkin_class(c) == k);
        if !rects.is_empty() {
            series.push(Series::cells(
                name.replace("theory", "Galerkin (certified)"),
                *color,
                rects,
            ));
        }
    }
    for (k, name, color) in [
        (
            8,
            "Galerkin: not converged (eq. 6.1)",
            GALERKIN_NOT_CONVERGED,
        ),
        (7, "Galerkin: failed (no answer)", GALERKIN_FAILED),
        (5, "DSMC not stationary", palette::LIGHT_GREY),
    ] {
        let rects = cells_of(cells, |c| galerkin_class(c) == k);
        if !rects.is_empty() {
            series.push(Series::cells(name, color, rects));
        }
    }
    series.extend(notes.iter().map(Series::note));
    series.extend(cap_note(cells).map(Series::note));
    Panel {
        title: format!(
            "{}α = {alpha}: relative deviation Galerkin theory vs DSMC",
            disks_prefix(cells)
        ),
        x,
        y,
        series,
        legend: LegendAt::UpperRight,
    }
}

/// `disks (κ = 1/2, m1/m2 = (σ1/σ2)²): ` for a map of disks, nothing for spheres.
fn disks_prefix(cells: &[MapCell]) -> &'static str {
    match cells.first().map(|c| c.dimension) {
        Some(Dimension::Two) => "disks (κ = 1/2, m1/m2 = (σ1/σ2)²): ",
        _ => "",
    }
}

/// Render: per alpha, the theory classes (top), the Maxwellian deviation map and, where the
/// cells carry the Sonine theory, the Sonine deviation map.
pub fn figure(theory: &[(f64, Vec<MapCell>)], deviation: &[(f64, Vec<MapCell>)]) -> Figure {
    figure_with(theory, deviation, true)
}

/// As [`figure`]; `maxwellian = false` leaves the Maxwellian deviation panels out.
pub fn figure_with(
    theory: &[(f64, Vec<MapCell>)],
    deviation: &[(f64, Vec<MapCell>)],
    maxwellian: bool,
) -> Figure {
    figure_galerkin(theory, deviation, maxwellian, None)
}

/// As [`figure_with`], and where the cells carry the Galerkin theory, its deviation panels
/// after the Sonine ones, with `galerkin` as their notes (its resolution).
pub fn figure_galerkin(
    theory: &[(f64, Vec<MapCell>)],
    deviation: &[(f64, Vec<MapCell>)],
    maxwellian: bool,
    galerkin: Option<&[String]>,
) -> Figure {
    let mut panels = Vec::new();
    for (alpha, cells) in theory {
        let (x, y) = axes(cells);
        let mut series = Vec::new();
        for (k, (name, color)) in CLASSES.iter().enumerate() {
            let rects: Vec<Cell> = cells
                .iter()
                .filter(|c| class_of(c) == k)
                .map(rect)
                .collect();
            if !rects.is_empty() {
                series.push(Series::cells(*name, *color, rects));
            }
        }
        panels.push(Panel {
            title: format!(
                "{}theory, α = {alpha}: impurity HCS and its T1rot/T2rot",
                disks_prefix(cells)
            ),
            x,
            y,
            series,
            legend: LegendAt::UpperRight,
        });
    }
    for (alpha, cells) in deviation.iter().filter(|_| maxwellian) {
        let (x, y) = axes(cells);
        let mut series = Vec::new();
        for (k, (_, name, color)) in DEVIATION_BINS.iter().enumerate() {
            let rects: Vec<Cell> = cells
                .iter()
                .filter(|c| deviation_class(c) == k)
                .map(rect)
                .collect();
            if !rects.is_empty() {
                series.push(Series::cells(*name, *color, rects));
            }
        }
        for (k, name, color) in [
            (4, "no HCS in theory", CLASSES[0].1),
            (5, "DSMC not stationary", palette::LIGHT_GREY),
        ] {
            let rects: Vec<Cell> = cells
                .iter()
                .filter(|c| deviation_class(c) == k)
                .map(rect)
                .collect();
            if !rects.is_empty() {
                series.push(Series::cells(name, color, rects));
            }
        }
        series.push(Series::note("max over T1tr/T2tr and T1rot/T2rot"));
        series.extend(cap_note(cells).map(Series::note));
        panels.push(Panel {
            title: format!(
                "{}α = {alpha}: relative deviation Maxwellian theory vs DSMC",
                disks_prefix(cells)
            ),
            x,
            y,
            series,
            legend: LegendAt::UpperRight,
        });
    }
    for (alpha, cells) in deviation {
        if cells.iter().any(|c| c.sonine.is_some()) {
            panels.push(sonine_panel(*alpha, cells));
        }
    }
    for (alpha, cells) in deviation {
        if let (Some(l), true) = (galerkin, cells.iter().any(|c| c.galerkin.is_some())) {
            panels.push(galerkin_panel(*alpha, cells, l));
        }
    }
    let columns = theory.len().max(deviation.len()).max(1);
    Figure {
        panels,
        columns,
        panel_size: (820, 500),
    }
}

/// CSV of all cells (theory map and deviation map, marked by `grid`).
pub fn to_csv(
    theory: &[(f64, Vec<MapCell>)],
    deviation: &[(f64, Vec<MapCell>)],
    provenance: serde_json::Value,
) -> Csv {
    // the Galerkin columns only when a cell carries the Galerkin theory (default CSV unchanged)
    let galerkin = deviation
        .iter()
        .any(|(_, cells)| cells.iter().any(|c| c.galerkin.is_some()));
    let mut columns = vec![
        "grid",
        "alpha",
        "beta",
        "size_ratio",
        "hcs",
        "positive_roots",
        "tau_tr",
        "tau_rot",
        "dsmc_tau_tr",
        "dsmc_tau_tr_stderr",
        "dsmc_tau_rot",
        "dsmc_tau_rot_stderr",
        "dsmc_stationary",
        "dsmc_stopped",
        "dsmc_collisions_per_particle",
        "deviation",
        "sonine_status",
        "sonine_trust",
        "sonine_tau_tr",
        "sonine_tau_rot",
        "sonine_deviation",
    ];
    if galerkin {
        columns.extend(GALERKIN_CSV_COLUMNS);
    }
    let mut c = Csv::new(provenance, &columns);
    for (grid, maps) in [("theory", theory), ("coarse", deviation)] {
        for (_, cells) in maps {
            for m in cells {
                let mut row = vec![
                    grid.into(),
                    num(m.alpha),
                    num(m.beta),
                    num(m.size_ratio),
                    m.hcs.to_string(),
                    m.positive_roots.to_string(),
                    opt(m.tau_tr),
                    opt(m.tau_rot),
                    opt(m.dsmc_tau_tr.map(|v| v.0)),
                    opt(m.dsmc_tau_tr.map(|v| v.1)),
                    opt(m.dsmc_tau_rot.map(|v| v.0)),
                    opt(m.dsmc_tau_rot.map(|v| v.1)),
                    flag(m.dsmc_stationary),
                    m.dsmc_stopped.clone().unwrap_or_default(),
                    opt(m.dsmc_collisions_per_particle),
                    opt(m.deviation()),
                    m.sonine.as_ref().map_or("", |s| s.status).into(),
                    m.sonine
                        .as_ref()
                        .and_then(|s| s.trust)
                        .map_or("", |t| t.as_str())
                        .into(),
                    opt(m.sonine.as_ref().and_then(|s| s.tau_tr)),
                    opt(m.sonine.as_ref().and_then(|s| s.tau_rot)),
                    opt(m.sonine_deviation()),
                ];
                if galerkin {
                    row.extend(galerkin_csv_fields(m));
                }
                c.push(row);
            }
        }
    }
    c
}

/// The Galerkin columns of the map's CSV (after the Sonine ones), present only when the
/// cells carry the Galerkin theory (so the default CSV is unchanged).
pub const GALERKIN_CSV_COLUMNS: [&str; 6] = [
    "galerkin_status",
    "galerkin_change",
    "galerkin_change_in",
    "galerkin_tau_tr",
    "galerkin_tau_rot",
    "galerkin_deviation",
];

/// The Galerkin fields of one cell ([`GALERKIN_CSV_COLUMNS`]; empty where not solved).
pub fn galerkin_csv_fields(m: &MapCell) -> Vec<String> {
    let g = m.galerkin.as_ref();
    vec![
        g.map_or("", |g| g.status.as_str()).into(),
        opt(g.and_then(|g| g.change)),
        g.and_then(|g| g.change_in).unwrap_or("").into(),
        opt(g.and_then(|g| g.tau_tr)),
        opt(g.and_then(|g| g.tau_rot)),
        opt(m.galerkin_deviation()),
    ]
}
