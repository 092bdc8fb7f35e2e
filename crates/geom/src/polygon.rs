//! Validated convex polygons, rectangles and rigid poses.

use crate::{cross, orient, DVec2, GeomError};
use serde::{Deserialize, Serialize};

/// A rigid pose in the plane: position in metres, heading in radians (counter-clockwise
/// from +x).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position of the body's reference point (a box's centre), metres.
    pub position: DVec2,
    /// Heading, radians, counter-clockwise from the world's +x axis.
    pub heading: f64,
}

impl Pose {
    /// A pose from position (metres) and heading (radians).
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Self {
            position: DVec2::new(x, y),
            heading,
        }
    }

    /// Maps a point from the body frame into the world frame.
    #[inline]
    pub fn apply(&self, local: DVec2) -> DVec2 {
        self.position + DVec2::from_angle(self.heading).rotate(local)
    }
}

/// A convex polygon: at least three vertices, counter-clockwise, strictly convex, finite.
/// The only ways in are the validating constructors, so a `ConvexPolygon` is always valid.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<DVec2>,
}

impl ConvexPolygon {
    /// Validates counter-clockwise, strictly convex vertices.
    pub fn new(vertices: Vec<DVec2>) -> Result<Self, GeomError> {
        if vertices.iter().any(|v| !v.is_finite()) {
            return Err(GeomError::NonFinite);
        }
        let n = vertices.len();
        if n < 3 {
            return Err(GeomError::Degenerate(format!("{n} vertices")));
        }
        let scale = vertices
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs().max_element()))
            .max(1e-300);
        for i in 0..n {
            let turn = orient(vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
            if turn <= 1e-14 * scale * scale {
                return Err(GeomError::NotConvex(format!(
                    "turn at vertex {} is {turn:e}",
                    (i + 1) % n
                )));
            }
        }
        // Strict convexity at every vertex does not rule out a polygon that winds twice.
        let winding: f64 = (0..n)
            .map(|i| {
                let a = vertices[(i + 1) % n] - vertices[i];
                let b = vertices[(i + 2) % n] - vertices[(i + 1) % n];
                cross(a, b).atan2(a.dot(b))
            })
            .sum();
        if (winding - std::f64::consts::TAU).abs() > 1e-6 {
            return Err(GeomError::NotConvex(format!(
                "total turning {winding} rad, not 2π"
            )));
        }
        Ok(Self { vertices })
    }

    /// The convex hull of arbitrary points, as a polygon.
    pub fn hull_of(points: &[DVec2]) -> Result<Self, GeomError> {
        if points.iter().any(|v| !v.is_finite()) {
            return Err(GeomError::NonFinite);
        }
        Self::new(crate::convex_hull(points))
    }

    /// A rectangle centred at the origin with `length` (m) along x and `width` (m) along y,
    /// vertices counter-clockwise from (−L/2, −W/2).
    pub fn rectangle(length: f64, width: f64) -> Result<Self, GeomError> {
        if !(length.is_finite() && width.is_finite()) {
            return Err(GeomError::NonFinite);
        }
        if length <= 0.0 || width <= 0.0 {
            return Err(GeomError::Degenerate(format!(
                "rectangle {length} x {width} m"
            )));
        }
        let (hl, hw) = (0.5 * length, 0.5 * width);
        Self::new(vec![
            DVec2::new(-hl, -hw),
            DVec2::new(hl, -hw),
            DVec2::new(hl, hw),
            DVec2::new(-hl, hw),
        ])
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a valid polygon has at least three vertices.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Perimeter, metres.
    pub fn perimeter(&self) -> f64 {
        crate::polygon_perimeter(&self.vertices)
    }

    /// Area, square metres.
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        0.5 * (0..n)
            .map(|i| cross(self.vertices[i], self.vertices[(i + 1) % n]))
            .sum::<f64>()
    }

    /// Centroid of the area, metres.
    pub fn centroid(&self) -> DVec2 {
        let n = self.vertices.len();
        let mut c = DVec2::ZERO;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            c += (a + b) * cross(a, b);
        }
        c / (6.0 * self.area())
    }

    /// The polygon moved by a rigid pose (rotation about the origin, then translation).
    pub fn transformed(&self, pose: &Pose) -> Self {
        Self {
            vertices: self.vertices.iter().map(|&v| pose.apply(v)).collect(),
        }
    }

    /// The polygon reflected through the origin (−P), still counter-clockwise.
    pub fn negated(&self) -> Self {
        Self {
            vertices: self.vertices.iter().map(|&v| -v).collect(),
        }
    }

    /// Signed distance-like depth of `p` (m): the smallest signed distance from `p` to an
    /// edge line, positive inside. Zero on the boundary, negative outside (near the boundary
    /// it is the distance; far outside it underestimates it).
    pub fn depth(&self, p: DVec2) -> f64 {
        polygon_depth(&self.vertices, p)
    }
}

/// [`ConvexPolygon::depth`] for a raw counter-clockwise vertex slice.
pub fn polygon_depth(vertices: &[DVec2], p: DVec2) -> f64 {
    let n = vertices.len();
    let mut d = f64::INFINITY;
    for i in 0..n {
        let a = vertices[i];
        let e = vertices[(i + 1) % n] - a;
        d = d.min(cross(e, p - a) / e.length());
    }
    d
}

/// Gap between two convex polygons (vertices in order, either turn), m: their Euclidean
/// distance when apart, minus the penetration depth along the best separating axis when
/// they overlap.
pub fn convex_gap(a: &[DVec2], b: &[DVec2]) -> f64 {
    fn axis_gap(a: &[DVec2], b: &[DVec2]) -> f64 {
        let n = a.len();
        let centroid = a.iter().copied().sum::<DVec2>() / n as f64;
        let mut best = f64::NEG_INFINITY;
        for i in 0..n {
            let (p, q) = (a[i], a[(i + 1) % n]);
            let e = q - p;
            if e.length_squared() == 0.0 {
                continue;
            }
            let mut nrm = DVec2::new(e.y, -e.x).normalize();
            if nrm.dot(centroid - p) > 0.0 {
                nrm = -nrm;
            }
            let gap = b
                .iter()
                .map(|&v| nrm.dot(v - p))
                .fold(f64::INFINITY, f64::min);
            best = best.max(gap);
        }
        best
    }
    let sat = if a.len() >= 3 && b.len() >= 3 {
        axis_gap(a, b).max(axis_gap(b, a))
    } else {
        0.0
    };
    if sat < 0.0 {
        return sat;
    }
    let point_segment = |p: DVec2, s: DVec2, t: DVec2| {
        let st = t - s;
        let u = if st.length_squared() > 0.0 {
            ((p - s).dot(st) / st.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        p.distance(s + st * u)
    };
    let one_way = |a: &[DVec2], b: &[DVec2]| {
        let n = b.len();
        a.iter()
            .flat_map(|&p| (0..n).map(move |k| point_segment(p, b[k], b[(k + 1) % n])))
            .fold(f64::INFINITY, f64::min)
    };
    one_way(a, b).min(one_way(b, a))
}
