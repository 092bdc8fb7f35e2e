//! Two-dimensional slices of the three-box potential (paper Figures 6-8): box 1 at the
//! origin, box 2 fixed, box 3 over every orientation θ3 and every position p3 along the outer
//! boundary of the union of the obstacles of boxes 1 and 2 (arc length in metres from the
//! boundary's lowest vertex, DESIGN.md's walk).

use crate::boxes::{hull_perimeter, BoxDims};
use crate::enumerate::bridge_hull::BridgeHull;
use geom::union::{outer_boundary_into, UnionScratch};
use geom::{cspace_obstacle, ClosedBoundary, GeomError, Pose};
use serde::Serialize;

/// Why a slice was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SliceError {
    /// Not three boxes.
    #[error("a slice needs exactly 3 boxes, got {0}")]
    NotThreeBoxes(usize),
    /// Box 2 overlaps box 1.
    #[error("box 2 overlaps box 1 by {0:.3e} m")]
    Overlap(f64),
    /// A geometric construction failed.
    #[error("geometry: {0}")]
    Geometry(#[from] GeomError),
}

/// The potential over (θ3, p3).
#[derive(Debug, Clone, Serialize)]
pub struct Slice {
    /// θ3 of each row, degrees.
    pub theta3_deg: Vec<f64>,
    /// Boundary length (m) of each row.
    pub lengths: Vec<f64>,
    /// Arc-length step (m) of each row: length / samples.
    pub steps: Vec<f64>,
    /// Hull perimeter (m) at each sample of each row.
    pub perimeter: Vec<Vec<f64>>,
    /// Arc length (m) of each row's point straight below box 1's centre ([`below_origin`]):
    /// where the figures start p3, so that p3 = 0 moves continuously with θ3. (The walk's
    /// own start, the boundary's lowest vertex, jumps along the bottom edge where an edge of
    /// box 3 turns horizontal, at θ3 = 90° for rectangles: measured from it, the rows above
    /// and below 90° are shifted against each other, a seam in the heat map that is not in
    /// the potential.)
    pub below_m: Vec<f64>,
    /// Smallest perimeter in the slice, metres, and where: (θ3 deg, p3 m).
    pub min: (f64, f64, f64),
}

/// The outer boundary for box 3 at heading `theta3` (rad) around boxes 1 (origin) and 2.
pub fn boundary(boxes: &[BoxDims], box2: &Pose, theta3: f64) -> Result<ClosedBoundary, SliceError> {
    if boxes.len() != 3 {
        return Err(SliceError::NotThreeBoxes(boxes.len()));
    }
    let moving = boxes[2].polygon().transformed(&Pose::new(0.0, 0.0, theta3));
    let o1 = cspace_obstacle(&boxes[0].polygon(), &moving);
    let o2 = cspace_obstacle(&boxes[1].polygon().transformed(box2), &moving);
    let mut out = Vec::new();
    outer_boundary_into(
        &[o1.vertices(), o2.vertices()],
        &mut UnionScratch::default(),
        &mut out,
    )?;
    Ok(ClosedBoundary::new(&out)?)
}

fn check(boxes: &[BoxDims], box2: &Pose) -> Result<(), SliceError> {
    if boxes.len() != 3 {
        return Err(SliceError::NotThreeBoxes(boxes.len()));
    }
    let gap = crate::contact::sat_gap(&boxes[0].corners(&Pose::default()), &boxes[1].corners(box2));
    if gap < -1e-9 {
        return Err(SliceError::Overlap(-gap));
    }
    Ok(())
}

/// The slice at orientation step `dtheta` (rad) and resolution `res` (m).
pub fn slice(boxes: &[BoxDims], box2: &Pose, dtheta: f64, res: f64) -> Result<Slice, SliceError> {
    check(boxes, box2)?;
    let mut hull = BridgeHull::default();
    let mut corners = boxes[0].corners(&Pose::default()).to_vec();
    corners.extend(boxes[1].corners(box2));
    hull.set_fixed(&geom::convex_hull(&corners));
    let mut out = Slice {
        theta3_deg: Vec::new(),
        lengths: Vec::new(),
        steps: Vec::new(),
        perimeter: Vec::new(),
        below_m: Vec::new(),
        min: (f64::INFINITY, 0.0, 0.0),
    };
    let mut j = 0;
    while (j as f64) * dtheta < std::f64::consts::PI - 1e-12 {
        let theta = j as f64 * dtheta;
        let b = boundary(boxes, box2, theta)?;
        hull.set_moving(&boxes[2].corners(&Pose::new(0.0, 0.0, theta)));
        let n = b.sample_count(res);
        let step = b.length() / n as f64;
        let mut row = Vec::with_capacity(n);
        for run in b.segment_runs(res) {
            hull.perimeters_on_segment(
                run.start,
                run.dir,
                run.s0,
                run.first,
                run.end,
                b.length(),
                n,
                &mut row,
            );
        }
        for (i, &v) in row.iter().enumerate() {
            if v < out.min.0 {
                out.min = (v, theta.to_degrees(), i as f64 * step);
            }
        }
        out.theta3_deg.push(theta.to_degrees());
        out.lengths.push(b.length());
        out.below_m.push(below_origin(&b));
        out.steps.push(step);
        out.perimeter.push(row);
        j += 1;
    }
    Ok(out)
}

