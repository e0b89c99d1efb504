//! Start configuration (derivations/md.md §1): box edge from the volume fraction (eq. 1.1),
//! spheres on randomly chosen sites of an fcc lattice (non-overlapping by construction),
//! Maxwellian velocities and spins at T = 1, zero total momentum (eq. 1.2). Disks (md.md §11):
//! a square box from the area fraction (eq. 11.1), sites of a square lattice in the plane
//! z = 0, velocities (v_x, v_y, 0) and spins (0, 0, omega_z) (eq. 11.2).

use super::engine::{Engine, HOST, IMPURITY};
use super::{ImpurityMode, Initial, MdSettings};
use crate::collision::Vec3;
use crate::model::{Dimension, ImpurityProblem};
use crate::observe::maxwellian::Maxwellian;
use crate::{Error, Result};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::PI;

/// Box edge L for N2 hosts and N1 impurities at volume fraction phi (eq. 1.1; disks: the area
/// fraction phi = N pi sigma^2 / (4 L^2), eq. 11.1); tracers take no volume (md.md eq. 9.5).
pub fn box_length(problem: &ImpurityProblem, s: &MdSettings) -> f64 {
    let n1 = match s.impurity_mode {
        ImpurityMode::Tracer => 0.0,
        ImpurityMode::Mixture => s.impurities as f64,
    };
    let (s2, s1) = (problem.host.sigma, problem.impurity.sigma);
    let (n2, dim) = (s.hosts as f64, problem.dimension);
    match dim {
        Dimension::Three => {
            let vol = PI / 6.0 * (n2 * s2.powi(3) + n1 * s1.powi(3));
            (vol / s.packing).cbrt()
        }
        Dimension::Two => {
            let area = PI / 4.0 * (n2 * s2 * s2 + n1 * s1 * s1);
            (area / s.packing).sqrt()
        }
    }
}

/// Number density of the fluid, N / L^d_t.
pub fn number_density(fluid: f64, l: f64, dim: Dimension) -> f64 {
    match dim {
        Dimension::Three => fluid / (l * l * l),
        Dimension::Two => fluid / (l * l),
    }
}

/// Host mean free path of an ideal gas of unit-diameter particles at number density `n`:
/// `1/(sqrt 2 pi n)` for spheres, `1/(2 sqrt 2 n)` for disks (eq. 11.4).
pub fn mean_free_path(n: f64, dim: Dimension) -> f64 {
    match dim {
        Dimension::Three => 1.0 / (std::f64::consts::SQRT_2 * PI * n),
        Dimension::Two => 1.0 / (2.0 * std::f64::consts::SQRT_2 * n),
    }
}

/// Largest diameter of an interacting pair: the cell edge must be at least this (eq. 3.1).
pub fn max_contact(problem: &ImpurityProblem, s: &MdSettings) -> f64 {
    let (s1, s2) = (problem.impurity.sigma, problem.host.sigma);
    let mut d = s2;
    if s.impurities > 0 {
        d = d.max(0.5 * (s1 + s2));
        let pairs11 = s.impurity_mode == ImpurityMode::Mixture && !s.no_impurity_collisions;
        if pairs11 && s.impurities > 1 {
            d = d.max(s1);
        }
    }
    d
}

/// Largest tolerated cell crossings per collision (eq. 3.4): above it a run would spend its
/// time flying across an almost empty box.
pub const MAX_CROSSINGS_PER_COLLISION: f64 = 1e4;

/// A cell crossing's fixed cost (slab indices and occupancy, two list moves, the calendar
/// walks, the crossing time) in units of one pair check of the cells it opens (eq. 3.4b):
/// ~530 against ~120 instructions, the per-line counts of md.md §8.4.
pub const CROSSING_COST_IN_PAIR_CHECKS: f64 = 4.5;

/// `(d, c_d)` of eq. 3.4b: the dimension and `c_d = d <|v_x|>/|v|`, the cell faces a unit of
/// path crosses per cell edge (3/2 for spheres, 4/pi for disks).
fn crossing_geometry(dim: Dimension) -> (i32, f64) {
    match dim {
        Dimension::Three => (3, 1.5),
        Dimension::Two => (2, 4.0 / PI),
    }
}

