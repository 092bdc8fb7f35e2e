//! The HTML replay: recording a physics run, the embedded data, quantisation, refusals.

use geom::{DVec2, Pose};
use lab::replay::{
    embedded_json, from_world_run, render_html, write_html, BoxShape, Recorder, Replay,
    ReplayError, RobotShape, Role, Scene, WorldRecorder, FORMAT,
};

/// The `tightening` scenario's world (three boxes in a rope's U, pulled by two drives) with
/// a rope of `segments` segments.
fn tightening(segments: usize) -> physics::World {
    let text = lab::scenario::built_in("tightening").expect("built-in");
    lab::scenario::load(text, &[format!("rope.segments={segments}")])
        .expect("loads")
        .build_world()
        .expect("builds")
}

/// Steps the three-box scene for `seconds` and records it at 30 frames/s.
fn three_boxes_replay(seconds: f64) -> Replay {
    let mut world = tightening(40);
    from_world_run(&mut world, "three boxes, test", seconds, 30.0).expect("the run records")
}

/// Whether two JSON trees are equal, numbers within 1e-12 relative (serde_json's default
/// float parsing may differ from the written value in the last bit).
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value as V;
    match (a, b) {
        (V::Number(x), V::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= 1e-12 * x.abs().max(y.abs())
        }
        (V::Array(x), V::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_json(x, y))
        }
        (V::Object(x), V::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        _ => a == b,
    }
}

/// `a` and `b` hold the same data (see [`same_json`]); a plain assert_eq would print
/// megabytes on failure.
fn assert_same(a: &Replay, b: &Replay) {
    let (a, b) = (
        serde_json::to_value(a).unwrap(),
        serde_json::to_value(b).unwrap(),
    );
    assert!(same_json(&a, &b), "the replays differ");
}

fn parse_back(html: &str) -> Replay {
    let json = embedded_json(html).expect("the page embeds its data");
    serde_json::from_str(json).expect("the embedded JSON parses back")
}

#[test]
fn a_physics_run_round_trips_through_the_html() {
    let replay = three_boxes_replay(1.0);
    // 60 Hz steps from t = 0 to 1 s at 30 frames/s: frames at 0, 1/30, …, 1 s.
    assert_eq!(replay.frames.len(), 31);
    assert_eq!(replay.boxes.len(), 3);
    assert_eq!(
        replay.robots.len(),
        2,
        "the two pullers are drawn as robots"
    );
    assert!(
        replay.robots.iter().all(|r| r.role == Role::Puller),
        "and known as pullers, so the page calls them so"
    );
    assert_eq!(replay.rope_segments, vec![40]);
    let html = render_html(&replay).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<canvas id=\"floor\""));
    let back = parse_back(&html);
    assert_same(&back, &replay);
    assert_eq!(back.format, FORMAT);
    assert!(back.frames.windows(2).all(|w| w[0].time_s < w[1].time_s));
    assert!((back.frames.last().unwrap().time_s - 1.0).abs() < 1e-9);
    for f in &back.frames {
        assert_eq!(f.rope_mm.len(), 2 * 41);
        assert_eq!(f.tension_dn.len(), 40);
        assert_eq!(f.states, vec!["drive 0.20 m/s"; 2]);
    }
    // The pullers move in +y at 0.2 m/s while the rope is slack, so y grows.
    let y0 = back.frames[0].robots[0].y_m();
    let y1 = back.frames.last().unwrap().robots[0].y_m();
    assert!(y1 > y0, "puller 1 went from y = {y0} to {y1} m");
}

#[test]
fn the_page_is_self_contained() {
    let html = render_html(&three_boxes_replay(0.2)).unwrap();
    for external in ["http://", "https://", "<link", "src=", "@import", "url("] {
        assert!(
            !html.contains(external),
            "the page refers outside itself: {external}"
        );
    }
    for hook in ["data-rendered", "play", "#t=", "speed"] {
        assert!(html.contains(hook), "{hook}");
    }
}

