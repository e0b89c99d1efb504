//! Which figure, at which quality, with which simulators: computes the data, writes
//! `OUT/NAME.svg` and `OUT/data/NAME.csv` (atomically), and says where the time went.

use super::chart::Figure;
use super::sim::{Cached, RunSize, Simulator};
use super::table::Csv;
use super::{accuracy_cost, branches, cumulants, fig2, mimicry, mixture, stability_map, transient};
use crate::model::ImpurityProblem;
use crate::{Error, Result};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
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
            FigureName::All => "all",
        }
    }
    /// Every single figure (not `All`).
    pub fn every() -> [FigureName; 9] {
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
        ]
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

/// One written figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Figure.
    pub name: FigureName,
    /// SVG path.
    pub svg: PathBuf,
    /// CSV path.
    pub csv: PathBuf,
    /// Wall seconds spent on it.
    pub seconds: f64,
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

/// MD run of a fig2 point (tracer mode, at each of [`FIG2_MD_PACKINGS`]): at full quality until
/// stationary with this length as cap, the figure's MD budget.
pub fn fig2_md_size(quality: Quality) -> Option<RunSize> {
    match quality {
        Quality::Quick => md_size(quality),
        Quality::Full => Some(RunSize {
            hosts: 2000,
            impurities: 2000,
            collisions_per_particle: 8000.0,
            replicas: 1,
            seed: 1,
        }),
    }
}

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
                collisions_per_particle: if quick { 200.0 } else { 600.0 },
                replicas: if quick { 2 } else { 4 },
                seed: 1,
                sample_interval: 1.0,
            }),
        md: sims.md.map(|_| crate::md::MdSettings {
            hosts: if quick { 1000 } else { 4000 },
            collisions_per_particle: if quick { 100.0 } else { 500.0 },
            ..Default::default()
        }),
    }
}

