//! The driver: events up to each sampling point, then measure (same observer as DSMC), test
//! homogeneity, rescale (derivations/md.md §4-§6), poll interruption, write checkpoints.

use super::pool::{LoopEnd, Trajectory};
use super::report::*;
use super::state::RunState;
use super::{checkpoint, MdSettings};
use crate::counters::Counters;
use crate::io::ProgressBar;
use crate::model::ImpurityProblem;
use crate::observe::{analyze_coupled, Observation};
use crate::{interrupt, Result};
use std::time::Instant;

/// Clock of sample `k`: `k * sample_every`, the last one clamped to the run length (eq. 4.1),
/// so that no sampling interval can run a run past its length.
fn sample_clock(k: u64, s: &MdSettings) -> f64 {
    (k as f64 * s.sample_every).min(s.collisions_per_particle)
}

/// Host collisions at clock `c` (collisions per host particle).
fn clock_threshold(c: f64, s: &MdSettings) -> u64 {
    (c * s.hosts as f64 / 2.0).round() as u64
}

/// Host collisions at which sample `k` is taken (eq. 4.1).
pub fn sample_threshold(k: u64, s: &MdSettings) -> u64 {
    clock_threshold(sample_clock(k, s), s)
}

/// Number of the last sample: the first clock >= collisions_per_particle.
pub fn last_sample(s: &MdSettings) -> u64 {
    (s.collisions_per_particle / s.sample_every - 1e-9)
        .ceil()
        .max(0.0) as u64
}

/// Longest stretch between two rescalings, in collisions per host particle: a longer sampling
/// interval is cut into equal stretches with a rescaling (no sample) after each (eq. 4.2a), so
/// the energy never drops by more than a factor ~exp(-zeta* 0.5) between rescalings.
pub const MAX_RESCALE_INTERVAL: f64 = 0.5;

/// Host-collision thresholds of the rescaling stops up to and including sample `k`.
fn stops(k: u64, s: &MdSettings) -> Vec<u64> {
    let (c0, c1) = (sample_clock(k.saturating_sub(1), s), sample_clock(k, s));
    let parts = ((c1 - c0) / MAX_RESCALE_INTERVAL).ceil().max(1.0) as u64;
    (1..=parts)
        .map(|j| {
            if j == parts {
                clock_threshold(c1, s)
            } else {
                clock_threshold(c0 + (c1 - c0) * j as f64 / parts as f64, s)
            }
        })
        .collect()
}

/// Events per host collision a healthy run needs, at most (eq. 4.5): each host collision comes
/// with ~2 N1/N2 impurity collisions, and every flight crosses ~3 lambda/w cell walls. The
/// stall guard allows 100 times this.
fn expected_events_per_collision(st: &RunState, s: &MdSettings) -> f64 {
    let e = &st.engine;
    let fluid = (0..e.len()).filter(|&i| e.in_fluid(i)).count() as f64;
    let dim = e.dimension();
    let lambda = super::init::mean_free_path(super::init::number_density(fluid, e.l, dim), dim);
    let w = e.l / e.m as f64;
    let d = dim.d_t() as f64;
    (1.0 + 2.0 * s.impurities as f64 / s.hosts as f64) * (3.0 + d * lambda / w)
}

/// How a stretch of events ended.
enum Advance {
    Reached,
    Interrupted,
    Failed(Failure),
}

/// Run events until `target` host collisions; the stall guard fires after `max_events`.
fn advance_to(st: &mut RunState, target: u64, max_events: u64, expected: f64) -> Advance {
    let ev0 = st.engine.counts.events;
    let n0 = st.engine.n22();
    while st.engine.n22() < target {
        if !st.engine.step() {
            return Advance::Failed(Failure::new(
                Stopped::AtRest,
                "no pending events (all particles at rest)",
            ));
        }
        if let Some(c) = &st.engine.collapse {
            return Advance::Failed(Failure::new(Stopped::Collapse, c.clone()));
        }
        if st.engine.counts.events & 0xfffff == 0 {
            if interrupt::requested() {
                return Advance::Interrupted;
            }
            if st.engine.counts.events > max_events {
                let done = st.engine.n22() - n0;
                return Advance::Failed(Failure::new(Stopped::Stalled, format!(
                    "stalled: {} events for {done} host collisions ({} host collisions short of the next stop), more than 100 times the ~{expected:.0} events per host collision expected at this density and cell size; likely inelastic collapse",
                    st.engine.counts.events - ev0,
                    target - st.engine.n22()
                )));
            }
        }
    }
    Advance::Reached
}

