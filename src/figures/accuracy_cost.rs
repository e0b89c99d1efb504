//! accuracy-vs-cost — for one scene, the relative error of T1tr/T2tr and T1rot/T2rot against CPU
//! seconds (log-log) for DSMC and MD as their sizes and run lengths vary, with the theory's cost
//! per point and its deviation from converged DSMC marked.
//!
//! "Relative error" of a run is `|estimate - reference| / reference`, the reference being the
//! largest ("converged") DSMC run; its error bar is the run's own standard error over the
//! reference. Each theory's point (Maxwellian; Sonine, derivations/sonine.md level 2) sits at
//! its measured cost per evaluation ([`cost_per_call`]: wall seconds per call of the whole
//! point, tables derived inside, averaged over repeated calls) at its deviation from the
//! reference; a dashed line carries that level across the chart.

use super::chart::{palette, Axis, Figure, LegendAt, Mark, Panel, Point, Series, Shape};
use super::sim::{RunSize, SimRequest, Simulator, Source, Value};
use super::table::{num, Csv};
use crate::model::ImpurityProblem;
use crate::theory::impurity_hcs;
use crate::Result;
use std::time::Instant;

/// One point of the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct CostRow {
    /// Method.
    pub source: Source,
    /// `reference` for the converged DSMC run, `run` otherwise.
    pub role: &'static str,
    /// Host particles (0 for the theory).
    pub hosts: usize,
    /// Collisions per host particle (0 for the theory).
    pub collisions_per_particle: f64,
    /// Replicas (DSMC).
    pub replicas: usize,
    /// CPU seconds for this point.
    pub cpu_seconds: f64,
    /// T1tr/T2tr.
    pub tau_tr: Value,
    /// T1rot/T2rot.
    pub tau_rot: Value,
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct CostSpec {
    /// The scene.
    pub problem: ImpurityProblem,
    /// DSMC runs (the last one, the largest, is the reference).
    pub dsmc: Vec<RunSize>,
    /// MD runs.
    pub md: Vec<RunSize>,
    /// Which theories get a point (`figure --theory`).
    pub theory: super::theories::FigureTheory,
}

/// Mean seconds per call of `f`, over at least `min_calls` calls and `min_seconds`.
pub fn cost_per_call<T>(mut f: impl FnMut() -> T, min_calls: u64, min_seconds: f64) -> f64 {
    let t0 = Instant::now();
    let mut calls = 0u64;
    while calls < min_calls || t0.elapsed().as_secs_f64() < min_seconds {
        std::hint::black_box(f());
        calls += 1;
    }
    t0.elapsed().as_secs_f64() / calls as f64
}

/// Measured theory cost: mean seconds per `impurity_hcs` call over at least `min_seconds`.
pub fn theory_cost(problem: &ImpurityProblem, min_seconds: f64) -> f64 {
    cost_per_call(
        || impurity_hcs(std::hint::black_box(problem)),
        10,
        min_seconds,
    )
}

/// Measured Sonine cost: mean seconds per whole Sonine point (host and impurity tables derived,
/// both solved: `sonine_hcs`, level 2), over at least 3 calls and `min_seconds`.
pub fn sonine_cost(problem: &ImpurityProblem, min_seconds: f64) -> f64 {
    use crate::theory::sonine::{sonine_hcs, Level};
    cost_per_call(
        || sonine_hcs(std::hint::black_box(problem), Level::Quadratic),
        3,
        min_seconds,
    )
}

/// Measured Sonine cost of one point of a sweep (sonine.md §9): the host solved once and the
/// pair's table cached ([`crate::theory::sonine::SweepCache`], level 2), each call solving the
/// impurity by the reduced route, as `sweep --theory sonine` does from its second point on.
pub fn sonine_sweep_cost(problem: &ImpurityProblem, min_seconds: f64) -> f64 {
    use crate::theory::sonine::{Level, SweepCache};
    let cache = SweepCache::new(problem, Level::Quadratic, true, true, false);
    cost_per_call(
        || cache.point(std::hint::black_box(problem)),
        10,
        min_seconds,
    )
}

fn exact(v: Option<f64>) -> Value {
    Value {
        mean: v.unwrap_or(f64::NAN),
        stderr: 0.0,
        stationary: true,
    }
}

/// The orientation levels E of the Galerkin rows (galerkin.md §8): every level the theory
/// offers, each with its one-point and sweep-point rows.
pub const GALERKIN_LEVELS: [usize; 2] = [0, 1];

/// The role of a Galerkin row at level `e` (`run`, `sweep point` at E = 0; with ` (E = 1)`).
pub fn galerkin_role(sweep: bool, e: usize) -> &'static str {
    match (sweep, e) {
        (false, 0) => "run",
        (true, 0) => "sweep point",
        (false, _) => "run (E = 1)",
        (true, _) => "sweep point (E = 1)",
    }
}