/// The perimeter along the whole boundary for one θ3 (rad): (p3 m, perimeter m) pairs.
pub fn profile(
    boxes: &[BoxDims],
    box2: &Pose,
    theta3: f64,
    res: f64,
) -> Result<Vec<(f64, f64)>, SliceError> {
    check(boxes, box2)?;
    let b = boundary(boxes, box2, theta3)?;
    let n = b.sample_count(res);
    Ok(b.samples(res)
        .enumerate()
        .map(|(i, c)| {
            let poses = [
                Pose::default(),
                *box2,
                Pose {
                    position: c,
                    heading: theta3,
                },
            ];
            (
                i as f64 * b.length() / n as f64,
                hull_perimeter(boxes, &poses),
            )
        })
        .collect())
}

/// The arc length (m, along the walk from the lowest vertex) of the boundary point straight
/// below box 1's centre: the lowest crossing of the vertical line x = 0 below the origin
/// (the boundary encloses box 1's obstacle, which holds the origin, so there is one; 0 if
/// the boundary is degenerate). It moves continuously with θ3, unlike the walk's start.
pub fn below_origin(b: &ClosedBoundary) -> f64 {
    let pts = b.points();
    let n = pts.len();
    let mut best: Option<geom::DVec2> = None;
    for i in 0..n {
        let (p, q) = (pts[i], pts[(i + 1) % n]);
        if (p.x <= 0.0) == (q.x <= 0.0) {
            continue;
        }
        let t = -p.x / (q.x - p.x);
        let y = p.y + t * (q.y - p.y);
        if y < 0.0 && best.is_none_or(|c| y < c.y) {
            best = Some(geom::DVec2::new(0.0, y));
        }
    }
    best.map_or(0.0, |c| b.project(c).0)
}

/// `s` (m, along the walk from the lowest vertex) measured instead from `below` (m, see
/// [`below_origin`]) on a boundary of `length` (m), in `[0, length)`.
pub fn from_below(s: f64, below: f64, length: f64) -> f64 {
    if length > 0.0 {
        (s - below).rem_euclid(length)
    } else {
        0.0
    }
}

/// [`below_origin`] of the boundary for box 3 at heading `theta3` (rad), and that
/// boundary's length (m).
pub fn below_origin_at(
    boxes: &[BoxDims],
    box2: &Pose,
    theta3: f64,
) -> Result<(f64, f64), SliceError> {
    let b = boundary(boxes, box2, theta3.rem_euclid(std::f64::consts::PI))?;
    Ok((below_origin(&b), b.length()))
}

/// Box 2's pose from its slice coordinates: heading θ2 (rad) and arc length p2 (m) along
/// box 1's obstacle boundary for box 2 at θ2.
pub fn box2_pose(boxes: &[BoxDims], theta2: f64, p2: f64) -> Result<Pose, SliceError> {
    if boxes.len() != 3 {
        return Err(SliceError::NotThreeBoxes(boxes.len()));
    }
    let moving = boxes[1].polygon().transformed(&Pose::new(0.0, 0.0, theta2));
    let o = cspace_obstacle(&boxes[0].polygon(), &moving);
    let b = ClosedBoundary::new(o.vertices())?;
    Ok(Pose {
        position: b.point_at(p2),
        heading: theta2,
    })
}

/// Where box 3's pose falls on the slice: (θ3 in degrees folded to [0, 180), p3 m), with p3
/// the arc length of the boundary point nearest its centre, and that distance (m: 0 in contact).
pub fn project(boxes: &[BoxDims], box2: &Pose, box3: &Pose) -> Result<(f64, f64, f64), SliceError> {
    let theta = box3.heading.rem_euclid(std::f64::consts::PI);
    let b = boundary(boxes, box2, theta)?;
    let (s, d) = b.project(box3.position);
    Ok((theta.to_degrees(), s, d))
}
