//! Where the time of an equal-density Maxwellian sweep goes, stage by stage (issue 23).
//!
//! `cargo run --release --example sweep_stage_cost [-- POINTS]`: one thread, the sweep
//! `--vary size-ratio --from 0.5 --to 4 --mass-law equal-density` (benches/
//! sweep_numpy_reference.py's), each stage run alone over every point, nanoseconds a point.
//! `-- POINTS continued`: only the continued rows (`Plan::tracer_rows`, then
//! `Plan::tracer_rows_lanes`), five times each.
//! `-- POINTS branches`: how many Newton steps the continued rows take from the predicted
//! start, and which test of eq. 8.5 each of the three other roots meets (impurity-hcs.md §8.21).

use roughgas::cli::sweep::{cells_with_host, sweep_values, vary, MassLaw, SweepParam};
use roughgas::model::ImpurityProblem;
use roughgas::theory::{host_hcs, impurity::impurity_hcs_with_host};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    // `-- POINTS continued`: only the continued rows, five times (for a profiler)
    if std::env::args().nth(2).as_deref() == Some("continued") {
        let plan = tracer_plan(n);
        for _ in 0..5 {
            continued_rows(&plan, n);
        }
        return;
    }
    if std::env::args().nth(2).as_deref() == Some("branches") {
        branches(n);
        return;
    }
    let base = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).expect("base");
    let values = sweep_values(0.5, 4.0, n, false).expect("grid");
    let law = Some(MassLaw::EqualDensity);
    let host = host_hcs(&base);
    let time = |name: &str, f: &dyn Fn(u64)| {
        let (t, c) = (Instant::now(), cpu_seconds());
        for k in 0..n {
            f(k);
        }
        let per = |s: f64| s * 1e9 / n as f64;
        println!(
            "{name:40} {:7.1} ns/point cpu {:7.1} wall",
            per(cpu_seconds() - c),
            per(t.elapsed().as_secs_f64())
        );
    };
    time("grid value", &|k| {
        black_box(values(k));
    });
    time("grid value + exact cube", &|k| {
        black_box(roughgas::io::decimal::exact_cube(values(k)));
    });
    time("value + problem (vary: cube, build)", &|k| {
        black_box(vary(&base, SweepParam::SizeRatio, values(k), law).ok());
    });
    let problems: Vec<ImpurityProblem> = (0..n)
        .map(|k| vary(&base, SweepParam::SizeRatio, values(k), law).expect("valid"))
        .collect();
    time("impurity_hcs_with_host", &|k| {
        black_box(impurity_hcs_with_host(&problems[k as usize], host));
    });
    time("cells_with_host (theory + cells)", &|k| {
        black_box(cells_with_host(&problems[k as usize], host));
    });
    // the continued kernel (impurity-hcs.md §8): each point from its neighbour's solution
    let starts: Vec<Option<roughgas::theory::continuation::Continued>> = problems
        .iter()
        .map(|p| {
            roughgas::theory::continuation::Continued::from_full(&impurity_hcs_with_host(p, host))
        })
        .collect();
    time("continued_hcs (from the previous row)", &|k| {
        let k = k as usize;
        if let Some(s) = starts[k.saturating_sub(1)] {
            black_box(roughgas::theory::continuation::continued_hcs(
                &problems[k],
                host,
                s,
            ));
        }
    });
    // whole rows as the CLI and Python compute them (value, problem, host, theory)
    let plan = tracer_plan(n);
    time("Plan::full_tracer_row (full route)", &|k| {
        black_box(plan.full_tracer_row(k));
    });
    continued_rows(&plan, n);
    // how often the predicted start (eq. 8.11) already passes the stopping test: then Newton
    // is one evaluation, else two or more
    {
        use roughgas::theory::continuation::{continued_hcs, Continued, Trail};
        use roughgas::theory::impurity::balance_residual;
        let (mut trail, mut at_start, mut continued) = (Trail::default(), 0u64, 0u64);
        for (k, p) in problems.iter().enumerate() {
            if k % 1024 == 0 {
                trail.clear();
            }
            let start = trail.start();
            match start.and_then(|c| continued_hcs(p, host, c)) {
                Some(c) => {
                    let s = start.expect("a start");
                    let (theta, zeta) = (host.theta().unwrap_or(1.0), host.zeta());
                    let r = roughgas::theory::quartic::impurity_rates(p);
                    let (_, rel) = balance_residual(&r, theta, zeta, s.tau_tr, s.tau_rot);
                    at_start += u64::from(rel <= 2.0 * f64::EPSILON);
                    continued += 1;
                    trail.continued(c);
                }
                None => trail.full(Continued::from_full(&impurity_hcs_with_host(p, host))),
            }
        }
        println!(
            "continued rows {continued} of {n}; Newton start already converged in {at_start} ({:.1} %)",
            100.0 * at_start as f64 / continued.max(1) as f64
        );
    }
    time("quartic derivation", &|k| {
        let p = &problems[k as usize];
        let h = host.theta().unwrap_or(1.0);
        black_box(roughgas::theory::quartic::ImpurityBalance::derive(
            p,
            h,
            host.zeta(),
        ));
    });
    time("quartic derivation + all_roots", &|k| {
        let p = &problems[k as usize];
        let h = host.theta().unwrap_or(1.0);
        let b = roughgas::theory::quartic::ImpurityBalance::derive(p, h, host.zeta());
        black_box(roughgas::theory::polyroots::all_roots(&b.quartic));
    });
}

