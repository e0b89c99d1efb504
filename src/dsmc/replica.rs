//! One replica of the scaled-HCS run (derivations/dsmc.md §3): Strang-split steps of tracers
//! and hosts, samples at fixed intervals of collisions per host particle, the common rescaling
//! after each sample, and the per-interval cooling rate and collision frequencies (eqs. 3.4-3.6).

use super::classes::SpeedClasses;
use super::gas::Gas;
use super::kernel::{
    ClassKernel, HostKernel, Ntc, NtcDisks, Selector, Sphere, SphereDisks, Tally, TracerKernel,
};
use super::rng::{replica_seed, FastRng};
use super::settings::{DsmcSettings, InitialState, Selection};
use super::species::SpeciesSet;
use crate::collision::Vec3;
use crate::counters::Counters;
use crate::model::{Dimension, ImpurityProblem};
use crate::observe::{Observation, SpeciesMoments};
use serde::Serialize;
use std::time::Instant;

/// Internal switches of a replica (tests use them to show what each correction is for).
#[derive(Debug, Clone, Copy)]
pub struct ReplicaOptions {
    /// Remove the host's centre-of-mass velocity at start and at every rescaling (eq. 3.2).
    /// Only tests switch this off, to show that the temperatures are corrupted without it.
    pub remove_drift: bool,
    /// Return the initial and final particle states (tests).
    pub keep_state: bool,
    /// Carry out NTC collisions one at a time ([`HostKernel::advance`],
    /// [`TracerKernel::advance`]) instead of in pairs ([`HostKernel::advance_paired`],
    /// [`TracerKernel::advance_paired`], eq. 2.16). Tests compare the two.
    pub sequential: bool,
    /// Stop at the first safe point after this instant (between two steps or after a
    /// sample), with `paused` set, so that the caller can write a checkpoint and continue
    /// ([`continue_replica`] then gives the same numbers as an unpaused run).
    pub pause_at: Option<Instant>,
    /// Accumulate the histograms of c^2 and w^2 at every sample (observables.md §4).
    pub distributions: bool,
}

impl ReplicaOptions {
    fn pause_due(&self) -> bool {
        self.pause_at.is_some_and(|t| Instant::now() >= t)
    }
}

impl Default for ReplicaOptions {
    fn default() -> Self {
        ReplicaOptions {
            remove_drift: true,
            keep_state: false,
            sequential: false,
            pause_at: None,
            distributions: false,
        }
    }
}

/// Cooling rate and collision frequencies measured over one sampling interval, in units of
/// `n2 sigma2^2 sqrt(T2tr/m2)` (eqs. 3.4-3.6).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct IntervalRates {
    /// Time at the end of the interval (collisions per host particle).
    pub time: f64,
    /// Cooling rate of T2tr, `zeta*` (eq. 3.4).
    pub zeta: f64,
    /// Collisions per host particle per unit time (eq. 3.5).
    pub nu_host: f64,
    /// Collisions per impurity per unit time (eq. 3.6); NaN without impurities.
    pub nu_impurity: f64,
}

/// What one replica produced.
#[derive(Debug, Clone)]
pub struct ReplicaRun {
    /// Samples, the first at t = 0.
    pub series: Vec<Observation>,
    /// Rates over the intervals between consecutive samples (`rates[k]` ends at `series[k+1]`).
    pub rates: Vec<IntervalRates>,
    /// Host-host candidates and collisions.
    pub host: Tally,
    /// Tracer-host candidates and collisions (species 0; pair 12 of a mixture).
    pub tracer: Tally,
    /// The samples, rates and tallies of the further tracer species (dsmc.md eq. 8.4).
    pub others: Vec<SpeciesTrack>,
    /// Collisions of a back-reacting species with itself (pair 11 of a mixture, eq. 8.2).
    pub self_pairs: Tally,
    /// Where the time went.
    pub counters: Counters,
    /// Stopped by an interruption request.
    pub interrupted: bool,
    /// Stopped at [`ReplicaOptions::pause_at`] before `upto` samples (continue it).
    pub paused: bool,
    /// Stopped because the state became degenerate (message says why).
    pub failure: Option<String>,
    /// Initial and final state, when asked for.
    pub states: Option<(Gas, Gas)>,
    /// Host particles N2 (for the clock).
    pub hosts: usize,
    /// State to continue from ([`continue_replica`]); dropped by [`ReplicaRun::finish`].
    pub(super) carry: Option<Box<Carry>>,
    /// Histograms of the samples after t = 0, with `ReplicaOptions::distributions`.
    pub distributions: Option<Box<crate::observe::BlockedHistograms>>,
}

