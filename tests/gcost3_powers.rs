//! The impurity's operator by the rank-one sums of §13 (normal blocks by the closed form of
//! eq. 12.5; the power forms of eqs. 19.1-19.4 this file was written for are withdrawn,
//! derivations/galerkin.md §19.9) against an independent Monte Carlo of the collision
//! integral, and against the element-by-element contraction (eq. 12.7).

mod common;

use common::galerkin_mc::*;
use roughgas::theory::galerkin::correlated::CorrelatedElements;
use roughgas::theory::galerkin::{galerkin_host, galerkin_impurity};

/// `L[A][psi] = sum_B T[A][B][psi] c_B` (eq. 5.1) by the rank-one sums of §13, for partner coefficients on two partner translational temperatures (one
/// of them with two spin temperatures, one coefficient negative, as a host's can be), against
/// the same sum of plain Monte Carlo rows of eq. 3.1 (`PairRule::collide`, sigma_hat uniform,
/// trials drawn with a random sign of rho, tests evaluated directly; 2·10⁶ samples per pair).
/// Rows of orientation level 1 (correlated normal blocks on both sides). Every element within 5 combined standard errors (the closed form has no error
/// of its own); at least 8 elements, 3 of them chi^2 tests, resolved to 2 % (5 standard
/// errors below 2 % of the value), so a 2 % error in the operator's forms is seen.
#[test]
fn rank_one_operator_matches_monte_carlo_of_the_collision_integral() {
    let (p, bi, bj, rule, sig) = unequal_pair(res(3, 1, 1));
    let el = CorrelatedElements::new(&bi, &rule, sig, 1.0).unwrap();
    let partners = [
        (bj.idx(2, 0), 0.7),
        (bj.idx(1, 1), 0.5),
        (bj.idx(0, 1), -0.2),
    ];
    let mut c = vec![0.0; bj.n()];
    for &(b, w) in &partners {
        c[b] = w;
    }
    let l = el.contract_partner(&bi, &bj, &c);
    let n = bi.n();
    let level = n / 2;
    let rows = [level + bi.idx(1, 1), level + bi.idx(2, 0)];
    let (mut resolved, mut resolved_chi) = (0, 0);
    for (r, &a) in rows.iter().enumerate() {
        assert!(bi.correlation(a) != 0.0);
        let (mut mean, mut var) = (vec![0.0; n], vec![0.0; n]);
        for (case, &(b, w)) in partners.iter().enumerate() {
            let mc = mc_row(&p, &bi, &bj, a, b, 2_000_000, 40 + (3 * r + case) as u64);
            for (psi, (m, se)) in mc.into_iter().enumerate() {
                mean[psi] += w * m;
                var[psi] += w * w * se * se;
            }
        }
        // the number test psi = 1 is 0 exactly in the Monte Carlo and to rounding (10^-13 of
        // the row's largest element) in the closed form's gain - loss
        let scale = l[a * n..][..n].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for psi in 0..n {
            let (v, m, se) = (l[a * n + psi], mean[psi], var[psi].sqrt());
            assert!(
                (v - m).abs() < 5.0 * se + 1e-13 * scale,
                "row {a}, test {psi}: exact {v}, MC {m} +- {se}"
            );
            if 5.0 * se < 0.02 * v.abs() {
                resolved += 1;
                if bi.tests[psi].ec == 1 {
                    resolved_chi += 1;
                }
            }
        }
    }
    assert!(
        resolved >= 8 && resolved_chi >= 3,
        "resolved at 2 %: {resolved} ({resolved_chi} chi^2 tests)"
    );
}

/// At real bases (alpha 0.9 S 1.5 and alpha 0.7 S 2.0, the host solved at (8, 2, 1); impurity
/// references from its own iteration, eq. 5.4) the operator by the rank-one sums of §13 (the
/// closed form of eq. 12.5 per partner temperature) equals the element-by-element
/// contraction of eq. 12.7 (eq. 12.5 per trial pair) to 1e-12 of each row's largest element:
/// rounding in sums of ~10^3 terms of either sign (measured 2·10⁻¹⁴ at (20, 5, 1),
/// `galerkin_cost lcheck`); a 2 % error in a normal block is >= 10^-4 of a row's largest
/// element. (Written for the power forms of eqs. 19.2-19.4, withdrawn, galerkin.md §19.9;
/// this row check alone did not see their fault: tests/gfix_ladder.rs does.)
#[test]
fn rank_one_operator_equals_the_element_contraction() {
    for (alpha, s) in [(0.9, 1.5), (0.7, 2.0)] {
        let p = scene(alpha, -0.5, s);
        let r = res(8, 2, 1);
        let host = galerkin_host(&p, r).unwrap().unwrap();
        let imp = galerkin_impurity(&p, &host, r).unwrap().unwrap();
        operator_both_ways(&p, &host, &imp.basis, &format!("alpha {alpha} S {s}"));
    }
}
