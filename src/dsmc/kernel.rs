//! The collision loops (derivations/dsmc.md §2): host-host pairs (Boltzmann) and tracer-host
//! pairs (Boltzmann-Lorentz), majorant selection with an exact bound, the one collision rule.
//!
//! Time is physical time in the current velocity units with `n2 = sigma2 = m2 = 1`. A species
//! with candidate rate `Lambda = c G` (eqs. 2.7, 2.8; `G` the current bound on relative
//! speeds) advances by `1/Lambda` per candidate, so any change of `G` inside a step is exact.

use super::classes::SpeedClasses;
use super::gas::Particles;
use super::rng::FastRng;
use crate::collision::{PairRule, Vec3};
use crate::model::{Dimension, ImpurityProblem};
use std::f64::consts::PI;

/// The total cross section of a pair at contact distance `sigma`: `pi sigma^2` for spheres, the
/// cross length `2 sigma` for disks (dsmc.md eq. 9.1): `int d sigma_hat Theta(g.s)(g.s) =
/// cross_section |g| / sigma^(d_t - 1)`.
#[inline]
pub fn cross_section(dim: Dimension, sigma: f64) -> f64 {
    match dim {
        Dimension::Three => PI * sigma * sigma,
        Dimension::Two => 2.0 * sigma,
    }
}

/// A candidate-selection scheme: which candidates collide, and along which `sigma_hat`.
pub trait Selector {
    /// The dimension whose `sigma_hat` it draws (on the sphere, or on the circle z = 0).
    const DIMENSION: Dimension;
    /// Candidate rate per pair in units of `cross_section(sigma_ij) G / V` (eqs. 2.4, 2.6,
    /// 9.1).
    const CANDIDATE_FACTOR: f64;
    /// Given the relative velocity `g = v_i - v_j` and the bound `G >= |g|` (`g_bound2 = G^2`),
    /// return `Some((m, r))` with `sigma_hat = r m` (unit vector from i to j with
    /// `sigma_hat . g > 0`, `r = 1/|m|`) for an accepted collision, `None` for a rejected
    /// candidate.
    fn select(rng: &mut FastRng, g: &Vec3, g_bound: f64, g_bound2: f64) -> Option<(Vec3, f64)>;
}

/// No-time-counter selection (eqs. 2.4, 2.5) in dimension `D` (2 or 3): accept with
/// probability `|g|/G` (tested as `u^2 G^2 < g^2`, no square root), then draw `sigma_hat` with
/// density `~ Theta(g.s)(g.s)` on the sphere (eq. 2.5) or on the circle (eq. 9.2).
#[derive(Debug, Clone, Copy)]
pub struct NtcIn<const D: u32>;

/// NTC selection of spheres.
pub type Ntc = NtcIn<3>;
/// NTC selection of disks (dsmc.md §9).
pub type NtcDisks = NtcIn<2>;

/// [`Dimension`] of the const parameter `D` (2: disks, anything else: spheres).
const fn dimension_of(d: u32) -> Dimension {
    if d == 2 {
        Dimension::Two
    } else {
        Dimension::Three
    }
}

impl<const D: u32> Selector for NtcIn<D> {
    const DIMENSION: Dimension = dimension_of(D);
    const CANDIDATE_FACTOR: f64 = 1.0;
    #[inline(always)]
    fn select(rng: &mut FastRng, g: &Vec3, _g_bound: f64, g_bound2: f64) -> Option<(Vec3, f64)> {
        let u = rng.open01();
        let g2 = g.norm_squared();
        if u * u * g_bound2 >= g2 {
            return None;
        }
        if D == 2 {
            Some(rng.cosine_weighted_circle(g, g2.sqrt()))
        } else {
            Some(rng.cosine_weighted_unnormalised(g, g2.sqrt()))
        }
    }
}

/// Uniform-sphere selection (eq. 2.6) in dimension `D`: `s` uniform on the sphere (on the
/// circle z = 0 for disks, eq. 9.3), accept with probability `|g.s|/G`, and use
/// `sigma_hat = sign(g.s) s`.
#[derive(Debug, Clone, Copy)]
pub struct SphereIn<const D: u32>;

/// Uniform-sphere selection of spheres.
pub type Sphere = SphereIn<3>;
/// Uniform-circle selection of disks.
pub type SphereDisks = SphereIn<2>;

