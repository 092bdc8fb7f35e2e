//! Property tests of the geometry, against analytic facts and against parry2d-f64 as an
//! independent implementation.

use geom::polygon::polygon_depth;
use geom::union::outer_boundary_into;
use geom::*;
use parry2d_f64::math::Pose as PPose;
use parry2d_f64::query;
use parry2d_f64::shape::ConvexPolygon as PPolygon;
use proptest::prelude::*;

fn point() -> impl Strategy<Value = DVec2> {
    (-10.0f64..10.0, -10.0f64..10.0).prop_map(|(x, y)| DVec2::new(x, y))
}

fn rect() -> impl Strategy<Value = ConvexPolygon> {
    (0.02f64..3.0, 0.02f64..3.0).prop_map(|(l, w)| ConvexPolygon::rectangle(l, w).unwrap())
}

fn pose() -> impl Strategy<Value = Pose> {
    (-3.0f64..3.0, -3.0f64..3.0, -7.0f64..7.0).prop_map(|(x, y, h)| Pose::new(x, y, h))
}

/// A random convex polygon: the hull of 3..12 random points (rejecting degenerate draws).
fn convex() -> impl Strategy<Value = ConvexPolygon> {
    prop::collection::vec(point(), 3..12)
        .prop_filter_map("degenerate hull", |pts| ConvexPolygon::hull_of(&pts).ok())
}

/// The polygon as parry sees it, vertex for vertex: `from_convex_polyline` would drop vertices
/// whose turn is under ~1.5e-4 rad, and then parry measures a different polygon (this made
/// the contact test fail by 1.3e-4 m for a near-straight edge).
fn to_parry(p: &ConvexPolygon) -> PPolygon {
    PPolygon::from_convex_polyline_unmodified(p.vertices().to_vec()).expect("valid polygon")
}

/// Signed separation of two convex polygons (m): distance when apart, minus the
/// penetration depth when overlapping, computed by parry.
fn separation(a: &ConvexPolygon, b: &ConvexPolygon) -> f64 {
    let id = PPose::IDENTITY;
    let (pa, pb) = (to_parry(a), to_parry(b));
    match query::contact(&id, &pa, &id, &pb, 1.0).unwrap() {
        Some(c) => c.dist,
        // parry's contact query gives up on some exactly touching pairs of large polygons
        // (seen at 18 m scale); then the separating-axis gap, computed here independently of
        // the library under test, is the oracle (negative when they overlap).
        None => sat_gap(a.vertices(), b.vertices()),
    }
}

