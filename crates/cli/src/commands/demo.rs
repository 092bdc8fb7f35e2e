//! `cordon demo`: the main job on the built-in default.
//!
//! Until the simulator lands, the demo is the paper's analysis (section 3) on the built-in
//! boxes: Analyze-Config's landscape and its local minima, the Figure 6-8 slice figures and a
//! settling run from a start with gaps, all written to one output folder with a JSON summary.

use crate::commands::slice::{make_figures, SliceArgs, DEFAULT_BOXES};
use crate::error::{CliError, CliResult};
use crate::output::print_json;
use analysis::boxes::parse_boxes;
use analysis::enumerate::{enumerate, Options, Spec};
use serde::Serialize;
use std::path::PathBuf;

/// Flags of `demo`.
#[derive(clap::Args, Debug)]
pub struct DemoArgs {
    /// Output folder for the summary and the figures.
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Orientation step of the enumeration, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 5.0)]
    pub dtheta_deg: f64,
    /// Position resolution of the enumeration, metres.
    #[arg(long, value_name = "M", default_value_t = 0.02)]
    pub res: f64,
    /// Print the summary as JSON on stdout as well.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct DemoSummary {
    boxes: String,
    enumeration: analysis::enumerate::Enumeration,
    slice: crate::commands::slice::SliceReport,
}

/// Runs `demo`.
pub fn run(args: DemoArgs) -> CliResult<()> {
    let dtheta = crate::error::positive("--dtheta-deg", args.dtheta_deg)?;
    let res = crate::error::positive("--res", args.res)?;
    let boxes = parse_boxes(DEFAULT_BOXES).expect("built-in boxes are valid");
    let spec = Spec::new(boxes, dtheta.to_radians(), res)
        .map_err(|e| CliError::input("--res", e.to_string()))?;
    eprintln!("cordon demo: the paper's analysis (section 3) on boxes {DEFAULT_BOXES} (m)");
    eprintln!("  (the simulated binding, ratcheting and flossing arrive with the simulator)");
    eprintln!("  enumerating three-box arrangements at {dtheta}° / {res} m ...");
    let enumeration = enumerate(&spec, Options::default())
        .map_err(|e| CliError::input("--res", e.to_string()))?;
    eprintln!(
        "  {} arrangements in {:.2} s ({:.2e}/s); min perimeter {:.4} m; {} distinct local minima ({} flush)",
        enumeration.arrangements,
        enumeration.seconds,
        enumeration.arrangements_per_second,
        enumeration.min_perimeter,
        enumeration.local_minima.len(),
        enumeration
            .local_minima
            .iter()
            .filter(|m| m.kind == analysis::contact::MinimumKind::Flush)
            .count()
    );
    let slice_args = SliceArgs {
        boxes: DEFAULT_BOXES.to_string(),
        theta2_deg: 0.0,
        p2: 0.5,
        dtheta_deg: 1.0,
        res: 0.01,
        theta3_deg: None,
        start: None,
        out: args.out.join("figures"),
        json: false,
    };
    eprintln!("  slice figures (paper Figures 6-8) ...");
    let slice = make_figures(&slice_args)?;
    let summary = DemoSummary {
        boxes: DEFAULT_BOXES.to_string(),
        enumeration,
        slice,
    };
    let summary_path = args.out.join("summary.json");
    let text = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
    std::fs::write(&summary_path, text)
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", summary_path.display())))?;
    for f in &summary.slice.files {
        eprintln!("  wrote {}", f.display());
    }
    eprintln!("  wrote {}", summary_path.display());
    if args.json {
        print_json(&summary)?;
    }
    Ok(())
}
