//! `roughgas batch` / `roughgas merge` end to end: results equal the library's, resume after a
//! torn line, shards + merge equal one full run, and SIGINT stops cleanly with finished lines intact.

use roughgas::scene::Scene;
use roughgas::theory::host_hcs;
use serde_json::Value;
use std::collections::{BTreeMap, HashSet};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::cli::{output, roughgas as bin, shell};

const PLAN: &str = r#"
mass_law = "equal-density"
[grid]
alpha = [1.0, 0.9, 0.7]
beta = [-1.0, 0.0, 1.0]
size_ratio = [0.5, 1.0, 2.0]
"#;

fn lines(p: &Path) -> Vec<Value> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// stderr of a successful run (the progress and summary lines), checked for panics.
fn run_ok(c: &mut Command) -> String {
    let r = output(c);
    let err = r.stderr.clone();
    r.ok();
    assert!(!err.contains("panicked"));
    err
}

/// key -> result (everything but the wall time, which differs between runs).
fn results(v: &[Value]) -> BTreeMap<String, (u64, Value)> {
    v.iter()
        .map(|l| {
            (
                l["key"].as_str().unwrap().to_string(),
                (l["index"].as_u64().unwrap(), l["result"].clone()),
            )
        })
        .collect()
}

#[test]
fn every_line_reproduces_from_its_own_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, PLAN).unwrap();
    run_ok(bin().arg("batch").arg(&plan).arg("--quiet"));
    let out = lines(&dir.path().join("p.jsonl"));
    assert_eq!(out.len(), 27);
    // serde_json's default float parsing may be one ulp off: compare to 1e-15 relative.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * a.abs().max(b.abs());
    let (mut equipartition, mut identical) = (0, 0);
    for l in &out {
        assert_eq!(l["status"], "ok");
        // Independent route: the scene text in the provenance, parsed and solved again.
        let scene = Scene::parse(l["provenance"]["scene"].as_str().unwrap(), "prov").unwrap();
        let p = scene.problem;
        assert_eq!(
            p.mass_ratio(),
            p.size_ratio().powi(3),
            "equal-density mass law"
        );
        let h = host_hcs(&p);
        // (zeta below round-off of the collision frequency is printed as 0: issue 21)
        assert!(close(
            l["result"]["host"]["zeta"].as_f64().unwrap(),
            roughgas::hcs_report::shown_zeta(h.zeta())
        ));
        assert_eq!(
            l["result"]["host"]["theta"].as_f64().is_some(),
            h.theta().is_some()
        );
        assert_eq!(l["point"]["alpha"].as_f64().unwrap(), p.pair22.alpha);
        if p.pair22.alpha == 1.0 && p.pair22.beta == 1.0 {
            // Elastic, perfectly rough: equipartition, no cooling.
            assert!((h.theta().unwrap() - 1.0).abs() < 1e-12);
            assert!(l["result"]["host"]["zeta"].as_f64().unwrap().abs() < 1e-12);
            equipartition += 1;
        }
        if p.size_ratio() == 1.0 && p.pair22.beta > -1.0 {
            // Impurity identical to the host: every ratio 1 (to rounding).
            let imp = &l["result"]["impurity"];
            assert_eq!(imp["status"], "hcs", "{imp}");
            assert!(
                (imp["tau_tr"].as_f64().unwrap() - 1.0).abs() < 1e-9,
                "{imp}"
            );
            assert!(
                (imp["tau_rot"].as_f64().unwrap() - 1.0).abs() < 1e-9,
                "{imp}"
            );
            identical += 1;
        }
        let reproduce = l["provenance"]["reproduce"].as_str().unwrap();
        assert!(
            reproduce.ends_with("| roughgas hcs --scene - --json"),
            "{reproduce}"
        );
        assert_eq!(l["provenance"]["version"], env!("CARGO_PKG_VERSION"));
    }
    assert_eq!(equipartition, 3, "three size ratios at alpha = 1, beta = 1");
    assert_eq!(identical, 6, "size ratio 1 at beta = 0 and 1, three alphas");
    // The reproduce line, run by a shell, prints the same result (the theory is deterministic).
    let here = std::env::current_dir().unwrap();
    for l in out.iter().step_by(4) {
        let line = l["provenance"]["reproduce"].as_str().unwrap();
        let mut again = shell(line, &here).json();
        assert_eq!(again["provenance"]["scene"], l["provenance"]["scene"]);
        again.as_object_mut().unwrap().remove("provenance");
        assert_eq!(again, l["result"], "reproduced result differs");
    }
}

