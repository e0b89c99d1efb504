//! What the figures need from a simulation, independent of the method: estimates of the
//! temperature ratios and cumulants with error bars and a stationarity flag, the CPU time spent,
//! and optionally the time series. [`Simulator`] is implemented for DSMC and MD in
//! [`super::runners`]; tests may supply their own.

use crate::model::ImpurityProblem;
use crate::observe::{Estimate, Observation};
use crate::theory::evolution::RatioState;
use crate::Result;

/// Which method produced a point (drawn as: theory lines, DSMC filled, MD open symbols).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Source {
    /// Maxwellian theory.
    Theory,
    /// Sonine (cumulant) theory (derivations/sonine.md).
    Sonine,
    /// Galerkin theory (derivations/galerkin.md).
    Galerkin,
    /// Direct simulation Monte Carlo.
    Dsmc,
    /// Event-driven molecular dynamics.
    Md,
}

impl Source {
    /// Name used in CSVs and legends.
    pub fn name(&self) -> &'static str {
        match self {
            Source::Theory => "theory",
            Source::Sonine => "sonine",
            Source::Galerkin => "galerkin",
            Source::Dsmc => "DSMC",
            Source::Md => "MD",
        }
    }
}

/// A mean with its standard error and whether the run reached a stationary state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value {
    /// Mean.
    pub mean: f64,
    /// One standard error.
    pub stderr: f64,
    /// The series was stationary.
    pub stationary: bool,
}

impl From<&Estimate> for Value {
    fn from(e: &Estimate) -> Self {
        Value {
            mean: e.mean,
            stderr: e.stderr,
            stationary: e.stationary,
        }
    }
}

/// Cumulants of one species with error bars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CumulantValues {
    /// a20.
    pub a20: Value,
    /// a02.
    pub a02: Value,
    /// a11.
    pub a11: Value,
    /// Spin-velocity orientation correlation b (conventions.md).
    pub b: Value,
}

/// A simulation result as the figures see it.
#[derive(Debug, Clone, PartialEq)]
pub struct SimPoint {
    /// Method.
    pub source: Source,
    /// T1tr/T2tr.
    pub tau_tr: Value,
    /// T1rot/T2rot.
    pub tau_rot: Value,
    /// T2rot/T2tr.
    pub theta: Value,
    /// Host cumulants (if measured).
    pub host: Option<CumulantValues>,
    /// Impurity cumulants (if measured).
    pub impurity: Option<CumulantValues>,
    /// Core-seconds spent: the run's per-stage timers summed over its replicas (wall time if
    /// nothing was timed); an extrapolated MD point adds its two packings'.
    pub cpu_seconds: f64,
    /// Time series (when asked for).
    pub series: Vec<Observation>,
    /// Run length reached, collisions per host particle; an extrapolated MD point adds its two
    /// packings' (as `cpu_seconds`).
    pub collisions_per_particle: f64,
    /// Measured relaxation time of the slower impurity ratio (observables.md eq. 2.4), in
    /// collisions per host particle; 0 when the data show no significant transient.
    pub relaxation_time: f64,
    /// Why the run stopped (`length`, `stationary`, `cap`, `interrupted`), when the method says.
    pub stopped: Option<String>,
}

/// Size and length of a run, in the method's own terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSize {
    /// Host particles.
    pub hosts: usize,
    /// Impurity particles.
    pub impurities: usize,
    /// Collisions per host particle.
    pub collisions_per_particle: f64,
    /// Replicas (DSMC; MD ignores it).
    pub replicas: usize,
    /// Seed.
    pub seed: u64,
}

/// Run options of a figure's simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimRequest {
    /// Size and length.
    pub size: RunSize,
    /// Keep the time series.
    pub keep_series: bool,
    /// Initial ratios (None: the method's default start).
    pub initial: Option<RatioState>,
    /// Run until every reported ratio is stationary with this relative standard error, the
    /// request's `collisions_per_particle` being the cap (None: run that length).
    pub until_stationary: Option<f64>,
    /// Tracer MD only: run at both volume fractions and report the phi -> 0 extrapolation
    /// (md.md §9.7, eq. 9.7); None: one run at the method's packing. DSMC ignores it.
    pub md_packings: Option<(f64, f64)>,
}

