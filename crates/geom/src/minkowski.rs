//! Minkowski sums of convex polygons and configuration-space obstacles.

use crate::{cross, ConvexPolygon, DVec2};

/// Minkowski sum of two convex counter-clockwise polygons, by merging their edge sequences
/// in angular order (O(n + m)). Written into `out`, counter-clockwise from the lowest vertex;
/// parallel edges are merged into one.
pub fn minkowski_sum_into(a: &[DVec2], b: &[DVec2], out: &mut Vec<DVec2>) {
    out.clear();
    let (n, m) = (a.len(), b.len());
    // The exact lowest vertex (no tie tolerance): the edge angles must start in [0, π).
    let ia = exact_lowest(a);
    let ib = exact_lowest(b);
    let (mut i, mut j) = (0usize, 0usize);
    // Both walks start at the lowest vertex, where the edge angle sequence starts at the
    // smallest angle in [0, 2π); merging by cross product keeps angular order.
    while i < n || j < m {
        let p = a[(ia + i) % n] + b[(ib + j) % m];
        push_strict(out, p);
        let ea = a[(ia + i + 1) % n] - a[(ia + i) % n];
        let eb = b[(ib + j + 1) % m] - b[(ib + j) % m];
        let c = cross(ea, eb);
        if j >= m || (i < n && c > 0.0) {
            i += 1;
        } else if i >= n || c < 0.0 {
            j += 1;
        } else {
            i += 1;
            j += 1;
        }
    }
    // Drop a closing duplicate or a collinear point at the seam.
    while out.len() >= 2 && out[0].distance_squared(out[out.len() - 1]) == 0.0 {
        out.pop();
    }
    remove_collinear(out);
}

fn exact_lowest(p: &[DVec2]) -> usize {
    (0..p.len())
        .min_by(|&i, &j| p[i].y.total_cmp(&p[j].y).then(p[i].x.total_cmp(&p[j].x)))
        .unwrap_or(0)
}

fn push_strict(out: &mut Vec<DVec2>, p: DVec2) {
    if out.last() != Some(&p) {
        out.push(p);
    }
}

/// Removes vertices that lie on the segment between their neighbours (cyclically).
fn remove_collinear(out: &mut Vec<DVec2>) {
    let mut k = 0;
    while out.len() > 3 && k < out.len() {
        let n = out.len();
        let (p, q, r) = (out[(k + n - 1) % n], out[k], out[(k + 1) % n]);
        let scale = (r - p).length_squared();
        if crate::orient(p, q, r).abs() <= 1e-13 * scale {
            out.remove(k);
        } else {
            k += 1;
        }
    }
}

/// Minkowski sum of two convex polygons.
pub fn minkowski_sum(a: &ConvexPolygon, b: &ConvexPolygon) -> ConvexPolygon {
    let mut out = Vec::with_capacity(a.len() + b.len());
    minkowski_sum_into(a.vertices(), b.vertices(), &mut out);
    ConvexPolygon::new(out).expect("the Minkowski sum of convex polygons is convex")
}

/// The configuration-space obstacle of a placed body `placed` for a moving body `moving`
/// (given in its own frame, about its reference point): `placed ⊕ (−moving)`. Its boundary
/// is the set of reference-point positions at which the two touch; its interior, where
/// they overlap.
pub fn cspace_obstacle(placed: &ConvexPolygon, moving: &ConvexPolygon) -> ConvexPolygon {
    minkowski_sum(placed, &moving.negated())
}
