//! The `prebound` scenario's plan end to end through `robots::plan`, ending in its committed state.

use lab::scenario::{built_in, load};
use robots::plan::{parse_plan, run_plan};

fn run(seed: u64) -> (robots::plan::PlanReport, u64, f64) {
    let sc = load(built_in("prebound").unwrap(), &[format!("seed={seed}")]).unwrap();
    let steps = parse_plan(&["stage".into(), "ratchet:2".into(), "floss:2".into()]).unwrap();
    let (b, c) = sc.rope_robots().unwrap();
    let mut rig = sc.build_rig().unwrap();
    let r = run_plan(&mut rig, &steps, b, c, &sc.plan_params(), &mut |_| {});
    // Deepest overlap between two boxes at the end, m (0 when none touch).
    let corners: Vec<[geom::DVec2; 4]> = rig
        .boxes
        .iter()
        .map(|&k| {
            let v = robots::metrics::body_corners(&rig.world, k);
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    let mut overlap = 0.0_f64;
    for i in 0..corners.len() {
        for j in i + 1..corners.len() {
            overlap = overlap.max(-analysis::contact::sat_gap(&corners[i], &corners[j]));
        }
    }
    (r, rig.world.state().hash(), overlap)
}

/// The world's state when seed 1's plan ends. It changes when the physics, a robot or a
/// controller changes; the failure prints the new one.
const STATE_HASH: u64 = 0x3e315d38c80fee47;

#[test]
#[ignore = "tier 2: the prebound plan, stage, ratchet:2, floss:2"]
fn prebound_plan_succeeds_and_ends_in_its_committed_state() {
    let (a, ha, overlap) = run(1);
    for t in &a.tasks {
        eprintln!(
            "{} {} {:.1} s [{:.3}, {:.3}] m {:.1}° rtf {:.1}",
            t.skill,
            t.success,
            t.duration_s,
            t.displacement_m[0],
            t.displacement_m[1],
            t.rotation_deg,
            t.real_time_factor
        );
    }
    eprintln!("deepest box overlap at the end: {overlap:.4} m");
    assert!(a.error.is_none(), "{:?}", a.error);
    assert_eq!(a.tasks.len(), 5);
    assert!(a.success, "{:#?}", a.tasks);
    assert_eq!(ha, STATE_HASH, "the plan ended in {ha:#018x}");
}
