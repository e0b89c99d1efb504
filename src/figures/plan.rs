//! What each figure is made of at each quality: the figure names, the quality levels, the
//! simulators available, and the sizes, run lengths and specs of every figure's points (read by
//! the builders in `build.rs` and by the examples).

use super::sim::{RunSize, Simulator};
use super::{accuracy_cost, fig2, mixture};
use crate::model::ImpurityProblem;
use serde_json::json;

/// The figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum FigureName {
    /// T1tr/T2tr and T1rot/T2rot vs sigma1/sigma2 at alpha = 0.9.
    Fig2a,
    /// The same at alpha = 0.7.
    Fig2b,
    /// Relative error vs CPU seconds for DSMC and MD; theory's cost and deviation.
    AccuracyVsCost,
    /// HCS existence / several positive roots / theory-vs-DSMC deviation over (beta, sigma1/sigma2).
    StabilityMap,
    /// The four roots of the quartic vs sigma1/sigma2.
    Branches,
    /// Ratios vs collisions per particle from equal temperatures.
    Transient,
    /// Cumulants a20, a02, a11, b of host and impurity from DSMC, with the Sonine theory's.
    Cumulants,
    /// A binary mixture against its concentration x1: theory, mixture DSMC, mixture MD.
    Mixture,
    /// The mimic mass ratio against sigma1/sigma2, and DSMC at mimic points.
    Mimicry,
    /// Distributions of c^2 and w^2 from DSMC: survival functions and <c^2|w^2> (issue 19).
    Tails,
    /// Every figure.
    All,
}

impl FigureName {
    /// File stem (`fig2a`, `accuracy-vs-cost`, ...).
    pub fn stem(&self) -> &'static str {
        match self {
            FigureName::Fig2a => "fig2a",
            FigureName::Fig2b => "fig2b",
            FigureName::AccuracyVsCost => "accuracy-vs-cost",
            FigureName::StabilityMap => "stability-map",
            FigureName::Branches => "branches",
            FigureName::Transient => "transient",
            FigureName::Cumulants => "cumulants",
            FigureName::Mixture => "mixture",
            FigureName::Mimicry => "mimicry",
            FigureName::Tails => "tails",
            FigureName::All => "all",
        }
    }
    /// Every single figure (not `All`).
    pub fn every() -> [FigureName; 10] {
        use FigureName::*;
        [
            Fig2a,
            Fig2b,
            Branches,
            Transient,
            Cumulants,
            StabilityMap,
            AccuracyVsCost,
            Mixture,
            Mimicry,
            Tails,
        ]
    }
}

impl FigureName {
    /// Figures drawn for hard disks too (`--dimension 2`; issue 20 item 5).
    pub fn for_disks() -> [FigureName; 5] {
        use FigureName::*;
        [Fig2a, Fig2b, StabilityMap, Mixture, Mimicry]
    }

    /// The file stem in dimension `dim`: `fig2a` for spheres, `fig2a-2d` for disks.
    pub fn stem_in(&self, dim: crate::model::Dimension) -> String {
        match dim {
            crate::model::Dimension::Three => self.stem().to_string(),
            crate::model::Dimension::Two => format!("{}-2d", self.stem()),
        }
    }
}

/// Quick (CI-sized, all figures in under a minute) or full (publication) quality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quality {
    /// Small runs, few points.
    Quick,
    /// Full quality.
    Full,
}

/// The simulators available (None: that method is left out, and the figure says so).
#[derive(Clone, Copy, Default)]
pub struct Simulators<'a> {
    /// DSMC.
    pub dsmc: Option<&'a dyn Simulator>,
    /// MD.
    pub md: Option<&'a dyn Simulator>,
}

/// Size of the seed scene used where a single scene is needed (transient, accuracy-vs-cost):
/// fig2a's parameters at sigma1/sigma2 = 1/2 (m1/m2 = 1/8), where both ratios differ clearly from 1
/// (the default scene's identical impurity has all ratios exactly 1).
pub const SEED_SIZE: f64 = 0.5;

