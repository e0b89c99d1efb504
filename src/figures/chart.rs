//! The small chart layer shared by every figure: a plain description of panels, axes and
//! series ([`Figure`]) and one renderer to SVG via plotters' `SVGBackend`.
//!
//! Figures build a [`Figure`] from their data; nothing here knows any physics. Visual code
//! (kept the same in every figure so they read alike):
//! * theory: lines ([`Mark::Line`]); DSMC: filled symbols ([`Mark::Filled`]); MD: open symbols
//!   ([`Mark::Open`]); simulation points that did not reach a stationary state: crosses
//!   ([`Mark::Cross`], DSMC) or plus signs ([`Mark::Plus`], MD), in their own legend entry
//!   "... (not stationary)";
//! * error bars (one standard error) are drawn for every point with `err = Some(_)`;
//! * heat maps are rectangles ([`Mark::Cells`]), one series per colour class;
//! * [`Mark::Note`] adds a text-only legend line (e.g. "MD skipped in --quick").

use crate::{Error, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::MultiLineText;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One data point; `err` is one standard error of `y` (drawn as a vertical bar).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate (non-finite values break a line into segments and are not drawn as symbols).
    pub y: f64,
    /// One standard error of `y`, if known.
    pub err: Option<f64>,
}

impl Point {
    /// A point without an error bar.
    pub fn new(x: f64, y: f64) -> Self {
        Point { x, y, err: None }
    }
    /// A point with an error bar of one standard error.
    pub fn with_err(x: f64, y: f64, err: f64) -> Self {
        Point {
            x,
            y,
            err: Some(err),
        }
    }
}

/// A rectangle of a heat map, in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Left edge.
    pub x0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y0: f64,
    /// Top edge.
    pub y1: f64,
}

/// Symbol shape of a simulation series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// Circle.
    Circle,
    /// Square.
    Square,
    /// Triangle (pointing up).
    Triangle,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points (theory); `dashed` for secondary quantities.
    Line {
        /// Dashed instead of solid.
        dashed: bool,
    },
    /// Filled symbols (DSMC).
    Filled(Shape),
    /// Open symbols (MD).
    Open(Shape),
    /// Crosses (DSMC points that are not stationary).
    Cross,
    /// Plus signs (MD points that are not stationary).
    Plus,
    /// Heat-map rectangles from [`Series::cells`].
    Cells,
    /// Legend text only.
    Note,
}

/// A named data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Drawing style.
    pub mark: Mark,
    /// Colour.
    pub color: RGBColor,
    /// Points (lines and symbols).
    pub points: Vec<Point>,
    /// Rectangles (heat maps only).
    pub cells: Vec<Cell>,
    /// Symbol half-size in pixels (default 5).
    pub size: i32,
    /// Line width in pixels (default 2).
    pub width: u32,
    /// Draw above every other series (e.g. a highlighted branch).
    pub on_top: bool,
}

impl Series {
    /// A series of points.
    pub fn points(
        label: impl Into<String>,
        mark: Mark,
        color: RGBColor,
        points: Vec<Point>,
    ) -> Self {
        Series {
            label: label.into(),
            mark,
            color,
            points,
            cells: Vec::new(),
            size: SYMBOL,
            width: 2,
            on_top: false,
        }
    }
    /// A heat-map class.
    pub fn cells(label: impl Into<String>, color: RGBColor, cells: Vec<Cell>) -> Self {
        Series {
            label: label.into(),
            mark: Mark::Cells,
            color,
            points: Vec::new(),
            cells,
            size: SYMBOL,
            width: 2,
            on_top: false,
        }
    }
    /// The same series with symbols of half-size `size` pixels.
    pub fn sized(mut self, size: i32) -> Self {
        self.size = size;
        self
    }
    /// The same series with lines `width` pixels wide, drawn on top of the others.
    pub fn highlighted(mut self, width: u32) -> Self {
        self.width = width;
        self.on_top = true;
        self
    }
    /// A legend note.
    pub fn note(label: impl Into<String>) -> Self {
        Series {
            label: label.into(),
            mark: Mark::Note,
            color: BLACK,
            points: Vec::new(),
            cells: Vec::new(),
            size: SYMBOL,
            width: 2,
            on_top: false,
        }
    }
}