/// Largest gap over the edge normals of both polygons: the signed separation for convex
/// polygons in contact or overlapping.
fn sat_gap(a: &[DVec2], b: &[DVec2]) -> f64 {
    let one_way = |p: &[DVec2], q: &[DVec2]| {
        (0..p.len())
            .map(|i| {
                let e = p[(i + 1) % p.len()] - p[i];
                let n = DVec2::new(e.y, -e.x).normalize();
                q.iter()
                    .map(|&v| (v - p[i]).dot(n))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn hull_contains_every_input_point(pts in prop::collection::vec(point(), 3..40)) {
        let hull = convex_hull(&pts);
        prop_assume!(hull.len() >= 3);
        for p in &pts {
            prop_assert!(polygon_depth(&hull, *p) >= -1e-9, "{p:?} outside the hull");
        }
    }

    #[test]
    fn hull_agrees_with_parry(pts in prop::collection::vec(point(), 3..40)) {
        let ours = convex_hull(&pts);
        let theirs = parry2d_f64::transformation::convex_hull(&pts);
        prop_assume!(ours.len() >= 3);
        let p1 = polygon_perimeter(&ours);
        let p2 = polygon_perimeter(&theirs);
        prop_assert!((p1 - p2).abs() <= 1e-9 * p1.max(1.0), "perimeter {p1} vs parry {p2}");
        for v in &theirs {
            prop_assert!(polygon_depth(&ours, *v).abs() <= 1e-9);
        }
    }

    #[test]
    fn perimeter_is_invariant_under_rigid_motion(
        pts in prop::collection::vec(point(), 3..30), m in pose()
    ) {
        let before = hull_perimeter(&pts);
        let moved: Vec<DVec2> = pts.iter().map(|&p| m.apply(p)).collect();
        let after = hull_perimeter(&moved);
        prop_assert!((before - after).abs() <= 1e-9 * before.max(1.0));
    }

    #[test]
    fn minkowski_sum_is_hull_of_vertex_sums(a in convex(), b in convex()) {
        let sum = minkowski_sum(&a, &b);
        let pairwise: Vec<DVec2> = a.vertices().iter()
            .flat_map(|&p| b.vertices().iter().map(move |&q| p + q)).collect();
        let hull = convex_hull(&pairwise);
        prop_assert!((sum.perimeter() - polygon_perimeter(&hull)).abs() <= 1e-9 * sum.perimeter());
        prop_assert!((sum.area() - ConvexPolygon::new(hull.clone()).unwrap().area()).abs()
            <= 1e-9 * sum.area());
        for v in &hull {
            prop_assert!(sum.depth(*v).abs() <= 1e-9, "hull vertex {v:?} not on the sum");
        }
    }

    #[test]
    fn obstacle_boundary_points_are_contacts(
        placed in convex(), moving in convex(), at in 0.0f64..1.0
    ) {
        let obstacle = cspace_obstacle(&placed, &moving);
        let boundary = ClosedBoundary::new(obstacle.vertices()).unwrap();
        let c = boundary.point_at(at * boundary.length());
        let body = moving.transformed(&Pose { position: c, heading: 0.0 });
        let s = separation(&placed, &body);
        prop_assert!(s.abs() <= 1e-9, "separation {s} at a boundary point");
    }

    #[test]
    fn rectangle_obstacle_points_are_contacts(
        a in rect(), b in rect(), pa in pose(), heading in -4.0f64..4.0, at in 0.0f64..1.0
    ) {
        let placed = a.transformed(&pa);
        let moving = b.transformed(&Pose::new(0.0, 0.0, heading));
        let obstacle = cspace_obstacle(&placed, &moving);
        let boundary = ClosedBoundary::new(obstacle.vertices()).unwrap();
        let c = boundary.point_at(at * boundary.length());
        let s = separation(&placed, &moving.transformed(&Pose { position: c, heading: 0.0 }));
        prop_assert!(s.abs() <= 1e-9, "separation {s}");
    }

    #[test]
    fn union_boundary_samples_lie_outside_every_obstacle(
        a in rect(), b in rect(), c in rect(), pa in pose(), pb in pose(), hc in -4.0f64..4.0,
        res in 0.01f64..0.3
    ) {
        let moving = c.transformed(&Pose::new(0.0, 0.0, hc));
        let o1 = cspace_obstacle(&a.transformed(&pa), &moving);
        let o2 = cspace_obstacle(&b.transformed(&pb), &moving);
        let polys = [o1.vertices(), o2.vertices()];
        let mut out = Vec::new();
        outer_boundary_into(&polys, &mut UnionScratch::default(), &mut out).unwrap();
        let boundary = ClosedBoundary::new(&out).unwrap();
        for p in boundary.samples(res) {
            for o in [&o1, &o2] {
                prop_assert!(o.depth(p) <= 1e-9, "sample {p:?} inside an obstacle by {}", o.depth(p));
            }
            // and on the boundary of at least one
            prop_assert!(o1.depth(p).abs() <= 1e-9 || o2.depth(p).abs() <= 1e-9);
        }
        // The outer boundary of the union is at most the two perimeters, and when one
        // obstacle contains the other, it is the larger one's.
        prop_assert!(boundary.length() <= o1.perimeter() + o2.perimeter() + 1e-9);
    }

    #[test]
    fn union_of_touching_flush_boxes_is_one_rectangle(l1 in 0.1f64..3.0, l2 in 0.1f64..3.0, w in 0.1f64..2.0) {
        // Two boxes of equal width side by side: their union is an (l1 + l2) × w rectangle,
        // which needs the collinear-edge tie rules.
        let a = ConvexPolygon::rectangle(l1, w).unwrap().transformed(&Pose::new(0.5 * l1, 0.0, 0.0));
        let b = ConvexPolygon::rectangle(l2, w).unwrap().transformed(&Pose::new(-0.5 * l2, 0.0, 0.0));
        let out = outer_boundary(&[a.vertices(), b.vertices()]).unwrap();
        let len = polygon_perimeter(&out);
        prop_assert!((len - 2.0 * (l1 + l2 + w)).abs() <= 1e-9, "length {len}");
        prop_assert_eq!(out.len(), 4);
        prop_assert_eq!(out[0], DVec2::new(-l2, -0.5 * w));
    }
}

#[test]
fn sampling_follows_the_design_rule() {
    let square = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    let b = ClosedBoundary::new(square.vertices()).unwrap();
    assert_eq!(b.length(), 4.0);
    assert_eq!(b.sample_count(0.3), 13);
    assert_eq!(b.sample_count(10.0), 1);
    let s: Vec<DVec2> = b.samples(1.0).collect();
    // Starts at the lowest vertex, ties broken by smallest x: (−0.5, −0.5), then CCW.
    assert_eq!(
        s,
        vec![
            DVec2::new(-0.5, -0.5),
            DVec2::new(0.5, -0.5),
            DVec2::new(0.5, 0.5),
            DVec2::new(-0.5, 0.5)
        ]
    );
}

#[test]
fn invalid_polygons_are_refused() {
    assert!(ConvexPolygon::rectangle(0.0, 1.0).is_err());
    assert!(ConvexPolygon::rectangle(f64::NAN, 1.0).is_err());
    let cw = vec![DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::new(1.0, 0.0)];
    assert!(ConvexPolygon::new(cw).is_err());
    let collinear = vec![DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0)];
    assert!(ConvexPolygon::hull_of(&collinear).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// `convex_gap` is the signed separation parry measures, whichever way the vertices turn.
    #[test]
    fn convex_gap_agrees_with_parry(a in convex(), pa in pose(), b in convex(), pb in pose()) {
        let (a, b) = (a.transformed(&pa), b.transformed(&pb));
        // `separation` looks 1 m ahead; farther apart, parry's distance query is the oracle.
        let id = PPose::IDENTITY;
        let apart = query::distance(&id, &to_parry(&a), &id, &to_parry(&b)).unwrap().distance;
        let expected = if apart > 0.5 { apart } else { separation(&a, &b) };
        let scale = 1e-7 * (1.0 + expected.abs());
        let gap = geom::polygon::convex_gap(a.vertices(), b.vertices());
        prop_assert!((gap - expected).abs() <= scale, "gap {gap} vs parry {expected}");
        let reversed: Vec<DVec2> = a.vertices().iter().rev().copied().collect();
        let gap_cw = geom::polygon::convex_gap(&reversed, b.vertices());
        prop_assert!((gap_cw - expected).abs() <= scale, "clockwise: {gap_cw} vs parry {expected}");
    }
}
