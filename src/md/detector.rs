//! Where MD stops being a homogeneous gas (derivations/md.md §5): energy of the coarse-grained
//! flow field against its value for independent particles (shear / vortex instability), and
//! the variance of coarse-grained counts against the homogeneous value (clustering).

use super::engine::Engine;
use crate::collision::Vec3;
use crate::model::Dimension;
use serde::Serialize;

/// Coarse-grained homogeneity measures at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Homogeneity {
    /// Excess flow-field energy over its homogeneous value, as a fraction of the translational
    /// kinetic energy (eq. 5.2); about 0 in a homogeneous gas.
    pub flow_fraction: f64,
    /// Standard deviation of `flow_fraction` for independent particles (eq. 5.3).
    pub flow_noise: f64,
    /// Variance over mean of the particle counts per coarse bin (eq. 5.4); about
    /// `(1-phi)^4/(1+2 phi)^2` (Carnahan-Starling S(0)) in a homogeneous gas.
    pub density_ratio: f64,
    /// Its standard deviation for a homogeneous gas, `sqrt(2/bins)`.
    pub density_noise: f64,
    /// Coarse bins per side.
    pub bins_per_side: usize,
}

/// Coarse bins per side: about 64 particles per bin, between 2 and 8 per side (spheres) or
/// 2 and 16 per side (disks, on a 2D grid: eq. 11.6).
pub fn bins_per_side(n: usize) -> usize {
    ((n as f64 / 64.0).cbrt().floor() as usize).clamp(2, 8)
}

/// [`bins_per_side`] in dimension `dim`.
pub fn bins_per_side_in(n: usize, dim: Dimension) -> usize {
    match dim {
        Dimension::Three => bins_per_side(n),
        Dimension::Two => ((n as f64 / 64.0).sqrt().floor() as usize).clamp(2, 16),
    }
}

/// Measure the coarse-grained flow and density fields (eqs. 5.1-5.4).
/// In tracer mode only the hosts make the fluid (md.md §9), so the tracers are not counted.
pub fn measure(e: &Engine) -> Homogeneity {
    let fluid = (0..e.len()).filter(|&i| e.in_fluid(i)).count();
    let dim = e.dimension();
    let g = bins_per_side_in(fluid, dim);
    // disks: a g x g grid in the plane (z = 0 is bin 0 along z), eq. 11.6
    let nb = if dim.is_three() { g * g * g } else { g * g };
    let mut mass = vec![0.0; nb];
    let mut mom = vec![Vec3::zeros(); nb];
    let mut count = vec![0u32; nb];
    let mut e_tr = 0.0;
    let scale = g as f64 / e.l;
    for i in (0..e.len()).filter(|&i| e.in_fluid(i)) {
        let r = e.position(i);
        let mut b = [0usize; 3];
        for d in 0..3 {
            let x = (r[d].rem_euclid(e.l) * scale).floor() as usize;
            b[d] = x.min(g - 1);
        }
        let k = b[0] + g * (b[1] + g * b[2]);
        let m = e.mass[e.p[i].species() as usize];
        mass[k] += m;
        mom[k] += e.p[i].v * m;
        count[k] += 1;
        e_tr += 0.5 * m * e.p[i].v.norm_squared();
    }
    let n = fluid as f64;
    let mut e_flow = 0.0;
    let mut filled = 0usize;
    for k in 0..nb {
        if count[k] > 0 {
            filled += 1;
            e_flow += 0.5 * mom[k].norm_squared() / mass[k];
        }
    }
    // homogeneous value: (d_t/2) T per filled bin, T = (2/d_t) E_tr / N  (eqs. 5.2, 11.6)
    let baseline = filled as f64 * e_tr / n;
    let flow_fraction = if e_tr > 0.0 {
        (e_flow - baseline) / e_tr
    } else {
        0.0
    };
    // sum over bins of (T/2) chi^2_{d_t}, relative to E_tr = N d_t T/2 (eqs. 5.3, 11.6)
    let flow_noise = (2.0 * filled as f64 / dim.d_t() as f64).sqrt() / n;
    let mean = n / nb as f64;
    let var = count
        .iter()
        .map(|&c| (c as f64 - mean).powi(2))
        .sum::<f64>()
        / nb as f64;
    Homogeneity {
        flow_fraction,
        flow_noise,
        density_ratio: var / mean,
        density_noise: (2.0 / nb as f64).sqrt(),
        bins_per_side: g,
    }
}

/// Thresholds of the detector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Largest tolerated flow fraction: `max(flow_threshold, 8 flow_noise)`.
    pub flow: f64,
    /// Largest tolerated density ratio: `max(density_threshold, 1 + 8 density_noise)`.
    pub density: f64,
}

impl Homogeneity {
    /// The thresholds applied to this measurement (eq. 5.5).
    pub fn limits(&self, flow_threshold: f64, density_threshold: f64) -> Limits {
        Limits {
            flow: flow_threshold.max(8.0 * self.flow_noise),
            density: density_threshold.max(1.0 + 8.0 * self.density_noise),
        }
    }

