//! An interrupted `figure` writes no figure drawn from its stopped runs: an existing SVG or
//! CSV is left as it was (README "Exit status": status 3), and `figure all` keeps the figures
//! finished before the signal and says which were not written. Before this, a Ctrl-C during
//! `figure all` replaced every file in plots/ with figures of runs stopped after about one
//! collision per particle (found by the lead, session 21).

mod common;

use roughgas::figures::{FigureName, FigureTheory};
use std::path::Path;

const OLD_SVG: &str = "<svg>the figure from an earlier, finished run</svg>";
const OLD_CSV: &str = "size_ratio,source,quantity,value,stderr,stationary\n";

/// A folder holding an earlier run's fig2a.svg and data/fig2a.csv.
fn folder_with_old_fig2a(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("roughgas-figint-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::write(dir.join("fig2a.svg"), OLD_SVG).unwrap();
    std::fs::write(dir.join("data/fig2a.csv"), OLD_CSV).unwrap();
    dir
}

/// [`common::interrupt::interrupted_figure`] drawing both theories.
fn interrupted_figure(
    name: FigureName,
    simulate: bool,
    dir: &Path,
) -> roughgas::Result<Vec<roughgas::figures::Written>> {
    common::interrupt::interrupted_figure(name, simulate, dir, FigureTheory::Both)
}

fn assert_old_fig2a_untouched(dir: &Path) {
    assert_eq!(
        std::fs::read_to_string(dir.join("fig2a.svg")).unwrap(),
        OLD_SVG
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("data/fig2a.csv")).unwrap(),
        OLD_CSV
    );
}

#[test]
fn an_interrupted_figure_leaves_the_earlier_files_as_they_were() {
    let dir = folder_with_old_fig2a("one");
    let r = interrupted_figure(FigureName::Fig2a, true, &dir);
    match r {
        Err(roughgas::Error::Interrupted(why)) => {
            assert!(why.contains("fig2a not written"), "{why}")
        }
        other => panic!("expected an interruption, got {other:?}"),
    }
    assert_old_fig2a_untouched(&dir);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_interrupted_figure_all_writes_nothing_it_did_not_finish_and_no_timings() {
    let dir = folder_with_old_fig2a("all");
    let r = interrupted_figure(FigureName::Branches, false, &dir);
    assert!(matches!(r, Err(roughgas::Error::Interrupted(_))), "{r:?}");
    assert!(!dir.join("branches.svg").exists());
    assert!(!dir.join("data/branches.csv").exists());
    // `all` with the simulators: the fig2 pool stops at once, fig2a is refused, and the
    // message lists what was and was not written
    let r = interrupted_figure(FigureName::All, true, &dir);
    match r {
        Err(roughgas::Error::Interrupted(why)) => {
            assert!(why.contains("written before the signal: none"), "{why}");
            assert!(why.contains("not written: fig2a, fig2b"), "{why}");
        }
        other => panic!("expected an interruption, got {other:?}"),
    }
    assert_old_fig2a_untouched(&dir);
    assert!(!dir.join("data/timings.csv").exists());
    assert!(!dir.join("fig2b.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The CLI: SIGINT (twice, as `timeout -s INT` delivers it) during `figure all --quick` (8 s
/// idle, session 22; the signal comes during its first stage, the fig2 runs) gives exit status 3, says
/// which figures were not written, and leaves the earlier files.
#[test]
fn cli_figure_interrupted_exits_3_and_keeps_the_earlier_figure() {
    let dir = folder_with_old_fig2a("cli");
    let d = dir.to_str().unwrap();
    let o = common::interrupt::interrupted_output(
        &["figure", "all", "--quick", "--out-dir", d],
        700,
        2,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("interrupted: fig2a not written"), "{err}");
    assert!(err.contains("not written: fig2a, fig2b, branches"), "{err}");
    assert_old_fig2a_untouched(&dir);
    assert!(!dir.join("data/timings.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
