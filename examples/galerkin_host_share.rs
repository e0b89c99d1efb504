//! The host's share of the heavy impurity's answer (derivations/galerkin.md §22): the impurity
//! solved at fixed resolutions (the default certificate's rungs (16, 4, 1) and (20, 5, 1)) over
//! hosts solved at other orientation levels E and resolutions, and over Gaussian hosts (the
//! Maxwellian theory's, and one at a Galerkin host's theta and zeta: the host's shape dropped).
//!
//! `cargo run --release --example galerkin_host_share -- ALPHA S[,S...] [HOST ...]`
//! with HOST `K,P,E` (a Galerkin host), `M` (the Maxwellian theory's host: a Gaussian at its
//! theta and zeta) or `G`/`G1` (a Gaussian at the theta and zeta of the last Galerkin host).
//! Default hosts: 16,4,0 16,4,1 16,4,2 20,5,0 20,5,1 G1 20,5,2 G M. Impurity rungs: environment
//! IMPURITY (default `16,4,1 20,5,1`). Columns: the free solve (eq. 5.4 from the Maxwellian
//! start), then the same rung on the fixed grid of the impurity's solve over the host of its own
//! rung, undithered and as the mean, relative sd and range of 17 solves with zeta moved by
//! k 1e-13 (eq. 5.2's rounding, §22.5). Then, over the (20, 5, 1) host: one operator solved four
//! ways (LU, equilibrated LU, full-pivot LU, SVD) with the equilibrated condition, and the gains
//! d ln tau / d ln zeta and d ln tau / d ln theta of eq. 22.2. beta = -0.5, kappa = 2/5, equal
//! density m1/m2 = S^3, D = 3 decades; nothing from DSMC.

use nalgebra::{DMatrix, DVector};
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::basis::Basis;
use roughgas::theory::galerkin::host::moments;
use roughgas::theory::galerkin::impurity::{drift_of, lorentz_operator, system_matrix};
use roughgas::theory::galerkin::solve::lu_solve;
use roughgas::theory::galerkin::{galerkin_host, galerkin_impurity, GalerkinHost, Resolution};
use roughgas::theory::host::{host_hcs, HostState};
use std::time::Instant;

fn res(spec: &str) -> Resolution {
    let v: Vec<usize> = spec.split(',').map(|x| x.parse().unwrap()).collect();
    Resolution {
        spin_nodes: v[0],
        laguerre: v[1],
        decades: 3.0,
        orientation: v[2],
    }
}

