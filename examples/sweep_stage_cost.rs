//! Where the time of an equal-density Maxwellian sweep goes, stage by stage (issue 23).
//!
//! `cargo run --release --example sweep_stage_cost [-- POINTS]`: one thread, the sweep
//! `--vary size-ratio --from 0.5 --to 4 --mass-law equal-density` (benches/
//! sweep_numpy_reference.py's), each stage run alone over every point, nanoseconds a point.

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
