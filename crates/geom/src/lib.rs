//! Planar computational geometry for cordon.
//!
//! Everything here is in metres and radians, in a right-handed frame (x right, y up, angles
//! counter-clockwise from +x). Polygons are stored counter-clockwise.
//!
//! The modules, in the order the wrapping analysis uses them:
//! - [`hull`]: convex hull (Andrew's monotone chain) and its perimeter;
//! - [`polygon`]: validated convex polygons, rectangles, rigid poses;
//! - [`minkowski`]: Minkowski sums of convex polygons and configuration-space obstacles;
//! - [`union`]: the outer boundary of a union of convex polygons;
//! - [`boundary`]: closed polylines and the arc-length sampling rule of `DESIGN.md`.
//!
//! The hot loops of `analysis` call the `*_into` variants, which write into caller-owned
//! buffers so that a loop that reuses its buffers does not allocate once they have grown.

#![warn(missing_docs)]

pub mod boundary;
pub mod hull;
pub mod minkowski;
pub mod polygon;
pub mod union;

pub use boundary::ClosedBoundary;
pub use glam::DVec2;
pub use hull::{convex_hull, convex_hull_indices, hull_perimeter, polygon_perimeter};
pub use minkowski::{cspace_obstacle, minkowski_sum};
pub use polygon::{ConvexPolygon, Pose};
pub use union::{outer_boundary, UnionScratch};

/// Why a geometric construction failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeomError {
    /// Fewer than three points that are not all on one line.
    #[error("degenerate polygon: {0}")]
    Degenerate(String),
    /// A coordinate is NaN or infinite.
    #[error("non-finite coordinate")]
    NonFinite,
    /// The polygon is not convex or not counter-clockwise.
    #[error("not a convex counter-clockwise polygon: {0}")]
    NotConvex(String),
    /// The boundary pieces of a union did not close into a loop.
    #[error("union boundary did not close: {0}")]
    OpenBoundary(String),
}

/// z-component of the cross product of `a` and `b` (twice the signed area they span).
#[inline(always)]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Orientation of `c` relative to the directed line `a → b`: positive when `c` is on the left.
#[inline(always)]
pub fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    cross(b - a, c - a)
}

/// The lowest point of a set: smallest y, ties within `1e-9` m broken by smallest x.
/// This is the start of every boundary walk (DESIGN.md's sampling rule).
pub fn lowest_point_index(points: &[DVec2]) -> Option<usize> {
    lowest_index_by(points.len(), |i| points[i])
}

/// [`lowest_point_index`] over `len` points given by `point(i)`.
pub fn lowest_index_by(len: usize, point: impl Fn(usize) -> DVec2) -> Option<usize> {
    /// Ties in y closer than this (metres) are broken by x.
    const TIE: f64 = 1e-9;
    let mut best: Option<(usize, DVec2)> = None;
    for i in 0..len {
        let p = point(i);
        match best {
            None => best = Some((i, p)),
            Some((_, q)) => {
                if p.y < q.y - TIE || ((p.y - q.y).abs() <= TIE && p.x < q.x) {
                    best = Some((i, p));
                }
            }
        }
    }
    best.map(|(i, _)| i)
}
