//! From the trajectories of a run (one, or several replicas) to its report (derivations/md.md
//! §6.1): each quantity's sample series of all replicas go together through the observer's
//! pooled analysis (`observe::analyze_replicas`: pooled transient cut, correlation time,
//! Student-t error of the replica means, verdict; the ratios as one run's coupled series,
//! `observe::analyze_coupled`, eq. 2.5b), as DSMC's replicas do; counts are summed,
//! the run length is the shortest replica's.

use super::report::*;
use super::state::RunState;
use super::MdSettings;
use crate::counters::Counters;
use crate::observe::{analyze_coupled, analyze_replicas, Estimate, Observation};

/// What the sampling loop did.
#[derive(Default)]
pub(super) struct LoopEnd {
    pub(super) interrupted: bool,
    pub(super) reached_stationary: bool,
    /// Wall seconds and collisions inside the event loop (the collision rate).
    pub(super) loop_seconds: f64,
    pub(super) loop_collisions: u64,
    /// Events popped inside the event loop, and of them crossings and stale predictions (the
    /// per-event costs, md.md eq. 8.5).
    pub(super) loop_events: u64,
    pub(super) loop_crossings: u64,
    pub(super) loop_stale: u64,
}

impl LoopEnd {
    pub(super) fn stopped(&self) -> Stopped {
        if self.interrupted {
            Stopped::Interrupted
        } else if self.reached_stationary {
            Stopped::Stationary
        } else {
            Stopped::Cap
        }
    }
}

/// One finished (or stopped) trajectory: its state, how its loop ended, where its time went.
pub(super) struct Trajectory {
    pub(super) state: RunState,
    pub(super) end: LoopEnd,
    pub(super) counters: Counters,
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

/// The first failure among the replicas, its message naming the replica when there are
/// several.
fn first_failure(states: &[&RunState]) -> Option<Failure> {
    states.iter().enumerate().find_map(|(r, st)| {
        st.failure.as_ref().map(|f| {
            if states.len() > 1 {
                Failure::new(f.kind, format!("replica {r}: {}", f.message))
            } else {
                f.clone()
            }
        })
    })
}

/// The pooled ratio estimates and cumulants of the replicas' sampled series (spoiled by a
/// failure of any replica).
fn estimates(
    states: &[&RunState],
    s: &MdSettings,
    fail: &Option<Failure>,
) -> (Estimate, Estimate, Estimate, SpeciesCumulants) {
    let host = |f: &dyn Fn(&Observation) -> f64| {
        let xs: Vec<Vec<f64>> = states
            .iter()
            .map(|st| st.samples.iter().map(|x| f(&x.observation)).collect())
            .collect();
        let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
        // samples every sample_every collisions per particle: times come out in those units
        spoil(analyze_replicas(&refs, s.sample_every), fail)
    };
    let est = |f: &dyn Fn(&Observation) -> f64| {
        if s.impurities > 0 {
            host(f)
        } else {
            no_impurities()
        }
    };
    let series = |f: &dyn Fn(&Observation) -> f64| -> Vec<Vec<f64>> {
        states
            .iter()
            .map(|st| st.samples.iter().map(|x| f(&x.observation)).collect())
            .collect()
    };
    // the ratios as one run's coupled series (observables.md eq. 2.5b)
    let imp = if s.impurities > 0 {
        vec![series(&|o| o.tau_tr()), series(&|o| o.tau_rot())]
    } else {
        Vec::new()
    };
    let acts_back = s.impurity_mode == super::ImpurityMode::Mixture;
    let (h, i) = analyze_coupled(&[series(&|o| o.theta())], &imp, s.sample_every, acts_back);
    let theta = spoil(h.into_iter().next().expect("theta"), fail);
    let (tau_tr, tau_rot) = match <[Estimate; 2]>::try_from(i) {
        Ok([tr, rot]) => (spoil(tr, fail), spoil(rot, fail)),
        Err(_) => (no_impurities(), no_impurities()),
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
    (theta, tau_tr, tau_rot, cumulants)
}

/// Whether every fluid sample of every replica passed the homogeneity test, and the
/// detector's summary (largest values over the replicas; limits and bins of the first).
fn instability(states: &[&RunState], s: &MdSettings) -> (bool, Instability) {
    let fluid = || states.iter().flat_map(|st| st.samples.iter().skip(1));
    let homogeneous = !fluid().any(|x| {
        x.homogeneity
            .violation(s.flow_threshold, s.density_threshold)
            .is_some()
    });
    let last = states
        .first()
        .and_then(|st| st.samples.last())
        .map(|x| x.homogeneity)
        .unwrap_or_default();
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
            // 3 bins per side need 64 x 3^d fluid particles (disks: a 2D grid, eq. 11.6)
            let d = states
                .first()
                .map_or(3, |st| st.engine.dimension().d_t());
            format!(
                "only {} coarse bins per side (fewer than {} = 64 x 3^{d} fluid particles, md.md eq. 5.1): the instability detector cannot tell a homogeneous gas from a flow; use more --hosts",
                last.bins_per_side,
                64 * 3u32.pow(d)
            )
        }),
    };
    (homogeneous, summary)
}

