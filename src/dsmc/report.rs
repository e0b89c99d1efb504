//! From replica time series to estimates (derivations/dsmc.md §5): the replicas' series of
//! each quantity are analysed together by `observe::analyze_replicas` (pooled transient cut,
//! relaxation and correlation times, error bar and verdict, observables.md §2). Replicas an
//! interruption left with fewer than half the samples of the longest are not pooled (§5).

use super::replica::{IntervalRates, ReplicaRun};
use crate::counters::Counters;
use crate::observe::{analyze_replicas, Cumulants, Estimate, Observation, SpeciesMoments};
pub use crate::observe::{CumulantEstimates, SpeciesCumulants};
use serde::Serialize;

/// Measured collision frequencies, in units of `n2 sigma2^2 sqrt(T2tr/m2)` (eqs. 3.5, 3.6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CollisionFrequencies {
    /// Collisions per host particle per unit time (Boltzmann-Maxwell value `4 sqrt(pi)`).
    pub host: Estimate,
    /// Collisions per impurity per unit time.
    pub impurity: Estimate,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stopped {
    /// The requested length was run (no `--until-stationary`).
    Length,
    /// `--until-stationary`: every reported ratio passed the verdict at the requested precision.
    Stationary,
    /// `--until-stationary`: the cap `--collisions-per-particle` was reached first.
    Cap,
    /// Interrupted by a signal.
    Interrupted,
}

/// Result of [`crate::dsmc::simulate`].
#[derive(Debug, Clone, Serialize)]
pub struct DsmcReport {
    /// T1tr/T2tr.
    pub tau_tr: Estimate,
    /// T1rot/T2rot.
    pub tau_rot: Estimate,
    /// T2rot/T2tr.
    pub theta: Estimate,
    /// Cooling rate of the host, units `n2 sigma2^2 sqrt(T2tr/m2)` (eq. 3.4).
    pub zeta: Estimate,
    /// All of theta, zeta (and tau_tr, tau_rot when there are impurities) stationary.
    pub stationary: bool,
    /// Why not stationary (one line per quantity), empty when stationary.
    pub nonstationary: Vec<String>,
    /// Velocity cumulants.
    pub cumulants: SpeciesCumulants,
    /// Measured collision frequencies.
    pub collision_frequency: CollisionFrequencies,
    /// Accepted collisions, host-host plus tracer-host, over all replicas.
    pub collisions: u64,
    /// Accepted host-host collisions.
    pub host_collisions: u64,
    /// Accepted tracer-host collisions.
    pub impurity_collisions: u64,
    /// Candidate pairs examined.
    pub candidates: u64,
    /// Roll-backs of the paired host kernel (derivations/dsmc.md eq. 2.16): slots redrawn
    /// because a held collision raised the speed bound (candidates counts the kept slots).
    pub host_rollbacks: u64,
    /// Roll-backs of the paired tracer kernel (the same, for tracer-host collisions).
    pub impurity_rollbacks: u64,
    /// Run length reached, collisions per host particle (minimum over replicas).
    pub collisions_per_particle: f64,
    /// Replicas run.
    pub replicas: usize,
    /// Replicas pooled into the estimates (an interruption can leave some too short, §5).
    pub replicas_pooled: usize,
    /// Replicas left out of the estimates: fewer than half the samples of the longest.
    pub short_replicas: usize,
    /// Run length of the longest replica, collisions per host particle.
    pub max_collisions_per_particle: f64,
    /// Why the run stopped.
    pub stopped: Stopped,
    /// Wall-clock seconds of the whole call.
    pub wall_seconds: f64,
    /// Per-stage seconds, summed over replicas (core-seconds), plus the analysis.
    pub timings: Counters,
    /// Stopped early by an interruption request; estimates use what was sampled.
    pub interrupted: bool,
    /// Replica-averaged time series (sample k averaged over replicas), when asked for.
    pub series: Vec<Observation>,
    /// Replica-averaged interval rates (zeta, collision frequencies), when asked for.
    pub series_rates: Vec<IntervalRates>,
}

fn missing(why: &str) -> Estimate {
    Estimate::missing(why)
}

