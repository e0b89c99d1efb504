//! The normal block's closed form (eq. 12.5) as a function of its `(u, u)` entry alone
//! (derivations/galerkin.md §19, eqs. 19.1-19.3): on the loss side the partner enters the
//! tilted normal block only through `C_uu = C0_uu + T_j/m_j` (eq. 13.5 with `n = e_u`,
//! `kappa = 0`), and the six block values of eq. 12.5 are then combinations of the three
//! powers `s, 1/s, 1/s^3` of `s = sqrt(C_uu)` with coefficients that depend only on the rest
//! of the block. So the sum over the partner's translational temperatures needs three power
//! sums instead of one closed form per temperature (eq. 19.3).

use super::Block;
use crate::theory::galerkin::gauss::INV_SQRT_2PI;

/// The coefficients of eq. 19.2: block value `k` of eq. 12.5 (before the determinant factor)
/// is `c[k][0] s + c[k][1] / s + c[k][2] / s^3` for every `C_uu = s^2`, the other entries
/// `c = [_, uv, uw, vv, vw, ww]` of the tilted block held fixed.
pub(super) fn normal_powers(c: &[f64; 6], mass: f64, inertia: f64) -> [[f64; 3]; 6] {
    let [_, av, aw, cvv, cvw, cww] = *c;
    let k = INV_SQRT_2PI;
    let (hx, hy, ha) = (0.5 * mass, 0.5 * inertia, 0.5 * (mass * inertia).sqrt());
    let h = 0.5 * ha;
    // eq. 19.1: A_i/C_uu^2 = b.A_i b, B_i - A_i/C_uu = tr(A_i W)
    let a = [hx * av * av, hy * aw * aw, ha * av * aw];
    let b = [hx * cvv, hy * cww, ha * cvw];
    let p = av * aw;
    let e = aw * aw * cvv + 2.0 * p * cvw + av * av * cww;
    let f = cvw * cvw + cvv * cww;
    let one = |i: usize| [k * b[i], k * a[i], 0.0];
    [
        [k, 0.0, 0.0],
        one(0),
        one(1),
        [
            k * (b[0] * b[1] + 2.0 * hx * hy * cvw * cvw),
            k * (a[0] * b[1] + a[1] * b[0] + 4.0 * hx * hy * p * cvw),
            -k * a[0] * a[1],
        ],
        one(2),
        [
            k * (b[2] * b[2] + 4.0 * h * h * f),
            k * (2.0 * a[2] * b[2] + 4.0 * h * h * e),
            -k * a[2] * a[2],
        ],
    ]
}

/// The power sums of eq. 19.3 at one `C_uu = cuu0 + g`, weight `w`: `[w s, w/s, w/s^3]`
/// added into `m`.
#[inline(always)]
pub(super) fn add_powers(m: &mut [f64; 3], cuu: f64, w: f64) {
    let s = cuu.sqrt();
    let inv = w / s;
    m[0] += w * s;
    m[1] += inv;
    m[2] += inv / cuu;
}

/// The block of eq. 12.5 from the coefficients of eq. 19.2 and the power sums of eq. 19.3,
/// each value times `pre` (the determinant factor).
pub(super) fn from_powers(c: &[[f64; 3]; 6], m: &[f64; 3], pre: f64) -> Block {
    c.map(|ck| pre * (ck[0] * m[0] + ck[1] * m[1] + ck[2] * m[2]))
}

#[cfg(test)]
mod tests {
    use super::super::normal_moments;
    use super::*;

    /// eqs. 19.1-19.3 against the closed form of eq. 12.5 (`normal_moments`, itself checked
    /// against the merged general form and a Monte Carlo of the collision integral) for
    /// tilted normal blocks with and without cross-covariances, correlations of either sign,
    /// `C_uu` from nearly the residual floor to 10^3 times it, and a weighted sum of several
    /// `C_uu` (the loss summed over partner temperatures). The tolerance 1e-13 of the largest
    /// block value is rounding in ~30 operations (the terms are not cancelling more than
    /// ~10x here); a 2 % error in any coefficient moves a value by >= 1e-3 of it.
    #[test]
    fn powers_equal_the_normal_closed_form() {
        let blocks = [
            [0.0, 0.7, 0.0, 1.3, 0.0, 0.4],
            [0.0, 0.7, -0.2, 1.3, 0.3, 0.4],
            [0.0, -1.1, 0.5, 2.0, -0.6, 0.9],
            [0.0, 0.05, 0.01, 0.08, 0.002, 3.0],
        ];
        for c in blocks {
            // the smallest C_uu keeping the block positive definite
            let [_, av, aw, cvv, cvw, cww] = c;
            let det_vw = cvv * cww - cvw * cvw;
            let floor = (av * av * cww - 2.0 * av * aw * cvw + aw * aw * cvv) / det_vw;
            for (mass, inertia) in [(2.1, 0.35), (1.0, 0.1), (15.6, 9.7)] {
                let coef = normal_powers(&c, mass, inertia);
                let cuus: Vec<f64> = [1.01, 1.5, 4.0, 30.0, 1000.0]
                    .iter()
                    .map(|x| (x * floor).max(1e-3 * x))
                    .collect();
                let mut sum_direct = [0.0; 6];
                let mut m = [0.0; 3];
                for (q, &cuu) in cuus.iter().enumerate() {
                    let w = 0.3 + 0.2 * q as f64 * if q % 2 == 1 { -1.0 } else { 1.0 };
                    let mut cq = c;
                    cq[0] = cuu;
                    let direct = normal_moments(&cq, 0.7, mass, inertia);
                    let mut one = [0.0; 3];
                    add_powers(&mut one, cuu, 1.0);
                    let fast = from_powers(&coef, &one, 0.7);
                    let scale = direct.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    for (k, (x, y)) in fast.iter().zip(&direct).enumerate() {
                        assert!(
                            (x - y).abs() <= 1e-13 * scale,
                            "{c:?} C_uu {cuu}, value {k}: {x} {y}"
                        );
                    }
                    sum_direct
                        .iter_mut()
                        .zip(direct)
                        .for_each(|(s, v)| *s += w * v);
                    add_powers(&mut m, cuu, w);
                }
                let fast = from_powers(&coef, &m, 0.7);
                let scale = sum_direct.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for (x, y) in fast.iter().zip(&sum_direct) {
                    assert!((x - y).abs() <= 1e-13 * scale, "{c:?} summed: {x} {y}");
                }
            }
        }
    }
}