/// The continued rows' Newton steps from the predicted start (eqs. 8.1, 8.11) and the test of
/// eq. 8.5 each other root meets, counted over the benchmark's sweep of `n` rows.
fn branches(n: u64) {
    use roughgas::theory::continuation::{continued_hcs, other_roots, Continued, Trail};
    use roughgas::theory::impurity::balance_and_jacobian;
    use roughgas::theory::quartic::impurity_rates;
    use roughgas::theory::quartic_closed::closed_balance;
    let base = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 0.125, 0.5).expect("base");
    let values = sweep_values(0.5, 4.0, n, false).expect("grid");
    let host = host_hcs(&base);
    let (theta, zeta) = (host.theta().unwrap_or(1.0), host.zeta());
    let mut trail = Trail::default();
    let (mut steps, mut kinds) = ([0u64; 6], [0u64; 4]);
    for k in 0..n {
        if k % 1024 == 0 {
            trail.clear();
        }
        let p = vary(
            &base,
            SweepParam::SizeRatio,
            values(k),
            Some(MassLaw::EqualDensity),
        )
        .expect("valid");
        let start = trail.start();
        let Some(c) = start.and_then(|s| continued_hcs(&p, host, s)) else {
            trail.full(Continued::from_full(&impurity_hcs_with_host(&p, host)));
            continue;
        };
        let s = start.expect("a start");
        let (r, mu) = (impurity_rates(&p), p.mass_ratio());
        let (mut tt, mut tr, mut count) = (s.tau_tr, s.tau_rot, 0);
        loop {
            let (g, rel, j, _) = balance_and_jacobian(&r, mu, theta, zeta, tt, tr);
            if rel <= 2.0 * f64::EPSILON || count == 5 {
                break;
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            tt *= ((g[0] * j[1][1] - g[1] * j[0][1]) / det).exp();
            tr *= ((j[0][0] * g[1] - j[1][0] * g[0]) / det).exp();
            count += 1;
        }
        steps[count] += 1;
        let bal = closed_balance(mu, r, theta, zeta);
        let x = (1.0 + c.tau_tr / mu).sqrt();
        let (spare, pair) = other_roots(&bal.quartic, x, s.spare).expect("certified");
        for z in [num_complex::Complex64::new(spare, 0.0), pair[0], pair[1]] {
            let m = z.norm().max(1.0);
            kinds[if z.im.abs() > 1e-6 * m {
                0
            } else if z.re < 1.0 {
                1
            } else if z.re > 1.0 {
                2
            } else {
                3
            }] += 1;
        }
        trail.continued(c);
    }
    println!("Newton steps from the start (0..5) of the continued rows: {steps:?}");
    println!(
        "other roots: complex {}, real x < 1 {}, real x > 1 {}, else {}",
        kinds[0], kinds[1], kinds[2], kinds[3]
    );
}

/// The plan of `roughgas sweep --vary size-ratio --from 0.5 --to 4 --points N --mass-law
/// equal-density`.
/// One pass of the sweep's own kernel over all `n` rows (`Plan::tracer_rows`, continued rows
/// of §8), its CPU and wall nanoseconds a row printed.
fn continued_rows(plan: &roughgas::cli::sweep::Plan, n: u64) {
    let (t, c) = (Instant::now(), cpu_seconds());
    let mut sum = 0.0;
    plan.tracer_rows(0, n, |_, row| sum += row.fields[4].unwrap_or(0.0));
    black_box(sum);
    println!(
        "{:40} {:7.1} ns/point cpu {:7.1} wall",
        "Plan::tracer_rows (continued, §8)",
        (cpu_seconds() - c) * 1e9 / n as f64,
        t.elapsed().as_secs_f64() * 1e9 / n as f64
    );
    // the same rows with four blocks in lockstep (eq. 8.27: what the CSV and Python use)
    let (t, c) = (Instant::now(), cpu_seconds());
    let mut sum = 0.0;
    plan.tracer_rows_lanes(0, n, |_, row| sum += row.fields[4].unwrap_or(0.0));
    black_box(sum);
    println!(
        "{:40} {:7.1} ns/point cpu {:7.1} wall",
        "Plan::tracer_rows_lanes (4 lanes, §8.27)",
        (cpu_seconds() - c) * 1e9 / n as f64,
        t.elapsed().as_secs_f64() * 1e9 / n as f64
    );
}

fn tracer_plan(n: u64) -> roughgas::cli::sweep::Plan {
    use clap::{FromArgMatches, Parser};
    #[derive(Parser)]
    #[command(no_binary_name = true)]
    struct Wrap {
        #[command(flatten)]
        args: roughgas::cli::sweep::SweepArgs,
    }
    let n = n.to_string();
    let argv = [
        "--vary",
        "size-ratio",
        "--from",
        "0.5",
        "--to",
        "4",
        "--points",
        &n,
        "--mass-law",
        "equal-density",
        "--force",
    ];
    let w =
        Wrap::from_arg_matches(&<Wrap as clap::CommandFactory>::command().get_matches_from(argv))
            .expect("arguments");
    let (eff, scene) = roughgas::cli::sweep::prepare(&w.args).expect("sweep");
    roughgas::cli::sweep::Plan::new(&eff, &scene.problem).expect("plan")
}

/// This thread's CPU time (on a loaded machine, less noisy than the wall clock).
fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes the timespec it is given
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}
