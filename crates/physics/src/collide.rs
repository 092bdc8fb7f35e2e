//! Narrow phase: parry2d-f64 queries, dispatched so that none allocates in a step.
//!
//! parry's generic `query::contact` builds a fresh EPA (three `Vec`s) whenever two polygons
//! overlap; here the EPA and GJK simplex live in [`Narrowphase`] and are reused, rectangle
//! pairs use parry's SAT routine, and anything involving a disk uses parry's closed forms.

use crate::model::Shape;
use crate::DVec2;
use parry2d_f64::math::{Pose, Rotation};
use parry2d_f64::query::epa::EPA;
use parry2d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry2d_f64::query::{details, Contact};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape as ParryShape};

/// A body's parry shape.
#[derive(Debug, Clone)]
pub(crate) enum Collider {
    Cuboid(Cuboid),
    Ball(Ball),
    Polygon(ConvexPolygon),
}

impl Collider {
    pub fn new(shape: &Shape) -> Self {
        match shape {
            Shape::Rectangle { length, width } => {
                Collider::Cuboid(Cuboid::new(DVec2::new(0.5 * length, 0.5 * width)))
            }
            Shape::Disk { radius } => Collider::Ball(Ball::new(*radius)),
            Shape::Polygon(p) => Collider::Polygon(
                ConvexPolygon::from_convex_polyline_unmodified(p.vertices().to_vec())
                    .expect("a validated convex polygon is a valid parry polygon"),
            ),
        }
    }

    /// The collider a rope meets, and its corner radius ρ (m): a rectangle (a box, or the
    /// Pioneer's body) with its corners rounded to `corner_radius` (at most a quarter of its
    /// shorter side), as the
    /// rectangle shrunk by ρ, against which the rope's particles are tested with their
    /// radius plus ρ (`SolverParams::rope_corner_radius` says why). Disks, polygons and a
    /// zero radius: the body's own collider.
    pub fn for_rope(shape: &Shape, corner_radius: f64) -> (Self, f64) {
        let rho = shape.rope_corner_radius(corner_radius);
        match shape {
            Shape::Rectangle { length, width } if rho > 0.0 => (
                Collider::Cuboid(Cuboid::new(DVec2::new(
                    0.5 * length - rho,
                    0.5 * width - rho,
                ))),
                rho,
            ),
            other => (Self::new(other), 0.0),
        }
    }

    /// The corners a rope segment meets on this rope collider of corner radius `rho` (m),
    /// appended to `out` as (centre in the body frame, m; outward unit direction): a
    /// rectangle's four (the shrunk rectangle's, each a disk of radius `rho`), a polygon's
    /// vertices (radius 0), a disk's centre (its radius, no outward direction). Returns
    /// the corners' radius, m.
    pub fn rope_corners(&self, rho: f64, out: &mut Vec<(DVec2, DVec2)>) -> f64 {
        match self {
            Collider::Cuboid(c) => {
                let h = c.half_extents;
                for s in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    let d = DVec2::new(s.0, s.1);
                    out.push((d * h, d.normalize()));
                }
                rho
            }
            Collider::Polygon(p) => {
                for &v in p.points() {
                    out.push((v, v.normalize_or_zero()));
                }
                0.0
            }
            Collider::Ball(b) => {
                out.push((DVec2::ZERO, DVec2::ZERO));
                b.radius
            }
        }
    }

    /// Whether the point `p` (m, body frame) lies inside this collider (its outline
    /// included).
    pub fn contains_local(&self, p: DVec2) -> bool {
        match self {
            Collider::Cuboid(c) => p.x.abs() <= c.half_extents.x && p.y.abs() <= c.half_extents.y,
            Collider::Ball(b) => p.length_squared() <= b.radius * b.radius,
            Collider::Polygon(poly) => {
                let v = poly.points();
                (0..v.len()).all(|i| geom::cross(v[(i + 1) % v.len()] - v[i], p - v[i]) >= 0.0)
            }
        }
    }

    fn shape(&self) -> &dyn ParryShape {
        match self {
            Collider::Cuboid(c) => c,
            Collider::Ball(b) => b,
            Collider::Polygon(p) => p,
        }
    }
}

