//! fig2's tracer MD extrapolates to zero density from (0.02, 0.001) in the runaway region
//! (sigma1/sigma2 >= 1.4) and from (0.02, 0.005) below it (md.md §9.9e,
//! `figures::plan::FIG2_MD_RUNAWAY`): the packings each MD point of the full-quality panels
//! asks its runner for, recorded by a simulator that only records; disks keep their own pair.

use roughgas::figures::fig2;
use roughgas::figures::plan::{fig2_spec_in, FIG2_MD_DISKS, FIG2_MD_PACKINGS, FIG2_MD_RUNAWAY};
use roughgas::figures::sim::{SimPoint, SimRequest, Simulator, Source, Value};
use roughgas::figures::{Quality, Simulators};
use roughgas::model::{Dimension, ImpurityProblem};
use std::sync::Mutex;

/// (size ratio, packings) of an MD point.
type Asked = (f64, Option<(f64, f64)>);

/// A simulator that records (size ratio, packings) of every point it is asked for.
#[derive(Default)]
struct Recorder {
    asked: Mutex<Vec<Asked>>,
}

impl Simulator for Recorder {
    fn source(&self) -> Source {
        Source::Md
    }
    fn run(&self, problem: &ImpurityProblem, req: &SimRequest) -> roughgas::Result<SimPoint> {
        self.asked
            .lock()
            .unwrap()
            .push((problem.size_ratio(), req.md_packings));
        let v = Value {
            mean: 1.0,
            stderr: 0.0,
            stationary: true,
        };
        Ok(SimPoint {
            source: Source::Md,
            tau_tr: v,
            tau_rot: v,
            theta: v,
            host: None,
            impurity: None,
            cpu_seconds: 0.0,
            series: Vec::new(),
            collisions_per_particle: 0.0,
            relaxation_time: 0.0,
            stopped: None,
        })
    }
    fn settings_json(&self, _req: &SimRequest) -> serde_json::Value {
        serde_json::Value::Null
    }
}

/// The (size ratio, packings) the full-quality panel at `alpha` asks MD for, in size order.
fn asked(dimension: Dimension, alpha: f64) -> Vec<Asked> {
    let md = Recorder::default();
    let sims = Simulators {
        dsmc: None,
        md: Some(&md),
    };
    let spec = fig2_spec_in(dimension, alpha, Quality::Full, &sims, false);
    let tasks = fig2::tasks(&spec, None, Some(&md)).unwrap();
    fig2::run_tasks(&tasks, true).unwrap();
    let mut a = md.asked.into_inner().unwrap();
    a.sort_by(|x, y| x.0.total_cmp(&y.0));
    a
}

#[test]
fn runaway_points_extrapolate_from_the_lower_packing() {
    assert_eq!(FIG2_MD_RUNAWAY.low_packing, 0.001);
    for alpha in [0.9, 0.7] {
        let a = asked(Dimension::Three, alpha);
        // the panel has MD points on both sides of the runaway region's edge
        assert!(a.iter().any(|p| p.0 >= FIG2_MD_RUNAWAY.from_size_ratio));
        assert!(a.iter().any(|p| p.0 < FIG2_MD_RUNAWAY.from_size_ratio));
        for (s, packings) in a {
            let want = if s >= FIG2_MD_RUNAWAY.from_size_ratio {
                (FIG2_MD_PACKINGS.0, FIG2_MD_RUNAWAY.low_packing)
            } else {
                FIG2_MD_PACKINGS
            };
            assert_eq!(packings, Some(want), "alpha {alpha}, sigma1/sigma2 {s}");
        }
    }
}

#[test]
fn disks_keep_their_area_fractions_at_every_size() {
    for alpha in [0.9, 0.7] {
        let a = asked(Dimension::Two, alpha);
        assert!(a.iter().any(|p| p.0 >= FIG2_MD_RUNAWAY.from_size_ratio));
        for (s, packings) in a {
            assert_eq!(
                packings,
                Some(FIG2_MD_DISKS.1),
                "alpha {alpha}, sigma1/sigma2 {s}"
            );
        }
    }
}

#[test]
fn the_spec_says_which_packings_a_size_gets() {
    let spec = fig2_spec_in(
        Dimension::Three,
        0.9,
        Quality::Full,
        &Simulators {
            dsmc: None,
            md: None,
        },
        false,
    );
    assert_eq!(spec.md_packings_at(1.25), Some(FIG2_MD_PACKINGS));
    assert_eq!(spec.md_packings_at(1.4), Some((0.02, 0.001)));
    let no_md = fig2::Fig2Spec {
        md_packings: None,
        ..spec
    };
    assert_eq!(no_md.md_packings_at(1.5), None);
}
