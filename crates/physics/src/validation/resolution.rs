//! The rows of [`super::Group::Resolution`]: whether the rope's answers at the resolution the
//! scenes run (16 substeps of 1/60 s, segments of 4-6 cm) are converged (issue 15). Each
//! is a measurement against a bound the rope should meet, not a law the engine is known to
//! hold; a failing one is an open gap, reported with its measured value.
//!
//! - **Convergence of the tightening scene** ([`tightening_convergence`]):
//!   [`scenes::three_boxes_loop`] (the `tightening` scenario) run for 20 s at the defaults
//!   (110 segments, 16 substeps) against the same scene at 4× the substeps (64) and at half
//!   the segment length (220 segments): the hull perimeter of the boxes within 1 %, every
//!   box heading within 3°.
//! - **Worst segment strain in a wrap** ([`tightening_worst_strain`]): over the same default
//!   run, the single segment whose strain (ℓ − L)/L is largest against its bound
//!   max(3·T/EA, 1 %) (T its tension, N; EA the axial stiffness, N).
//! - **The capstan at the defaults' resolution** ([`capstan_at_resolution`]): a rope
//!   round a fixed 0.4 m box by φ = 90°, 180° or 360° (one, two or four corners), 16
//!   substeps, at the robot scenes' segment length ([`ROBOT_SEGMENT`], 3.9 cm) and the
//!   wrap scenes' ([`WRAP_SEGMENT`], 6.35 cm): the ratio at the onset of slip and while
//!   sliding, within 5 % of e^(μφ).

use super::{build, row, steps, Group, LawRow, Measured, Scale, ROPE};
use crate::{
    mass, scenes, BodyDef, DVec2, Drive, MassSpec, PullerDef, RopeDef, RopeEnd, Shape,
    SolverParams, World, WorldBuilder,
};

/// The robot scenes' segment length (`paper`, `prebound`: 5.5 m in 140 segments), m.
pub const ROBOT_SEGMENT: f64 = 5.5 / 140.0;
/// The wrap scenes' segment length (`tightening`: 6.98 m in 110 segments), m.
pub const WRAP_SEGMENT: f64 = 6.98 / 110.0;
/// The segment lengths of [`capstan_at_resolution`] in [`super::all`], m.
pub const RESOLUTION_SEGMENTS: [f64; 2] = [ROBOT_SEGMENT, WRAP_SEGMENT];

/// Duration of the tightening runs, s (the `tightening` scenario's).
const TIGHTENING_SECONDS: f64 = 20.0;
/// The tightening scene's default rope segments.
const TIGHTENING_SEGMENTS: usize = 110;

/// The end of a tightening run: the boxes' hull perimeter, m, their headings, rad, and the
/// worst segment strain met on the way.
#[derive(Debug, Clone)]
pub struct TighteningEnd {
    /// Perimeter of the convex hull of the three boxes' corners at the end, m.
    pub perimeter: f64,
    /// Heading of each box at the end, rad.
    pub headings: Vec<f64>,
    /// The segment strain (ℓ − L)/L with the largest ratio to its bound max(3·T/EA, 1 %),
    /// over every step of the run, and that bound.
    pub worst_strain: (f64, f64),
    /// When (s) and on which segment the worst strain was met, and its tension, N.
    pub worst_at: (f64, usize, f64),
}

/// Runs [`scenes::three_boxes_loop_with`] (5 kg boxes, pullers at 0.2 m/s and 40 N) with
/// the solver `base` at `substeps` substeps and `segments` rope segments for 20 s.
pub fn tightening_end(
    base: &SolverParams,
    substeps: usize,
    segments: usize,
) -> Result<TighteningEnd, String> {
    let params = SolverParams { substeps, ..*base };
    let mut w = scenes::three_boxes_loop_with(params, 5.0, segments, 0.2, 40.0);
    let n = (TIGHTENING_SECONDS / w.model().params.timestep).round() as usize;
    let mut worst = (0.0, 0.01);
    let mut worst_at = (0.0, 0, 0.0);
    for _ in 0..n {
        steps(&mut w, 1)?;
        let r = &w.model().ropes[0];
        let (l0, ea) = (r.segment_length, r.axial_stiffness);
        let nodes = w.rope_nodes(ROPE);
        for (k, t) in w.segment_tension(ROPE).iter().enumerate() {
            let strain = nodes[k].distance(nodes[k + 1]) / l0 - 1.0;
            let bound = (3.0 * t / ea).max(0.01);
            if strain / bound > worst.0 / worst.1 {
                worst = (strain, bound);
                worst_at = (w.time(), k, *t);
            }
        }
    }
    Ok(TighteningEnd {
        perimeter: box_hull_perimeter(&w),
        headings: w.state().body_angle.clone(),
        worst_strain: worst,
        worst_at,
    })
}

