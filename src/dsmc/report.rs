//! From replica time series to estimates (derivations/dsmc.md §5): the replicas' series of
//! each quantity are analysed together by `observe::analyze_replicas` (pooled transient cut,
//! relaxation and correlation times, error bar and verdict, observables.md §2; theta, tau_tr
//! and tau_rot as one run's coupled series, `observe::analyze_coupled`, eq. 2.5b). Replicas an
//! interruption left with fewer than half the samples of the longest are not pooled (§5).

use super::replica::{IntervalRates, ReplicaRun};
use crate::counters::Counters;
use crate::observe::{
    analyze_coupled, analyze_replicas, Cumulants, Estimate, Observation, SpeciesMoments,
};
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
    /// Accepted collisions of every pair, over all replicas: host-host plus tracer-host (12),
    /// and in a mixture the 11 collisions too (`mixture.collisions_11`).
    pub collisions: u64,
    /// Accepted host-host collisions.
    pub host_collisions: u64,
    /// Accepted tracer-host collisions.
    pub impurity_collisions: u64,
    /// Candidate pairs examined (of every pair, as `collisions`).
    pub candidates: u64,
    /// Roll-backs of the paired host kernel (derivations/dsmc.md eq. 2.16): slots redrawn
    /// because a held collision raised the speed bound (candidates counts the kept slots).
    pub host_rollbacks: u64,
    /// Roll-backs of the paired tracer kernel (the same, for tracer-host collisions).
    pub impurity_rollbacks: u64,
    /// Run length reached, collisions per host particle: the least over the replicas pooled
    /// into the estimates (an interruption can leave replicas too short to pool; they are
    /// counted in `short_replicas`, and would otherwise make a run of thousands of
    /// collisions per particle report a handful: issue 21 item 11).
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
    /// A binary mixture's own results (dsmc.md §8, eq. 8.2), as top-level keys; absent in the
    /// tracer limit.
    #[serde(flatten)]
    pub mixture: Option<MixtureResults>,
    /// Distributions of c^2 and w^2 over the stationary part (`--distributions`,
    /// observables.md §4); absent (not in the JSON) otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distributions: Option<crate::observe::Distributions>,
}

/// What a mixture run reports besides the tracer-limit keys (dsmc.md §8).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MixtureResults {
    /// x1 simulated, `N1/(N1 + N2)`.
    pub concentration: f64,
    /// Particles of species 1.
    pub n1: usize,
    /// Host particles.
    pub n2: usize,
    /// theta1 = T1rot/T1tr.
    pub theta1: Estimate,
    /// Accepted 11 collisions, all replicas (12 and 22: `impurity_collisions`,
    /// `host_collisions`).
    pub collisions_11: u64,
}

/// The mixture's own results of the replicas `all_runs` (theta1 pooled as every ratio).
pub fn mixture_results(
    all_runs: &[ReplicaRun],
    n2: usize,
    n1: usize,
    interval: f64,
) -> MixtureResults {
    let runs = poolable(all_runs);
    let theta1 = estimate(&runs, interval, |r| {
        r.series
            .iter()
            .map(|o| o.impurity.t_rot / o.impurity.t_tr)
            .collect()
    });
    MixtureResults {
        concentration: super::mixture::concentration_of(n2, n1),
        n1,
        n2,
        theta1,
        collisions_11: all_runs.iter().map(|r| r.self_pairs.accepted).sum(),
    }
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
    /// 11 collisions (a mixture's; 0 for tracers).
    self_collisions: u64,
    candidates: u64,
    host_rollbacks: u64,
    impurity_rollbacks: u64,
    /// Collisions per particle actually done (not the last sample's time: an interruption
    /// stops mid-interval), least over the pooled replicas and most over all.
    reached: f64,
    max_reached: f64,
}

