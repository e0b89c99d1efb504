//! Issue 21 items 12-14: what a reader sees. Open (MD) symbols ring the filled (DSMC) ones and
//! are drawn above them, legends list only what is drawn and cover no data, captions fit their
//! panels, and every axis writes its ticks one way. Checked on the SVG (parsed, not compared as
//! bytes) of the figures' own renderers fed with small data sets.

mod figures_util;

use figures_util::Svg;
use roughgas::figures::chart::*;
use roughgas::figures::curves::Curves;
use roughgas::figures::sim::{Source, Value};
use roughgas::figures::{branches, fig2, mixture};

fn doc(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap()
}

fn attr(n: &roxmltree::Node, a: &str) -> f64 {
    n.attribute(a).unwrap().parse().unwrap()
}

fn ok(x: f64) -> Value {
    Value {
        mean: x,
        stderr: 0.01 * x,
        stationary: true,
    }
}

/// fig2-shaped data: theory lines, DSMC and MD agreeing exactly at two sizes.
fn agreeing() -> Curves {
    let mut d = Curves::new("size_ratio");
    for k in 0..40 {
        let s = 0.25 + 0.07 * k as f64;
        d.theory(s, "tau_tr", Some(s));
        d.theory(s, "tau_rot", Some(s * s));
    }
    for s in [0.5, 1.5] {
        for src in [Source::Dsmc, Source::Md] {
            d.sim(s, src, "tau_tr", ok(s));
            d.sim(s, src, "tau_rot", ok(s * s));
        }
    }
    d
}

/// Open squares: closed 5-point polylines; (half-size, stroke width, centre, document index).
fn open_squares(svg: &str, color: &str) -> Vec<(f64, f64, (f64, f64), usize)> {
    let d = doc(svg);
    d.descendants()
        .enumerate()
        .filter(|(_, n)| n.has_tag_name("polyline"))
        .filter(|(_, n)| {
            n.attribute("stroke")
                .is_some_and(|c| c.eq_ignore_ascii_case(color))
        })
        .filter_map(|(i, n)| {
            let pts: Vec<(f64, f64)> = n
                .attribute("points")?
                .split_whitespace()
                .filter_map(|p| {
                    let (a, b) = p.split_once(',')?;
                    Some((a.parse().ok()?, b.parse().ok()?))
                })
                .collect();
            if pts.len() != 5 || pts[0] != pts[4] {
                return None;
            }
            let (x0, x1) = (pts[0].0.min(pts[2].0), pts[0].0.max(pts[2].0));
            let (y0, y1) = (pts[0].1.min(pts[2].1), pts[0].1.max(pts[2].1));
            let w: f64 = n.attribute("stroke-width")?.parse().ok()?;
            Some((0.5 * (x1 - x0), w, (0.5 * (x0 + x1), 0.5 * (y0 + y1)), i))
        })
        .collect()
}

/// Filled circles of `color`: (radius, centre, document index).
fn filled_circles(svg: &str, color: &str) -> Vec<(f64, (f64, f64), usize)> {
    let d = doc(svg);
    d.descendants()
        .enumerate()
        .filter(|(_, n)| n.has_tag_name("circle"))
        .filter(|(_, n)| {
            n.attribute("fill")
                .is_some_and(|c| c.eq_ignore_ascii_case(color))
        })
        .map(|(i, n)| (attr(&n, "r"), (attr(&n, "cx"), attr(&n, "cy")), i))
        .collect()
}

#[test]
fn md_open_symbols_ring_the_dsmc_ones_are_drawn_above_them_and_in_the_legend() {
    let svg = fig2::figure(&agreeing(), 0.9, "fig2a").to_svg().unwrap();
    let scale = Svg::parse(&svg).scale();
    for color in ["#0072B2", "#D55E00"] {
        let squares = open_squares(&svg, color);
        let circles = filled_circles(&svg, color);
        // two data points and one legend swatch each
        assert_eq!(squares.len(), 3, "{color}: open squares");
        assert_eq!(circles.len(), 3, "{color}: filled circles");
        for &(half, width, (x, y), i) in &squares {
            // the square's half-side beyond the circle's radius by at least one stroke: a ring
            let r = circles[0].0;
            assert!(half - r >= width, "{color}: half-size {half} vs radius {r}");
            assert!(width >= 1.5 * scale, "{color}: stroke {width} (< 1.5 px)");
            // above the filled circle it sits on (drawn later in the document)
            if let Some(c) = circles
                .iter()
                .find(|c| (c.1 .0 - x).abs() < 1.0 && (c.1 .1 - y).abs() < 1.0)
            {
                assert!(i > c.2, "{color}: open square under the filled circle");
            }
        }
        // every data square sits on a data circle (they agree), so each is checked above
        let on = squares
            .iter()
            .filter(|s| {
                circles
                    .iter()
                    .any(|c| (c.1 .0 - s.2 .0).abs() < 1.0 && (c.1 .1 - s.2 .1).abs() < 1.0)
            })
            .count();
        assert_eq!(on, 2, "{color}: MD squares on DSMC circles");
    }
}

