//! Defects found by the newuser21 pass (a demanding user of `md --replicas R --until-stationary`,
//! fig2's runaway packings, the Galerkin certificate's `largest_change_in` and `md
//! --zero-density`), one test each: every test failed on the binary before its fix.

mod common;

use common::cli::{csv_provenance, run};
use roughgas::figures::curves::Curves;
use roughgas::figures::fig2;
use roughgas::figures::plan::fig2_spec_in;
use roughgas::figures::{Quality, Simulators};
use roughgas::model::Dimension;

/// A small tracer box; with 1000 collisions per particle, 2 replicas and a 2 % target it
/// reaches the cap with every ratio stationary but tau_rot's error above the target (3.3 %;
/// at a 10 % target it passes at the cap, the last check since md.md eq. 4.6b:
/// tests/md_check_at_cap.rs), about a CPU-second.
const CAPPED: [&str; 13] = [
    "md",
    "--hosts",
    "300",
    "--impurities",
    "30",
    "--collisions-per-particle",
    "1000",
    "--replicas",
    "2",
    "--until-stationary",
    "--target-stderr",
    "0.02",
    "--quiet",
];

/// `md`'s table never said how a run ended (DSMC's says "stopped: cap at N
/// collisions/particle"): `md ... --replicas 2 --until-stationary` that reached its cap with
/// every ratio stationary printed "stationary: NO" and no reason at all. It prints the JSON's
/// `stopped` and length (of each replica) and, for a capped --until-stationary run, why NO.
#[test]
fn md_table_says_how_the_run_stopped_and_why_a_capped_run_is_not_stationary() {
    let v = run(&[&CAPPED[..], &["--json"]].concat()).json();
    assert_eq!(v["stopped"], "cap");
    assert_eq!(v["stationary"], false);
    for k in ["theta", "tau_tr", "tau_rot"] {
        // the case the table left unexplained: no ratio gives a reason
        assert_eq!(v[k]["stationary"], true, "{k}: {}", v[k]);
    }
    let out = run(&CAPPED).ok();
    assert!(
        out.contains("stopped: cap at 1000 collisions/particle (each of the 2 replicas)"),
        "{out}"
    );
    let tail = out.split("stationary: NO").nth(1).expect("stationary: NO");
    assert!(
        tail.contains("reached the cap (--collisions-per-particle 1000) before an --until-stationary check passed"),
        "{out}"
    );
    // stopped by the pooled verdict: the length of every replica (lockstep, md.md eq. 6.1a)
    let args = [
        "md",
        "--hosts",
        "300",
        "--impurities",
        "30",
        "--collisions-per-particle",
        "3000",
        "--replicas",
        "3",
        "--until-stationary",
        "--target-stderr",
        "0.05",
        "--seed",
        "4",
        "--quiet",
    ];
    let v = run(&[&args[..], &["--json"]].concat()).json();
    assert_eq!(v["stopped"], "stationary");
    let cpp = v["collisions_per_particle"].as_f64().unwrap();
    let out = run(&args).ok();
    let want = format!(
        "stopped: stationary at {} collisions/particle (each of the 3 replicas)",
        roughgas::io::format::sig(cpp, 6)
    );
    assert!(out.contains(&want), "{want} not in {out}");
    assert!(out.contains("stationary: yes"), "{out}");
    // one trajectory of fixed length
    let out = run(&[
        "md",
        "--hosts",
        "200",
        "--impurities",
        "4",
        "--collisions-per-particle",
        "10",
        "--quiet",
    ])
    .ok();
    assert!(
        out.contains("stopped: cap at 10 collisions/particle\n"),
        "{out}"
    );
}

