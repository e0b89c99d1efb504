//! The driver: events up to each sampling point, then measure (same observer as DSMC), test
//! homogeneity, rescale (derivations/md.md §4-§6), poll interruption, write checkpoints.

use super::report::*;
use super::state::RunState;
use super::{checkpoint, MdSettings};
use crate::counters::Counters;
use crate::model::ImpurityProblem;
use crate::observe::{analyze_replicas, Estimate, Observation};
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
    let n = fluid / (e.l * e.l * e.l);
    let lambda = 1.0 / (std::f64::consts::SQRT_2 * std::f64::consts::PI * n);
    let w = e.l / e.m as f64;
    (1.0 + 2.0 * s.impurities as f64 / s.hosts as f64) * (3.0 + 3.0 * lambda / w)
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
    if st.failure.is_some() {
        return false;
    }
    let homogeneous = !st.samples.iter().skip(1).any(|x| {
        x.homogeneity
            .violation(s.flow_threshold, s.density_threshold)
            .is_some()
    });
    homogeneous
        && ratio_series(st, s).iter().all(|x| {
            let e = analyze_series(x, s);
            e.stationary && e.mean.is_finite() && e.stderr <= s.target_stderr * e.mean.abs()
        })
}

/// The observer's verdict on one MD series sampled every `sample_every` collisions per
/// particle, so relaxation and correlation times come out in collisions per particle
/// (observables.md §2).
fn analyze_series(x: &[f64], s: &MdSettings) -> Estimate {
    analyze_replicas(&[x], s.sample_every)
}

fn no_impurities() -> Estimate {
    Estimate::missing("no impurities")
}

