//! The sixth-degree Sonine form (derivations/sonine.md §8.2) against the fourth-degree level 1
//! and the DSMC numbers of §8: host theta and cumulants, and the impurity in the tracer limit.
//!
//! `cargo run --release --example sonine_sixth -- [--quadratic] [alpha ...]` (default: 0.9 0.7;
//! `--quadratic`: level 2, the bilinear terms kept, else level 1), beta = -0.5,
//! kappa = 2/5, equal density m1/m2 = (sigma1/sigma2)^3, sigma1/sigma2 in {0.3, 0.5, 1.25, 1.5}.

use roughgas::model::ImpurityProblem;
use roughgas::theory::sonine::sixth::{
    host::{host_table, host_table_quadratic},
    impurity::{impurity_table, impurity_table_quadratic},
    sixth_host_with_table, sixth_impurity_with_table, Form, NAMES,
};
use roughgas::theory::{host_hcs, impurity::impurity_hcs};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("--diagnose") {
        let v: Vec<f64> = args[2..]
            .iter()
            .map(|s| s.parse().expect("a number"))
            .collect();
        diagnose(&v);
        return;
    }
    if args.get(1).map(String::as_str) == Some("--residuals") {
        let v: Vec<f64> = args[2..]
            .iter()
            .map(|s| s.parse().expect("a number"))
            .collect();
        residuals(&v);
        return;
    }
    if args.get(1).map(String::as_str) == Some("--measured-host") {
        let v: Vec<f64> = args[2..]
            .iter()
            .map(|s| s.parse().expect("a number"))
            .collect();
        measured_host(&v);
        return;
    }
    let quadratic = std::env::args().any(|a| a == "--quadratic");
    let alphas: Vec<f64> = std::env::args()
        .skip(1)
        .filter(|a| a != "--quadratic")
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
            let ht = if quadratic {
                host_table_quadratic(&hp, form)
            } else {
                host_table(&hp, form)
            };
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
                let t = if quadratic {
                    impurity_table_quadratic(&p, form)
                } else {
                    impurity_table(&p, form)
                };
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

/// `--diagnose ALPHA THETA A20 A02 A11 B` (DSMC's values): at DSMC's theta and fourth-degree
/// cumulants, solve the four isotropic sixth-degree balances for a30, a03, a21, a12 and print
/// the residual of every lower balance relative to its scaling term (which balance the
/// measured state violates).
fn diagnose(args: &[f64]) {
    use roughgas::theory::sonine::newton::newton;
    use roughgas::theory::sonine::sixth::balances::{balances, rates, rates0};
    use roughgas::theory::sonine::sixth::form::{StateMoments, DEG};
    let [alpha, theta, a20, a02, a11, b] = args[..] else {
        panic!("--diagnose ALPHA THETA A20 A02 A11 B");
    };
    let p = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    for quadratic in [false, true] {
        let form = Form::SixthIsotropic;
        let t = if quadratic {
            host_table_quadratic(&p, form)
        } else {
            host_table(&p, form)
        };
        let sm = StateMoments::derive(form.n());
        let tv = t.terms(1.0, theta, 1.0, theta);
        let cum = |x: &[f64]| vec![a20, a02, a11, b, x[0], x[1], x[2], x[3]];
        let f = |x: &[f64]| {
            let a = cum(x);
            let xi = rates(&tv, &a, &a, 1.0);
            Some(balances(&tv, &sm, xi, rates0(&tv), &a, &a, 1.0)[4..].to_vec())
        };
        let x = newton(&f, &[0.0; 4]).expect("the sixth-degree balances are linear in a30..a12");
        let a = cum(&x);
        let xi = rates(&tv, &a, &a, 1.0);
        let r = balances(&tv, &sm, xi, rates0(&tv), &a, &a, 1.0);
        println!(
            "alpha {alpha} level {} at DSMC theta {theta} (a20 {a20} a02 {a02} a11 {a11} b {b}): a30 {:.4} a03 {:.4} a21 {:.4} a12 {:.4}",
            if quadratic { 2 } else { 1 },
            x[0],
            x[1],
            x[2],
            x[3]
        );
        println!(
            "   xi_tr {:.5} xi_rot {:.5} (relative difference {:+.3})",
            xi.0,
            xi.1,
            (xi.0 - xi.1) / xi.0
        );
        for (k, name) in ["c^4", "w^4", "c^2 w^2", "B"].iter().enumerate() {
            let (n, m) = (DEG[k + 2].0 as f64, DEG[k + 2].1 as f64);
            let scale = (n * xi.0 + m * xi.1) * sm.m0[k + 2].max(1.0);
            println!(
                "   balance of {name}: residual {:+.4} = {:+.3} of its scaling term",
                r[k],
                r[k] / scale
            );
        }
    }
}