/// What a further tracer species (species `k >= 1`) of a replica produced (dsmc.md eq. 8.4):
/// its moments at every sample, its collision frequency over every interval, its tally.
#[derive(Debug, Clone, Default)]
pub struct SpeciesTrack {
    /// Moments at each sample (the first at t = 0), as `Observation::impurity` of species 0.
    pub moments: Vec<SpeciesMoments>,
    /// Collisions per particle of the species per unit time over each interval (eq. 3.6).
    pub nu: Vec<f64>,
    /// Its candidates and collisions with the host.
    pub tally: Tally,
}

/// Number of samples after t = 0 of a run with these settings.
pub fn sample_count(s: &DsmcSettings) -> usize {
    ((s.collisions_per_particle / s.sample_interval + 1e-9).floor() as usize).max(1)
}

/// Run replica `r` of a run (seeded by `replica_seed(settings.seed, r)`, eq. 4.1).
pub fn run_replica(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    init: &InitialState,
    r: usize,
    opts: &ReplicaOptions,
    on_sample: &(dyn Fn() + Sync),
) -> ReplicaRun {
    let n = sample_count(settings);
    continue_replica(problem, settings, init, r, opts, on_sample, None, n).finish()
}

/// Species `k` of a replica as a replica of the tracer limit (dsmc.md eq. 8.4): the host's
/// samples with species `k`'s moments, rates and tally in the impurity's place (no state).
/// `k = 0` is the replica's own first species.
pub fn species_view(run: &ReplicaRun, k: usize) -> ReplicaRun {
    let (series, rates, tracer) = match k.checked_sub(1).map(|j| &run.others[j]) {
        None => (run.series.clone(), run.rates.clone(), run.tracer),
        Some(t) => (
            run.series
                .iter()
                .zip(&t.moments)
                .map(|(o, m)| Observation { impurity: *m, ..*o })
                .collect(),
            run.rates
                .iter()
                .zip(&t.nu)
                .map(|(x, nu)| IntervalRates {
                    nu_impurity: *nu,
                    ..*x
                })
                .collect(),
            t.tally,
        ),
    };
    ReplicaRun {
        series,
        rates,
        host: run.host,
        tracer,
        others: Vec::new(),
        self_pairs: run.self_pairs,
        counters: run.counters.clone(),
        interrupted: run.interrupted,
        paused: run.paused,
        failure: run.failure.clone(),
        states: None,
        hosts: run.hosts,
        // the histograms describe the host and species 1 only (one tracer species)
        distributions: if k == 0 {
            run.distributions.clone()
        } else {
            None
        },
        carry: None,
    }
}

impl ReplicaRun {
    /// Drop the state kept to continue the run (frees the particles).
    pub fn finish(mut self) -> ReplicaRun {
        self.carry = None;
        self
    }
}

/// One sample, and the exact speed bounds `max |v|^2` of hosts and tracers from the same pass;
/// the further species' moments and bounds.
type Measured = (Observation, f64, f64, Vec<(SpeciesMoments, f64)>);

fn measure(set: &SpeciesSet, gas: &Gas, time: f64) -> Measured {
    let problem = set.first();
    let dim = problem.dimension;
    let z = Vec3::zeros();
    let (host, host_vmax2) = SpeciesMoments::measure_with_max_in(
        dim,
        problem.host.mass,
        problem.host.inertia(),
        &gas.host.v,
        &gas.host.omega,
        &z,
    );
    let (impurity, impurity_vmax2) = SpeciesMoments::measure_with_max_in(
        dim,
        problem.impurity.mass,
        problem.impurity.inertia(),
        &gas.impurity.v,
        &gas.impurity.omega,
        &z,
    );
    let obs = Observation {
        time,
        host,
        impurity,
        ln_scale: gas.ln_scale,
    };
    let others = gas
        .others
        .iter()
        .zip(&set.problems[1..])
        .map(|(g, p)| {
            SpeciesMoments::measure_with_max_in(
                dim,
                p.impurity.mass,
                p.impurity.inertia(),
                &g.v,
                &g.omega,
                &z,
            )
        })
        .collect();
    (obs, host_vmax2, impurity_vmax2, others)
}

