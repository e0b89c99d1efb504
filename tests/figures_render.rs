//! Every figure renders from a small data set with its expected series, axis labels and legend
//! entries (checked by parsing the SVG), and the figure data obey the physics they plot.

mod figures_util;

use figures_util::{StandIn, Svg};
use roughgas::figures::sim::{RunSize, Source, Value};
use roughgas::figures::{
    accuracy_cost, branches, cumulants, curves::Curves, fig2, stability_map, transient,
    FigureTheory,
};
use roughgas::theory::RootKind;

const BLUE: &str = "#0072B2";
const RED: &str = "#D55E00";

fn small_run() -> RunSize {
    RunSize {
        hosts: 100,
        impurities: 10,
        collisions_per_particle: 10.0,
        replicas: 1,
        seed: 1,
    }
}

fn dsmc_stand_in(stationary_below: f64) -> StandIn {
    StandIn {
        source: Source::Dsmc,
        factor: 1.02,
        stationary_below,
    }
}

#[test]
fn fig2_theory_is_one_for_an_impurity_identical_to_the_host() {
    // sigma1/sigma2 = 1 with m1/m2 = 1^3 and equal coefficients: the impurity is a host particle.
    for alpha in [0.9, 0.7] {
        let spec = fig2::Fig2Spec {
            alpha,
            theory_sizes: vec![0.5, 1.0, 2.0],
            sim_sizes: vec![],
            md_sizes: vec![],
            dsmc: None,
            md: None,
            until_stationary: None,
            sonine: false,
            md_packings: None,
            md_runaway: None,
            dimension: Default::default(),
        };
        let d = fig2::compute(&spec, None, None, true).unwrap();
        for q in fig2::QUANTITIES {
            let at1 = d
                .select(Source::Theory, q)
                .into_iter()
                .find(|r| r.x == 1.0)
                .unwrap()
                .value;
            assert!((at1 - 1.0).abs() < 1e-9, "alpha {alpha} {q} = {at1}");
        }
        // heavier (larger, equal-density) impurities are hotter than the host, lighter ones colder
        let tr = d.select(Source::Theory, "tau_tr");
        assert!(tr[0].value < 1.0 && tr[2].value > 1.0, "{:?}", tr);
    }
}

#[test]
fn fig2_renders_theory_lines_filled_dsmc_open_md_and_marks_non_stationary_points() {
    let spec = fig2::Fig2Spec {
        alpha: 0.9,
        theory_sizes: fig2::log_grid(0.5, 2.0, 20),
        sim_sizes: vec![0.5, 1.0, 1.5],
        md_sizes: vec![0.5, 1.0, 1.5],
        dsmc: Some(small_run()),
        md: Some(small_run()),
        until_stationary: None,
        sonine: false,
        md_packings: None,
        md_runaway: None,
        dimension: Default::default(),
    };
    let dsmc = dsmc_stand_in(1.2); // the size 1.5 point is "not stationary"
    let md = StandIn {
        source: Source::Md,
        factor: 0.98,
        stationary_below: 10.0,
    };
    let mut data = fig2::compute(&spec, Some(&dsmc), Some(&md), true).unwrap();
    data.notes.push("a note for the legend".into());
    let svg = Svg::parse(&fig2::figure(&data, 0.9, "fig2a").to_svg().unwrap());
    svg.assert_texts(&[
        "σ1/σ2",
        "temperature ratio",
        "T1tr/T2tr Maxwellian theory",
        "T1rot/T2rot Maxwellian theory",
        "T1tr/T2tr DSMC",
        "T1rot/T2rot DSMC",
        "T1tr/T2tr DSMC (not stationary)",
        "T1rot/T2rot DSMC (not stationary)",
        "T1tr/T2tr MD",
        "T1rot/T2rot MD",
        "a note for the legend",
    ]);
    assert!(svg.has_text_containing("fig2a: α = 0.9"));
    // Maxwellian theory lines: 20 points each (solid blue and red)
    assert_eq!(svg.longest_line(BLUE), 20);
    // DSMC: 2 stationary sizes x 2 quantities filled circles + 2 legend samples
    assert_eq!(svg.circles(true), 2 * 2 + 2);
    // non-stationary: one cross per quantity + legend samples
    assert_eq!(svg.crosses(BLUE), 2);
    assert_eq!(svg.crosses(RED), 2);
    // error bars on every simulation point in range: DSMC 3 + MD 3 per colour
    assert_eq!(svg.error_bars(BLUE), 6);
    // MD are open squares: rect elements without fill in blue/red, 3 points + legend each
    let csv = data.to_csv(serde_json::json!({"test": true}));
    let back = Curves::from_csv(
        &roughgas::figures::table::Csv::parse(&csv.to_text()).unwrap(),
        "size_ratio",
        &fig2::CSV_QUANTITIES,
    )
    .unwrap();
    assert_eq!(back.rows.len(), data.rows.len());
    assert_eq!(back.notes, data.notes);
    for (a, b) in back.rows.iter().zip(&data.rows) {
        assert_eq!(
            (a.x, a.source, a.quantity, a.stationary),
            (b.x, b.source, b.quantity, b.stationary)
        );
        assert!(a.value == b.value || (a.value.is_nan() && b.value.is_nan()));
    }
}