/// `--residuals ALPHA THETA A20 A02 A11 B A30 A03 A21 A12 BC BW` (measured values, e.g. by the
/// `sonine_sixth_moments` example): every balance of the sixth-degree form (level 1 and 2) at
/// the measured state, relative to its scaling term.
fn residuals(args: &[f64]) {
    use roughgas::theory::sonine::sixth::balances::{balances, rates, rates0};
    use roughgas::theory::sonine::sixth::form::{StateMoments, DEG};
    assert_eq!(
        args.len(),
        12,
        "--residuals ALPHA THETA and the ten cumulants"
    );
    let (alpha, theta, a) = (args[0], args[1], &args[2..]);
    let p = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    let names = [
        "c^4", "w^4", "c^2 w^2", "B", "c^6", "w^6", "c^4 w^2", "c^2 w^4", "B c^2", "B w^2",
    ];
    for quadratic in [false, true] {
        let form = Form::Sixth;
        let t = if quadratic {
            host_table_quadratic(&p, form)
        } else {
            host_table(&p, form)
        };
        let sm = StateMoments::derive(form.n());
        let tv = t.terms(1.0, theta, 1.0, theta);
        let xi = rates(&tv, a, a, 1.0);
        let r = balances(&tv, &sm, xi, rates0(&tv), a, a, 1.0);
        println!(
            "alpha {alpha} level {} at the measured state: xi_tr {:.5} xi_rot {:.5}",
            if quadratic { 2 } else { 1 },
            xi.0,
            xi.1
        );
        for (k, name) in names.iter().enumerate() {
            let (n, m) = (DEG[k + 2].0 as f64, DEG[k + 2].1 as f64);
            let scale = (n * xi.0 + m * xi.1) * sm.mean(k + 2, a).abs().max(1.0);
            println!(
                "   balance of {name:8}: residual {:+.4} = {:+.3} of its scaling term",
                r[k],
                r[k] / scale
            );
        }
    }
}

/// `--measured-host ALPHA THETA A20 A02 A11 B A30 A03 A21 A12 BC BW`: the impurity of the
/// sixth-degree form (both levels) against a host held at a measured state (zeta = the engine's
/// xi^tr there): how the impurity part does when the host is right (a diagnostic, no fit).
fn measured_host(args: &[f64]) {
    use roughgas::theory::sonine::sixth::balances::rates;
    use roughgas::theory::sonine::sixth::SixthHost;
    use roughgas::theory::sonine::Trust;
    assert_eq!(
        args.len(),
        12,
        "--measured-host ALPHA THETA and the ten cumulants"
    );
    let (alpha, theta, a) = (args[0], args[1], args[2..].to_vec());
    let hp = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
    for quadratic in [false, true] {
        let form = Form::Sixth;
        let ht = if quadratic {
            host_table_quadratic(&hp, form)
        } else {
            host_table(&hp, form)
        };
        let tv = ht.terms(1.0, theta, 1.0, theta);
        let zeta = rates(&tv, &a, &a, 1.0).0;
        let host = SixthHost {
            theta,
            zeta,
            cumulants: a.clone(),
            trust: Trust::Marginal,
            rotation_decoupled: false,
        };
        println!(
            "alpha {alpha} level {}: host at the measured state, zeta {zeta:.5}",
            if quadratic { 2 } else { 1 }
        );
        for s in [0.3, 0.5, 1.25, 1.5] {
            let p = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s * s * s, s).unwrap();
            let t = if quadratic {
                impurity_table_quadratic(&p, form)
            } else {
                impurity_table(&p, form)
            };
            match sixth_impurity_with_table(&p, &host, &t) {
                Ok(i) => println!(
                    "   S {s}: tau_tr {:.5} tau_rot {:.5} a20 {:.3} a02 {:.3} a11 {:.3}",
                    i.tau_tr, i.tau_rot, i.cumulants[0], i.cumulants[1], i.cumulants[2]
                ),
                Err(e) => println!("   S {s}: {e:?}"),
            }
        }
    }
}
