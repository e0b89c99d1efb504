//! The trial and test functions of one species (derivations/galerkin.md §2).
//!
//! Trial functions (eq. 2.1): isotropic Gaussians `phi_kp = M(v; T_p) M(omega; R_k)` with the
//! translational temperatures `T_p` on a short geometric grid about `T_ref` and the rotational
//! ones `R_k` on a logarithmic grid about `R_ref` spanning `decades` decades: a discrete scale
//! mixture of Gaussians (algebraic spin tails, eq. 2.2) whose translational temperature
//! depends on the spin (the correlation `<c^2|w^2>`). Test functions (eq. 2.4): products
//! `tau_p(x) rho_k(y)` of `1, x, exp(-x/T_p)` and `1, y, exp(-y/R_{k-1})`, with
//! `x = m v^2/2`, `y = I omega^2/2` in host temperature units. With orientation levels
//! (§8, eqs. 8.1-8.2) each trial Gaussian also comes as a parity-even pair with a v-omega
//! cross-covariance, tested against `chi^2 exp(-a x - b y)`, `chi = sqrt(m I) v.omega/2`.

use super::axial_trial::Axial;
use super::orientation::{axis_expectation, level_correlation, species_factor, M2, M6};
use crate::error::{Error, Result};
use crate::model::Species;

/// Ratio of neighbouring translational temperatures of the trial grid (eq. 2.1).
pub const TRANSLATION_RATIO: f64 = 1.5;
/// Decades of the rotational grid below `R_ref` at least (eq. 2.1; more by eq. 14.1).
pub const DECADES_BELOW: f64 = 1.0;

/// Decades of the rotational grid below `R_ref` (galerkin.md eq. 14.1): down to the species'
/// own translational temperature `t_ref`, `log10(r_ref/t_ref)`, but at least
/// [`DECADES_BELOW`] and at most `decades - 1`, so that a decade stays above `R_ref` for the
/// tail. A species spinning much faster than its translation (a heavy impurity at or past
/// its rotational runaway, T1rot/T1tr of 40-1000) has the structure of its spin distribution
/// (the excess of slow spins before the runaway, the hole after it; tails.svg) between the
/// two temperatures; every species with `r_ref <= 10 t_ref` keeps the grid of eq. 2.1 exactly.
pub fn decades_below(t_ref: f64, r_ref: f64, decades: f64) -> f64 {
    (r_ref / t_ref)
        .log10()
        .min(decades - 1.0)
        .max(DECADES_BELOW)
}

/// Resolution of one species' representation (eq. 2.1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Resolution {
    /// Number of rotational temperatures K (`--galerkin-spin-nodes`).
    pub spin_nodes: usize,
    /// P: P + 1 translational temperatures (`--galerkin-laguerre`).
    pub laguerre: usize,
    /// Decades spanned by the rotational grid (`--galerkin-decades`).
    pub decades: f64,
    /// E: orientation levels, trial Gaussians with a v-omega cross-covariance
    /// (`--galerkin-orientation`, §8, eq. 8.1, default 1 since §17); 0 is the isotropic
    /// representation of §2, and is then left out of the JSON (as in every earlier document).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub orientation: usize,
}

fn is_zero(e: &usize) -> bool {
    *e == 0
}

impl Resolution {
    /// Check the ranges (names are the CLI's).
    pub fn validate(&self) -> Result<()> {
        if !(2..=64).contains(&self.spin_nodes) {
            return Err(Error::invalid(
                "--galerkin-spin-nodes",
                self.spin_nodes,
                "[2, 64]",
            ));
        }
        if !(1..=6).contains(&self.laguerre) {
            return Err(Error::invalid(
                "--galerkin-laguerre",
                self.laguerre,
                "[1, 6]",
            ));
        }
        if !(self.decades.is_finite() && (1.0..=8.0).contains(&self.decades)) {
            return Err(Error::invalid("--galerkin-decades", self.decades, "[1, 8]"));
        }
        self.check_orientation(MAX_ORIENTATION)
    }

