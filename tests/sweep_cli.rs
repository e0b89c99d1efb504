//! `roughgas sweep`: the streamed CSV (header, provenance, rows) carries the theory's values,
//! obeys the exact limits, and does not depend on the thread count.

use std::collections::HashSet;

mod common;

use common::cli::{output, roughgas, shell};

fn sweep(args: &[&str], threads: Option<&str>) -> String {
    let mut c = roughgas();
    c.arg("sweep").args(args);
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t);
    }
    output(&mut c).ok()
}

/// (header columns, rows as fields) after the provenance comment.
fn parse(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("# provenance: {"));
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn every_header_has_unique_column_names_and_rows_match_it() {
    for (vary, from, to) in [
        ("alpha", "0.5", "1"),
        ("beta", "-0.9", "1"),
        ("kappa", "0.1", "0.6"),
        ("alpha22", "0.5", "1"),
        ("beta22", "-0.9", "1"),
        ("alpha12", "0.5", "1"),
        ("beta12", "-0.9", "1"),
        ("kappa1", "0.1", "0.6"),
        ("kappa2", "0.1", "0.6"),
        ("mass-ratio", "0.5", "4"),
        ("size-ratio", "0.5", "4"),
    ] {
        let csv = sweep(
            &["--vary", vary, "--from", from, "--to", to, "--points", "7"],
            None,
        );
        let (header, rows) = parse(&csv);
        let unique: HashSet<&String> = header.iter().collect();
        assert_eq!(unique.len(), header.len(), "{vary}: {header:?}");
        let name = vary.replace('-', "_");
        if name.ends_with("_ratio") {
            assert_eq!(header[0], format!("varied_{name}"));
        } else {
            assert_eq!(header[0], name);
        }
        // the column order after the varied value
        assert_eq!(
            header[1..],
            [
                "mass_ratio",
                "size_ratio",
                "theta",
                "zeta",
                "tau_tr",
                "tau_rot",
                "status"
            ]
        );
        assert_eq!(rows.len(), 7, "{vary}");
        for r in &rows {
            assert_eq!(r.len(), header.len(), "{vary}: {r:?}");
        }
        // the first column runs from `from` to `to` in order
        let first: f64 = rows[0][0].parse().unwrap();
        let last: f64 = rows[6][0].parse().unwrap();
        assert_eq!(first, from.parse::<f64>().unwrap());
        assert!((last - to.parse::<f64>().unwrap()).abs() < 1e-12);
    }
}

/// An impurity identical to the host has tau_tr = tau_rot = 1 (to rounding); with the
/// equal-density law the mass column is size^3; alpha = beta = 1 gives equipartition for any size.
#[test]
fn rows_obey_the_exact_limits() {
    let csv = sweep(
        &[
            "--vary",
            "size-ratio",
            "--from",
            "0.5",
            "--to",
            "1.5",
            "--points",
            "3",
            "--mass-law",
            "equal-density",
        ],
        None,
    );
    let (h, rows) = parse(&csv);
    for r in &rows {
        let s: f64 = r[0].parse().unwrap();
        let m: f64 = r[col(&h, "mass_ratio")].parse().unwrap();
        assert!((m - s * s * s).abs() < 1e-12 * m);
    }
    let mid = &rows[1];
    for name in ["tau_tr", "tau_rot"] {
        let v: f64 = mid[col(&h, name)].parse().unwrap();
        assert!(
            (v - 1.0).abs() < 1e-12,
            "{name} = {v} for the identical impurity"
        );
    }
    assert_eq!(mid[col(&h, "status")], "hcs");

    let csv = sweep(
        &[
            "--vary",
            "size-ratio",
            "--from",
            "0.3",
            "--to",
            "5",
            "--points",
            "9",
            "--alpha",
            "1",
            "--beta",
            "1",
            "--mass-ratio",
            "3",
        ],
        None,
    );
    let (h, rows) = parse(&csv);
    for r in &rows {
        // equipartition: T1tr = T2tr, T1rot = T2rot, and the host has theta = 1
        for name in ["tau_tr", "tau_rot", "theta"] {
            let v: f64 = r[col(&h, name)].parse().unwrap();
            assert!((v - 1.0).abs() < 1e-9, "{name} = {v} in {r:?}");
        }
    }
}

