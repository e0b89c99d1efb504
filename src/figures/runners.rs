//! The DSMC and MD implementations of [`Simulator`]: each maps a [`RunSize`](super::sim::RunSize) onto the method's
//! own settings (everything else from the base settings, e.g. a scene file's `[dsmc]` / `[md]`)
//! and the method's report onto a [`SimPoint`].

use super::sim::{CumulantValues, SimPoint, SimRequest, Simulator, Source, Value};
use crate::dsmc::{self, DsmcSettings, InitialState};
use crate::md::{self, MdSettings};
use crate::model::ImpurityProblem;
use crate::observe::Estimate;
use crate::Result;

/// DSMC with `base` settings (sizes from each request).
#[derive(Debug, Clone, Default)]
pub struct DsmcRunner {
    /// Settings not set by a request (sample interval, selection, ...).
    pub base: DsmcSettings,
}

/// MD with `base` settings (sizes from each request).
#[derive(Debug, Clone, Default)]
pub struct MdRunner {
    /// Settings not set by a request (packing, detector thresholds, ...).
    pub base: MdSettings,
}

/// DSMC and MD with their default settings (MD at volume fraction 0.02).
pub fn default_runners() -> (DsmcRunner, MdRunner) {
    (DsmcRunner::default(), MdRunner::default())
}

/// The larger measured relaxation time of two estimates (0 where none is known).
fn slower(a: &Estimate, b: &Estimate) -> f64 {
    [a.relaxation_time, b.relaxation_time]
        .into_iter()
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max)
}

fn cumulants(c: &crate::observe::CumulantEstimates) -> CumulantValues {
    CumulantValues {
        a20: (&c.a20).into(),
        a02: (&c.a02).into(),
        a11: (&c.a11).into(),
        b: (&c.b).into(),
    }
}

impl DsmcRunner {
    /// The DSMC settings of a request.
    pub fn settings(&self, req: &SimRequest) -> DsmcSettings {
        let s = &req.size;
        DsmcSettings {
            hosts: s.hosts,
            impurities: s.impurities,
            collisions_per_particle: s.collisions_per_particle,
            replicas: s.replicas.max(1),
            seed: s.seed,
            until_stationary: req.until_stationary.is_some() || self.base.until_stationary,
            target_stderr: req.until_stationary.unwrap_or(self.base.target_stderr),
            ..self.base.clone()
        }
    }
}

impl Simulator for DsmcRunner {
    fn source(&self) -> Source {
        Source::Dsmc
    }
    fn run(&self, problem: &ImpurityProblem, req: &SimRequest) -> Result<SimPoint> {
        let settings = self.settings(req);
        let initial = req.initial.map(|r| InitialState {
            theta: r.theta,
            tau_tr: r.tau_tr,
            tau_rot: r.tau_rot,
        });
        let r = dsmc::simulate(
            problem,
            &settings,
            &dsmc::RunOptions {
                quiet: true,
                keep_series: req.keep_series,
                initial,
            },
        )?;
        Ok(dsmc_point(r, 1))
    }
    fn settings_json(&self, req: &SimRequest) -> serde_json::Value {
        serde_json::to_value(self.settings(req)).unwrap_or_default()
    }
    /// One host gas for all `problems` (dsmc.md §8.3); each point is charged an equal share of
    /// the run's CPU seconds.
    fn run_shared(&self, problems: &[ImpurityProblem], req: &SimRequest) -> Result<Vec<SimPoint>> {
        let settings = self.settings(req);
        let initial = req.initial.map(|r| InitialState {
            theta: r.theta,
            tau_tr: r.tau_tr,
            tau_rot: r.tau_rot,
        });
        let set = dsmc::SpeciesSet::tracers(problems.to_vec())?;
        let reports = dsmc::simulate_species(
            &set,
            &settings,
            &dsmc::RunOptions {
                quiet: true,
                keep_series: req.keep_series,
                initial,
            },
            &dsmc::Checkpointing::default(),
        )?;
        let k = reports.len();
        Ok(reports.into_iter().map(|r| dsmc_point(r, k)).collect())
    }
}