#[test]
fn fig2_shades_sizes_without_theory_hcs() {
    let mut d = Curves::new("size_ratio");
    for (k, x) in [0.5, 1.0, 1.5, 2.0, 2.5].iter().enumerate() {
        d.theory(*x, "tau_tr", if k < 3 { Some(1.0 + x) } else { None });
        d.theory(*x, "tau_rot", if k < 3 { Some(2.0 * x) } else { None });
    }
    assert_eq!(fig2::no_hcs_ranges(&d), vec![(1.75, 2.5)]);
    let svg = Svg::parse(&fig2::figure(&d, 0.7, "fig2b").to_svg().unwrap());
    assert!(
        svg.has_text("no HCS in theory (σ1/σ2 > 1.75)"),
        "{:?}",
        svg.texts()
    );
    // the theory line stops where the HCS does: 3 points
    assert_eq!(svg.longest_line(BLUE), 3);
}

#[test]
fn branches_have_four_roots_one_physical_and_obey_the_speed_variable() {
    let sizes = [0.5, 1.0, 1.4, 2.0];
    let rows = branches::compute(0.9, &sizes).unwrap();
    for &s in &sizes {
        let at: Vec<_> = rows.iter().filter(|r| r.size_ratio == s).collect();
        assert_eq!(at.len(), 4, "the quartic has four roots at size {s}");
        let phys: Vec<_> = at.iter().filter(|r| r.physical).collect();
        assert_eq!(phys.len(), 1, "one physical branch at size {s}");
        let p = phys[0];
        assert_eq!(p.kind, RootKind::Stable);
        // x = sqrt(1 + tau_tr/mu) with mu = m1/m2 = s^3 (derivations/impurity-hcs.md eq. 2.2)
        let mu = s * s * s;
        assert!(
            p.im == 0.0 && (p.re - (1.0 + p.tau_tr.unwrap() / mu).sqrt()).abs() < 1e-9 * p.re,
            "{p:?}"
        );
        // the physical branch is the one fig2 plots
        let h = roughgas::theory::impurity_hcs(&fig2::scene(0.9, s).unwrap());
        assert_eq!(p.tau_tr, h.tau_tr());
    }
    let svg = Svg::parse(&branches::figure(&rows, 0.9).to_svg().unwrap());
    svg.assert_texts(&["σ1/σ2", "physical branch", "real, positive, stable"]);
    assert!(svg.has_text_containing("Re x"));
    // highlighted physical line through all four sizes, in black
    assert_eq!(svg.longest_line("#000000"), 4);
    let csv = branches::to_csv(&rows, serde_json::json!({}));
    assert_eq!(csv.rows.len(), 16);
}

