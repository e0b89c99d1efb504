//! Helpers of the figure tests: SVG inspection (parsed with roxmltree, never compared as bytes)
//! and a stand-in simulator for rendering tests.
#![allow(dead_code)]

use roughgas::figures::sim::{CumulantValues, SimPoint, SimRequest, Simulator, Source, Value};
use roughgas::model::ImpurityProblem;
use roughgas::observe::{Observation, SpeciesMoments};

/// A parsed SVG document.
pub struct Svg {
    text: String,
}

/// A `<polyline>`: stroke colour and points.
pub struct Polyline {
    pub stroke: String,
    pub points: Vec<(f64, f64)>,
}

impl Svg {
    pub fn parse(text: &str) -> Svg {
        let doc = roxmltree::Document::parse(text).expect("the SVG is well-formed XML");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        Svg {
            text: text.to_string(),
        }
    }
    /// Drawing units per displayed pixel: the `viewBox` width over the `width` attribute.
    pub fn scale(&self) -> f64 {
        let doc = self.doc();
        let root = doc.root_element();
        let width: f64 = root.attribute("width").unwrap().parse().unwrap();
        let vb: Vec<f64> = root
            .attribute("viewBox")
            .unwrap()
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        vb[2] / width
    }
    fn doc(&self) -> roxmltree::Document<'_> {
        roxmltree::Document::parse(&self.text).unwrap()
    }
    /// Text content of every `<text>` element.
    pub fn texts(&self) -> Vec<String> {
        self.doc()
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_string())
            .collect()
    }
    pub fn has_text(&self, t: &str) -> bool {
        self.texts().iter().any(|x| x == t)
    }
    pub fn has_text_containing(&self, t: &str) -> bool {
        self.texts().iter().any(|x| x.contains(t))
    }
    pub fn assert_texts(&self, want: &[&str]) {
        for t in want {
            assert!(
                self.has_text(t),
                "missing text {t:?}; texts: {:?}",
                self.texts()
            );
        }
    }
    /// Number of `<circle>` elements, filled (`fill` not none) or open, optionally of one colour.
    pub fn circles(&self, filled: bool) -> usize {
        self.doc()
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .filter(|n| (n.attribute("fill").unwrap_or("none") != "none") == filled)
            .count()
    }
    /// Number of `tag` elements with stroke or fill `color` (e.g. "#0072B2").
    pub fn count_colored(&self, tag: &str, color: &str) -> usize {
        self.doc()
            .descendants()
            .filter(|n| n.has_tag_name(tag))
            .filter(|n| {
                n.attribute("stroke")
                    .is_some_and(|c| c.eq_ignore_ascii_case(color))
                    || n.attribute("fill")
                        .is_some_and(|c| c.eq_ignore_ascii_case(color))
            })
            .count()
    }
    /// Every `<polyline>`.
    pub fn polylines(&self) -> Vec<Polyline> {
        self.doc()
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .map(|n| Polyline {
                stroke: n.attribute("stroke").unwrap_or("").to_string(),
                points: n
                    .attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .filter_map(|p| {
                        let (a, b) = p.split_once(',')?;
                        Some((a.parse().ok()?, b.parse().ok()?))
                    })
                    .collect(),
            })
            .collect()
    }
    /// Vertical two-point polylines (error bars; a tiny bar may round to zero length) of colour `color`.
    pub fn error_bars(&self, color: &str) -> usize {
        self.polylines()
            .iter()
            .filter(|p| {
                p.stroke.eq_ignore_ascii_case(color)
                    && p.points.len() == 2
                    && p.points[0].0 == p.points[1].0
            })
            .count()
    }
    /// Crosses of colour `color`: pairs of 2-point diagonals spanning 2 x 5 px (the symbol size),
    /// which tells them from the 2-point dashes of a dashed line.
    pub fn crosses(&self, color: &str) -> usize {
        self.polylines()
            .iter()
            .filter(|p| {
                p.stroke.eq_ignore_ascii_case(color)
                    && p.points.len() == 2
                    && (p.points[0].0 - p.points[1].0).abs() == self.scale() * 10.0
                    && (p.points[0].1 - p.points[1].1).abs() == self.scale() * 10.0
            })
            .count()
            / 2
    }
    /// Longest polyline of colour `color` (number of points): a theory line.
    pub fn longest_line(&self, color: &str) -> usize {
        self.polylines()
            .iter()
            .filter(|p| p.stroke.eq_ignore_ascii_case(color))
            .map(|p| p.points.len())
            .max()
            .unwrap_or(0)
    }
}

/// Stand-in simulator for RENDERING tests: returns the theory's HCS values times `factor`
/// (so the expected deviations are known exactly), 1 % error bars, and marks sizes above
/// `stationary_below` as not stationary. Never used to test physics.
pub struct StandIn {
    pub source: Source,
    pub factor: f64,
    pub stationary_below: f64,
}

impl Simulator for StandIn {
    fn source(&self) -> Source {
        self.source
    }
    fn run(&self, p: &ImpurityProblem, req: &SimRequest) -> roughgas::Result<SimPoint> {
        let h = roughgas::theory::impurity_hcs(p);
        let st = p.size_ratio() < self.stationary_below;
        let v = |x: f64| Value {
            mean: x * self.factor,
            stderr: 0.01 * x,
            stationary: st,
        };
        let c = CumulantValues {
            a20: v(-0.05),
            a02: v(0.1),
            a11: v(0.02),
            b: v(-0.01),
        };
        let series = if req.keep_series {
            (0..=40)
                .map(|k| {
                    let t = 0.5 * k as f64;
                    let sp = |tr: f64| SpeciesMoments {
                        n: 10,
                        t_tr: tr,
                        t_rot: tr,
                        ..Default::default()
                    };
                    Observation {
                        time: t,
                        host: sp(1.0),
                        impurity: sp(1.0 - 0.01 * t),
                        ln_scale: 0.0,
                    }
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(SimPoint {
            source: self.source,
            tau_tr: v(h.tau_tr().unwrap_or(f64::NAN)),
            tau_rot: v(h.tau_rot().unwrap_or(f64::NAN)),
            theta: v(roughgas::theory::host_hcs(p).theta().unwrap_or(f64::NAN)),
            host: Some(c),
            impurity: Some(c),
            cpu_seconds: 1e-3 * req.size.hosts as f64 * req.size.collisions_per_particle,
            series,
            collisions_per_particle: req.size.collisions_per_particle,
            relaxation_time: 0.0,
            stopped: None,
        })
    }
    fn settings_json(&self, _req: &SimRequest) -> serde_json::Value {
        serde_json::json!({"stand_in": self.factor})
    }
}
