//! Checkpoints (derivations/md.md §6): the full run state in a compact little-endian binary
//! file, floats stored as their bit patterns, written atomically. Resuming rebuilds the
//! calendar from the stored keys (a pure function of them), so the continued trajectory is
//! bit-identical to an uninterrupted one. No random numbers are drawn after the start.

use super::detector::Homogeneity;
use super::engine::{Engine, EventCounts, Particle, Slot, NONE};
use super::report::{Failure, Sample};
use super::state::RunState;
use super::{ImpurityMode, MdSettings};
use crate::collision::Vec3;
use crate::io::checkpoint_file::{self, corrupt, first_difference, Kind, Reader, Writer};
use crate::model::ImpurityProblem;
use crate::observe::record::{get_moments, put_moments};
use crate::observe::Observation;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `RGMDCKP` + format version 3 (the layout of md.md §6; version 3 holds the squeeze counter).
const KIND: Kind = Kind {
    name: "MD",
    prefix: b"RGMDCKP",
    version: b'3',
    end: b"RGMDEND1",
};

/// The readable header of a checkpoint: the scene it belongs to.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Header {
    /// Crate version that wrote it.
    pub version: String,
    /// The problem.
    pub problem: ImpurityProblem,
    /// The settings (collisions_per_particle may be raised on resume).
    pub settings: MdSettings,
}

fn put_v3(w: &mut Writer, v: &Vec3) {
    w.f64(v.x);
    w.f64(v.y);
    w.f64(v.z);
}

fn get_v3(r: &mut Reader) -> Result<Vec3> {
    Ok(Vec3::new(r.f64()?, r.f64()?, r.f64()?))
}

/// Write the run state to `path` atomically.
pub fn save(path: &Path, problem: &ImpurityProblem, s: &MdSettings, st: &RunState) -> Result<()> {
    let mut w = Writer::new(&KIND);
    let header = Header {
        version: env!("CARGO_PKG_VERSION").into(),
        problem: *problem,
        settings: s.clone(),
    };
    w.bytes(&serde_json::to_vec(&header)?);
    let e = &st.engine;
    w.u64(e.len() as u64);
    w.f64(e.l);
    w.u64(e.m as u64);
    w.f64(e.t);
    w.f64(e.elapsed);
    w.f64(e.gap_eps);
    w.f64(e.gap_mft);
    w.u32(e.streak_limit);
    w.opt_str(&e.collapse);
    for c in e.counts.collisions {
        w.u64(c);
    }
    w.u64(e.counts.crossings);
    w.u64(e.counts.stale);
    w.u64(e.counts.events);
    w.u64(e.counts.grazing);
    w.u64(e.counts.host_feedback);
    w.u64(e.counts.squeezed);
    for i in 0..e.len() {
        let p = &e.p[i];
        put_v3(&mut w, &p.r);
        put_v3(&mut w, &p.v);
        w.f64(p.t);
        w.u32(p.tag);
        w.u32(p.next);
        put_v3(&mut w, &e.omega[i]);
        let sl = &e.slot[i];
        for d in 0..3 {
            w.u32(sl.cc[d] as u32);
        }
        w.u32(e.prev_of(i));
        w.f64(sl.coll_t);
        w.u32(sl.coll_j);
        w.u32(sl.coll_tag);
        w.f64(sl.cross_t);
        w.u32(sl.cross_d as u32);
        w.u32(e.last_partner[i]);
        w.f64(e.last_t[i]);
        w.u32(e.streak[i]);
    }
    // heads of non-empty cells only
    let filled: Vec<(usize, u32)> = e
        .head
        .iter()
        .enumerate()
        .filter(|(_, h)| **h != NONE)
        .map(|(c, h)| (c, *h))
        .collect();
    w.u64(filled.len() as u64);
    for (c, h) in filled {
        w.u64(c as u64);
        w.u32(h);
    }
    w.f64(st.e0);
    w.f64(st.ln_scale);
    w.f64(st.max_rescale);
    w.opt_str(&st.failure.as_ref().map(|f| f.message.clone()));
    w.u64(st.samples.len() as u64);
    for x in &st.samples {
        let o = &x.observation;
        w.f64(o.time);
        put_moments(&mut w, &o.host);
        put_moments(&mut w, &o.impurity);
        w.f64(o.ln_scale);
        let h = &x.homogeneity;
        w.f64(h.flow_fraction);
        w.f64(h.flow_noise);
        w.f64(h.density_ratio);
        w.f64(h.density_noise);
        w.u64(h.bins_per_side as u64);
        w.f64(x.elapsed);
    }
    w.commit(path, &KIND)
}

/// Read only the header (the scene the checkpoint belongs to).
pub fn read_header(path: &Path) -> Result<Header> {
    let b = checkpoint_file::read(path, &KIND)?;
    let mut r = Reader::new(&b, path);
    let h = r.bytes()?;
    serde_json::from_slice(h)
        .map_err(|e| Error::InvalidInput(format!("{}: checkpoint header: {e}", path.display())))
}

