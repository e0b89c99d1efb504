//! The over-determined (least-squares) impurity of derivations/galerkin.md §24 against the
//! resolution: at each rung (K, P) the host at (K, P, 1) (the default ladder's), the default
//! E = 1 impurity (its grid placed by eq. 5.4), then on that same grid the E = 2 trials
//! (eq. 18.1) over E = 2's tests plus extra families (eq. 24.1), rows weighted by unit max norm
//! or unit 2-norm (eq. 24.2), the null vector by SVD or by constrained least squares (eq. 24.3);
//! also the square E = 2 LU answer (eq. 5.2) and E = 1's trials with extra tests.
//!
//! `cargo run --release --example e2ls_convergence -- ALPHA S K,P [K,P ...]`
//! (beta -0.5, kappa 2/5, m1/m2 = S^3, D 3; nothing from DSMC enters: the DSMC column is the
//! yardstick of galerkin.md eq. 18.8 / fig2a, printed where known.)
//! Columns: rows x cols of the solved operator, tau_tr, tau_rot (and vs DSMC), a11_1, b_1, the
//! bound -(3/5)(1 + a11_1), edge_1, the two smallest singular values over the largest, the
//! seconds of the operator (once per test set and rung) and of the solve.

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::impurity::null_vector_with;
use roughgas::theory::galerkin::lsq::{
    lsq_balances_exact, lsq_null_vector, operator_and_drift, summary, ExtendedBasis, Family, Rows,
    Summary,
};
use roughgas::theory::galerkin::{
    galerkin_host, galerkin_impurity, Basis, GalerkinHost, Resolution,
};
use std::time::Instant;

#[path = "common/galerkin_experiment.rs"]
mod galerkin_experiment;
use galerkin_experiment::dsmc;

fn line(
    label: &str,
    shape: (usize, usize),
    s: &Summary,
    sig: Option<[f64; 2]>,
    secs: f64,
    d: Option<(f64, f64)>,
) {
    let vs = d.map_or(String::new(), |(t, r)| {
        format!(
            "{:+7.2}% {:+7.2}%",
            100.0 * (s.tau_tr / t - 1.0),
            100.0 * (s.tau_rot / r - 1.0)
        )
    });
    let sig = sig.map_or("         -         -".to_string(), |g| {
        format!("{:>10.2e} {:>9.2e}", g[0], g[1])
    });
    println!(
        "  {:<26} {:>4}x{:<4} {:>11.6} {:>11.4} {} {:>8.4} {:>8.4} {:>7.3} {:>9.2e} {} {:>7.2}",
        label,
        shape.0,
        shape.1,
        s.tau_tr,
        s.tau_rot,
        vs,
        s.a11,
        s.b,
        -0.6 * (1.0 + s.a11),
        s.edge,
        sig,
        secs
    );
}