/// An axis: label (quantities are dimensionless ratios; no units), range, and scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Axis label.
    pub label: String,
    /// Lower and upper limit (both > 0 for a log axis).
    pub range: (f64, f64),
    /// Logarithmic scale.
    pub log: bool,
}

impl Axis {
    /// A linear axis.
    pub fn linear(label: impl Into<String>, range: (f64, f64)) -> Self {
        Axis {
            label: label.into(),
            range,
            log: false,
        }
    }
    /// A logarithmic axis.
    pub fn log(label: impl Into<String>, range: (f64, f64)) -> Self {
        Axis {
            label: label.into(),
            range,
            log: true,
        }
    }
}

/// Where the legend sits in a panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendAt {
    /// Upper left corner.
    UpperLeft,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
}

/// One chart: axes and series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Series in drawing order.
    pub series: Vec<Series>,
    /// Legend position.
    pub legend: LegendAt,
}

/// A figure: panels on a grid of `columns` columns, each `panel_size` pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Number of columns of the grid.
    pub columns: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

/// Palette shared by the figures (colour-blind-safe Okabe-Ito).
pub mod palette {
    use plotters::style::RGBColor;
    /// Blue.
    pub const BLUE: RGBColor = RGBColor(0, 114, 178);
    /// Vermillion.
    pub const RED: RGBColor = RGBColor(213, 94, 0);
    /// Bluish green.
    pub const GREEN: RGBColor = RGBColor(0, 158, 115);
    /// Reddish purple.
    pub const PURPLE: RGBColor = RGBColor(204, 121, 167);
    /// Orange.
    pub const ORANGE: RGBColor = RGBColor(230, 159, 0);
    /// Sky blue.
    pub const SKY: RGBColor = RGBColor(86, 180, 233);
    /// Yellow.
    pub const YELLOW: RGBColor = RGBColor(240, 228, 66);
    /// Grey: non-stationary points, regions without a solution.
    pub const GREY: RGBColor = RGBColor(140, 140, 140);
    /// Light grey.
    pub const LIGHT_GREY: RGBColor = RGBColor(215, 215, 215);
    /// Black.
    pub const BLACK: RGBColor = RGBColor(0, 0, 0);
}

/// Symbol size in pixels.
const SYMBOL: i32 = 5;

