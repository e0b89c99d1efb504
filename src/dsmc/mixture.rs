//! DSMC of a binary mixture at finite concentration (derivations/mixture.md §5): both species
//! fully coupled (11, 12 and 22 collisions, both partners recoil), in the scaled HCS.
//!
//! **Scheme** (eq. 5.1), sequential, correctness first: a continuous-time majorant (thinning).
//! For pair type ij the candidate rate is `Lambda_ij = N_i N_j' 4 pi sigma_ij^2 G_ij / V`
//! (`N_j' = N_j`, or `(N_i - 1)/2` for i = j) with `G_ij = c_i + c_j` and `c_i` the largest speed of
//! species i: a bound on every relative speed, valid at every instant because it is recomputed
//! after each collision (only the two colliding particles change). The waiting time to the next
//! candidate is drawn from `Exp(sum Lambda)`; its type with probability `Lambda_ij / sum`; the
//! particles uniformly; `sigma_hat` uniformly on the sphere; accepted with probability
//! `max(g.sigma_hat, 0)/G_ij`. The accepted rate per pair is then `pi sigma_ij^2 |g| / V`, the
//! Boltzmann rate. Every collision goes through [`crate::collision::PairRule`].
//!
//! **Scaled HCS** (eq. 5.2): whenever the host's `T2tr` leaves [1/2, 2] all velocities and
//! spins are multiplied by one factor restoring it to 1 (ratios and the collision sequence in
//! the clock of host collisions are unchanged). Clock: host-host collisions per host particle,
//! `2 C_22 / N2` (conventions.md). V = N2 (n2 = 1), so n1 = N1/N2 = x1/(1 - x1).
//! Measurement through [`crate::observe`] (MSER transient, correlation-aware error bars,
//! replicas combined), replicas in parallel with seeds from [`replica_seed`].

use super::rng::{replica_seed, FastRng};
use crate::collision::{PairRule, Vec3};
use crate::model::{MixtureProblem, Species};
use crate::observe::maxwellian::Maxwellian;
use crate::observe::{analyze_replicas, Estimate, SpeciesMoments};
use crate::{Error, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

/// Settings of a mixture run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MixtureDsmcSettings {
    /// Total particles N = N1 + N2 (N1 = round(x1 N), both >= 2).
    pub particles: usize,
    /// Run length in host-host collisions per host particle.
    pub collisions_per_particle: f64,
    /// Independent replicas.
    pub replicas: usize,
    /// Run seed.
    pub seed: u64,
    /// Host collisions per host particle between samples.
    pub sample_interval: f64,
}

impl Default for MixtureDsmcSettings {
    fn default() -> Self {
        MixtureDsmcSettings {
            particles: 20_000,
            collisions_per_particle: 1000.0,
            replicas: 4,
            seed: 1,
            sample_interval: 1.0,
        }
    }
}

/// Result of a mixture run: the four ratios with error bars, and per-pair collision counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixtureDsmcReport {
    /// N1, N2.
    pub n1: usize,
    /// Host particles.
    pub n2: usize,
    /// x1 actually simulated, N1/N.
    pub concentration: f64,
    /// theta = T2rot/T2tr.
    pub theta: Estimate,
    /// theta1 = T1rot/T1tr.
    pub theta1: Estimate,
    /// tau_tr = T1tr/T2tr.
    pub tau_tr: Estimate,
    /// tau_rot = T1rot/T2rot.
    pub tau_rot: Estimate,
    /// Collisions of each pair type [11, 12, 22], all replicas.
    pub collisions: [u64; 3],
    /// Candidates drawn, all replicas.
    pub candidates: u64,
}

/// The state of one replica.
pub struct MixtureGas {
    /// Species 1 velocities and spins.
    pub v1: Vec<Vec3>,
    /// Species 1 spins.
    pub w1: Vec<Vec3>,
    /// Species 2 velocities.
    pub v2: Vec<Vec3>,
    /// Species 2 spins.
    pub w2: Vec<Vec3>,
    s1: Species,
    s2: Species,
    rules: [PairRule; 3],
    /// 4 pi sigma_ij^2 / V per pair type [11, 12, 22].
    kern: [f64; 3],
    cmax: [f64; 2],
    rng: FastRng,
    /// Collisions per pair type [11, 12, 22].
    pub collisions: [u64; 3],
    /// Candidates drawn.
    pub candidates: u64,
    /// Physical time elapsed (in the current velocity scale: used only in unscaled tests).
    pub time: f64,
}

