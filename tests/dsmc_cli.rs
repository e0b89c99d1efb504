//! The `roughgas dsmc` command line: JSON output, series file, bad flags.

mod common;

use common::cli::{output, roughgas};

const SMALL: [&str; 10] = [
    "--hosts",
    "400",
    "--impurities",
    "200",
    "--collisions-per-particle",
    "30",
    "--replicas",
    "2",
    "--seed",
    "5",
];

#[test]
fn json_stdout_is_only_json_with_the_issue_keys() {
    let v = output(
        roughgas()
            .arg("dsmc")
            .args(SMALL)
            .args(["--json", "--quiet", "--alpha", "0.8"]),
    )
    .json();
    for k in ["tau_tr", "tau_rot", "theta", "zeta"] {
        assert!(
            v[k]["mean"].is_f64() && v[k]["stderr"].is_f64(),
            "{k}: {}",
            v[k]
        );
    }
    assert!(v["stationary"].is_boolean());
    assert!(v["collisions"].as_u64().unwrap() > 0);
    assert!(v["wall_seconds"].as_f64().unwrap() > 0.0);
    assert!(
        v["cumulants"]["host"]["a20"]["mean"].is_f64()
            && v["cumulants"]["impurity"]["a11"]["mean"].is_f64()
    );
    assert!(v["timings"]["host_collisions"].is_f64());
    assert_eq!(v["interrupted"], false);
    let prov = &v["provenance"];
    assert_eq!(prov["command"], "dsmc");
    assert_eq!(prov["seed"], 5);
    assert_eq!(prov["settings"]["hosts"], 400);
    assert_eq!(prov["problem"]["pair22"]["alpha"], 0.8);
    // same command, same numbers
    let w = output(
        roughgas()
            .arg("dsmc")
            .args(SMALL)
            .args(["--json", "--quiet", "--alpha", "0.8"]),
    )
    .json();
    assert_eq!(v["tau_tr"], w["tau_tr"]);
    assert_eq!(v["collisions"], w["collisions"]);
}

#[test]
fn series_file_has_provenance_header_and_one_row_per_sample() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.csv");
    let stdout = output(
        roughgas()
            .arg("dsmc")
            .args(SMALL)
            .args([
                "--quiet",
                "--initial",
                "2,0.5,1.5",
                "--sample-interval",
                "1",
                "--series",
            ])
            .arg(&path),
    )
    .ok();
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("# provenance: {") && lines[0].contains("\"command\":\"dsmc\""));
    assert!(lines[1].starts_with("time,theta,tau_tr,tau_rot"));
    assert_eq!(lines.len(), 2 + 31);
    let first: Vec<f64> = lines[2]
        .split(',')
        .take(4)
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(first[0], 0.0);
    assert!(
        (first[1] - 2.0).abs() < 1e-12
            && (first[2] - 0.5).abs() < 1e-12
            && (first[3] - 1.5).abs() < 1e-12
    );
    // human-readable report on stdout compares with theory
    assert!(
        stdout.contains("theta") && stdout.contains("Maxwellian theory"),
        "{stdout}"
    );
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    for (args, flag) in [
        (vec!["--hosts", "1"], "hosts"),
        (
            vec!["--collisions-per-particle", "-3"],
            "collisions-per-particle",
        ),
        (
            vec!["--collisions-per-particle", "inf"],
            "collisions-per-particle",
        ),
        (vec!["--replicas", "0"], "replicas"),
        (vec!["--alpha12", "1.5"], "alpha12"),
        (vec!["--impurities", "-1"], "impurities"),
        (vec!["--initial", "1,0,1"], "initial"),
        (vec!["--sample-interval", "0"], "sample-interval"),
        // issue 11 item 6 / issue 14: degenerate, runaway and oversized inputs
        (vec!["--hosts", "2"], "hosts"),
        (vec!["--hosts", "99"], "hosts"),
        (
            vec![
                "--hosts",
                "4294967295",
                "--impurities",
                "0",
                "--replicas",
                "1",
            ],
            "hosts",
        ),
        (vec!["--initial", "1e30,1,1"], "initial.theta"),
        (vec!["--initial", "1,1e15,1"], "initial.tau_tr"),
        (vec!["--initial", "1,1,1e15"], "initial.tau_rot"),
        (vec!["--initial", "1e12,1,1"], "initial.theta"),
        (
            vec![
                "--sample-interval",
                "1e-6",
                "--collisions-per-particle",
                "1",
                "--hosts",
                "100",
            ],
            "sample-interval",
        ),
        (vec!["--target-stderr", "0"], "target-stderr"),
        (vec!["--target-stderr", "1.5"], "target-stderr"),
    ] {
        output(roughgas().arg("dsmc").args(&args).arg("--quiet")).refused(&[flag]);
    }
}