/// Range covering `values` (finite ones; for a log axis positive ones), padded by 5 % (of the
/// decades for a log axis). Falls back to `(1, 10)` / `(0, 1)` when nothing qualifies.
pub fn auto_range(values: impl IntoIterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() && (!log || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = ((b - a) * 0.05).max(0.05);
        (10f64.powf(a - pad), 10f64.powf(b + pad))
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-3 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

/// Values `y - err`, `y`, `y + err` of every point of `series` (for [`auto_range`]).
pub fn y_extent(series: &[Series]) -> Vec<f64> {
    let mut v = Vec::new();
    for s in series {
        for p in &s.points {
            v.push(p.y);
            if let Some(e) = p.err {
                v.push(p.y - e);
                v.push(p.y + e);
            }
        }
        for c in &s.cells {
            v.extend([c.y0, c.y1]);
        }
    }
    v
}

/// Internal drawing units per displayed pixel. plotters' SVG backend rounds every coordinate
/// to a whole unit; drawing on a grid this much finer (and declaring the displayed size with a
/// `viewBox`) keeps curves smooth when zoomed instead of staircased by whole pixels.
pub const RESOLUTION: i32 = 8;

/// `n` displayed pixels in drawing units.
const fn px(n: i32) -> i32 {
    n * RESOLUTION
}

/// `n` displayed pixels as a stroke or font size in drawing units.
const fn pxu(n: u32) -> u32 {
    n * RESOLUTION as u32
}

/// Set the document's displayed `width`/`height` to `size`, keeping the fine `viewBox`.
fn displayed_at(svg: &str, size: (u32, u32)) -> String {
    let fine = (pxu(size.0), pxu(size.1));
    svg.replacen(
        &format!("width=\"{}\" height=\"{}\"", fine.0, fine.1),
        &format!("width=\"{}\" height=\"{}\"", size.0, size.1),
        1,
    )
}

fn render_err(e: impl std::fmt::Display) -> Error {
    Error::Numerical(format!("SVG rendering: {e}"))
}

impl Figure {
    /// Render to an SVG document.
    pub fn to_svg(&self) -> Result<String> {
        if self.panels.is_empty() || self.columns == 0 {
            return Err(Error::InvalidInput(
                "a figure needs at least one panel and one column".into(),
            ));
        }
        for p in &self.panels {
            for (name, a) in [("x", &p.x), ("y", &p.y)] {
                let (lo, hi) = a.range;
                if !(lo.is_finite() && hi.is_finite() && lo < hi && (!a.log || lo > 0.0)) {
                    return Err(Error::invalid(
                        format!("{name} range of panel '{}'", p.title),
                        format!("({lo}, {hi})"),
                        if a.log {
                            "0 < lo < hi (log axis)"
                        } else {
                            "lo < hi, finite"
                        },
                    ));
                }
            }
        }
        let rows = self.panels.len().div_ceil(self.columns);
        let size = (
            self.panel_size.0 * self.columns as u32,
            self.panel_size.1 * rows as u32,
        );
        let mut out = String::new();
        {
            let fine = (size.0 * RESOLUTION as u32, size.1 * RESOLUTION as u32);
            let root = SVGBackend::with_string(&mut out, fine).into_drawing_area();
            root.fill(&WHITE).map_err(render_err)?;
            let areas = root.split_evenly((rows, self.columns));
            for (p, area) in self.panels.iter().zip(areas.iter()) {
                draw_panel(area, p)?;
            }
            root.present().map_err(render_err)?;
        }
        Ok(displayed_at(&out, size))
    }

    /// Render and write atomically to `path`.
    pub fn write_svg(&self, path: &std::path::Path) -> Result<()> {
        let svg = self.to_svg()?;
        crate::io::write_atomic(path, svg.as_bytes())
    }
}

/// Caption font size, px.
const TITLE_FONT: i32 = 18;

/// Height of one caption line, px.
const TITLE_LINE: i32 = 23;

/// Width in px a line of `text` in sans-serif of `size` px takes at most: 0.62 em per
/// character (the widest common glyphs of DejaVu Sans and Helvetica average below that).
pub fn text_width(text: &str, size: i32) -> i32 {
    (text.chars().count() as f64 * 0.62 * size as f64).ceil() as i32
}

/// The caption split into lines of at most `width` px (at word boundaries; a single word wider
/// than `width` stays whole).
pub fn title_lines(title: &str, width: i32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in title.split(' ') {
        match lines.last_mut() {
            Some(l) if text_width(&format!("{l} {word}"), TITLE_FONT) <= width => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<()> {
    // the caption, wrapped to the panel's width so neighbouring captions never overlap
    let (w, _) = area.dim_in_pixel();
    let lines = title_lines(&p.title, w as i32 / RESOLUTION - 2 * 12);
    let (top, body) = area.split_vertically(px(TITLE_LINE * lines.len() as i32 + 6));
    let style = TextStyle::from(("sans-serif", px(TITLE_FONT)).into_font())
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in lines.iter().enumerate() {
        top.draw(&Text::new(
            line.as_str(),
            (w as i32 / 2, px(6 + TITLE_LINE * k as i32)),
            style.clone(),
        ))
        .map_err(render_err)?;
    }
    let (x0, x1) = widened(&p.x);
    let (y0, y1) = widened(&p.y);
    match (p.x.log, p.y.log) {
        (false, false) => draw_in(&body, p, x0..x1, y0..y1),
        (true, false) => draw_in(&body, p, (x0..x1).log_scale(), y0..y1),
        (false, true) => draw_in(&body, p, x0..x1, (y0..y1).log_scale()),
        (true, true) => draw_in(&body, p, (x0..x1).log_scale(), (y0..y1).log_scale()),
    }
}

/// An axis' range, a log axis' widened by 1e-9 of a decade each side: plotters places the
/// decades of a log axis from `10^ceil(log10(lo))` by repeated products, so a limit that is
/// exactly a decade (0.1, 100) would lose its tick to rounding.
fn widened(a: &Axis) -> (f64, f64) {
    let (lo, hi) = a.range;
    if a.log {
        (lo * (1.0 - 1e-9), hi * (1.0 + 1e-9))
    } else {
        (lo, hi)
    }
}

/// How tick labels of one axis are written: every label of an axis the same way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TickFormat {
    /// Decimals (0.25, 3, 1000): every tick value of the axis is 0 or in [1e-3, 1e4).
    Plain,
    /// Powers of ten (10⁻³, 2.5×10⁴): the axis reaches outside [1e-3, 1e4).
    Scientific,
}

impl TickFormat {
    /// The format of axis `a`.
    pub fn of(a: &Axis) -> Self {
        let (lo, hi) = a.range;
        let plain = if a.log {
            lo >= 1e-3 * (1.0 - 1e-6) && hi < 1e4
        } else {
            let m = lo.abs().max(hi.abs());
            (1e-2..1e4).contains(&m)
        };
        if plain {
            TickFormat::Plain
        } else {
            TickFormat::Scientific
        }
    }
    /// The label of tick value `v`.
    pub fn label(self, v: f64) -> String {
        match self {
            TickFormat::Plain => {
                let s = format!("{:.3}", v);
                let s = s.trim_end_matches('0').trim_end_matches('.');
                if s == "-0" {
                    "0".into()
                } else {
                    s.to_string()
                }
            }
            TickFormat::Scientific => scientific(v),
        }
    }
}

/// `v` as `m×10ⁿ` with up to 3 significant digits, `10ⁿ` when m = 1, `0` for zero.
pub fn scientific(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let s = format!("{:.2e}", v);
    let (m, e) = s.split_once('e').expect("exponent form");
    let m = m.trim_end_matches('0').trim_end_matches('.');
    let sup: String = e
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d as usize - '0' as usize],
        })
        .collect();
    match m {
        "1" => format!("10{sup}"),
        "-1" => format!("-10{sup}"),
        _ => format!("{m}×10{sup}"),
    }
}

/// How many tick labels plotters may place on an axis: 10 on a linear axis; on a log axis
/// spanning more than 1.3 decades, one per decade (plotters would otherwise label 9
/// intermediate values per decade, which crowd at its top), else 10.
fn label_count(a: &Axis) -> usize {
    let span = if a.log {
        (a.range.1 / a.range.0).log10()
    } else {
        0.0
    };
    if span > 1.3 {
        span.floor() as usize + 2
    } else {
        10
    }
}

/// Where a legend goes: inside the plotting area at a position (plotting-area pixels) where
/// it covers no data, or outside it, right of the plot (the plot narrowed by the legend).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Placement {
    Inside(i32, i32),
    Outside { width: i32, height: i32 },
}

