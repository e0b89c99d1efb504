//! The state of a run between events (what a checkpoint holds) and the sampling step: measure
//! (same observer as DSMC), test homogeneity, rescale (derivations/md.md §4-§5).

use super::detector::{self, Homogeneity};
use super::engine::{Engine, HOST};
use super::report::{Failure, Sample, Stopped};
use super::{init, MdSettings};
use crate::collision::Vec3;
use crate::model::ImpurityProblem;
use crate::observe::{Observation, SpeciesMoments};
use crate::Result;
use std::time::Instant;

/// Everything needed to continue a run (what a checkpoint holds).
#[derive(Debug, Clone)]
pub struct RunState {
    /// The system.
    pub engine: Engine,
    /// Samples so far.
    pub samples: Vec<Sample>,
    /// Reference total kinetic energy restored at each rescaling (eq. 4.2).
    pub e0: f64,
    /// ln of the product of all rescaling factors.
    pub ln_scale: f64,
    /// Largest |1 - s|.
    pub max_rescale: f64,
    /// Why the run stopped early.
    pub failure: Option<Failure>,
    /// Histograms of c^2 and w^2 of the samples after t = 0 (observables.md §4), when asked.
    pub distributions: Option<Box<crate::observe::BlockedHistograms>>,
}

impl RunState {
    /// A fresh run: start configuration (with its collapse guard), sample 0.
    pub fn new(problem: &ImpurityProblem, s: &MdSettings) -> Result<Self> {
        // the start sets the collapse guard (eq. 5.5) from the Enskog mean free time (eq. 2.5)
        let engine = init::start(problem, s)?;
        let e0 = engine.fluid_energy();
        let mut st = RunState {
            engine,
            samples: Vec::new(),
            e0,
            ln_scale: 0.0,
            max_rescale: 0.0,
            failure: None,
            distributions: None,
        };
        st.sample(s);
        Ok(st)
    }

    fn observation(&self, s: &MdSettings) -> Observation {
        let e = &self.engine;
        let mut hv = Vec::with_capacity(s.hosts);
        let mut hw = Vec::with_capacity(s.hosts);
        let mut iv = Vec::with_capacity(s.impurities);
        let mut iw = Vec::with_capacity(s.impurities);
        for (p, w) in e.p.iter().zip(&e.omega) {
            if p.species() == HOST {
                hv.push(p.v);
                hw.push(*w);
            } else {
                iv.push(p.v);
                iw.push(*w);
            }
        }
        let u = Vec3::zeros();
        let dim = e.dimension();
        Observation {
            time: e.n22() as f64 / (s.hosts as f64 / 2.0),
            host: SpeciesMoments::measure_in(dim, e.mass[0], e.inertia[0], &hv, &hw, &u),
            impurity: SpeciesMoments::measure_in(dim, e.mass[1], e.inertia[1], &iv, &iw, &u),
            ln_scale: self.ln_scale,
        }
    }

    /// Take one sample, test homogeneity, rescale (eqs. 4.2, 5.5).
    pub(crate) fn sample(&mut self, s: &MdSettings) -> (f64, f64, f64) {
        let t0 = Instant::now();
        let observation = self.observation(s);
        let t1 = Instant::now();
        let homogeneity: Homogeneity = detector::measure(&self.engine);
        let t2 = Instant::now();
        self.samples.push(Sample {
            observation,
            homogeneity,
            elapsed: self.engine.elapsed,
        });
        if let Some(h) = self.distributions.as_mut() {
            add_distributions(h, &self.engine, &observation, self.samples.len() - 1);
        }
        // the start lattice (sample 0) is homogeneous by construction but not a fluid: skip it
        if self.failure.is_none() && self.samples.len() > 1 {
            self.failure = homogeneity
                .violation(s.flow_threshold, s.density_threshold)
                .map(|m| Failure::new(Stopped::Instability, m));
        }
        self.rescale();
        let t3 = Instant::now();
        (
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            (t3 - t2).as_secs_f64(),
        )
    }

    /// Rescale to the initial energy and zero momentum (eq. 4.2), then relabel in cell order
    /// (tracer mode: the hosts' energy and momentum; the tracers follow the same map).
    pub(crate) fn rescale(&mut self) {
        let e = self.engine.fluid_energy();
        let (p, mtot) = if self.engine.tracer {
            self.engine.fluid_momentum_mass()
        } else {
            let mtot: f64 = self
                .engine
                .p
                .iter()
                .map(|q| self.engine.mass[q.species() as usize])
                .sum();
            (self.engine.momentum(), mtot)
        };
        let u = p / mtot;
        let scale = if e > 0.0 { (self.e0 / e).sqrt() } else { 1.0 };
        let vth = (2.0 * self.e0 / mtot).sqrt();
        if (scale - 1.0).abs() > 1e-12 || u.norm() > 1e-12 * vth {
            self.engine.rescale_and_sort(scale, u);
            self.ln_scale += scale.ln();
            self.max_rescale = self.max_rescale.max((scale - 1.0).abs());
        } else {
            self.engine.sort_by_cells();
        }
    }
}

/// Sample `k` into the histograms (observables.md §4), normalised by the temperatures of the
/// same snapshot (`obs`, before the rescaling).
fn add_distributions(
    h: &mut crate::observe::BlockedHistograms,
    e: &Engine,
    obs: &Observation,
    k: usize,
) {
    let mut by = [(Vec::new(), Vec::new()), (Vec::new(), Vec::new())];
    for (p, w) in e.p.iter().zip(&e.omega) {
        let s = &mut by[usize::from(p.species() != HOST)];
        s.0.push(p.v);
        s.1.push(*w);
    }
    let [(hv, hw), (iv, iw)] = &by;
    let (o2, o1) = (&obs.host, &obs.impurity);
    h.add_sample(
        k,
        (e.mass[0], e.inertia[0], hv, hw, o2.t_tr, o2.t_rot),
        (e.mass[1], e.inertia[1], iv, iw, o1.t_tr, o1.t_rot),
    );
}

// the Enskog frequency and contact values live in `init` (the start sets the collapse guard
// from them); their paths here stay
pub use super::init::{disk_contact, enskog_contact, enskog_frequency};