    /// [`Self::validate`] with E up to `max` (eq. 8.1).
    fn check_orientation(&self, max: usize) -> Result<()> {
        if self.orientation > max {
            return Err(Error::invalid(
                "--galerkin-orientation",
                self.orientation,
                format!("[0, {max}]"),
            ));
        }
        Ok(())
    }

    /// [`Self::validate`] but with E up to [`BUILT_ORIENTATION`] = 2: the range of a basis
    /// (the library, examples and tests), wider than the offered one (galerkin.md §18.7).
    pub fn validate_built(&self) -> Result<()> {
        let offered = Resolution {
            orientation: self.orientation.min(MAX_ORIENTATION),
            ..*self
        };
        offered.validate()?;
        self.check_orientation(BUILT_ORIENTATION)
    }
    /// Number of trial (and test) functions N = K (P + 1) (E + 1) (eqs. 2.3, 8.1).
    pub fn n(&self) -> usize {
        self.isotropic_n() * (self.orientation + 1)
    }
    /// K (P + 1): the functions of one orientation level.
    pub fn isotropic_n(&self) -> usize {
        self.spin_nodes * (self.laguerre + 1)
    }
}

/// Largest number of orientation levels E offered (`--galerkin-orientation`, the ladder,
/// eq. 8.1): 1. A second level needs tests that see the fourth power of chi (galerkin.md §9);
/// with the quartic cosh tests of eq. 18.1 it is built ([`BUILT_ORIENTATION`]) and the host
/// converges in E, but the impurity's equations at E = 2 are nearly singular (their answer
/// moves by 10x under a rescaling of the quartic rows, galerkin.md §18.7): not offered.
pub const MAX_ORIENTATION: usize = 1;

/// Largest number of orientation levels a [`Basis`] takes (eq. 18.1; galerkin.md §18): E = 2
/// for the library, examples and tests, the CLI refusing it ([`MAX_ORIENTATION`]).
pub const BUILT_ORIENTATION: usize = 2;

/// A test function `x^ex y^ey chi^(2 ec) exp(-a x - b y)` (eqs. 2.4, 8.2), or for `ec = 2`
/// the quartic orientation test `24 [cosh(lambda chi) - 1 - lambda^2 chi^2/2] exp(-a x - b y)`
/// of level 2 (eq. 18.1), `(lambda chi)^4 + O((lambda chi)^6)`: dimensionless, O(1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestFn {
    /// Power of x (0 or 1).
    pub ex: u8,
    /// Power of y (0 or 1).
    pub ey: u8,
    /// Power of chi^2 = m I (v . omega)^2/4 (0, or 1 for the orientation tests of eq. 8.2);
    /// 2 for the quartic cosh test of eq. 18.1.
    pub ec: u8,
    /// Decay rate in x.
    pub a: f64,
    /// Decay rate in y.
    pub b: f64,
    /// lambda of the quartic test (eq. 18.1: `sqrt(a b)`); 0 for every other test.
    pub lambda: f64,
}

impl TestFn {
    /// The quartic test's `lambda chi` tilt as the off-diagonal of a per-axis 2 x 2 form on
    /// `(v_a, omega_a)`: `exp(lambda chi) = exp(l v_a omega_a)` summed over the axes, `l =
    /// lambda sqrt(m I)/2` (eq. 18.3).
    pub fn chi_tilt(&self, mass: f64, inertia: f64) -> f64 {
        0.5 * self.lambda * (mass * inertia).sqrt()
    }
}

/// `E[x^n exp(-a x)]` for `x ~ Gamma(3/2, T)` (the energy of a 3D Gaussian, eq. 2.5).
pub fn gamma_moment(n: u8, a: f64, t: f64) -> f64 {
    let f = 1.0 / (1.0 + a * t);
    match n {
        0 => f.powf(1.5),
        1 => 1.5 * t * f.powf(2.5),
        2 => 3.75 * t * t * f.powf(3.5),
        _ => unreachable!("degrees 0..=2 (eq. 2.5)"),
    }
}

