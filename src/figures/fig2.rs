//! fig2a / fig2b — the seed paper's comparison: T1tr/T2tr and T1rot/T2rot against
//! sigma1/sigma2 for equal-density impurities (m1/m2 = (sigma1/sigma2)^3), kappa1 = kappa2 = 2/5,
//! beta22 = beta12 = -0.5, alpha22 = alpha12 = 0.9 (a) or 0.7 (b).
//!
//! Theory (derivations/impurity-hcs.md §5: the physical branch) as lines, DSMC filled and MD
//! (tracer MD at volume fractions 0.02 and 0.005, or 0.02 and 0.001 in the runaway region
//! [`RunawayPacking`], extrapolated to zero density, md.md §9.7, §9.9f) open
//! symbols with one-standard-error bars; non-stationary runs as grey
//! crosses. The ratios grow very fast with the impurity's size, so the ratio axis is
//! logarithmic; sizes where the theory has no HCS are shaded.

use super::chart::{auto_range, palette, y_extent, Axis, Cell, Figure, LegendAt, Panel, Series};
use super::curves::{
    galerkin_not_converged, galerkin_series, sim_series, sonine_has_no_answer, sonine_series,
    theory_series, Curves,
};
use super::sim::{RunSize, SimPoint, SimRequest, Simulator, Source, Value};
use crate::model::{Dimension, ImpurityParams, ImpurityProblem};
use crate::theory::impurity_hcs;
use crate::Result;

/// Quantities of this figure.
pub const QUANTITIES: [&str; 2] = ["tau_tr", "tau_rot"];

/// Per-point run records of the simulations (CSV only, not drawn): the run length reached in
/// collisions per host particle, the CPU seconds it took and the measured relaxation time of
/// the slower ratio (collisions per host particle). An MD point extrapolated to zero density
/// records its two packings' lengths and CPU seconds added, the longer relaxation time.
pub const RUN_RECORDS: [&str; 3] = ["collisions_per_particle", "cpu_seconds", "relaxation_time"];

/// Every quantity of the CSV (the drawn ratios, then the run records).
pub const CSV_QUANTITIES: [&str; 5] = [
    "tau_tr",
    "tau_rot",
    "collisions_per_particle",
    "cpu_seconds",
    "relaxation_time",
];

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig2Spec {
    /// alpha22 = alpha12.
    pub alpha: f64,
    /// Sizes sigma1/sigma2 of the theory line.
    pub theory_sizes: Vec<f64>,
    /// Sizes of the DSMC points.
    pub sim_sizes: Vec<f64>,
    /// Sizes of the MD points (MD is slower: usually a subset).
    pub md_sizes: Vec<f64>,
    /// DSMC run size (None: no DSMC).
    pub dsmc: Option<RunSize>,
    /// MD run size (None: no MD).
    pub md: Option<RunSize>,
    /// Run each simulation until stationary with this relative standard error (the run sizes'
    /// `collisions_per_particle` then being the cap); None: fixed lengths.
    pub until_stationary: Option<f64>,
    /// Also draw the Sonine theory (derivations/sonine.md), level 2.
    pub sonine: bool,
    /// Tracer MD at two volume fractions, extrapolated to phi -> 0 (md.md §9.7); None: one
    /// run at the MD runner's packing.
    pub md_packings: Option<(f64, f64)>,
    /// The runaway region's lower packing (md.md §9.9e): from `from_size_ratio` up, the MD
    /// point's second packing is `low_packing` instead of `md_packings.1`; None: the same
    /// packings at every size.
    pub md_runaway: Option<RunawayPacking>,
    /// Spheres (the seed paper's) or disks (kappa 1/2, m1/m2 = (sigma1/sigma2)^2).
    pub dimension: Dimension,
}

/// Where tau_rot(phi) stops being linear (md.md §9.9e): near the rotational runaway it bends
/// below phi ~ 0.0025, so the line of eq. 9.7 must reach down to `low_packing` there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunawayPacking {
    /// The smallest sigma1/sigma2 of the runaway region.
    pub from_size_ratio: f64,
    /// The lower of the two packings there (the upper stays `md_packings.0`).
    pub low_packing: f64,
}

