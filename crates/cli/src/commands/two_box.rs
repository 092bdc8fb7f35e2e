//! `analyze two-box`, `analyze classes`, `analyze two-box-minima`: the paper's two-box
//! analysis (section 3.1) on the command line.
//!
//! Lengths are in units of l1, the length of box A's contact edge (the paper sets l1 = 1;
//! read them as metres for a 1 m edge). Angles are degrees on the command line.

use crate::error::{in_range, positive, CliError, CliResult};
use crate::output::print_json;
use analysis::two_box::{
    self, census, find_minima, sweep_minima, CensusOptions, Contact, LocalMinimum, MinimaOptions,
    SweepOptions, TwoBoxDims, TwoBoxError,
};
use serde::Serialize;

/// Flags of `analyze two-box`.
#[derive(clap::Args, Debug)]
pub struct TwoBoxArgs {
    /// Width w1 of box A (edges a1a2, a3a4), in units of l1 (box A's contact edge a2a3, = 1).
    /// Range [0.001, 1000].
    #[arg(long, allow_negative_numbers = true)]
    pub w1: f64,
    /// Length l2 of box B (edges b1b4, b2b3), in units of l1. Range [0.001, 1000].
    #[arg(long, allow_negative_numbers = true)]
    pub l2: f64,
    /// Width w2 of box B (edges b1b2, b3b4), in units of l1. Range [0.001, 1000].
    #[arg(long, allow_negative_numbers = true)]
    pub w2: f64,
    /// Distance p from the contact corner b1 to A's corner a3, along A's edge, in units of
    /// l1. Range [0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub p: f64,
    /// Angle θ between B's edge b1b4 and A's edge a2a3, in degrees. Range [0, 90].
    #[arg(long = "theta-deg", allow_negative_numbers = true)]
    pub theta_deg: f64,
    /// Print JSON on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Flags of `analyze classes`.
#[derive(clap::Args, Debug)]
pub struct ClassesArgs {
    /// Number of random arrangements (w1, l2, w2 log-uniform in [0.02, 20] units of l1
    /// unless fixed by --w1 --l2 --w2; p uniform in [0, 1]; θ uniform in [0°, θmax)).
    /// At least 1.
    #[arg(long, default_value_t = 100_000, allow_negative_numbers = true)]
    pub samples: u64,
    /// Seed of the sampling (the census is deterministic in samples, seed and θmax).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Largest sampled angle θ, in degrees: 45 (the paper's restriction θ < π/4) or 90 (the
    /// whole chart).
    #[arg(
        long = "theta-max-deg",
        default_value_t = 90.0,
        allow_negative_numbers = true
    )]
    pub theta_max_deg: f64,
    /// Fix box A's width w1 (units of l1) and sample only (p, θ); needs --l2 and --w2 too.
    /// Range [0.001, 1000].
    #[arg(long, allow_negative_numbers = true, requires_all = ["l2", "w2"])]
    pub w1: Option<f64>,
    /// Fix box B's length l2 (units of l1); needs --w1 and --w2 too. Range [0.001, 1000].
    #[arg(long, allow_negative_numbers = true, requires_all = ["w1", "w2"])]
    pub l2: Option<f64>,
    /// Fix box B's width w2 (units of l1); needs --w1 and --l2 too. Range [0.001, 1000].
    #[arg(long, allow_negative_numbers = true, requires_all = ["w1", "l2"])]
    pub w2: Option<f64>,
    /// Print JSON on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Flags of `analyze two-box-minima`.