impl Collider {
    /// The outline's vertices, counter-clockwise, body frame (None for a disk).
    fn vertices(&self) -> Option<PolygonVertices<'_>> {
        match self {
            Collider::Cuboid(c) => {
                let h = c.half_extents;
                Some(PolygonVertices::Box([
                    DVec2::new(-h.x, -h.y),
                    DVec2::new(h.x, -h.y),
                    DVec2::new(h.x, h.y),
                    DVec2::new(-h.x, h.y),
                ]))
            }
            Collider::Polygon(p) => Some(PolygonVertices::Slice(p.points())),
            Collider::Ball(_) => None,
        }
    }
}

/// A polygon's vertices without allocating: a box's four, or a polygon's own.
enum PolygonVertices<'a> {
    Box([DVec2; 4]),
    Slice(&'a [DVec2]),
}

impl PolygonVertices<'_> {
    fn as_slice(&self) -> &[DVec2] {
        match self {
            PolygonVertices::Box(v) => v,
            PolygonVertices::Slice(v) => v,
        }
    }
}

/// Up to two contact points between two polygons sharing one normal (a face contact has
/// two, so that a box pressed flat against another cannot see-saw about a single point).
pub(crate) struct Manifold {
    /// Normal in body 1's frame, from body 1 to body 2.
    pub normal1: DVec2,
    /// Contact points, each in its own body's frame, with their signed distance (m).
    pub points: [(DVec2, DVec2, f64); 2],
    /// How many of `points` are used (1 or 2).
    pub count: usize,
}

/// The edge of `poly` (vertices in its own frame) with the largest separation from the
/// points `other` (already in `poly`'s frame): (separation, edge index).
fn max_separation(
    poly: &[DVec2],
    other: impl Fn(usize) -> DVec2,
    other_len: usize,
) -> (f64, usize) {
    let n = poly.len();
    let mut best = (f64::NEG_INFINITY, 0);
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let normal = (b - a).perp().normalize_or_zero() * -1.0;
        let mut sep = f64::INFINITY;
        for j in 0..other_len {
            sep = sep.min(normal.dot(other(j) - a));
        }
        if sep > best.0 {
            best = (sep, i);
        }
    }
    best
}