/// Sample `k` into the histograms (observables.md §4), normalised by the temperatures of the
/// same snapshot (`obs`, measured on the stored velocities).
fn add_distributions(
    h: &mut crate::observe::BlockedHistograms,
    problem: &ImpurityProblem,
    gas: &Gas,
    obs: &Observation,
    k: usize,
) {
    let (hp, ip) = (&problem.host, &problem.impurity);
    let (g2, g1) = (&gas.host, &gas.impurity);
    let (o2, o1) = (&obs.host, &obs.impurity);
    h.add_sample(
        k,
        (hp.mass, hp.inertia(), &g2.v, &g2.omega, o2.t_tr, o2.t_rot),
        (ip.mass, ip.inertia(), &g1.v, &g1.omega, o1.t_tr, o1.t_rot),
    );
}

fn finite_species(m: &SpeciesMoments) -> bool {
    m.n == 0 || (m.t_tr.is_finite() && m.t_rot.is_finite())
}

fn finite(o: &Observation, others: &[(SpeciesMoments, f64)]) -> bool {
    let h = o.host.t_tr.is_finite() && o.host.t_rot.is_finite() && o.host.t_tr > 0.0;
    h && finite_species(&o.impurity) && others.iter().all(|(m, _)| finite_species(m))
}

/// Rates over an interval of physical length `dt` in which T2tr went from `t0` to `t1`, with
/// `ds` collisions per host and `ds1` per impurity (eqs. 3.4-3.6: exact for constant zeta*).
fn interval_rates(time: f64, t0: f64, t1: f64, dt: f64, ds: f64, ds1: f64) -> IntervalRates {
    let zeta = 2.0 * (1.0 / t1.sqrt() - 1.0 / t0.sqrt()) / dt;
    let x = (t0 / t1).sqrt() - 1.0;
    let shape = if x.abs() < 1e-12 {
        1.0 - 0.5 * x
    } else {
        x.ln_1p() / x
    };
    let clock = dt * t0.sqrt() * shape; // integral of sqrt(T2tr) dt
    IntervalRates {
        time,
        zeta,
        nu_host: ds / clock,
        nu_impurity: ds1 / clock,
    }
}

/// The stored velocities are rescaled (eqs. 3.2-3.3) only when their host temperature has left
/// `[RESCALE_BELOW, RESCALE_ABOVE]`; in between the rescaling is virtual (eq. 3.7).
pub const RESCALE_BELOW: f64 = 0.5;
/// See [`RESCALE_BELOW`].
pub const RESCALE_ABOVE: f64 = 2.0;

/// Multiply the temperatures of `o` by `phi2` (eq. 3.7: moments are homogeneous of degree 2 in
/// the velocity scale; cumulants are invariant) and add `ln sqrt(phi2)` to its `ln_scale`.
fn scaled(mut o: Observation, phi2: f64) -> Observation {
    for m in [&mut o.host, &mut o.impurity] {
        *m = scaled_moments(*m, phi2);
    }
    o.ln_scale += 0.5 * phi2.ln();
    o
}

/// The temperatures of `m` multiplied by `phi2` (eq. 3.7).
fn scaled_moments(mut m: SpeciesMoments, phi2: f64) -> SpeciesMoments {
    m.t_tr *= phi2;
    m.t_rot *= phi2;
    m
}

/// Collisions per host particle between two maintenance passes inside a sampling interval
/// (dsmc.md §3.1): the speed bounds are re-tightened and the stored velocities rescaled when
/// their T2tr has left `[RESCALE_BELOW, RESCALE_ABOVE]`, however long the user's interval.
pub const MAINTENANCE_INTERVAL: f64 = 1.0;