/// The single-scene problem of transient and accuracy-vs-cost.
pub fn seed_scene() -> ImpurityProblem {
    fig2::scene(0.9, SEED_SIZE).expect("valid seed scene")
}

/// Sizes sigma1/sigma2 of the fig2 panels: theory line and simulation points.
pub fn fig2_sizes(alpha: f64, quality: Quality) -> (Vec<f64>, Vec<f64>) {
    let (lo, hi) = fig2_range(alpha);
    let theory = fig2::log_grid(lo, hi, if quality == Quality::Quick { 60 } else { 240 });
    let sims = match quality {
        Quality::Quick => vec![0.5, 1.0, 1.25],
        Quality::Full => vec![0.3, 0.5, 0.7, 1.0, 1.25, 1.4, 1.5, 1.7, 2.0, 2.5]
            .into_iter()
            .filter(|s| *s >= lo && *s <= hi)
            .collect(),
    };
    (theory, sims)
}

/// Size range of fig2 at `alpha` (chosen so the growth of the ratios stays readable).
pub fn fig2_range(_alpha: f64) -> (f64, f64) {
    (0.25, 3.0)
}

/// DSMC run size at `quality`.
pub fn dsmc_size(quality: Quality) -> RunSize {
    match quality {
        Quality::Quick => RunSize {
            hosts: 2000,
            impurities: 1000,
            collisions_per_particle: 200.0,
            replicas: 2,
            seed: 1,
        },
        Quality::Full => RunSize {
            hosts: 10_000,
            impurities: 5000,
            collisions_per_particle: 400.0,
            replicas: 4,
            seed: 1,
        },
    }
}

/// Relative standard error asked of every fig2 point at full quality (run until stationary).
pub const FIG2_TARGET_STDERR: f64 = 0.01;

/// DSMC run of a fig2 point: at full quality until stationary (`FIG2_TARGET_STDERR`) with the
/// length as cap; heavy impurities near their rotational runaway need 10^4 collisions per
/// particle and more (issue 11), hence the cap.
pub fn fig2_dsmc_size(quality: Quality) -> RunSize {
    match quality {
        Quality::Quick => dsmc_size(quality),
        Quality::Full => RunSize {
            hosts: 4000,
            impurities: 4000,
            collisions_per_particle: 40_000.0,
            replicas: 4,
            seed: 1,
        },
    }
}

/// The two volume fractions of fig2's tracer MD, extrapolated to phi -> 0 (md.md §9.7).
pub const FIG2_MD_PACKINGS: (f64, f64) = (0.02, 0.005);

/// The runaway region of fig2's spheres (sigma1/sigma2 >= 1.4, the 1.4-1.7, where a
/// heavy impurity's tau_rot runs away), whose tracer MD extrapolates from (0.02, 0.001)
/// instead of [`FIG2_MD_PACKINGS`]: there tau_rot(phi) is a straight line from 0.02 down to
/// 0.0025 but bends below it, so the line through 0.02 and 0.005 lands 4 % low at
/// sigma1/sigma2 1.5, alpha 0.9 (175.6 +- 1.2 against DSMC's 183.6 +- 0.5 at the same 2000
/// hosts), the line through 0.02 and 0.001 about 1.5 % low (180.9 +- 0.9; md.md §9.9d-e); in
/// fig2 itself -0.6 % of its DSMC (0.7 combined errors, md.md Table 9.2b). It about doubles
/// that point's CPU (the run at 0.001 costs 816 CPU-s against ~350 at 0.005, measured before
/// md.md eq. 3.4b cut a phi = 0.001 run's CPU x0.66). Below
/// 1.4 the two lines agree within errors (fig2's points at 1.25, alpha 0.9 and 0.7: MD within
/// 0.3 % and 0.3 combined errors of DSMC).
pub const FIG2_MD_RUNAWAY: fig2::RunawayPacking = fig2::RunawayPacking {
    from_size_ratio: 1.4,
    low_packing: 0.001,
};

