//! Binding against prediction: where a group of boxes ends after a rope pulls it tight,
//! compared with where the wrapping analysis says it ends from the same start.
//!
//! A group comes from the scene generator (`scenario::generate`, boxes in general position)
//! or from the tightening check's random starts ([`crate::tightening::random_starts`]). A
//! *lasso* ([`lasso_scene`]) is laid once round it, its strands crossing above the group and
//! its ends pulled apart by two drives, as in the built-in `lasso` scene scaled to the group.
//! The end is compared ([`compare`]) with
//!
//! - the *prediction*: `analysis::settle`'s descent of the hull perimeter from the start;
//! - the *relaxed end*: the same descent from the simulated end. An end that is a local
//!   minimum of the perimeter barely moves; one held away from a minimum (by friction, which
//!   the potential does not know) falls further. The paper calls that end *jammed* ("jammed
//!   arrangements (in physical equilibrium) that do not correspond to local minima");
//! - optionally the nearest discrete local minimum of `analysis::enumerate` (three boxes).

use crate::scenario::{self, ScenarioError};
use crate::tightening::{touching, SIM_TOUCH};
use analysis::boxes::{hull_perimeter, BoxDims};
use analysis::contact::MinimumKind;
use analysis::enumerate::LocalMinimum;
use analysis::settle::{resolve_overlaps, settle, SettleOptions};
use geom::{DVec2, Pose};
use serde::Serialize;
use std::fmt::Write as _;

/// Relative perimeter difference (fraction) within which two ends agree, with the same
/// touching pairs: 2 %.
pub const AGREE_PERIMETER: f64 = 0.02;
/// The relaxed end's fall (fraction of the simulated end's perimeter) above which the
/// simulated end is *jammed* (not at a local minimum): 1 %. [`JAM_THRESHOLDS`] are reported
/// beside it.
pub const JAMMED_DROP: f64 = 0.01;
/// Thresholds of the relaxed end's fall reported in a summary (fractions).
pub const JAM_THRESHOLDS: [f64; 3] = [0.005, 0.01, 0.02];
/// Fastest box (m/s) below which a simulated end counts as at rest.
pub const REST_SPEED: f64 = 1e-3;
/// Gap (m) under which two boxes touch, in every end compared (simulated, predicted,
/// relaxed): [`SIM_TOUCH`], a rope strand's width, since a strand can sit between two boxes.
/// One gap for all, so that an end compared with itself has the same touching pairs.
pub const TOUCH_M: f64 = SIM_TOUCH;
/// Loop radius beyond the group's farthest corner from its centroid, m (the `lasso` scene
/// leaves 0.3 m).
pub const LASSO_MARGIN_M: f64 = 0.3;
/// Speed of each pulled end, m/s (as `lasso`).
pub const LASSO_SPEED: f64 = 0.2;
/// Force limit of each pulling drive, N (as `lasso`).
pub const LASSO_FORCE_N: f64 = 40.0;
/// Rope segments per metre of the laid rope (as `lasso`: 160 for its 11.4 m).
pub const LASSO_SEGMENTS_PER_M: f64 = 14.0;

