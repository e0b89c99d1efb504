//! The trial and test functions of one species (derivations/galerkin.md §2).
//!
//! Trial functions (eq. 2.1): isotropic Gaussians `phi_kp = M(v; T_p) M(omega; R_k)` with the
//! translational temperatures `T_p` on a short geometric grid about `T_ref` and the rotational
//! ones `R_k` on a logarithmic grid about `R_ref` spanning `decades` decades: a discrete scale
//! mixture of Gaussians (algebraic spin tails, eq. 2.2) whose translational temperature
//! depends on the spin (the correlation `<c^2|w^2>`). Test functions (eq. 2.4): products
//! `tau_p(x) rho_k(y)` of `1, x, exp(-x/T_p)` and `1, y, exp(-y/R_{k-1})`, with
//! `x = m v^2/2`, `y = I omega^2/2` in host temperature units.

use crate::error::{Error, Result};
use crate::model::Species;

/// Ratio of neighbouring translational temperatures of the trial grid (eq. 2.1).
pub const TRANSLATION_RATIO: f64 = 1.5;
/// Decades of the rotational grid below `R_ref` (eq. 2.1).
pub const DECADES_BELOW: f64 = 1.0;

/// Resolution of one species' representation (eq. 2.1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Resolution {
    /// Number of rotational temperatures K (`--galerkin-spin-nodes`).
    pub spin_nodes: usize,
    /// P: P + 1 translational temperatures (`--galerkin-laguerre`).
    pub laguerre: usize,
    /// Decades spanned by the rotational grid (`--galerkin-decades`).
    pub decades: f64,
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
        Ok(())
    }
    /// Number of trial (and test) functions N = K (P + 1).
    pub fn n(&self) -> usize {
        self.spin_nodes * (self.laguerre + 1)
    }
}

/// A test function `x^ex y^ey exp(-a x - b y)` (eq. 2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestFn {
    /// Power of x (0 or 1).
    pub ex: u8,
    /// Power of y (0 or 1).
    pub ey: u8,
    /// Decay rate in x.
    pub a: f64,
    /// Decay rate in y.
    pub b: f64,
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
    /// Test functions, index `k (P + 1) + p` (eq. 2.4).
    pub tests: Vec<TestFn>,
    /// Mass and moment of inertia.
    pub mass: f64,
    /// I = kappa m sigma^2 / 4.
    pub inertia: f64,
}

impl Basis {
    /// The grids about `t_ref`, `r_ref` (eq. 2.1) and the tests (eq. 2.4).
    pub fn new(res: Resolution, species: &Species, t_ref: f64, r_ref: f64) -> Result<Self> {
        res.validate()?;
        let np = res.laguerre + 1;
        let kk = res.spin_nodes;
        let p0 = res.laguerre / 2;
        let temps: Vec<f64> = (0..np)
            .map(|p| t_ref * TRANSLATION_RATIO.powi(p as i32 - p0 as i32))
            .collect();
        let step = res.decades / (kk - 1) as f64;
        let k0 = ((DECADES_BELOW / step).round() as usize).min(kk - 1);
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
                tests.push(TestFn { ex, ey, a, b });
            }
        }
        Ok(Basis {
            res,
            temps,
            rots,
            centre: (p0, k0),
            tests,
            mass: species.mass,
            inertia: species.kappa * species.mass * species.sigma * species.sigma / 4.0,
        })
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
        (self.temps[a % self.np()], self.rots[a / self.np()])
    }

    /// The functional `c -> <x^n y^m>` (n, m <= 2): exact, x and y independent Gamma(3/2)
    /// under each trial function (eq. 2.5).
    pub fn moment_functional(&self, n: u8, m: u8) -> Vec<f64> {
        (0..self.n())
            .map(|a| {
                let (t, r) = self.temperatures(a);
                gamma_moment(n, 0.0, t) * gamma_moment(m, 0.0, r)
            })
            .collect()
    }

    /// `D[psi][A] = E_A[(x d_x + y d_y) psi]` (the rescaling drift, eq. 3.2), row-major.
    pub fn drift_matrix(&self) -> Vec<f64> {
        let n = self.n();
        let mut d = vec![0.0; n * n];
        for (j, t) in self.tests.iter().enumerate() {
            for a in 0..n {
                let (tt, r) = self.temperatures(a);
                let (gx, gy) = (gamma_moment(t.ex, t.a, tt), gamma_moment(t.ey, t.b, r));
                let xg = gamma_moment(t.ex + 1, t.a, tt);
                let yg = gamma_moment(t.ey + 1, t.b, r);
                d[j * n + a] = f64::from(t.ex + t.ey) * gx * gy - t.a * xg * gy - t.b * gx * yg;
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
        let edge: f64 = (0..self.np())
            .map(|p| f[self.idx(k, p)] * c[self.idx(k, p)])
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