fn spoil(mut e: Estimate, why: &Option<Failure>) -> Estimate {
    if let Some(w) = why {
        e.stationary = false;
        e.reason = Some(format!(
            "run stopped early, averages not valid: {}",
            w.message
        ));
    }
    e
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

/// What the sampling loop did.
#[derive(Default)]
struct LoopEnd {
    interrupted: bool,
    reached_stationary: bool,
    /// Wall seconds and collisions inside the event loop (the collision rate).
    loop_seconds: f64,
    loop_collisions: u64,
}

impl LoopEnd {
    fn stopped(&self) -> Stopped {
        if self.interrupted {
            Stopped::Interrupted
        } else if self.reached_stationary {
            Stopped::Stationary
        } else {
            Stopped::Cap
        }
    }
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
    let pb = crate::io::progress_bar(last, "md", opts.quiet);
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
        let t0 = Instant::now();
        let c0 = st.engine.collisions();
        let stretch = run_stops(st, s, k, expected, counters);
        end.loop_seconds += t0.elapsed().as_secs_f64();
        end.loop_collisions += st.engine.collisions() - c0;
        match stretch {
            Stretch::Reached => {}
            Stretch::Interrupted => {
                end.interrupted = true;
                break;
            }
            Stretch::Failed => break,
        }
        let (a, b, c) = st.sample(s);
        counters.add("observe", a);
        counters.add("detector", b);
        counters.add("rescale", c);
        k += 1;
        pb.set_position(k - 1);
        if s.until_stationary && k >= next_check {
            next_check = (k + (10.0 / s.sample_every).ceil() as u64).max(k + k / 10);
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

/// Run event-driven MD of the impurity problem (derivations/md.md).
pub fn simulate(
    problem: &ImpurityProblem,
    settings: &MdSettings,
    opts: &RunOptions,
) -> Result<MdReport> {
    settings.validate()?;
    let wall = Instant::now();
    let mut counters = Counters::default();
    let mut st = match &opts.resume {
        Some(path) => counters.time("checkpoint", || checkpoint::load(path, problem, settings))?,
        None => counters.time("init", || RunState::new(problem, settings))?,
    };
    let end = sample_loop(problem, &mut st, settings, opts, &mut counters)?;
    if let Some((path, _)) = &opts.checkpoint {
        counters.time("checkpoint", || {
            checkpoint::save(path, problem, settings, &st)
        })?;
    }
    counters.add("events", end.loop_seconds);
    add_stage_timings(&st, end.loop_seconds, &mut counters);
    Ok(report(
        &st,
        settings,
        counters,
        wall.elapsed().as_secs_f64(),
        &end,
        opts.keep_series,
    ))
}

/// The ratio estimates and cumulants of the sampled series (spoiled by a failure).
fn estimates(st: &RunState, s: &MdSettings) -> (Estimate, Estimate, Estimate, SpeciesCumulants) {
    let obs: Vec<&Observation> = st.samples.iter().map(|x| &x.observation).collect();
    let series =
        |f: &dyn Fn(&Observation) -> f64| -> Vec<f64> { obs.iter().map(|o| f(o)).collect() };
    let fail = &st.failure;
    let host = |f: &dyn Fn(&Observation) -> f64| spoil(analyze_series(&series(f), s), fail);
    let est = |f: &dyn Fn(&Observation) -> f64| {
        if s.impurities > 0 {
            host(f)
        } else {
            no_impurities()
        }
    };
    let cumulants = SpeciesCumulants {
        host: CumulantEstimates {
            a20: host(&|o| o.host.cumulants.a20),
            a02: host(&|o| o.host.cumulants.a02),
            a11: host(&|o| o.host.cumulants.a11),
            b: host(&|o| o.host.cumulants.b),
        },
        impurity: CumulantEstimates {
            a20: est(&|o| o.impurity.cumulants.a20),
            a02: est(&|o| o.impurity.cumulants.a02),
            a11: est(&|o| o.impurity.cumulants.a11),
            b: est(&|o| o.impurity.cumulants.b),
        },
    };
    (
        host(&|o| o.theta()),
        est(&|o| o.tau_tr()),
        est(&|o| o.tau_rot()),
        cumulants,
    )
}

/// Whether every fluid sample passed the homogeneity test, and the detector's summary.
fn instability(st: &RunState, s: &MdSettings) -> (bool, Instability) {
    let fluid = || st.samples.iter().skip(1);
    let homogeneous = !fluid().any(|x| {
        x.homogeneity
            .violation(s.flow_threshold, s.density_threshold)
            .is_some()
    });
    let last = st.samples.last().map(|x| x.homogeneity).unwrap_or_default();
    let summary = Instability {
        flow_fraction_max: fluid()
            .map(|x| x.homogeneity.flow_fraction)
            .reduce(f64::max),
        density_ratio_max: fluid()
            .map(|x| x.homogeneity.density_ratio)
            .reduce(f64::max),
        limits: last.limits(s.flow_threshold, s.density_threshold),
        bins_per_side: last.bins_per_side,
        warning: (last.bins_per_side <= 2).then(|| {
            format!(
                "only {} coarse bins per side (fewer than 1728 = 64 x 3^3 fluid particles, md.md eq. 5.1): the instability detector cannot tell a homogeneous gas from a flow; use more --hosts",
                last.bins_per_side
            )
        }),
    };
    (homogeneous, summary)
}

fn report(
    st: &RunState,
    s: &MdSettings,
    timings: Counters,
    wall: f64,
    end: &LoopEnd,
    keep_series: bool,
) -> MdReport {
    let (theta, tau_tr, tau_rot, cumulants) = estimates(st, s);
    let (homogeneous, instability) = instability(st, s);
    let e = &st.engine;
    let stopped = st.failure.as_ref().map_or(end.stopped(), |f| f.kind);
    // a run told to last until stationary that hit its cap is not stationary (issue 11 item 2)
    let capped = s.until_stationary && stopped != Stopped::Stationary;
    let stationary = !capped
        && theta.stationary
        && (s.impurities == 0 || (tau_tr.stationary && tau_rot.stationary))
        && homogeneous
        && st.failure.is_none();
    MdReport {
        tau_tr,
        tau_rot,
        theta,
        stationary,
        collisions: e.collisions(),
        collisions_by_pair: PairCounts {
            n22: e.counts.collisions[0],
            n12: e.counts.collisions[1],
            n11: e.counts.collisions[2],
            host_feedback: e.counts.host_feedback,
            squeeze_passes: e.counts.squeezed,
        },
        collisions_per_particle: e.n22() as f64 / (s.hosts as f64 / 2.0),
        events: e.counts.events,
        crossings: e.counts.crossings,
        stale_events: e.counts.stale,
        wall_seconds: wall,
        collisions_per_second: if end.loop_seconds > 0.0 {
            end.loop_collisions as f64 / end.loop_seconds
        } else {
            0.0
        },
        cumulants,
        packing: s.packing,
        box_length: e.l,
        cells_per_side: e.m,
        hosts: s.hosts,
        impurities: s.impurities,
        homogeneous,
        instability,
        failure: st.failure.as_ref().map(|f| f.message.clone()),
        max_rescale: st.max_rescale,
        timings,
        interrupted: end.interrupted,
        stopped,
        series: if keep_series {
            st.samples.clone()
        } else {
            Vec::new()
        },
    }
}