/// The cell edge `w` at which a collision's cost is least in a gas of `n` partners per
/// unit volume (area) and host mean free path `lambda` (eq. 3.4b): the root of
/// `3^(d-1) n w^d [(d - 1) + 3 d w / (c_d lambda)] = r`, `r` =
/// [`CROSSING_COST_IN_PAIR_CHECKS`], `c_d = d <|v_x|>/|v|` (3/2 for spheres, 4/pi for disks).
/// The left side grows with `w`, so the root is found by bisection in `ln w`.
pub fn balanced_edge(n: f64, lambda: f64, dim: Dimension) -> f64 {
    let (d, c_d) = crossing_geometry(dim);
    let lhs = |w: f64| {
        3f64.powi(d - 1) * n * w.powi(d) * ((d - 1) as f64 + 3.0 * d as f64 * w / (c_d * lambda))
    };
    let (mut lo, mut hi) = (1e-6f64, 1e9f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if lhs(mid) < CROSSING_COST_IN_PAIR_CHECKS {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo < 1.0 + 1e-12 {
            break;
        }
    }
    (lo * hi).sqrt()
}

/// Cells per side (eqs. 3.1, 3.4, 3.4b): the edge is the largest of `cell_factor` host
/// diameters, the largest contact diameter `contact` (two touching particles in the same or
/// adjacent cells) and the edge of least cost [`balanced_edge`] at the fluid's density (eq.
/// 3.4b: the hosts in tracer mode, whose trajectory must not depend on how many tracers ride
/// along, md.md §9.9; everyone in a mixture), so that a dilute gas pays neither ~lambda/sigma
/// crossings per collision nor a slab crowded with pair checks; shrunk towards one contact
/// diameter when the box is small; at least 3 cells (27 distinct neighbour cells) and at most
/// `max(27, 16 N)` cells in all (memory bound). Disks (eq. 11.4): the same rule with d = 2.
pub fn cells_per_side(
    l: f64,
    contact: f64,
    host_sigma: f64,
    s: &MdSettings,
    dim: Dimension,
) -> Result<usize> {
    let min_cells = (l / contact).floor();
    if min_cells < 3.0 {
        return Err(Error::invalid(
            "hosts",
            s.hosts,
            format!("enough particles for a box of at least 3 contact diameters at packing {} (box edge is {l:.3})", s.packing),
        ));
    }
    let fluid = match s.impurity_mode {
        ImpurityMode::Tracer => s.hosts,
        ImpurityMode::Mixture => s.hosts + s.impurities,
    } as f64;
    let n = number_density(fluid, l, dim);
    // host mean free path in units of the contact diameter scale (sigma2 = 1 in reduced units)
    let lambda = mean_free_path(n, dim);
    let balanced = balanced_edge(n, lambda, dim);
    let edge = (host_sigma * s.cell_factor).max(contact).max(balanced);
    // a Knudsen box: every collision would cost ~d_t lambda/w crossings (eqs. 3.4, 11.4)
    let w_min = l / 3.0;
    let crossings = dim.d_t() as f64 * lambda / edge.min(w_min);
    if crossings > MAX_CROSSINGS_PER_COLLISION {
        return Err(Error::invalid(
            "packing",
            s.packing,
            format!("a higher value: the mean free path ({lambda:.3e}) is {:.0} box edges ({l:.3e}), so each collision would cost ~{crossings:.1e} cell crossings (at most {MAX_CROSSINGS_PER_COLLISION:.0e}); raise --packing or --hosts", lambda / l),
        ));
    }
    let per_cell = 16.0 * (s.hosts + s.impurities) as f64;
    let by_memory = match dim {
        Dimension::Three => (27f64).max(per_cell).cbrt().floor(),
        Dimension::Two => (9f64).max(per_cell).sqrt().floor(),
    };
    let m = (l / edge)
        .floor()
        .clamp(3.0, by_memory.min(1024.0))
        .min(min_cells);
    Ok(m as usize)
}

/// Build the start configuration, predict all events and set the collapse guard (eq. 5.5:
/// `collapse_gap` Enskog mean free times, eq. 2.5). Every engine gets the guard: an engine
/// without it has no squeeze rule (md.md eq. 9.6), and a tracer trapped between two closing
/// hosts bounces forever at one instant (a test built its engines without it and looped).
pub fn start(problem: &ImpurityProblem, s: &MdSettings) -> Result<Engine> {
    let mut e = match s.impurity_mode {
        ImpurityMode::Tracer => start_tracers(problem, s)?,
        ImpurityMode::Mixture => start_mixture(problem, s)?,
    };
    let nu = enskog_frequency(problem, s, e.l);
    e.set_collapse_guard(s.collapse_gap, 1.0 / nu, s.collapse_streak);
    Ok(e)
}

/// The start of a finite-concentration mixture (everyone on the lattice, eqs. 1.1-1.2).
fn start_mixture(problem: &ImpurityProblem, s: &MdSettings) -> Result<Engine> {
    let l = box_length(problem, s);
    let contact = max_contact(problem, s);
    let m = cells_per_side(l, contact, problem.host.sigma, s, problem.dimension)?;
    let (species, r, mut v, mut w) = start_configuration(problem, s)?;
    start_temperatures(problem, s, &species, &mut v, &mut w)?;
    let mut e = Engine::new(problem, l, m, species, r, v, w, s.pair11(problem), false);
    e.predict_all();
    Ok(e)
}

/// Enskog host-host collision frequency per host at T = 1 (eq. 2.5): spheres
/// `4 sqrt(pi) n sigma^2 sqrt(T/m) g(phi)`, disks `2 sqrt(pi) n sigma sqrt(T/m) chi(phi)`
/// (eq. 11.5), `n` the hosts' number density in the box of edge `l`.
pub fn enskog_frequency(problem: &ImpurityProblem, s: &MdSettings, l: f64) -> f64 {
    let h = &problem.host;
    match problem.dimension {
        crate::model::Dimension::Three => {
            let n2 = s.hosts as f64 / (l * l * l);
            enskog_contact(s.packing)
                * crate::theory::rates::collision_frequency(n2, h.sigma, 1.0, h.mass)
        }
        crate::model::Dimension::Two => {
            let n2 = s.hosts as f64 / (l * l);
            disk_contact(s.packing) * 2.0 * (std::f64::consts::PI / h.mass).sqrt() * n2 * h.sigma
        }
    }
}

/// Henderson's contact value of the pair correlation of hard disks,
/// `chi(phi) = (1 - 7 phi/16)/(1 - phi)^2` (eq. 11.5).
pub fn disk_contact(phi: f64) -> f64 {
    (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi))
}