/// One species' basis.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    /// Resolution.
    pub res: Resolution,
    /// Translational temperatures T_p (host units).
    pub temps: Vec<f64>,
    /// Rotational temperatures R_k (host units).
    pub rots: Vec<f64>,
    /// Index of `T_ref` in `temps` and of `R_ref` in `rots` (the Maxwellian start, eq. 2.6).
    pub centre: (usize, usize),
    /// Correlation coefficients rho_e of the orientation levels, `rhos[0] = 0` (eq. 8.1).
    pub rhos: Vec<f64>,
    /// The axial trials of the last level (galerkin.md eqs. 20.1, 20.8,
    /// [`Basis::with_axial`]); `None` for every other basis.
    pub axial: Option<Axial>,
    /// Test functions, index `e K (P + 1) + k (P + 1) + p` (eqs. 2.4, 8.2).
    pub tests: Vec<TestFn>,
    /// Mass and moment of inertia.
    pub mass: f64,
    /// I = kappa m sigma^2 / 4.
    pub inertia: f64,
}

impl Basis {
    /// The grids about `t_ref`, `r_ref` (eq. 2.1, the rotational one placed by eq. 14.1) and
    /// the tests (eq. 2.4).
    pub fn new(res: Resolution, species: &Species, t_ref: f64, r_ref: f64) -> Result<Self> {
        res.validate_built()?;
        let np = res.laguerre + 1;
        let kk = res.spin_nodes;
        let p0 = res.laguerre / 2;
        let temps: Vec<f64> = (0..np)
            .map(|p| t_ref * TRANSLATION_RATIO.powi(p as i32 - p0 as i32))
            .collect();
        let step = res.decades / (kk - 1) as f64;
        let below = decades_below(t_ref, r_ref, res.decades);
        let k0 = ((below / step).round() as usize).min(kk - 1);
        let rots: Vec<f64> = (0..kk)
            .map(|k| r_ref * 10f64.powf(step * (k as f64 - k0 as f64)))
            .collect();
        let mut tests = Vec::with_capacity(res.n());
        for k in 0..kk {
            let (ey, b) = match k {
                0 => (0, 0.0),
                1 => (1, 0.0),
                _ => (0, 1.0 / rots[k - 1]),
            };
            for (p, t) in temps.iter().enumerate() {
                let (ex, a) = match p {
                    0 => (0, 0.0),
                    1 => (1, 0.0),
                    _ => (0, 1.0 / t),
                };
                tests.push(TestFn {
                    ex,
                    ey,
                    ec: 0,
                    a,
                    b,
                    lambda: 0.0,
                });
            }
        }
        // the orientation tests chi^2 exp(-a x - b y) of level 1 (eq. 8.2)
        if res.orientation >= 1 {
            for (k, r) in rots.iter().enumerate() {
                let b = if k == 0 { 0.0 } else { 1.0 / r };
                for (p, t) in temps.iter().enumerate() {
                    let a = if p == 0 { 0.0 } else { 1.0 / t };
                    tests.push(TestFn {
                        ex: 0,
                        ey: 0,
                        ec: 1,
                        a,
                        b,
                        lambda: 0.0,
                    });
                }
            }
        }
        // level 2: the quartic cosh tests at a = 1/T_p, b = 1/R_k, lambda = sqrt(a b)
        // (eq. 18.1)
        if res.orientation >= 2 {
            for r in &rots {
                for t in &temps {
                    let (a, b) = (1.0 / t, 1.0 / r);
                    tests.push(TestFn {
                        ex: 0,
                        ey: 0,
                        ec: 2,
                        a,
                        b,
                        lambda: (a * b).sqrt(),
                    });
                }
            }
        }
        let rhos = (0..=res.orientation)
            .map(|e| level_correlation(e, res.orientation))
            .collect();
        Ok(Basis {
            res,
            temps,
            rots,
            centre: (p0, k0),
            rhos,
            axial: None,
            tests,
            mass: species.mass,
            inertia: species.kappa * species.mass * species.sigma * species.sigma / 4.0,
        })
    }

