//! The Galerkin theory in `sweep`, `batch` and `figure` (issue 19 step 3; derivations/galerkin.md
//! §6): every route gives the numbers and certificate of `hcs --theory galerkin` at the same
//! point, the host solved once per sweep only where it is the same host, and bad input is
//! refused with exit 2 naming the flag or key.

mod common;

use common::cli::{run, shell};

fn ok(args: &[&str]) -> String {
    run(args).ok()
}

fn refused(args: &[&str], names: &[&str]) {
    let err = run(args).refused(names);
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

/// The coarse ladder of the tests (K 8, P 2; rung K 4, P 1) at E = 0 (pinned: the default is
/// E = 1 since galerkin.md §17): cheap, and not always converged, so both certificate words
/// occur.
const RES: [&str; 6] = [
    "--galerkin-spin-nodes",
    "8",
    "--galerkin-laguerre",
    "2",
    "--galerkin-orientation",
    "0",
];
/// E = 0 pinned where a test was about the E = 0 default ladder (K 12, P 3 against K 8, P 2).
const E0: [&str; 2] = ["--galerkin-orientation", "0"];

fn hcs(extra: &[&str]) -> serde_json::Value {
    hcs_at(&RES, extra)
}

fn hcs_at(res: &[&str], extra: &[&str]) -> serde_json::Value {
    let mut a = vec!["hcs", "--theory", "galerkin", "--json"];
    a.extend_from_slice(res);
    a.extend_from_slice(extra);
    serde_json::from_str(&ok(&a)).unwrap()
}

/// The rows of a sweep CSV as maps column -> text.
fn rows(csv: &str) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::BTreeMap<String, String>, k: &str) -> f64 {
    row[k]
        .parse()
        .unwrap_or_else(|_| panic!("{k}: {:?}", row[k]))
}

/// Relative agreement of two routes that do the same arithmetic on the same host: the sweep's
/// cached host ladder is the one `hcs` solves (same parameters), so they agree to rounding;
/// 1e-12 is 10^10 times below a 2 % error.
fn same(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12 * b.abs(), "{what}: {a} vs {b}");
}

/// Check one sweep row against `hcs --theory galerkin --json` at its point: the numbers, the
/// certificate's change and the status words.
fn row_matches_hcs(r: &std::collections::BTreeMap<String, String>, d: &serde_json::Value) {
    same(
        num(r, "theta"),
        d["host"]["theta"].as_f64().unwrap(),
        "theta",
    );
    same(num(r, "zeta"), d["host"]["zeta"].as_f64().unwrap(), "zeta");
    same(
        num(r, "tau_tr"),
        d["impurity"]["tau_tr"].as_f64().unwrap(),
        "tau_tr",
    );
    same(
        num(r, "tau_rot"),
        d["impurity"]["tau_rot"].as_f64().unwrap(),
        "tau_rot",
    );
    let c = &d["convergence"]["certificate"];
    same(
        num(r, "galerkin_change"),
        c["last_change"].as_f64().unwrap(),
        "galerkin_change",
    );
    assert_eq!(r["galerkin_status"], c["status"].as_str().unwrap());
    assert_eq!(
        r["galerkin_status"],
        d["convergence"]["status"].as_str().unwrap()
    );
    assert_eq!(
        r["galerkin_change_in"],
        c["largest_change_in"].as_str().unwrap()
    );
    assert_eq!(r["status"], "hcs");
}

