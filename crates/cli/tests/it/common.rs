//! What every CLI test file needs: running the built `cordon` binary.

use std::process::{Command, Output};

/// Runs the `cordon` binary this test build built, with `args`, and waits for it.
pub(crate) fn cordon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(args)
        .output()
        .expect("cordon runs")
}
