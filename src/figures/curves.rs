//! Long-format data shared by the line-and-symbol figures (fig2a/b, transient, cumulants): one
//! row per (x, method, quantity) with the value, its standard error and stationarity, plus the
//! builders that turn those rows into chart series in the common visual code.

use super::chart::{Mark, Point, Series, Shape};
use super::sim::{Source, Value};
use super::table::{flag, num, opt, Csv};
use plotters::style::RGBColor;

/// One value of one quantity at one abscissa from one method.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Abscissa.
    pub x: f64,
    /// Method.
    pub source: Source,
    /// Quantity name (e.g. `tau_tr`).
    pub quantity: &'static str,
    /// Value (NaN when the method has none here, e.g. no HCS in the theory).
    pub value: f64,
    /// One standard error (simulations).
    pub stderr: Option<f64>,
    /// Whether the simulation was stationary (simulations).
    pub stationary: Option<bool>,
}

/// The data of a line-and-symbol figure.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curves {
    /// Name of the abscissa column (e.g. `size_ratio`).
    pub x_name: &'static str,
    /// All rows.
    pub rows: Vec<Row>,
    /// Notes for the legend and CSV (e.g. "MD skipped in --quick").
    pub notes: Vec<String>,
}

impl Curves {
    /// Empty data with abscissa `x_name`.
    pub fn new(x_name: &'static str) -> Self {
        Curves {
            x_name,
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Add a theory value (NaN or None for "no solution here").
    pub fn theory(&mut self, x: f64, quantity: &'static str, value: Option<f64>) {
        self.rows.push(Row {
            x,
            source: Source::Theory,
            quantity,
            value: value.unwrap_or(f64::NAN),
            stderr: None,
            stationary: None,
        });
    }

    /// Add a Sonine-theory value (None for "no converged solution here").
    pub fn sonine(&mut self, x: f64, quantity: &'static str, value: Option<f64>) {
        self.rows.push(Row {
            x,
            source: Source::Sonine,
            quantity,
            value: value.unwrap_or(f64::NAN),
            stderr: None,
            stationary: None,
        });
    }

    /// Add a Galerkin-theory value with its certificate (galerkin.md eq. 6.1): `converged`
    /// goes into the `stationary` column of the CSV (false: not converged, never drawn as a
    /// number); None for "no solution here".
    pub fn galerkin(
        &mut self,
        x: f64,
        quantity: &'static str,
        value: Option<f64>,
        converged: bool,
    ) {
        self.rows.push(Row {
            x,
            source: Source::Galerkin,
            quantity,
            value: value.unwrap_or(f64::NAN),
            stderr: None,
            stationary: Some(converged),
        });
    }

    /// Add a simulation value.
    pub fn sim(&mut self, x: f64, source: Source, quantity: &'static str, v: Value) {
        self.rows.push(Row {
            x,
            source,
            quantity,
            value: v.mean,
            stderr: Some(v.stderr),
            stationary: Some(v.stationary),
        });
    }

    /// Rows of one method and quantity, in insertion order.
    pub fn select(&self, source: Source, quantity: &str) -> Vec<&Row> {
        self.rows
            .iter()
            .filter(|r| r.source == source && r.quantity == quantity)
            .collect()
    }

    /// As CSV (`x_name,source,quantity,value,stderr,stationary`).
    pub fn to_csv(&self, provenance: serde_json::Value) -> Csv {
        let mut c = Csv::new(
            provenance,
            &[
                self.x_name,
                "source",
                "quantity",
                "value",
                "stderr",
                "stationary",
            ],
        );
        c.notes = self.notes.clone();
        for r in &self.rows {
            c.push(vec![
                num(r.x),
                r.source.name().into(),
                r.quantity.into(),
                num(r.value),
                opt(r.stderr),
                flag(r.stationary),
            ]);
        }
        c
    }

    /// Read back from CSV written by [`Curves::to_csv`] (quantity names must be in `known`).
    pub fn from_csv(
        csv: &Csv,
        x_name: &'static str,
        known: &[&'static str],
    ) -> crate::Result<Self> {
        let bad = |what: &str, k: usize| {
            crate::Error::InvalidInput(format!("figure CSV row {}: bad {what}", k + 1))
        };
        let mut out = Curves::new(x_name);
        out.notes = csv.notes.clone();
        for k in 0..csv.rows.len() {
            let source = match csv.text(k, "source") {
                Some("theory") => Source::Theory,
                Some("sonine") => Source::Sonine,
                Some("galerkin") => Source::Galerkin,
                Some("DSMC") => Source::Dsmc,
                Some("MD") => Source::Md,
                _ => return Err(bad("source", k)),
            };
            let qn = csv.text(k, "quantity").ok_or_else(|| bad("quantity", k))?;
            let quantity = *known
                .iter()
                .find(|q| **q == qn)
                .ok_or_else(|| bad("quantity", k))?;
            let stationary = match csv.text(k, "stationary") {
                Some("true") => Some(true),
                Some("false") => Some(false),
                _ => None,
            };
            out.rows.push(Row {
                x: csv.get(k, x_name).ok_or_else(|| bad(x_name, k))?,
                source,
                quantity,
                value: csv.get(k, "value").unwrap_or(f64::NAN),
                stderr: csv.get(k, "stderr"),
                stationary,
            });
        }
        Ok(out)
    }
}

/// Symbol shape of a method.
pub fn shape_of(source: Source) -> Shape {
    match source {
        Source::Md => Shape::Square,
        _ => Shape::Circle,
    }
}

/// The theory line of `quantity` (gaps where the theory has no value).
pub fn theory_series(
    data: &Curves,
    quantity: &str,
    label: &str,
    color: RGBColor,
    dashed: bool,
) -> Series {
    let pts = data
        .select(Source::Theory, quantity)
        .iter()
        .map(|r| Point::new(r.x, r.value))
        .collect();
    Series::points(format!("{label} theory"), Mark::Line { dashed }, color, pts)
}

/// The Sonine theory line of `quantity` (dashed; gaps where it has no converged, trusted
/// value), or None when the data hold no Sonine value of it.
pub fn sonine_series(
    data: &Curves,
    quantity: &str,
    label: &str,
    color: RGBColor,
) -> Option<Series> {
    let rows = data.select(Source::Sonine, quantity);
    if !rows.iter().any(|r| r.value.is_finite()) {
        return None; // nothing to draw: see [`sonine_has_no_answer`]
    }
    let pts = rows.iter().map(|r| Point::new(r.x, r.value)).collect();
    Some(Series::points(
        format!("{label} Sonine theory"),
        Mark::Line { dashed: true },
        color,
        pts,
    ))
}

/// The Galerkin theory line of `quantity`: its certified points only (a point whose
/// certificate fails, galerkin.md eq. 6.1, is a gap, counted by [`galerkin_not_converged`]),
/// or None when the data hold no certified Galerkin value of it.
pub fn galerkin_series(
    data: &Curves,
    quantity: &str,
    label: &str,
    color: RGBColor,
) -> Option<Series> {
    let rows = data.select(Source::Galerkin, quantity);
    let certified = |r: &&Row| r.stationary == Some(true) && r.value.is_finite();
    if !rows.iter().any(certified) {
        return None;
    }
    let pts = rows
        .iter()
        .map(|r| Point::new(r.x, if certified(r) { r.value } else { f64::NAN }))
        .collect();
    Some(Series::points(
        format!("{label} Galerkin theory"),
        Mark::Line { dashed: false },
        color,
        pts,
    ))
}

/// The abscissae of `quantity`'s Galerkin rows that are not certified (not converged or no
/// solution): left out of the line, named in a note.
pub fn galerkin_not_converged(data: &Curves, quantity: &str) -> Vec<f64> {
    data.select(Source::Galerkin, quantity)
        .iter()
        .filter(|r| !(r.stationary == Some(true) && r.value.is_finite()))
        .map(|r| r.x)
        .collect()
}

/// The data hold Sonine rows of `quantity` but not one value: the Sonine theory was asked for
/// and has no converged, trusted answer anywhere in the panel (the figure says so in a note).
pub fn sonine_has_no_answer(data: &Curves, quantity: &str) -> bool {
    let rows = data.select(Source::Sonine, quantity);
    !rows.is_empty() && rows.iter().all(|r| !r.value.is_finite())
}

/// Simulation symbols of `quantity` from `source`: stationary points filled (DSMC) or open (MD);
/// non-stationary ones as crosses (DSMC) or plus signs (MD), same colour, in a separate, labelled series. Empty series are omitted.
pub fn sim_series(
    data: &Curves,
    source: Source,
    quantity: &str,
    label: &str,
    color: RGBColor,
) -> Vec<Series> {
    let rows = data.select(source, quantity);
    let pt = |r: &&Row| match r.stderr {
        Some(e) => Point::with_err(r.x, r.value, e),
        None => Point::new(r.x, r.value),
    };
    let good: Vec<Point> = rows
        .iter()
        .filter(|r| r.stationary != Some(false))
        .map(pt)
        .collect();
    let bad: Vec<Point> = rows
        .iter()
        .filter(|r| r.stationary == Some(false))
        .map(pt)
        .collect();
    let mark = match source {
        Source::Md => Mark::Open(shape_of(source)),
        _ => Mark::Filled(shape_of(source)),
    };
    let mut out = Vec::new();
    if !good.is_empty() {
        out.push(Series::points(
            format!("{label} {}", source.name()),
            mark,
            color,
            good,
        ));
    }
    if !bad.is_empty() {
        let cross = if source == Source::Md {
            Mark::Plus
        } else {
            Mark::Cross
        };
        out.push(Series::points(
            format!("{label} {} (not stationary)", source.name()),
            cross,
            color,
            bad,
        ));
    }
    out
}
