//! Pullers with a body of their own (`radius`, `mass`): a disk that rests on the floor,
//! collides with boxes and holds a rope end at its centre; and the bad input around it.

use lab::scenario::{built_in, load, PullerSlot, Scenario};
use physics::{DVec2, World, STANDARD_GRAVITY as G};

fn scenario(text: &str) -> Scenario {
    load(text, &[]).unwrap_or_else(|e| panic!("{e}"))
}

fn body_of(sc: &Scenario, puller: usize) -> usize {
    match sc.puller_slots()[puller] {
        PullerSlot::Body(b) => b,
        other => panic!("puller {} is {other:?}", puller + 1),
    }
}

/// Signed gap between a disk (centre `c`, radius `r`) and an axis-aligned-in-its-frame box
/// of half extents `half` at `pose` (centre, heading), m.
fn disk_box_gap(c: DVec2, r: f64, centre: DVec2, heading: f64, half: DVec2) -> f64 {
    let local = DVec2::from_angle(-heading).rotate(c - centre);
    let q = local.abs() - half;
    let outside = q.max(DVec2::ZERO).length();
    let inside = q.x.max(q.y).min(0.0);
    outside + inside - r
}

/// A 5 kg box at the origin (μs 0.5, μk 0.4), a 1.3 m rope from its right face to a 30 kg
/// puller body of radius 0.2 m driven at 0.3 m/s along +x with a 200 N limit.
const TOW: &str = r#"
name = "tow"
[world]
duration = 6.0
[[box]]
size = [0.4, 0.4]
mass = 5.0
[rope]
segments = 40
path = [[0.2, 0.0], [1.5, 0.0]]
start = { box = { index = 1, at = [0.2, 0.0] } }
end = { puller = 1 }
[[puller]]
position = [1.5, 0.0]
radius = 0.2
mass = 30.0
velocity = [0.3, 0.0]
max_force = [200.0, 200.0]
"#;

#[test]
fn a_velocity_puller_body_tows_a_box_at_its_target() {
    let sc = scenario(TOW);
    let body = body_of(&sc, 0);
    let (report, world) = lab::sim::run(&sc, None, 1).unwrap();
    let s = world.state();
    // The drive has the power (200 N against 19.6 N of kinetic friction): it holds its
    // target exactly, along x only.
    let v = s.body_velocity[body];
    assert!((v.x - 0.3).abs() < 1e-9 && v.y.abs() < 1e-9, "drive at {v}");
    assert!(s.body_position[body].y.abs() < 1e-9);
    // It towed the box: about 0.3 m/s × 6 s, less the start.
    let moved = s.body_position[0].x;
    assert!(moved > 1.6 && moved < 1.8, "the box moved {moved} m");
    assert!(
        (s.body_velocity[0].x - 0.3).abs() < 5e-3,
        "{}",
        s.body_velocity[0]
    );
    // The rope carries the box's kinetic friction plus its own floor drag, at the body.
    let rope = world.model().ropes[0].clone();
    let expected = 0.4 * 5.0 * G + rope.floor_friction * rope.linear_density * rope.length * G;
    let at_body = s.rope_end_force[0].length();
    assert!(
        (at_body - expected).abs() < 0.03 * expected,
        "{at_body} N at the body, expected {expected} N"
    );
    // The report's box speed is the box's, not the puller body's.
    assert!((report.max_box_speed_end - s.body_velocity[0].length()).abs() < 1e-12);
}

#[test]
fn a_puller_body_that_touches_nothing_moves_as_a_point_puller_of_its_mass() {
    // With no floor friction of its own and no contact, a body's world-frame drive and the
    // rope tied at its centre are a point puller's: the same numbers, to rounding.
    let drives = scenario(built_in("tightening-drives").unwrap());
    let points = load(
        built_in("tightening").unwrap(),
        &["puller.1.mass=30.0".into(), "puller.2.mass=30.0".into()],
    )
    .unwrap();
    let (a, wa) = lab::sim::run(&drives, None, 1).unwrap();
    let (b, wb) = lab::sim::run(&points, None, 1).unwrap();
    for (p, q) in a.final_poses.iter().zip(&b.final_poses) {
        assert!(
            (p.x - q.x).abs() < 1e-9 && (p.y - q.y).abs() < 1e-9,
            "{p:?} vs {q:?}"
        );
    }
    let pa = lab::sim::puller_positions(&drives.puller_slots(), &wa);
    let pb = lab::sim::puller_positions(&points.puller_slots(), &wb);
    for (p, q) in pa.iter().zip(&pb) {
        assert!(p.distance(*q) < 1e-9, "{p} vs {q}");
    }
    assert!((a.max_tension_end - b.max_tension_end).abs() < 1e-6);
}