/// The ratios `--until-stationary` waits for: theta, and tau_tr, tau_rot when there are
/// impurities (tau_rot only where defined: finite at every sample).
fn ratio_series(st: &RunState, s: &MdSettings) -> Vec<Vec<f64>> {
    let obs: Vec<&Observation> = st.samples.iter().map(|x| &x.observation).collect();
    let series =
        |f: &dyn Fn(&Observation) -> f64| -> Vec<f64> { obs.iter().map(|o| f(o)).collect() };
    let mut out = vec![series(&|o| o.theta())];
    if s.impurities > 0 {
        out.push(series(&|o| o.tau_tr()));
        let rot = series(&|o| o.tau_rot());
        if rot.iter().all(|x| x.is_finite()) {
            out.push(rot);
        }
    }
    out
}

/// Every reported ratio stationary (the observer's verdict on the whole series) with
/// relative standard error <= target, the gas homogeneous (md.md §4, eq. 4.6).
fn converged(st: &RunState, s: &MdSettings) -> bool {
    converged_pooled(&[st], s)
}

/// [`converged`] of replicas pooled (md.md eq. 6.1a): no replica failed, every fluid sample of
/// every replica homogeneous, and the replicas' ratio series, pooled by the report's own
/// analysis (`analyze_coupled` over the replicas, md/pool.rs), every one stationary with
/// relative standard error <= target (tau_rot only where finite in every replica). One
/// replica is exactly the single trajectory's check.
fn converged_pooled(states: &[&RunState], s: &MdSettings) -> bool {
    if states.iter().any(|st| st.failure.is_some()) {
        return false;
    }
    let homogeneous = !states.iter().any(|st| {
        st.samples.iter().skip(1).any(|x| {
            x.homogeneity
                .violation(s.flow_threshold, s.density_threshold)
                .is_some()
        })
    });
    // the same coupled analysis as the report's (observables.md eq. 2.5b, md/pool.rs):
    // per ratio, the series of every replica
    let per: Vec<Vec<Vec<f64>>> = states.iter().map(|st| ratio_series(st, s)).collect();
    let n = per.iter().map(|x| x.len()).min().unwrap_or(0);
    let mut ratios = (0..n).map(|j| per.iter().map(|x| x[j].clone()).collect::<Vec<_>>());
    let host: Vec<Vec<Vec<f64>>> = ratios.next().into_iter().collect();
    let imp: Vec<Vec<Vec<f64>>> = ratios.collect();
    let acts_back = s.impurity_mode == super::ImpurityMode::Mixture;
    let (h, i) = analyze_coupled(&host, &imp, s.sample_every, acts_back);
    homogeneous
        && h.iter().chain(&i).all(|e| {
            e.stationary && e.mean.is_finite() && e.stderr <= s.target_stderr * e.mean.abs()
        })
}

/// Sample count at which the until-stationary check after the one at `k` samples comes
/// (md.md §4): 10 collisions per particle or 10 % of the run later, whichever is more.
fn following_check(k: u64, s: &MdSettings) -> u64 {
    (k + (10.0 / s.sample_every).ceil() as u64).max(k + k / 10)
}

/// How the stretch of events up to one sample ended.
enum Stretch {
    Reached,
    Interrupted,
    Failed,
}

/// Events through the rescaling stops of sample `k` (eq. 4.2a), rescaling at each inner
/// stop; stops already passed before a resume are skipped. A stop mid-interval (interruption,
/// failure) leaves a consistent state and takes no sample.
fn run_stops(
    st: &mut RunState,
    s: &MdSettings,
    k: u64,
    expected: f64,
    counters: &mut Counters,
) -> Stretch {
    let stops = stops(k, s);
    let n_stops = stops.len();
    for (j, target) in stops.into_iter().enumerate() {
        if target <= st.engine.n22() && j + 1 < n_stops {
            continue; // done before a resume
        }
        if j > 0 && interrupt::requested() {
            return Stretch::Interrupted;
        }
        let short = target.saturating_sub(st.engine.n22());
        let max_events =
            st.engine.counts.events + (100.0 * expected * short as f64) as u64 + 10_000_000;
        match advance_to(st, target, max_events, expected) {
            Advance::Reached => {}
            Advance::Interrupted => return Stretch::Interrupted,
            Advance::Failed(why) => {
                st.failure = Some(why);
                return Stretch::Failed;
            }
        }
        if j + 1 < n_stops {
            counters.time("rescale", || st.rescale());
        }
    }
    Stretch::Reached
}

