//! `roughgas md` end to end: JSON keys, exit status 2 naming the flag for bad input,
//! series CSV with provenance, checkpoint + resume through the command line.

mod common;

use common::cli::{output, roughgas, Run};

fn md(args: &[&str]) -> Run {
    output(roughgas().arg("md").args(args))
}

const SMALL: &[&str] = &[
    "--hosts",
    "400",
    "--impurities",
    "8",
    "--collisions-per-particle",
    "4",
    "--quiet",
];

#[test]
fn json_has_the_dsmc_keys_and_the_md_keys() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("series.csv");
    let mut args = SMALL.to_vec();
    args.extend(["--json", "--seed", "3", "--series", csv.to_str().unwrap()]);
    let out = md(&args);
    let v = out.json();
    for k in ["tau_tr", "tau_rot", "theta"] {
        assert!(
            v[k]["mean"].is_number() && v[k]["stderr"].is_number(),
            "{k}: {}",
            v[k]
        );
    }
    for k in [
        "stationary",
        "collisions",
        "wall_seconds",
        "cumulants",
        "packing",
        "events",
        "homogeneous",
        "timings",
        "interrupted",
        "provenance",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    assert_eq!(v["packing"], 0.02);
    assert_eq!(v["homogeneous"], true);
    assert_eq!(v["interrupted"], false);
    assert_eq!(v["impurity_mode"], "tracer");
    assert_eq!(v["concentration"], 0.0);
    assert_eq!(v["provenance"]["command"], "md");
    assert_eq!(v["provenance"]["seed"], 3);
    assert_eq!(v["provenance"]["settings"]["hosts"], 400);
    assert!(v["timings"]["events"].as_f64().unwrap() > 0.0);
    assert!(v["events"].as_u64().unwrap() > v["collisions"].as_u64().unwrap());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("# provenance: {"));
    assert_eq!(text.lines().count(), 2 + 9, "samples at 0, 0.5, ..., 4");
    // the one series layout of both simulators (the observer's columns, then MD's own)
    let header: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let observed = roughgas::observe::OBSERVATION_COLUMNS;
    assert_eq!(&header[..observed.len()], &observed[..]);
    assert_eq!(
        &header[observed.len()..],
        &["flow_fraction", "density_ratio", "elapsed"]
    );
    let row: Vec<&str> = text.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(row.len(), header.len());
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert_eq!(row[col("time")], "0");
    assert!(row[col("T2tr")].parse::<f64>().unwrap() > 0.0);
    assert!(!text.contains("NaN"));
}

#[test]
fn bad_input_exits_2_naming_the_flag() {
    for (flags, name) in [
        (vec!["--packing", "0.8"], "packing"),
        (vec!["--packing", "-0.1"], "packing"),
        (vec!["--packing", "nan"], "packing"),
        (vec!["--hosts", "0"], "hosts"),
        (vec!["--hosts", "1"], "hosts"),
        (vec!["--impurities", "-1"], "impurities"),
        (vec!["--seed", "x"], "seed"),
        (
            vec!["--collisions-per-particle", "-5"],
            "collisions-per-particle",
        ),
        (
            vec![
                "--impurity-mode",
                "mixture",
                "--packing",
                "0.45",
                "--impurities",
                "3000",
                "--size-ratio",
                "3",
            ],
            "impurities",
        ),
        (
            vec!["--no-impurity-collisions"],
            "--no-impurity-collisions is meaningful only with --impurity-mode mixture",
        ),
        (
            vec!["--impurity-mode", "mixture", "--concentration", "1.5"],
            "concentration",
        ),
        (vec!["--concentration", "0.1"], "--impurity-mode mixture"),
        (
            vec![
                "--impurity-mode",
                "mixture",
                "--concentration",
                "0.1",
                "--impurities",
                "5",
            ],
            "--concentration and --impurities",
        ),
        (vec!["--impurity-mode", "both"], "impurity-mode"),
        // tiny systems and empty boxes (issue 14): refused up front, naming the flag
        (vec!["--hosts", "2"], "hosts"),
        (vec!["--hosts", "99"], "[100, 22369581]"),
        (vec!["--packing", "1e-9", "--hosts", "100"], "packing"),
        (
            vec!["--hosts", "100", "--impurities", "100000"],
            "impurities",
        ),
        (vec!["--alpha", "1.5"], "alpha"),
        (vec!["--cell-factor", "0.5"], "cell-factor"),
        (vec!["--checkpoint", "/tmp/x.ck", "--every", "0"], "every"),
    ] {
        let mut args = vec!["--quiet"];
        args.extend(flags.iter());
        let err = md(&args).refused(&[name]);
        assert!(!err.contains("panicked"), "{flags:?}: {err}");
    }
}