impl<const D: u32> Selector for SphereIn<D> {
    const DIMENSION: Dimension = dimension_of(D);
    const CANDIDATE_FACTOR: f64 = 2.0;
    #[inline(always)]
    fn select(rng: &mut FastRng, g: &Vec3, g_bound: f64, _g_bound2: f64) -> Option<(Vec3, f64)> {
        let u = rng.open01();
        let s = if D == 2 {
            rng.unit_circle()
        } else {
            rng.unit_vector()
        };
        let gs = g.dot(&s);
        if gs.abs() <= u * g_bound {
            None
        } else if gs > 0.0 {
            Some((s, 1.0))
        } else {
            Some((-s, 1.0))
        }
    }
}

/// Candidates and accepted collisions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Candidate pairs examined.
    pub candidates: u64,
    /// Collisions performed.
    pub accepted: u64,
    /// Roll-backs of the paired kernels (eq. 2.16): slots redrawn after a held collision raised
    /// the speed bound.
    pub rollbacks: u64,
}

/// Host-host collisions (pair 22).
#[derive(Debug, Clone, Copy)]
pub struct HostKernel {
    pub(super) rule: PairRule,
    /// `Lambda22 / G22 = c pi sigma2^2 N2/2` (eq. 2.7).
    pub rate_per_bound: f64,
}

/// Tracer-host collisions (pair 12); hosts are left untouched.
#[derive(Debug, Clone, Copy)]
pub struct TracerKernel {
    pub(super) rule: PairRule,
    /// `Lambda12 / G12 = c pi sigma12^2 N1` (eq. 2.8).
    pub rate_per_bound: f64,
}

impl HostKernel {
    /// Kernel for `n2` hosts with candidate factor `c` of the selector, in the problem's
    /// dimension (eqs. 2.7, 9.1).
    pub fn new(p: &ImpurityProblem, n2: usize, c: f64) -> Self {
        let s = p.host.sigma;
        HostKernel {
            rule: PairRule::new(&p.host, &p.host, &p.pair22),
            rate_per_bound: c * cross_section(p.dimension, s) * n2 as f64 / 2.0,
        }
    }

    /// Kernel for the pairs of a back-reacting species with itself (pair 11 of a mixture,
    /// dsmc.md eq. 8.2): `n` particles of `sp` at number density `density` (units of n2),
    /// `Lambda11 / G11 = c pi sigma1^2 n density / 2`, the same form as eq. 2.7 (disks: the
    /// cross length `2 sigma1`, eq. 9.1).
    pub fn self_pairs(
        dim: Dimension,
        sp: &crate::model::Species,
        pair: &crate::model::PairCoefficients,
        n: usize,
        density: f64,
        c: f64,
    ) -> Self {
        HostKernel {
            rule: PairRule::new(sp, sp, pair),
            rate_per_bound: c * cross_section(dim, sp.sigma) * n as f64 * density / 2.0,
        }
    }

    /// Bound on host relative speeds: `G22 = 2 vmax2` (eq. 2.3).
    #[inline]
    pub fn bound(host: &Particles) -> f64 {
        2.0 * host.vmax2.sqrt()
    }

