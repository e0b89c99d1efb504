//! The impurity with a level of axial trials, uniaxial or chiral (derivations/galerkin.md §20) against the E = 1
//! default, at a list of resolutions: tau_tr, tau_rot, the orientation cumulant b_1, the edge
//! share, the axial level's share of <y>, the condition of the final linear system (eq.
//! 5.2, rows scaled to unit max norm, 2-norm), passes and wall seconds. The host is solved
//! once per resolution at E = 1 and shared by both impurity solves.
//!
//! `cargo run --release --example uniax_convergence -- ALPHA SIZE_RATIO K,P [K,P ...]`
//! (beta -0.5, kappa 2/5, m1/m2 = S^3, 3 decades, grids by eq. 14.1; environment UNIAX_KIND
//! `uniaxial` (default) or `chiral`, UNIAX_PARAM: eta or c, default `axial::ANISOTROPY`,
//! `axial::CHIRALITY`; nothing from DSMC.)

use nalgebra::DMatrix;
use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::axial::{Axial, ANISOTROPY, CHIRALITY};
use roughgas::theory::galerkin::impurity::{
    drift_of, galerkin_impurity_with, lorentz_operator, system_matrix,
};
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, Basis, GalerkinHost, GalerkinImpurity, Resolution,
};
use std::time::Instant;

/// The 2-norm condition of the impurity's final system with its rows scaled to unit max norm.
fn condition(p: &ImpurityProblem, host: &GalerkinHost, i: &GalerkinImpurity) -> f64 {
    let b = &i.basis;
    let l = lorentz_operator(p, host, b);
    let m = system_matrix(&l, &drift_of(b), host, b);
    let n = b.n();
    let mut a = DMatrix::from_row_slice(n, n, &m);
    for mut row in a.row_iter_mut() {
        let s = row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        row /= s;
    }
    let sv = a.singular_values();
    sv.max() / sv.min()
}

/// The axial level's share of <y> (eq. 2.7's functional on the third level).
fn uniaxial_share(i: &GalerkinImpurity) -> f64 {
    let f = i.basis.moment_functional(0, 1);
    let total: f64 = f.iter().zip(&i.a).map(|(x, y)| x * y).sum();
    let first = 2 * i.basis.res.isotropic_n();
    let part: f64 = f[first..]
        .iter()
        .zip(&i.a[first..])
        .map(|(x, y)| x * y)
        .sum();
    part / total
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let alpha: f64 = args[0].parse().expect("ALPHA");
    let s: f64 = args[1].parse().expect("SIZE_RATIO");
    let chiral = std::env::var("UNIAX_KIND").is_ok_and(|k| k == "chiral");
    let param = std::env::var("UNIAX_PARAM")
        .ok()
        .map(|v| v.parse::<f64>().unwrap());
    let kind = if chiral {
        Axial::Chiral(param.unwrap_or(CHIRALITY))
    } else {
        Axial::Uniaxial(param.unwrap_or(ANISOTROPY))
    };
    let p = ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s).unwrap();
    println!("alpha {alpha}, beta -0.5, kappa 2/5, S {s}, m1/m2 S^3, axial level {kind:?}");
    println!(
        "{:>3} {:>2} {:>9} | {:>10} {:>11} {:>8} {:>8} {:>9} {:>8} {:>9} {:>2} {:>7}",
        "K",
        "P",
        "trials",
        "tau_tr",
        "tau_rot",
        "a11_1",
        "b_1",
        "edge_1",
        "axial y",
        "cond",
        "ps",
        "s"
    );
    for spec in &args[2..] {
        let v: Vec<usize> = spec.split(',').map(|x| x.parse().unwrap()).collect();
        let res = Resolution {
            spin_nodes: v[0],
            laguerre: v[1],
            decades: 3.0,
            orientation: 1,
        };
        let host = galerkin_host(&p, res).unwrap().expect("host");
        for uni in [false, true] {
            let t0 = Instant::now();
            let out = if uni {
                galerkin_impurity_with(&p, &host, None, |t, r| {
                    Basis::with_axial(res, &p.impurity, t, r, kind)
                })
            } else {
                galerkin_impurity(&p, &host, res)
            }
            .unwrap();
            let secs = t0.elapsed().as_secs_f64();
            let label = match (uni, chiral) {
                (false, _) => "E1",
                (true, false) => "E1+uniax",
                (true, true) => "E1+chiral",
            };
            match out {
                Ok(i) => println!(
                    "{:>3} {:>2} {:>9} | {:>10.5} {:>11.4} {:>8.4} {:>8.4} {:>9.2e} {:>8.4} {:>9.2e} {:>2} {:>7.2}",
                    v[0],
                    v[1],
                    label,
                    i.tau_tr,
                    i.tau_rot,
                    i.cumulants[2],
                    i.basis.orientation_cumulant(&i.a),
                    i.edge_share,
                    if uni { uniaxial_share(&i) } else { 0.0 },
                    condition(&p, &host, &i),
                    i.passes,
                    secs
                ),
                Err(e) => println!("{:>3} {:>2} {:>9} | {e:?}", v[0], v[1], label),
            }
        }
    }
}