/// Pool the series `f` of the replicas `runs`, sampled every `interval` (observables.md §2).
fn estimate(runs: &[&ReplicaRun], interval: f64, f: impl Fn(&ReplicaRun) -> Vec<f64>) -> Estimate {
    let xs: Vec<Vec<f64>> = runs.iter().map(|r| f(r)).collect();
    let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
    analyze_replicas(&refs, interval)
}

fn cumulants(
    runs: &[&ReplicaRun],
    interval: f64,
    pick: fn(&Observation) -> &SpeciesMoments,
) -> CumulantEstimates {
    let of = |g: fn(&Cumulants) -> f64| {
        estimate(runs, interval, |r| {
            r.series.iter().map(|o| g(&pick(o).cumulants)).collect()
        })
    };
    CumulantEstimates {
        a20: of(|c| c.a20),
        a02: of(|c| c.a02),
        a11: of(|c| c.a11),
        b: of(|c| c.b),
    }
}

fn mean_observation(obs: &[&Observation]) -> Observation {
    let n = obs.len() as f64;
    let avg = |f: &dyn Fn(&Observation) -> f64| obs.iter().map(|o| f(o)).sum::<f64>() / n;
    let species = |p: fn(&Observation) -> &SpeciesMoments| SpeciesMoments {
        n: p(obs[0]).n,
        t_tr: avg(&|o| p(o).t_tr),
        t_rot: avg(&|o| p(o).t_rot),
        cumulants: Cumulants {
            a20: avg(&|o| p(o).cumulants.a20),
            a02: avg(&|o| p(o).cumulants.a02),
            a11: avg(&|o| p(o).cumulants.a11),
            b: avg(&|o| p(o).cumulants.b),
        },
    };
    Observation {
        time: avg(&|o| o.time),
        host: species(|o| &o.host),
        impurity: species(|o| &o.impurity),
        ln_scale: avg(&|o| o.ln_scale),
    }
}

fn mean_rates(rs: &[&IntervalRates]) -> IntervalRates {
    let n = rs.len() as f64;
    let avg = |f: fn(&IntervalRates) -> f64| rs.iter().map(|r| f(r)).sum::<f64>() / n;
    IntervalRates {
        time: avg(|r| r.time),
        zeta: avg(|r| r.zeta),
        nu_host: avg(|r| r.nu_host),
        nu_impurity: avg(|r| r.nu_impurity),
    }
}

/// The replicas to pool (dsmc.md §5): an interruption may leave replicas of different
/// lengths; those with at least half the samples of the longest are pooled, the others are
/// reported, not averaged in.
fn poolable(all_runs: &[ReplicaRun]) -> Vec<&ReplicaRun> {
    let longest = all_runs.iter().map(|r| r.series.len()).max().unwrap_or(0);
    all_runs
        .iter()
        .filter(|r| r.series.len() >= 2 && 2 * r.series.len() >= longest)
        .collect()
}

/// Replica-averaged series of samples and interval rates (over the common length).
fn averaged_series(runs: &[&ReplicaRun]) -> (Vec<Observation>, Vec<IntervalRates>) {
    let len = runs.iter().map(|r| r.series.len()).min().unwrap_or(0);
    let s = (0..len)
        .map(|k| mean_observation(&runs.iter().map(|r| &r.series[k]).collect::<Vec<_>>()))
        .collect();
    let lr = runs.iter().map(|r| r.rates.len()).min().unwrap_or(0);
    let sr = (0..lr)
        .map(|k| mean_rates(&runs.iter().map(|r| &r.rates[k]).collect::<Vec<_>>()))
        .collect();
    (s, sr)
}

/// Sums of the tallies over all replicas.
struct Totals {
    host_collisions: u64,
    impurity_collisions: u64,
    candidates: u64,
    host_rollbacks: u64,
    impurity_rollbacks: u64,
    /// Collisions per particle actually done (not the last sample's time: an interruption
    /// stops mid-interval), least and most over replicas.
    reached: f64,
    max_reached: f64,
}