/// A simulation method the figures can run.
pub trait Simulator: Sync {
    /// The method.
    fn source(&self) -> Source;
    /// Run one point.
    fn run(&self, problem: &ImpurityProblem, req: &SimRequest) -> Result<SimPoint>;
    /// The method's settings for `req`, for provenance records.
    fn settings_json(&self, req: &SimRequest) -> serde_json::Value;
    /// Run several problems that share the host (species 2 and pair 22) with one request, in
    /// order. The default runs them one by one; the DSMC runs them as tracer species of one
    /// host gas (derivations/dsmc.md §8.3).
    fn run_shared(&self, problems: &[ImpurityProblem], req: &SimRequest) -> Result<Vec<SimPoint>> {
        problems.iter().map(|p| self.run(p, req)).collect()
    }
}

/// `f` at every item, in parallel on the rayon pool (issue 22 item 2), results in the items'
/// order. Each figure point is a seeded run independent of the others, so the results do not
/// depend on the order or the number of threads; the first error (in item order) is returned.
pub fn par_points<T: Sync, R: Send>(
    items: &[T],
    f: impl Fn(&T) -> Result<R> + Sync + Send,
) -> Result<Vec<R>> {
    use rayon::prelude::*;
    items
        .par_iter()
        .map(f)
        .collect::<Vec<Result<R>>>()
        .into_iter()
        .collect()
}

/// `f` at every item on the rayon pool, the items started longest first by `cost` (largest
/// first, ties in item order: the greedy "longest processing time" rule, so the last item to
/// finish is a short one and both cores stay busy to the end; issue 22 item 5), results in the
/// items' order. Each worker takes the next item off one shared queue; nested parallel work
/// inside `f` (DSMC replicas, MD packings) is stolen by workers whose queue ran dry. As in
/// [`par_points`], each item is a seeded run independent of the others, so the results depend
/// neither on `cost`, nor the order, nor the number of threads; the first error (in item
/// order) is returned.
pub fn longest_first<T: Sync, R: Send>(
    items: &[T],
    cost: impl Fn(&T) -> f64,
    f: impl Fn(&T) -> Result<R> + Sync + Send,
) -> Result<Vec<R>> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let n = items.len();
    let costs: Vec<f64> = items.iter().map(cost).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<R>>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let workers = rayon::current_num_threads().clamp(1, n.max(1));
    (0..workers).into_par_iter().for_each(|_| loop {
        let k = next.fetch_add(1, Ordering::Relaxed);
        let Some(&i) = order.get(k) else { break };
        let r = f(&items[i]);
        *slots[i].lock().expect("result slot") = Some(r);
    });
    slots
        .into_iter()
        .map(|s| {
            s.into_inner()
                .expect("result slot")
                .unwrap_or_else(|| Err(crate::Error::Simulation("a figure run did not run".into())))
        })
        .collect()
}

/// Start of the simulations of the stationary figures: the host at its theoretical HCS
/// T2rot/T2tr (removing the host's slow rotational transient, which is not what the figures
/// are about) and the impurity at the host's temperatures. The stationary state does not
/// depend on the start; methods without a choice of start (MD) ignore it.
pub fn hcs_start(problem: &ImpurityProblem) -> RatioState {
    let theta = crate::theory::host_hcs(problem).theta().unwrap_or(1.0);
    RatioState {
        theta,
        tau_tr: 1.0,
        tau_rot: 1.0,
    }
}

