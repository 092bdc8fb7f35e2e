//! The rigid-perturbation test: is a two-box arrangement a local minimum of the wrapping
//! potential over *all* nearby non-overlapping placements of box B, not only over the (p, θ)
//! chart?
//!
//! The (p, θ) chart covers the contacts where B's corner b1 lies on A's edge a2a3. Its edges
//! are not edges of the two-box configuration space: at p = 0 or 1 the contact continues as
//! A's corner (a3 or a2) sliding on B's edge, and at θ = 0 or π/2 B can also tilt the other
//! way, onto its other corner on A's edge or onto A's corner. A minimum of s(p, θ) found on
//! the chart's edge may therefore not be a minimum of the two-box potential. This test
//! decides it without charts:
//!
//! 1. Box A is fixed; box B gets a small rigid motion: a rotation by δφ about the contact
//!    point b1, then a translation δc (on circles of several radii).
//! 2. For B's new heading, the configuration-space obstacle O = A ⊕ (−B) (an octagon; its
//!    boundary is exactly the set of B-centre positions at which the boxes touch) tells
//!    whether the moved B overlaps A. An overlapping placement is pushed out by the minimal
//!    translation (to the nearest boundary point of O), which keeps contact; a separated
//!    placement is tested as it is, and also after moving it onto the contact boundary.
//! 3. The arrangement is a rigid minimum when no tested placement has a smaller hull
//!    perimeter than the original, up to a tolerance.
//!
//! All sampled placements are non-overlapping, and those pushed onto O's boundary are in
//! contact, so this is the "small rigid perturbation of box B that keeps contact and
//! non-overlap" check, run at two scales.

use super::params::{sin_cos, TwoBoxDims};
use geom::DVec2;
use serde::Serialize;

/// Step sizes and tolerance of [`rigid_check`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RigidOptions {
    /// Largest rotation of B about its contact corner, radians, at the coarse scale.
    pub angle_step: f64,
    /// Largest translation of B, units of l1, at the coarse scale.
    pub position_step: f64,
    /// The fine scale, as a fraction of the coarse steps (the test runs at both).
    pub fine_fraction: f64,
    /// A placement counts as lower when its perimeter is below the original by more than
    /// `tolerance · max(1, perimeter)` (units of l1).
    pub tolerance: f64,
}

impl Default for RigidOptions {
    /// 1e-4 rad and 1e-4 l1 at the coarse scale, 1/100 of that at the fine scale,
    /// relative tolerance 1e-12.
    fn default() -> Self {
        Self {
            angle_step: 1e-4,
            position_step: 1e-4,
            fine_fraction: 1e-2,
            tolerance: 1e-12,
        }
    }
}

/// The outcome of [`rigid_check`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RigidCheck {
    /// True when no tested non-overlapping placement of B has a lower perimeter.
    pub is_minimum: bool,
    /// The most negative change of perimeter seen (units of l1; ≥ −tolerance for a
    /// minimum).
    pub worst_change: f64,
    /// The perimeter of the original arrangement, from B's pose (units of l1).
    pub perimeter: f64,
    /// Number of placements tested.
    pub placements: usize,
}

/// Rotations tested, as fractions of the angle step.
const ANGLES: [f64; 9] = [-1.0, -0.5, -0.25, -0.1, 0.0, 0.1, 0.25, 0.5, 1.0];
/// Translation radii tested, as fractions of the position step (0 is always tested).
const RADII: [f64; 4] = [0.1, 0.25, 0.5, 1.0];
/// Directions per translation radius.
const DIRECTIONS: usize = 24;