/// The area fractions of fig2's tracer MD of disks and their host number: a box of disks
/// clusters once L exceeds ~14-20 mean free paths (md.md §11; L/lambda = 3.19 sqrt(N phi)), so
/// 1000 hosts at 0.01 and 0.0025 (10 and 5 mean free paths) instead of 2000 at 0.02 and 0.005.
pub const FIG2_MD_DISKS: (usize, (f64, f64)) = (1000, (0.01, 0.0025));

/// MD run of a fig2 point (tracer mode, at each of [`FIG2_MD_PACKINGS`]): at full quality until
/// stationary with this length as cap, the figure's MD budget. 32000: at the cap of 8000 the
/// point at sigma1/sigma2 = 1.5, alpha 0.9 stayed non-stationary at phi = 0.005 (tau_rot's
/// stationary part 71 of the 100 correlation times of observables.md eq. 2.7, its correlation
/// time 90 collisions per particle against 23 at phi = 0.02; md.md §9.9b); at 16000 it did
/// again once eq. 2.5c floored the window at three relaxation times (T = 333 collisions per
/// particle there: a stationary part of >= 60 T = 20000 after a cut of ~3500; md.md §9.9c).
/// Only points that do not pass earlier run longer.
pub fn fig2_md_size(quality: Quality) -> Option<RunSize> {
    match quality {
        Quality::Quick => md_size(quality),
        Quality::Full => Some(RunSize {
            hosts: 2000,
            impurities: 2000,
            collisions_per_particle: 32_000.0,
            replicas: 1,
            seed: 1,
        }),
    }
}

pub use super::fig2::{
    md_point_size as fig2_md_point_size,
    MD_LIGHT_TRACERS_PER_HOST as FIG2_MD_LIGHT_TRACERS_PER_HOST,
};

/// The fig2 panel at `alpha` as `roughgas figure fig2a|fig2b` computes it: theory sizes, DSMC
/// and MD sizes and run sizes by `quality` (DSMC/MD left out where `sims` lacks them), runs
/// until stationary at full quality, Sonine lines if `sonine`, tracer MD extrapolated to
/// phi -> 0 from [`FIG2_MD_PACKINGS`] (md.md eq. 9.7).
pub fn fig2_spec(alpha: f64, quality: Quality, sims: &Simulators, sonine: bool) -> fig2::Fig2Spec {
    fig2_spec_in(crate::model::Dimension::Three, alpha, quality, sims, sonine)
}

/// [`fig2_spec`] for disks or spheres (the same sizes, runs and packings: area fractions for
/// disks).
pub fn fig2_spec_in(
    dimension: crate::model::Dimension,
    alpha: f64,
    quality: Quality,
    sims: &Simulators,
    sonine: bool,
) -> fig2::Fig2Spec {
    let (theory_sizes, sim_sizes) = fig2_sizes(alpha, quality);
    fig2::Fig2Spec {
        alpha,
        theory_sizes,
        md_sizes: if quality == Quality::Quick {
            sim_sizes.clone()
        } else {
            // every second DSMC size up to 1.5: beyond, the zero-density pair of tracer MD
            // runs does not reach stationarity within the MD budget
            sim_sizes
                .iter()
                .step_by(2)
                .copied()
                .filter(|&s| s <= 1.5)
                .collect()
        },
        sim_sizes,
        dsmc: sims.dsmc.map(|_| fig2_dsmc_size(quality)),
        md: sims.md.and(fig2_md_size(quality)).map(|m| match dimension {
            crate::model::Dimension::Three => m,
            crate::model::Dimension::Two => RunSize {
                hosts: m.hosts.min(FIG2_MD_DISKS.0),
                impurities: m.impurities.min(FIG2_MD_DISKS.0),
                ..m
            },
        }),
        until_stationary: (quality == Quality::Full).then_some(FIG2_TARGET_STDERR),
        sonine,
        md_packings: Some(match dimension {
            crate::model::Dimension::Three => FIG2_MD_PACKINGS,
            crate::model::Dimension::Two => FIG2_MD_DISKS.1,
        }),
        // disks: their area fractions already reach 0.0025 (md.md §11)
        md_runaway: (dimension == crate::model::Dimension::Three).then_some(FIG2_MD_RUNAWAY),
        dimension,
    }
}