#[test]
fn transient_starts_at_equal_temperatures_and_relaxes_to_the_hcs() {
    let problem = fig2::scene(0.9, 0.5).unwrap();
    let spec = transient::TransientSpec {
        problem,
        t_max: 400.0,
        theory_points: 81,
        sim_points: 10,
        dsmc: Some(small_run()),
    };
    let sim = dsmc_stand_in(10.0);
    let data = transient::compute(&spec, Some(&sim)).unwrap();
    let first = |q| data.select(Source::Theory, q)[0].value;
    let last = |q: &str| data.select(Source::Theory, q).last().unwrap().value;
    for q in transient::QUANTITIES {
        assert_eq!(first(q), 1.0, "{q} starts at 1");
    }
    let h = roughgas::theory::impurity_hcs(&problem);
    let host = roughgas::theory::host_hcs(&problem).theta().unwrap();
    assert!(
        (last("tau_tr") / h.tau_tr().unwrap() - 1.0).abs() < 1e-3,
        "time integration reaches the quartic's root"
    );
    assert!((last("tau_rot") / h.tau_rot().unwrap() - 1.0).abs() < 1e-3);
    assert!((last("theta") / host - 1.0).abs() < 1e-3);
    let svg = Svg::parse(&transient::figure(&data, "transient test").to_svg().unwrap());
    svg.assert_texts(&[
        "time (collisions per host particle)",
        "temperature ratio",
        "T1tr/T2tr theory",
        "T1rot/T2rot theory",
        "T2rot/T2tr theory",
        "T1tr/T2tr DSMC (replica average)",
        "T2rot/T2tr DSMC (replica average)",
    ]);
    assert_eq!(svg.longest_line(BLUE), 81);
    // the stand-in series has 41 samples at t <= 20, thinned to 10-ish symbols per quantity
    let n = data.select(Source::Dsmc, "tau_tr").len();
    assert!((10..=21).contains(&n), "{n}");
    assert_eq!(svg.circles(true), 3 * n + 3);
}

#[test]
fn cumulants_render_host_and_impurity_panels_with_the_maxwellian_reference() {
    let sim = dsmc_stand_in(1.2);
    let data = cumulants::compute(0.9, &[0.5, 1.0, 1.5], small_run(), None, &sim, true).unwrap();
    assert_eq!(data.rows.len(), 3 * 8);
    let svg = Svg::parse(&cumulants::figure(&data, 0.9).to_svg().unwrap());
    svg.assert_texts(&[
        "host cumulant",
        "impurity cumulant",
        "Maxwellian (0)",
        "a20 DSMC",
        "a02 DSMC",
        "a11 DSMC",
        "a20 DSMC (not stationary)",
    ]);
    // 2 panels x 4 cumulants x 2 stationary sizes, + 4 legend samples per panel
    assert_eq!(svg.circles(true), 2 * (4 * 2 + 4));
}