/// Legend font size, swatch area and margin (px).
const LEGEND_FONT: i32 = 12;
const LEGEND_SWATCH: i32 = 30;
const LEGEND_MARGIN: i32 = 5;

/// The chart of a panel with ranges of types `X`, `Y`.
type Chart<'a, DB, X, Y> = ChartContext<
    'a,
    DB,
    Cartesian2d<<X as AsRangedCoord>::CoordDescType, <Y as AsRangedCoord>::CoordDescType>,
>;

fn build_chart<'a, DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    xs: X,
    ys: Y,
    right: i32,
) -> Result<Chart<'a, DB, X, Y>>
where
    DB: DrawingBackend + 'a,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
{
    ChartBuilder::on(area)
        .margin(px(12))
        .margin_top(px(4))
        .margin_right(px(12) + right)
        .x_label_area_size(px(44))
        .y_label_area_size(px(64))
        .build_cartesian_2d(xs, ys)
        .map_err(render_err)
}

/// The legend's labels (series that draw something, notes), in drawing order.
fn listed<'s>(p: &Panel, ordered: &[&'s Series]) -> Vec<&'s str> {
    ordered
        .iter()
        .filter(|s| s.mark == Mark::Note || drawn(s, p))
        .map(|s| s.label.as_str())
        .collect()
}

/// Whether a series draws anything in panel `p` (a legend lists only what is drawn).
fn drawn(s: &Series, p: &Panel) -> bool {
    match s.mark {
        Mark::Note => false,
        Mark::Cells => !s.cells.is_empty(),
        Mark::Line { .. } => s
            .points
            .iter()
            .any(|q| q.x.is_finite() && q.y.is_finite() && (!p.y.log || q.y > 0.0)),
        _ => s.points.iter().any(|q| inside(p, q)),
    }
}