/// A lasso scene round a group, as TOML: the group moved so that its centroid (the mean of
/// the box centres) is at the origin; a loop of radius R (the farthest corner plus
/// [`LASSO_MARGIN_M`]) laid clockwise from 60° to 120° (300° of arc); its ends drawn to two
/// drives at (∓2R, 1.455R) that pull them apart along x at [`LASSO_SPEED`] with
/// [`LASSO_FORCE_N`]. The built-in `lasso` is this with R = 1.1 m. The run lasts long enough
/// for the drives to take in the loop twice over, at least 25 s.
pub fn lasso_scene(
    name: &str,
    seed: u64,
    dims: &[BoxDims],
    poses: &[Pose],
    masses: &[f64],
) -> String {
    let n = dims.len().max(1) as f64;
    let centroid = poses.iter().fold(DVec2::ZERO, |a, p| a + p.position) / n;
    let reach = dims
        .iter()
        .zip(poses)
        .flat_map(|(d, p)| d.corners(p))
        .map(|c| (c - centroid).length())
        .fold(0.0, f64::max);
    let r = reach + LASSO_MARGIN_M;
    let a = DVec2::new(-2.0 * r, 1.6 / 1.1 * r);
    let b = DVec2::new(2.0 * r, a.y);
    let mut path = vec![a];
    let arc_steps = 40;
    for k in 0..=arc_steps {
        let t = (60.0 - 300.0 * k as f64 / arc_steps as f64).to_radians();
        path.push(DVec2::new(r * t.cos(), r * t.sin()));
    }
    path.push(b);
    let length: f64 = path.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    let segments = (length * LASSO_SEGMENTS_PER_M).round().max(20.0) as usize;
    let arc = 300f64.to_radians() * r;
    let duration = (2.0 * arc / (2.0 * LASSO_SPEED)).max(25.0).ceil();
    let mut t = String::new();
    let _ = writeln!(t, "name = \"{name}\"");
    let _ = writeln!(t, "seed = {seed}");
    let _ = writeln!(t, "\n[world]");
    let _ = writeln!(t, "duration = {duration}");
    let _ = writeln!(t, "floor_static_friction = 0.5");
    let _ = writeln!(t, "floor_kinetic_friction = 0.4");
    for ((d, p), m) in dims.iter().zip(poses).zip(masses) {
        let c = p.position - centroid;
        let _ = writeln!(t, "\n[[box]]");
        let _ = writeln!(t, "size = [{}, {}]", d.length, d.width);
        let _ = writeln!(
            t,
            "pose = [{:?}, {:?}, {:?}]",
            c.x,
            c.y,
            p.heading.to_degrees()
        );
        let _ = writeln!(t, "mass = {m}");
    }
    let _ = writeln!(t, "\n[rope]");
    let _ = writeln!(t, "segments = {segments}");
    let _ = writeln!(t, "friction = 0.3");
    let _ = writeln!(t, "floor_friction = 0.3");
    let pts: Vec<String> = path
        .iter()
        .map(|p| format!("[{:.6}, {:.6}]", p.x, p.y))
        .collect();
    let _ = writeln!(t, "path = [{}]", pts.join(", "));
    let _ = writeln!(t, "start = {{ puller = 1 }}");
    let _ = writeln!(t, "end = {{ puller = 2 }}");
    for (q, v) in [(a, -LASSO_SPEED), (b, LASSO_SPEED)] {
        let _ = writeln!(t, "\n[[puller]]");
        let _ = writeln!(t, "position = [{:.6}, {:.6}]", q.x, q.y);
        let _ = writeln!(t, "velocity = [{v}, 0.0]");
        let _ = writeln!(t, "max_force = [{LASSO_FORCE_N}, {LASSO_FORCE_N}]");
    }
    t
}

/// The box poses of a world (boxes are its first bodies).
pub fn box_poses(world: &physics::World, n: usize) -> Vec<Pose> {
    let s = world.state();
    (0..n)
        .map(|i| Pose {
            position: s.body_position[i],
            heading: s.body_angle[i],
        })
        .collect()
}

/// What the analysis predicts from a start: the descent's end.
#[derive(Debug, Clone, Serialize)]
pub struct Prediction {
    /// Hull perimeter where the descent ends, m.
    pub perimeter: f64,
    /// Touching pairs (1-based) there, within [`TOUCH_M`].
    pub contacts: Vec<[usize; 2]>,
    /// Flush or jammed (1 mm, 2 mrad).
    pub kind: MinimumKind,
    /// The descent reached a local minimum (its step fell below 1e-10 m).
    pub converged: bool,
    /// The end poses (not serialised).
    #[serde(skip)]
    pub poses: Vec<Pose>,
}