/// The theory rows: Maxwellian and/or Sonine, each at its cost per point, and the Galerkin
/// theory at every level of [`GALERKIN_LEVELS`].
pub fn theory_rows(
    problem: &ImpurityProblem,
    theory: super::theories::FigureTheory,
) -> Vec<CostRow> {
    theory_rows_at(problem, theory, &GALERKIN_LEVELS)
}

/// As [`theory_rows`], the Galerkin theory at the levels `galerkin_levels` only.
pub fn theory_rows_at(
    problem: &ImpurityProblem,
    theory: super::theories::FigureTheory,
    galerkin_levels: &[usize],
) -> Vec<CostRow> {
    let row = |source, cpu_seconds, tau_tr, tau_rot| CostRow {
        source,
        role: "run",
        hosts: 0,
        collisions_per_particle: 0.0,
        replicas: 0,
        cpu_seconds,
        tau_tr: exact(tau_tr),
        tau_rot: exact(tau_rot),
    };
    let mut rows = Vec::new();
    if theory.maxwellian() {
        let h = impurity_hcs(problem);
        rows.push(row(
            Source::Theory,
            theory_cost(problem, 0.05),
            h.tau_tr(),
            h.tau_rot(),
        ));
    }
    if theory.sonine() {
        use crate::theory::sonine::{sonine_hcs, Level, SonineImpurityState};
        let (tt, tr) = match sonine_hcs(problem, Level::Quadratic).impurity {
            SonineImpurityState::Hcs(i) => (Some(i.tau_tr), Some(i.tau_rot)),
            _ => (None, None),
        };
        rows.push(row(Source::Sonine, sonine_cost(problem, 0.05), tt, tr));
        let mut sweep = row(Source::Sonine, sonine_sweep_cost(problem, 0.05), tt, tr);
        sweep.role = "sweep point";
        rows.push(sweep);
    }
    if theory.galerkin() {
        for &e in galerkin_levels {
            rows.extend(galerkin_rows(problem, e, |c, t, r| {
                row(Source::Galerkin, c, t, r)
            }));
        }
    }
    rows
}

/// The Galerkin rows at level `e` (galerkin.md §6: the default ladder K 12, P 3, 3 decades;
/// the ratios only where the point is certified): one point with its host ladder, and a sweep
/// point on a host ladder solved once. E = 0 costs milliseconds and is timed over several
/// calls; E = 1 costs ~0.3-1 s a point (galerkin.md §12.9), so its one solve is timed in two parts, the host ladder
/// and the impurity on it (their sum is the one-point cost, the second the sweep point's).
fn galerkin_rows(
    problem: &ImpurityProblem,
    e: usize,
    row: impl Fn(f64, Option<f64>, Option<f64>) -> CostRow,
) -> Vec<CostRow> {
    use crate::theory::galerkin::{GalerkinPoint, HostLadder, PointStatus};
    let Ok(ladder) = super::map_galerkin::map_ladder(e) else {
        return Vec::new();
    };
    let ratios = |g: &GalerkinPoint| match g.status() {
        PointStatus::Converged => (g.finest().tau_tr, g.finest().tau_rot),
        _ => (None, None),
    };
    let solve = |hosts: Option<&HostLadder>| {
        GalerkinPoint::solve(std::hint::black_box(problem), &ladder, hosts).ok()
    };
    let (one, sweep, (tt, tr)) = if e == 0 {
        let (tt, tr) = solve(None).as_ref().map_or((None, None), ratios);
        let one = cost_per_call(|| solve(None), 3, 0.05);
        let sweep = HostLadder::solve(problem, &ladder)
            .ok()
            .map(|h| cost_per_call(|| solve(Some(&h)), 3, 0.05));
        (one, sweep, (tt, tr))
    } else {
        let t0 = Instant::now();
        let Ok(hosts) = HostLadder::solve(problem, &ladder) else {
            return Vec::new();
        };
        let t_host = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let g = solve(Some(&hosts));
        let t_imp = t1.elapsed().as_secs_f64();
        (
            t_host + t_imp,
            Some(t_imp),
            g.as_ref().map_or((None, None), ratios),
        )
    };
    let mut v = vec![row(one, tt, tr)];
    v[0].role = galerkin_role(false, e);
    if let Some(c) = sweep {
        let mut r = row(c, tt, tr);
        r.role = galerkin_role(true, e);
        v.push(r);
    }
    v
}

