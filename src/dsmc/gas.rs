//! Particle state of one replica: velocities and spins of hosts and tracers (struct of arrays),
//! Maxwellian initial state, drift removal and the common rescaling of the scaled HCS
//! (derivations/dsmc.md §3).

use super::rng::FastRng;
use super::settings::InitialState;
use crate::collision::Vec3;
use crate::model::{Dimension, Species};

/// Velocities and spins of one species, with the running bound on speeds (eq. 2.3).
#[derive(Debug, Clone, Default)]
pub struct Particles {
    /// Translational velocities.
    pub v: Vec<Vec3>,
    /// Angular velocities.
    pub omega: Vec<Vec3>,
    /// An upper bound on `max_k |v_k|^2`, exact after every [`Particles::refresh_bound`] and
    /// raised after every collision that produces a faster particle.
    pub vmax2: f64,
}

impl Particles {
    /// `n` Maxwellian particles with `T^tr = t_tr`, `T^rot = t_rot` (before any correction) in
    /// dimension `dim`: disks (dsmc.md eq. 9.4) draw `v_x, v_y, omega_z` particle by particle
    /// (`v_z = omega_x = omega_y = 0` exactly), spheres all six components.
    fn maxwellian(
        dim: Dimension,
        n: usize,
        sp: &Species,
        t_tr: f64,
        t_rot: f64,
        rng: &mut FastRng,
    ) -> Self {
        let (v, omega) = match dim {
            Dimension::Three => crate::observe::maxwellian::sample(
                n,
                sp.mass,
                sp.inertia(),
                t_tr,
                t_rot,
                &mut || rng.standard_normal(),
            ),
            Dimension::Two => {
                let (sv, sw) = ((t_tr / sp.mass).sqrt(), (t_rot / sp.inertia()).sqrt());
                (0..n)
                    .map(|_| {
                        let (x, y) = (rng.standard_normal(), rng.standard_normal());
                        let z = rng.standard_normal();
                        (Vec3::new(sv * x, sv * y, 0.0), Vec3::new(0.0, 0.0, sw * z))
                    })
                    .unzip()
            }
        };
        Particles {
            v,
            omega,
            vmax2: 0.0,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.v.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.v.is_empty()
    }

    /// Mean velocity.
    pub fn mean_velocity(&self) -> Vec3 {
        if self.v.is_empty() {
            return Vec3::zeros();
        }
        self.v.iter().sum::<Vec3>() / self.v.len() as f64
    }

    /// `<v^2>` and `<omega^2>` (about zero velocity).
    pub fn mean_squares(&self) -> (f64, f64) {
        let n = self.v.len().max(1) as f64;
        (
            self.v.iter().map(|x| x.norm_squared()).sum::<f64>() / n,
            self.omega.iter().map(|x| x.norm_squared()).sum::<f64>() / n,
        )
    }

    /// Recompute the exact speed bound `vmax2 = max |v_k|^2`.
    pub fn refresh_bound(&mut self) {
        self.vmax2 = self.v.iter().map(|x| x.norm_squared()).fold(0.0, f64::max);
    }

    /// Multiply translational velocities by `a` and spins by `b`.
    fn scale(&mut self, a: f64, b: f64) {
        self.v.iter_mut().for_each(|x| *x *= a);
        self.omega.iter_mut().for_each(|x| *x *= b);
    }

    /// Subtract `u` from every translational velocity (a Galilean shift).
    fn shift(&mut self, u: &Vec3) {
        self.v.iter_mut().for_each(|x| *x -= u);
    }

    /// Drift removed (when `remove_drift`), then scaled to exactly `T^tr = t_tr`,
    /// `T^rot = t_rot` (eq. 3.1; `T^tr = m <v^2>/d_t`, `T^rot = I <omega^2>/d_r`), speed bound
    /// exact.
    fn normalised(
        mut self,
        dim: Dimension,
        sp: &Species,
        t_tr: f64,
        t_rot: f64,
        remove_drift: bool,
    ) -> Self {
        let (d_t, d_r) = (dim.d_t() as f64, dim.d_r() as f64);
        if remove_drift {
            let u = self.mean_velocity();
            self.shift(&u);
        }
        let (v2, w2) = self.mean_squares();
        let a = if v2 > 0.0 {
            (d_t * t_tr / (sp.mass * v2)).sqrt()
        } else {
            1.0
        };
        let b = if w2 > 0.0 {
            (d_r * t_rot / (sp.inertia() * w2)).sqrt()
        } else {
            1.0
        };
        self.scale(a, b);
        self.refresh_bound();
        self
    }
}

/// Hosts and tracers of one replica.
#[derive(Debug, Clone)]
pub struct Gas {
    /// Host particles (species 2).
    pub host: Particles,
    /// Tracer impurities (species 1), or the back-reacting species 1 of a mixture.
    pub impurity: Particles,
    /// Further tracer species sharing the host (dsmc.md eq. 8.4), empty in the tracer limit.
    pub others: Vec<Particles>,
    /// Cumulative ln of the rescaling factor applied so far.
    pub ln_scale: f64,
    /// Disks or spheres (`T2tr = m2 <v^2>/d_t` in [`Gas::rescale`]).
    pub dimension: Dimension,
}

impl Gas {
    /// Maxwellian hosts and tracers at the ratios `init`, normalised exactly (eq. 3.1): zero
    /// host momentum (when `remove_drift`), `T2tr = 1`, `T2rot = theta`, `T1tr = tau_tr`,
    /// `T1rot = tau_rot theta`; disks in the plane z = 0 (dsmc.md eq. 9.4).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        dim: Dimension,
        host: &Species,
        impurity: &Species,
        n2: usize,
        n1: usize,
        init: &InitialState,
        remove_drift: bool,
        rng: &mut FastRng,
    ) -> Self {
        let h = Particles::maxwellian(dim, n2, host, 1.0, init.theta, rng);
        let imp = Particles::maxwellian(
            dim,
            n1,
            impurity,
            init.tau_tr,
            init.tau_rot * init.theta,
            rng,
        );
        Gas {
            host: h.normalised(dim, host, 1.0, init.theta, remove_drift),
            impurity: imp.normalised(
                dim,
                impurity,
                init.tau_tr,
                init.tau_rot * init.theta,
                remove_drift,
            ),
            others: Vec::new(),
            ln_scale: 0.0,
            dimension: dim,
        }
    }