#[test]
fn frames_are_kept_at_the_frame_rate() {
    let scene = Scene {
        title: "rate".into(),
        boxes: vec![],
        robots: vec![],
        rope_segments: vec![],
    };
    // 25 frames/s from 60 Hz steps: the interval is not a multiple of the step, the
    // average rate is still 25/s.
    let mut rec = Recorder::new(scene, 25.0).unwrap();
    let mut kept = 0;
    for step in 0..=600 {
        let t = step as f64 / 60.0;
        if rec
            .push_frame(t, &[], &[], &[] as &[&str], &[], &[])
            .unwrap()
        {
            kept += 1;
        }
    }
    let replay = rec.finish().unwrap();
    assert_eq!(kept, replay.frames.len());
    assert_eq!(replay.frames.len(), 251, "0..=10 s at 25/s");
    let gaps: Vec<f64> = replay
        .frames
        .windows(2)
        .map(|w| w[1].time_s - w[0].time_s)
        .collect();
    assert!(gaps.iter().all(|&g| g > 0.0 && g <= 0.04 + 1.0 / 60.0));
}

#[test]
fn quantisation_error_is_bounded() {
    let scene = Scene {
        title: "quantisation".into(),
        boxes: vec![BoxShape::new("b", 0.5, 0.4)],
        robots: vec![RobotShape::rect("R", 0.4, 0.3, "#0072b2")],
        rope_segments: vec![3],
    };
    let mut rec = Recorder::new(scene, 10.0).unwrap();
    let mut pushed = Vec::new();
    for k in 0..50 {
        // Irregular values, well away from the quantisation grid.
        let t = k as f64 * 0.1;
        let a = (k as f64 * 0.7368).sin() * 3.21987;
        let boxes = [Pose::new(a, -a * 0.3337, a * 1.1113)];
        let robots = [Pose::new(-a + 0.0004, a * 0.5, -a)];
        let rope: Vec<DVec2> = (0..4)
            .map(|j| DVec2::new(a + j as f64 * 0.12345, a * j as f64 * 0.98765))
            .collect();
        let tension = [a.abs() * 17.777, 0.04999, 123.456];
        assert!(rec
            .push_frame(t, &boxes, &robots, &["s"], &rope, &tension)
            .unwrap());
        pushed.push((boxes, robots, rope, tension));
    }
    let back = parse_back(&render_html(&rec.finish().unwrap()).unwrap());
    assert_eq!(back.frames.len(), 50);
    for (f, (boxes, robots, rope, tension)) in back.frames.iter().zip(&pushed) {
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol + 1e-12;
        for (q, p) in f.boxes.iter().zip(boxes).chain(f.robots.iter().zip(robots)) {
            assert!(close(q.x_m(), p.position.x, 0.0005));
            assert!(close(q.y_m(), p.position.y, 0.0005));
            assert!(close(q.heading_rad(), p.heading, 0.0005));
        }
        for (i, p) in rope.iter().enumerate() {
            let (x, y) = f.rope_node_m(i);
            assert!(close(x, p.x, 0.0005) && close(y, p.y, 0.0005));
        }
        for (i, &t) in tension.iter().enumerate() {
            assert!(close(f.tension_n(i), t, 0.05), "{} vs {t}", f.tension_n(i));
        }
    }
}