/// Run everything (reference last among the DSMC rows).
pub fn compute(
    spec: &CostSpec,
    dsmc: &dyn Simulator,
    md: Option<&dyn Simulator>,
    quiet: bool,
) -> Result<Vec<CostRow>> {
    let mut rows = Vec::new();
    let n = spec.dsmc.len() + if md.is_some() { spec.md.len() } else { 0 };
    let pb = crate::io::progress_bar(n as u64, "accuracy vs cost", quiet);
    let plan: Vec<(&dyn Simulator, RunSize)> = spec
        .dsmc
        .iter()
        .map(|s| (dsmc, *s))
        .chain(
            md.into_iter()
                .flat_map(|m| spec.md.iter().map(move |s| (m, *s))),
        )
        .collect();
    for (k, (sim, size)) in plan.into_iter().enumerate() {
        let r = sim.run(
            &spec.problem,
            &SimRequest {
                size,
                keep_series: false,
                initial: Some(super::sim::hcs_start(&spec.problem)),
                until_stationary: None,
                md_packings: None,
            },
        )?;
        rows.push(CostRow {
            source: r.source,
            role: if k + 1 == spec.dsmc.len() {
                "reference"
            } else {
                "run"
            },
            hosts: size.hosts,
            collisions_per_particle: size.collisions_per_particle,
            replicas: size.replicas,
            cpu_seconds: r.cpu_seconds,
            tau_tr: r.tau_tr,
            tau_rot: r.tau_rot,
        });
        pb.inc(1);
    }
    pb.finish_and_clear();
    rows.extend(theory_rows(&spec.problem, spec.theory));
    Ok(rows)
}

/// The reference row.
pub fn reference(rows: &[CostRow]) -> Option<&CostRow> {
    rows.iter().find(|r| r.role == "reference")
}

/// Relative error `|v - ref| / ref` and its bar `stderr / ref` (None without a usable reference).
pub fn relative_error(v: &Value, reference: &Value) -> Option<(f64, f64)> {
    if !(reference.mean.is_finite() && reference.mean != 0.0 && v.mean.is_finite()) {
        return None;
    }
    Some((
        (v.mean - reference.mean).abs() / reference.mean.abs(),
        v.stderr / reference.mean.abs(),
    ))
}

/// As CSV (with the relative errors).
pub fn to_csv(rows: &[CostRow], provenance: serde_json::Value) -> Csv {
    let mut c = Csv::new(
        provenance,
        &[
            "source",
            "role",
            "hosts",
            "collisions_per_particle",
            "replicas",
            "cpu_seconds",
            "tau_tr",
            "tau_tr_stderr",
            "tau_tr_stationary",
            "tau_rot",
            "tau_rot_stderr",
            "tau_rot_stationary",
            "rel_error_tau_tr",
            "rel_error_tau_rot",
        ],
    );
    let rf = reference(rows).cloned();
    for r in rows {
        let e = |v: &Value, pick: fn(&CostRow) -> &Value| {
            rf.as_ref()
                .and_then(|x| relative_error(v, pick(x)))
                .map_or(String::new(), |e| num(e.0))
        };
        c.push(vec![
            r.source.name().into(),
            r.role.into(),
            r.hosts.to_string(),
            num(r.collisions_per_particle),
            r.replicas.to_string(),
            num(r.cpu_seconds),
            num(r.tau_tr.mean),
            num(r.tau_tr.stderr),
            r.tau_tr.stationary.to_string(),
            num(r.tau_rot.mean),
            num(r.tau_rot.stderr),
            r.tau_rot.stationary.to_string(),
            e(&r.tau_tr, |x| &x.tau_tr),
            e(&r.tau_rot, |x| &x.tau_rot),
        ]);
    }
    c
}

/// Smallest relative error drawn (log axis floor).
pub const FLOOR: f64 = 1e-5;

