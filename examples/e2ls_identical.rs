//! An impurity identical to the host under the least-squares impurity of
//! derivations/galerkin.md §24 (eq. 24.3): tau_tr - 1, tau_rot - 1 and b_1 - b_host for each
//! set of extra tests, row weighting and solver.
//!
//! `cargo run --release --example e2ls_identical -- ALPHA BETA K,P,E_HOST [K,P,E_HOST ...]`
//! (kappa 2/5, the impurity at E = 2 on the host's grids; E_HOST 1 or 2).

use roughgas::model::ImpurityProblem;
use roughgas::theory::galerkin::lsq::{
    lsq_null_vector, operator_and_drift, summary, ExtendedBasis, Family, Rows,
};
use roughgas::theory::galerkin::{galerkin_host, Resolution};

#[path = "common/galerkin_experiment.rs"]
mod galerkin_experiment;

const USAGE: &str =
    "cargo run --release --example e2ls_identical -- ALPHA BETA K,P,E_HOST [K,P,E_HOST ...]";

fn main() {
    let (alpha, beta, rungs) = galerkin_experiment::args(USAGE, 3);
    let p = galerkin_experiment::or_usage(
        ImpurityProblem::new(alpha, beta, alpha, beta, 0.4, 0.4, 1.0, 1.0),
        USAGE,
    );
    use Family::*;
    let all = [ShiftedChi2, ShiftedQuartic, ShiftedIsotropic];
    for v in &rungs {
        let res = |e| Resolution {
            spin_nodes: v[0],
            laguerre: v[1],
            decades: 3.0,
            orientation: e,
        };
        let host = galerkin_host(&p, res(v[2])).unwrap().unwrap();
        let bh = host.basis.orientation_cumulant(&host.a);
        let ext = ExtendedBasis::new(
            res(2),
            &p.impurity,
            host.basis.temps[host.basis.centre.0],
            host.basis.rots[host.basis.centre.1],
            &all,
        )
        .unwrap();
        let (l, d) = operator_and_drift(&p, &host, &ext);
        println!("K {} P {} host E {}: b_host {bh:.5}", v[0], v[1], v[2]);
        for (label, fams) in [
            ("sq", &all[..0]),
            ("+chi2'", &all[..1]),
            ("+q'", &all[1..2]),
            ("+chi2'+q'", &all[..2]),
            ("+all", &all[..]),
        ] {
            for w in [Rows::MaxNorm, Rows::TwoNorm] {
                let s = lsq_null_vector(&l, &d, host.zeta, &ext.basis, &ext.rows(fams), w).unwrap();
                for (k, c) in [("svd", &s.svd), ("cls", &s.constrained)] {
                    let m = summary(&ext.basis, &host, c);
                    println!(
                        "  {label:<10} {w:?} {k}: tau_tr-1 {:>9.2e} tau_rot-1 {:>9.2e} b-b_host {:>9.2e} edge {:.1e} sigma {:.2e} {:.2e}",
                        m.tau_tr - 1.0,
                        m.tau_rot - 1.0,
                        m.b - bh,
                        m.edge,
                        s.sigma[0],
                        s.sigma[1]
                    );
                }
            }
        }
    }
}