/// A symbol's point lies inside the panel's ranges.
fn inside(p: &Panel, q: &Point) -> bool {
    let (xlo, xhi) = p.x.range;
    let (ylo, yhi) = p.y.range;
    q.x.is_finite() && q.y.is_finite() && q.x >= xlo && q.x <= xhi && q.y >= ylo && q.y <= yhi
}

/// The legend box size in drawing units (as plotters lays it out).
fn legend_size(labels: &[&str]) -> Result<(i32, i32)> {
    let font: TextStyle = ("sans-serif", px(LEGEND_FONT)).into_font().into();
    let mut text = MultiLineText::<_, &str>::new((0, 0), &font);
    for l in labels {
        text.push_line(*l);
    }
    let (w, h) = text.estimate_dimension().map_err(render_err)?;
    Ok((
        w + px(LEGEND_SWATCH) + 2 * px(LEGEND_MARGIN),
        h + 2 * px(LEGEND_MARGIN),
    ))
}

/// What the data cover, in plotting-area drawing units: segments (lines, error bars) and boxes
/// (symbols, heat-map cells).
fn covered<DB, CT>(chart: &ChartContext<'_, DB, CT>, p: &Panel) -> Vec<[(i32, i32); 2]>
where
    DB: DrawingBackend,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let (bx, by) = chart.plotting_area().get_base_pixel();
    let at = |x: f64, y: f64| {
        let (u, v) = chart.plotting_area().map_coordinate(&(x, y));
        (u - bx, v - by)
    };
    let (ylo, yhi) = p.y.range;
    let mut out = Vec::new();
    for s in &p.series {
        match s.mark {
            Mark::Note => {}
            Mark::Cells => {
                for c in &s.cells {
                    let a = at(c.x0, c.y0.clamp(ylo, yhi));
                    let b = at(c.x1, c.y1.clamp(ylo, yhi));
                    out.push([a, b]);
                }
            }
            Mark::Line { .. } => {
                let ok = |q: &Point| q.x.is_finite() && q.y.is_finite() && (!p.y.log || q.y > 0.0);
                for w in s.points.windows(2) {
                    if ok(&w[0]) && ok(&w[1]) {
                        let (a, b) = (at(w[0].x, w[0].y), at(w[1].x, w[1].y));
                        // a segment as the thin box around it is enough for short segments;
                        // split long ones so the box stays close to the line
                        let n = ((a.0 - b.0).abs().max((a.1 - b.1).abs()) / px(4)).max(1);
                        for k in 0..n {
                            let f = |t: i32| (a.0 + (b.0 - a.0) * t / n, a.1 + (b.1 - a.1) * t / n);
                            out.push([f(k), f(k + 1)]);
                        }
                    }
                }
            }
            _ => {
                let k = px(symbol_half_size(s));
                for q in s.points.iter().filter(|q| inside(p, q)) {
                    let (u, v) = at(q.x, q.y);
                    out.push([(u - k, v - k), (u + k, v + k)]);
                    if let Some(e) = q.err.filter(|e| e.is_finite() && *e > 0.0) {
                        let lo = if p.y.log && q.y - e <= 0.0 {
                            ylo
                        } else {
                            (q.y - e).clamp(ylo, yhi)
                        };
                        out.push([at(q.x, lo), at(q.x, (q.y + e).clamp(ylo, yhi))]);
                    }
                }
            }
        }
    }
    out
}

/// Whether two boxes (corners in any order) overlap.
fn overlaps(a: [(i32, i32); 2], b: [(i32, i32); 2]) -> bool {
    let span = |u: i32, v: i32| (u.min(v), u.max(v));
    let (ax, ay) = (span(a[0].0, a[1].0), span(a[0].1, a[1].1));
    let (bx, by) = (span(b[0].0, b[1].0), span(b[0].1, b[1].1));
    ax.0 <= bx.1 && bx.0 <= ax.1 && ay.0 <= by.1 && by.0 <= ay.1
}

