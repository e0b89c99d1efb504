//! Findings of the newuser23 pass (session 23): each test failed before its fix.

mod common;

use common::cli::run;

/// `md --hosts 99` said "allowed an integer in [100, 67108864]" and `dsmc --hosts 99` "[100,
/// 4294967295]", though a run above about 2.2e7 (MD) or 1.5e8 (DSMC) particles a replica is
/// refused for memory (8 GiB): `md --hosts 30000000` is in the stated range and refused. The
/// range now states the memory bound of these replicas and impurities, and a count in it runs
/// the memory check's way (accepted below, refused above).
#[test]
fn the_hosts_range_in_a_refusal_is_the_one_that_is_enforced() {
    for (cmd, extra, per_particle) in [
        ("md", vec!["--impurities", "40", "--replicas", "1"], 384.0),
        ("md", vec!["--impurities", "40", "--replicas", "4"], 384.0),
        (
            "dsmc",
            vec![
                "--impurities",
                "1000",
                "--replicas",
                "2",
                "--collisions-per-particle",
                "100",
            ],
            56.0,
        ),
    ] {
        let mut args = vec![cmd, "--quiet", "--hosts", "99"];
        args.extend(&extra);
        let err = run(&args).refused(&["--hosts"]);
        let upper: usize = err
            .split("[100, ")
            .nth(1)
            .and_then(|r| r.split(']').next())
            .and_then(|u| u.parse().ok())
            .unwrap_or_else(|| panic!("{args:?}: no range [100, N] in: {err}"));
        let replicas: f64 = extra[3].parse().unwrap();
        let impurities: f64 = extra[1].parse().unwrap();
        let samples = if cmd == "dsmc" {
            (100.0 + 1.0) * 160.0
        } else {
            0.0
        };
        let fit = ((8.0 * 1073741824.0 / replicas - samples) / per_particle).floor() - impurities;
        assert_eq!(upper as f64, fit, "{args:?}: {err}");
        // one above the stated upper end is refused for memory, naming --hosts (the check
        // runs before anything is allocated, so this is instant)
        let above = (upper + 1).to_string();
        let mut args = vec![cmd, "--quiet", "--hosts", &above];
        args.extend(&extra);
        let err = run(&args).refused(&["--hosts", "8 GiB"]);
        assert!(
            err.contains(&format!("[100, {upper}]")) || err.contains("would need"),
            "{err}"
        );
    }
}

/// A signal that came after `figure` wrote its files gave exit status 3 and not a word of why
/// (main: `Ok` -> `interrupt::exit_status()`), though the files were whole and nothing was
/// stopped. Now exit status 0 and a line on stderr saying so (README "Exit status"). The
/// window is too narrow for a real signal: `ROUGHGAS_TEST_SIGNAL_AFTER_WRITE` raises the
/// interrupt flag right after the write.
#[test]
fn a_signal_after_the_figure_is_written_stops_nothing_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for quiet in [false, true] {
        let mut args = vec!["figure", "branches", "--quick", "--out-dir", d];
        if quiet {
            args.push("--quiet");
        }
        let r = common::cli::output(
            common::cli::roughgas()
                .args(&args)
                .env("ROUGHGAS_TEST_SIGNAL_AFTER_WRITE", "1"),
        );
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
        assert!(
            r.stderr
                .contains("a signal came after every file was written: they are complete"),
            "{args:?}: {}",
            r.stderr
        );
        let csv = std::fs::read_to_string(dir.path().join("data/branches.csv")).unwrap();
        assert!(csv.starts_with("# provenance: "), "{csv}");
        assert!(dir.path().join("branches.svg").exists());
    }
    // without the late signal: no such line
    let r = run(&["figure", "branches", "--quick", "--out-dir", d]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("a signal came"), "{}", r.stderr);
    let readme = std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        readme.contains(
            "a signal that comes after `figure` wrote every file stopped nothing: exit status 0"
        ),
        "README's exit-status paragraph does not say it"
    );
}