/// Events to sample `k` and the sample (md.md §4): false when the stretch was interrupted
/// (`end.interrupted` set) or failed (`st.failure` set), no sample taken then.
fn step_sample(
    st: &mut RunState,
    s: &MdSettings,
    k: u64,
    expected: f64,
    counters: &mut Counters,
    end: &mut LoopEnd,
) -> bool {
    let t0 = Instant::now();
    let c0 = st.engine.collisions();
    let (e0, x0, s0) = (
        st.engine.counts.events,
        st.engine.counts.crossings,
        st.engine.counts.stale,
    );
    let stretch = run_stops(st, s, k, expected, counters);
    end.loop_seconds += t0.elapsed().as_secs_f64();
    end.loop_collisions += st.engine.collisions() - c0;
    end.loop_events += st.engine.counts.events - e0;
    end.loop_crossings += st.engine.counts.crossings - x0;
    end.loop_stale += st.engine.counts.stale - s0;
    match stretch {
        Stretch::Reached => {}
        Stretch::Interrupted => {
            end.interrupted = true;
            return false;
        }
        Stretch::Failed => return false,
    }
    let (a, b, c) = st.sample(s);
    counters.add("observe", a);
    counters.add("detector", b);
    counters.add("rescale", c);
    true
}

/// Samples until the last (or stationary, interrupted, failed): events to each sample,
/// measure, the until-stationary check, periodic checkpoints (md.md §4-§6).
fn sample_loop(
    problem: &ImpurityProblem,
    st: &mut RunState,
    s: &MdSettings,
    opts: &RunOptions,
    counters: &mut Counters,
) -> Result<LoopEnd> {
    let last = last_sample(s);
    let label = opts.progress.as_ref().map_or("md", |(_, l)| l.as_str());
    let mut pb = crate::io::progress_bar(last, label, opts.quiet);
    if let (Some((group, _)), false) = (&opts.progress, pb.is_hidden()) {
        pb = group.add(pb);
    }
    let mut k = st.samples.len() as u64; // index of the next sample
    pb.set_position(k.saturating_sub(1).min(last));
    let mut last_ckpt = Instant::now();
    let mut end = LoopEnd::default();
    let expected = expected_events_per_collision(st, s);
    let mut next_check = 0u64;
    while k <= last && st.failure.is_none() && st.engine.collapse.is_none() {
        if interrupt::requested() {
            end.interrupted = true;
            break;
        }
        if !step_sample(st, s, k, expected, counters, &mut end) {
            break;
        }
        k += 1;
        pb.set_position(k - 1);
        // the check also runs at the last sample, the cap (md.md §10, eq. 4.6b; as DSMC's
        // last chunk, dsmc.md §5.1)
        if s.until_stationary && (k >= next_check || k > last) {
            next_check = following_check(k, s);
            if converged(st, s) {
                end.reached_stationary = true;
                break;
            }
        }
        if let Some((path, every)) = &opts.checkpoint {
            if last_ckpt.elapsed().as_secs_f64() >= *every && k <= last {
                counters.time("checkpoint", || checkpoint::save(path, problem, s, st))?;
                last_ckpt = Instant::now();
            }
        }
    }
    pb.finish_and_clear();
    Ok(end)
}

/// The engine's per-stage timing samples as a breakdown of the measured event-loop time
/// `loop_seconds`: the sampled stages cover a timed event from its pop to its last calendar
/// update, so their shares are the stages' shares of the loop. A timed event itself runs
/// slower than an untimed one (the clock reads break the overlap of one event's memory
/// accesses with the next; measured: sampled stages x 64 = 1.3 x the loop at N2 = 10^4), so
/// the shares, not the sampled seconds scaled by events/timed, are what the samples measure.
fn add_stage_timings(st: &RunState, loop_seconds: f64, counters: &mut Counters) {
    let stage = st.engine.stage;
    let sampled = stage.predict + stage.calendar + stage.collide + stage.cells;
    if stage.timed > 0 && sampled > 0.0 {
        let f = loop_seconds / sampled;
        counters.add("events:predict", stage.predict * f);
        counters.add("events:calendar", stage.calendar * f);
        counters.add("events:collide", stage.collide * f);
        counters.add("events:cells", stage.cells * f);
    }
}

