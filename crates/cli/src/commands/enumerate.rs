//! Placeholder until this command is built.
use crate::error::{CliError, CliResult};

/// Flags of this command.
#[derive(clap::Args, Debug)]
pub struct EnumerateArgs {}

/// Runs the command.
pub fn run(_args: EnumerateArgs) -> CliResult<()> {
    Err(CliError::Failed("not built yet".into()))
}