/// Tests whether the arrangement (p, θ) of boxes with dimensions `dims` is a local minimum of
/// the hull perimeter over nearby non-overlapping placements of box B (see the module docs).
/// p in units of l1, θ in radians.
pub fn rigid_check(dims: TwoBoxDims, p: f64, theta: f64, opts: &RigidOptions) -> RigidCheck {
    let v = dims.vertices(p, theta);
    let a_ccw = [
        v.get(super::Name::A1),
        v.get(super::Name::A4),
        v.get(super::Name::A3),
        v.get(super::Name::A2),
    ];
    let (hl, hw) = (dims.l2() / 2.0, dims.w2() / 2.0);
    // B about its centre, counter-clockwise: b1, b4, b3, b2.
    let b_local = [
        DVec2::new(-hl, -hw),
        DVec2::new(hl, -hw),
        DVec2::new(hl, hw),
        DVec2::new(-hl, hw),
    ];
    let pivot = v.get(super::Name::B1);
    let perimeter_at = |centre: DVec2, heading: f64| -> f64 {
        let rot = rotation(heading);
        let mut pts = [DVec2::ZERO; 8];
        pts[..4].copy_from_slice(&a_ccw);
        for (k, b) in b_local.iter().enumerate() {
            pts[4 + k] = centre + rot.rotate(*b);
        }
        geom::hull_perimeter(&pts)
    };
    let centre0 = pivot + rotation(theta).rotate(DVec2::new(hl, hw));
    let p0 = perimeter_at(centre0, theta);
    let tol = opts.tolerance * p0.max(1.0);
    let mut worst = 0.0f64;
    let mut placements = 0usize;
    let mut obstacle = Vec::with_capacity(8);
    let mut neg_b = [DVec2::ZERO; 4];
    for scale in [1.0, opts.fine_fraction] {
        for fa in ANGLES {
            let heading = theta + fa * opts.angle_step * scale;
            let rot = rotation(heading);
            for (k, b) in b_local.iter().enumerate() {
                neg_b[k] = -rot.rotate(*b);
            }
            geom::minkowski::minkowski_sum_into(&a_ccw, &neg_b, &mut obstacle);
            // Rotation about the contact corner b1 keeps b1 where it was.
            let centre = pivot + rot.rotate(DVec2::new(hl, hw));
            let mut test = |c: DVec2| {
                for q in placements_near(&obstacle, c) {
                    let change = perimeter_at(q, heading) - p0;
                    worst = worst.min(change);
                    placements += 1;
                }
            };
            test(centre);
            for r in RADII {
                let radius = r * opts.position_step * scale;
                for d in 0..DIRECTIONS {
                    let ang = std::f64::consts::TAU * d as f64 / DIRECTIONS as f64;
                    test(centre + DVec2::from_angle(ang) * radius);
                }
            }
        }
    }
    RigidCheck {
        is_minimum: worst >= -tol,
        worst_change: worst,
        perimeter: p0,
        placements,
    }
}

/// The rotation by `heading`, with the exact quarter turn of [`sin_cos`].
fn rotation(heading: f64) -> DVec2 {
    let (s, c) = sin_cos(heading);
    DVec2::new(c, s)
}

/// The non-overlapping placements derived from centre `c`: `c` itself if it is outside the
/// obstacle (B does not overlap A), and the nearest point of the obstacle's boundary (B
/// touching A, reached by the minimal translation).
fn placements_near(obstacle: &[DVec2], c: DVec2) -> impl Iterator<Item = DVec2> {
    let n = obstacle.len();
    let depth = geom::polygon::polygon_depth(obstacle, c);
    let mut nearest = c;
    if depth > 0.0 {
        // Inside: the nearest boundary point is the foot on the nearest edge line.
        let mut best = f64::INFINITY;
        for i in 0..n {
            let a = obstacle[i];
            let e = obstacle[(i + 1) % n] - a;
            let len = e.length();
            let dist = geom::cross(e, c - a) / len;
            if dist < best {
                best = dist;
                nearest = c + DVec2::new(e.y, -e.x) / len * dist;
            }
        }
    } else {
        let mut best = f64::INFINITY;
        for i in 0..n {
            let a = obstacle[i];
            let e = obstacle[(i + 1) % n] - a;
            let t = ((c - a).dot(e) / e.length_squared()).clamp(0.0, 1.0);
            let q = a + e * t;
            let dist = q.distance_squared(c);
            if dist < best {
                best = dist;
                nearest = q;
            }
        }
    }
    let outside = (depth <= 0.0).then_some(c);
    outside.into_iter().chain(std::iter::once(nearest))
}
