//! From replica time series to estimates (derivations/dsmc.md §5): each replica's series goes
//! through `observe::analyze` (transient cut, blocking error, drift test) and the trend test
//! `observe::analyze_with_trend` (eq. 5.2); replicas are
//! combined with `observe::combine_replicas`.

use super::replica::{IntervalRates, ReplicaRun};
use crate::counters::Counters;
use crate::observe::{
    analyze_with_trend, combine_replicas, Cumulants, Estimate, Observation, SpeciesMoments,
};
use serde::Serialize;

/// Cumulant estimates of one species.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CumulantEstimates {
    /// Kurtosis-type cumulant of the velocity.
    pub a20: Estimate,
    /// Kurtosis-type cumulant of the angular velocity.
    pub a02: Estimate,
    /// Velocity-spin correlation.
    pub a11: Estimate,
}

/// Cumulants of host and impurity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeciesCumulants {
    /// Host (species 2).
    pub host: CumulantEstimates,
    /// Impurity (species 1).
    pub impurity: CumulantEstimates,
}

/// Measured collision frequencies, in units of `n2 sigma2^2 sqrt(T2tr/m2)` (eqs. 3.5, 3.6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CollisionFrequencies {
    /// Collisions per host particle per unit time (Boltzmann-Maxwell value `4 sqrt(pi)`).
    pub host: Estimate,
    /// Collisions per impurity per unit time.
    pub impurity: Estimate,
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
    Estimate {
        mean: f64::NAN,
        stderr: f64::NAN,
        start: 0,
        samples: 0,
        stationary: false,
        reason: Some(why.into()),
    }
}

fn estimate(runs: &[ReplicaRun], f: impl Fn(&ReplicaRun) -> Vec<f64>) -> Estimate {
    let per: Vec<Estimate> = runs.iter().map(|r| analyze_with_trend(&f(r))).collect();
    combine_replicas(&per)
}

fn cumulants(runs: &[ReplicaRun], pick: fn(&Observation) -> &SpeciesMoments) -> CumulantEstimates {
    let of = |g: fn(&Cumulants) -> f64| {
        estimate(runs, |r| {
            r.series.iter().map(|o| g(&pick(o).cumulants)).collect()
        })
    };
    CumulantEstimates {
        a20: of(|c| c.a20),
        a02: of(|c| c.a02),
        a11: of(|c| c.a11),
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

/// Analyse the replicas of a finished (or interrupted) run.
pub fn build(
    runs: &[ReplicaRun],
    impurities: usize,
    keep_series: bool,
    wall_seconds: f64,
) -> DsmcReport {
    let t0 = std::time::Instant::now();
    let has_imp = impurities > 0;
    let theta = estimate(runs, |r| r.series.iter().map(|o| o.theta()).collect());
    let zeta = estimate(runs, |r| r.rates.iter().map(|x| x.zeta).collect());
    let nu_host = estimate(runs, |r| r.rates.iter().map(|x| x.nu_host).collect());
    let (tau_tr, tau_rot, nu_imp) = if has_imp {
        (
            estimate(runs, |r| r.series.iter().map(|o| o.tau_tr()).collect()),
            estimate(runs, |r| r.series.iter().map(|o| o.tau_rot()).collect()),
            estimate(runs, |r| r.rates.iter().map(|x| x.nu_impurity).collect()),
        )
    } else {
        (
            missing("no impurities"),
            missing("no impurities"),
            missing("no impurities"),
        )
    };
    let host_c = cumulants(runs, |o| &o.host);
    let imp_c = if has_imp {
        cumulants(runs, |o| &o.impurity)
    } else {
        CumulantEstimates {
            a20: missing("no impurities"),
            a02: missing("no impurities"),
            a11: missing("no impurities"),
        }
    };
    let mut nonstationary = Vec::new();
    let mut check = |name: &str, e: &Estimate| {
        if !e.stationary {
            nonstationary.push(format!("{name}: {}", e.reason.clone().unwrap_or_default()));
        }
    };
    check("theta", &theta);
    check("zeta", &zeta);
    if has_imp {
        check("tau_tr", &tau_tr);
        check("tau_rot", &tau_rot);
    }
    let (series, series_rates) = if keep_series {
        let len = runs.iter().map(|r| r.series.len()).min().unwrap_or(0);
        let s = (0..len)
            .map(|k| mean_observation(&runs.iter().map(|r| &r.series[k]).collect::<Vec<_>>()))
            .collect();
        let lr = runs.iter().map(|r| r.rates.len()).min().unwrap_or(0);
        let sr = (0..lr)
            .map(|k| mean_rates(&runs.iter().map(|r| &r.rates[k]).collect::<Vec<_>>()))
            .collect();
        (s, sr)
    } else {
        (Vec::new(), Vec::new())
    };
    let mut timings = Counters::default();
    for r in runs {
        timings.merge(&r.counters);
    }
    let host_collisions: u64 = runs.iter().map(|r| r.host.accepted).sum();
    let impurity_collisions: u64 = runs.iter().map(|r| r.tracer.accepted).sum();
    let candidates = runs
        .iter()
        .map(|r| r.host.candidates + r.tracer.candidates)
        .sum();
    let host_rollbacks = runs.iter().map(|r| r.host.rollbacks).sum();
    let impurity_rollbacks = runs.iter().map(|r| r.tracer.rollbacks).sum();
    let reached = runs
        .iter()
        .map(|r| r.series.last().map_or(0.0, |o| o.time))
        .fold(f64::INFINITY, f64::min);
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
        collisions: host_collisions + impurity_collisions,
        host_collisions,
        impurity_collisions,
        candidates,
        host_rollbacks,
        impurity_rollbacks,
        collisions_per_particle: if reached.is_finite() { reached } else { 0.0 },
        replicas: runs.len(),
        wall_seconds,
        timings,
        interrupted: runs.iter().any(|r| r.interrupted),
        series,
        series_rates,
    }
}
