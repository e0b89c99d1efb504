//! Batches that survive: a plan of points run in parallel, one JSON line appended (and
//! fsynced) per finished point; rerunning skips finished points; shards split a plan over a
//! cluster job array; [`merge`] joins shard outputs.

pub mod log;
pub mod merge;
pub mod method;
pub mod plan;
pub mod point;
pub mod run;
pub mod shard;
mod simulate;

pub use plan::Plan;
pub use point::{Method, Point};
pub use run::{run_plan, BatchOptions, BatchSummary};
pub use shard::Shard;