fn totals(all_runs: &[ReplicaRun]) -> Totals {
    let sum = |f: fn(&ReplicaRun) -> u64| all_runs.iter().map(f).sum::<u64>();
    let reached = all_runs
        .iter()
        .map(|r| r.collisions_per_particle())
        .fold(f64::INFINITY, f64::min);
    Totals {
        host_collisions: sum(|r| r.host.accepted),
        impurity_collisions: sum(|r| r.tracer.accepted),
        candidates: sum(|r| r.host.candidates + r.tracer.candidates),
        host_rollbacks: sum(|r| r.host.rollbacks),
        impurity_rollbacks: sum(|r| r.tracer.rollbacks),
        reached: if reached.is_finite() { reached } else { 0.0 },
        max_reached: all_runs
            .iter()
            .map(|r| r.collisions_per_particle())
            .fold(0.0, f64::max),
    }
}

/// One line per quantity that is not stationary, naming it and why.
fn nonstationary(named: &[(&str, &Estimate)]) -> Vec<String> {
    named
        .iter()
        .filter(|(_, e)| !e.stationary)
        .map(|(name, e)| format!("{name}: {}", e.reason.clone().unwrap_or_default()))
        .collect()
}

/// Analyse the replicas of a finished (or interrupted) run.
pub fn build(
    all_runs: &[ReplicaRun],
    impurities: usize,
    interval: f64,
    keep_series: bool,
    wall_seconds: f64,
) -> DsmcReport {
    let t0 = std::time::Instant::now();
    let has_imp = impurities > 0;
    let runs = poolable(all_runs);
    let runs = runs.as_slice();
    let of_series = |f: fn(&Observation) -> f64| {
        estimate(runs, interval, move |r| r.series.iter().map(f).collect())
    };
    let of_rates = |f: fn(&IntervalRates) -> f64| {
        estimate(runs, interval, move |r| r.rates.iter().map(f).collect())
    };
    let theta = of_series(|o| o.theta());
    let zeta = of_rates(|x| x.zeta);
    let nu_host = of_rates(|x| x.nu_host);
    let (tau_tr, tau_rot, nu_imp) = if has_imp {
        (
            of_series(|o| o.tau_tr()),
            of_series(|o| o.tau_rot()),
            of_rates(|x| x.nu_impurity),
        )
    } else {
        (
            missing("no impurities"),
            missing("no impurities"),
            missing("no impurities"),
        )
    };
    let host_c = cumulants(runs, interval, |o| &o.host);
    let imp_c = if has_imp {
        cumulants(runs, interval, |o| &o.impurity)
    } else {
        CumulantEstimates::missing("no impurities")
    };
    let mut named = vec![("theta", &theta), ("zeta", &zeta)];
    if has_imp {
        named.extend([("tau_tr", &tau_tr), ("tau_rot", &tau_rot)]);
    }
    let nonstationary = nonstationary(&named);
    let (series, series_rates) = if keep_series {
        averaged_series(runs)
    } else {
        (Vec::new(), Vec::new())
    };
    let mut timings = Counters::default();
    for r in all_runs {
        timings.merge(&r.counters);
    }
    let t = totals(all_runs);
    let interrupted = all_runs.iter().any(|r| r.interrupted);
    timings.add("analysis", t0.elapsed().as_secs_f64());
    DsmcReport {
        stationary: nonstationary.is_empty(),
        nonstationary,
        tau_tr,
        tau_rot,
        theta,
        zeta,
        cumulants: SpeciesCumulants {
            host: host_c,
            impurity: imp_c,
        },
        collision_frequency: CollisionFrequencies {
            host: nu_host,
            impurity: nu_imp,
        },
        collisions: t.host_collisions + t.impurity_collisions,
        host_collisions: t.host_collisions,
        impurity_collisions: t.impurity_collisions,
        candidates: t.candidates,
        host_rollbacks: t.host_rollbacks,
        impurity_rollbacks: t.impurity_rollbacks,
        collisions_per_particle: t.reached,
        replicas: all_runs.len(),
        replicas_pooled: runs.len(),
        short_replicas: all_runs.len() - runs.len(),
        max_collisions_per_particle: t.max_reached,
        stopped: if interrupted {
            Stopped::Interrupted
        } else {
            Stopped::Length
        },
        wall_seconds,
        timings,
        interrupted,
        series,
        series_rates,
    }
}
