//! `--theory sonine` on the command line (derivations/sonine.md §10).

mod common;

use common::cli::{most_significant_digits, output, roughgas, run};

#[test]
fn hcs_sonine_json_adds_cumulants_status_and_level() {
    let out = run(&[
        "hcs",
        "--theory",
        "sonine",
        "--json",
        "--size-ratio",
        "0.5",
        "--mass-ratio",
        "0.125",
    ]);
    let d = out.json();
    assert_eq!(d["theory"], "sonine");
    assert_eq!(d["sonine_level"], "quadratic");
    assert_eq!(d["impurity"]["status"], "hcs");
    for s in ["host", "impurity"] {
        for k in ["a20", "a02", "a11", "b"] {
            assert!(
                d["cumulants"][s][k].as_f64().unwrap().is_finite(),
                "{s} {k}"
            );
        }
    }
    // the Maxwellian answer is under `maxwellian`, unchanged
    let m: serde_json::Value = run(&[
        "hcs",
        "--json",
        "--size-ratio",
        "0.5",
        "--mass-ratio",
        "0.125",
    ])
    .json();
    assert_eq!(
        d["maxwellian"]["impurity"]["tau_rot"],
        m["impurity"]["tau_rot"]
    );
    assert!(m.get("cumulants").is_none());
    // and the Sonine value differs from the Maxwellian one (0.309 vs 0.336)
    let ts = d["impurity"]["tau_rot"].as_f64().unwrap();
    let tm = m["impurity"]["tau_rot"].as_f64().unwrap();
    assert!((ts / tm - 1.0).abs() > 0.05, "{ts} {tm}");
}

#[test]
fn hcs_sonine_non_convergence_is_a_status_not_a_number() {
    let out = run(&[
        "hcs",
        "--theory",
        "sonine",
        "--json",
        "--size-ratio",
        "1.5",
        "--mass-ratio",
        "3.375",
    ]);
    let d = out.json();
    let st = d["impurity"]["status"].as_str().unwrap();
    if st != "hcs" {
        assert!(d["cumulants"]["impurity"].is_null());
        assert!(d["impurity"].get("tau_rot").is_none());
    }
}

#[test]
fn bad_theory_is_exit_2_naming_the_flag() {
    let out = run(&["hcs", "--theory", "exact"]);
    out.refused(&["--theory"]);
}

#[test]
fn sweep_sonine_appends_columns_and_reuses_the_host() {
    let out = run(&[
        "sweep",
        "--theory",
        "sonine",
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "1",
        "--points",
        "3",
        "--mass-law",
        "equal-density",
    ]);
    let text = out.ok();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..8],
        [
            "varied_size_ratio",
            "mass_ratio",
            "size_ratio",
            "theta",
            "zeta",
            "tau_tr",
            "tau_rot",
            "status"
        ]
    );
    assert_eq!(header.len(), 18);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    for r in &rows {
        assert_eq!(r.len(), 18);
        assert_eq!(r[7], "hcs");
        assert_eq!(r[3], rows[0][3], "the host is the same at every point");
    }
    // the identical impurity (size 1) has the host's cumulants
    let last = &rows[2];
    for k in 0..4 {
        let (h, i): (f64, f64) = (last[8 + k].parse().unwrap(), last[12 + k].parse().unwrap());
        assert!((h - i).abs() < 1e-10, "{h} {i}");
    }
}

#[test]
fn sweep_sonine_is_the_same_on_one_and_two_threads() {
    let args = [
        "sweep", "--theory", "sonine", "--vary", "alpha12", "--from", "0.6", "--to", "1",
        "--points", "6",
    ];
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        outs.push(output(roughgas().args(args).env("RAYON_NUM_THREADS", threads)).ok());
    }
    assert_eq!(outs[0], outs[1]);
}