    /// Advance the hosts by physical time `dt` (plus the carried `budget`, eq. 2.9).
    #[inline(never)]
    pub fn advance<S: Selector>(
        &self,
        host: &mut Particles,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let n = host_count(host, "HostKernel::advance");
        let (v, w) = (&mut host.v[..], &mut host.omega[..]);
        let mut vmax2 = host.vmax2;
        let mut g_b = 2.0 * vmax2.sqrt();
        let mut g_b2 = g_b * g_b;
        let mut step = 1.0 / (self.rate_per_bound * g_b);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let (i, j) = rng.distinct_pair(n);
            // SAFETY: distinct_pair returns indices < n = v.len() = w.len().
            let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
            if let Some((sm, sr)) = S::select(rng, &g, g_b, g_b2) {
                // SAFETY: distinct_pair returns i, j < n = v.len() = w.len() (asserted above).
                let m = unsafe {
                    let o = outcome(&self.rule, v, w, i, j, &sm, sr);
                    store(v, w, i, j, &o)
                };
                acc += 1;
                if m > vmax2 {
                    vmax2 = m;
                    g_b = 2.0 * vmax2.sqrt();
                    g_b2 = g_b * g_b;
                    step = 1.0 / (self.rate_per_bound * g_b);
                }
            }
        }
        host.vmax2 = vmax2;
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

/// The sizes the unchecked accesses of the host kernels rely on (`Particles` has public
/// `Vec`s, so a caller can build any state): `2 <= v.len() = omega.len() <= u32::MAX`, else a
/// panic naming `who` (in release builds too). Returns the host count.
#[inline]
pub(super) fn host_count(host: &Particles, who: &str) -> u32 {
    assert!(
        host.v.len() >= 2 && host.v.len() == host.omega.len() && host.v.len() <= u32::MAX as usize,
        "{who} needs 2 <= v.len() = omega.len() <= u32::MAX"
    );
    host.v.len() as u32
}

/// As [`host_count`] for tracers against hosts: `v.len() = omega.len() <= u32::MAX` for both
/// species, and at least one host when there are tracers. Returns `(n1, n2)`.
#[inline]
pub(super) fn tracer_counts(imp: &Particles, host: &Particles, who: &str) -> (u32, u32) {
    assert!(
        imp.v.len() == imp.omega.len()
            && host.v.len() == host.omega.len()
            && imp.v.len() <= u32::MAX as usize
            && host.v.len() <= u32::MAX as usize,
        "{who} needs v.len() = omega.len() <= u32::MAX for both species"
    );
    assert!(imp.v.is_empty() || !host.v.is_empty(), "{who} needs hosts");
    (imp.v.len() as u32, host.v.len() as u32)
}

/// Post-collision `(v_i, omega_i, v_j, omega_j)` of one pair.
pub(super) type Outcome = (Vec3, Vec3, Vec3, Vec3);

/// The collision of hosts (i, j) along `sigma_hat = r m` by `rule`, not yet stored.
///
/// # Safety
/// `i` and `j` must be `< v.len()` and `< w.len()` (not checked: this is the hot loop).
#[inline(always)]
pub(super) unsafe fn outcome(
    rule: &PairRule,
    v: &[Vec3],
    w: &[Vec3],
    i: usize,
    j: usize,
    m: &Vec3,
    r: f64,
) -> Outcome {
    // SAFETY: i, j < v.len(), w.len() (this function's contract).
    let (mut vi, mut vj, mut wi, mut wj) = unsafe {
        (
            *v.get_unchecked(i),
            *v.get_unchecked(j),
            *w.get_unchecked(i),
            *w.get_unchecked(j),
        )
    };
    rule.collide_scaled(m, r, &mut vi, &mut wi, &mut vj, &mut wj);
    (vi, wi, vj, wj)
}

/// Store an outcome of hosts (i, j); returns the larger squared speed it produced.
///
/// # Safety
/// As for [`outcome`]: `i`, `j` < `v.len()`, `w.len()`.
#[inline(always)]
pub(super) unsafe fn store(v: &mut [Vec3], w: &mut [Vec3], i: usize, j: usize, o: &Outcome) -> f64 {
    // SAFETY: i, j < v.len(), w.len() (this function's contract).
    unsafe {
        *v.get_unchecked_mut(i) = o.0;
        *w.get_unchecked_mut(i) = o.1;
        *v.get_unchecked_mut(j) = o.2;
        *w.get_unchecked_mut(j) = o.3;
    }
    o.0.norm_squared().max(o.2.norm_squared())
}

/// Host-host collisions with the class majorant (eqs. 2.10-2.14).
#[derive(Debug, Clone, Copy)]
pub struct ClassKernel {
    rule: PairRule,
    /// `Lambda22 / W = pi sigma2^2 N2 / (N2 - 1)` (eq. 2.12).
    pub rate_per_weight: f64,
}

impl ClassKernel {
    /// Kernel for `n2 >= 2` hosts.
    pub fn new(p: &ImpurityProblem, n2: usize) -> Self {
        let s = p.host.sigma;
        ClassKernel {
            rule: PairRule::new(&p.host, &p.host, &p.pair22),
            rate_per_weight: cross_section(p.dimension, s) * n2 as f64 / (n2 as f64 - 1.0),
        }
    }

    /// Current candidate rate `Lambda22` (eq. 2.12).
    #[inline]
    pub fn rate(&self, classes: &SpeedClasses) -> f64 {
        self.rate_per_weight * classes.weight()
    }