/// Core-seconds of a run: its per-stage timers summed over replicas (`Counters::total`), or its
/// wall time if nothing was timed.
fn core_seconds(timings: &crate::counters::Counters, wall_seconds: f64) -> f64 {
    let total = timings.total();
    if total > 0.0 {
        total
    } else {
        wall_seconds
    }
}

/// The figure point of a DSMC report; `share`: the number of points one run's CPU seconds are
/// divided among (one host for several tracer species).
fn dsmc_point(r: dsmc::DsmcReport, share: usize) -> SimPoint {
    {
        let c = &r.cumulants;
        // core-seconds summed over replicas; fall back to wall time if nothing was timed
        let cpu = core_seconds(&r.timings, r.wall_seconds) / share as f64;
        SimPoint {
            source: Source::Dsmc,
            tau_tr: (&r.tau_tr).into(),
            tau_rot: (&r.tau_rot).into(),
            theta: (&r.theta).into(),
            host: Some(cumulants(&c.host)),
            impurity: Some(cumulants(&c.impurity)),
            cpu_seconds: cpu,
            series: r.series,
            collisions_per_particle: r.collisions_per_particle,
            relaxation_time: slower(&r.tau_tr, &r.tau_rot),
            stopped: serde_json::to_value(r.stopped)
                .ok()
                .and_then(|v| v.as_str().map(String::from)),
        }
    }
}

impl MdRunner {
    /// The MD settings of a request (replicas are ignored: one trajectory).
    pub fn settings(&self, req: &SimRequest) -> MdSettings {
        let s = &req.size;
        MdSettings {
            hosts: s.hosts,
            impurities: s.impurities,
            collisions_per_particle: s.collisions_per_particle,
            seed: s.seed,
            until_stationary: req.until_stationary.is_some() || self.base.until_stationary,
            target_stderr: req.until_stationary.unwrap_or(self.base.target_stderr),
            ..self.base.clone()
        }
    }
}

impl Simulator for MdRunner {
    fn source(&self) -> Source {
        Source::Md
    }
    fn run(&self, problem: &ImpurityProblem, req: &SimRequest) -> Result<SimPoint> {
        let settings = self.settings(req);
        match req.md_packings {
            Some((pa, pb)) if settings.impurity_mode == md::ImpurityMode::Tracer => {
                let at = |packing: f64| {
                    let s = MdSettings {
                        packing,
                        ..settings.clone()
                    };
                    self.run_one(problem, req, &s)
                };
                // the two packings are independent seeded runs: side by side (issue 22
                // item 2), the same numbers as one after the other. The lower packing, the
                // longer run (cost ~ phi^-0.7 a collision, md.md §9.9f), goes first: join runs
                // its first closure on this thread at once and leaves the second to be
                // stolen, and inside the figures' pool (`fig2::run_tasks`) the other worker
                // steals only when its own tasks are done, so the long run now starts at once
                // instead of after the short one (md.md §9.9g)
                let (a, b) = if pb < pa {
                    let (b, a) = rayon::join(|| at(pb), || at(pa));
                    (a, b)
                } else {
                    rayon::join(|| at(pa), || at(pb))
                };
                let (a, b) = (a?, b?);
                if settings.until_stationary {
                    self.zero_packing_within_target(problem, req, &settings, (a, pa), (b, pb))
                } else {
                    Ok(zero_packing(&a, pa, &b, pb))
                }
            }
            _ => self.run_one(problem, req, &settings),
        }
    }
    fn settings_json(&self, req: &SimRequest) -> serde_json::Value {
        let mut v = serde_json::to_value(self.settings(req)).unwrap_or_default();
        if let Some((pa, pb)) = req.md_packings {
            v["packings_extrapolated_to_zero"] = serde_json::json!([pa, pb]);
        }
        v
    }
}

