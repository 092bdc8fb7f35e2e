//! The robots' drives through the rope: translational compliance is towed, digging in
//! stalls the partner (the stop signal), a flat battery's dig-in is too weak to.
//! Run in release: `cargo test --release -p robots`.

use control::signals::StopDetector;
use control::{Command, Controller, STOP_SIGNAL_RATIO};
use physics::{DVec2, FloorPatch};
use robots::testing::{two_b14_on_a_rope, two_b14_on_a_rope_over, Constant};

const TOW: f64 = 0.15;

/// Clyde backs away at 0.15 m/s (80 % power); Bonnie answers with `bonnie`. Returns
/// Bonnie's true travel (m), Clyde's observations and the mean of the rope's largest
/// segment tension over the last 2 s (N).
fn tow(bonnie: Command, battery: [f64; 2], seconds: f64) -> (f64, Vec<control::Observation>, f64) {
    tow_over(bonnie, battery, seconds, &[])
}

/// [`tow`] on a floor with `patches`.
fn tow_over(
    bonnie: Command,
    battery: [f64; 2],
    seconds: f64,
    patches: &[FloorPatch],
) -> (f64, Vec<control::Observation>, f64) {
    let mut rig = two_b14_on_a_rope_over(2.0, 0.02, battery, 7, patches);
    let x0 = rig.world.state().body_position[0].x;
    let mut b = Constant::new(bonnie);
    let mut c = Constant::new(Command::drive(-TOW, 0.8));
    let (mut sum, mut n) = (0.0, 0);
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut b), Some(&mut c)];
        rig.run(&mut slots, seconds, &mut |r| {
            if r.world.time() > seconds - 2.0 {
                sum += r.max_tension();
                n += 1;
            }
        })
        .expect("the world steps");
    }
    let tmax = sum / n.max(1) as f64;
    let x1 = rig.world.state().body_position[0].x;
    (x1 - x0, c.seen, tmax)
}

/// Whether Clyde's own stop detector (the paper's 0.65 rule) fires on his observations.
fn stop_noticed(seen: &[control::Observation]) -> bool {
    let mut d = StopDetector::new(1.0, 0.25);
    d.arm(&seen[0]);
    seen.iter().any(|o| d.update(o, -TOW))
}

#[test]
fn b14_in_translational_compliance_is_towed_by_the_rope() {
    // 12 % power: 18 N, well below the 120 N Clyde pulls with.
    let (travel, seen, tmax) = tow(Command::translationally_compliant(0.12), [1.0, 1.0], 6.0);
    eprintln!("towed {travel:.3} m, tension {tmax:.1} N");
    // Clyde runs 6 s at 0.15 m/s less the slack and start-up: Bonnie follows most of it.
    assert!(travel > 0.6, "Bonnie was not towed: {travel:.3} m");
    // Clyde never slowed below the threshold: no stop signal.
    assert!(
        !stop_noticed(&seen),
        "a compliant partner gave a stop signal"
    );
    // While towed at constant speed the rope holds her compliance (12 % of 150 N) plus her
    // rolling resistance (μ_roll × 30 kg × g); the rope's own floor drag adds a little
    // (2 m × 0.05 kg/m × g × 0.3 = 0.3 N).
    let spec = robots::RobotSpec::b14();
    let expected = 0.12 * spec.max_force_n + spec.rolling_coeff * spec.mass_kg * 9.81;
    assert!(
        (tmax - expected).abs() < 0.1 * expected,
        "tension {tmax:.1} N vs {expected:.1}"
    );
}

#[test]
fn dig_in_stalls_the_partner_below_the_stop_threshold() {
    let (travel, seen, tmax) = tow(Command::DORMANT, [1.0, 1.0], 6.0);
    eprintln!("dug in: moved {travel:.3} m, max tension {tmax:.1} N");
    assert!(travel.abs() < 0.05, "Bonnie was dragged {travel:.3} m");
    assert!(stop_noticed(&seen), "Clyde did not notice the stop signal");
    let last = seen.last().unwrap();
    assert!(last.forward_velocity_mps.abs() < STOP_SIGNAL_RATIO * TOW);
}

#[test]
fn flat_battery_dig_in_is_missed() {
    // At 30 % battery Bonnie's full power is 45 N: Clyde's 120 N drags her on.
    let (travel, seen, _) = tow(Command::DORMANT, [0.3, 1.0], 6.0);
    eprintln!("flat battery dig in: dragged {travel:.3} m");
    assert!(travel > 0.3, "Bonnie held at 30 % battery: {travel:.3} m");
    assert!(!stop_noticed(&seen), "the weak stop signal was noticed");
}

/// A patch of floor under Bonnie only (x from −3 to 0 m; Clyde starts at +1 m and ends
/// near +0.1 m), of friction multiplier `k`.
fn patch_under_bonnie(k: f64) -> [FloorPatch; 1] {
    [FloorPatch {
        centre: DVec2::new(-1.5, 0.0),
        radius: 1.5,
        scale: k,
    }]
}

#[test]
fn dig_in_on_a_slippery_patch_is_missed() {
    // On floor that holds her tyres 0.3 times as hard, Bonnie's wheels slip at 0.3 × 150 N
    // = 45 N, as with a 30 % battery: Clyde's 120 N drags her on.
    let (travel, seen, _) = tow_over(Command::DORMANT, [1.0, 1.0], 6.0, &patch_under_bonnie(0.3));
    eprintln!("dig in on a 0.3 patch: dragged {travel:.3} m");
    assert!(
        travel > 0.3,
        "Bonnie held on the slippery patch: {travel:.3} m"
    );
    assert!(!stop_noticed(&seen), "the slipping dig-in was noticed");
    // Rougher floor does not make her motor stronger, and she holds as on the lab's floor.
    let (travel, seen, _) = tow_over(Command::DORMANT, [1.0, 1.0], 6.0, &patch_under_bonnie(2.0));
    assert!(
        travel.abs() < 0.05,
        "Bonnie was dragged {travel:.3} m on rough floor"
    );
    assert!(stop_noticed(&seen), "Clyde did not notice the stop signal");
}

#[test]
fn odometry_sees_the_tow_and_is_deterministic_for_a_seed() {
    let (travel, _, _) = tow(Command::translationally_compliant(0.12), [1.0, 1.0], 4.0);
    // Bonnie's own observations: run again and keep hers.
    let run = || {
        let mut rig = two_b14_on_a_rope(2.0, 0.02, [1.0, 1.0], 7);
        let mut b = Constant::new(Command::translationally_compliant(0.12));
        let mut c = Constant::new(Command::drive(-TOW, 0.8));
        {
            let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut b), Some(&mut c)];
            rig.run(&mut slots, 4.0, &mut |_| {}).unwrap();
        }
        (b.seen, rig.world.state().hash())
    };
    let (seen, h1) = run();
    let (seen2, h2) = run();
    assert_eq!(h1, h2);
    assert_eq!(seen, seen2);
    let odo = seen.last().unwrap().odometry;
    // Towed forward (she faces Clyde): odometry within 5 % (scale error σ 1 %, noise) of the
    // truth the world reports.
    assert!(odo.x > 0.0);
    assert!(
        (odo.x - travel).abs() < 0.05 * travel,
        "odometry {:.3} vs true {travel:.3}",
        odo.x
    );
}