/// State a replica carries from one chunk of its run to the next (`--until-stationary`,
/// dsmc.md §3.1), and what a checkpoint stores (dsmc.md §5.2): continuing gives the same
/// numbers as running the whole length at once.
#[derive(Debug, Clone)]
pub struct Carry {
    pub(super) gas: Gas,
    pub(super) rng: FastRng,
    pub(super) classes: Option<SpeedClasses>,
    /// Carried time budgets of hosts and tracers.
    pub(super) hb: f64,
    pub(super) tb: f64,
    /// Carried time budgets of the further tracer species (eq. 8.4) and of the 11 pairs of a
    /// back-reacting species (eq. 8.2).
    pub(super) others_tb: Vec<f64>,
    pub(super) sb: f64,
    /// Collisions of the further species at the last sample.
    pub(super) prev_others: Vec<u64>,
    /// Stored T2tr at the last sample, and the virtual factor (eq. 3.7).
    pub(super) t0: f64,
    pub(super) phi2: f64,
    pub(super) prev_host: u64,
    pub(super) prev_tracer: u64,
    pub(super) steps: u64,
    /// A sampling interval left part-way (interruption or pause between two steps).
    pub(super) pending: Option<Pending>,
}

/// The running sums of a sampling interval stopped between two steps: resuming it continues
/// the same interval with the same numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pending {
    /// Physical time elapsed in the interval (§3.1).
    pub(super) dt_interval: f64,
    /// Product of the real rescalings inside the interval.
    pub(super) lam: f64,
    /// Host collisions at which the next maintenance pass is due.
    pub(super) next_maintenance: u64,
}

impl ReplicaRun {
    /// Collisions per host particle actually done (host-host collisions / (N2/2)).
    pub fn collisions_per_particle(&self) -> f64 {
        self.host.accepted as f64 / (self.hosts as f64 / 2.0)
    }
}

/// Run replica `r` on, from `prev` (or from its initial state when `None`), until it holds
/// `upto` samples after t = 0 (fewer when interrupted or failed). Same seed, same numbers,
/// however the run is cut into chunks.
#[allow(clippy::too_many_arguments)]
pub fn continue_replica(
    problem: &ImpurityProblem,
    settings: &DsmcSettings,
    init: &InitialState,
    r: usize,
    opts: &ReplicaOptions,
    on_sample: &(dyn Fn() + Sync),
    prev: Option<ReplicaRun>,
    upto: usize,
) -> ReplicaRun {
    let set = SpeciesSet::tracer(problem);
    continue_species(
        &set,
        settings,
        std::slice::from_ref(init),
        r,
        opts,
        on_sample,
        prev,
        upto,
    )
}

/// [`continue_replica`] for any species set (dsmc.md §8): `inits[k]` is species `k`'s initial
/// state (the host's `theta` is `inits[0].theta`).
#[allow(clippy::too_many_arguments)]
pub fn continue_species(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    inits: &[InitialState],
    r: usize,
    opts: &ReplicaOptions,
    on_sample: &(dyn Fn() + Sync),
    prev: Option<ReplicaRun>,
    upto: usize,
) -> ReplicaRun {
    assert_eq!(inits.len(), set.len(), "one initial state per species");
    // the dimension picks the selector's const parameter (dsmc.md §9): one branch here, none in
    // the collision loops
    match (set.first().dimension, settings.selection) {
        (Dimension::Three, Selection::Classes) => {
            run::<Ntc>(set, settings, inits, r, opts, on_sample, true, prev, upto)
        }
        (Dimension::Three, Selection::Ntc) => {
            run::<Ntc>(set, settings, inits, r, opts, on_sample, false, prev, upto)
        }
        (Dimension::Three, Selection::Sphere) => {
            run::<Sphere>(set, settings, inits, r, opts, on_sample, false, prev, upto)
        }
        (Dimension::Two, Selection::Sphere) => {
            run::<SphereDisks>(set, settings, inits, r, opts, on_sample, false, prev, upto)
        }
        // classes are refused for disks by the driver (SpeciesSet::validate_settings)
        (Dimension::Two, _) => {
            run::<NtcDisks>(set, settings, inits, r, opts, on_sample, false, prev, upto)
        }
    }
}

