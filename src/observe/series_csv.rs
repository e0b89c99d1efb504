//! One CSV layout for the time series of both simulators (derivations/observables.md §3):
//! the observation columns named as in conventions.md (`T2tr`, `tau_rot`, `a20_host`,
//! `b_impurity`, ...), then the simulator's own columns (rates, diagnostics). Empty cells for
//! values a row does not have (e.g. rates at t = 0, and every impurity column of a run without
//! impurities: a `0` there would read as a ratio of zero).

use super::moments::Observation;
use std::io::Write;

/// The observation columns, in order.
pub const OBSERVATION_COLUMNS: [&str; 18] = [
    "time",
    "theta",
    "tau_tr",
    "tau_rot",
    "T2tr",
    "T2rot",
    "T1tr",
    "T1rot",
    "a20_host",
    "a02_host",
    "a11_host",
    "b_host",
    "a20_impurity",
    "a02_impurity",
    "a11_impurity",
    "b_impurity",
    "ln_scale",
    "n_impurity",
];

/// The observation columns that describe the impurities (empty when `n_impurity` is 0).
const IMPURITY_COLUMNS: [&str; 8] = [
    "tau_tr",
    "tau_rot",
    "T1tr",
    "T1rot",
    "a20_impurity",
    "a02_impurity",
    "a11_impurity",
    "b_impurity",
];

/// A value as a cell: the shortest round-trip form, empty when not finite (a ratio without
/// impurities, `tau_rot` where it is undefined): never `NaN` in a file.
fn cell(x: f64) -> String {
    if x.is_finite() {
        x.to_string()
    } else {
        String::new()
    }
}

/// Write the header and one row per observation; `extra_columns` follow the observation
/// columns and `extra(k)` gives row `k`'s values (`None`: empty cell).
pub fn write_series<W: Write>(
    w: &mut W,
    obs: &[Observation],
    extra_columns: &[&str],
    extra: impl Fn(usize) -> Vec<Option<f64>>,
) -> std::io::Result<()> {
    let mut header: Vec<&str> = OBSERVATION_COLUMNS.to_vec();
    header.extend_from_slice(extra_columns);
    writeln!(w, "{}", header.join(","))?;
    for (k, o) in obs.iter().enumerate() {
        let (h, i) = (&o.host, &o.impurity);
        let c = [
            o.time,
            o.theta(),
            o.tau_tr(),
            o.tau_rot(),
            h.t_tr,
            h.t_rot,
            i.t_tr,
            i.t_rot,
            h.cumulants.a20,
            h.cumulants.a02,
            h.cumulants.a11,
            h.cumulants.b,
            i.cumulants.a20,
            i.cumulants.a02,
            i.cumulants.a11,
            i.cumulants.b,
            o.ln_scale,
            i.n as f64,
        ];
        let none = i.n == 0;
        let mut row: Vec<String> = c
            .iter()
            .zip(OBSERVATION_COLUMNS)
            .map(|(&x, name)| {
                if none && IMPURITY_COLUMNS.contains(&name) {
                    String::new()
                } else {
                    cell(x)
                }
            })
            .collect();
        let ex = extra(k);
        row.extend(
            (0..extra_columns.len())
                .map(|j| ex.get(j).copied().flatten().map_or(String::new(), cell)),
        );
        writeln!(w, "{}", row.join(","))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_rows_line_up() {
        let mut o = Observation::default();
        o.host.t_tr = 1.0;
        o.host.t_rot = 0.5;
        o.impurity.n = 5;
        o.impurity.t_tr = 2.0;
        o.impurity.t_rot = 1.0;
        o.host.cumulants.b = -0.25;
        let mut out = Vec::new();
        write_series(&mut out, &[o, o], &["zeta"], |k| {
            vec![(k > 0).then_some(3.0)]
        })
        .unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let head: Vec<&str> = lines[0].split(',').collect();
        let row0: Vec<&str> = lines[1].split(',').collect();
        let row1: Vec<&str> = lines[2].split(',').collect();
        assert_eq!(head.len(), 19);
        assert_eq!(row0.len(), 19);
        let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
        assert_eq!(row0[col("theta")], "0.5");
        assert_eq!(row0[col("tau_tr")], "2");
        assert_eq!(row0[col("b_host")], "-0.25");
        assert_eq!(row0[col("zeta")], "");
        assert_eq!(row1[col("zeta")], "3");
        // no impurities: their ratios are empty cells, never NaN
        let mut out = Vec::new();
        write_series(&mut out, &[Observation::default()], &[], |_| vec![]).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
        // ... and never 0, even where the moments of an empty species are 0 (issue 21.4):
        // with host moments and no impurities every impurity column is empty, n_impurity 0
        let mut o = Observation::default();
        o.host.t_tr = 1.0;
        o.host.t_rot = 0.5;
        let mut out = Vec::new();
        write_series(&mut out, &[o], &[], |_| vec![]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let row: Vec<&str> = lines[1].split(',').collect();
        for name in IMPURITY_COLUMNS {
            assert_eq!(row[col(name)], "", "{name}: {text}");
        }
        assert_eq!(row[col("theta")], "0.5");
        assert_eq!(row[col("n_impurity")], "0");
    }
}
