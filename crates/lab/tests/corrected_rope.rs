//! The ratchet's tow under the corrected rope model (no drift sweep, corners rounded to two
//! segments: every wrap law of `cordon validate` holds), on `prebound`: the paper's
//! dependence of ratcheting on rope–box friction, measured in the phase that is meant to
//! move the group.

use lab::scenario::{built_in, load};
use physics::DVec2;

/// The corrected rope (`physics::RopeModelOptions::CORRECTED`) as scenario overrides.
const CORRECTED: [&str; 2] = [
    "world.rope_drift_projection=false",
    "world.rope_corner_radius=0.078",
];

/// What the first tow did: the group's move, m, and Clyde's travel, m, from the moment he
/// starts towing to the moment Bonnie digs in (her stop signal).
fn first_tow(extra: &[&str]) -> (f64, f64) {
    let set: Vec<String> = CORRECTED
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect();
    let sc = load(built_in("prebound").unwrap(), &set).unwrap();
    let (bonnie, clyde) = sc.rope_robots().unwrap();
    let mut rig = sc.build_rig().unwrap();
    robots::tasks::stage_tension(&mut rig, [bonnie, clyde], 0.15, 30.0, &mut |_| {}).unwrap();
    let mut start: Option<(DVec2, DVec2)> = None;
    let mut end: Option<(DVec2, DVec2)> = None;
    let mut frame = |r: &robots::Rig| {
        let s = r.world.state();
        let here = (r.group_pose().0, s.body_position[r.robots[clyde].body]);
        if start.is_none() && r.robots[clyde].state == "active: tow" {
            start = Some(here);
        }
        if start.is_some() && end.is_none() && r.robots[bonnie].state == "passive: dig in" {
            end = Some(here);
        }
    };
    let p = control::ratchet::RatchetParams::default();
    robots::tasks::ratchet(&mut rig, clyde, bonnie, p, 120.0, &mut frame).unwrap();
    let ((g0, c0), (g1, c1)) = (start.expect("Clyde towed"), end.expect("Bonnie dug in"));
    (g0.distance(g1), c0.distance(c1))
}

/// With no rope–box friction the tow runs the rope round the group and leaves it where it
/// was, as the paper has it. Measured (seeds 1-4): the group moves 2.8 mm while Clyde tows
/// 1.60-1.61 m, and the two strands read the same tension within 5 N. On the default rope
/// the same tow moves the group about 0.6 m, turning it 170° (the corners' false grip,
/// `cordon validate`).
#[test]
fn without_rope_friction_the_tow_does_not_move_the_group() {
    let (group, clyde) = first_tow(&["rope.friction=0"]);
    eprintln!("μ = 0: group {group:.4} m, Clyde {clyde:.3} m");
    assert!(clyde > 1.0, "Clyde towed only {clyde:.3} m");
    assert!(group < 0.01, "the group moved {group:.4} m");
}

/// With μ = 0.3 the same tow drags the group along. Measured (seeds 1-4): 0.44-0.45 m while
/// Clyde tows 1.66-1.70 m.
#[test]
fn with_rope_friction_the_tow_moves_the_group() {
    let (group, clyde) = first_tow(&[]);
    eprintln!("μ = 0.3: group {group:.4} m, Clyde {clyde:.3} m");
    assert!(clyde > 1.0, "Clyde towed only {clyde:.3} m");
    assert!(group > 0.2, "the group moved only {group:.4} m");
}
