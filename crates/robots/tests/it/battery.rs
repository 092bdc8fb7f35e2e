//! A drained battery over a run: the level falls with the motor work and the drive's force
//! limit with it, and the controller sees the lower level.

use control::{Command, Controller};
use robots::battery::Drain;
use robots::testing::{two_b14_on_a_rope, Constant};

#[test]
fn driving_drains_the_battery_and_lowers_the_force_limit() {
    // Slack rope: Bonnie drives away from Clyde at full power for 4 s.
    let mut rig = two_b14_on_a_rope(1.0, 3.0, [1.0, 1.0], 7);
    rig.robots[0].drain = Some(Drain {
        capacity_j: 20.0,
        drain: 1.0,
    });
    let mut c = Constant::new(Command::drive(-0.3, 1.0));
    let mut idle = Constant::new(Command::DORMANT);
    let limit0 = rig.world.state().body_drive[rig.robots[0].body.index()]
        .unwrap()
        .max_force
        .x;
    {
        let mut cs: [Option<&mut dyn Controller>; 2] = [Some(&mut c), Some(&mut idle)];
        rig.run(&mut cs, 4.0, &mut |_| {}).unwrap();
    }
    let r = &rig.robots[0];
    assert!(r.motor_work_j > 1.0, "work {} J", r.motor_work_j);
    let expected = 1.0 - r.motor_work_j / 20.0;
    assert!(
        (r.battery - expected).abs() < 1e-9,
        "{} vs {expected}",
        r.battery
    );
    assert!(r.battery < 0.95, "level {}", r.battery);
    let limit = rig.world.state().body_drive[r.body.index()]
        .unwrap()
        .max_force
        .x;
    let full = robots::RobotSpec::b14().max_force_n;
    assert!(limit < limit0 && limit0 <= full, "{limit} vs {limit0}");
    // What the controller saw last is the drained level, not the starting one.
    assert!(c.seen.last().unwrap().battery < 0.95);
    // Clyde has no drain: his level is unchanged.
    assert_eq!(rig.robots[1].battery, 1.0);
}
