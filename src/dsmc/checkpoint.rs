//! DSMC checkpoints (derivations/dsmc.md §5.2): every replica's full state — particles, speed
//! bounds, generator state, carried time budgets, the part-way sampling interval, tallies,
//! samples and interval rates so far — and the run's chunk schedule, in a binary file framed
//! by [`crate::io::checkpoint_file`] (magic `RGDSCKP1`, floats as bit patterns, checksum,
//! atomic write). A resumed run continues every replica where it stopped, so its numbers are
//! bit-identical to an uninterrupted run.

use super::gas::{Gas, Particles};
use super::kernel::Tally;
use super::replica::{Carry, IntervalRates, Pending, ReplicaRun, SpeciesTrack};
use super::rng::FastRng;
use super::settings::{DsmcSettings, InitialState, MAX_PARTICLES};
use super::species::SpeciesSet;
use crate::collision::Vec3;
use crate::counters::Counters;
use crate::io::checkpoint_file::{self as file, corrupt, first_difference, Kind, Reader, Writer};
use crate::model::{Dimension, ImpurityProblem, PairCoefficients};
use crate::observe::record::{get_moments, put_moments};
use crate::observe::Observation;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file kind: magic `RGDSCKP` + version `1`, end marker `RGDSEND1`.
pub const KIND: Kind = Kind {
    name: "DSMC",
    prefix: b"RGDSCKP",
    version: b'1',
    end: b"RGDSEND1",
};

/// The readable header: the run a checkpoint belongs to.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Header {
    /// Crate version that wrote it.
    pub version: String,
    /// The problem.
    pub problem: ImpurityProblem,
    /// The settings (`collisions_per_particle` may be raised on resume).
    pub settings: DsmcSettings,
    /// The initial ratios the replicas started from.
    pub initial: InitialState,
    /// Samples per replica the current chunk runs to (the until-stationary schedule).
    pub upto: usize,
    /// The further tracer species sharing the host (dsmc.md eq. 8.4), absent in the tracer
    /// limit (so its header is unchanged).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub others: Vec<ImpurityProblem>,
    /// Their initial states.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub others_initial: Vec<InitialState>,
    /// The 11 coefficients of a back-reacting species 1 (the mixture, eq. 8.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pair11: Option<PairCoefficients>,
    /// With several species and until-stationary: which have converged so far (eq. 8.5).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub passed: Vec<bool>,
}

impl Header {
    /// The header of a run of `set` with these settings and initial states (one per species).
    pub fn new(
        set: &SpeciesSet,
        settings: &DsmcSettings,
        inits: &[InitialState],
        upto: usize,
    ) -> Self {
        Header {
            version: env!("CARGO_PKG_VERSION").into(),
            problem: *set.first(),
            settings: settings.clone(),
            initial: inits[0],
            upto,
            others: set.problems[1..].to_vec(),
            others_initial: inits[1..].to_vec(),
            pair11: set.pair11,
            passed: Vec::new(),
        }
    }
}

/// What a checkpoint restores.
pub struct Restored {
    /// Samples per replica of the chunk under way.
    pub upto: usize,
    /// The replicas, ready to continue.
    pub runs: Vec<ReplicaRun>,
    /// The species that had converged (several species, eq. 8.5; empty otherwise).
    pub passed: Vec<bool>,
}

fn put_v3s(w: &mut Writer, v: &[Vec3]) {
    for x in v {
        w.f64(x.x);
        w.f64(x.y);
        w.f64(x.z);
    }
}

fn put_particles(w: &mut Writer, p: &Particles) {
    w.u64(p.v.len() as u64);
    put_v3s(w, &p.v);
    put_v3s(w, &p.omega);
    w.f64(p.vmax2);
}

fn put_tally(w: &mut Writer, t: &Tally) {
    w.u64(t.candidates);
    w.u64(t.accepted);
    w.u64(t.rollbacks);
}

fn put_carry(w: &mut Writer, c: &Carry) {
    put_particles(w, &c.gas.host);
    put_particles(w, &c.gas.impurity);
    w.f64(c.gas.ln_scale);
    for x in c.rng.state() {
        w.u64(x);
    }
    for x in [c.hb, c.tb, c.t0, c.phi2] {
        w.f64(x);
    }
    w.u64(c.prev_host);
    w.u64(c.prev_tracer);
    w.u64(c.steps);
    match &c.pending {
        None => w.u8(0),
        Some(p) => {
            w.u8(1);
            w.f64(p.dt_interval);
            w.f64(p.lam);
            w.u64(p.next_maintenance);
        }
    }
    // the further species and a back-reacting species' 11 budget follow (absent in the
    // tracer limit, whose files are unchanged)
    for ((p, b), prev) in c.gas.others.iter().zip(&c.others_tb).zip(&c.prev_others) {
        put_particles(w, p);
        w.f64(*b);
        w.u64(*prev);
    }
}

