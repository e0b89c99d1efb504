//! `md --until-stationary` checks eq. 4.6 at the cap too (md.md §10, eq. 4.6b), as DSMC's last
//! chunk does (dsmc.md §5.1): a run whose whole series meets eq. 4.6 at its last sample is
//! stationary, not `"cap"`. Before session 22 the check after the last K_j below the cap was
//! skipped (newuser21's finding), in the single loop and in the lockstep replicas alike.
//!
//! The scenes are small tracer boxes (300 hosts, 30 tracers, 0.7-1.4 CPU-s each) whose run,
//! uncapped, first passes at 2089.5 collisions per particle (R = 1) and whose replicas pass
//! by 1000 (R = 2, 10 % target): caps between their last check below and that pass are where
//! only the check at the cap can pass.

mod common;

use common::cli::run;

fn md(extra: &[&str]) -> serde_json::Value {
    let base = [
        "md",
        "--hosts",
        "300",
        "--impurities",
        "30",
        "--json",
        "--quiet",
    ];
    // the target only where there is one (a fixed-length run refuses --target-stderr)
    let target: &[&str] = match extra.contains(&"--until-stationary") {
        true => &["--target-stderr", "0.1"],
        false => &[],
    };
    run(&[&base[..], target, extra].concat()).json()
}

/// One trajectory capped at 1950 collisions per particle: uncapped it stops at 2089.5, its
/// check before at 1899.5, so at 1950 only the check at the cap can pass, and it does. The
/// verdict is on the whole run: the numbers equal the fixed-length run of 1950.
#[test]
fn a_single_run_that_meets_the_verdict_at_its_cap_is_stationary() {
    let uncapped = md(&["--collisions-per-particle", "4000", "--until-stationary"]);
    assert_eq!(uncapped["stopped"], "stationary");
    let stop = uncapped["collisions_per_particle"].as_f64().unwrap();
    assert_eq!(
        stop, 2089.5,
        "the scene's uncapped stop moved: pick a new cap below it"
    );
    let capped = md(&["--collisions-per-particle", "1950", "--until-stationary"]);
    assert_eq!(capped["stopped"], "stationary", "{}", capped["stopped"]);
    assert_eq!(capped["stationary"], true);
    assert_eq!(capped["collisions_per_particle"], 1950.0);
    let fixed = md(&["--collisions-per-particle", "1950"]);
    assert_eq!(fixed["stopped"], "cap");
    for k in ["theta", "tau_tr", "tau_rot"] {
        assert_eq!(capped[k]["mean"], fixed[k]["mean"], "{k}");
        assert_eq!(capped[k]["stderr"], fixed[k]["stderr"], "{k}");
        assert_eq!(capped[k]["stationary"], true, "{k}");
    }
}

/// Two lockstep replicas capped at 1000 collisions per particle: their pooled verdict passes
/// at the cap (every ratio stationary, tau_rot's error 3.3 % within 10 %), so the run is
/// stationary there; at a 2 % target the same run is capped (tests/newuser21_cli.rs).
#[test]
fn lockstep_replicas_meeting_the_verdict_at_the_cap_are_stationary() {
    let args = [
        "--collisions-per-particle",
        "1000",
        "--replicas",
        "2",
        "--until-stationary",
    ];
    let v = md(&args);
    assert_eq!(v["stopped"], "stationary", "{}", v["stopped"]);
    assert_eq!(v["stationary"], true);
    assert_eq!(v["collisions_per_particle"], 1000.0);
    let rel = v["tau_rot"]["stderr"].as_f64().unwrap() / v["tau_rot"]["mean"].as_f64().unwrap();
    assert!(rel > 0.02 && rel <= 0.1, "tau_rot relative error {rel}");
}
