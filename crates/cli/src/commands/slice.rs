//! `cordon analyze slice`: the paper's Figures 6, 7 and 8 as SVG and PNG.

use crate::error::{positive, CliError, CliResult};
use crate::output::print_json;
use analysis::boxes::{parse_boxes, parse_poses, BoxDims};
use analysis::settle::{settle, SettleOptions, Settled};
use analysis::slice::{box2_pose, profile, project, slice, Slice, SliceError};
use geom::{DVec2, Pose};
use lab::figures::{self, Axes, Grid, Series, Shape};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Flags of `analyze slice`.
#[derive(clap::Args, Debug, Clone)]
pub struct SliceArgs {
    /// Three boxes as LxW,LxW,LxW in metres; box 1 at the origin, axis-aligned.
    #[arg(long, value_name = "LxW,...", default_value = DEFAULT_BOXES)]
    pub boxes: String,
    /// Heading of box 2, degrees.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "DEG",
        default_value_t = 0.0
    )]
    pub theta2_deg: f64,
    /// Position of box 2: arc length (m) along box 1's obstacle boundary for box 2 at θ2,
    /// counter-clockwise from its lowest vertex.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "M",
        default_value_t = 0.5
    )]
    pub p2: f64,
    /// Orientation step of box 3 in the slice, degrees.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "DEG",
        default_value_t = 1.0
    )]
    pub dtheta_deg: f64,
    /// Position resolution along the boundary, metres.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "M",
        default_value_t = 0.01
    )]
    pub res: f64,
    /// θ3 of the Figure 7 profile, degrees (default: the θ3 of the slice's minimum).
    #[arg(long, allow_negative_numbers = true, value_name = "DEG")]
    pub theta3_deg: Option<f64>,
    /// Start pose of box 3 for the Figure 8 settling path, "x,y,deg" (m, m, degrees); boxes 1
    /// and 2 are held still (default: a start 40° off and 0.15 m away from the slice's minimum).
    #[arg(long, value_name = "x,y,deg", allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Output folder for figure6-slice, figure7-profile, figure8-path and figure8-scene (.svg and .png).
    #[arg(long, value_name = "DIR", default_value = "out/slice")]
    pub out: PathBuf,
    /// Print a summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Most rows (orientations of box 3) of a slice: Δθ ≥ 0.01°.
pub const MAX_SLICE_ROWS: f64 = 18_000.0;

/// Most values of a slice (rows × positions; 8 bytes each, 160 MB).
pub const MAX_SLICE_VALUES: f64 = 2e7;

/// The demo's three boxes (m).
pub const DEFAULT_BOXES: &str = "1.0x0.5,0.8x0.4,0.6x0.6";