/// Why the run ended: the first failure's guard, else an interruption of any replica, else
/// stationary (every replica reached it) or the cap.
fn stopped(ends: &[&LoopEnd], fail: &Option<Failure>) -> Stopped {
    if let Some(f) = fail {
        return f.kind;
    }
    if ends.iter().any(|e| e.interrupted) {
        Stopped::Interrupted
    } else if ends.iter().all(|e| e.reached_stationary) {
        Stopped::Stationary
    } else {
        ends.first().map_or(Stopped::Cap, |e| e.stopped())
    }
}

/// The report of a run made of `runs` (one trajectory, or the replicas in order).
pub(super) fn report(
    runs: &[Trajectory],
    s: &MdSettings,
    wall: f64,
    keep_series: bool,
) -> MdReport {
    let states: Vec<&RunState> = runs.iter().map(|r| &r.state).collect();
    let ends: Vec<&LoopEnd> = runs.iter().map(|r| &r.end).collect();
    let fail = first_failure(&states);
    let (theta, tau_tr, tau_rot, cumulants) = estimates(&states, s, &fail);
    let hists: Option<Vec<_>> = states
        .iter()
        .map(|st| st.distributions.as_deref())
        .collect();
    let distributions = hists.map(|h| {
        crate::observe::distributions::after_moments(&h, &theta, &tau_tr, &tau_rot, &cumulants)
    });
    let (homogeneous, instability) = instability(&states, s);
    let stopped = stopped(&ends, &fail);
    // a run told to last until stationary that hit its cap is not stationary (issue 11 item 2)
    let capped = s.until_stationary && stopped != Stopped::Stationary;
    let stationary = !capped
        && theta.stationary
        && (s.impurities == 0 || (tau_tr.stationary && tau_rot.stationary))
        && homogeneous
        && fail.is_none();
    let sum = |f: &dyn Fn(&RunState) -> u64| states.iter().map(|st| f(st)).sum::<u64>();
    let n22 = states.iter().map(|st| st.engine.n22()).min().unwrap_or(0);
    let loop_seconds: f64 = ends.iter().map(|e| e.loop_seconds).sum();
    let loop_collisions: u64 = ends.iter().map(|e| e.loop_collisions).sum();
    let mut timings = Counters::default();
    for r in runs {
        timings.merge(&r.counters);
    }
    let event_costs = super::report::EventCosts::of(
        runs.iter().map(|r| super::report::LoopEvents {
            stage: &r.state.engine.stage,
            seconds: r.end.loop_seconds,
            events: r.end.loop_events,
            crossings: r.end.loop_crossings,
            stale: r.end.loop_stale,
        }),
        loop_collisions,
    );
    let e = &states[0].engine;
    MdReport {
        tau_tr,
        tau_rot,
        theta,
        stationary,
        collisions: sum(&|st| st.engine.collisions()),
        collisions_by_pair: PairCounts {
            n22: sum(&|st| st.engine.counts.collisions[0]),
            n12: sum(&|st| st.engine.counts.collisions[1]),
            n11: sum(&|st| st.engine.counts.collisions[2]),
            host_feedback: sum(&|st| st.engine.counts.host_feedback),
            squeeze_passes: sum(&|st| st.engine.counts.squeezed),
        },
        collisions_per_particle: n22 as f64 / (s.hosts as f64 / 2.0),
        events: sum(&|st| st.engine.counts.events),
        crossings: sum(&|st| st.engine.counts.crossings),
        stale_events: sum(&|st| st.engine.counts.stale),
        wall_seconds: wall,
        collisions_per_second: if loop_seconds > 0.0 {
            loop_collisions as f64 / loop_seconds
        } else {
            0.0
        },
        cumulants,
        packing: s.packing,
        box_length: e.l,
        cells_per_side: e.m,
        hosts: s.hosts,
        impurities: s.impurities,
        replicas: runs.len(),
        homogeneous,
        instability,
        failure: fail.map(|f| f.message),
        max_rescale: states.iter().map(|st| st.max_rescale).fold(0.0, f64::max),
        timings,
        event_costs,
        interrupted: ends.iter().any(|e| e.interrupted),
        stopped,
        series: if keep_series && runs.len() == 1 {
            states[0].samples.clone()
        } else {
            Vec::new()
        },
        distributions,
    }
}
