//! Trial Gaussians with an isotropic v-omega cross-covariance and the orientation test
//! functions (derivations/galerkin.md §8, eqs. 8.1-8.6).
//!
//! A trial function of orientation level `e >= 1` is the parity-even pair
//! `(phi(+rho_e) + phi(-rho_e))/2` of Gaussians with `<v_a omega_b> = +-rho_e sqrt(T R/(m I))
//! delta_ab` (eq. 8.1): a function of `(v . omega)^2`. Its moments are no longer products
//! of the two marginals, so they come from the general Gaussian expectation of products of
//! quadratic forms (Isserlis, eq. 8.4), here in the 6 coordinates `(v, omega)` of one species.

use nalgebra::SMatrix;

/// 6 x 6 matrix of one species' `(v, omega)`.
pub type M6 = SMatrix<f64, 6, 6>;

/// Correlation coefficient of orientation level `e` of `levels` (eq. 8.1): `rho_e = e/(E+1)`,
/// evenly inside (0, 1); level 0 is the uncorrelated Gaussian of §2.
pub fn level_correlation(e: usize, levels: usize) -> f64 {
    e as f64 / (levels + 1) as f64
}

/// A factor `F` (`Sigma = F F^T`) of one species' Gaussian with `Var v_a = tv`,
/// `Var omega_a = rv` and correlation `rho` between `v_a` and `omega_a` (eq. 8.1):
/// `v_a = sqrt(tv) g_a`, `omega_a = sqrt(rv) (rho g_a + sqrt(1 - rho^2) h_a)`.
pub fn species_factor(tv: f64, rv: f64, rho: f64) -> M6 {
    let mut f = M6::zeros();
    let (sv, sr) = (tv.sqrt(), rv.sqrt());
    for a in 0..3 {
        f[(a, a)] = sv;
        f[(3 + a, a)] = sr * rho;
        f[(3 + a, 3 + a)] = sr * (1.0 - rho * rho).sqrt();
    }
    f
}

/// The form of `chi = sqrt(m I)/2 v . omega` (eq. 8.2): `chi = z . A z` on `(v, omega)`.
/// `chi^2 <= x y`, and `(9/5)(<chi^2> - <x y>/3)/(<x><y>)` is the orientation cumulant b
/// (observables.md eq. 1.6).
pub fn chi_form(mass: f64, inertia: f64) -> M6 {
    let mut a = M6::zeros();
    let h = 0.25 * (mass * inertia).sqrt();
    for i in 0..3 {
        a[(i, 3 + i)] = h;
        a[(3 + i, i)] = h;
    }
    a
}

/// `x = m v^2/2` (`first = 0`) or `y = I omega^2/2` (`first = 3`) as a form, `scale` = m or I.
pub fn energy_form(first: usize, scale: f64) -> M6 {
    let mut a = M6::zeros();
    for i in first..first + 3 {
        a[(i, i)] = 0.5 * scale;
    }
    a
}

/// `E[q_1 ... q_n]` for a centred Gaussian of covariance `c`, `q_k = z . A_k z`, n <= 3
/// (Isserlis / the cumulants of quadratic forms, eq. 8.4): `tr(A C)`;
/// `t1 t2 + 2 tr(A1 C A2 C)`; `t1 t2 t3 + 2 (t1 tr(A2 C A3 C) + t2 tr(A1 C A3 C)
/// + t3 tr(A1 C A2 C)) + 8 tr(A1 C A2 C A3 C)`.
pub fn quadratic_moment<const N: usize>(
    c: &SMatrix<f64, N, N>,
    forms: &[&SMatrix<f64, N, N>],
) -> f64 {
    let ac: Vec<SMatrix<f64, N, N>> = forms.iter().map(|a| *a * c).collect();
    let t: Vec<f64> = ac.iter().map(|m| m.trace()).collect();
    let tr2 = |i: usize, j: usize| (ac[i] * ac[j]).trace();
    match forms.len() {
        0 => 1.0,
        1 => t[0],
        2 => t[0] * t[1] + 2.0 * tr2(0, 1),
        3 => {
            t[0] * t[1] * t[2]
                + 2.0 * (t[0] * tr2(1, 2) + t[1] * tr2(0, 2) + t[2] * tr2(0, 1))
                + 8.0 * (ac[0] * ac[1] * ac[2]).trace()
        }
        _ => unreachable!("at most three quadratic forms (eq. 8.4)"),
    }
}

