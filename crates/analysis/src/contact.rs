//! Contacts between boxes of an arrangement, and the paper's two kinds of local minimum.
//!
//! A local minimum is *flush* when every box has an edge-edge contact with a neighbour and
//! the contact graph is connected, otherwise *jammed* (DESIGN.md).

use crate::boxes::BoxDims;
use geom::{cross, DVec2, Pose};
use serde::Serialize;

/// How close two boxes must be to count as touching, and edges as parallel.
#[derive(Debug, Clone, Copy)]
pub struct ContactTolerance {
    /// Largest gap (m) between two bodies that still counts as contact; also the largest
    /// distance between two edge lines for an edge-edge contact.
    pub distance: f64,
    /// Largest angle (rad) between two edges (anti-parallel) for an edge-edge contact.
    pub angle: f64,
}

/// The kind of a local minimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MinimumKind {
    /// Every box has an edge-edge contact with a neighbour and the contact graph is connected.
    Flush,
    /// Otherwise: some box is held only at vertices, or the group is not connected.
    Jammed,
}

/// A contact between boxes `a` and `b` (0-based indices).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    /// First box, 0-based.
    pub a: usize,
    /// Second box, 0-based.
    pub b: usize,
    /// True when an edge of each lies along the other over a positive length.
    pub edge_edge: bool,
    /// Length (m) of the shared edge segment (0 for a vertex contact).
    pub overlap: f64,
}

/// Gap (m) between two convex polygons by the separating-axis test: positive when apart (a
/// lower bound on their distance), negative when overlapping (minus the penetration depth).
pub fn sat_gap(a: &[DVec2], b: &[DVec2]) -> f64 {
    fn one_way(a: &[DVec2], b: &[DVec2]) -> f64 {
        let n = a.len();
        let mut best = f64::NEG_INFINITY;
        for i in 0..n {
            let p = a[i];
            let e = a[(i + 1) % n] - p;
            let len = e.length();
            // Outward normal of a CCW polygon is to the right of the edge.
            let gap = b
                .iter()
                .map(|&q| -cross(e, q - p) / len)
                .fold(f64::INFINITY, f64::min);
            best = best.max(gap);
        }
        best
    }
    one_way(a, b).max(one_way(b, a))
}

/// The contacts of an arrangement at the given tolerance.
pub fn contacts(boxes: &[BoxDims], poses: &[Pose], tol: ContactTolerance) -> Vec<Contact> {
    let corners: Vec<[DVec2; 4]> = boxes.iter().zip(poses).map(|(b, p)| b.corners(p)).collect();
    let mut out = Vec::new();
    for a in 0..boxes.len() {
        for b in a + 1..boxes.len() {
            if sat_gap(&corners[a], &corners[b]) > tol.distance {
                continue;
            }
            let overlap = edge_overlap(&corners[a], &corners[b], tol);
            out.push(Contact {
                a,
                b,
                edge_edge: overlap > tol.distance,
                overlap,
            });
        }
    }
    out
}

/// The longest overlap (m) of an anti-parallel pair of edges within tolerance.
fn edge_overlap(a: &[DVec2; 4], b: &[DVec2; 4], tol: ContactTolerance) -> f64 {
    let mut best = 0.0f64;
    for i in 0..4 {
        let (p0, p1) = (a[i], a[(i + 1) % 4]);
        let ea = p1 - p0;
        let la = ea.length();
        let ua = ea / la;
        for j in 0..4 {
            let (q0, q1) = (b[j], b[(j + 1) % 4]);
            let ub = (q1 - q0).normalize();
            // Touching edges of two CCW polygons run in opposite directions.
            if ua.dot(ub) > -(tol.angle.cos()) {
                continue;
            }
            let normal = DVec2::new(ua.y, -ua.x); // outward normal of a
            let d0 = (q0 - p0).dot(normal);
            let d1 = (q1 - p0).dot(normal);
            if d0.abs() > tol.distance || d1.abs() > tol.distance {
                continue;
            }
            let s0 = (q0 - p0).dot(ua);
            let s1 = (q1 - p0).dot(ua);
            let (lo, hi) = (s0.min(s1).max(0.0), s0.max(s1).min(la));
            best = best.max(hi - lo);
        }
    }
    best
}

/// Classifies an arrangement as flush or jammed (see the module docs).
pub fn classify(boxes: &[BoxDims], poses: &[Pose], tol: ContactTolerance) -> MinimumKind {
    let n = boxes.len();
    if n <= 1 {
        return MinimumKind::Flush;
    }
    let cs = contacts(boxes, poses, tol);
    let mut has_edge = vec![false; n];
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for c in &cs {
        if c.edge_edge {
            has_edge[c.a] = true;
            has_edge[c.b] = true;
        }
        let (ra, rb) = (find(&mut parent, c.a), find(&mut parent, c.b));
        parent[ra] = rb;
    }
    let root = find(&mut parent, 0);
    let connected = (0..n).all(|i| find(&mut parent, i) == root);
    if connected && has_edge.iter().all(|&e| e) {
        MinimumKind::Flush
    } else {
        MinimumKind::Jammed
    }
}
