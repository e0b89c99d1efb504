//! The continued tracer sweep (derivations/impurity-hcs.md §8) against the full route at every
//! row: the same status everywhere, the host's columns and the ratios' columns bit for bit
//! except tau_tr and tau_rot of continued rows, which agree within eq. 8.8's bound
//! `16 eps kappa + 2 eps` (kappa the balance's condition, eq. 8.7). Over every `--vary`
//! parameter, equal-density 0.3..4 (3D and 2D), dense grids through the runaway of tau_rot and
//! across the no_hcs edges (unresolved extreme ratios, beta22 = -1, beta12 = -1), beta12 near -1,
//! and seeded random scenes.

use clap::{FromArgMatches, Parser};
use roughgas::cli::sweep::{prepare, vary, Plan, SweepArgs, TracerRow};
use roughgas::theory::continuation::balance_condition;
use roughgas::theory::host_hcs;
use roughgas::theory::quartic::impurity_rates;

#[derive(Parser)]
#[command(no_binary_name = true)]
struct Wrap {
    #[command(flatten)]
    args: SweepArgs,
}

fn plan(argv: &[String]) -> (Plan, SweepArgs) {
    let w =
        Wrap::from_arg_matches(&<Wrap as clap::CommandFactory>::command().get_matches_from(argv))
            .expect("arguments");
    let (eff, scene) = prepare(&w.args).expect("sweep");
    (Plan::new(&eff, &scene.problem).expect("plan"), eff)
}

/// What a sweep's comparison saw.
#[derive(Debug, Default)]
struct Seen {
    rows: u64,
    continued: u64,
    no_hcs: u64,
    decoupled: u64,
    /// Largest |continued / full - 1| over tau_tr and tau_rot, in units of eps kappa.
    worst_in_kappa: f64,
    /// Largest kappa of a continued row.
    kappa_max: f64,
}

/// Eq. 8.8's bound on |continued / full - 1| for a ratio at condition `kappa`.
fn bound(kappa: f64) -> f64 {
    16.0 * f64::EPSILON * kappa + 2.0 * f64::EPSILON
}

/// Compare every row of the sweep `argv` (flags of `roughgas sweep`) with the full route.
fn compare(argv: &[&str]) -> Seen {
    let argv: Vec<String> = argv.iter().map(|s| s.to_string()).collect();
    let (plan, args) = plan(&argv);
    let mut seen = Seen::default();
    let mut rows: Vec<TracerRow> = Vec::new();
    plan.tracer_rows(0, plan.points, |_, r| rows.push(*r));
    assert_eq!(rows.len() as u64, plan.points);
    for (k, got) in rows.iter().enumerate() {
        let want = plan.full_tracer_row(k as u64).expect("tracer mode");
        let at = format!("{argv:?} row {k}");
        assert_eq!(got.status, want.status, "{at}");
        assert_eq!(got.value.to_bits(), want.value.to_bits(), "{at}");
        for c in 0..4 {
            assert_eq!(
                got.fields[c].map(f64::to_bits),
                want.fields[c].map(f64::to_bits),
                "{at} column {c}"
            );
        }
        seen.rows += 1;
        match got.status {
            "no_hcs" => seen.no_hcs += 1,
            "rotation_decoupled" => seen.decoupled += 1,
            _ => {}
        }
        if !got.continued {
            // the full route itself: bit for bit
            assert_eq!(got, &want, "{at}");
            continue;
        }
        seen.continued += 1;
        assert!(
            k % 1024 != 0,
            "{at}: a block's first row is never continued"
        );
        let p = vary(plan.base(), args.vary, got.value, args.mass_law).expect("valid");
        let host = host_hcs(&p);
        let (tt, tr) = (
            want.fields[4].expect("tau_tr"),
            want.fields[5].expect("tau_rot"),
        );
        let kappa = balance_condition(
            &impurity_rates(&p),
            p.mass_ratio(),
            host.theta().expect("theta"),
            host.zeta(),
            tt,
            tr,
        );
        seen.kappa_max = seen.kappa_max.max(kappa);
        for (c, name) in [(4, "tau_tr"), (5, "tau_rot")] {
            let (g, w) = (
                got.fields[c].expect("value"),
                want.fields[c].expect("value"),
            );
            let d = (g / w - 1.0).abs();
            assert!(
                d <= bound(kappa),
                "{at}: {name} {g} vs full {w}: {:.1} eps > bound {:.1} eps (kappa {kappa:.3e})",
                d / f64::EPSILON,
                bound(kappa) / f64::EPSILON
            );
            seen.worst_in_kappa = seen.worst_in_kappa.max(d / (f64::EPSILON * kappa));
        }
    }
    seen
}

