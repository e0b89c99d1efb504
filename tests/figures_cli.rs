//! `roughgas figure`: writes the SVG and the CSV (with provenance) atomically; refuses figures
//! it cannot make with a usage error (exit 2) naming the reason.

mod common;

use common::cli::{output, roughgas, run, shell};

#[test]
fn theory_figure_writes_svg_and_csv_with_provenance() {
    let dir = tempfile::tempdir().unwrap();
    output(
        roughgas()
            .args([
                "figure",
                "branches",
                "--quick",
                "--theory-only",
                "--quiet",
                "--out-dir",
            ])
            .arg(dir.path()),
    )
    .ok();
    let svg = std::fs::read_to_string(dir.path().join("branches.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert!(doc
        .descendants()
        .any(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some("physical branch")));
    let csv = std::fs::read_to_string(dir.path().join("data/branches.csv")).unwrap();
    let first = csv.lines().next().unwrap();
    let prov: serde_json::Value = serde_json::from_str(
        first
            .strip_prefix("# provenance: ")
            .expect("provenance line first"),
    )
    .unwrap();
    assert_eq!(prov["command"], "figure branches --quick");
    assert_eq!(prov["problem"]["pair12"]["alpha"], 0.9);
    assert_eq!(prov["version"], env!("CARGO_PKG_VERSION"));
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("size_ratio,root,re_x,im_x,kind"));
    // nothing but the two outputs (no temporary files left behind)
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into())
        .collect();
    names.sort();
    assert_eq!(names, vec!["branches.svg", "data"]);
}

#[test]
fn figures_that_need_dsmc_are_refused_in_theory_only_mode_and_bad_names_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let err = output(
        roughgas()
            .args([
                "figure",
                "cumulants",
                "--theory-only",
                "--quiet",
                "--out-dir",
            ])
            .arg(dir.path()),
    )
    .refused(&["needs DSMC", "--theory-only"]);
    assert!(!err.contains("not available in this build"), "{err}");
    assert!(!dir.path().join("cumulants.svg").exists());
    run(&["figure", "fig9"]).refused(&["fig9"]);
}

/// Without --out-dir, `--quick` writes to plots/quick (never over the shipped full-quality
/// figures in plots/), and the CSV's reproduce line, run by a shell in a fresh folder, writes
/// the same CSV byte for byte.
#[test]
fn quick_figures_go_to_plots_quick_and_the_reproduce_line_reproduces() {
    let dir = tempfile::tempdir().unwrap();
    output(
        roughgas()
            .current_dir(dir.path())
            .args(["figure", "branches", "--quick", "--quiet"]),
    )
    .ok();
    assert!(!dir.path().join("plots/branches.svg").exists());
    let csv = std::fs::read_to_string(dir.path().join("plots/quick/data/branches.csv")).unwrap();
    let prov: serde_json::Value = common::cli::csv_provenance(&csv);
    let line = prov["reproduce"].as_str().unwrap();
    assert!(!line.contains("--scene"), "{line}");
    let again = tempfile::tempdir().unwrap();
    shell(line, again.path()).ok();
    let csv2 = std::fs::read_to_string(again.path().join("plots/quick/data/branches.csv")).unwrap();
    assert_eq!(csv2, csv, "{line}");
}

/// `figure fig2a --theory maxwellian|sonine`: the CSV holds only the chosen theory's rows (the
/// Sonine rows are the level-2 `hcs --theory sonine` values), and the provenance command
/// carries the flags so the reproduce line makes the same figure.
#[test]
fn figure_theory_selects_the_theory_lines_of_fig2() {
    let dir = tempfile::tempdir().unwrap();
    let rows_of = |theory: &str| {
        let d = dir.path().join(theory);
        output(
            roughgas()
                .args(["figure", "fig2a", "--quick", "--theory-only", "--quiet"])
                .args(["--theory", theory, "--out-dir"])
                .arg(&d),
        )
        .ok();
        let csv = std::fs::read_to_string(d.join("data/fig2a.csv")).unwrap();
        let prov: serde_json::Value = common::cli::csv_provenance(&csv);
        assert_eq!(
            prov["command"],
            format!("figure fig2a --quick --theory {theory} --theory-only")
        );
        let mut body = csv.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<String> = body.next().unwrap().split(',').map(String::from).collect();
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        let (src, x, q, v) = (
            col("source"),
            col("size_ratio"),
            col("quantity"),
            col("value"),
        );
        body.map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[src].to_string(),
                f[x].to_string(),
                f[q].to_string(),
                f[v].to_string(),
            )
        })
        .collect::<Vec<_>>()
    };
    let mx = rows_of("maxwellian");
    assert!(
        !mx.is_empty() && mx.iter().all(|r| r.0 == "theory"),
        "{:?}",
        &mx[..3]
    );
    let so = rows_of("sonine");
    assert!(!so.is_empty() && so.iter().all(|r| r.0 == "sonine"));
    // one Sonine value checked against hcs --theory sonine at its point
    let r = so
        .iter()
        .find(|r| r.2 == "tau_rot" && !r.3.is_empty() && r.1.parse::<f64>().unwrap() > 0.45)
        .unwrap();
    let s: f64 = r.1.parse().unwrap();
    let d = run(&[
        "hcs",
        "--theory",
        "sonine",
        "--json",
        "--alpha",
        "0.9",
        "--beta",
        "-0.5",
        "--size-ratio",
        &r.1,
        "--mass-ratio",
        &format!("{}", s.powi(3)),
    ])
    .json();
    let want = d["impurity"]["tau_rot"].as_f64().unwrap();
    let got: f64 = r.3.parse().unwrap();
    // the figure solves the impurity by the sweep route (mass-symbolic table, reduced
    // Newton: sonine.md §9), hcs by the general one: the same root to 1e-10
    assert!(((got - want) / want).abs() < 1e-10, "{got} vs {want}");
    let mxv: f64 = mx
        .iter()
        .find(|m| m.1 == r.1 && m.2 == "tau_rot")
        .unwrap()
        .3
        .parse()
        .unwrap();
    assert!(
        ((got - mxv) / mxv).abs() > 0.02,
        "Sonine {got} vs Maxwellian {mxv}"
    );
}

