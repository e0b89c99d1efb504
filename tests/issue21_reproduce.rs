//! Issue 21 item 2: the `provenance.reproduce` line of every theory command and mode reruns the
//! same computation. Each case runs the command, runs its reproduce line in `sh` (with this
//! build's `roughgas` first on PATH) and compares the results: the whole JSON document
//! (provenance included: the rerun's provenance must be the same record) or every CSV line.
//! On main, the mixture `hcs` reproduced the tracer limit (tau_tr 1.0 instead of 0.9744), the
//! Sonine `hcs` the Maxwellian theory, and `mimic --concentration` the tracer.

use serde_json::Value;
mod common;

fn run(args: &[&str]) -> String {
    common::cli::run(args).ok()
}

/// Run a reproduce line in `sh` with this build's binary as `roughgas`.
fn rerun(line: &str) -> String {
    common::cli::shell(line, &std::env::current_dir().unwrap()).ok()
}

fn reproduce_of(doc: &Value) -> String {
    doc["provenance"]["reproduce"]
        .as_str()
        .expect("provenance.reproduce")
        .to_string()
}

/// A JSON command: its reproduce line gives the same document.
fn json_case(args: &[&str]) -> Value {
    let doc: Value = serde_json::from_str(&run(args)).unwrap();
    let again: Value = serde_json::from_str(&rerun(&reproduce_of(&doc))).unwrap();
    assert_eq!(doc, again, "{args:?}");
    doc
}

/// A CSV command: its reproduce line (in the first line's provenance) gives the same lines.
fn csv_case(args: &[&str]) -> String {
    let text = run(args);
    let first = text.lines().next().unwrap();
    let prov: Value = serde_json::from_str(
        first
            .strip_prefix("# provenance: ")
            .expect("provenance line"),
    )
    .unwrap();
    let again = rerun(prov["reproduce"].as_str().expect("reproduce"));
    assert_eq!(text, again, "{args:?}");
    text
}

#[test]
fn hcs_tracer_mixture_and_sonine_reproduce_themselves() {
    let d = json_case(&["hcs", "--alpha", "0.8", "--size-ratio", "1.5", "--json"]);
    assert_eq!(d["impurity"]["status"], "hcs");
    // the case: the mixture at x1 = 0.3 with alpha11 = 0.8 (tau_tr 0.9744, not 1)
    let d = json_case(&[
        "hcs",
        "--concentration",
        "0.3",
        "--alpha11",
        "0.8",
        "--json",
    ]);
    let tt = d["impurity"]["tau_tr"].as_f64().unwrap();
    assert!((tt - 0.9744).abs() < 1e-4, "{tt}");
    assert_eq!(d["concentration"], 0.3);
    let d = json_case(&[
        "hcs",
        "--theory",
        "sonine",
        "--sonine-level",
        "linear",
        "--json",
    ]);
    assert_eq!(d["theory"], "sonine");
    assert_eq!(d["sonine_level"], "linear");
    let d = json_case(&["hcs", "--theory", "sonine", "--beta", "0.3", "--json"]);
    assert_eq!(d["sonine_level"], "quadratic");
}

#[test]
fn sweeps_of_every_kind_reproduce_themselves() {
    csv_case(&[
        "sweep", "--vary", "alpha", "--from", "0.6", "--to", "1", "--points", "5",
    ]);
    let t = csv_case(&[
        "sweep",
        "--vary",
        "alpha",
        "--from",
        "0.6",
        "--to",
        "1",
        "--points",
        "5",
        "--concentration",
        "0.3",
        "--alpha11",
        "0.7",
    ]);
    assert!(t.lines().nth(1).unwrap().ends_with(",theta1,concentration"));
    csv_case(&[
        "sweep",
        "--vary",
        "concentration",
        "--from",
        "0.1",
        "--to",
        "0.9",
        "--points",
        "5",
    ]);
    csv_case(&[
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "2",
        "--points",
        "4",
        "--log",
        "--mass-law",
        "equal-density",
    ]);
    csv_case(&[
        "sweep",
        "--vary",
        "alpha",
        "--from",
        "0.7",
        "--to",
        "0.9",
        "--points",
        "3",
        "--theory",
        "sonine",
        "--sonine-level",
        "linear",
    ]);
}

