//! tails — the distributions of c^2 = m V^2/(2 T^tr) and w^2 = I omega^2/(2 T^rot) measured by
//! DSMC `--distributions` (derivations/observables.md §4) in six scenes of issue 19: the host
//! at alpha 0.9 and 0.7, and the impurity at sigma1/sigma2 = 1.25, 1.4, 1.5, 1.7 (alpha 0.9,
//! beta -0.5, kappa 2/5, m1/m2 = (sigma1/sigma2)^3). Per scene: the survival functions of
//! c^2 and w^2 (log-log) against the Maxwellian's Q(3/2, x) (eq. 4.4), and <c^2 | w^2>
//! against w^2 (eq. 4.7) against its product-distribution value 3/2.

use super::chart::{
    auto_range, palette, Axis, Figure, LegendAt, Mark, Panel, Point, Series, Shape,
};
use super::generate::Quality;
use super::sim::RunSize;
use super::table::{num, Csv};
use crate::dsmc::{DsmcSettings, InitialState, RunOptions};
use crate::model::ImpurityProblem;
use crate::observe::distributions::SpeciesDistributions;
use crate::observe::histogram::edge;
use crate::observe::tails::maxwellian_survival;
use crate::Result;
use rayon::prelude::*;

/// One scene of the figure.
#[derive(Debug, Clone, PartialEq)]
pub struct TailScene {
    /// Label (`host α 0.9`, `impurity σ1/σ2 1.4`).
    pub label: String,
    /// The problem.
    pub problem: ImpurityProblem,
    /// Whether the impurity's distributions are shown (else the host's; no impurities run).
    pub impurity: bool,
}

/// The six scenes of issue 19.
pub fn scenes() -> Result<Vec<TailScene>> {
    let mut v = Vec::new();
    for alpha in [0.9, 0.7] {
        v.push(TailScene {
            label: format!("host α = {alpha}"),
            problem: super::fig2::scene(alpha, 1.0)?,
            impurity: false,
        });
    }
    for s in [1.25, 1.4, 1.5, 1.7] {
        v.push(TailScene {
            label: format!("impurity σ1/σ2 = {s} (α = 0.9)"),
            problem: super::fig2::scene(0.9, s)?,
            impurity: true,
        });
    }
    Ok(v)
}

/// DSMC run of each scene: quick (seconds in all) or full (tail exponents to ~1-4 % at the
/// top-1 % edge; ~2 CPU-minutes for the six scenes).
pub fn run_size(quality: Quality) -> RunSize {
    match quality {
        Quality::Quick => RunSize {
            hosts: 1000,
            impurities: 500,
            collisions_per_particle: 60.0,
            replicas: 2,
            seed: super::plan::dsmc_size(quality).seed,
        },
        Quality::Full => RunSize {
            hosts: 10_000,
            impurities: 10_000,
            collisions_per_particle: 2000.0,
            replicas: 2,
            seed: super::plan::dsmc_size(quality).seed,
        },
    }
}

/// The measured distributions of every scene (scenes in parallel).
pub fn compute(quality: Quality, quiet: bool) -> Result<Vec<(TailScene, SpeciesDistributions)>> {
    let size = run_size(quality);
    let pb = crate::io::progress_bar(6, "tails", quiet);
    let out = scenes()?
        .into_par_iter()
        .map(|sc| {
            let s = DsmcSettings {
                hosts: size.hosts,
                impurities: if sc.impurity { size.impurities } else { 0 },
                collisions_per_particle: size.collisions_per_particle,
                replicas: size.replicas,
                seed: size.seed,
                ..Default::default()
            };
            let start = super::sim::hcs_start(&sc.problem);
            let opts = RunOptions {
                quiet: true,
                initial: Some(InitialState {
                    theta: start.theta,
                    tau_tr: start.tau_tr,
                    tau_rot: start.tau_rot,
                }),
                ..Default::default()
            };
            let ck = crate::dsmc::Checkpointing::default();
            let r = crate::dsmc::simulate_sampling(&sc.problem, &s, &opts, &ck, true)?;
            let d = r
                .distributions
                .and_then(|d| if sc.impurity { d.impurity } else { d.host });
            pb.inc(1);
            d.map(|d| (sc.clone(), d)).ok_or_else(|| {
                crate::Error::Simulation(format!("{}: no distributions sampled", sc.label))
            })
        })
        .collect::<Result<Vec<_>>>();
    pb.finish_and_clear();
    out
}

/// Fewest samples in a w^2 bin for its <c^2 | w^2> to be drawn.
const MIN_BIN: f64 = 100.0;

