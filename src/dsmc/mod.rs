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
mod species;

pub use classes::{SpeedClasses, CLASSES, THRESHOLDS};
pub use gas::{Gas, Particles};
pub use kernel::{ClassKernel, HostKernel, Ntc, Selector, Sphere, Tally, TracerKernel};
pub use replica::{
    continue_replica, continue_species, run_replica, sample_count, species_view, Carry,
    IntervalRates, ReplicaOptions, ReplicaRun, SpeciesTrack, MAINTENANCE_INTERVAL,
};
pub use report::{
    CollisionFrequencies, CumulantEstimates, DsmcReport, MixtureResults, SpeciesCumulants, Stopped,
};
pub use rng::{replica_seed, splitmix64, FastRng};
pub use settings::{DsmcSettings, InitialState, Selection, INITIAL_RATIO_RANGE, MIN_HOSTS};
pub use species::SpeciesSet;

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
    theory_available(problem)?;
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

/// The initial state of every species of `set` (dsmc.md §3.2, §8): given ratios apply to
/// every species; `--initial theory` takes each tracer species' Maxwellian HCS ratios, and the
/// mixture theory's physical branch for a back-reacting species (at the run's own
/// `x1 = N1/(N1 + N2)`). The host's theta is common to all.
pub fn initial_states(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    opts: &RunOptions,
) -> Result<Vec<InitialState>> {
    let explicit = opts.initial.or(settings.initial);
    let Some(x1) = set
        .back_reacting()
        .then(|| mixture::concentration_of(settings.hosts, settings.impurities))
    else {
        return set
            .problems
            .iter()
            .map(|p| initial_state(p, settings, opts))
            .collect();
    };
    if explicit.is_some() || !settings.initial_theory {
        return Ok(vec![explicit.unwrap_or_default()]);
    }
    theory_available(set.first())?;
    let m = set
        .mixture_at(x1)
        .expect("a back-reacting species has a mixture problem");
    let hcs = crate::theory::mixture::mixture_hcs(&m);
    match hcs.physical_branch() {
        Some(b)
            if [b.theta, b.tau_tr, b.tau_rot]
                .iter()
                .all(|x| x.is_finite() && *x > 0.0) =>
        {
            Ok(vec![InitialState {
                theta: b.theta,
                tau_tr: b.tau_tr,
                tau_rot: b.tau_rot,
            }])
        }
        _ => Err(Error::invalid(
            "initial",
            "theory",
            "ratios THETA,TAU_TR,TAU_ROT: the mixture theory has no physical HCS here",
        )),
    }
}

/// What the disks' DSMC (dsmc.md §9) does not do yet, refused naming the flag and the
/// dimension: the speed classes (their tables are spheres') and `--distributions` (the
/// Maxwellian references of observe::tails are the spheres' chi-square laws); `--initial
/// theory` is refused by [`theory_available`].
fn disks_supported(set: &SpeciesSet, settings: &DsmcSettings, distributions: bool) -> Result<()> {
    if set.first().dimension.is_three() {
        return Ok(());
    }
    settings.check_dimension(set.first().dimension)?;
    if distributions {
        return Err(Error::given(
            "--distributions",
            "not with --dimension 2 (the Maxwellian references of the c^2 and w^2 histograms are those of spheres)",
        ));
    }
    Ok(())
}

/// `--initial theory` needs the theory in the problem's dimension: the Maxwellian theory is
/// dimension-aware (production-rates.md §3.2), so every dimension has it.
fn theory_available(_problem: &ImpurityProblem) -> Result<()> {
    Ok(())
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
    set: &SpeciesSet,
    settings: &DsmcSettings,
    inits: &[InitialState],
    ck: &Checkpointing,
) -> Result<(usize, Vec<Option<ReplicaRun>>, Vec<bool>)> {
    let n_cap = sample_count(settings);
    let Some(path) = &ck.resume else {
        let upto = if settings.until_stationary {
            first_chunk(settings).min(n_cap)
        } else {
            n_cap
        };
        let runs = (0..settings.replicas).map(|_| None).collect();
        return Ok((upto, runs, vec![false; set.len()]));
    };
    let c = checkpoint::load(path, set, settings, inits)?;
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
    let mut passed = c.passed;
    passed.resize(set.len(), false);
    Ok((upto, c.runs.into_iter().map(Some).collect(), passed))
}

