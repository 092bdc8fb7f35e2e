//! The two-box analysis of the paper's section 3.1: frame, hull, classes, closed forms and
//! their gradients, the census and the minima.

use analysis::two_box::{
    census, evaluate, find_minima, rigid_check, sweep_minima, ArrangementClass, CensusOptions,
    Contact, ContactKind, MinimaOptions, Name, PaperClass, RigidOptions, SweepOptions, TwoBoxDims,
    Vertices,
};
use geom::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// A random arrangement from the census distribution: dims log-uniform in [0.02, 20],
/// p uniform in [0, 1], θ uniform in [0, π/2).
fn random_case(rng: &mut ChaCha8Rng) -> (TwoBoxDims, f64, f64) {
    let mut dim = || rng.gen_range(0.02f64.ln()..20f64.ln()).exp();
    let dims = TwoBoxDims::new(dim(), dim(), dim()).unwrap();
    (
        dims,
        rng.gen_range(0.0..=1.0),
        rng.gen_range(0.0..FRAC_PI_2),
    )
}

fn names(text: &str) -> Vec<Name> {
    text.split(',').map(|s| Name::parse(s).unwrap()).collect()
}

#[test]
fn dims_are_validated_and_errors_name_the_field() {
    assert!(TwoBoxDims::new(0.5, 0.6, 0.3).is_ok());
    assert!(TwoBoxDims::new(1e-3, 1e3, 1.0).is_ok());
    for (w1, l2, w2, field) in [
        (0.0, 1.0, 1.0, "w1"),
        (-1.0, 1.0, 1.0, "w1"),
        (1.0, f64::NAN, 1.0, "l2"),
        (1.0, f64::INFINITY, 1.0, "l2"),
        (1.0, 1.0, 1e-4, "w2"),
        (1.0, 1.0, 1e4, "w2"),
    ] {
        let err = TwoBoxDims::new(w1, l2, w2).unwrap_err();
        assert_eq!(err.field(), field, "{err}");
        assert!(err.to_string().starts_with(field));
    }
}

#[test]
fn contacts_are_validated() {
    assert!(Contact::new(0.0, 0.0).is_ok());
    assert!(Contact::new(1.0, FRAC_PI_2).is_ok());
    assert_eq!(Contact::new(-0.1, 0.0).unwrap_err().field(), "p");
    assert_eq!(Contact::new(f64::NAN, 0.0).unwrap_err().field(), "p");
    assert_eq!(Contact::new(0.5, 1.6).unwrap_err().field(), "theta");
    assert_eq!(
        Contact::from_degrees(0.5, 90.5).unwrap_err().field(),
        "theta_deg"
    );
    assert_eq!(Contact::from_degrees(0.5, 90.0).unwrap().theta(), FRAC_PI_2);
}

#[test]
fn vertices_follow_the_design_frame() {
    let dims = TwoBoxDims::new(0.5, 0.6, 0.3).unwrap();
    let (p, theta) = (0.25, 0.4f64);
    let v = dims.vertices(p, theta);
    let close = |a: DVec2, b: DVec2| assert!(a.distance(b) < 1e-15, "{a} vs {b}");
    close(v.get(Name::A1), DVec2::new(0.0, -0.5));
    close(v.get(Name::A2), DVec2::new(0.0, 0.0));
    close(v.get(Name::A3), DVec2::new(1.0, 0.0));
    close(v.get(Name::A4), DVec2::new(1.0, -0.5));
    let b1 = DVec2::new(0.75, 0.0);
    close(v.get(Name::B1), b1);
    close(
        v.get(Name::B4),
        b1 + 0.6 * DVec2::new(theta.cos(), theta.sin()),
    );
    close(
        v.get(Name::B2),
        b1 + 0.3 * DVec2::new(-theta.sin(), theta.cos()),
    );
    close(
        v.get(Name::B3),
        v.get(Name::B2) + v.get(Name::B4) - v.get(Name::B1),
    );
    // B is an l2 × w2 rectangle above A's edge: both boxes' corner cycles are clockwise.
    let b = |n| v.get(n);
    assert!((b(Name::B1).distance(b(Name::B4)) - 0.6).abs() < 1e-15);
    assert!((b(Name::B1).distance(b(Name::B2)) - 0.3).abs() < 1e-15);
    assert!(
        (b(Name::B4) - b(Name::B1))
            .dot(b(Name::B2) - b(Name::B1))
            .abs()
            < 1e-15
    );
    assert!(geom::orient(b(Name::B1), b(Name::B2), b(Name::B3)) < 0.0);
    assert!(geom::orient(b(Name::A1), b(Name::A2), b(Name::A3)) < 0.0);
}

