//! Quick per-collision cost of the bare MD event loop at phi = 0.02 (derivations/md.md §8):
//! `cargo run --release --example md_speed -- [hosts] [collisions] [case] [cell_factor] [impurities]`
//! with case `smooth` (elastic smooth) or `rough` (alpha 0.9, beta -0.5; impurities of the seed scene: size ratio 1.25, mass ratio 1.25^3). Prints wall-clock
//! and CPU rates, events and crossings per collision, and the 1-minute load average.
//! Lattice melting (2 collisions per particle) is excluded; energy is restored and momentum
//! removed every collision per particle as in the HCS driver.

use roughgas::md::{init, MdSettings};
use roughgas::ImpurityProblem;
use std::time::Instant;

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(String::from))
        .unwrap_or_default()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let hosts: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let coll: u64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    let case = a.get(3).cloned().unwrap_or_else(|| "rough".into());
    let cf: f64 = a.get(4).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let impurities: usize = a.get(5).and_then(|s| s.parse().ok()).unwrap_or(0);
    let p = if case == "smooth" {
        ImpurityProblem::new(1.0, -1.0, 1.0, -1.0, 0.4, 0.4, 1.0, 1.0).unwrap()
    } else {
        ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, 1.25f64.powi(3), 1.25).unwrap()
    };
    let s = MdSettings {
        hosts,
        impurities,
        packing: 0.02,
        cell_factor: cf,
        ..MdSettings::default()
    };
    let mut e = init::start(&p, &s).unwrap();
    let e0 = e.energy();
    let mtot: f64 = e
        .particles()
        .iter()
        .map(|q| e.mass[q.species() as usize])
        .sum();
    while e.collisions() < 2 * hosts as u64 {
        e.step();
    }
    e.sort_by_cells();
    let (c0, ev0, x0) = (e.collisions(), e.counts.events, e.counts.crossings);
    let chunk = hosts as u64 / 2;
    let t0 = Instant::now();
    while e.collisions() - c0 < coll {
        let target = e.collisions() + chunk;
        while e.collisions() < target {
            e.step();
        }
        // as the HCS driver (md.md eq. 4.2): initial energy, zero momentum
        let sc = (e0 / e.energy()).sqrt();
        let u = e.momentum() / mtot;
        if (sc - 1.0).abs() > 1e-12 || u.norm() > 1e-12 {
            e.rescale_and_sort(sc, u);
        } else {
            e.sort_by_cells();
        }
    }
    let dt = t0.elapsed().as_secs_f64();
    // fingerprint of the final state (bit patterns of positions, velocities, spins)
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for i in 0..e.len() {
        let r = e.position(i);
        for x in r
            .iter()
            .chain(e.particles()[i].v.iter())
            .chain(e.omega[i].iter())
        {
            h = (h ^ x.to_bits()).wrapping_mul(0x0100_0000_01b3);
        }
    }
    let n = (e.collisions() - c0) as f64;
    println!(
        "md_speed,{case},hosts={hosts},cells={},coll_per_s={:.4e},ns_per_coll={:.0},events_per_coll={:.3},crossings_per_coll={:.3},load={},state={h:016x}",
        e.cells_per_side(),
        n / dt,
        1e9 * dt / n,
        (e.counts.events - ev0) as f64 / n,
        (e.counts.crossings - x0) as f64 / n,
        load()
    );
}
