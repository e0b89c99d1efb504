//! Partial temperatures and velocity cumulants of one species (derivations/observables.md §1).
//!
//! `T^tr = m <V^2>/3`, `T^rot = I <omega^2>/3` (V peculiar velocity);
//! `a20 = (3/5) <V^4>/<V^2>^2 - 1`, `a02 = (3/5) <omega^4>/<omega^2>^2 - 1`,
//! `a11 = <V^2 omega^2>/(<V^2><omega^2>) - 1`, all zero for a Maxwellian (eqs. 1.1-1.5);
//! `b = (9/5)[<(V.omega)^2> - <V^2 omega^2>/3]/(<V^2><omega^2>)` (eq. 1.6), zero for any
//! isotropic product distribution.
//!
//! Disks (d_t = 2, d_r = 1, conventions.md): `T^tr = m <V^2>/2`, `T^rot = I <omega^2>`,
//! `a20 = (1/2) <V^4>/<V^2>^2 - 1`, `a02 = (1/3) <omega^4>/<omega^2>^2 - 1`, `a11` as for spheres,
//! `b = 0` identically (V . omega = 0): eqs. 1.1-1.6 with d_t/(d_t + 2), d_r/(d_r + 2) (eq. 1.7).

use crate::collision::{F64x2, Lane, Vec3, V3};
use crate::model::Dimension;
use serde::Serialize;

/// Velocity cumulants of one species.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Cumulants {
    /// Kurtosis-type cumulant of the translational velocity.
    pub a20: f64,
    /// Kurtosis-type cumulant of the angular velocity.
    pub a02: f64,
    /// Translational-rotational correlation.
    pub a11: f64,
    /// Spin-velocity orientation correlation (eq. 1.6).
    pub b: f64,
}

/// Temperatures and cumulants of one species at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SpeciesMoments {
    /// Number of particles.
    pub n: usize,
    /// T^tr.
    pub t_tr: f64,
    /// T^rot.
    pub t_rot: f64,
    /// Cumulants.
    pub cumulants: Cumulants,
}

impl SpeciesMoments {
    /// Moments of particles of mass `mass` and moment of inertia `inertia`; velocities are
    /// taken relative to the flow velocity `u` (zero in a scaled HCS with zero momentum).
    pub fn measure(mass: f64, inertia: f64, v: &[Vec3], omega: &[Vec3], u: &Vec3) -> Self {
        Self::measure_with_max(mass, inertia, v, omega, u).0
    }

    /// [`SpeciesMoments::measure`], and in the same pass `max_k |v_k - u|^2` (0 for no
    /// particles): DSMC's speed bound (derivations/dsmc.md eq. 2.3) at no extra pass.
    pub fn measure_with_max(
        mass: f64,
        inertia: f64,
        v: &[Vec3],
        omega: &[Vec3],
        u: &Vec3,
    ) -> (Self, f64) {
        Self::measure_with_max_in(Dimension::Three, mass, inertia, v, omega, u)
    }

    /// [`SpeciesMoments::measure`] in dimension `dim` (disks: eq. 1.7).
    pub fn measure_in(
        dim: Dimension,
        mass: f64,
        inertia: f64,
        v: &[Vec3],
        omega: &[Vec3],
        u: &Vec3,
    ) -> Self {
        Self::measure_with_max_in(dim, mass, inertia, v, omega, u).0
    }