#[test]
fn box_edges_and_their_lengths() {
    let dims = TwoBoxDims::new(0.5, 0.6, 0.3).unwrap();
    use Name::*;
    for (a, b, len) in [
        (A1, A2, 0.5),
        (A2, A3, 1.0),
        (A3, A4, 0.5),
        (A4, A1, 1.0),
        (B1, B2, 0.3),
        (B2, B3, 0.6),
        (B3, B4, 0.3),
        (B4, B1, 0.6),
    ] {
        assert_eq!(dims.edge_length(a, b), Some(len));
        assert_eq!(dims.edge_length(b, a), Some(len));
    }
    assert_eq!(dims.edge_length(A1, A3), None);
    assert_eq!(dims.edge_length(B2, B4), None);
    assert_eq!(dims.edge_length(A1, B1), None);
}

#[test]
fn closed_form_equals_the_hull_perimeter() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20_000 {
        let (dims, p, theta) = random_case(&mut rng);
        let v = dims.vertices(p, theta);
        let direct = v.hull_perimeter();
        let form = v.class().closed_form(dims);
        let closed = form.value(p, theta);
        assert!(
            (closed - direct).abs() <= 1e-12 * direct,
            "{dims:?} p {p} θ {theta}: {closed} vs {direct} ({})",
            form.formula()
        );
        // The constant part is the box edges on the hull, each a real box edge.
        let edges: f64 = form.edges().iter().map(|e| e.length).sum();
        assert_eq!(edges, form.constant());
        for e in form.edges() {
            assert_eq!(dims.edge_length(e.from, e.to), Some(e.length));
        }
    }
}

#[test]
fn gradient_matches_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let h = 1e-6;
    let mut tested = 0;
    while tested < 3000 {
        let (dims, p, theta) = random_case(&mut rng);
        let v = dims.vertices(p, theta);
        let form = v.class().closed_form(dims);
        // The closed form is smooth except where a bridge has zero length.
        let shortest = form
            .bridges()
            .iter()
            .map(|b| v.get(b.a).distance(v.get(b.b)))
            .fold(f64::INFINITY, f64::min);
        if shortest < 1e-2 {
            continue;
        }
        let g = form.gradient(p, theta);
        let dp = (form.value(p + h, theta) - form.value(p - h, theta)) / (2.0 * h);
        let dt = (form.value(p, theta + h) - form.value(p, theta - h)) / (2.0 * h);
        let scale = 1.0 + g.norm();
        assert!((g.p - dp).abs() < 1e-6 * scale, "∂p {} vs {dp}", g.p);
        assert!(
            (g.theta - dt).abs() < 1e-6 * scale,
            "∂θ {} vs {dt}",
            g.theta
        );
        tested += 1;
    }
}

/// The paper's s1 and s5, typed in from section 3.1 (here only, as an independent check).
fn paper_s1(w1: f64, l2: f64, w2: f64, p: f64, th: f64) -> f64 {
    let (s, c) = th.sin_cos();
    let g1 = (p * p - 2.0 * p + 1.0 + w2 * w2 - 2.0 * w2 * s + 2.0 * p * w2 * s).sqrt();
    let h1 = (w1 * w1 + l2 * l2 + p * p + 2.0 * w1 * l2 * s - 2.0 * p * l2 * c).sqrt();
    1.0 + w1 + l2 + w2 + g1 + h1
}

fn paper_s5(w1: f64, l2: f64, w2: f64, p: f64, th: f64) -> f64 {
    let (s, c) = th.sin_cos();
    let t1 = -2.0 * w2 * s + 2.0 * l2 * c + 2.0 * p * w2 * s - 2.0 * p * l2 * c;
    let g2 = (p * p - 2.0 * p + 1.0 + w2 * w2 + l2 * l2 + t1).sqrt();
    let h3 = (w2 * w2 + l2 * l2 + p * p + 2.0 * p * w2 * s - 2.0 * p * l2 * c).sqrt();
    1.0 + 2.0 * w1 + g2 + h3
}

