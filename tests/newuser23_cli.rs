//! Findings of the newuser23 pass (session 23): each test failed before its fix.

mod common;

use common::cli::run;

/// `md --hosts 99` said "allowed an integer in [100, 67108864]" and `dsmc --hosts 99` "[100,
/// 4294967295]", though a run above about 2.2e7 (MD) or 1.5e8 (DSMC) particles a replica is
/// refused for memory (8 GiB): `md --hosts 30000000` is in the stated range and refused. The
/// range now states the memory bound of these replicas and impurities, and a count in it runs
/// the memory check's way (accepted below, refused above).
#[test]
fn the_hosts_range_in_a_refusal_is_the_one_that_is_enforced() {
    for (cmd, extra, per_particle) in [
        ("md", vec!["--impurities", "40", "--replicas", "1"], 384.0),
        ("md", vec!["--impurities", "40", "--replicas", "4"], 384.0),
        (
            "dsmc",
            vec![
                "--impurities",
                "1000",
                "--replicas",
                "2",
                "--collisions-per-particle",
                "100",
            ],
            56.0,
        ),
    ] {
        let mut args = vec![cmd, "--quiet", "--hosts", "99"];
        args.extend(&extra);
        let err = run(&args).refused(&["--hosts"]);
        let upper: usize = err
            .split("[100, ")
            .nth(1)
            .and_then(|r| r.split(']').next())
            .and_then(|u| u.parse().ok())
            .unwrap_or_else(|| panic!("{args:?}: no range [100, N] in: {err}"));
        let replicas: f64 = extra[3].parse().unwrap();
        let impurities: f64 = extra[1].parse().unwrap();
        let samples = if cmd == "dsmc" { (100.0 + 1.0) * 160.0 } else { 0.0 };
        let fit = ((8.0 * 1073741824.0 / replicas - samples) / per_particle).floor() - impurities;
        assert_eq!(upper as f64, fit, "{args:?}: {err}");
        // one above the stated upper end is refused for memory, naming --hosts (the check
        // runs before anything is allocated, so this is instant)
        let above = (upper + 1).to_string();
        let mut args = vec![cmd, "--quiet", "--hosts", &above];
        args.extend(&extra);
        let err = run(&args).refused(&["--hosts", "8 GiB"]);
        assert!(err.contains(&format!("[100, {upper}]")) || err.contains("would need"), "{err}");
    }
}

/// A signal that came after `figure` wrote its files gave exit status 3 and not a word of why
/// (main: `Ok` -> `interrupt::exit_status()`), though the files were whole and nothing was
/// stopped. Now exit status 0 and a line on stderr saying so (README "Exit status"). The
/// window is too narrow for a real signal: `ROUGHGAS_TEST_SIGNAL_AFTER_WRITE` raises the
/// interrupt flag right after the write.
#[test]
fn a_signal_after_the_figure_is_written_stops_nothing_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for quiet in [false, true] {
        let mut args = vec!["figure", "branches", "--quick", "--out-dir", d];
        if quiet {
            args.push("--quiet");
        }
        let r = common::cli::output(
            common::cli::roughgas()
                .args(&args)
                .env("ROUGHGAS_TEST_SIGNAL_AFTER_WRITE", "1"),
        );
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
        assert!(
            r.stderr
                .contains("a signal came after every file was written: they are complete"),
            "{args:?}: {}",
            r.stderr
        );
        let csv = std::fs::read_to_string(dir.path().join("data/branches.csv")).unwrap();
        assert!(csv.starts_with("# provenance: "), "{csv}");
        assert!(dir.path().join("branches.svg").exists());
    }
    // without the late signal: no such line
    let r = run(&["figure", "branches", "--quick", "--out-dir", d]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("a signal came"), "{}", r.stderr);
    let readme = std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        readme.contains("a signal that comes after `figure` wrote every file stopped nothing: exit status 0"),
        "README's exit-status paragraph does not say it"
    );
}
