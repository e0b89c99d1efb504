//! `--dimension` and `physics.dimension` (issue 20 item 1; derivations/production-rates.md §2.10):
//! the range, kappa's range and default following the dimension, errors naming both.

mod common;

use common::cli::{run, run_with_stdin, Run};

fn run_maybe_stdin(args: &[&str], stdin: Option<&str>) -> Run {
    match stdin {
        Some(s) => run_with_stdin(args, s),
        None => run(args),
    }
}

/// stderr of a refusal (exit 2, nothing on stdout).
fn failure(args: &[&str], stdin: Option<&str>) -> String {
    run_maybe_stdin(args, stdin).refused(&[])
}

fn success(args: &[&str], stdin: Option<&str>) -> String {
    run_maybe_stdin(args, stdin).ok()
}

#[test]
fn dimension_outside_two_and_three_is_refused_naming_it() {
    for d in ["1", "4", "0"] {
        let e = failure(&["scene", "--print", "--dimension", d], None);
        assert!(
            e.contains("`--dimension`") && e.contains("2 (disks) or 3"),
            "{e}"
        );
    }
    let e = failure(
        &["scene", "--print", "--scene", "-"],
        Some("[physics]\ndimension = 5\n"),
    );
    assert!(e.contains("physics.dimension"), "{e}");
}

#[test]
fn a_sphere_kappa_above_two_thirds_names_kappa_and_the_dimension() {
    let e = failure(&["scene", "--print", "--kappa", "0.8"], None);
    assert!(e.contains("`--kappa`") && e.contains("dimension 3"), "{e}");
    let e = failure(
        &["scene", "--print", "--dimension", "3", "--kappa1", "0.8"],
        None,
    );
    assert!(e.contains("`--kappa1`") && e.contains("(0, 2/3]"), "{e}");
    let e = failure(
        &["scene", "--print", "--dimension", "2", "--kappa", "1.5"],
        None,
    );
    assert!(
        e.contains("`--kappa`") && e.contains("(0, 1] for disks"),
        "{e}"
    );
    // a scene file's disk kappa under a sphere flag
    let e = failure(
        &["scene", "--print", "--scene", "-", "--dimension", "3"],
        Some("[physics]\ndimension = 2\nkappa = 0.9\n"),
    );
    assert!(e.contains("kappa") && e.contains("dimension 3"), "{e}");
}

#[test]
fn disks_default_to_kappa_one_half_and_accept_up_to_one() {
    let s = success(&["scene", "--print", "--dimension", "2"], None);
    assert!(s.contains("kappa1 = 0.5\nkappa2 = 0.5\n"), "{s}");
    assert!(s.contains("dimension = 2\n"), "{s}");
    let s = success(
        &["scene", "--print", "--dimension", "2", "--kappa", "1"],
        None,
    );
    assert!(s.contains("kappa1 = 1.0\nkappa2 = 1.0\n"), "{s}");
    // a sphere scene prints no dimension key (3 is the default) and keeps kappa 2/5
    let s = success(&["scene", "--print"], None);
    assert!(
        !s.contains("\ndimension") && s.contains("kappa1 = 0.4\n"),
        "{s}"
    );
    // a disk scene reprints identically through a scene file
    let disk = success(&["scene", "--print", "--dimension", "2"], None);
    assert_eq!(
        success(&["scene", "--print", "--scene", "-"], Some(&disk)),
        disk
    );
}

/// `--kappa1`/`--kappa2` help states the range each dimension accepts (it said `(0, 2/3]`
/// only, while `--kappa1 0.8 --dimension 2` is accepted).
#[test]
fn kappa_help_states_the_disks_range() {
    let help = common::cli::run(&["hcs", "--help"]).ok();
    for flag in ["--kappa1 <KAPPA1>", "--kappa2 <KAPPA2>"] {
        let text = help
            .split(flag)
            .nth(1)
            .and_then(|s| s.split("\n      --").next())
            .unwrap_or_else(|| panic!("{flag} not in hcs --help"));
        assert!(text.contains("disks: (0, 1]"), "{flag}: {text}");
    }
    common::cli::run(&["hcs", "--kappa1", "0.8", "--dimension", "2"]).ok();
    common::cli::run(&["hcs", "--kappa1", "0.8"]).refused(&["--kappa1"]);
}

/// `md --help` (and the command list) says what it simulates: spheres, or disks with
/// `--dimension 2` (it said "rough inelastic spheres" only).
#[test]
fn md_help_names_disks_too() {
    let help = common::cli::run(&["md", "--help"]).ok();
    assert!(help.lines().next().unwrap().contains("disks"), "{help}");
    let top = common::cli::run(&["--help"]).ok();
    let md = top
        .lines()
        .find(|l| l.trim_start().starts_with("md "))
        .unwrap();
    assert!(md.contains("disks"), "{md}");
}

/// Disks: the orientation cumulant b vanishes identically (V . omega = 0), so the DSMC table
/// says so instead of "0 +- 0  (NOT STATIONARY)".
#[test]
fn dsmc_table_says_b_is_identically_zero_for_disks() {
    let out = common::cli::run(&[
        "dsmc",
        "--dimension",
        "2",
        "--hosts",
        "200",
        "--impurities",
        "20",
        "--collisions-per-particle",
        "5",
        "--replicas",
        "1",
    ])
    .ok();
    for name in ["host b", "impurity b"] {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("no {name} line: {out}"));
        assert!(line.contains("identically zero for disks"), "{line}");
        assert!(!line.contains("NOT STATIONARY"), "{line}");
    }
    let out3 = common::cli::run(&[
        "dsmc",
        "--hosts",
        "200",
        "--impurities",
        "20",
        "--collisions-per-particle",
        "5",
        "--replicas",
        "1",
    ])
    .ok();
    assert!(!out3.contains("identically zero"), "{out3}");
}
