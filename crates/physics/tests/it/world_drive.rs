//! What puller bodies need of the engine: a body drive in the world frame, and a rope tied
//! inside a body kept clear of it near the tie.

use physics::{BodyDef, BodyDrive, DVec2, DriveFrame, RopeDef, RopeEnd, World, WorldBuilder};

/// A 10 kg disk of radius 0.2 m without floor friction, spun by a 2 N·m torque, its drive
/// pursuing 0.5 m/s along x in `frame` with 50 N per axis and no torque.
fn spun_drive(frame: DriveFrame) -> World {
    let mut b = WorldBuilder::new();
    let body = b.add_body(BodyDef::disk(0.2, 10.0, DVec2::ZERO).with_floor_friction(0.0, 0.0));
    let mut w = b.build().unwrap();
    w.set_body_wrench(body, DVec2::ZERO, 2.0);
    assert!(w.set_body_drive(
        body,
        Some(BodyDrive {
            velocity: DVec2::new(0.5, 0.0),
            angular_velocity: 0.0,
            max_force: DVec2::new(50.0, 50.0),
            max_torque: 0.0,
            frame,
        })
    ));
    w.step_n(120).unwrap(); // 2 s
    w
}

#[test]
fn a_world_frame_drive_keeps_its_axes_while_the_body_spins() {
    let w = spun_drive(DriveFrame::World);
    let s = w.state();
    // I = m r² / 2 = 0.2 kg·m²: 2 N·m for 2 s spins it to 20 rad/s.
    assert!(
        (s.body_angular_velocity[0] - 20.0).abs() < 1e-6,
        "{}",
        s.body_angular_velocity[0]
    );
    let v = s.body_velocity[0];
    assert!((v - DVec2::new(0.5, 0.0)).length() < 1e-12, "{v}");
    assert!(s.body_position[0].y.abs() < 1e-12);
    // Its force is reported in the world frame too: none once at speed.
    assert!(s.body_drive_force[0].length() < 1e-9);

    // The same drive in the body's frame turns with it: the test tells them apart.
    let w = spun_drive(DriveFrame::Body);
    let v = w.state().body_velocity[0];
    assert!((v - DVec2::new(0.5, 0.0)).length() > 0.1, "{v}");
}

/// The tie clearance of a 1 m rope of 20 segments (0.05 m each, radius 3 mm) tied at
/// `local` on `body`, its other end free.
fn clearance(body: BodyDef, local: DVec2) -> [usize; 2] {
    let mut b = WorldBuilder::new();
    let at = body.position + local;
    let i = b.add_body(body);
    b.add_rope(
        RopeDef::new(vec![at, at + DVec2::new(0.0, 1.0)], 20)
            .with_ends(RopeEnd::Body { body: i, local }, RopeEnd::Free),
    );
    b.build().unwrap().model().ropes[0].tie_clearance
}

#[test]
fn a_tie_inside_a_body_keeps_the_rope_clear_of_it_until_outside() {
    let disk = || BodyDef::disk(0.2, 30.0, DVec2::new(1.0, -2.0));
    // At the centre: nodes k·0.05 ≤ 0.2 + 0.003 m, so 1..=4; the free end keeps 1.
    assert_eq!(clearance(disk(), DVec2::ZERO), [4, 1]);
    // On the rim (a robot's tie), as before: only the node beside the tie.
    assert_eq!(clearance(disk(), DVec2::new(0.2, 0.0)), [1, 1]);
    let rim = DVec2::from_angle(1.0) * 0.2;
    assert_eq!(clearance(disk(), rim), [1, 1]);
    // Halfway in: 0.103 m, nodes 1 and 2.
    assert_eq!(clearance(disk(), DVec2::new(0.0, 0.1)), [2, 1]);
    // A box's centre, 0.15 m from its nearest face: nodes 1..=3.
    let bx = BodyDef::rectangle(0.6, 0.3, 5.0, DVec2::ZERO, 0.3);
    assert_eq!(clearance(bx.clone(), DVec2::ZERO), [3, 1]);
    assert_eq!(clearance(bx, DVec2::new(0.3, 0.0)), [1, 1]);
}
