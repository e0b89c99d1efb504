//! What each method computes for a point, as the JSON `result` of its output line.
//!
//! theory: exactly the document of `roughgas hcs --json` (host HCS, impurity HCS with every
//! branch of the quartic), without its `provenance` (the batch line carries that).
//! dsmc / md: dispatched to `dsmc::simulate` / `md::simulate` once those are in the build
//! (see [`available`]); a plan asking for a method that is not in the build is rejected before
//! anything runs.

use super::point::{Method, Point};
use crate::theory::impurity_hcs;
use crate::{Error, Result};
use serde_json::Value;

/// True once `batch/simulate.rs` is in the module tree (see its ACTIVATION note): this branch
/// is built without the DSMC and MD branches.
const SIMULATIONS_IN_BUILD: bool = false;

/// Is `method` part of this build?
pub fn available(method: Method) -> bool {
    match method {
        Method::Theory => true,
        Method::Dsmc | Method::Md => SIMULATIONS_IN_BUILD,
    }
}

fn not_in_build(m: Method) -> Error {
    Error::InvalidInput(format!(
        "method `{}` is not available in this build of roughgas",
        m.name()
    ))
}

/// ACTIVATION: `super::simulate::dsmc(point)`.
fn run_dsmc(point: &Point) -> Result<Value> {
    Err(not_in_build(point.method))
}

/// ACTIVATION: `super::simulate::md(point)`.
fn run_md(point: &Point) -> Result<Value> {
    Err(not_in_build(point.method))
}

/// Compute `point`; the result JSON (with `"interrupted": true` if a signal cut it short).
pub fn compute(point: &Point, _quiet: bool) -> Result<Value> {
    let p = &point.scene.problem;
    match point.method {
        Method::Theory => {
            let mut doc = crate::cli::hcs::hcs_json(p, &impurity_hcs(p));
            if let Some(o) = doc.as_object_mut() {
                o.remove("provenance");
            }
            Ok(doc)
        }
        Method::Dsmc => run_dsmc(point),
        Method::Md => run_md(point),
    }
}

/// The provenance record of a point (the same as `roughgas hcs|dsmc|md` would write).
pub fn provenance(point: &Point) -> Value {
    let s = &point.scene;
    match point.method {
        Method::Theory => crate::provenance::provenance("hcs", &s.problem, &(), None),
        Method::Dsmc => {
            crate::provenance::provenance("dsmc", &s.problem, &s.dsmc, Some(s.dsmc.seed))
        }
        Method::Md => crate::provenance::provenance("md", &s.problem, &s.md, Some(s.md.seed)),
    }
}
