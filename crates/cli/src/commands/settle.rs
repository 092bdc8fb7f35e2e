//! Placeholder until this command is built.
use crate::error::{CliError, CliResult};

/// Flags of this command.
#[derive(clap::Args, Debug)]
pub struct SettleArgs {}

/// Runs the command.
pub fn run(_args: SettleArgs) -> CliResult<()> {
    Err(CliError::Failed("not built yet".into()))
}
