//! `cordon analyze settle`: descend the potential from a start arrangement.

use crate::error::{CliError, CliResult};
use crate::output::print_json;
use analysis::boxes::{parse_boxes, parse_poses};
use analysis::settle::{settle, SettleError, SettleOptions};
use std::path::PathBuf;

/// Flags of `analyze settle`.
#[derive(clap::Args, Debug)]
pub struct SettleArgs {
    /// The boxes as LxW,LxW,... in metres.
    #[arg(long, value_name = "LxW,...")]
    pub boxes: String,
    /// Start poses, one per box: "x,y,deg;x,y,deg;..." (metres, metres, degrees). Gaps are
    /// allowed; overlaps are not.
    #[arg(long, value_name = "x,y,deg;...", allow_hyphen_values = true)]
    pub poses: String,
    /// Boxes held still, 1-based, comma-separated (default: box 1).
    #[arg(long, value_name = "I,J,...", default_value = "1")]
    pub fixed: String,
    /// Most descent steps.
    #[arg(long, value_name = "N", default_value_t = 20_000)]
    pub max_steps: usize,
    /// Draw the start, the path of the box centres and the final arrangement to this SVG or PNG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Print the full result as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Parses a 1-based comma-separated index list into 0-based indices.
fn parse_fixed(text: &str, n: usize) -> CliResult<Vec<usize>> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .map(|t| {
            let i: usize = t.trim().parse().map_err(|_| {
                CliError::input("--fixed", format!("`{}` is not a box number", t.trim()))
            })?;
            if i == 0 || i > n {
                return Err(CliError::input(
                    "--fixed",
                    format!("box {i} does not exist (boxes are numbered 1..{n})"),
                ));
            }
            Ok(i - 1)
        })
        .collect()
}

/// Runs `analyze settle`.
pub fn run(args: SettleArgs) -> CliResult<()> {
    let boxes = parse_boxes(&args.boxes).map_err(|e| CliError::input("--boxes", e.to_string()))?;
    let poses = parse_poses(&args.poses).map_err(|e| CliError::input("--poses", e))?;
    if poses.len() != boxes.len() {
        return Err(CliError::input(
            "--poses",
            format!("{} poses for {} boxes", poses.len(), boxes.len()),
        ));
    }
    let fixed = parse_fixed(&args.fixed, boxes.len())?;
    if args.max_steps == 0 {
        return Err(CliError::input("--max-steps", "must be at least 1"));
    }
    if let Some(path) = &args.svg {
        lab::figures::Format::from_path(path)
            .map_err(|e| CliError::input("--svg", e.to_string()))?;
    }
    let options = SettleOptions {
        fixed,
        max_steps: args.max_steps,
        ..SettleOptions::default()
    };
    let settled = settle(&boxes, &poses, &options).map_err(|e| match e {
        SettleError::Overlap { .. } => CliError::input("--poses", e.to_string()),
        other => CliError::input("--boxes", other.to_string()),
    })?;
    if let Some(path) = &args.svg {
        crate::commands::slice::draw_settle(path, &boxes, &poses, &settled)?;
    }
    if args.json {
        return print_json(&settled);
    }
    println!(
        "{} steps, perimeter {:.6} m -> {:.6} m, {:?}{}",
        settled.steps,
        settled.path[0].perimeter,
        settled.final_state.perimeter,
        settled.kind,
        if settled.converged {
            ""
        } else {
            " (step budget ran out before convergence)"
        }
    );
    crate::output::print_poses(&settled.final_state.poses);
    Ok(())
}