#[test]
fn stability_map_smooth_limit_has_no_hcs_and_deviation_bins_follow_the_data() {
    let grid = stability_map::Grid {
        n_beta: 5,
        n_size: 4,
        size_min: 0.5,
        size_max: 2.0,
        beta_range: (-1.0, 1.0),
        dimension: Default::default(),
    };
    let th = stability_map::theory_map(0.9, &grid).unwrap();
    assert_eq!(th.len(), 20);
    for c in &th {
        // beta12 = -1: the impurity's spin is decoupled, no HCS for T1rot/T2rot
        assert_eq!(c.hcs, c.beta > -1.0, "{c:?}");
    }
    // cell extents tile the plane
    let area: f64 = th
        .iter()
        .map(|c| (c.beta_range.1 - c.beta_range.0) * (c.size_range.1 / c.size_range.0).ln())
        .sum();
    assert!((area - 2.0 * 4f64.ln()).abs() < 1e-9);

    // deviation map against a stand-in that is off by exactly 3 %: every cell with an HCS in the
    // "2 - 5 %" bin, sizes >= 1.2 flagged not stationary
    let coarse = stability_map::Grid {
        n_beta: 3,
        n_size: 2,
        size_min: 0.5,
        size_max: 2.0,
        beta_range: (-1.0, 1.0),
        dimension: Default::default(),
    };
    let sim = StandIn {
        source: Source::Dsmc,
        factor: 1.0 / 1.03,
        stationary_below: 1.2,
    };
    let dev = stability_map::deviation_map(0.9, &coarse, small_run(), &sim, true).unwrap();
    for c in &dev {
        match stability_map::deviation_class(c) {
            1 => {
                assert!(c.hcs && c.size_ratio < 1.2 && (c.deviation().unwrap() - 0.03).abs() < 1e-9)
            }
            4 => assert!(!c.hcs),
            5 => assert!(c.size_ratio >= 1.2),
            k => panic!("unexpected class {k} for {c:?}"),
        }
    }
    let svg = Svg::parse(
        &stability_map::figure(&[(0.9, th.clone())], &[(0.9, dev.clone())])
            .to_svg()
            .unwrap(),
    );
    svg.assert_texts(&[
        "β = β22 = β12",
        "σ1/σ2, m1/m2 = (σ1/σ2)³",
        "no HCS in theory",
        "2 – 5 %",
        "DSMC not stationary",
        "max over T1tr/T2tr and T1rot/T2rot",
    ]);
    assert!(svg.has_text_containing("relative deviation Maxwellian theory vs DSMC"));
    assert!(
        !svg.has_text_containing("Sonine"),
        "no Sonine panel without Sonine data"
    );
    let csv = stability_map::to_csv(&[(0.9, th)], &[(0.9, dev)], serde_json::json!({}));
    assert_eq!(csv.rows.len(), 20 + 6);
}

#[test]
fn accuracy_vs_cost_measures_error_against_the_converged_run() {
    let v = |m: f64, st: bool| Value {
        mean: m,
        stderr: 0.001,
        stationary: st,
    };
    let row = |source, role, hosts, cpu, tr, rot, st| accuracy_cost::CostRow {
        source,
        role,
        hosts,
        collisions_per_particle: 100.0,
        replicas: 2,
        cpu_seconds: cpu,
        tau_tr: v(tr, st),
        tau_rot: v(rot, st),
    };
    let rows = vec![
        row(Source::Dsmc, "run", 100, 0.01, 0.55, 0.30, true),
        row(Source::Dsmc, "run", 1000, 0.1, 0.505, 0.33, false),
        row(Source::Dsmc, "reference", 10000, 10.0, 0.5, 0.32, true),
        row(Source::Md, "run", 1000, 1.0, 0.52, 0.31, true),
        row(Source::Theory, "run", 0, 1e-5, 0.49, 0.336, true),
    ];
    let e = accuracy_cost::relative_error(&rows[0].tau_tr, &rows[2].tau_tr).unwrap();
    assert!((e.0 - 0.1).abs() < 1e-12 && (e.1 - 0.002).abs() < 1e-12);
    let csv = accuracy_cost::to_csv(&rows, serde_json::json!({}));
    assert!((csv.get(4, "rel_error_tau_rot").unwrap() - 0.05).abs() < 1e-12);
    assert_eq!(csv.get(2, "rel_error_tau_tr"), Some(0.0));
    let svg = Svg::parse(&accuracy_cost::figure(&rows, "test").to_svg().unwrap());
    svg.assert_texts(&[
        "CPU time per point (s)",
        "relative error of T1tr/T2tr (vs converged DSMC)",
        "relative error of T1rot/T2rot (vs converged DSMC)",
        "DSMC runs",
        "DSMC runs (not stationary)",
        "MD runs",
        "converged DSMC: its own relative standard error",
        "Maxwellian theory deviation from converged DSMC",
    ]);
    assert!(
        svg.has_text("Maxwellian theory: 1.0e-5 s per point, deviation 2.00 %"),
        "{:?}",
        svg.texts()
    );
    // one stationary DSMC run per panel (+ legend)
    assert_eq!(svg.circles(true), 2 * 2);
    assert_eq!(svg.crosses("#8C8C8C"), 2 * 2);
}

