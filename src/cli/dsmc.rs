//! `roughgas dsmc` (being built: see its issue).

use crate::cli::PhysicsArgs;
use clap::Args;

/// Arguments of `roughgas dsmc`.
#[derive(Debug, Args)]
pub struct DsmcArgs {
    /// Physical parameters.
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

/// Run `roughgas dsmc`.
pub fn run(_args: &DsmcArgs) -> crate::Result<()> {
    Err(crate::Error::InvalidInput("roughgas dsmc is not available in this build".into()))
}