impl Fig2Spec {
    /// The two packings of the MD point at `size_ratio` ([`Fig2Spec::md_packings`], with the
    /// lower one moved down in the runaway region, [`Fig2Spec::md_runaway`]).
    pub fn md_packings_at(&self, size_ratio: f64) -> Option<(f64, f64)> {
        let (hi, lo) = self.md_packings?;
        Some(match self.md_runaway {
            Some(r) if size_ratio >= r.from_size_ratio => (hi, r.low_packing),
            _ => (hi, lo),
        })
    }
}

/// The fig2 problem: equal-density impurity of size `size_ratio`, kappa = 2/5, beta = -0.5.
pub fn scene(alpha: f64, size_ratio: f64) -> Result<ImpurityProblem> {
    scene_in(Dimension::Three, alpha, size_ratio)
}

/// [`scene`] for disks or spheres: kappa the dimension's default (1/2 uniform disk, 2/5 uniform
/// sphere), m1/m2 = (sigma1/sigma2)^d_t (equal areal or volume density), beta = -0.5.
pub fn scene_in(dim: Dimension, alpha: f64, size_ratio: f64) -> Result<ImpurityProblem> {
    ImpurityParams {
        alpha22: alpha,
        alpha12: alpha,
        mass_ratio: size_ratio.powi(dim.equal_density_exponent()),
        size_ratio,
        ..ImpurityParams::paper_scene_in(dim)
    }
    .build()
}

/// The material of the figure's scenes, for titles.
pub fn material(dim: Dimension) -> &'static str {
    match dim {
        Dimension::Three => "κ = 2/5, m1/m2 = (σ1/σ2)³",
        Dimension::Two => "disks, κ = 1/2, m1/m2 = (σ1/σ2)²",
    }
}

