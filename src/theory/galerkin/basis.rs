//! The trial and test functions of one species (derivations/galerkin.md §2).
//!
//! Variables: `x = m v^2/(2 T_ref^tr)` and `s = ln(1 + y^{1/2})`, `y = I omega^2/(2 T_ref^rot)`,
//! with fixed reference temperatures (s is linear in the spin's magnitude for small spins, where
//! the density is smooth in it, and logarithmic in the tail, eq. 2.1). Trial functions (eq. 2.2) `phi_kp(x, s) = Lambda_k(s) l_p(x) rho(x)`,
//! `rho(x) = x^{1/2} e^{-x}/Gamma(3/2)`, `l_p = L_p^{(1/2)}` (generalised Laguerre),
//! `Lambda_k` the hat functions on a uniform grid of `s` from 0; directions of `v` and `omega`
//! isotropic and independent. Test functions (eq. 2.4) `psi_kp(x, s) = Lambda_k(s) x^p`, the
//! last hat extended as a constant beyond the grid (a partition of unity on s >= 0).

use crate::error::{Error, Result};
use statrs::function::gamma::gamma;

/// Resolution of one species' representation (eq. 2.1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Resolution {
    /// Number of spin hats K.
    pub spin_nodes: usize,
    /// Highest Laguerre degree P (P + 1 translational functions).
    pub laguerre: usize,
    /// Quadrature points per pair of hats Q.
    pub points: usize,
    /// The grid of s ends at `y = 10^decades` (eq. 2.1).
    pub decades: f64,
}

impl Resolution {
    /// Check the ranges (names are the CLI's).
    pub fn validate(&self) -> Result<()> {
        if !(4..=256).contains(&self.spin_nodes) {
            return Err(Error::invalid(
                "--galerkin-spin-nodes",
                self.spin_nodes,
                "[4, 256]",
            ));
        }
        if !(1..=8).contains(&self.laguerre) {
            return Err(Error::invalid(
                "--galerkin-laguerre",
                self.laguerre,
                "[1, 8]",
            ));
        }
        if !(16..=1 << 22).contains(&self.points) {
            return Err(Error::invalid(
                "--galerkin-points",
                self.points,
                "[16, 4194304]",
            ));
        }
        if !(self.decades.is_finite() && (1.0..=12.0).contains(&self.decades)) {
            return Err(Error::invalid(
                "--galerkin-decades",
                self.decades,
                "[1, 12]",
            ));
        }
        Ok(())
    }
    /// Number of trial (and test) functions N = K (P + 1).
    pub fn n(&self) -> usize {
        self.spin_nodes * (self.laguerre + 1)
    }
}

/// One species' basis at fixed reference temperatures.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    /// Resolution.
    pub res: Resolution,
    /// T_ref^tr (host units).
    pub t_tr: f64,
    /// T_ref^rot (host units).
    pub t_rot: f64,
    /// Node spacing h.
    pub h: f64,
    /// `lag[p][j]`: coefficient of x^j in l_p.
    lag: Vec<Vec<f64>>,
    /// `xmom[n][p] = E_rho[x^n l_p]`, n up to P + 2.
    xmom: Vec<Vec<f64>>,
}

/// Generalised Laguerre polynomials L_p^{(1/2)} as coefficient vectors (three-term recurrence).
fn laguerre_coefficients(pmax: usize) -> Vec<Vec<f64>> {
    let a = 0.5;
    let mut l: Vec<Vec<f64>> = vec![vec![1.0]];
    if pmax >= 1 {
        l.push(vec![1.0 + a, -1.0]);
    }
    for n in 1..pmax {
        // (n+1) L_{n+1} = (2n+1+a-x) L_n - (n+a) L_{n-1}
        let mut next = vec![0.0; n + 2];
        for (j, c) in l[n].iter().enumerate() {
            next[j] += (2.0 * n as f64 + 1.0 + a) * c;
            next[j + 1] -= c;
        }
        for (j, c) in l[n - 1].iter().enumerate() {
            next[j] -= (n as f64 + a) * c;
        }
        next.iter_mut().for_each(|c| *c /= n as f64 + 1.0);
        l.push(next);
    }
    l
}