/// DSMC run size of the coarse deviation grid of the stability map (many points: smaller runs).
pub fn map_dsmc_size(quality: Quality) -> RunSize {
    match quality {
        Quality::Quick => dsmc_size(quality),
        Quality::Full => RunSize {
            hosts: 4000,
            impurities: 2000,
            collisions_per_particle: 300.0,
            replicas: 2,
            seed: 1,
        },
    }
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

fn settings(quality: Quality, sims: &Simulators, extra: serde_json::Value) -> serde_json::Value {
    let req = |size: Option<RunSize>| {
        size.map(|s| super::sim::SimRequest {
            size: s,
            keep_series: false,
            initial: None,
            until_stationary: None,
            md_packings: None,
        })
    };
    json!({
        "quality": format!("{quality:?}").to_lowercase(),
        "dsmc": sims.dsmc.zip(req(Some(dsmc_size(quality)))).map(|(s, r)| s.settings_json(&r)),
        "md": sims.md.zip(req(md_size(quality))).map(|(s, r)| s.settings_json(&r)),
        "figure": extra,
    })
}

fn run_json(r: &RunSize) -> serde_json::Value {
    json!({"hosts": r.hosts, "impurities": r.impurities, "collisions_per_particle": r.collisions_per_particle,
        "replicas": r.replicas, "seed": r.seed})
}

fn md_note(sims: &Simulators, quality: Quality) -> Option<String> {
    match (sims.md.is_some(), md_size(quality).is_some()) {
        (false, _) => Some("MD not available in this build".into()),
        (true, false) => Some("MD skipped at this quality".into()),
        _ => None,
    }
}

fn write(out: &Path, name: FigureName, fig: &Figure, csv: &Csv, t0: Instant) -> Result<Written> {
    let svg = out.join(format!("{}.svg", name.stem()));
    let data = out.join("data");
    std::fs::create_dir_all(&data).map_err(|e| Error::io(&data, e))?;
    let csvp = data.join(format!("{}.csv", name.stem()));
    csv.write(&csvp)?;
    fig.write_svg(&svg)?;
    Ok(Written {
        name,
        svg,
        csv: csvp,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Generate `name` (or all) into `out_dir`.
pub fn generate(
    name: FigureName,
    quality: Quality,
    sims: &Simulators,
    out_dir: &Path,
    quiet: bool,
) -> Result<Vec<Written>> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    if name == FigureName::All {
        // figures share runs (fig2a and cumulants): compute each once
        let dsmc = sims.dsmc.map(Cached::new);
        let md = sims.md.map(Cached::new);
        let cached = Simulators {
            dsmc: dsmc.as_ref().map(|s| s as &dyn Simulator),
            md: md.as_ref().map(|s| s as &dyn Simulator),
        };
        let mut v = Vec::new();
        for n in FigureName::every() {
            v.extend(generate(n, quality, &cached, out_dir, quiet)?);
        }
        return Ok(v);
    }
    let t0 = Instant::now();
    let command = format!(
        "figure {}{}",
        name.stem(),
        if quality == Quality::Quick {
            " --quick"
        } else {
            ""
        }
    );
    let prov = |problem: &ImpurityProblem, extra: serde_json::Value| {
        crate::provenance::provenance(
            &command,
            problem,
            &settings(quality, sims, extra),
            Some(dsmc_size(quality).seed),
        )
    };
    let need_dsmc = || {
        sims.dsmc.ok_or_else(|| {
            Error::InvalidInput(format!(
                "figure {} needs DSMC, which --theory-only leaves out (drop --theory-only)",
                name.stem()
            ))
        })
    };
    let written = match name {
        FigureName::Fig2a | FigureName::Fig2b => {
            let alpha = if name == FigureName::Fig2a { 0.9 } else { 0.7 };
            let (theory_sizes, sim_sizes) = fig2_sizes(alpha, quality);
            let spec = fig2::Fig2Spec {
                alpha,
                theory_sizes,
                md_sizes: if quality == Quality::Quick {
                    sim_sizes.clone()
                } else {
                    // every second DSMC size up to 1.5: beyond, the zero-density pair of
                    // tracer MD runs does not reach stationarity within the MD budget
                    sim_sizes
                        .iter()
                        .step_by(2)
                        .copied()
                        .filter(|&s| s <= 1.5)
                        .collect()
                },
                sim_sizes: sim_sizes.clone(),
                dsmc: sims.dsmc.map(|_| fig2_dsmc_size(quality)),
                md: sims.md.and(fig2_md_size(quality)),
                until_stationary: (quality == Quality::Full).then_some(FIG2_TARGET_STDERR),
                sonine: true,
                md_packings: Some(FIG2_MD_PACKINGS),
            };
            let mut data = fig2::compute(&spec, sims.dsmc, sims.md, quiet)?;
            if sims.dsmc.is_none() {
                data.notes.push("DSMC not available in this build".into());
            }
            data.notes.extend(md_note(sims, quality));
            let fig = fig2::figure(&data, alpha, name.stem());
            let csv = data.to_csv(prov(
                &fig2::scene(alpha, 1.0)?,
                json!({"alpha": alpha, "sim_sizes": sim_sizes, "md_sizes": spec.md_sizes,
                    "mass_ratio": "size_ratio^3",
                    "until_stationary": spec.until_stationary.map(|t| json!({"target_stderr": t})),
                    "dsmc_run": spec.dsmc.map(|r| run_json(&r)), "md_run": spec.md.map(|r| run_json(&r)), "md_packings_extrapolated_to_zero": spec.md_packings.map(|(a, b)| [a, b]),
                    "sonine": "level 2 (quadratic), gaps where not converged or trust poor"}),
            ));
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::Branches => {
            let (lo, hi) = fig2_range(0.9);
            let sizes = fig2::log_grid(lo, hi, if quality == Quality::Quick { 60 } else { 200 });
            let rows = branches::compute(0.9, &sizes)?;
            let fig = branches::figure(&rows, 0.9);
            let csv = branches::to_csv(
                &rows,
                prov(
                    &fig2::scene(0.9, 1.0)?,
                    json!({"alpha": 0.9, "sizes": [lo, hi, sizes.len()]}),
                ),
            );
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::Transient => {
            let problem = seed_scene();
            let spec = transient::TransientSpec {
                problem,
                t_max: if quality == Quality::Quick {
                    20.0
                } else {
                    40.0
                },
                theory_points: 400,
                sim_points: 60,
                dsmc: sims.dsmc.map(|_| dsmc_size(quality)),
            };
            let mut data = transient::compute(&spec, sims.dsmc)?;
            if sims.dsmc.is_none() {
                data.notes.push("DSMC not available in this build".into());
            }
            let fig = transient::figure(
                &data,
                &format!("from equal temperatures: α = 0.9, β = −0.5, κ = 2/5, σ1/σ2 = {SEED_SIZE}, m1/m2 = {}", SEED_SIZE.powi(3)),
            );
            let csv = data.to_csv(prov(&problem, json!({"t_max": spec.t_max})));
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::Cumulants => {
            let dsmc = need_dsmc()?;
            let (_, sizes) = fig2_sizes(0.9, quality);
            let mut data = cumulants::compute(
                0.9,
                &sizes,
                fig2_dsmc_size(quality),
                (quality == Quality::Full).then_some(FIG2_TARGET_STDERR),
                dsmc,
                quiet,
            )?;
            let (theory_sizes, _) = fig2_sizes(0.9, Quality::Quick);
            cumulants::sonine_rows(&mut data, 0.9, &theory_sizes)?;
            let fig = cumulants::figure(&data, 0.9);
            let csv = data.to_csv(prov(
                &fig2::scene(0.9, 1.0)?,
                json!({"alpha": 0.9, "sizes": sizes}),
            ));
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::Mixture => {
            let spec = mixture_spec(quality, sims);
            let mut data = mixture::compute(&spec, quiet)?;
            if spec.dsmc.is_none() {
                data.notes.push("DSMC left out (--theory-only)".into());
            }
            if spec.md.is_none() {
                data.notes.push("MD left out (--theory-only)".into());
            }
            let fig = mixture::figure(&data);
            let csv = data.to_csv(prov(
                &mixture::scene()?,
                json!({"dsmc_x1": spec.dsmc_x1, "md_x1": spec.md_x1, "dsmc": spec.dsmc, "md": spec.md,
                    "pairs": "alpha = 0.9, beta = -0.5 for 11, 12 and 22"}),
            ));
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::Mimicry => {
            let sizes = fig2::log_grid(0.3, 3.0, if quality == Quality::Quick { 24 } else { 80 });
            let sim_sizes = [0.5, 1.5, 2.0, 3.0];
            let dsmc = sims.dsmc.map(|s| (s, dsmc_size(quality)));
            let mut data = mimicry::compute(&sizes, &sim_sizes, dsmc, quiet)?;
            if dsmc.is_none() {
                data.notes.push("DSMC left out (--theory-only)".into());
            }
            let fig = mimicry::figure(&data);
            let csv = data.to_csv(prov(
                &mimicry::set_a(1.0, 1.0)?,
                json!({"sim_sizes": sim_sizes, "sets": mimicry::SET_LABELS}),
            ));
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::StabilityMap => {
            let (nf, nc) = if quality == Quality::Quick {
                (41, 3)
            } else {
                (120, 6)
            }; // no node exactly at sigma1/sigma2 = 1 (ratios exactly 1 sit on a bin edge)
            let fine = stability_map::Grid {
                n_beta: nf,
                n_size: nf,
                size_min: 0.1,
                size_max: 100.0,
                beta_range: (-1.0, 1.0),
            };
            // interior betas only: beta = -1 (no HCS) is shown by the fine theory map
            let coarse = stability_map::Grid {
                n_beta: nc,
                n_size: nc,
                size_min: 0.3,
                size_max: 3.0,
                beta_range: (-0.8, 1.0),
            };
            let mut theory = Vec::new();
            let mut deviation = Vec::new();
            for alpha in [0.9, 0.7] {
                theory.push((alpha, stability_map::theory_map(alpha, &fine)?));
                if let Some(d) = sims.dsmc {
                    deviation.push((
                        alpha,
                        stability_map::deviation_map(
                            alpha,
                            &coarse,
                            map_dsmc_size(quality),
                            d,
                            quiet,
                        )?,
                    ));
                }
            }
            let fig = stability_map::figure(&theory, &deviation);
            let mut csv = stability_map::to_csv(
                &theory,
                &deviation,
                prov(
                    &stability_map::scene(0.9, -0.5, 1.0)?,
                    json!({"fine": format!("{fine:?}"), "coarse": format!("{coarse:?}")}),
                ),
            );
            if sims.dsmc.is_none() {
                csv.notes
                    .push("DSMC not available in this build: deviation map left out".into());
            }
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::AccuracyVsCost => {
            let dsmc = need_dsmc()?;
            let spec = cost_spec(quality, sims);
            let rows = accuracy_cost::compute(&spec, dsmc, sims.md, quiet)?;
            let fig =
                accuracy_cost::figure(&rows, &format!("σ1/σ2 = {SEED_SIZE}, α = 0.9, β = −0.5"));
            let mut csv = accuracy_cost::to_csv(
                &rows,
                prov(
                    &spec.problem,
                    json!({"dsmc_runs": spec.dsmc.len(), "md_runs": spec.md.len()}),
                ),
            );
            csv.notes.extend(md_note(sims, quality));
            write(out_dir, name, &fig, &csv, t0)?
        }
        FigureName::All => unreachable!("handled above"),
    };
    Ok(vec![written])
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
    }
}
