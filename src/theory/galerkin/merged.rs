//! The closed form of eqs. 3.6-3.8 in the two blocks that survive a v-omega cross-covariance
//! (derivations/galerkin.md eq. 8.7): at `sigma_hat = z` the map L, the correlated trial
//! covariances (`v_a` with `omega_a`) and the form chi (`v_a omega_a`) all keep
//! `(v_i,z, omega_i,z, v_j,z, omega_j,z)` and the eight tangential components apart, so the
//! 12 x 12 algebra splits into 4 x 4 and 8 x 8 (the four blocks of eq. 3.9 merged in pairs).

use super::gauss::{two_forms, INV_SQRT_2PI, M12};
use super::orientation::tilted_covariance;
use nalgebra::{SMatrix, Vector4};

/// The normal block (the normal relative velocity u lives here) and the tangential one.
const NORMAL: [usize; 4] = [2, 5, 8, 11];
const TANGENTIAL: [usize; 8] = [0, 1, 3, 4, 6, 7, 9, 10];

/// A 12 x 12 matrix block diagonal in the two groups of eq. 8.7.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Merged {
    n: SMatrix<f64, 4, 4>,
    t: SMatrix<f64, 8, 8>,
}

impl Merged {
    /// The blocks of `m`; `None` if `m` has an entry outside them.
    pub fn of(m: &M12) -> Option<Self> {
        let normal = |i: usize| NORMAL.contains(&i);
        for r in 0..12 {
            for c in 0..12 {
                if normal(r) != normal(c) && m[(r, c)] != 0.0 {
                    return None;
                }
            }
        }
        Some(Merged {
            n: SMatrix::from_fn(|r, c| m[(NORMAL[r], NORMAL[c])]),
            t: SMatrix::from_fn(|r, c| m[(TANGENTIAL[r], TANGENTIAL[c])]),
        })
    }
}

/// `E_{F F^T}[u_+ q_1 q_2 exp(-z.Q z/2)]` in the merged blocks (eqs. 3.6-3.8, 8.7); `f` a
/// factor of the covariance, `u = v_i,z - v_j,z`. Equal to [`super::gauss::moment_factor`]
/// to rounding (tested).
pub fn moment_merged(f: &Merged, q: &Merged, forms: &[&Merged]) -> Option<f64> {
    let (cn, dn) = tilted_covariance(&f.n, &q.n)?;
    let (ct, dt) = tilted_covariance(&f.t, &q.t)?;
    let e = Vector4::new(1.0, 0.0, -1.0, 0.0);
    let ce = cn * e;
    let s2 = e.dot(&ce);
    let sd = s2.sqrt();
    let b = ce / s2;
    let wn = cn - ce * ce.transpose() / s2;
    let k = INV_SQRT_2PI;
    let m = [k * sd, 2.0 * k * sd * s2, 8.0 * k * sd * s2 * s2];
    let tr = |a: &Merged| (a.n * wn).trace() + (a.t * ct).trace();
    let val = match forms {
        [] => m[0],
        [a] => m[1] * b.dot(&(a.n * b)) + m[0] * tr(a),
        [a1, a2] => {
            let (ab1, ab2) = (a1.n * b, a2.n * b);
            let al = [b.dot(&ab1), b.dot(&ab2)];
            let cross = ab1.dot(&(wn * ab2));
            let tr12 = (a1.n * wn * a2.n * wn).trace() + (a1.t * ct * a2.t * ct).trace();
            two_forms(m, al, [tr(a1), tr(a2)], cross, tr12)
        }
        _ => unreachable!("at most two quadratic forms (eq. 3.8)"),
    };
    Some(val / (dn * dt))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::PairRule;
    use crate::theory::galerkin::gauss::{collision_map, moment_factor, normal_functional};
    use crate::theory::galerkin::orientation::{chi_form, energy_form, species_factor};

    /// The merged form equals the full 12 x 12 one for correlated trials and the rule's
    /// transformed chi^2 and energy forms (a 2 % error would be 10^10 tolerances).
    #[test]
    fn merged_blocks_equal_the_full_form() {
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
        let (mi, ii) = (s.mass, s.kappa * s.mass * s.sigma * s.sigma / 4.0);
        let embed = |a: nalgebra::SMatrix<f64, 6, 6>| {
            let mut m = M12::zeros();
            m.fixed_view_mut::<6, 6>(0, 0).copy_from(&a);
            m
        };
        let mut f = M12::zeros();
        f.fixed_view_mut::<6, 6>(0, 0)
            .copy_from(&species_factor(0.7, 1.9, 0.5));
        f.fixed_view_mut::<6, 6>(6, 6)
            .copy_from(&species_factor(1.1, 0.4, -0.25));
        let t = |m: &M12| l.transpose() * m * l;
        let q = t(&embed(energy_form(0, 0.8 * mi) + energy_form(3, 0.3 * ii)));
        let chi = t(&embed(chi_form(mi, ii)));
        let y = t(&embed(energy_form(3, ii)));
        let e = normal_functional();
        let mg = |m: &M12| Merged::of(m).unwrap();
        let (fm, qm, cm, ym) = (mg(&f), mg(&q), mg(&chi), mg(&y));
        for (full, merged) in [
            (moment_factor(&f, &q, &[], &e), moment_merged(&fm, &qm, &[])),
            (
                moment_factor(&f, &q, &[&y], &e),
                moment_merged(&fm, &qm, &[&ym]),
            ),
            (
                moment_factor(&f, &q, &[&chi, &chi], &e),
                moment_merged(&fm, &qm, &[&cm, &cm]),
            ),
        ] {
            let (a, b) = (full.unwrap(), merged.unwrap());
            assert!((a - b).abs() < 1e-12 * a.abs(), "{a} {b}");
        }
        let mut bad = M12::zeros();
        bad[(0, 2)] = 1.0;
        assert!(Merged::of(&bad).is_none());
    }
}