    /// Advance the hosts by physical time `dt` (plus the carried `budget`, eq. 2.9): draw `i`
    /// with probability `b_i / W` and `j` uniform among all hosts (`j = i`: rejected), accept
    /// with probability `|g| / (b_i + b_j)` (eq. 2.12), then `sigma_hat` as in eq. 2.5.
    #[inline(never)]
    pub fn advance(
        &self,
        host: &mut Particles,
        classes: &mut SpeedClasses,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let n = host_count(host, "ClassKernel::advance");
        assert_eq!(
            host.v.len(),
            classes.len(),
            "ClassKernel::advance needs the classes of these hosts"
        );
        let (v, w) = (&mut host.v[..], &mut host.omega[..]);
        let mut step = 1.0 / self.rate(classes);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let x = rng.uniform01();
            let r = rng.next_u64();
            let Some((i, ki)) = classes.draw(x, r as u32, rng) else {
                continue;
            };
            let j = rng.below((r >> 32) as u32, n) as usize;
            if i == j {
                continue;
            }
            // SAFETY: draw returns a host index i < classes.len() = n, below returns j < n, and
            // v.len() = w.len() = n (all asserted above).
            let g = unsafe { v.get_unchecked(i) - v.get_unchecked(j) };
            let bound = classes.bound(ki) + classes.bound_of(j);
            let u = rng.open01();
            let g2 = g.norm_squared();
            if u * u * (bound * bound) >= g2 {
                continue;
            }
            let (sm, sr) = rng.cosine_weighted_unnormalised(&g, g2.sqrt());
            // SAFETY: as for `g` just above: i, j < n = v.len() = w.len().
            let o = unsafe {
                let o = outcome(&self.rule, v, w, i, j, &sm, sr);
                store(v, w, i, j, &o);
                o
            };
            acc += 1;
            let ci = classes.update(i, o.0.norm_squared());
            let cj = classes.update(j, o.2.norm_squared());
            if ci | cj {
                classes.refresh();
                step = 1.0 / self.rate(classes);
            }
        }
        host.vmax2 = host.vmax2.max(classes.vmax2());
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

impl TracerKernel {
    /// Kernel for `n1` tracers with candidate factor `c` of the selector.
    pub fn new(p: &ImpurityProblem, n1: usize, c: f64) -> Self {
        let s12 = 0.5 * (p.impurity.sigma + p.host.sigma);
        TracerKernel {
            rule: PairRule::new(&p.impurity, &p.host, &p.pair12),
            rate_per_bound: c * cross_section(p.dimension, s12) * n1 as f64,
        }
    }