impl Basis {
    /// Basis at reference temperatures `t_tr`, `t_rot` (eq. 2.1).
    pub fn new(res: Resolution, t_tr: f64, t_rot: f64) -> Result<Self> {
        res.validate()?;
        let lag = laguerre_coefficients(res.laguerre);
        // E_rho[x^n] = Gamma(n + 3/2)/Gamma(3/2)
        let raw: Vec<f64> = (0..res.laguerre + 2 * (res.laguerre + 2) + 1)
            .map(|n| gamma(n as f64 + 1.5) / gamma(1.5))
            .collect();
        let xmom = (0..=res.laguerre + 2)
            .map(|n| {
                lag.iter()
                    .map(|c| c.iter().enumerate().map(|(j, cj)| cj * raw[n + j]).sum())
                    .collect()
            })
            .collect();
        let h = (10f64.powf(0.5 * res.decades)).ln_1p() / (res.spin_nodes - 1) as f64;
        Ok(Basis {
            res,
            t_tr,
            t_rot,
            h,
            lag,
            xmom,
        })
    }
    /// K.
    pub fn k(&self) -> usize {
        self.res.spin_nodes
    }
    /// P + 1.
    pub fn np(&self) -> usize {
        self.res.laguerre + 1
    }
    /// N.
    pub fn n(&self) -> usize {
        self.res.n()
    }
    /// Node s_k.
    pub fn node(&self, k: usize) -> f64 {
        k as f64 * self.h
    }
    /// `l_p(x)` for p = 0..=P into `out`.
    #[inline]
    pub fn laguerre_at(&self, x: f64, out: &mut [f64]) {
        for (o, c) in out.iter_mut().zip(&self.lag) {
            *o = c.iter().rev().fold(0.0, |s, cj| s * x + cj);
        }
    }
    /// The (at most two) test hats nonzero at `s`, as (index, value), last hat extended (eq. 2.4).
    #[inline]
    pub fn hats_at(&self, s: f64) -> [(usize, f64); 2] {
        let s = s / self.h;
        let last = self.k() - 1;
        if s.is_nan() || s <= 0.0 {
            return [(0, 1.0), (0, 0.0)];
        }
        if s >= last as f64 {
            return [(last, 1.0), (last, 0.0)];
        }
        let k = s.floor() as usize;
        let t = s - k as f64;
        [(k, 1.0 - t), (k + 1, t)]
    }
    /// `int Lambda_k du` (h inside, h/2 at the ends).
    pub fn hat_mass(&self, k: usize) -> f64 {
        if k == 0 || k == self.k() - 1 {
            0.5 * self.h
        } else {
            self.h
        }
    }
    /// `int Lambda_k du` over one half of hat k (`right` = its descending half) times
    /// `e^{m s}` (exact, eq. 2.6); zero for a half outside the grid.
    fn half(&self, k: usize, right: bool, m: f64) -> f64 {
        if (right && k + 1 >= self.k()) || (!right && k == 0) {
            return 0.0;
        }
        let h = m * self.h;
        // descending half on [s_k, s_k + h]: e^{m s_k} (e^h - 1 - h)/(h m); rising half on
        // [s_k - h, s_k]: e^{m s_k} ((h - 1) + e^{-h})/(h m)
        let v = if h.abs() < 1e-5 {
            if right {
                self.h * (0.5 + h / 6.0 + h * h / 24.0)
            } else {
                self.h * (0.5 - h / 6.0 + h * h / 24.0)
            }
        } else if right {
            (h.exp_m1() - h) / (h * m)
        } else {
            ((-h).exp_m1() + h) / (h * m)
        };
        (m * self.node(k)).exp() * v
    }
    /// `int Lambda_k e^{m s} ds` (exact, eq. 2.6).
    pub fn hat_exp_moment(&self, k: usize, m: f64) -> f64 {
        self.half(k, true, m) + self.half(k, false, m)
    }
    /// `int Lambda_k y^n ds`, `y = (e^s - 1)^2`, n = 0, 1, 2 (eq. 2.6).
    pub fn hat_y_moment(&self, k: usize, n: usize) -> f64 {
        let e = |m: f64| self.hat_exp_moment(k, m);
        match n {
            0 => e(0.0),
            1 => e(2.0) - 2.0 * e(1.0) + e(0.0),
            2 => e(4.0) - 4.0 * e(3.0) + 6.0 * e(2.0) - 4.0 * e(1.0) + e(0.0),
            _ => unreachable!("y moments up to 2"),
        }
    }
    /// `int Lambda_a Lambda_b ds` (eq. 2.7).
    pub fn hat_overlap(&self, a: usize, b: usize) -> f64 {
        if a == b {
            2.0 * self.hat_mass(a) / 3.0
        } else if a.abs_diff(b) == 1 {
            self.h / 6.0
        } else {
            0.0
        }
    }
    /// `int Lambda_a'(s) (1 - e^{-s})/2 Lambda_b(s) ds` with the last test hat extended (eq. 2.7):
    /// the spin drift `y d_y = (1 - e^{-s})/2 d_s`.
    pub fn hat_drift(&self, a: usize, b: usize) -> f64 {
        let w =
            |k: usize, right: bool| 0.5 * (self.half(k, right, 0.0) - self.half(k, right, -1.0));
        let inv = 1.0 / self.h;
        let last = self.k() - 1;
        if a == b {
            // rising half of a: slope +1/h; descending half: -1/h (none beyond the last node)
            let right = if a == last { 0.0 } else { w(a, true) };
            inv * (w(a, false) - right)
        } else if b == a + 1 {
            // on [s_a, s_b] the test hat a descends, the trial hat b rises
            -inv * w(b, false)
        } else if a == b + 1 {
            inv * w(b, true)
        } else {
            0.0
        }
    }
    /// `E_rho[x^n l_p]`.
    pub fn x_moment(&self, n: usize, p: usize) -> f64 {
        self.xmom[n][p]
    }
    /// Flat index of (k, p).
    #[inline]
    pub fn idx(&self, k: usize, p: usize) -> usize {
        k * self.np() + p
    }
    /// The linear functional `<x^n y^m>` over the trial coefficients (eq. 2.6):
    /// `out[(k,p)] = E_rho[x^n l_p] int Lambda_k y^m ds`.
    pub fn moment_functional(&self, n: usize, m: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.n()];
        for k in 0..self.k() {
            let s = if m == 0 {
                self.hat_mass(k)
            } else {
                self.hat_y_moment(k, m)
            };
            for p in 0..self.np() {
                out[self.idx(k, p)] = self.x_moment(n, p) * s;
            }
        }
        out
    }
    /// Drift matrix `D[psi][A] = <x d_x psi + d_u psi>_{phi_A}` (eq. 3.3), row-major N x N.
    pub fn drift_matrix(&self) -> Vec<f64> {
        let n = self.n();
        let mut d = vec![0.0; n * n];
        for a in 0..self.k() {
            for b in a.saturating_sub(1)..(a + 2).min(self.k()) {
                let (ov, dr) = (self.hat_overlap(a, b), self.hat_drift(a, b));
                for pp in 0..self.np() {
                    for p in 0..self.np() {
                        let xm = self.x_moment(pp, p);
                        d[self.idx(a, pp) * n + self.idx(b, p)] = (pp as f64 * ov + dr) * xm;
                    }
                }
            }
        }
        d
    }
    /// Trial coefficients of the product Maxwellian at `T^tr = T_ref^tr` and `T^rot = t_rot`:
    /// the hat interpolant of the density of s, `g(s) = r (r y)^{1/2} e^{-r y} dy/ds /Gamma(3/2)`,
    /// `y = (e^s - 1)^2`, `dy/ds = 2 y^{1/2} (1 + y^{1/2})`, `r = T_ref^rot/t_rot`, normalised (eq. 2.8).
    pub fn maxwellian(&self, t_rot: f64) -> Vec<f64> {
        let mut a = vec![0.0; self.n()];
        let r = self.t_rot / t_rot;
        let mut norm = 0.0;
        for k in 0..self.k() {
            let z = self.node(k).exp_m1();
            let y = z * z;
            let g = r * (r * y).sqrt() * (-r * y).exp() * 2.0 * z * (1.0 + z) / gamma(1.5);
            a[self.idx(k, 0)] = g;
            norm += g * self.hat_mass(k);
        }
        a.iter_mut().for_each(|x| *x /= norm);
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn res(k: usize, p: usize) -> Resolution {
        Resolution {
            spin_nodes: k,
            laguerre: p,
            points: 64,
            decades: 4.0,
        }
    }

    #[test]
    fn laguerre_polynomials_are_orthogonal_under_rho() {
        // E_rho[l_p l_q] = delta_pq Gamma(p + 3/2)/(p! Gamma(3/2)) (eq. 2.3), from the moments
        let b = Basis::new(res(8, 5), 1.0, 1.0).unwrap();
        let lag = laguerre_coefficients(5);
        for p in 0..=5 {
            for q in 0..=5 {
                let s: f64 = (0..lag[q].len())
                    .flat_map(|j| (0..lag[p].len()).map(move |i| (i, j)))
                    .map(|(i, j)| lag[p][i] * lag[q][j] * gamma((i + j) as f64 + 1.5) / gamma(1.5))
                    .sum();
                let want = if p == q {
                    gamma(p as f64 + 1.5) / (gamma(p as f64 + 1.0) * gamma(1.5))
                } else {
                    0.0
                };
                assert!(
                    (s - want).abs() < 1e-9 * want.max(1.0),
                    "{p} {q} {s} {want}"
                );
            }
        }
        // E_rho[x l_1] = -3/2 (l_1 = 3/2 - x): the first moment functional
        assert!((b.x_moment(1, 1) + 1.5).abs() < 1e-12);
    }

    #[test]
    fn hats_are_a_partition_of_unity_and_the_drift_conserves_number() {
        let b = Basis::new(res(9, 1), 1.0, 1.0).unwrap();
        for &u in &[0.0, 0.3, 2.1, 5.0, 30.0] {
            let s: f64 = b.hats_at(u).iter().map(|h| h.1).sum();
            assert!((s - 1.0).abs() < 1e-15);
        }
        for bcol in 0..9 {
            let s: f64 = (0..9).map(|a| b.hat_drift(a, bcol)).sum();
            assert!(s.abs() < 1e-14);
            let m: f64 = (0..9).map(|a| b.hat_overlap(a, bcol)).sum();
            assert!((m - b.hat_mass(bcol)).abs() < 1e-14);
        }
        // exact exponential moments against a fine midpoint rule
        for k in [0, 4, 8] {
            for m in [0.0, 1.0, 2.0] {
                let n = 200_000;
                let (lo, hi) = (b.node(0), b.node(8));
                let d = (hi - lo) / n as f64;
                let mut s = 0.0;
                for i in 0..n {
                    let u = lo + (i as f64 + 0.5) * d;
                    let lam: f64 = b.hats_at(u).iter().filter(|h| h.0 == k).map(|h| h.1).sum();
                    s += lam * (m * u).exp() * d;
                }
                let e = if m == 0.0 {
                    b.hat_mass(k)
                } else {
                    b.hat_exp_moment(k, m)
                };
                assert!((s - e).abs() < 1e-6 * e, "k {k} m {m}: {s} vs {e}");
            }
            // the drift integrals (eq. 2.7) against the same rule, the hat's slope by differences
            for a in [k.saturating_sub(1), k, (k + 1).min(8)] {
                let n = 200_000;
                let d = b.node(8) / n as f64;
                let hat = |k: usize, s: f64| -> f64 {
                    b.hats_at(s).iter().filter(|h| h.0 == k).map(|h| h.1).sum()
                };
                let mut s = 0.0;
                for i in 0..n {
                    let x = (i as f64 + 0.5) * d;
                    let slope = (hat(a, x + 1e-7) - hat(a, x - 1e-7)) / 2e-7;
                    s += slope * 0.5 * (1.0 - (-x).exp()) * hat(k, x) * d;
                }
                let e = b.hat_drift(a, k);
                assert!((s - e).abs() < 1e-5, "drift {a} {k}: {s} vs {e}");
            }
        }
    }
}
