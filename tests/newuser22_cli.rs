//! Findings of the newuser22 pass (session 22): each test failed before its fix.

mod common;

use common::cli::{csv_provenance, quick_figure_csv};
use roughgas::figures::{generate_in, FigureName, FigureTheory, Quality, Simulators};
use roughgas::model::Dimension;

/// `figure fig2a --quick --theory-only` ran no DSMC and no MD ("dsmc": null, "md": null), yet
/// its provenance listed `sim_sizes`, `md_sizes`, `md_packings_extrapolated_to_zero` and
/// `md_runaway_packings`, as if those runs were in the CSV; the mixture listed `dsmc_x1` and
/// `md_x1`, mimicry its DSMC `sim_sizes`. The record now names only what ran; with the
/// simulators the keys are there as before.
#[test]
fn theory_only_provenance_names_no_runs_that_did_not_run() {
    let sim_keys: [(&str, &[&str]); 3] = [
        (
            "fig2a",
            &[
                "sim_sizes",
                "md_sizes",
                "md_packings_extrapolated_to_zero",
                "md_runaway_packings",
            ],
        ),
        ("mixture", &["dsmc_x1", "md_x1"]),
        ("mimicry", &["sim_sizes"]),
    ];
    for (name, keys) in sim_keys {
        let p = csv_provenance(&quick_figure_csv(name, &["--theory-only"]));
        let s = &p["settings"];
        assert!(s["dsmc"].is_null() && s["md"].is_null(), "{name}: {s}");
        for k in keys {
            assert!(
                s["figure"].get(k).is_none(),
                "{name} --theory-only lists `{k}`: {}",
                s["figure"]
            );
        }
    }
    // with the simulators (fig2a's quick runs: 2.5 s) every key is there
    let p = csv_provenance(&quick_figure_csv("fig2a", &[]));
    let f = &p["settings"]["figure"];
    assert_eq!(f["sim_sizes"], serde_json::json!([0.5, 1.0, 1.25]), "{f}");
    assert_eq!(f["md_sizes"], serde_json::json!([0.5, 1.0, 1.25]), "{f}");
    assert_eq!(
        f["md_packings_extrapolated_to_zero"],
        serde_json::json!([0.02, 0.005]),
        "{f}"
    );
    assert_eq!(f["md_runaway_packings"]["from_size_ratio"], 1.4, "{f}");
}

/// `generate_in` (spheres, quick, both theories) with the simulators or theory only, an
/// interruption requested before it starts (cleared afterwards): the error's text.
fn interrupted_message(name: FigureName, simulate: bool, dir: &std::path::Path) -> String {
    interrupted_message_with(name, simulate, dir, FigureTheory::Both)
}

/// [`interrupted_message`] drawing `theory`.
fn interrupted_message_with(
    name: FigureName,
    simulate: bool,
    dir: &std::path::Path,
    theory: FigureTheory,
) -> String {
    let r = common::interrupt::interrupted_figure(name, simulate, dir, theory);
    match r {
        Err(roughgas::Error::Interrupted(why)) => why,
        other => panic!("expected an interruption, got {other:?}"),
    }
}

/// An interrupted figure said "DIR/NAME.svg and its CSV left as they were" into a fresh
/// folder, where there were none (`roughgas figure fig2a --quick --out-dir NEW`, SIGINT at
/// 0.5 s): it now says none was there and none was written, and names the earlier files only
/// when they are there.
#[test]
fn an_interrupted_figure_says_left_as_they_were_only_of_files_that_are_there() {
    let dir = tempfile::tempdir().unwrap();
    let why = interrupted_message(FigureName::Branches, false, dir.path());
    assert!(!why.contains("left as"), "{why}");
    assert!(
        why.contains("no earlier branches.svg or branches.csv there, none written"),
        "{why}"
    );
    std::fs::create_dir_all(dir.path().join("data")).unwrap();
    std::fs::write(dir.path().join("data/branches.csv"), "x\n").unwrap();
    let why = interrupted_message(FigureName::Branches, false, dir.path());
    assert!(why.contains("data/branches.csv left as it was"), "{why}");
    assert!(!why.contains("branches.svg"), "{why}");
    std::fs::write(dir.path().join("branches.svg"), "<svg/>").unwrap();
    let why = interrupted_message(FigureName::Branches, false, dir.path());
    assert!(why.contains("branches.svg and "), "{why}");
    assert!(why.contains("data/branches.csv left as they were"), "{why}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("data/branches.csv")).unwrap(),
        "x\n"
    );
}