#[test]
fn checkpoint_and_resume_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("run.ck");
    let ck = ck.to_str().unwrap();
    let base = [
        "--hosts",
        "400",
        "--impurities",
        "8",
        "--quiet",
        "--json",
        "--seed",
        "9",
    ];
    let run = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend(extra);
        md(&a).json()
    };
    let straight = run(&["--collisions-per-particle", "6"]);
    run(&[
        "--collisions-per-particle",
        "3",
        "--checkpoint",
        ck,
        "--every",
        "1000",
    ]);
    let resumed = run(&["--collisions-per-particle", "6", "--resume", ck]);
    for k in ["collisions", "events"] {
        assert_eq!(straight[k], resumed[k], "{k}");
    }
    assert_eq!(straight["theta"]["mean"], resumed["theta"]["mean"]);
    // resuming with different physics is refused with exit 2
    let mut a = base.to_vec();
    a.extend([
        "--collisions-per-particle",
        "6",
        "--resume",
        ck,
        "--alpha",
        "0.5",
    ]);
    // --alpha sets both pairs; the first differing key in sorted order is pair12
    md(&a).refused(&["--resume", "pair12.alpha (checkpoint: 0.9, now: 0.5)"]);
}

/// Robustness (issue 14): a sampling interval longer than the run ends the run at its length
/// (not at the first sample past it), prints no "-inf"; no impurities prints n/a, not NaN, and
/// the summary has the theory column and the `stationary:` line.
#[test]
fn runs_end_at_their_length_and_print_no_nan() {
    let out = md(&[
        "--quiet",
        "--hosts",
        "400",
        "--impurities",
        "10",
        "--sample-every",
        "1000",
        "--collisions-per-particle",
        "5",
        "--json",
    ]);
    let v = out.json();
    assert_eq!(v["collisions_per_particle"], 5.0);
    assert!(v["crossings"].as_f64().unwrap() < 20.0 * v["collisions"].as_f64().unwrap());
    let out = md(&[
        "--quiet",
        "--hosts",
        "400",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "5",
    ]);
    let text = out.ok();
    for bad in ["NaN", "inf"] {
        assert!(!text.contains(bad), "{text}");
    }
    assert!(
        text.contains("n/a") && text.contains("Maxwellian theory"),
        "{text}"
    );
    assert!(text.contains("stationary: "), "{text}");
    // 400 hosts: only 2 coarse bins per side, said so
    assert!(text.contains("2 coarse bins per side"), "{text}");
}

/// `--concentration` in mixture mode derives N1 from --hosts and the JSON reports the mode and
/// the number fraction simulated.
#[test]
fn mixture_concentration_sets_the_impurities() {
    let out = md(&[
        "--quiet",
        "--json",
        "--hosts",
        "400",
        "--impurity-mode",
        "mixture",
        "--concentration",
        "0.2",
        "--collisions-per-particle",
        "2",
    ]);
    let v = out.json();
    assert_eq!(v["impurities"], 100);
    assert_eq!(v["impurity_mode"], "mixture");
    assert_eq!(v["concentration"], 0.2);
    assert!(v["collisions_by_pair"]["host_feedback"].as_u64().unwrap() > 0);
}

/// The human summary (issue 14): the theory column and a `stationary:` line as in DSMC, `n/a`
/// (never NaN) for ratios without impurities, significant digits (no `0.000000`).
#[test]
fn human_summary_has_theory_stationary_line_and_no_nan() {
    let out = md(&[
        "--hosts",
        "400",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "4",
        "--quiet",
    ]);
    let text = out.ok();
    assert!(text.contains("Maxwellian theory"), "{text}");
    assert!(text.contains("stationary: "), "{text}");
    let tau = text.lines().find(|l| l.starts_with("tau_tr")).unwrap();
    assert!(tau.contains("n/a"), "{tau}");
    for bad in ["NaN", "inf", "0.000000", "e+"] {
        assert!(!text.contains(bad), "`{bad}` in:\n{text}");
    }
    assert!(!text.contains("tau_tr: no impurities"), "{text}");
}

/// README's words for `"stopped"` are what each simulator prints for a fixed-length run: DSMC
/// `"length"`, MD `"cap"` (README said `"length"` for any fixed-length run).
#[test]
fn readme_names_the_stopped_value_of_each_simulator() {
    let small = ["--hosts", "200", "--impurities", "10", "--json", "--quiet"];
    let word = |sim: &str| {
        let out = output(
            roughgas()
                .args([sim, "--collisions-per-particle", "4"])
                .args(small),
        )
        .ok();
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["stopped"].as_str().unwrap().to_string()
    };
    let (dsmc, md) = (word("dsmc"), word("md"));
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let sentence = readme
        .split("The JSON says\nwhy it stopped:")
        .nth(1)
        .and_then(|s| s.split("; a capped run").next())
        .expect("README's `stopped` sentence")
        .replace('\n', " ");
    assert!(
        sentence.contains(&format!("`\"{dsmc}\"` for a fixed-length DSMC run")),
        "{sentence}"
    );
    assert!(
        sentence.contains(&format!("MD says `\"{md}\"`")),
        "{sentence}"
    );
}