/// `C = F (1 + F^T Q F)^{-1} F^T` and `det(1 + F^T Q F)^{1/2}` (eq. 3.6 for a full
/// covariance `F F^T`); `None` if `1 + F^T Q F` is not positive definite.
pub fn tilted_covariance<const N: usize>(
    f: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
) -> Option<(SMatrix<f64, N, N>, f64)> {
    let s = SMatrix::<f64, N, N>::identity() + f.transpose() * q * f;
    let ch = s.cholesky()?;
    let det_sqrt: f64 = ch.l_dirty().diagonal().iter().product();
    Some((f * ch.inverse() * f.transpose(), det_sqrt))
}

/// 2 x 2 matrix of one axis `(v_a, omega_a)`.
pub type M2 = SMatrix<f64, 2, 2>;

/// [`species_expectation`] for the trial of eq. 8.1 and a tilt and forms that act alike on the
/// three axes (x, y, chi and `exp(-a x - b y)`), axis by axis (eq. 12.8): each axis
/// `(v_a, omega_a)` is an independent 2 x 2 Gaussian of covariance `[[tv, c], [c, rv]]`; tilted
/// by `exp(-(qa v_a^2 + qb omega_a^2)/2)` it has `det = 1 + tv qa + rv qb + qa qb Delta`,
/// `Delta = tv rv - c^2`, covariance `[[tv + qb Delta, c], [c, rv + qa Delta]]/det`, and every
/// trace of eq. 8.4 is three times the axis's. `forms` are the per-axis 2 x 2 blocks.
/// With the quartic test's chi tilt `exp(l v_a omega_a)` (`l != 0`, an indefinite form,
/// eq. 18.3) `det = 1 + tv qa + rv qb + (qa qb - l^2) Delta - 2 l c` and the covariance's
/// off-diagonal is `(c + l Delta)/det`; `l = 0` is the expression above bit for bit.
#[allow(clippy::too_many_arguments)]
pub fn axis_expectation(tv: f64, rv: f64, c: f64, qa: f64, qb: f64, l: f64, forms: &[&M2]) -> f64 {
    let delta = tv * rv - c * c;
    let det = 1.0 + tv * qa + rv * qb + qa * qb * delta - l * (2.0 * c + l * delta);
    assert!(det > 0.0, "the tilted trial is a Gaussian (eq. 18.3)");
    let off = c + l * delta;
    let cov = M2::new(tv + qb * delta, off, off, rv + qa * delta) / det;
    // at most three forms: fixed arrays, no allocation (this runs N^2 times a drift matrix)
    let mut ac = [M2::zeros(); 3];
    let mut t = [0.0; 3];
    for (k, a) in forms.iter().enumerate().take(3) {
        ac[k] = *a * cov;
        t[k] = 3.0 * ac[k].trace();
    }
    let tr2 = |i: usize, j: usize| 3.0 * (ac[i] * ac[j]).trace();
    let m = match forms.len() {
        0 => 1.0,
        1 => t[0],
        2 => t[0] * t[1] + 2.0 * tr2(0, 1),
        3 => {
            t[0] * t[1] * t[2]
                + 2.0 * (t[0] * tr2(1, 2) + t[1] * tr2(0, 2) + t[2] * tr2(0, 1))
                + 8.0 * 3.0 * (ac[0] * ac[1] * ac[2]).trace()
        }
        _ => unreachable!("at most three quadratic forms (eq. 8.4)"),
    };
    m / (det * det.sqrt())
}