#[test]
fn paper_s1_and_s5_equal_the_hull_perimeter_in_their_classes() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut n1, mut n5) = (0, 0);
    for _ in 0..50_000 {
        let (dims, p, theta) = random_case(&mut rng);
        let v = dims.vertices(p, theta);
        let (w1, l2, w2) = (dims.w1(), dims.l2(), dims.w2());
        let direct = v.hull_perimeter();
        let class = v.class();
        let form = class.closed_form(dims).value(p, theta);
        match class.paper_label() {
            Some(PaperClass::A1) => {
                let s1 = paper_s1(w1, l2, w2, p, theta);
                assert!((s1 - direct).abs() <= 1e-12 * direct, "{s1} vs {direct}");
                assert!((s1 - form).abs() <= 1e-12 * direct);
                n1 += 1;
            }
            Some(PaperClass::A5) => {
                let s5 = paper_s5(w1, l2, w2, p, theta);
                assert!((s5 - direct).abs() <= 1e-12 * direct, "{s5} vs {direct}");
                assert!((s5 - form).abs() <= 1e-12 * direct);
                n5 += 1;
            }
            _ => {}
        }
    }
    assert!(n1 > 1000 && n5 > 1000, "A1 {n1}, A5 {n5} samples");
}

#[test]
fn paper_sequences_are_clockwise_in_this_frame() {
    // The census's example of each found paper class: the printed sequence, traversed as
    // printed, encloses negative signed area, and its reversal is the hull's class.
    let result = census(&CensusOptions::new(20_000, 5, FRAC_PI_4).unwrap());
    let mut checked = 0;
    for c in &result.classes {
        let Some(label) = c.paper_label else { continue };
        let e = c.example;
        let dims = TwoBoxDims::new(e.w1, e.l2, e.w2).unwrap();
        let v = dims.vertices(e.p, e.theta_deg.to_radians());
        let pts: Vec<DVec2> = label.as_printed().iter().map(|&n| v.get(n)).collect();
        let area2: f64 = (0..pts.len())
            .map(|i| geom::cross(pts[i], pts[(i + 1) % pts.len()]))
            .sum();
        assert!(area2 < 0.0, "{label} printed order has area {area2}");
        assert_eq!(v.class(), label.class());
        // Read as counter-clockwise, the printed order is the hull's class reversed.
        let as_ccw = ArrangementClass::from_ccw(label.as_printed()).unwrap();
        assert_ne!(as_ccw, v.class());
        assert!(as_ccw.same_cycle_up_to_reversal(&v.class()));
        checked += 1;
    }
    assert_eq!(checked, 8);
}

#[test]
fn the_four_inequalities_predict_the_class() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for _ in 0..20_000 {
        let (dims, p, theta) = random_case(&mut rng);
        let v = dims.vertices(p, theta);
        assert_eq!(
            ArrangementClass::predict(dims, p, theta),
            v.class(),
            "{dims:?} p {p} θ {theta}"
        );
    }
}

#[test]
fn b1_is_never_on_the_hull_and_a1_a4_b3_always_are() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    for _ in 0..20_000 {
        let (dims, p, theta) = random_case(&mut rng);
        let hull = dims.vertices(p, theta).hull_names();
        assert_eq!(hull[0], Name::A1, "the hull starts at the lowest point");
        assert!(!hull.contains(&Name::B1));
        assert!(hull.contains(&Name::A4) && hull.contains(&Name::B3));
    }
}

