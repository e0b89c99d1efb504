//! `roughgas md` (being built: see its issue).

use crate::cli::PhysicsArgs;
use clap::Args;

/// Arguments of `roughgas md`.
#[derive(Debug, Args)]
pub struct MdArgs {
    /// Physical parameters.
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

/// Run `roughgas md`.
pub fn run(_args: &MdArgs) -> crate::Result<()> {
    Err(crate::Error::InvalidInput("roughgas md is not available in this build".into()))
}