/// The impurity's (tau_tr, tau_rot) of the shipped CSV `plots/data/NAME.csv` for `source` at
/// `size`.
fn shipped(name: &str, source: &str, size: f64) -> (f64, f64) {
    let path = format!("{}/plots/data/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut found = (f64::NAN, f64::NAN);
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[1] == source && f[0].parse::<f64>().unwrap() == size {
            match f[2] {
                "tau_tr" => found.0 = f[3].parse().unwrap(),
                "tau_rot" => found.1 = f[3].parse().unwrap(),
                _ => {}
            }
        }
    }
    assert!(
        found.0.is_finite() && found.1.is_finite(),
        "{path}: no {source} at {size}"
    );
    found
}

/// The Galerkin answer (tau_tr, tau_rot, certificate status) at an equal-density size of fig2a
/// (alpha 0.9) or fig2b (alpha 0.7), orientation level `e`.
fn galerkin(size: f64, alpha: &str, e: &str) -> (f64, f64, String) {
    let v = run(&[
        "hcs",
        "--theory",
        "galerkin",
        "--galerkin-orientation",
        e,
        "--size-ratio",
        &size.to_string(),
        "--mass-ratio",
        &(size * size * size).to_string(),
        "--alpha",
        alpha,
        "--json",
    ])
    .json();
    let st = v["convergence"]["certificate"]["status"]
        .as_str()
        .unwrap()
        .to_string();
    let i = &v["impurity"];
    (
        i["tau_tr"].as_f64().unwrap(),
        i["tau_rot"].as_f64().unwrap(),
        st,
    )
}

/// README said the E = 1 Galerkin impurity is "+1.7 %" from DSMC at fig2b's sigma1/sigma2 2.5
/// (galerkin.md §14.4's reference run); against the shipped plots/data/fig2b.csv it is +1.62 %
/// (tau_tr) and +1.38 % (tau_rot). And README and `hcs --help` said E = 0 is "3-20 % high next
/// to the runaway ... with a `converged` certificate": at the fig2 DSMC sizes next to the
/// runaway the code's E = 0 certificate says `not_converged` (and 21 % at fig2a 2.5). The
/// README now states the shipped CSV's numbers, each checked here to its printed digits.
#[test]
fn readme_galerkin_percentages_are_the_shipped_csvs() {
    let readme = std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let pct = |g: f64, d: f64| format!("{:+.2} %", 100.0 * (g / d - 1.0));
    // E = 1 at fig2b 2.5 (alpha 0.7) and fig2a 2.5 (alpha 0.9, the largest elsewhere)
    let (dt, dr) = shipped("fig2b", "DSMC", 2.5);
    let (gt, gr, st) = galerkin(2.5, "0.7", "1");
    assert_eq!(st, "converged");
    let claim = format!(
        "fig2b's σ1/σ2 2.5: τ_tr {}, τ_rot {}",
        pct(gt, dt),
        pct(gr, dr)
    );
    assert!(readme.contains(&claim), "README lacks `{claim}`");
    let (dt, dr) = shipped("fig2a", "DSMC", 2.5);
    let (gt, gr, _) = galerkin(2.5, "0.9", "1");
    let claim = format!(
        "(largest {} and {}, fig2a's σ1/σ2 2.5)",
        pct(gt, dt),
        pct(gr, dr)
    );
    assert!(readme.contains(&claim), "README lacks `{claim}`");
    // E = 0 next to the runaway: not converged, 3-21 % high
    for (name, alpha, size) in [
        ("fig2a", "0.9", 1.4),
        ("fig2a", "0.9", 2.5),
        ("fig2b", "0.7", 1.25),
    ] {
        let (dt, dr) = shipped(name, "DSMC", size);
        let (gt, gr, st) = galerkin(size, alpha, "0");
        assert_eq!(st, "not_converged", "{name} {size}");
        let high = 100.0 * (gt / dt - 1.0).max(gr / dr - 1.0);
        assert!((3.0..21.5).contains(&high), "{name} {size}: {high:.2} %");
    }
    assert!(readme.contains("impurity next to its runaway 3–21 % high against the shipped DSMC"));
    assert!(readme.contains("where its certificate says `not_converged`"));
    let help = run(&["hcs", "--help"])
        .ok()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        help.contains("3-21 % high next to the runaway (not_converged there)"),
        "hcs --help: {help}"
    );
}

