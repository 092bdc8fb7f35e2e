//! Narrow phase: parry2d-f64 queries, dispatched so that none allocates in a step.
//!
//! parry's generic `query::contact` builds a fresh EPA (three `Vec`s) whenever two polygons
//! overlap; here the EPA and GJK simplex live in [`Narrowphase`] and are reused, rectangle
//! pairs use parry's SAT routine, and anything involving a disk uses parry's closed forms.

use crate::model::Shape;
use crate::DVec2;
use parry2d_f64::math::Pose;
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

    fn shape(&self) -> &dyn ParryShape {
        match self {
            Collider::Cuboid(c) => c,
            Collider::Ball(b) => b,
            Collider::Polygon(p) => p,
        }
    }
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

    /// Contact of a disk of `radius` (m) at `local` (m, in the body's frame) with the body,
    /// if they overlap: (point on the body, outward normal, signed distance), body frame.
    pub fn particle_contact(
        &mut self,
        body: &Collider,
        local: DVec2,
        radius: f64,
    ) -> Option<LocalContact> {
        let ball = Ball::new(radius);
        let pos12 = Pose::from_translation(local);
        let c = match body {
            Collider::Ball(b) => details::contact_ball_ball(&pos12, b, &ball, 0.0),
            other => details::contact_convex_polyhedron_ball(&pos12, other.shape(), &ball, 0.0),
        }?;
        Some(c.into())
    }
}