#[test]
fn census_finds_eight_paper_classes_and_one_more() {
    let extra = ArrangementClass::parse_ccw("a1,a4,a3,b3,b2").unwrap();
    for theta_max in [FRAC_PI_4, FRAC_PI_2] {
        let result = census(&CensusOptions::new(30_000, 2, theta_max).unwrap());
        assert_eq!(result.classes.iter().map(|c| c.count).sum::<u64>(), 30_000);
        assert_eq!(result.classes.len(), 9);
        assert_eq!(result.paper_classes_not_found, vec![PaperClass::A4]);
        let unlabelled: Vec<_> = result
            .classes
            .iter()
            .filter(|c| c.paper_label.is_none())
            .collect();
        assert_eq!(unlabelled.len(), 1);
        assert_eq!(unlabelled[0].hull, extra);
        // Its condition: l2 < p cos θ (so l2 < 1) and w2 sin θ > 1 − p.
        assert!(unlabelled[0].ranges.l2.max < 1.0);
        let e = unlabelled[0].example;
        let th = e.theta_deg.to_radians();
        assert!(e.l2 < e.p * th.cos() && e.w2 * th.sin() > 1.0 - e.p);
        for c in &result.classes {
            assert!(c.ranges.theta_deg.max < theta_max.to_degrees());
            let ex = c.example;
            let dims = TwoBoxDims::new(ex.w1, ex.l2, ex.w2).unwrap();
            assert_eq!(
                dims.vertices(ex.p, ex.theta_deg.to_radians()).class(),
                c.hull
            );
        }
    }
}

#[test]
fn census_is_deterministic_across_thread_counts() {
    let opts = CensusOptions::new(40_000, 77, FRAC_PI_2).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| census(&opts));
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| census(&opts));
    assert_eq!(one, two);
    let other = census(&CensusOptions::new(40_000, 78, FRAC_PI_2).unwrap());
    assert_ne!(one, other);
}

#[test]
fn census_of_fixed_boxes_shows_where_the_45_degree_restriction_matters() {
    // A long B (l2 = 3): a3 is on the hull only when l2 cos θ < p, i.e. θ > 70.5°, so
    // classes with a3 need θ > 45° for this labelling.
    let dims = TwoBoxDims::new(0.3, 3.0, 0.4).unwrap();
    let run = |theta_max| {
        census(
            &CensusOptions::new(20_000, 9, theta_max)
                .unwrap()
                .with_fixed_dims(dims),
        )
    };
    let (narrow, full) = (run(FRAC_PI_4), run(FRAC_PI_2));
    assert_eq!(narrow.dims, Some(dims));
    for c in narrow.classes.iter().chain(&full.classes) {
        assert_eq!((c.example.w1, c.example.l2, c.example.w2), (0.3, 3.0, 0.4));
    }
    let has_a3 = |c: &analysis::two_box::ClassCount| c.hull.names().contains(&Name::A3);
    assert!(!narrow.classes.iter().any(has_a3));
    assert!(full.classes.iter().any(has_a3));
    assert!(full.classes.len() > narrow.classes.len());
}

#[test]
fn census_options_are_validated() {
    assert_eq!(
        CensusOptions::new(0, 1, FRAC_PI_4).unwrap_err().field(),
        "samples"
    );
    assert_eq!(
        CensusOptions::new(1, 1, 0.0).unwrap_err().field(),
        "theta_max"
    );
    assert_eq!(
        CensusOptions::new(1, 1, 2.0).unwrap_err().field(),
        "theta_max"
    );
}

#[test]
fn paper_a4_occurs_only_with_b4_on_a3() {
    // θ = 0, p = l2: B flush on A with the right sides aligned; a3 = b4 lies on the hull
    // edge a4b3. Any tilt or slide leaves A4.
    let dims = TwoBoxDims::new(0.5, 0.4, 0.3).unwrap();
    let at = |p: f64, th: f64| dims.vertices(p, th).class();
    assert_eq!(at(0.4, 0.0).paper_label(), Some(PaperClass::A4));
    assert_ne!(at(0.4, 1e-9).paper_label(), Some(PaperClass::A4));
    assert_ne!(at(0.4 + 1e-9, 0.0).paper_label(), Some(PaperClass::A4));
    assert_ne!(at(0.4 - 1e-9, 0.0).paper_label(), Some(PaperClass::A4));
}