#[test]
fn an_empty_replay_is_refused() {
    let scene = Scene {
        title: "empty".into(),
        boxes: vec![BoxShape::new("b", 0.5, 0.4)],
        robots: vec![],
        rope_segments: vec![],
    };
    let rec = Recorder::new(scene.clone(), 30.0).unwrap();
    assert!(matches!(rec.finish(), Err(ReplayError::Empty)));

    // A hand-built replay with no frame is refused by the writer too, and nothing is written.
    let mut replay = three_boxes_replay(0.1);
    replay.frames.clear();
    assert!(matches!(render_html(&replay), Err(ReplayError::Empty)));
    let dir = std::env::temp_dir().join(format!("cordon-replay-empty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("empty.html");
    let err = write_html(&replay, &path).unwrap_err();
    assert!(err.to_string().contains("no frame"), "{err}");
    assert!(!path.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let scene = Scene {
        title: "bad".into(),
        boxes: vec![BoxShape::new("b", 0.5, 0.4)],
        robots: vec![RobotShape::disk("A", 0.2, "#000")],
        rope_segments: vec![2],
    };
    assert!(matches!(
        Recorder::new(scene.clone(), 0.0),
        Err(ReplayError::Scene(_))
    ));
    assert!(matches!(
        Recorder::new(scene.clone(), f64::NAN),
        Err(ReplayError::Scene(_))
    ));
    let mut bad_box = scene.clone();
    bad_box.boxes[0].width_m = -1.0;
    assert!(matches!(
        Recorder::new(bad_box, 30.0),
        Err(ReplayError::Scene(_))
    ));
    let mut no_segment = scene.clone();
    no_segment.rope_segments = vec![0];
    assert!(Recorder::new(no_segment, 30.0).is_err());

    let mut rec = Recorder::new(scene, 30.0).unwrap();
    let b = [Pose::new(0.0, 0.0, 0.0)];
    let r = [Pose::new(1.0, 0.0, 0.0)];
    let rope = [DVec2::ZERO, DVec2::X, DVec2::Y];
    let ten = [1.0, 2.0];
    // Wrong counts.
    assert!(rec.push_frame(0.0, &[], &r, &["a"], &rope, &ten).is_err());
    assert!(rec
        .push_frame(0.0, &b, &r, &["a", "b"], &rope, &ten)
        .is_err());
    assert!(rec
        .push_frame(0.0, &b, &r, &["a"], &rope[..2], &ten)
        .is_err());
    assert!(rec
        .push_frame(0.0, &b, &r, &["a"], &rope, &ten[..1])
        .is_err());
    // Non-finite values.
    let nan_rope = [DVec2::ZERO, DVec2::new(f64::NAN, 0.0), DVec2::Y];
    assert!(rec
        .push_frame(0.0, &b, &r, &["a"], &nan_rope, &ten)
        .is_err());
    assert!(rec
        .push_frame(0.0, &b, &r, &["a"], &rope, &[1.0, f64::INFINITY])
        .is_err());
    assert!(rec
        .push_frame(f64::NAN, &b, &r, &["a"], &rope, &ten)
        .is_err());
    assert_eq!(rec.frame_count(), 0, "a refused frame keeps nothing");
    // Good, then not due, then backwards.
    assert!(rec.push_frame(1.0, &b, &r, &["a"], &rope, &ten).unwrap());
    assert!(!rec.push_frame(1.01, &b, &r, &["a"], &rope, &ten).unwrap());
    assert!(rec.push_frame(0.5, &b, &r, &["a"], &rope, &ten).is_err());
    assert!(rec.push_event(f64::NAN, "A", "x").is_err());
    // Events come in any order and are sorted; unknown names and markup are fine.
    rec.push_event(2.0, "world", "late").unwrap();
    rec.push_event(0.5, "A", "</script><b>early</b>").unwrap();
    assert!(rec.force_frame(1.01, &b, &r, &["a"], &rope, &ten).unwrap());
    let replay = rec.finish().unwrap();
    assert_eq!(replay.events[0].what, "</script><b>early</b>");
    assert_eq!(replay.events[1].what, "late");
    let html = render_html(&replay).unwrap();
    assert!(
        !html.contains("</script><b>"),
        "event text must not close the data"
    );
    assert_eq!(parse_back(&html).events, replay.events);

    // Inconsistent hand-made replays are refused by the writer.
    let mut broken = replay.clone();
    broken.frames[1].time_s = 0.0;
    assert!(matches!(
        render_html(&broken),
        Err(ReplayError::Frame { .. })
    ));
    let mut broken = replay;
    broken.frames[0].tension_dn.pop();
    assert!(render_html(&broken).is_err());
}

#[test]
fn writing_is_atomic_and_io_errors_are_reported() {
    let replay = three_boxes_replay(0.2);
    let dir = std::env::temp_dir().join(format!("cordon-replay-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.html");
    write_html(&replay, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_same(&parse_back(&text), &replay);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "run.html")
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");

    let missing = dir.join("no-such-dir").join("run.html");
    let err = write_html(&replay, &missing).unwrap_err();
    assert!(matches!(err, ReplayError::Io { .. }));
    assert!(err.to_string().contains("cannot write the replay"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn world_recorder_feeds_on_a_stepping_loop() {
    let mut world = tightening(20);
    let mut rec = WorldRecorder::new(&world, "loop", 10.0).unwrap();
    rec.record(&world).unwrap();
    for _ in 0..30 {
        world.step().unwrap();
        rec.record(&world).unwrap();
    }
    rec.recorder_mut()
        .push_event(0.25, "puller 1", "hello")
        .unwrap();
    let replay = rec.finish(&world).unwrap();
    // 0.5 s at 10 frames/s: 0, 0.1, …, 0.5.
    assert_eq!(replay.frames.len(), 6);
    assert_eq!(replay.events.len(), 1);
    assert!(replay.duration_s() > 0.49);
}

#[test]
fn named_robot_bodies_carry_their_states() {
    use physics::{BodyDef, WorldBuilder};
    let mut b = WorldBuilder::new();
    b.add_body(BodyDef::rectangle(0.6, 0.4, 5.0, DVec2::new(0.0, 0.0), 0.0));
    b.add_body(BodyDef::disk(0.2, 10.0, DVec2::new(1.0, 0.0)));
    b.add_body(BodyDef::disk(0.1, 1.0, DVec2::new(-1.0, 0.0)));
    b.add_body(BodyDef::rectangle(0.4, 0.3, 8.0, DVec2::new(0.0, 1.0), 0.5));
    let mut world = b.build().unwrap();
    let robots = vec![
        (1, RobotShape::disk("A", 0.2, "#0072b2")),
        (3, RobotShape::rect("helper", 0.4, 0.3, "#009e73")),
    ];
    assert!(
        WorldRecorder::with_robot_bodies(&world, "x", 30.0, vec![(9, robots[0].1.clone())])
            .is_err()
    );
    assert!(WorldRecorder::with_robot_bodies(
        &world,
        "x",
        30.0,
        vec![robots[0].clone(), robots[0].clone()]
    )
    .is_err());
    let mut rec = WorldRecorder::with_robot_bodies(&world, "named", 30.0, robots).unwrap();
    assert_eq!(
        rec.robot_names().collect::<Vec<_>>(),
        ["A", "helper", "body 3"]
    );
    assert!(rec.record_with_states(&world, &["dormant"]).is_err());
    assert!(rec
        .record_with_states(&world, &["active", "gripping"])
        .unwrap());
    for _ in 0..4 {
        world.step().unwrap();
        rec.record_with_states(&world, &["passive", "gripping"])
            .unwrap();
    }
    let replay = rec.finish(&world).unwrap();
    assert_eq!(replay.boxes.len(), 1, "only the unnamed rectangle is a box");
    assert_eq!(replay.frames[0].states, ["active", "gripping", "body"]);
    assert_eq!(
        replay.frames.last().unwrap().states,
        ["passive", "gripping", "body"]
    );
    let helper = replay.frames[0].robots[1];
    assert_eq!(
        (helper.x_mm, helper.y_mm, helper.heading_mrad),
        (0, 1000, 500)
    );
}

/// A 20 s, 110-segment run at 30 frames/s stays around a megabyte (and 60 s a few MB).
#[test]
fn a_long_run_stays_small() {
    let scene = Scene {
        title: "size".into(),
        boxes: vec![
            BoxShape::new("1", 1.0, 0.5),
            BoxShape::new("2", 0.8, 0.4),
            BoxShape::new("3", 0.6, 0.6),
        ],
        robots: vec![
            RobotShape::disk("A", 0.2, "#0072b2"),
            RobotShape::disk("B", 0.2, "#d55e00"),
            RobotShape::disk("helper", 0.2, "#009e73"),
        ],
        rope_segments: vec![110],
    };
    let mut rec = Recorder::new(scene, 30.0).unwrap();
    for step in 0..=60 * 60 {
        let t = step as f64 / 60.0;
        // Realistic magnitudes: a room-sized floor, tensions up to ~70 N.
        let rope: Vec<DVec2> = (0..111)
            .map(|j| {
                let s = j as f64 / 110.0 * 6.0 + t * 0.01;
                DVec2::new(-3.0 + s * 1.01, (s * 1.7).sin() * 2.2)
            })
            .collect();
        let tension: Vec<f64> = (0..110)
            .map(|j| 35.0 + 30.0 * (j as f64 + t).sin())
            .collect();
        let boxes = [
            Pose::new(-1.1 + t * 0.01, 0.3, 0.1 * t),
            Pose::new(0.2, -0.4 - t * 0.01, -0.2),
            Pose::new(1.3, 0.6, 1.0),
        ];
        let robots = [
            Pose::new(-2.5, 1.5, t),
            Pose::new(2.5, 1.5, -t),
            Pose::new(0.0, -2.0, 3.0),
        ];
        rec.push_frame(
            t,
            &boxes,
            &robots,
            &["active", "passive", "dormant"],
            &rope,
            &tension,
        )
        .unwrap();
    }
    let replay = rec.finish().unwrap();
    assert_eq!(replay.frames.len(), 1801);
    let html = render_html(&replay).unwrap();
    let mb = html.len() as f64 / 1e6;
    assert!(mb < 5.0, "a 60 s run is {mb:.2} MB");
}

/// A run whose controllers finish in the last control period: the state labels change after
/// the last step, at the time of the last frame. The final frame forced at that time must
/// show the final states (issue: prebound's Clyde showed "passive: dig in" after its
/// "DigIn -> Done" event).
#[test]
fn the_last_frame_shows_the_states_after_the_last_event() {
    let scene = Scene {
        title: "last frame".into(),
        boxes: vec![],
        robots: vec![RobotShape::disk("Clyde", 0.17, "#d55e00")],
        rope_segments: vec![],
    };
    let mut rec = Recorder::new(scene, 30.0).unwrap();
    let pose = [Pose::new(0.0, 0.0, 0.0)];
    for step in 0..=60 {
        let t = step as f64 / 60.0;
        rec.push_frame(t, &[], &pose, &["passive: dig in"], &[], &[])
            .unwrap();
    }
    rec.push_event(1.0, "Clyde", "state: DigIn → Done").unwrap();
    let frames = rec.frame_count();
    // The run ends at the time of the last frame, its controller now done.
    let moved = [Pose::new(0.01, 0.0, 0.0)];
    assert!(!rec
        .force_frame(1.0, &[], &moved, &["done"], &[], &[])
        .unwrap());
    assert_eq!(rec.frame_count(), frames, "replaced, not added");
    // A bad final frame is refused and the frame before it kept.
    assert!(rec.force_frame(1.0, &[], &[], &["done"], &[], &[]).is_err());
    let replay = rec.finish().unwrap();
    let last = replay.frames.last().unwrap();
    assert_eq!(last.states, ["done"]);
    assert_eq!(last.robots[0].x_mm, 10);
    let back = parse_back(&render_html(&replay).unwrap());
    assert_eq!(back.frames.last().unwrap().states, ["done"]);
    assert_eq!(back.frames[frames - 2].states, ["passive: dig in"]);
}

/// The embedded frames are delta-encoded text that a changed byte makes unreadable with an
/// error naming the stream, never a panic or a silently different replay.
#[test]
fn a_corrupted_frame_stream_is_an_error() {
    let html = render_html(&synthetic_robot_run(2.0)).unwrap();
    let json = embedded_json(&html).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(json).unwrap();
    assert_eq!(v["frames"]["encoding"], "delta-zigzag-varint-b64");
    let rope = v["frames"]["rope"].as_str().unwrap().to_owned();
    v["frames"]["rope"] = serde_json::Value::String(format!("{rope}A"));
    let err = serde_json::from_value::<Replay>(v.clone()).unwrap_err();
    assert!(err.to_string().contains("frames.rope"), "{err}");
    v["frames"]["rope"] = serde_json::Value::String(rope.replacen('A', "*", 1));
    let err = serde_json::from_value::<Replay>(v).unwrap_err();
    assert!(err.to_string().contains("not base-64"), "{err}");
}

/// The page's decoder and colours are those of the Rust side.
#[test]
fn the_viewer_shares_the_encoding_and_the_tension_colours() {
    let html = render_html(&synthetic_robot_run(1.0)).unwrap();
    assert!(html.contains(lab::replay::wire::ENCODING));
    assert!(html.contains("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_"));
    let stops: Vec<String> = lab::figures::TENSION_STOPS
        .iter()
        .map(|(r, g, b)| format!("[{r}, {g}, {b}]"))
        .collect();
    assert!(
        html.contains(&format!("const TENSION_STOPS = [{}];", stops.join(", "))),
        "viewer.js's TENSION_STOPS differ from lab::figures::TENSION_STOPS"
    );
}

/// A synthetic run with robots of both shapes, state changes and events: what the robots
/// crate will record. Positions are made up (the robots circle; the rope is laid through
/// them around the boxes), tensions rise and fall.
fn synthetic_robot_run(seconds: f64) -> Replay {
    let scene = Scene {
        title: "synthetic: two robots and a helper around three boxes".into(),
        boxes: vec![
            BoxShape::new("box 1", 1.0, 0.5),
            BoxShape::new("box 2", 0.8, 0.4),
            BoxShape::new("box 3", 0.6, 0.6),
        ],
        robots: vec![
            RobotShape::disk("A", 0.2, "#0072b2"),
            RobotShape::disk("B", 0.2, "#d55e00"),
            RobotShape::rect("helper", 0.5, 0.35, "#009e73"),
        ],
        rope_segments: vec![110],
    };
    let mut rec = Recorder::new(scene, 30.0).unwrap();
    let skills = ["binding", "ratcheting", "flossing"];
    for step in 0..=(seconds * 60.0) as usize {
        let t = step as f64 / 60.0;
        let phase = t / seconds * std::f64::consts::TAU;
        let a = DVec2::new(-2.2 + 0.3 * phase.sin(), 1.2 + 0.4 * phase.cos());
        let b = DVec2::new(2.1 - 0.2 * phase.sin(), 1.4 - 0.3 * phase.cos());
        let helper = DVec2::new(0.2 * phase.cos(), -1.6 + 0.1 * phase.sin());
        // The rope: from A down around the boxes' bottom side and up to B.
        let via = [
            a,
            DVec2::new(-1.4, 0.0),
            DVec2::new(-1.0, -0.7),
            DVec2::new(1.0, -0.7),
            DVec2::new(1.4, 0.1),
            b,
        ];
        let rope: Vec<DVec2> = (0..=110)
            .map(|j| {
                let s = j as f64 / 110.0 * (via.len() - 1) as f64;
                let k = (s.floor() as usize).min(via.len() - 2);
                via[k].lerp(via[k + 1], s - k as f64)
            })
            .collect();
        let level = 30.0 * (0.5 - 0.5 * (phase * 2.0).cos());
        let tension: Vec<f64> = (0..110)
            .map(|j| level * (1.0 - 0.6 * (j as f64 / 110.0 - 0.5).abs()))
            .collect();
        let boxes = [
            Pose::new(-0.45, 0.1, 0.05 * phase.sin()),
            Pose::new(0.5, 0.2, 0.3),
            Pose::new(0.0, -0.35, -0.1),
        ];
        let robots = [
            Pose::new(a.x, a.y, -0.6 + 0.3 * phase),
            Pose::new(b.x, b.y, std::f64::consts::PI + 0.6),
            Pose::new(helper.x, helper.y, std::f64::consts::FRAC_PI_2),
        ];
        let skill = skills[((t / seconds * 3.0) as usize).min(2)];
        let states = [
            skill.to_string(),
            if (t as usize) % 4 < 2 {
                "active"
            } else {
                "passive"
            }
            .to_string(),
            if t < seconds / 3.0 {
                "dormant"
            } else {
                "gripping"
            }
            .to_string(),
        ];
        rec.push_frame(t, &boxes, &robots, &states, &rope, &tension)
            .unwrap();
    }
    for k in 0..(seconds as usize) {
        let t = k as f64 + 0.5;
        let who = ["A", "B", "helper", "world"][k % 4];
        rec.push_event(t, who, format!("signal {k}: tug ({}%)", 10 * k))
            .unwrap();
    }
    rec.finish().unwrap()
}

#[test]
fn a_synthetic_robot_run_renders() {
    let replay = synthetic_robot_run(12.0);
    assert_eq!(replay.frames.len(), 361);
    let back = parse_back(&render_html(&replay).unwrap());
    assert_same(&back, &replay);
}

/// With `CORDON_REPLAY_SAMPLES=DIR`, writes sample replays there for a browser check
/// (`scripts/replay-screenshot.sh`): a 20 s physics run of the three-box scene with 110
/// segments, and a 20 s synthetic robot run. Prints their sizes.
#[test]
#[ignore = "a tool, not a check: writes sample replays into $CORDON_REPLAY_SAMPLES (scripts/replay-screenshot.sh)"]
fn sample_replays() {
    let dir = std::env::var_os("CORDON_REPLAY_SAMPLES")
        .expect("CORDON_REPLAY_SAMPLES names the folder to write the samples to");
    let dir = std::path::PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut world = tightening(110);
    let mut rec = WorldRecorder::new(&world, "three_boxes_loop: 110 segments, 20 s", 30.0).unwrap();
    rec.record(&world).unwrap();
    let mut next_note = 5.0;
    while world.time() < 20.0 - 1e-9 {
        world.step().unwrap();
        rec.record(&world).unwrap();
        if world.time() >= next_note {
            let max = world
                .segment_tension(physics::RopeId::from_index(0))
                .iter()
                .fold(0.0f64, |m, &t| m.max(t));
            rec.recorder_mut()
                .push_event(world.time(), "world", format!("max tension {max:.1} N"))
                .unwrap();
            next_note += 5.0;
        }
    }
    let physics_run = rec.finish(&world).unwrap();
    // Edge cases for the viewer: one frame, no robot, no rope, no event, markup in the title.
    let mut lone = Recorder::new(
        Scene {
            title: "one frame </script> & <b>no</b> robots \u{2014} ünïcode".into(),
            boxes: vec![BoxShape::new("only box", 0.6, 0.4)],
            robots: vec![],
            rope_segments: vec![],
        },
        30.0,
    )
    .unwrap();
    lone.push_frame(
        3.0,
        &[Pose::new(0.2, -0.1, 0.5)],
        &[],
        &[] as &[&str],
        &[],
        &[],
    )
    .unwrap();
    let lone = lone.finish().unwrap();
    for (name, replay) in [
        ("three-boxes-20s.html", physics_run),
        ("synthetic-robots-20s.html", synthetic_robot_run(20.0)),
        ("one-frame.html", lone),
    ] {
        let path = dir.join(name);
        write_html(&replay, &path).unwrap();
        let bytes = std::fs::metadata(&path).unwrap().len();
        println!(
            "{}: {} frames, {:.2} MB",
            path.display(),
            replay.frames.len(),
            bytes as f64 / 1e6
        );
    }
}
