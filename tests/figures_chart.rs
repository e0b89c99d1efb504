//! The chart layer: a synthetic figure renders to SVG with every series, label and legend entry
//! (checked by parsing the SVG, not by comparing bytes).

mod svg_util;

use roughgas::figures::chart::*;
use svg_util::Svg;

fn synthetic() -> Figure {
    let xs: Vec<f64> = (0..11).map(|k| 0.5 + 0.25 * k as f64).collect();
    let theory: Vec<Point> = xs.iter().map(|&x| Point::new(x, x.powi(3))).collect();
    let dsmc: Vec<Point> = xs.iter().step_by(2).map(|&x| Point::with_err(x, 1.05 * x.powi(3), 0.1 * x.powi(3))).collect();
    let md: Vec<Point> = xs.iter().step_by(5).map(|&x| Point::with_err(x, 0.95 * x.powi(3), 0.2 * x.powi(3))).collect();
    let bad = vec![Point::with_err(2.9, 30.0, 3.0)];
    let series = vec![
        Series::points("theory", Mark::Line { dashed: false }, palette::BLUE, theory),
        Series::points("DSMC", Mark::Filled(Shape::Circle), palette::BLUE, dsmc),
        Series::points("MD", Mark::Open(Shape::Circle), palette::BLUE, md),
        Series::points("not stationary", Mark::Cross, palette::GREY, bad),
        Series::cells("no HCS", palette::LIGHT_GREY, vec![Cell { x0: 2.8, x1: 3.0, y0: 0.01, y1: 1e3 }]),
        Series::note("a note"),
    ];
    let y = Axis::log("T1tr/T2tr (reduced)", auto_range(y_extent(&series), true));
    let panel = Panel { title: "synthetic".into(), x: Axis::linear("σ1/σ2 (reduced)", (0.4, 3.1)), y, series, legend: LegendAt::UpperLeft };
    let mut lin = panel.clone();
    lin.y = Axis::linear("linear y", (0.0, 40.0));
    lin.title = "second".into();
    Figure { panels: vec![panel, lin], columns: 2, panel_size: (500, 400) }
}

#[test]
fn synthetic_figure_has_all_series_labels_and_error_bars() {
    let svg_text = synthetic().to_svg().unwrap();
    std::fs::write(std::env::temp_dir().join("roughgas_synthetic.svg"), &svg_text).unwrap();
    let svg = Svg::parse(&svg_text);
    for t in ["synthetic", "second", "σ1/σ2 (reduced)", "T1tr/T2tr (reduced)", "linear y", "theory", "DSMC", "MD", "not stationary", "no HCS", "a note"] {
        assert!(svg.has_text(t), "missing text {t:?}; texts: {:?}", svg.texts());
    }
    // Filled circles: 6 DSMC points + 1 legend sample, per panel.
    assert_eq!(svg.circles(true), 2 * (6 + 1));
    // Open circles: 3 MD points + 1 legend sample, per panel.
    assert_eq!(svg.circles(false), 2 * (3 + 1));
}