/// Contact manifold of two convex polygons (Box2D's reference/incident face clipping):
/// `pos12` is polygon 2's pose in polygon 1's frame. None when they are farther apart than
/// `prediction` (m).
fn polygon_manifold(pos12: &Pose, v1: &[DVec2], v2: &[DVec2], prediction: f64) -> Option<Manifold> {
    let to1 = |p: DVec2| pos12.transform_point(p);
    let inv = pos12.inverse();
    let to2 = |p: DVec2| inv.transform_point(p);
    let (sep1, e1) = max_separation(v1, |j| to1(v2[j]), v2.len());
    if sep1 > prediction {
        return None;
    }
    let (sep2, e2) = max_separation(v2, |j| to2(v1[j]), v1.len());
    if sep2 > prediction {
        return None;
    }
    // Prefer polygon 1's face unless polygon 2's separates clearly more (a small bias keeps
    // the choice from flickering between two nearly equal faces).
    let flip = sep2 > sep1 + 1e-4;
    // Work in the reference polygon's frame.
    let (rv, iv, edge, to_ref): (&[DVec2], &[DVec2], usize, Pose) = if flip {
        (v2, v1, e2, inv)
    } else {
        (v1, v2, e1, *pos12)
    };
    let n_r = rv.len();
    let (a, b) = (rv[edge], rv[(edge + 1) % n_r]);
    let tangent = (b - a).normalize_or_zero();
    let normal = -tangent.perp();
    // Incident edge: the other polygon's edge whose normal is most against the reference one.
    let n_i = iv.len();
    let mut inc = 0;
    let mut most = f64::INFINITY;
    for i in 0..n_i {
        let (p, q) = (
            to_ref.transform_point(iv[i]),
            to_ref.transform_point(iv[(i + 1) % n_i]),
        );
        let d = (-(q - p).perp()).normalize_or_zero().dot(normal);
        if d < most {
            most = d;
            inc = i;
        }
    }
    let mut w = [
        to_ref.transform_point(iv[inc]),
        to_ref.transform_point(iv[(inc + 1) % n_i]),
    ];
    // Clip the incident edge to the reference edge's extent along its tangent.
    let (lo, hi) = (0.0, tangent.dot(b - a));
    let (s0, s1) = (tangent.dot(w[0] - a), tangent.dot(w[1] - a));
    if (s0 < lo && s1 < lo) || (s0 > hi && s1 > hi) {
        return None;
    }
    let lerp =
        |p: DVec2, q: DVec2, sp: f64, sq: f64, at: f64| p + (q - p) * ((at - sp) / (sq - sp));
    let (w0, w1) = (w[0], w[1]);
    if s0 < lo {
        w[0] = lerp(w0, w1, s0, s1, lo);
    } else if s0 > hi {
        w[0] = lerp(w0, w1, s0, s1, hi);
    }
    if s1 < lo {
        w[1] = lerp(w0, w1, s0, s1, lo);
    } else if s1 > hi {
        w[1] = lerp(w0, w1, s0, s1, hi);
    }
    let from_ref = to_ref.inverse();
    let mut m = Manifold {
        normal1: if flip {
            -pos12.rotation.transform_vector(normal)
        } else {
            normal
        },
        points: [(DVec2::ZERO, DVec2::ZERO, 0.0); 2],
        count: 0,
    };
    for p in w {
        let sep = normal.dot(p - a);
        if sep > prediction {
            continue;
        }
        // On the reference face, and on the incident polygon, each in its own frame.
        let on_ref = p - normal * sep;
        let on_inc = from_ref.transform_point(p);
        m.points[m.count] = if flip {
            (on_inc, on_ref, sep)
        } else {
            (on_ref, on_inc, sep)
        };
        m.count += 1;
    }
    (m.count > 0).then_some(m)
}

/// Reusable GJK/EPA state.
pub(crate) struct Narrowphase {
    simplex: VoronoiSimplex,
    epa: EPA,
}

impl Clone for Narrowphase {
    /// A fresh narrow phase (its buffers hold no state between queries).
    fn clone(&self) -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for Narrowphase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Narrowphase")
    }
}

/// A contact between body 1 and body 2: points in each body's own frame (relative to its
/// centre of mass), normal in body 1's frame pointing from 1 to 2, signed distance (m,
/// negative when overlapping).
pub(crate) struct LocalContact {
    pub point1: DVec2,
    pub point2: DVec2,
    pub normal1: DVec2,
    pub dist: f64,
}

impl From<Contact> for LocalContact {
    fn from(c: Contact) -> Self {
        Self {
            point1: c.point1,
            point2: c.point2,
            normal1: c.normal1,
            dist: c.dist,
        }
    }
}

impl Narrowphase {
    pub fn new() -> Self {
        let mut epa = EPA::new();
        // Grow EPA's buffers once, at build time, on a pair of overlapping polygons.
        let sq = Cuboid::new(DVec2::new(1.0, 1.0));
        let pos12 = Pose::from_translation(DVec2::new(0.3, 0.2));
        let mut simplex = VoronoiSimplex::new();
        simplex.reset(CsoPoint::from_shapes(&pos12, &sq, &sq, DVec2::X));
        if gjk::closest_points(&pos12, &sq, &sq, 0.0, true, &mut simplex) == GJKResult::Intersection
        {
            let _ = epa.closest_points(&pos12, &sq, &sq, &simplex);
        }
        Self { simplex, epa }
    }

    /// Contact between two bodies whose relative pose is `pos12` (body 2 in body 1's frame),
    /// if they are closer than `prediction` (m).
    pub fn contact(
        &mut self,
        pos12: &Pose,
        c1: &Collider,
        c2: &Collider,
        prediction: f64,
    ) -> Option<LocalContact> {
        match (c1, c2) {
            (Collider::Ball(b1), Collider::Ball(b2)) => {
                details::contact_ball_ball(pos12, b1, b2, prediction).map(Into::into)
            }
            (Collider::Ball(b1), other) => {
                details::contact_ball_convex_polyhedron(pos12, b1, other.shape(), prediction)
                    .map(Into::into)
            }
            (other, Collider::Ball(b2)) => {
                details::contact_convex_polyhedron_ball(pos12, other.shape(), b2, prediction)
                    .map(Into::into)
            }
            (Collider::Cuboid(a), Collider::Cuboid(b)) => {
                details::contact_cuboid_cuboid(pos12, a, b, prediction).map(Into::into)
            }
            (a, b) => self.support_map_contact(pos12, a, b, prediction),
        }
    }