/// The fixed-grid answer (tau_tr, tau_rot) over `h`, and over 16 copies of `h` whose zeta is
/// moved by k 1e-13 relative (k = +-1..+-8): a rounding-size change of the system of eq. 5.2
/// that reshuffles its rounding. Each of tau_tr, tau_rot: [undithered, mean, relative
/// standard deviation, relative range (max - min)/mean] over the 17.
fn dithered(p: &ImpurityProblem, h: &GalerkinHost, b: &Basis) -> [[f64; 4]; 2] {
    let l = lorentz_operator(p, h, b);
    let d = drift_of(b);
    let n = b.n();
    let mut rhs = vec![0.0; n];
    rhs[0] = 1.0;
    let mut v: Vec<(f64, f64)> = Vec::new();
    for k in [0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6, -6, 7, -7, 8, -8] {
        let mut hk = h.clone();
        hk.zeta *= 1.0 + f64::from(k) * 1e-13;
        let m = system_matrix(&l, &d, &hk, b);
        let a = lu_solve(&m, n, &rhs).unwrap();
        let mo = moments(b, &a);
        v.push((2.0 / 3.0 * mo[0], 2.0 / 3.0 * mo[1] / h.theta));
    }
    let stats = |f: &dyn Fn(&(f64, f64)) -> f64| {
        let x: Vec<f64> = v.iter().map(f).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        let (lo, hi) = x
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &y| (a.min(y), b.max(y)));
        [x[0], mean, var.sqrt() / mean, (hi - lo) / mean]
    };
    [stats(&|x| x.0), stats(&|x| x.1)]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let alpha: f64 = args[0].parse().expect("ALPHA");
    let sizes: Vec<f64> = args[1].split(',').map(|x| x.parse().unwrap()).collect();
    let default = "16,4,0 16,4,1 16,4,2 20,5,0 20,5,1 G1 20,5,2 G M";
    let specs: Vec<String> = if args.len() > 2 {
        args[2..].to_vec()
    } else {
        default.split(' ').map(String::from).collect()
    };
    let imp: Vec<Resolution> = std::env::var("IMPURITY")
        .unwrap_or_else(|_| "16,4,1 20,5,1".into())
        .split(' ')
        .map(res)
        .collect();
    let problem = |s: f64| ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s);
    let p0 = problem(sizes[0]).unwrap();
    println!("alpha {alpha}, beta -0.5, kappa 2/5, m1/m2 = S^3, D 3; sizes {sizes:?}");
    println!(
        "{:>8} | {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>9} {:>7} {:>7}",
        "host", "theta", "zeta", "a20", "a02", "a11", "b", "residual", "it", "host s"
    );
    let mut hosts: Vec<(String, GalerkinHost)> = Vec::new();
    let mut last: Option<GalerkinHost> = None;
    for spec in &specs {
        let t0 = Instant::now();
        let (name, h) = match spec.as_str() {
            "M" => match host_hcs(&p0) {
                HostState::Hcs(m) => (
                    "M".to_string(),
                    GalerkinHost::gaussian(&p0, m.theta, m.zeta).unwrap(),
                ),
                _ => panic!("no Maxwellian HCS"),
            },
            "G" | "G1" => {
                let l = last.as_ref().expect("G follows a Galerkin host");
                (
                    spec.clone(),
                    GalerkinHost::gaussian(&p0, l.theta, l.zeta).unwrap(),
                )
            }
            s => match galerkin_host(&p0, res(s)).unwrap() {
                Ok(h) => (s.to_string(), h),
                Err(e) => {
                    println!("{s:>8} | {e:?}");
                    continue;
                }
            },
        };
        let b = h.basis.orientation_cumulant(&h.a);
        println!(
            "{:>8} | {:>10.6} {:>10.6} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>9.1e} {:>7} {:>7.2}",
            name,
            h.theta,
            h.zeta,
            h.cumulants[0],
            h.cumulants[1],
            h.cumulants[2],
            b,
            h.residual,
            h.iterations,
            t0.elapsed().as_secs_f64()
        );
        if !matches!(spec.as_str(), "M" | "G" | "G1") {
            last = Some(h.clone());
        }
        hosts.push((name, h));
    }
    for &s in &sizes {
        let p = problem(s).unwrap();
        println!("\nS {s} (m1/m2 {:.4})", s.powi(3));
        // the impurity's grid references of the default (the impurity's answer over the host
        // at its own rung, eq. 5.4), kept for the fixed-grid columns
        let refs: Vec<Option<(f64, f64)>> = imp
            .iter()
            .map(|r| {
                let h = hosts.iter().find(|(n, _)| {
                    *n == format!("{},{},{}", r.spin_nodes, r.laguerre, r.orientation)
                })?;
                let i = galerkin_impurity(&p, &h.1, *r).unwrap().ok()?;
                Some((
                    i.basis.temps[i.basis.centre.0],
                    i.basis.rots[i.basis.centre.1],
                ))
            })
            .collect();
        println!(
            "{:>8} {:>8} | {:>11} {:>11} {:>8} {:>8} {:>9} {:>2} {:>6} | fixed grid {:>11} {:>11}",
            "host",
            "impurity",
            "tau_tr",
            "tau_rot",
            "a11_1",
            "b_1",
            "edge_1",
            "ps",
            "s",
            "tau_tr",
            "tau_rot"
        );
        for (name, h) in &hosts {
            for (r, rf) in imp.iter().zip(&refs) {
                let fixed = rf.and_then(|(t, q)| {
                    let b = Basis::new(*r, &p.impurity, t, q).ok()?;
                    Some(dithered(&p, h, &b))
                });
                let fixed = fixed.map_or("-".to_string(), |e| {
                    format!(
                        "{:>11.6} {:>11.3} | dithered mean {:>11.6} {:>11.3}, sd {:.1e} {:.1e}, range {:.1e} {:.1e}",
                        e[0][0], e[1][0], e[0][1], e[1][1], e[0][2], e[1][2], e[0][3], e[1][3]
                    )
                });
                let t0 = Instant::now();
                let label = format!("{},{},{}", r.spin_nodes, r.laguerre, r.orientation);
                match galerkin_impurity(&p, h, *r).unwrap() {
                    Ok(i) => println!(
                        "{:>8} {:>8} | {:>11.6} {:>11.3} {:>8.4} {:>8.4} {:>9.2e} {:>2} {:>6.2} | {fixed}",
                        name,
                        label,
                        i.tau_tr,
                        i.tau_rot,
                        i.cumulants[2],
                        i.basis.orientation_cumulant(&i.a),
                        i.edge_share,
                        i.passes,
                        t0.elapsed().as_secs_f64()
                    ),
                    Err(e) => println!("{name:>8} {label:>8} | {e:?}"),
                }
            }
        }
        // the sensitivity to the host's theta and zeta at the fixed grid: a Gaussian host at
        // the (20, 5, 1) host's values, each moved by a relative eps
        let Some((_, h)) = hosts.iter().find(|(n, _)| n == "20,5,1") else {
            continue;
        };
        let (th, ze) = (h.theta, h.zeta);
        println!("sensitivities at the (20, 5, 1) host: theta {th:.9}, zeta {ze:.9}");
        for (r, rf) in imp.iter().zip(&refs) {
            let Some((t, q)) = *rf else { continue };
            let b = Basis::new(*r, &p.impurity, t, q).unwrap();
            // one operator, four solves: the rounding of the linear solve alone
            {
                let l = lorentz_operator(&p, h, &b);
                let m = system_matrix(&l, &drift_of(&b), h, &b);
                let n = b.n();
                let mut rhs = vec![0.0; n];
                rhs[0] = 1.0;
                let tau = |a: &[f64]| 2.0 / 3.0 * moments(&b, a)[0];
                let lu = lu_solve(&m, n, &rhs).unwrap();
                // equilibrated: rows then columns to unit max norm
                let mut e = DMatrix::from_row_slice(n, n, &m);
                let mut rs = vec![1.0; n];
                for (i, mut row) in e.row_iter_mut().enumerate() {
                    rs[i] = 1.0 / row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    row *= rs[i];
                }
                let mut cs = vec![1.0; n];
                for (j, mut col) in e.column_iter_mut().enumerate() {
                    cs[j] = 1.0 / col.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    col *= cs[j];
                }
                let rhs_e = DVector::from_iterator(n, (0..n).map(|i| rhs[i] * rs[i]));
                let y = e.clone().lu().solve(&rhs_e).unwrap();
                let eq: Vec<f64> = (0..n).map(|j| y[j] * cs[j]).collect();
                let y2 = e.clone().full_piv_lu().solve(&rhs_e).unwrap();
                let fp: Vec<f64> = (0..n).map(|j| y2[j] * cs[j]).collect();
                let svd = e.clone().svd(true, true);
                let y3 = svd.solve(&rhs_e, 0.0).unwrap();
                let sv: Vec<f64> = (0..n).map(|j| y3[j] * cs[j]).collect();
                let cond = svd.singular_values.max() / svd.singular_values.min();
                let t0 = tau(&lu);
                println!(
                    "  {},{},{} one operator: tau_tr LU {t0:.9}, equilibrated LU {:+.2e}, full-pivot {:+.2e}, SVD {:+.2e}; condition (equilibrated) {cond:.2e}",
                    r.spin_nodes, r.laguerre, r.orientation,
                    tau(&eq) / t0 - 1.0, tau(&fp) / t0 - 1.0, tau(&sv) / t0 - 1.0
                );
            }
            // the gains d ln tau / d ln zeta (this host, zeta moved by +-1e-3) and d ln tau /
            // d ln theta (the Gaussian host at this host's theta, zeta; theta moved by +-1e-2),
            // central differences of the dithered means
            let mean = |g: &GalerkinHost| {
                let e = dithered(&p, g, &b);
                (e[0][1], e[1][1])
            };
            let gain = |lo: (f64, f64), hi: (f64, f64), eps: f64| {
                (
                    (hi.0 / lo.0).ln() / (2.0 * eps),
                    (hi.1 / lo.1).ln() / (2.0 * eps),
                )
            };
            let with_zeta = |f: f64| {
                let mut g = h.clone();
                g.zeta *= f;
                g
            };
            let gz = gain(
                mean(&with_zeta(1.0 - 1e-3)),
                mean(&with_zeta(1.0 + 1e-3)),
                1e-3,
            );
            let gt = gain(
                mean(&GalerkinHost::gaussian(&p, th * (1.0 - 1e-2), ze).unwrap()),
                mean(&GalerkinHost::gaussian(&p, th * (1.0 + 1e-2), ze).unwrap()),
                1e-2,
            );
            println!(
                "  {},{},{} d ln tau_tr, tau_rot / d ln zeta: {:+.3} {:+.3}; / d ln theta (Gaussian host): {:+.3} {:+.3}",
                r.spin_nodes, r.laguerre, r.orientation, gz.0, gz.1, gt.0, gt.1
            );
        }
    }
}
