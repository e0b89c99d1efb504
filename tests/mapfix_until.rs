//! The stability map's coarse DSMC cells run until their verdict passes (dsmc.md §8.5): the
//! cells of one beta share one host, each cell with its own verdict, and stop when every cell
//! of the row has passed; a cell that cannot pass within the cap is reported `cap`, not
//! stationary, and the figure says so. Real DSMC, a 2 x 2 grid at alpha = 0.9: beta = 1
//! (perfectly rough: every ratio relaxes within a few tens of collisions per particle) and
//! beta = -0.8 at sigma1/sigma2 = 1.194 (tau_rot relaxes from 1 to ~150 with a relaxation time
//! of ~390 collisions per particle, so the cap of 1142 cannot hold three relaxation times after
//! the cut). The cheap row's ratios are checked against the converged run of the main.

mod figures_util;

use figures_util::Svg;
use roughgas::figures::runners::DsmcRunner;
use roughgas::figures::sim::RunSize;
use roughgas::figures::stability_map::{self, deviation_map_until, Grid};

const CAP: f64 = 1142.0;

#[test]
fn map_cells_stop_on_their_verdict_and_a_runaway_cell_reports_the_cap() {
    let grid = Grid {
        n_beta: 2,
        n_size: 2,
        size_min: 0.753566,
        size_max: 1.19432,
        beta_range: (-0.8, 1.0),
        dimension: Default::default(),
    };
    let size = RunSize {
        hosts: 1000,
        impurities: 100,
        collisions_per_particle: CAP,
        replicas: 4,
        seed: 1,
    };
    let sim = DsmcRunner::default();
    let cells = deviation_map_until(0.9, &grid, size, Some(0.01), &sim, true).unwrap();
    assert_eq!(cells.len(), 4);
    for c in &cells {
        let cpp = c.dsmc_collisions_per_particle.expect("simulated");
        if c.beta == 1.0 {
            // the cheap row stops on its verdict, long before the cap, both cells stationary
            assert_eq!(c.dsmc_stopped.as_deref(), Some("stationary"), "{c:?}");
            assert_eq!(c.dsmc_stationary, Some(true), "{c:?}");
            assert!(cpp < 0.5 * CAP, "{c:?}");
            // and its answer is the converged one: within 2.5 combined standard errors of the
            // main's 4000-host, 2000-tracer run of the cell (plots/data/stability-map.csv of
            // 3238d0e, stationary by eq. 2.5b), bars within the target
            let (reference_tr, reference_rot) = if c.size_ratio < 1.0 {
                ((0.983148, 0.003423), (0.975212, 0.001913))
            } else {
                ((1.006624, 0.002519), (1.010395, 0.002410))
            };
            for ((m, se), (r, rse)) in [
                (c.dsmc_tau_tr.unwrap(), reference_tr),
                (c.dsmc_tau_rot.unwrap(), reference_rot),
            ] {
                assert!(se / m <= 0.01, "{c:?}");
                assert!(
                    (m - r).abs() < 2.5 * (se * se + rse * rse).sqrt(),
                    "{m} vs {r}: {c:?}"
                );
            }
        } else {
            // the other row shares no host with it: it runs to the cap
            assert!((cpp - CAP).abs() < 1.0, "{c:?}");
            assert_eq!(c.dsmc_stopped.as_deref(), Some("cap"), "{c:?}");
        }
        if c.beta < 0.0 && c.size_ratio > 1.0 {
            // the slow cell: tau_rot still growing at the cap, so not stationary
            assert_eq!(c.dsmc_stationary, Some(false), "{c:?}");
            assert_eq!(stability_map::deviation_class(c), 5, "{c:?}");
        }
    }
    // the figure says why those cells are grey, and the CSV has the stop and the length
    let svg = Svg::parse(
        &stability_map::figure(&[], &[(0.9, cells.clone())])
            .to_svg()
            .unwrap(),
    );
    assert!(
        svg.has_text_containing("not stationary by the cap of 1142 collisions per particle"),
        "the cap note"
    );
    let csv = stability_map::to_csv(&[], &[(0.9, cells)], serde_json::json!({}));
    let text = csv.to_text();
    assert!(text.contains("dsmc_stopped,dsmc_collisions_per_particle"));
    assert!(text.contains(",cap,"));
}