/// The legend's place: the panel's preferred corner if it covers no data, else the first free
/// corner or edge middle, else outside the plot.
fn place_legend(
    p: &Panel,
    covered: &[[(i32, i32); 2]],
    area: (i32, i32),
    size: (i32, i32),
) -> Placement {
    let (aw, ah) = area;
    let (w, h) = size;
    let inset = px(5);
    let (l, r, t, b) = (inset, aw - w - inset, inset, ah - h - inset);
    let mid = (aw - w) / 2;
    let preferred = match p.legend {
        LegendAt::UpperLeft => (l, t),
        LegendAt::UpperRight => (r, t),
        LegendAt::LowerLeft => (l, b),
        LegendAt::LowerRight => (r, b),
    };
    if w + 2 * inset <= aw && h + 2 * inset <= ah {
        let candidates = [
            preferred,
            (l, t),
            (r, t),
            (l, b),
            (r, b),
            (mid, t),
            (mid, b),
        ];
        let pad = px(3);
        for (x, y) in candidates {
            let bx = [(x - pad, y - pad), (x + w + pad, y + h + pad)];
            if !covered.iter().any(|c| overlaps(*c, bx)) {
                return Placement::Inside(x, y);
            }
        }
    }
    Placement::Outside {
        width: w,
        height: h,
    }
}

fn draw_in<DB, X, Y>(area: &DrawingArea<DB, Shift>, p: &Panel, xs: X, ys: Y) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64> + Clone,
    Y: AsRangedCoord<Value = f64> + Clone,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    // Heat-map cells under lines, lines under filled symbols, open symbols above the filled
    // ones (an MD point on a DSMC point stays visible), notes last; the legend follows.
    let rank = |s: &Series| match s.mark {
        _ if s.on_top => 4,
        Mark::Cells => 0,
        Mark::Line { .. } => 1,
        Mark::Filled(_) | Mark::Cross => 2,
        Mark::Note => 5,
        _ => 3,
    };
    let mut ordered: Vec<&Series> = p.series.iter().collect();
    ordered.sort_by_key(|s| rank(s));
    let labels = listed(p, &ordered);
    // a first chart (nothing drawn) gives the data's pixels, where the legend must not go
    let placement = if labels.is_empty() {
        Placement::Inside(0, 0)
    } else {
        let probe = build_chart(area, xs.clone(), ys.clone(), 0)?;
        let (aw, ah) = probe.plotting_area().dim_in_pixel();
        let size = legend_size(&labels)?;
        place_legend(p, &covered(&probe, p), (aw as i32, ah as i32), size)
    };
    let (plot_area, legend_area) = match placement {
        Placement::Outside { width, height } => {
            // right of the plot if the legend is narrow, else below it
            let (w, h) = area.dim_in_pixel();
            let (a, b) = if 3 * width <= w as i32 {
                area.split_horizontally(w as i32 - width - px(12))
            } else {
                area.split_vertically(h as i32 - height - px(12))
            };
            (a, Some(b))
        }
        Placement::Inside(..) => (area.clone(), None),
    };
    let mut chart = build_chart(&plot_area, xs, ys, 0)?;
    let (fx, fy) = (TickFormat::of(&p.x), TickFormat::of(&p.y));
    chart
        .configure_mesh()
        .x_desc(&p.x.label)
        .y_desc(&p.y.label)
        .axis_desc_style(("sans-serif", px(15)))
        .label_style(("sans-serif", px(12)))
        .light_line_style(RGBColor(246, 246, 246).stroke_width(pxu(1)))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(pxu(1)))
        .axis_style(BLACK.stroke_width(pxu(1)))
        .set_all_tick_mark_size(px(5))
        .x_label_formatter(&|v| fx.label(*v))
        .y_label_formatter(&|v| fy.label(*v))
        .x_labels(label_count(&p.x))
        .y_labels(label_count(&p.y))
        .draw()
        .map_err(render_err)?;
    draw_all(&mut chart, &ordered, p, false)?;
    if labels.is_empty() {
        return Ok(());
    }
    match (placement, legend_area) {
        (Placement::Inside(x, y), _) => {
            draw_legend(&mut chart, SeriesLabelPosition::Coordinate(x, y))
        }
        (_, Some(legend_area)) => {
            // the legend's own chart right of the plot: the series registered, nothing drawn
            let mut side = ChartBuilder::on(&legend_area)
                .margin_top(px(4))
                .build_cartesian_2d(0f64..1f64, 0f64..1f64)
                .map_err(render_err)?;
            draw_all(&mut side, &ordered, p, true)?;
            draw_legend(&mut side, SeriesLabelPosition::UpperLeft)
        }
        _ => Ok(()),
    }
}