#[derive(clap::Args, Debug)]
pub struct MinimaArgs {
    /// Width w1 of box A, in units of l1 (box A's contact edge, = 1). Range [0.001, 1000].
    /// Required unless --sweep.
    #[arg(
        long,
        allow_negative_numbers = true,
        required_unless_present = "sweep",
        conflicts_with = "sweep"
    )]
    pub w1: Option<f64>,
    /// Length l2 of box B, in units of l1. Range [0.001, 1000]. Required unless --sweep.
    #[arg(
        long,
        allow_negative_numbers = true,
        required_unless_present = "sweep",
        conflicts_with = "sweep"
    )]
    pub l2: Option<f64>,
    /// Width w2 of box B, in units of l1. Range [0.001, 1000]. Required unless --sweep.
    #[arg(
        long,
        allow_negative_numbers = true,
        required_unless_present = "sweep",
        conflicts_with = "sweep"
    )]
    pub w2: Option<f64>,
    /// Instead of one box pair, test N random dimension triples (w1, l2, w2 log-uniform in
    /// [0.02, 20] units of l1) and count the minima by contact kind. At least 1.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub sweep: Option<u64>,
    /// Seed of the sweep's dimensions (with --sweep).
    #[arg(
        long,
        default_value_t = 1,
        requires = "sweep",
        allow_negative_numbers = true
    )]
    pub seed: u64,
    /// Number of example minima a sweep lists in each of its two lists: minima that are not
    /// edge-edge, and minima that fail the rigid test (chart-edge artefacts).
    #[arg(
        long,
        default_value_t = 10,
        requires = "sweep",
        allow_negative_numbers = true
    )]
    pub examples: usize,
    /// Print JSON on stdout instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Maps a library refusal to the flag the user typed.
fn flag_error(e: TwoBoxError) -> CliError {
    let flag = match e.field() {
        "w1" => "--w1",
        "l2" => "--l2",
        "w2" => "--w2",
        "p" => "--p",
        "theta" | "theta_deg" => "--theta-deg",
        "samples" => "--samples",
        "theta_max" => "--theta-max-deg",
        "sweep" => "--sweep",
        other => other,
    };
    CliError::input(flag, e.reason())
}

/// Validates the three dimension flags.
fn dims(w1: f64, l2: f64, w2: f64) -> CliResult<TwoBoxDims> {
    positive("--w1", w1)?;
    positive("--l2", l2)?;
    positive("--w2", w2)?;
    TwoBoxDims::new(w1, l2, w2).map_err(flag_error)
}

/// Runs `analyze two-box`.
pub fn run_two_box(args: TwoBoxArgs) -> CliResult<()> {
    let dims = dims(args.w1, args.l2, args.w2)?;
    in_range("--p", args.p, 0.0, 1.0)?;
    in_range("--theta-deg", args.theta_deg, 0.0, 90.0)?;
    let contact = Contact::from_degrees(args.p, args.theta_deg).map_err(flag_error)?;
    let eval = two_box::evaluate(dims, contact);
    if args.json {
        return print_json(&eval);
    }
    println!(
        "two boxes: A = 1 x {}, B = {} x {}, contact p = {}, theta = {} deg",
        dims.w1(),
        dims.l2(),
        dims.w2(),
        eval.p,
        eval.theta_deg
    );
    println!("hull (ccw):  {}", eval.hull);
    println!(
        "class:       {}",
        eval.class.map_or("none of the paper's nine", |c| c.label())
    );
    println!("perimeter:   {:.12}", eval.perimeter);
    println!("closed form: {:.12} = {}", eval.closed_form, eval.formula);
    println!(
        "gradient:    ds/dp = {:.9}, ds/dtheta = {:.9} per rad",
        eval.gradient.p, eval.gradient.theta
    );
    Ok(())
}

/// Runs `analyze classes`.
pub fn run_classes(args: ClassesArgs) -> CliResult<()> {
    if args.samples == 0 {
        return Err(CliError::input("--samples", "must be at least 1, got 0"));
    }
    if args.theta_max_deg != 45.0 && args.theta_max_deg != 90.0 {
        return Err(CliError::input(
            "--theta-max-deg",
            format!("must be 45 or 90, got {}", args.theta_max_deg),
        ));
    }
    let theta_max = if args.theta_max_deg == 90.0 {
        std::f64::consts::FRAC_PI_2
    } else {
        std::f64::consts::FRAC_PI_4
    };
    let mut opts = CensusOptions::new(args.samples, args.seed, theta_max).map_err(flag_error)?;
    if let (Some(w1), Some(l2), Some(w2)) = (args.w1, args.l2, args.w2) {
        opts = opts.with_fixed_dims(dims(w1, l2, w2)?);
    }
    let result = census(&opts);
    if args.json {
        return print_json(&result);
    }
    let boxes = match result.dims {
        Some(d) => format!("A = 1 x {}, B = {} x {}", d.w1(), d.l2(), d.w2()),
        None => "random boxes".to_string(),
    };
    println!(
        "{} samples ({boxes}), seed {}, theta in [0, {}) deg: {} classes",
        result.samples,
        result.seed,
        result.theta_max_deg,
        result.classes.len()
    );
    println!("{:>5}  {:>9}  {:>7}  hull (ccw)", "paper", "count", "share");
    for c in &result.classes {
        println!(
            "{:>5}  {:>9}  {:>6.3}%  {}",
            c.paper_label.map_or("-", |l| l.label()),
            c.count,
            100.0 * c.count as f64 / result.samples as f64,
            c.hull
        );
    }
    let missing: Vec<&str> = result
        .paper_classes_not_found
        .iter()
        .map(|c| c.label())
        .collect();
    println!(
        "paper classes not found: {}",
        if missing.is_empty() {
            "none".to_string()
        } else {
            missing.join(", ")
        }
    );
    Ok(())
}