/// sweep --vary size-ratio (the host fixed: solved once; E = 0's default ladder K 12, P 3
/// against K 8, P 2, pinned; E = 1's: tests/gdefault_interfaces.rs): every row equals hcs at its point; the impurity identical to the host (size 1,
/// mass 1) has ratios exactly 1 (eq. 5.2); the certificate column is converged below the
/// tolerance and not_converged above it (both occur: galerkin.md §6, near the runaway).
#[test]
fn sweep_rows_equal_hcs_with_the_host_solved_once() {
    let a = vec![
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        "0.6",
        "--to",
        "1.4",
        "--points",
        "5",
        "--mass-law",
        "equal-density",
        "--theory",
        "galerkin",
        "--galerkin-orientation",
        "0",
    ];
    let csv = ok(&a);
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(
        header,
        "varied_size_ratio,mass_ratio,size_ratio,theta,zeta,tau_tr,tau_rot,status,galerkin_status,galerkin_change,galerkin_change_in"
    );
    let rows = rows(&csv);
    assert_eq!(rows.len(), 5);
    let mut words = std::collections::BTreeSet::new();
    for r in &rows {
        let s = num(r, "size_ratio");
        let d = hcs_at(
            &E0,
            &[
                "--size-ratio",
                &r["size_ratio"],
                "--mass-ratio",
                &r["mass_ratio"],
            ],
        );
        row_matches_hcs(r, &d);
        let change = num(r, "galerkin_change");
        let want = if change < 5e-3 {
            "converged"
        } else {
            "not_converged"
        };
        assert_eq!(r["galerkin_status"], want, "{s}");
        words.insert(r["galerkin_status"].clone());
        if s == 1.0 {
            // eq. 5.2: the identical impurity; a 2 % error is 10^7 tolerances
            assert!((num(r, "tau_tr") - 1.0).abs() < 1e-9);
            assert!((num(r, "tau_rot") - 1.0).abs() < 1e-9);
        }
    }
    assert_eq!(words.len(), 2, "{words:?}");
}

/// sweep --vary alpha changes the host: each row has its own host (the cached first host does
/// not serve it), so theta moves with alpha and each row equals hcs at its alpha.
#[test]
fn sweep_over_a_host_parameter_solves_each_host() {
    let mut a = vec![
        "sweep",
        "--vary",
        "alpha",
        "--from",
        "0.7",
        "--to",
        "0.9",
        "--points",
        "3",
        "--size-ratio",
        "1.2",
        "--mass-ratio",
        "1.728",
        "--theory",
        "galerkin",
    ];
    a.extend_from_slice(&RES);
    let rows = rows(&ok(&a));
    let thetas: Vec<f64> = rows.iter().map(|r| num(r, "theta")).collect();
    // theta rises steeply as alpha falls (galerkin.md §6: 0.33 at 0.9, 3.6 at 0.7)
    assert!(thetas[0] > 2.0 * thetas[2], "{thetas:?}");
    for r in &rows {
        let d = hcs(&[
            "--alpha",
            &r["alpha"],
            "--size-ratio",
            "1.2",
            "--mass-ratio",
            "1.728",
        ]);
        row_matches_hcs(r, &d);
    }
}

/// batch with theory = "galerkin": each line's result is the hcs document (the same keys and
/// numbers, provenance on the line itself, reproducing the run with the resolution flags).
#[test]
fn batch_galerkin_lines_equal_hcs() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.toml");
    std::fs::write(
        &plan,
        "theory = \"galerkin\"\ngalerkin_spin_nodes = 8\ngalerkin_laguerre = 2\ngalerkin_orientation = 0\nmass_law = \"equal-density\"\n[grid]\nsize_ratio = [0.8, 1.3]\n",
    )
    .unwrap();
    ok(&["batch", plan.to_str().unwrap(), "--quiet"]);
    let out = std::fs::read_to_string(dir.path().join("plan.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    for l in &lines {
        assert_eq!(l["theory"], "galerkin");
        let s = l["point"]["size_ratio"].as_f64().unwrap();
        let mut d = hcs(&[
            "--size-ratio",
            &s.to_string(),
            "--mass-ratio",
            &(s * s * s).to_string(),
        ]);
        let reproduce = d["provenance"]["reproduce"].as_str().unwrap().to_string();
        assert!(
            reproduce.contains("--theory galerkin --galerkin-spin-nodes 8 --galerkin-laguerre 2")
        );
        d.as_object_mut().unwrap().remove("provenance");
        let r = &l["result"];
        for k in ["theta", "zeta"] {
            same(
                r["host"][k].as_f64().unwrap(),
                d["host"][k].as_f64().unwrap(),
                k,
            );
        }
        for k in ["tau_tr", "tau_rot"] {
            same(
                r["impurity"][k].as_f64().unwrap(),
                d["impurity"][k].as_f64().unwrap(),
                k,
            );
        }
        let keys =
            |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(keys(r), keys(&d));
        assert_eq!(
            r["convergence"]["certificate"]["status"],
            d["convergence"]["certificate"]["status"]
        );
    }
}