/// Cap of the mixture figure's until-stationary MD points at full quality (collisions per
/// particle; md.md eq. 9.8a).
pub const MIXTURE_MD_CAP: f64 = 8000.0;

/// The mixture figure's concentrations and runs (mixture.rs): DSMC at six, MD at two
/// concentrations; the total particle number and length by quality.
pub fn mixture_spec(quality: Quality, sims: &Simulators) -> mixture::MixtureSpec {
    let quick = quality == Quality::Quick;
    let n = if quick { 60 } else { 99 };
    mixture::MixtureSpec {
        theory_x1: (1..=n).map(|k| k as f64 / (n + 1) as f64).collect(),
        dsmc_x1: if quick {
            vec![0.1, 0.5, 0.9]
        } else {
            vec![0.01, 0.1, 0.25, 0.5, 0.75, 0.9]
        },
        md_x1: if quick { vec![0.5] } else { vec![0.1, 0.5] },
        dsmc: sims
            .dsmc
            .map(|_| crate::dsmc::mixture::MixtureDsmcSettings {
                particles: if quick { 4000 } else { 10_000 },
                // full quality: 3000 collisions per particle, enough for the one driver's
                // pooled verdict at x1 = 0.01-0.1 (few species-1 particles) and for theta1,
                // which the until-stationary verdict does not cover (dsmc.md §8)
                collisions_per_particle: if quick { 200.0 } else { 3000.0 },
                replicas: if quick { 2 } else { 4 },
                seed: 1,
                sample_interval: 1.0,
            }),
        // full quality: until stationary at FIG2_TARGET_STDERR, this length the cap (a fixed
        // 500 collisions per particle left both points non-stationary; measured: x1 = 0.1
        // stationary after 2780, x1 = 0.5 after 667, md.md eq. 9.8a)
        md: sims.md.map(|_| crate::md::MdSettings {
            hosts: if quick { 1000 } else { 4000 },
            collisions_per_particle: if quick { 100.0 } else { MIXTURE_MD_CAP },
            until_stationary: !quick,
            target_stderr: FIG2_TARGET_STDERR,
            ..Default::default()
        }),
        dimension: crate::model::Dimension::Three,
    }
}

/// DSMC run size of the coarse deviation grid of the stability map: at full quality the cap of
/// its until-stationary runs ([`map_until_stationary`]), `impurities` tracers of each size in
/// one host per beta (`stability_map::deviation_map_until`; dsmc.md §8.5 has the measured
/// lengths, the tracer number and the host's finite-N bias).
pub fn map_dsmc_size(quality: Quality) -> RunSize {
    match quality {
        Quality::Quick => dsmc_size(quality),
        Quality::Full => RunSize {
            hosts: 1000,
            impurities: 100,
            collisions_per_particle: 6000.0,
            replicas: 4,
            seed: 1,
        },
    }
}

/// Relative standard error asked of every cell of the stability map's coarse grid at full
/// quality (run until stationary, [`map_dsmc_size`] the cap): the deviation bins' smallest
/// edge is 2 %.
pub const MAP_TARGET_STDERR: f64 = 0.01;

/// The stability map's until-stationary target at `quality` (quick: fixed length).
pub fn map_until_stationary(quality: Quality) -> Option<f64> {
    (quality == Quality::Full).then_some(MAP_TARGET_STDERR)
}

/// MD run size at `quality` (None: skipped, with a note in the figure).
pub fn md_size(quality: Quality) -> Option<RunSize> {
    match quality {
        Quality::Quick => Some(RunSize {
            hosts: 1000,
            impurities: 20,
            collisions_per_particle: 100.0,
            replicas: 1,
            seed: 1,
        }),
        Quality::Full => Some(RunSize {
            hosts: 4000,
            impurities: 40,
            collisions_per_particle: 200.0,
            replicas: 1,
            seed: 1,
        }),
    }
}