/// The phi -> 0 point (md.md eq. 9.7) of two tracer MD points at packings `pa` and `pb`: each
/// ratio and cumulant extrapolated, the cost and the series of both runs added up.
fn zero_packing(a: &SimPoint, pa: f64, b: &SimPoint, pb: f64) -> SimPoint {
    let x = |u: &Value, v: &Value| -> Value {
        let z = md::extrapolate::to_zero_packing(&est(u), pa, &est(v), pb);
        (&z).into()
    };
    let c = |u: &Option<CumulantValues>, v: &Option<CumulantValues>| match (u, v) {
        (Some(u), Some(v)) => Some(CumulantValues {
            a20: x(&u.a20, &v.a20),
            a02: x(&u.a02, &v.a02),
            a11: x(&u.a11, &v.a11),
            b: x(&u.b, &v.b),
        }),
        _ => None,
    };
    SimPoint {
        source: Source::Md,
        tau_tr: x(&a.tau_tr, &b.tau_tr),
        tau_rot: x(&a.tau_rot, &b.tau_rot),
        theta: x(&a.theta, &b.theta),
        host: c(&a.host, &b.host),
        impurity: c(&a.impurity, &b.impurity),
        cpu_seconds: a.cpu_seconds + b.cpu_seconds,
        series: b.series.clone(),
        collisions_per_particle: a.collisions_per_particle + b.collisions_per_particle,
        relaxation_time: a.relaxation_time.max(b.relaxation_time),
        stopped: if a.stopped == b.stopped {
            a.stopped.clone()
        } else {
            Some(format!(
                "{} / {}",
                a.stopped.as_deref().unwrap_or("-"),
                b.stopped.as_deref().unwrap_or("-")
            ))
        },
    }
}

/// A figure value as an estimate (for eq. 9.7; only mean, error and the verdict matter).
fn est(v: &Value) -> Estimate {
    Estimate {
        mean: v.mean,
        stderr: v.stderr,
        start: 0,
        samples: 0,
        stationary: v.stationary,
        reason: None,
        relaxation_time: 0.0,
        correlation_time: 0.0,
        replicas: 1,
    }
}

/// The ratios of a point whose phi -> 0 estimates the until-stationary target is asked of (the
/// run's own verdict, md.md eq. 4.6: theta, tau_tr, tau_rot where finite), as estimates.
fn verdict_ratios(p: &SimPoint) -> [Estimate; 3] {
    [est(&p.theta), est(&p.tau_tr), est(&p.tau_rot)]
}