/// Perimeter of the convex hull of every body's corners, m.
fn box_hull_perimeter(w: &World) -> f64 {
    let s = w.state();
    let mut corners = Vec::new();
    for (i, b) in w.model().bodies.iter().enumerate() {
        let rot = DVec2::from_angle(s.body_angle[i]);
        for v in mass::centred_vertices(&b.shape).unwrap_or_default() {
            corners.push(s.body_position[i] + rot.rotate(v));
        }
    }
    geom::hull_perimeter(&corners)
}

/// Difference of two rectangle headings, deg, in [0, 90] (rectangles are 180°-periodic).
fn heading_difference_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).to_degrees().rem_euclid(180.0);
    d.min(180.0 - d)
}

/// How a tightening run is refined against the defaults in [`tightening_convergence`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refinement {
    /// 4× the substeps (64 instead of 16).
    Substeps,
    /// Half the segment length (220 segments instead of 110).
    Segments,
}

impl Refinement {
    /// The refined run's (substeps, segments).
    fn resolution(self) -> (usize, usize) {
        match self {
            Self::Substeps => (64, TIGHTENING_SEGMENTS),
            Self::Segments => (16, 2 * TIGHTENING_SEGMENTS),
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Self::Substeps => "4× the substeps (64)",
            Self::Segments => "half the segment length (220 segments)",
        }
    }
}

