//! Each robot's sensors against the world they sense: bump ring, sonar, claw touch, and the
//! Pioneer's gripper tool catching the rope.

use control::{Command, Controller};
use physics::{BodyDef, BodyId, DVec2, RopeDef, RopeEnd, WorldBuilder};
use robots::testing::Constant;
use robots::{Rig, Robot, RobotSpec};

fn robot(name: &str, spec: RobotSpec, body: BodyId, k: usize) -> Robot {
    Robot::new(name, spec, body, 1.0, 9, k)
}

/// A B14 at the origin facing +x, dormant, and one box `box_def`: the rig after 0.2 s and
/// the controller holding what the robot saw.
fn b14_before_a_box(box_def: BodyDef) -> (Rig, Constant) {
    let spec = RobotSpec::b14();
    let mut b = WorldBuilder::new();
    let bx = b.add_body(box_def);
    let r = b.add_body(spec.body_def(DVec2::ZERO, 0.0));
    let mut rig = Rig::new(
        b.build().unwrap(),
        vec![robot("Bonnie", spec, r, 0)],
        vec![bx],
        None,
        20.0,
    );
    let mut c = Constant::new(Command::DORMANT);
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut c)];
        rig.run(&mut slots, 0.2, &mut |_| {}).unwrap();
    }
    (rig, c)
}

#[test]
fn b14_bumps_and_sonar_see_a_box_ahead() {
    // A B14 at the origin facing +x drives at a 0.5 × 0.5 m, 20 kg box whose face is 1 m
    // ahead of its centre.
    let spec = RobotSpec::b14();
    let (mut rig, mut c) = b14_before_a_box(BodyDef::rectangle(
        0.5,
        0.5,
        20.0,
        DVec2::new(1.25, 0.0),
        0.0,
    ));
    let r = rig.robots[0].body;
    let o = c.seen.last().unwrap();
    assert!(!o.bumped());
    // Sonar 0 looks ahead: the box face is 1 m from the centre, 0.83 m from the rim.
    assert!(
        (o.sonar_m[0] - (1.0 - spec.radius_m)).abs() < 1e-6,
        "{}",
        o.sonar_m[0]
    );
    // Sonar 8 looks behind: nothing.
    assert!(o.sonar_m[8].is_infinite());
    // Drive ahead until the bump ring closes; it closes in the front sector only.
    c.cmd = Command::drive(0.2, 0.5);
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut c)];
        rig.run(&mut slots, 6.0, &mut |_| {}).unwrap();
    }
    let first = c
        .seen
        .iter()
        .position(|o| o.bumped())
        .expect("never bumped");
    let o = &c.seen[first];
    assert!(
        o.bump[0] && !o.bump[2] && !o.bump[4] && !o.bump[6],
        "{:?}",
        o.bump
    );
    let gap = 1.0 - spec.radius_m - rig.world.state().body_position[r.index()].x;
    assert!(o.bumped_towards(0.0, 0.4));
    assert!(gap < 0.05, "bumped with {gap} m to go at the end");
}

/// A sonar transducer sees anything in its 30° cone, not only on its axis: a 0.3 m box at
/// 11° off the B14's heading, between transducers 0 and 1 (22.5° apart), echoes on both, and
/// the bearing of the nearest echo points between them.
#[test]
fn b14_sonar_cones_see_a_box_between_two_transducers() {
    let spec = RobotSpec::b14();
    let at = DVec2::from_angle(11f64.to_radians()) * 2.0;
    let (_, c) = b14_before_a_box(BodyDef::rectangle(0.3, 0.3, 5.0, at, 0.0));
    let o = c.seen.last().unwrap();
    let seen: Vec<usize> = (0..o.sonar_m.len())
        .filter(|&k| o.sonar_m[k].is_finite())
        .collect();
    assert_eq!(seen, vec![0, 1], "{:?}", o.sonar_m);
    // The nearest corner is under 1.9 m from the centre, less the rim.
    assert!(o.sonar_m[0] < 1.9 - spec.radius_m, "{:?}", o.sonar_m);
    let bearing = control::signals::nearest_echo_bearing(o, 0.3).unwrap();
    assert!(
        (bearing.to_degrees() - 11.25).abs() < 1e-9,
        "bearing {}°",
        bearing.to_degrees()
    );
}

#[test]
fn pioneer_claw_touch_feels_the_rope_its_tool_catches() {
    // A rope across Ben's path (ends held by two fixed pullers 1 m either side), Ben driving
    // into it: the tool catches the rope (it does not pass through) and a claw sensor closes.
    let spec = RobotSpec::pioneer();
    let mut b = WorldBuilder::new();
    let ben = b.add_body(spec.body_def(DVec2::new(-0.6, 0.1), 0.0));
    let p1 = b.add_puller(physics::PullerDef::new(
        DVec2::new(0.0, -1.0),
        physics::Drive::Fixed,
    ));
    let p2 = b.add_puller(physics::PullerDef::new(
        DVec2::new(0.0, 1.0),
        physics::Drive::Fixed,
    ));
    let mut rope = RopeDef::new(vec![DVec2::new(0.0, -1.0), DVec2::new(0.0, 1.0)], 40)
        .with_ends(RopeEnd::Puller(p1), RopeEnd::Puller(p2));
    rope.length = Some(2.3);
    let rope = b.add_rope(rope);
    let mut rig = Rig::new(
        b.build().unwrap(),
        vec![robot("Ben", spec, ben, 0)],
        vec![],
        Some(rope),
        20.0,
    );
    let mut c = Constant::new(Command::drive(0.15, 0.5));
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut c)];
        rig.run(&mut slots, 6.0, &mut |_| {}).unwrap();
    }
    let touched = c
        .seen
        .iter()
        .position(|o| o.claw_touch[0] || o.claw_touch[1]);
    let t = touched.expect("no claw touch");
    assert!(c.seen[..t]
        .iter()
        .all(|o| !o.claw_touch[0] && !o.claw_touch[1]));
    // Ben stays behind the rope's line (x = 0 give or take the rope's sag): the tool caught it.
    let front = rig.world.state().body_position[ben.index()].x + 0.5 * spec.size_m[0];
    let rope_x = rig
        .world
        .rope_nodes(rope)
        .iter()
        .map(|p| p.x)
        .fold(f64::MIN, f64::max);
    assert!(
        front <= rope_x + 0.01,
        "tool at {front}, rope at {rope_x}: passed through"
    );
    assert!(rig.max_tension() > 1.0, "the rope is not pulled");
}
