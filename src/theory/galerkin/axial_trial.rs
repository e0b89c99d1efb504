//! The axial trial Gaussians of one species (derivations/galerkin.md §20, eqs. 20.1, 20.2,
//! 20.8): a member at an axis n, uniaxial (`Var v_n = (1 - 2 eta) T/m`, `Var v_perp = (1 +
//! eta) T/m`, `Var omega_n = (1 + 4 eta) R/I`, `Var omega_perp = (1 - 2 eta) R/I`: v prefers
//! the plane perpendicular to the axis along which omega points, `b = -(12/5) eta^2`) or chiral
//! (isotropic marginals, `<v_a omega_b> = c sqrt(T R/(m I)) eps_abk n_k`, i.e. `<v x omega> ||
//! n`: `b = -(2/3) c^2`, `a11 = 4 c^2/9`); its moments (the same at every axis, taken at
//! n = z) and the Gauss-Legendre rule of the axis average (eq. 20.4). The elements are in
//! [`super::axial`].

use super::orientation::{quadratic_moment, tilted_covariance, M6};

/// The anisotropy eta of the uniaxial level (eq. 20.1), fixed a priori: its member's
/// orientation cumulant `-(12/5) eta^2 = -0.486` is 81 % of the bound -3/5, so that the
/// strongly anti-aligned impurity next to its runaway (b_1 -0.57 to -0.60 at E = 1, with
/// a11 > 0 loosening the bound to `-(3/5)(1 + a11)`) is reached by weights of one sign;
/// `T_par = 0.1 T`, `R_perp = 0.1 R`. Not chosen by comparison with any simulation.
pub const ANISOTROPY: f64 = 0.45;

/// The chiral coefficient c of the chiral level (eq. 20.8), fixed a priori by the same rule as
/// [`ANISOTROPY`]: the smallest variance of the member, `1 - c` in units of the isotropic one,
/// is 10 % (eta = 0.45: `T_par = 0.1 T`). Its member has `b = -(2/3) c^2 = -0.54`, `a11 = 4 c^2/9
/// = 0.36`.
pub const CHIRALITY: f64 = 0.9;

/// The kind of the axial level (eqs. 20.1, 20.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axial {
    /// Uniaxial variances of anisotropy eta in (0, 1/2) (eq. 20.1).
    Uniaxial(f64),
    /// An antisymmetric v-omega cross-covariance `<v_a omega_b> = c sqrt(T R/(m I)) eps_abk
    /// n_k`, c in (0, 1) (eq. 20.8).
    Chiral(f64),
}

impl Axial {
    /// Whether the elements are even in `mu = n . z` (eq. 20.4): the uniaxial member depends
    /// on n only through `n n^T`; the chiral one changes sign with n (eq. 20.9).
    pub fn even(&self) -> bool {
        matches!(self, Axial::Uniaxial(_))
    }

    /// The `mu` nodes and weights (weights summing to 1): [`AXIS_NODES`] on [0, 1] if even,
    /// twice as many on [-1, 1] else (eq. 20.4).
    pub fn nodes(&self, nodes: usize) -> Vec<(f64, f64)> {
        if self.even() {
            gauss_legendre_unit(nodes)
        } else {
            gauss_legendre_unit(2 * nodes)
                .into_iter()
                .map(|(x, w)| (2.0 * x - 1.0, w))
                .collect()
        }
    }

    /// Check the range (eqs. 20.1, 20.8).
    pub fn valid(&self) -> bool {
        match *self {
            Axial::Uniaxial(e) => e > 0.0 && e < 0.5,
            Axial::Chiral(c) => c > 0.0 && c < 1.0,
        }
    }
}

/// Gauss-Legendre nodes in `mu = n . z` over [0, 1] (eq. 20.4): the elements converge
/// geometrically, 6.2e-9 of a row's largest element at 8 against 12 (tests/uniax_elements.rs).
pub const AXIS_NODES: usize = 8;

/// One axial member of variances `tv = T/m`, `rv = R/I` (eqs. 20.1, 20.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Member {
    /// T/m.
    pub tv: f64,
    /// R/I.
    pub rv: f64,
    /// The kind and its parameter (eta, or c).
    pub kind: Axial,
}