/// `figure all --quick --out-dir plots-copy` interrupted (SIGINT at 8 s, in stability-map)
/// rewrote fig2a to cumulants, left the earlier stability-map to tails, and said "(no
/// timings.csv)" beside the earlier run's data/timings.csv, which stays and times the earlier
/// files: now it says that file is an earlier run's, left as it was.
#[test]
fn an_interrupted_figure_all_says_an_earlier_timings_csv_is_not_this_runs() {
    let dir = tempfile::tempdir().unwrap();
    let why = interrupted_message(FigureName::All, true, dir.path());
    assert!(why.contains("(no timings.csv)"), "{why}");
    let old = "# an earlier run's\nfigure,wall_seconds,cpu_seconds\n";
    std::fs::create_dir_all(dir.path().join("data")).unwrap();
    std::fs::write(dir.path().join("data/timings.csv"), old).unwrap();
    let why = interrupted_message(FigureName::All, true, dir.path());
    assert!(
        why.contains("timings.csv not written: ")
            && why.contains("data/timings.csv is an earlier run's, left as it was"),
        "{why}"
    );
    assert!(!why.contains("no timings.csv"), "{why}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("data/timings.csv")).unwrap(),
        old
    );
}

/// The `total` row of a shipped timings file: (wall seconds, CPU seconds).
fn shipped_total(file: &str) -> (f64, f64) {
    let text = std::fs::read_to_string(format!("{}/plots/data/{file}", env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let row = text.lines().find(|l| l.starts_with("total,")).unwrap();
    let v: Vec<f64> = row.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
    (v[0], v[1])
}

/// The "M min S s wall, C CPU-s" README states for the command line starting with `command`.
fn readme_times(command: &str) -> (f64, f64) {
    let readme =
        std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let line = readme
        .lines()
        .find(|l| l.starts_with(command))
        .unwrap_or_else(|| panic!("no README line `{command}`"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let k = words.iter().position(|w| *w == "min").unwrap();
    let wall = 60.0 * words[k - 1].parse::<f64>().unwrap() + words[k + 1].parse::<f64>().unwrap();
    assert_eq!((words[k + 2], words[k + 3]), ("s", "wall,"), "{line}");
    let cpu = words[k + 4].parse::<f64>().unwrap();
    assert_eq!(words[k + 5].trim_end_matches([',', ';']), "CPU-s", "{line}");
    (wall, cpu)
}

/// README said `figure all --dimension 2` took "3 min 20 s wall, 386 CPU-s
/// (plots/data/timings-2d.csv ...)", but that file's total is 227.3 s and 433.8 CPU-s (the 2-D
/// figures were regenerated with the final code): each README figure-all time is now its
/// shipped file's total, to the second.
#[test]
fn readme_figure_all_times_are_the_shipped_timings() {
    for (command, file) in [
        (
            "cargo run --release -- figure all --theory all",
            "timings.csv",
        ),
        (
            "cargo run --release -- figure all --dimension 2",
            "timings-2d.csv",
        ),
    ] {
        let (wall, cpu) = shipped_total(file);
        let (rwall, rcpu) = readme_times(command);
        assert!(
            (wall - rwall).abs() <= 0.5 && (cpu - rcpu).abs() <= 0.5,
            "README `{command}`: {rwall} s wall, {rcpu} CPU-s; {file}: {wall:.1}, {cpu:.1}"
        );
    }
}

/// `hcs --help` (and sweep's) said the default Galerkin level E = 1 costs "18-41 ms an impurity
/// point with the host solved once and 0.65-0.8 s a whole hcs call", batch's "18-41 ms a
/// point": galerkin.md §17's figures, before §21 (README: 6.4 ms wall a point in a line,
/// 12-21 ms a standalone point, 0.40-0.44 CPU-s a whole `hcs` call; measured now 0.28-0.42 s
/// wall for `hcs --theory galerkin`). The help texts now quote README's.
#[test]
fn galerkin_cost_in_help_is_the_readmes() {
    let readme =
        std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR"))).unwrap();
    for claim in [
        "6.4 ms wall",
        "12–21 ms",
        "0.40–0.44 CPU-s a whole `hcs` call",
    ] {
        assert!(readme.contains(claim), "README lost {claim:?}");
    }
    for cmd in ["hcs", "sweep", "batch"] {
        let help = common::cli::run(&[cmd, "--help"]).ok();
        let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            !help.contains("18-41 ms") && !help.contains("0.65-0.8 s"),
            "{cmd} --help: {help}"
        );
        assert!(help.contains("0.40-0.44 CPU-s"), "{cmd} --help: {help}");
        if cmd != "batch" {
            assert!(
                help.contains("6.4 ms wall an impurity point in a line")
                    && help.contains("12-21 ms a standalone point"),
                "{cmd} --help: {help}"
            );
        }
    }
}

/// `roughgas md --hosts 10000000 --impurities 100000000 --collisions-per-particle 1` was
/// accepted and then killed by the system for want of memory (~40 GB; no message, status
/// 137), where DSMC refuses a run above 8 GiB. MD now refuses it too (~384 B a particle of a
/// replica), naming the larger count, before anything is allocated or printed.
#[test]
fn md_refuses_a_run_that_cannot_fit_in_memory() {
    let err = common::cli::run(&[
        "md",
        "--hosts",
        "10000000",
        "--impurities",
        "100000000",
        "--collisions-per-particle",
        "1",
    ])
    .refused(&["`--impurities`", "8 GiB", "would need 39.3 GiB"]);
    assert!(
        err.contains("--replicas x (--hosts + --impurities)"),
        "{err}"
    );
    common::cli::run(&[
        "md",
        "--hosts",
        "30000000",
        "--collisions-per-particle",
        "1",
    ])
    .refused(&["invalid value 30000000 for `--hosts`", "10.7 GiB"]);
    common::cli::run(&[
        "md",
        "--hosts",
        "100000",
        "--replicas",
        "300",
        "--collisions-per-particle",
        "1",
    ])
    .refused(&["`--hosts`", "--replicas x", "10.7 GiB"]);
}

/// `roughgas dsmc --hosts 100 --impurities 100000000` said "invalid value 100 for `--hosts`:
/// allowed a size that fits in 8 GiB ..." (100 hosts are the minimum; the tracers are what does
/// not fit): the larger count is named now, as md's bound does.
#[test]
fn dsmc_memory_refusal_names_the_count_that_does_not_fit() {
    let err = common::cli::run(&[
        "dsmc",
        "--hosts",
        "100",
        "--impurities",
        "100000000",
        "--collisions-per-particle",
        "1",
    ])
    .refused(&["invalid value 100000000 for `--impurities`", "8 GiB"]);
    assert!(!err.contains("`--hosts`"), "{err}");
    common::cli::run(&[
        "dsmc",
        "--hosts",
        "100000000",
        "--impurities",
        "0",
        "--collisions-per-particle",
        "1",
    ])
    .refused(&["invalid value 100000000 for `--hosts`", "8 GiB"]);
}

/// `roughgas dsmc --hosts 1000 --impurities 10 --collisions-per-particle 1 --replicas 1`: zeta's
/// not-stationary reason said "only 1 samples after the transient (need 32)" (table and JSON
/// `reason`); now "only 1 sample", the plural for any other count.
#[test]
fn a_single_sample_is_not_samples() {
    let run = |cpp: &str| {
        common::cli::run(&[
            "dsmc",
            "--hosts",
            "1000",
            "--impurities",
            "10",
            "--collisions-per-particle",
            cpp,
            "--replicas",
            "1",
            "--quiet",
            "--json",
        ])
        .json()
    };
    let v = run("1");
    assert_eq!(
        v["zeta"]["reason"],
        "only 1 sample after the transient (need 32)"
    );
    assert_eq!(
        v["theta"]["reason"],
        "only 2 samples after the transient (need 32)"
    );
}

/// `roughgas figure stability-map --quick --theory all`, SIGINT at 2 s (in its DSMC runs):
/// exit 3 only 6.1 s later, after the Sonine and Galerkin cells of both panels, which the
/// figure then did not write. Each stage now polls the interrupt: asked before the start it
/// stops at once (before: the whole theory, about 6 s on the idle machine).
#[test]
fn an_interrupted_stability_map_skips_its_remaining_theories() {
    let dir = tempfile::tempdir().unwrap();
    let t0 = std::time::Instant::now();
    let why = interrupted_message_with(
        FigureName::StabilityMap,
        true,
        dir.path(),
        FigureTheory::All,
    );
    let s = t0.elapsed().as_secs_f64();
    assert!(why.contains("stability-map not written"), "{why}");
    assert!(s < 2.0, "{s} s from the request to the refusal");
}

/// `roughgas figure branches --out-dir DIR` where DIR/data is a file: "DIR/data: File exists
/// (os error 17)", exit 1, after the figure was computed; now refused up front (exit 2) naming
/// --out-dir and the file, as an --out-dir inside a file is.
#[test]
fn figure_out_dir_whose_data_is_a_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data"), "not a folder").unwrap();
    let d = dir.path().to_str().unwrap();
    common::cli::run(&["figure", "branches", "--out-dir", d]).refused(&[
        "`--out-dir`",
        "data/ (the CSVs)",
        "not the file",
    ]);
    assert!(!dir.path().join("branches.svg").exists());
    assert_eq!(
        std::fs::read_to_string(dir.path().join("data")).unwrap(),
        "not a folder"
    );
}

/// An interrupted theory figure said "branches not written (its runs stopped early; ...)"
/// though branches runs no simulation (nor does any figure under --theory-only): it now says
/// the signal came while it was computed; a figure with simulators keeps "its runs stopped
/// early".
#[test]
fn an_interrupted_theory_figure_does_not_speak_of_runs() {
    let dir = tempfile::tempdir().unwrap();
    for (name, simulate) in [(FigureName::Branches, true), (FigureName::Mimicry, false)] {
        let why = interrupted_message(name, simulate, dir.path());
        assert!(!why.contains("runs"), "{why}");
        assert!(
            why.contains("the signal came while it was computed"),
            "{why}"
        );
    }
    let why = interrupted_message(FigureName::Fig2a, true, dir.path());
    assert!(
        why.contains("fig2a not written (its runs stopped early;"),
        "{why}"
    );
}

/// `roughgas figure all --quick --dimension 2` interrupted (SIGINT at 3 s) said "mixture-2d
/// not written (...); written before the signal: fig2a, fig2b, stability-map; not written:
/// mixture, mimicry": the lists named the spheres' stems of files that are fig2a-2d.svg, ...
/// Both lists now name the files' stems.
#[test]
fn an_interrupted_figure_all_of_disks_names_the_disks_files() {
    let _g = common::interrupt::lock();
    let dir = tempfile::tempdir().unwrap();
    roughgas::interrupt::reset();
    roughgas::interrupt::request();
    let r = generate_in(
        Dimension::Two,
        FigureName::All,
        Quality::Quick,
        &Simulators::default(),
        dir.path(),
        true,
        FigureTheory::Both,
    );
    roughgas::interrupt::reset();
    let why = match r {
        Err(roughgas::Error::Interrupted(why)) => why,
        other => panic!("expected an interruption, got {other:?}"),
    };
    assert!(
        why.contains("not written: fig2a-2d, fig2b-2d, stability-map-2d, mixture-2d, mimicry-2d"),
        "{why}"
    );
    assert!(why.contains("(no timings-2d.csv)"), "{why}");
}