/// hcs --theory galerkin --json has the top-level keys of the other theories plus the
/// convergence report.
#[test]
fn hcs_json_has_the_keys_of_the_other_theories() {
    let keys = |v: &serde_json::Value| {
        v.as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect::<std::collections::BTreeSet<_>>()
    };
    let g = keys(&hcs(&[]));
    let s: serde_json::Value =
        serde_json::from_str(&ok(&["hcs", "--json", "--theory", "sonine"])).unwrap();
    let m: serde_json::Value = serde_json::from_str(&ok(&["hcs", "--json"])).unwrap();
    for k in keys(&m) {
        assert!(g.contains(&k), "{k} missing: {g:?}");
    }
    assert!(g.contains("maxwellian") && keys(&s).contains("maxwellian"));
    assert!(g.contains("convergence"));
}

/// fig2a with --theory all: Galerkin rows in the CSV with their certificate, drawn only where
/// certified; the certified values equal the sweep's at the same sizes (default ladder).
#[test]
fn figure_fig2a_draws_certified_galerkin_points() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    ok(&[
        "figure",
        "fig2a",
        "--quick",
        "--theory-only",
        "--theory",
        "all",
        "--out-dir",
        d,
        "--quiet",
    ]);
    let csv = std::fs::read_to_string(dir.path().join("data/fig2a.csv")).unwrap();
    let g: Vec<Vec<String>> = csv
        .lines()
        .filter(|l| l.contains(",galerkin,tau_rot,"))
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(g.len(), 60);
    let certified = g.iter().filter(|r| r[5] == "true").count();
    assert!(certified > 20 && certified < 60, "{certified}");
    let svg = std::fs::read_to_string(dir.path().join("fig2a.svg")).unwrap();
    assert!(svg.contains("Galerkin theory"));
    assert!(svg.contains("not converged"));
    // one certified size against sweep --theory galerkin at the figures' orientation level
    // (figures::theories::FIGURE_ORIENTATION, E = 1, its default resolution) at that size
    let row = g.iter().find(|r| r[5] == "true").unwrap();
    let s: f64 = row[0].parse().unwrap();
    let e = roughgas::figures::theories::FIGURE_ORIENTATION.to_string();
    let sweep = ok(&[
        "sweep",
        "--vary",
        "size-ratio",
        "--from",
        &row[0],
        "--to",
        &row[0],
        "--points",
        "1",
        "--mass-law",
        "equal-density",
        "--theory",
        "galerkin",
        "--galerkin-orientation",
        &e,
    ]);
    let r = &rows(&sweep)[0];
    assert_eq!(r["galerkin_status"], "converged", "{s}");
    same(row[3].parse().unwrap(), num(r, "tau_rot"), "tau_rot");
}