/// What `analyze slice` reports.
#[derive(Serialize)]
pub struct SliceReport {
    /// Box 2's pose, derived from θ2 and p2.
    pub box2: analysis::boxes::PoseReport,
    /// Smallest perimeter in the slice (m) and where: θ3 (deg), p3 (m).
    pub slice_min: SliceMin,
    /// θ3 of the Figure 7 profile, degrees.
    pub profile_theta3_deg: f64,
    /// The Figure 8 settling run: start and final perimeter (m), kind, steps.
    pub path: PathSummary,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Where the slice is lowest.
#[derive(Serialize)]
pub struct SliceMin {
    /// Perimeter, metres.
    pub perimeter: f64,
    /// θ3, degrees.
    pub theta3_deg: f64,
    /// p3, metres.
    pub p3: f64,
}

/// Summary of the settling path drawn on Figure 8.
#[derive(Serialize)]
pub struct PathSummary {
    /// Box 3's start pose.
    pub start: analysis::boxes::PoseReport,
    /// Perimeter at the start, metres.
    pub start_perimeter: f64,
    /// Perimeter at the end, metres.
    pub final_perimeter: f64,
    /// Box 3's final pose.
    pub final_pose: analysis::boxes::PoseReport,
    /// Flush or jammed.
    pub kind: analysis::contact::MinimumKind,
    /// Accepted descent steps.
    pub steps: usize,
}

fn slice_error(e: SliceError) -> CliError {
    match e {
        SliceError::NotThreeBoxes(_) => CliError::input("--boxes", e.to_string()),
        SliceError::Overlap(_) => CliError::input("--p2", e.to_string()),
        SliceError::Geometry(g) => CliError::Failed(format!("geometry failed: {g}")),
    }
}

/// Runs `analyze slice`.
pub fn run(args: SliceArgs) -> CliResult<()> {
    crate::output::check_out_dir("--out", &args.out)?;
    // The figures wait in the batch until all of them are written.
    let batch = lab::atomic::Batch::begin();
    let created = std::cell::Cell::new(None);
    let report = make_figures_in(&args, &created).and_then(|r| {
        crate::output::commit(batch)?;
        Ok(r)
    });
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            if let Some(c) = created.take() {
                crate::output::remove_created_dirs(&args.out, &c);
            }
            return Err(e);
        }
    };
    if args.json {
        return print_json(&report);
    }
    println!(
        "slice minimum {:.6} m at θ3 = {:.1}°, p3 = {:.3} m",
        report.slice_min.perimeter, report.slice_min.theta3_deg, report.slice_min.p3
    );
    println!(
        "settling path: {:.6} m -> {:.6} m in {} steps, {:?}",
        report.path.start_perimeter,
        report.path.final_perimeter,
        report.path.steps,
        report.path.kind
    );
    for f in &report.files {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// Computes the slice, profile and path and writes the figures (into the open batch, if
/// any); used by `analyze demo` too. `created` receives the outermost folder made for
/// `args.out`, for the caller to remove if the command fails.
pub fn make_figures_in(
    args: &SliceArgs,
    created: &std::cell::Cell<Option<PathBuf>>,
) -> CliResult<SliceReport> {
    let boxes = parse_boxes(&args.boxes).map_err(|e| CliError::input("--boxes", e.to_string()))?;
    if boxes.len() != 3 {
        return Err(CliError::input(
            "--boxes",
            format!("a slice needs 3 boxes, got {}", boxes.len()),
        ));
    }
    let theta2 = finite("--theta2-deg", args.theta2_deg)?.to_radians();
    let p2 = finite("--p2", args.p2)?;
    let dtheta = positive("--dtheta-deg", args.dtheta_deg)?;
    if dtheta > 90.0 {
        return Err(CliError::input(
            "--dtheta-deg",
            format!("must be at most 90°, got {dtheta}"),
        ));
    }
    let res = positive("--res", args.res)?;
    let largest = boxes
        .iter()
        .fold(0.0f64, |m, b| m.max(b.length).max(b.width));
    if res < 1e-4 * largest || res > largest {
        return Err(CliError::input(
            "--res",
            format!("{res} m is outside [1e-4, 1] × the largest box side ({largest} m)"),
        ));
    }
    // The slice holds rows × positions values and the figures a grid as tall as the rows:
    // both are counted before anything is allocated.
    let rows = (180.0 / dtheta).ceil();
    if rows > MAX_SLICE_ROWS {
        return Err(CliError::input(
            "--dtheta-deg",
            format!(
                "{dtheta}° gives {rows:.3e} rows of the slice, more than {MAX_SLICE_ROWS} (a step \
                 of at least {}°)",
                180.0 / MAX_SLICE_ROWS
            ),
        ));
    }
    // The outer boundary is no longer than the obstacles' perimeters together.
    let obstacle = |b: &BoxDims| 2.0 * (b.length + b.width + boxes[2].length + boxes[2].width);
    let longest = obstacle(&boxes[0]) + obstacle(&boxes[1]);
    let values = rows * (longest / res).ceil();
    if values > MAX_SLICE_VALUES {
        let (flag, finer) = if rows > longest / res {
            ("--dtheta-deg", "the orientation step")
        } else {
            ("--res", "the resolution")
        };
        return Err(CliError::input(
            flag,
            format!(
                "the slice would hold up to {values:.3e} values ({rows} rows × {:.0} positions), \
                 more than {MAX_SLICE_VALUES:.1e}: coarsen {finer}",
                (longest / res).ceil()
            ),
        ));
    }
    let theta3_override = args
        .theta3_deg
        .map(|t| finite("--theta3-deg", t))
        .transpose()?;
    let start_override = args
        .start
        .as_deref()
        .map(|s| {
            let p = parse_poses(s).map_err(|e| CliError::input("--start", e))?;
            if p.len() != 1 {
                return Err(CliError::input("--start", "expected one pose x,y,deg"));
            }
            Ok(p[0])
        })
        .transpose()?;
    let box2 = box2_pose(&boxes, theta2, p2).map_err(slice_error)?;
    let sl = slice(&boxes, &box2, dtheta.to_radians(), res).map_err(slice_error)?;
    let theta3 = theta3_override.unwrap_or(sl.min.1).to_radians();
    let prof = profile(&boxes, &box2, theta3, res).map_err(slice_error)?;

    // Figure 8: box 3 settles against boxes 1 and 2 from a start with a gap.
    let start3 = match start_override {
        Some(p) => p,
        None => default_start(&boxes, &box2, &sl).map_err(slice_error)?,
    };
    let start = vec![Pose::default(), box2, start3];
    let options = SettleOptions {
        fixed: vec![0, 1],
        ..SettleOptions::default()
    };
    let settled =
        settle(&boxes, &start, &options).map_err(|e| CliError::input("--start", e.to_string()))?;
    let mut path = Vec::with_capacity(settled.path.len());
    for p in &settled.path {
        let b3 = &p.poses[2];
        let pose = Pose::new(b3.x, b3.y, b3.heading_deg.to_radians());
        let (t, s, _) = project(&boxes, &box2, &pose).map_err(slice_error)?;
        let (below, len) =
            analysis::slice::below_origin_at(&boxes, &box2, t.to_radians()).map_err(slice_error)?;
        path.push((analysis::slice::from_below(s, below, len), t));
    }

    created.set(crate::output::create_out_dir("--out", &args.out)?);
    let mut files = Vec::new();
    let grid = slice_grid(&sl, res);
    let title6 = format!(
        "Perimeter over (p3, θ3), box 2 at θ2 = {:.0}°, p2 = {:.2} m",
        args.theta2_deg, p2
    );
    let axes6 = Axes::new(&title6, P3_LABEL, "θ3 (deg)", "hull perimeter (m)");
    // The figures measure p3 from the point below box 1's centre (`Slice::below_m`).
    let min_row = sl
        .theta3_deg
        .iter()
        .position(|&t| t == sl.min.1)
        .unwrap_or(0);
    let min_p3 = analysis::slice::from_below(sl.min.2, sl.below_m[min_row], sl.lengths[min_row]);
    let marks = vec![(min_p3, sl.min.1, format!("min {:.3} m", sl.min.0))];
    let axes8 = Axes::new(
        "Settling path of box 3 on the potential",
        P3_LABEL,
        "θ3 (deg)",
        "hull perimeter (m)",
    );
    let (below, len) =
        analysis::slice::below_origin_at(&boxes, &box2, theta3).map_err(slice_error)?;
    let mut points: Vec<(f64, f64)> = prof
        .iter()
        .map(|&(s, v)| (analysis::slice::from_below(s, below, len), v))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let series = vec![Series {
        name: format!("θ3 = {:.1}°", theta3.to_degrees()),
        points,
    }];
    let axes7 = Axes::new(
        &format!(
            "Perimeter along the whole boundary, θ3 = {:.1}°",
            theta3.to_degrees()
        ),
        P3_LABEL,
        "hull perimeter (m)",
        "",
    );
    for ext in ["svg", "png"] {
        let f6 = args.out.join(format!("figure6-slice.{ext}"));
        figures::heatmap(&f6, &grid, &axes6, None, &marks).map_err(fig_error)?;
        let f7 = args.out.join(format!("figure7-profile.{ext}"));
        figures::line_plot(&f7, &series, &axes7, &[]).map_err(fig_error)?;
        let f8 = args.out.join(format!("figure8-path.{ext}"));
        let ends = vec![
            (path[0].0, path[0].1, "start".to_string()),
            (
                path[path.len() - 1].0,
                path[path.len() - 1].1,
                "end".to_string(),
            ),
        ];
        figures::heatmap(&f8, &grid, &axes8, Some(&path), &ends).map_err(fig_error)?;
        let f8s = args.out.join(format!("figure8-scene.{ext}"));
        draw_settle(&f8s, &boxes, &start, &settled)?;
        files.extend([f6, f7, f8, f8s]);
    }
    let last = &settled.final_state;
    Ok(SliceReport {
        box2: (&box2).into(),
        slice_min: SliceMin {
            perimeter: sl.min.0,
            theta3_deg: sl.min.1,
            p3: sl.min.2,
        },
        profile_theta3_deg: theta3.to_degrees(),
        path: PathSummary {
            start: (&start3).into(),
            start_perimeter: settled.path[0].perimeter,
            final_perimeter: last.perimeter,
            final_pose: last.poses[2],
            kind: settled.kind,
            steps: settled.steps,
        },
        files,
    })
}

fn finite(flag: &str, v: f64) -> CliResult<f64> {
    if v.is_finite() && v.abs() <= 1e4 {
        Ok(v)
    } else {
        Err(CliError::input(
            flag,
            format!("must be a finite number within ±1e4, got {v}"),
        ))
    }
}

fn fig_error(e: figures::FigureError) -> CliError {
    CliError::Failed(format!("cannot write figure: {e}"))
}

/// The x axis of Figures 6-8: p3 measured from the point below box 1's centre.
const P3_LABEL: &str = "p3: arc length from below box 1 (m)";

/// The slice as a heat-map grid: columns of width `res` along p3 (measured from the point
/// below box 1's centre, `Slice::below_m`), NaN past a row's length.
fn slice_grid(sl: &Slice, res: f64) -> Grid {
    let max_len = sl.lengths.iter().fold(0.0f64, |m, &l| m.max(l));
    let nx = ((max_len / res).ceil() as usize).clamp(1, 1200);
    let ny = sl.theta3_deg.len();
    let dtheta = if ny > 1 {
        sl.theta3_deg[1] - sl.theta3_deg[0]
    } else {
        180.0
    };
    let dx = max_len / nx as f64;
    let mut z = vec![f64::NAN; nx * ny];
    for (iy, row) in sl.perimeter.iter().enumerate() {
        for ix in 0..nx {
            let s = (ix as f64 + 0.5) * dx;
            if s < sl.lengths[iy] {
                let walk = (s + sl.below_m[iy]).rem_euclid(sl.lengths[iy]);
                let i = ((walk / sl.steps[iy]).round() as usize) % row.len();
                z[iy * nx + ix] = row[i];
            }
        }
    }
    Grid {
        x_min: 0.0,
        x_max: max_len,
        y_min: -0.5 * dtheta,
        y_max: (ny as f64 - 0.5) * dtheta,
        nx,
        ny,
        z,
    }
}

/// Box 3's default Figure 8 start: 40° off the slice's minimum orientation, centred 0.15 m
/// (plus half its diagonal) outward from the minimum's contact point, so it starts with a gap.
fn default_start(boxes: &[BoxDims], box2: &Pose, sl: &Slice) -> Result<Pose, SliceError> {
    let theta = sl.min.1.to_radians();
    let b = analysis::slice::boundary(boxes, box2, theta)?;
    let at = b.point_at(sl.min.2);
    let outward = (at - DVec2::ZERO).normalize_or(DVec2::X);
    let b3 = boxes[2];
    let clearance = 0.15 + 0.5 * b3.length.hypot(b3.width);
    Ok(Pose {
        position: at + clearance * outward,
        heading: theta + 40f64.to_radians(),
    })
}

/// Draws a settling run: start outlines, centre paths and the final arrangement with its hull.
pub fn draw_settle(
    path: &Path,
    boxes: &[BoxDims],
    start: &[Pose],
    settled: &Settled,
) -> CliResult<()> {
    let mut shapes = Vec::new();
    for (k, (b, p)) in boxes.iter().zip(start).enumerate() {
        shapes.push(Shape {
            vertices: b.corners(p).iter().map(|v| (v.x, v.y)).collect(),
            label: String::new(),
            color: k,
            filled: false,
        });
    }
    for (k, (b, p)) in boxes.iter().zip(&settled.final_poses).enumerate() {
        shapes.push(Shape {
            vertices: b.corners(p).iter().map(|v| (v.x, v.y)).collect(),
            label: format!("{}", k + 1),
            color: k,
            filled: true,
        });
    }
    let mut outlines: Vec<Vec<(f64, f64)>> = (0..boxes.len())
        .map(|k| {
            settled
                .path
                .iter()
                .map(|p| (p.poses[k].x, p.poses[k].y))
                .collect()
        })
        .collect();
    let corners = analysis::boxes::arrangement_corners(boxes, &settled.final_poses);
    let mut hull: Vec<(f64, f64)> = geom::convex_hull(&corners)
        .iter()
        .map(|v| (v.x, v.y))
        .collect();
    if let Some(&first) = hull.first() {
        hull.push(first);
    }
    outlines.push(hull);
    let title = format!(
        "Settling: perimeter {:.3} m → {:.3} m ({:?})",
        settled.path[0].perimeter, settled.final_state.perimeter, settled.kind
    );
    let axes = Axes::new(&title, "x (m)", "y (m)", "");
    figures::scene(path, &shapes, &outlines, &axes).map_err(fig_error)
}