#[test]
fn sweep_over_alpha22_with_the_cached_pair_table_is_the_per_point_answer() {
    let out = run(&[
        "sweep",
        "--theory",
        "sonine",
        "--vary",
        "alpha22",
        "--from",
        "0.85",
        "--to",
        "0.95",
        "--points",
        "3",
        "--size-ratio",
        "0.5",
        "--mass-ratio",
        "0.125",
    ]);
    let text = out.ok();
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    for r in &rows {
        let d: serde_json::Value = run(&[
            "hcs",
            "--theory",
            "sonine",
            "--json",
            "--alpha22",
            &r[0],
            "--size-ratio",
            "0.5",
            "--mass-ratio",
            "0.125",
        ])
        .json();
        let want = d["impurity"]["tau_rot"].as_f64().unwrap();
        let got: f64 = r[6].parse().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "alpha22 {}: {got} vs {want}",
            r[0]
        );
    }
}

/// A size-ratio sweep at a fixed mass ratio derives the pair's table once (sonine.md eq. 3.12:
/// it does not depend on the diameters) and still gives every point's `hcs --theory sonine`
/// answer bit for bit.
#[test]
fn sweep_over_size_at_fixed_mass_with_the_cached_pair_table_is_the_per_point_answer() {
    let out = run(&[
        "sweep",
        "--theory",
        "sonine",
        "--vary",
        "size-ratio",
        "--from",
        "0.6",
        "--to",
        "1.4",
        "--points",
        "3",
        "--mass-ratio",
        "0.5",
    ]);
    let text = out.ok();
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    let mut seen = Vec::new();
    for r in &rows {
        let d: serde_json::Value = run(&[
            "hcs",
            "--theory",
            "sonine",
            "--json",
            "--size-ratio",
            &r[0],
            "--mass-ratio",
            "0.5",
        ])
        .json();
        assert_eq!(d["impurity"]["status"], "hcs", "{}", r[0]);
        for (col, key) in [(5, "tau_tr"), (6, "tau_rot")] {
            let want = d["impurity"][key].as_f64().unwrap();
            let got: f64 = r[col].parse().unwrap();
            // the sweep solves the impurity by the reduced route (sonine.md §9, eqs. 9.6-9.8),
            // `hcs` by the general one: the same root to 1e-10 (tests/sonine_fast.rs)
            assert!(
                (got - want).abs() <= 1e-10 * want.abs(),
                "size {} {key}: {got} vs {want}",
                r[0]
            );
        }
        seen.push(r[6].parse::<f64>().unwrap());
    }
    // the size matters (it is not one table value repeated)
    assert!((seen[0] / seen[2] - 1.0).abs() > 0.02, "{seen:?}");
}

/// README "Human output": numbers with 6 significant digits, never fixed notation. The Sonine
/// lines printed `tau_tr = 994003820942694144.000000` for a very heavy impurity and
/// `tau_tr = 0.000000` for a very light one.
#[test]
fn hcs_sonine_human_lines_print_significant_digits() {
    for (mass, size) in [("1e6", "0.3"), ("1e-8", "1")] {
        let out = run(&[
            "hcs",
            "--theory",
            "sonine",
            "--mass-ratio",
            mass,
            "--size-ratio",
            size,
        ])
        .ok();
        let line = out
            .lines()
            .find(|l| l.starts_with("impurity: tau_tr"))
            .unwrap_or_else(|| panic!("no Sonine impurity line in {out}"));
        assert!(!line.contains("0.000000"), "fixed notation: {line}");
        assert!(
            most_significant_digits(line) <= 6,
            "more than 6 significant digits: {line}"
        );
        // the numbers parse back and are the JSON's to 6 significant digits
        let d = run(&[
            "hcs",
            "--theory",
            "sonine",
            "--json",
            "--mass-ratio",
            mass,
            "--size-ratio",
            size,
        ])
        .json();
        let printed: f64 = line
            .split("tau_tr = ")
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("tau_tr not a number in {line}"));
        let exact = d["impurity"]["tau_tr"].as_f64().unwrap();
        assert!(
            ((printed - exact) / exact).abs() < 1e-5,
            "{printed} vs {exact}"
        );
    }
}
