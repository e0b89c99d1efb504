//! Start configuration (derivations/md.md §1): box edge from the volume fraction (eq. 1.1),
//! spheres on randomly chosen sites of an fcc lattice (non-overlapping by construction),
//! Maxwellian velocities and spins at T = 1, zero total momentum (eq. 1.2).

use super::engine::{Engine, HOST, IMPURITY};
use super::{ImpurityMode, Initial, MdSettings};
use crate::collision::Vec3;
use crate::model::ImpurityProblem;
use crate::observe::maxwellian::Maxwellian;
use crate::{Error, Result};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::PI;

/// Box edge L for N2 hosts and N1 impurities at volume fraction phi (eq. 1.1); tracers take
/// no volume (md.md eq. 9.5).
pub fn box_length(problem: &ImpurityProblem, s: &MdSettings) -> f64 {
    let n1 = match s.impurity_mode {
        ImpurityMode::Tracer => 0.0,
        ImpurityMode::Mixture => s.impurities as f64,
    };
    let vol = PI / 6.0
        * (s.hosts as f64 * problem.host.sigma.powi(3) + n1 * problem.impurity.sigma.powi(3));
    (vol / s.packing).cbrt()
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

/// Cells per side (eqs. 3.1, 3.4): the edge is the larger of `cell_factor` contact diameters
/// and the edge that balances cell crossings against pair checks at low density,
/// `w* = (lambda / (13.5 n))^(1/4)` (eq. 3.4; `lambda` the host mean free path, `n` the fluid's
/// number density), so that a dilute gas does not pay ~lambda/sigma crossings per collision;
/// shrunk towards one diameter when the box is small; at least 3 cells (27 distinct neighbour
/// cells) and at most `max(27, 16 N)` cells in all (memory bound).
pub fn cells_per_side(l: f64, contact: f64, s: &MdSettings) -> Result<usize> {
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
    let n = fluid / (l * l * l);
    // host mean free path in units of the contact diameter scale (sigma2 = 1 in reduced units)
    let lambda = 1.0 / (std::f64::consts::SQRT_2 * PI * n);
    let balanced = (lambda / (13.5 * n)).powf(0.25);
    let edge = (contact * s.cell_factor).max(balanced);
    // a Knudsen box: every collision would cost ~3 lambda/w crossings (eq. 3.4)
    let w_min = l / 3.0;
    let crossings = 3.0 * lambda / edge.min(w_min);
    if crossings > MAX_CROSSINGS_PER_COLLISION {
        return Err(Error::invalid(
            "packing",
            s.packing,
            format!("a higher value: the mean free path ({lambda:.3e}) is {:.0} box edges ({l:.3e}), so each collision would cost ~{crossings:.1e} cell crossings (at most {MAX_CROSSINGS_PER_COLLISION:.0e}); raise --packing or --hosts", lambda / l),
        ));
    }
    let by_memory = (27f64)
        .max(16.0 * (s.hosts + s.impurities) as f64)
        .cbrt()
        .floor();
    let m = (l / edge)
        .floor()
        .clamp(3.0, by_memory.min(1024.0))
        .min(min_cells);
    Ok(m as usize)
}

/// Build the start configuration and predict all events.
pub fn start(problem: &ImpurityProblem, s: &MdSettings) -> Result<Engine> {
    if s.impurity_mode == ImpurityMode::Tracer {
        return start_tracers(problem, s);
    }
    let l = box_length(problem, s);
    let contact = max_contact(problem, s);
    let m = cells_per_side(l, contact, s)?;
    let (species, r, mut v, mut w) = start_configuration(problem, s)?;
    start_temperatures(problem, s, &species, &mut v, &mut w)?;
    let mut e = Engine::new(problem, l, m, species, r, v, w, s.pair11(problem), false);
    e.predict_all();
    Ok(e)
}

/// Species, positions, velocities and spins of a mixture start (eqs. 1.1-1.2).
type Configuration = (Vec<u32>, Vec<Vec3>, Vec<Vec3>, Vec<Vec3>);

/// The fcc start of a mixture (all particles on lattice sites), zero total momentum.
fn start_configuration(problem: &ImpurityProblem, s: &MdSettings) -> Result<Configuration> {
    let n = s.hosts + s.impurities;
    let l = box_length(problem, s);
    // fcc lattice with K^3 unit cells, 4 sites each
    let k = ((n as f64 / 4.0).cbrt().ceil() as usize).max(1);
    let a = l / k as f64;
    let nearest = a / 2f64.sqrt();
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
            Error::invalid("packing", s.packing, format!("a lower packing: {n} spheres do not fit on the fcc start lattice (nearest distance {nearest:.3} < diameter {largest})"))
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    let sites = 4 * k * k * k;
    let mut order: Vec<usize> = (0..sites).collect();
    // partial Fisher-Yates: the first n entries are a uniform random subset
    for i in 0..n {
        let j = rng.random_range(i..sites);
        order.swap(i, j);
    }
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let site = |idx: usize| -> Vec3 {
        let b = basis[idx % 4];
        let c = idx / 4;
        let (x, y, z) = (c % k, (c / k) % k, c / (k * k));
        Vec3::new(
            (x as f64 + b[0] + 0.25) * a,
            (y as f64 + b[1] + 0.25) * a,
            (z as f64 + b[2] + 0.25) * a,
        )
    };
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
        r.push(site(idx));
        // T = 1 (eq. 1.2): velocity, then spin, particle by particle
        let (vi, wi) = Maxwellian::new(sc.mass, sc.inertia(), 1.0, 1.0)
            .particle(&mut || rng.sample(StandardNormal));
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
    let m = cells_per_side(l, contact, s)?;
    let (mut species, mut r, mut v, mut w) = host;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    rng.long_jump();
    let sc = &problem.impurity;
    let maxwellian = Maxwellian::new(sc.mass, sc.inertia(), 1.0, 1.0);
    let mut tv = Vec::with_capacity(s.impurities);
    for _ in 0..s.impurities {
        species.push(IMPURITY);
        r.push(Vec3::new(
            rng.random::<f64>() * l,
            rng.random::<f64>() * l,
            rng.random::<f64>() * l,
        ));
        // per tracer: position (3 uniforms), then velocity and spin (6 normals)
        let (vi, wi) = maxwellian.particle(&mut || rng.sample(StandardNormal));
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