/// beta12 = -1 has no HCS for the impurity's spin: the row says `no_hcs`, keeps tau_tr, and
/// leaves tau_rot empty rather than printing a number.
#[test]
fn smooth_impurity_pair_is_reported_as_rotation_decoupled_with_empty_tau_rot() {
    let csv = sweep(
        &[
            "--vary", "beta12", "--from", "-1", "--to", "-0.5", "--points", "2",
        ],
        None,
    );
    let (h, rows) = parse(&csv);
    let r = &rows[0];
    assert_eq!(r[col(&h, "status")], "rotation_decoupled");
    assert!(r[col(&h, "tau_tr")].parse::<f64>().unwrap() > 0.0);
    assert_eq!(r[col(&h, "tau_rot")], "");
    assert_eq!(rows[1][col(&h, "status")], "hcs");
    // smooth spheres (beta = -1 for both pairs): the translational HCS of an impurity identical
    // to the host has tau_tr = 1 exactly up to rounding, every row `rotation_decoupled`
    let (h, rows) = parse(&sweep(
        &[
            "--beta", "-1", "--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "6",
        ],
        None,
    ));
    for r in &rows {
        assert_eq!(r[col(&h, "status")], "rotation_decoupled", "{r:?}");
        let tt: f64 = r[col(&h, "tau_tr")].parse().unwrap();
        assert!((tt - 1.0).abs() < 1e-12, "{r:?}");
        assert_eq!(r[col(&h, "theta")], "");
    }
    // a host with a decoupled spin and a rough impurity pair: no HCS
    let (h, rows) = parse(&sweep(
        &[
            "--beta22", "-1", "--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "2",
        ],
        None,
    ));
    assert!(rows.iter().all(|r| r[col(&h, "status")] == "no_hcs"));
}

/// Rows are identical whatever the number of threads (parallel in chunks, written in order).
#[test]
fn output_does_not_depend_on_the_thread_count() {
    let args = [
        "--vary",
        "mass-ratio",
        "--from",
        "0.01",
        "--to",
        "100",
        "--points",
        "5000",
        "--log",
    ];
    let one = sweep(&args, Some("1"));
    let two = sweep(&args, Some("2"));
    assert_eq!(one, two);
    assert_eq!(parse(&one).1.len(), 5000);
}

/// The provenance line's `reproduce` command, run by a shell, writes the same CSV byte for byte
/// (the range flags, the mass law and a scene read from standard input are all kept).
#[test]
fn reproduce_line_reproduces_the_whole_sweep() {
    for args in [
        &[
            "--vary",
            "beta",
            "--from",
            "-1",
            "--to",
            "1",
            "--points",
            "21",
            "--mass-law",
            "equal-density",
            "--size-ratio",
            "1.25",
        ][..],
        &[
            "--vary",
            "size-ratio",
            "--from",
            "0.5",
            "--to",
            "4",
            "--points",
            "9",
            "--log",
            "--alpha",
            "0.7",
        ][..],
    ] {
        let csv = sweep(args, None);
        let prov: serde_json::Value = common::cli::csv_provenance(&csv);
        let line = prov["reproduce"].as_str().unwrap();
        let again = shell(line, &std::env::current_dir().unwrap()).ok();
        assert_eq!(again, csv, "{line}");
    }
}

/// Grid points are the decimals a user expects: `--from 1 --to 2 --points 11` gives 1.6, not
/// 1.5999999999999999, and both endpoints are exact.
#[test]
fn linear_grid_values_are_exact_decimals() {
    let csv = sweep(
        &[
            "--vary",
            "size-ratio",
            "--from",
            "1",
            "--to",
            "2",
            "--points",
            "11",
        ],
        None,
    );
    let (_, rows) = parse(&csv);
    let got: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    let want = [
        "1.0", "1.1", "1.2", "1.3", "1.4", "1.5", "1.6", "1.7", "1.8", "1.9", "2.0",
    ];
    assert_eq!(got, want);
    let csv = sweep(
        &[
            "--vary", "beta", "--from", "-1", "--to", "1", "--points", "201",
        ],
        None,
    );
    let (_, rows) = parse(&csv);
    for (k, r) in rows.iter().enumerate() {
        let want = (k as f64 - 100.0) / 100.0; // k/100 - 1: the nearest float of the decimal
        assert_eq!(r[0].parse::<f64>().unwrap(), want, "point {k}");
    }
}

/// Once `ready()` (polled for up to 60 s), SIGINT twice (as a process-group signal arrives);
/// the sweep must exit 3, its `out` end in `# interrupted: K of N points written`: returns the
/// file's text and K.
fn interrupt_when(
    child: std::process::Child,
    out: &std::path::Path,
    ready: impl Fn() -> bool,
) -> (String, u64) {
    let t0 = std::time::Instant::now();
    while !ready() {
        assert!(t0.elapsed().as_secs() < 60, "sweep did not start");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    common::interrupt::sigint(&child, 2);
    let o = child.wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(out).unwrap();
    let last = text.lines().last().unwrap();
    let written: u64 = last
        .strip_prefix("# interrupted: ")
        .and_then(|r| r.split_once(' '))
        .map(|(k, _)| k.parse().unwrap())
        .unwrap_or_else(|| panic!("last line: {last}"));
    (text, written)
}

/// A sweep interrupted in the middle (SIGINT twice, as a process-group signal arrives) keeps
/// the rows written, says where it stopped, leaves no temporary file, and exits 3.
#[test]
fn interrupted_sweep_keeps_complete_rows_and_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.csv");
    let child = roughgas()
        .args([
            "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "2e8", "--force",
            "--out",
        ])
        .arg(&out)
        .env("RAYON_NUM_THREADS", "1")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // wait until rows are being computed (the temporary file grows)
    let bytes = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().metadata().unwrap().len())
            .sum::<u64>()
    };
    let (text, written) = interrupt_when(child, &out, || bytes() >= 100_000);
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into())
        .collect();
    assert_eq!(names, vec!["big.csv"], "temporary file left behind");
    assert!(written > 0 && written < 200_000_000);
    // every data row is complete: header + `written` rows + provenance + trailer
    assert_eq!(text.lines().count() as u64, written + 3);
    assert!(text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .all(|l| l.split(',').count() == 8));
}