/// `md --replicas 2 --checkpoint c` (also --resume, --series, and a scene's `md.replicas = 2`
/// with --series) said "--replicas above 1 does not take --checkpoint, --resume or --series":
/// all three, whichever was given, and `--replicas` when the scene set it. The refusal names
/// the flag given, the replicas and where they may come from; nothing is written.
#[test]
fn md_replicas_refusals_name_the_flag_given() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("c.ckpt");
    let series = dir.path().join("s.csv");
    let scene = dir.path().join("s.toml");
    let (ck_s, series_s, scene_s) = (
        ck.to_str().unwrap(),
        series.to_str().unwrap(),
        scene.to_str().unwrap(),
    );
    let small = [
        "md",
        "--hosts",
        "200",
        "--impurities",
        "4",
        "--collisions-per-particle",
        "5",
        "--quiet",
    ];
    for (extra, flag, others) in [
        (
            vec!["--replicas", "2", "--checkpoint", ck_s],
            "--checkpoint",
            ["--resume", "--series"],
        ),
        (
            vec![
                "--replicas",
                "2",
                "--series",
                series_s,
                "--until-stationary",
            ],
            "--series",
            ["--checkpoint", "--resume"],
        ),
    ] {
        let err = run(&[&small[..], &extra[..]].concat())
            .refused(&[&format!("invalid use of `{flag}`"), "replicas = 2"]);
        for o in others {
            assert!(!err.contains(o), "{flag}: names {o}: {err}");
        }
        assert!(
            !ck.exists() && !series.exists(),
            "{flag}: a file was written"
        );
    }
    // a real checkpoint resumed with two replicas
    run(&[&small[..], &["--checkpoint", ck_s]].concat()).ok();
    let err = run(&[
        "md",
        "--resume",
        ck_s,
        "--collisions-per-particle",
        "10",
        "--replicas",
        "2",
    ])
    .refused(&["invalid use of `--resume`", "replicas = 2"]);
    assert!(!err.contains("--series"), "{err}");
    // the scene's replicas: the message says where they may come from
    std::fs::write(
        &scene,
        "[md]\nreplicas = 2\nhosts = 200\nimpurities = 4\ncollisions_per_particle = 5\n",
    )
    .unwrap();
    run(&["md", "--scene", scene_s, "--series", series_s]).refused(&[
        "invalid use of `--series`",
        "replicas = 2",
        "md.replicas",
    ]);
    assert!(!series.exists());
}

/// `md --zero-density 0.005 --replicas 2 --until-stationary` whose run at 0.02 reached the cap
/// ("stopped": "cap", "stationary": false in its JSON) printed "stationary: yes" and
/// `"zero_density": {"stationary": true}`, and rounded the other run's 733.5 collisions per
/// particle to 734. The extrapolation is not stationary when a run is not; the table says why
/// and each run's length and end.
#[test]
fn md_zero_density_is_not_stationary_when_a_run_was_capped() {
    let args = [&CAPPED[..], &["--zero-density", "0.005"]].concat();
    let v = run(&[&args[..], &["--json"]].concat()).json();
    let runs = v["runs"].as_array().unwrap();
    let capped: Vec<bool> = runs.iter().map(|r| r["stopped"] == "cap").collect();
    assert!(capped.iter().any(|&c| c), "no run was capped: {runs:?}");
    let all_runs = runs.iter().all(|r| r["stationary"] == true);
    assert_eq!(
        v["zero_density"]["stationary"], all_runs,
        "{}",
        v["zero_density"]
    );
    assert_eq!(v["zero_density"]["stationary"], false);
    let out = run(&args).ok();
    assert!(out.contains("stationary: NO"), "{out}");
    for (r, c) in runs.iter().zip(&capped) {
        let len = roughgas::io::format::sig(r["collisions_per_particle"].as_f64().unwrap(), 6);
        let stopped = r["stopped"].as_str().unwrap();
        assert!(
            out.contains(&format!("{len} ({stopped})")),
            "{len} ({stopped}) not in {out}"
        );
        let why = format!(
            "packing {}: reached the cap (--collisions-per-particle 1000)",
            r["packing"]
        );
        assert_eq!(out.contains(&why), *c, "{why}: {out}");
    }
}

