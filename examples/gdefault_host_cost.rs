//! The cost of the Galerkin host's solve per rung (derivations/galerkin.md §17, eq. 17.4):
//! deriving the host-host tensor and Newton's method on it, timed apart, with the iterations.
//!
//! `cargo run --release --example gdefault_host_cost -- [REPEATS]` prints, for alpha 0.9, 0.7,
//! 0.5 (beta -0.5, kappa 2/5) and the rungs (16, 4, 1), (20, 5, 1) of the default ladder and
//! (24, 5, 1), the medians over REPEATS (default 3) of the wall time of each part.

use roughgas::collision::PairRule;
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::host::solve_host;
use roughgas::theory::galerkin::tensor::PairTensor;
use roughgas::theory::galerkin::{Basis, Resolution};
use roughgas::theory::host::{host_hcs, HostState};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    println!("alpha K P E N derive_ms newton_ms iterations theta");
    for alpha in [0.9, 0.7, 0.5] {
        let p = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
        let HostState::Hcs(h) = host_hcs(&p) else {
            continue;
        };
        for (k, l) in [(16, 4), (20, 5), (24, 5)] {
            let res = Resolution {
                spin_nodes: k,
                laguerre: l,
                decades: 3.0,
                orientation: 1,
            };
            let (mut derive, mut newton) = (Vec::new(), Vec::new());
            let mut last = None;
            for _ in 0..repeats {
                let t0 = Instant::now();
                let basis = Basis::new(res, &p.host, 1.0, h.theta).unwrap();
                let rule = PairRule::new(&p.host, &p.host, &p.pair22);
                let tensor = PairTensor::derive(&basis, &basis, &rule, p.host.sigma, 1.0);
                let t1 = Instant::now();
                let n = basis.n();
                let solved = solve_host(basis, tensor, h.zeta);
                let t2 = Instant::now();
                derive.push((t1 - t0).as_secs_f64() * 1e3);
                newton.push((t2 - t1).as_secs_f64() * 1e3);
                last = Some((n, solved));
            }
            let (n, solved) = last.unwrap();
            let (iterations, theta) = match &solved {
                Ok(g) => (g.iterations.to_string(), format!("{:.6}", g.theta)),
                Err(e) => ("-".into(), format!("{e:?}")),
            };
            println!(
                "{alpha} {k} {l} 1 {n} {:.1} {:.1} {iterations} {theta}",
                median(derive),
                median(newton)
            );
        }
    }
}
