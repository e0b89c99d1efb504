//! The impurity on an orthogonalised trial span (derivations/galerkin.md §25) against the
//! resolution: at each rung (K, P) the host at (K, P, 1) (the default ladder's; §22: the heavy
//! impurity sees it only through zeta), the default E = 1 impurity (its grid placed by eq.
//! 5.4), then on that same grid the E = 2 (and the E = 1) trials: the square SVD answer of eq.
//! 24.3 (all N trials), and the reduced solves of eqs. 25.2-25.3 at the cut eps of eq. 25.1
//! (the rule sqrt(machine eps)) and a decade either side.
//!
//! `cargo run --release --example e2orth_convergence -- ALPHA S K,P [K,P ...]`
//! (`E2ORTH_EXTRA=1` adds the tests of eq. 24.1 and the solve "(b+)": least squares over all of
//! them, the span from G over all of them.)
//! (beta -0.5, kappa 2/5, m1/m2 = S^3, D 3; nothing from DSMC enters: the DSMC column is the
//! yardstick of galerkin.md eq. 18.8 / fig2a, printed where known.)
//! Columns: label, r (kept trials), rows x cols of the solved operator, tau_tr, tau_rot (and
//! vs DSMC), a11_1, b_1, the bound -(3/5)(1 + a11_1), edge_1, the two smallest singular values
//! of the solved operator over its largest, seconds of the solve (the operator once per rung,
//! printed on its own line).

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::lsq::{
    lsq_null_vector, operator_and_drift, summary, ExtendedBasis, Family, LsqSolution, Rows,
};
use roughgas::theory::galerkin::reduced::{
    reduced_lsq, reduced_square, Operator, TrialSpan, EPS_RULE,
};
use roughgas::theory::galerkin::{galerkin_host, galerkin_impurity, GalerkinHost, Resolution};
use std::time::Instant;

struct Row<'a> {
    label: String,
    r: usize,
    c: &'a [f64],
    sol: Option<&'a LsqSolution>,
    secs: f64,
}

#[path = "common/galerkin_experiment.rs"]
mod galerkin_experiment;
use galerkin_experiment::dsmc;

fn line(ext: &ExtendedBasis, host: &GalerkinHost, row: Row, d: Option<(f64, f64)>) {
    let s = summary(&ext.basis, host, row.c);
    let vs = d.map_or(String::new(), |(t, r)| {
        format!(
            "{:+7.2}% {:+7.2}%",
            100.0 * (s.tau_tr / t - 1.0),
            100.0 * (s.tau_rot / r - 1.0)
        )
    });
    let (shape, sig) = row.sol.map_or(("-".to_string(), "-".to_string()), |x| {
        (
            format!("{}x{}", x.shape.0, x.shape.1),
            format!("{:>9.2e} {:>9.2e}", x.sigma[0], x.sigma[1]),
        )
    });
    println!(
        "  {:<22} {:>4} {:>9} {:>11.6} {:>11.4} {} {:>8.4} {:>8.4} {:>7.3} {:>9.2e} {} {:>6.3}",
        row.label,
        row.r,
        shape,
        s.tau_tr,
        s.tau_rot,
        vs,
        s.a11,
        s.b,
        -0.6 * (1.0 + s.a11),
        s.edge,
        sig,
        row.secs
    );
}