/// The runs a figure made, by method, for its provenance record: only the settings that were
/// used (None: the method did not run, or its runs are listed in the figure's own record).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Used {
    /// The DSMC runs' request.
    pub dsmc: Option<super::sim::SimRequest>,
    /// The MD runs' request.
    pub md: Option<super::sim::SimRequest>,
}

impl Used {
    /// DSMC runs of `size` (until stationary with `target` if given).
    pub fn dsmc(mut self, size: Option<RunSize>, target: Option<f64>) -> Self {
        self.dsmc = size.map(|size| request(size, target, None));
        self
    }
    /// MD runs of `size` (until stationary with `target`, at `packings` extrapolated to 0).
    pub fn md(
        mut self,
        size: Option<RunSize>,
        target: Option<f64>,
        packings: Option<(f64, f64)>,
    ) -> Self {
        self.md = size.map(|size| request(size, target, packings));
        self
    }
}

fn request(
    size: RunSize,
    until_stationary: Option<f64>,
    md_packings: Option<(f64, f64)>,
) -> super::sim::SimRequest {
    super::sim::SimRequest {
        size,
        keep_series: false,
        initial: None,
        until_stationary,
        md_packings,
    }
}

/// The settings record of a figure: its quality, the method settings of the runs it made
/// (`used`; a method that did not run is null) and the figure's own parameters.
pub(super) fn settings(
    quality: Quality,
    sims: &Simulators,
    used: Used,
    extra: serde_json::Value,
) -> serde_json::Value {
    json!({
        "quality": format!("{quality:?}").to_lowercase(),
        "dsmc": sims.dsmc.zip(used.dsmc).map(|(s, r)| s.settings_json(&r)),
        "md": sims.md.zip(used.md).map(|(s, r)| s.settings_json(&r)),
        "figure": extra,
    })
}

pub(super) fn run_json(r: &RunSize) -> serde_json::Value {
    json!({"hosts": r.hosts, "impurities": r.impurities, "collisions_per_particle": r.collisions_per_particle,
        "replicas": r.replicas, "seed": r.seed})
}

pub(super) fn md_note(sims: &Simulators, quality: Quality) -> Option<String> {
    match (sims.md.is_some(), md_size(quality).is_some()) {
        (false, _) => Some("MD left out (--theory-only)".into()),
        (true, false) => Some("MD skipped at this quality".into()),
        _ => None,
    }
}

/// The runs of accuracy-vs-cost: DSMC over sizes and lengths, the largest last (reference).
pub fn cost_spec(quality: Quality, sims: &Simulators) -> accuracy_cost::CostSpec {
    let base = dsmc_size(quality);
    let (sizes, lengths, reference): (&[usize], &[f64], RunSize) = match quality {
        Quality::Quick => (
            &[200, 1000],
            &[50.0, 200.0],
            RunSize {
                hosts: 8000,
                collisions_per_particle: 400.0,
                ..base
            },
        ),
        Quality::Full => (
            &[300, 1000, 3000, 10_000],
            &[50.0, 200.0, 800.0],
            RunSize {
                hosts: 40_000,
                collisions_per_particle: 1500.0,
                ..base
            },
        ),
    };
    let mut dsmc = Vec::new();
    for &n in sizes {
        for &l in lengths {
            dsmc.push(RunSize {
                hosts: n,
                impurities: n / 2,
                collisions_per_particle: l,
                ..base
            });
        }
    }
    dsmc.push(RunSize {
        impurities: reference.hosts / 2,
        ..reference
    });
    let md = match (sims.md, md_size(quality)) {
        (Some(_), Some(m)) => [500, 1000, 2000, 4000]
            .iter()
            .map(|&n| RunSize { hosts: n, ..m })
            .collect(),
        _ => Vec::new(),
    };
    accuracy_cost::CostSpec {
        problem: seed_scene(),
        dsmc,
        md,
        theory: super::theories::FigureTheory::Both,
    }
}
