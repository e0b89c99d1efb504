//! The sixth-degree Sonine form (derivations/sonine.md §8.2) against the fourth-degree level 1
//! and the DSMC numbers of §8: host theta and cumulants, and the impurity in the tracer limit.
//!
//! `cargo run --release --example sonine_sixth -- [alpha ...]` (default: 0.9 0.7), beta = -0.5,
//! kappa = 2/5, equal density m1/m2 = (sigma1/sigma2)^3, sigma1/sigma2 in {0.3, 0.5, 1.25, 1.5}.

use roughgas::model::ImpurityProblem;
use roughgas::theory::sonine::sixth::{
    host::host_table, impurity::impurity_table, sixth_host_with_table, sixth_impurity_with_table,
    Form, NAMES,
};
use roughgas::theory::{host_hcs, impurity::impurity_hcs};
use std::time::Instant;

fn main() {
    let alphas: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("alpha: a number in [0, 1]"))
        .collect();
    let alphas = if alphas.is_empty() {
        vec![0.9, 0.7]
    } else {
        alphas
    };
    for alpha in alphas {
        for form in [Form::Fourth, Form::SixthIsotropic, Form::Sixth] {
            let hp = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
            let t0 = Instant::now();
            let ht = host_table(&hp, form);
            let dt = t0.elapsed().as_secs_f64();
            let maxwell = host_hcs(&hp).theta().unwrap_or(f64::NAN);
            print!(
                "alpha {alpha} {form:?} (host table {dt:.2} s): Maxwellian theta {maxwell:.5}; "
            );
            let host = match sixth_host_with_table(&hp, &ht) {
                Ok(h) => h,
                Err(e) => {
                    println!("host: no convergence {e:?}");
                    continue;
                }
            };
            let cum: Vec<String> = host
                .cumulants
                .iter()
                .zip(NAMES)
                .map(|(a, n)| format!("{n} {a:.4}"))
                .collect();
            println!(
                "theta {:.5} zeta {:.5} {} [{:?}]",
                host.theta,
                host.zeta,
                cum.join(" "),
                host.trust
            );
            for s in [0.3, 0.5, 1.25, 1.5] {
                let p =
                    ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap();
                let m = impurity_hcs(&p);
                let (mt, mr) = m
                    .physical_branch()
                    .map(|b| (b.tau_tr.unwrap_or(f64::NAN), b.tau_rot.unwrap_or(f64::NAN)))
                    .unwrap_or((f64::NAN, f64::NAN));
                let t = impurity_table(&p, form);
                match sixth_impurity_with_table(&p, &host, &t) {
                    Ok(i) => {
                        let cum: Vec<String> = i
                            .cumulants
                            .iter()
                            .zip(NAMES)
                            .map(|(a, n)| format!("{n} {a:.3}"))
                            .collect();
                        println!(
                            "   S {s}: Maxwellian {mt:.5} {mr:.5} | tau_tr {:.5} tau_rot {:.5} {} [{:?}]",
                            i.tau_tr,
                            i.tau_rot,
                            cum.join(" "),
                            i.trust
                        );
                    }
                    Err(e) => println!("   S {s}: Maxwellian {mt:.5} {mr:.5} | {e:?}"),
                }
            }
        }
    }
}