/// A fresh replica `r` at t = 0: Maxwellian gas from `replica_seed(seed, r)` (eq. 4.1), the
/// first sample taken.
fn start(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    inits: &[InitialState],
    r: usize,
    opts: &ReplicaOptions,
    use_classes: bool,
) -> ReplicaRun {
    let problem = set.first();
    let (n2, n1) = (settings.hosts, settings.impurities);
    let mut rng = FastRng::new(replica_seed(settings.seed, r));
    let init = &inits[0];
    let mut gas = Gas::new(
        problem.dimension,
        &problem.host,
        &problem.impurity,
        n2,
        n1,
        init,
        opts.remove_drift,
        &mut rng,
    );
    for (p, i) in set.problems[1..].iter().zip(&inits[1..]) {
        gas.add_species(&p.impurity, n1, init.theta, i, opts.remove_drift, &mut rng);
    }
    let classes = use_classes.then(|| SpeedClasses::new(&gas.host.v));
    let (first, _, _, more) = measure(set, &gas, 0.0);
    let k = set.len() - 1;
    ReplicaRun {
        series: vec![first],
        rates: Vec::new(),
        host: Tally::default(),
        tracer: Tally::default(),
        others: more
            .into_iter()
            .map(|(m, _)| SpeciesTrack {
                moments: vec![m],
                ..Default::default()
            })
            .collect(),
        self_pairs: Tally::default(),
        counters: Counters::default(),
        interrupted: false,
        paused: false,
        failure: None,
        states: opts.keep_state.then(|| (gas.clone(), gas.clone())),
        hosts: n2,
        distributions: opts
            .distributions
            .then(|| Box::new(crate::observe::BlockedHistograms::new())),
        carry: Some(Box::new(Carry {
            t0: first.host.t_tr,
            gas,
            rng,
            classes,
            hb: 0.0,
            tb: 0.0,
            others_tb: vec![0.0; k],
            sb: 0.0,
            prev_others: vec![0; k],
            phi2: 1.0,
            prev_host: 0,
            prev_tracer: 0,
            steps: 0,
            pending: None,
        })),
    }
}

/// Seconds spent per stage inside one call of [`run`].
#[derive(Default)]
struct Times {
    host: f64,
    tracer: f64,
    measure: f64,
    rescale: f64,
}

/// How a sampling interval ended.
enum IntervalEnd {
    /// The interval's host collisions are done (or the state turned degenerate): sample.
    Reached,
    /// Stopped between two steps by an interruption (`true`) or a pause (`false`); the
    /// interval's sums are in `carry.pending`.
    Stopped(bool),
}

/// The collision kernels of a replica and the step sizes (dsmc.md §2, §3.1).
struct Stepper<'a> {
    problem: &'a ImpurityProblem,
    opts: &'a ReplicaOptions,
    set: &'a SpeciesSet,
    hk: HostKernel,
    ck: ClassKernel,
    tk: TracerKernel,
    /// Kernels of the further tracer species (eq. 8.4).
    tks: Vec<TracerKernel>,
    /// A back-reacting species 1 (eq. 8.2): its 11 kernel and its mass.
    coupled: Option<(HostKernel, f64)>,
    /// The paired kernels implement NTC selection (eq. 2.16); the sphere scheme runs
    /// sequentially.
    paired: bool,
    /// N2/2: host collisions per unit of the clock.
    half: f64,
    /// Host candidates per step.
    chunk: f64,
    maintain_every: u64,
}