fn put_replica(w: &mut Writer, r: &ReplicaRun, back_reacting: bool) -> Result<()> {
    let c = r
        .carry
        .as_ref()
        .ok_or_else(|| Error::Simulation("a finished replica has no state to checkpoint".into()))?;
    if c.classes.is_some() {
        return Err(Error::invalid(
            "--selection",
            "classes",
            "ntc or sphere with --checkpoint (the speed-class tables are not stored)",
        ));
    }
    w.u64(r.hosts as u64);
    put_tally(w, &r.host);
    put_tally(w, &r.tracer);
    w.opt_str(&r.failure);
    w.u64(r.series.len() as u64);
    for o in &r.series {
        w.f64(o.time);
        put_moments(w, &o.host);
        put_moments(w, &o.impurity);
        w.f64(o.ln_scale);
    }
    w.u64(r.rates.len() as u64);
    for x in &r.rates {
        for v in [x.time, x.zeta, x.nu_host, x.nu_impurity] {
            w.f64(v);
        }
    }
    put_carry(w, c);
    for t in &r.others {
        put_tally(w, &t.tally);
        for m in &t.moments {
            put_moments(w, m);
        }
        for x in &t.nu {
            w.f64(*x);
        }
    }
    if back_reacting {
        put_tally(w, &r.self_pairs);
        w.f64(c.sb);
    }
    Ok(())
}

/// Write the state of every replica (each holding its carry) to `path`, atomically.
pub fn save(path: &Path, header: &Header, runs: &[ReplicaRun]) -> Result<()> {
    let mut w = Writer::new(&KIND);
    w.bytes(&serde_json::to_vec(header)?);
    w.u64(runs.len() as u64);
    for r in runs {
        put_replica(&mut w, r, header.pair11.is_some())?;
    }
    w.commit(path, &KIND)
}

fn header_of(r: &mut Reader) -> Result<Header> {
    serde_json::from_slice(r.bytes()?).map_err(|e| corrupt(r.path, &format!("header: {e}")))
}

/// Read only the header (the scene and settings the checkpoint belongs to).
pub fn read_header(path: &Path) -> Result<Header> {
    let body = file::read(path, &KIND)?;
    header_of(&mut Reader::new(&body, path))
}

/// A run with `(problem, s, init)` may continue a checkpoint written with `h`: the same
/// physics, initial state and settings, except a changed `collisions_per_particle`.
fn compatible(
    path: &Path,
    h: &Header,
    set: &SpeciesSet,
    s: &DsmcSettings,
    inits: &[InitialState],
) -> Result<()> {
    let (problem, init) = (set.first(), &inits[0]);
    let refuse = |what: String| {
        Error::InvalidInput(format!(
            "--resume {}: checkpoint was written with different {what}; resume with the same scene and flags (only --collisions-per-particle may change)",
            path.display()
        ))
    };
    if h.problem.dimension != problem.dimension {
        // named first: kappa's default follows the dimension, so it would differ too
        return Err(Error::InvalidInput(format!(
            "--resume {}: checkpoint was written with --dimension {} ({}), this run has --dimension {}; resume in the dimension the run started in",
            path.display(),
            h.problem.dimension,
            h.problem.dimension.particles(),
            problem.dimension
        )));
    }
    if &h.problem != problem {
        return Err(refuse(format!(
            "physical parameters: {}",
            first_difference(&h.problem, problem)
        )));
    }
    let mut a = h.settings.clone();
    a.collisions_per_particle = s.collisions_per_particle;
    if &a != s {
        return Err(refuse(format!(
            "DSMC settings: {}",
            first_difference(&a, s)
        )));
    }
    if &h.initial != init {
        return Err(refuse(format!(
            "initial state: {}",
            first_difference(&h.initial, init)
        )));
    }
    if h.others != set.problems[1..] || h.others_initial != inits[1..] {
        return Err(refuse(
            "tracer species (--size-ratios, --mass-law or their initial states)".into(),
        ));
    }
    if h.pair11 != set.pair11 {
        return Err(refuse(
            "mixture (--concentration, --alpha11, --beta11)".into(),
        ));
    }
    Ok(())
}

fn get_v3s(r: &mut Reader, n: usize) -> Result<Vec<Vec3>> {
    (0..n)
        .map(|_| Ok(Vec3::new(r.f64()?, r.f64()?, r.f64()?)))
        .collect()
}

fn get_particles(r: &mut Reader, n: usize) -> Result<Particles> {
    if r.len(MAX_PARTICLES, "particle count")? != n {
        return Err(corrupt(r.path, "particle count differs from the settings"));
    }
    Ok(Particles {
        v: get_v3s(r, n)?,
        omega: get_v3s(r, n)?,
        vmax2: r.f64()?,
    })
}

