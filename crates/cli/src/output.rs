//! Printing results: JSON on `--json`, a short human summary otherwise.

use crate::error::{CliError, CliResult};
use serde::Serialize;

/// Prints `value` as pretty JSON on stdout.
pub fn print_json<T: Serialize>(value: &T) -> CliResult<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
    println!("{text}");
    Ok(())
}

/// Prints one line per box: centre (m) and heading (degrees).
pub fn print_poses(poses: &[analysis::boxes::PoseReport]) {
    for (k, p) in poses.iter().enumerate() {
        println!(
            "  box {}: x {:.4} m, y {:.4} m, heading {:.2}°",
            k + 1,
            p.x,
            p.y,
            p.heading_deg
        );
    }
}
