//! Descent of the wrapping potential from a start arrangement: the paper's "simulation path"
//! (Figure 8), and the prediction the simulated binding is compared with.
//!
//! The rope pulls on the hull's corners: the gradient of the hull perimeter with respect to a
//! hull vertex v is the sum of the unit vectors from its two hull neighbours to v, so each
//! box on the hull feels the opposite of that at its corners, a force and a torque about its
//! centre. A step moves each free box by `h` times its force and turns it by `h` times its
//! torque over its squared radius of gyration (steepest descent in the metric of the box's
//! own inertia), then pushes overlapping boxes apart along their separating axis. A step is
//! kept only when the perimeter fell and no two boxes overlap; otherwise `h` is halved. The
//! descent ends when `h` falls below [`SettleOptions::min_step`] or the perimeter stops falling.

use crate::boxes::{hull_perimeter, BoxDims, PoseReport};
use crate::contact::{classify, ContactTolerance, MinimumKind};
use geom::{convex_hull_indices, cross, DVec2, Pose};
use serde::Serialize;

/// Why a settle was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettleError {
    /// The number of poses differs from the number of boxes.
    #[error("{poses} poses for {boxes} boxes")]
    CountMismatch {
        /// Boxes given.
        boxes: usize,
        /// Poses given.
        poses: usize,
    },
    /// Two boxes overlap at the start.
    #[error("boxes {a} and {b} overlap at the start by {depth:.3e} m")]
    Overlap {
        /// First box, 1-based.
        a: usize,
        /// Second box, 1-based.
        b: usize,
        /// Penetration depth, metres.
        depth: f64,
    },
    /// A box index in `fixed` does not exist.
    #[error("fixed box {0} does not exist")]
    NoSuchBox(usize),
}

/// Options of [`settle`].
#[derive(Debug, Clone)]
pub struct SettleOptions {
    /// Boxes held still (0-based). Box 1 alone by default: the potential is invariant under
    /// rigid motion of the whole group, so one box fixes the gauge.
    pub fixed: Vec<usize>,
    /// Most accepted steps.
    pub max_steps: usize,
    /// Initial and largest step, metres of corner motion per unit of force.
    pub max_step: f64,
    /// The descent has converged when the step falls below this, metres.
    pub min_step: f64,
    /// Most poses kept in the reported path (evenly thinned, first and last kept).
    pub max_path_points: usize,
}

impl Default for SettleOptions {
    fn default() -> Self {
        Self {
            fixed: vec![0],
            max_steps: 20_000,
            max_step: 0.02,
            min_step: 1e-10,
            max_path_points: 400,
        }
    }
}

/// One point of a settling path.
#[derive(Debug, Clone, Serialize)]
pub struct PathPoint {
    /// Accepted step number (0 = start).
    pub step: usize,
    /// Hull perimeter, metres.
    pub perimeter: f64,
    /// Poses of all boxes.
    pub poses: Vec<PoseReport>,
}

/// The result of a settle.
#[derive(Debug, Clone, Serialize)]
pub struct Settled {
    /// The path, perimeter never increasing along it.
    pub path: Vec<PathPoint>,
    /// The final arrangement.
    #[serde(rename = "final")]
    pub final_state: PathPoint,
    /// Flush or jammed, at [`settle_tolerance`].
    pub kind: MinimumKind,
    /// Accepted steps.
    pub steps: usize,
    /// True when the step size fell below the minimum (a local minimum), false when the step
    /// budget ran out first.
    pub converged: bool,
    /// The final poses, radians (not serialised; for callers).
    #[serde(skip)]
    pub final_poses: Vec<Pose>,
}

/// Tolerance for classifying a settled arrangement: gaps and edge misalignment (over a 1 m
/// edge) up to 1 mm, 2 mrad.
pub fn settle_tolerance() -> ContactTolerance {
    ContactTolerance {
        distance: 1e-3,
        angle: 2e-3,
    }
}

/// Largest overlap (m) tolerated between two boxes after a step.
const OVERLAP_TOL: f64 = 1e-9;

/// Descends the potential from `start` (see the module docs).
pub fn settle(
    boxes: &[BoxDims],
    start: &[Pose],
    options: &SettleOptions,
) -> Result<Settled, SettleError> {
    let n = boxes.len();
    if start.len() != n {
        return Err(SettleError::CountMismatch {
            boxes: n,
            poses: start.len(),
        });
    }
    if let Some(&f) = options.fixed.iter().find(|&&f| f >= n) {
        return Err(SettleError::NoSuchBox(f + 1));
    }
    if let Some((a, b, depth)) = worst_overlap(boxes, start) {
        if depth > OVERLAP_TOL {
            return Err(SettleError::Overlap {
                a: a + 1,
                b: b + 1,
                depth,
            });
        }
    }
    let free: Vec<bool> = (0..n).map(|i| !options.fixed.contains(&i)).collect();
    let mut poses = start.to_vec();
    let mut perimeter = hull_perimeter(boxes, &poses);
    let mut path = vec![point(0, perimeter, &poses)];
    let mut h = options.max_step;
    let mut steps = 0;
    let mut converged = false;
    while steps < options.max_steps {
        let (forces, torques) = hull_forces(boxes, &poses);
        let mut trial = poses.clone();
        for i in 0..n {
            if free[i] {
                trial[i].position += h * forces[i];
                trial[i].heading += h * torques[i] / boxes[i].radius_of_gyration().powi(2);
            }
        }
        separate(boxes, &mut trial, &free);
        let ok = worst_overlap(boxes, &trial).is_none_or(|(_, _, d)| d <= OVERLAP_TOL);
        let p = hull_perimeter(boxes, &trial);
        if ok && p < perimeter - 1e-14 * perimeter {
            poses = trial;
            perimeter = p;
            steps += 1;
            path.push(point(steps, perimeter, &poses));
            h = (h * 1.5).min(options.max_step);
        } else {
            h *= 0.5;
            if h < options.min_step {
                converged = true;
                break;
            }
        }
    }
    let final_state = point(steps, perimeter, &poses);
    Ok(Settled {
        path: thin(path, options.max_path_points),
        kind: classify(boxes, &poses, settle_tolerance()),
        final_state,
        steps,
        converged,
        final_poses: poses,
    })
}

