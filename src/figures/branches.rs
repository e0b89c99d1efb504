//! branches — all four roots x of the impurity quartic (x = sqrt(1 + tau_tr/mu), the speed
//! variable of derivations/impurity-hcs.md eq. 2.2) against sigma1/sigma2 for the seed scene
//! (fig2a's parameters: alpha = 0.9, beta = -0.5, kappa = 2/5, m1/m2 = (sigma1/sigma2)^3), each
//! marked by its classification (eq. 5.1), the physical branch highlighted as a line.

use super::chart::{
    auto_range, palette, Axis, Figure, LegendAt, Mark, Panel, Point, Series, Shape,
};
use super::table::{flag, num, opt, Csv};
use crate::theory::{impurity_hcs, RootKind};
use crate::Result;

/// One root at one size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootRow {
    /// sigma1/sigma2.
    pub size_ratio: f64,
    /// Index of the root in the solver's list.
    pub index: usize,
    /// Real part of x.
    pub re: f64,
    /// Imaginary part of x.
    pub im: f64,
    /// Classification.
    pub kind: RootKind,
    /// tau_tr of real roots.
    pub tau_tr: Option<f64>,
    /// tau_rot of real roots.
    pub tau_rot: Option<f64>,
    /// Linear stability of positive roots.
    pub stable: Option<bool>,
    /// The physical branch.
    pub physical: bool,
}

/// Name of a classification for CSV and legend.
pub fn kind_name(k: RootKind) -> &'static str {
    match k {
        RootKind::Complex => "complex",
        RootKind::NonPositive => "real, non-positive temperature",
        RootKind::Unstable => "real, positive, unstable",
        RootKind::Stable => "real, positive, stable",
    }
}

/// The class of the real roots with x < 0.
pub const X_NEGATIVE: &str = "real, x < 0 (not a speed ratio)";

/// Name of a root's class for CSV and legend: [`kind_name`], except that a real root with
/// x < 0 is named as such (x = sqrt(1 + tau_tr m2/m1) is a speed ratio, so x < 0 is not a
/// state whatever the sign of its temperatures; the same words as `roughgas hcs`).
pub fn class_name(r: &RootRow) -> &'static str {
    if r.kind == RootKind::NonPositive && r.im == 0.0 && r.re < 0.0 {
        X_NEGATIVE
    } else {
        kind_name(r.kind)
    }
}

/// The roots at every size of `sizes` for fig2's scene at `alpha`.
pub fn compute(alpha: f64, sizes: &[f64]) -> Result<Vec<RootRow>> {
    let mut rows = Vec::new();
    for &s in sizes {
        let h = impurity_hcs(&super::fig2::scene(alpha, s)?);
        for (index, b) in h.branches.iter().enumerate() {
            rows.push(RootRow {
                size_ratio: s,
                index,
                re: b.root.re,
                im: b.root.im,
                kind: b.kind,
                tau_tr: b.tau_tr,
                tau_rot: b.tau_rot,
                stable: b.stable,
                physical: b.physical,
            });
        }
    }
    Ok(rows)
}

/// As CSV.
pub fn to_csv(rows: &[RootRow], provenance: serde_json::Value) -> Csv {
    let mut c = Csv::new(
        provenance,
        &[
            "size_ratio",
            "root",
            "re_x",
            "im_x",
            "kind",
            "tau_tr",
            "tau_rot",
            "stable",
            "physical",
        ],
    );
    for r in rows {
        c.push(vec![
            num(r.size_ratio),
            r.index.to_string(),
            num(r.re),
            num(r.im),
            class_name(r).into(),
            opt(r.tau_tr),
            opt(r.tau_rot),
            flag(r.stable),
            r.physical.to_string(),
        ]);
    }
    c
}