    /// Add a further tracer species of `n` particles at the ratios `init` (its `tau_tr`,
    /// `tau_rot` against the host's `theta`), drawn after every species before it (eq. 8.4).
    pub fn add_species(
        &mut self,
        sp: &Species,
        n: usize,
        theta: f64,
        init: &InitialState,
        remove_drift: bool,
        rng: &mut FastRng,
    ) {
        let (t_tr, t_rot) = (init.tau_tr, init.tau_rot * theta);
        let dim = self.dimension;
        let p = Particles::maxwellian(dim, n, sp, t_tr, t_rot, rng);
        self.others
            .push(p.normalised(dim, sp, t_tr, t_rot, remove_drift));
    }

    /// Every species besides the host: the first, then the others (eq. 8.4).
    pub fn species(&self) -> impl Iterator<Item = &Particles> {
        std::iter::once(&self.impurity).chain(self.others.iter())
    }

    /// The scaled-HCS correction (eqs. 3.2-3.3): subtract the host's mean velocity `u` from
    /// every particle (when `remove_drift`), then multiply every velocity and spin of every
    /// species by the one factor `lambda = 1/sqrt(T2tr)` (T2tr of the shifted hosts), restoring
    /// `T2tr = 1`. Two passes over the hosts, one over the tracers; refreshes the speed bounds.
    /// With a back-reacting species 1 of mass `coupled_mass` (the mixture, eq. 8.3), `u` is the
    /// mixture's centre-of-mass velocity instead: the host alone does not conserve momentum.
    /// Returns `(lambda, T2tr after the correction)` (1 up to rounding).
    pub fn rescale(
        &mut self,
        host_mass: f64,
        coupled_mass: Option<f64>,
        remove_drift: bool,
    ) -> (f64, f64) {
        let n2 = self.host.v.len().max(1) as f64;
        let d_t = self.dimension.d_t() as f64;
        let (mut sum, mut sum2) = (Vec3::zeros(), 0.0);
        for x in &self.host.v {
            sum += x;
            sum2 += x.norm_squared();
        }
        let (u, t2) = match coupled_mass {
            None => {
                let u = if remove_drift {
                    sum / n2
                } else {
                    Vec3::zeros()
                };
                (u, host_mass * (sum2 / n2 - u.norm_squared()) / d_t)
            }
            Some(m1) => {
                let n1 = self.impurity.v.len() as f64;
                let p1: Vec3 = self.impurity.v.iter().sum();
                let u = if remove_drift {
                    (sum * host_mass + p1 * m1) / (n2 * host_mass + n1 * m1)
                } else {
                    Vec3::zeros()
                };
                let mean = sum / n2;
                let t = host_mass * (sum2 / n2 - 2.0 * u.dot(&mean) + u.norm_squared()) / d_t;
                (u, t)
            }
        };
        let lambda = if t2 > 0.0 && t2.is_finite() {
            1.0 / t2.sqrt()
        } else {
            1.0
        };
        let fix = |p: &mut Particles| {
            let mut vmax2 = 0.0f64;
            let mut s2 = 0.0;
            for x in p.v.iter_mut() {
                *x = (*x - u) * lambda;
                let q = x.norm_squared();
                vmax2 = vmax2.max(q);
                s2 += q;
            }
            p.omega.iter_mut().for_each(|x| *x *= lambda);
            p.vmax2 = vmax2;
            s2
        };
        let s2 = fix(&mut self.host);
        fix(&mut self.impurity);
        self.others.iter_mut().for_each(|p| {
            fix(p);
        });
        self.ln_scale += lambda.ln();
        (lambda, host_mass * s2 / n2 / d_t)
    }
}