/// The square SVD answer and the reduced solves at eps/10, eps, 10 eps on `ext`.
fn variants(
    name: &str,
    p: &ImpurityProblem,
    host: &GalerkinHost,
    ext: &ExtendedBasis,
    extra: bool,
    d: Option<(f64, f64)>,
) {
    let t0 = Instant::now();
    let (l, dr) = operator_and_drift(p, host, ext);
    let n = ext.basis.n();
    let nt = ext.basis.tests.len();
    println!(
        "  [{name}: N {n}, operator over {nt} tests {:.2} s]",
        t0.elapsed().as_secs_f64()
    );
    let op = Operator {
        l: &l,
        d: &dr,
        zeta: host.zeta,
        basis: &ext.basis,
    };
    let own: Vec<usize> = (0..n).collect();
    let rows_own = ext.rows(&[]);
    let t = Instant::now();
    let sq = lsq_null_vector(&l, &dr, host.zeta, &ext.basis, &rows_own, Rows::MaxNorm).unwrap();
    let secs = t.elapsed().as_secs_f64();
    line(
        ext,
        host,
        Row {
            label: format!("{name} square svd"),
            r: n,
            c: &sq.svd,
            sol: Some(&sq),
            secs,
        },
        d,
    );
    let t = Instant::now();
    let span = TrialSpan::new(&ext.basis, &own).unwrap();
    let ts = t.elapsed().as_secs_f64();
    let all: Vec<usize> = (0..nt).collect();
    let span_all = extra.then(|| TrialSpan::new(&ext.basis, &all).unwrap());
    let g = &span.sigma;
    println!(
        "  [{name}: G over own tests ({ts:.2} s): sigma_min/max {:.2e}, next {:.2e}; r at eps/10, eps, 10 eps: {}, {}, {}{}]",
        g[g.len() - 1],
        g[g.len() - 2],
        span.kept(EPS_RULE / 10.0),
        span.kept(EPS_RULE),
        span.kept(EPS_RULE * 10.0),
        span_all.as_ref().map_or(String::new(), |s| format!(
            "; over all {nt} tests: sigma_min/max {:.2e}, r {}, {}, {}",
            s.sigma[s.sigma.len() - 1],
            s.kept(EPS_RULE / 10.0),
            s.kept(EPS_RULE),
            s.kept(EPS_RULE * 10.0)
        ))
    );
    let rows_all = ext.rows(&ext.families);
    for (tag, eps) in [
        ("eps/10", EPS_RULE / 10.0),
        ("eps", EPS_RULE),
        ("10eps", EPS_RULE * 10.0),
    ] {
        let t = Instant::now();
        let a = reduced_square(&op, &span, eps).unwrap();
        let secs = t.elapsed().as_secs_f64();
        for (solver, c) in [("svd", &a.svd), ("cls", &a.constrained)] {
            line(
                ext,
                host,
                Row {
                    label: format!("{name} (a) {tag} {solver}"),
                    r: span.kept(eps),
                    c,
                    sol: Some(&a),
                    secs,
                },
                d,
            );
        }
        let t = Instant::now();
        let b = reduced_lsq(&op, &span, eps, &rows_own, Rows::MaxNorm).unwrap();
        let secs = t.elapsed().as_secs_f64();
        for (solver, c) in [("svd", &b.svd), ("cls", &b.constrained)] {
            line(
                ext,
                host,
                Row {
                    label: format!("{name} (b) {tag} {solver}"),
                    r: span.kept(eps),
                    c,
                    sol: Some(&b),
                    secs,
                },
                d,
            );
        }
        if let Some(sa) = &span_all {
            let t = Instant::now();
            let b = reduced_lsq(&op, sa, eps, &rows_all, Rows::MaxNorm).unwrap();
            let secs = t.elapsed().as_secs_f64();
            line(
                ext,
                host,
                Row {
                    label: format!("{name} (b+) {tag} cls"),
                    r: sa.kept(eps),
                    c: &b.constrained,
                    sol: Some(&b),
                    secs,
                },
                d,
            );
        }
    }
}

const USAGE: &str = "cargo run --release --example e2orth_convergence -- ALPHA S K,P [K,P ...]";

fn main() {
    let (alpha, s, rungs) = galerkin_experiment::args(USAGE, 2);
    let extra = std::env::var("E2ORTH_EXTRA").is_ok_and(|v| v == "1");
    let p = galerkin_experiment::or_usage(
        ImpurityProblem::new(alpha, -0.5, alpha, -0.5, 0.4, 0.4, s.powi(3), s),
        USAGE,
    );
    let d = dsmc(alpha, s);
    println!("alpha {alpha}, beta -0.5, kappa 2/5, S {s}, m1/m2 S^3, D 3; DSMC {d:?}; eps {EPS_RULE:.3e}");
    for v in &rungs {
        let res = |e| Resolution {
            spin_nodes: v[0],
            laguerre: v[1],
            decades: 3.0,
            orientation: e,
        };
        let t0 = Instant::now();
        let host = match galerkin_host(&p, res(1)) {
            Ok(Ok(h)) => h,
            other => {
                println!("K {} P {}: no host (K, P, 1): {other:?}", v[0], v[1]);
                continue;
            }
        };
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
        let e1 = ExtendedBasis::new(res(1), &p.impurity, tr, rr, &[]).unwrap();
        line(
            &e1,
            &host,
            Row {
                label: "E1 default (LU)".into(),
                r: i1.basis.n(),
                c: &i1.a,
                sol: None,
                secs: ti,
            },
            d,
        );
        use Family::*;
        let fams: &[Family] = if extra {
            &[ShiftedChi2, ShiftedQuartic, ShiftedIsotropic]
        } else {
            &[]
        };
        let e2 = ExtendedBasis::new(res(2), &p.impurity, tr, rr, fams).unwrap();
        variants("E2", &p, &host, &e2, extra, d);
        variants("E1", &p, &host, &e1, false, d);
    }
}