#[test]
fn coincident_corners_lie_on_straight_hull_edges() {
    let dims = TwoBoxDims::new(0.5, 0.6, 0.3).unwrap();
    // p = 0: b1 = a3; p = 1: b1 = a2. Neither name is a hull vertex (the point is inside
    // a straight hull edge or inside the hull), and b1 never appears.
    for (p, theta, shared) in [
        (0.0, 0.3, Name::A3),
        (0.0, 0.0, Name::A3),
        (0.0, FRAC_PI_2, Name::A3),
        (1.0, 0.3, Name::A2),
        (1.0, 0.0, Name::A2),
    ] {
        let v: Vertices = dims.vertices(p, theta);
        assert_eq!(v.get(Name::B1), v.get(shared));
        let hull = v.hull_names();
        assert!(
            !hull.contains(&shared) && !hull.contains(&Name::B1),
            "{hull:?}"
        );
    }
    // θ = 90°, p = 1 − w2: b2 = a2 exactly; both lie on the hull edge a1b3, dropped.
    let dims = TwoBoxDims::new(0.5, 0.6, 0.25).unwrap();
    let v = dims.vertices(0.75, FRAC_PI_2);
    assert_eq!(v.get(Name::B2), v.get(Name::A2));
    assert_eq!(
        v.class(),
        ArrangementClass::parse_ccw("a1,a4,a3,b4,b3").unwrap()
    );
}

#[test]
fn classes_are_validated_and_canonical() {
    use Name::*;
    let a = ArrangementClass::from_ccw(&[B3, B2, A2, A1, A4, B4]).unwrap();
    assert_eq!(a.names(), &[A1, A4, B4, B3, B2, A2]);
    assert_eq!(a.to_string(), "a1,a4,b4,b3,b2,a2");
    assert_eq!(a.paper_label(), Some(PaperClass::A1));
    assert_eq!(a.reversed().names(), &[A1, A2, B2, B3, B4, A4]);
    assert_eq!(
        a.reversed().paper_label(),
        None,
        "labels match the orientation"
    );
    assert!(a.same_cycle_up_to_reversal(&a.reversed()));
    for bad in ["a1,a3,b3", "a1,a4", "a1,a4,b3,a1", "a1,a4,b3,x9"] {
        let err = ArrangementClass::parse_ccw(bad).unwrap_err();
        assert_eq!(err.field(), "class", "{bad}");
    }
    assert_eq!(names("a1,b2"), vec![A1, B2]);
    for pc in PaperClass::ALL {
        assert_eq!(PaperClass::parse(pc.label()), Some(pc));
        assert_eq!(pc.class().paper_label(), Some(pc));
    }
}

#[test]
fn formula_is_written_from_the_sequence() {
    let dims = TwoBoxDims::new(0.5, 0.6, 0.3).unwrap();
    let f = |pc: PaperClass| pc.class().closed_form(dims).formula();
    assert_eq!(f(PaperClass::A1), "1 + w1 + l2 + w2 + |a4b4| + |b2a2|");
    assert_eq!(f(PaperClass::A5), "1 + 2·w1 + |a3b3| + |b3a2|");
    assert_eq!(f(PaperClass::A9), "1 + l2 + w2 + |a4b4| + |b2a1|");
}

#[test]
fn evaluate_reports_consistent_numbers() {
    let dims = TwoBoxDims::new(0.5, 0.6, 0.3).unwrap();
    let e = evaluate(dims, Contact::from_degrees(0.5, 20.0).unwrap());
    assert_eq!(e.class, Some(PaperClass::A1));
    assert!((e.closed_form - e.perimeter).abs() < 1e-12);
    assert_eq!(e.vertices.len(), 8);
    assert_eq!(e.vertices["b1"], [0.5, 0.0]);
    let json = serde_json::to_value(&e).unwrap();
    assert_eq!(json["hull"][0], "a1");
    assert_eq!(json["class"], "A1");
}