    fn support_map_contact(
        &mut self,
        pos12: &Pose,
        c1: &Collider,
        c2: &Collider,
        prediction: f64,
    ) -> Option<LocalContact> {
        fn run<A, B>(
            np: &mut Narrowphase,
            pos12: &Pose,
            a: &A,
            b: &B,
            prediction: f64,
        ) -> Option<LocalContact>
        where
            A: parry2d_f64::shape::SupportMap,
            B: parry2d_f64::shape::SupportMap,
        {
            let dir = pos12.translation.try_normalize().unwrap_or(DVec2::X);
            np.simplex.reset(CsoPoint::from_shapes(pos12, a, b, dir));
            let res = match gjk::closest_points(pos12, a, b, prediction, true, &mut np.simplex) {
                GJKResult::Intersection => np.epa.closest_points(pos12, a, b, &np.simplex),
                GJKResult::ClosestPoints(p1, p2, n) => Some((p1, p2, n)),
                _ => None,
            };
            res.map(|(p1, p2_1, n1)| LocalContact {
                point1: p1,
                point2: pos12.inverse_transform_point(p2_1),
                normal1: n1,
                dist: (p2_1 - p1).dot(n1),
            })
        }
        match (c1, c2) {
            (Collider::Cuboid(a), Collider::Polygon(b)) => run(self, pos12, a, b, prediction),
            (Collider::Polygon(a), Collider::Cuboid(b)) => run(self, pos12, a, b, prediction),
            (Collider::Polygon(a), Collider::Polygon(b)) => run(self, pos12, a, b, prediction),
            (Collider::Cuboid(a), Collider::Cuboid(b)) => run(self, pos12, a, b, prediction),
            _ => None,
        }
    }

    /// Contact points between two bodies whose relative pose is `pos12`, if closer than
    /// `prediction` (m): two for polygon pairs in face contact, one otherwise.
    pub fn manifold(
        &mut self,
        pos12: &Pose,
        c1: &Collider,
        c2: &Collider,
        prediction: f64,
    ) -> Option<Manifold> {
        if let (Some(v1), Some(v2)) = (c1.vertices(), c2.vertices()) {
            return polygon_manifold(pos12, v1.as_slice(), v2.as_slice(), prediction);
        }
        self.contact(pos12, c1, c2, prediction).map(|c| Manifold {
            normal1: c.normal1,
            points: [
                (c.point1, c.point2, c.dist),
                (DVec2::ZERO, DVec2::ZERO, 0.0),
            ],
            count: 1,
        })
    }

    /// Contact of a disk of `radius` (m) at `local` (m, in the body's frame) with the body,
    /// if they overlap: (point on the body, outward normal, signed distance), body frame.
    pub fn particle_contact(
        &mut self,
        body: &Collider,
        local: DVec2,
        radius: f64,
    ) -> Option<LocalContact> {
        if let Collider::Cuboid(c) = body {
            if let Some(contact) = ball_on_cuboid(c.half_extents, local, radius) {
                return contact;
            }
        }
        let ball = Ball::new(radius);
        let pos12 = Pose::from_translation(local);
        let c = match body {
            Collider::Ball(b) => details::contact_ball_ball(&pos12, b, &ball, 0.0),
            other => details::contact_convex_polyhedron_ball(&pos12, other.shape(), &ball, 0.0),
        }?;
        Some(c.into())
    }

