//! The stability map's Galerkin theory (issue 19 step 3; derivations/galerkin.md §6.3): each
//! coarse cell is the impurity on its (alpha, beta)'s host ladder with its certificate; the
//! map's shared host gives the numbers of an independent solve; only certified cells are
//! binned by their deviation from DSMC; `figure stability-map --theory galerkin` on disks is
//! refused; the `--galerkin-*` ranges are the ones the certified ladder allows.

mod figures_util;

use figures_util::Svg;
use roughgas::figures::map_galerkin::{add_galerkin, map_ladder, resolution_note};
use roughgas::figures::stability_map::{self, galerkin_class, Grid, MapCell};
use roughgas::model::Dimension;
use roughgas::theory::galerkin::{GalerkinPoint, PointStatus};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_roughgas")
}

/// The quick figure's coarse grid (3 x 3 cells) at `alpha`, with the Galerkin theory at E = 0.
fn quick_cells(alpha: f64) -> Vec<MapCell> {
    let (_, coarse) = stability_map::grids(true, Dimension::Three);
    let mut cells = stability_map::theory_map(alpha, &coarse).unwrap();
    add_galerkin(&mut cells, &map_ladder(0).unwrap()).unwrap();
    cells
}

/// An impurity identical to the host (sigma1/sigma2 = 1, so m1/m2 = 1; same coefficients
/// and kappa) is the host: both ratios are 1 at every cell. Error estimate: the null vector
/// of the impurity's projected system is computed afresh, its floating-point floor ~1e-12
/// relative (galerkin.md §6.2); 1e-9 keeps three decades of margin and fails a 2 % error.
#[test]
fn identical_impurity_cells_have_ratios_one_and_are_certified() {
    let grid = Grid {
        n_beta: 3,
        n_size: 2,
        size_min: 1.0,
        size_max: 1.0,
        beta_range: (-0.5, 0.5),
        dimension: Dimension::Three,
    };
    for alpha in [0.9, 0.7] {
        let mut cells = stability_map::theory_map(alpha, &grid).unwrap();
        add_galerkin(&mut cells, &map_ladder(0).unwrap()).unwrap();
        for c in &cells {
            let g = c.galerkin.as_ref().unwrap();
            assert_eq!(g.status, PointStatus::Converged, "{c:?}");
            for t in [g.tau_tr.unwrap(), g.tau_rot.unwrap()] {
                assert!((t - 1.0).abs() < 1e-9, "alpha {alpha} beta {}: {t}", c.beta);
            }
        }
    }
}

/// The map solves each (alpha, beta)'s host ladder once and every size on it, in parallel;
/// an independent solve (each point its own host ladder, one thread) gives the same numbers
/// bit for bit, and so does a 1-thread pool of the map (thread count does not matter).
#[test]
fn map_cells_equal_independent_solves_at_any_thread_count() {
    let ladder = map_ladder(0).unwrap();
    let cells = quick_cells(0.9);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| quick_cells(0.9));
    assert_eq!(cells, one);
    for c in &cells {
        let p = stability_map::scene(0.9, c.beta, c.size_ratio).unwrap();
        let g = GalerkinPoint::solve(&p, &ladder, None).unwrap();
        let m = c.galerkin.as_ref().unwrap();
        assert_eq!(m.status, g.status(), "{c:?}");
        assert_eq!(m.change.map(f64::to_bits), g.change().map(f64::to_bits));
        assert_eq!(
            m.tau_tr.map(f64::to_bits),
            g.finest().tau_tr.map(f64::to_bits)
        );
        assert_eq!(
            m.tau_rot.map(f64::to_bits),
            g.finest().tau_rot.map(f64::to_bits)
        );
    }
    // the runaway corner (sigma1/sigma2 3) is not certified, the middle row is
    assert!(cells
        .iter()
        .any(|c| c.galerkin.as_ref().unwrap().status == PointStatus::NotConverged));
    assert!(cells
        .iter()
        .any(|c| c.galerkin.as_ref().unwrap().status == PointStatus::Converged));
}

