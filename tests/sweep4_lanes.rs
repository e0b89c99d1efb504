//! The tracer sweep's kernel in lanes (derivations/impurity-hcs.md eq. 8.19) against the
//! scalar kernel, bit for bit: `Plan::tracer_rows` (LANES blocks in lockstep) against
//! `Plan::tracer_rows_in_lanes::<1>` (one block at a time) over sweeps that cross the runaway
//! of tau_rot (sigma1/sigma2 >~ 3.5, where rows fall back to the full route), no_hcs rows
//! (mass ratios up to 1e23) and rotation_decoupled ones (beta12 = -1), and a last group with fewer blocks than lanes; and `continued_lanes`
//! against `continued_hcs` lane by lane with empty lanes (the kernel's input for an invalid or
//! never-continued row: a sweep's grid has no invalid interior point, its ends are validated
//! and every range is an interval) mixed in. Both
//! sides run the same floating-point operations, so the tolerance is zero: any difference is a
//! lane reading or writing another lane's data, or a lane's row emitted out of place.

use clap::{FromArgMatches, Parser};
use roughgas::cli::sweep::{
    prepare, sweep_values, vary, MassLaw, Plan, SweepArgs, SweepParam, TracerRow,
};
use roughgas::theory::continuation::{continued_hcs, continued_lanes, Continued, LANES};
use roughgas::theory::host_hcs;
use roughgas::theory::impurity::impurity_hcs_with_host;

#[derive(Parser)]
#[command(no_binary_name = true)]
struct Wrap {
    #[command(flatten)]
    args: SweepArgs,
}

fn plan(argv: &[&str]) -> Plan {
    let argv: Vec<String> = argv.iter().map(|s| s.to_string()).collect();
    let w =
        Wrap::from_arg_matches(&<Wrap as clap::CommandFactory>::command().get_matches_from(argv))
            .expect("arguments");
    let (eff, scene) = prepare(&w.args).expect("sweep");
    Plan::new(&eff, &scene.problem).expect("plan")
}

/// A row as bits (NaN-safe, signed zeros distinguished).
fn bits(r: &TracerRow) -> (u64, [Option<u64>; 6], &'static str, bool) {
    (
        r.value.to_bits(),
        r.fields.map(|f| f.map(f64::to_bits)),
        r.status,
        r.continued,
    )
}

/// Rows `lo..hi` in lanes and one block at a time: the same indices in order, the same bits.
fn lanes_equal_scalar(plan: &Plan, lo: u64, hi: u64) -> Vec<TracerRow> {
    let (mut lanes, mut scalar) = (Vec::new(), Vec::new());
    plan.tracer_rows(lo, hi, |k, r| lanes.push((k, *r)));
    plan.tracer_rows_in_lanes::<1>(lo, hi, |k, r| scalar.push((k, *r)));
    assert_eq!(lanes.len() as u64, hi - lo);
    for (i, ((ka, a), (kb, b))) in lanes.iter().zip(&scalar).enumerate() {
        assert_eq!((*ka, *kb), (lo + i as u64, lo + i as u64), "row order");
        assert_eq!(bits(a), bits(b), "row {ka}");
    }
    lanes.into_iter().map(|(_, r)| r).collect()
}

#[test]
fn lanes_equal_one_block_at_a_time_across_the_runaway() {
    for dim in ["3", "2"] {
        // steps of 1.7e-4 from 0.5: the runaway above ~3.5, 22 blocks (5 groups of 4 lanes
        // and a group of 2 blocks, the last one partial)
        let p = plan(&[
            "--vary",
            "size-ratio",
            "--from",
            "0.5",
            "--to",
            "4.2",
            "--points",
            "22100",
            "--mass-law",
            "equal-density",
            "--dimension",
            dim,
        ]);
        let rows = lanes_equal_scalar(&p, 0, p.points);
        let count = |f: &dyn Fn(&TracerRow) -> bool| rows.iter().filter(|r| f(r)).count();
        // the sweep exercises both paths: continued and full-route hcs rows
        let continued = count(&|r| r.continued);
        let full_hcs = count(&|r| !r.continued && r.status == "hcs");
        assert!(continued > 15000, "{dim}D continued rows {continued}");
        // at least each block's first row
        assert!(full_hcs >= 22, "{dim}D full-route hcs rows {full_hcs}");
        if dim == "3" {
            // the runaway of tau_rot is crossed (impurity-hcs.md eq. 8.8)
            let runaway = count(&|r| r.fields[5].is_some_and(|t| t > 1e6));
            assert!(runaway > 100, "runaway rows {runaway}");
        }
        // ranges not aligned on blocks or groups: the same rows as the whole sweep's
        for (lo, hi) in [(1, 5000), (3071, 3073), (4095, 9217), (20000, 22100)] {
            let part = lanes_equal_scalar(&p, lo, hi);
            for (i, r) in part.iter().enumerate() {
                assert_eq!(
                    bits(r),
                    bits(&rows[lo as usize + i]),
                    "{dim}D row {}",
                    lo + i as u64
                );
            }
        }
    }
}

