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
            cmd,
            "--replicas",
            "1025",
            "--hosts",
            "100",
            "--impurities",
            "10",
            "--collisions-per-particle",
            "2",
            "--sample-interval",
            "1",
            "--quiet",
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

/// With --concentration the DSMC table's theory column said n/a for zeta* (and the JSON theory
/// had no zeta) although the mixture theory (`hcs --concentration`) has one: the common
/// cooling rate of the mixture's HCS, which the host's zeta* estimates.
#[test]
fn dsmc_mixture_theory_has_the_mixture_zeta() {
    let hcs = run(&["hcs", "--concentration", "0.3", "--json"]).json();
    let zeta = hcs["host"]["zeta"].as_f64().unwrap();
    let args = [
        "dsmc",
        "--concentration",
        "0.3",
        "--particles",
        "2000",
        "--collisions-per-particle",
        "30",
        "--quiet",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = run(&with_json).json();
    assert_eq!(v["theory"]["zeta"].as_f64(), Some(zeta), "{}", v["theory"]);
    // and the DSMC measures it (a short run: within 5 %)
    let measured = v["zeta"]["mean"].as_f64().unwrap();
    assert!((measured / zeta - 1.0).abs() < 0.05, "{measured} vs {zeta}");
    let table = run(&args).ok();
    let row = table
        .lines()
        .find(|l| l.starts_with("zeta*"))
        .unwrap_or_else(|| panic!("no zeta* row: {table}"));
    assert!(row.trim_end().ends_with("1.47814"), "{row}");
}

/// `roughgas batch p.toml --shard 1/2` said "1 points" (and "1 points ran (1 errors)",
/// merge "1 lines read, 1 distinct points"): the counts agree with their nouns.
#[test]
fn batch_and_merge_counts_agree_with_their_nouns() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "[grid]\nalpha = [0.9, 0.8]\n").unwrap();
    let p = plan.to_str().unwrap();
    let err = run(&["batch", p, "--shard", "1/2"]);
    assert_eq!(err.code, 0, "{}", err.stderr);
    assert!(
        err.stderr
            .starts_with("batch: 1 point in shard 1/2, 0 already in "),
        "{}",
        err.stderr
    );
    assert!(
        err.stderr
            .contains("batch: done: 1 point ran (0 errors), 1 total in "),
        "{}",
        err.stderr
    );
    let shard = dir.path().join("p.shard-1-of-2.jsonl");
    let out = dir.path().join("all.jsonl");
    let m = run(&["merge", out.to_str().unwrap(), shard.to_str().unwrap()]);
    assert_eq!(m.code, 0, "{}", m.stderr);
    assert!(
        m.stderr
            .contains("merge: 1 line read, 1 distinct point written to "),
        "{}",
        m.stderr
    );
}