/// Every replica on to `upto` samples; with checkpoints, paused every `every` seconds to write
/// one (dsmc.md §5.2: a paused replica continues with the same numbers).
#[allow(clippy::too_many_arguments)]
fn run_chunk(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    inits: &[InitialState],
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
                continue_species(set, settings, inits, r, &ropts, tick, prev, header.upto)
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

/// The chunk's reports (one per species) say whether to stop; `None`: run the next chunk.
/// `passed[k]`: species `k` has converged at some chunk so far (updated here). The run goes on
/// until every species has converged once, or the cap (dsmc.md eq. 8.5); a species that has
/// converged keeps being sampled (its final estimates use the whole run) and is reported
/// `stationary`. Latching the verdict keeps N species from running on by N times the false
/// alarms of one (measured: 4 species without it ran 3.4 times longer than the slowest alone).
fn verdict(
    mut reports: Vec<DsmcReport>,
    settings: &DsmcSettings,
    upto: usize,
    passed: &mut [bool],
) -> Option<Vec<DsmcReport>> {
    if reports.iter().any(|r| r.interrupted) || !settings.until_stationary {
        return Some(reports);
    }
    for (p, r) in passed.iter_mut().zip(&reports) {
        *p = *p || converged(r, settings.target_stderr, settings.impurities > 0);
    }
    let all = passed.iter().all(|x| *x);
    if !all && upto < sample_count(settings) {
        return None;
    }
    for (report, ok) in reports.iter_mut().zip(passed.iter().copied()) {
        if ok {
            report.stopped = Stopped::Stationary;
            continue;
        }
        report.stopped = Stopped::Cap;
        if report.stationary {
            report.nonstationary.push(format!(
                "cap: --collisions-per-particle {} reached before every ratio had a relative standard error <= --target-stderr {}",
                settings.collisions_per_particle, settings.target_stderr
            ));
        }
        report.stationary = false;
    }
    Some(reports)
}

/// One report per species of the replicas `done` (dsmc.md eq. 8.4): species `k` analysed as
/// the tracer limit of its own view; a mixture's report carries its own results too.
fn reports(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    done: &[ReplicaRun],
    keep_series: bool,
) -> Vec<DsmcReport> {
    let one = |runs: &[ReplicaRun]| {
        report::build(
            runs,
            settings.impurities,
            settings.sample_interval,
            keep_series,
            0.0,
            set.back_reacting(),
        )
    };
    if set.len() == 1 {
        let mut r = one(done);
        if set.back_reacting() {
            r.mixture = Some(report::mixture_results(
                done,
                settings.hosts,
                settings.impurities,
                settings.sample_interval,
            ));
        }
        return vec![r];
    }
    (0..set.len())
        .map(|k| {
            let views: Vec<ReplicaRun> = done.iter().map(|r| species_view(r, k)).collect();
            one(&views)
        })
        .collect()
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
    let mut r = simulate_species_sampling(
        &SpeciesSet::tracer(problem),
        settings,
        opts,
        ck,
        distributions,
    )?;
    Ok(r.remove(0))
}

/// The one driver (dsmc.md §8): the host with every species of `set` (one-sided tracers, or
/// one back-reacting species), in chunks until every species passes its verdict with
/// `settings.until_stationary`, with checkpoints as [`simulate_checkpointed`]. One report per
/// species, each with the keys of the tracer limit; `settings.impurities` particles of each.
///
/// Errors: as [`simulate`]; a mixture needs at least 2 particles of species 1 and refuses
/// `--selection classes` (the class tables do not follow 12 collisions).
pub fn simulate_species(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    opts: &RunOptions,
    ck: &Checkpointing,
) -> Result<Vec<DsmcReport>> {
    simulate_species_sampling(set, settings, opts, ck, false)
}

/// [`simulate_species`], with `distributions` the histograms of [`simulate_sampling`] (one
/// tracer species only: they describe the host and species 1).
pub fn simulate_species_sampling(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    opts: &RunOptions,
    ck: &Checkpointing,
    distributions: bool,
) -> Result<Vec<DsmcReport>> {
    settings.validate()?;
    set.validate()?;
    if settings.impurities > 0 && !set.back_reacting() {
        for p in &set.problems {
            p.check_tracers_have_a_host_hcs()?;
        }
    }
    if set.len() > 1 {
        DsmcSettings {
            impurities: settings.impurities * set.len(),
            ..settings.clone()
        }
        .validate()?;
    }
    if (ck.checkpoint.is_some() || ck.resume.is_some()) && settings.selection == Selection::Classes
    {
        return Err(Error::invalid(
            "--selection",
            "classes",
            "ntc or sphere with --checkpoint/--resume (the speed-class tables are not stored)",
        ));
    }
    disks_supported(set, settings, distributions)?;
    if distributions && (ck.checkpoint.is_some() || ck.resume.is_some()) {
        return Err(Error::given(
            "--distributions",
            "not with --checkpoint/--resume (the histograms are not stored in checkpoints)",
        ));
    }
    if distributions && (set.len() > 1 || set.back_reacting()) {
        return Err(Error::given(
            "--distributions",
            "only with one tracer species (not with --size-ratios or --concentration)",
        ));
    }
    if set.back_reacting() {
        if settings.selection == Selection::Classes {
            return Err(Error::invalid(
                "--selection",
                "classes",
                "ntc or sphere with --concentration (the speed classes of the hosts do not follow their 12 collisions)",
            ));
        }
        if settings.impurities < 2 {
            return Err(Error::invalid(
                "impurities",
                settings.impurities,
                "at least 2 particles of species 1 in a mixture (11 pairs)",
            ));
        }
    }
    let inits = initial_states(set, settings, opts)?;
    for i in &inits {
        i.validate()?;
    }
    let t0 = Instant::now();
    let n_cap = sample_count(settings);
    let (mut upto, mut runs, mut passed) = begin(set, settings, &inits, ck)?;
    let pb = if settings.until_stationary {
        // the length is the cap: the time left is an upper bound
        crate::io::progress_bar_up_to((settings.replicas * n_cap) as u64, "dsmc", opts.quiet)
    } else {
        crate::io::progress_bar((settings.replicas * n_cap) as u64, "dsmc", opts.quiet)
    };
    pb.set_position(
        runs.iter()
            .flatten()
            .map(|r| r.series.len() as u64 - 1)
            .sum(),
    );
    let tick = || pb.inc(1);
    let mut header = checkpoint::Header::new(set, settings, &inits, upto);
    let mut last_ckpt = Instant::now();
    let mut saves = crate::counters::Counters::default();
    let (reports, done) = loop {
        header.upto = upto;
        if set.len() > 1 {
            header.passed.clone_from(&passed);
        }
        let done = run_chunk(
            set,
            settings,
            &inits,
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
        let reports = reports(set, settings, &done, opts.keep_series);
        if let Some(reports) = verdict(reports, settings, upto, &mut passed) {
            break (reports, done);
        }
        upto = ((upto as f64 * CHUNK_GROWTH).ceil() as usize).min(n_cap);
        runs = done.into_iter().map(Some).collect();
    };
    pb.finish_and_clear();
    let mut reports = reports;
    if let Some((path, _)) = &ck.checkpoint {
        saves.time("checkpoint", || checkpoint::save(path, &header, &done))?;
        for r in &mut reports {
            r.timings.merge(&saves);
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    for r in &mut reports {
        r.wall_seconds = wall;
    }
    Ok(reports)
}