    /// An impurity basis of orientation level E = 1 (`res.orientation` 1) plus a third level
    /// of axial trials `kind` (uniaxial or chiral, galerkin.md §20, eqs. 20.1, 20.8), tested
    /// against the quartic cosh tests of eq. 18.1 (eq. 20.6): levels 0 and 1 are those of
    /// E = 1 (rho_1 = 1/2), the tests those of E = 2.
    pub fn with_axial(
        res: Resolution,
        species: &Species,
        t_ref: f64,
        r_ref: f64,
        kind: Axial,
    ) -> Result<Self> {
        if res.orientation != 1 {
            return Err(Error::invalid(
                "orientation",
                res.orientation,
                "1 (eq. 20.1)",
            ));
        }
        if !kind.valid() {
            return Err(Error::invalid(
                "axial level",
                format!("{kind:?}"),
                "eta in (0, 1/2), c in (0, 1) (eqs. 20.1, 20.8)",
            ));
        }
        let mut b = Basis::new(
            Resolution {
                orientation: 2,
                ..res
            },
            species,
            t_ref,
            r_ref,
        )?;
        b.rhos = vec![0.0, level_correlation(1, 1), 0.0];
        b.axial = Some(kind);
        Ok(b)
    }

    /// Whether trial function A is an axial trial (eqs. 20.1, 20.8).
    pub fn is_axial(&self, a: usize) -> bool {
        self.axial.is_some() && a / self.res.isotropic_n() == 2
    }

    /// P + 1.
    pub fn np(&self) -> usize {
        self.temps.len()
    }
    /// N.
    pub fn n(&self) -> usize {
        self.res.n()
    }
    /// Index of trial function (k, p).
    pub fn idx(&self, k: usize, p: usize) -> usize {
        k * self.np() + p
    }
    /// (T_p, R_k) of trial function A.
    pub fn temperatures(&self, a: usize) -> (f64, f64) {
        let a = a % self.res.isotropic_n();
        (self.temps[a % self.np()], self.rots[a / self.np()])
    }
    /// The correlation coefficient rho_e of trial function A (0 for level 0, eq. 8.1).
    pub fn correlation(&self, a: usize) -> f64 {
        self.rhos[a / self.res.isotropic_n()]
    }
    /// A factor of the covariance of trial function A's `+rho` member (eq. 8.1).
    pub fn factor(&self, a: usize, sign: f64) -> M6 {
        assert!(
            !self.is_axial(a),
            "an axial trial has no isotropic factor (eq. 20.1)"
        );
        let (t, r) = self.temperatures(a);
        species_factor(t / self.mass, r / self.inertia, sign * self.correlation(a))
    }

    /// `E_A[x^n y^m chi^(2 ec) exp(-a x - b y)]` with up to three forms (eq. 8.4); for an
    /// uncorrelated trial and ec = 0 the product of eq. 2.5 (exactly today's numbers).
    fn expectation(&self, a: usize, n: u8, m: u8, ec: u8, da: f64, db: f64) -> f64 {
        let (t, r) = self.temperatures(a);
        if ec == 0 && self.correlation(a) == 0.0 && !self.is_axial(a) {
            return gamma_moment(n, da, t) * gamma_moment(m, db, r);
        }
        self.tilted(a, n, m, 2 * usize::from(ec), da, db, 0.0)
    }