/// The sweep CSV (and so Python's sweep) carried the Galerkin certificate as
/// `galerkin_status,galerkin_change` without the quantity that change is of, which `hcs
/// --json` gives as `largest_change_in`: column `galerkin_change_in`, equal to hcs's at each
/// point (and the quantity whose relative change between the rungs is `galerkin_change`).
#[test]
fn sweep_galerkin_csv_names_the_quantity_that_changed_most() {
    let csv = run(&[
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "1.4",
        "--to",
        "1.6",
        "--points",
        "3",
        "--theory",
        "galerkin",
        "--mass-law",
        "equal-density",
        "--quiet",
    ])
    .ok();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("no {n}: {header:?}"))
    };
    let (s, m, ch, chin) = (
        col("size_ratio"),
        col("mass_ratio"),
        col("galerkin_change"),
        col("galerkin_change_in"),
    );
    let mut n = 0;
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let h = run(&[
            "hcs",
            "--theory",
            "galerkin",
            "--json",
            "--size-ratio",
            f[s],
            "--mass-ratio",
            f[m],
        ])
        .json();
        let cert = &h["convergence"]["certificate"];
        assert_eq!(f[chin], cert["largest_change_in"].as_str().unwrap(), "{l}");
        let change: f64 = f[ch].parse().unwrap();
        assert_eq!(change, cert["last_change"].as_f64().unwrap(), "{l}");
        n += 1;
    }
    assert_eq!(n, 3);
}