#[test]
fn resume_after_a_torn_line_skips_finished_points_and_completes_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, PLAN).unwrap();
    let out = dir.path().join("r.jsonl");
    run_ok(
        bin()
            .arg("batch")
            .arg(&plan)
            .arg("--out")
            .arg(&out)
            .arg("--quiet"),
    );
    let full = results(&lines(&out));
    // Simulate a crash: keep 10 complete lines and half of the 11th.
    let text = std::fs::read_to_string(&out).unwrap();
    let kept: Vec<&str> = text.lines().take(11).collect();
    let torn = format!(
        "{}\n{}",
        kept[..10].join("\n"),
        &kept[10][..kept[10].len() / 2]
    );
    std::fs::write(&out, torn).unwrap();
    let err = run_ok(bin().arg("batch").arg(&plan).arg("--out").arg(&out));
    assert!(
        err.contains("10 already in") && err.contains("17 to run"),
        "{err}"
    );
    let after = lines(&out);
    assert_eq!(after.len(), 27, "no duplicate and no torn fragment left");
    assert_eq!(results(&after), full, "same numbers after resume");
    // Third run: nothing to do, file untouched.
    let before = std::fs::read(&out).unwrap();
    let err = run_ok(bin().arg("batch").arg(&plan).arg("--out").arg(&out));
    assert!(err.contains("0 to run"), "{err}");
    assert_eq!(std::fs::read(&out).unwrap(), before);
}

#[test]
fn shards_then_merge_equal_one_full_run() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, PLAN).unwrap();
    let full = dir.path().join("full.jsonl");
    run_ok(bin().arg("batch").arg(&plan).arg("--out").arg(&full).args([
        "--quiet",
        "--threads",
        "2",
    ]));
    let mut shard_files = Vec::new();
    let mut seen = HashSet::new();
    for k in 0..4 {
        run_ok(
            bin()
                .arg("batch")
                .arg(&plan)
                .args(["--quiet", "--shard", &format!("{k}/4")]),
        );
        let f = dir.path().join(format!("p.shard-{k}-of-4.jsonl"));
        for l in lines(&f) {
            assert_eq!(
                l["index"].as_u64().unwrap() % 4,
                k,
                "shard holds only its points"
            );
            assert!(
                seen.insert(l["key"].as_str().unwrap().to_string()),
                "shards overlap"
            );
        }
        shard_files.push(f);
    }
    let merged = dir.path().join("merged.jsonl");
    // Merging a shard twice must not duplicate its points.
    run_ok(
        bin()
            .arg("merge")
            .arg(&merged)
            .args(&shard_files)
            .arg(&shard_files[0]),
    );
    let m = lines(&merged);
    assert_eq!(results(&m), results(&lines(&full)));
    let idx: Vec<u64> = m.iter().map(|l| l["index"].as_u64().unwrap()).collect();
    assert_eq!(
        idx,
        (0..27).collect::<Vec<_>>(),
        "merged output sorted by plan index"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        2 + 4 + 1,
        "no temporary file left"
    );
}

