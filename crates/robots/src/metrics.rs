//! Measurements of the world for a skill's success (never given to controllers).

use physics::{BodyId, DVec2, Shape, World};

/// The first loop of a polyline: for the first pair of non-adjacent segments i < j that
/// cross (in order of j, then i), the crossing point followed by nodes i+1..=j. `None`
/// when the polyline does not cross itself.
pub fn first_loop(nodes: &[DVec2]) -> Option<Vec<DVec2>> {
    let n = nodes.len();
    for j in 2..n.saturating_sub(1) {
        let (c, d) = (nodes[j], nodes[j + 1]);
        for i in 0..j - 1 {
            let (a, b) = (nodes[i], nodes[i + 1]);
            if let Some(x) = segment_crossing(a, b, c, d) {
                let mut lp = Vec::with_capacity(j - i + 1);
                lp.push(x);
                lp.extend_from_slice(&nodes[i + 1..=j]);
                return Some(lp);
            }
        }
    }
    None
}

/// The crossing point of segments ab and cd, if they cross.
pub fn segment_crossing(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> Option<DVec2> {
    let r = b - a;
    let s = d - c;
    let den = geom::cross(r, s);
    if den.abs() < 1e-15 {
        return None;
    }
    let t = geom::cross(c - a, s) / den;
    let u = geom::cross(c - a, r) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then(|| a + r * t)
}

/// Whether `p` is inside the closed polygon `poly` (non-zero winding).
pub fn inside(poly: &[DVec2], p: DVec2) -> bool {
    let mut winding = 0i32;
    let n = poly.len();
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        if a.y <= p.y {
            if b.y > p.y && geom::orient(a, b, p) > 0.0 {
                winding += 1;
            }
        } else if b.y <= p.y && geom::orient(a, b, p) < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// The world corners of a rectangle body (its centre for another shape).
pub fn body_corners(world: &World, body: BodyId) -> Vec<DVec2> {
    let s = world.state();
    let (c, rot) = (
        s.body_position[body.index()],
        DVec2::from_angle(s.body_angle[body.index()]),
    );
    match world.model().bodies[body.index()].shape {
        Shape::Rectangle { length, width } => {
            let (hx, hy) = (0.5 * length, 0.5 * width);
            [(hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy)]
                .iter()
                .map(|&(x, y)| c + rot.rotate(DVec2::new(x, y)))
                .collect()
        }
        _ => vec![c],
    }
}

/// Indices (i, j) of the first crossing pair of segments found by [`first_loop`].
pub fn first_crossing(nodes: &[DVec2]) -> Option<(usize, usize)> {
    let n = nodes.len();
    for j in 2..n.saturating_sub(1) {
        for i in 0..j - 1 {
            if segment_crossing(nodes[i], nodes[i + 1], nodes[j], nodes[j + 1]).is_some() {
                return Some((i, j));
            }
        }
    }
    None
}

/// Distance from `p` to the closed polygon's boundary, m.
pub fn distance_to_boundary(poly: &[DVec2], p: DVec2) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|k| {
            let (a, b) = (poly[k], poly[(k + 1) % n]);
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + ab * t).distance(p)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether the loop polygon encloses the body: every corner inside it or within
/// `tolerance_m` of it. The rope's nodes lie a rope radius off a box, and a straight segment
/// of length s laid round a corner cuts it by up to s/2: so a corner within
/// s/2 + radius of the loop touches the rope ([`crate::Rig::loop_encloses_boxes`] uses that).
pub fn encloses(world: &World, lp: &[DVec2], body: BodyId, tolerance_m: f64) -> bool {
    body_corners(world, body)
        .iter()
        .all(|&p| inside(lp, p) || distance_to_boundary(lp, p) <= tolerance_m)
}