#[test]
fn accuracy_vs_cost_compute_runs_every_size_and_times_the_theory() {
    let problem = fig2::scene(0.9, 0.5).unwrap();
    let spec = accuracy_cost::CostSpec {
        problem,
        dsmc: vec![
            small_run(),
            RunSize {
                hosts: 1000,
                ..small_run()
            },
        ],
        md: vec![small_run()],
        theory: FigureTheory::Maxwellian,
    };
    let md = StandIn {
        source: Source::Md,
        factor: 0.9,
        stationary_below: 10.0,
    };
    let rows = accuracy_cost::compute(&spec, &dsmc_stand_in(10.0), Some(&md), true).unwrap();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows.iter().filter(|r| r.role == "reference").count(), 1);
    assert_eq!(
        accuracy_cost::reference(&rows).unwrap().hosts,
        1000,
        "the last DSMC run is the reference"
    );
    let th = rows.iter().find(|r| r.source == Source::Theory).unwrap();
    assert!(
        th.cpu_seconds > 0.0 && th.cpu_seconds < 0.01,
        "{}",
        th.cpu_seconds
    );
}

/// The mixture figure's theory: its x1 = 0 point is the tracer theory and the mixture line
/// joins it linearly (mixture.md §2): the relative deviation at x1 = 1e-4 is ten times the one
/// at 1e-5 (within 20 %) and below 1e-4 there; the SVG has both panels with the theory lines.
#[test]
fn mixture_figure_theory_joins_the_tracer_limit() {
    use roughgas::figures::mixture;
    let spec = mixture::MixtureSpec {
        dimension: Default::default(),
        theory_x1: vec![1e-5, 1e-4, 0.5],
        dsmc_x1: vec![],
        md_x1: vec![],
        dsmc: None,
        md: None,
    };
    let data = mixture::compute(&spec, true).unwrap();
    let tracer = roughgas::theory::impurity_hcs(&mixture::scene().unwrap());
    for (q, want) in [
        ("tau_tr", tracer.tau_tr().unwrap()),
        ("tau_rot", tracer.tau_rot().unwrap()),
    ] {
        let rows = data.select(Source::Theory, q);
        assert_eq!(rows[0].x, 0.0);
        assert!((rows[0].value / want - 1.0).abs() < 1e-12, "{q}");
        let (d5, d4) = (rows[1].value / want - 1.0, rows[2].value / want - 1.0);
        assert!(d5.abs() < 1e-4, "{q} at x1 = 1e-5: {d5}");
        assert!(
            (d4 / d5 / 10.0 - 1.0).abs() < 0.2,
            "{q}: not linear ({d5}, {d4})"
        );
    }
    let svg = Svg::parse(&mixture::figure(&data).to_svg().unwrap());
    svg.assert_texts(&[
        "x1 = n1/(n1 + n2)",
        "T1tr/T2tr theory",
        "θ1 = T1rot/T1tr theory",
    ]);
}

/// The mimicry figure's curve of the common-coefficient set is the closed form
/// mu (1 + mu) = 2 sigma12^4 (mixture.md eq. 4.3) and passes through m1/m2 = 1 at equal sizes.
#[test]
fn mimicry_curve_is_the_closed_form_for_common_coefficients() {
    use roughgas::figures::mimicry;
    let sizes = [0.5, 1.0, 2.0, 3.0];
    let data = mimicry::compute(&sizes, &[], None, true).unwrap();
    let rows = data.select(Source::Theory, "mass_ratio_a");
    for (r, &s) in rows.iter().zip(&sizes) {
        let s12 = 0.5 * (1.0 + s);
        let closed = 0.5 * (-1.0 + (1.0 + 8.0 * s12.powi(4)).sqrt());
        assert!(
            (r.value / closed - 1.0).abs() < 1e-9,
            "{s}: {} vs {closed}",
            r.value
        );
    }
    assert!((rows[1].value - 1.0).abs() < 1e-9);
    let svg = Svg::parse(&mimicry::figure(&data).to_svg().unwrap());
    svg.assert_texts(&["m1/m2", "equal density m1/m2 = (σ1/σ2)³"]);
}