impl Stepper<'_> {
    /// Every species but the host for time `h`: each tracer species against the frozen host,
    /// or the 12 and 11 pairs of a back-reacting species (in the order 12, 11 on the first
    /// half step and 11, 12 on the second, so the step stays symmetric, eq. 8.3).
    fn species_step<S: Selector>(&self, c: &mut Carry, h: f64, run: &mut ReplicaRun, first: bool) {
        if let Some((k11, _)) = &self.coupled {
            let coupled = |c: &mut Carry, run: &mut ReplicaRun| {
                self.tk.advance_coupled::<S>(
                    &mut c.gas.impurity,
                    &mut c.gas.host,
                    &mut c.rng,
                    &mut c.tb,
                    h,
                    &mut run.tracer,
                )
            };
            let own = |c: &mut Carry, run: &mut ReplicaRun| {
                if self.paired {
                    k11.advance_paired(
                        &mut c.gas.impurity,
                        &mut c.rng,
                        &mut c.sb,
                        h,
                        &mut run.self_pairs,
                    )
                } else {
                    k11.advance::<S>(
                        &mut c.gas.impurity,
                        &mut c.rng,
                        &mut c.sb,
                        h,
                        &mut run.self_pairs,
                    )
                }
            };
            if first {
                coupled(c, run);
                own(c, run);
            } else {
                own(c, run);
                coupled(c, run);
            }
            return;
        }
        self.tracer_step::<S>(c, h, &mut run.tracer);
        for (k, tk) in self.tks.iter().enumerate() {
            let (p, b, t) = (
                &mut c.gas.others[k],
                &mut c.others_tb[k],
                &mut run.others[k].tally,
            );
            if self.paired {
                tk.advance_paired(p, &c.gas.host, &mut c.rng, b, h, t)
            } else {
                tk.advance::<S>(p, &c.gas.host, &mut c.rng, b, h, t)
            }
        }
    }

    fn tracer_step<S: Selector>(&self, c: &mut Carry, h: f64, t: &mut Tally) {
        if self.paired {
            self.tk.advance_paired(
                &mut c.gas.impurity,
                &c.gas.host,
                &mut c.rng,
                &mut c.tb,
                h,
                t,
            )
        } else {
            self.tk.advance::<S>(
                &mut c.gas.impurity,
                &c.gas.host,
                &mut c.rng,
                &mut c.tb,
                h,
                t,
            )
        }
    }

    /// One Strang-split step: tracers for half the step, hosts, tracers again. Returns the
    /// step's physical length.
    fn step<S: Selector>(&self, c: &mut Carry, run: &mut ReplicaRun, tm: &mut Times) -> f64 {
        let rate = match &c.classes {
            Some(cl) => self.ck.rate(cl),
            None => self.hk.rate_per_bound * HostKernel::bound(&c.gas.host),
        };
        let dt = self.chunk / rate;
        let a = Instant::now();
        self.species_step::<S>(c, 0.5 * dt, run, true);
        let b = Instant::now();
        let host = &mut run.host;
        match c.classes.as_mut() {
            Some(cl) => self
                .ck
                .advance(&mut c.gas.host, cl, &mut c.rng, &mut c.hb, dt, host),
            None if self.paired => {
                self.hk
                    .advance_paired(&mut c.gas.host, &mut c.rng, &mut c.hb, dt, host)
            }
            None => self
                .hk
                .advance::<S>(&mut c.gas.host, &mut c.rng, &mut c.hb, dt, host),
        }
        let cc = Instant::now();
        self.species_step::<S>(c, 0.5 * dt, run, false);
        let d = Instant::now();
        tm.tracer += (b - a).as_secs_f64() + (d - cc).as_secs_f64();
        tm.host += (cc - b).as_secs_f64();
        dt
    }

    /// §3.1: speed bounds re-tightened, and the stored velocities rescaled when their T2tr has
    /// left `[RESCALE_BELOW, RESCALE_ABOVE]`, inside long intervals. False on a degenerate
    /// state (the sample that follows reports it).
    fn maintain(&self, c: &mut Carry, p: &mut Pending) -> bool {
        let (obs, hv, iv, more) = measure(self.set, &c.gas, 0.0);
        if !finite(&obs, &more) {
            return false;
        }
        if (RESCALE_BELOW..=RESCALE_ABOVE).contains(&obs.host.t_tr) {
            c.gas.host.vmax2 = hv;
            c.gas.impurity.vmax2 = iv;
            for (g, (_, v)) in c.gas.others.iter_mut().zip(&more) {
                g.vmax2 = *v;
            }
            if let Some(cl) = c.classes.as_mut() {
                cl.set_vmax2(c.gas.host.vmax2);
            }
        } else {
            let lambda = self.rescale(c).0;
            p.lam *= lambda;
        }
        true
    }

    /// The real rescaling (eqs. 3.2-3.3, 8.3) and the carried budgets with it: rates scale with
    /// lambda, carried physical times with 1/lambda. Returns `(lambda, T2tr after)`.
    fn rescale(&self, c: &mut Carry) -> (f64, f64) {
        let coupled_mass = self.coupled.as_ref().map(|(_, m)| *m);
        let (lambda, t_after) =
            c.gas
                .rescale(self.problem.host.mass, coupled_mass, self.opts.remove_drift);
        c.hb /= lambda;
        c.tb /= lambda;
        c.sb /= lambda;
        c.others_tb.iter_mut().for_each(|b| *b /= lambda);
        if let Some(cl) = c.classes.as_mut() {
            cl.sort(&c.gas.host.v);
        }
        (lambda, t_after)
    }

    /// Steps until `target` host collisions (sample `k`'s), continuing `carry.pending` if the
    /// interval was left part-way; stops between steps on an interruption or a due pause.
    fn interval<S: Selector>(
        &self,
        run: &mut ReplicaRun,
        c: &mut Carry,
        target: u64,
        tm: &mut Times,
    ) -> IntervalEnd {
        let mut p = c.pending.take().unwrap_or(Pending {
            dt_interval: 0.0,
            lam: 1.0,
            next_maintenance: run.host.accepted + self.maintain_every,
        });
        while run.host.accepted < target {
            let dt = self.step::<S>(c, run, tm);
            p.dt_interval += dt * p.lam;
            c.steps += 1;
            if run.host.accepted >= p.next_maintenance && run.host.accepted < target {
                let a = Instant::now();
                p.next_maintenance = run.host.accepted + self.maintain_every;
                let ok = self.maintain(c, &mut p);
                tm.rescale += a.elapsed().as_secs_f64();
                if !ok {
                    break;
                }
            }
            if c.steps % 64 == 0 {
                let stop = crate::interrupt::requested();
                if stop || self.opts.pause_due() {
                    c.pending = Some(p);
                    return IntervalEnd::Stopped(stop);
                }
            }
        }
        c.pending = Some(p);
        IntervalEnd::Reached
    }

    /// Sample at the end of an interval: measure, the interval's rates (eqs. 3.4-3.6), the
    /// common rescaling (virtual, eq. 3.7, or real, eqs. 3.2-3.3). False on a degenerate state
    /// (`run.failure` says why).
    fn sample(&self, run: &mut ReplicaRun, c: &mut Carry, n1: usize, tm: &mut Times) -> bool {
        let p = c.pending.take().expect("an interval to end");
        let a = Instant::now();
        let (obs, host_vmax2, impurity_vmax2, more) =
            measure(self.set, &c.gas, run.host.accepted as f64 / self.half);
        tm.measure += a.elapsed().as_secs_f64();
        if !finite(&obs, &more) {
            run.failure = Some(format!(
                "degenerate state at t = {:.3} collisions per particle (T2tr = {}, T2rot = {}, T1tr = {}, T1rot = {})",
                obs.time, obs.host.t_tr, obs.host.t_rot, obs.impurity.t_tr, obs.impurity.t_rot
            ));
            return false;
        }
        let ds = (run.host.accepted - c.prev_host) as f64 / self.half;
        let ds1 = if n1 > 0 {
            (run.tracer.accepted - c.prev_tracer) as f64 / n1 as f64
        } else {
            f64::NAN
        };
        let l2 = p.lam * p.lam;
        let t1 = obs.host.t_tr;
        run.rates.push(interval_rates(
            obs.time,
            c.t0,
            t1 / l2,
            p.dt_interval,
            ds,
            ds1,
        ));
        run.series.push(scaled(obs, c.phi2 / l2));
        for (k, (t, (m, _))) in run.others.iter_mut().zip(&more).enumerate() {
            let ds_k = (t.tally.accepted - c.prev_others[k]) as f64 / n1 as f64;
            let r = interval_rates(obs.time, c.t0, t1 / l2, p.dt_interval, ds, ds_k);
            t.nu.push(r.nu_impurity);
            t.moments.push(scaled_moments(*m, c.phi2 / l2));
            c.prev_others[k] = t.tally.accepted;
        }
        if let Some(h) = run.distributions.as_mut() {
            add_distributions(h, self.problem, &c.gas, &obs, run.series.len() - 1);
        }
        c.prev_host = run.host.accepted;
        c.prev_tracer = run.tracer.accepted;
        let a = Instant::now();
        if (RESCALE_BELOW..=RESCALE_ABOVE).contains(&t1) {
            // virtual rescaling (eq. 3.7): reported units follow T2tr = 1 after each sample;
            // the speed bounds are re-tightened to the exact maxima found by the sample's pass
            // (eq. 2.3)
            c.t0 = t1;
            c.phi2 = 1.0 / t1;
            c.gas.host.vmax2 = host_vmax2;
            c.gas.impurity.vmax2 = impurity_vmax2;
            for (g, (_, v)) in c.gas.others.iter_mut().zip(&more) {
                g.vmax2 = *v;
            }
            if let Some(cl) = c.classes.as_mut() {
                cl.set_vmax2(c.gas.host.vmax2);
            }
        } else {
            let (_, t_after) = self.rescale(c);
            c.t0 = t_after;
            c.phi2 = 1.0 / t_after;
        }
        tm.rescale += a.elapsed().as_secs_f64();
        true
    }
}

