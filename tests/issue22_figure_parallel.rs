//! Issue 22 item 2: figure points run side by side on the rayon pool with the same numbers as
//! one after the other. A quick figure with DSMC points (cumulants: three sizes, each with two
//! replicas) is computed with 1 and with 2 threads; the CSVs must be identical apart from the
//! provenance line (which records no thread count but a reproduce line and the version only)
//! and the measured CPU seconds, if any.

use std::process::Command;

fn csv_with_threads(figure: &str, threads: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(["figure", figure, "--quick", "--quiet", "--out-dir"])
        .arg(dir.path())
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join(format!("data/{figure}.csv"))).unwrap();
    // data rows only: no provenance, no timing rows
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter(|l| !l.contains("cpu_seconds"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn figure_points_in_parallel_give_the_sequential_numbers() {
    for figure in ["cumulants", "mimicry"] {
        let one = csv_with_threads(figure, "1");
        let two = csv_with_threads(figure, "2");
        assert!(one.lines().count() > 10, "{figure}: {one}");
        assert_eq!(one, two, "{figure}: 1 thread and 2 threads differ");
    }
}