/// `n` points from `a` to `b`, evenly spaced in log.
pub fn log_grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![a];
    }
    (0..n)
        .map(|k| a * (b / a).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// Compute the data (theory always; DSMC/MD when given a simulator and a run size).
pub fn compute(
    spec: &Fig2Spec,
    dsmc: Option<&dyn Simulator>,
    md: Option<&dyn Simulator>,
    quiet: bool,
) -> Result<Curves> {
    let mut data = Curves::new("size_ratio");
    for &s in &spec.theory_sizes {
        let h = impurity_hcs(&scene_in(spec.dimension, spec.alpha, s)?);
        data.theory(s, "tau_tr", h.tau_tr());
        data.theory(s, "tau_rot", h.tau_rot());
    }
    if spec.sonine {
        sonine_rows(&mut data, spec)?;
    }
    let (dsmc_points, md_points) = simulate(spec, dsmc, md, quiet)?;
    for (points, sizes) in [(dsmc_points, &spec.sim_sizes), (md_points, &spec.md_sizes)] {
        for (&s, r) in sizes.iter().zip(points) {
            data.sim(s, r.source, "tau_tr", r.tau_tr);
            data.sim(s, r.source, "tau_rot", r.tau_rot);
            let stationary = r.tau_tr.stationary && r.tau_rot.stationary;
            for (q, v) in RUN_RECORDS.iter().zip([
                r.collisions_per_particle,
                r.cpu_seconds,
                r.relaxation_time,
            ]) {
                data.sim(
                    s,
                    r.source,
                    q,
                    Value {
                        mean: v,
                        stderr: 0.0,
                        stationary,
                    },
                );
            }
        }
    }
    Ok(data)
}

/// The provenance record of the runaway packings (md.md §9.9f): the region's lower bound, its
/// pair of packings and the MD sizes that ran at it (so the CSV says which points its
/// `md.packings_extrapolated_to_zero` pair is not for; `[]` in --quick, whose MD sizes all lie
/// below the region); null without a runaway region (disks) or extrapolated MD.
pub fn runaway_json(spec: &Fig2Spec) -> serde_json::Value {
    match (spec.md_packings, spec.md_runaway) {
        (Some(base), Some(r)) => {
            let at: Vec<f64> = spec
                .md_sizes
                .iter()
                .copied()
                .filter(|&s| spec.md_packings_at(s) != Some(base))
                .collect();
            serde_json::json!({"from_size_ratio": r.from_size_ratio,
                "packings": [base.0, r.low_packing], "md_sizes": at})
        }
        _ => serde_json::Value::Null,
    }
}

/// Tracers of fig2's MD points lighter than the host, per host (the heavier keep the run
/// size's tracers). A light tracer is fast (thermal speed sqrt(tau_tr m2/m1) times the host's),
/// so at N1 = N2 its collisions and cell crossings are most of the events (sigma1/sigma2 = 0.3,
/// phi 0.02: 3.0e6 of the 4.4e6 collisions), while the run's length is set by the host: theta's
/// 100 correlation times (observables.md 2.7), the same with any number of tracers, which
/// never act back. With N1 = N2/4 the events fall x0.43 (0.02) and x0.42 (0.005) at 0.3, the
/// same length, the ratios within their error bars (0.26 % and 0.50 % for tau_tr, tau_rot
/// against 0.12 % and 0.41 %; md.md §9.9). Heavy tracers are slow and cheap per particle, and
/// their tau_rot error sets the length: there fewer tracers lengthen the run (1.25 at
/// alpha 0.7: 7929 collisions per particle at N1 = 500, close to the cap).
pub const MD_LIGHT_TRACERS_PER_HOST: f64 = 0.25;

/// The MD run size of a fig2 point of `problem` (see [`MD_LIGHT_TRACERS_PER_HOST`]): spheres
/// only. For disks the host does not set the length everywhere: fig2b-2d's MD point at
/// sigma1/sigma2 0.7 (m1/m2 0.49), stationary at N1 = N2 after 4826 collisions per particle,
/// reached its cap at N1 = N2/4 (6048, tau_rot's relaxation time 8.3 -> 11.6; `figure all
/// --dimension 2` on the merged main, md.md §9.9), so disks keep the run size's tracers.
pub fn md_point_size(size: RunSize, problem: &ImpurityProblem) -> RunSize {
    if problem.mass_ratio() < 1.0 && problem.dimension == crate::model::Dimension::Three {
        let light = (MD_LIGHT_TRACERS_PER_HOST * size.hosts as f64).round() as usize;
        RunSize {
            impurities: size.impurities.min(light.max(1)),
            ..size
        }
    } else {
        size
    }
}

/// One unit of a panel's simulation work: a point of one method, or (DSMC at fixed length)
/// the panel's sizes as tracer species of one host (dsmc.md §8.3).
pub struct Task<'a> {
    sim: &'a dyn Simulator,
    /// The scenes, in size order (one, or the shared panel's).
    problems: Vec<ImpurityProblem>,
    request: SimRequest,
}

impl Task<'_> {
    /// Run it: one point per scene.
    fn run(&self) -> Result<Vec<SimPoint>> {
        match self.problems.as_slice() {
            [p] => Ok(vec![self.sim.run(p, &self.request)?]),
            ps => self.sim.run_shared(ps, &self.request),
        }
    }

    /// A guess of the task's cost, only to start the long tasks first
    /// ([`super::sim::longest_first`]; the results do not depend on it): particles times a
    /// method factor (tracer MD's events cost ~25 DSMC collisions, dsmc.md §8.4, md.md §8.1)
    /// times the packings (each by (0.01/phi)^0.7: an MD collision per particle cost 7.0, 18.9
    /// and 33 ms at phi 0.01, 0.0025 and 0.001, md.md §9.9e), times 1 + sqrt(m1/m2) for the
    /// longer runs of heavy impurities (fig2's measured lengths: 338 collisions per particle at
    /// sigma1/sigma2 0.3 to 5783 at 1.5).
    fn cost(&self) -> f64 {
        let size = &self.request.size;
        let by_packing = |phi: f64| (0.01 / phi).powf(0.7);
        let method = match self.sim.source() {
            Source::Md => {
                25.0 * match self.request.md_packings {
                    Some((a, b)) => by_packing(a) + by_packing(b),
                    None => 1.0,
                }
            }
            _ => size.replicas.max(1) as f64,
        };
        let particles = (size.hosts + size.impurities) as f64;
        self.problems
            .iter()
            .map(|p| method * particles * (1.0 + p.mass_ratio().sqrt()))
            .sum()
    }
}

