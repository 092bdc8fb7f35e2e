//! Scenario robots (`[[robot]]`, `plan`, `control_rate_hz`, `[bind]`): the built-in `prebound`
//! and `paper` load into their rigs, and bad robot fields are refused by name.

use lab::scenario::{built_in, load};
use physics::BodyId;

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
fn prebound_file_builds_its_rig() {
    let sc = load(prebound(), &[]).unwrap();
    assert_eq!(sc.rope_robots(), Some((0, 1)));
    let mut a = sc.build_rig().unwrap();
    assert_eq!(a.robots.len(), 2);
    assert_eq!(a.boxes, [0, 1, 2].map(BodyId::from_index));
    assert_eq!(a.control_rate_hz, 20.0);
    assert_eq!(a.robots[0].name, "Bonnie");
    assert_eq!(a.robots[1].name, "Clyde");
    assert_eq!(a.robots[0].body, BodyId::from_index(3));
    assert_eq!(a.world.model().params.substeps, 16);
    a.world.step_n(30).unwrap();
}

/// The file takes a rope model as three overrides (the swept rope here, every field away
/// from the default), and they reach the solver as `RopeModelOptions` sets them.
#[test]
fn a_rope_model_reaches_the_solver() {
    let swept = physics::RopeModelOptions::SWEPT;
    let set = [
        format!("world.rope_drift_projection={}", swept.drift_projection),
        format!("world.rope_corner_radius={}", swept.corner_radius),
        format!("world.rope_damping_time={}", swept.damping_time),
    ];
    let a = load(prebound(), &set).unwrap().build_rig().unwrap();
    let want = physics::SolverParams::default().with_rope_model(swept);
    let p = a.world.model().params;
    assert_eq!(p.rope_corner_radius, want.rope_corner_radius);
    assert_eq!(p.rope_drift_projection, want.rope_drift_projection);
    assert_eq!(p.rope_damping_time, want.rope_damping_time);
    assert_eq!(p.rope_drift_rate(), 0.2, "β at 16 substeps");
}

#[test]
fn paper_file_builds_its_rig() {
    let sc = load(built_in("paper").expect("built-in"), &[]).unwrap();
    assert_eq!(sc.rope_robots(), Some((0, 1)));
    assert_eq!(sc.file.plan, ["bind", "ratchet:3", "floss:2"]);
    assert_eq!(sc.bind_params().ben.park, [-0.5, -2.0]);
    let mut a = sc.build_rig().unwrap();
    assert_eq!(a.robots.len(), 3);
    assert_eq!(a.boxes, [0, 1, 2].map(BodyId::from_index));
    assert_eq!(a.world.model().ropes[0].length, 5.5);
    assert_eq!(a.robots[2].name, "Ben");
    assert!(a.robots[2].spec.gripper);
    a.world.step_n(30).unwrap();
}

/// Ben's parking spot is the scenario's: `bind.ben_park_m` reaches the binding's numbers
/// and is checked.
#[test]
fn ben_parks_where_the_scenario_says() {
    let paper = built_in("paper").expect("built-in");
    let sc = load(paper, &["bind.ben_park_m=[0.25, 1.5]".into()]).unwrap();
    assert_eq!(sc.bind_params().ben.park, [0.25, 1.5]);
    match load(paper, &["bind.ben_park_m=[0.0, 1e3]".into()]) {
        Ok(_) => panic!("a park 1 km away was accepted"),
        Err(e) => assert_eq!(e.field, "bind.ben_park_m", "{e}"),
    }
    match load(paper, &["bind.ben_park=[0.0, 1.0]".into()]) {
        Ok(_) => panic!("an unknown [bind] field was accepted"),
        Err(e) => assert!(e.field.starts_with("bind"), "{e}"),
    }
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
