//! Scenario robots (`[[robot]]`, `plan`, `control_rate_hz`): the built-in `prebound` loads into
//! the same rig as `robots::scenes::PreboundScene`, and bad robot fields are refused by name.

use lab::scenario::{built_in, load};

fn prebound() -> &'static str {
    built_in("prebound").expect("built-in")
}

fn refused(overrides: &[&str], field: &str) {
    let set: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match load(prebound(), &set) {
        Ok(_) => panic!("{overrides:?} was accepted"),
        Err(e) => assert!(
            e.field.contains(field),
            "{overrides:?}: `{e}` does not name {field}"
        ),
    }
}

#[test]
fn prebound_file_is_the_prebound_scene() {
    let sc = load(prebound(), &[]).unwrap();
    assert_eq!(sc.rope_robots(), Some((0, 1)));
    let mut a = sc.build_rig().unwrap();
    let mut b = robots::scenes::PreboundScene::default().build().unwrap();
    assert_eq!(a.robots.len(), 2);
    assert_eq!(a.boxes, b.boxes);
    for rig in [&mut a, &mut b] {
        rig.world.step_n(30).unwrap();
    }
    // The file's rope path is the scene's rounded to 0.1 mm, so the two worlds agree to that.
    let (sa, sb) = (a.world.state(), b.world.state());
    for (p, q) in sa.body_position.iter().zip(&sb.body_position) {
        assert!(p.distance(*q) < 1e-3, "{p} vs {q}");
    }
    assert_eq!(a.control_rate_hz, b.control_rate_hz);
    assert_eq!(a.robots[1].name, "Clyde");
}

/// The in-code scene takes a rope model as the file takes its three overrides (the swept
/// rope here, every field away from the default).
#[test]
fn a_rope_model_is_the_same_in_the_file_and_the_scene() {
    let swept = physics::RopeModelOptions::SWEPT;
    let set = [
        format!("world.rope_drift_projection={}", swept.drift_projection),
        format!("world.rope_corner_radius={}", swept.corner_radius),
        format!("world.rope_drift_rate={}", swept.drift_rate),
    ];
    let a = load(prebound(), &set).unwrap().build_rig().unwrap();
    let b = robots::scenes::PreboundScene {
        rope_model: swept,
        ..Default::default()
    }
    .build()
    .unwrap();
    let want = physics::SolverParams::default().with_rope_model(swept);
    for rig in [&a, &b] {
        let p = rig.world.model().params;
        assert_eq!(p.rope_corner_radius, want.rope_corner_radius);
        assert_eq!(p.rope_drift_projection, want.rope_drift_projection);
        assert_eq!(p.rope_drift_rate, want.rope_drift_rate);
    }
}

#[test]
fn paper_file_is_the_paper_scene() {
    let sc = load(built_in("paper").expect("built-in"), &[]).unwrap();
    assert_eq!(sc.rope_robots(), Some((0, 1)));
    assert_eq!(sc.file.plan, ["bind", "ratchet:3", "floss:2"]);
    let mut a = sc.build_rig().unwrap();
    let mut b = robots::scenes::PaperScene::default().build().unwrap();
    assert_eq!(a.robots.len(), 3);
    assert_eq!(a.boxes, b.boxes);
    for rig in [&mut a, &mut b] {
        rig.world.step_n(30).unwrap();
    }
    // The file's numbers are the scene's rounded to 10 µm.
    let (sa, sb) = (a.world.state(), b.world.state());
    for (p, q) in sa.body_position.iter().zip(&sb.body_position) {
        assert!(p.distance(*q) < 1e-3, "{p} vs {q}");
    }
    let (na, nb) = (a.world.rope_nodes(0), b.world.rope_nodes(0));
    for (p, q) in na.iter().zip(nb) {
        assert!(p.distance(*q) < 1e-3, "{p} vs {q}");
    }
    assert_eq!(a.robots[2].name, "Ben");
    assert!(a.robots[2].spec.gripper);
}

#[test]
fn robot_fields_are_validated() {
    refused(&["robot.2.tie_deg=400"], "robot.2.tie_deg");
    refused(&["robot.1.battery=1.5"], "robot.1.battery");
    refused(&["robot.2.name=\"Bonnie\""], "robot.2.name");
    refused(&["robot.2.holds=\"start\""], "robot.2.holds");
    refused(&["robot.1.pose=[-2.0, 0.0, 0.0]"], "rope.path");
    refused(&["robot.1.kind=\"rwi\""], "robot.1.kind");
    refused(&["control_rate_hz=0"], "control_rate_hz");
    refused(&["ratchet.dig_in_s=-1"], "ratchet.dig_in_s");
    refused(&["ratchet.tow_power=1.2"], "ratchet.tow_power");
    refused(&["floss.pull_speed_mps=0"], "floss.pull_speed_mps");
    refused(&["floss.stroke_m=nan"], "floss.stroke_m");
    refused(&["floss.strokes=3"], "floss.strokes"); // the plan gives the count
    refused(&["ratchet.dig_in=4"], "ratchet.dig_in");
    refused(&["plan=[\"ratchet:0\"]"], "plan");
    refused(&["plan=[\"jump\"]"], "plan");
    refused(
        &["rope.start={ box = { index = 1, at = [0.0, 0.0] } }"],
        "robot.1.holds",
    );
}

#[test]
fn plans_and_batteries_override() {
    let sc = load(
        prebound(),
        &["plan=[\"floss:3\"]".into(), "robot.1.battery=0.5".into()],
    )
    .unwrap();
    assert_eq!(sc.file.plan, vec!["floss:3".to_string()]);
    assert_eq!(sc.build_rig().unwrap().robots[0].battery, 0.5);
}

#[test]
fn protocol_sections_override_the_defaults() {
    let sc = load(prebound(), &[]).unwrap();
    assert_eq!(sc.file.ratchet, control::ratchet::RatchetParams::default());
    assert_eq!(sc.file.floss, control::floss::FlossParams::default());
    let sc = load(
        prebound(),
        &["ratchet.dig_in_s=6".into(), "floss.tug_power=0.5".into()],
    )
    .unwrap();
    assert_eq!(sc.file.ratchet.dig_in_s, 6.0);
    assert_eq!(
        sc.file.ratchet.tow_power,
        control::ratchet::RatchetParams::default().tow_power,
        "the rest keep their defaults"
    );
    assert_eq!(sc.file.floss.tug_power, 0.5);
}