/// `a 1 + b n n^T` and its symmetric square root `sqrt(a) 1 + (sqrt(a + b) - sqrt(a)) n n^T`.
fn axial(a: f64, b: f64, n: &[f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let (sa, sb) = (a.sqrt(), (a + b).sqrt() - a.sqrt());
    let m = |d: f64, o: f64| {
        std::array::from_fn(|r| {
            std::array::from_fn(|c| d * f64::from(u8::from(r == c)) + o * n[r] * n[c])
        })
    };
    (m(a, b), m(sa, sb))
}

impl Member {
    /// The member (eqs. 20.1, 20.8).
    pub fn new(tv: f64, rv: f64, kind: Axial) -> Self {
        Member { tv, rv, kind }
    }

    /// The variances along and across the axis: `(v_n, v_perp, omega_n, omega_perp)`
    /// (eq. 20.1; isotropic for the chiral member).
    pub fn variances(&self) -> [f64; 4] {
        let e = match self.kind {
            Axial::Uniaxial(e) => e,
            Axial::Chiral(_) => 0.0,
        };
        [
            self.tv * (1.0 - 2.0 * e),
            self.tv * (1.0 + e),
            self.rv * (1.0 + 4.0 * e),
            self.rv * (1.0 - 2.0 * e),
        ]
    }

    /// The covariance of `(v, omega)` at axis `n` and a factor `F F^T` of it (eqs. 20.1,
    /// 20.8): the symmetric square root for the uniaxial member, Cholesky for the chiral one.
    pub fn covariance(&self, n: &[f64; 3]) -> (M6, M6) {
        let [vn, vp, wn, wp] = self.variances();
        let (cv, fv) = axial(vp, vn - vp, n);
        let (cw, fw) = axial(wp, wn - wp, n);
        let (mut c, mut f) = (M6::zeros(), M6::zeros());
        for r in 0..3 {
            for k in 0..3 {
                c[(r, k)] = cv[r][k];
                f[(r, k)] = fv[r][k];
                c[(3 + r, 3 + k)] = cw[r][k];
                f[(3 + r, 3 + k)] = fw[r][k];
            }
        }
        if let Axial::Chiral(cc) = self.kind {
            // <v_a omega_b> = c sqrt(tv rv) eps_abk n_k (eq. 20.8)
            let s = cc * (self.tv * self.rv).sqrt();
            for a in 0..3 {
                for b in 0..3 {
                    let k = 3 - a - b;
                    if a == b {
                        continue;
                    }
                    let eps = if (a + 1) % 3 == b { 1.0 } else { -1.0 };
                    c[(a, 3 + b)] = s * eps * n[k];
                    c[(3 + b, a)] = s * eps * n[k];
                }
            }
            f = c
                .cholesky()
                .expect("|c| < 1: positive definite (eq. 20.8)")
                .l();
        }
        (c, f)
    }

    /// `E[x^n y^m chi^nc exp(-a x - b y + l sum_a v_a omega_a)]` (eqs. 8.4, 18.3) under the
    /// member: the same at every axis (the functions are isotropic), taken at `n = z`; at
    /// most three forms.
    #[allow(clippy::too_many_arguments)]
    pub fn tilted(
        &self,
        mass: f64,
        inertia: f64,
        n: u8,
        m: u8,
        nc: usize,
        da: f64,
        db: f64,
        l: f64,
    ) -> f64 {
        let (_, f) = self.covariance(&[0.0, 0.0, 1.0]);
        let [x, y, chi] = species_forms(mass, inertia);
        let mut q = x * (2.0 * da) + y * (2.0 * db);
        for a in 0..3 {
            q[(a, 3 + a)] = -l;
            q[(3 + a, a)] = -l;
        }
        let mut forms = Vec::new();
        forms.extend(std::iter::repeat_n(&x, n as usize));
        forms.extend(std::iter::repeat_n(&y, m as usize));
        forms.extend(std::iter::repeat_n(&chi, nc));
        let (c, det_sqrt) = tilted_covariance(&f, &q).expect("the tilted member is a Gaussian");
        quadratic_moment(&c, &forms) / det_sqrt
    }
}

/// `x = m v^2/2`, `y = I omega^2/2` and `chi = sqrt(m I) v . omega/2` as forms on `(v, omega)`.
pub fn species_forms(mass: f64, inertia: f64) -> [M6; 3] {
    use super::orientation::{chi_form, energy_form};
    [
        energy_form(0, mass),
        energy_form(3, inertia),
        chi_form(mass, inertia),
    ]
}

/// Gauss-Legendre nodes and weights on [0, 1], weights summing to 1 (Newton on the Legendre
/// polynomial from the Chebyshev guesses; exact for polynomials of degree `2 n - 1`).
pub fn gauss_legendre_unit(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let pn = if n == 0 { 1.0 } else { p1 };
                dp = n as f64 * (x * pn - p0) / (x * x - 1.0);
                let dx = pn / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (1.0 + x), 0.5 * w)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss-Legendre on [0, 1] integrates mu^k exactly to degree 2 n - 1 (a 2 % error in a
    /// weight is 10^12 tolerances).
    #[test]
    fn gauss_legendre_is_exact_for_polynomials() {
        for n in [1, 2, 4, 6, 9] {
            let nodes = gauss_legendre_unit(n);
            for k in 0..2 * n {
                let s: f64 = nodes.iter().map(|(x, w)| w * x.powi(k as i32)).sum();
                assert!((s - 1.0 / (k + 1) as f64).abs() < 1e-14, "{n} {k}: {s}");
            }
        }
    }

    /// A member's moments the tests read (mass 1.7, inertia 0.3, T 1.2, R 4.0): the closure
    /// `e(n, m, nc) = E[x^n y^m chi^nc]`, then `<x>, <y>, <xy>, <chi^2>` and b of eq. 8.3,
    /// after asserting the marginal means 3T/2, 3R/2.
    fn member_moments(axial: Axial) -> (Member, impl Fn(u8, u8, usize) -> f64, [f64; 5]) {
        let (mass, inertia, t, r) = (1.7, 0.3, 1.2, 4.0);
        let mb = Member::new(t / mass, r / inertia, axial);
        let m2 = mb;
        let e = move |n, m, nc| m2.tilted(mass, inertia, n, m, nc, 0.0, 0.0, 0.0);
        let (x, y, xy, c2) = (e(1, 0, 0), e(0, 1, 0), e(1, 1, 0), e(0, 0, 2));
        assert!((x - 1.5 * t).abs() < 1e-12 && (y - 1.5 * r).abs() < 1e-12);
        let b = 1.8 * (c2 - xy / 3.0) / (x * y);
        (mb, e, [x, y, xy, c2, b])
    }

    /// One member: `<chi^2> = (3/4) T R (1 - 4 eta^2)`, `<x y> = <x><y>`, so `b = -(12/5)
    /// eta^2` (eq. 20.2), `a20 = (4/5) eta^2`, `a02 = (16/5) eta^2` (eq. 20.2), at any axis
    /// (a 2 % error in any is > 10^9 tolerances).
    #[test]
    fn member_moments_are_the_closed_forms() {
        let (t, r, eta) = (1.2, 4.0, 0.45);
        let (mb, e, [x, y, xy, _, b]) = member_moments(Axial::Uniaxial(eta));
        assert!((xy - x * y).abs() < 1e-12 * xy);
        assert!((b + 2.4 * eta * eta).abs() < 1e-12, "{b}");
        let a20 = 4.0 / 15.0 * e(2, 0, 0) / (t * t) - 1.0;
        let a02 = 4.0 / 15.0 * e(0, 2, 0) / (r * r) - 1.0;
        assert!((a20 - 0.8 * eta * eta).abs() < 1e-12, "{a20}");
        assert!((a02 - 3.2 * eta * eta).abs() < 1e-12, "{a02}");
        // the covariance at another axis is a rotation of the one at z: same traces
        let n = [0.6, 0.0, 0.8];
        let (c, f) = mb.covariance(&n);
        assert!((f * f.transpose() - c).norm() < 1e-12 * c.norm());
        let (cz, _) = mb.covariance(&[0.0, 0.0, 1.0]);
        assert!((c.trace() - cz.trace()).abs() < 1e-12 * c.trace());
    }

    /// The chiral member (eq. 20.8): `<chi^2> = (T R/4)(3 - 2 c^2)`, `<x y> = (T R/4)(9 +
    /// 4 c^2)`, so `b = -(2/3) c^2`, `a11 = 4 c^2/9`, marginals Gamma(3/2) (a20 = a02 = 0);
    /// the factor reproduces the covariance at a tilted axis (a 2 % error is > 10^9
    /// tolerances).
    #[test]
    fn chiral_member_moments_are_the_closed_forms() {
        let (t, r, cc) = (1.2, 4.0, 0.9);
        let (mb, e, [x, y, xy, c2, b]) = member_moments(Axial::Chiral(cc));
        assert!((c2 - 0.25 * t * r * (3.0 - 2.0 * cc * cc)).abs() < 1e-12 * c2);
        assert!((xy - 0.25 * t * r * (9.0 + 4.0 * cc * cc)).abs() < 1e-12 * xy);
        assert!((b + 2.0 / 3.0 * cc * cc).abs() < 1e-12, "{b}");
        assert!((xy / (x * y) - 1.0 - 4.0 * cc * cc / 9.0).abs() < 1e-12);
        let a20 = 4.0 / 15.0 * e(2, 0, 0) / (t * t) - 1.0;
        let a02 = 4.0 / 15.0 * e(0, 2, 0) / (r * r) - 1.0;
        assert!(a20.abs() < 1e-12 && a02.abs() < 1e-12, "{a20} {a02}");
        let (c, f) = mb.covariance(&[0.6, 0.0, 0.8]);
        assert!((f * f.transpose() - c).norm() < 1e-12 * c.norm());
        // <v x omega> = c sqrt(tv rv) (eps_abk eps_abl n_l) = 2 c sqrt(tv rv) n
        let s = cc * (mb.tv * mb.rv).sqrt();
        let cross_z = c[(0, 4)] - c[(1, 3)];
        assert!((cross_z - 2.0 * s * 0.8).abs() < 1e-12, "{cross_z}");
    }
}