#[test]
fn a_theory_without_an_answer_is_a_note_not_a_legend_entry() {
    let mut d = agreeing();
    for k in 0..40 {
        let s = 0.25 + 0.07 * k as f64;
        d.sonine(s, "tau_tr", None);
        d.sonine(s, "tau_rot", None);
    }
    let svg = Svg::parse(&fig2::figure(&d, 0.7, "fig2b").to_svg().unwrap());
    assert!(svg.has_text("T1tr/T2tr Maxwellian theory"));
    assert!(
        !svg.has_text("T1tr/T2tr Sonine theory"),
        "{:?}",
        svg.texts()
    );
    assert!(!svg.has_text("T1rot/T2rot Sonine theory"));
    assert!(svg.has_text_containing("Sonine theory: no converged"));
    // with values the Sonine lines are drawn and listed
    let mut d = agreeing();
    for k in 0..40 {
        let s = 0.25 + 0.07 * k as f64;
        d.sonine(s, "tau_tr", Some(1.01 * s));
        d.sonine(s, "tau_rot", Some(1.01 * s * s));
    }
    let svg = Svg::parse(&fig2::figure(&d, 0.9, "fig2a").to_svg().unwrap());
    assert!(svg.has_text("T1tr/T2tr Sonine theory"));
    assert!(!svg.has_text_containing("no converged"));
}

#[test]
fn a_series_that_draws_nothing_is_not_listed() {
    let panel = Panel {
        title: "t".into(),
        x: Axis::linear("x", (0.0, 1.0)),
        y: Axis::log("y", (0.1, 10.0)),
        series: vec![
            Series::points(
                "drawn",
                Mark::Line { dashed: false },
                palette::BLUE,
                vec![Point::new(0.1, 1.0), Point::new(0.9, 2.0)],
            ),
            Series::points(
                "all NaN",
                Mark::Line { dashed: true },
                palette::RED,
                vec![Point::new(0.1, f64::NAN), Point::new(0.9, f64::NAN)],
            ),
            Series::points(
                "outside",
                Mark::Open(Shape::Square),
                palette::GREEN,
                vec![Point::new(5.0, 1.0)],
            ),
        ],
        legend: LegendAt::UpperLeft,
    };
    let fig = Figure {
        panels: vec![panel],
        columns: 1,
        panel_size: (500, 400),
    };
    let svg = Svg::parse(&fig.to_svg().unwrap());
    assert!(svg.has_text("drawn"));
    assert!(!svg.has_text("all NaN"));
    assert!(!svg.has_text("outside"));
}

/// The legend boxes: (x0, y0, x1, y1) of the translucent white rectangles.
fn legend_boxes(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    doc(svg)
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.85"))
        .map(|n| {
            let (x, y) = (attr(&n, "x"), attr(&n, "y"));
            (x, y, x + attr(&n, "width"), y + attr(&n, "height"))
        })
        .collect()
}

/// Every data mark's point: circle centres and polyline vertices that are not in a legend's
/// swatch column (its left 35 px).
fn assert_no_data_under_legends(svg: &str) {
    let scale = Svg::parse(svg).scale();
    let boxes = legend_boxes(svg);
    assert!(!boxes.is_empty());
    let d = doc(svg);
    let mut pts = Vec::new();
    for n in d.descendants() {
        if n.has_tag_name("circle") {
            pts.push((attr(&n, "cx"), attr(&n, "cy")));
        } else if n.has_tag_name("polyline") {
            for p in n.attribute("points").unwrap_or("").split_whitespace() {
                let (a, b) = p.split_once(',').unwrap();
                pts.push((a.parse().unwrap(), b.parse().unwrap()));
            }
        }
    }
    for (x0, y0, x1, y1) in boxes {
        let swatches = x0 + 35.0 * scale;
        for &(x, y) in &pts {
            let under = x > swatches && x < x1 && y > y0 && y < y1;
            assert!(
                !under,
                "data at ({x}, {y}) under the legend ({x0}, {y0}, {x1}, {y1})"
            );
        }
    }
}

