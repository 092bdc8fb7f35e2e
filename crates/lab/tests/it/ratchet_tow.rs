//! The ratchet's tow on `prebound`: the paper's dependence of ratcheting on rope–box
//! friction, measured in the phase that is meant to move the group.

use lab::scenario::{built_in, load};
use physics::DVec2;

/// What the first tow did: the group's move, m, and Clyde's travel, m, from the moment he
/// starts towing to the moment Bonnie digs in (her stop signal).
fn first_tow(extra: &[&str]) -> (f64, f64) {
    let set: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    let sc = load(built_in("prebound").unwrap(), &set).unwrap();
    let (bonnie, clyde) = sc.rope_robots().unwrap();
    let mut rig = sc.build_rig().unwrap();
    robots::tasks::stage_tension(&mut rig, [bonnie, clyde], 0.15, 30.0, &mut |_| {}).unwrap();
    let mut start: Option<(DVec2, DVec2)> = None;
    let mut end: Option<(DVec2, DVec2)> = None;
    let mut frame = |r: &robots::Rig| {
        let s = r.world.state();
        let here = (
            r.group_pose().0,
            s.body_position[r.robots[clyde].body.index()],
        );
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
/// was, as the paper has it: against the same tow with friction (below) the group moves
/// under a twentieth as far. Measured (seed 1, 16 substeps): 18.3 mm while Clyde tows
/// 1.68 m, against 0.61 m with μ = 0.3 (at 32 substeps 2.6 mm: the frictionless rope's push
/// on the rounded corners nudges the group a little more at the coarser substep). On the
/// swept rope model (`physics::RopeModelOptions::SWEPT`) the same tow moves the group about
/// 0.6 m, turning it 170°: its sharp corners grip the rope without friction
/// (docs/physics.md, *The rope model*).
#[test]
fn without_rope_friction_the_tow_does_not_move_the_group() {
    let ((group, clyde), (with_friction, _)) = std::thread::scope(|s| {
        let with = s.spawn(|| first_tow(&[]));
        (first_tow(&["rope.friction=0"]), with.join().unwrap())
    });
    eprintln!("μ = 0: group {group:.4} m, Clyde {clyde:.3} m; μ = 0.3: group {with_friction:.3} m");
    assert!(clyde > 1.0, "Clyde towed only {clyde:.3} m");
    assert!(
        group < 0.05 * with_friction,
        "the group moved {group:.4} m, {with_friction:.3} m with friction"
    );
}

/// With μ = 0.3 the same tow drags the group along. Measured (seed 1, 16 substeps): 0.61 m
/// (0.651 m at 32).
#[test]
fn with_rope_friction_the_tow_moves_the_group() {
    let (group, clyde) = first_tow(&[]);
    eprintln!("μ = 0.3: group {group:.4} m, Clyde {clyde:.3} m");
    assert!(clyde > 1.0, "Clyde towed only {clyde:.3} m");
    assert!(group > 0.2, "the group moved only {group:.4} m");
}

/// Tier 2 (docs/testing.md).
mod e2e {
    use super::*;

    /// The tow does not depend on the substep length. This pins the gain of the rope–box
    /// sticking friction (`physics::rope`'s `update_rope_friction`): with the rope's sliding
    /// mass shared among the resting particles as its gain (about 0.4 kg a particle here, where
    /// a particle on a box face moves along it with a few grams) 99 % of the friction updates
    /// sit at ±μ·N, about half reverse it each substep, and the group moves 0.284, 0.456 and
    /// 0.264 m at 16, 32 and 64 substeps (seed 1). With the pair's own effective mass as the
    /// gain, and the sliding measured after the floor's friction: 0.614, 0.651 and 0.657 m.
    #[test]
    #[ignore = "tier 2: three stagings and tows, at 16, 32 and 64 substeps"]
    fn the_tow_converges_in_the_substeps() {
        let moved: Vec<f64> = [16, 32, 64]
            .iter()
            .map(|n| first_tow(&[&format!("world.substeps={n}")]).0)
            .collect();
        eprintln!("group moved {moved:.3?} m at 16, 32, 64 substeps");
        for m in &moved[..2] {
            assert!(
                (m - moved[2]).abs() < 0.1 * moved[2],
                "{moved:.3?} m at 16, 32, 64 substeps"
            );
        }
    }
}