/// `n` particles at `T^tr = T^rot = 1` ([`Maxwellian`], dsmc.md eq. 3.1): every velocity
/// first, then every spin.
fn maxwellian(rng: &mut FastRng, n: usize, sp: &Species) -> (Vec<Vec3>, Vec<Vec3>) {
    let m = Maxwellian::new(sp.mass, sp.inertia(), 1.0, 1.0);
    let mut normal = || rng.standard_normal();
    let v = (0..n).map(|_| m.velocity(&mut normal)).collect::<Vec<_>>();
    let w = (0..n).map(|_| m.spin(&mut normal)).collect::<Vec<_>>();
    (v, w)
}

fn max_speed(v: &[Vec3]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.norm()))
}

impl MixtureGas {
    /// N1 and N2 particles, Maxwellian at T^tr = T^rot = 1 (both species), zero total momentum.
    pub fn new(p: &MixtureProblem, n1: usize, n2: usize, seed: u64) -> Self {
        let (s1, s2) = (p.base.impurity, p.base.host);
        let mut rng = FastRng::new(seed);
        let (mut v1, w1) = maxwellian(&mut rng, n1, &s1);
        let (mut v2, w2) = maxwellian(&mut rng, n2, &s2);
        let mom: Vec3 = v1.iter().sum::<Vec3>() * s1.mass + v2.iter().sum::<Vec3>() * s2.mass;
        let u = mom / (n1 as f64 * s1.mass + n2 as f64 * s2.mass);
        v1.iter_mut().for_each(|v| *v -= u);
        v2.iter_mut().for_each(|v| *v -= u);
        let vol = n2 as f64;
        let s12 = 0.5 * (s1.sigma + s2.sigma);
        let mut g = MixtureGas {
            rules: [
                PairRule::new(&s1, &s1, &p.pair11),
                PairRule::new(&s1, &s2, &p.base.pair12),
                PairRule::new(&s2, &s2, &p.base.pair22),
            ],
            kern: [
                4.0 * PI * s1.sigma * s1.sigma / vol,
                4.0 * PI * s12 * s12 / vol,
                4.0 * PI * s2.sigma * s2.sigma / vol,
            ],
            cmax: [max_speed(&v1), max_speed(&v2)],
            v1,
            w1,
            v2,
            w2,
            s1,
            s2,
            rng,
            collisions: [0; 3],
            candidates: 0,
            time: 0.0,
        };
        g.cmax = [max_speed(&g.v1), max_speed(&g.v2)];
        g
    }

    /// Candidate rates [11, 12, 22] (eq. 5.1).
    fn rates(&self) -> [f64; 3] {
        let (n1, n2) = (self.v1.len() as f64, self.v2.len() as f64);
        let [c1, c2] = self.cmax;
        [
            if n1 >= 2.0 {
                self.kern[0] * n1 * (n1 - 1.0) * 0.5 * 2.0 * c1
            } else {
                0.0
            },
            self.kern[1] * n1 * n2 * (c1 + c2),
            self.kern[2] * n2 * (n2 - 1.0) * 0.5 * 2.0 * c2,
        ]
    }

    /// Process one candidate (eq. 5.1); returns the pair type if it collided.
    pub fn step(&mut self) -> Option<usize> {
        let lam = self.rates();
        let total = lam[0] + lam[1] + lam[2];
        self.time += -self.rng.open01().ln() / total;
        self.candidates += 1;
        let u = self.rng.uniform01() * total;
        let kind = if u < lam[0] {
            0
        } else if u < lam[0] + lam[1] {
            1
        } else {
            2
        };
        let n_hat = self.rng.unit_vector();
        let (n1, n2) = (self.v1.len() as u32, self.v2.len() as u32);
        let bound = match kind {
            0 => 2.0 * self.cmax[0],
            1 => self.cmax[0] + self.cmax[1],
            _ => 2.0 * self.cmax[1],
        };
        let rule = self.rules[kind];
        // (i, j) and their arrays
        let (vi, wi, vj, wj): (&mut Vec3, &mut Vec3, &mut Vec3, &mut Vec3);
        match kind {
            0 => {
                let (i, j) = self.rng.distinct_pair(n1);
                let (a, b) = two_mut(&mut self.v1, i, j);
                let (c, d) = two_mut(&mut self.w1, i, j);
                (vi, vj, wi, wj) = (a, b, c, d);
            }
            1 => {
                let bits = self.rng.next_u64();
                let i = self.rng.below(bits as u32, n1) as usize;
                let j = self.rng.below((bits >> 32) as u32, n2) as usize;
                (vi, wi, vj, wj) = (
                    &mut self.v1[i],
                    &mut self.w1[i],
                    &mut self.v2[j],
                    &mut self.w2[j],
                );
            }
            _ => {
                let (i, j) = self.rng.distinct_pair(n2);
                let (a, b) = two_mut(&mut self.v2, i, j);
                let (c, d) = two_mut(&mut self.w2, i, j);
                (vi, vj, wi, wj) = (a, b, c, d);
            }
        }
        let gn = (*vi - *vj).dot(&n_hat);
        if !(gn > 0.0 && self.rng.open01() * bound < gn) {
            return None;
        }
        rule.collide(&n_hat, vi, wi, vj, wj);
        let (si, sj) = ((*vi).norm(), (*vj).norm());
        match kind {
            0 => self.cmax[0] = self.cmax[0].max(si).max(sj),
            1 => {
                self.cmax[0] = self.cmax[0].max(si);
                self.cmax[1] = self.cmax[1].max(sj);
            }
            _ => self.cmax[1] = self.cmax[1].max(si).max(sj),
        }
        self.collisions[kind] += 1;
        Some(kind)
    }