    /// `E_A[x^n y^m chi^nc exp(-a x - b y + l sum_a v_a omega_a)]` (eqs. 8.4, 18.3), axis by
    /// axis (eq. 12.8): x, y, chi and the tilt act alike on the three axes; at most three forms.
    #[allow(clippy::too_many_arguments)]
    fn tilted(&self, a: usize, n: u8, m: u8, nc: usize, da: f64, db: f64, l: f64) -> f64 {
        let (t, r) = self.temperatures(a);
        let (mm, ii) = (self.mass, self.inertia);
        if let (true, Some(kind)) = (self.is_axial(a), self.axial) {
            let member = super::axial_trial::Member::new(t / mm, r / ii, kind);
            return member.tilted(mm, ii, n, m, nc, da, db, l);
        }
        let h = 0.25 * (mm * ii).sqrt();
        let x = M2::new(0.5 * mm, 0.0, 0.0, 0.0);
        let y = M2::new(0.0, 0.0, 0.0, 0.5 * ii);
        let chi = M2::new(0.0, h, h, 0.0);
        let mut forms = Vec::new();
        forms.extend(std::iter::repeat_n(&x, n as usize));
        forms.extend(std::iter::repeat_n(&y, m as usize));
        forms.extend(std::iter::repeat_n(&chi, nc));
        // the +rho and -rho members have the same expectation of a function even in chi
        let (tv, rv) = (t / mm, r / ii);
        let c = self.correlation(a) * (tv * rv).sqrt();
        axis_expectation(tv, rv, c, da * mm, db * ii, l, &forms)
    }

    /// `E_A[x^n y^m psi]` for the quartic test `psi` of eq. 18.1 (n + m <= 1): the cosh as
    /// the two chi tilts `+-l` (eq. 18.3), less its constant and chi^2 terms at `l = 0`.
    fn quartic(&self, a: usize, n: u8, m: u8, t: &TestFn) -> f64 {
        let l = t.chi_tilt(self.mass, self.inertia);
        let lam2 = t.lambda * t.lambda;
        let e = |nc, l| self.tilted(a, n, m, nc, t.a, t.b, l);
        24.0 * (0.5 * (e(0, l) + e(0, -l)) - e(0, 0.0) - 0.5 * lam2 * e(2, 0.0))
    }

    /// `E_A[psi]` for a test function `psi` of any kind (eqs. 2.5, 8.4, 18.3).
    pub fn test_expectation(&self, a: usize, t: &TestFn) -> f64 {
        if t.ec == 2 {
            self.quartic(a, t.ex, t.ey, t)
        } else {
            self.expectation(a, t.ex, t.ey, t.ec, t.a, t.b)
        }
    }

    /// The functional `c -> <x^n y^m>` (n + m <= 3): exact; x and y independent Gamma(3/2)
    /// under each uncorrelated trial function (eq. 2.5), eq. 8.4 under a correlated one.
    pub fn moment_functional(&self, n: u8, m: u8) -> Vec<f64> {
        (0..self.n())
            .map(|a| self.expectation(a, n, m, 0, 0.0, 0.0))
            .collect()
    }

    /// The functional `c -> <chi^2>`, `chi^2 = m I (v . omega)^2/4` (eqs. 8.2-8.3).
    pub fn chi2_functional(&self) -> Vec<f64> {
        (0..self.n())
            .map(|a| self.expectation(a, 0, 0, 1, 0.0, 0.0))
            .collect()
    }

    /// The orientation cumulant `b = (9/5)(<chi^2> - <x y>/3)/(<x><y>)` of coefficients c
    /// (observables.md eq. 1.6; galerkin.md eq. 8.3): 0 for every isotropic representation.
    pub fn orientation_cumulant(&self, c: &[f64]) -> f64 {
        let dot = |f: Vec<f64>| f.iter().zip(c).map(|(x, y)| x * y).sum::<f64>();
        let (x, y) = (
            dot(self.moment_functional(1, 0)),
            dot(self.moment_functional(0, 1)),
        );
        let (xy, c2) = (
            dot(self.moment_functional(1, 1)),
            dot(self.chi2_functional()),
        );
        1.8 * (c2 - xy / 3.0) / (x * y)
    }

