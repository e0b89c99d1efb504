//! Checkpoints (derivations/md.md §6): the full run state in a compact little-endian binary
//! file, floats stored as their bit patterns, written atomically. Resuming rebuilds the
//! calendar from the stored keys (a pure function of them), so the continued trajectory is
//! bit-identical to an uninterrupted one. No random numbers are drawn after the start.

use super::detector::Homogeneity;
use super::engine::{Engine, EventCounts, Particle, Slot, NONE};
use super::report::Sample;
use super::state::RunState;
use super::{ImpurityMode, MdSettings};
use crate::collision::Vec3;
use crate::model::ImpurityProblem;
use crate::observe::{Cumulants, Observation, SpeciesMoments};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

const MAGIC: &[u8; 8] = b"RGMDCKP3";
const END: &[u8; 8] = b"RGMDEND1";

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

#[derive(Default)]
struct W(Vec<u8>);
impl W {
    fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    fn v3(&mut self, v: &Vec3) {
        self.f64(v.x);
        self.f64(v.y);
        self.f64(v.z);
    }
    fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
    fn opt_str(&mut self, s: &Option<String>) {
        match s {
            None => self.u8(0),
            Some(s) => {
                self.u8(1);
                self.bytes(s.as_bytes());
            }
        }
    }
    fn moments(&mut self, m: &SpeciesMoments) {
        self.u64(m.n as u64);
        self.f64(m.t_tr);
        self.f64(m.t_rot);
        self.f64(m.cumulants.a20);
        self.f64(m.cumulants.a02);
        self.f64(m.cumulants.a11);
        self.f64(m.cumulants.b);
    }
}

struct R<'a> {
    b: &'a [u8],
    pos: usize,
    path: &'a Path,
}
impl<'a> R<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        if self.pos + n > self.b.len() {
            return Err(Error::InvalidInput(format!(
                "{}: checkpoint is truncated or corrupt",
                self.path.display()
            )));
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn v3(&mut self) -> Result<Vec3> {
        Ok(Vec3::new(self.f64()?, self.f64()?, self.f64()?))
    }
    fn len(&mut self, max: usize) -> Result<usize> {
        let n = self.u64()? as usize;
        if n > max {
            return Err(Error::InvalidInput(format!(
                "{}: checkpoint is corrupt (length {n})",
                self.path.display()
            )));
        }
        Ok(n)
    }
    fn bytes(&mut self) -> Result<&'a [u8]> {
        let n = self.len(self.b.len())?;
        self.take(n)
    }
    fn opt_str(&mut self) -> Result<Option<String>> {
        Ok(match self.u8()? {
            0 => None,
            _ => Some(String::from_utf8_lossy(self.bytes()?).into_owned()),
        })
    }
    fn moments(&mut self) -> Result<SpeciesMoments> {
        Ok(SpeciesMoments {
            n: self.u64()? as usize,
            t_tr: self.f64()?,
            t_rot: self.f64()?,
            cumulants: Cumulants {
                a20: self.f64()?,
                a02: self.f64()?,
                a11: self.f64()?,
                b: self.f64()?,
            },
        })
    }
}

/// Write the run state to `path` atomically.
pub fn save(path: &Path, problem: &ImpurityProblem, s: &MdSettings, st: &RunState) -> Result<()> {
    let mut w = W::default();
    w.0.extend_from_slice(MAGIC);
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
        w.v3(&p.r);
        w.v3(&p.v);
        w.f64(p.t);
        w.u32(p.tag);
        w.u32(p.next);
        w.v3(&e.omega[i]);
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
    w.opt_str(&st.failure);
    w.u64(st.samples.len() as u64);
    for x in &st.samples {
        let o = &x.observation;
        w.f64(o.time);
        w.moments(&o.host);
        w.moments(&o.impurity);
        w.f64(o.ln_scale);
        let h = &x.homogeneity;
        w.f64(h.flow_fraction);
        w.f64(h.flow_noise);
        w.f64(h.density_ratio);
        w.f64(h.density_noise);
        w.u64(h.bins_per_side as u64);
        w.f64(x.elapsed);
    }
    let sum = checksum(&w.0);
    w.u64(sum);
    w.0.extend_from_slice(END);
    crate::io::write_atomic(path, &w.0)
}

