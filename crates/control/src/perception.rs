//! What a robot makes of its range scan and rope sightings: line segments fitted to the
//! scan, the convex box corners where two of them meet, the robots it sees (by the coded
//! bands they wear), and from these the targets of binding — the corner Ben goes for and
//! the box Bonnie faces. Everything here reads an [`Observation`] and nothing else; the
//! results are in the robot's own frame (m, rad; x ahead, y left).
//!
//! - **Clusters**: consecutive returns split where a ray has no return, where the marker
//!   code changes, or where neighbouring points lie further apart than a face seen at
//!   [`GRAZING_RAD`] would space them, `max(JUMP_M, r·sin Δφ / sin(λ − Δφ) + 3σ)` (the
//!   adaptive breakpoint detector of Borges and Aldon, 2004: a range jump is an occlusion
//!   edge or a gap between boxes; a face seen nearly edge-on is not). A fixed `4·r·Δφ`
//!   split a face seen at 15° into single returns, and with it the corner at its end.
//! - **Segments**: each unmarked cluster split recursively at the point farthest from its
//!   chord while that distance exceeds `max(3σ, 1.5 cm)` (σ the scan's range noise), each
//!   piece of at least [`MIN_POINTS`] points refitted by total least squares.
//! - **Corners**: two neighbouring segments of a cluster meeting at 90° ± 30°, their lines'
//!   intersection within 10 cm of both, convex (nearer the scanner than the segments' far
//!   ends). The corner's outward direction is the bisector of its two faces: a box's size is
//!   not known from one corner, so the diagonal is taken at 45°.

use crate::{Observation, Scan};

/// Range jump between neighbouring returns that splits a cluster, at least, m.
pub const JUMP_M: f64 = 0.08;
/// The shallowest angle between a ray and a face at which the face's returns still form one
/// cluster (λ of the adaptive breakpoint detector), rad: 10°.
pub const GRAZING_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Fewest points of a fitted segment.
pub const MIN_POINTS: usize = 4;
/// A rope sighting within this of a corner (plus twice the detector's noise, see
/// [`ben_target`]) means the rope touches it, m.
pub const ROPE_TOUCH_M: f64 = 0.06;

type V = [f64; 2];

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1]]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1]]
}
fn scale(a: V, k: f64) -> V {
    [a[0] * k, a[1] * k]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: V, b: V) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn norm(a: V) -> f64 {
    a[0].hypot(a[1])
}
fn unit(a: V) -> V {
    let l = norm(a);
    if l > 0.0 {
        scale(a, 1.0 / l)
    } else {
        [1.0, 0.0]
    }
}

/// A straight stretch of a box face, robot frame, m: from `a` to `b` in scan order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// First end, m.
    pub a: V,
    /// Second end, m.
    pub b: V,
}

/// A convex box corner seen in the scan, robot frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Where the two faces' lines meet, m.
    pub at: V,
    /// Unit direction out of the box through the corner (the bisector of its faces).
    pub out: V,
}

/// A robot seen in the scan by its coded band, robot frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// The band's code (the robot's number, from 1).
    pub marker: u8,
    /// Centroid of the returns from it, m (on its near side, not its centre).
    pub at: V,
}

/// What a scan shows: the boxes' faces and corners, and the robots.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Percept {
    /// The points of each unmarked cluster (boxes), m.
    pub box_clusters: Vec<Vec<V>>,
    /// Fitted face segments.
    pub segments: Vec<Segment>,
    /// Convex corners.
    pub corners: Vec<Corner>,
    /// Robots.
    pub robots: Vec<Sighting>,
}

/// Splits `pts[lo..=hi]` at the point farthest from its chord while that exceeds `thr`.
fn split(pts: &[V], lo: usize, hi: usize, thr: f64, out: &mut Vec<(usize, usize)>) {
    let (a, b) = (pts[lo], pts[hi]);
    let d = unit(sub(b, a));
    let (mut worst, mut at) = (0.0, lo);
    for (k, p) in pts.iter().enumerate().take(hi).skip(lo + 1) {
        let e = cross(d, sub(*p, a)).abs();
        if e > worst {
            worst = e;
            at = k;
        }
    }
    if worst > thr && at > lo && at < hi {
        split(pts, lo, at, thr, out);
        split(pts, at, hi, thr, out);
    } else {
        out.push((lo, hi));
    }
}

