//! `cordon analyze demo`: the paper's analysis (section 3) on the built-in boxes.
//!
//! Analyze-Config's landscape and its local minima, the Figure 6-8 slice figures and a
//! settling run from a start with gaps, all written to one output folder with a JSON summary.
//! (`cordon demo` runs the paper's experiment with the robots instead.)

use crate::commands::slice::{make_figures_in, SliceArgs, DEFAULT_BOXES};
use crate::error::{CliError, CliResult};
use crate::output::print_json;
use analysis::boxes::parse_boxes;
use analysis::enumerate::{enumerate, EnumerateError, Options, Spec};
use serde::Serialize;
use std::path::PathBuf;

/// Flags of `analyze demo`.
#[derive(clap::Args, Debug)]
pub struct AnalyzeDemoArgs {
    /// Output folder for the summary and the figures.
    #[arg(long, value_name = "DIR", default_value = "out/analyze-demo")]
    pub out: PathBuf,
    /// Orientation step of the enumeration, degrees.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "DEG",
        default_value_t = 5.0
    )]
    pub dtheta_deg: f64,
    /// Position resolution of the enumeration, metres.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "M",
        default_value_t = 0.02
    )]
    pub res: f64,
    /// Print the summary as JSON on stdout as well.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct DemoSummary {
    boxes: String,
    two_box: TwoBoxPart,
    enumeration: analysis::enumerate::Enumeration,
    slice: crate::commands::slice::SliceReport,
}

/// Section 3.1 on the demo's first two boxes, scaled so that l1 = 1, and the class census.
#[derive(Serialize)]
struct TwoBoxPart {
    /// w1, l2, w2 in units of box 1's length.
    dims: [f64; 3],
    minima: Vec<analysis::two_box::LocalMinimum>,
    census: analysis::two_box::Census,
}

/// Runs `analyze demo`.
pub fn run(args: AnalyzeDemoArgs) -> CliResult<()> {
    let dtheta = crate::error::positive("--dtheta-deg", args.dtheta_deg)?;
    let res = crate::error::positive("--res", args.res)?;
    let boxes = parse_boxes(DEFAULT_BOXES).expect("built-in boxes are valid");
    crate::output::check_out_dir("--out", &args.out)?;
    // The enumeration's refusals name the flag at fault; a refusal of its size names the
    // step made finer than the default (this command has no --max-arrangements).
    let refusal = |e: EnumerateError| match e {
        EnumerateError::TooMany { .. } => CliError::input(
            if dtheta < 5.0 {
                "--dtheta-deg"
            } else {
                "--res"
            },
            format!("{e}; coarsen --dtheta-deg / --res"),
        ),
        e => crate::commands::enumerate::spec_error(e),
    };
    let spec = Spec::new(boxes, dtheta.to_radians(), res).map_err(refusal)?;
    eprintln!("cordon analyze demo: the paper's analysis (section 3) on boxes {DEFAULT_BOXES} (m)");
    eprintln!("  enumerating three-box arrangements at {dtheta}° / {res} m ...");
    let enumeration = enumerate(&spec, Options::default()).map_err(refusal)?;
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
    let (a, b) = (spec.boxes()[0], spec.boxes()[1]);
    let dims = [a.width / a.length, b.length / a.length, b.width / a.length];
    let two_box_dims = analysis::two_box::TwoBoxDims::new(dims[0], dims[1], dims[2])
        .expect("built-in boxes are valid");
    let minima = analysis::two_box::find_minima(two_box_dims, &Default::default());
    let census_options =
        analysis::two_box::CensusOptions::new(200_000, 1, std::f64::consts::FRAC_PI_2)
            .expect("valid census options");
    let census = analysis::two_box::census(&census_options);
    eprintln!(
        "  two boxes (w1 {:.2}, l2 {:.2}, w2 {:.2}): {} local minima, {} edge-edge; census: {} classes, paper classes not found: {:?}",
        dims[0],
        dims[1],
        dims[2],
        minima.len(),
        minima.iter().filter(|m| m.contact == analysis::two_box::ContactKind::EdgeEdge).count(),
        census.classes.len(),
        census.paper_classes_not_found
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
    // Every file waits in the batch until the summary is written too.
    let batch = lab::atomic::Batch::begin();
    let out_created = crate::output::create_out_dir("--out", &args.out)?;
    let figures_created = std::cell::Cell::<Option<PathBuf>>::new(None);
    let fail = |e: CliError| {
        if let Some(c) = figures_created.take() {
            crate::output::remove_created_dirs(&slice_args.out, &c);
        }
        if let Some(c) = &out_created {
            crate::output::remove_created_dirs(&args.out, c);
        }
        e
    };
    let slice = make_figures_in(&slice_args, &figures_created).map_err(fail)?;
    let summary = DemoSummary {
        boxes: DEFAULT_BOXES.to_string(),
        two_box: TwoBoxPart {
            dims,
            minima,
            census,
        },
        enumeration,
        slice,
    };
    let summary_path = args.out.join("summary.json");
    let text = crate::output::to_json_pretty(&summary)?;
    lab::atomic::write_atomic(&summary_path, text.as_bytes())
        .map_err(|e| CliError::Failed(format!("cannot write {e}")))
        .and_then(|()| crate::output::commit(batch))
        .map_err(fail)?;
    for f in &summary.slice.files {
        eprintln!("  wrote {}", f.display());
    }
    eprintln!("  wrote {}", summary_path.display());
    if args.json {
        print_json(&summary)?;
    }
    Ok(())
}