/// `--theory-only` figures: the provenance command and reproduce line carry the flag (they
/// said `figure fig2a --quick`, which reruns DSMC and MD and writes another CSV), and the
/// CSV's notes say the simulations were left out, not "DSMC not available in this build".
#[test]
fn theory_only_figures_say_so_in_provenance_and_notes() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["fig2a", "transient"] {
        output(
            roughgas()
                .args(["figure", name, "--quick", "--theory-only", "--quiet"])
                .arg("--out-dir")
                .arg(dir.path()),
        )
        .ok();
        let csv = std::fs::read_to_string(dir.path().join(format!("data/{name}.csv"))).unwrap();
        let prov: serde_json::Value = common::cli::csv_provenance(&csv);
        assert_eq!(
            prov["command"],
            format!("figure {name} --quick --theory-only"),
            "{name}"
        );
        assert!(
            prov["reproduce"]
                .as_str()
                .unwrap()
                .ends_with(&format!("figure {name} --quick --theory-only")),
            "{prov}"
        );
        assert!(!csv.contains("not available in this build"), "{name}");
        assert!(
            csv.contains("# note: DSMC left out (--theory-only)"),
            "{name}"
        );
    }
}

/// Every figure `figure --help` offers is listed in the top-level help and has its program in
/// `examples/`, named in README's list (both lists left out `tails`).
#[test]
fn every_figure_is_listed_in_the_top_help_and_the_readme() {
    let figure_help = run(&["figure", "--help"]).ok();
    // the NAME argument's values, before the options' own lists
    let arguments = figure_help.split("\nOptions:").next().unwrap();
    let names: Vec<String> = arguments
        .lines()
        .filter_map(|l| l.trim().strip_prefix("- "))
        .filter_map(|l| l.split_once(':').map(|(n, _)| n.trim().to_string()))
        .filter(|n| n != "all" && !n.contains(' '))
        .collect();
    assert!(
        names.len() >= 10 && names.iter().any(|n| n == "fig2a"),
        "{names:?}"
    );
    let top = run(&["--help"]).ok();
    let figure_line: String = top
        .split("figure ")
        .nth(1)
        .and_then(|s| s.split("\n  scene").next())
        .unwrap_or_default()
        .to_string();
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let list = readme
        .split("Each figure has a matching program in `examples/` (")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .expect("README's list of figure programs");
    for n in &names {
        assert!(
            figure_line.contains(n.as_str()),
            "{n} not in: {figure_line}"
        );
        let program = n.replace('-', "_");
        assert!(
            list.contains(&format!("`{program}`")),
            "{program} not in README: {list}"
        );
        let path = format!("{}/examples/{program}.rs", env!("CARGO_MANIFEST_DIR"));
        assert!(std::path::Path::new(&path).exists(), "{path}");
    }
}

/// The stability map's provenance records its grids as JSON objects (they were Rust Debug
/// text, `"Grid { n_beta: 3, n_size: 3, ... dimension: Three }"`).
#[test]
fn stability_map_provenance_grids_are_json_objects() {
    let dir = tempfile::tempdir().unwrap();
    output(roughgas().current_dir(dir.path()).args([
        "figure",
        "stability-map",
        "--quick",
        "--quiet",
        "--theory-only",
        "--dimension",
        "2",
        "--out-dir",
        "out",
    ]))
    .ok();
    let csv = std::fs::read_to_string(dir.path().join("out/data/stability-map-2d.csv")).unwrap();
    let prov = common::cli::csv_provenance(&csv);
    for grid in ["fine", "coarse"] {
        let g = &prov["settings"]["figure"][grid];
        assert!(g.is_object(), "{grid}: {g}");
        assert!(g["n_beta"].as_u64().unwrap() >= 2, "{g}");
        assert!(g["size_min"].as_f64().unwrap() > 0.0, "{g}");
        assert_eq!(g["dimension"], 2, "{g}");
        assert_eq!(g["beta_range"].as_array().unwrap().len(), 2, "{g}");
    }
}

/// `--out-dir` naming a file (or a path under one) is refused naming the flag, exit 2 (it
/// failed at the first write: "File exists (os error 17)", exit 1).
#[test]
fn out_dir_that_is_a_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("f.txt"), "x").unwrap();
    for out in ["f.txt", "f.txt/sub"] {
        output(roughgas().current_dir(dir.path()).args([
            "figure",
            "tails",
            "--quick",
            "--quiet",
            "--out-dir",
            out,
        ]))
        .refused(&["--out-dir", "f.txt"]);
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("f.txt")).unwrap(),
        "x"
    );
}
