//! Clyde's calibration (paper section 2.2): the largest rotational power that does not turn
//! him freely is the drive's own friction over his full torque at his battery level, found
//! from his encoders alone.

use control::bind::{Calibrate, CalibrateParams};
use control::Controller;
use robots::testing::two_b14_on_a_rope;

/// Breakaway torque of Clyde's turning at rest, N·m: the steering's friction plus the
/// static floor (rolling) friction of his support points, μs·Σ Nᵢ·|rᵢ|.
fn breakaway_nm() -> f64 {
    let rig = two_b14_on_a_rope(2.0, 0.6, [1.0, 1.0], 5);
    let b = &rig.world.model().bodies[1];
    let floor: f64 = b
        .support_points
        .iter()
        .zip(&b.support_loads)
        .map(|(r, n)| b.floor_friction.static_coeff * n * r.length())
        .sum();
    robots::RobotSpec::b14().turn_friction_nm + floor
}

fn calibrate(battery: f64) -> (f64, f64) {
    // Clyde on a slack rope (Bonnie 2 m away, 0.6 m of slack).
    let mut rig = two_b14_on_a_rope(2.0, 0.6, [1.0, battery], 5);
    let p = CalibrateParams::default();
    let mut c = Calibrate::new(p);
    let heading0 = rig.world.state().body_angle[1];
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![None, Some(&mut c)];
        rig.run(&mut slots, 120.0, &mut |_| {}).expect("steps");
    }
    assert!(c.done(), "calibration did not finish: {:?}", c.state());
    let turned = rig.world.state().body_angle[1] - heading0;
    (c.power().expect("found"), turned)
}

#[test]
fn calibration_finds_the_largest_bias_the_drive_friction_holds() {
    let spec = robots::RobotSpec::b14();
    for battery in [1.0, 0.5] {
        let (power, turned) = calibrate(battery);
        let breakaway = breakaway_nm() / (spec.max_torque_nm * battery);
        eprintln!("battery {battery}: compliance at {power:.2} (breakaway {breakaway:.3}), back to heading within {:.3} rad", turned);
        // Within one step (0.01) of breakaway: a level less than a step above it turns him
        // too slowly to notice in a 1 s trial (at battery 0.5, 0.67 is 0.5 % above 0.667 and
        // turns 0.015 rad in 1 s, under the 0.02 rad that counts as free rotation).
        let step = CalibrateParams::default().step;
        assert!(
            (power - breakaway).abs() <= step + 1e-9,
            "{power} vs breakaway {breakaway}"
        );
        // He returns to his original heading (odometry, so within its drift).
        assert!(turned.abs() < 0.1, "turned {turned} rad");
    }
}