/// Run one trajectory of `settings` (its own seed; a fresh start or `opts.resume`).
fn trajectory(
    problem: &ImpurityProblem,
    settings: &MdSettings,
    opts: &RunOptions,
    distributions: bool,
) -> Result<Trajectory> {
    let mut counters = Counters::default();
    let mut st = match &opts.resume {
        Some(path) => counters.time("checkpoint", || checkpoint::load(path, problem, settings))?,
        None => counters.time("init", || RunState::new(problem, settings))?,
    };
    if distributions {
        st.distributions = Some(Box::default());
    }
    let end = sample_loop(problem, &mut st, settings, opts, &mut counters)?;
    if let Some((path, _)) = &opts.checkpoint {
        counters.time("checkpoint", || {
            checkpoint::save(path, problem, settings, &st)
        })?;
    }
    counters.add("events", end.loop_seconds);
    add_stage_timings(&st, end.loop_seconds, &mut counters);
    Ok(Trajectory {
        state: st,
        end,
        counters,
    })
}

/// One replica of a lockstep run (md.md eq. 6.1a): its own trajectory, bookkeeping and timing.
struct Lockstep {
    st: RunState,
    end: LoopEnd,
    counters: Counters,
    expected: f64,
}

impl Lockstep {
    /// Samples until `upto` samples (or the last, an interruption, a failure); replica 0
    /// moves the progress bar.
    fn advance(&mut self, s: &MdSettings, upto: u64, last: u64, pb: Option<&ProgressBar>) {
        let mut k = self.st.samples.len() as u64;
        while k < upto
            && k <= last
            && self.st.failure.is_none()
            && self.st.engine.collapse.is_none()
        {
            if interrupt::requested() {
                self.end.interrupted = true;
                return;
            }
            let (st, counters, end) = (&mut self.st, &mut self.counters, &mut self.end);
            if !step_sample(st, s, k, self.expected, counters, end) {
                return;
            }
            k += 1;
            if let Some(pb) = pb {
                pb.set_position(k - 1);
            }
        }
    }
}

