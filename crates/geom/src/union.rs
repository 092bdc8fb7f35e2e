//! The outer boundary of a union of convex polygons.
//!
//! Each polygon edge is clipped against every other polygon (Cyrus–Beck); the parts of edges
//! not inside another polygon are the union's boundary pieces, which are then chained end to
//! start into loops. The loop through the union's lowest point is the outer boundary; the
//! others bound holes and are dropped.
//!
//! Degenerate contact is common here (flush boxes give collinear obstacle edges), so ties are
//! decided symbolically: an edge lying on another polygon's edge line and facing the same way
//! is kept by the polygon with the smaller index only; one facing the other way (two polygons
//! touching along a segment) is a crack inside the union and is dropped from both.

use crate::{cross, DVec2, GeomError};

/// Distance (m, relative to the scene's size) within which a point counts as on an edge line.
const ON_LINE: f64 = 1e-10;
/// Distance (m, relative) within which a piece's end and the next piece's start are the same point.
const JOIN: f64 = 1e-7;

#[derive(Debug, Clone, Copy)]
struct Piece {
    start: DVec2,
    end: DVec2,
}

/// Reusable buffers for [`outer_boundary_into`].
#[derive(Debug, Default, Clone)]
pub struct UnionScratch {
    pieces: Vec<Piece>,
    used: Vec<bool>,
    covered: Vec<(f64, f64)>,
}

/// The outer boundary of the union of convex counter-clockwise polygons, counter-clockwise,
/// starting at the union's lowest point (smallest y, ties within 1e-9 m by smallest x).
pub fn outer_boundary(polygons: &[&[DVec2]]) -> Result<Vec<DVec2>, GeomError> {
    let mut out = Vec::new();
    outer_boundary_into(polygons, &mut UnionScratch::default(), &mut out)?;
    Ok(out)
}

/// Allocation-free form of [`outer_boundary`] once `scratch` and `out` have grown.
pub fn outer_boundary_into(
    polygons: &[&[DVec2]],
    scratch: &mut UnionScratch,
    out: &mut Vec<DVec2>,
) -> Result<(), GeomError> {
    out.clear();
    let scale = polygons
        .iter()
        .flat_map(|p| p.iter())
        .fold(1.0f64, |m, v| m.max(v.abs().max_element()));
    let on_line = ON_LINE * scale;
    scratch.pieces.clear();
    for (i, poly) in polygons.iter().enumerate() {
        let n = poly.len();
        for e in 0..n {
            let (p0, p1) = (poly[e], poly[(e + 1) % n]);
            scratch.covered.clear();
            for (j, other) in polygons.iter().enumerate() {
                if j != i {
                    if let Some(iv) = clip_inside(p0, p1, other, j < i, on_line) {
                        scratch.covered.push(iv);
                    }
                }
            }
            push_uncovered(p0, p1, &mut scratch.covered, &mut scratch.pieces, scale);
        }
    }
    chain_outer_loop(scratch, out, scale)
}

/// The parameter interval (t0, t1) ⊂ [0, 1] of segment p0→p1 that lies inside convex
/// polygon `q`, or None. `q_owns_ties`: when the segment lies on one of q's edge lines and
/// both face the same way, q keeps that boundary and the segment counts as covered.
fn clip_inside(
    p0: DVec2,
    p1: DVec2,
    q: &[DVec2],
    q_owns_ties: bool,
    on_line: f64,
) -> Option<(f64, f64)> {
    let d = p1 - p0;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let m = q.len();
    for k in 0..m {
        let a = q[k];
        let edge = q[(k + 1) % m] - a;
        let len = edge.length();
        // Signed distances of the segment's ends from q's edge line, positive inside q.
        let f0 = cross(edge, p0 - a) / len;
        let f1 = cross(edge, p1 - a) / len;
        if f0.abs() <= on_line && f1.abs() <= on_line {
            let same_facing = edge.dot(d) > 0.0;
            if same_facing && !q_owns_ties {
                return None;
            }
            continue; // on the line: covered where the other edges allow
        }
        if f0 <= 0.0 && f1 <= 0.0 {
            return None;
        }
        if f0 < 0.0 {
            t0 = t0.max(f0 / (f0 - f1));
        } else if f1 < 0.0 {
            t1 = t1.min(f0 / (f0 - f1));
        }
        if t1 <= t0 {
            return None;
        }
    }
    Some((t0, t1))
}

/// Pushes the parts of p0→p1 outside every covered interval as pieces.
fn push_uncovered(
    p0: DVec2,
    p1: DVec2,
    covered: &mut [(f64, f64)],
    pieces: &mut Vec<Piece>,
    scale: f64,
) {
    covered.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let len = p0.distance(p1);
    let min_t = 1e-12 * scale / len.max(1e-300);
    let mut t = 0.0;
    let mut emit = |a: f64, b: f64| {
        if b - a > min_t {
            pieces.push(Piece {
                start: p0.lerp(p1, a),
                end: p0.lerp(p1, b),
            });
        }
    };
    for &(a, b) in covered.iter() {
        if a > t {
            emit(t, a);
        }
        t = t.max(b);
    }
    if t < 1.0 {
        emit(t, 1.0);
    }
}

/// Chains pieces end to start, beginning with the piece that starts at the lowest point, and
/// writes that loop's vertices.
fn chain_outer_loop(
    scratch: &mut UnionScratch,
    out: &mut Vec<DVec2>,
    scale: f64,
) -> Result<(), GeomError> {
    let pieces = &scratch.pieces;
    let first = crate::lowest_index_by(pieces.len(), |k| pieces[k].start)
        .ok_or_else(|| GeomError::OpenBoundary("no boundary pieces".into()))?;
    scratch.used.clear();
    scratch.used.resize(pieces.len(), false);
    scratch.used[first] = true;
    out.push(pieces[first].start);
    let join = JOIN * scale;
    let mut current = first;
    for _ in 0..pieces.len() {
        let end = pieces[current].end;
        let closes = end.distance(pieces[first].start);
        let mut best: Option<(usize, f64)> = None;
        for (k, p) in pieces.iter().enumerate() {
            if !scratch.used[k] {
                let d = end.distance(p.start);
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((k, d));
                }
            }
        }
        match best {
            Some((k, d)) if d < closes && d <= join => {
                scratch.used[k] = true;
                out.push(pieces[k].start);
                current = k;
            }
            _ if closes <= join => {
                drop_collinear(out, scale);
                return Ok(());
            }
            _ => {
                return Err(GeomError::OpenBoundary(format!(
                    "a piece ends at ({}, {}) with no piece starting there",
                    end.x, end.y
                )))
            }
        }
    }
    Err(GeomError::OpenBoundary(
        "chain did not return to its start".into(),
    ))
}

/// Removes vertices that are on the straight line between their neighbours (cyclically),
/// except the first, which is the walk's documented start.
fn drop_collinear(out: &mut Vec<DVec2>, scale: f64) {
    let mut w = 1;
    for r in 1..out.len() {
        let p = out[w - 1];
        let q = out[r];
        let next = if r + 1 < out.len() {
            out[r + 1]
        } else {
            out[0]
        };
        let keep = crate::orient(p, q, next).abs() > 1e-12 * scale * (next - p).length();
        if keep {
            out[w] = q;
            w += 1;
        }
    }
    out.truncate(w);
}
