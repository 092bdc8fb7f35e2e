//! Perception from sensors only: Ben's corner comes from his range scanner and rope detector,
//! so what they cannot see cannot change his decision, and what they see does.

use control::bind::{BenBind, BenParams};
use control::{Command, Controller, EventSink, Observation};
use physics::{BodyDef, DVec2, RopeDef, WorldBuilder};
use robots::{Rig, Robot, RobotSpec};

/// Records the observation of its first control period, asking for a scan, then is done.
#[derive(Default)]
struct Look {
    seen: Option<Observation>,
}

impl Controller for Look {
    fn step(&mut self, obs: &Observation, _: &mut EventSink<'_>) -> Command {
        self.seen = Some(obs.clone());
        Command::DORMANT
    }
    fn state_name(&self) -> &'static str {
        "looking"
    }
    fn done(&self) -> bool {
        self.seen.is_some()
    }
    fn wants_scan(&self) -> bool {
        true
    }
}

/// Ben at the origin facing +x; box A (0.4 × 0.3 m) with its near corner at (1.3, 0.65)
/// shifted by `a_shift`; box B behind A from Ben (in its shadow) at `b` with heading `b_deg`;
/// box C at `c` (beyond the scanner's 8 m); the rope along y = 0.62 to A's corner and up
/// along its west face.
fn rig(a_shift: DVec2, b: DVec2, b_deg: f64, c: DVec2) -> Rig {
    let spec = RobotSpec::pioneer();
    let mut w = WorldBuilder::new();
    let a = w.add_body(BodyDef::rectangle(
        0.4,
        0.3,
        3.0,
        DVec2::new(1.5, 0.8) + a_shift,
        0.0,
    ));
    let bb = w.add_body(BodyDef::rectangle(0.2, 0.2, 3.0, b, b_deg.to_radians()));
    let cc = w.add_body(BodyDef::rectangle(0.3, 0.3, 3.0, c, 0.0));
    let ben = w.add_body(spec.body_def(DVec2::ZERO, 0.0));
    let rope = w.add_rope(RopeDef::new(
        vec![
            DVec2::new(-0.5, 0.62),
            DVec2::new(1.28, 0.62),
            DVec2::new(1.28, 1.5),
        ],
        60,
    ));
    Rig::new(
        w.build().unwrap(),
        vec![Robot::new("Ben", spec, ben, 1.0, 7, 0)],
        vec![a, bb, cc],
        Some(rope),
        20.0,
    )
}

fn observe(mut rig: Rig) -> Observation {
    let mut look = Look::default();
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut look)];
        rig.run(&mut slots, 1.0, &mut |_| {}).unwrap();
    }
    look.seen.unwrap()
}

/// Ben's binding controller's first command and the corner it found, in `rig`.
fn decide(mut rig: Rig) -> (Command, Option<[f64; 2]>) {
    let mut ben = BenBind::new(BenParams {
        partner_marker: 9,
        ..BenParams::default()
    });
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut ben)];
        rig.run(&mut slots, 0.0, &mut |_| {}).unwrap();
    }
    (rig.robots[0].cmd, ben.corner_odometry())
}

const B: DVec2 = DVec2::new(2.6, 1.35);
const C: DVec2 = DVec2::new(10.0, 0.0);

#[test]
fn ben_finds_the_corner_the_rope_touches_within_his_sensors_noise() {
    let obs = observe(rig(DVec2::ZERO, B, 0.0, C));
    let scan = obs.scan.as_ref().expect("Ben asked for a scan");
    assert_eq!(scan.ranges_m.len(), 541, "270° at 0.5°");
    assert!(!obs.rope_seen_m.is_empty());
    // No sighting behind him or beyond his detector's 120° (the rope starts at x = −0.5).
    assert!(obs.rope_seen_m.iter().all(|p| p[0] > 0.0));
    let (corner, partner_seen) = control::perception::ben_target(&obs, 9).expect("a corner");
    assert!(!partner_seen);
    let err = ((corner.at[0] - 1.3).hypot(corner.at[1] - 0.65)).abs();
    assert!(err < 0.03, "corner {:?}, {err:.3} m off", corner.at);
    // Its outward direction is the bisector of the faces, (−1, −1)/√2, within 5°.
    let off = (corner.out[1].atan2(corner.out[0]) - (-135f64).to_radians()).abs();
    assert!(off < 5f64.to_radians(), "out {:?}", corner.out);
}

#[test]
fn what_bens_sensors_cannot_see_does_not_change_his_decision() {
    let base = rig(DVec2::ZERO, B, 0.0, C);
    // Box B moved and turned inside box A's shadow; box C moved, still beyond range.
    let hidden = rig(
        DVec2::ZERO,
        B + DVec2::new(0.05, 0.04),
        30.0,
        C + DVec2::new(1.0, 0.5),
    );
    let (o1, o2) = (observe(base.clone()), observe(hidden.clone()));
    assert_eq!(o1.scan, o2.scan);
    assert_eq!(o1.rope_seen_m, o2.rope_seen_m);
    let (d1, d2) = (decide(base), decide(hidden));
    assert!(d1.1.is_some(), "he found a corner");
    assert_eq!(d1, d2);
    // What he sees does change it: box A 3 cm further.
    let seen = rig(DVec2::new(0.03, 0.0), B, 0.0, C);
    let o3 = observe(seen.clone());
    assert_ne!(o1.scan, o3.scan);
    let d3 = decide(seen);
    assert_ne!(d1.1, d3.1);
    let (k1, k3) = (d1.1.unwrap(), d3.1.unwrap());
    assert!((k3[0] - k1[0] - 0.03).abs() < 0.02, "{k1:?} → {k3:?}");
}
