//! Issue 21.4: `--series` with `--impurities 0` leaves every impurity column empty (DSMC and
//! MD share the writer, src/observe/series_csv.rs); a `0` there reads as a ratio of zero.

use std::process::Command;

/// The impurity columns of the shared layout.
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

/// Run `roughgas <cmd> ... --series FILE`, return the data rows as (header, rows).
fn series_of(cmd: &str, args: &[&str]) -> (Vec<String>, Vec<Vec<String>>) {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("s.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .arg(cmd)
        .args(args)
        .args(["--quiet", "--json", "--series", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{cmd}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let split = |l: &str| l.split(',').map(String::from).collect::<Vec<_>>();
    let head = split(lines.next().unwrap());
    (head, lines.map(split).collect())
}

fn check(head: &[String], rows: &[Vec<String>]) {
    assert!(rows.len() >= 3, "{} rows", rows.len());
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    for r in rows {
        assert_eq!(r.len(), head.len());
        for n in IMPURITY_COLUMNS {
            assert_eq!(r[col(n)], "", "{n} not empty: {r:?}");
        }
        assert_eq!(r[col("n_impurity")], "0");
        // the host columns are there
        let theta: f64 = r[col("theta")].parse().unwrap();
        assert!(theta > 0.0);
    }
}

#[test]
fn dsmc_series_without_impurities_has_empty_impurity_cells() {
    let (h, rows) = series_of(
        "dsmc",
        &[
            "--hosts",
            "200",
            "--impurities",
            "0",
            "--collisions-per-particle",
            "5",
            "--replicas",
            "1",
        ],
    );
    check(&h, &rows);
    // the DSMC's own impurity rate column too
    let col = h.iter().position(|x| x == "nu_impurity").unwrap();
    assert!(rows.iter().all(|r| r[col].is_empty()));
}

#[test]
fn md_series_without_impurities_has_empty_impurity_cells() {
    let (h, rows) = series_of(
        "md",
        &[
            "--hosts",
            "400",
            "--impurities",
            "0",
            "--collisions-per-particle",
            "2",
        ],
    );
    check(&h, &rows);
}