/// Render: tau_tr (left) and tau_rot (right) panels.
pub fn figure(rows: &[CostRow], title: &str) -> Figure {
    let rf = reference(rows).cloned();
    let mut panels = Vec::new();
    for (name, pick) in [
        (
            "T1tr/T2tr",
            (|r: &CostRow| r.tau_tr) as fn(&CostRow) -> Value,
        ),
        ("T1rot/T2rot", |r: &CostRow| r.tau_rot),
    ] {
        let mut series = Vec::new();
        let mut all_x = Vec::new();
        let mut all_y = Vec::new();
        if let Some(rf) = &rf {
            let refv = pick(rf);
            for (src, mark, color) in [
                (Source::Dsmc, Mark::Filled(Shape::Circle), palette::BLUE),
                (Source::Md, Mark::Open(Shape::Square), palette::RED),
            ] {
                let mut good = Vec::new();
                let mut bad = Vec::new();
                for r in rows.iter().filter(|r| r.source == src && r.role == "run") {
                    let v = pick(r);
                    if let Some((e, bar)) = relative_error(&v, &refv) {
                        let p = Point::with_err(r.cpu_seconds, e.max(FLOOR), bar);
                        all_x.push(r.cpu_seconds);
                        all_y.extend([e.max(FLOOR), e + bar]);
                        if v.stationary {
                            good.push(p)
                        } else {
                            bad.push(p)
                        }
                    }
                }
                if !good.is_empty() {
                    series.push(Series::points(
                        format!("{} runs", src.name()),
                        mark,
                        color,
                        good,
                    ));
                }
                if !bad.is_empty() {
                    let cross = if src == Source::Md {
                        Mark::Plus
                    } else {
                        Mark::Cross
                    };
                    series.push(Series::points(
                        format!("{} runs (not stationary)", src.name()),
                        cross,
                        palette::GREY,
                        bad,
                    ));
                }
            }
            // statistical error of the reference itself
            all_x.push(rf.cpu_seconds);
            let ref_bar = (refv.stderr / refv.mean.abs()).max(FLOOR);
            all_y.push(ref_bar);
            series.push(Series::points(
                "converged DSMC: its own relative standard error",
                Mark::Filled(Shape::Square),
                palette::BLACK,
                vec![Point::new(rf.cpu_seconds, ref_bar)],
            ));
            for (src, role, label, color, shape) in [
                (
                    Source::Theory,
                    "run",
                    "Maxwellian theory",
                    palette::GREEN,
                    Shape::Triangle,
                ),
                (
                    Source::Sonine,
                    "run",
                    "Sonine theory, one point",
                    palette::PURPLE,
                    Shape::Square,
                ),
                (
                    Source::Sonine,
                    "sweep point",
                    "Sonine theory, sweep point (host, tables cached)",
                    palette::PURPLE,
                    Shape::Circle,
                ),
                (
                    Source::Galerkin,
                    "run",
                    "Galerkin theory E = 0, one point (both rungs)",
                    palette::ORANGE,
                    Shape::Square,
                ),
                (
                    Source::Galerkin,
                    "sweep point",
                    "Galerkin theory E = 0, sweep point (host ladder solved once)",
                    palette::ORANGE,
                    Shape::Circle,
                ),
                (
                    Source::Galerkin,
                    "run (E = 1)",
                    "Galerkin theory E = 1, one point (both rungs)",
                    palette::SKY,
                    Shape::Square,
                ),
                (
                    Source::Galerkin,
                    "sweep point (E = 1)",
                    "Galerkin theory E = 1, sweep point (host ladder solved once)",
                    palette::SKY,
                    Shape::Circle,
                ),
            ] {
                let Some(th) = rows.iter().find(|r| r.source == src && r.role == role) else {
                    continue;
                };
                let Some((e, _)) = relative_error(&pick(th), &refv) else {
                    series.push(Series::note(format!(
                        "{label}: no HCS{} at this scene ({:.1e} s per point)",
                        if src == Source::Galerkin {
                            " or not converged"
                        } else {
                            ""
                        },
                        th.cpu_seconds
                    )));
                    continue;
                };
                all_x.push(th.cpu_seconds);
                all_y.push(e.max(FLOOR));
                series.push(Series::points(
                    format!(
                        "{label}: {:.1e} s per point, deviation {:.2} %",
                        th.cpu_seconds,
                        100.0 * e
                    ),
                    Mark::Filled(shape),
                    color,
                    vec![Point::new(th.cpu_seconds, e.max(FLOOR))],
                ));
                if !role.starts_with("run") {
                    continue; // the same deviation as the one-point row: one line for both
                }
                let (lo, hi) = super::chart::auto_range(all_x.iter().copied(), true);
                series.push(Series::points(
                    format!(
                        "{} deviation from converged DSMC",
                        label.split(',').next().unwrap_or(label)
                    ),
                    Mark::Line { dashed: true },
                    color,
                    vec![Point::new(lo, e.max(FLOOR)), Point::new(hi, e.max(FLOOR))],
                ));
            }
        } else {
            series.push(Series::note("no reference DSMC run"));
        }
        panels.push(Panel {
            title: format!("{name}: {title}"),
            x: Axis::log(
                "CPU time per point (s)",
                super::chart::auto_range(all_x.iter().copied(), true),
            ),
            y: Axis::log(
                format!("relative error of {name} (vs converged DSMC)"),
                super::chart::auto_range(all_y.iter().copied(), true),
            ),
            series,
            legend: LegendAt::LowerLeft,
        });
    }
    Figure {
        panels,
        columns: 2,
        // tall: the legend below the plot takes ~17 lines, and at 500 px the plot left was
        // shorter than its y label, which was cut at both ends
        panel_size: (640, 760),
    }
}