fn get_tally(r: &mut Reader) -> Result<Tally> {
    Ok(Tally {
        candidates: r.u64()?,
        accepted: r.u64()?,
        rollbacks: r.u64()?,
    })
}

fn get_carry(r: &mut Reader, s: &DsmcSettings, k: usize, dim: Dimension) -> Result<Carry> {
    let host = get_particles(r, s.hosts)?;
    let impurity = get_particles(r, s.impurities)?;
    let ln_scale = r.f64()?;
    let state = [r.u64()?, r.u64()?, r.u64()?, r.u64()?];
    let rng =
        FastRng::from_state(state).ok_or_else(|| corrupt(r.path, "generator state is all zero"))?;
    let (hb, tb, t0, phi2) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
    let (prev_host, prev_tracer, steps) = (r.u64()?, r.u64()?, r.u64()?);
    let pending = match r.u8()? {
        0 => None,
        1 => Some(Pending {
            dt_interval: r.f64()?,
            lam: r.f64()?,
            next_maintenance: r.u64()?,
        }),
        _ => return Err(corrupt(r.path, "interval flag")),
    };
    let (mut others, mut others_tb, mut prev_others) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..k {
        others.push(get_particles(r, s.impurities)?);
        others_tb.push(r.f64()?);
        prev_others.push(r.u64()?);
    }
    Ok(Carry {
        gas: Gas {
            host,
            impurity,
            others,
            ln_scale,
            dimension: dim,
        },
        rng,
        classes: None,
        hb,
        tb,
        others_tb,
        sb: 0.0,
        prev_others,
        t0,
        phi2,
        prev_host,
        prev_tracer,
        steps,
        pending,
    })
}

fn get_replica(
    r: &mut Reader,
    s: &DsmcSettings,
    max_samples: usize,
    k: usize,
    back_reacting: bool,
    dim: Dimension,
) -> Result<ReplicaRun> {
    let hosts = r.u64()? as usize;
    if hosts != s.hosts {
        return Err(corrupt(r.path, "host count differs from the settings"));
    }
    let (host, tracer) = (get_tally(r)?, get_tally(r)?);
    let failure = r.opt_str()?;
    let ns = r.len(max_samples + 1, "sample count")?;
    let mut series = Vec::with_capacity(ns);
    for _ in 0..ns {
        series.push(Observation {
            time: r.f64()?,
            host: get_moments(r)?,
            impurity: get_moments(r)?,
            ln_scale: r.f64()?,
        });
    }
    let nr = r.len(max_samples, "rate count")?;
    if ns == 0 || nr + 1 != ns {
        return Err(corrupt(r.path, "sample and rate counts"));
    }
    let mut rates = Vec::with_capacity(nr);
    for _ in 0..nr {
        rates.push(IntervalRates {
            time: r.f64()?,
            zeta: r.f64()?,
            nu_host: r.f64()?,
            nu_impurity: r.f64()?,
        });
    }
    let mut carry = get_carry(r, s, k, dim)?;
    let mut others = Vec::with_capacity(k);
    for _ in 0..k {
        let tally = get_tally(r)?;
        let moments = (0..ns)
            .map(|_| get_moments(r))
            .collect::<Result<Vec<_>>>()?;
        let nu = (0..nr).map(|_| r.f64()).collect::<Result<Vec<_>>>()?;
        others.push(SpeciesTrack { moments, nu, tally });
    }
    let mut self_pairs = Tally::default();
    if back_reacting {
        self_pairs = get_tally(r)?;
        carry.sb = r.f64()?;
    }
    Ok(ReplicaRun {
        series,
        rates,
        host,
        tracer,
        others,
        self_pairs,
        counters: Counters::default(),
        interrupted: false,
        paused: false,
        failure,
        states: None,
        distributions: None,
        hosts,
        carry: Some(Box::new(carry)),
    })
}

/// Load the replicas of a run with `(problem, s, init)` from `path`, refusing (exit 2, naming
/// what differs) a checkpoint of another run, of another format, truncated or altered.
pub fn load(
    path: &Path,
    set: &SpeciesSet,
    s: &DsmcSettings,
    inits: &[InitialState],
) -> Result<Restored> {
    let body = file::read(path, &KIND)?;
    let mut r = Reader::new(&body, path);
    let h = header_of(&mut r)?;
    compatible(path, &h, set, s, inits)?;
    let (k, back) = (set.len() - 1, set.back_reacting());
    let n = r.len(s.replicas, "replica count")?;
    if n != s.replicas {
        return Err(corrupt(path, "replica count differs from the settings"));
    }
    let max_samples = super::settings::MAX_SAMPLES as usize;
    let runs = (0..n)
        .map(|_| get_replica(&mut r, s, max_samples, k, back, set.first().dimension))
        .collect::<Result<Vec<_>>>()?;
    r.finish()?;
    Ok(Restored {
        upto: h.upto,
        runs,
        passed: h.passed,
    })
}
