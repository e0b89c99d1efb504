//! The Maxwellian initial state shared by the simulators (derivations/dsmc.md eq. 3.1,
//! md.md): velocities and spins of one species drawn from Maxwellians at `T^tr`, `T^rot`,
//! from any standard-normal source (each simulator keeps its own random stream).

use crate::collision::Vec3;

/// The Maxwellian of one species at `T^tr`, `T^rot`: every velocity component
/// `sqrt(T^tr/m) N(0, 1)`, every spin component `sqrt(T^rot/I) N(0, 1)` (dsmc.md eq. 3.1,
/// md.md eq. 1.2). The one place both simulators draw initial velocities and spins; the
/// callers choose the order of the draws (which fixes their trajectories), not the law.
#[derive(Debug, Clone, Copy)]
pub struct Maxwellian {
    /// `sqrt(T^tr / m)`.
    sv: f64,
    /// `sqrt(T^rot / I)`.
    sw: f64,
}

impl Maxwellian {
    /// The Maxwellian of particles of mass `mass` and moment of inertia `inertia`.
    pub fn new(mass: f64, inertia: f64, t_tr: f64, t_rot: f64) -> Self {
        Maxwellian {
            sv: (t_tr / mass).sqrt(),
            sw: (t_rot / inertia).sqrt(),
        }
    }

    /// One velocity: three standard normals (x, y, z), scaled.
    #[inline]
    pub fn velocity(&self, normal: &mut impl FnMut() -> f64) -> Vec3 {
        gauss(self.sv, normal)
    }

    /// One spin: three standard normals (x, y, z), scaled.
    #[inline]
    pub fn spin(&self, normal: &mut impl FnMut() -> f64) -> Vec3 {
        gauss(self.sw, normal)
    }

    /// One particle: its velocity, then its spin (six draws).
    #[inline]
    pub fn particle(&self, normal: &mut impl FnMut() -> f64) -> (Vec3, Vec3) {
        let v = self.velocity(normal);
        (v, self.spin(normal))
    }
}

#[inline]
fn gauss(s: f64, normal: &mut impl FnMut() -> f64) -> Vec3 {
    let (x, y, z) = (normal(), normal(), normal());
    Vec3::new(s * x, s * y, s * z)
}

/// `n` particles of mass `mass` and moment of inertia `inertia`, drawn particle by particle
/// ([`Maxwellian::particle`]: the three velocity components, then the three spin components),
/// before any exact normalisation, which the caller does.
pub fn sample(
    n: usize,
    mass: f64,
    inertia: f64,
    t_tr: f64,
    t_rot: f64,
    normal: &mut impl FnMut() -> f64,
) -> (Vec<Vec3>, Vec<Vec3>) {
    let m = Maxwellian::new(mass, inertia, t_tr, t_rot);
    (0..n).map(|_| m.particle(normal)).unzip()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    /// Temperatures within 4 sigma: `T^tr` of n particles has relative sd sqrt(2/(3n)).
    #[test]
    fn sampled_temperatures_are_right() {
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
        let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
        let n = 30_000;
        let (v, w) = sample(n, 2.0, 0.3, 1.5, 0.7, &mut normal);
        let m = crate::observe::SpeciesMoments::measure(2.0, 0.3, &v, &w, &Vec3::zeros());
        let tol = 4.0 * (2.0 / (3.0 * n as f64)).sqrt();
        assert!((m.t_tr / 1.5 - 1.0).abs() < tol, "{}", m.t_tr);
        assert!((m.t_rot / 0.7 - 1.0).abs() < tol, "{}", m.t_rot);
    }
}