#[test]
fn mimic_tracer_mixture_and_curves_reproduce_themselves() {
    let d = json_case(&["mimic", "--size-ratio", "2", "--json"]);
    assert_eq!(d["status"], "solved");
    let d = json_case(&[
        "mimic",
        "--size-ratio",
        "2",
        "--concentration",
        "0.5",
        "--json",
    ]);
    assert_eq!(d["concentration"], 0.5);
    json_case(&[
        "mimic",
        "--size-ratio",
        "1.5",
        "--concentration",
        "0.3",
        "--alpha11",
        "0.7",
        "--json",
    ]);
    csv_case(&[
        "mimic",
        "--from",
        "0.5",
        "--to",
        "2",
        "--points",
        "4",
        "--concentration",
        "0.2",
    ]);
    csv_case(&[
        "mimic", "--from", "0.5", "--to", "2", "--points", "3", "--log",
    ]);
}

/// A scene file with the mixture keys and `[theory]` gives what the flags give, and its
/// reproduce line reruns it.
#[test]
fn scenes_with_mixture_keys_and_theory_match_the_flags() {
    let dir = tempfile::tempdir().unwrap();
    let mix = dir.path().join("mix.toml");
    std::fs::write(
        &mix,
        "[physics]\nalpha = 0.8\nconcentration = 0.3\nalpha11 = 0.7\n",
    )
    .unwrap();
    let m = mix.to_str().unwrap();
    let a = json_case(&["hcs", "--scene", m, "--json"]);
    let b = json_case(&[
        "hcs",
        "--alpha",
        "0.8",
        "--concentration",
        "0.3",
        "--alpha11",
        "0.7",
        "--json",
    ]);
    assert_eq!(a, b);
    let son = dir.path().join("son.toml");
    std::fs::write(
        &son,
        "[theory]\nname = \"sonine\"\nsonine_level = \"linear\"\n",
    )
    .unwrap();
    let a = json_case(&["hcs", "--scene", son.to_str().unwrap(), "--json"]);
    let b = json_case(&[
        "hcs",
        "--theory",
        "sonine",
        "--sonine-level",
        "linear",
        "--json",
    ]);
    assert_eq!(a, b);
    // `scene --print` of the flags carries the mixture keys, and prints back to itself
    let printed = run(&[
        "scene",
        "--print",
        "--concentration",
        "0.3",
        "--alpha11",
        "0.7",
    ]);
    for key in ["concentration = 0.3", "alpha11 = 0.7", "beta11 = -0.5"] {
        assert!(printed.contains(key), "{key}: {printed}");
    }
    let p = dir.path().join("printed.toml");
    std::fs::write(&p, &printed).unwrap();
    assert_eq!(
        run(&["scene", "--print", "--scene", p.to_str().unwrap()]),
        printed
    );
}

/// Batch theory points (Maxwellian, Sonine, mixture): each line's reproduce line gives the
/// line's result (the `hcs` document; the batch line carries the provenance apart).
#[test]
fn batch_theory_points_reproduce_their_results() {
    let dir = tempfile::tempdir().unwrap();
    for (name, plan) in [
        ("max", "[grid]\nalpha = [0.7, 0.9]\n"),
        (
            "son",
            "theory = \"sonine\"\nsonine_level = \"linear\"\n[grid]\nalpha = [0.8]\n",
        ),
        (
            "mix",
            "[base.physics]\nconcentration = 0.4\nalpha11 = 0.6\n[grid]\nalpha = [0.7, 0.9]\n",
        ),
    ] {
        let plan_path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&plan_path, plan).unwrap();
        let out = dir.path().join(format!("{name}.jsonl"));
        run(&[
            "batch",
            plan_path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        let text = std::fs::read_to_string(&out).unwrap();
        let lines: Vec<Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert!(!lines.is_empty(), "{name}");
        for l in &lines {
            assert_eq!(l["status"], "ok", "{name}: {l}");
            let mut again: Value = serde_json::from_str(&rerun(&reproduce_of(l))).unwrap();
            assert_eq!(again["provenance"], l["provenance"], "{name}");
            again.as_object_mut().unwrap().remove("provenance");
            assert_eq!(again, l["result"], "{name}");
        }
        if name == "mix" {
            let r = &lines[0]["result"];
            assert_eq!(r["concentration"], 0.4, "{r}");
            assert_eq!(r["pair11"]["alpha"], 0.6, "{r}");
        }
    }
}