/// The simulation tasks of `spec`: the DSMC points (or the one shared DSMC run of a
/// fixed-length panel: dsmc.md §8.3, half the CPU of separate runs at the same error bars;
/// until stationary the slowest size would set the length of all, so those stay separate
/// runs), then the MD points; each with the request `compute` makes.
pub fn tasks<'a>(
    spec: &Fig2Spec,
    dsmc: Option<&'a dyn Simulator>,
    md: Option<&'a dyn Simulator>,
) -> Result<Vec<Task<'a>>> {
    let mut out = Vec::new();
    for (sim, size, sizes) in [
        (dsmc, spec.dsmc, &spec.sim_sizes),
        (md, spec.md, &spec.md_sizes),
    ] {
        let (Some(sim), Some(size)) = (sim, size) else {
            continue;
        };
        if sizes.is_empty() {
            continue;
        }
        let problems = sizes
            .iter()
            .map(|&s| scene_in(spec.dimension, spec.alpha, s))
            .collect::<Result<Vec<_>>>()?;
        let request = |p: &ImpurityProblem| SimRequest {
            size: match (sim.source(), spec.until_stationary) {
                (Source::Md, Some(_)) => md_point_size(size, p),
                _ => size,
            },
            keep_series: false,
            initial: Some(super::sim::hcs_start(p)),
            until_stationary: spec.until_stationary,
            md_packings: match sim.source() {
                Source::Md => spec.md_packings_at(p.size_ratio()),
                _ => None,
            },
        };
        if sim.source() != Source::Md && spec.until_stationary.is_none() {
            out.push(Task {
                sim,
                request: request(&problems[0]),
                problems,
            });
        } else {
            out.extend(problems.into_iter().map(|p| Task {
                sim,
                request: request(&p),
                problems: vec![p],
            }));
        }
    }
    Ok(out)
}