/// Carnahan-Starling contact value of the pair correlation, `g(sigma) = (1 - phi/2)/(1 - phi)^3` (eq. 2.5).
pub fn enskog_contact(phi: f64) -> f64 {
    (1.0 - 0.5 * phi) / (1.0 - phi).powi(3)
}

/// Species, positions, velocities and spins of a mixture start (eqs. 1.1-1.2).
type Configuration = (Vec<u32>, Vec<Vec3>, Vec<Vec3>, Vec<Vec3>);

/// The fcc start of a mixture (all particles on lattice sites), zero total momentum.
fn start_configuration(problem: &ImpurityProblem, s: &MdSettings) -> Result<Configuration> {
    let n = s.hosts + s.impurities;
    let l = box_length(problem, s);
    let lattice = Lattice::new(n, l, problem.dimension);
    let nearest = lattice.nearest;
    let largest = if s.impurities > 0 {
        problem.impurity.sigma.max(problem.host.sigma)
    } else {
        problem.host.sigma
    };
    if nearest <= largest * (1.0 + 1e-9) {
        let only_hosts_fit = nearest > problem.host.sigma * (1.0 + 1e-9);
        return Err(if only_hosts_fit && s.impurities > 0 {
            Error::invalid("impurities", s.impurities, format!("fewer impurities: impurities of size ratio {} do not fit on the start lattice at packing {}", problem.size_ratio(), s.packing))
        } else {
            Error::invalid("packing", s.packing, format!("a lower packing: {n} {} do not fit on the {} start lattice (nearest distance {nearest:.3} < diameter {largest})", problem.dimension.particles(), lattice.name()))
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    let sites = lattice.sites();
    let mut order: Vec<usize> = (0..sites).collect();
    // partial Fisher-Yates: the first n entries are a uniform random subset
    for i in 0..n {
        let j = rng.random_range(i..sites);
        order.swap(i, j);
    }
    let dim = problem.dimension;
    let mut species = Vec::with_capacity(n);
    let mut r = Vec::with_capacity(n);
    let mut v = Vec::with_capacity(n);
    let mut w = Vec::with_capacity(n);
    for (i, &idx) in order.iter().take(n).enumerate() {
        let (sp, sc) = if i < s.hosts {
            (HOST, &problem.host)
        } else {
            (IMPURITY, &problem.impurity)
        };
        species.push(sp);
        r.push(lattice.site(idx));
        // T = 1 (eq. 1.2): velocity, then spin, particle by particle
        let (vi, wi) = in_plane(
            dim,
            Maxwellian::new(sc.mass, sc.inertia(), 1.0, 1.0)
                .particle(&mut || rng.sample(StandardNormal)),
        );
        v.push(vi);
        w.push(wi);
    }
    // zero total momentum
    let masses: Vec<f64> = species
        .iter()
        .map(|&sp| {
            if sp == HOST {
                problem.host.mass
            } else {
                problem.impurity.mass
            }
        })
        .collect();
    let mtot: f64 = masses.iter().sum();
    let u: Vec3 = v.iter().zip(&masses).map(|(vi, mi)| vi * *mi).sum::<Vec3>() / mtot;
    for vi in v.iter_mut() {
        *vi -= u;
    }
    Ok((species, r, v, w))
}

/// A draw of the 3D Maxwellian (velocity or position, spin) as a disk's (eq. 11.2): the
/// velocity's (or position's) z and the spin's x, y set to 0; spheres unchanged. The z and x, y
/// components are independent of the kept ones, so the kept ones are the Maxwellian of disks,
/// and the draws per particle are the same in both dimensions.
fn in_plane(dim: Dimension, (v, w): (Vec3, Vec3)) -> (Vec3, Vec3) {
    match dim {
        Dimension::Three => (v, w),
        Dimension::Two => (Vec3::new(v.x, v.y, 0.0), Vec3::new(0.0, 0.0, w.z)),
    }
}

/// Start lattice: fcc with K^3 unit cells (spheres, eq. 1.1) or square with K^2 sites in the
/// plane z = 0 (disks, eq. 11.2), filling the box of edge L.
struct Lattice {
    dim: Dimension,
    k: usize,
    a: f64,
    /// Nearest-neighbour distance.
    nearest: f64,
}

impl Lattice {
    fn new(n: usize, l: f64, dim: Dimension) -> Self {
        let nf = n as f64;
        let (k, cell) = match dim {
            Dimension::Three => ((nf / 4.0).cbrt().ceil() as usize, 2f64.sqrt()),
            Dimension::Two => (nf.sqrt().ceil() as usize, 1.0),
        };
        let k = k.max(1);
        let a = l / k as f64;
        Lattice {
            dim,
            k,
            a,
            nearest: a / cell,
        }
    }

    fn name(&self) -> &'static str {
        match self.dim {
            Dimension::Three => "fcc",
            Dimension::Two => "square",
        }
    }

    fn sites(&self) -> usize {
        match self.dim {
            Dimension::Three => 4 * self.k.pow(3),
            Dimension::Two => self.k * self.k,
        }
    }

    fn site(&self, idx: usize) -> Vec3 {
        let (k, a) = (self.k, self.a);
        match self.dim {
            Dimension::Three => {
                const BASIS: [[f64; 3]; 4] = [
                    [0.0, 0.0, 0.0],
                    [0.5, 0.5, 0.0],
                    [0.5, 0.0, 0.5],
                    [0.0, 0.5, 0.5],
                ];
                let b = BASIS[idx % 4];
                let c = idx / 4;
                let (x, y, z) = (c % k, (c / k) % k, c / (k * k));
                Vec3::new(
                    (x as f64 + b[0] + 0.25) * a,
                    (y as f64 + b[1] + 0.25) * a,
                    (z as f64 + b[2] + 0.25) * a,
                )
            }
            Dimension::Two => {
                let (x, y) = (idx % k, idx / k);
                Vec3::new((x as f64 + 0.25) * a, (y as f64 + 0.25) * a, 0.0)
            }
        }
    }
}

/// Tracer-mode start (md.md eq. 9.5): the hosts exactly as a run without impurities (same
/// lattice, same random numbers), then the tracers from a second stream of the seed, uniform in
/// the box (they may overlap hosts: an overlapping pair passes through until it separates),
/// Maxwellian at T = 1 with zero mean velocity.
fn start_tracers(problem: &ImpurityProblem, s: &MdSettings) -> Result<Engine> {
    let hosts_only = MdSettings {
        impurities: 0,
        impurity_mode: ImpurityMode::Mixture,
        ..s.clone()
    };
    let host = start_configuration(problem, &hosts_only)?;
    let l = box_length(problem, s);
    let contact = max_contact(problem, s);
    let m = cells_per_side(l, contact, problem.host.sigma, s, problem.dimension)?;
    let (mut species, mut r, mut v, mut w) = host;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    rng.long_jump();
    let sc = &problem.impurity;
    let maxwellian = Maxwellian::new(sc.mass, sc.inertia(), 1.0, 1.0);
    let mut tv = Vec::with_capacity(s.impurities);
    for _ in 0..s.impurities {
        species.push(IMPURITY);
        let x = Vec3::new(
            rng.random::<f64>() * l,
            rng.random::<f64>() * l,
            rng.random::<f64>() * l,
        );
        r.push(in_plane(problem.dimension, (x, Vec3::zeros())).0);
        // per tracer: position (3 uniforms), then velocity and spin (6 normals)
        let (vi, wi) = in_plane(
            problem.dimension,
            maxwellian.particle(&mut || rng.sample(StandardNormal)),
        );
        tv.push(vi);
        w.push(wi);
    }
    if !tv.is_empty() {
        let u = tv.iter().sum::<Vec3>() / tv.len() as f64;
        v.extend(tv.iter().map(|x| x - u));
    }
    start_temperatures(problem, s, &species, &mut v, &mut w)?;
    let mut e = Engine::new(problem, l, m, species, r, v, w, None, true);
    e.predict_all();
    Ok(e)
}

/// `--initial theory` (md.md eq. 1.3): scale the T = 1 draws to the Maxwellian theory's HCS,
/// T2tr = 1, T2rot = theta, T1tr = tau_tr, T1rot = tau_rot theta. Scaling every velocity of a
/// species by one factor keeps the total momentum zero. `Initial::Equal` changes nothing.
fn start_temperatures(
    problem: &ImpurityProblem,
    s: &MdSettings,
    species: &[u32],
    v: &mut [Vec3],
    w: &mut [Vec3],
) -> Result<()> {
    if s.initial == Initial::Equal {
        return Ok(());
    }
    let no_hcs = |what: &str| {
        Error::InvalidInput(format!(
            "--initial theory: the Maxwellian theory has no {what} for these parameters; use --initial equal"
        ))
    };
    let theta = crate::theory::host_hcs(problem)
        .theta()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| no_hcs("host HCS"))?;
    let (tau_tr, tau_rot) = if s.impurities > 0 {
        let imp = crate::theory::impurity_hcs(problem);
        let ok = |x: Option<f64>| x.filter(|x| x.is_finite() && *x > 0.0);
        (
            ok(imp.tau_tr()).ok_or_else(|| no_hcs("impurity HCS"))?,
            ok(imp.tau_rot()).ok_or_else(|| no_hcs("impurity HCS"))?,
        )
    } else {
        (1.0, 1.0)
    };
    let (sv, sw) = (
        [1.0, tau_tr.sqrt()],
        [theta.sqrt(), (tau_rot * theta).sqrt()],
    );
    for ((sp, vi), wi) in species.iter().zip(v.iter_mut()).zip(w.iter_mut()) {
        let k = (*sp == IMPURITY) as usize;
        *vi *= sv[k];
        *wi *= sw[k];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cost per collision of eq. 3.4b, in pair checks.
    fn cost(w: f64, n: f64, lambda: f64, dim: Dimension) -> f64 {
        let (d, c_d) = crossing_geometry(dim);
        let cells = 3f64.powi(d - 1) * n * w.powi(d);
        2.0 * lambda * c_d / w * (CROSSING_COST_IN_PAIR_CHECKS + cells) + 2.0 * 3.0 * cells
    }

    /// Eq. 3.4b's edge is the minimum of the cost it balances: 2 % either side costs more, in
    /// dense and dilute gases of spheres and disks.
    #[test]
    fn the_balanced_edge_minimises_the_cost_per_collision() {
        for dim in [Dimension::Three, Dimension::Two] {
            for n in [0.3, 0.038, 0.0095, 0.0019, 1e-4] {
                let lambda = mean_free_path(n, dim);
                let w = balanced_edge(n, lambda, dim);
                let c = cost(w, n, lambda, dim);
                for f in [0.98, 1.02] {
                    assert!(
                        cost(f * w, n, lambda, dim) > c,
                        "{dim:?} n {n}: w {w}, x{f}"
                    );
                }
            }
        }
    }

    /// Eq. 3.4b's `c_d = d <|v_x|>/|v|` by Monte Carlo over isotropic directions (Gaussian
    /// velocities in d dimensions): 10^6 samples, the mean of |v_x|/|v| within 5 standard
    /// errors (~1.5e-3 relative, so a 2 % error in c_d fails).
    #[test]
    fn the_crossing_factor_is_the_mean_face_crossing_of_isotropic_paths() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        for dim in [Dimension::Three, Dimension::Two] {
            let (d, c_d) = crossing_geometry(dim);
            let n = 1_000_000;
            let (mut sum, mut sum2) = (0.0, 0.0);
            for _ in 0..n {
                let v: Vec<f64> = (0..d).map(|_| rng.sample(StandardNormal)).collect();
                let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                let x = d as f64 * v[0].abs() / norm;
                sum += x;
                sum2 += x * x;
            }
            let mean = sum / n as f64;
            let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
            assert!(
                (mean - c_d).abs() < 5.0 * se,
                "{dim:?}: MC {mean} +- {se}, c_d {c_d}"
            );
            assert!(
                5.0 * se < 0.004 * c_d,
                "{dim:?}: too few samples to see 2 %"
            );
        }
    }

    /// Dilute spheres: the edge grows as n^(-1/3) (w^3 -> r / (18 n)), not as eq. 3.4's
    /// (lambda / n)^(1/4) ~ n^(-1/2).
    #[test]
    fn the_dilute_edge_scales_as_the_interparticle_distance() {
        let dim = Dimension::Three;
        let w = |n: f64| balanced_edge(n, mean_free_path(n, dim), dim);
        let n = 1e-6;
        let want = (CROSSING_COST_IN_PAIR_CHECKS / (18.0 * n)).cbrt();
        assert!((w(n) / want - 1.0).abs() < 0.02, "{} vs {want}", w(n));
        let slope = (w(n / 8.0) / w(n)).log2() / 3.0;
        assert!(
            (slope - 1.0 / 3.0).abs() < 0.01,
            "d ln w / d ln(1/n) = {slope}"
        );
    }

    fn m_for(
        size_ratio: f64,
        hosts: usize,
        impurities: usize,
        packing: f64,
        dim: Dimension,
    ) -> usize {
        let p = ImpurityProblem::new(
            0.9,
            -0.5,
            0.9,
            -0.5,
            0.4,
            0.4,
            size_ratio.powi(3),
            size_ratio,
        )
        .unwrap()
        .in_dimension(dim)
        .unwrap();
        let s = MdSettings {
            hosts,
            impurities,
            packing,
            ..MdSettings::default()
        };
        let l = box_length(&p, &s);
        cells_per_side(l, max_contact(&p, &s), p.host.sigma, &s, dim).unwrap()
    }

    /// Eq. 3.4c: the grid of the default scene (2000 hosts at phi 0.02, w = 2 host diameters,
    /// 18 cells per side) is the one before eq. 3.4b, so those trajectories keep their bits; a
    /// tracer larger than the host no longer widens the cells to 2 d_max; and tracers never
    /// change the grid, so the hosts' trajectory is the same with any number of them.
    #[test]
    fn the_grid_keeps_the_default_scene_and_ignores_the_tracers() {
        let three = Dimension::Three;
        assert_eq!(m_for(1.0, 2000, 0, 0.02, three), 18);
        assert_eq!(m_for(1.0, 2000, 2000, 0.02, three), 18);
        assert_eq!(m_for(1.5, 2000, 2000, 0.02, three), 18);
        assert_eq!(
            m_for(1.5, 2000, 1, 0.001, three),
            m_for(1.5, 2000, 4000, 0.001, three)
        );
        // dilute: eq. 3.4b's edge, ~ (r / (18 n))^(1/3) = 5.1 host diameters at phi 0.001
        let l = (2000.0 * PI / 6.0 / 0.001f64).cbrt();
        assert_eq!(m_for(1.5, 2000, 2000, 0.001, three), 20, "box {l}");
    }
}
