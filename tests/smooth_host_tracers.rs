//! A smooth host (beta22 = -1) with rough tracers (beta12 > -1) has no HCS: its spins keep
//! their energy while its translation cools, so theta and the tracers heated by those spins
//! grow without bound and a simulation's work with them (`ImpurityProblem::
//! check_tracers_have_a_host_hcs`). DSMC and MD refuse such a run before it starts (exit 2,
//! naming beta22); the scenes next to it that do have a bounded run still run.

mod common;

use common::cli::run;

/// The refused scene, in DSMC and MD, from flags and from a scene's keys: exit 2, nothing on
/// stdout, `beta22` and the reason named (before this check `dsmc --beta22 -1` at its
/// defaults ran for over ten minutes).
#[test]
fn a_smooth_host_with_rough_tracers_is_refused() {
    for cmd in ["dsmc", "md"] {
        let err = run(&[
            cmd,
            "--beta22",
            "-1",
            "--hosts",
            "200",
            "--impurities",
            "20",
            "--collisions-per-particle",
            "5",
            "--json",
        ])
        .refused(&["beta22", "beta12 = -0.5", "without bound"]);
        assert!(err.contains("--beta12 -1"), "{cmd}: {err}");
    }
    let dir = std::env::temp_dir().join(format!("roughgas_smooth_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("s.toml");
    std::fs::write(&scene, "[physics]\nbeta22 = -1\nbeta12 = 0.5\n").unwrap();
    run(&[
        "dsmc",
        "--scene",
        scene.to_str().unwrap(),
        "--hosts",
        "200",
        "--impurities",
        "20",
        "--collisions-per-particle",
        "5",
    ])
    .refused(&["beta22", "beta12 = 0.5"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The neighbours that run: hosts alone, smooth tracers in a smooth host (beta = -1: the
/// spins decouple, the tracers' tau_tr has an HCS), and in MD a back-reacting mixture.
#[test]
fn smooth_hosts_alone_smooth_tracers_and_mixtures_still_run() {
    let cases: &[&[&str]] = &[
        &["dsmc", "--beta22", "-1", "--impurities", "0"],
        &["dsmc", "--beta", "-1", "--impurities", "20"],
        &["md", "--beta22", "-1", "--impurities", "0"],
        &["md", "--beta", "-1", "--impurities", "20"],
        &[
            "md",
            "--beta22",
            "-1",
            "--impurities",
            "20",
            "--impurity-mode",
            "mixture",
        ],
    ];
    for args in cases {
        let mut a = args.to_vec();
        a.extend([
            "--hosts",
            "200",
            "--collisions-per-particle",
            "5",
            "--json",
            "--quiet",
        ]);
        let doc = run(&a).json();
        assert!(
            doc["collisions"].as_f64().unwrap_or(0.0) > 0.0,
            "{args:?}: {doc}"
        );
    }
}