/// `E_{F F^T}[q_1 ... q_n exp(-z . Q z/2)]` over one species' Gaussian (eqs. 3.6, 8.4).
pub fn species_expectation(f: &M6, q: &M6, forms: &[&M6]) -> f64 {
    let (c, det_sqrt) = tilted_covariance(f, q).expect("Q >= 0 (eq. 3.6)");
    quadratic_moment(&c, forms) / det_sqrt
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::galerkin::basis::gamma_moment;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// Uncorrelated: the expectation factorises into the Gamma(3/2) moments of eq. 2.5.
    #[test]
    fn uncorrelated_expectation_is_the_product_of_gamma_moments() {
        let (m, i, t, r) = (1.7, 0.3, 1.2, 0.4);
        let f = species_factor(t / m, r / i, 0.0);
        let (a, b) = (0.6, 1.9);
        let q = energy_form(0, 2.0 * a * m) + energy_form(3, 2.0 * b * i);
        let (x, y) = (energy_form(0, m), energy_form(3, i));
        for (n, k, forms) in [
            (0, 0, vec![]),
            (1, 0, vec![&x]),
            (0, 1, vec![&y]),
            (1, 1, vec![&x, &y]),
            (2, 0, vec![&x, &x]),
            (2, 1, vec![&x, &x, &y]),
        ] {
            let exact = gamma_moment(n, a, t) * gamma_moment(k, b, r);
            let e = species_expectation(&f, &q, &forms);
            assert!((e - exact).abs() < 1e-13 * exact, "{n} {k}: {e} {exact}");
        }
    }

    /// The axis-by-axis form (eq. 12.8) equals the 6 x 6 one for every product of up to three
    /// of x, y, chi under a tilt (a 2 % error would be 10^11 tolerances).
    #[test]
    fn axis_expectation_equals_the_full_form() {
        let (m, i, t, r, rho) = (1.3, 0.45, 0.8, 2.5, 0.6);
        let (tv, rv) = (t / m, r / i);
        let f = species_factor(tv, rv, rho);
        let (a, b) = (0.5, 0.3);
        let q = energy_form(0, 2.0 * a * m) + energy_form(3, 2.0 * b * i);
        let (x, y, chi) = (energy_form(0, m), energy_form(3, i), chi_form(m, i));
        let h = 0.25 * (m * i).sqrt();
        let (x2, y2, c2) = (
            M2::new(0.5 * m, 0.0, 0.0, 0.0),
            M2::new(0.0, 0.0, 0.0, 0.5 * i),
            M2::new(0.0, h, h, 0.0),
        );
        let c = rho * (tv * rv).sqrt();
        for (full, axis) in [
            (vec![], vec![]),
            (vec![&x], vec![&x2]),
            (vec![&x, &y], vec![&x2, &y2]),
            (vec![&chi, &chi], vec![&c2, &c2]),
            (vec![&chi, &chi, &x], vec![&c2, &c2, &x2]),
            (vec![&x, &y, &y], vec![&x2, &y2, &y2]),
        ] {
            let e = species_expectation(&f, &q, &full);
            let g = axis_expectation(tv, rv, c, a * m, b * i, 0.0, &axis);
            assert!((e - g).abs() < 1e-12 * e.abs(), "{e} {g}");
        }
    }

    /// Correlated: <x y> = (9/4) T R (1 + 2 rho^2/3), <chi^2> = (3/4) T R (1 + 4 rho^2)
    /// (eq. 8.3), so b = 2 rho^2; and a Monte Carlo of a tilted three-form expectation
    /// (10^6 samples, within 5 standard errors, each below 2 % of the value).
    #[test]
    fn correlated_expectations_match_closed_forms_and_monte_carlo() {
        let (m, i, t, r, rho) = (1.3, 0.45, 0.8, 2.5, 0.6);
        let f = species_factor(t / m, r / i, rho);
        let zero = M6::zeros();
        let (x, y, chi) = (energy_form(0, m), energy_form(3, i), chi_form(m, i));
        let xy = species_expectation(&f, &zero, &[&x, &y]);
        let c2 = species_expectation(&f, &zero, &[&chi, &chi]);
        assert!((xy - 2.25 * t * r * (1.0 + 2.0 * rho * rho / 3.0)).abs() < 1e-12);
        assert!((c2 - 0.75 * t * r * (1.0 + 4.0 * rho * rho)).abs() < 1e-12);
        let b = 1.8 * (c2 - xy / 3.0) / (2.25 * t * r);
        assert!((b - 2.0 * rho * rho).abs() < 1e-12);
        let (a, bb) = (0.5, 0.3);
        let q = energy_form(0, 2.0 * a * m) + energy_form(3, 2.0 * bb * i);
        let exact = species_expectation(&f, &q, &[&chi, &chi, &x]);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let n = 1_000_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let g = nalgebra::SVector::<f64, 6>::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let z = f * g;
            let (xx, yy, cc) = (z.dot(&(x * z)), z.dot(&(y * z)), z.dot(&(chi * z)));
            let v = cc * cc * xx * (-a * xx - bb * yy).exp();
            s1 += v;
            s2 += v * v;
        }
        let mean = s1 / n as f64;
        let se = ((s2 / n as f64 - mean * mean) / n as f64).sqrt();
        assert!((mean - exact).abs() < 5.0 * se, "{mean} +- {se}, {exact}");
        assert!(5.0 * se < 0.02 * exact, "{se} {exact}");
    }
}
