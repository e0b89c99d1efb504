//! cumulants — a20, a02, a11 and the orientation correlation b of host and impurity from DSMC
//! against sigma1/sigma2 for the seed scene (fig2a's parameters): how far from Maxwellian the
//! distributions are (conventions.md: all zero for a Maxwellian, which the Maxwellian theory
//! assumes), with the Sonine theory's cumulants (derivations/sonine.md, level 2) as dashed lines.

use super::chart::{
    auto_range, palette, y_extent, Axis, Figure, LegendAt, Mark, Panel, Point, Series,
};
use super::curves::{sim_series, sonine_series, Curves};
use super::sim::{RunSize, SimRequest, Simulator, Source};
use crate::Result;

/// Quantities of this figure.
pub const QUANTITIES: [&str; 8] = [
    "host_a20",
    "host_a02",
    "host_a11",
    "host_b",
    "impurity_a20",
    "impurity_a02",
    "impurity_a11",
    "impurity_b",
];

/// Cumulants per species in [`QUANTITIES`].
const PER_SPECIES: usize = 4;

/// The Sonine theory's cumulants (level 2) at `sizes` (gaps where it has no converged HCS or
/// its trust is poor: sonine.md §7).
pub fn sonine_rows(data: &mut Curves, alpha: f64, sizes: &[f64]) -> Result<()> {
    use crate::theory::sonine::{self, Level, SonineImpurityState, Trust};
    use rayon::prelude::*;
    // host solved once, the pair's table interpolated in the mass ratio (sonine.md §9.1)
    let cache = sonine::SweepCache::new(
        &super::fig2::scene(alpha, 1.0)?,
        Level::Quadratic,
        true,
        false,
        true,
    );
    let rows: Vec<(f64, [Option<f64>; 8])> = sizes
        .par_iter()
        .map(|&s| {
            let p = super::fig2::scene(alpha, s)?;
            let h = cache.point(&p);
            let mut v = [None; 8];
            if let Some(host) = h.host.hcs() {
                for (k, a) in host.cumulants.to_array().into_iter().enumerate() {
                    v[k] = Some(a);
                }
            }
            if let SonineImpurityState::Hcs(i) = &h.impurity {
                if i.trust != Trust::Poor {
                    for (k, a) in i.cumulants.to_array().into_iter().enumerate() {
                        v[PER_SPECIES + k] = Some(a);
                    }
                }
            }
            Ok((s, v))
        })
        .collect::<Result<_>>()?;
    for (s, v) in rows {
        for (q, a) in QUANTITIES.iter().zip(v) {
            data.sonine(s, q, a);
        }
    }
    Ok(())
}

/// Compute DSMC cumulants at each size of fig2's scene at `alpha`.
/// `until_stationary`: as in fig2 (the same runs, shared through the figures' cache).
pub fn compute(
    alpha: f64,
    sizes: &[f64],
    size: RunSize,
    until_stationary: Option<f64>,
    sim: &dyn Simulator,
    quiet: bool,
) -> Result<Curves> {
    let mut data = Curves::new("size_ratio");
    let pb = crate::io::progress_bar(sizes.len() as u64, "cumulants", quiet);
    let runs = super::sim::par_points(sizes, |&s| {
        let p = super::fig2::scene(alpha, s)?;
        let r = sim.run(
            &p,
            &SimRequest {
                size,
                keep_series: false,
                initial: Some(super::sim::hcs_start(&p)),
                until_stationary,
                md_packings: None,
            },
        );
        pb.inc(1);
        r
    })?;
    for (&s, r) in sizes.iter().zip(runs) {
        let (Some(h), Some(i)) = (r.host, r.impurity) else {
            return Err(crate::Error::Simulation(format!(
                "{} did not report cumulants",
                r.source.name()
            )));
        };
        for (q, v) in QUANTITIES
            .iter()
            .zip([h.a20, h.a02, h.a11, h.b, i.a20, i.a02, i.a11, i.b])
        {
            data.sim(s, r.source, q, v);
        }
    }
    pb.finish_and_clear();
    Ok(data)
}

/// Render: host (left) and impurity (right), with the Maxwellian value 0 as a reference line.
pub fn figure(data: &Curves, alpha: f64) -> Figure {
    let colors = [palette::BLUE, palette::RED, palette::GREEN, palette::PURPLE];
    let names = ["a20", "a02", "a11", "b"];
    let x = auto_range(data.rows.iter().map(|r| r.x), false);
    let mut panels = Vec::new();
    for (who, off) in [("host", 0), ("impurity", PER_SPECIES)] {
        let mut series = vec![Series::points(
            "Maxwellian (0)",
            Mark::Line { dashed: true },
            palette::GREY,
            vec![Point::new(x.0, 0.0), Point::new(x.1, 0.0)],
        )];
        for k in 0..PER_SPECIES {
            series.extend(sonine_series(
                data,
                QUANTITIES[off + k],
                names[k],
                colors[k],
            ));
            series.extend(sim_series(
                data,
                Source::Dsmc,
                QUANTITIES[off + k],
                names[k],
                colors[k],
            ));
        }
        let y = auto_range(y_extent(&series), false);
        panels.push(Panel {
            title: format!("{who} cumulants: α = {alpha}, β = −0.5, κ = 2/5, m1/m2 = (σ1/σ2)³"),
            x: Axis::linear("σ1/σ2", x),
            y: Axis::linear(format!("{who} cumulant"), y),
            series,
            legend: LegendAt::UpperLeft,
        });
    }
    for n in &data.notes {
        panels[1].series.push(Series::note(n.clone()));
    }
    Figure {
        panels,
        columns: 2,
        panel_size: (600, 480),
    }
}