#[test]
fn sigint_stops_at_the_next_point_and_rerun_completes() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, PLAN).unwrap();
    let out = dir.path().join("i.jsonl");
    let child = bin()
        .arg("batch")
        .arg(&plan)
        .arg("--out")
        .arg(&out)
        .args(["--threads", "1", "--test-delay-ms", "100"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for two finished lines, then interrupt.
    let t0 = Instant::now();
    while std::fs::read_to_string(&out).map_or(0, |t| t.lines().count()) < 2 {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "batch did not start"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    common::interrupt::sigint(&child, 1);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("interrupted") && err.contains("rerun the same command"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.ends_with('\n'), "last line complete");
    let done = lines(&out).len();
    assert!((2..27).contains(&done), "stopped early: {done} lines");
    run_ok(
        bin()
            .arg("batch")
            .arg(&plan)
            .arg("--out")
            .arg(&out)
            .arg("--quiet"),
    );
    let all = lines(&out);
    assert_eq!(all.len(), 27);
    assert_eq!(
        all.iter()
            .map(|l| l["key"].as_str().unwrap())
            .collect::<HashSet<_>>()
            .len(),
        27
    );
}

/// DSMC and MD points: every line reproduces bit for bit from its provenance line (same seed,
/// same numbers) and a rerun skips them.
#[test]
fn simulation_points_reproduce_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("sim.toml");
    std::fs::write(
        &plan,
        "methods = [\"dsmc\", \"md\"]\n[base.dsmc]\nhosts = 300\nimpurities = 100\ncollisions_per_particle = 10\nreplicas = 2\n\
         [base.md]\nhosts = 300\nimpurities = 3\ncollisions_per_particle = 10\n[grid]\nsize_ratio = [1.0, 1.5]\n",
    )
    .unwrap();
    let out = dir.path().join("sim.jsonl");
    let o = bin()
        .arg("batch")
        .arg(&plan)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let got = lines(&out);
    assert_eq!(got.len(), 4);
    let here = std::env::current_dir().unwrap();
    for l in &got {
        assert_eq!(l["status"], "ok", "{l}");
        let line = l["provenance"]["reproduce"].as_str().unwrap();
        let again = shell(line, &here).json();
        for k in ["tau_tr", "tau_rot", "theta"] {
            assert_eq!(
                again[k]["mean"], l["result"][k]["mean"],
                "{} {k} differs on rerun",
                l["method"]
            );
        }
    }
    let err = run_ok(bin().arg("batch").arg(&plan).arg("--out").arg(&out));
    assert!(err.contains("0 to run"), "{err}");
}

/// A changed plan rerun into the same `--out` is refused (exit 2, naming --out) when the output
/// holds points the new plan does not have; a plan that only grows reuses the finished points
/// and says so. Every line records its plan's hash.
#[test]
fn changed_plan_into_the_same_output_is_refused_or_reuses_only_its_own_points() {
    let dir = tempfile::tempdir().unwrap();
    let (plan, out) = (dir.path().join("p.toml"), dir.path().join("o.jsonl"));
    std::fs::write(&plan, "[grid]\nalpha = [0.9, 0.8]\n").unwrap();
    run_ok(
        bin()
            .arg("batch")
            .arg(&plan)
            .arg("--out")
            .arg(&out)
            .arg("--quiet"),
    );
    let first = lines(&out);
    assert_eq!(first.len(), 2);
    let hash = first[0]["plan"].as_str().unwrap().to_string();
    assert!(hash.starts_with("plan-") && first.iter().all(|l| l["plan"] == hash.as_str()));
    // a different plan: refused, the output unchanged
    std::fs::write(&plan, "[grid]\nalpha = [0.7]\n").unwrap();
    let o = bin()
        .arg("batch")
        .arg(&plan)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--out") && err.contains("not in this plan"),
        "{err}"
    );
    assert_eq!(lines(&out), first);
    // the plan grown by one point: the two finished points are kept, one runs
    std::fs::write(&plan, "[grid]\nalpha = [0.9, 0.8, 0.7]\n").unwrap();
    let err = run_ok(bin().arg("batch").arg(&plan).arg("--out").arg(&out));
    assert!(err.contains("another version of this plan"), "{err}");
    assert_eq!(lines(&out).len(), 3);
}

/// `merge` warns when its inputs come from different plans, and refuses an input that is not
/// a batch output (e.g. the plan itself) or inputs without any result line (exit 2, no file).
#[test]
fn merge_warns_on_mixed_plans_and_refuses_non_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("a.toml"), "[grid]\nalpha = [0.9]\n").unwrap();
    std::fs::write(d.join("b.toml"), "[grid]\nalpha = [0.8]\n").unwrap();
    for p in ["a", "b"] {
        run_ok(
            bin()
                .arg("batch")
                .arg(d.join(format!("{p}.toml")))
                .arg("--quiet"),
        );
    }
    let err = run_ok(
        bin()
            .arg("merge")
            .arg(d.join("m.jsonl"))
            .arg(d.join("a.jsonl"))
            .arg(d.join("b.jsonl")),
    );
    assert!(err.contains("2 different plans"), "{err}");
    for input in ["a.toml", "empty.jsonl"] {
        std::fs::write(d.join("empty.jsonl"), "").unwrap();
        let o = bin()
            .arg("merge")
            .arg(d.join("x.jsonl"))
            .arg(d.join(input))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{input}: {err}");
        assert!(
            err.contains(input) || err.contains("nothing to merge"),
            "{err}"
        );
        assert!(!d.join("x.jsonl").exists());
    }
}

