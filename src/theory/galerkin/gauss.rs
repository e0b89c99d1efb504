//! Exact Gaussian integrals of the pair collision integral (derivations/galerkin.md §3,
//! eqs. 3.4-3.8): with the impact direction fixed at `sigma_hat = z`, the rule maps the pair's
//! 12 velocity and spin components linearly, `z' = L z` (eq. 3.3), so every collision integral
//! of a Gaussian pair density against a Gaussian test function times at most two quadratic
//! forms is a closed form in 12 x 12 linear algebra: no quadrature.
//!
//! Coordinates `z = (v_i, omega_i, v_j, omega_j)`; the normal relative velocity is
//! `u = e . z = v_i,z - v_j,z` (approaching when `u > 0`).

use crate::collision::{PairRule, Vec3};
use nalgebra::{SMatrix, SVector};

/// 12 x 12 matrix of the pair's phase space.
pub type M12 = SMatrix<f64, 12, 12>;
/// 12-vector.
pub type V12 = SVector<f64, 12>;

/// `1/sqrt(2 pi)`.
const K: f64 = 0.398_942_280_401_432_7;

/// The linear map of the rule at `sigma_hat = z` (eq. 3.3), derived by applying
/// [`PairRule::collide`] to the 12 unit vectors (the rule is linear in the velocities and
/// spins at fixed impact direction).
pub fn collision_map(rule: &PairRule) -> M12 {
    let sigma_hat = Vec3::new(0.0, 0.0, 1.0);
    let mut l = M12::zeros();
    for c in 0..12 {
        let mut e = [Vec3::zeros(); 4];
        e[c / 3][c % 3] = 1.0;
        let [mut vi, mut wi, mut vj, mut wj] = e;
        rule.collide(&sigma_hat, &mut vi, &mut wi, &mut vj, &mut wj);
        for (b, v) in [vi, wi, vj, wj].iter().enumerate() {
            for a in 0..3 {
                l[(3 * b + a, c)] = v[a];
            }
        }
    }
    l
}

/// The normal relative velocity's functional `e` (eq. 3.3).
pub fn normal_functional() -> V12 {
    let mut e = V12::zeros();
    e[2] = 1.0;
    e[8] = -1.0;
    e
}

/// `E_Sigma[u_+ q_1 q_2 exp(-z.Q z/2)]` for the centred Gaussian of diagonal covariance `var`
/// (eq. 3.6), `q = z.A z` for each given form (none, one or two), `u = e.z`. Returns `None`
/// if `1 + Sigma^{1/2} Q Sigma^{1/2}` is not positive definite (never for Q >= 0).
pub fn moment(var: &V12, q: &M12, forms: &[&M12], e: &V12) -> Option<f64> {
    let d = var.map(f64::sqrt);
    // S = 1 + D Q D, C = D S^{-1} D (eq. 3.6)
    let mut s = *q;
    for r in 0..12 {
        for c in 0..12 {
            s[(r, c)] *= d[r] * d[c];
        }
        s[(r, r)] += 1.0;
    }
    let ch = s.cholesky()?;
    let det_sqrt: f64 = ch.l_dirty().diagonal().iter().product();
    let mut c = ch.inverse();
    for r in 0..12 {
        for cc in 0..12 {
            c[(r, cc)] *= d[r] * d[cc];
        }
    }
    Some(u_plus_moment(&c, det_sqrt, forms, e))
}

/// [`moment`] for a full covariance `F F^T` (eq. 3.6 with `Sigma^{1/2}` replaced by the factor
/// `F`; the correlated trial functions of eq. 8.1).
pub fn moment_factor(f: &M12, q: &M12, forms: &[&M12], e: &V12) -> Option<f64> {
    let (c, det_sqrt) = super::orientation::tilted_covariance(f, q)?;
    Some(u_plus_moment(&c, det_sqrt, forms, e))
}