/// fig2's CSV provenance gave `md.packings_extrapolated_to_zero` [0.02, 0.005] for every MD
/// point and `md_runaway_packings` {from 1.4, [0.02, 0.001]} as a rule, without saying which
/// points ran at it (fig2a full: the point at 1.5 only; --quick: none, its MD sizes stop at
/// 1.25). It lists them (`md_sizes`), checked against the packings each point asks for.
#[test]
fn fig2_runaway_packings_name_the_md_sizes_they_are_for() {
    let sims = Simulators {
        dsmc: None,
        md: None,
    };
    for (q, want) in [(Quality::Full, vec![1.5]), (Quality::Quick, vec![])] {
        let spec = fig2_spec_in(Dimension::Three, 0.9, q, &sims, false);
        let r = fig2::runaway_json(&spec);
        let sizes: Vec<f64> = r["md_sizes"]
            .as_array()
            .unwrap_or_else(|| panic!("{q:?}: {r}"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(sizes, want, "{q:?}");
        for &s in &spec.md_sizes {
            let low = spec.md_packings_at(s).unwrap().1;
            assert_eq!(sizes.contains(&s), low == 0.001, "{q:?} {s}: {low}");
        }
    }
    let disks = fig2_spec_in(Dimension::Two, 0.9, Quality::Full, &sims, false);
    assert!(fig2::runaway_json(&disks).is_null());
    // what `figure fig2a --quick` writes
    let csv = common::cli::quick_fig2a_csv();
    let p = csv_provenance(&csv);
    let r = &p["settings"]["figure"]["md_runaway_packings"];
    assert_eq!(r["md_sizes"], serde_json::json!([]), "{r}");
    assert_eq!(r["packings"], serde_json::json!([0.02, 0.001]), "{r}");
}

/// README said fig2's "CSV records each point's run length (`collisions_per_particle`)" (with
/// "a cap of 3.2·10⁴ at each packing"), but an MD point's is its two packings' added
/// (plots/data/fig2a.csv at 1.5: 49767): the README, the CSV's record doc and SimPoint's say
/// so; --quick runs fixed lengths, so each MD row is twice the MD settings' length.
#[test]
fn fig2_md_run_length_is_its_two_packings_added() {
    let csv = common::cli::quick_fig2a_csv();
    let p = csv_provenance(&csv);
    let each = p["settings"]["md"]["collisions_per_particle"]
        .as_f64()
        .unwrap();
    let mut rows = 0;
    for l in csv
        .lines()
        .filter(|l| l.contains(",MD,collisions_per_particle,"))
    {
        let v: f64 = l.split(',').nth(3).unwrap().parse().unwrap();
        assert_eq!(v, 2.0 * each, "{l}");
        rows += 1;
    }
    assert_eq!(rows, 3);
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        readme.contains("an MD point's\nboth its two packings' added"),
        "README does not say an MD point's run length is its two packings' added"
    );
}

/// fig2b's legend said "Galerkin theory: 21 sizes not converged (galerkin.md eq. 6.1), left out,
/// σ1/σ2 1.82 to 3.00", which reads as the whole range left out, though the certified sizes
/// 1.88 to 2.49 between are drawn. The note lists the runs left out (with their counts), or,
/// with more than three, says how many of the sizes between.
#[test]
fn fig2_galerkin_note_says_which_sizes_are_left_out() {
    // fig2b's pattern: 1.80 certified, 1.82-1.86 not (3), 1.88-2.49 certified, 2.51-3.00 not (18)
    let mut sizes = vec![1.80, 1.82, 1.84, 1.86];
    sizes.extend((0..31).map(|k| 1.88 + 0.02 * k as f64));
    sizes.extend((0..18).map(|k| 2.51 + (3.0 - 2.51) * k as f64 / 17.0));
    let ok = |s: f64| !((1.81..1.87).contains(&s) || s > 2.50);
    let note = |data: &Curves| -> Vec<String> {
        let f = fig2::figure(data, 0.7, "fig2b");
        f.panels[0]
            .series
            .iter()
            .map(|s| s.label.clone())
            .filter(|l| l.starts_with("Galerkin theory:"))
            .collect()
    };
    let curves = |certified: &dyn Fn(usize, f64) -> bool| {
        let mut d = Curves::new("size_ratio");
        for (i, &s) in sizes.iter().enumerate() {
            for q in ["tau_tr", "tau_rot"] {
                d.theory(s, q, Some(1.0 + s));
                d.galerkin(s, q, Some(1.0 + s), certified(i, s));
            }
        }
        d
    };
    let got = note(&curves(&|_, s| ok(s)));
    assert_eq!(
        got,
        ["Galerkin theory: 21 sizes not converged (galerkin.md eq. 6.1), left out: σ1/σ2 1.82 to 1.86 (3) and 2.51 to 3.00 (18)"],
    );
    // one run: its ends (fig2a's "2.70 to 3.00")
    let got = note(&curves(&|_, s| s < 2.7));
    let n = sizes.iter().filter(|&&s| s >= 2.7).count();
    assert_eq!(
        got,
        [format!("Galerkin theory: {n} sizes not converged (galerkin.md eq. 6.1), left out: σ1/σ2 2.71 to 3.00")]
    );
    // many runs: how many of the sizes between
    let got = note(&curves(&|i, s| s < 1.87 || i % 3 != 0));
    assert_eq!(got.len(), 1);
    assert!(
        got[0].contains(" of the ") && got[0].contains(" sizes between σ1/σ2 "),
        "{got:?}"
    );
    // none left out: no note
    assert!(note(&curves(&|_, _| true)).is_empty());
}

/// `md --dimension 2 --zero-density 0.005` headed its table "tracer MD at packings 0.02 and
/// 0.005": nothing said disks, where the single run's header says "MD (tracer impurities,
/// disks)".
#[test]
fn md_zero_density_table_names_the_disks() {
    let out = common::cli::small_md_zero_density(&["--dimension", "2"]).ok();
    assert!(
        out.starts_with("tracer MD (disks) at packings 0.02 and 0.005"),
        "{out}"
    );
    let out = common::cli::small_md_zero_density(&[]).ok();
    assert!(
        out.starts_with("tracer MD at packings 0.02 and 0.005"),
        "{out}"
    );
}