/// The JSON of a single `two-box-minima` run.
#[derive(Serialize)]
struct MinimaReport {
    dims: TwoBoxDims,
    minima: Vec<LocalMinimum>,
}

/// Runs `analyze two-box-minima`.
pub fn run_minima(args: MinimaArgs) -> CliResult<()> {
    let opts = MinimaOptions::default();
    if let Some(n) = args.sweep {
        if n == 0 {
            return Err(CliError::input("--sweep", "must be at least 1, got 0"));
        }
        let sweep_opts =
            SweepOptions::new(n, args.seed, args.examples, opts).map_err(flag_error)?;
        let result = sweep_minima(&sweep_opts);
        if args.json {
            return print_json(&result);
        }
        println!(
            "{} dimension triples (seed {}): {} minima",
            result.dims_tested, result.seed, result.minima
        );
        println!(
            "  edge-edge {}, vertex-edge {}, vertex-vertex {}; not edge-edge {}",
            result.edge_edge, result.vertex_edge, result.vertex_vertex, result.not_edge_edge
        );
        println!(
            "  on the chart's edge {}; pass the rigid test {} (edge-edge {}, not edge-edge {} in {} triples)",
            result.chart_edge,
            result.rigid_minima,
            result.edge_edge_rigid,
            result.not_edge_edge_rigid,
            result.dims_with_not_edge_edge_rigid
        );
        if !result.examples.is_empty() {
            println!("examples of minima that are not edge-edge:");
        }
        for ex in &result.examples {
            print_minimum(
                &format!("  w1 {:.4} l2 {:.4} w2 {:.4}:", ex.w1, ex.l2, ex.w2),
                &ex.minimum,
            );
        }
        if !result.not_rigid_examples.is_empty() {
            println!("examples of minima that fail the rigid test (chart-edge artefacts):");
        }
        for ex in &result.not_rigid_examples {
            print_minimum(
                &format!("  w1 {:.4} l2 {:.4} w2 {:.4}:", ex.w1, ex.l2, ex.w2),
                &ex.minimum,
            );
        }
        return Ok(());
    }
    let (w1, l2, w2) = match (args.w1, args.l2, args.w2) {
        (Some(a), Some(b), Some(c)) => (a, b, c),
        _ => {
            return Err(CliError::input(
                "--w1/--l2/--w2",
                "all three are required without --sweep",
            ))
        }
    };
    let dims = dims(w1, l2, w2)?;
    let minima = find_minima(dims, &opts);
    if args.json {
        return print_json(&MinimaReport { dims, minima });
    }
    println!(
        "A = 1 x {}, B = {} x {}: {} local minima of s(p, theta)",
        dims.w1(),
        dims.l2(),
        dims.w2(),
        minima.len()
    );
    for m in &minima {
        print_minimum(" ", m);
    }
    Ok(())
}

fn print_minimum(prefix: &str, m: &LocalMinimum) {
    println!(
        "{prefix} p {:.9} theta {:.6} deg perimeter {:.9} {}{}{} hull {}",
        m.p,
        m.theta_deg,
        m.perimeter,
        m.contact.as_str(),
        if m.chart_edge { ", chart edge" } else { "" },
        if m.rigid_minimum {
            ", rigid minimum"
        } else {
            ", NOT a rigid minimum"
        },
        m.hull
    );
}
