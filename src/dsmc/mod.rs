//! Homogeneous DSMC of the host (Boltzmann) and tracer impurities (Boltzmann-Lorentz) in the
//! scaled homogeneous cooling state (derivations/dsmc.md).
//!
//! * No positions, no cells: the HCS is uniform (§1).
//! * Host-host pairs by Bird's no-time-counter majorant scheme with an exact, always-valid
//!   bound on relative speeds, and `sigma_hat` drawn from its exact conditional density
//!   (§2, eqs. 2.3-2.5); the textbook uniform-sphere variant ([`Selection::Sphere`], eq. 2.6)
//!   is kept as an independent route, and so is the exact speed-class majorant
//!   ([`Selection::Classes`], §2.4, eqs. 2.10-2.14: 1.7 candidates per collision instead of 4.3,
//!   but slower per collision on the machines measured, §7).
//! * Tracers collide with copies of uniformly chosen hosts at the Boltzmann-Lorentz rate;
//!   tracer and host candidate counts follow from the ratio of their majorants (eqs. 2.7-2.9).
//! * Every collision goes through the one rule [`crate::collision::PairRule`].
//! * Scaled HCS: after each sample all velocities and spins are rescaled by one factor
//!   restoring `T2tr = 1` — virtually (eq. 3.7), and for real, with the host drift removed,
//!   whenever the stored `T2tr` leaves `[1/2, 2]` (§3).
//! * Measurement through [`crate::observe`]; replicas in parallel (rayon), seeds per replica
//!   from the run seed, so results do not depend on the thread count (§4, §5).
//!
//! ```
//! use roughgas::dsmc::{simulate, DsmcSettings, RunOptions};
//! let p = roughgas::ImpurityProblem::paper_scene();
//! let s = DsmcSettings { hosts: 200, impurities: 200, collisions_per_particle: 20.0, replicas: 1, ..Default::default() };
//! let r = simulate(&p, &s, &RunOptions { quiet: true, ..Default::default() }).unwrap();
//! assert!(r.theta.mean > 0.0 && r.collisions > 0);
//! ```

pub mod checkpoint;
mod classes;
mod gas;
mod kernel;
pub mod mixture;
mod paired;
mod replica;
mod report;
mod rng;
mod settings;

pub use classes::{SpeedClasses, CLASSES, THRESHOLDS};
pub use gas::{Gas, Particles};
pub use kernel::{ClassKernel, HostKernel, Ntc, Selector, Sphere, Tally, TracerKernel};
pub use replica::{
    continue_replica, run_replica, sample_count, Carry, IntervalRates, ReplicaOptions, ReplicaRun,
    MAINTENANCE_INTERVAL,
};
pub use report::{CollisionFrequencies, CumulantEstimates, DsmcReport, SpeciesCumulants, Stopped};
pub use rng::{replica_seed, splitmix64, FastRng};
pub use settings::{DsmcSettings, InitialState, Selection};

use crate::model::ImpurityProblem;
use crate::{Error, Result};
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of a run that are not method settings.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// No progress bar.
    pub quiet: bool,
    /// Fill `DsmcReport::series` (replica-averaged samples).
    pub keep_series: bool,
    /// Initial ratios; overrides `settings.initial`; default equal temperatures (1, 1, 1).
    pub initial: Option<InitialState>,
}

/// Checkpoints of a run (dsmc.md §5.2; `--checkpoint FILE --every SECONDS`, `--resume FILE`).
#[derive(Debug, Clone, Default)]
pub struct Checkpointing {
    /// Write the full state to this file every so many wall-clock seconds, on interruption
    /// and at the end.
    pub checkpoint: Option<(PathBuf, f64)>,
    /// Continue the run stored in this file.
    pub resume: Option<PathBuf>,
}

/// The initial state a run with these settings and options starts from: the options', else
/// the settings' ratios, else (with `initial_theory`) the Maxwellian theory's HCS ratios
/// (dsmc.md §3.2), else equal temperatures.
pub fn initial_state(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    opts: &RunOptions,
) -> Result<InitialState> {
    if let Some(i) = opts.initial.or(settings.initial) {
        return Ok(i);
    }
    if !settings.initial_theory {
        return Ok(InitialState::default());
    }
    let host = crate::theory::host_hcs(problem);
    let imp = crate::theory::impurity_hcs(problem);
    let theta = host.theta().filter(|t| t.is_finite() && *t > 0.0);
    let (tau_tr, tau_rot) = (imp.tau_tr(), imp.tau_rot());
    match (tau_tr, tau_rot) {
        (Some(tt), Some(tr)) if theta.is_some() => Ok(InitialState {
            theta: theta.unwrap_or(1.0),
            tau_tr: tt,
            tau_rot: tr,
        }),
        _ if settings.impurities == 0 && theta.is_some() => Ok(InitialState {
            theta: theta.unwrap_or(1.0),
            ..Default::default()
        }),
        _ => Err(Error::invalid(
            "initial",
            "theory",
            "ratios THETA,TAU_TR,TAU_ROT: the Maxwellian theory has no physical HCS here",
        )),
    }
}

