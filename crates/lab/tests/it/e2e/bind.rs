//! Binding (paper Figure 1) on the paper scene: Clyde calibrates and circles the group, Ben
//! catches the rope at the corner, Bonnie gives slack in two steps, Clyde crosses over her
//! strand, Bonnie retensions and Ben leaves, Bonnie moves round to the side opposite Clyde;
//! the rope then crosses itself round every box. Each robot acts on its own observation
//! and the rope's tugs.

use lab::scenario::{built_in, load, Scenario};
use robots::tasks::{bind, BindParams};

/// The `paper` scenario with seed `seed` (Bonnie, Clyde and Ben are robots 0, 1 and 2).
fn paper(seed: u64) -> Scenario {
    load(
        built_in("paper").expect("built-in"),
        &[format!("seed={seed}")],
    )
    .expect("loads")
}

/// The paper scene's binding parameters (Ben's parking spot is the scenario's).
pub(crate) fn params() -> BindParams {
    paper(1).bind_params()
}

pub(crate) fn run(seed: u64, p: BindParams) -> (robots::tasks::TaskResult, robots::Rig) {
    let mut rig = paper(seed).build_rig().unwrap();
    let r = bind(&mut rig, [0, 1, 2], p, p.max_s, &mut |_| {}).unwrap();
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
#[ignore = "tier 2: one whole binding"]
fn the_paper_scene_binds_through_the_rope_signals_in_order() {
    let (r, rig) = run(1, params());
    assert!(r.success, "binding failed: enclosed {:?}", r.enclosed);
    assert_eq!(r.enclosed, Some(true));
    // The signals, in the paper's order.
    let circled = first(&r, "Clyde", "turned 1");
    let touched = first(&r, "Ben", "claw touched the rope");
    let dragged = first(&r, "Bonnie", "dragged 0.");
    let holding = first(&r, "Ben", "rope against the corner");
    let crossing = first(&r, "Clyde", "Wait → Cross");
    let crossed = first(&r, "Clyde", "turned 4");
    let retension = first(&r, "Bonnie", "WaitCross → Retension");
    let retensioned = first(&r, "Bonnie", "rope retensioned");
    // Ben leaves when the rope pushes him back: in the paper Bonnie's retension does, and
    // here too in seed 1 (in other seeds Clyde's push on the rope round his corner does).
    let pushed = first(&r, "Ben", "pushed back");
    eprintln!("circled {circled:.1} touched {touched:.1} dragged {dragged:.1} holding {holding:.1} crossed {crossed:.1} retension {retension:.1}-{retensioned:.1} Ben pushed {pushed:.1}");
    assert!(circled < touched && touched < dragged && dragged < holding);
    // Not the paper's order at the end of the crossing: Clyde's 45° ends under Bonnie's
    // retension, not before she wakes. His arc turns only as the rope pulls him round, and
    // on her slack strand he drives on nearly straight until she pulls it taut again
    // (in 24 of 24 `paper` seeds at 16 substeps, 7 of 24 at 32; with a later wake, 45 s,
    // his 45° just comes later). The
    // rope crosses itself all the same, and binding succeeds.
    assert!(holding < crossing && crossing < retension && retension < retensioned);
    assert!(crossing < crossed && crossed <= retensioned);
    assert!(holding < pushed);
    let moved_round = first(&r, "Bonnie", "turned 13");
    assert!(retensioned < moved_round);
    // Phase 4: Bonnie and Clyde end on opposite sides of the group.
    let s = rig.world.state();
    let (g, _) = rig.group_pose();
    let (b, c) = (
        s.body_position[rig.robots[0].body.index()] - g,
        s.body_position[rig.robots[1].body.index()] - g,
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

/// The world's state when seed 2's binding ends. It changes when the physics, a robot or a
/// controller changes; the failure prints the new one.
const SEED_2_HASH: u64 = 0xa96fddfacefee6fd;

#[test]
#[ignore = "tier 2: one whole binding"]
fn binding_ends_in_its_committed_state() {
    let (_, rig) = run(2, params());
    let hash = rig.world.state().hash();
    assert_eq!(hash, SEED_2_HASH, "seed 2's binding ended in {hash:#018x}");
}

/// What Clyde's crossing meets, measured along a binding: the largest rope tension while he
/// crosses and the rope has not yet closed round the group, N; when it first crossed itself
/// round every box, s; when Ben left (if he did) and when Bonnie woke to retension, s.
struct Crossing {
    max_tension_n: f64,
    enclosed_s: Option<f64>,
    ben_left_s: Option<f64>,
    bonnie_woke_s: f64,
    /// When Clyde started his crossing, s.
    crossing_s: f64,
}

/// `cross_at`: Clyde crosses then (s from binding's start) instead of when his scan shows
/// her slack — without it he would wait for a slack that never comes, and the ablation
/// would change his timing as well as her slack.
fn crossing(seed: u64, skip_slack: bool, cross_at: Option<f64>) -> Crossing {
    let mut rig = paper(seed).build_rig().unwrap();
    let mut p = params();
    p.bonnie.skip_slack = skip_slack;
    if let Some(t) = cross_at {
        p.clyde.cross_by_s = t;
    }
    let (mut max_tension_n, mut enclosed_s, mut last_check) = (0.0f64, None, 0.0);
    let r = bind(&mut rig, [0, 1, 2], p, p.max_s, &mut |rig| {
        let t = rig.world.time();
        if enclosed_s.is_some() || rig.robots[1].state != "rotationally compliant: crossing" {
            return;
        }
        max_tension_n = max_tension_n.max(rig.max_tension());
        // The loop test walks the whole rope: twice a second is enough.
        if t - last_check >= 0.5 {
            last_check = t;
            if rig.loop_encloses_boxes() == Some(true) {
                enclosed_s = Some(t);
            }
        }
    })
    .unwrap();
    let ben_left_s = r
        .events
        .iter()
        .find(|e| e.robot == "Ben" && e.what.contains("pushed back"))
        .map(|e| e.time_s);
    Crossing {
        max_tension_n,
        enclosed_s,
        ben_left_s,
        bonnie_woke_s: first(&r, "Bonnie", "WaitCross → Retension"),
        crossing_s: first(&r, "Clyde", "Wait → Cross"),
    }
}

/// The paper's reason for Bonnie's slack, reproduced: her strand must lie on the floor
/// (Fp = 0) for Clyde to cross it. With the slack the rope carries about 2 N at most while
/// he crosses (2.0-2.1 N, seeds 1-2); without it, Clyde crossing when he did with it, her
/// strand stays lifted and taut, and he runs into it at 20.7-21.1 N.
#[test]
#[ignore = "tier 2: four whole bindings"]
fn without_bonnies_slack_clyde_runs_into_her_taut_strand() {
    for seed in [1, 2] {
        // Without the slack Clyde crosses when he did with it.
        let with = crossing(seed, false, None);
        let without = crossing(seed, true, Some(with.crossing_s));
        eprintln!(
            "seed {seed}: crossing at most {:.1} N with the slack, {:.1} N without; Ben left \
             {:?} / {:?}, Bonnie woke {:.1} s / {:.1} s; enclosed {:?} / {:?}",
            with.max_tension_n,
            without.max_tension_n,
            with.ben_left_s,
            without.ben_left_s,
            with.bonnie_woke_s,
            without.bonnie_woke_s,
            with.enclosed_s,
            without.enclosed_s,
        );
        assert!(
            with.max_tension_n < 5.0,
            "seed {seed}: {:.1} N",
            with.max_tension_n
        );
        assert!(
            without.max_tension_n > 10.0,
            "seed {seed}: {:.1} N",
            without.max_tension_n
        );
    }
}
