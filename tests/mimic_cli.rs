//! CLI of the mixture theory and of `roughgas mimic`: JSON keys (an interface), CSV columns,
//! exit status 2 on bad input naming the flag.

use roughgas::model::{ImpurityProblem, MixtureProblem};
use roughgas::theory::mimic::common_coefficient_mass_ratio;
use roughgas::theory::mixture::mixture_hcs;
use serde_json::Value;
mod common;

use common::cli::run_parts as run;

#[test]
fn hcs_concentration_json_keeps_the_keys_and_adds_theta_and_concentration() {
    let (code, out, err) = run(&[
        "hcs",
        "--concentration",
        "0.3",
        "--size-ratio",
        "1.25",
        "--mass-ratio",
        "1.953125",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let b = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.953125, 1.25).unwrap();
    let h = mixture_hcs(&MixtureProblem::new(b, None, 0.3).unwrap());
    let ph = h.physical_branch().unwrap();
    let f = |p: &str| {
        v.pointer(p)
            .and_then(Value::as_f64)
            .unwrap_or_else(|| panic!("{p}"))
    };
    assert_eq!(f("/host/theta"), ph.theta);
    assert_eq!(f("/host/zeta"), ph.zeta);
    assert_eq!(f("/impurity/tau_tr"), ph.tau_tr);
    assert_eq!(f("/impurity/tau_rot"), ph.tau_rot);
    assert_eq!(f("/impurity/theta"), ph.theta1);
    assert_eq!(f("/concentration"), 0.3);
}

#[test]
fn bad_mixture_flags_exit_2_naming_the_flag() {
    for args in [
        vec!["hcs", "--concentration", "1"],
        vec!["hcs", "--concentration", "-0.2"],
        vec!["hcs", "--alpha11", "0.5"],
        vec!["hcs", "--beta11", "2", "--concentration", "0.5"],
        vec!["mimic", "--mass-ratio", "2"],
        vec!["mimic", "--from", "0.5"],
        vec![
            "sweep",
            "--vary",
            "concentration",
            "--from",
            "0",
            "--to",
            "0.5",
            "--points",
            "3",
        ],
        vec!["dsmc", "--concentration", "0.5", "--hosts", "100"],
        vec!["dsmc", "--particles", "100"],
    ] {
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}");
        let flag = args.iter().find(|a| a.starts_with("--")).unwrap();
        assert!(
            err.contains(flag.trim_start_matches('-')),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn mimic_json_and_curve() {
    let (code, out, err) = run(&["mimic", "--size-ratio", "2", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let mu = v["mass_ratio"].as_f64().unwrap();
    assert!((mu / common_coefficient_mass_ratio(2.0, 0.0) - 1.0).abs() < 1e-10);
    assert!((v["tau_tr"].as_f64().unwrap() - 1.0).abs() < 1e-10);
    assert!((v["tau_rot"].as_f64().unwrap() - 1.0).abs() < 1e-8);
    assert!(v["condition"].as_str().unwrap().contains("T1rot = T2rot"));
    let (code, out, err) = run(&["mimic", "--from", "0.5", "--to", "3", "--points", "6"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert!(lines.next().unwrap().starts_with("# provenance: {"));
    assert!(lines
        .next()
        .unwrap()
        .starts_with("size_ratio,mass_ratio,tau_tr,tau_rot"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').filter_map(|x| x.parse().ok()).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    for r in rows {
        assert!((r[1] / common_coefficient_mass_ratio(r[0], 0.0) - 1.0).abs() < 1e-10);
    }
}

#[test]
fn sweep_varies_the_concentration() {
    let (code, out, err) = run(&[
        "sweep",
        "--vary",
        "concentration",
        "--from",
        "0.1",
        "--to",
        "0.9",
        "--points",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines().skip(1);
    assert_eq!(
        lines.next().unwrap(),
        "varied_concentration,mass_ratio,size_ratio,theta,zeta,tau_tr,tau_rot,status,theta1,concentration"
    );
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        // identical species (default scene): tau's are 1 at every x1
        assert!((f[5].parse::<f64>().unwrap() - 1.0).abs() < 1e-10);
        assert!((f[6].parse::<f64>().unwrap() - 1.0).abs() < 1e-10);
        assert_eq!(f[7], "hcs");
    }
}

/// Flags of the other mode were silently ignored: `--size-ratio` and `--json` with a curve
/// (`--size-ratio 3 --from 0.5 --to 1` printed the curve), `--out` and `--log` at one size
/// ratio (`--size-ratio 2 --out x.csv` wrote no file and exited 0). Each is refused, named.
#[test]
fn flags_of_the_other_mode_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let out = out.to_str().unwrap();
    let curve = ["mimic", "--from", "0.5", "--to", "1", "--points", "2"];
    for (extra, flag) in [
        (vec!["--size-ratio", "3"], "--size-ratio"),
        (vec!["--json"], "--json"),
    ] {
        let args = [&curve[..], &extra[..]].concat();
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 2, "{args:?}: {stdout}{stderr}");
        assert!(
            stdout.is_empty() && stderr.contains(flag),
            "{args:?}: {stderr}"
        );
    }
    for (extra, flag) in [(vec!["--out", out], "--out"), (vec!["--log"], "--log")] {
        let args = [&["mimic", "--size-ratio", "2"][..], &extra[..]].concat();
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 2, "{args:?}: {stdout}{stderr}");
        assert!(
            stdout.is_empty() && stderr.contains(flag),
            "{args:?}: {stderr}"
        );
    }
    assert!(!std::path::Path::new(out).exists());
    // the modes themselves still work
    assert_eq!(run(&curve).0, 0);
    assert_eq!(run(&["mimic", "--size-ratio", "2", "--json"]).0, 0);
}

#[test]
fn mimic_human_lines_print_six_significant_digits() {
    // README "Human output": 6 significant digits, like hcs and sweep (it printed
    // `m1/m2 = 2.7210246817   tau_tr = 1.0000000000`); the JSON keeps every digit
    for args in [
        &["mimic", "--size-ratio", "2"][..],
        &["mimic", "--size-ratio", "30"],
        &["mimic", "--size-ratio", "2", "--concentration", "0.3"],
        &["mimic", "--size-ratio", "2", "--kappa1", "0.6"],
    ] {
        let (code, out, err) = run(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        let lines: Vec<&str> = out
            .lines()
            .filter(|l| l.starts_with("m1/m2 =") || l.starts_with("check:"))
            .collect();
        assert!(!lines.is_empty(), "{args:?}: {out}");
        for l in lines {
            // the relative difference is printed as 1.0e-15 and the tolerance as 1e-8
            let numbers = l.split("(relative difference").next().unwrap();
            assert!(
                common::cli::most_significant_digits(numbers) <= 6,
                "{args:?}: {l}"
            );
        }
    }
    let v: Value = serde_json::from_str(&run(&["mimic", "--size-ratio", "2", "--json"]).1).unwrap();
    let mu = v["mass_ratio"].as_f64().unwrap();
    let out = run(&["mimic", "--size-ratio", "2"]).1;
    assert!(
        out.contains(&format!("m1/m2 = {}", roughgas::io::format::num(mu))),
        "{out}"
    );
}