/// `theory = "sonine"`: every theory line is `hcs --theory sonine --json` for its point, bit for
/// bit (run through the line's own reproduce command), carries `"theory": "sonine"` and the
/// cumulants; the identical impurity has ratios 1 and the host's cumulants (sonine.md eq. 6.2).
#[test]
fn sonine_plan_lines_are_hcs_theory_sonine_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("s.toml");
    std::fs::write(
        &plan,
        "theory = \"sonine\"\nmass_law = \"equal-density\"\n[grid]\nalpha = [0.9]\nsize_ratio = [0.5, 1.0]\n",
    )
    .unwrap();
    run_ok(bin().arg("batch").arg(&plan).arg("--quiet"));
    let out = lines(&dir.path().join("s.jsonl"));
    assert_eq!(out.len(), 2);
    let here = std::env::current_dir().unwrap();
    for l in &out {
        assert_eq!(l["status"], "ok", "{l}");
        assert_eq!(l["theory"], "sonine");
        let r = &l["result"];
        assert_eq!(r["theory"], "sonine");
        assert_eq!(r["sonine_level"], "quadratic");
        let reproduce = l["provenance"]["reproduce"].as_str().unwrap();
        assert!(
            reproduce.contains("[theory]\\nname = \"sonine\"\\nsonine_level = \"quadratic\"")
                && reproduce.ends_with("--json"),
            "{reproduce}"
        );
        let mut again = shell(reproduce, &here).json();
        again.as_object_mut().unwrap().remove("provenance");
        assert_eq!(
            &again, r,
            "batch sonine result = hcs --theory sonine --json"
        );
        let s = l["point"]["size_ratio"].as_f64().unwrap();
        let imp = &r["impurity"];
        assert_eq!(imp["status"], "hcs", "{imp}");
        let (tt, tr) = (
            imp["tau_tr"].as_f64().unwrap(),
            imp["tau_rot"].as_f64().unwrap(),
        );
        if s == 1.0 {
            assert!(
                (tt - 1.0).abs() < 1e-10 && (tr - 1.0).abs() < 1e-10,
                "{imp}"
            );
            for k in ["a20", "a02", "a11", "b"] {
                let (h, i) = (
                    r["cumulants"]["host"][k].as_f64().unwrap(),
                    r["cumulants"]["impurity"][k].as_f64().unwrap(),
                );
                assert!((h - i).abs() < 1e-10, "{k}: host {h} impurity {i}");
            }
        } else {
            // the Sonine tau_rot at S = 0.5 is 8 % below the Maxwellian one (sonine.md §8)
            let mx = r["maxwellian"]["impurity"]["tau_rot"].as_f64().unwrap();
            assert!(tr < 0.95 * mx, "sonine {tr} vs maxwellian {mx}");
        }
    }
}

/// A changed theory is a changed plan: `--theory sonine` into an output of the Maxwellian plan
/// is refused (exit 2, naming --out); a level without the Sonine theory is exit 2.
#[test]
fn changed_theory_is_a_changed_plan() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "[grid]\nalpha = [0.9]\n").unwrap();
    run_ok(bin().arg("batch").arg(&plan).arg("--quiet"));
    let first = lines(&dir.path().join("p.jsonl"));
    assert_eq!(first[0]["theory"], "maxwellian");
    assert!(first[0]["result"].get("cumulants").is_none());
    output(
        bin()
            .arg("batch")
            .arg(&plan)
            .args(["--quiet", "--theory", "sonine"]),
    )
    .refused(&["--out"]);
    output(
        bin()
            .arg("batch")
            .arg(&plan)
            .args(["--quiet", "--sonine-level", "linear"]),
    )
    .refused(&["--sonine-level"]);
    // the level chosen on the command line reaches the result
    let out2 = dir.path().join("l1.jsonl");
    run_ok(
        bin()
            .arg("batch")
            .arg(&plan)
            .args([
                "--quiet",
                "--theory",
                "sonine",
                "--sonine-level",
                "linear",
                "--out",
            ])
            .arg(&out2),
    );
    let l = lines(&out2);
    assert_eq!(l[0]["result"]["sonine_level"], "linear");
    assert_ne!(l[0]["key"], first[0]["key"]);
}