fn sweep(vary: &str, from: &str, to: &str, points: u32, extra: &[&str]) -> Seen {
    let points = points.to_string();
    let mut argv = vec![
        "--vary", vary, "--from", from, "--to", to, "--points", &points,
    ];
    argv.extend_from_slice(extra);
    compare(&argv)
}

/// The benchmark's sweep (equal density, 0.3..4, through the runaway of tau_rot near
/// sigma1/sigma2 ~ 3.5) in 3D and 2D: most rows continued, all within the bound.
#[test]
fn equal_density_sweeps_agree_with_the_full_route() {
    for dim in ["3", "2"] {
        let s = sweep(
            "size-ratio",
            "0.3",
            "4",
            30_000,
            &["--mass-law", "equal-density", "--dimension", dim],
        );
        assert!(s.continued * 10 > s.rows * 9, "dimension {dim}: {s:?}");
        // the differences are of the size the bound's derivation says (a few eps kappa), so
        // the bound is not vacuous
        assert!(s.worst_in_kappa < 16.0, "{s:?}");
        eprintln!("dimension {dim}: {s:?}");
    }
}

/// Every other parameter varied (the host moving with it or not), and the log grid.
#[test]
fn every_parameter_agrees_with_the_full_route() {
    let cases: &[(&str, &str, &str, &[&str])] = &[
        ("alpha", "0", "1", &[]),
        (
            "beta",
            "-1",
            "1",
            &["--size-ratio", "2", "--mass-ratio", "3"],
        ),
        ("kappa", "0.01", "0.6666666666666666", &[]),
        (
            "alpha22",
            "0",
            "1",
            &["--size-ratio", "3", "--mass-ratio", "0.1"],
        ),
        ("beta22", "-1", "1", &[]),
        (
            "alpha12",
            "0",
            "1",
            &["--size-ratio", "4", "--mass-ratio", "64"],
        ),
        (
            "beta12",
            "-1",
            "1",
            &["--size-ratio", "3", "--mass-ratio", "0.01"],
        ),
        (
            "kappa1",
            "0.01",
            "0.66",
            &["--mass-ratio", "100", "--alpha12", "0.2"],
        ),
        (
            "kappa2",
            "0.01",
            "0.66",
            &["--size-ratio", "0.3", "--mass-ratio", "0.027"],
        ),
        (
            "mass-ratio",
            "1e-4",
            "1e4",
            &["--log", "--alpha", "0.3", "--beta", "0.8"],
        ),
        (
            "size-ratio",
            "0.05",
            "10",
            &["--mass-law", "equal-density", "--alpha", "0.5"],
        ),
        ("alpha", "0", "1", &["--dimension", "2"]),
        (
            "beta12",
            "-1",
            "1",
            &["--dimension", "2", "--size-ratio", "2"],
        ),
    ];
    for (vary, from, to, extra) in cases {
        let s = sweep(vary, from, to, 4000, extra);
        assert!(s.continued * 2 > s.rows, "{vary} {extra:?}: {s:?}");
        eprintln!("{vary} {extra:?}: {s:?}");
    }
}