/// A 5 kg box at the origin (fixed with `fixed`), a puller body of radius 0.2 m at x = 1
/// driven toward it at 0.5 m/s with a 100 N limit; its 5 m rope runs above the box to a
/// fixed point puller ahead, so it only slackens.
fn ram(box_fixed: bool) -> String {
    format!(
        r#"
name = "ram"
[world]
duration = 4.0
[[box]]
size = [0.4, 0.4]
mass = 5.0
fixed = {box_fixed}
[rope]
segments = 60
path = [[1.0, 0.0], [1.0, 1.0], [-3.0, 1.0]]
start = {{ puller = 1 }}
end = {{ puller = 2 }}
[[puller]]
position = [1.0, 0.0]
radius = 0.2
mass = 30.0
velocity = [-0.5, 0.0]
max_force = [100.0, 100.0]
[[puller]]
position = [-3.0, 1.0]
fixed = true
"#
    )
}

/// Steps `world` for `seconds`, returning the deepest overlap of puller body `body` and box 0
/// seen after any step, m (0 if they never overlapped).
fn deepest_overlap(world: &mut World, body: usize, seconds: f64) -> f64 {
    let half = DVec2::new(0.2, 0.2);
    let mut deepest = 0.0f64;
    while world.time() < seconds {
        world.step().unwrap();
        let s = world.state();
        let gap = disk_box_gap(
            s.body_position[body],
            0.2,
            s.body_position[0],
            s.body_angle[0],
            half,
        );
        deepest = deepest.max(-gap);
    }
    deepest
}

#[test]
fn a_puller_body_pushes_a_box_and_stops_at_a_wall() {
    // A free box: pushed ahead of the drive at its speed (100 N beats 19.6 N of friction).
    let sc = scenario(&ram(false));
    let body = body_of(&sc, 0);
    let mut w = sc.build_world().unwrap();
    let deepest = deepest_overlap(&mut w, body, 4.0);
    let s = w.state();
    assert!(deepest < 2e-3, "overlapped the box by {deepest} m");
    assert!(s.body_position[0].x < -0.8, "box at {}", s.body_position[0]);
    assert!(s.body_position[body].x > s.body_position[0].x + 0.39);
    assert!(
        (s.body_velocity[0].x + 0.5).abs() < 0.02,
        "{}",
        s.body_velocity[0]
    );

    // A fixed box: the drive stalls against it and stays outside.
    let sc = scenario(&ram(true));
    let mut w = sc.build_world().unwrap();
    let deepest = deepest_overlap(&mut w, body, 4.0);
    let s = w.state();
    assert!(deepest < 2e-3, "overlapped the wall by {deepest} m");
    assert!(
        (s.body_position[body].x - 0.4).abs() < 2e-3,
        "{}",
        s.body_position[body]
    );
    assert!(s.body_velocity[body].length() < 1e-3);
}

/// A rope from puller 1, fixed at the origin (a post of radius 0.3 m with `post`, else a
/// point), to a point drive pulling it away along +x with a 30 N limit.
fn post(post: bool) -> Scenario {
    let radius = if post { "radius = 0.3" } else { "" };
    scenario(&format!(
        r#"
name = "post"
[world]
duration = 3.0
[rope]
segments = 50
path = [[0.0, 0.0], [2.0, 0.0]]
start = {{ puller = 1 }}
end = {{ puller = 2 }}
[[puller]]
position = [0.0, 0.0]
{radius}
fixed = true
[[puller]]
position = [2.0, 0.0]
velocity = [0.5, 0.0]
max_force = [30.0, 30.0]
"#
    ))
}

#[test]
fn a_fixed_puller_body_stays_put_under_tension() {
    let sc = post(true);
    let body = body_of(&sc, 0);
    let (report, world) = lab::sim::run(&sc, None, 1).unwrap();
    let s = world.state();
    assert_eq!(s.body_position[body], DVec2::ZERO);
    assert_eq!(s.body_angle[body], 0.0);
    // The drive stalled: the post holds the full 30 N.
    let at_post = s.rope_start_force[0].length();
    assert!((at_post - 30.0).abs() < 0.5, "{at_post} N at the post");
    assert!(s.puller_velocity[0].length() < 1e-3);
    // Tied at the post's centre, the rope is not pushed out of the post it starts inside:
    // it lies and stretches exactly as a rope tied to a fixed point there.
    let (point_report, point_world) = lab::sim::run(&post(false), None, 1).unwrap();
    assert_eq!(report.max_stretch, point_report.max_stretch);
    let rope = physics::RopeId::from_index(0);
    for (p, q) in world
        .rope_nodes(rope)
        .iter()
        .zip(point_world.rope_nodes(rope))
    {
        assert!(p.distance(*q) < 1e-12, "{p} vs {q}");
    }
}

