//! mimicry — the impurity that is indistinguishable from the host by its temperatures
//! (derivations/mixture.md §4; Lasanta, Vega Reyes, Garzó, Santos, Phys. Fluids 31, 063306
//! (2019)): the mimic mass ratio m1/m2 (T1tr = T2tr, and T1rot = T2rot where the coefficients
//! make both hold) against sigma1/sigma2 in the tracer limit for two coefficient sets, with the
//! equal-density line m1/m2 = (sigma1/sigma2)^3 for reference (upper panel); and the DSMC
//! temperature ratios at a few mimic points of the first set (lower panel): 1 where the
//! Maxwellian disguise holds, off 1 where the non-Maxwellian distribution breaks it.

use super::chart::Series;
use super::chart::{auto_range, palette, y_extent, Axis, Figure, LegendAt, Mark, Panel, Point};
use super::curves::{sim_series, Curves};
use super::sim::{RunSize, SimRequest, Simulator, Source};
use crate::model::{Dimension, ImpurityProblem};
use crate::theory::mimic::{mimic_mass_ratios, Setting};
use crate::Result;

/// Quantities: mimic mass ratios of the two coefficient sets, the equal-density reference, and
/// the DSMC ratios at mimic points.
pub const QUANTITIES: [&str; 5] = [
    "mass_ratio_a",
    "mass_ratio_b",
    "equal_density",
    "tau_tr",
    "tau_rot",
];

/// Coefficient set A: alpha = 0.9, beta = -0.5 for both pairs, kappa = 2/5 (common
/// coefficients: both mimicry conditions hold at one mass ratio).
pub fn set_a(size_ratio: f64, mass_ratio: f64) -> Result<ImpurityProblem> {
    set_in(Dimension::Three, 0, size_ratio, mass_ratio)
}

/// Set A (`set = 0`) or B (`set = 1`) for disks or spheres (kappa the dimension's default).
pub fn set_in(
    dim: Dimension,
    set: usize,
    size_ratio: f64,
    mass_ratio: f64,
) -> Result<ImpurityProblem> {
    let (alpha12, beta12) = if set == 0 { (0.9, -0.5) } else { (0.7, 0.5) };
    crate::model::ImpurityParams {
        alpha22: 0.9,
        beta22: -0.5,
        alpha12,
        beta12,
        kappa1: dim.kappa_default(),
        kappa2: dim.kappa_default(),
        mass_ratio,
        size_ratio,
        dimension: dim,
    }
    .build()
}

/// Coefficient set B: host alpha22 = 0.9, beta22 = -0.5; impurity-host alpha12 = 0.7,
/// beta12 = 0.5; kappa1 = kappa2 = 2/5 (only T1tr = T2tr can be imposed).
pub fn set_b(size_ratio: f64, mass_ratio: f64) -> Result<ImpurityProblem> {
    set_in(Dimension::Three, 1, size_ratio, mass_ratio)
}

/// Labels of the two sets.
pub const SET_LABELS: [&str; 2] = [
    "A: α = 0.9, β = −0.5 (both pairs)",
    "B: α12 = 0.7, β12 = +0.5",
];

/// The smallest mimic mass ratio of `base` (tracer limit), if any.
fn mimic(base: &ImpurityProblem) -> Option<f64> {
    mimic_mass_ratios(base, Setting::Tracer)
        .first()
        .map(|m| m.mass_ratio)
}

/// Compute the curves at `sizes` and, with a simulator, DSMC at `sim_sizes` (set A).
pub fn compute(
    sizes: &[f64],
    sim_sizes: &[f64],
    dsmc: Option<(&dyn Simulator, RunSize)>,
    quiet: bool,
) -> Result<Curves> {
    compute_in(Dimension::Three, sizes, sim_sizes, dsmc, quiet)
}