/// Bad input: exit 2 naming the flag (or plan key) and the allowed range; disks refused
/// everywhere.
#[test]
fn bad_galerkin_input_is_refused_naming_it() {
    let sweep = |extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "--vary",
            "size-ratio",
            "--from",
            "0.5",
            "--to",
            "1",
            "--points",
            "2",
            "--theory",
            "galerkin",
        ];
        a.extend_from_slice(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            sweep(&["--galerkin-spin-nodes", "99"]),
            vec!["--galerkin-spin-nodes", "[6, 64]"],
        ),
        (
            sweep(&["--galerkin-spin-nodes", "5"]),
            vec!["--galerkin-spin-nodes", "[6, 64]"],
        ),
        (
            sweep(&["--galerkin-laguerre", "1"]),
            vec!["--galerkin-laguerre", "[2, 6]"],
        ),
        (
            sweep(&["--galerkin-decades", "0.5"]),
            vec!["--galerkin-decades", "[1, 8]"],
        ),
        (sweep(&["--dimension", "2"]), vec!["--dimension", "3D only"]),
        (sweep(&["--sonine-level", "linear"]), vec!["--sonine-level"]),
        (
            sweep(&["--concentration", "0.1"]),
            vec!["--theory", "tracer"],
        ),
    ];
    for (a, names) in &cases {
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        refused(&a, names);
    }
    refused(
        &["hcs", "--theory", "galerkin", "--dimension", "2"],
        &["--dimension", "3D only"],
    );
    refused(
        &["hcs", "--theory", "galerkin", "--sonine-level", "linear"],
        &["--sonine-level"],
    );
    refused(
        &[
            "figure",
            "fig2a",
            "--quick",
            "--theory-only",
            "--theory",
            "all",
            "--dimension",
            "2",
        ],
        &["--dimension", "3D only"],
    );
    refused(
        &["figure", "cumulants", "--quick", "--theory", "galerkin"],
        &["--theory", "fig2a, fig2b, stability-map, accuracy-vs-cost"],
    );
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("p.toml");
    let batch = |text: &str, extra: &[&str], names: &[&str]| {
        std::fs::write(&plan, text).unwrap();
        let mut a = vec!["batch", plan.to_str().unwrap(), "--quiet"];
        a.extend_from_slice(extra);
        refused(&a, names);
    };
    batch(
        "galerkin_spin_nodes = 8\n",
        &[],
        &["galerkin_spin_nodes", "Galerkin theory"],
    );
    batch(
        "theory = \"galerkin\"\ngalerkin_laguerre = 0\n",
        &[],
        &["galerkin_laguerre", "[2, 6]"],
    );
    batch(
        "theory = \"galerkin\"\n",
        &["--galerkin-spin-nodes", "3"],
        &["--galerkin-spin-nodes", "[6, 64]"],
    );
    batch(
        "theory = \"galerkin\"\n",
        &["--dimension", "2"],
        &["--dimension", "3D only"],
    );
    batch(
        "theory = \"galerkin\"\n[base.physics]\nconcentration = 0.2\n",
        &[],
        &["physics.concentration", "tracer"],
    );
    batch(
        "",
        &["--galerkin-decades", "2"],
        &["--galerkin-decades", "Galerkin theory"],
    );
}

/// accuracy-vs-cost's Galerkin rows (one point with both rungs and host; a sweep point on a
/// host ladder solved once) carry the certified answer of hcs at the scene (their costs are
/// measured by examples/galerkin_cost.rs, not asserted here).
#[test]
fn accuracy_cost_galerkin_rows_equal_hcs() {
    use roughgas::figures::sim::Source;
    use roughgas::figures::FigureTheory;
    let p = roughgas::ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.343, 0.7).unwrap();
    // E = 0 only here (E = 1, 12-50 s: tests/gface_stability_map.rs, ignored by default)
    let rows = roughgas::figures::accuracy_cost::theory_rows_at(&p, FigureTheory::Galerkin, &[0]);
    assert_eq!(rows.len(), 2);
    let d = hcs_at(&E0, &["--size-ratio", "0.7", "--mass-ratio", "0.343"]);
    assert_eq!(d["convergence"]["certificate"]["status"], "converged");
    for r in &rows {
        assert_eq!(r.source, Source::Galerkin);
        same(
            r.tau_tr.mean,
            d["impurity"]["tau_tr"].as_f64().unwrap(),
            "tau_tr",
        );
        same(
            r.tau_rot.mean,
            d["impurity"]["tau_rot"].as_f64().unwrap(),
            "tau_rot",
        );
    }
    assert_eq!(rows[1].role, "sweep point");
}