    /// Moments of both species about the mixture's mass-weighted mean velocity.
    pub fn moments(&self) -> (SpeciesMoments, SpeciesMoments) {
        let (s1, s2) = (self.s1, self.s2);
        let mom: Vec3 =
            self.v1.iter().sum::<Vec3>() * s1.mass + self.v2.iter().sum::<Vec3>() * s2.mass;
        let u = mom / (self.v1.len() as f64 * s1.mass + self.v2.len() as f64 * s2.mass);
        (
            SpeciesMoments::measure(s1.mass, s1.inertia(), &self.v1, &self.w1, &u),
            SpeciesMoments::measure(s2.mass, s2.inertia(), &self.v2, &self.w2, &u),
        )
    }

    /// Remove the mixture's mass-weighted mean velocity, then multiply every velocity and spin
    /// by `f` (eq. 5.2); the speed bounds follow exactly. Collisions conserve the total
    /// momentum only up to round-off, and every rescaling multiplies that residue by `f`: left
    /// alone it grows geometrically until the drift dominates the speed bound and the
    /// candidates per collision explode (seen at x1 = 0.75 after ~140 host collisions per
    /// particle). Removing it is exact: the HCS is defined in the centre-of-mass frame.
    pub fn rescale(&mut self, f: f64) {
        let (m1, m2) = (self.s1.mass, self.s2.mass);
        let mom: Vec3 = self.v1.iter().sum::<Vec3>() * m1 + self.v2.iter().sum::<Vec3>() * m2;
        let u = mom / (self.v1.len() as f64 * m1 + self.v2.len() as f64 * m2);
        self.v1
            .iter_mut()
            .chain(self.v2.iter_mut())
            .for_each(|v| *v -= u);
        for v in self
            .v1
            .iter_mut()
            .chain(self.w1.iter_mut())
            .chain(self.v2.iter_mut())
            .chain(self.w2.iter_mut())
        {
            *v *= f;
        }
        self.cmax = [max_speed(&self.v1), max_speed(&self.v2)];
    }
}

fn two_mut<T>(x: &mut [T], i: usize, j: usize) -> (&mut T, &mut T) {
    debug_assert!(i != j);
    if i < j {
        let (a, b) = x.split_at_mut(j);
        (&mut a[i], &mut b[0])
    } else {
        let (a, b) = x.split_at_mut(i);
        (&mut b[0], &mut a[j])
    }
}

/// N1 and N2 for a total N at x1 (N1 = round(x1 N)); errors name `--particles`/`--concentration`.
pub fn split_particles(particles: usize, x1: f64) -> Result<(usize, usize)> {
    let n1 = (x1 * particles as f64).round() as usize;
    let n2 = particles.saturating_sub(n1);
    if n1 < 2 || n2 < 2 {
        return Err(Error::invalid(
            "--particles",
            particles,
            format!("large enough that round(x1 N) >= 2 and N - round(x1 N) >= 2 at --concentration {x1}"),
        ));
    }
    Ok((n1, n2))
}

struct Series {
    theta: Vec<f64>,
    theta1: Vec<f64>,
    tau_tr: Vec<f64>,
    tau_rot: Vec<f64>,
    collisions: [u64; 3],
    candidates: u64,
}