/// Total-least-squares line through `pts`: a point on it and its unit direction.
fn fit(pts: &[V]) -> (V, V) {
    let n = pts.len() as f64;
    let c = scale(pts.iter().fold([0.0, 0.0], |s, p| add(s, *p)), 1.0 / n);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in pts {
        let q = sub(*p, c);
        sxx += q[0] * q[0];
        sxy += q[0] * q[1];
        syy += q[1] * q[1];
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    (c, [angle.cos(), angle.sin()])
}

fn project(p: V, c: V, d: V) -> V {
    add(c, scale(d, dot(sub(p, c), d)))
}

/// Where the lines through `p + s·d` and `q + t·e` meet, if they are not parallel.
fn intersect(p: V, d: V, q: V, e: V) -> Option<V> {
    let den = cross(d, e);
    if den.abs() < 1e-9 {
        return None;
    }
    let s = cross(sub(q, p), e) / den;
    Some(add(p, scale(d, s)))
}

/// Reads a scan: clusters, segments, corners and robots.
pub fn perceive(scan: &Scan) -> Percept {
    let mut out = Percept::default();
    let thr = (3.0 * scan.noise_m).max(0.015);
    // Clusters of consecutive returns.
    let mut clusters: Vec<(u8, Vec<V>)> = Vec::new();
    let mut prev: Option<(V, u8)> = None;
    for (k, &r) in scan.ranges_m.iter().enumerate() {
        if !r.is_finite() {
            prev = None;
            continue;
        }
        let a = scan.start_rad + k as f64 * scan.step_rad;
        let p = [r * a.cos(), r * a.sin()];
        let m = scan.marker.get(k).copied().unwrap_or(0);
        let dphi = scan.step_rad.abs();
        let jump = JUMP_M.max(r * dphi.sin() / (GRAZING_RAD - dphi).sin() + 3.0 * scan.noise_m);
        match prev {
            Some((q, pm)) if pm == m && norm(sub(p, q)) <= jump => {
                clusters.last_mut().expect("a cluster is open").1.push(p)
            }
            _ => clusters.push((m, vec![p])),
        }
        prev = Some((p, m));
    }
    for (m, pts) in clusters {
        if m != 0 {
            let c = scale(
                pts.iter().fold([0.0, 0.0], |s, p| add(s, *p)),
                1.0 / pts.len() as f64,
            );
            out.robots.push(Sighting { marker: m, at: c });
            continue;
        }
        if pts.len() >= MIN_POINTS {
            let mut pieces = Vec::new();
            split(&pts, 0, pts.len() - 1, thr, &mut pieces);
            // Each piece refitted; neighbours that both fit are candidate corners.
            let mut fitted: Vec<Option<(V, V, Segment)>> = Vec::new();
            for &(lo, hi) in &pieces {
                if hi + 1 - lo < MIN_POINTS {
                    fitted.push(None);
                    continue;
                }
                let (c, d) = fit(&pts[lo..=hi]);
                let seg = Segment {
                    a: project(pts[lo], c, d),
                    b: project(pts[hi], c, d),
                };
                out.segments.push(seg);
                fitted.push(Some((c, d, seg)));
            }
            for w in fitted.windows(2) {
                let (Some((c1, d1, s1)), Some((c2, d2, s2))) = (w[0], w[1]) else {
                    continue;
                };
                let angle = cross(d1, d2).abs().asin();
                if angle < 60f64.to_radians() {
                    continue;
                }
                let Some(x) = intersect(c1, d1, c2, d2) else {
                    continue;
                };
                if norm(sub(x, s1.b)) > 0.1 || norm(sub(x, s2.a)) > 0.1 {
                    continue;
                }
                let (fa, fb) = (s1.a, s2.b);
                let mid = scale(add(fa, fb), 0.5);
                if norm(x) >= norm(mid) {
                    continue; // concave: two faces seen from inside their angle
                }
                let out_dir = unit(scale(add(unit(sub(fa, x)), unit(sub(fb, x))), -1.0));
                out.corners.push(Corner {
                    at: x,
                    out: out_dir,
                });
            }
        }
        out.box_clusters.push(pts);
    }
    out
}

/// Ben's target in binding, "the corner of the box nearest to both the rope and to Bonnie",
/// from his scan and rope sightings: among the convex corners with a rope sighting within
/// [`ROPE_TOUCH_M`] + 2σ (σ the detector's `rope_noise_m`), the one nearest the robot
/// wearing band `partner` (Bonnie), or nearest Ben himself when he does not see her.
/// Returns the corner (robot frame) and whether the partner was seen; `None` when no corner
/// he sees touches the rope.
pub fn ben_target(obs: &Observation, partner: u8) -> Option<(Corner, bool)> {
    let scan = obs.scan.as_ref()?;
    let p = perceive(scan);
    let touch = ROPE_TOUCH_M + 2.0 * obs.rope_noise_m;
    let partner_at = p.robots.iter().find(|r| r.marker == partner).map(|r| r.at);
    let from = partner_at.unwrap_or([0.0, 0.0]);
    p.corners
        .iter()
        .filter(|c| obs.rope_seen_m.iter().any(|&q| norm(sub(q, c.at)) < touch))
        .min_by(|a, b| norm(sub(a.at, from)).total_cmp(&norm(sub(b.at, from))))
        .map(|c| (*c, partner_at.is_some()))
}

/// Why [`ben_target`] found nothing, for his event log: the convex corners his scan shows,
/// his rope sightings, and the least distance between a sighting and a corner, m (infinite
/// when either is missing).
pub fn corner_search(obs: &Observation) -> (usize, usize, f64) {
    let Some(scan) = obs.scan.as_ref() else {
        return (0, obs.rope_seen_m.len(), f64::INFINITY);
    };
    let p = perceive(scan);
    let nearest = p
        .corners
        .iter()
        .flat_map(|c| obs.rope_seen_m.iter().map(|&q| norm(sub(q, c.at))))
        .fold(f64::INFINITY, f64::min);
    (p.corners.len(), obs.rope_seen_m.len(), nearest)
}

/// The bearing (rad, robot frame, counter-clockwise from ahead) of the box nearest the robot
/// in its scan: of the centroid of the unmarked cluster holding the nearest unmarked return.
/// `None` when the scan shows no box.
pub fn nearest_box_bearing(obs: &Observation) -> Option<f64> {
    let p = perceive(obs.scan.as_ref()?);
    let nearest = p.box_clusters.iter().min_by(|a, b| {
        let da = a.iter().map(|q| norm(*q)).fold(f64::INFINITY, f64::min);
        let db = b.iter().map(|q| norm(*q)).fold(f64::INFINITY, f64::min);
        da.total_cmp(&db)
    })?;
    let c = scale(
        nearest.iter().fold([0.0, 0.0], |s, q| add(s, *q)),
        1.0 / nearest.len() as f64,
    );
    Some(c[1].atan2(c[0]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A noiseless scan of axis-aligned rectangles `(cx, cy, hx, hy)` from the origin.
    fn scan_of(rects: &[(f64, f64, f64, f64)], step_deg: f64) -> Scan {
        let step = step_deg.to_radians();
        let n = (360.0 / step_deg) as usize;
        let mut ranges = Vec::new();
        for k in 0..n {
            let a = -std::f64::consts::PI + k as f64 * step;
            let d = [a.cos(), a.sin()];
            let mut best = f64::INFINITY;
            for &(cx, cy, hx, hy) in rects {
                // Slab intersection.
                let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
                for (o, h, di) in [(cx, hx, d[0]), (cy, hy, d[1])] {
                    if di.abs() < 1e-12 {
                        if (0.0 - o).abs() > h {
                            t0 = f64::INFINITY;
                        }
                        continue;
                    }
                    let (a1, a2) = ((o - h) / di, (o + h) / di);
                    t0 = t0.max(a1.min(a2));
                    t1 = t1.min(a1.max(a2));
                }
                if t0 <= t1 {
                    best = best.min(t0);
                }
            }
            ranges.push(best);
        }
        Scan {
            start_rad: -std::f64::consts::PI,
            step_rad: step,
            marker: vec![0; ranges.len()],
            ranges_m: ranges,
            noise_m: 0.0,
        }
    }

    #[test]
    fn a_box_seen_across_its_corner_gives_that_corner_and_its_bisector() {
        // A 0.6 × 0.4 box whose nearest corner is (1, 1): seen from the origin, two faces.
        let scan = scan_of(&[(1.3, 1.2, 0.3, 0.2)], 0.5);
        let p = perceive(&scan);
        assert_eq!(p.corners.len(), 1, "{p:?}");
        let c = p.corners[0];
        assert!(norm(sub(c.at, [1.0, 1.0])) < 0.01, "{c:?}");
        let want = unit([-1.0, -1.0]);
        assert!(norm(sub(c.out, want)) < 0.02, "{c:?}");
    }

    #[test]
    fn a_face_seen_square_on_has_no_corner() {
        let scan = scan_of(&[(2.0, 0.0, 0.2, 0.5)], 0.5);
        let p = perceive(&scan);
        assert!(p.corners.is_empty(), "{p:?}");
        assert_eq!(p.segments.len(), 1, "{p:?}");
    }

    #[test]
    fn bens_target_is_the_rope_touched_corner_nearest_his_partner() {
        // Two boxes, corners (1, 1) and (−1, 1) facing the origin; the rope touches both;
        // the partner (band 2) stands near the second.
        let mut scan = scan_of(&[(1.3, 1.2, 0.3, 0.2), (-1.3, 1.2, 0.3, 0.2)], 0.5);
        // The partner: the last few returns (bearings 178.5°–179.5°, near (−2, 0)) with
        // band 2.
        let n = scan.ranges_m.len();
        for k in [n - 3, n - 2, n - 1] {
            scan.ranges_m[k] = 2.0;
            scan.marker[k] = 2;
        }
        let obs = Observation {
            scan: Some(scan),
            rope_seen_m: vec![[1.0, 0.97], [-1.0, 0.97]],
            ..Default::default()
        };
        let (c, seen) = ben_target(&obs, 2).unwrap();
        assert!(seen);
        assert!(norm(sub(c.at, [-1.0, 1.0])) < 0.01, "{c:?}");
        // Without sightings near a corner there is no target.
        let far = Observation {
            rope_seen_m: vec![[0.0, 3.0]],
            ..obs.clone()
        };
        assert!(ben_target(&far, 2).is_none());
        // Not seeing band 2, he takes the touched corner nearest himself: a tie broken by
        // order; moving the second box away makes the first the nearer.
        let mut other = scan_of(&[(1.3, 1.2, 0.3, 0.2), (-2.3, 2.2, 0.3, 0.2)], 0.5);
        other.noise_m = 0.0;
        let obs2 = Observation {
            scan: Some(other),
            rope_seen_m: vec![[1.0, 0.97], [-2.0, 1.97]],
            ..Default::default()
        };
        let (c2, seen2) = ben_target(&obs2, 2).unwrap();
        assert!(!seen2);
        assert!(norm(sub(c2.at, [1.0, 1.0])) < 0.01, "{c2:?}");
    }

    #[test]
    fn the_nearest_box_bearing_points_at_the_nearest_cluster() {
        let scan = scan_of(&[(0.0, 2.0, 0.3, 0.2), (3.0, 0.0, 0.3, 0.2)], 0.5);
        let obs = Observation {
            scan: Some(scan),
            ..Default::default()
        };
        let b = nearest_box_bearing(&obs).unwrap();
        assert!((b - std::f64::consts::FRAC_PI_2).abs() < 0.02, "{b}");
    }
}