#[test]
fn lanes_equal_one_block_at_a_time_through_no_hcs_and_decoupled_rows() {
    // heavy impurities: continued rows, then full-route rows, then no_hcs beyond ~1e20
    // (tests/sweepfast_agreement.rs's edge); beta12 from -1: rotation_decoupled, then hcs
    for (argv, status) in [
        (
            &[
                "--vary",
                "mass-ratio",
                "--from",
                "1e3",
                "--to",
                "1e23",
                "--points",
                "6000",
                "--log",
            ][..],
            "no_hcs",
        ),
        (
            &[
                "--vary",
                "beta12",
                "--from=-1",
                "--to=-0.99",
                "--points",
                "5000",
            ][..],
            "rotation_decoupled",
        ),
    ] {
        let p = plan(argv);
        let rows = lanes_equal_scalar(&p, 0, p.points);
        let other = rows.iter().filter(|r| r.status == status).count();
        assert!(other >= 1, "{argv:?}: {status} rows {other}");
        let part = lanes_equal_scalar(&p, 2047, 4999);
        for (i, r) in part.iter().enumerate() {
            assert_eq!(bits(r), bits(&rows[2047 + i]), "{argv:?} row {}", 2047 + i);
        }
    }
}

#[test]
fn the_lane_kernel_equals_the_scalar_kernel_lane_by_lane() {
    // rows along the benchmark's sweep through the runaway, each started from the full
    // route's solution of the row before (a start some rows certify and some do not)
    let p = plan(&[
        "--vary",
        "size-ratio",
        "--from",
        "3.3",
        "--to",
        "4",
        "--points",
        "4001",
        "--mass-law",
        "equal-density",
    ]);
    let values = sweep_values(3.3, 4.0, p.points, false).expect("grid");
    let law = Some(MassLaw::EqualDensity);
    let problems: Vec<_> = (0..p.points)
        .map(|k| vary(p.base(), SweepParam::SizeRatio, values(k), law).expect("valid"))
        .collect();
    let host = host_hcs(&problems[0]);
    let starts: Vec<Option<Continued>> = problems
        .iter()
        .map(|q| Continued::from_full(&impurity_hcs_with_host(q, host)))
        .collect();
    let (mut certified, mut refused) = (0, 0);
    for k in 1..problems.len() - LANES {
        // lane l takes row k + l, every fifth lane-row left empty
        let rows: [Option<_>; LANES] = std::array::from_fn(|l| {
            let i = k + l;
            ((i * 7 + l) % 5 != 0).then_some(())?;
            Some((&problems[i], host, starts[i - 1]?))
        });
        let got = continued_lanes(rows);
        for l in 0..LANES {
            let want = rows[l].and_then(|(q, h, s)| continued_hcs(q, h, s));
            let b =
                |c: Option<Continued>| c.map(|c| [c.tau_tr, c.tau_rot, c.spare].map(f64::to_bits));
            assert_eq!(b(got[l]), b(want), "row {} lane {l}", k + l);
            match want {
                Some(_) => certified += 1,
                None if rows[l].is_some() => refused += 1,
                None => {}
            }
        }
    }
    assert!(
        certified > 1000 && refused > 100,
        "certified {certified} refused {refused}"
    );
}
