//! transient — T1tr/T2tr, T1rot/T2rot and T2rot/T2tr against collisions per host particle from
//! an equal-temperature start: the theory's time integration of the scaled equations
//! (derivations/impurity-hcs.md §6, eq. 6.1) as lines, DSMC's time series as symbols.

use super::chart::{
    auto_range, palette, y_extent, Axis, Figure, LegendAt, Mark, Panel, Point, Series, Shape,
};
use super::curves::{theory_series, Curves};
use super::sim::{RunSize, SimRequest, Simulator, Source};
use crate::model::ImpurityProblem;
use crate::theory::{evolve, RatioState};
use crate::Result;

/// Quantities of this figure.
pub const QUANTITIES: [&str; 3] = ["tau_tr", "tau_rot", "theta"];
const LABELS: [&str; 3] = ["T1tr/T2tr", "T1rot/T2rot", "T2rot/T2tr"];

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct TransientSpec {
    /// The problem.
    pub problem: ImpurityProblem,
    /// Last time (collisions per host particle).
    pub t_max: f64,
    /// Points of the theory line.
    pub theory_points: usize,
    /// Symbols shown per DSMC quantity (the series is thinned to this many).
    pub sim_points: usize,
    /// DSMC run (None: theory only).
    pub dsmc: Option<RunSize>,
}

/// Compute theory and (optionally) DSMC time series.
pub fn compute(spec: &TransientSpec, dsmc: Option<&dyn Simulator>) -> Result<Curves> {
    let mut data = Curves::new("collisions_per_particle");
    let n = spec.theory_points.max(2);
    let times: Vec<f64> = (0..n)
        .map(|k| spec.t_max * k as f64 / (n - 1) as f64)
        .collect();
    let states = evolve(&spec.problem, RatioState::equal(), &times)?;
    for (t, s) in times.iter().zip(&states) {
        data.theory(*t, "tau_tr", Some(s.tau_tr));
        data.theory(*t, "tau_rot", Some(s.tau_rot));
        data.theory(*t, "theta", Some(s.theta));
    }
    if let (Some(sim), Some(size)) = (dsmc, spec.dsmc) {
        let size = RunSize {
            collisions_per_particle: spec.t_max,
            ..size
        };
        let r = sim.run(
            &spec.problem,
            &SimRequest {
                size,
                keep_series: true,
                initial: Some(RatioState::equal()),
                until_stationary: None,
                md_packings: None,
            },
        )?;
        let series: Vec<_> = r
            .series
            .iter()
            .filter(|o| o.time <= spec.t_max * (1.0 + 1e-9))
            .collect();
        let step = (series.len() / spec.sim_points.max(1)).max(1);
        for o in series.iter().step_by(step) {
            for (q, v) in QUANTITIES.iter().zip([o.tau_tr(), o.tau_rot(), o.theta()]) {
                // single-sample values: no error bar; the transient is by definition not stationary
                data.rows.push(super::curves::Row {
                    x: o.time,
                    source: r.source,
                    quantity: q,
                    value: v,
                    stderr: None,
                    stationary: None,
                });
            }
        }
        // the stationary values reached, for reference in the CSV
        for (q, v) in QUANTITIES.iter().zip([r.tau_tr, r.tau_rot, r.theta]) {
            data.notes.push(format!(
                "{} stationary {q} = {:.5} ± {:.5}{}",
                r.source.name(),
                v.mean,
                v.stderr,
                if v.stationary {
                    ""
                } else {
                    " (not stationary)"
                }
            ));
        }
    }
    Ok(data)
}

/// Render: one panel, linear axes.
pub fn figure(data: &Curves, title: &str) -> Figure {
    let colors = [palette::BLUE, palette::RED, palette::GREEN];
    let mut series = Vec::new();
    for k in 0..3 {
        series.push(theory_series(
            data,
            QUANTITIES[k],
            LABELS[k],
            colors[k],
            false,
        ));
    }
    for k in 0..3 {
        let pts: Vec<Point> = data
            .select(Source::Dsmc, QUANTITIES[k])
            .iter()
            .map(|r| Point::new(r.x, r.value))
            .collect();
        if !pts.is_empty() {
            series.push(Series::points(
                format!("{} DSMC (replica average)", LABELS[k]),
                Mark::Filled(Shape::Circle),
                colors[k],
                pts,
            ));
        }
    }
    let y = auto_range(y_extent(&series), false);
    let x = auto_range(data.rows.iter().map(|r| r.x), false);
    let x = (x.0.max(0.0), x.1);
    Figure {
        panels: vec![Panel {
            title: title.to_string(),
            x: Axis::linear("time (collisions per host particle)", x),
            y: Axis::linear("temperature ratio", y),
            series,
            legend: LegendAt::UpperRight,
        }],
        columns: 1,
        panel_size: (720, 520),
    }
}