fn variants(
    name: &str,
    p: &ImpurityProblem,
    host: &GalerkinHost,
    ext: &ExtendedBasis,
    sets: &[(&str, Vec<Family>)],
    d: Option<(f64, f64)>,
) {
    let t0 = Instant::now();
    let (l, dr) = operator_and_drift(p, host, ext);
    let op = t0.elapsed().as_secs_f64();
    println!(
        "  [{name}: operator over {} tests, {op:.2} s]",
        ext.basis.tests.len()
    );
    let n = ext.basis.n();
    let nt = ext.basis.tests.len();
    {
        // how dependent the trials are as the tests see them: E_A[psi] over every test,
        // rows at unit max norm (galerkin.md eq. 24.9)
        let g = nalgebra::DMatrix::from_fn(nt, n, |i, a| {
            ext.basis.test_expectation(a, &ext.basis.tests[i])
        });
        let g = nalgebra::DMatrix::from_fn(nt, n, |i, a| {
            let m = g.row(i).iter().fold(0.0f64, |s, x| s.max(x.abs()));
            g[(i, a)] / m
        });
        let svd = g.svd(false, true);
        let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
        sv.sort_by(f64::total_cmp);
        // is G's most invisible combination also a near-null vector of the operator (all
        // rows, unit max norm)? |A v| / sigma_max(A)
        let imin = (0..sv.len())
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .unwrap();
        let v_t = svd.v_t.as_ref().unwrap();
        let rows: Vec<usize> = (1..nt).collect();
        let a = nalgebra::DMatrix::from_fn(rows.len(), n, |i, c| {
            let psi = rows[i];
            let row = |c: usize| l[c * nt + psi] + host.zeta * dr[psi * n + c];
            let m = (0..n).fold(0.0f64, |s, k| s.max(row(k).abs()));
            row(c) / m
        });
        let v = v_t.row(imin).transpose();
        let av = (&a * &v).norm() / v.norm();
        let amax = a.singular_values().max();
        println!(
            "  [{name}: trial expectations over all tests: sigma_min/max {:.2e}, next {:.2e}; |A v_min|/sigma_max(A) {:.2e}]",
            sv[0] / sv[sv.len() - 1],
            sv[1] / sv[sv.len() - 1],
            av / amax
        );
    }
    // the square LU answer on the same grid (eq. 5.2), the basis's own tests only
    let sq = Basis::new(
        ext.basis.res,
        &p.impurity,
        ext.basis.temps[ext.basis.centre.0],
        ext.basis.rots[ext.basis.centre.1],
    )
    .unwrap();
    assert_eq!(sq.tests[..], ext.basis.tests[..n]);
    let l_sq: Vec<f64> = (0..n)
        .flat_map(|c| l[c * nt..c * nt + n].to_vec())
        .collect();
    let t1 = Instant::now();
    if let Some(c) = null_vector_with(&l_sq, &dr[..n * n], host, &sq) {
        line(
            &format!("{name} square LU"),
            (n, n),
            &summary(&sq, host, &c),
            None,
            t1.elapsed().as_secs_f64(),
            d,
        );
    }
    for (label, fams) in sets {
        let rows = ext.rows(fams);
        for w in [Rows::MaxNorm, Rows::TwoNorm] {
            let t = Instant::now();
            let Some(sol) = lsq_null_vector(&l, &dr, host.zeta, &ext.basis, &rows, w) else {
                println!("  {name} {label} {w:?}: no SVD");
                continue;
            };
            let secs = t.elapsed().as_secs_f64();
            let wl = if w == Rows::MaxNorm { "max" } else { "2" };
            line(
                &format!("{name} {label} {wl} svd"),
                sol.shape,
                &summary(&ext.basis, host, &sol.svd),
                Some(sol.sigma),
                secs,
                d,
            );
            line(
                &format!("{name} {label} {wl} cls"),
                sol.shape,
                &summary(&ext.basis, host, &sol.constrained),
                Some(sol.sigma),
                secs,
                d,
            );
            let t = Instant::now();
            if let Some((c, sig)) = lsq_balances_exact(&l, &dr, host.zeta, &ext.basis, &rows, w) {
                line(
                    &format!("{name} {label} {wl} bal"),
                    sol.shape,
                    &summary(&ext.basis, host, &c),
                    Some(sig),
                    t.elapsed().as_secs_f64(),
                    d,
                );
            }
        }
    }
}

const USAGE: &str = "cargo run --release --example e2ls_convergence -- ALPHA S K,P [K,P ...]";

fn main() {
    let (alpha, s, rungs) = galerkin_experiment::args(USAGE, 2);
    let p = galerkin_experiment::or_usage(
        ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s),
        USAGE,
    );
    let d = dsmc(alpha, s);
    println!("alpha {alpha}, beta -0.5, kappa 2/5, S {s}, m1/m2 S^3, D 3; DSMC {d:?}");
    for v in &rungs {
        let res = |e| Resolution {
            spin_nodes: v[0],
            laguerre: v[1],
            decades: 3.0,
            orientation: e,
        };
        let t0 = Instant::now();
        let host = galerkin_host(&p, res(1)).unwrap().unwrap();
        let th = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let i1 = galerkin_impurity(&p, &host, res(1)).unwrap().unwrap();
        let ti = t1.elapsed().as_secs_f64();
        let (tr, rr) = (
            i1.basis.temps[i1.basis.centre.0],
            i1.basis.rots[i1.basis.centre.1],
        );
        println!(
            "K {} P {}: host (K, P, 1) theta {:.6} zeta {:.6} ({th:.2} s); grid T_ref {tr}, R_ref {rr}",
            v[0], v[1], host.theta, host.zeta
        );
        line(
            "E1 default",
            (i1.basis.n(), i1.basis.n()),
            &summary(&i1.basis, &host, &i1.a),
            None,
            ti,
            d,
        );
        use Family::*;
        let e2 = ExtendedBasis::new(
            res(2),
            &p.impurity,
            tr,
            rr,
            &[ShiftedChi2, ShiftedQuartic, ShiftedIsotropic],
        )
        .unwrap();
        variants(
            "E2",
            &p,
            &host,
            &e2,
            &[
                ("sq", vec![]),
                ("+chi2'", vec![ShiftedChi2]),
                ("+q'", vec![ShiftedQuartic]),
                ("+chi2'+q'", vec![ShiftedChi2, ShiftedQuartic]),
                ("+all", vec![ShiftedChi2, ShiftedQuartic, ShiftedIsotropic]),
            ],
            d,
        );
        let e1 = ExtendedBasis::new(
            res(1),
            &p.impurity,
            tr,
            rr,
            &[Quartic, ShiftedChi2, ShiftedQuartic, ShiftedIsotropic],
        )
        .unwrap();
        variants(
            "E1",
            &p,
            &host,
            &e1,
            &[
                ("sq", vec![]),
                ("+q", vec![Quartic]),
                ("+chi2'", vec![ShiftedChi2]),
                (
                    "+all",
                    vec![Quartic, ShiftedChi2, ShiftedQuartic, ShiftedIsotropic],
                ),
            ],
            d,
        );
    }
}