/// Draw every series of `ordered` (`legend_only`: register the legend entries of the series
/// that draw something, drawing nothing).
fn draw_all<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    ordered: &[&Series],
    p: &Panel,
    legend_only: bool,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    for s in ordered {
        match s.mark {
            Mark::Line { dashed } => draw_line(chart, s, dashed, p.y.log, legend_only)?,
            Mark::Filled(_) | Mark::Open(_) | Mark::Cross | Mark::Plus => {
                draw_symbols(chart, s, p, legend_only)?
            }
            Mark::Cells => draw_cells(chart, s, p, legend_only)?,
            Mark::Note => {
                chart
                    .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                    .map_err(render_err)?
                    .label(&s.label)
                    .legend(|(x, y)| EmptyElement::at((x, y)));
            }
        }
    }
    Ok(())
}

/// The legend box of `chart`'s registered series at `pos`.
fn draw_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    chart
        .configure_series_labels()
        .position(pos)
        .label_font(("sans-serif", px(LEGEND_FONT)))
        .legend_area_size(px(LEGEND_SWATCH))
        .margin(px(LEGEND_MARGIN))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(120, 120, 120).stroke_width(pxu(1)))
        .draw()
        .map_err(render_err)?;
    Ok(())
}

/// Displayed half-size in px of a series' symbols: open symbols (MD) 3 px larger than filled
/// ones of the same nominal size, so an open symbol on a filled one rings it with a gap.
fn symbol_half_size(s: &Series) -> i32 {
    match s.mark {
        Mark::Open(_) | Mark::Plus => s.size + 3,
        _ => s.size,
    }
}

/// Stroke width in px of open symbols (and crosses, pluses): a line a reader sees.
pub const OPEN_STROKE: u32 = 2;

/// A line series: split at non-finite points (missing theory leaves a gap), dashed or solid.
fn draw_line<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    s: &Series,
    dashed: bool,
    log_y: bool,
    legend_only: bool,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let color = s.color;
    // Split at non-finite points so missing theory leaves a gap.
    let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for q in &s.points {
        if q.y.is_finite() && q.x.is_finite() && (!log_y || q.y > 0.0) {
            segments.last_mut().expect("non-empty").push((q.x, q.y));
        } else if !segments.last().expect("non-empty").is_empty() {
            segments.push(Vec::new());
        }
    }
    let style = ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: pxu(s.width),
    };
    let mut segments: Vec<_> = segments.into_iter().filter(|s| !s.is_empty()).collect();
    if segments.is_empty() {
        return Ok(()); // nothing drawn, nothing listed (the figure says why in a note)
    }
    if legend_only {
        segments = vec![Vec::new()];
    }
    let mut first = true;
    for seg in segments {
        let anno = if dashed {
            chart
                .draw_series(DashedLineSeries::new(seg, pxu(8), pxu(5), style))
                .map_err(render_err)?
        } else {
            chart
                .draw_series(LineSeries::new(seg, style))
                .map_err(render_err)?
        };
        if first {
            let anno = anno.label(&s.label);
            if dashed {
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (px(8), 0)], style)
                        + PathElement::new(vec![(px(13), 0), (px(21), 0)], style)
                });
            } else {
                anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + px(20), y)], style));
            }
            first = false;
        }
    }
    Ok(())
}