/// Run `tasks` side by side, longest first ([`super::sim::longest_first`]): each is seeded, so
/// the results (in the tasks' order, one point per scene) depend neither on the order nor on
/// the thread count.
pub fn run_tasks(tasks: &[Task<'_>], quiet: bool) -> Result<Vec<Vec<SimPoint>>> {
    let n: usize = tasks.iter().map(|t| t.problems.len()).sum();
    let pb = crate::io::progress_bar(n as u64, "fig2 runs", quiet);
    let r = super::sim::longest_first(tasks, Task::cost, |t| {
        let r = t.run();
        pb.inc(t.problems.len() as u64);
        r
    });
    pb.finish_and_clear();
    r
}

/// Run the DSMC and MD points of `spec` in one pool (both methods side by side): the DSMC
/// points in `sim_sizes` order, the MD points in `md_sizes` order.
fn simulate(
    spec: &Fig2Spec,
    dsmc: Option<&dyn Simulator>,
    md: Option<&dyn Simulator>,
    quiet: bool,
) -> Result<(Vec<SimPoint>, Vec<SimPoint>)> {
    let tasks = tasks(spec, dsmc, md)?;
    let done = run_tasks(&tasks, quiet)?;
    let (mut d, mut m) = (Vec::new(), Vec::new());
    for (t, points) in tasks.iter().zip(done) {
        match t.sim.source() {
            Source::Md => m.extend(points),
            _ => d.extend(points),
        }
    }
    Ok((d, m))
}

/// The Sonine theory's ratios along the theory sizes (level 2; the host is solved once, the
/// impurity's table comes from the mass-symbolic table, sonine.md §9.1). Sizes where the expansion has no converged HCS, or
/// where its own trust flag says `poor`, are left as gaps (sonine.md §7).
fn sonine_rows(data: &mut Curves, spec: &Fig2Spec) -> Result<()> {
    use crate::theory::sonine::{self, Level, SonineImpurityState, Trust};
    let base = scene_in(spec.dimension, spec.alpha, 1.0)?;
    // host solved once, the pair's table interpolated in the mass ratio (sonine.md §9.1)
    let cache = sonine::SweepCache::new(&base, Level::Quadratic, true, false, true);
    let rows: Vec<(f64, Option<(f64, f64)>)> = {
        use rayon::prelude::*;
        spec.theory_sizes
            .par_iter()
            .map(|&s| {
                let p = scene_in(spec.dimension, spec.alpha, s)?;
                let h = cache.point(&p);
                let v = match &h.impurity {
                    SonineImpurityState::Hcs(i) if i.trust != Trust::Poor => {
                        Some((i.tau_tr, i.tau_rot))
                    }
                    _ => None,
                };
                Ok((s, v))
            })
            .collect::<Result<_>>()?
    };
    for (s, v) in rows {
        data.sonine(s, "tau_tr", v.map(|v| v.0));
        data.sonine(s, "tau_rot", v.map(|v| v.1));
    }
    Ok(())
}

/// The Galerkin theory's ratios along the theory sizes with each point's certificate
/// (galerkin.md §6: the host ladder solved once, each size's impurity on it; `ladder` coarse,
/// fine), solved as a line in blocks of `LINE_BLOCK` sizes (§16, eq. 16.1). 3D only.
pub fn galerkin_rows(
    data: &mut Curves,
    spec: &Fig2Spec,
    ladder: &[crate::theory::galerkin::Resolution; 2],
) -> Result<()> {
    use crate::theory::galerkin::convergence::line_points;
    use crate::theory::galerkin::{HostLadder, PointStatus};
    let hosts = HostLadder::solve(&scene_in(spec.dimension, spec.alpha, 1.0)?, ladder)?;
    let problems: Vec<ImpurityProblem> = spec
        .theory_sizes
        .iter()
        .map(|&s| scene_in(spec.dimension, spec.alpha, s))
        .collect::<Result<_>>()?;
    let points = line_points(ladder, &hosts, &problems)?;
    let rows = spec.theory_sizes.iter().zip(points.iter().map(|(g, _)| g));
    for (&s, g) in rows {
        let f = g.finest();
        let ok = g.status() == PointStatus::Converged;
        data.galerkin(s, "tau_tr", f.tau_tr, ok);
        data.galerkin(s, "tau_rot", f.tau_rot, ok);
    }
    Ok(())
}

/// The legend's note on the Galerkin sizes left out (not certified, galerkin.md eq. 6.1), or
/// None: their runs of consecutive sizes, "σ1/σ2 1.82 to 1.86 (3) and 2.51 to 3.00 (18)", so
/// the certified sizes between them, which are drawn, are not read as left out (the note said
/// "21 sizes ..., σ1/σ2 1.82 to 3.00" of fig2b, whose 1.88-2.49 are certified); more than
/// three runs: "N of the M sizes between σ1/σ2 A and B".
pub fn galerkin_note(data: &Curves) -> Option<String> {
    let rows = data.select(Source::Galerkin, QUANTITIES[0]);
    let left_out = galerkin_not_converged(data, QUANTITIES[0]);
    if left_out.is_empty() {
        return None;
    }
    // runs of consecutive rows (in the line's order) that are left out: (first, last, count)
    let mut runs: Vec<(f64, f64, usize)> = Vec::new();
    let mut open = false;
    for r in &rows {
        if left_out.contains(&r.x) {
            match runs.last_mut() {
                Some(run) if open => {
                    run.1 = r.x;
                    run.2 += 1;
                }
                _ => runs.push((r.x, r.x, 1)),
            }
            open = true;
        } else {
            open = false;
        }
    }
    let n = left_out.len();
    let head = format!(
        "Galerkin theory: {} not converged (galerkin.md eq. 6.1), left out",
        crate::io::format::count(n, "size")
    );
    let run_text = |&(a, b, k): &(f64, f64, usize)| {
        if k == 1 {
            format!("{a:.2}")
        } else {
            format!("{a:.2} to {b:.2} ({k})")
        }
    };
    Some(match runs.as_slice() {
        [] => head,
        [one] if one.2 == 1 => format!("{head}: σ1/σ2 {}", run_text(one)),
        [one] => format!("{head}: σ1/σ2 {:.2} to {:.2}", one.0, one.1),
        few if few.len() <= 3 => {
            let parts: Vec<String> = few.iter().map(run_text).collect();
            let text = match parts.as_slice() {
                [a, b] => format!("{a} and {b}"),
                [a, b, c] => format!("{a}, {b} and {c}"),
                _ => parts.join(", "),
            };
            format!("{head}: σ1/σ2 {text}")
        }
        many => {
            let (lo, hi) = (many[0].0, many[many.len() - 1].1);
            let between = rows.iter().filter(|r| r.x >= lo && r.x <= hi).count();
            format!(
                "Galerkin theory: {n} of the {between} sizes between σ1/σ2 {lo:.2} and {hi:.2} not converged (galerkin.md eq. 6.1), left out"
            )
        }
    })
}

/// Ranges of sizes where the theory has no HCS (from the theory rows of `tau_tr`).
pub fn no_hcs_ranges(data: &Curves) -> Vec<(f64, f64)> {
    let rows = data.select(super::sim::Source::Theory, "tau_tr");
    let n = rows.len();
    let missing = |k: usize| !rows[k].value.is_finite();
    // each sampled size stands for the interval half-way to its neighbours
    let left = |k: usize| {
        if k > 0 {
            0.5 * (rows[k - 1].x + rows[k].x)
        } else {
            rows[k].x
        }
    };
    let right = |k: usize| {
        if k + 1 < n {
            0.5 * (rows[k + 1].x + rows[k].x)
        } else {
            rows[k].x
        }
    };
    let mut out = Vec::new();
    let mut k = 0;
    while k < n {
        if missing(k) {
            let i = k;
            while k < n && missing(k) {
                k += 1;
            }
            out.push((left(i), right(k - 1)));
        } else {
            k += 1;
        }
    }
    out
}

/// Render: one panel, log ratio axis.
pub fn figure(data: &Curves, alpha: f64, panel_name: &str) -> Figure {
    figure_in(Dimension::Three, data, alpha, panel_name)
}

/// [`figure`] for disks or spheres (the title names the material).
pub fn figure_in(dim: Dimension, data: &Curves, alpha: f64, panel_name: &str) -> Figure {
    let mut series: Vec<Series> = Vec::new();
    let colors = [palette::BLUE, palette::RED];
    let labels = ["T1tr/T2tr", "T1rot/T2rot"];
    for k in 0..2 {
        // no Maxwellian rows: `figure --theory sonine`
        if !data.select(Source::Theory, QUANTITIES[k]).is_empty() {
            series.push(theory_series(
                data,
                QUANTITIES[k],
                &format!("{} Maxwellian", labels[k]),
                colors[k],
                false,
            ));
        }
        series.extend(sonine_series(data, QUANTITIES[k], labels[k], colors[k]));
        series.extend(galerkin_series(
            data,
            QUANTITIES[k],
            labels[k],
            [palette::SKY, palette::ORANGE][k],
        ));
    }
    for src in [super::sim::Source::Dsmc, super::sim::Source::Md] {
        for k in 0..2 {
            series.extend(sim_series(data, src, QUANTITIES[k], labels[k], colors[k]));
        }
    }
    let y_range = auto_range(y_extent(&series), true);
    let x_range = auto_range(data.rows.iter().map(|r| r.x), false);
    let gaps = no_hcs_ranges(data);
    if !gaps.is_empty() {
        let cells = gaps
            .iter()
            .map(|&(a, b)| Cell {
                x0: a,
                x1: b,
                y0: y_range.0,
                y1: y_range.1,
            })
            .collect();
        let from = gaps.iter().map(|g| g.0).fold(f64::INFINITY, f64::min);
        series.insert(
            0,
            Series::cells(
                format!("no HCS in theory (σ1/σ2 > {from:.2})"),
                palette::LIGHT_GREY,
                cells,
            ),
        );
    }
    if QUANTITIES.iter().any(|q| sonine_has_no_answer(data, q)) {
        series.push(Series::note(format!(
            "Sonine theory: no converged, trusted HCS at α = {alpha} (sonine.md §7)"
        )));
    }
    if let Some(note) = galerkin_note(data) {
        series.push(Series::note(note));
    }
    for n in &data.notes {
        series.push(Series::note(n.clone()));
    }
    Figure {
        panels: vec![Panel {
            title: format!("{panel_name}: α = {alpha}, β = −0.5, {}", material(dim)),
            x: Axis::linear("σ1/σ2", x_range),
            y: Axis::log("temperature ratio", y_range),
            series,
            legend: LegendAt::UpperLeft,
        }],
        columns: 1,
        panel_size: (720, 520),
    }
}