    /// `D[psi][A] = E_A[(x d_x + y d_y) psi]` (the rescaling drift, eq. 3.2), row-major: one
    /// row per test (N, or more for the over-determined tests of galerkin.md §24).
    pub fn drift_matrix(&self) -> Vec<f64> {
        let n = self.n();
        let mut d = vec![0.0; n * self.tests.len()];
        for (j, t) in self.tests.iter().enumerate() {
            for a in 0..n {
                if t.ec == 0 && self.correlation(a) == 0.0 && !self.is_axial(a) {
                    let (tt, r) = self.temperatures(a);
                    let (gx, gy) = (gamma_moment(t.ex, t.a, tt), gamma_moment(t.ey, t.b, r));
                    let xg = gamma_moment(t.ex + 1, t.a, tt);
                    let yg = gamma_moment(t.ey + 1, t.b, r);
                    d[j * n + a] = f64::from(t.ex + t.ey) * gx * gy - t.a * xg * gy - t.b * gx * yg;
                    continue;
                }
                if t.ec == 2 {
                    // eq. 18.4: (x d_x + y d_y) acts on chi as chi d_chi
                    let l = t.chi_tilt(self.mass, self.inertia);
                    let lam2 = t.lambda * t.lambda;
                    let e = |nc, l| self.tilted(a, 0, 0, nc, t.a, t.b, l);
                    let own = 24.0 * (0.5 * t.lambda * (e(1, l) - e(1, -l)) - lam2 * e(2, 0.0));
                    d[j * n + a] =
                        own - t.a * self.quartic(a, 1, 0, t) - t.b * self.quartic(a, 0, 1, t);
                    continue;
                }
                // (x d_x + y d_y) chi^2 = 2 chi^2: chi^2 has degree one in each (eq. 8.5)
                let e = |n, m| self.expectation(a, n, m, t.ec, t.a, t.b);
                let deg = f64::from(t.ex + t.ey + 2 * t.ec);
                d[j * n + a] =
                    deg * e(t.ex, t.ey) - t.a * e(t.ex + 1, t.ey) - t.b * e(t.ex, t.ey + 1);
            }
        }
        d
    }

    /// The Maxwellian at the references: all weight on the centre (eq. 2.6).
    pub fn maxwellian(&self) -> Vec<f64> {
        let mut c = vec![0.0; self.n()];
        c[self.idx(self.centre.1, self.centre.0)] = 1.0;
        c
    }

    /// Rotational energy share of the widest rotational temperature (domain check, eq. 2.7).
    pub fn edge_share(&self, c: &[f64]) -> f64 {
        let f = self.moment_functional(0, 1);
        let total: f64 = f.iter().zip(c).map(|(x, y)| x * y).sum();
        let k = self.res.spin_nodes - 1;
        let level = self.res.isotropic_n();
        let edge: f64 = (0..=self.res.orientation)
            .flat_map(|e| (0..self.np()).map(move |p| e * level + self.idx(k, p)))
            .map(|a| f[a] * c[a])
            .sum();
        (edge / total).abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drift_of_the_moments_is_their_degree() {
        // psi = x, y: (x d_x + y d_y) psi = psi, so D[psi][A] = <psi>_A (eq. 3.2)
        let s = Species {
            mass: 1.0,
            sigma: 1.0,
            kappa: 0.4,
        };
        let res = Resolution {
            spin_nodes: 6,
            laguerre: 2,
            decades: 3.0,
            orientation: 0,
        };
        let b = Basis::new(res, &s, 1.0, 0.3).unwrap();
        let d = b.drift_matrix();
        let (x, y) = (b.moment_functional(1, 0), b.moment_functional(0, 1));
        let n = b.n();
        for a in 0..n {
            assert!((d[b.idx(0, 1) * n + a] - x[a]).abs() < 1e-14);
            assert!((d[b.idx(1, 0) * n + a] - y[a]).abs() < 1e-14);
            assert_eq!(d[a], 0.0);
        }
        let (t, r) = b.temperatures(b.idx(b.centre.1, b.centre.0));
        assert_eq!((t, r), (1.0, 0.3));
    }
}
