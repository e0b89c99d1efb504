//! Convergence table of the Galerkin theory (derivations/galerkin.md §6): host theta, zeta,
//! cumulants and the impurity's T1tr/T2tr, T1rot/T2rot against the resolution (K rotational
//! temperatures, P + 1 translational ones), with the wall time (cost per point) of each step
//! and the certificate (eq. 6.1) of the last rung.
//!
//! `cargo run --release --example galerkin_convergence -- ALPHA SIZE_RATIO K,P[,E] [K,P[,E] ...]`
//! (E: orientation levels, §8, default 0; 2 is the library-only level of §18; the columns b and b_1 are the orientation cumulants of
//! host and impurity, observables.md eq. 1.6)
//! (the rotational grid of each species reaches down to its translational temperature,
//! galerkin.md eq. 14.1; edge, edge_1: the widest node's share of <y>, eq. 2.7)
//! (beta = -0.5, kappa = 2/5, equal density m1/m2 = S^3; SIZE_RATIO 0 = host only;
//! environment: GALERKIN_DECADES (default 3), GALERKIN_BETA (default -0.5), GALERKIN_TOL).

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::{certify, galerkin_host, galerkin_impurity, Resolution, Rung};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let alpha: f64 = args[0].parse().expect("ALPHA");
    let s: f64 = args[1].parse().expect("SIZE_RATIO");
    let above: f64 = std::env::var("GALERKIN_DECADES").map_or(3.0, |v| v.parse().unwrap());
    let beta: f64 = std::env::var("GALERKIN_BETA").map_or(-0.5, |v| v.parse().unwrap());
    let p = ImpurityProblem::new(
        alpha,
        beta,
        alpha,
        beta,
        0.4,
        0.4,
        if s > 0.0 { s.powi(3) } else { 1.0 },
        if s > 0.0 { s } else { 1.0 },
    )
    .unwrap();
    println!("alpha {alpha}, beta {beta}, kappa 2/5, S {s}, rotational grid {above} decades");
    println!(
        "{:>4} {:>2} {:>1} | {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>9} {:>8} | {:>10} {:>10} {:>8} {:>8} {:>8} {:>9} {:>2} {:>8}",
        "K", "P", "E", "theta", "zeta", "a20", "a02", "a11", "b", "edge", "host s",
        "tau_tr", "tau_rot", "a11_1", "a02_1", "b_1", "edge_1", "ps", "imp s"
    );
    let tolerance: f64 = std::env::var("GALERKIN_TOL").map_or(5e-3, |v| v.parse().unwrap());
    let mut rungs = Vec::new();
    for spec in &args[2..] {
        let v: Vec<usize> = spec.split(',').map(|x| x.parse().unwrap()).collect();
        let res = Resolution {
            spin_nodes: v[0],
            laguerre: v[1],
            decades: above,
            orientation: v.get(2).copied().unwrap_or(0),
        };
        let t0 = Instant::now();
        let mut rung = Rung {
            resolution: res,
            theta: None,
            zeta: None,
            tau_tr: None,
            tau_rot: None,
        };
        let host = match galerkin_host(&p, res).unwrap() {
            Ok(h) => h,
            Err(e) => {
                rungs.push(rung);
                println!(
                    "{:>4} {:>2} {:>1} | host: {e:?}",
                    v[0], v[1], res.orientation
                );
                continue;
            }
        };
        let th = t0.elapsed().as_secs_f64();
        rung.theta = Some(host.theta);
        rung.zeta = Some(host.zeta);
        print!(
            "{:>4} {:>2} {:>1} | {:>10.6} {:>10.6} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>9.2e} {:>8.3} |",
            v[0],
            v[1],
            res.orientation,
            host.theta,
            host.zeta,
            host.cumulants[0],
            host.cumulants[1],
            host.cumulants[2],
            host.basis.orientation_cumulant(&host.a),
            host.edge_share,
            th
        );
        if s > 0.0 {
            let t1 = Instant::now();
            match galerkin_impurity(&p, &host, res).unwrap() {
                Ok(i) => {
                    rung.tau_tr = Some(i.tau_tr);
                    rung.tau_rot = Some(i.tau_rot);
                    println!(
                        " {:>10.5} {:>10.4} {:>8.4} {:>8.3} {:>8.4} {:>9.2e} {:>2} {:>8.4}",
                        i.tau_tr,
                        i.tau_rot,
                        i.cumulants[2],
                        i.cumulants[1],
                        i.basis.orientation_cumulant(&i.a),
                        i.edge_share,
                        i.passes,
                        t1.elapsed().as_secs_f64()
                    )
                }
                Err(e) => println!(" {e:?}"),
            }
        } else {
            println!();
        }
        rungs.push(rung);
    }
    println!(
        "certificate (eq. 6.1): {}",
        serde_json::to_string(&certify(&rungs, tolerance)).unwrap()
    );
}