/// A plan's `scene = "..."` that does not exist is named as the plan key, not as a `--scene`
/// flag the user never gave (it said `--scene nonexist.toml: No such file or directory`).
#[test]
fn missing_plan_scene_names_the_plan_key() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "scene = \"nonexist.toml\"\n").unwrap();
    let out = dir.path().join("p.jsonl");
    let err = output(
        bin()
            .arg("batch")
            .arg(&plan)
            .arg("--out")
            .arg(&out)
            .arg("--quiet"),
    )
    .refused(&["p.toml", "`scene`", "nonexist.toml"]);
    assert!(!err.contains("--scene"), "{err}");
    assert!(!out.exists());
}

/// A mixture dsmc/md point is refused naming its key as written: `point[0].physics.concentration`
/// (it said ``for `p.toml: point[0]. physics.concentration` ``, the file inside the key).
#[test]
fn mixture_simulation_point_names_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(
        &plan,
        "[[point]]\nmethod = \"dsmc\"\nphysics = { concentration = 0.5 }\n",
    )
    .unwrap();
    let err = output(bin().arg("batch").arg(&plan).arg("--quiet"))
        .refused(&["p.toml: ", "`point[0].physics.concentration`"]);
    assert!(!err.contains("`p.toml"), "{err}");
    std::fs::write(
        &plan,
        "methods = [\"md\"]\n[base.physics]\nconcentration = 0.5\n",
    )
    .unwrap();
    output(bin().arg("batch").arg(&plan).arg("--quiet")).refused(&["`base.physics.concentration`"]);
}

/// The opening line names a shard only when there is one (it said "shard 0/1" without
/// `--shard`).
#[test]
fn opening_line_names_a_shard_only_with_shard() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    std::fs::write(&plan, "[grid]\nalpha = [0.9, 0.8, 0.7]\n").unwrap();
    let err = run_ok(bin().arg("batch").arg(&plan));
    let first = err.lines().next().unwrap();
    assert!(first.starts_with("batch: 3 points, 0 already in "), "{err}");
    assert!(!err.contains("shard"), "{err}");
    let err = run_ok(bin().arg("batch").arg(&plan).args(["--shard", "1/2"]));
    assert!(
        err.lines()
            .next()
            .unwrap()
            .starts_with("batch: 1 point in shard 1/2, 0 already in "),
        "{err}"
    );
}

/// merge replaces OUT, but not a file that is not a batch output: `merge p.toml
/// p.shard-0-of-2.jsonl` overwrote the plan with JSON lines. An existing batch output as OUT
/// (the README's merge run again) is still replaced.
#[test]
fn merge_refuses_to_overwrite_a_file_that_is_not_a_batch_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let plan_text = "[grid]\nalpha = [0.9, 0.8]\n";
    std::fs::write(d.join("p.toml"), plan_text).unwrap();
    for k in 0..2 {
        run_ok(bin().arg("batch").arg(d.join("p.toml")).args([
            "--quiet",
            "--shard",
            &format!("{k}/2"),
        ]));
    }
    let shard = d.join("p.shard-0-of-2.jsonl");
    output(bin().arg("merge").arg(d.join("p.toml")).arg(&shard)).refused(&["p.toml", "OUT"]);
    assert_eq!(
        std::fs::read_to_string(d.join("p.toml")).unwrap(),
        plan_text
    );
    let merged = d.join("all.jsonl");
    run_ok(bin().arg("merge").arg(&merged).arg(&shard));
    assert_eq!(lines(&merged).len(), 1);
    run_ok(
        bin()
            .arg("merge")
            .arg(&merged)
            .arg(&shard)
            .arg(d.join("p.shard-1-of-2.jsonl")),
    );
    assert_eq!(lines(&merged).len(), 2);
}

/// The output is never the plan itself: `batch q.toml --out q.toml` appended JSON lines to the
/// plan (exit 0), and a plan's `output` naming the plan did the same.
#[test]
fn output_that_is_the_plan_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("q.toml");
    let text = "[grid]\nalpha = [0.9, 0.8]\n";
    std::fs::write(&plan, text).unwrap();
    output(
        bin()
            .current_dir(dir.path())
            .args(["batch", "q.toml", "--quiet", "--out", "./q.toml"]),
    )
    .refused(&["q.toml", "--out", "the plan file itself"]);
    assert_eq!(std::fs::read_to_string(&plan).unwrap(), text);
    let text = "output = \"q.toml\"\n[grid]\nalpha = [0.9, 0.8]\n";
    std::fs::write(&plan, text).unwrap();
    output(bin().arg("batch").arg(&plan).arg("--quiet")).refused(&["`output`"]);
    assert_eq!(std::fs::read_to_string(&plan).unwrap(), text);
}