#[test]
fn minima_of_a_short_box_are_centred_edge_edge_contacts() {
    let (w1, l2, w2) = (0.5, 0.6, 0.3);
    let dims = TwoBoxDims::new(w1, l2, w2).unwrap();
    let minima = find_minima(dims, &MinimaOptions::default());
    assert_eq!(minima.len(), 2, "{minima:#?}");
    for m in &minima {
        assert_eq!(m.contact, ContactKind::EdgeEdge);
        assert!(m.chart_edge && m.rigid_minimum, "{m:?}");
    }
    // θ = 0: B centred on A's edge; θ = 90°: B's w2 edge centred.
    let flat = minima.iter().find(|m| m.theta == 0.0).unwrap();
    assert!((flat.p - (1.0 + l2) / 2.0).abs() < 1e-9);
    let expected = 1.0 + 2.0 * w1 + l2 + 2.0 * (((1.0 - l2) / 2.0f64).powi(2) + w2 * w2).sqrt();
    assert!((flat.perimeter - expected).abs() < 1e-12);
    assert!((flat.overlap - l2).abs() < 1e-12);
    let upright = minima.iter().find(|m| m.theta == FRAC_PI_2).unwrap();
    assert!((upright.p - (1.0 - w2) / 2.0).abs() < 1e-9);
}

#[test]
fn chart_edge_minimum_of_a_long_box_is_not_a_rigid_minimum() {
    // l2 = 2 > 1: along θ = 0 the chart's perimeter falls all the way to p = 1 (b1 = a2);
    // the real minimum has B centred over A, with A's corners on B's edge (another chart).
    let dims = TwoBoxDims::new(0.3, 2.0, 0.5).unwrap();
    let minima = find_minima(dims, &MinimaOptions::default());
    let flat = minima.iter().find(|m| m.theta == 0.0).unwrap();
    assert_eq!(flat.p, 1.0);
    assert_eq!(flat.contact, ContactKind::EdgeEdge);
    assert!(flat.chart_edge);
    assert!(!flat.rigid_minimum);
    assert!(flat.gradient.p < 0.0, "the chart's slope points past p = 1");
}

#[test]
fn narrow_basin_on_the_chart_edge_is_found() {
    // A tall thin B (0.01 × 100) standing centred on a tall A: ∂s/∂θ = 0.01 at θ = 0 and the
    // basin is a small fraction of a grid cell wide in p, so only the 1-D edge scan finds it.
    let dims = TwoBoxDims::new(100.0, 0.01, 100.0).unwrap();
    let minima = find_minima(dims, &MinimaOptions::default());
    let standing = minima
        .iter()
        .find(|m| m.theta == 0.0)
        .expect("the standing minimum");
    assert!((standing.p - 0.505).abs() < 1e-9);
    assert_eq!(standing.contact, ContactKind::EdgeEdge);
    assert!(standing.rigid_minimum);
}

#[test]
fn rigid_check_tells_minima_from_other_points() {
    let dims = TwoBoxDims::new(0.5, 0.6, 0.3).unwrap();
    let opts = RigidOptions::default();
    assert!(rigid_check(dims, 0.8, 0.0, &opts).is_minimum);
    let tilted = rigid_check(dims, 0.5, 20f64.to_radians(), &opts);
    assert!(!tilted.is_minimum && tilted.worst_change < -1e-6);
    // Off-centre flush contact: sliding lowers the perimeter.
    assert!(!rigid_check(dims, 0.6, 0.0, &opts).is_minimum);
}

#[test]
fn sweep_finds_only_edge_edge_minima() {
    let opts = SweepOptions::new(6, 3, 5, MinimaOptions::default()).unwrap();
    let sweep = sweep_minima(&opts);
    assert_eq!(sweep.dims_tested, 6);
    assert_eq!(sweep.minima, sweep.edge_edge + sweep.not_edge_edge);
    assert_eq!(sweep.not_edge_edge, sweep.vertex_edge + sweep.vertex_vertex);
    assert_eq!(sweep.not_edge_edge, 0);
    assert!(sweep.minima >= 6);
    assert_eq!(sweep_minima(&opts), sweep, "deterministic");
    assert_eq!(
        SweepOptions::new(0, 3, 5, MinimaOptions::default())
            .unwrap_err()
            .field(),
        "sweep"
    );
}

#[test]
fn names_and_kinds_serialise_as_documented() {
    assert_eq!(serde_json::to_value(Name::B3).unwrap(), "b3");
    assert_eq!(serde_json::to_value(PaperClass::A7).unwrap(), "A7");
    assert_eq!(
        serde_json::to_value(ContactKind::VertexVertex).unwrap(),
        "vertex-vertex"
    );
    assert_eq!(
        serde_json::to_value(ContactKind::EdgeEdge).unwrap(),
        "edge-edge"
    );
}
