//! Analyze-Config against a second, deliberately naive implementation of the same loop, and
//! the properties its results must have.

use analysis::boxes::{hull_perimeter, parse_boxes, BoxDims};
use analysis::contact::sat_gap;
use analysis::enumerate::{enumerate, estimate_arrangements, EnumerateError, Options, Spec};
use geom::{cspace_obstacle, outer_boundary, ClosedBoundary, ConvexPolygon, Pose};

fn boxes(text: &str) -> Vec<BoxDims> {
    parse_boxes(text).unwrap()
}

/// The naive loop: general-purpose geometry calls for every arrangement, no incremental hull.
fn naive(boxes: &[BoxDims], dtheta_deg: f64, res: f64) -> (u64, f64) {
    let thetas: Vec<f64> = (0..)
        .map(|j| (j as f64 * dtheta_deg).to_radians())
        .take_while(|&t| t < std::f64::consts::PI - 1e-12)
        .collect();
    let rect = |b: &BoxDims, p: &Pose| b.polygon().transformed(p);
    let mut count = 0u64;
    let mut best = f64::INFINITY;
    for &t2 in &thetas {
        let m2 = rect(&boxes[1], &Pose::new(0.0, 0.0, t2));
        let o12 = cspace_obstacle(&boxes[0].polygon(), &m2);
        let b2 = ClosedBoundary::new(o12.vertices()).unwrap();
        for c2 in b2.samples(res) {
            let p2 = Pose {
                position: c2,
                heading: t2,
            };
            for &t3 in &thetas {
                let m3 = rect(&boxes[2], &Pose::new(0.0, 0.0, t3));
                let o1: ConvexPolygon = cspace_obstacle(&boxes[0].polygon(), &m3);
                let o2 = cspace_obstacle(&rect(&boxes[1], &p2), &m3);
                let ring = outer_boundary(&[o1.vertices(), o2.vertices()]).unwrap();
                let b3 = ClosedBoundary::new(&ring).unwrap();
                for c3 in b3.samples(res) {
                    let poses = [
                        Pose::default(),
                        p2,
                        Pose {
                            position: c3,
                            heading: t3,
                        },
                    ];
                    best = best.min(hull_perimeter(boxes, &poses));
                    count += 1;
                }
            }
        }
    }
    (count, best)
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn agrees_with_the_naive_loop() {
    for (set, dtheta, res) in [
        ("1.0x0.5,0.8x0.4,0.6x0.6", 30.0, 0.1),
        ("1.2x0.3,0.5x0.5,0.9x0.2", 20.0, 0.08),
        ("1.0x1.0,0.3x0.2,2.0x0.1", 45.0, 0.05),
    ] {
        let b = boxes(set);
        let spec = Spec::new(b.clone(), f64::to_radians(dtheta), res).unwrap();
        let fast = enumerate(&spec, Options::default()).unwrap();
        let (count, best) = naive(&b, dtheta, res);
        assert_eq!(fast.arrangements, count, "{set}: arrangement count");
        assert!(
            (fast.min_perimeter - best).abs() < 1e-9,
            "{set}: min {} vs naive {best}",
            fast.min_perimeter
        );
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let spec = Spec::new(boxes("1.0x0.5,0.8x0.4,0.6x0.3"), 12f64.to_radians(), 0.05).unwrap();
    let one = in_pool(1, || enumerate(&spec, Options::default()).unwrap());
    let two = in_pool(2, || enumerate(&spec, Options::default()).unwrap());
    assert_eq!(one.arrangements, two.arrangements);
    assert_eq!(one.min_perimeter.to_bits(), two.min_perimeter.to_bits());
    let json = |e: &analysis::enumerate::Enumeration| {
        serde_json::to_string(&(&e.argmin, &e.local_minima)).unwrap()
    };
    assert_eq!(json(&one), json(&two));
}

#[test]
fn local_minima_are_touching_non_overlapping_and_sorted() {
    let b = boxes("1.0x0.5,0.8x0.4,0.6x0.6");
    let spec = Spec::new(b.clone(), 10f64.to_radians(), 0.04).unwrap();
    let r = enumerate(&spec, Options::default()).unwrap();
    assert!(!r.local_minima.is_empty());
    assert!(
        (r.local_minima[0].perimeter - r.min_perimeter).abs() < 1e-9,
        "best minimum is the global one"
    );
    for w in r.local_minima.windows(2) {
        assert!(w[0].perimeter <= w[1].perimeter);
    }
    for m in &r.local_minima {
        let poses: Vec<Pose> = m
            .poses
            .iter()
            .map(|p| Pose::new(p.x, p.y, p.heading_deg.to_radians()))
            .collect();
        let corners: Vec<_> = b.iter().zip(&poses).map(|(d, p)| d.corners(p)).collect();
        for i in 0..3 {
            for j in i + 1..3 {
                assert!(
                    sat_gap(&corners[i], &corners[j]) > -1e-9,
                    "boxes {i} and {j} overlap"
                );
            }
        }
        // Every box after the first touches an earlier one.
        for k in 1..3 {
            let touching = (0..k).any(|j| sat_gap(&corners[j], &corners[k]).abs() < 1e-9);
            assert!(touching, "box {k} touches nothing before it");
        }
        assert!((hull_perimeter(&b, &poses) - m.perimeter).abs() < 1e-9);
    }
}

#[test]
fn the_estimate_is_close_to_the_count_and_the_limit_refuses_before_starting() {
    let spec = Spec::new(boxes("1.0x0.5,0.8x0.4,0.6x0.6"), 15f64.to_radians(), 0.05).unwrap();
    let estimate = estimate_arrangements(&spec, 256, 1).unwrap();
    let actual = enumerate(&spec, Options::default()).unwrap().arrangements as f64;
    assert!(
        (estimate / actual - 1.0).abs() < 0.1,
        "estimate {estimate} vs {actual}"
    );
    let small = Options {
        max_arrangements: 1e3,
        ..Options::default()
    };
    assert!(matches!(
        enumerate(&spec, small),
        Err(EnumerateError::TooMany { .. })
    ));
}

#[test]
fn four_boxes_enumerate() {
    let spec = Spec::new(
        boxes("1.0x0.5,0.8x0.4,0.6x0.6,0.5x0.3"),
        60f64.to_radians(),
        0.25,
    )
    .unwrap();
    let r = enumerate(&spec, Options::default()).unwrap();
    assert!(r.arrangements > 1000);
    let corners: f64 = [1.5, 1.2, 1.2, 0.8].iter().sum::<f64>() * 2.0;
    assert!(r.min_perimeter > 0.0 && r.min_perimeter < corners);
}

#[test]
fn bad_specs_are_refused_with_the_field() {
    let b = boxes("1.0x0.5,0.8x0.4,0.6x0.6");
    let field = |r: Result<Spec, EnumerateError>| match r {
        Err(EnumerateError::Invalid { field, .. }) => field,
        other => panic!("expected a refusal, got {other:?}"),
    };
    assert_eq!(field(Spec::new(b.clone(), 0.0, 0.1)), "dtheta");
    assert_eq!(field(Spec::new(b.clone(), f64::NAN, 0.1)), "dtheta");
    assert_eq!(field(Spec::new(b.clone(), 0.1, 0.0)), "res");
    assert_eq!(field(Spec::new(b.clone(), 0.1, -1.0)), "res");
    assert_eq!(field(Spec::new(b[..1].to_vec(), 0.1, 0.1)), "boxes");
}

mod slices {
    use analysis::boxes::BoxDims;
    use analysis::slice::{box2_pose, profile, slice};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// Every value of the incremental slice equals the full hull of that arrangement.
        #[test]
        fn incremental_slices_equal_full_hulls(
            dims in prop::collection::vec((0.1f64..2.0, 0.05f64..1.0), 3),
            theta2 in 0.0f64..std::f64::consts::PI, p2 in 0.0f64..1.0,
        ) {
            let boxes: Vec<BoxDims> = dims.iter().map(|&(l, w)| BoxDims::new(l, w).unwrap()).collect();
            let perimeter_of_obstacle = boxes[0].perimeter() + boxes[1].perimeter();
            let box2 = box2_pose(&boxes, theta2, p2 * perimeter_of_obstacle).unwrap();
            let s = slice(&boxes, &box2, 15f64.to_radians(), 0.03).unwrap();
            for (row, theta_deg) in s.perimeter.iter().zip(&s.theta3_deg) {
                let direct = profile(&boxes, &box2, theta_deg.to_radians(), 0.03).unwrap();
                prop_assert_eq!(row.len(), direct.len());
                for (a, (_, b)) in row.iter().zip(&direct) {
                    prop_assert!((a - b).abs() < 1e-9, "θ3 {}: {} vs {}", theta_deg, a, b);
                }
            }
        }
    }
}

/// Tier 2 (docs/testing.md).
mod e2e {
    use super::*;

    /// The naive comparison at a finer sampling (about 1.5·10^7 arrangements; a minute or more):
    /// `cargo test --release -p analysis --test it -- --ignored e2e::`.
    #[test]
    #[ignore = "tier 2: about 1.5·10^7 arrangements, naive and fast"]
    fn agrees_with_the_naive_loop_finely() {
        let b = boxes("1.0x0.5,0.8x0.4,0.6x0.6");
        // CORDON_NAIVE_RES overrides the resolution (m) for a longer check.
        let res = std::env::var("CORDON_NAIVE_RES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.05);
        let spec = Spec::new(b.clone(), 5f64.to_radians(), res).unwrap();
        let fast = enumerate(&spec, Options::default()).unwrap();
        let (count, best) = naive(&b, 5.0, res);
        assert_eq!(fast.arrangements, count);
        assert!(
            (fast.min_perimeter - best).abs() < 1e-9,
            "min {} vs naive {best}",
            fast.min_perimeter
        );
    }

    /// Regression: with four boxes, corners of two placed boxes that touch corner to corner gave
    /// hull vertices 1e-16 m apart; the bridge walk could not tell them apart, stopped at a wrong
    /// pair, and the enumeration reported a minimum of 2.71 m, less than box 1's own perimeter
    /// (the true minimum is 4.5857 m). Fixed by dropping such vertices from the fixed hull.
    #[test]
    #[ignore = "tier 2: four boxes enumerated against the naive loop at 30°, 0.2 m"]
    fn issue_near_duplicate_hull_vertices_four_boxes() {
        let b = boxes("1.0x0.5,0.8x0.4,0.6x0.6,0.5x0.3");
        let spec = Spec::new(b.clone(), 30f64.to_radians(), 0.2).unwrap();
        let fast = enumerate(
            &spec,
            Options {
                max_minima: 1,
                ..Options::default()
            },
        )
        .unwrap();
        let (count, best) = naive_n(&b, 30.0, 0.2);
        assert_eq!(fast.arrangements, count);
        assert!(
            (fast.min_perimeter - best).abs() < 1e-9,
            "min {} vs naive {best}",
            fast.min_perimeter
        );
    }
}

/// The naive loop for any number of boxes, recursively.
fn naive_n(boxes: &[BoxDims], dtheta_deg: f64, res: f64) -> (u64, f64) {
    fn level(
        boxes: &[BoxDims],
        thetas: &[f64],
        res: f64,
        poses: &mut Vec<Pose>,
        out: &mut (u64, f64),
    ) {
        let k = poses.len();
        if k == boxes.len() {
            out.0 += 1;
            out.1 = out.1.min(hull_perimeter(boxes, poses));
            return;
        }
        for &t in thetas {
            let m = boxes[k].polygon().transformed(&Pose::new(0.0, 0.0, t));
            let obstacles: Vec<ConvexPolygon> = (0..k)
                .map(|j| cspace_obstacle(&boxes[j].polygon().transformed(&poses[j]), &m))
                .collect();
            let rings: Vec<&[geom::DVec2]> = obstacles.iter().map(|o| o.vertices()).collect();
            let ring = if k == 1 {
                rings[0].to_vec()
            } else {
                outer_boundary(&rings).unwrap()
            };
            for c in ClosedBoundary::new(&ring).unwrap().samples(res) {
                poses.push(Pose {
                    position: c,
                    heading: t,
                });
                level(boxes, thetas, res, poses, out);
                poses.pop();
            }
        }
    }
    let thetas: Vec<f64> = (0..)
        .map(|j| (j as f64 * dtheta_deg).to_radians())
        .take_while(|&t| t < std::f64::consts::PI - 1e-12)
        .collect();
    let mut out = (0, f64::INFINITY);
    level(boxes, &thetas, res, &mut vec![Pose::default()], &mut out);
    out
}

/// Regression: two boxes indexed past the end of the box list (box 2 is already the last box,
/// but the parallel split assumed a level below it) and panicked.
#[test]
fn issue_two_boxes_panicked() {
    let b = boxes("1.0x0.5,0.8x0.4");
    let spec = Spec::new(b.clone(), 15f64.to_radians(), 0.1).unwrap();
    let fast = enumerate(&spec, Options::default()).unwrap();
    let (count, best) = naive_n(&b, 15.0, 0.1);
    // 12 orientations × 54 samples (5.4 m / 0.1 m is an exact multiple: the tie rule);
    // bench/python/analyze_config.py --count-tie 1e-9 counts the same.
    assert_eq!((fast.arrangements, count), (648, 648));
    assert!((fast.min_perimeter - best).abs() < 1e-9);
    assert!(
        (best - 3.6246211251235314).abs() < 1e-9,
        "Python reference minimum"
    );
    assert!(!fast.local_minima.is_empty());
}