/// Settles the potential from `start` (box 1 held, the default gauge).
pub fn predict(dims: &[BoxDims], start: &[Pose]) -> Result<Prediction, ScenarioError> {
    let s = settle(dims, start, &SettleOptions::default())
        .map_err(|e| scenario::err("settle", e.to_string()))?;
    Ok(Prediction {
        perimeter: s.final_state.perimeter,
        contacts: touching(dims, &s.final_poses, TOUCH_M),
        kind: s.kind,
        converged: s.converged,
        poses: s.final_poses,
    })
}

/// The nearest discrete local minimum of an enumeration to an end.
#[derive(Debug, Clone, Serialize)]
pub struct NearestMinimum {
    /// Its rank among the enumeration's minima (1: the lowest).
    pub rank: usize,
    /// Its perimeter on the grid, m.
    pub perimeter: f64,
    /// Where the descent from it ends, m.
    pub settled_perimeter: f64,
    /// Flush or jammed at the grid's resolution.
    pub kind: MinimumKind,
    /// Distance (m) to the end in box 1's frame under box 1's symmetries: the largest over the
    /// other boxes of the centre distance plus the heading difference times the box's radius
    /// of gyration.
    pub distance_m: f64,
    /// The end's perimeter within [`AGREE_PERIMETER`] of the minimum's settled perimeter.
    pub agree: bool,
}

/// One end (the lasso's or the robots') against the prediction.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Hull perimeter at the end, m.
    pub perimeter: f64,
    /// Touching pairs (1-based) at the end, within [`TOUCH_M`].
    pub contacts: Vec<[usize; 2]>,
    /// Fastest box at the end, m/s.
    pub speed_end: f64,
    /// (end − predicted) / predicted perimeter, fraction.
    pub perimeter_error: f64,
    /// Same touching pairs and perimeters within [`AGREE_PERIMETER`].
    pub agree: bool,
    /// Perimeter where the descent from the end stops, m (`None`: the end's overlaps could
    /// not be resolved).
    pub relaxed_perimeter: Option<f64>,
    /// Touching pairs (1-based) of the relaxed end, within [`TOUCH_M`].
    pub relaxed_contacts: Vec<[usize; 2]>,
    /// (end − relaxed) / end perimeter: how far the end is from a local minimum, fraction.
    pub relax_drop: Option<f64>,
    /// Flush or jammed (the analysis' classification) of the relaxed end.
    pub relaxed_kind: Option<MinimumKind>,
    /// Largest overlap of the simulated end before relaxing, m.
    pub end_overlap_m: f64,
    /// The end is not at a local minimum: `relax_drop` above [`JAMMED_DROP`].
    pub jammed: bool,
    /// Why it disagrees (`None` when it agrees), the first that holds: `not at rest` (a box
    /// faster than [`REST_SPEED`]), `jammed`, `relaxes to the prediction` (the relaxed end
    /// agrees with the prediction), `other contacts, same perimeter` (within 2 %), `another
    /// minimum, lower` or `another minimum, higher` (a local minimum other than the
    /// prediction's, its perimeter more than 2 % below or above).
    pub cause: Option<String>,
    /// The nearest discrete minimum of the enumeration, when one ran.
    pub nearest_minimum: Option<NearestMinimum>,
}