    /// 2 (disks) or 3 (spheres): the grid's dimension, from the bins' count and side.
    fn dims(&self) -> u32 {
        let g = self.bins_per_side as f64;
        let bins = 2.0 / (self.density_noise * self.density_noise);
        if (bins - g * g).abs() < (bins - g * g * g).abs() {
            2
        } else {
            3
        }
    }

    /// Why this state is not homogeneous, if it is not.
    pub fn violation(&self, flow_threshold: f64, density_threshold: f64) -> Option<String> {
        let lim = self.limits(flow_threshold, density_threshold);
        if self.flow_fraction > lim.flow {
            Some(format!(
                "shear/vortex instability: the coarse-grained flow field holds {:.1}% of the translational energy above its homogeneous value (limit {:.1}%, {}^{} bins); the box is too large for this inelasticity",
                100.0 * self.flow_fraction,
                100.0 * lim.flow,
                self.bins_per_side,
                self.dims()
            ))
        } else if self.density_ratio > lim.density {
            Some(format!(
                "clustering instability: coarse-grained density variance/mean = {:.2} (limit {:.2}, homogeneous about 1, {}^{} bins); the box is too large for this inelasticity",
                self.density_ratio, lim.density, self.bins_per_side, self.dims()
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ImpurityProblem;
    use rand::{RngExt, SeedableRng};
    use rand_distr::StandardNormal;

    const N: usize = 4096; // 4 bins per side

    /// An engine of N hosts in a box of edge 40 with the given positions and velocities (the
    /// detector reads nothing else).
    fn state(
        r: impl Fn(&mut rand_xoshiro::Xoshiro256PlusPlus) -> Vec3,
        flow: impl Fn(&Vec3) -> Vec3,
    ) -> Engine {
        let p = ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.0, 1.0).unwrap();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
        let g = |rng: &mut rand_xoshiro::Xoshiro256PlusPlus| -> f64 { rng.sample(StandardNormal) };
        let pos: Vec<Vec3> = (0..N).map(|_| r(&mut rng)).collect();
        let vel: Vec<Vec3> = pos
            .iter()
            .map(|x| Vec3::new(g(&mut rng), g(&mut rng), g(&mut rng)) + flow(x))
            .collect();
        let w = vec![Vec3::zeros(); N];
        Engine::new(&p, 40.0, 10, vec![0; N], pos, vel, w, Some(p.pair12), false)
    }

    fn uniform(rng: &mut rand_xoshiro::Xoshiro256PlusPlus) -> Vec3 {
        Vec3::new(
            rng.random::<f64>(),
            rng.random::<f64>(),
            rng.random::<f64>(),
        ) * 40.0
    }

    /// Poisson positions, Maxwellian velocities: flow fraction within 4 of its noise of 0,
    /// density variance/mean within 4 noise of 1 (Poisson), no violation.
    #[test]
    fn poisson_gas_is_homogeneous() {
        let h = measure(&state(uniform, |_| Vec3::zeros()));
        assert_eq!(h.bins_per_side, 4);
        assert!(h.flow_fraction.abs() < 4.0 * h.flow_noise, "{h:?}");
        assert!(
            (h.density_ratio - 1.0).abs() < 4.0 * h.density_noise,
            "{h:?}"
        );
        assert_eq!(h.violation(0.02, 2.0), None);
        let lim = h.limits(0.02, 2.0);
        assert_eq!(lim.flow, 0.02f64.max(8.0 * h.flow_noise));
        assert_eq!(lim.density, 2.0f64.max(1.0 + 8.0 * h.density_noise));
    }

    /// A shear flow u_x = U sin(2 pi y / L) with U = 1 (half the thermal speed squared per
    /// component) holds U^2/4 / (3/2 + U^2/4) = 14 % of the energy in the flow field, less the
    /// coarse-graining loss: the shear branch fires.
    #[test]
    fn shear_flow_is_caught() {
        let tau = std::f64::consts::TAU;
        let h = measure(&state(uniform, |x| {
            Vec3::new((tau * x.y / 40.0).sin(), 0.0, 0.0)
        }));
        assert!(h.flow_fraction > 0.05, "{h:?}");
        let why = h.violation(0.02, 2.0).expect("shear must be flagged");
        assert!(why.starts_with("shear/vortex instability"), "{why}");
    }

    /// All particles in a slab a quarter of the box thick: counts per bin are 4 times the mean
    /// in a quarter of the bins and 0 elsewhere (variance/mean ~ 3 N/bins): clustering fires.
    #[test]
    fn slab_cluster_is_caught() {
        let h = measure(&state(
            |rng| {
                Vec3::new(
                    rng.random::<f64>() * 10.0,
                    rng.random::<f64>() * 40.0,
                    rng.random::<f64>() * 40.0,
                )
            },
            |_| Vec3::zeros(),
        ));
        assert!(h.density_ratio > 10.0, "{h:?}");
        let why = h.violation(0.02, 2.0).expect("cluster must be flagged");
        assert!(why.starts_with("clustering instability"), "{why}");
    }
}
