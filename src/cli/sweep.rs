//! placeholder
use clap::Args;
/// a
#[derive(Debug, Args)]
pub struct SweepArgs {}
/// r
pub fn run(_a: &SweepArgs) -> crate::Result<()> { Ok(()) }