#[test]
fn replays_and_traces_show_puller_bodies() {
    let sc = scenario(built_in("tightening-drives").unwrap());
    let world = sc.build_world().unwrap();
    let slots = sc.puller_slots();
    let mut rec = lab::replay::WorldRecorder::with_pullers(&world, "t", 30.0, &slots).unwrap();
    rec.record(&world).unwrap();
    let replay = rec.finish(&world).unwrap();
    assert_eq!(replay.boxes.len(), 3);
    assert_eq!(replay.robots.len(), 2);
    for (k, r) in replay.robots.iter().enumerate() {
        assert_eq!(r.name, format!("puller {}", k + 1));
        assert_eq!(r.shape, lab::replay::RobotKind::Disk { radius_m: 0.2 });
    }
    assert_eq!(replay.frames[0].states[0], "drive 0.20 m/s");

    let dir = std::env::temp_dir().join(format!("cordon-puller-body-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("trace.jsonl");
    let short = load(
        built_in("tightening-drives").unwrap(),
        &["world.duration=0.1".into()],
    )
    .unwrap();
    lab::sim::run(&short, Some(&trace), 1).unwrap();
    let text = std::fs::read_to_string(&trace).unwrap();
    let first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(first["boxes"].as_array().unwrap().len(), 3);
    assert_eq!(first["pullers"].as_array().unwrap().len(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 10 kg puller body of radius 0.1 m pulled along +x by a constant 20 N, holding a taut
/// 1 m rope tied to a fixed point at the origin; `friction` adds its floor friction fields.
fn hauled(friction: &str) -> Scenario {
    scenario(&format!(
        r#"
name = "hauled"
[world]
duration = 3.0
[rope]
segments = 20
path = [[0.0, 0.0], [1.0, 0.0]]
start = {{ puller = 1 }}
end = {{ puller = 2 }}
[[puller]]
position = [0.0, 0.0]
fixed = true
[[puller]]
position = [1.0, 0.0]
radius = 0.1
mass = 10.0
force = [20.0, 0.0]
{friction}
"#
    ))
}

#[test]
fn a_force_puller_body_pulls_with_its_force_unless_its_floor_holds_it() {
    // On wheels (the default, no floor friction): the rope holds the whole 20 N.
    let sc = hauled("");
    let body = body_of(&sc, 1);
    let (_, world) = lab::sim::run(&sc, None, 1).unwrap();
    let s = world.state();
    let at_body = s.rope_end_force[0];
    assert!(
        (at_body.x + 20.0).abs() < 0.5 && at_body.y.abs() < 1e-6,
        "{at_body}"
    );
    assert!(
        s.body_velocity[body].length() < 1e-2,
        "{}",
        s.body_velocity[body]
    );

    // With μs = 0.5 its floor holds up to 49 N: it does not move, and the rope carries
    // little of the pull. (Taut rope and static floor share it indeterminately; the rope,
    // solved first each substep, takes about 1 %.)
    let sc = hauled("floor_static_friction = 0.5\nfloor_kinetic_friction = 0.4");
    let (_, world) = lab::sim::run(&sc, None, 1).unwrap();
    let s = world.state();
    assert_eq!(s.body_position[body], DVec2::new(1.0, 0.0));
    assert!(
        s.rope_end_force[0].length() < 1.0,
        "{}",
        s.rope_end_force[0]
    );
}

fn refused(overrides: &[&str], field: &str) {
    let set: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match load(built_in("tightening-drives").unwrap(), &set) {
        Ok(_) => panic!("{overrides:?} was accepted"),
        Err(e) => assert!(e.field == field, "{overrides:?}: {e} does not name {field}"),
    }
}

#[test]
fn bad_puller_bodies_name_the_field() {
    refused(&["puller.2.radius=0"], "puller.2.radius");
    refused(&["puller.2.radius=-0.2"], "puller.2.radius");
    refused(&["puller.2.radius=nan"], "puller.2.radius");
    refused(&["puller.2.radius=inf"], "puller.2.radius");
    refused(&["puller.2.radius=0.001"], "puller.2.radius");
    refused(&["puller.2.radius=20"], "puller.2.radius");
    refused(
        &["puller.1.floor_static_friction=-1"],
        "puller.1.floor_static_friction",
    );
    refused(
        &[
            "puller.1.floor_static_friction=0.2",
            "puller.1.floor_kinetic_friction=0.3",
        ],
        "puller.1.floor_kinetic_friction",
    );
    // Over box 1 (at [-0.7, 0], 0.6 × 0.4): by 0.1 m.
    refused(&["puller.1.position=[-0.7, 0.3]"], "puller.1.position");
    // Over the other puller's body.
    refused(&["puller.2.position=[-0.2, 1.8]"], "puller.2.position");
    // Friction for a body a point puller does not have.
    let point = |o: &str| {
        let set = vec![o.to_string()];
        load(built_in("tightening").unwrap(), &set)
            .unwrap_err()
            .field
    };
    assert_eq!(
        point("puller.1.floor_static_friction=0.3"),
        "puller.1.floor_static_friction"
    );
    // A typo is refused, not ignored.
    assert_eq!(point("puller.1.radus=0.2"), "puller.1.radus");
    // Touching a box is not overlapping it: box 1's top face is at y = 0.2.
    load(
        built_in("tightening-drives").unwrap(),
        &[
            "puller.1.position=[-0.7, 0.4]".into(),
            "puller.1.radius=0.2".into(),
        ],
    )
    .map(|_| ())
    .unwrap_or_else(|e| panic!("{e}"));
}