impl MdRunner {
    /// The phi -> 0 point of the two until-stationary runs `a` at `pa` and `b` at `pb` with its
    /// extrapolated error within the target (md.md eq. 9.7c): while eq. 9.7's error of a
    /// ratio is above it, the run(s) [`md::extrapolate::tightened_targets`] names are run again
    /// (the same seed, so the same trajectory further on) to the tighter target, at most
    /// [`md::extrapolate::MAX_TIGHTENINGS`] times; a ratio still above it is reported not
    /// stationary. The CPU seconds count every run made.
    fn zero_packing_within_target(
        &self,
        problem: &ImpurityProblem,
        req: &SimRequest,
        settings: &MdSettings,
        (mut a, pa): (SimPoint, f64),
        (mut b, pb): (SimPoint, f64),
    ) -> Result<SimPoint> {
        use md::extrapolate::{tightened_targets, within_target, MAX_TIGHTENINGS};
        let target = settings.target_stderr;
        let pairs = |a: &SimPoint, b: &SimPoint| -> Vec<(Estimate, Estimate)> {
            verdict_ratios(a)
                .into_iter()
                .zip(verdict_ratios(b))
                .filter(|(x, y)| x.mean.is_finite() && y.mean.is_finite())
                .collect()
        };
        let (mut ta, mut tb) = (target, target);
        let mut discarded_cpu = 0.0;
        for _ in 0..MAX_TIGHTENINGS {
            let p = pairs(&a, &b);
            let p: Vec<(&Estimate, &Estimate)> = p.iter().map(|(x, y)| (x, y)).collect();
            let Some((na, nb)) = tightened_targets(&p, pa, pb, target, (ta, tb)) else {
                break;
            };
            let at = |packing: f64, t: f64| {
                let s = MdSettings {
                    packing,
                    target_stderr: t,
                    ..settings.clone()
                };
                self.run_one(problem, req, &s)
            };
            // a re-run that fails (a longer run tripping the detector, md.md §5: stopped
            // neither stationary nor at the cap) ends it with the runs before it, their point
            // above the target and so not stationary; its CPU is counted
            let good = |r: &Result<SimPoint>| {
                r.as_ref()
                    .is_ok_and(|p| matches!(p.stopped.as_deref(), Some("stationary") | Some("cap")))
            };
            let cpu = |r: &Result<SimPoint>| r.as_ref().map_or(0.0, |p| p.cpu_seconds);
            match (na < ta, nb < tb) {
                (true, true) => match rayon::join(|| at(pb, nb), || at(pa, na)) {
                    (x, y) if good(&x) && good(&y) => {
                        discarded_cpu += a.cpu_seconds + b.cpu_seconds;
                        (a, b) = (y?, x?);
                    }
                    (x, y) => {
                        discarded_cpu += cpu(&x) + cpu(&y);
                        break;
                    }
                },
                (true, false) => match at(pa, na) {
                    y if good(&y) => {
                        discarded_cpu += a.cpu_seconds;
                        a = y?;
                    }
                    y => {
                        discarded_cpu += cpu(&y);
                        break;
                    }
                },
                _ => match at(pb, nb) {
                    x if good(&x) => {
                        discarded_cpu += b.cpu_seconds;
                        b = x?;
                    }
                    x => {
                        discarded_cpu += cpu(&x);
                        break;
                    }
                },
            }
            (ta, tb) = (na, nb);
        }
        let mut z = zero_packing(&a, pa, &b, pb);
        z.cpu_seconds += discarded_cpu;
        let within = |x: &Value, y: &Value| within_target(&[(&est(x), &est(y))], pa, pb, target);
        if !within(&a.theta, &b.theta) {
            z.theta.stationary = false;
        }
        if !within(&a.tau_tr, &b.tau_tr) {
            z.tau_tr.stationary = false;
        }
        if a.tau_rot.mean.is_finite() && !within(&a.tau_rot, &b.tau_rot) {
            z.tau_rot.stationary = false;
        }
        Ok(z)
    }

    /// One MD run of `req` with `settings`.
    fn run_one(
        &self,
        problem: &ImpurityProblem,
        req: &SimRequest,
        settings: &MdSettings,
    ) -> Result<SimPoint> {
        let r = md::simulate(
            problem,
            settings,
            &md::RunOptions {
                quiet: true,
                keep_series: req.keep_series,
                ..Default::default()
            },
        )?;
        // an inhomogeneous gas or a run stopped early does not give HCS values
        let reliable = r.homogeneous && r.failure.is_none();
        let v = |e: &Estimate| {
            let mut v: Value = e.into();
            v.stationary &= reliable;
            v
        };
        let c = &r.cumulants;
        Ok(SimPoint {
            source: Source::Md,
            tau_tr: v(&r.tau_tr),
            tau_rot: v(&r.tau_rot),
            theta: v(&r.theta),
            host: Some(cumulants(&c.host)),
            impurity: Some(cumulants(&c.impurity)),
            cpu_seconds: core_seconds(&r.timings, r.wall_seconds),
            series: r.series.iter().map(|s| s.observation).collect(),
            collisions_per_particle: r.collisions_per_particle,
            relaxation_time: slower(&r.tau_tr, &r.tau_rot),
            stopped: serde_json::to_value(r.stopped)
                .ok()
                .and_then(|v| v.as_str().map(String::from)),
        })
    }
}