    /// Advance the tracers by physical time `dt` against the (frozen) hosts (eq. 2.9).
    #[inline(never)]
    pub fn advance<S: Selector>(
        &self,
        imp: &mut Particles,
        host: &Particles,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let (n1, n2) = tracer_counts(imp, host, "TracerKernel::advance");
        if n1 == 0 {
            return;
        }
        let (v1, w1) = (&mut imp.v[..], &mut imp.omega[..]);
        let (v2, w2) = (&host.v[..], &host.omega[..]);
        let vh = host.vmax2.sqrt();
        let mut vmax1 = imp.vmax2;
        let mut g_b = vmax1.sqrt() + vh;
        let mut g_b2 = g_b * g_b;
        let mut step = 1.0 / (self.rate_per_bound * g_b);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let (i, j) = rng.two_indices(n1, n2);
            // SAFETY: two_indices returns i < n1 = v1.len() = w1.len(), j < n2 = v2.len() = w2.len().
            let g = unsafe { v1.get_unchecked(i) - v2.get_unchecked(j) };
            if let Some((sm, sr)) = S::select(rng, &g, g_b, g_b2) {
                // The host partner is a copy: the Boltzmann-Lorentz host never feels the tracer.
                // SAFETY: the same i < n1 = v1.len() = w1.len(), j < n2 = v2.len() = w2.len()
                // as for `g` just above.
                let (mut vi, mut wi, mut vj, mut wj) = unsafe {
                    (
                        *v1.get_unchecked(i),
                        *w1.get_unchecked(i),
                        *v2.get_unchecked(j),
                        *w2.get_unchecked(j),
                    )
                };
                self.rule
                    .collide_scaled(&sm, sr, &mut vi, &mut wi, &mut vj, &mut wj);
                // SAFETY: the same i < n1 = v1.len() = w1.len() as the reads above.
                unsafe {
                    *v1.get_unchecked_mut(i) = vi;
                    *w1.get_unchecked_mut(i) = wi;
                }
                acc += 1;
                let m = vi.norm_squared();
                if m > vmax1 {
                    vmax1 = m;
                    g_b = vmax1.sqrt() + vh;
                    g_b2 = g_b * g_b;
                    step = 1.0 / (self.rate_per_bound * g_b);
                }
            }
        }
        imp.vmax2 = vmax1;
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

impl TracerKernel {
    /// [`TracerKernel::advance`] for a back-reacting species (dsmc.md eq. 8.2): both partners
    /// recoil, so the host's speed bound follows too and `G12 = vmax1 + vmax2` is kept valid
    /// after every collision. The same candidate rate (eq. 2.8 with `V = N2`: per host, the
    /// rate `n1 pi sigma12^2 |g|`, `n1 = N1/N2`).
    #[inline(never)]
    pub fn advance_coupled<S: Selector>(
        &self,
        imp: &mut Particles,
        host: &mut Particles,
        rng: &mut FastRng,
        budget: &mut f64,
        dt: f64,
        tally: &mut Tally,
    ) {
        let (n1, n2) = tracer_counts(imp, host, "TracerKernel::advance_coupled");
        if n1 == 0 {
            return;
        }
        let (v1, w1) = (&mut imp.v[..], &mut imp.omega[..]);
        let (v2, w2) = (&mut host.v[..], &mut host.omega[..]);
        let (mut vmax1, mut vmax2) = (imp.vmax2, host.vmax2);
        let mut g_b = vmax1.sqrt() + vmax2.sqrt();
        let mut g_b2 = g_b * g_b;
        let mut step = 1.0 / (self.rate_per_bound * g_b);
        let mut b = *budget + dt;
        let (mut cand, mut acc) = (0u64, 0u64);
        while b > 0.0 {
            b -= step;
            cand += 1;
            let (i, j) = rng.two_indices(n1, n2);
            // SAFETY: two_indices returns i < n1 = v1.len() = w1.len(), j < n2 = v2.len() = w2.len().
            let g = unsafe { v1.get_unchecked(i) - v2.get_unchecked(j) };
            if let Some((sm, sr)) = S::select(rng, &g, g_b, g_b2) {
                // SAFETY: the same i < n1, j < n2 as for `g` just above.
                unsafe {
                    let (mut vi, mut wi, mut vj, mut wj) = (
                        *v1.get_unchecked(i),
                        *w1.get_unchecked(i),
                        *v2.get_unchecked(j),
                        *w2.get_unchecked(j),
                    );
                    self.rule
                        .collide_scaled(&sm, sr, &mut vi, &mut wi, &mut vj, &mut wj);
                    *v1.get_unchecked_mut(i) = vi;
                    *w1.get_unchecked_mut(i) = wi;
                    *v2.get_unchecked_mut(j) = vj;
                    *w2.get_unchecked_mut(j) = wj;
                    acc += 1;
                    let (mi, mj) = (vi.norm_squared(), vj.norm_squared());
                    if mi > vmax1 || mj > vmax2 {
                        vmax1 = vmax1.max(mi);
                        vmax2 = vmax2.max(mj);
                        g_b = vmax1.sqrt() + vmax2.sqrt();
                        g_b2 = g_b * g_b;
                        step = 1.0 / (self.rate_per_bound * g_b);
                    }
                }
            }
        }
        imp.vmax2 = vmax1;
        host.vmax2 = vmax2;
        *budget = b;
        tally.candidates += cand;
        tally.accepted += acc;
    }
}

/// The entry checks that keep the unchecked reads of the kernels in bounds: every state a safe
/// caller can build is either valid or refused with a panic, in release builds too (these are
/// `assert!`s, not `debug_assert!`s; the suite runs with `--release`).
#[cfg(test)]
mod soundness {
    use super::*;
    use crate::dsmc::classes::SpeedClasses;

    fn hosts(n: usize, n_omega: usize) -> Particles {
        Particles {
            v: (0..n).map(|k| Vec3::new(k as f64, 0.5, -0.25)).collect(),
            omega: vec![Vec3::new(0.1, 0.2, 0.3); n_omega],
            vmax2: 4.0 * (n * n) as f64,
        }
    }