    /// [`SpeciesMoments::measure_with_max`] in dimension `dim` (disks: eq. 1.7; the sums are
    /// the same, only their normalisation follows the dimension).
    pub fn measure_with_max_in(
        dim: Dimension,
        mass: f64,
        inertia: f64,
        v: &[Vec3],
        omega: &[Vec3],
        u: &Vec3,
    ) -> (Self, f64) {
        debug_assert_eq!(v.len(), omega.len());
        let n = v.len();
        if n == 0 {
            return (SpeciesMoments::default(), 0.0);
        }
        // two particles per step, one in each lane (the even- and odd-indexed partial sums
        // are added at the end)
        let z = F64x2::splat(0.0);
        let (mut s2, mut s4, mut w2, mut w4, mut sw, mut mx) = (z, z, z, z, z, z);
        let mut dd = z; // (V.omega)^2
        let uu = V3::pack(u, u);
        let (vp, wp) = (v.chunks_exact(2), omega.chunks_exact(2));
        let (vr, wr) = (vp.remainder(), wp.remainder());
        for (a, b) in vp.zip(wp) {
            let c = V3::pack(&a[0], &a[1]) - uu;
            let o = V3::pack(&b[0], &b[1]);
            let (c2, o2, co) = (c.norm_squared(), o.norm_squared(), c.dot(&o));
            dd = dd + co * co;
            mx = mx.max(c2);
            s2 = s2 + c2;
            s4 = s4 + c2 * c2;
            w2 = w2 + o2;
            w4 = w4 + o2 * o2;
            sw = sw + c2 * o2;
        }
        let lanes = |x: F64x2| {
            let a = x.to_array();
            a[0] + a[1]
        };
        let (mut s2, mut s4, mut w2, mut w4, mut sw, mut dd) = (
            lanes(s2),
            lanes(s4),
            lanes(w2),
            lanes(w4),
            lanes(sw),
            lanes(dd),
        );
        let m = mx.to_array();
        let mut c2max = if m[0] > m[1] { m[0] } else { m[1] };
        for (vi, wi) in vr.iter().zip(wr) {
            let c = vi - u;
            let (c2, o2, co) = (c.norm_squared(), wi.norm_squared(), c.dot(wi));
            dd += co * co;
            c2max = if c2 > c2max { c2 } else { c2max };
            s2 += c2;
            s4 += c2 * c2;
            w2 += o2;
            w4 += o2 * o2;
            sw += c2 * o2;
        }
        let nf = n as f64;
        let (s2, s4, w2, w4, sw, dd) = (s2 / nf, s4 / nf, w2 / nf, w4 / nf, sw / nf, dd / nf);
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den - 1.0 } else { 0.0 };
        let moments = match dim {
            Dimension::Three => SpeciesMoments {
                n,
                t_tr: mass * s2 / 3.0,
                t_rot: inertia * w2 / 3.0,
                cumulants: Cumulants {
                    a20: ratio(0.6 * s4, s2 * s2),
                    a02: ratio(0.6 * w4, w2 * w2),
                    a11: ratio(sw, s2 * w2),
                    b: if s2 * w2 > 0.0 {
                        1.8 * (dd - sw / 3.0) / (s2 * w2)
                    } else {
                        0.0
                    },
                },
            },
            // eq. 1.7: d_t/(d_t + 2) = 1/2, d_r/(d_r + 2) = 1/3; no orientation for disks
            Dimension::Two => SpeciesMoments {
                n,
                t_tr: mass * s2 / 2.0,
                t_rot: inertia * w2,
                cumulants: Cumulants {
                    a20: ratio(0.5 * s4, s2 * s2),
                    a02: ratio(w4 / 3.0, w2 * w2),
                    a11: ratio(sw, s2 * w2),
                    b: 0.0,
                },
            },
        };
        (moments, c2max)
    }
}

/// One sample of a scaled-HCS time series.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Observation {
    /// Time in collisions per host particle (conventions.md: host-host collisions / (N2/2)).
    pub time: f64,
    /// Host moments.
    pub host: SpeciesMoments,
    /// Impurity moments (n = 0 when there are no impurities).
    pub impurity: SpeciesMoments,
    /// Cumulative velocity rescaling factor applied so far (ln of it): the unscaled host
    /// temperature is `host.t_tr * exp(-2 * ln_scale)`; its slope gives the cooling rate.
    pub ln_scale: f64,
}

