//! Issue 22 item 2, the MD part: replicas run in parallel and pooled like DSMC's (md.md §6.1),
//! identical to sequential single runs with the replicas' seeds, whatever the thread count.
//! (`--zero-density`'s two packings side by side: tests/md_zero_density.rs checks each equals
//! the plain run at its packing.)

use roughgas::dsmc::replica_seed;
use roughgas::md::{self, ImpurityMode, MdSettings, RunOptions};
use roughgas::observe::{analyze_replicas, Observation};
use roughgas::ImpurityProblem;
use std::process::Command;

fn problem() -> ImpurityProblem {
    ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 2.0, 1.25).unwrap()
}

fn settings(replicas: usize) -> MdSettings {
    MdSettings {
        hosts: 300,
        impurities: 30,
        packing: 0.02,
        collisions_per_particle: 20.0,
        seed: 11,
        replicas,
        impurity_mode: ImpurityMode::Tracer,
        ..MdSettings::default()
    }
}

fn quiet(series: bool) -> RunOptions {
    RunOptions {
        quiet: true,
        keep_series: series,
        ..Default::default()
    }
}

/// Three replicas: each is the single run with seed `replica_seed(11, r)` (the DSMC rule), the
/// pooled estimates are the observer's pooled analysis of those three runs' series (verdict,
/// Student-t error of the replica means: `analyze_replicas`), the counts are their sums and
/// the run length the shortest's; the same numbers on one thread as on the default pool.
#[test]
fn replicas_pool_the_single_runs_with_their_seeds() {
    let p = problem();
    let pooled = md::simulate(&p, &settings(3), &quiet(false)).unwrap();
    assert_eq!(pooled.replicas, 3);
    let singles: Vec<md::MdReport> = (0..3)
        .map(|r| {
            let s = MdSettings {
                seed: replica_seed(11, r),
                ..settings(1)
            };
            md::simulate(&p, &s, &quiet(true)).unwrap()
        })
        .collect();
    // the seeds differ, so the trajectories do
    assert_ne!(singles[0].theta.mean, singles[1].theta.mean);
    let of = |f: &dyn Fn(&Observation) -> f64| {
        let xs: Vec<Vec<f64>> = singles
            .iter()
            .map(|r| r.series.iter().map(|x| f(&x.observation)).collect())
            .collect();
        let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
        analyze_replicas(&refs, 0.5)
    };
    assert_eq!(pooled.theta, of(&|o| o.theta()));
    // the ratios as one run's coupled series (observables.md eq. 2.5b)
    let series = |f: &dyn Fn(&Observation) -> f64| -> Vec<Vec<f64>> {
        singles
            .iter()
            .map(|r| r.series.iter().map(|x| f(&x.observation)).collect())
            .collect()
    };
    let (_, imp) = roughgas::observe::analyze_coupled(
        &[series(&|o| o.theta())],
        &[series(&|o| o.tau_tr()), series(&|o| o.tau_rot())],
        0.5,
        false,
    );
    assert_eq!(pooled.tau_tr, imp[0]);
    assert_eq!(pooled.tau_rot, imp[1]);
    assert_eq!(pooled.cumulants.host.a20, of(&|o| o.host.cumulants.a20));
    assert_eq!(pooled.theta.replicas, 3);
    let sum = |f: fn(&md::MdReport) -> u64| singles.iter().map(f).sum::<u64>();
    assert_eq!(pooled.collisions, sum(|r| r.collisions));
    assert_eq!(pooled.events, sum(|r| r.events));
    assert_eq!(
        pooled.collisions_by_pair.n12,
        sum(|r| r.collisions_by_pair.n12)
    );
    assert_eq!(pooled.collisions_per_particle, 20.0);
    // independent of the thread count
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| md::simulate(&p, &settings(3), &quiet(false)).unwrap());
    assert_eq!(one.theta, pooled.theta);
    assert_eq!(one.tau_rot, pooled.tau_rot);
    assert_eq!(one.collisions, pooled.collisions);
}

/// One replica is the plain run with the run's own seed (results of existing scenes keep
/// their numbers).
#[test]
fn one_replica_is_the_plain_run() {
    let p = problem();
    let a = md::simulate(&p, &settings(1), &quiet(false)).unwrap();
    let plain = MdSettings {
        replicas: 1,
        ..settings(1)
    };
    let b = md::simulate(&p, &plain, &quiet(false)).unwrap();
    assert_eq!(a.theta, b.theta);
    assert_eq!(a.replicas, 1);
}

fn md_cmd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .arg("md")
        .args(args)
        .output()
        .unwrap()
}

/// `--replicas` from the command line and `md.replicas` from a scene give the same run; what a
/// replicated run cannot do is refused with exit 2 naming the flag.
#[test]
fn replicas_flag_scene_key_and_refusals() {
    let common = [
        "--hosts",
        "200",
        "--impurities",
        "4",
        "--collisions-per-particle",
        "4",
        "--json",
    ];
    let mut a = common.to_vec();
    a.extend(["--replicas", "2"]);
    let out = md_cmd(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["replicas"], 2);
    assert_eq!(v["theta"]["replicas"], 2);
    let scene = v["provenance"]["scene"].as_str().unwrap();
    assert!(scene.contains("replicas = 2"), "{scene}");
    // the scene key reruns it
    let dir = std::env::temp_dir().join(format!("issue22_md_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("scene.toml");
    std::fs::write(&f, scene).unwrap();
    let out = md_cmd(&["--scene", f.to_str().unwrap(), "--json"]);
    let w: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(w["theta"], v["theta"]);
    std::fs::remove_dir_all(&dir).ok();
    for (extra, needle) in [
        (vec!["--replicas", "0"], "replicas"),
        (
            vec!["--replicas", "2", "--series", "/tmp/x_issue22.csv"],
            "--series",
        ),
    ] {
        let mut a = common.to_vec();
        a.extend(extra.iter());
        let out = md_cmd(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}