fn run_one(
    p: &MixtureProblem,
    n1: usize,
    n2: usize,
    s: &MixtureDsmcSettings,
    r: usize,
) -> Result<Series> {
    let mut gas = MixtureGas::new(p, n1, n2, replica_seed(s.seed, r));
    let per_sample = (s.sample_interval * n2 as f64 * 0.5).max(1.0) as u64;
    let samples = (s.collisions_per_particle / s.sample_interval).floor() as usize;
    let mut out = Series {
        theta: Vec::with_capacity(samples),
        theta1: Vec::with_capacity(samples),
        tau_tr: Vec::with_capacity(samples),
        tau_rot: Vec::with_capacity(samples),
        collisions: [0; 3],
        candidates: 0,
    };
    let mut next = per_sample;
    // candidates of the first sample interval: the work of every later interval is bounded by
    // a fixed multiple of it (issue 14: every run ends within a bounded multiple of its work)
    let mut first_interval: Option<u64> = None;
    for _ in 0..samples {
        let start = gas.candidates;
        while gas.collisions[2] < next {
            gas.step();
            let spent = gas.candidates - start;
            if spent > 1_000_000 * (gas.collisions.iter().sum::<u64>() + 1000)
                || first_interval.is_some_and(|f| spent > 10_000 * f.max(1000))
            {
                return Err(Error::Simulation(
                    "host-host collisions stalled: the candidates per sample interval grew 10^4-fold (degenerate velocities)".into(),
                ));
            }
        }
        first_interval.get_or_insert(gas.candidates - start);
        if crate::interrupt::requested() {
            break;
        }
        next += per_sample;
        let (m1, m2) = gas.moments();
        if !(m2.t_tr > 0.0
            && m2.t_tr.is_finite()
            && m1.t_tr > 0.0
            && m1.t_rot > 0.0
            && m2.t_rot > 0.0)
        {
            return Err(Error::Simulation(
                "a temperature vanished or is not finite".into(),
            ));
        }
        out.theta.push(m2.t_rot / m2.t_tr);
        out.theta1.push(m1.t_rot / m1.t_tr);
        out.tau_tr.push(m1.t_tr / m2.t_tr);
        out.tau_rot.push(m1.t_rot / m2.t_rot);
        if !(0.5..=2.0).contains(&m2.t_tr) {
            gas.rescale(1.0 / m2.t_tr.sqrt());
        }
    }
    out.collisions = gas.collisions;
    out.candidates = gas.candidates;
    Ok(out)
}

/// Run the mixture DSMC (eqs. 5.1-5.2): `settings.replicas` replicas in parallel.
pub fn simulate_mixture(p: &MixtureProblem, s: &MixtureDsmcSettings) -> Result<MixtureDsmcReport> {
    let (n1, n2) = split_particles(s.particles, p.x1)?;
    crate::error::check_positive("collisions-per-particle", s.collisions_per_particle)?;
    crate::error::check_positive("sample-interval", s.sample_interval)?;
    if s.replicas == 0 {
        return Err(Error::invalid("--replicas", 0, ">= 1"));
    }
    // the run's own x1 is N1/N (this is the mixture simulated)
    let mut q = *p;
    q.x1 = n1 as f64 / (n1 + n2) as f64;
    let runs: Vec<Result<Series>> = (0..s.replicas)
        .into_par_iter()
        .map(|r| run_one(&q, n1, n2, s, r))
        .collect();
    let runs: Vec<Series> = runs.into_iter().collect::<Result<_>>()?;
    // the pooled verdict over replicas (observables.md §2), times in host collisions per particle
    let est = |f: &dyn Fn(&Series) -> &Vec<f64>| {
        let refs: Vec<&[f64]> = runs.iter().map(|r| f(r).as_slice()).collect();
        analyze_replicas(&refs, s.sample_interval)
    };
    let mut collisions = [0u64; 3];
    for r in &runs {
        for (c, rc) in collisions.iter_mut().zip(r.collisions) {
            *c += rc;
        }
    }
    Ok(MixtureDsmcReport {
        n1,
        n2,
        concentration: q.x1,
        theta: est(&|r| &r.theta),
        theta1: est(&|r| &r.theta1),
        tau_tr: est(&|r| &r.tau_tr),
        tau_rot: est(&|r| &r.tau_rot),
        collisions,
        candidates: runs.iter().map(|r| r.candidates).sum(),
    })
}