/// The human summary prints significant digits: a huge theory ratio (tau_rot ~ 1e3 and more
/// above sigma1/sigma2 = 2) is not a 25-digit fixed number, nothing prints as `0.000000`,
/// missing values are `n/a`, never NaN.
#[test]
fn human_summary_prints_significant_digits_and_no_nan() {
    let text = common::cli::run(&[
        "dsmc",
        "--hosts",
        "300",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "10",
        "--replicas",
        "1",
        "--quiet",
        "--size-ratio",
        "3",
        "--mass-ratio",
        "27",
        "--beta12",
        "-0.999",
    ])
    .ok();
    assert!(text.contains("stationary: ") && text.contains("Maxwellian theory"));
    for bad in ["NaN", "0.000000", "000000."] {
        assert!(!text.contains(bad), "`{bad}` in:\n{text}");
    }
    let tau = text.lines().find(|l| l.starts_with("tau_tr")).unwrap();
    assert!(tau.contains("n/a"), "{tau}");
    // every number on the theory rows has at most 6 significant digits
    for line in text
        .lines()
        .filter(|l| l.starts_with("tau_") || l.starts_with("theta"))
    {
        for w in line.split_whitespace() {
            let digits = w
                .split('e')
                .next()
                .unwrap()
                .chars()
                .filter(|c| c.is_ascii_digit())
                .count();
            if w.parse::<f64>().is_ok() {
                assert!(digits <= 7, "{w} in {line}");
            }
        }
    }
}

/// A sampling interval longer than the run: the run went on to the first sample (`--sample-interval
/// 50 --collisions-per-particle 5` ran 50 collisions per particle and reported `"stopped":
/// "length"`; with `--sample-interval 1e6` it ran for hours). Refused, naming the flag, and
/// the scene key from a scene file.
#[test]
fn sample_interval_longer_than_the_run_is_refused() {
    let small = ["--hosts", "200", "--impurities", "10", "--quiet", "--json"];
    output(
        roughgas()
            .args([
                "dsmc",
                "--sample-interval",
                "50",
                "--collisions-per-particle",
                "5",
            ])
            .args(small),
    )
    .refused(&["--sample-interval", "collisions-per-particle"]);
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(
        &scene,
        "[dsmc]\nsample_interval = 50.0\ncollisions_per_particle = 5.0\n",
    )
    .unwrap();
    output(
        roughgas()
            .arg("dsmc")
            .arg("--scene")
            .arg(&scene)
            .args(small),
    )
    .refused(&["dsmc.sample_interval"]);
    // equal to the run length is one sample at the end: allowed
    let d: serde_json::Value = serde_json::from_str(
        &output(
            roughgas()
                .args([
                    "dsmc",
                    "--sample-interval",
                    "5",
                    "--collisions-per-particle",
                    "5",
                ])
                .args(small),
        )
        .ok(),
    )
    .unwrap();
    let c = d["collisions_per_particle"].as_f64().unwrap();
    assert!((5.0..5.1).contains(&c), "{c}");
}