/// A candidate start for fig2's until-stationary DSMC runs, measured but **not used by the
/// figures** (dsmc.md eq. 5.4): host and impurity at the Galerkin theory's HCS (galerkin.md,
/// the default K, P at E = 0, pinned: ~10 ms a point, 3-18 % from the simulated ratios near the
/// runaway, where the Maxwellian is off by up to x3.4). It cuts the ten heavy points of fig2a
/// and fig2b from 24343 to 11455 collisions per particle, each point within its error bars of
/// the run from tau = 1, but five seeds at sigma1/sigma2 = 1.5, alpha 0.7 put tau_tr 0.3 % lower
/// (4 seed-scatter errors), so it is not proven unbiased and the figures keep [`hcs_start`].
/// Disks (the Galerkin theory is 3D only), sizes where it has no HCS, or ratios outside the
/// DSMC's start range fall back to [`hcs_start`]. `tests/figtime_start.rs` checks it.
pub fn theory_start(problem: &ImpurityProblem) -> RatioState {
    use crate::theory::galerkin::{resolutions, GalerkinPoint};
    let fallback = hcs_start(problem);
    if problem.dimension != crate::model::Dimension::Three {
        return fallback;
    }
    // E = 0 pinned: the level this start was measured at (the default is E = 1, galerkin.md §17)
    let Ok(ladder) = resolutions(None, None, None, Some(0)) else {
        return fallback;
    };
    let Ok(g) = GalerkinPoint::solve(problem, &ladder, None) else {
        return fallback;
    };
    let f = g.finest();
    let (lo, hi) = crate::dsmc::INITIAL_RATIO_RANGE;
    let ok = |x: Option<f64>| x.filter(|x| x.is_finite() && (lo..=hi).contains(x));
    match (ok(f.theta), ok(f.tau_tr), ok(f.tau_rot)) {
        (Some(theta), Some(tau_tr), Some(tau_rot)) => RatioState {
            theta,
            tau_tr,
            tau_rot,
        },
        _ => fallback,
    }
}

/// A [`Simulator`] that remembers its results, so figures sharing runs (fig2a and cumulants)
/// compute them once.
pub struct Cached<'a> {
    inner: &'a dyn Simulator,
    done: std::sync::Mutex<Vec<(String, SimPoint)>>,
}

impl<'a> Cached<'a> {
    /// Wrap `inner`.
    pub fn new(inner: &'a dyn Simulator) -> Self {
        Cached {
            inner,
            done: std::sync::Mutex::new(Vec::new()),
        }
    }
}

impl Simulator for Cached<'_> {
    fn source(&self) -> Source {
        self.inner.source()
    }
    fn run(&self, problem: &ImpurityProblem, req: &SimRequest) -> Result<SimPoint> {
        let key = format!("{problem:?} {req:?}");
        if let Some((_, p)) = self
            .done
            .lock()
            .expect("cache lock")
            .iter()
            .find(|(k, _)| *k == key)
        {
            return Ok(p.clone());
        }
        let p = self.inner.run(problem, req)?;
        self.done.lock().expect("cache lock").push((key, p.clone()));
        Ok(p)
    }
    fn settings_json(&self, req: &SimRequest) -> serde_json::Value {
        self.inner.settings_json(req)
    }
    fn run_shared(&self, problems: &[ImpurityProblem], req: &SimRequest) -> Result<Vec<SimPoint>> {
        let keys: Vec<String> = problems.iter().map(|p| format!("{p:?} {req:?}")).collect();
        let cached = |k: &String| {
            self.done
                .lock()
                .expect("cache lock")
                .iter()
                .find(|(d, _)| d == k)
                .map(|(_, p)| p.clone())
        };
        let missing: Vec<ImpurityProblem> = problems
            .iter()
            .zip(&keys)
            .filter(|(_, k)| cached(k).is_none())
            .map(|(p, _)| *p)
            .collect();
        if !missing.is_empty() {
            let fresh = self.inner.run_shared(&missing, req)?;
            let mut done = self.done.lock().expect("cache lock");
            for (p, r) in missing.iter().zip(fresh) {
                done.push((format!("{p:?} {req:?}"), r));
            }
        }
        keys.iter()
            .map(|k| {
                cached(k)
                    .ok_or_else(|| crate::Error::Simulation("a shared point was not run".into()))
            })
            .collect()
    }
}
