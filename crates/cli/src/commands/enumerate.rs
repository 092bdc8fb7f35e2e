//! `cordon analyze enumerate`: Analyze-Config for N boxes.

use crate::error::{positive, CliError, CliResult};
use crate::output::print_json;
use analysis::boxes::parse_boxes;
use analysis::enumerate::{enumerate, EnumerateError, Options, Spec};
use serde::Serialize;

/// Flags of `analyze enumerate`.
#[derive(clap::Args, Debug)]
pub struct EnumerateArgs {
    /// The boxes as LxW,LxW,... in metres (length along the box's own x, width along y);
    /// box 1 is fixed at the origin, axis-aligned.
    #[arg(long, value_name = "LxW,...")]
    pub boxes: String,
    /// Orientation step for boxes 2..N, degrees (orientations j·Δθ < 180°).
    #[arg(long, allow_negative_numbers = true, value_name = "DEG")]
    pub dtheta_deg: f64,
    /// Position resolution along each boundary, metres (n = max(1, ⌊L/res⌋) samples).
    #[arg(long, allow_negative_numbers = true, value_name = "M")]
    pub res: f64,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Refuse, before starting, when the estimated work exceeds this many arrangements: the
    /// arrangements plus each union boundary weighted by its cost (`estimated_work` in
    /// the JSON; a boundary of k obstacles counts as 150·k arrangements).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "N",
        default_value_t = 2e10
    )]
    pub max_arrangements: f64,
    /// Report at most this many distinct local minima (best first).
    #[arg(long, value_name = "K", default_value_t = 20)]
    pub max_minima: usize,
    /// Print the full result as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report<'a> {
    boxes: &'a [analysis::boxes::BoxDims],
    dtheta_deg: f64,
    res: f64,
    #[serde(flatten)]
    result: &'a analysis::enumerate::Enumeration,
}

/// Maps an enumeration's refusal to the flag the user typed.
pub fn spec_error(e: EnumerateError) -> CliError {
    match e {
        EnumerateError::Invalid { field, reason } => {
            let flag = match field {
                "dtheta" => "--dtheta-deg",
                "res" => "--res",
                _ => "--boxes",
            };
            CliError::input(flag, reason)
        }
        EnumerateError::TooMany {
            estimate,
            boundaries,
            work,
            limit,
        } => CliError::input(
            "--max-arrangements",
            format!(
                "the enumeration would evaluate about {estimate:.3e} arrangements and build \
                 {boundaries:.3e} boundaries, {work:.3e} arrangement-equivalents of work, more \
                 than the limit {limit:.3e}; coarsen --dtheta-deg / --res or raise \
                 --max-arrangements"
            ),
        ),
        EnumerateError::Geometry(g) => CliError::Failed(format!("geometry failed: {g}")),
    }
}

/// Runs `analyze enumerate`.
pub fn run(args: EnumerateArgs) -> CliResult<()> {
    let boxes = parse_boxes(&args.boxes).map_err(|e| CliError::input("--boxes", e.to_string()))?;
    let dtheta = positive("--dtheta-deg", args.dtheta_deg)?;
    let res = positive("--res", args.res)?;
    positive("--max-arrangements", args.max_arrangements)?;
    if args.jobs == Some(0) {
        return Err(CliError::input("--jobs", "must be at least 1"));
    }
    let spec = Spec::new(boxes, dtheta.to_radians(), res).map_err(spec_error)?;
    let options = Options {
        max_arrangements: args.max_arrangements,
        max_minima: args.max_minima,
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(j) = args.jobs {
        pool = pool.num_threads(j);
    }
    let pool = pool
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start worker threads: {e}")))?;
    let result = pool
        .install(|| enumerate(&spec, options))
        .map_err(spec_error)?;
    let report = Report {
        boxes: spec.boxes(),
        dtheta_deg: dtheta,
        res,
        result: &result,
    };
    if args.json {
        return print_json(&report);
    }
    println!(
        "{} arrangements in {:.2} s ({:.3e} per second, {} threads)",
        result.arrangements, result.seconds, result.arrangements_per_second, result.threads
    );
    println!("min perimeter {:.6} m at:", result.min_perimeter);
    crate::output::print_poses(&result.argmin.poses);
    println!(
        "{} distinct local minima{}:",
        result.local_minima.len(),
        if result.local_minima_truncated {
            " (more exist; raise --max-minima)"
        } else {
            ""
        }
    );
    for m in &result.local_minima {
        println!("  {:.6} m  {:?}", m.perimeter, m.kind);
    }
    Ok(())
}
