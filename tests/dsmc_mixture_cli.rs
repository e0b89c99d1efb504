//! `roughgas dsmc --concentration X` runs through the one driver (issue 21.5): it honours
//! `--until-stationary`, `--series`, `--initial`, `--selection`, checkpoints and timings, and
//! refuses (exit 2, naming the flag) what it does not support; `--size-ratios` likewise.

use std::process::{Command, Output};

fn roughgas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roughgas"))
        .args(args)
        .output()
        .unwrap()
}

const MIX: [&str; 11] = [
    "dsmc",
    "--concentration",
    "0.3",
    "--particles",
    "2000",
    "--replicas",
    "2",
    "--seed",
    "4",
    "--quiet",
    "--json",
];

fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn mix(extra: &[&str]) -> Output {
    let mut a = MIX.to_vec();
    a.extend_from_slice(extra);
    roughgas(&a)
}

/// The numbers of a report (everything but timings, wall time and provenance).
fn numbers(v: &serde_json::Value) -> serde_json::Value {
    let mut v = v.clone();
    for k in ["timings", "wall_seconds", "provenance"] {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

#[test]
fn mixture_has_the_tracer_keys_timings_and_its_own() {
    let v = json_of(&mix(&["--collisions-per-particle", "20"]));
    for k in [
        "theta",
        "tau_tr",
        "tau_rot",
        "zeta",
        "cumulants",
        "stopped",
        "wall_seconds",
        "timings",
        "concentration",
        "n1",
        "n2",
        "theta1",
        "collisions_11",
        "theory",
        "provenance",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["n1"], 600);
    assert_eq!(v["n2"], 1400);
    assert_eq!(v["stopped"], "length");
    assert!(v["wall_seconds"].as_f64().unwrap() > 0.0);
    assert!(v["timings"]["host_collisions"].as_f64().unwrap() > 0.0);
    assert!(v["collisions_11"].as_u64().unwrap() > 0);
    assert_eq!(v["provenance"]["problem"]["concentration"], 0.3);
    assert!(v["theory"]["theta1"].is_f64());
}

#[test]
fn mixture_until_stationary_stops_with_a_verdict() {
    let v = json_of(&mix(&[
        "--until-stationary",
        "--target-stderr",
        "0.05",
        "--collisions-per-particle",
        "2000",
    ]));
    assert_eq!(v["stopped"], "stationary");
    let c = v["collisions_per_particle"].as_f64().unwrap();
    assert!(c < 2000.0, "ran to the cap: {c}");
    // and with a cap too short for the target, `cap`
    let v = json_of(&mix(&[
        "--until-stationary",
        "--target-stderr",
        "0.0001",
        "--collisions-per-particle",
        "30",
    ]));
    assert_eq!(v["stopped"], "cap");
    assert_eq!(v["stationary"], false);
}

/// `--series` writes the file, and `--initial` sets the first row exactly (the initial state
/// is normalised exactly, dsmc.md eq. 3.1): theta 0.5, tau_tr 2, tau_rot 3 at t = 0.
#[test]
fn mixture_series_and_initial_state() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("mix.csv");
    json_of(&mix(&[
        "--collisions-per-particle",
        "10",
        "--initial",
        "0.5,2,3",
        "--series",
        csv.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 11, "samples at 0, 1, ..., 10");
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let first = &rows[0];
    for (n, want) in [("theta", 0.5), ("tau_tr", 2.0), ("tau_rot", 3.0)] {
        assert!(
            (first[col(n)] - want).abs() < 1e-12,
            "{n}: {}",
            first[col(n)]
        );
    }
    // and the ratios relax toward the HCS, away from the initial state
    assert!(rows[10][col("tau_tr")] < 1.9);
    // `--initial theory` starts at the mixture theory's ratios (at the run's own x1)
    let v = json_of(&mix(&[
        "--collisions-per-particle",
        "2",
        "--initial",
        "theory",
        "--series",
        csv.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&csv).unwrap();
    let row: Vec<f64> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap_or(f64::NAN))
        .collect();
    for n in ["theta", "tau_tr", "tau_rot"] {
        let want = v["theory"][n].as_f64().unwrap();
        assert!(
            (row[col(n)] / want - 1.0).abs() < 1e-12,
            "{n}: {} vs {want}",
            row[col(n)]
        );
    }
}

/// A checkpointed mixture run resumed to a longer length gives the numbers of the
/// uninterrupted run, bit for bit.
#[test]
fn mixture_checkpoint_resume_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("mix.ckpt");
    let whole = json_of(&mix(&["--collisions-per-particle", "40"]));
    json_of(&mix(&[
        "--collisions-per-particle",
        "15",
        "--checkpoint",
        ck.to_str().unwrap(),
    ]));
    let resumed = json_of(&mix(&[
        "--collisions-per-particle",
        "40",
        "--resume",
        ck.to_str().unwrap(),
    ]));
    assert_eq!(numbers(&resumed), numbers(&whole));
    // another concentration is refused
    let out = roughgas(&[
        "dsmc",
        "--concentration",
        "0.4",
        "--particles",
        "2000",
        "--replicas",
        "2",
        "--seed",
        "4",
        "--quiet",
        "--collisions-per-particle",
        "40",
        "--resume",
        ck.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}

/// The reproduce line of a mixture run reruns the same computation (the same numbers).
#[test]
fn mixture_reproduce_line_reruns_the_same_numbers() {
    let v = json_of(&mix(&[
        "--collisions-per-particle",
        "12",
        "--alpha11",
        "0.7",
    ]));
    let line = v["provenance"]["reproduce"].as_str().unwrap();
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_roughgas"))
        .parent()
        .unwrap()
        .to_owned();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new("sh")
        .args(["-c", &format!("{line} --quiet")])
        .env("PATH", path)
        .output()
        .unwrap();
    assert_eq!(numbers(&json_of(&out)), numbers(&v));
    assert_eq!(v["provenance"]["problem"]["alpha11"], 0.7);
}

/// What stays unsupported is refused with exit 2, naming the flag.
#[test]
fn unsupported_flags_exit_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("x.csv");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--concentration", "0.3", "--selection", "classes"],
            "--selection",
        ),
        (vec!["--concentration", "0.3", "--hosts", "500"], "--hosts"),
        (
            vec!["--concentration", "0.3", "--impurities", "500"],
            "--impurities",
        ),
        (
            vec!["--concentration", "0.3", "--size-ratios", "0.5,1"],
            "--size-ratios",
        ),
        (
            vec!["--concentration", "0.3", "--mass-law", "equal-density"],
            "--mass-law",
        ),
        (
            vec!["--size-ratios", "0.5,1", "--series", csv.to_str().unwrap()],
            "--series",
        ),
        (
            vec!["--size-ratios", "0.5,1", "--size-ratio", "2"],
            "--size-ratios",
        ),
        (vec!["--size-ratios", "0.5,-1"], "--size-ratios"),
        (
            vec!["--mass-law", "equal-density", "--mass-ratio", "2"],
            "--mass-law",
        ),
        (
            vec!["--concentration", "0.95", "--particles", "1000"],
            "--particles",
        ),
    ];
    for (args, flag) in cases {
        let mut a = vec!["dsmc", "--quiet", "--collisions-per-particle", "5"];
        a.extend(args.iter());
        let out = roughgas(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?} must name {flag}: {err}");
        assert!(out.stdout.is_empty());
    }
    assert!(!csv.exists());
}

/// Several tracer species: one JSON entry per species with the keys of the single run; one
/// species given as a list is the single run, byte for byte (numbers and provenance aside
/// from the reproduce arguments).
#[test]
fn size_ratios_give_one_entry_per_species_and_one_is_the_single_run() {
    let base = [
        "dsmc",
        "--hosts",
        "300",
        "--impurities",
        "200",
        "--collisions-per-particle",
        "20",
        "--replicas",
        "2",
        "--quiet",
        "--json",
    ];
    let run = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        json_of(&roughgas(&a))
    };
    let many = run(&["--size-ratios", "0.5,1.5", "--mass-law", "equal-density"]);
    let single = run(&["--size-ratio", "1.5", "--mass-ratio", "3.375"]);
    let t = many["tracers"].as_array().unwrap();
    assert_eq!(t.len(), 2);
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    for e in t {
        assert_eq!(keys(e), keys(&single));
    }
    assert_eq!(
        t[1]["provenance"]["problem"],
        single["provenance"]["problem"]
    );
    let one = run(&["--size-ratios", "1.5", "--mass-law", "equal-density"]);
    assert_eq!(numbers(&one), numbers(&single));
}