/// The orientation level E (galerkin.md §8) reaches the theory through every route that takes
/// it: a batch plan's `galerkin_orientation` gives the numbers of `hcs --galerkin-orientation 1`
/// at the same point (which differ from E = 0 by far more than rounding at the runaway,
/// §10: τ_rot ~15 % at σ1/σ2 1.5), hcs's reproduce line carries the flag and reruns to the same
/// document, and bad values are refused naming the key.
#[test]
fn orientation_level_reaches_batch_and_reproduce() {
    let res = ["--galerkin-spin-nodes", "6", "--galerkin-laguerre", "2"];
    let at = ["--size-ratio", "1.5", "--mass-ratio", "3.375"];
    let e1 = hcs_at(&res, &[&at[..], &["--galerkin-orientation", "1"]].concat());
    let e0 = hcs_at(&res, &[&at[..], &E0].concat());
    let tau = |d: &serde_json::Value| d["impurity"]["tau_rot"].as_f64().unwrap();
    assert!(
        (tau(&e1) / tau(&e0) - 1.0).abs() > 0.02,
        "E changes the answer"
    );
    assert_eq!(e1["convergence"]["rungs"][1]["orientation"], 1);
    assert!(e0["convergence"]["rungs"][1].get("orientation").is_none());

    // the reproduce line reruns to the same document
    let reproduce = e1["provenance"]["reproduce"].as_str().unwrap();
    assert!(
        reproduce.contains("--galerkin-orientation 1"),
        "{reproduce}"
    );
    let again = shell(reproduce, &std::env::current_dir().unwrap()).json();
    assert_eq!(again, e1);

    // batch: the plan key gives hcs's numbers at E = 1
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.toml");
    std::fs::write(
        &plan,
        "theory = \"galerkin\"\ngalerkin_spin_nodes = 6\ngalerkin_laguerre = 2\ngalerkin_orientation = 1\n[grid]\nsize_ratio = [1.5]\nmass_ratio = [3.375]\n",
    )
    .unwrap();
    ok(&["batch", plan.to_str().unwrap(), "--quiet"]);
    let line: serde_json::Value = serde_json::from_str(
        std::fs::read_to_string(dir.path().join("plan.jsonl"))
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    same(tau(&line["result"]), tau(&e1), "batch tau_rot at E = 1");

    std::fs::write(&plan, "theory = \"galerkin\"\ngalerkin_orientation = 2\n").unwrap();
    refused(
        &["batch", plan.to_str().unwrap(), "--quiet"],
        &["galerkin_orientation", "[0, 1]"],
    );
    std::fs::write(&plan, "galerkin_orientation = 1\n").unwrap();
    refused(
        &["batch", plan.to_str().unwrap(), "--quiet"],
        &["galerkin_orientation", "Galerkin theory"],
    );
}

/// hcs's `convergence.status` is the word of sweep's `galerkin_status` column at every scene,
/// also where there is no answer to certify: beta = -1 (no host HCS: the certificate says
/// `not_converged`) and beta12 = -1 (the host converged, the impurity has no HCS: the
/// certificate says `converged`) are `failed` in both; the table says `status: failed` and
/// no "NOT converged ... these numbers are not a prediction" where it printed no numbers.
#[test]
fn hcs_status_is_the_sweep_status_where_nothing_is_certified() {
    // the default ladder (E = 1, K 20, P 5 against K 16, P 4), where the default scene and
    // the host at beta12 = -1 converge
    for (extra, cert, status) in [
        (vec![], "converged", "converged"),
        (vec!["--beta", "-1"], "not_converged", "failed"),
        (vec!["--beta12", "-1"], "converged", "failed"),
    ] {
        let d = hcs_at(&[], &extra);
        assert_eq!(d["convergence"]["certificate"]["status"], cert, "{extra:?}");
        assert_eq!(d["convergence"]["status"], status, "{extra:?}");
        let mut a = vec![
            "sweep", "--theory", "galerkin", "--vary", "alpha", "--from", "0.9", "--to", "0.9",
            "--points", "1",
        ];
        a.extend_from_slice(&extra);
        let r = rows(&ok(&a));
        assert_eq!(r[0]["galerkin_status"], status, "{extra:?}");
        let mut t = vec!["hcs", "--theory", "galerkin"];
        t.extend_from_slice(&extra);
        let text = ok(&t);
        assert!(text.contains(&format!("  status: {status}\n")), "{text}");
        if status == "failed" {
            assert!(!text.contains("not a prediction"), "{text}");
        }
    }
}