/// Samples of the first chunk of an `until_stationary` run (dsmc.md §5.1): 100 collisions per
/// particle, at least 64 samples.
fn first_chunk(settings: &DsmcSettings) -> usize {
    ((100.0 / settings.sample_interval).ceil() as usize).max(64)
}

/// Each further chunk grows the run by this factor (dsmc.md §5.1): the run stops at most this
/// factor past the length it needed, and is analysed `O(log)` times.
pub const CHUNK_GROWTH: f64 = 1.5;

/// Every reported ratio stationary with relative standard error at most `target`.
fn converged(r: &DsmcReport, target: f64, impurities: bool) -> bool {
    let ok = |e: &crate::observe::Estimate| e.stationary && e.relative_stderr() <= target;
    r.stationary && ok(&r.theta) && (!impurities || (ok(&r.tau_tr) && ok(&r.tau_rot)))
}

/// Run `settings.replicas` independent replicas in parallel and analyse them; with
/// `settings.until_stationary`, in chunks until every reported ratio passes the verdict at
/// `settings.target_stderr`, `collisions_per_particle` the cap (dsmc.md §5.1).
///
/// Errors: invalid settings (naming the flag); a degenerate state (e.g. all host velocities
/// vanished). An interruption request ([`crate::interrupt`]) stops every replica at its next
/// safe point; the report then holds what was sampled and `interrupted = true`.
pub fn simulate(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    opts: &RunOptions,
) -> Result<DsmcReport> {
    simulate_checkpointed(problem, settings, opts, &Checkpointing::default())
}

/// The chunk schedule and replicas of a run, fresh or from a checkpoint.
fn begin(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    init: &InitialState,
    ck: &Checkpointing,
) -> Result<(usize, Vec<Option<ReplicaRun>>)> {
    let n_cap = sample_count(settings);
    let Some(path) = &ck.resume else {
        let upto = if settings.until_stationary {
            first_chunk(settings).min(n_cap)
        } else {
            n_cap
        };
        return Ok((upto, (0..settings.replicas).map(|_| None).collect()));
    };
    let c = checkpoint::load(path, problem, settings, init)?;
    let done = c.runs.iter().map(|r| r.series.len() - 1).max().unwrap_or(0);
    if done > n_cap {
        return Err(Error::invalid(
            "collisions-per-particle",
            settings.collisions_per_particle,
            format!(
                "at least the {} collisions per particle the checkpoint {} has already run",
                done as f64 * settings.sample_interval,
                path.display()
            ),
        ));
    }
    let upto = if settings.until_stationary {
        c.upto.clamp(done, n_cap)
    } else {
        n_cap
    };
    Ok((upto, c.runs.into_iter().map(Some).collect()))
}

/// Every replica on to `upto` samples; with checkpoints, paused every `every` seconds to write
/// one (dsmc.md §5.2: a paused replica continues with the same numbers).
#[allow(clippy::too_many_arguments)]
fn run_chunk(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    init: &InitialState,
    ck: &Checkpointing,
    header: &checkpoint::Header,
    tick: &(dyn Fn() + Sync),
    mut runs: Vec<Option<ReplicaRun>>,
    last_ckpt: &mut Instant,
    saves: &mut crate::counters::Counters,
    distributions: bool,
) -> Result<Vec<ReplicaRun>> {
    loop {
        let ropts = ReplicaOptions {
            distributions,
            pause_at: ck
                .checkpoint
                .as_ref()
                .map(|(_, every)| *last_ckpt + Duration::from_secs_f64(*every)),
            ..Default::default()
        };
        let done: Vec<ReplicaRun> = runs
            .into_par_iter()
            .enumerate()
            .map(|(r, prev)| {
                continue_replica(problem, settings, init, r, &ropts, tick, prev, header.upto)
            })
            .collect();
        let stopped = done.iter().any(|r| r.interrupted || r.failure.is_some());
        match &ck.checkpoint {
            Some((path, _)) if !stopped && done.iter().any(|r| r.paused) => {
                saves.time("checkpoint", || checkpoint::save(path, header, &done))?;
                *last_ckpt = Instant::now();
                runs = done.into_iter().map(Some).collect();
            }
            _ => return Ok(done),
        }
    }
}