/// `--replicas R --until-stationary` (md.md eq. 6.1a): the R replicas (seeds as in
/// [`replica_settings`]) advance in parallel in lockstep chunks to the same sample count, the
/// chunk ends those of the single-trajectory check ([`following_check`], and the cap, eq.
/// 4.6b); after each chunk
/// one pooled verdict ([`converged_pooled`]) stops them all. The chunk ends depend on the
/// sample count only, so the result does not depend on the thread count.
fn lockstep(
    problem: &ImpurityProblem,
    settings: &MdSettings,
    opts: &RunOptions,
    distributions: bool,
) -> Result<Vec<Trajectory>> {
    use rayon::prelude::*;
    let mut reps = (0..settings.replicas)
        .into_par_iter()
        .map(|r| -> Result<Lockstep> {
            let s = replica_settings(settings, r);
            let mut counters = Counters::default();
            let mut st = counters.time("init", || RunState::new(problem, &s))?;
            if distributions {
                st.distributions = Some(Box::default());
            }
            let expected = expected_events_per_collision(&st, &s);
            Ok(Lockstep {
                st,
                end: LoopEnd::default(),
                counters,
                expected,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let seeds: Vec<MdSettings> = (0..settings.replicas)
        .map(|r| replica_settings(settings, r))
        .collect();
    let last = last_sample(settings);
    let label = opts.progress.as_ref().map_or("md", |(_, l)| l.as_str());
    let mut pb = crate::io::progress_bar(last, label, opts.quiet);
    if let (Some((group, _)), false) = (&opts.progress, pb.is_hidden()) {
        pb = group.add(pb);
    }
    // the first check after the first sample, as the single trajectory's
    let mut upto = reps[0].st.samples.len() as u64 + 1;
    loop {
        reps.par_iter_mut()
            .zip(&seeds)
            .enumerate()
            .for_each(|(r, (rep, s))| rep.advance(s, upto, last, (r == 0).then_some(&pb)));
        let stopped = reps
            .iter()
            .any(|x| x.end.interrupted || x.st.failure.is_some() || x.st.engine.collapse.is_some());
        let k = reps
            .iter()
            .map(|x| x.st.samples.len() as u64)
            .min()
            .unwrap_or(0);
        if stopped || k < upto {
            break; // interrupted or failed (the chunks end at the cap, eq. 4.6b)
        }
        let states: Vec<&RunState> = reps.iter().map(|x| &x.st).collect();
        if converged_pooled(&states, settings) {
            for x in &mut reps {
                x.end.reached_stationary = true;
            }
            break;
        }
        if k > last {
            break;
        }
        // the next check, or the cap's (md.md eq. 4.6b)
        upto = following_check(k, settings).min(last + 1);
    }
    pb.finish_and_clear();
    Ok(reps
        .into_iter()
        .map(|mut x| {
            x.counters.add("events", x.end.loop_seconds);
            add_stage_timings(&x.st, x.end.loop_seconds, &mut x.counters);
            Trajectory {
                state: x.st,
                end: x.end,
                counters: x.counters,
            }
        })
        .collect())
}

/// The settings of replica `r` of `settings` (md.md §6.1): one replica runs with the run's
/// seed itself; of two or more, replica `r` runs with `replica_seed(seed, r)` as DSMC's do
/// (dsmc.md eq. 4.1), so it equals a single run with that seed.
pub fn replica_settings(settings: &MdSettings, r: usize) -> MdSettings {
    let seed = if settings.replicas > 1 {
        crate::util::seed::replica_seed(settings.seed, r)
    } else {
        settings.seed
    };
    MdSettings {
        seed,
        replicas: 1,
        ..settings.clone()
    }
}

/// Run event-driven MD of the impurity problem (derivations/md.md): `settings.replicas`
/// independent trajectories in parallel (rayon), pooled into one report (md.md §6.1).
pub fn simulate(
    problem: &ImpurityProblem,
    settings: &MdSettings,
    opts: &RunOptions,
) -> Result<MdReport> {
    simulate_sampling(problem, settings, opts, false)
}

/// [`simulate`], with `distributions` also the histograms of c^2 and w^2 of both species at
/// every sample, pooled over replicas after the moments' transient cuts into
/// `MdReport::distributions` (`--distributions`, observables.md §4). Not with checkpoints
/// (not stored in them).
pub fn simulate_sampling(
    problem: &ImpurityProblem,
    settings: &MdSettings,
    opts: &RunOptions,
    distributions: bool,
) -> Result<MdReport> {
    settings.validate()?;
    if settings.impurities > 0 && settings.impurity_mode == super::ImpurityMode::Tracer {
        problem.check_tracers_have_a_host_hcs()?;
    }
    if distributions && (opts.checkpoint.is_some() || opts.resume.is_some()) {
        return Err(crate::Error::given(
            "--distributions",
            "not with --checkpoint/--resume (the histograms are not stored in checkpoints)",
        ));
    }
    if distributions && !problem.dimension.is_three() {
        // as dsmc (observables.md §4.4): the references are Gamma(3/2), the spheres' law
        return Err(crate::Error::given(
            "--distributions",
            "not with --dimension 2 (the Maxwellian references of the c^2 and w^2 histograms are those of spheres)",
        ));
    }
    let wall = Instant::now();
    let runs: Vec<Trajectory> = if settings.replicas <= 1 {
        vec![trajectory(problem, settings, opts, distributions)?]
    } else {
        // the flag given, by name (the message named all three, and `--replicas` when the
        // scene's md.replicas set it)
        let given = [
            ("--checkpoint", opts.checkpoint.is_some()),
            ("--resume", opts.resume.is_some()),
            ("--series", opts.keep_series),
        ]
        .into_iter()
        .find(|&(_, set)| set);
        if let Some((flag, _)) = given {
            return Err(crate::Error::given(
                flag,
                format!(
                    "only with one replica (md.md eq. 6.1), and replicas = {} here (--replicas, or the scene's md.replicas): each replica is its own trajectory; run one replica per seed for {flag}",
                    settings.replicas
                ),
            ));
        }
        use rayon::prelude::*;
        if settings.until_stationary {
            lockstep(problem, settings, opts, distributions)?
        } else {
            (0..settings.replicas)
                .into_par_iter()
                .map(|r| {
                    // one progress bar: replica 0's
                    let o = RunOptions {
                        quiet: opts.quiet || r > 0,
                        ..opts.clone()
                    };
                    trajectory(problem, &replica_settings(settings, r), &o, distributions)
                })
                .collect::<Result<Vec<_>>>()?
        }
    };
    Ok(super::pool::report(
        &runs,
        settings,
        wall.elapsed().as_secs_f64(),
        opts.keep_series,
    ))
}