/// A batch plan of disks' DSMC points with `selection = "classes"` ran, recorded each point as
/// an error line ("invalid value classes for `--selection`", a flag the plan does not have)
/// and exited 0, where `roughgas dsmc --dimension 2 --selection classes` is refused (exit 2)
/// and README says the whole plan is validated before anything runs. Refused up front now,
/// naming the plan key, and no output is created.
#[test]
fn a_batch_plan_of_disks_with_speed_classes_is_refused_before_it_runs() {
    let dir = tempfile::tempdir().unwrap();
    for (plan, key) in [
        (
            "methods = [\"dsmc\"]\n[base.physics]\ndimension = 2\n[base.dsmc]\nselection = \"classes\"\nhosts = 100\nimpurities = 0\ncollisions_per_particle = 1\n",
            "`base.dsmc.selection`",
        ),
        (
            "methods = [\"dsmc\"]\n[base.physics]\ndimension = 2\n[grid]\nalpha = [0.9]\n[grid.dsmc]\nselection = [\"ntc\", \"classes\"]\n",
            "`grid.dsmc.selection",
        ),
        (
            "[base.dsmc]\nselection = \"classes\"\n[[point]]\nmethod = \"dsmc\"\nphysics = { dimension = 2 }\n",
            "`point[0].dsmc.selection",
        ),
    ] {
        let p = dir.path().join("p.toml");
        std::fs::write(&p, plan).unwrap();
        let out = dir.path().join("o.jsonl");
        let r = run(&["batch", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        r.refused(&[key, "classes", "ntc or sphere", "dimension = 2"]);
        assert!(!out.exists(), "{plan}: output written");
    }
    // as the command line refuses the same
    let r = run(&[
        "dsmc",
        "--selection",
        "classes",
        "--dimension",
        "2",
        "--quiet",
    ]);
    r.refused(&["--selection"]);
}

/// `md --target-stderr 0.001` and `dsmc --target-stderr 0.001` without `--until-stationary`
/// ran to --collisions-per-particle as if the flag were not there (the JSON identical but the
/// provenance's target_stderr): a run of fixed length has no error target. Refused now, as
/// `--sonine-level` without the Sonine theory is; with --until-stationary, or a bad value
/// (the range first), as before.
#[test]
fn target_stderr_without_until_stationary_is_refused() {
    for cmd in ["md", "dsmc"] {
        let err = run(&[
            cmd,
            "--quiet",
            "--hosts",
            "100",
            "--impurities",
            "0",
            "--collisions-per-particle",
            "1",
            "--target-stderr",
            "0.05",
        ])
        .refused(&["--target-stderr", "--until-stationary"]);
        assert!(err.contains("only with --until-stationary"), "{cmd}: {err}");
        run(&[cmd, "--quiet", "--target-stderr", "2"]).refused(&["--target-stderr", "(0, 1)"]);
        let v = run(&[
            cmd,
            "--quiet",
            "--json",
            "--hosts",
            "100",
            "--impurities",
            "0",
            "--collisions-per-particle",
            "2",
            "--until-stationary",
            "--target-stderr",
            "0.05",
        ])
        .json();
        assert_eq!(v["provenance"]["settings"]["target_stderr"], 0.05, "{cmd}");
    }
}

/// The Galerkin experiments' examples (examples/common/galerkin_experiment.rs): `-- --help`
/// said "argument 1 must be a number" (exit 2); an out-of-range ALPHA or S panicked in
/// `ImpurityProblem::new(..).unwrap()` (exit 101); a rung out of the library's range (`100,5`)
/// printed a debug `Err(InvalidParameter { .. })` and exited 0. Now the usage on stdout with
/// exit 0 for --help, and the message with the usage, exit 2, for the others (each refused
/// before any solve, so this runs in the time of the examples' build).
#[test]
fn the_galerkin_experiment_examples_give_usage_not_panics() {
    let example = |name: &str, args: &[&str]| {
        let mut c = std::process::Command::new(env!("CARGO"));
        c.args(["run", "--quiet", "--release", "--example", name, "--"])
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"));
        common::cli::output(&mut c)
    };
    for (name, scene) in [
        ("e2orth_convergence", ["1.5", "2"]),
        ("e2ls_convergence", ["1.5", "2"]),
        ("e2ls_identical", ["1.5", "-0.5"]),
    ] {
        let rung = if name == "e2ls_identical" {
            "20,5,1"
        } else {
            "20,5"
        };
        let r = example(name, &["--help"]);
        assert_eq!(r.code, 0, "{name} --help: {}", r.stderr);
        assert!(
            r.stdout.starts_with("usage: cargo run --release --example"),
            "{name}: {}",
            r.stdout
        );
        let r = example(name, &[scene[0], scene[1], rung]);
        assert_eq!(r.code, 2, "{name} {scene:?}: {}", r.stderr);
        assert!(
            r.stderr.contains("alpha22") && r.stderr.contains("[0, 1]"),
            "{}",
            r.stderr
        );
        assert!(r.stderr.contains("usage:"), "{}", r.stderr);
        let bad = if name == "e2ls_identical" {
            "100,5,1"
        } else {
            "100,5"
        };
        let r = example(name, &["0.9", "-0.5", bad]);
        assert_eq!(r.code, 2, "{name} {bad}: {}", r.stdout);
        assert!(
            r.stderr.contains("--galerkin-spin-nodes") && r.stderr.contains("[2, 64]"),
            "{}",
            r.stderr
        );
    }
}

/// `md --zero-density 0.005 --hosts 15000000` was accepted: each run fits in 8 GiB (5.4 GiB at
/// 384 B a particle) but the two run side by side (`/usr/bin/time -f %M`: 150 MB for one run
/// of 400000 hosts, 274 MB for the pair), 10.7 GiB together. The memory check is now on the
/// pair; a pair that fits runs as before.
#[test]
fn md_zero_density_checks_the_memory_of_both_runs() {
    let err = run(&[
        "md",
        "--quiet",
        "--hosts",
        "15000000",
        "--impurities",
        "1",
        "--zero-density",
        "0.005",
    ])
    .refused(&["--hosts", "8 GiB", "2 runs side by side"]);
    assert!(err.contains("would need 10.7 GiB"), "{err}");
    // the single run of the same size is within the bound (refused here only for its
    // --collisions-per-particle 0, before any allocation)
    run(&[
        "md",
        "--quiet",
        "--hosts",
        "15000000",
        "--impurities",
        "1",
        "--collisions-per-particle",
        "0",
    ])
    .refused(&["--collisions-per-particle"]);
}

/// `hcs --kappa 1e-200` (spheres; disks alike) printed "host: theta = T2rot/T2tr = 0   zeta =
/// NaN" (the JSON's zeta is null): the table now says the host is undecided in double
/// precision, and prints no NaN; a small kappa that the host's equation keeps prints as before.
#[test]
fn hcs_table_prints_no_nan_for_a_host_lost_in_double_precision() {
    for dim in ["3", "2"] {
        let out = run(&["hcs", "--kappa", "1e-200", "--dimension", dim]).ok();
        assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
        assert!(
            out.contains("host:     undecided in double precision"),
            "{out}"
        );
        let out = run(&["hcs", "--kappa", "1e-100", "--dimension", dim]).ok();
        assert!(
            out.contains("host:     theta = T2rot/T2tr = 4.46429e-101"),
            "{out}"
        );
    }
}