/// Against a stand-in DSMC exactly 3 % below the Galerkin answer, every certified cell is in
/// the "2 - 5 %" bin with deviation 0.03; not_converged and failed cells get their own classes
/// whatever the numbers; a non-stationary DSMC cell and an unsimulated one too. The SVG shows
/// the classes and the resolution note; the CSV has the Galerkin columns only with Galerkin.
#[test]
fn only_certified_cells_are_binned_and_the_figure_says_so() {
    // alpha 0.7: six of the nine quick cells are certified (three are used up below)
    let mut cells = quick_cells(0.7);
    let without: Vec<MapCell> = cells
        .iter()
        .map(|c| MapCell {
            galerkin: None,
            ..c.clone()
        })
        .collect();
    for c in cells.iter_mut() {
        let g = c.galerkin.clone().unwrap();
        c.dsmc_tau_tr = g.tau_tr.map(|v| (v / 1.03, 0.001));
        c.dsmc_tau_rot = g.tau_rot.map(|v| (v / 1.03, 0.001));
        c.dsmc_stationary = Some(true);
    }
    // one certified cell made failed, one with a non-stationary DSMC, one unsimulated
    let conv: Vec<usize> = (0..cells.len())
        .filter(|&k| cells[k].galerkin.as_ref().unwrap().status == PointStatus::Converged)
        .collect();
    assert!(conv.len() >= 4, "{conv:?}");
    {
        let g = cells[conv[0]].galerkin.as_mut().unwrap();
        g.status = PointStatus::Failed;
        g.tau_tr = None;
        g.tau_rot = None;
    }
    cells[conv[1]].dsmc_stationary = Some(false);
    cells[conv[2]].dsmc_stationary = None;
    for (k, c) in cells.iter().enumerate() {
        let g = c.galerkin.as_ref().unwrap();
        let want = match (k, g.status) {
            (_, PointStatus::Failed) => 7,
            (_, PointStatus::NotConverged) => 8,
            _ if k == conv[1] => 5,
            _ if k == conv[2] => 6,
            _ => {
                assert!((c.galerkin_deviation().unwrap() - 0.03).abs() < 1e-12);
                1
            }
        };
        assert_eq!(galerkin_class(c), want, "{c:?}");
        if g.status != PointStatus::Converged {
            assert_eq!(
                c.galerkin_deviation(),
                None,
                "no deviation of an uncertified cell"
            );
        }
    }
    let notes = resolution_note(&map_ladder(0).unwrap());
    let theory = vec![(0.7, without.clone())];
    let dev = vec![(0.7, cells.clone())];
    let svg = Svg::parse(
        &stability_map::figure_galerkin(&theory, &dev, false, Some(&notes))
            .to_svg()
            .unwrap(),
    );
    svg.assert_texts(&[
        "Galerkin: not converged (eq. 6.1)",
        "Galerkin: failed (no answer)",
        "2 – 5 %",
        "DSMC not stationary",
        "K 12, P 3, 3 decades, E = 0, certified against K 8, P 2 (eq. 6.1)",
    ]);
    assert!(svg.has_text_containing("relative deviation Galerkin theory vs DSMC"));
    assert!(!svg.has_text_containing("relative deviation Maxwellian theory"));
    // without Galerkin data: no panel, the CSV's columns unchanged
    let plain = Svg::parse(
        &stability_map::figure_galerkin(&theory, &[(0.7, without.clone())], false, Some(&notes))
            .to_svg()
            .unwrap(),
    );
    assert!(!plain.has_text_containing("Galerkin"));
    let csv = stability_map::to_csv(&theory, &dev, serde_json::json!({}));
    let csv0 = stability_map::to_csv(&theory, &[(0.7, without)], serde_json::json!({}));
    assert_eq!(csv.header.len(), csv0.header.len() + 6);
    assert_eq!(&csv.header[csv0.header.len()..][..1], ["galerkin_status"]);
    let status_col = csv0.header.len();
    let words: std::collections::BTreeSet<&str> = csv.rows[csv.rows.len() - cells.len()..]
        .iter()
        .map(|r| r[status_col].as_str())
        .collect();
    assert_eq!(
        words,
        ["converged", "failed", "not_converged"]
            .into_iter()
            .collect()
    );
}

/// `figure stability-map --theory galerkin` on disks: exit 2 naming --dimension and 3.
#[test]
fn disks_with_galerkin_are_refused() {
    let out = std::env::temp_dir().join(format!("gface_map_2d_{}", std::process::id()));
    for theory in ["galerkin", "all"] {
        let o = Command::new(bin())
            .args([
                "figure",
                "stability-map",
                "--quick",
                "--dimension",
                "2",
                "--theory",
                theory,
            ])
            .arg("--out-dir")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{theory}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("--dimension") && err.contains("3 with --theory galerkin"),
            "{err}"
        );
        assert!(!out.join("stability-map-2d.svg").exists());
    }
}

