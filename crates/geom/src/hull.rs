//! Convex hull by Andrew's monotone chain, and perimeters.
//!
//! Hulls are strictly convex (collinear points are dropped) and counter-clockwise, starting
//! at the lowest point (smallest y, then smallest x).

use crate::{orient, DVec2};

/// Indices of the points on the convex hull, counter-clockwise, strictly convex (points on a
/// hull edge are dropped; of coincident points the one with the smallest index is kept).
/// Fewer than three indices are returned when all points are collinear or coincident.
pub fn convex_hull_indices(points: &[DVec2]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    let mut out = Vec::with_capacity(points.len() + 1);
    convex_hull_indices_into(points, &mut order, &mut out);
    out
}

/// Allocation-free form of [`convex_hull_indices`]: `order` is scratch (resized to the
/// number of points), the hull is written to `out`.
pub fn convex_hull_indices_into(points: &[DVec2], order: &mut Vec<usize>, out: &mut Vec<usize>) {
    order.clear();
    order.extend(0..points.len());
    // Sort by x, then y, then index, so that the result is deterministic.
    order.sort_unstable_by(|&i, &j| {
        let (a, b) = (points[i], points[j]);
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(i.cmp(&j))
    });
    order.dedup_by(|j, i| points[*i] == points[*j]);
    out.clear();
    if order.len() < 3 {
        out.extend_from_slice(order);
        return;
    }
    // Lower hull, then upper hull; `<= 0` pops collinear points.
    for &i in order.iter() {
        while out.len() >= 2
            && orient(
                points[out[out.len() - 2]],
                points[out[out.len() - 1]],
                points[i],
            ) <= 0.0
        {
            out.pop();
        }
        out.push(i);
    }
    let lower_len = out.len() + 1;
    for &i in order.iter().rev().skip(1) {
        while out.len() >= lower_len
            && orient(
                points[out[out.len() - 2]],
                points[out[out.len() - 1]],
                points[i],
            ) <= 0.0
        {
            out.pop();
        }
        out.push(i);
    }
    out.pop(); // the first point again
               // Rotate so the hull starts at its lowest point.
    if let Some(k) = crate::lowest_index_by(out.len(), |k| points[out[k]]) {
        out.rotate_left(k);
    }
}

/// The convex hull of `points` as a counter-clockwise vertex list (see [`convex_hull_indices`]).
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    convex_hull_indices(points)
        .into_iter()
        .map(|i| points[i])
        .collect()
}

/// Perimeter of a closed polygon given by its vertices in order, in metres.
pub fn polygon_perimeter(vertices: &[DVec2]) -> f64 {
    let n = vertices.len();
    if n < 2 {
        return 0.0;
    }
    (0..n)
        .map(|i| vertices[i].distance(vertices[(i + 1) % n]))
        .sum()
}

/// Perimeter of the convex hull of `points`, in metres (twice the extent for collinear points).
pub fn hull_perimeter(points: &[DVec2]) -> f64 {
    polygon_perimeter(&convex_hull(points))
}