#[test]
fn legends_go_to_a_free_corner_or_outside_the_plot() {
    // points everywhere but the lower right: the upper-left legend moves there
    let mut pts = Vec::new();
    for i in 0..10 {
        for j in 0..10 {
            if !(i >= 5 && j < 5) {
                pts.push(Point::new(i as f64, j as f64));
            }
        }
    }
    let panel = |pts: Vec<Point>| Panel {
        title: "crowded".into(),
        x: Axis::linear("x", (-0.5, 9.5)),
        y: Axis::linear("y", (-0.5, 9.5)),
        series: vec![
            Series::points("points", Mark::Filled(Shape::Circle), palette::BLUE, pts),
            Series::note("a note"),
        ],
        legend: LegendAt::UpperLeft,
    };
    let fig = |pts| Figure {
        panels: vec![panel(pts)],
        columns: 1,
        panel_size: (600, 500),
    };
    assert_no_data_under_legends(&fig(pts).to_svg().unwrap());
    // no free corner at all: the legend leaves the plot
    let full: Vec<Point> = (0..100)
        .map(|k| Point::new((k % 10) as f64, (k / 10) as f64))
        .collect();
    assert_no_data_under_legends(&fig(full).to_svg().unwrap());
    // the figures' own data: fig2 and the mixture
    assert_no_data_under_legends(&fig2::figure(&agreeing(), 0.9, "fig2a").to_svg().unwrap());
    assert_no_data_under_legends(&mixture::figure(&mixture_data()).to_svg().unwrap());
}

fn mixture_data() -> Curves {
    let mut d = Curves::new("x1");
    for k in 1..60 {
        let x = k as f64 / 60.0;
        d.theory(x, "tau_tr", Some(1.06 + 0.02 * x));
        d.theory(x, "tau_rot", Some(2.6 - 1.1 * x));
        d.theory(x, "theta", Some(0.34 - 0.1 * x));
        d.theory(x, "theta1", Some(0.84 - 0.5 * x));
    }
    for x in [0.01, 0.1, 0.5, 0.9] {
        d.sim(x, Source::Dsmc, "tau_tr", ok(1.06 + 0.02 * x));
        d.sim(x, Source::Dsmc, "tau_rot", ok(2.6 - 1.1 * x));
        d.sim(x, Source::Md, "theta", ok(0.34 - 0.1 * x));
        d.sim(x, Source::Md, "theta1", ok(0.84 - 0.5 * x));
    }
    d
}

/// Caption lines: (x centre, y, width estimate, font size), from the largest font of the SVG.
fn captions(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    let d = doc(svg);
    let texts: Vec<_> = d.descendants().filter(|n| n.has_tag_name("text")).collect();
    let big = texts
        .iter()
        .map(|n| attr(n, "font-size"))
        .fold(0.0, f64::max);
    texts
        .iter()
        .filter(|n| attr(n, "font-size") == big)
        .map(|n| {
            let chars = n.text().unwrap_or("").trim().chars().count() as f64;
            // 0.6 em per character: DejaVu Sans' average advance is about 0.55 em
            (attr(n, "x"), attr(n, "y"), 0.6 * big * chars, big)
        })
        .collect()
}

#[test]
fn panel_captions_fit_their_panels_and_never_overlap() {
    let fig = mixture::figure(&mixture_data());
    let svg = fig.to_svg().unwrap();
    let scale = Svg::parse(&svg).scale();
    let panel_w = fig.panel_size.0 as f64 * scale;
    let caps = captions(&svg);
    assert!(caps.len() >= 2, "{caps:?}");
    for (i, a) in caps.iter().enumerate() {
        // inside its own panel
        let k = (a.0 / panel_w).floor();
        assert!(
            a.0 - a.2 / 2.0 >= k * panel_w && a.0 + a.2 / 2.0 <= (k + 1.0) * panel_w,
            "caption line {a:?} leaves its panel (width {panel_w})"
        );
        for b in &caps[i + 1..] {
            let apart_x = (a.0 - b.0).abs() >= (a.2 + b.2) / 2.0;
            let apart_y = (a.1 - b.1).abs() >= a.3;
            assert!(apart_x || apart_y, "captions {a:?} and {b:?} overlap");
        }
    }
}

fn plain(t: &str) -> bool {
    t.parse::<f64>().is_ok() && !t.contains('e')
}