/// FNV-1a over the file before the checksum field: any flipped bit or byte changes it.
fn checksum(b: &[u8]) -> u64 {
    b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
        (h ^ x as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The file's bytes without the checksum and end marker, after checking both.
fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let mut b = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if b.len() < 24 || &b[..8] != MAGIC || &b[b.len() - 8..] != END {
        return Err(Error::InvalidInput(format!(
            "{}: not a roughgas MD checkpoint (or truncated)",
            path.display()
        )));
    }
    let body = b.len() - 16;
    let stored = u64::from_le_bytes(b[body..body + 8].try_into().expect("8 bytes"));
    if checksum(&b[..body]) != stored {
        return Err(corrupt(
            path,
            "checksum mismatch: the file was altered or damaged",
        ));
    }
    b.truncate(body);
    b.extend_from_slice(END);
    Ok(b)
}

/// Read only the header (the scene the checkpoint belongs to).
pub fn read_header(path: &Path) -> Result<Header> {
    let b = read_bytes(path)?;
    let mut r = R {
        b: &b,
        pos: 8,
        path,
    };
    let h = r.bytes()?;
    serde_json::from_slice(h)
        .map_err(|e| Error::InvalidInput(format!("{}: checkpoint header: {e}", path.display())))
}

/// Check that a run with `(problem, s)` may continue a checkpoint written with `h`.
fn compatible(path: &Path, h: &Header, problem: &ImpurityProblem, s: &MdSettings) -> Result<()> {
    if &h.problem != problem {
        return Err(Error::InvalidInput(format!(
            "{}: checkpoint was written for different physical parameters ({}); resume with the same scene and flags",
            path.display(),
            serde_json::to_string(&h.problem).unwrap_or_default()
        )));
    }
    let mut a = h.settings.clone();
    a.collisions_per_particle = s.collisions_per_particle;
    if &a != s {
        let va = serde_json::to_value(&a).unwrap_or_default();
        let vb = serde_json::to_value(s).unwrap_or_default();
        let key = va
            .as_object()
            .and_then(|o| {
                o.iter()
                    .find(|(k, v)| vb.get(k.as_str()) != Some(v))
                    .map(|(k, v)| format!("{k} (checkpoint: {v})"))
            })
            .unwrap_or_default();
        return Err(Error::InvalidInput(format!(
            "{}: checkpoint was written with different MD settings: {key}; only collisions-per-particle may change on resume",
            path.display()
        )));
    }
    Ok(())
}

fn corrupt(path: &Path, what: &str) -> Error {
    Error::InvalidInput(format!(
        "{}: checkpoint is corrupt ({what})",
        path.display()
    ))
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

fn read_scalars(r: &mut R, s: &MdSettings) -> Result<EngineScalars> {
    let n = r.len(1 << 27)?;
    if n != s.hosts + s.impurities {
        return Err(corrupt(r.path, "particle count"));
    }
    let l = r.f64()?;
    let m = r.len(1 << 12)?;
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
    r: &mut R,
    n: usize,
    m: usize,
) -> Result<(Vec<Particle>, Vec<Vec3>, Vec<Record>)> {
    let mut parts = Vec::with_capacity(n);
    let mut omega = Vec::with_capacity(n);
    let mut rest = Vec::with_capacity(n);
    let index_ok = |k: u32| (k as usize) < n || k == NONE;
    for _ in 0..n {
        let p = Particle {
            r: r.v3()?,
            v: r.v3()?,
            t: r.f64()?,
            tag: r.u32()?,
            next: r.u32()?,
        };
        omega.push(r.v3()?);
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
fn read_heads(r: &mut R, e: &mut Engine) -> Result<()> {
    let cells = e.head.len();
    e.head.iter_mut().for_each(|h| *h = NONE);
    let filled = r.len(cells)?;
    for _ in 0..filled {
        let c = r.len(cells - 1)?;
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

fn read_samples(r: &mut R) -> Result<Vec<Sample>> {
    let ns = r.len(1 << 32)?;
    let mut samples = Vec::with_capacity(ns.min(1 << 20));
    for _ in 0..ns {
        let observation = Observation {
            time: r.f64()?,
            host: r.moments()?,
            impurity: r.moments()?,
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
fn read_engine(r: &mut R, problem: &ImpurityProblem, s: &MdSettings) -> Result<Engine> {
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
        !s.no_impurity_collisions,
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
    let b = read_bytes(path)?;
    let mut r = R {
        b: &b,
        pos: 8,
        path,
    };
    let header: Header = serde_json::from_slice(r.bytes()?)
        .map_err(|e| Error::InvalidInput(format!("{}: checkpoint header: {e}", path.display())))?;
    compatible(path, &header, problem, s)?;
    let engine = read_engine(&mut r, problem, s)?;
    let e0 = r.f64()?;
    let ln_scale = r.f64()?;
    let max_rescale = r.f64()?;
    let failure = r.opt_str()?;
    let samples = read_samples(&mut r)?;
    if r.pos + 8 != b.len() {
        return Err(corrupt(path, "trailing data"));
    }
    Ok(RunState {
        engine,
        samples,
        e0,
        ln_scale,
        max_rescale,
        failure,
    })
}
