//! Scenario files: the built-ins load, overrides are validated like the file, and every kind
//! of bad input is refused with its field named.

use lab::scenario::{built_in, load};

fn tightening() -> &'static str {
    built_in("tightening").expect("built-in")
}

fn refused(overrides: &[&str], field: &str) {
    let set: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match load(tightening(), &set) {
        Ok(_) => panic!("{overrides:?} was accepted"),
        Err(e) => assert!(
            e.field.contains(field) || e.reason.contains(field),
            "{overrides:?}: {e} does not name {field}"
        ),
    }
}

#[test]
fn built_ins_load_and_build() {
    for (name, text) in lab::scenario::BUILT_IN {
        let s = load(text, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        s.build_world().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn overrides_change_the_scenario() {
    let s = load(
        tightening(),
        &[
            "rope.friction=0".into(),
            "box.2.mass=8".into(),
            "world.duration=1".into(),
        ],
    )
    .unwrap();
    assert_eq!(s.file.rope.as_ref().unwrap().friction, 0.0);
    assert_eq!(s.file.boxes[1].mass, 8.0);
    assert_eq!(s.file.world.duration, 1.0);
    let s = load(tightening(), &["puller.1.velocity=[0.0, 0.1]".into()]).unwrap();
    assert_eq!(s.file.pullers[0].velocity, Some([0.0, 0.1]));
    let s = load(tightening(), &[]).unwrap();
    assert!(
        !s.file.world.rope_drift_projection,
        "the default has no drift sweep"
    );
    assert_eq!(s.file.world.rope_damping_time, 1.5625e-3);
    assert_eq!(s.file.world.rope_corner_radius, 0.078);
    let s = load(tightening(), &["world.rope_drift_projection=true".into()]).unwrap();
    assert!(s.file.world.rope_drift_projection);
}

/// A box's corner radius is the box's own (default sharp), reaches the physics body, and
/// the rope sees the larger of it and the world's `rope_corner_radius`.
#[test]
fn a_box_corner_radius_is_a_property_of_the_box() {
    let s = load(tightening(), &[]).unwrap();
    assert!(s.file.boxes.iter().all(|b| b.corner_radius == 0.0));
    let s = load(
        tightening(),
        &[
            "box.1.corner_radius=0.1".into(),
            "world.rope_corner_radius=0".into(),
            "world.rope_segment_contact=true".into(),
        ],
    )
    .unwrap();
    let w = s.build_world().unwrap();
    let m = w.model();
    assert!(m.params.rope_segment_contact);
    assert_eq!(m.bodies[0].corner_radius, 0.1);
    assert_eq!(
        m.bodies[0].rope_corner_radius(m.params.rope_corner_radius),
        0.1
    );
    assert_eq!(
        m.bodies[1].rope_corner_radius(m.params.rope_corner_radius),
        0.0
    );
    let s = load(tightening(), &["box.1.corner_radius=0.01".into()]).unwrap();
    let w = s.build_world().unwrap();
    let m = w.model();
    assert_eq!(
        m.bodies[0].rope_corner_radius(m.params.rope_corner_radius),
        0.078,
        "the world's radius is the least the rope sees"
    );
}

#[test]
fn bad_input_names_the_field() {
    refused(&["rope.frction=0.2"], "frction"); // a typo is not silently ignored
    refused(&["box.2.mass=-1"], "box.2.mass");
    refused(&["box.2.mass=nan"], "box.2.mass");
    refused(&["box.1.static_friction=-0.1"], "box.1.static_friction");
    refused(&["rope.segments=0"], "rope.segments");
    refused(&["rope.length=1.0"], "rope.path"); // the path is longer than the rope
    refused(&["box.2.pose=[-0.6, 0.0, 0.0]"], "box.2.pose"); // overlaps box 1
    refused(&["rope.end=\"free\""], "puller.2"); // a puller attached to nothing
    refused(&["rope.start={ puller = 5 }"], "rope.start");
    refused(&["box.9.mass=1"], "box.9.mass");
    refused(&["world.dt=0"], "world.dt");
    refused(&["world.substeps=0"], "world.substeps");
    refused(
        &["world.rope_corner_radius=-0.1"],
        "world.rope_corner_radius",
    );
    refused(
        &["world.rope_corner_radius=nan"],
        "world.rope_corner_radius",
    );
    refused(
        &["world.rope_corner_radius=2.0"],
        "world.rope_corner_radius",
    );
    refused(
        &["world.rope_drift_projection=0"],
        "world.rope_drift_projection",
    );
    refused(&["box.1.corner_radius=-0.01"], "box.1.corner_radius");
    refused(&["box.1.corner_radius=nan"], "box.1.corner_radius");
    refused(&["box.2.corner_radius=1.0"], "box.2.corner_radius"); // over a quarter side
    refused(
        &["world.rope_segment_contact=1"],
        "world.rope_segment_contact",
    );
    refused(
        &["world.rope_damping_time=-1e-3"],
        "world.rope_damping_time",
    );
    refused(&["world.rope_damping_time=1.5"], "world.rope_damping_time");
    refused(&["world.rope_damping_time=inf"], "world.rope_damping_time");
    // The old per-substep rate is refused with the field that replaced it.
    let e = load(tightening(), &["world.rope_drift_rate=0.4".into()]).unwrap_err();
    assert_eq!(e.field, "world.rope_drift_rate");
    assert!(e.reason.contains("world.rope_damping_time"), "{e}");
    refused(&["puller.1.max_force=[-1.0, 1.0]"], "puller.1.max_force");
    refused(&["mass"], "--set");
    assert!(load("name = ", &[]).is_err());
    assert!(load("nme = \"x\"", &[]).is_err());
}

#[test]
fn two_runs_are_bit_identical() {
    let s = load(tightening(), &["world.duration=2".into()]).unwrap();
    let (a, _) = lab::sim::run(&s, None, 6).unwrap();
    let (b, _) = lab::sim::run(&s, None, 6).unwrap();
    assert_eq!(a.state_hash, b.state_hash);
    assert_eq!(a.steps, 120);
    assert!(a.hull_perimeter_end <= a.hull_perimeter_start + 1e-9 || a.max_stretch >= 0.0);
}