/// Check that a run with `(problem, s)` may continue a checkpoint written with `h`.
fn compatible(path: &Path, h: &Header, problem: &ImpurityProblem, s: &MdSettings) -> Result<()> {
    let (was, now) = (h.problem.dimension, problem.dimension);
    if was != now {
        return Err(Error::InvalidInput(format!(
            "--resume {}: checkpoint was written for {} (--dimension {}), not {} (--dimension {}); resume with --dimension {}",
            path.display(),
            was.particles(),
            was.number(),
            now.particles(),
            now.number(),
            was.number()
        )));
    }
    if &h.problem != problem {
        return Err(Error::InvalidInput(format!(
            "--resume {}: checkpoint was written for different physical parameters: {}; resume with the same scene and flags",
            path.display(),
            first_difference(&h.problem, problem)
        )));
    }
    let mut a = h.settings.clone();
    a.collisions_per_particle = s.collisions_per_particle;
    if &a != s {
        return Err(Error::InvalidInput(format!(
            "--resume {}: checkpoint was written with different MD settings: {}; only collisions-per-particle may change on resume",
            path.display(),
            first_difference(&a, s)
        )));
    }
    Ok(())
}

/// The engine's scalars as stored (everything before the particles).
struct EngineScalars {
    n: usize,
    l: f64,
    m: usize,
    t: f64,
    elapsed: f64,
    gap_eps: f64,
    gap_mft: f64,
    streak_limit: u32,
    collapse: Option<String>,
    counts: EventCounts,
}

fn read_scalars(r: &mut Reader, s: &MdSettings) -> Result<EngineScalars> {
    let n = r.len(1 << 27, "particle count")?;
    if n != s.hosts + s.impurities {
        return Err(corrupt(r.path, "particle count"));
    }
    let l = r.f64()?;
    let m = r.len(1 << 12, "cells per side")?;
    if m < 3 {
        return Err(corrupt(r.path, "cells"));
    }
    let (t, elapsed, gap_eps, gap_mft) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
    let streak_limit = r.u32()?;
    let collapse = r.opt_str()?;
    let mut counts = EventCounts::default();
    for c in counts.collisions.iter_mut() {
        *c = r.u64()?;
    }
    counts.crossings = r.u64()?;
    counts.stale = r.u64()?;
    counts.events = r.u64()?;
    counts.grazing = r.u64()?;
    counts.host_feedback = r.u64()?;
    counts.squeezed = r.u64()?;
    Ok(EngineScalars {
        n,
        l,
        m,
        t,
        elapsed,
        gap_eps,
        gap_mft,
        streak_limit,
        collapse,
        counts,
    })
}

/// One particle's record besides `Particle` and its spin: slot, back link, collapse guard.
struct Record {
    slot: Slot,
    prev: u32,
    last_partner: u32,
    last_t: f64,
    streak: u32,
}

/// The particle records, with every index checked against `n` and every cell against `m`.
fn read_particles(
    r: &mut Reader,
    n: usize,
    m: usize,
) -> Result<(Vec<Particle>, Vec<Vec3>, Vec<Record>)> {
    let mut parts = Vec::with_capacity(n);
    let mut omega = Vec::with_capacity(n);
    let mut rest = Vec::with_capacity(n);
    let index_ok = |k: u32| (k as usize) < n || k == NONE;
    for _ in 0..n {
        let p = Particle {
            r: get_v3(r)?,
            v: get_v3(r)?,
            t: r.f64()?,
            tag: r.u32()?,
            next: r.u32()?,
        };
        omega.push(get_v3(r)?);
        let cc = [r.u32()?, r.u32()?, r.u32()?];
        let prev = r.u32()?;
        if !index_ok(p.next) || !index_ok(prev) || cc.iter().any(|&c| c as usize >= m) {
            return Err(corrupt(r.path, "cell lists"));
        }
        parts.push(p);
        let mut slot = Slot {
            cc: cc.map(|c| c as u16),
            coll_t: r.f64()?,
            coll_j: r.u32()?,
            coll_tag: r.u32()?,
            cross_t: r.f64()?,
            cross_d: (r.u32()? % 6) as u16,
        };
        if slot.coll_j as usize >= n {
            slot.coll_j = NONE;
            slot.coll_t = f64::INFINITY;
        }
        rest.push(Record {
            slot,
            prev,
            last_partner: r.u32()?,
            last_t: r.f64()?,
            streak: r.u32()?,
        });
    }
    Ok((parts, omega, rest))
}