fn totals(all_runs: &[ReplicaRun]) -> Totals {
    let sum = |f: fn(&ReplicaRun) -> u64| all_runs.iter().map(f).sum::<u64>();
    let pooled = poolable(all_runs);
    let reached = if pooled.is_empty() {
        all_runs.iter().collect()
    } else {
        pooled
    }
    .iter()
    .map(|r| r.collisions_per_particle())
    .fold(f64::INFINITY, f64::min);
    Totals {
        host_collisions: sum(|r| r.host.accepted),
        impurity_collisions: sum(|r| r.tracer.accepted),
        self_collisions: sum(|r| r.self_pairs.accepted),
        // a mixture's 11 pairs too: its `collisions` left out a quarter of them at x1 = 0.5
        candidates: sum(|r| r.host.candidates + r.tracer.candidates + r.self_pairs.candidates),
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

/// Analyse the replicas of a finished (or interrupted) run; theta, tau_tr and tau_rot as one
/// run's coupled series (observables.md eq. 2.5b; zeta is not coupled), the impurity acting
/// back on the host when `acts_back` (the binary mixture).
pub fn build(
    all_runs: &[ReplicaRun],
    impurities: usize,
    interval: f64,
    keep_series: bool,
    wall_seconds: f64,
    acts_back: bool,
) -> DsmcReport {
    let t0 = std::time::Instant::now();
    let has_imp = impurities > 0;
    let runs = poolable(all_runs);
    let runs = runs.as_slice();
    let series = |f: fn(&Observation) -> f64| -> Vec<Vec<f64>> {
        runs.iter()
            .map(|r| r.series.iter().map(f).collect())
            .collect()
    };
    let of_rates = |f: fn(&IntervalRates) -> f64| {
        estimate(runs, interval, move |r| r.rates.iter().map(f).collect())
    };
    // zeta is not coupled (eq. 2.5b): a rate over one sampling interval, its noise is white
    let host = [series(|o| o.theta())];
    let imp = if has_imp {
        vec![series(|o| o.tau_tr()), series(|o| o.tau_rot())]
    } else {
        Vec::new()
    };
    let (h, i) = analyze_coupled(&host, &imp, interval, acts_back);
    let theta = h.into_iter().next().expect("theta");
    let zeta = of_rates(|x| x.zeta);
    let nu_host = of_rates(|x| x.nu_host);
    let (tau_tr, tau_rot, nu_imp) = match <[Estimate; 2]>::try_from(i) {
        Ok([tr, rot]) => (tr, rot, of_rates(|x| x.nu_impurity)),
        Err(_) => (
            missing("no impurities"),
            missing("no impurities"),
            missing("no impurities"),
        ),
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
    let cumulants = SpeciesCumulants {
        host: host_c,
        impurity: imp_c,
    };
    let distributions = distributions(runs, &theta, &tau_tr, &tau_rot, &cumulants);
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
        cumulants,
        collision_frequency: CollisionFrequencies {
            host: nu_host,
            impurity: nu_imp,
        },
        collisions: t.host_collisions + t.impurity_collisions + t.self_collisions,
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
        mixture: None,
        distributions,
    }
}

/// The histograms of the pooled replicas after the moments' transient cuts: the same samples
/// the moments use (observables.md §4); `None` when they were not accumulated.
fn distributions(
    runs: &[&ReplicaRun],
    theta: &Estimate,
    tau_tr: &Estimate,
    tau_rot: &Estimate,
    cumulants: &SpeciesCumulants,
) -> Option<crate::observe::Distributions> {
    if runs.is_empty() {
        return None;
    }
    let hs: Option<Vec<_>> = runs.iter().map(|r| r.distributions.as_deref()).collect();
    Some(crate::observe::distributions::after_moments(
        &hs?, theta, tau_tr, tau_rot, cumulants,
    ))
}

#[cfg(test)]
mod tests {
    //! The report on synthetic replicas whose series are known: every reported quantity is
    //! the observer's estimate of the right series (the ratio it names, not a neighbour),
    //! within a few error bars of the value the series were drawn around; the replica
    //! averages, pooling rule and tallies are exact.
    use super::*;
    use crate::dsmc::kernel::Tally;
    use crate::observe::analyze_replicas;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    type Rng = rand_xoshiro::Xoshiro256PlusPlus;

    /// Values the synthetic series fluctuate around (all different, so a swap shows).
    const T2TR: f64 = 1.0;
    const THETA: f64 = 0.8;
    const TAU_TR: f64 = 1.1;
    const TAU_ROT: f64 = 0.9;
    const ZETA: f64 = 0.3;
    const NU_HOST: f64 = 7.1;
    const NU_IMP: f64 = 5.3;
    /// Relative noise of each sample.
    const NOISE: f64 = 0.01;

    fn cum(rng: &mut Rng, c: f64) -> Cumulants {
        let mut g = |x: f64| {
            x + NOISE * {
                let z: f64 = StandardNormal.sample(rng);
                z
            }
        };
        Cumulants {
            a20: g(c),
            a02: g(2.0 * c),
            a11: g(3.0 * c),
            b: g(4.0 * c),
        }
    }

    /// A replica of `len` samples (white noise around the constants above); `drift` adds a
    /// ramp of that relative size to T2rot (so theta is not stationary).
    fn replica(seed: u64, len: usize, drift: f64, imp: bool) -> ReplicaRun {
        let mut rng = Rng::seed_from_u64(seed);
        let mut g = |x: f64| {
            x * (1.0
                + NOISE * {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    z
                })
        };
        let series: Vec<Observation> = (0..len)
            .map(|k| {
                let ramp = 1.0 + drift * k as f64 / len as f64;
                let t_rot = g(THETA * T2TR) * ramp;
                let host = SpeciesMoments {
                    n: 100,
                    t_tr: T2TR,
                    t_rot,
                    cumulants: Cumulants::default(),
                };
                let impurity = SpeciesMoments {
                    n: if imp { 10 } else { 0 },
                    t_tr: if imp { g(TAU_TR * T2TR) } else { 0.0 },
                    t_rot: if imp { g(TAU_ROT) * t_rot } else { 0.0 },
                    cumulants: Cumulants::default(),
                };
                Observation {
                    time: k as f64 * 0.5,
                    host,
                    impurity,
                    ln_scale: -0.1 * k as f64,
                }
            })
            .collect();
        let mut crng = Rng::seed_from_u64(seed ^ 0xc0ffee);
        let series = series
            .into_iter()
            .map(|mut o| {
                o.host.cumulants = cum(&mut crng, 0.01);
                if imp {
                    o.impurity.cumulants = cum(&mut crng, -0.02);
                }
                o
            })
            .collect::<Vec<_>>();
        let rates = (1..len)
            .map(|k| IntervalRates {
                time: k as f64 * 0.5,
                zeta: g(ZETA),
                nu_host: g(NU_HOST),
                nu_impurity: if imp { g(NU_IMP) } else { f64::NAN },
            })
            .collect();
        let s = seed;
        ReplicaRun {
            series,
            rates,
            host: Tally {
                candidates: 1000 + s,
                accepted: 500 + 2 * s,
                rollbacks: 3 + s,
            },
            tracer: Tally {
                candidates: 200 + 5 * s,
                accepted: 50 + 7 * s,
                rollbacks: 1 + 11 * s,
            },
            others: Vec::new(),
            self_pairs: Tally::default(),
            counters: Counters::default(),
            interrupted: false,
            paused: false,
            distributions: None,
            failure: None,
            states: None,
            hosts: 100,
            carry: None,
        }
    }

    type Series = Box<dyn Fn(&ReplicaRun) -> Vec<f64>>;

    fn ser(f: fn(&Observation) -> f64) -> Series {
        Box::new(move |r: &ReplicaRun| r.series.iter().map(f).collect())
    }

    fn rat(f: fn(&IntervalRates) -> f64) -> Series {
        Box::new(move |r: &ReplicaRun| r.rates.iter().map(f).collect())
    }

    /// The observer's estimate of `f` over the replicas `runs`, computed here from the series.
    fn direct(runs: &[&ReplicaRun], f: Series) -> Estimate {
        let xs: Vec<Vec<f64>> = runs.iter().map(|r| f(r)).collect();
        let refs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
        analyze_replicas(&refs, 0.5)
    }

    /// `e` is `want` (the observer's estimate of the named series) and its mean lies within 5
    /// standard errors `sigma / sqrt(samples)` of `truth` (white noise of `sigma` per sample).
    /// Its reported error bar is at least 0.7 of that (the autocorrelation estimate from ~1000
    /// samples is good to ~5 %) and below 4 times it (the error bar is the largest of three
    /// estimates; the Student-t spread of 3 replica means, 1.32 sqrt(chi-square(2)/2) se,
    /// exceeds 4 se with probability exp(-9.2) ~ 1e-4). With 1 % noise
    /// per sample a 2 % error in a ratio is > 10 reported error bars.
    fn check(name: &str, e: &Estimate, want: &Estimate, truth: f64, sigma: f64) {
        assert_eq!(e, want, "{name}");
        let se = sigma / (e.samples as f64).sqrt();
        assert!(e.samples > 1000, "{name}: {e:?}");
        assert!(
            e.stderr > 0.7 * se && e.stderr < 4.0 * se,
            "{name}: {e:?}, want ~{se}"
        );
        assert!(
            (e.mean - truth).abs() < 5.0 * se,
            "{name}: {e:?} vs {truth}"
        );
    }

    #[test]
    fn each_quantity_is_the_estimate_of_its_own_series() {
        let all: Vec<ReplicaRun> = (0..3).map(|s| replica(s, 400, 0.0, true)).collect();
        let runs: Vec<&ReplicaRun> = all.iter().collect();
        let rep = build(&all, 10, 0.5, false, 1.0, false);
        let d = |f| direct(&runs, f);
        let n = NOISE;
        let r = |name, e, f, truth: f64| check(name, e, &d(f), truth, n * truth);
        r(
            "theta",
            &rep.theta,
            ser(|o| o.host.t_rot / o.host.t_tr),
            THETA,
        );
        let tau_tr = ser(|o| o.impurity.t_tr / o.host.t_tr);
        r("tau_tr", &rep.tau_tr, tau_tr, TAU_TR);
        let tau_rot = ser(|o| o.impurity.t_rot / o.host.t_rot);
        r("tau_rot", &rep.tau_rot, tau_rot, TAU_ROT);
        r("zeta", &rep.zeta, rat(|x| x.zeta), ZETA);
        let nu = &rep.collision_frequency;
        r("nu_host", &nu.host, rat(|x| x.nu_host), NU_HOST);
        r("nu_imp", &nu.impurity, rat(|x| x.nu_impurity), NU_IMP);
        let (h, i) = (&rep.cumulants.host, &rep.cumulants.impurity);
        let c = |name, e, f, truth| check(name, e, &d(ser(f)), truth, n);
        c("host a20", &h.a20, |o| o.host.cumulants.a20, 0.01);
        c("host a02", &h.a02, |o| o.host.cumulants.a02, 0.02);
        c("host a11", &h.a11, |o| o.host.cumulants.a11, 0.03);
        c("host b", &h.b, |o| o.host.cumulants.b, 0.04);
        c("imp a20", &i.a20, |o| o.impurity.cumulants.a20, -0.02);
        c("imp a02", &i.a02, |o| o.impurity.cumulants.a02, -0.04);
        c("imp a11", &i.a11, |o| o.impurity.cumulants.a11, -0.06);
        c("imp b", &i.b, |o| o.impurity.cumulants.b, -0.08);
        // no series asked for
        assert!(rep.series.is_empty() && rep.series_rates.is_empty());
    }

    /// Replicas of 40, 40, 20 (half the longest: pooled), 19 and 1 samples: three pooled, two
    /// short; the averaged series is over the common length of the pooled ones (20), each
    /// sample the plain mean over the three; the tallies are sums (or least/most) over all five.
    #[test]
    fn pooling_averages_and_tallies_are_exact() {
        let lens = [40, 40, 20, 19, 1];
        let all: Vec<ReplicaRun> = lens
            .iter()
            .enumerate()
            .map(|(s, &len)| replica(s as u64, len, 0.0, true))
            .collect();
        let rep = build(&all, 10, 0.5, true, 1.0, false);
        assert_eq!(
            (rep.replicas, rep.replicas_pooled, rep.short_replicas),
            (5, 3, 2)
        );
        assert_eq!(rep.theta.replicas, 3);
        assert_eq!(rep.theta.samples + 3 * rep.theta.start, 3 * 20);
        let pooled = &all[..3];
        assert_eq!(rep.series.len(), 20);
        assert_eq!(rep.series_rates.len(), 19);
        let mean = |f: &dyn Fn(&ReplicaRun) -> f64| pooled.iter().map(f).sum::<f64>() / 3.0;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1.0);
        for (k, o) in rep.series.iter().enumerate() {
            assert!(close(o.time, mean(&|r| r.series[k].time)));
            assert!(close(o.ln_scale, mean(&|r| r.series[k].ln_scale)));
            assert!(close(o.host.t_tr, mean(&|r| r.series[k].host.t_tr)));
            assert!(close(o.host.t_rot, mean(&|r| r.series[k].host.t_rot)));
            assert!(close(o.impurity.t_tr, mean(&|r| r.series[k].impurity.t_tr)));
            assert!(close(
                o.impurity.t_rot,
                mean(&|r| r.series[k].impurity.t_rot)
            ));
            let (c, cs) = (&o.impurity.cumulants, |r: &ReplicaRun| {
                r.series[k].impurity.cumulants
            });
            assert!(close(c.a20, mean(&|r| cs(r).a20)) && close(c.b, mean(&|r| cs(r).b)));
            assert!(close(c.a02, mean(&|r| cs(r).a02)) && close(c.a11, mean(&|r| cs(r).a11)));
            let c = &o.host.cumulants;
            assert!(close(c.a20, mean(&|r| r.series[k].host.cumulants.a20)));
            assert_eq!((o.host.n, o.impurity.n), (100, 10));
        }
        for (k, x) in rep.series_rates.iter().enumerate() {
            assert!(close(x.time, mean(&|r| r.rates[k].time)));
            assert!(close(x.zeta, mean(&|r| r.rates[k].zeta)));
            assert!(close(x.nu_host, mean(&|r| r.rates[k].nu_host)));
            assert!(close(x.nu_impurity, mean(&|r| r.rates[k].nu_impurity)));
        }
        // tallies: replica s has host (1000+s, 500+2s, 3+s), tracer (200+5s, 50+7s, 1+11s)
        let sum = |f: fn(u64) -> u64| (0..5).map(f).sum::<u64>();
        assert_eq!(rep.host_collisions, sum(|s| 500 + 2 * s));
        assert_eq!(rep.impurity_collisions, sum(|s| 50 + 7 * s));
        assert_eq!(rep.collisions, sum(|s| 550 + 9 * s));
        assert_eq!(rep.candidates, sum(|s| 1200 + 6 * s));
        assert_eq!(rep.host_rollbacks, sum(|s| 3 + s));
        assert_eq!(rep.impurity_rollbacks, sum(|s| 1 + 11 * s));
        // clock: host collisions / (N2/2), N2 = 100; least replica 0, most replica 4
        assert_eq!(rep.collisions_per_particle, 500.0 / 50.0);
        assert_eq!(rep.max_collisions_per_particle, 508.0 / 50.0);
        assert_eq!(rep.stopped, Stopped::Length);
        assert!(!rep.interrupted);
    }

    /// A replica of one sample only, alone: nothing to pool, every estimate missing.
    #[test]
    fn replicas_of_one_sample_are_not_pooled() {
        let all = vec![replica(0, 1, 0.0, true)];
        let rep = build(&all, 10, 0.5, true, 1.0, false);
        assert_eq!((rep.replicas_pooled, rep.short_replicas), (0, 1));
        assert!(rep.theta.mean.is_nan() && rep.series.is_empty());
    }

    /// Without impurities the impurity estimates are missing ("no impurities") and left out
    /// of the verdict; `nonstationary` lists exactly the named estimates that are flagged, and
    /// `stationary` is its emptiness. A theta drifting by 20 % over the run is flagged.
    #[test]
    fn verdict_lists_the_flagged_quantities() {
        let all: Vec<ReplicaRun> = (0..2).map(|s| replica(s, 300, 0.0, false)).collect();
        let rep = build(&all, 0, 0.5, false, 1.0, false);
        for e in [&rep.tau_tr, &rep.tau_rot, &rep.collision_frequency.impurity] {
            assert!(e.mean.is_nan() && !e.stationary);
            assert_eq!(e.reason.as_deref(), Some("no impurities"));
        }
        let ic = &rep.cumulants.impurity;
        for e in [&ic.a20, &ic.a02, &ic.a11, &ic.b] {
            assert!(e.mean.is_nan() && e.reason.as_deref() == Some("no impurities"));
        }
        let flagged = |named: &[(&str, &Estimate)]| -> Vec<String> {
            let f = named.iter().filter(|(_, e)| !e.stationary);
            f.map(|(n, e)| format!("{n}: {}", e.reason.as_ref().unwrap()))
                .collect()
        };
        let want = flagged(&[("theta", &rep.theta), ("zeta", &rep.zeta)]);
        assert_eq!(rep.nonstationary, want);
        assert_eq!(rep.stationary, want.is_empty());

        let all: Vec<ReplicaRun> = (0..2).map(|s| replica(s, 300, 0.2, true)).collect();
        let rep = build(&all, 10, 0.5, false, 1.0, false);
        assert!(!rep.theta.stationary && !rep.stationary);
        assert!(rep.nonstationary[0].starts_with("theta: "));
        let want = flagged(&[
            ("theta", &rep.theta),
            ("zeta", &rep.zeta),
            ("tau_tr", &rep.tau_tr),
            ("tau_rot", &rep.tau_rot),
        ]);
        assert_eq!(rep.nonstationary, want);
    }

    /// The run length is the least of the pooled replicas', not of the short ones an
    /// interruption left out (issue 21 item 11: an interrupted run reported 2 collisions per
    /// particle when the pooled replicas had done 3700).
    #[test]
    fn run_length_is_that_of_the_pooled_replicas() {
        let lens = [40, 40, 20, 19, 1];
        let all: Vec<ReplicaRun> = lens
            .iter()
            .enumerate()
            .map(|(s, &len)| {
                // host collisions in proportion to the samples done, as in a real run
                let mut r = replica(s as u64, len, 0.0, true);
                r.host.accepted = 25 * len as u64;
                r
            })
            .collect();
        let rep = build(&all, 10, 0.5, false, 1.0, false);
        assert_eq!((rep.replicas_pooled, rep.short_replicas), (3, 2));
        // 25 * 20 host collisions over 100/2 hosts: the shortest pooled replica's length
        assert_eq!(rep.collisions_per_particle, 10.0);
        assert_eq!(rep.max_collisions_per_particle, 20.0);
    }
}