/// The stability map's Sonine panel: against a stand-in DSMC exactly 3 % below the Maxwellian
/// theory, the identical impurity (sigma1/sigma2 = 1, Sonine ratios exactly 1 = Maxwellian ones,
/// sonine.md eq. 6.2) deviates by exactly 3 %; every solved cell carries the level-2 Sonine
/// values of `sonine_hcs`; beta = -1 (spins decoupled, no host HCS for the cumulant theory) is
/// marked as not converged; the SVG has the Sonine panel and its classes, the CSV the columns.
#[test]
fn stability_map_sonine_panel_marks_failures_and_deviates_as_the_data_say() {
    use roughgas::theory::sonine::{sonine_hcs, Level, SonineImpurityState};
    let coarse = stability_map::Grid {
        n_beta: 3,
        n_size: 3,
        size_min: 0.5,
        size_max: 2.0,
        beta_range: (-1.0, 1.0),
        dimension: Default::default(),
    };
    let sim = StandIn {
        source: Source::Dsmc,
        factor: 1.0 / 1.03,
        stationary_below: 10.0,
    };
    let mut dev = stability_map::deviation_map(0.9, &coarse, small_run(), &sim, true).unwrap();
    stability_map::add_sonine(&mut dev).unwrap();
    let mut identical = 0;
    for c in &dev {
        let s = c.sonine.as_ref().unwrap();
        let p = stability_map::scene(0.9, c.beta, c.size_ratio).unwrap();
        match sonine_hcs(&p, Level::Quadratic).impurity {
            SonineImpurityState::Hcs(i) => {
                assert_eq!(s.status, "hcs");
                // the map solves by the sweep route (sonine.md §9), sonine_hcs by the general
                // one: the same root to 1e-10
                let rel = |a: f64, b: f64| ((a - b) / b).abs();
                assert!(rel(s.tau_rot.unwrap(), i.tau_rot) < 1e-10, "{c:?}");
                assert!(rel(s.tau_tr.unwrap(), i.tau_tr) < 1e-10, "{c:?}");
            }
            _ => assert_ne!(s.status, "hcs"),
        }
        if c.beta == -1.0 {
            assert_eq!(stability_map::sonine_class(c), 7, "{c:?}");
        }
        if (c.size_ratio - 1.0).abs() < 1e-12 && c.beta > -1.0 {
            assert!((s.tau_tr.unwrap() - 1.0).abs() < 1e-9, "{c:?}");
            assert!((s.tau_rot.unwrap() - 1.0).abs() < 1e-9, "{c:?}");
            assert!((c.sonine_deviation().unwrap() - 0.03).abs() < 1e-8, "{c:?}");
            assert_eq!(stability_map::sonine_class(c), 1, "2 - 5 % bin");
            identical += 1;
        }
    }
    assert_eq!(identical, 2, "beta = 0 and 1 at sigma1/sigma2 = 1");
    let th = stability_map::theory_map(0.9, &coarse).unwrap();
    let svg = Svg::parse(
        &stability_map::figure(&[(0.9, th.clone())], &[(0.9, dev.clone())])
            .to_svg()
            .unwrap(),
    );
    assert!(svg.has_text_containing("relative deviation Maxwellian theory vs DSMC"));
    assert!(svg.has_text_containing("relative deviation Sonine theory vs DSMC"));
    svg.assert_texts(&["Sonine: no convergence", "2 – 5 %"]);
    // without the Maxwellian panels (figure --theory sonine)
    let svg = Svg::parse(
        &stability_map::figure_with(&[(0.9, th.clone())], &[(0.9, dev.clone())], false)
            .to_svg()
            .unwrap(),
    );
    assert!(!svg.has_text_containing("relative deviation Maxwellian theory"));
    assert!(svg.has_text_containing("relative deviation Sonine theory vs DSMC"));
    let csv = stability_map::to_csv(&[(0.9, th)], &[(0.9, dev.clone())], serde_json::json!({}));
    for (k, c) in dev.iter().enumerate() {
        let row = 9 + k;
        assert_eq!(
            csv.get(row, "sonine_tau_rot"),
            c.sonine.as_ref().unwrap().tau_rot
        );
        assert_eq!(csv.get(row, "sonine_deviation"), c.sonine_deviation());
    }
}