/// The chunk's report says whether to stop; `None`: run the next chunk.
fn verdict(mut report: DsmcReport, settings: &DsmcSettings, upto: usize) -> Option<DsmcReport> {
    if report.interrupted || !settings.until_stationary {
        return Some(report);
    }
    if converged(&report, settings.target_stderr, settings.impurities > 0) {
        report.stopped = Stopped::Stationary;
        return Some(report);
    }
    if upto >= sample_count(settings) {
        report.stopped = Stopped::Cap;
        if report.stationary {
            report.nonstationary.push(format!(
                "cap: --collisions-per-particle {} reached before every ratio had a relative standard error <= --target-stderr {}",
                settings.collisions_per_particle, settings.target_stderr
            ));
        }
        report.stationary = false;
        return Some(report);
    }
    None
}

/// [`simulate`] with checkpoints (dsmc.md §5.2): `ck.resume` continues a stored run (the same
/// scene, settings and initial state; only `collisions_per_particle` may change), and
/// `ck.checkpoint` writes the full state every so many seconds, on interruption and at the
/// end. The numbers are bit-identical to an uninterrupted run.
pub fn simulate_checkpointed(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    opts: &RunOptions,
    ck: &Checkpointing,
) -> Result<DsmcReport> {
    simulate_sampling(problem, settings, opts, ck, false)
}

/// [`simulate_checkpointed`], with `distributions` also the histograms of c^2 and w^2 of
/// both species at every sample, pooled after the moments' transient cuts into
/// `DsmcReport::distributions` (`--distributions`, observables.md §4). Not with checkpoints
/// (the histograms are not stored in them).
pub fn simulate_sampling(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    opts: &RunOptions,
    ck: &Checkpointing,
    distributions: bool,
) -> Result<DsmcReport> {
    settings.validate()?;
    if (ck.checkpoint.is_some() || ck.resume.is_some()) && settings.selection == Selection::Classes
    {
        return Err(Error::invalid(
            "--selection",
            "classes",
            "ntc or sphere with --checkpoint/--resume (the speed-class tables are not stored)",
        ));
    }
    if distributions && (ck.checkpoint.is_some() || ck.resume.is_some()) {
        return Err(Error::invalid(
            "--distributions",
            "given",
            "not with --checkpoint/--resume (the histograms are not stored in checkpoints)",
        ));
    }
    let init = initial_state(problem, settings, opts)?;
    init.validate()?;
    let t0 = Instant::now();
    let n_cap = sample_count(settings);
    let (mut upto, mut runs) = begin(problem, settings, &init, ck)?;
    let pb = crate::io::progress_bar((settings.replicas * n_cap) as u64, "dsmc", opts.quiet);
    pb.set_position(
        runs.iter()
            .flatten()
            .map(|r| r.series.len() as u64 - 1)
            .sum(),
    );
    let tick = || pb.inc(1);
    let mut header = checkpoint::Header {
        version: env!("CARGO_PKG_VERSION").into(),
        problem: *problem,
        settings: settings.clone(),
        initial: init,
        upto,
    };
    let mut last_ckpt = Instant::now();
    let mut saves = crate::counters::Counters::default();
    let (report, done) = loop {
        header.upto = upto;
        let done = run_chunk(
            problem,
            settings,
            &init,
            ck,
            &header,
            &tick,
            runs,
            &mut last_ckpt,
            &mut saves,
            distributions,
        )?;
        if let Some((r, msg)) = done
            .iter()
            .enumerate()
            .find_map(|(r, x)| x.failure.as_ref().map(|m| (r, m)))
        {
            pb.finish_and_clear();
            return Err(Error::Simulation(format!("replica {r}: {msg}")));
        }
        let report = report::build(
            &done,
            settings.impurities,
            settings.sample_interval,
            opts.keep_series,
            0.0,
        );
        if let Some(report) = verdict(report, settings, upto) {
            break (report, done);
        }
        upto = ((upto as f64 * CHUNK_GROWTH).ceil() as usize).min(n_cap);
        runs = done.into_iter().map(Some).collect();
    };
    pb.finish_and_clear();
    let mut report = report;
    if let Some((path, _)) = &ck.checkpoint {
        saves.time("checkpoint", || checkpoint::save(path, &header, &done))?;
        report.timings.merge(&saves);
    }
    report.wall_seconds = t0.elapsed().as_secs_f64();
    Ok(report)
}
