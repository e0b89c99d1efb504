//! The Galerkin theory on the stability map's coarse grid (derivations/galerkin.md §6.3): at
//! every cell the impurity on the host ladder of its (alpha, beta), solved once, with the
//! point's certificate (eq. 6.1), and the note saying at which resolution. The map draws a
//! cell's deviation from DSMC only when it is certified (`stability_map::galerkin_class`).

use super::stability_map::{GalerkinCell, MapCell};
use crate::theory::galerkin::{GalerkinPoint, HostLadder, Resolution};
use crate::Result;

/// The orientation level E of the map's Galerkin theory (galerkin.md §8): E = 1, the level that
/// holds next to the rotational runaway (§11), at about 0.13 s a cell with the correlated
/// marginal elements (§12: the full 72-cell grid in 9.6 s wall on 2 threads, quick 3.5 s,
/// `cargo run --release --example map_galerkin_cost 1`); E = 0 (about 10 ms a cell) misses
/// DSMC by up to 16 % there.
pub const MAP_ORIENTATION: usize = super::theories::FIGURE_ORIENTATION;

/// The ladder of the map at orientation level `orientation`: the default resolution
/// (K 12, P 3, 3 decades) and its certificate's rung (galerkin.md §6).
pub fn map_ladder(orientation: usize) -> Result<[Resolution; 2]> {
    crate::theory::galerkin::resolutions(None, None, None, Some(orientation))
}

/// Solve the Galerkin theory at every cell on `ladder`: the host ladder once per
/// (alpha, beta) (eq. 4.2), the impurities on it (eq. 5.2), in parallel (each cell's answer
/// depends on its own parameters only, so the thread count does not change it).
pub fn add_galerkin(cells: &mut [MapCell], ladder: &[Resolution; 2]) -> Result<()> {
    let mut keys: Vec<(f64, f64, crate::model::Dimension)> = Vec::new();
    for c in cells.iter() {
        let k = (c.alpha, c.beta, c.dimension);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let hosts = super::sim::par_points(&keys, |&(alpha, beta, dim)| {
        HostLadder::solve(
            &super::stability_map::scene_in(dim, alpha, beta, 1.0)?,
            ladder,
        )
    })?;
    let points = super::sim::par_points(cells, |c| {
        let p = super::stability_map::scene_in(c.dimension, c.alpha, c.beta, c.size_ratio)?;
        let k = keys
            .iter()
            .position(|&k| k == (c.alpha, c.beta, c.dimension));
        GalerkinPoint::solve(&p, ladder, k.map(|k| &hosts[k]))
    })?;
    for (c, g) in cells.iter_mut().zip(points) {
        c.galerkin = Some(GalerkinCell::of(&g));
    }
    Ok(())
}

/// What the panel drew, one note a line: the resolution and its certificate's rung, and at
/// E = 0 that E = 1 is left out (and why).
pub fn resolution_note(ladder: &[Resolution; 2]) -> Vec<String> {
    let [coarse, fine] = ladder;
    let mut v = vec![
        format!(
            "K {}, P {}, {} decades, E = {}, certified against K {}, P {} (eq. 6.1)",
            fine.spin_nodes,
            fine.laguerre,
            fine.decades,
            fine.orientation,
            coarse.spin_nodes,
            coarse.laguerre
        ),
        "max over T1tr/T2tr and T1rot/T2rot".to_string(),
    ];
    if fine.orientation == 0 {
        v.push(
            "E = 1 (12-50 s a cell) not drawn; E = 0 misses DSMC by up to 16 % near the runaway (galerkin.md §7)"
                .to_string(),
        );
    }
    v
}
