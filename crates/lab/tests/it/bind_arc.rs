//! Binding, phase 1 (paper Figure 1): Clyde calibrates his rotational compliance, then moves
//! forward in it; the rope's pull on his waist rim turns him round the group until his
//! odometry says 180°. Bonnie is dormant (a fixture for the rope).

use control::bind::{Calibrate, CalibrateParams, CompliantArc};
use control::Controller;
use physics::{DVec2, RopeDef, RopeEnd, SolverParams, WorldBuilder};
use robots::{Rig, Robot, RobotSpec};

/// The `prebound` scenario's three boxes; Bonnie 2.2 m west of the group facing east, Clyde
/// 2.2 m east facing north, both 0.45 m south of the group's centre; the rope straight
/// from Bonnie's front rim to Clyde's left rim, just south of the group, with `slack_m` m
/// of slack.
fn scene(slack_m: f64) -> (Rig, usize) {
    let boxes_def = lab::scenario::load(lab::scenario::built_in("prebound").unwrap(), &[])
        .unwrap()
        .file
        .boxes;
    let spec = RobotSpec::b14();
    let mut b = WorldBuilder::new().params(SolverParams {
        substeps: 32,
        ..Default::default()
    });
    let boxes: Vec<physics::BodyId> = boxes_def
        .iter()
        .map(|bx| {
            b.add_body(
                physics::BodyDef::rectangle(
                    bx.size[0],
                    bx.size[1],
                    bx.mass,
                    DVec2::new(bx.pose[0], bx.pose[1]),
                    0.0,
                )
                .with_floor_friction(0.5, 0.4),
            )
        })
        .collect();
    let (x, y) = (2.2, -0.45);
    let bonnie = b.add_body(spec.body_def(DVec2::new(-x, y), 0.0));
    let clyde = b.add_body(spec.body_def(DVec2::new(x, y), std::f64::consts::FRAC_PI_2));
    let p0 = DVec2::new(-x + spec.radius_m, y);
    let p1 = DVec2::new(x - spec.radius_m, y);
    let mut rope = RopeDef::new(vec![p0, p1], 100);
    rope.length = Some(p0.distance(p1) + slack_m);
    let rope = b.add_rope(rope.with_ends(
        RopeEnd::Body {
            body: bonnie,
            local: spec.front_rim(),
        },
        RopeEnd::Body {
            body: clyde,
            local: spec.rim_at(std::f64::consts::FRAC_PI_2),
        },
    ));
    let robots = [("Bonnie", bonnie), ("Clyde", clyde)]
        .into_iter()
        .enumerate()
        .map(|(k, (name, body))| Robot::new(name, spec, body, 1.0, 4, k))
        .collect();
    (
        Rig::new(b.build().unwrap(), robots, boxes, Some(rope), 20.0),
        clyde.index(),
    )
}

#[test]
fn clyde_calibrates_then_circles_the_group_in_rotational_compliance() {
    // Calibration: face Bonnie (90° left), slacken, search, return. His quarter turn swings
    // the rope's tie point round his back (0.24 m of rope): on a taut rope it stalls at full
    // torque (46 N on the rim), so he calibrates on a rope with 0.35 m of slack...
    let (mut rig, _) = scene(0.35);
    let mut cal = Calibrate::new(CalibrateParams::default());
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![None, Some(&mut cal)];
        rig.run(&mut slots, 120.0, &mut |_| {}).unwrap();
    }
    let bias = cal.power().expect("calibrated");
    let spec = RobotSpec::b14();
    let breakaway = spec.turn_friction_nm / spec.max_torque_nm;
    assert!(
        bias < breakaway && bias > breakaway - 0.01,
        "{bias} vs {breakaway}"
    );
    // ...and walks the arc in the same scene with the rope taut, as the paper starts it (on
    // the slack rope the floor drag of the rope, 0.6 N, steers him: he went 151° round the
    // group with 0.6 N of tension, not the paper's 4 lb). 0.1 m/s forward at 15 % power.
    let (mut rig, clyde) = scene(0.0);
    let s = rig.world.state();
    let (g0, _) = rig.group_pose();
    let start = s.body_position[clyde] - g0;
    let h0 = s.body_angle[clyde];
    let mut arc = CompliantArc::new(bias, 0.1, 0.15, std::f64::consts::PI, 120.0);
    let (mut sum, mut n, mut swept, mut prev) = (0.0, 0, 0.0_f64, start.to_angle());
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![None, Some(&mut arc)];
        rig.run(&mut slots, 130.0, &mut |r: &Rig| {
            let (g, _) = r.group_pose();
            let a = (r.world.state().body_position[clyde] - g).to_angle();
            let mut d = a - prev;
            d = (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            swept += d;
            prev = a;
            if r.world.time() > 10.0 {
                sum += r.max_tension();
                n += 1;
            }
        })
        .unwrap();
    }
    let s = rig.world.state();
    let turned = (s.body_angle[clyde] - h0).to_degrees();
    let (g1, _) = rig.group_pose();
    let tension = sum / n.max(1) as f64;
    eprintln!(
        "bias {bias:.2}: turned {turned:.0}° (odometry stopped him), went {:.0}° round the group, mean tension {tension:.1} N, group moved {:.3} m",
        swept.to_degrees(),
        (g1 - g0).length()
    );
    assert!(arc.turned(), "the arc timed out");
    // His torso turned the 180° his odometry measured, within its drift.
    assert!((turned - 180.0).abs() < 10.0, "turned {turned}°");
    // Counter-clockwise round the group from its east side to its west: at least 150°.
    assert!(
        swept.to_degrees() > 150.0,
        "went {:.0}° round the group",
        swept.to_degrees()
    );
    // The rope stayed taut: the paper's "roughly constant" tension (4 lb ≈ 18 N there).
    assert!(tension > 5.0 && tension < 60.0, "mean tension {tension} N");
    assert!((g1 - g0).length() < 0.1, "the group was dragged");
}