/// A Sonine sweep whose every point solves its host (`--vary alpha`: 40-50 ms a point) stops
/// at its first chunks' end on Ctrl-C. Its chunks were the Maxwellian's 32768 points in tasks
/// of 1024 (sweep::chunking): 1000 points were one task on one thread and one chunk, so the
/// signal waited ~45 s for the whole sweep. Now 4-point tasks, the first chunk 16 points a
/// thread, grown to ~0.25 s of work (sweep::CHUNK_SECONDS): the rows end well before 1000.
#[test]
fn interrupted_sonine_sweep_stops_after_a_small_chunk() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sonine.csv");
    let child = roughgas()
        .args([
            "sweep", "--theory", "sonine", "--vary", "alpha", "--from", "0.5", "--to", "1",
            "--points", "1000", "--quiet", "--out",
        ])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // wait for the first data rows (the temporary file holds more than its two comment and
    // header lines)
    let lines = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap_or_default())
            .map(|t| t.lines().count())
            .sum::<usize>()
    };
    let (text, written) = interrupt_when(child, &out, || lines() >= 3);
    // a chunk is ~0.25 s of work, the first 16 points a thread (32-96 points written here, at
    // 40-50 ms a point on 2 threads); 1000 would mean the whole sweep ran before the signal
    // was looked at. The bound leaves a machine 10x faster room (its chunks grow to 0.25 s)
    assert!(
        written > 0 && written <= 500,
        "{written} of 1000 points written"
    );
    assert_eq!(text.lines().count() as u64, written + 3);
}

/// A sweep whose output would exceed 1 GB is refused (exit 2, naming --points and --force)
/// before anything is written; integral floats are accepted as counts, fractions are not.
#[test]
fn huge_sweeps_need_force_and_counts_accept_integral_floats() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    output(
        roughgas()
            .args([
                "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "1e9", "--out",
            ])
            .arg(&out),
    )
    .refused(&["--points", "--force", "GB"]);
    assert!(!out.exists());
    let (_, rows) = parse(&sweep(
        &[
            "--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "1e1",
        ],
        None,
    ));
    assert_eq!(rows.len(), 10);
}

/// `sweep --help` states the point count above which `--force` is needed, and it is the one
/// enforced (the help said "about 7 million points"; the limit is 6.25 million, README ~6).
#[test]
fn help_states_the_force_limit_that_is_enforced() {
    let help = common::cli::run(&["sweep", "--help"]).ok();
    let stated: f64 = help
        .split(" million points")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.trim_start_matches('(').parse().ok())
        .unwrap_or_else(|| panic!("no `N million points` in sweep --help: {help}"));
    let err = common::cli::run(&[
        "sweep", "--vary", "alpha", "--from", "0", "--to", "1", "--points", "1e9",
    ])
    .refused(&["--points", "--force"]);
    let limit: f64 = err
        .split("at most ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no limit in {err}"));
    assert!(
        (stated * 1e6 - limit).abs() <= 0.05 * limit,
        "help says {stated} million, enforced {limit}"
    );
}

/// Logarithmic grids land on the decimals they pass through: `--from 0.01 --to 100 --points 5
/// --log` gives 0.1, 1, 10 (it gave 0.10000000000000006, 1.0000000000000009,
/// 10.00000000000001); points between decades stay the exact geometric values (within 8 ulp).
#[test]
fn log_grid_values_land_on_decades() {
    let csv = sweep(
        &[
            "--vary",
            "mass-ratio",
            "--from",
            "0.001",
            "--to",
            "1000",
            "--points",
            "13",
            "--log",
        ],
        None,
    );
    let first: Vec<String> = csv
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect();
    assert_eq!(first.len(), 13);
    for (k, v) in first.iter().enumerate() {
        let exact = 10f64.powf(-3.0 + 0.5 * k as f64);
        let x: f64 = v.parse().unwrap();
        if k % 2 == 0 {
            let want = ["0.001", "0.01", "0.1", "1.0", "10.0", "100.0", "1000.0"][k / 2];
            assert_eq!(v, want, "row {k}");
        } else {
            assert!(
                ((x - exact) / exact).abs() < 8.0 * f64::EPSILON,
                "row {k}: {v}"
            );
        }
    }
}