#[allow(clippy::too_many_arguments)]
fn run<S: Selector>(
    set: &SpeciesSet,
    settings: &DsmcSettings,
    inits: &[InitialState],
    r: usize,
    opts: &ReplicaOptions,
    on_sample: &(dyn Fn() + Sync),
    use_classes: bool,
    prev: Option<ReplicaRun>,
    upto: usize,
) -> ReplicaRun {
    let t_start = Instant::now();
    let problem = set.first();
    assert_eq!(
        S::DIMENSION,
        problem.dimension,
        "the selector draws sigma_hat in the problem's dimension"
    );
    let (n2, n1) = (settings.hosts, settings.impurities);
    let mut run = match prev {
        Some(p) if p.carry.is_some() => p,
        _ => start(set, settings, inits, r, opts, use_classes),
    };
    let mut carry = run.carry.take().expect("a carry to continue from");
    run.interrupted = false;
    run.paused = false;
    let half = n2 as f64 / 2.0;
    let st = Stepper {
        problem,
        opts,
        set,
        hk: HostKernel::new(problem, n2, S::CANDIDATE_FACTOR),
        ck: ClassKernel::new(problem, n2),
        tk: TracerKernel::new(problem, n1, S::CANDIDATE_FACTOR),
        tks: set.problems[1..]
            .iter()
            .map(|p| TracerKernel::new(p, n1, S::CANDIDATE_FACTOR))
            .collect(),
        coupled: set.pair11.map(|pair11| {
            let density = n1 as f64 / n2 as f64;
            let k11 = HostKernel::self_pairs(
                problem.dimension,
                &problem.impurity,
                &pair11,
                n1,
                density,
                S::CANDIDATE_FACTOR,
            );
            (k11, problem.impurity.mass)
        }),
        // the paired kernels (eq. 2.16) draw sigma_hat on the sphere: disks run the sequential
        // NTC kernels (dsmc.md §9.3)
        paired: !opts.sequential && S::CANDIDATE_FACTOR == 1.0 && S::DIMENSION.is_three(),
        half,
        chunk: (n2 / 16).max(16) as f64,
        maintain_every: ((MAINTENANCE_INTERVAL * half).ceil() as u64).max(1),
    };
    run.series
        .reserve(upto.saturating_sub(run.series.len() - 1));
    let mut tm = Times::default();
    run.counters.add("init", t_start.elapsed().as_secs_f64());
    for k in run.series.len()..=upto {
        let target = (k as f64 * settings.sample_interval * half).ceil() as u64;
        if let IntervalEnd::Stopped(interrupted) =
            st.interval::<S>(&mut run, &mut carry, target, &mut tm)
        {
            run.interrupted = interrupted;
            run.paused = !interrupted;
            break;
        }
        if !st.sample(&mut run, &mut carry, n1, &mut tm) {
            break;
        }
        on_sample();
        if k < upto {
            if crate::interrupt::requested() {
                run.interrupted = true;
                break;
            }
            if opts.pause_due() {
                run.paused = true;
                break;
            }
        }
    }
    run.counters.add("host_collisions", tm.host);
    run.counters.add("tracer_collisions", tm.tracer);
    run.counters.add("measure", tm.measure);
    run.counters.add("rescale", tm.rescale);
    if let Some(states) = run.states.as_mut() {
        states.1 = carry.gas.clone();
    }
    run.carry = Some(carry);
    run
}
