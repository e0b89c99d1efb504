//! DSMC and MD points of a batch: `dsmc::simulate` / `md::simulate` with the point's resolved
//! scene, quiet (the batch shows one progress bar over points). The result is the method's
//! report as JSON without the time series (the same keys as `roughgas dsmc|md --json`, minus
//! `provenance`, which the batch line carries, and minus the CLI-only `theory` comparison).

use super::point::Point;
use crate::Result;
use serde_json::Value;

fn without_series(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("series");
        o.remove("series_rates");
    }
    v
}

/// Run a DSMC point.
pub fn dsmc(point: &Point) -> Result<Value> {
    let opts = crate::dsmc::RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = crate::dsmc::simulate(&point.scene.problem, &point.scene.dsmc, &opts)?;
    Ok(without_series(serde_json::to_value(&r)?))
}

/// Run an MD point.
pub fn md(point: &Point) -> Result<Value> {
    let opts = crate::md::RunOptions {
        quiet: true,
        ..Default::default()
    };
    let r = crate::md::simulate(&point.scene.problem, &point.scene.md, &opts)?;
    Ok(without_series(serde_json::to_value(&r)?))
}