impl Observation {
    /// theta = T2rot/T2tr.
    pub fn theta(&self) -> f64 {
        self.host.t_rot / self.host.t_tr
    }
    /// tau_tr = T1tr/T2tr.
    pub fn tau_tr(&self) -> f64 {
        self.impurity.t_tr / self.host.t_tr
    }
    /// tau_rot = T1rot/T2rot.
    pub fn tau_rot(&self) -> f64 {
        self.impurity.t_rot / self.host.t_rot
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    type Rng = rand_xoshiro::Xoshiro256PlusPlus;

    /// The three ratios are the ones their names say (conventions.md): theta = T2rot/T2tr,
    /// tau_tr = T1tr/T2tr, tau_rot = T1rot/T2rot, at temperatures chosen so that each ratio
    /// differs from the product and the swapped ratio.
    #[test]
    fn ratios_are_the_named_temperature_ratios() {
        let m = |t_tr, t_rot| SpeciesMoments {
            t_tr,
            t_rot,
            ..Default::default()
        };
        let o = Observation {
            host: m(2.0, 0.5),
            impurity: m(3.0, 4.0),
            ..Default::default()
        };
        assert_eq!(o.theta(), 0.25);
        assert_eq!(o.tau_tr(), 1.5);
        assert_eq!(o.tau_rot(), 8.0);
    }

    fn gauss(rng: &mut Rng, s: f64) -> Vec3 {
        let mut g = || {
            let z: f64 = StandardNormal.sample(rng);
            s * z
        };
        Vec3::new(g(), g(), g())
    }

    /// `K` batches of `n` particles from `draw`; mean and standard error of each cumulant over
    /// the batches (the tolerance of every check below is 4 of these standard errors).
    fn batches(
        k: usize,
        n: usize,
        seed: u64,
        draw: impl Fn(&mut Rng) -> (Vec3, Vec3),
    ) -> [(f64, f64); 4] {
        batches_in(Dimension::Three, k, n, seed, draw)
    }

    fn batches_in(
        dim: Dimension,
        k: usize,
        n: usize,
        seed: u64,
        draw: impl Fn(&mut Rng) -> (Vec3, Vec3),
    ) -> [(f64, f64); 4] {
        let mut rng = Rng::seed_from_u64(seed);
        let mut vals: Vec<[f64; 4]> = Vec::new();
        for _ in 0..k {
            let (v, w): (Vec<Vec3>, Vec<Vec3>) = (0..n).map(|_| draw(&mut rng)).unzip();
            let c = SpeciesMoments::measure_in(dim, 1.0, 1.0, &v, &w, &Vec3::zeros()).cumulants;
            vals.push([c.a20, c.a02, c.a11, c.b]);
        }
        let kf = k as f64;
        std::array::from_fn(|j| {
            let m = vals.iter().map(|x| x[j]).sum::<f64>() / kf;
            let var = vals.iter().map(|x| (x[j] - m).powi(2)).sum::<f64>() / (kf - 1.0);
            (m, (var / kf).sqrt())
        })
    }

    fn check(name: &str, (m, se): (f64, f64), truth: f64) {
        assert!(
            (m - truth).abs() < 4.0 * se,
            "{name} = {m} +- {se}, expected {truth}"
        );
    }

    /// Sampled Maxwellians: all four cumulants vanish within 4 sigma.
    #[test]
    fn cumulants_of_sampled_maxwellians_vanish() {
        let c = batches(20, 20_000, 1, |r| (gauss(r, 1.3), gauss(r, 0.7)));
        for (j, name) in ["a20", "a02", "a11", "b"].iter().enumerate() {
            check(name, c[j], 0.0);
        }
    }

    /// Known corrections. (i) Velocity and spin each Gaussian with a random variance, 1 or 3
    /// with probability 1/2, independently: a20 = a02 = <s^4>/<s^2>^2 - 1 = 5/4 - 1 = 1/4,
    /// a11 = b = 0. (ii) omega = V + eta, V and eta independent unit Gaussians:
    /// <(V.omega)^2> = 15 + 3, <V^2 omega^2> = 15 + 9, <V^2> = 3, <omega^2> = 6, so
    /// a11 = 24/18 - 1 = 1/3, b = (9/5)(18 - 8)/18 = 1, a20 = a02 = 0 (eq. 1.6 and
    /// observables.md §1). A 2 % error in any normalisation exceeds 4 sigma here
    /// (sigma ~ 0.002-0.003).
    #[test]
    fn cumulants_of_distributions_with_known_corrections() {
        let mixed = |r: &mut Rng| {
            let s = |r: &mut Rng| {
                let u: f64 = rand::RngExt::random(r);
                if u < 0.5 {
                    1.0
                } else {
                    3f64.sqrt()
                }
            };
            let (a, b) = (s(r), s(r));
            (gauss(r, a), gauss(r, b))
        };
        let c = batches(20, 50_000, 2, mixed);
        check("a20", c[0], 0.25);
        check("a02", c[1], 0.25);
        check("a11", c[2], 0.0);
        check("b", c[3], 0.0);
        let aligned = |r: &mut Rng| {
            let v = gauss(r, 1.0);
            let w = v + gauss(r, 1.0);
            (v, w)
        };
        let c = batches(20, 50_000, 3, aligned);
        check("a20", c[0], 0.0);
        check("a02", c[1], 0.0);
        check("a11", c[2], 1.0 / 3.0);
        check("b", c[3], 1.0);
        assert!(
            c[3].1 < 0.005 && c[2].1 < 0.005,
            "too noisy for a 2 % check: {c:?}"
        );
    }

    /// Disks (eq. 1.7): v in the plane, omega along z. Gaussians give zero cumulants and
    /// T^tr = m s^2, T^rot = I s^2 (per degree of freedom); a Gaussian of random variance (1 or
    /// 3, probability 1/2) gives a20 = a02 = <s^4>/<s^2>^2 - 1 = 1/4 in every dimension. With the
    /// 3D normalisation (3/5 instead of 1/2 and 1/3) a20 would read 0.5 and a02 2.75, and T^tr
    /// would be 2/3 of its value: each check is 4 standard errors (~0.003) wide.
    #[test]
    fn disk_moments_use_the_two_dimensional_normalisation() {
        let plane = |r: &mut Rng, s: f64| {
            let g = gauss(r, s);
            (Vec3::new(g.x, g.y, 0.0), Vec3::new(0.0, 0.0, g.z))
        };
        let c = batches_in(Dimension::Two, 20, 20_000, 5, |r| {
            let (v, _) = plane(r, 1.3);
            let (_, w) = plane(r, 0.7);
            (v, w)
        });
        for (j, name) in ["a20", "a02", "a11"].iter().enumerate() {
            check(name, c[j], 0.0);
        }
        assert_eq!(c[3], (0.0, 0.0), "b vanishes identically for disks");
        let mixed = |r: &mut Rng| {
            let s = |r: &mut Rng| {
                let u: f64 = rand::RngExt::random(r);
                if u < 0.5 {
                    1.0
                } else {
                    3f64.sqrt()
                }
            };
            let (a, b) = (s(r), s(r));
            (plane(r, a).0, plane(r, b).1)
        };
        let c = batches_in(Dimension::Two, 20, 50_000, 6, mixed);
        check("a20", c[0], 0.25);
        check("a02", c[1], 0.25);
        check("a11", c[2], 0.0);
        let mut rng = Rng::seed_from_u64(7);
        let (v, w): (Vec<Vec3>, Vec<Vec3>) = (0..200_000).map(|_| plane(&mut rng, 1.5)).unzip();
        let m = SpeciesMoments::measure_in(Dimension::Two, 2.0, 0.5, &v, &w, &Vec3::zeros());
        // <v^2> = 2 s^2, <omega^2> = s^2: T^tr = m s^2 = 4.5, T^rot = I s^2 = 1.125 (rel. s.e. 0.3 %)
        assert!((m.t_tr / 4.5 - 1.0).abs() < 0.01, "{}", m.t_tr);
        assert!((m.t_rot / 1.125 - 1.0).abs() < 0.013, "{}", m.t_rot);
    }

    /// The two-lane loop and its odd tail against a plain loop, for even and odd counts.
    #[test]
    fn measure_with_max_matches_a_plain_loop() {
        let mut rng = Rng::seed_from_u64(4);
        let u = Vec3::new(0.1, -0.2, 0.3);
        for n in [1usize, 2, 3, 7, 10] {
            let v: Vec<Vec3> = (0..n).map(|_| gauss(&mut rng, 1.0)).collect();
            let w: Vec<Vec3> = (0..n).map(|_| gauss(&mut rng, 2.0)).collect();
            let (m, mx) = SpeciesMoments::measure_with_max(2.0, 0.5, &v, &w, &u);
            let nf = n as f64;
            let (mut s2, mut s4, mut w2, mut w4, mut sw, mut dd, mut big) =
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0f64);
            for (vi, wi) in v.iter().zip(&w) {
                let c = vi - u;
                let (c2, o2) = (c.norm_squared(), wi.norm_squared());
                s2 += c2 / nf;
                s4 += c2 * c2 / nf;
                w2 += o2 / nf;
                w4 += o2 * o2 / nf;
                sw += c2 * o2 / nf;
                dd += c.dot(wi).powi(2) / nf;
                big = big.max(c2);
            }
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
            assert_eq!(m.n, n);
            assert_eq!(mx, big);
            assert!(close(m.t_tr, 2.0 * s2 / 3.0) && close(m.t_rot, 0.5 * w2 / 3.0));
            assert!(close(m.cumulants.a20, 0.6 * s4 / (s2 * s2) - 1.0), "n {n}");
            assert!(close(m.cumulants.a02, 0.6 * w4 / (w2 * w2) - 1.0));
            assert!(close(m.cumulants.a11, sw / (s2 * w2) - 1.0));
            assert!(close(m.cumulants.b, 1.8 * (dd - sw / 3.0) / (s2 * w2)));
        }
        let (m, mx) = SpeciesMoments::measure_with_max(1.0, 1.0, &[], &[], &u);
        assert_eq!((m, mx), (SpeciesMoments::default(), 0.0));
    }
}