fn scientific(t: &str) -> bool {
    let t = t.strip_prefix('-').unwrap_or(t);
    let rest = match t.split_once("×") {
        Some((m, r)) => {
            if m.parse::<f64>().is_err() {
                return false;
            }
            r
        }
        None => t,
    };
    rest.strip_prefix("10")
        .is_some_and(|e| !e.is_empty() && e.chars().all(|c| "⁻⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c)))
}

/// Tick labels of the x axis (centred, one baseline) and of the y axis (right-aligned).
fn ticks(svg: &str) -> (Vec<String>, Vec<String>) {
    let d = doc(svg);
    let small: Vec<_> = d
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("transform").is_none())
        .collect();
    let size = small
        .iter()
        .map(|n| attr(n, "font-size"))
        .fold(f64::INFINITY, f64::min);
    let labels: Vec<_> = small
        .iter()
        .filter(|n| attr(n, "font-size") == size)
        .collect();
    let text = |n: &&roxmltree::Node| n.text().unwrap_or("").trim().to_string();
    let y: Vec<String> = labels
        .iter()
        .filter(|n| n.attribute("text-anchor") == Some("end"))
        .map(text)
        .collect();
    // the x labels share the lowest baseline of the centred small texts
    let base = labels
        .iter()
        .filter(|n| n.attribute("text-anchor") == Some("middle"))
        .map(|n| attr(n, "y"))
        .fold(f64::NEG_INFINITY, f64::max);
    let x: Vec<String> = labels
        .iter()
        .filter(|n| n.attribute("text-anchor") == Some("middle") && attr(n, "y") == base)
        .map(text)
        .collect();
    (x, y)
}

#[test]
fn every_axis_writes_its_ticks_one_way_and_log_axes_keep_their_end_decades() {
    let panel = |x: Axis, y: Axis| Figure {
        panels: vec![Panel {
            title: "ticks".into(),
            x,
            y,
            series: vec![Series::points(
                "p",
                Mark::Filled(Shape::Circle),
                palette::BLUE,
                vec![Point::new(1e-3, 1.0)],
            )],
            legend: LegendAt::LowerRight,
        }],
        columns: 1,
        panel_size: (700, 500),
    };
    // a cost axis over eight decades and a ratio axis from exactly 0.1 to exactly 100
    let svg = panel(
        Axis::log("cost", (1e-7, 40.0)),
        Axis::log("ratio", (0.1, 100.0)),
    )
    .to_svg()
    .unwrap();
    let (x, y) = ticks(&svg);
    assert!(x.len() >= 6, "{x:?}");
    assert!(
        x.iter().all(|t| scientific(t)),
        "x ticks mix formats: {x:?}"
    );
    assert!(
        x.contains(&"10⁻⁶".to_string()) && x.contains(&"10¹".to_string()),
        "{x:?}"
    );
    assert!(y.iter().all(|t| plain(t)), "y ticks mix formats: {y:?}");
    for end in ["0.1", "1", "10", "100"] {
        assert!(
            y.contains(&end.to_string()),
            "log axis lost the tick {end}: {y:?}"
        );
    }
    // a linear axis reaching 2e4 is written in powers of ten throughout (0 is both)
    let svg = panel(
        Axis::linear("n", (0.0, 20000.0)),
        Axis::log("r", (1e-4, 1e6)),
    )
    .to_svg()
    .unwrap();
    let (x, y) = ticks(&svg);
    assert!(x.iter().all(|t| t == "0" || scientific(t)), "{x:?}");
    assert!(y.iter().all(|t| scientific(t)), "{y:?}");
    assert!(
        y.contains(&"10⁻⁴".to_string()) && y.contains(&"10⁶".to_string()),
        "{y:?}"
    );
}

#[test]
fn tick_format_rule() {
    assert_eq!(
        TickFormat::of(&Axis::log("", (0.01, 9000.0))),
        TickFormat::Plain
    );
    assert_eq!(
        TickFormat::of(&Axis::log("", (0.01, 1e4))),
        TickFormat::Scientific
    );
    assert_eq!(TickFormat::Scientific.label(1e6), "10⁶");
    assert_eq!(TickFormat::Scientific.label(2.5e4), "2.5×10⁴");
    assert_eq!(TickFormat::Scientific.label(1e-3), "10⁻³");
    assert_eq!(TickFormat::Plain.label(0.25), "0.25");
    assert_eq!(TickFormat::Plain.label(1000.0), "1000");
}

#[test]
fn branches_name_negative_roots_as_no_speed_ratio() {
    // fig2a's scene at sigma1/sigma2 = 1: the quartic has a real root x < 0 with positive
    // ratios (roughgas hcs lists it as `x < 0`)
    let rows = branches::compute(0.9, &[1.0]).unwrap();
    let neg: Vec<_> = rows.iter().filter(|r| r.im == 0.0 && r.re < 0.0).collect();
    assert!(!neg.is_empty());
    for r in neg {
        assert_eq!(branches::class_name(r), branches::X_NEGATIVE);
        assert!(!branches::class_name(r).contains("temperature"));
    }
    let svg = Svg::parse(&branches::figure(&rows, 0.9).to_svg().unwrap());
    assert!(svg.has_text(branches::X_NEGATIVE), "{:?}", svg.texts());
}