/// Read the heads of the non-empty cells into `e.head`.
fn read_heads(r: &mut Reader, e: &mut Engine) -> Result<()> {
    let cells = e.head.len();
    e.head.iter_mut().for_each(|h| *h = NONE);
    let filled = r.len(cells, "filled cells")?;
    for _ in 0..filled {
        let c = r.len(cells - 1, "cell index")?;
        let h = r.u32()?;
        if h as usize >= e.len() {
            return Err(corrupt(r.path, "cell heads"));
        }
        e.head[c] = h;
    }
    e.rebuild_occupancy();
    Ok(())
}

/// Every particle exactly once, in the list of its own cell (so list walks terminate), and the
/// stored back links (kept in the file format) match the lists.
fn check_lists(path: &Path, e: &Engine, prevs: &[u32]) -> Result<()> {
    let n = e.len();
    let mut seen = vec![false; n];
    let mut listed = 0usize;
    for c in 0..e.head.len() {
        let mut k = e.head[c];
        while k != NONE {
            let ku = k as usize;
            if seen[ku] || e.cell_index(e.slot[ku].cc) != c {
                return Err(corrupt(path, "cell lists"));
            }
            seen[ku] = true;
            listed += 1;
            k = e.p[ku].next;
        }
    }
    if listed != n || prevs.iter().enumerate().any(|(i, &p)| e.prev_of(i) != p) {
        return Err(corrupt(path, "cell lists"));
    }
    Ok(())
}

fn read_samples(r: &mut Reader) -> Result<Vec<Sample>> {
    let ns = r.len(1 << 32, "sample count")?;
    let mut samples = Vec::with_capacity(ns.min(1 << 20));
    for _ in 0..ns {
        let observation = Observation {
            time: r.f64()?,
            host: get_moments(r)?,
            impurity: get_moments(r)?,
            ln_scale: r.f64()?,
        };
        let homogeneity = Homogeneity {
            flow_fraction: r.f64()?,
            flow_noise: r.f64()?,
            density_ratio: r.f64()?,
            density_noise: r.f64()?,
            bins_per_side: r.u64()? as usize,
        };
        samples.push(Sample {
            observation,
            homogeneity,
            elapsed: r.f64()?,
        });
    }
    Ok(samples)
}

/// The engine stored in the file: scalars, particles, cell lists (checked), calendar rebuilt
/// from the stored keys (a pure function of them, so resume is bit-identical).
fn read_engine(r: &mut Reader, problem: &ImpurityProblem, s: &MdSettings) -> Result<Engine> {
    let sc = read_scalars(r, s)?;
    let (parts, omega, rest) = read_particles(r, sc.n, sc.m)?;
    let species: Vec<u32> = parts.iter().map(|p| p.species()).collect();
    let pos: Vec<Vec3> = parts.iter().map(|p| p.r).collect();
    let vel: Vec<Vec3> = parts.iter().map(|p| p.v).collect();
    let mut e = Engine::new(
        problem,
        sc.l,
        sc.m,
        species,
        pos,
        vel,
        omega,
        s.pair11(problem),
        s.impurity_mode == ImpurityMode::Tracer,
    );
    e.p = parts;
    e.t = sc.t;
    e.elapsed = sc.elapsed;
    e.gap_eps = sc.gap_eps;
    e.gap_mft = sc.gap_mft;
    e.streak_limit = sc.streak_limit;
    e.collapse = sc.collapse;
    e.counts = sc.counts;
    let mut prevs = Vec::with_capacity(sc.n);
    for (i, rec) in rest.into_iter().enumerate() {
        e.slot[i] = rec.slot;
        prevs.push(rec.prev);
        e.last_partner[i] = rec.last_partner;
        e.last_t[i] = rec.last_t;
        e.streak[i] = rec.streak;
    }
    read_heads(r, &mut e)?;
    check_lists(r.path, &e, &prevs)?;
    for i in 0..sc.n {
        let k = e.slot[i].coll_t.min(e.slot[i].cross_t);
        e.cal.set_unsorted(i, k);
    }
    e.cal.rebuild();
    Ok(e)
}

/// Load a run state for `(problem, s)`.
pub fn load(path: &Path, problem: &ImpurityProblem, s: &MdSettings) -> Result<RunState> {
    let b = checkpoint_file::read(path, &KIND)?;
    let mut r = Reader::new(&b, path);
    let header: Header = serde_json::from_slice(r.bytes()?)
        .map_err(|e| Error::InvalidInput(format!("{}: checkpoint header: {e}", path.display())))?;
    compatible(path, &header, problem, s)?;
    let engine = read_engine(&mut r, problem, s)?;
    let e0 = r.f64()?;
    let ln_scale = r.f64()?;
    let max_rescale = r.f64()?;
    let failure = r.opt_str()?.map(Failure::from_message);
    let samples = read_samples(&mut r)?;
    r.finish()?;
    Ok(RunState {
        engine,
        samples,
        e0,
        ln_scale,
        max_rescale,
        failure,
        distributions: None,
    })
}
