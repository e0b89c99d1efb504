//! Defects found by the newuser19 pass (a demanding user of the newest features), one test
//! each: every test failed on the binary before its fix.

mod common;

use common::cli::run;

/// `dsmc --replicas` and `md --replicas` mean the same (independent replicas pooled by
/// observe::analyze_replicas) but allowed [1, 100000] and [1, 1024]: one cap, named by both.
#[test]
fn dsmc_and_md_replicas_share_one_cap() {
    for cmd in ["dsmc", "md"] {
        // small runs, so that the binary before the fix (which ran dsmc's) finished quickly
        let err = run(&[
            cmd, "--replicas", "1025", "--hosts", "100", "--impurities", "10",
            "--collisions-per-particle", "2", "--sample-interval", "1", "--quiet",
        ])
        .refused(&["--replicas"]);
        assert!(err.contains("[1, 1024]"), "{cmd}: {err}");
    }
    // the scene key too
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, "[dsmc]\nreplicas = 1025\nhosts = 100\nimpurities = 10\ncollisions_per_particle = 2\nsample_interval = 1\n").unwrap();
    let err = run(&["dsmc", "--scene", scene.to_str().unwrap(), "--quiet"]).refused(&["replicas"]);
    assert!(err.contains("[1, 1024]"), "{err}");
}
