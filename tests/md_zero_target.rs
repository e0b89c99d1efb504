//! The until-stationary target of a phi -> 0 point is asked of the point (md.md eq. 9.7c), not
//! only of each of its two runs: with both runs at their own target eq. 9.7's error could be up
//! to sqrt(w_a^2 + w_b^2) = 1.37 targets (packings 0.02 and 0.005), and fig2 drew such points
//! as stationary at "1 %" with bars of 1.2-1.3 % (plots/data before session 22: fig2b's MD
//! point at sigma1/sigma2 0.7, three of fig2a-2d's). Now the run of the larger share runs again,
//! the same seed and so the same trajectory further on, to the target eq. 9.7c gives it.
//!
//! The scene: 600 hosts, 200 tracers at sigma1/sigma2 1.25 (equal density), a 2 % target. Each
//! run alone stops at its 2 %, the extrapolation of the two at 2.15 % in tau_rot; the 0.005
//! run again at 1.41 % brings it to 2.00 %. About 10 CPU-s a side.

mod common;

use common::cli::run;
use roughgas::figures::runners::MdRunner;
use roughgas::figures::sim::{RunSize, SimRequest, Simulator};
use roughgas::md::extrapolate::to_zero_packing;
use roughgas::observe::Estimate;

const TARGET: f64 = 0.02;

fn md(extra: &[&str]) -> serde_json::Value {
    let base = [
        "md",
        "--hosts",
        "600",
        "--impurities",
        "200",
        "--size-ratio",
        "1.25",
        "--mass-ratio",
        "1.953125",
        "--collisions-per-particle",
        "20000",
        "--until-stationary",
        "--target-stderr",
        "0.02",
        "--json",
        "--quiet",
    ];
    run(&[&base[..], extra].concat()).json()
}

fn estimate(v: &serde_json::Value) -> Estimate {
    Estimate {
        mean: v["mean"].as_f64().unwrap(),
        stderr: v["stderr"].as_f64().unwrap(),
        stationary: v["stationary"].as_bool().unwrap(),
        reason: None,
        ..Estimate::missing("")
    }
}

fn rel(v: &serde_json::Value) -> f64 {
    v["stderr"].as_f64().unwrap() / v["mean"].as_f64().unwrap().abs()
}

/// The scene needs eq. 9.7c: each run alone at its own 2 % (the pair's first runs: the same
/// seed and settings) leaves the extrapolation above 2 % (2.15 % in tau_rot). Long (the two
/// single runs); the default tests below fail without eq. 9.7c on this same scene.
#[test]
#[ignore]
fn the_scene_runs_alone_leave_the_extrapolation_above_the_target() {
    let high = md(&[]);
    let low = md(&["--packing", "0.005"]);
    for r in [&high, &low] {
        assert_eq!(r["stopped"], "stationary");
        assert!(rel(&r["tau_rot"]) <= TARGET);
    }
    let z0 = to_zero_packing(
        &estimate(&high["tau_rot"]),
        0.02,
        &estimate(&low["tau_rot"]),
        0.005,
    );
    assert!(
        z0.stderr > TARGET * z0.mean.abs(),
        "the scene no longer needs a tighter run: {} of {}",
        z0.stderr,
        z0.mean
    );
    let pair = md(&["--zero-density", "0.005"]);
    let runs = pair["runs"].as_array().unwrap();
    assert_eq!(
        runs[0]["tau_rot"], high["tau_rot"],
        "the high run is the single run"
    );
    assert!(runs[1]["collisions_per_particle"].as_f64() > low["collisions_per_particle"].as_f64());
}

/// `md --zero-density 0.005 --until-stationary`: the pair re-runs the low packing to a tighter
/// target (recorded in its own provenance) and its point is within 2 % in every ratio,
/// stationary. The figures' runner (fig2's MD points), run beside it, applies the same rule:
/// its point of the same scene is the CLI's (the same runs and re-run), within the target.
#[test]
fn the_zero_density_point_meets_the_target_in_the_cli_and_the_figures() {
    let req = SimRequest {
        size: RunSize {
            hosts: 600,
            impurities: 200,
            collisions_per_particle: 20000.0,
            replicas: 1,
            seed: 1,
        },
        keep_series: false,
        initial: None,
        until_stationary: Some(TARGET),
        md_packings: Some((0.02, 0.005)),
    };
    let problem = roughgas::figures::fig2::scene(0.9, 1.25).unwrap();
    let (pair, p) = std::thread::scope(|s| {
        let fig = s.spawn(|| MdRunner::default().run(&problem, &req).unwrap());
        (md(&["--zero-density", "0.005"]), fig.join().unwrap())
    });
    let z = &pair["zero_density"];
    assert_eq!(z["stationary"], true, "{z}");
    for k in ["theta", "tau_tr", "tau_rot"] {
        assert!(rel(&z[k]) <= TARGET, "{k}: {}", z[k]);
    }
    let runs = pair["runs"].as_array().unwrap();
    assert_eq!(runs[0]["provenance"]["settings"]["target_stderr"], TARGET);
    let t_low = runs[1]["provenance"]["settings"]["target_stderr"]
        .as_f64()
        .unwrap();
    assert!(t_low < TARGET, "{t_low}");
    assert!(rel(&runs[1]["tau_rot"]) <= t_low);

    assert!(p.tau_rot.stationary && p.tau_tr.stationary);
    assert!(p.tau_rot.stderr <= TARGET * p.tau_rot.mean);
    assert!(p.tau_tr.stderr <= TARGET * p.tau_tr.mean);
    assert_eq!(p.tau_rot.mean, z["tau_rot"]["mean"].as_f64().unwrap());
    assert_eq!(p.tau_rot.stderr, z["tau_rot"]["stderr"].as_f64().unwrap());
    assert_eq!(p.tau_tr.mean, z["tau_tr"]["mean"].as_f64().unwrap());
}