/// [`compute`] for disks or spheres (the equal-density line is (sigma1/sigma2)^d_t).
pub fn compute_in(
    dim: Dimension,
    sizes: &[f64],
    sim_sizes: &[f64],
    dsmc: Option<(&dyn Simulator, RunSize)>,
    quiet: bool,
) -> Result<Curves> {
    let set_a = |s: f64, mu: f64| set_in(dim, 0, s, mu);
    let set_b = |s: f64, mu: f64| set_in(dim, 1, s, mu);
    let mut data = Curves::new("size_ratio");
    for &s in sizes {
        data.theory(s, "mass_ratio_a", mimic(&set_a(s, 1.0)?));
        data.theory(s, "mass_ratio_b", mimic(&set_b(s, 1.0)?));
        data.theory(
            s,
            "equal_density",
            Some(s.powi(dim.equal_density_exponent())),
        );
    }
    if let Some((sim, size)) = dsmc {
        let pb = crate::io::progress_bar(sim_sizes.len() as u64, "mimicry DSMC", quiet);
        let runs = super::sim::par_points(sim_sizes, |&s| {
            let Some(mu) = mimic(&set_a(s, 1.0)?) else {
                return Ok(None);
            };
            let p = set_a(s, mu)?;
            let r = sim.run(
                &p,
                &SimRequest {
                    size,
                    keep_series: false,
                    initial: Some(super::sim::hcs_start(&p)),
                    until_stationary: None,
                    md_packings: None,
                },
            )?;
            pb.inc(1);
            Ok(Some(r))
        })?;
        for (&s, r) in sim_sizes.iter().zip(runs) {
            let Some(r) = r else {
                data.notes
                    .push(format!("no mimic mass ratio at σ1/σ2 = {s}"));
                continue;
            };
            data.sim(s, r.source, "tau_tr", r.tau_tr);
            data.sim(s, r.source, "tau_rot", r.tau_rot);
        }
        pb.finish_and_clear();
    }
    Ok(data)
}

/// Render: mimic mass ratios (log axis) above, DSMC ratios at the mimic points below.
pub fn figure(data: &Curves) -> Figure {
    figure_in(Dimension::Three, data)
}

/// [`figure`] for disks or spheres (the title names the material).
pub fn figure_in(dim: Dimension, data: &Curves) -> Figure {
    let x = auto_range(data.rows.iter().map(|r| r.x), false);
    let line = |q: &str, label: &str, color, dashed| {
        let pts = data
            .select(Source::Theory, q)
            .iter()
            .map(|r| Point::new(r.x, r.value))
            .collect();
        Series::points(label.to_string(), Mark::Line { dashed }, color, pts)
    };
    let upper = vec![
        line("mass_ratio_a", SET_LABELS[0], palette::BLUE, false),
        line("mass_ratio_b", SET_LABELS[1], palette::RED, false),
        line(
            "equal_density",
            &format!("equal density {}", dim.equal_density_label()),
            palette::GREY,
            true,
        ),
    ];
    let y_up = auto_range(y_extent(&upper), true);
    let mut lower = vec![Series::points(
        "disguise holds (1)",
        Mark::Line { dashed: true },
        palette::GREY,
        vec![Point::new(x.0, 1.0), Point::new(x.1, 1.0)],
    )];
    lower.extend(sim_series(
        data,
        Source::Dsmc,
        "tau_tr",
        "T1tr/T2tr",
        palette::BLUE,
    ));
    lower.extend(sim_series(
        data,
        Source::Dsmc,
        "tau_rot",
        "T1rot/T2rot",
        palette::RED,
    ));
    for n in &data.notes {
        lower.push(Series::note(n.clone()));
    }
    let y_low = auto_range(y_extent(&lower), false);
    Figure {
        panels: vec![
            Panel {
                title: match dim {
                    Dimension::Three => {
                        "mimic mass ratio (tracer limit, Maxwellian theory), κ = 2/5".into()
                    }
                    Dimension::Two => {
                        "disks: mimic mass ratio (tracer limit, Maxwellian theory), κ = 1/2".into()
                    }
                },
                x: Axis::linear("σ1/σ2", x),
                y: Axis::log("m1/m2", y_up),
                series: upper,
                legend: LegendAt::UpperLeft,
            },
            Panel {
                title: "DSMC at the mimic mass ratio of set A".into(),
                x: Axis::linear("σ1/σ2", x),
                y: Axis::linear("temperature ratio", y_low),
                series: lower,
                legend: LegendAt::UpperLeft,
            },
        ],
        columns: 1,
        panel_size: (720, 420),
    }
}