/// The CSV: per scene, survival functions at the grid edges, <c^2 | w^2> per bin, and the
/// tail fits (`x` the threshold; `maxwellian` the Maxwellian's value there, eqs. 4.5b, 4.6b).
pub fn csv(data: &[(TailScene, SpeciesDistributions)], provenance: serde_json::Value) -> Csv {
    let mut c = Csv::new(
        provenance,
        &[
            "scene",
            "quantity",
            "x",
            "value",
            "err",
            "maxwellian",
            "count",
        ],
    );
    for (sc, d) in data {
        let mut row = |q: &str, x: f64, v: f64, e: f64, m: f64, n: f64| {
            c.push(vec![
                sc.label.clone(),
                q.into(),
                num(x),
                num(v),
                num(e),
                num(m),
                num(n),
            ])
        };
        for (name, m) in [("c2", &d.c2), ("w2", &d.w2)] {
            for j in 0..m.survival.len() {
                if m.survival[j] > 0.0 {
                    let q = format!("survival_{name}");
                    row(
                        &q,
                        edge(j),
                        m.survival[j],
                        m.survival_err[j],
                        m.maxwellian_survival[j],
                        f64::NAN,
                    );
                }
            }
            for t in &m.tail {
                let n = t.n_tail;
                row(
                    &format!("exponent_{name}"),
                    t.threshold,
                    t.exponent.value,
                    t.exponent.err,
                    t.maxwellian_exponent,
                    n,
                );
                row(
                    &format!("rate_{name}"),
                    t.threshold,
                    t.rate.value,
                    t.rate.err,
                    t.maxwellian_rate,
                    n,
                );
            }
        }
        let k = &d.c2_given_w2;
        for j in 0..k.mean.len() {
            if k.count[j] >= MIN_BIN {
                row("c2_given_w2", k.w2[j], k.mean[j], k.err[j], 1.5, k.count[j]);
            }
        }
    }
    c
}

/// Render: one row per scene, survival functions (left) and <c^2 | w^2> (right).
pub fn figure(data: &[(TailScene, SpeciesDistributions)]) -> Figure {
    let mut panels = Vec::new();
    for (sc, d) in data {
        let mut series = Vec::new();
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for (name, m, color, shape) in [
            ("c²", &d.c2, palette::BLUE, Shape::Circle),
            ("w²", &d.w2, palette::RED, Shape::Square),
        ] {
            let pts: Vec<Point> = (0..m.survival.len())
                .filter(|&j| m.survival[j] > 0.0 && edge(j) >= 0.1)
                .map(|j| Point::with_err(edge(j), m.survival[j], m.survival_err[j]))
                .collect();
            xs.extend(pts.iter().map(|p| p.x));
            ys.extend(pts.iter().map(|p| p.y));
            let fit = m
                .tail
                .first()
                .map(|t| {
                    format!(
                        " (k = {:.2} ± {:.2} above {:.3}; Maxwellian {:.2})",
                        t.exponent.value, t.exponent.err, t.threshold, t.maxwellian_exponent
                    )
                })
                .unwrap_or_default();
            series.push(
                Series::points(
                    format!("P({name} > x){fit}"),
                    Mark::Filled(shape),
                    color,
                    pts,
                )
                .sized(3),
            );
        }
        let x = auto_range(xs.iter().copied(), true);
        let y = auto_range(ys.iter().copied(), true);
        let gauss: Vec<Point> = crate::figures::fig2::log_grid(x.0, x.1, 80)
            .into_iter()
            .map(|v| Point::new(v, maxwellian_survival(v)))
            .filter(|p| p.y >= y.0)
            .collect();
        series.insert(
            0,
            Series::points(
                "Maxwellian Q(3/2, x)",
                Mark::Line { dashed: true },
                palette::GREY,
                gauss,
            ),
        );
        panels.push(Panel {
            title: format!("{}: survival functions", sc.label),
            x: Axis::log("x", x),
            y: Axis::log("P(· > x)", y),
            series,
            legend: LegendAt::LowerLeft,
        });
        let k = &d.c2_given_w2;
        let pts: Vec<Point> = (0..k.mean.len())
            .filter(|&j| k.count[j] >= MIN_BIN && k.mean[j].is_finite())
            .map(|j| Point::with_err(k.w2[j], k.mean[j], k.err[j]))
            .collect();
        let x = auto_range(pts.iter().map(|p| p.x), true);
        let mut series = vec![Series::points(
            "product distribution (3/2)",
            Mark::Line { dashed: true },
            palette::GREY,
            vec![Point::new(x.0, 1.5), Point::new(x.1, 1.5)],
        )];
        series.push(
            Series::points("DSMC", Mark::Filled(Shape::Circle), palette::GREEN, pts).sized(3),
        );
        let y = auto_range(super::chart::y_extent(&series), false);
        panels.push(Panel {
            title: format!("{}: ⟨c² | w²⟩", sc.label),
            x: Axis::log("w²", x),
            y: Axis::linear("⟨c² | w²⟩", y),
            series,
            legend: LegendAt::UpperLeft,
        });
    }
    Figure {
        panels,
        columns: 2,
        panel_size: (560, 380),
    }
}

/// What the provenance records of the figure's runs.
pub fn settings_json(quality: Quality) -> serde_json::Value {
    let r = run_size(quality);
    serde_json::json!({
        "scenes": "host alpha 0.9 and 0.7; impurity sigma1/sigma2 1.25, 1.4, 1.5, 1.7 at alpha 0.9; beta -0.5, kappa 2/5, m1/m2 = (sigma1/sigma2)^3",
        "dsmc_run": super::plan::run_json(&r),
        "initial": "theta from the Maxwellian theory, tau_tr = tau_rot = 1",
        "grid": "x_j = 10^(-3 + j/10), j = 0..60 (observables.md eq. 4.1)",
    })
}