/// `--galerkin-laguerre` and `--galerkin-spin-nodes`: one message with the range the
/// certified ladder allows ([2, 6] and [6, 64]; the coarser rung is K - 4, P - 1), on either
/// side of it, in hcs, sweep and batch; exit 2.
#[test]
fn resolution_flags_name_the_true_range() {
    let cases = [
        ("--galerkin-laguerre", "1", "[2, 6]"),
        ("--galerkin-laguerre", "7", "[2, 6]"),
        ("--galerkin-spin-nodes", "5", "[6, 64]"),
        ("--galerkin-spin-nodes", "65", "[6, 64]"),
    ];
    let plan = std::env::temp_dir().join(format!("gface_plan_{}.toml", std::process::id()));
    std::fs::write(&plan, "theory = \"galerkin\"\n[grid]\nsize_ratio = [1.0]\n").unwrap();
    for (flag, v, range) in cases {
        let commands: [Vec<String>; 3] = [
            ["hcs", "--theory", "galerkin"].map(String::from).to_vec(),
            [
                "sweep", "--theory", "galerkin", "--vary", "alpha", "--from", "0.8", "--to", "0.9",
                "--points", "2",
            ]
            .map(String::from)
            .to_vec(),
            vec![
                "batch".into(),
                plan.display().to_string(),
                "--theory".into(),
                "galerkin".into(),
            ],
        ];
        for mut a in commands {
            a.extend([flag.to_string(), v.to_string()]);
            let o = Command::new(bin()).args(&a).output().unwrap();
            assert_eq!(o.status.code(), Some(2), "{a:?}");
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                err.contains(&format!("invalid value {v} for `{flag}`: allowed {range}")),
                "{a:?}: {err}"
            );
        }
    }
    // a plan's keys: the same ranges, named as the key
    for (key, v, range) in [
        ("galerkin_laguerre", 1, "[2, 6]"),
        ("galerkin_spin_nodes", 70, "[6, 64]"),
    ] {
        std::fs::write(
            &plan,
            format!("theory = \"galerkin\"\n{key} = {v}\n[grid]\nsize_ratio = [1.0]\n"),
        )
        .unwrap();
        let o = Command::new(bin())
            .arg("batch")
            .arg(&plan)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{key}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(key) && err.contains(&format!("allowed {range}")),
            "{err}"
        );
    }
    // the ends of the ranges are accepted
    for (flag, v) in [("--galerkin-laguerre", "2"), ("--galerkin-spin-nodes", "6")] {
        let o = Command::new(bin())
            .args(["hcs", "--theory", "galerkin", "--json", flag, v])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{flag} {v}");
    }
    let _ = std::fs::remove_file(plan);
}

/// accuracy-vs-cost offers a Galerkin point per orientation level (E = 0 and E = 1), each a
/// one-point and a sweep-point row with its cost, drawn with its own legend entry and
/// deviation line (rows made by hand here: the E = 1 rows of a real solve are checked in the test below).
#[test]
fn accuracy_vs_cost_draws_a_galerkin_point_per_level() {
    use roughgas::figures::accuracy_cost::{self, galerkin_role, CostRow, GALERKIN_LEVELS};
    use roughgas::figures::sim::{Source, Value};
    assert_eq!(GALERKIN_LEVELS, [0, 1]);
    let v = |m: f64| Value {
        mean: m,
        stderr: 0.001,
        stationary: true,
    };
    let row = |source, role, cpu: f64, tr: f64| CostRow {
        source,
        role,
        hosts: 0,
        collisions_per_particle: 0.0,
        replicas: 0,
        cpu_seconds: cpu,
        tau_tr: v(tr),
        tau_rot: v(tr),
    };
    let mut rows = vec![row(Source::Dsmc, "reference", 10.0, 0.5)];
    for (e, cpu, tr) in [(0, 0.01, 0.51), (1, 20.0, 0.501)] {
        rows.push(row(Source::Galerkin, galerkin_role(false, e), cpu, tr));
        rows.push(row(Source::Galerkin, galerkin_role(true, e), cpu / 2.0, tr));
    }
    let svg = Svg::parse(&accuracy_cost::figure(&rows, "test").to_svg().unwrap());
    for label in [
        "Galerkin theory E = 0, one point (both rungs): 1.0e-2 s per point, deviation 2.00 %",
        "Galerkin theory E = 1, one point (both rungs): 2.0e1 s per point, deviation 0.20 %",
        "Galerkin theory E = 1, sweep point (host ladder solved once): 1.0e1 s per point, deviation 0.20 %",
    ] {
        assert!(svg.has_text_containing(label), "{label}: {:?}", svg.texts());
    }
    svg.assert_texts(&[
        "Galerkin theory E = 0 deviation from converged DSMC",
        "Galerkin theory E = 1 deviation from converged DSMC",
    ]);
}

/// The E = 1 rows of accuracy-vs-cost carry hcs --galerkin-orientation 1's certified answer at
/// the seed scene (or none where it is not certified), the sweep point costing less than the
/// point with its host. One E = 1 solve at the default ladder, ~1 s since galerkin.md §12 (was 12-50 s).
#[test]
fn accuracy_cost_e1_rows_equal_hcs() {
    use roughgas::figures::accuracy_cost::theory_rows_at;
    use roughgas::figures::sim::Source;
    use roughgas::figures::FigureTheory;
    let p = roughgas::figures::fig2::scene(0.9, 0.5).unwrap();
    let rows = theory_rows_at(&p, FigureTheory::Galerkin, &[1]);
    assert_eq!(rows.len(), 2);
    let o = Command::new(bin())
        .args([
            "hcs",
            "--theory",
            "galerkin",
            "--galerkin-orientation",
            "1",
            "--json",
        ])
        .args(["--size-ratio", "0.5", "--mass-ratio", "0.125"])
        .output()
        .unwrap();
    let d: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let certified = d["convergence"]["certificate"]["status"] == "converged";
    for r in &rows {
        assert_eq!(r.source, Source::Galerkin);
        let want = d["impurity"]["tau_rot"].as_f64().filter(|_| certified);
        assert_eq!(r.tau_rot.mean.is_finite().then_some(r.tau_rot.mean), want);
    }
    assert_eq!(rows[0].role, "run (E = 1)");
    assert!(rows[1].cpu_seconds < rows[0].cpu_seconds);
}