/// `E_C[u_+ q_1 q_2] / det_sqrt` (eqs. 3.7-3.8), in any dimension N (12 for the pair;
/// 7 for the marginal `(u, v'_i, omega'_i)` of the uniaxial trials, eq. 20.5).
pub fn u_plus_moment<const N: usize>(
    c: &SMatrix<f64, N, N>,
    det_sqrt: f64,
    forms: &[&SMatrix<f64, N, N>],
    e: &SVector<f64, N>,
) -> f64 {
    let ce = c * e;
    let s2 = e.dot(&ce);
    let sd = s2.sqrt();
    let pre = 1.0 / det_sqrt;
    // u-part b = C e / s^2 and the residual covariance W = C - C e e^T C / s^2 (eq. 3.7)
    let b = ce / s2;
    let w = c - ce * ce.transpose() / s2;
    let m0 = K * sd;
    let m2 = 2.0 * K * sd * s2;
    let m4 = 8.0 * K * sd * s2 * s2;
    let val = match forms {
        [] => m0,
        [a] => {
            let alpha = b.dot(&(*a * b));
            let tr = (*a * w).trace();
            m2 * alpha + m0 * tr
        }
        [a1, a2] => {
            let (ab1, ab2) = (*a1 * b, *a2 * b);
            let (al1, al2) = (b.dot(&ab1), b.dot(&ab2));
            let (aw1, aw2) = (*a1 * w, *a2 * w);
            let (t1, t2) = (aw1.trace(), aw2.trace());
            let cross = ab1.dot(&(w * ab2));
            let tr12 = (aw1 * aw2).trace();
            two_forms([m0, m2, m4], [al1, al2], [t1, t2], cross, tr12)
        }
        _ => unreachable!("at most two quadratic forms (eq. 3.8)"),
    };
    pre * val
}

/// The last line of eq. 3.8 from its ingredients: `m = (E[u_+], E[u_+ u^2], E[u_+ u^4])`,
/// `al_k = b.A_k b`, `t_k = tr(A_k W)`, `cross = b.A_1 W A_2 b`, `tr12 = tr(A_1 W A_2 W)`.
pub fn two_forms(m: [f64; 3], al: [f64; 2], t: [f64; 2], cross: f64, tr12: f64) -> f64 {
    m[2] * al[0] * al[1]
        + m[1] * (al[0] * t[1] + al[1] * t[0] + 4.0 * cross)
        + m[0] * (t[0] * t[1] + 2.0 * tr12)
}

/// `1/sqrt(2 pi)`, for the merged blocks (eq. 8.7).
pub const INV_SQRT_2PI: f64 = K;

/// The pair's coordinates regrouped into the blocks the map L leaves invariant at
/// `sigma_hat = z` (eq. 3.9): the normal velocities `(v_i,z, v_j,z)`, the two tangential
/// groups `(v_i,x, omega_i,y, v_j,x, omega_j,y)` and `(v_i,y, omega_i,x, v_j,y, omega_j,x)`,
/// and the untouched normal spins `(omega_i,z, omega_j,z)`.
const NORMAL: [usize; 2] = [2, 8];
const TANGENTIAL: [[usize; 4]; 2] = [[0, 4, 6, 10], [1, 3, 7, 9]];
const SPIN_Z: [usize; 2] = [5, 11];

/// A block-diagonal 12 x 12 matrix in the blocks of eq. 3.9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blocks {
    n: SMatrix<f64, 2, 2>,
    t: [SMatrix<f64, 4, 4>; 2],
    s: SMatrix<f64, 2, 2>,
}

fn sub<const N: usize>(m: &M12, idx: &[usize; N]) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|r, c| m[(idx[r], idx[c])])
}

impl Blocks {
    /// The blocks of `m`; `None` if `m` has an entry outside them (eq. 3.9).
    pub fn of(m: &M12) -> Option<Self> {
        let mut inside = [[false; 12]; 12];
        let mut mark = |idx: &[usize]| {
            for &r in idx {
                for &c in idx {
                    inside[r][c] = true;
                }
            }
        };
        mark(&NORMAL);
        mark(&TANGENTIAL[0]);
        mark(&TANGENTIAL[1]);
        mark(&SPIN_Z);
        for (r, row) in inside.iter().enumerate() {
            for (c, &ok) in row.iter().enumerate() {
                if !ok && m[(r, c)] != 0.0 {
                    return None;
                }
            }
        }
        Some(Blocks {
            n: sub(m, &NORMAL),
            t: [sub(m, &TANGENTIAL[0]), sub(m, &TANGENTIAL[1])],
            s: sub(m, &SPIN_Z),
        })
    }
}

