//! What each method computes for a point, as the JSON `result` of its output line.
//!
//! theory: exactly the document of `roughgas hcs --json` (host HCS, impurity HCS with every
//! branch of the quartic), without its `provenance` (the batch line carries that); with the
//! plan's `theory = "sonine"` that of `roughgas hcs --theory sonine --sonine-level L --json`
//! (adds `theory`, `sonine`, `cumulants`: derivations/sonine.md §10).
//! dsmc / md: `dsmc::simulate` / `md::simulate` (see `batch/simulate.rs`), always quiet.

use super::point::{Method, Point};
use crate::hcs_report::hcs_document;
use crate::Result;
use serde_json::Value;

/// Compute `point`; the result JSON (with `"interrupted": true` if a signal cut it short).
pub fn compute(point: &Point) -> Result<Value> {
    let p = &point.scene.problem;
    let mixture = point.scene.mixture_problem();
    if let (Some(_), Method::Dsmc | Method::Md) = (&mixture, point.method) {
        return Err(crate::Error::given(
            "physics.concentration",
            format!(
                "only for theory points in a batch (run `roughgas {}` on the mixture's scene instead)",
                point.method.command()
            ),
        ));
    }
    match point.method {
        Method::Theory if point.galerkin.is_some() => {
            let ladder = point.galerkin.expect("checked");
            let g = crate::theory::galerkin::GalerkinPoint::solve(p, &ladder, None)?;
            let mut doc = crate::hcs_report::galerkin_document(p, &g);
            if let Some(o) = doc.as_object_mut() {
                o.remove("provenance");
            }
            Ok(doc)
        }
        Method::Theory => {
            let mut doc = match &mixture {
                Some(m) => {
                    if point.theory != crate::theory::sonine::Theory::Maxwellian {
                        return Err(crate::Error::invalid(
                            "theory",
                            point.theory.name(),
                            "maxwellian with physics.concentration (the Sonine theory is built for the tracer limit)",
                        ));
                    }
                    crate::hcs_report::mixture_json(m, &crate::theory::mixture::mixture_hcs(m))
                }
                None => hcs_document(p, point.theory),
            };
            if let Some(o) = doc.as_object_mut() {
                o.remove("provenance");
            }
            Ok(doc)
        }
        Method::Dsmc => super::simulate::dsmc(point),
        Method::Md => super::simulate::md(point),
    }
}

/// The provenance record of a point (the same as `roughgas hcs|dsmc|md` would write).
pub fn provenance(point: &Point) -> Value {
    let s = &point.scene;
    match point.method {
        Method::Theory if point.galerkin.is_some() => {
            crate::hcs_report::galerkin_provenance(&s.problem, &point.galerkin.expect("checked"))
        }
        Method::Theory => match s.mixture_problem() {
            Some(m) => crate::provenance::provenance_mixture(
                "hcs",
                &m,
                &serde_json::json!({"concentration": m.x1, "alpha11": m.pair11.alpha, "beta11": m.pair11.beta}),
                None,
            ),
            None => crate::provenance::provenance_full(
                "hcs",
                &s.problem,
                None,
                point.theory,
                &Value::Null,
                None,
                &["--json"],
            ),
        },
        Method::Dsmc => {
            crate::provenance::provenance("dsmc", &s.problem, &s.dsmc, Some(s.dsmc.seed))
        }
        Method::Md => crate::provenance::provenance("md", &s.problem, &s.md, Some(s.md.seed)),
    }
}