/// The two rows of the tightening scene's convergence against `refined`: the hull perimeter
/// at the end within 1 % of the refined run's (relative), and the largest difference of a
/// box heading within 3° (absolute, deg). `default` is the run at the defaults
/// ([`tightening_end`]`(base, 16, 110)`), shared by the rows.
pub fn tightening_convergence(
    base: &SolverParams,
    default: &Result<TighteningEnd, String>,
    refined: Refinement,
) -> [LawRow; 2] {
    let (sub, seg) = refined.resolution();
    let fine = tightening_end(base, sub, seg);
    let expected = fine.as_ref().map_or(f64::NAN, |f| f.perimeter);
    let both = match (default, &fine) {
        (Ok(d), Ok(f)) => Ok((d, f)),
        (Err(e), _) => Err(format!("at the defaults: {e}")),
        (_, Err(e)) => Err(format!("at {}: {e}", refined.describe())),
    };
    let perimeter = both.clone().map(|(d, f)| {
        Measured::new(
            d.perimeter,
            format!(
                "tightening scene, 20 s: hull perimeter {:.4} m at 16 substeps and 110 \
                 segments, {:.4} m at {}",
                d.perimeter,
                f.perimeter,
                refined.describe()
            ),
        )
    });
    let headings = both.map(|(d, f)| {
        let diffs: Vec<f64> = d
            .headings
            .iter()
            .zip(&f.headings)
            .map(|(&a, &b)| heading_difference_deg(a, b))
            .collect();
        let worst = diffs.iter().fold(0.0f64, |m, &x| m.max(x));
        let deg = |h: &[f64]| {
            h.iter()
                .map(|a| format!("{:.1}", a.to_degrees().rem_euclid(180.0)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        Measured::new(
            worst,
            format!(
                "tightening scene, 20 s: box headings {} deg at the defaults, {} deg at {}",
                deg(&d.headings),
                deg(&f.headings),
                refined.describe()
            ),
        )
    });
    [
        open(row(
            format!(
                "tightening converged: hull perimeter at the defaults vs {} (m)",
                refined.describe()
            ),
            expected,
            0.01,
            Scale::Relative,
            perimeter,
        )),
        open(row(
            format!(
                "tightening converged: largest box heading difference, defaults vs {} (deg)",
                refined.describe()
            ),
            0.0,
            3.0,
            Scale::Absolute,
            headings,
        )),
    ]
}

/// The worst single segment's strain in the tightening wrap at the defaults, over its 20 s,
/// against max(3·T/EA, 1 %): `measured` is that segment's strain, `tolerance` its bound
/// (absolute, strain).
pub fn tightening_worst_strain(default: &Result<TighteningEnd, String>) -> LawRow {
    let outcome = default.clone().map(|d| {
        let (strain, _) = d.worst_strain;
        let (t, k, tension) = d.worst_at;
        Measured::new(
            strain,
            format!(
                "tightening scene at the defaults (110 segments, 16 substeps), 20 s: segment \
                 {k} at {t:.2} s, {:.2} % at {tension:.1} N (3·T/EA = {:.3} %)",
                100.0 * strain,
                300.0 * tension / 2e4
            ),
        )
    });
    let bound = default.as_ref().map_or(0.01, |d| d.worst_strain.1);
    open(row(
        "worst segment strain in the tightening wrap, bound max(3·T/EA, 1 %) (strain)".into(),
        0.0,
        bound,
        Scale::Absolute,
        outcome,
    ))
}

/// The two rows of [`tightening_convergence`] for each [`Refinement`] and the row of
/// [`tightening_worst_strain`], from one run at the defaults. About 2 s in release.
pub fn tightening_rows(base: &SolverParams) -> Vec<LawRow> {
    let default = tightening_end(base, 16, TIGHTENING_SEGMENTS);
    let mut rows = Vec::new();
    for r in [Refinement::Substeps, Refinement::Segments] {
        rows.extend(tightening_convergence(base, &default, r));
    }
    rows.push(tightening_worst_strain(&default));
    rows
}

/// Which capstan measurement [`capstan_at_resolution`] makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CapstanMode {
    /// The ratio T_high/T_low at the onset of slip, the low side lowered from 50 N.
    Onset,
    /// The ratio T_lead/T_trail while the rope slides at 0.1 m/s against 20 N.
    Sliding,
}

/// Half the side of the fixed box the rope wraps, m.
const BOX_HALF: f64 = 0.2;
/// The straight strands either side of the wrap, m.
const STRAND: f64 = 1.5;

/// The rope round a fixed 0.4 m box by `phi_deg` (90, 180 or 360: one, two or four corners),
/// clockwise from along the top heading +x, laid on the corners as the rope sees them
/// (rounded to `corner` m, the rope's radius `rope_r` m out): its path, and the exit
/// direction.
fn box_wrap_path(phi_deg: f64, rope_r: f64, corner: f64) -> Result<(Vec<DVec2>, DVec2), String> {
    let turns = if phi_deg == 90.0 {
        1
    } else if phi_deg == 180.0 {
        2
    } else if phi_deg == 360.0 {
        4
    } else {
        return Err(format!("a box wrap of {phi_deg}° (90, 180 or 360)"));
    };
    let (c, rr) = (BOX_HALF - corner, corner + rope_r);
    let centres = [
        DVec2::new(c, c),
        DVec2::new(c, -c),
        DVec2::new(-c, -c),
        DVec2::new(-c, c),
    ];
    let heading = [DVec2::NEG_Y, DVec2::NEG_X, DVec2::Y, DVec2::X];
    let mut path = vec![DVec2::new(-BOX_HALF - rope_r - STRAND, BOX_HALF + rope_r)];
    for (k, centre) in centres.iter().enumerate().take(turns) {
        let from = std::f64::consts::FRAC_PI_2 * (1.0 - k as f64);
        for j in 0..=8 {
            let a = from - std::f64::consts::FRAC_PI_2 * j as f64 / 8.0;
            path.push(*centre + DVec2::from_angle(a) * rr);
        }
    }
    let exit = heading[turns - 1];
    let last = *path.last().expect("a path");
    path.push(last + exit * (2.0 * c + STRAND));
    Ok((path, exit))
}

/// The capstan ratio round a fixed 0.4 m box by `phi_deg`, rope–box friction `mu`,
/// segments of about `segment` m, the solver `base` at 16 substeps, no floor friction.
fn box_capstan_ratio(
    base: &SolverParams,
    mode: CapstanMode,
    mu: f64,
    phi_deg: f64,
    segment: f64,
) -> Result<(f64, f64), String> {
    let rope_r = 0.003;
    let shape = Shape::Rectangle {
        length: 2.0 * BOX_HALF,
        width: 2.0 * BOX_HALF,
    };
    let corner = shape.rope_corner_radius(base.rope_corner_radius);
    let (path, exit) = box_wrap_path(phi_deg, rope_r, corner)?;
    let len: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let segments = (len / segment).round().max(1.0) as usize;
    let mut b = WorldBuilder::new().params(SolverParams {
        substeps: 16,
        ..*base
    });
    b.add_body(BodyDef::new(shape, MassSpec::Fixed, DVec2::ZERO, 0.0));
    let end = *path.last().expect("a path");
    let limit = DVec2::splat(500.0);
    let (start_drive, end_drive) = match mode {
        CapstanMode::Onset => (
            Drive::Force(DVec2::new(-50.0, 0.0)),
            Drive::Force(exit * 50.0),
        ),
        CapstanMode::Sliding => (
            Drive::Velocity {
                target: DVec2::ZERO,
                max_force: limit,
            },
            Drive::Force(exit * 20.0),
        ),
    };
    let low = b.add_puller(PullerDef::new(path[0], start_drive));
    let high = b.add_puller(PullerDef::new(end, end_drive));
    let mut rope =
        RopeDef::new(path, segments).with_ends(RopeEnd::Puller(low), RopeEnd::Puller(high));
    rope.body_friction = mu;
    rope.floor_friction = 0.0;
    rope.radius = rope_r;
    b.add_rope(rope);
    let mut w = build(b)?;
    let n = w.model().ropes[0].segments;
    match mode {
        CapstanMode::Onset => {
            // As `super::capstan`: settle 1 s with equal forces, then lower the low side
            // 0.4 % a step until the high end has slid 5 mm along its pull; the tensions
            // two steps before.
            steps(&mut w, 60)?;
            let start = w.state().puller_position[high.index()];
            let mut f_low = 50.0;
            let mut recent = [(f64::NAN, f64::NAN); 3];
            for k in 0..6000 {
                f_low *= 1.0 - 0.004;
                w.set_puller_drive(low, Drive::Force(DVec2::new(-f_low, 0.0)));
                steps(&mut w, 1)?;
                let t = w.segment_tension(ROPE);
                recent.rotate_left(1);
                recent[2] = (t[0], t[n - 1]);
                let slid = (w.state().puller_position[high.index()] - start).dot(exit);
                if slid > 0.005 {
                    let (t_low, t_high) = if k >= 2 { recent[0] } else { recent[2 - k] };
                    return Ok((t_high, t_low));
                }
            }
            Err(format!(
                "the rope never slipped (low side lowered to {f_low:.3} N)"
            ))
        }
        CapstanMode::Sliding => {
            // As `super::sliding_wrap`: 1 s still, 2 s to get sliding, then the mean
            // tensions over 8 s.
            steps(&mut w, 60)?;
            w.set_puller_drive(
                low,
                Drive::Velocity {
                    target: DVec2::new(-0.1, 0.0),
                    max_force: limit,
                },
            );
            steps(&mut w, 120)?;
            let (mut lead, mut trail, m) = (0.0, 0.0, 480);
            for _ in 0..m {
                steps(&mut w, 1)?;
                let t = w.segment_tension(ROPE);
                lead += t[0];
                trail += t[n - 1];
            }
            Ok((lead / m as f64, trail / m as f64))
        }
    }
}

/// The capstan law round a fixed 0.4 m box (corners as the defaults round them) at 16
/// substeps and segments of `segment` m, at the onset of slip or while sliding: the ratio
/// within 5 % of e^(μφ), with the solver `base` (its substeps set to 16).
pub fn capstan_at_resolution(
    base: &SolverParams,
    mode: CapstanMode,
    mu: f64,
    phi_deg: f64,
    segment: f64,
) -> LawRow {
    let outcome = box_capstan_ratio(base, mode, mu, phi_deg, segment).map(|(hi, lo)| {
        let what = match mode {
            CapstanMode::Onset => format!(
                "high side 50 N, low side lowered 0.4 %/step; at onset T_high = {hi:.3} N, \
                 T_low = {lo:.3} N"
            ),
            CapstanMode::Sliding => format!(
                "slid at 0.1 m/s against 20 N; T_lead = {hi:.2} N, T_trail = {lo:.2} N \
                 (means over 8 s)"
            ),
        };
        Measured::new(
            hi / lo,
            format!(
                "fixed 0.4 m box, 16 substeps, {:.1} cm segments; {what}",
                100.0 * segment
            ),
        )
    });
    let what = match mode {
        CapstanMode::Onset => "onset of slip",
        CapstanMode::Sliding => "sliding",
    };
    open(row(
        format!(
            "capstan round a box, {what}, {:.1} cm segments, μ = {mu}, φ = {phi_deg}°: e^(μφ) (ratio)",
            100.0 * segment
        ),
        (mu * phi_deg.to_radians()).exp(),
        0.05,
        Scale::Relative,
        outcome,
    ))
}

/// Every row of [`super::Group::Resolution`], in a fixed order: the tightening scene's
/// convergence and worst strain ([`tightening_rows`]), then [`capstan_at_resolution`] for
/// each of [`RESOLUTION_SEGMENTS`] × onset and sliding × [`super::CAPSTAN_MUS`] ×
/// [`super::CAPSTAN_ANGLES_DEG`].
///
/// `base` is the solver measured: [`SolverParams::default`] for `cordon validate`, or a
/// variant of it (`cordon validate --outside-friction`).
pub fn resolution_rows(base: &SolverParams) -> Vec<LawRow> {
    let mut rows = tightening_rows(base);
    for seg in RESOLUTION_SEGMENTS {
        for mode in [CapstanMode::Onset, CapstanMode::Sliding] {
            for mu in super::CAPSTAN_MUS {
                for phi in super::CAPSTAN_ANGLES_DEG {
                    rows.push(capstan_at_resolution(base, mode, mu, phi, seg));
                }
            }
        }
    }
    rows
}

/// `row` in [`Group::Resolution`].
fn open(mut row: LawRow) -> LawRow {
    row.group = Group::Resolution;
    row
}