/// Compares an end with the prediction (see the module docs).
pub fn compare(
    dims: &[BoxDims],
    end: &[Pose],
    speed_end: f64,
    prediction: &Prediction,
    minima: Option<&[LocalMinimum]>,
) -> Comparison {
    let perimeter = hull_perimeter(dims, end);
    let contacts = touching(dims, end, TOUCH_M);
    let perimeter_error = (perimeter - prediction.perimeter) / prediction.perimeter;
    let agree = contacts == prediction.contacts && perimeter_error.abs() <= AGREE_PERIMETER;
    let mut relaxed_start = end.to_vec();
    let end_overlap_m = resolve_overlaps(dims, &mut relaxed_start);
    let relaxed = settle(dims, &relaxed_start, &SettleOptions::default()).ok();
    let relaxed_perimeter = relaxed.as_ref().map(|s| s.final_state.perimeter);
    let relaxed_contacts = relaxed
        .as_ref()
        .map_or_else(Vec::new, |s| touching(dims, &s.final_poses, TOUCH_M));
    let relax_drop = relaxed_perimeter.map(|r| (perimeter - r) / perimeter);
    let jammed = relax_drop.is_some_and(|d| d > JAMMED_DROP);
    let cause = if agree {
        None
    } else if speed_end > REST_SPEED {
        Some("not at rest")
    } else if jammed {
        Some("jammed")
    } else if relaxed_contacts == prediction.contacts
        && relaxed_perimeter.is_some_and(|r| {
            (r - prediction.perimeter).abs() <= AGREE_PERIMETER * prediction.perimeter
        })
    {
        Some("relaxes to the prediction")
    } else if perimeter_error.abs() <= AGREE_PERIMETER {
        Some("other contacts, same perimeter")
    } else if perimeter < prediction.perimeter {
        Some("another minimum, lower")
    } else {
        Some("another minimum, higher")
    }
    .map(str::to_string);
    let nearest_minimum = minima.and_then(|m| {
        let probe = relaxed.as_ref().map_or(end, |s| &s.final_poses[..]);
        nearest(dims, probe, perimeter, m)
    });
    Comparison {
        perimeter,
        contacts,
        speed_end,
        perimeter_error,
        agree,
        relaxed_perimeter,
        relaxed_contacts,
        relax_drop,
        relaxed_kind: relaxed.map(|s| s.kind),
        end_overlap_m,
        jammed,
        cause,
        nearest_minimum,
    }
}

/// Poses in box 1's frame (box 1 at the origin, heading 0).
fn in_box1_frame(poses: &[Pose]) -> Vec<Pose> {
    let o = poses[0];
    let (s, c) = (-o.heading).sin_cos();
    poses
        .iter()
        .map(|p| {
            let d = p.position - o.position;
            Pose {
                position: DVec2::new(c * d.x - s * d.y, s * d.x + c * d.y),
                heading: p.heading - o.heading,
            }
        })
        .collect()
}

/// Heading difference of two rectangles (180°-periodic), radians in [0, π/2].
fn heading_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}

/// The enumeration's minimum nearest `end` under box 1's symmetries (identity, the half
/// turn, the reflections in its axes).
fn nearest(
    dims: &[BoxDims],
    end: &[Pose],
    end_perimeter: f64,
    minima: &[LocalMinimum],
) -> Option<NearestMinimum> {
    if end.is_empty() {
        return None;
    }
    let local = in_box1_frame(end);
    let images: [fn(&Pose) -> Pose; 4] = [
        |p| *p,
        |p| Pose {
            position: -p.position,
            heading: p.heading,
        },
        |p| Pose {
            position: DVec2::new(p.position.x, -p.position.y),
            heading: -p.heading,
        },
        |p| Pose {
            position: DVec2::new(-p.position.x, p.position.y),
            heading: -p.heading,
        },
    ];
    let mut best: Option<(usize, f64)> = None;
    for (rank, m) in minima.iter().enumerate() {
        for image in images {
            let d = local
                .iter()
                .zip(&m.poses)
                .zip(dims)
                .skip(1)
                .map(|((p, q), dim)| {
                    let p = image(p);
                    (p.position - DVec2::new(q.x, q.y)).length()
                        + heading_gap(p.heading, q.heading_deg.to_radians())
                            * dim.radius_of_gyration()
                })
                .fold(0.0, f64::max);
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((rank, d));
            }
        }
    }
    best.map(|(rank, d)| {
        let m = &minima[rank];
        NearestMinimum {
            rank: rank + 1,
            perimeter: m.perimeter,
            settled_perimeter: m.settled.perimeter,
            kind: m.kind,
            distance_m: d,
            agree: (end_perimeter - m.settled.perimeter).abs()
                <= AGREE_PERIMETER * m.settled.perimeter,
        }
    })
}
