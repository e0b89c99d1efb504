//! Cost of the stability map's Galerkin theory (derivations/galerkin.md §6.3): the coarse grid
//! of `figure stability-map --theory galerkin` (quick 3 x 3, full 6 x 6 cells, alpha 0.9 and
//! 0.7) solved at the map's level E = 0, the host ladder once per (alpha, beta); and, with
//! `--e1`, one cell at E = 1 (sigma1/sigma2 0.95, beta -0.8, alpha 0.9) for the per-cell cost
//! that keeps E = 1 off the map.
//!
//! `cargo run --release --example map_galerkin_cost [-- ROUNDS] [--e1]` (default 3 rounds,
//! medians; threads from RAYON_NUM_THREADS). Absolute times depend on the machine's load.

use roughgas::figures::map_galerkin::{add_galerkin, map_ladder, MAP_ORIENTATION};
use roughgas::figures::stability_map::{grids, theory_map};
use roughgas::model::Dimension;
use std::time::Instant;

fn main() -> roughgas::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rounds: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(3);
    println!("threads {}, rounds {rounds}", rayon::current_num_threads());
    let ladder = map_ladder(MAP_ORIENTATION)?;
    for quick in [true, false] {
        let (_, coarse) = grids(quick, Dimension::Three);
        let mut t = Vec::new();
        let mut n = 0;
        for _ in 0..rounds {
            let t0 = Instant::now();
            for alpha in [0.9, 0.7] {
                let mut cells = theory_map(alpha, &coarse)?;
                add_galerkin(&mut cells, &ladder)?;
                n = cells.len();
            }
            t.push(t0.elapsed().as_secs_f64());
        }
        t.sort_by(f64::total_cmp);
        println!(
            "{} grid, E = {MAP_ORIENTATION}: {} cells x 2 alphas in {:.3} s (median), {:.1} ms a cell",
            if quick { "quick" } else { "full" },
            n,
            t[t.len() / 2],
            1e3 * t[t.len() / 2] / (2 * n) as f64
        );
    }
    if args.iter().any(|a| a == "--e1") {
        let (_, coarse) = grids(true, Dimension::Three);
        let mut cells = theory_map(0.9, &coarse)?;
        cells.retain(|c| c.beta == -0.8 && (c.size_ratio - 0.95).abs() < 0.01);
        let t0 = Instant::now();
        add_galerkin(&mut cells, &map_ladder(1)?)?;
        println!(
            "one cell at E = 1 (host ladder included): {:.1} s, {:?}",
            t0.elapsed().as_secs_f64(),
            cells[0].galerkin
        );
    }
    Ok(())
}