/// accuracy-vs-cost with both theories: the Sonine point is the level-2 Sonine HCS of the
/// scene at its measured cost per whole point (tables derived), dearer than the Maxwellian
/// point; its relative error is |Sonine - reference| / reference; the Sonine sweep point has
/// the same values at the cost of a point with host and tables cached (sonine.md §9: ~1e-5 s
/// against ~1e-1 s, so a factor 10 holds under any load); `--theory sonine` drops the
/// Maxwellian point.
#[test]
fn accuracy_vs_cost_has_the_sonine_point_with_its_cost_and_deviation() {
    use roughgas::theory::sonine::{sonine_hcs, Level, SonineImpurityState};
    let problem = fig2::scene(0.9, 0.5).unwrap();
    let mut spec = accuracy_cost::CostSpec {
        problem,
        dsmc: vec![small_run()],
        md: vec![],
        theory: FigureTheory::Both,
    };
    let dsmc = dsmc_stand_in(10.0);
    let rows = accuracy_cost::compute(&spec, &dsmc, None, true).unwrap();
    assert_eq!(rows.len(), 4);
    let mx = rows.iter().find(|r| r.source == Source::Theory).unwrap();
    let so = rows
        .iter()
        .find(|r| r.source == Source::Sonine && r.role == "run")
        .unwrap();
    let sw = rows
        .iter()
        .find(|r| r.source == Source::Sonine && r.role == "sweep point")
        .unwrap();
    assert_eq!(
        (sw.tau_tr.mean, sw.tau_rot.mean),
        (so.tau_tr.mean, so.tau_rot.mean)
    );
    assert!(
        sw.cpu_seconds < 0.1 * so.cpu_seconds,
        "{} vs {}",
        sw.cpu_seconds,
        so.cpu_seconds
    );
    let SonineImpurityState::Hcs(i) = sonine_hcs(&problem, Level::Quadratic).impurity else {
        panic!("the seed scene has a Sonine HCS (sonine.md §8)");
    };
    assert_eq!(so.tau_rot.mean, i.tau_rot);
    assert_eq!(so.tau_tr.mean, i.tau_tr);
    // sonine.md §8: at S = 0.5 the Sonine tau_rot is 8 % below the Maxwellian one
    assert!(so.tau_rot.mean < 0.95 * mx.tau_rot.mean);
    assert!(
        so.cpu_seconds > mx.cpu_seconds,
        "{} vs {}",
        so.cpu_seconds,
        mx.cpu_seconds
    );
    let rf = accuracy_cost::reference(&rows).unwrap();
    let csv = accuracy_cost::to_csv(&rows, serde_json::json!({}));
    let want = (i.tau_rot - rf.tau_rot.mean).abs() / rf.tau_rot.mean;
    let got = csv.get(2, "rel_error_tau_rot").unwrap();
    assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
    let svg = Svg::parse(&accuracy_cost::figure(&rows, "test").to_svg().unwrap());
    assert!(
        svg.has_text_containing("Sonine theory, one point: ")
            && svg.has_text_containing("Sonine theory, sweep point (host, tables cached): "),
        "{:?}",
        svg.texts()
    );
    assert!(svg.has_text_containing("Maxwellian theory: "));
    svg.assert_texts(&["Sonine theory deviation from converged DSMC"]);
    spec.theory = FigureTheory::Sonine;
    let rows = accuracy_cost::compute(&spec, &dsmc, None, true).unwrap();
    assert!(rows.iter().all(|r| r.source != Source::Theory));
    assert_eq!(
        rows.iter().filter(|r| r.source == Source::Sonine).count(),
        2
    );
}
