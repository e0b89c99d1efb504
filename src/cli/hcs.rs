//! placeholder
use clap::Args;
/// a
#[derive(Debug, Args)]
pub struct HcsArgs {}
/// r
pub fn run(_a: &HcsArgs) -> crate::Result<()> { Ok(()) }
