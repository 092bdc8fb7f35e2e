//! Placeholder: `analyze two-box`, `analyze classes`, `analyze two-box-minima`.
use crate::error::{CliError, CliResult};

/// Flags of `analyze two-box`.
#[derive(clap::Args, Debug)]
pub struct TwoBoxArgs {}
/// Flags of `analyze classes`.
#[derive(clap::Args, Debug)]
pub struct ClassesArgs {}
/// Flags of `analyze two-box-minima`.
#[derive(clap::Args, Debug)]
pub struct MinimaArgs {}

/// Runs `analyze two-box`.
pub fn run_two_box(_args: TwoBoxArgs) -> CliResult<()> {
    Err(CliError::Failed("not built yet".into()))
}
/// Runs `analyze classes`.
pub fn run_classes(_args: ClassesArgs) -> CliResult<()> {
    Err(CliError::Failed("not built yet".into()))
}
/// Runs `analyze two-box-minima`.
pub fn run_minima(_args: MinimaArgs) -> CliResult<()> {
    Err(CliError::Failed("not built yet".into()))
}
