//! Binding (paper Figure 1) on the paper scene: Clyde calibrates and circles the group, Ben
//! catches the rope at the corner, Bonnie gives slack in two steps, Clyde crosses over her
//! strand, Bonnie retensions and Ben leaves, Bonnie moves round to the side opposite Clyde;
//! the rope then crosses itself round every box. Each robot acts on its own observation
//! and the rope's tugs.

use robots::scenes::PaperScene;
use robots::tasks::{bind, BindParams};

fn run(seed: u64, p: BindParams) -> (robots::tasks::TaskResult, robots::Rig) {
    let mut rig = PaperScene {
        seed,
        ..Default::default()
    }
    .build()
    .unwrap();
    let r = bind(&mut rig, [0, 1, 2], p, 400.0, &mut |_| {}).unwrap();
    (r, rig)
}

fn first(r: &robots::tasks::TaskResult, robot: &str, needle: &str) -> f64 {
    r.events
        .iter()
        .find(|e| e.robot == robot && e.what.contains(needle))
        .unwrap_or_else(|| panic!("{robot} never logged `{needle}`"))
        .time_s
}

#[test]
fn the_paper_scene_binds_through_the_rope_signals_in_order() {
    let (r, rig) = run(1, BindParams::default());
    assert!(r.success, "binding failed: enclosed {:?}", r.enclosed);
    assert_eq!(r.enclosed, Some(true));
    // The signals, in the paper's order.
    let circled = first(&r, "Clyde", "turned 1");
    let touched = first(&r, "Ben", "claw touched the rope");
    let dragged = first(&r, "Bonnie", "dragged 0.");
    let holding = first(&r, "Ben", "rope against the corner");
    let crossed = first(&r, "Clyde", "turned 4");
    let retension = first(&r, "Bonnie", "WaitCross → Retension");
    let retensioned = first(&r, "Bonnie", "rope retensioned");
    // Ben leaves when the rope pushes him back: in the paper Bonnie's retension does; here
    // in most seeds the rope round his corner already does during Clyde's crossing.
    let pushed = first(&r, "Ben", "pushed back");
    eprintln!("circled {circled:.1} touched {touched:.1} dragged {dragged:.1} holding {holding:.1} crossed {crossed:.1} retension {retension:.1}-{retensioned:.1} Ben pushed {pushed:.1}");
    assert!(circled < touched && touched < dragged && dragged < holding);
    assert!(holding < crossed && crossed < retension && retension < retensioned);
    assert!(holding < pushed);
    let moved_round = first(&r, "Bonnie", "turned 13");
    assert!(retensioned < moved_round);
    // Phase 4: Bonnie and Clyde end on opposite sides of the group.
    let s = rig.world.state();
    let (g, _) = rig.group_pose();
    let (b, c) = (
        s.body_position[rig.robots[0].body] - g,
        s.body_position[rig.robots[1].body] - g,
    );
    let apart = b.angle_to(c).abs().to_degrees();
    assert!(
        apart > 135.0,
        "Bonnie and Clyde {apart:.0}° apart round the group"
    );
    // The group was bound where it stood (the robots pull a slack rope round it): it moves
    // 0.08-0.18 m (file scenario, seeds 1-12), most of it while Ben presses the rope into
    // his corner and while Bonnie moves round against Clyde's held steering (seed 1).
    assert!(
        r.displacement_m[0].hypot(r.displacement_m[1]) < 0.2,
        "{:?}",
        r.displacement_m
    );
    assert!(rig.world.time() < 300.0);
}

#[test]
fn binding_is_deterministic_for_a_seed() {
    let (a, ra) = run(2, BindParams::default());
    let (b, rb) = run(2, BindParams::default());
    assert_eq!(a.events, b.events);
    assert_eq!(
        ra.world.state().body_position,
        rb.world.state().body_position
    );
    assert_eq!(ra.world.rope_nodes(0), rb.world.rope_nodes(0));
}

/// The paper: if Bonnie skips giving slack, Clyde's crossing fails. Not reproduced: without
/// her slack 7 of seeds 1-8 still bind (seed 6 does not; measured 2026-12-13 with the paper
/// scene's Bonnie at (−2.8, −0.45), where Clyde's circle ends 0.35-0.61 m short of her (seed 6: 0.14 m)
/// strand, and with the skip holding her still for as long as each slack move would take,
/// so that every later timing is the protocol's own). What happens (seed 1): her strand,
/// held by Ben's pinch and her brakes, stays at 16 N, and Clyde's crossing runs into it
/// (15-21 N against his body for 3.5 s); that pull drags Ben's claw back, Ben takes it for
/// Bonnie's retension signal and leaves (171.7 s, against 175.1 s with the slack), the
/// strand, released, drops to the floor and Clyde drives over it. (With Bonnie at
/// (−2.8, −0.15) Clyde ended his circle on top of her strand, so there was nothing to
/// cross: seeds 1-8 all bound.) Under the corrected rope model (`PaperScene::rope_model =
/// RopeModelOptions::CORRECTED`, 2026-12-14) seeds 1-6 all bind, with the slack and without;
/// under today's default rope (2026-12-21) seeds 1-8 all bind without it. The figures above
/// are the swept rope's (`RopeModelOptions::SWEPT`).
#[test]
#[ignore = "not reproduced: without her slack seeds 1-8 still bind"]
fn without_bonnies_slack_the_crossing_fails() {
    let mut p = BindParams::default();
    p.bonnie.skip_slack = true;
    let bound: Vec<u64> = (1..=8).filter(|&seed| run(seed, p).0.success).collect();
    assert!(bound.is_empty(), "bound without the slack: seeds {bound:?}");
}