/// `C = D (1 + D Q D)^{-1} D` and `det(1 + D Q D)^{1/2}` of one block (eq. 3.6).
fn block_cov<const N: usize>(
    var: &[f64; N],
    q: &SMatrix<f64, N, N>,
) -> Option<(SMatrix<f64, N, N>, f64)> {
    let d: [f64; N] = std::array::from_fn(|i| var[i].sqrt());
    let s = SMatrix::<f64, N, N>::from_fn(|r, c| {
        q[(r, c)] * d[r] * d[c] + if r == c { 1.0 } else { 0.0 }
    });
    let ch = s.cholesky()?;
    let det_sqrt: f64 = ch.l_dirty().diagonal().iter().product();
    let inv = ch.inverse();
    Some((SMatrix::from_fn(|r, c| inv[(r, c)] * d[r] * d[c]), det_sqrt))
}

/// [`moment`] in the blocks of eq. 3.9 (the same closed form, eqs. 3.6-3.8, block by block;
/// equal to it to rounding, tested).
pub fn moment_blocks(var: &V12, q: &Blocks, forms: &[&Blocks]) -> Option<f64> {
    let pick = |idx: &[usize]| -> Vec<f64> { idx.iter().map(|&i| var[i]).collect() };
    let vn: [f64; 2] = pick(&NORMAL).try_into().ok()?;
    let vs: [f64; 2] = pick(&SPIN_Z).try_into().ok()?;
    let vt0: [f64; 4] = pick(&TANGENTIAL[0]).try_into().ok()?;
    let vt1: [f64; 4] = pick(&TANGENTIAL[1]).try_into().ok()?;
    let (cn, dn) = block_cov(&vn, &q.n)?;
    let (ct0, dt0) = block_cov(&vt0, &q.t[0])?;
    let (ct1, dt1) = block_cov(&vt1, &q.t[1])?;
    let (cs, ds) = block_cov(&vs, &q.s)?;
    let e = nalgebra::Vector2::new(1.0, -1.0);
    let ce = cn * e;
    let s2 = e.dot(&ce);
    let sd = s2.sqrt();
    let b = ce / s2;
    let wn = cn - ce * ce.transpose() / s2;
    let pre = 1.0 / (dn * dt0 * dt1 * ds);
    let (m0, m2, m4) = (K * sd, 2.0 * K * sd * s2, 8.0 * K * sd * s2 * s2);
    let tr = |a: &Blocks| {
        (a.n * wn).trace() + (a.t[0] * ct0).trace() + (a.t[1] * ct1).trace() + (a.s * cs).trace()
    };
    let val = match forms {
        [] => m0,
        [a] => m2 * b.dot(&(a.n * b)) + m0 * tr(a),
        [a1, a2] => {
            let (ab1, ab2) = (a1.n * b, a2.n * b);
            let (al1, al2) = (b.dot(&ab1), b.dot(&ab2));
            let (t1, t2) = (tr(a1), tr(a2));
            let cross = ab1.dot(&(wn * ab2));
            let tr12 = (a1.n * wn * a2.n * wn).trace()
                + (a1.t[0] * ct0 * a2.t[0] * ct0).trace()
                + (a1.t[1] * ct1 * a2.t[1] * ct1).trace()
                + (a1.s * cs * a2.s * cs).trace();
            m4 * al1 * al2 + m2 * (al1 * t2 + al2 * t1 + 4.0 * cross) + m0 * (t1 * t2 + 2.0 * tr12)
        }
        _ => unreachable!("at most two quadratic forms (eq. 3.8)"),
    };
    Some(pre * val)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// eq. 3.6-3.8 against a plain Monte Carlo average (4 10^6 samples; the tolerance is 5
    /// standard errors of the sample mean, measured alongside).
    #[test]
    fn closed_form_matches_monte_carlo() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut var = V12::zeros();
        for (i, v) in var.iter_mut().enumerate() {
            *v = 0.5 + 0.1 * i as f64;
        }
        let mut q = M12::zeros();
        let mut a1 = M12::zeros();
        let mut a2 = M12::zeros();
        for r in 0..12 {
            for c in 0..12 {
                let x = ((r * 7 + c * 3) % 5) as f64 * 0.02;
                q[(r, c)] += x;
                q[(c, r)] += x;
                a1[(r, c)] += ((r + c) % 3) as f64 * 0.05;
                a1[(c, r)] += ((r + c) % 3) as f64 * 0.05;
                a2[(r, c)] += ((r * c) % 4) as f64 * 0.03;
                a2[(c, r)] += ((r * c) % 4) as f64 * 0.03;
            }
            q[(r, r)] += 0.3;
        }
        let e = normal_functional();
        let n = 4_000_000;
        let mut acc = [[0.0f64; 2]; 3];
        for _ in 0..n {
            let z = V12::from_fn(|i, _| {
                let g: f64 = StandardNormal.sample(&mut rng);
                g * var[i].sqrt()
            });
            let u = e.dot(&z);
            if u <= 0.0 {
                continue;
            }
            let g = u * (-0.5 * z.dot(&(q * z))).exp();
            let (f1, f2) = (z.dot(&(a1 * z)), z.dot(&(a2 * z)));
            for (k, v) in [g, g * f1, g * f1 * f2].iter().enumerate() {
                acc[k][0] += v;
                acc[k][1] += v * v;
            }
        }
        let exact = [
            moment(&var, &q, &[], &e).unwrap(),
            moment(&var, &q, &[&a1], &e).unwrap(),
            moment(&var, &q, &[&a1, &a2], &e).unwrap(),
        ];
        for k in 0..3 {
            let mean = acc[k][0] / n as f64;
            let se = ((acc[k][1] / n as f64 - mean * mean) / n as f64).sqrt();
            assert!(
                (mean - exact[k]).abs() < 5.0 * se,
                "{k}: mc {mean} +- {se}, exact {}",
                exact[k]
            );
            // a 2 % error is many standard errors away
            assert!(0.02 * exact[k].abs() > 5.0 * se, "{k}: {se} {}", exact[k]);
        }
    }

    /// The block form (eq. 3.9) equals the full one for the rule's transformed test forms.
    #[test]
    fn blocks_equal_the_full_form() {
        let s = crate::model::Species {
            mass: 2.1,
            sigma: 1.3,
            kappa: 0.4,
        };
        let h = crate::model::Species {
            mass: 1.0,
            sigma: 1.0,
            kappa: 0.3,
        };
        let pair = crate::model::PairCoefficients {
            alpha: 0.7,
            beta: 0.2,
        };
        let l = collision_map(&PairRule::new(&s, &h, &pair));
        let mut q = M12::zeros();
        let mut ax = M12::zeros();
        let mut ay = M12::zeros();
        for a in 0..3 {
            q[(a, a)] = 0.7;
            q[(3 + a, 3 + a)] = 0.4;
            ax[(a, a)] = 1.05;
            ay[(3 + a, 3 + a)] = 0.2;
        }
        let t = |m: &M12| l.transpose() * m * l;
        let (q, ax, ay) = (t(&q), t(&ax), t(&ay));
        let var = V12::from_fn(|i, _| 0.3 + 0.2 * (i / 3) as f64);
        let e = normal_functional();
        let (bq, bx, by) = (
            Blocks::of(&q).unwrap(),
            Blocks::of(&ax).unwrap(),
            Blocks::of(&ay).unwrap(),
        );
        for (full, blk) in [
            (moment(&var, &q, &[], &e), moment_blocks(&var, &bq, &[])),
            (
                moment(&var, &q, &[&ax], &e),
                moment_blocks(&var, &bq, &[&bx]),
            ),
            (
                moment(&var, &q, &[&ax, &ay], &e),
                moment_blocks(&var, &bq, &[&bx, &by]),
            ),
        ] {
            let (f, b) = (full.unwrap(), blk.unwrap());
            assert!((f - b).abs() < 1e-12 * f.abs(), "{f} {b}");
        }
        // a form outside the blocks is refused
        let mut bad = M12::zeros();
        bad[(0, 1)] = 1.0;
        assert!(Blocks::of(&bad).is_none());
    }

    /// The map conserves momentum (rows of v_i + v_j) and is the identity on omega_z.
    #[test]
    fn collision_map_conserves_momentum() {
        let s = crate::model::Species {
            mass: 1.3,
            sigma: 1.1,
            kappa: 0.4,
        };
        let h = crate::model::Species {
            mass: 1.0,
            sigma: 1.0,
            kappa: 0.4,
        };
        let pair = crate::model::PairCoefficients {
            alpha: 0.8,
            beta: -0.3,
        };
        let rule = PairRule::new(&s, &h, &pair);
        let l = collision_map(&rule);
        for c in 0..12 {
            for a in 0..3 {
                let p = 1.3 * l[(a, c)] + l[(6 + a, c)];
                let p0 = if c == a {
                    1.3
                } else if c == 6 + a {
                    1.0
                } else {
                    0.0
                };
                assert!((p - p0).abs() < 1e-14);
            }
            let id = |r: usize| if r == c { 1.0 } else { 0.0 };
            assert!((l[(5, c)] - id(5)).abs() < 1e-15);
            assert!((l[(11, c)] - id(11)).abs() < 1e-15);
        }
    }
}