/// `roughgas figure --help` said branches, transient, mixture and mimicry "ignore" --theory,
/// but `figure branches --theory galerkin` is refused: the help now says what they do (draw
/// the same for maxwellian/sonine/both/all, refuse galerkin), which this checks for branches.
#[test]
fn figure_help_says_what_the_maxwellian_figures_do_with_theory() {
    let help = run(&["figure", "--help"]).ok();
    let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(!flat.contains("ignore it"), "{help}");
    assert!(
        flat.contains("branches, transient, mixture, mimicry and tails draw the same whatever maxwellian, sonine, both or all says, and refuse galerkin"),
        "{help}"
    );
    let dir = tempfile::tempdir().unwrap();
    let csv_of = |theory: &str| {
        let d = dir.path().join(theory);
        let r = run(&[
            "figure",
            "branches",
            "--quick",
            "--theory-only",
            "--quiet",
            "--theory",
            theory,
            "--out-dir",
            d.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let text = std::fs::read_to_string(d.join("data/branches.csv")).unwrap();
        // the rows, without the provenance comment line(s)
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    let m = csv_of("maxwellian");
    assert!(m.len() > 5, "{m:?}");
    for t in ["sonine", "both", "all"] {
        assert_eq!(csv_of(t), m, "--theory {t}");
    }
    run(&[
        "figure",
        "branches",
        "--quick",
        "--theory-only",
        "--theory",
        "galerkin",
        "--out-dir",
        dir.path().join("g").to_str().unwrap(),
    ])
    .refused(&["--theory", "galerkin"]);
}

/// `roughgas merge a.jsonl b.jsonl` (OUT forgotten) replaced the batch output a.jsonl with b's
/// points. An existing OUT is now replaced only by a merge that keeps all its points, so
/// README's `roughgas merge fig2.jsonl fig2.shard-*-of-8.jsonl` still runs again.
#[test]
fn merge_refuses_an_out_whose_points_the_inputs_lack() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("p.toml"), "[grid]\nalpha = [0.9, 0.8, 0.7]\n").unwrap();
    for k in 0..2 {
        let r = run(&[
            "batch",
            d.join("p.toml").to_str().unwrap(),
            "--quiet",
            "--shard",
            &format!("{k}/2"),
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    let s0 = d.join("p.shard-0-of-2.jsonl");
    let s1 = d.join("p.shard-1-of-2.jsonl");
    let all = d.join("all.jsonl");
    let (s0, s1, all) = (
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
        all.to_str().unwrap(),
    );
    let before = std::fs::read(s0).unwrap();
    // OUT forgotten: shard 0's two points are not in shard 1
    run(&["merge", s0, s1]).refused(&["OUT", "p.shard-0-of-2.jsonl", "2 points"]);
    assert_eq!(std::fs::read(s0).unwrap(), before, "shard 0 was replaced");
    // the README's merge, and the same merge again
    for _ in 0..2 {
        let r = run(&["merge", all, s0, s1]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert_eq!(std::fs::read_to_string(all).unwrap().lines().count(), 3);
    }
    // with OUT among the inputs too (a glob that matches it)
    let r = run(&["merge", all, all, s0, s1]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // a merge that would drop shard 1's point from the merged output
    let merged = std::fs::read(all).unwrap();
    run(&["merge", all, s0]).refused(&["OUT", "all.jsonl", "1 point"]);
    assert_eq!(std::fs::read(all).unwrap(), merged);
}

/// `sweep --help` listed the columns as `<varied>`,...,status only (the mixture's theta1 and
/// concentration, Sonine's and Galerkin's columns unnamed), and its --theory text spoke of
/// "the JSON's top level" (sweep writes CSV) and left galerkin out: every header column of
/// each kind of sweep is named in the help, and so is galerkin.
#[test]
fn sweep_help_names_every_column_it_writes() {
    let help = run(&["sweep", "--help"]).ok();
    let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
    let theory = flat
        .split("--theory <THEORY>")
        .nth(1)
        .and_then(|t| t.split("Possible values").next())
        .unwrap_or_else(|| panic!("{help}"));
    assert!(theory.contains("galerkin"), "{theory}");
    assert!(theory.contains("hcs --json"), "{theory}");
    let base = ["sweep", "--from", "0.5", "--to", "0.6", "--points", "2"];
    let kinds: [&[&str]; 6] = [
        &["--vary", "alpha"],
        &["--vary", "size-ratio"],
        &["--vary", "concentration"],
        &["--vary", "size-ratio", "--concentration", "0.3"],
        &["--vary", "size-ratio", "--theory", "sonine"],
        &["--vary", "mass-ratio", "--theory", "galerkin", "--quiet"],
    ];
    for k in kinds {
        let mut args = base.to_vec();
        args.extend_from_slice(k);
        let csv = run(&args).ok();
        let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
        for col in header.split(',') {
            let named = if col == "alpha" {
                flat.contains("is the --vary name")
            } else {
                flat.contains(col)
            };
            assert!(named, "column {col} of {k:?} not in sweep --help");
        }
    }
}

/// `roughgas dsmc --beta22 -1` (rough tracers in a smooth host) is refused with exit 2 naming
/// beta22, but a batch plan with such a DSMC or MD point recorded an error line for it and
/// exited 0: the plan is refused up front, as a grid point out of range is; theory points and
/// hosts alone still run.
#[test]
fn batch_refuses_tracer_runs_in_a_smooth_host_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for method in ["dsmc", "md"] {
        let plan = d.join(format!("{method}.toml"));
        std::fs::write(
            &plan,
            format!(
                "methods = [\"{method}\"]\n[base.{method}]\nhosts = 200\nimpurities = 20\n\
                 collisions_per_particle = 2\n[grid]\nbeta22 = [-0.5, -1.0]\n"
            ),
        )
        .unwrap();
        let err = run(&["batch", plan.to_str().unwrap(), "--quiet"]).refused(&[
            "beta22",
            "grid point (beta22 = -1",
            method,
        ]);
        assert!(err.contains("rough tracers"), "{err}");
        assert!(
            !d.join(format!("{method}.jsonl")).exists(),
            "{method}: output written"
        );
    }
    let plan = d.join("ok.toml");
    std::fs::write(
        &plan,
        "methods = [\"theory\", \"dsmc\"]\n[base.dsmc]\nhosts = 200\nimpurities = 0\n\
         collisions_per_particle = 2\nsample_interval = 1\n[grid]\nbeta22 = [-1.0]\n",
    )
    .unwrap();
    let r = run(&["batch", plan.to_str().unwrap(), "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = std::fs::read_to_string(d.join("ok.jsonl")).unwrap();
    assert_eq!(out.lines().count(), 2, "{out}");
    assert!(!out.contains("\"status\":\"error\""), "{out}");
}

/// A ratio not stationary because the window floor of eq. 2.5c binds said "too short for its
/// correlation time (a fifth of its window of three relaxation times, eq. 2.5c): ... spans
/// 10.5 correlation times" while the report's correlation time was another (Sokal's, 2.76):
/// the reason names the time it counts, in collisions per particle, and that time times the
/// span it states is the stationary part's length per replica.
#[test]
fn not_stationary_reasons_name_the_time_they_count() {
    let v = run(&[
        "dsmc",
        "--size-ratio",
        "1.5",
        "--mass-ratio",
        "3.375",
        "--hosts",
        "1000",
        "--impurities",
        "1000",
        "--collisions-per-particle",
        "100",
        "--sample-interval",
        "1",
        "--quiet",
        "--json",
    ])
    .json();
    let tau_tr = &v["tau_tr"];
    let why = tau_tr["reason"]
        .as_str()
        .unwrap_or_else(|| panic!("{tau_tr}"));
    assert!(why.contains("eq. 2.5c"), "{why}");
    let number = |after: &str, before: &str| -> f64 {
        why.split(after)
            .nth(1)
            .and_then(|t| t.split(before).next())
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("no number between {after:?} and {before:?} in {why}"))
    };
    let t = number("2.5c), ", " collisions per particle");
    let span = number("spans ", " correlation times per replica");
    let per_replica = tau_tr["samples"].as_f64().unwrap() / tau_tr["replicas"].as_f64().unwrap();
    assert!(
        (t * span / per_replica - 1.0).abs() < 0.02,
        "{t} x {span} vs {per_replica} samples 1 apart: {why}"
    );
    // not Sokal's time, which the report prints
    let sokal = tau_tr["correlation_time"].as_f64().unwrap();
    assert!(t > 2.0 * sokal, "{t} vs {sokal}");
}

/// The DSMC table printed "relaxation time 0" for a series without a significant transient
/// (the JSON's documented 0), and MD's table printed no relaxation or correlation times at
/// all, though its verdict rests on them: both print the times, `none` for no transient.
#[test]
fn dsmc_and_md_tables_print_the_times_their_verdicts_rest_on() {
    // equal species in a mixture: tau_tr = 1 from the start, no transient
    let dsmc = run(&[
        "dsmc",
        "--concentration",
        "0.3",
        "--particles",
        "2000",
        "--collisions-per-particle",
        "30",
        "--quiet",
    ])
    .ok();
    let line = dsmc
        .lines()
        .find(|l| l.starts_with("tau_tr ") && l.contains("relaxation time"))
        .unwrap_or_else(|| panic!("{dsmc}"));
    assert!(
        line.contains("relaxation time none (no significant transient)"),
        "{line}"
    );
    assert!(!dsmc.contains("relaxation time 0,"), "{dsmc}");
    let args = [
        "md",
        "--hosts",
        "500",
        "--impurities",
        "5",
        "--collisions-per-particle",
        "50",
        "--quiet",
    ];
    let md = run(&args).ok();
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = run(&with_json).json();
    for name in ["theta", "tau_tr", "tau_rot"] {
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("{name:<8} relaxation time")))
            .unwrap_or_else(|| panic!("no {name} times in {md}"));
        let corr = v[name]["correlation_time"].as_f64().unwrap();
        let shown: f64 = line
            .split("correlation time ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .and_then(|t| t.parse().ok())
            .unwrap();
        assert!((shown / corr - 1.0).abs() < 1e-5, "{line} vs {corr}");
    }
}

/// README: "a `--log` grid lands on the decades it passes". It did on narrow grids only:
/// `sweep --vary mass-ratio --from 1e-4 --to 1e4 --points 9 --log` gave 10.000000000000028 and
/// 100.00000000000023 (exp of the interpolated log is off by ~|ln x| ulp, beyond the 8-ulp snap).
#[test]
fn wide_log_grids_land_on_their_decades() {
    for (from, to, points, step) in [
        (-4, 4, 9, 1),
        (-20, 20, 41, 1),
        (0, 30, 31, 1),
        (-300, 300, 21, 30),
    ] {
        let (f, t) = (format!("1e{from}"), format!("1e{to}"));
        let p = points.to_string();
        let csv = run(&[
            "sweep",
            "--vary",
            "mass-ratio",
            "--from",
            &f,
            "--to",
            &t,
            "--points",
            &p,
            "--log",
        ])
        .ok();
        let xs: Vec<f64> = csv
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(xs.len(), points);
        for (k, x) in xs.iter().enumerate() {
            let want: f64 = format!("1e{}", from + step * k as i32).parse().unwrap();
            assert_eq!(*x, want, "{f}..{t}: row {k}");
        }
    }
    // a mimic --log curve shares the grid
    let csv = run(&[
        "mimic", "--from", "1e-4", "--to", "1e4", "--points", "9", "--log",
    ])
    .ok();
    assert!(
        csv.lines()
            .any(|l| l.starts_with("10.0,") || l.starts_with("10,")),
        "{csv}"
    );
}

/// Flags refused whatever their value said "invalid value 3 for `--galerkin-laguerre`: allowed
/// only with --theory galerkin" (`roughgas sweep ... --galerkin-laguerre 3`), the form newuser18
/// replaced for --alpha11 and the like: "invalid use of `--galerkin-laguerre`: only with ...";
/// likewise --sonine-level without --theory sonine, in hcs, sweep, batch and scene keys.
#[test]
fn theory_flags_refused_whatever_their_value_say_invalid_use() {
    let sweep = [
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "1",
        "--points",
        "3",
    ];
    fn with(sweep: &[&'static str], extra: &[&'static str]) -> Vec<&'static str> {
        let mut a = sweep.to_vec();
        a.extend_from_slice(extra);
        a
    }
    for (args, flag) in [
        (
            with(&sweep, &["--galerkin-laguerre", "3"]),
            "--galerkin-laguerre",
        ),
        (
            with(&sweep, &["--galerkin-decades", "2"]),
            "--galerkin-decades",
        ),
        (
            with(&sweep, &["--sonine-level", "linear"]),
            "--sonine-level",
        ),
        (
            with(
                &sweep,
                &["--theory", "galerkin", "--sonine-level", "linear"],
            ),
            "--sonine-level",
        ),
        (vec!["hcs", "--sonine-level", "linear"], "--sonine-level"),
        (
            vec!["hcs", "--galerkin-spin-nodes", "12"],
            "--galerkin-spin-nodes",
        ),
    ] {
        let err = run(&args).refused(&[flag]);
        assert!(
            err.contains(&format!("invalid use of `{flag}`: only with")),
            "{args:?}: {err}"
        );
        assert!(!err.contains("invalid value"), "{err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "galerkin_laguerre = 4\n[grid]\nalpha = [0.9]\n").unwrap();
    let err = run(&["batch", plan.to_str().unwrap()]).refused(&["galerkin_laguerre"]);
    assert!(err.contains("invalid use of"), "{err}");
    std::fs::write(&plan, "sonine_level = \"linear\"\n[grid]\nalpha = [0.9]\n").unwrap();
    let err = run(&["batch", plan.to_str().unwrap()]).refused(&["sonine_level"]);
    assert!(err.contains("invalid use of"), "{err}");
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, "[theory]\nsonine_level = \"linear\"\n").unwrap();
    let err = run(&["hcs", "--scene", scene.to_str().unwrap()]).refused(&["theory.sonine_level"]);
    assert!(err.contains("invalid use of"), "{err}");
}