/// Where the HCS ends (double precision cannot decide beyond m1/m2 ~ 1e20 or sigma1/sigma2 ~
/// 1e100: no_hcs), at beta22 = -1 (no_hcs) and beta12 = -1 (rotation_decoupled), and in dense
/// grids just above beta12 = -1 (tau_rot lost to cancellation in eq. 2.7): the same status
/// everywhere, and the rows next to the edges are the full route's.
#[test]
fn no_hcs_edges_and_beta12_near_minus_one_agree() {
    // heavy impurities: eq. 2.7 loses tau_rot to cancellation (§4.4), so 8.2 sends every row
    // to the full route; then no_hcs (unresolved) beyond m1/m2 ~ 1e20
    let s = sweep("mass-ratio", "1e3", "1e23", 6000, &["--log"]);
    assert!(s.no_hcs > 100, "{s:?}");
    eprintln!("mass-ratio to 1e23: {s:?}");
    let s = sweep("size-ratio", "1e2", "1e120", 4000, &["--log"]);
    assert!(s.no_hcs > 100, "{s:?}");
    eprintln!("size-ratio to 1e120: {s:?}");
    let s = sweep("beta22", "-1", "-0.99", 3000, &[]);
    assert!(s.no_hcs >= 1, "{s:?}");
    let s = sweep(
        "beta",
        "-1",
        "-0.999",
        3000,
        &["--size-ratio", "4", "--mass-ratio", "64"],
    );
    assert!(s.decoupled >= 1, "{s:?}");
    for extra in [
        &["--size-ratio", "4", "--mass-ratio", "64"][..],
        &["--size-ratio", "0.25", "--mass-ratio", "0.015625"][..],
        &["--size-ratio", "2", "--mass-ratio", "8", "--dimension", "2"][..],
    ] {
        let s = sweep("beta12", "-1", "-0.999999", 3000, extra);
        assert!(s.decoupled >= 1, "{extra:?}: {s:?}");
        eprintln!("beta12 near -1 {extra:?}: {s:?}");
    }
}

/// Seeded random scenes (alpha, beta, kappa of both pairs and species), each swept in the
/// size ratio with the equal-density law and in the mass ratio.
#[test]
fn random_scenes_agree_with_the_full_route() {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut uniform = move |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut continued = 0;
    for _ in 0..24 {
        let v: Vec<String> = [
            uniform(0.0, 1.0),
            uniform(-1.0, 1.0),
            uniform(0.0, 1.0),
            uniform(-1.0, 1.0),
            uniform(0.02, 0.66),
            uniform(0.02, 0.66),
        ]
        .iter()
        .map(|x| format!("{x:.6}"))
        .collect();
        let scene = [
            "--alpha22",
            &v[0],
            "--beta22",
            &v[1],
            "--alpha12",
            &v[2],
            "--beta12",
            &v[3],
            "--kappa1",
            &v[4],
            "--kappa2",
            &v[5],
        ];
        let mut a = scene.to_vec();
        a.extend(["--mass-law", "equal-density"]);
        continued += sweep("size-ratio", "0.1", "6", 1500, &a).continued;
        continued += sweep(
            "mass-ratio",
            "1e-3",
            "1e3",
            1500,
            &[&scene[..], &["--log"]].concat(),
        )
        .continued;
    }
    assert!(continued > 24 * 2 * 1000, "{continued}");
}

/// A row's numbers depend on the plan and its index only: rows asked from any start (inside a
/// block, across blocks) are the rows of the whole sweep, bit for bit.
#[test]
fn rows_do_not_depend_on_where_the_computation_starts() {
    let argv: Vec<String> = [
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "4",
        "--points",
        "5000",
        "--mass-law",
        "equal-density",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (plan, _) = plan(&argv);
    let mut all = Vec::new();
    plan.tracer_rows(0, plan.points, |_, r| all.push(*r));
    for (lo, hi) in [
        (0, 1),
        (1, 2),
        (700, 1500),
        (1023, 1025),
        (2048, 2049),
        (4999, 5000),
    ] {
        plan.tracer_rows(lo, hi, |k, r| {
            assert_eq!(r, &all[k as usize], "row {k} from {lo}")
        });
        let (v, nums, status) = plan.tracer_row(lo).expect("tracer");
        assert_eq!(v.to_bits(), all[lo as usize].value.to_bits());
        assert_eq!(
            nums.map(f64::to_bits),
            all[lo as usize].nums().map(f64::to_bits)
        );
        assert_eq!(status, all[lo as usize].status);
    }
}