    /// [`Narrowphase::particle_contact`] against a rope collider with corner radius `rho`
    /// ([`Collider::for_rope`]): the shrunk body against the particle grown by `rho`, the
    /// contact point moved out onto the rounded outline.
    pub fn rope_contact(
        &mut self,
        (body, rho): &(Collider, f64),
        local: DVec2,
        radius: f64,
    ) -> Option<LocalContact> {
        if *rho == 0.0 {
            return self.particle_contact(body, local, radius);
        }
        let mut c = self.particle_contact(body, local, radius + rho)?;
        // Both points onto the rounded outline and the particle's own surface (the frames
        // differ by a translation only).
        c.point1 += c.normal1 * *rho;
        c.point2 += c.normal1 * *rho;
        Some(c)
    }
}

/// parry's contact of a disk of `radius` at `p` with a centred cuboid of half-extents
/// `half` (`contact_convex_polyhedron_ball` on the cuboid's AABB, which the rope meets for
/// every box it rests on), inlined: the same arithmetic in the same order, so the same bits,
/// without the virtual calls and the feature search. `None` when the disk's centre lies on
/// the outline, where parry picks the normal by feature (the caller asks parry then).
#[inline]
fn ball_on_cuboid(half: DVec2, p: DVec2, radius: f64) -> Option<Option<LocalContact>> {
    let (mins, maxs) = (-half, half);
    // `Aabb::do_project_local_point`, not solid.
    let shift = (mins - p).max(DVec2::ZERO) - (p - maxs).max(DVec2::ZERO);
    let (inside, proj) = if shift != DVec2::ZERO {
        (false, p + shift)
    } else {
        let centred = p - mins.midpoint(maxs);
        // parry's ±1 per axis, −1 for a zero (adding |±1| − 1 = 0 to it, as parry does,
        // changes no bit).
        let sign = DVec2::ONE.copysign(centred);
        let diff = (maxs - mins) * 0.5 - sign * centred;
        let shift = if diff.x <= diff.y {
            DVec2::new(diff.x * sign.x, 0.0)
        } else {
            DVec2::new(0.0, diff.y * sign.y)
        };
        (true, p + shift)
    };
    let (dir1, len) = (proj - p).normalize_and_length();
    if len < parry2d_f64::math::DEFAULT_EPSILON {
        return None;
    }
    let (dist, normal1) = if inside {
        (-len - radius, dir1)
    } else {
        (len - radius, -dir1)
    };
    if dist > 0.0 {
        return Some(None);
    }
    let normal2 = Rotation::IDENTITY.inverse() * -normal1;
    Some(Some(LocalContact {
        point1: proj,
        point2: normal2 * radius,
        normal1,
        dist,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rope_corners_and_containment() {
        let rect = Shape::Rectangle {
            length: 0.8,
            width: 0.4,
        };
        let (c, rho) = Collider::for_rope(&rect, 0.05);
        let mut out = Vec::new();
        assert_eq!(c.rope_corners(rho, &mut out), 0.05);
        assert_eq!(out.len(), 4);
        for (v, o) in &out {
            let d = v.abs() - DVec2::new(0.35, 0.15);
            assert!(d.length() < 1e-12, "the shrunk rectangle's corner: {v}");
            assert!(
                (o.length() - 1.0).abs() < 1e-12 && o.dot(*v) > 0.0,
                "outward"
            );
        }
        assert!(c.contains_local(DVec2::new(0.34, 0.14)));
        assert!(!c.contains_local(DVec2::new(0.36, 0.0)));
        let disk = Collider::new(&Shape::Disk { radius: 0.3 });
        out.clear();
        assert_eq!(disk.rope_corners(0.0, &mut out), 0.3);
        assert_eq!(out, vec![(DVec2::ZERO, DVec2::ZERO)]);
        assert!(disk.contains_local(DVec2::new(0.2, 0.2)));
        assert!(!disk.contains_local(DVec2::new(0.25, 0.2)));
    }
    use proptest::prelude::*;

    proptest! {
        /// The inlined disk–cuboid contact gives parry's answer bit for bit, inside,
        /// outside, along the faces and round the corners.
        #[test]
        fn the_inlined_cuboid_contact_is_parrys(
            hx in 0.01f64..1.0,
            hy in 0.01f64..1.0,
            fx in -1.6f64..1.6,
            fy in -1.6f64..1.6,
            radius in 0.001f64..0.3,
            on_face in 0usize..3,
        ) {
            // Some points exactly on a face's line, where the projection's ties are.
            let (px, py) = match on_face {
                1 => (hx * fx.signum(), fy * hy),
                2 => (fx * hx, hy * fy.signum()),
                _ => (fx * hx, fy * hy),
            };
            let cuboid = Cuboid::new(DVec2::new(hx, hy));
            let p = DVec2::new(px, py);
            let parry = details::contact_convex_polyhedron_ball(
                &Pose::from_translation(p),
                &cuboid,
                &Ball::new(radius),
                0.0,
            )
            .map(LocalContact::from);
            if let Some(inlined) = ball_on_cuboid(cuboid.half_extents, p, radius) {
                let bits = |c: &Option<LocalContact>| {
                    c.as_ref().map(|c| {
                        [c.point1.x, c.point1.y, c.point2.x, c.point2.y, c.normal1.x, c.normal1.y, c.dist]
                            .map(f64::to_bits)
                    })
                };
                prop_assert_eq!(bits(&inlined), bits(&parry));
            }
        }
    }

    /// With no rounding the rope meets the body's own collider, exactly.
    #[test]
    fn an_unrounded_rope_collider_is_the_body() {
        let mut np = Narrowphase::new();
        let shapes = [
            Shape::Rectangle {
                length: 0.4,
                width: 0.3,
            },
            Shape::Disk { radius: 0.2 },
        ];
        for shape in &shapes {
            let body = Collider::new(shape);
            let rope = Collider::for_rope(shape, 0.0);
            assert_eq!(rope.1, 0.0);
            for p in [DVec2::new(0.203, 0.05), DVec2::new(0.21, 0.16)] {
                let a = np.particle_contact(&body, p, 0.003);
                let b = np.rope_contact(&rope, p, 0.003);
                assert_eq!(
                    a.map(|c| (c.point1, c.normal1, c.dist)),
                    b.map(|c| (c.point1, c.normal1, c.dist))
                );
            }
        }
        // A disk is never rounded.
        assert_eq!(Collider::for_rope(&shapes[1], 0.05).1, 0.0);
    }

    /// Rounded, a rectangle's corner is a quarter circle of radius ρ (capped at a quarter of
    /// the shorter side), its faces where they were.
    #[test]
    fn a_rounded_corner_is_a_quarter_circle() {
        let shape = Shape::Rectangle {
            length: 0.4,
            width: 0.4,
        };
        let mut np = Narrowphase::new();
        let rope = Collider::for_rope(&shape, 0.04);
        assert_eq!(rope.1, 0.04);
        assert_eq!(
            Collider::for_rope(&shape, 0.5).1,
            0.1,
            "capped at a quarter of 0.4 m"
        );
        let r = 0.003;
        // Off the corner along the diagonal, 1 mm into the rounded outline: the distance is
        // to the arc centred at (0.16, 0.16), the normal radial. (At the sharp corner,
        // (0.2, 0.2), the particle no longer touches.)
        let centre = DVec2::new(0.16, 0.16);
        let p = centre + DVec2::new(1.0, 1.0).normalize() * (0.04 + r - 0.001);
        assert!(np.rope_contact(&rope, DVec2::new(0.2, 0.2), r).is_none());
        let c = np.rope_contact(&rope, p, r).expect("touching");
        let expected = (p - centre).length() - 0.04 - r;
        assert!(
            (c.dist - expected).abs() < 1e-12,
            "{} vs {expected}",
            c.dist
        );
        assert!((c.normal1 - (p - centre).normalize()).length() < 1e-12);
        assert!((c.point1 - (centre + c.normal1 * 0.04)).length() < 1e-12);
        // Mid-face: as with the sharp box.
        let q = DVec2::new(0.0, 0.202);
        let sharp = np.particle_contact(&Collider::new(&shape), q, r).unwrap();
        let round = np.rope_contact(&rope, q, r).unwrap();
        assert!((sharp.dist - round.dist).abs() < 1e-12);
        assert!((sharp.point1 - round.point1).length() < 1e-12);
    }

    fn boxes(a: (f64, f64), b: (f64, f64)) -> (Collider, Collider) {
        let r = |(l, w): (f64, f64)| {
            Collider::new(&Shape::Rectangle {
                length: l,
                width: w,
            })
        };
        (r(a), r(b))
    }

    /// Two boxes overlapping face to face touch at two points, each as deep as the overlap.
    #[test]
    fn a_face_contact_has_two_points() {
        let (a, b) = boxes((1.0, 1.0), (0.5, 0.5));
        let pos12 = Pose::new(DVec2::new(0.749, 0.1), 0.0);
        let m = Narrowphase::new().manifold(&pos12, &a, &b, 0.0).unwrap();
        assert_eq!(m.count, 2);
        assert!((m.normal1 - DVec2::X).length() < 1e-12);
        for (p1, p2, d) in &m.points[..2] {
            assert!((d + 0.001).abs() < 1e-12, "depth {d}");
            assert!((p1.x - 0.5).abs() < 1e-12, "on box 1's face: {p1}");
            assert!((p2.x + 0.25).abs() < 1e-12, "on box 2's face: {p2}");
        }
    }

    /// A corner pressed into a face touches at one point.
    #[test]
    fn a_corner_contact_has_one_point() {
        let (a, b) = boxes((1.0, 1.0), (0.5, 0.5));
        let pos12 = Pose::new(DVec2::new(0.85, 0.0), std::f64::consts::FRAC_PI_4);
        let m = Narrowphase::new().manifold(&pos12, &a, &b, 0.0).unwrap();
        assert_eq!(m.count, 1);
        let depth = 0.85 - 0.25 * 2f64.sqrt() - 0.5;
        assert!(
            (m.points[0].2 - depth).abs() < 1e-12,
            "{} vs {depth}",
            m.points[0].2
        );
    }

    proptest! {
        /// For boxes overlapping as they do in a step (shallower than a fifth of the smaller
        /// box), the manifold finds the overlap and its push-out: moving box 2 out along the
        /// normal by the deepest point's depth (plus 1 µm) separates the boxes (parry's
        /// intersection test), and its points lie on the two outlines.
        #[test]
        fn the_manifold_resolves_the_overlap(
            l1 in 0.2f64..1.5, w1 in 0.2f64..1.5, l2 in 0.2f64..1.5, w2 in 0.2f64..1.5,
            x in -1.5f64..1.5, y in -1.5f64..1.5, angle in -3.2f64..3.2,
        ) {
            let (a, b) = boxes((l1, w1), (l2, w2));
            let pos12 = Pose::new(DVec2::new(x, y), angle);
            let mut np = Narrowphase::new();
            let meets = |p: &Pose| parry2d_f64::query::intersection_test(&Pose::IDENTITY, a.shape(), p, b.shape()).unwrap().intersecting;
            let overlap = meets(&pos12);
            let m = np.manifold(&pos12, &a, &b, 0.0);
            let Some(m) = m else {
                prop_assert!(!overlap, "overlapping boxes must touch");
                return Ok(());
            };
            let deepest = m.points[..m.count].iter().map(|p| p.2).fold(f64::INFINITY, f64::min);
            prop_assume!(deepest < -1e-6 && deepest > -0.2 * l1.min(w1).min(l2).min(w2));
            let out = Pose::new(pos12.translation + m.normal1 * (-deepest + 1e-6), angle);
            let still = meets(&out);
            prop_assert!(!still, "pushed out by {} along {} they still overlap", -deepest, m.normal1);
            let on_outline = |p: DVec2, half: DVec2| {
                let q = p.abs();
                q.x <= half.x + 1e-9 && q.y <= half.y + 1e-9
                    && ((q.x - half.x).abs() < 1e-9 || (q.y - half.y).abs() < 1e-9)
            };
            for &(p1, p2, _) in &m.points[..m.count] {
                prop_assert!(on_outline(p1, DVec2::new(l1, w1) * 0.5), "p1 {}", p1);
                prop_assert!(on_outline(p2, DVec2::new(l2, w2) * 0.5), "p2 {}", p2);
            }
        }
    }
}
