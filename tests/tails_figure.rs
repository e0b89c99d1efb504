//! `roughgas figure tails --quick`: the SVG (12 panels: survival functions and <c^2|w^2> for
//! six scenes) and the CSV with its provenance line; refused with --theory-only (needs DSMC);
//! `dsmc --distributions` JSON carries the key, refused with --checkpoint.

mod common;

use common::cli::{output, roughgas};

#[test]
fn tails_figure_writes_six_scenes_with_provenance() {
    let dir = tempfile::tempdir().unwrap();
    output(
        roughgas()
            .args(["figure", "tails", "--quick", "--quiet", "--out-dir"])
            .arg(dir.path()),
    )
    .ok();
    let svg = std::fs::read_to_string(dir.path().join("tails.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let titles = |suffix: &str| {
        doc.descendants()
            .filter(|n| {
                n.has_tag_name("text") && n.text().is_some_and(|t| t.trim().ends_with(suffix))
            })
            .count()
    };
    // six scenes: a survival panel each (its title may wrap after "survival"), and a
    // <c^2|w^2> panel each (title and y label)
    let survival = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.text().is_some_and(|t| t.contains(": survival")))
        .count();
    assert_eq!(survival, 6);
    assert_eq!(titles("⟨c² | w²⟩"), 12);
    let csv = std::fs::read_to_string(dir.path().join("data/tails.csv")).unwrap();
    let first = csv.lines().next().unwrap();
    let prov: serde_json::Value = serde_json::from_str(
        first
            .strip_prefix("# provenance: ")
            .expect("provenance line"),
    )
    .unwrap();
    assert_eq!(prov["command"], "figure tails --quick");
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("scene,quantity,x,value,err,maxwellian,count"));
    for scene in [
        "host α = 0.9",
        "host α = 0.7",
        "impurity σ1/σ2 = 1.5 (α = 0.9)",
    ] {
        for q in [
            "survival_c2",
            "survival_w2",
            "exponent_w2",
            "rate_c2",
            "c2_given_w2",
        ] {
            let tag = format!("{scene},{q},");
            assert!(csv.lines().any(|l| l.starts_with(&tag)), "{tag}");
        }
    }
    output(
        roughgas()
            .args([
                "figure",
                "tails",
                "--quick",
                "--theory-only",
                "--quiet",
                "--out-dir",
            ])
            .arg(dir.path()),
    )
    .refused(&["--theory-only"]);
}

/// Runs `base` with `--distributions` and returns its JSON; checks that the key is absent
/// without the flag and that the flag is refused with `--checkpoint` (exit 2, naming it).
fn distributions_json(base: &[&str]) -> serde_json::Value {
    let with = output(roughgas().args(base).arg("--distributions")).json();
    let plain = output(roughgas().args(base)).json();
    assert!(plain.get("distributions").is_none());
    let dir = tempfile::tempdir().unwrap();
    output(
        roughgas()
            .args(base)
            .args(["--distributions", "--checkpoint"])
            .arg(dir.path().join("ck.bin")),
    )
    .refused(&["--distributions"]);
    with
}

#[test]
fn dsmc_distributions_json_and_refusals() {
    let base = [
        "dsmc",
        "--hosts",
        "500",
        "--impurities",
        "100",
        "--collisions-per-particle",
        "40",
        "--replicas",
        "1",
        "--quiet",
        "--json",
    ];
    let v = distributions_json(&base);
    let d = &v["distributions"];
    assert_eq!(d["grid"]["edges"].as_array().unwrap().len(), 61);
    for who in ["host", "impurity"] {
        for k in ["c2", "w2"] {
            assert_eq!(
                d[who][k]["density"].as_array().unwrap().len(),
                60,
                "{who} {k}"
            );
        }
        assert!(d[who]["c2_given_w2"]["mean"].is_array());
    }
}

/// `md --distributions`: the same key from the MD sampler (host only here), absent without
/// the flag, refused with --checkpoint.
#[test]
fn md_distributions_json_and_refusals() {
    let base = [
        "md",
        "--hosts",
        "500",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "20",
        "--quiet",
        "--json",
    ];
    let v = distributions_json(&base);
    let h = &v["distributions"]["host"];
    assert_eq!(h["w2"]["density"].as_array().unwrap().len(), 60);
    assert!(h["particle_samples"].as_f64().unwrap() >= 500.0);
    assert!(v["distributions"]["impurity"].is_null());
}