/// Symbols with their error bars (under them): filled/open circles, squares, triangles,
/// crosses, pluses; points outside the panel's range are left out.
fn draw_symbols<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    s: &Series,
    p: &Panel,
    legend_only: bool,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let color = s.color;
    let (ylo, yhi) = p.y.range;
    let inside = |q: &Point| inside(p, q);
    let clamp_y = |v: f64| v.clamp(ylo, yhi);
    let shape = match s.mark {
        Mark::Filled(sh) | Mark::Open(sh) => sh,
        _ => Shape::Circle,
    };
    let filled = matches!(s.mark, Mark::Filled(_));
    let style = ShapeStyle {
        color: color.to_rgba(),
        filled,
        stroke_width: if filled { pxu(1) } else { pxu(OPEN_STROKE) },
    };
    // Error bars first, under the symbols.
    let bars: Vec<PathElement<(f64, f64)>> = s
        .points
        .iter()
        .filter(|q| inside(q))
        .filter_map(|q| {
            let e = q.err.filter(|e| e.is_finite() && *e > 0.0)?;
            let lo = if p.y.log && q.y - e <= 0.0 {
                ylo
            } else {
                clamp_y(q.y - e)
            };
            Some(PathElement::new(
                vec![(q.x, lo), (q.x, clamp_y(q.y + e))],
                ShapeStyle {
                    stroke_width: pxu(1),
                    ..style
                },
            ))
        })
        .collect();
    let mut pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .filter(|q| inside(q))
        .map(|q| (q.x, q.y))
        .collect();
    if pts.is_empty() {
        return Ok(()); // nothing drawn, nothing listed
    }
    if legend_only {
        pts.clear();
    } else {
        chart.draw_series(bars).map_err(render_err)?;
    }
    let label = s.label.as_str();
    let k = px(symbol_half_size(s));
    // The same symbol expression at data points and in the legend.
    macro_rules! symbols {
        (|$c:ident| $e:expr) => {{
            chart
                .draw_series(pts.into_iter().map(|$c| $e))
                .map_err(render_err)?
                .label(label)
                .legend(move |(x, y)| {
                    let $c = (x + px(10), y);
                    $e
                });
        }};
    }
    let one = px(1);
    let tri = vec![(0, -k - one), (k, k - one), (-k, k - one), (0, -k - one)];
    match (s.mark, shape) {
        (Mark::Cross, _) => symbols!(|c| EmptyElement::at(c)
            + PathElement::new(vec![(-k, -k), (k, k)], style)
            + PathElement::new(vec![(-k, k), (k, -k)], style)),
        (Mark::Plus, _) => symbols!(|c| EmptyElement::at(c)
            + PathElement::new(vec![(-k - one, 0), (k + one, 0)], style)
            + PathElement::new(vec![(0, -k - one), (0, k + one)], style)),
        (_, Shape::Circle) => {
            symbols!(|c| EmptyElement::at(c) + Circle::new((0, 0), k, style))
        }
        (Mark::Filled(_), Shape::Square) => {
            symbols!(|c| EmptyElement::at(c)
                + Rectangle::new([(-k + one, -k + one), (k - one, k - one)], style))
        }
        // an open square as a closed path: the SVG backend gives rectangles no stroke width
        (_, Shape::Square) => {
            let q = k - one;
            symbols!(|c| EmptyElement::at(c)
                + PathElement::new(vec![(-q, -q), (q, -q), (q, q), (-q, q), (-q, -q)], style))
        }
        (Mark::Filled(_), Shape::Triangle) => {
            symbols!(|c| EmptyElement::at(c) + Polygon::new(tri.clone(), style))
        }
        (_, Shape::Triangle) => {
            symbols!(|c| EmptyElement::at(c) + PathElement::new(tri.clone(), style))
        }
    }

    Ok(())
}

/// Heat-map cells, clipped to the panel's range.
fn draw_cells<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    s: &Series,
    p: &Panel,
    legend_only: bool,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let color = s.color;
    let (ylo, yhi) = p.y.range;
    let (xlo, xhi) = p.x.range;
    let clamp_y = |v: f64| v.clamp(ylo, yhi);
    let style = ShapeStyle {
        color: color.to_rgba(),
        filled: true,
        stroke_width: 0,
    };
    if s.cells.is_empty() {
        return Ok(());
    }
    let rects: Vec<Rectangle<(f64, f64)>> = s
        .cells
        .iter()
        .filter(|_| !legend_only)
        .map(|c| {
            Rectangle::new(
                [
                    (c.x0.max(xlo), clamp_y(c.y0)),
                    (c.x1.min(xhi), clamp_y(c.y1)),
                ],
                style,
            )
        })
        .collect();
    chart
        .draw_series(rects)
        .map_err(render_err)?
        .label(&s.label)
        .legend(move |(x, y)| Rectangle::new([(x, y - px(6)), (x + px(18), y + px(6))], style));

    Ok(())
}

/// Short tick labels: 0.001 -> "1e-3", 25000 -> "2.5e4", otherwise up to 3 significant digits.
pub fn short_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e4).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        if (m.round() - m).abs() < 1e-6 {
            format!("{}e{}", m.round(), e)
        } else {
            format!("{:.1}e{}", m, e)
        }
    } else {
        let s = format!("{:.3}", v);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}