/// Render: real parts (left) and imaginary parts of the complex roots (right).
pub fn figure(rows: &[RootRow], alpha: f64) -> Figure {
    let (mut re_series, im_series) = root_series(rows);
    let x_range = auto_range(rows.iter().map(|r| r.size_ratio), false);
    let (re_range, im_range) = value_ranges(rows);
    let no_complex = im_series.is_empty();
    if no_complex {
        let lo = rows
            .iter()
            .map(|r| r.size_ratio)
            .fold(f64::INFINITY, f64::min);
        let hi = rows
            .iter()
            .map(|r| r.size_ratio)
            .fold(f64::NEG_INFINITY, f64::max);
        re_series.push(Series::note(format!(
            "all four roots real for {lo:.2} ≤ σ1/σ2 ≤ {hi:.2}"
        )));
    }
    let mut fig = Figure {
        panels: vec![
            Panel {
                title: format!(
                    "quartic roots, real part: α = {alpha}, β = −0.5, κ = 2/5, m1/m2 = (σ1/σ2)³"
                ),
                x: Axis::linear("σ1/σ2", x_range),
                y: Axis::linear("Re x,  x = √(1 + (T1tr/T2tr)/(m1/m2))", re_range),
                series: re_series,
                legend: LegendAt::UpperRight,
            },
            Panel {
                title: "quartic roots, imaginary part (complex pairs)".into(),
                x: Axis::linear("σ1/σ2", x_range),
                y: Axis::linear("|Im x|", im_range),
                series: im_series,
                legend: LegendAt::UpperRight,
            },
        ],
        columns: 2,
        panel_size: (640, 500),
    };
    if no_complex {
        fig.panels.truncate(1);
        fig.columns = 1;
        fig.panel_size = (760, 540);
    }
    fig
}

/// The physical branch as a line through the physical root at each size.
fn physical_line(rows: &[RootRow]) -> Series {
    let mut sizes: Vec<f64> = rows.iter().map(|r| r.size_ratio).collect();
    sizes.dedup();
    let phys = sizes
        .iter()
        .map(|&s| {
            let y = rows
                .iter()
                .find(|r| r.size_ratio == s && r.physical)
                .map_or(f64::NAN, |r| r.re);
            Point::new(s, y)
        })
        .collect();
    Series::points(
        "physical branch",
        Mark::Line { dashed: false },
        palette::BLACK,
        phys,
    )
    .highlighted(3)
}

/// Series of the real parts (physical branch, then every root by kind) and of the imaginary
/// parts of the complex roots.
fn root_series(rows: &[RootRow]) -> (Vec<Series>, Vec<Series>) {
    let classes = [
        (
            RootKind::Stable,
            kind_name(RootKind::Stable),
            palette::GREEN,
            Shape::Circle,
        ),
        (
            RootKind::Unstable,
            kind_name(RootKind::Unstable),
            palette::ORANGE,
            Shape::Triangle,
        ),
        (
            RootKind::NonPositive,
            kind_name(RootKind::NonPositive),
            palette::GREY,
            Shape::Square,
        ),
        (
            RootKind::NonPositive,
            X_NEGATIVE,
            palette::SKY,
            Shape::Triangle,
        ),
        (
            RootKind::Complex,
            kind_name(RootKind::Complex),
            palette::PURPLE,
            Shape::Circle,
        ),
    ];
    let mut re_series = vec![physical_line(rows)];
    let mut im_series = Vec::new();
    for (kind, name, color, shape) in classes {
        let sel: Vec<&RootRow> = rows.iter().filter(|r| class_name(r) == name).collect();
        if sel.is_empty() {
            continue;
        }
        let mark = if kind == RootKind::Complex {
            Mark::Open(shape)
        } else {
            Mark::Filled(shape)
        };
        re_series.push(
            Series::points(
                name,
                mark,
                color,
                sel.iter().map(|r| Point::new(r.size_ratio, r.re)).collect(),
            )
            .sized(3),
        );
        if kind == RootKind::Complex {
            im_series.push(
                Series::points(
                    "complex roots (|Im x|)",
                    mark,
                    color,
                    sel.iter()
                        .map(|r| Point::new(r.size_ratio, r.im.abs()))
                        .collect(),
                )
                .sized(3),
            );
        }
    }
    (re_series, im_series)
}

/// Ranges of the real-part and imaginary-part axes. Real parts can be huge for spurious roots;
/// the axis is clipped to a readable band around the physical roots and the bulk of the others
/// (the CSV has every value).
fn value_ranges(rows: &[RootRow]) -> ((f64, f64), (f64, f64)) {
    let mut re: Vec<f64> = rows
        .iter()
        .map(|r| r.re)
        .filter(|v| v.is_finite())
        .collect();
    re.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| {
        if re.is_empty() {
            0.0
        } else {
            re[((re.len() - 1) as f64 * f).round() as usize]
        }
    };
    let physical = rows.iter().filter(|r| r.physical).map(|r| r.re);
    let re_range = auto_range(physical.chain([q(0.02), q(0.98), 0.0, 1.0]), false);
    let ims: Vec<f64> = rows
        .iter()
        .filter(|r| r.kind == RootKind::Complex)
        .map(|r| r.im.abs())
        .collect();
    let im_range = if ims.is_empty() {
        (0.0, 1.0)
    } else {
        auto_range(ims.into_iter().chain([0.0]), false)
    };
    (re_range, im_range)
}