fn point(step: usize, perimeter: f64, poses: &[Pose]) -> PathPoint {
    PathPoint {
        step,
        perimeter,
        poses: poses.iter().map(PoseReport::from).collect(),
    }
}

/// Keeps at most `max` points, evenly spaced, always the first and the last.
fn thin(path: Vec<PathPoint>, max: usize) -> Vec<PathPoint> {
    if path.len() <= max || max < 2 {
        return path;
    }
    let last = path.len() - 1;
    let keep: Vec<usize> = (0..max).map(|k| k * last / (max - 1)).collect();
    path.into_iter()
        .enumerate()
        .filter(|(i, _)| keep.binary_search(i).is_ok())
        .map(|(_, p)| p)
        .collect()
}

/// The rope's pull on each box: minus the perimeter gradient at its hull corners, as a force
/// (dimensionless: a sum of unit vectors) and a torque about the box centre (m).
pub fn hull_forces(boxes: &[BoxDims], poses: &[Pose]) -> (Vec<DVec2>, Vec<f64>) {
    let corners: Vec<DVec2> = boxes
        .iter()
        .zip(poses)
        .flat_map(|(b, p)| b.corners(p))
        .collect();
    let hull = convex_hull_indices(&corners);
    let mut forces = vec![DVec2::ZERO; boxes.len()];
    let mut torques = vec![0.0; boxes.len()];
    let m = hull.len();
    if m < 3 {
        return (forces, torques);
    }
    for k in 0..m {
        let v = corners[hull[k]];
        let u = corners[hull[(k + m - 1) % m]];
        let w = corners[hull[(k + 1) % m]];
        let grad = (v - u).normalize_or_zero() + (v - w).normalize_or_zero();
        let b = hull[k] / 4;
        forces[b] -= grad;
        torques[b] += cross(v - poses[b].position, -grad);
    }
    (forces, torques)
}

/// Pushes overlapping boxes apart (every box free) until no pair overlaps by more than the
/// settle's own tolerance (1e-9 m) or 64 sweeps have run; returns the deepest overlap found
/// before (m, 0 when none). A simulated end, whose boxes may sink into each other by a
/// fraction of a millimetre, is made a valid start of [`settle`] this way.
pub fn resolve_overlaps(boxes: &[BoxDims], poses: &mut [Pose]) -> f64 {
    let before = worst_overlap(boxes, poses).map_or(0.0, |w| w.2);
    let free = vec![true; boxes.len()];
    for _ in 0..4 {
        if worst_overlap(boxes, poses).is_none_or(|(_, _, d)| d <= OVERLAP_TOL) {
            break;
        }
        separate(boxes, poses, &free);
    }
    before
}

/// The deepest overlap of any pair, as (a, b, depth m), or None when no pair overlaps.
fn worst_overlap(boxes: &[BoxDims], poses: &[Pose]) -> Option<(usize, usize, f64)> {
    let corners: Vec<[DVec2; 4]> = boxes.iter().zip(poses).map(|(b, p)| b.corners(p)).collect();
    let mut worst: Option<(usize, usize, f64)> = None;
    for a in 0..boxes.len() {
        for b in a + 1..boxes.len() {
            let gap = crate::contact::sat_gap(&corners[a], &corners[b]);
            if gap < 0.0 && worst.is_none_or(|w| -gap > w.2) {
                worst = Some((a, b, -gap));
            }
        }
    }
    worst
}

/// Pushes overlapping pairs apart along their axis of least penetration (a few sweeps).
fn separate(boxes: &[BoxDims], poses: &mut [Pose], free: &[bool]) {
    for _ in 0..16 {
        let mut moved = false;
        for a in 0..boxes.len() {
            for b in a + 1..boxes.len() {
                let (ca, cb) = (boxes[a].corners(&poses[a]), boxes[b].corners(&poses[b]));
                let Some((normal, depth)) = penetration(&ca, &cb) else {
                    continue;
                };
                // Push a little past contact so that rounding leaves no overlap.
                let push = depth * (1.0 + 1e-9) + 1e-12;
                match (free[a], free[b]) {
                    (true, true) => {
                        poses[a].position -= 0.5 * push * normal;
                        poses[b].position += 0.5 * push * normal;
                    }
                    (false, true) => poses[b].position += push * normal,
                    (true, false) => poses[a].position -= push * normal,
                    (false, false) => continue,
                }
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
}

/// Separating-axis penetration of two convex polygons: the unit normal (pointing from `a`
/// towards `b`) and depth (m) of the least overlap, or None when they do not overlap.
fn penetration(a: &[DVec2], b: &[DVec2]) -> Option<(DVec2, f64)> {
    let mut best: Option<(DVec2, f64)> = None;
    for (p, q, sign) in [(a, b, 1.0), (b, a, -1.0)] {
        let n = p.len();
        for i in 0..n {
            let e = p[(i + 1) % n] - p[i];
            let normal = DVec2::new(e.y, -e.x).normalize();
            let gap = q
                .iter()
                .map(|&v| (v - p[i]).dot(normal))
                .fold(f64::INFINITY, f64::min);
            if gap >= 0.0 {
                return None;
            }
            if best.is_none_or(|(_, d)| -gap < d) {
                best = Some((sign * normal, -gap));
            }
        }
    }
    best
}