    fn kernel_run(mut h: Particles, paired: bool) {
        let p = ImpurityProblem::paper_scene();
        let k = HostKernel::new(&p, h.len().max(2), Ntc::CANDIDATE_FACTOR);
        let (mut rng, mut budget, mut t) = (FastRng::new(1), 0.0, Tally::default());
        if paired {
            k.advance_paired(&mut h, &mut rng, &mut budget, 5.0, &mut t);
        } else {
            k.advance::<Ntc>(&mut h, &mut rng, &mut budget, 5.0, &mut t);
        }
    }

    #[test]
    #[should_panic(expected = "distinct_pair needs n >= 2")]
    fn distinct_pair_of_one_panics_instead_of_reading_out_of_bounds() {
        // two_indices(1, 0) would give j = 0 and then j + (j >= i) = 1: one past the end
        FastRng::new(7).distinct_pair(1);
    }

    #[test]
    fn distinct_pair_of_two_stays_in_range() {
        let mut rng = FastRng::new(7);
        for _ in 0..1000 {
            let (i, j) = rng.distinct_pair(2);
            assert!(i < 2 && j < 2 && i != j);
        }
    }

    #[test]
    #[should_panic(expected = "HostKernel::advance needs 2 <= v.len()")]
    fn one_host_is_refused_by_the_sequential_kernel() {
        kernel_run(hosts(1, 1), false);
    }

    #[test]
    #[should_panic(expected = "HostKernel::advance_paired needs 2 <= v.len()")]
    fn one_host_is_refused_by_the_paired_kernel() {
        kernel_run(hosts(1, 1), true);
    }

    #[test]
    #[should_panic(expected = "omega.len()")]
    fn fewer_spins_than_velocities_are_refused() {
        kernel_run(hosts(10, 9), true);
    }

    #[test]
    #[should_panic(expected = "TracerKernel::advance_paired needs")]
    fn tracers_with_fewer_spins_are_refused() {
        let p = ImpurityProblem::paper_scene();
        let k = TracerKernel::new(&p, 10, Ntc::CANDIDATE_FACTOR);
        let (mut imp, host) = (hosts(10, 3), hosts(10, 10));
        let (mut rng, mut budget, mut t) = (FastRng::new(1), 0.0, Tally::default());
        k.advance_paired(&mut imp, &host, &mut rng, &mut budget, 5.0, &mut t);
    }

    #[test]
    #[should_panic(expected = "TracerKernel::advance needs hosts")]
    fn tracers_without_hosts_are_refused() {
        let p = ImpurityProblem::paper_scene();
        let k = TracerKernel::new(&p, 10, Ntc::CANDIDATE_FACTOR);
        let (mut imp, host) = (hosts(10, 10), hosts(0, 0));
        let (mut rng, mut budget, mut t) = (FastRng::new(1), 0.0, Tally::default());
        k.advance::<Ntc>(&mut imp, &host, &mut rng, &mut budget, 5.0, &mut t);
    }

    #[test]
    #[should_panic(expected = "ClassKernel::advance needs")]
    fn classes_of_another_gas_are_refused() {
        let p = ImpurityProblem::paper_scene();
        let mut h = hosts(10, 10);
        let mut cl = SpeedClasses::new(&hosts(12, 12).v);
        let k = ClassKernel::new(&p, 10);
        let (mut rng, mut budget, mut t) = (FastRng::new(1), 0.0, Tally::default());
        k.advance(&mut h, &mut cl, &mut rng, &mut budget, 5.0, &mut t);
    }

    #[test]
    #[should_panic(expected = "SpeedClasses::sort needs the hosts it was built for")]
    fn resorting_classes_on_fewer_hosts_is_refused() {
        // a shorter re-sort would leave stale offsets beyond the new host count, which the
        // unchecked reads of `draw` trust
        let mut cl = SpeedClasses::new(&hosts(12, 12).v);
        cl.sort(&hosts(8, 8).v);
    }

    #[test]
    fn valid_small_gases_run() {
        // the smallest valid states run without a panic, both kernels
        kernel_run(hosts(2, 2), false);
        kernel_run(hosts(2, 2), true);
    }
}
