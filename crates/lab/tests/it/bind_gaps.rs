//! What binding does not reproduce of the paper yet, each test ignored with its gap.

use crate::e2e::bind::{params, run};

/// The paper: if Bonnie skips giving slack, Clyde's crossing fails. The cause is reproduced
/// (above: he runs into her taut strand), the failure is not: without her slack 7 of seeds
/// 1-8 still bind (at the scenes' 16 substeps). He pushes on
/// against the strand at 20-22 N and gets across: the rope closes round the group at
/// 175.9-178.4 s (with the slack 176.4-189.4 s, and in seeds 1-6 only after Bonnie wakes,
/// 184.5-185.4 s). His push drags Ben's claw back, and in seeds 5-8 Ben takes it for
/// Bonnie's retension and leaves at 172.1-175.5 s, 10 s early; in seeds 1, 3 and 4 he leaves
/// on her retension as the paper has it. Seed 2 fails, but not at the crossing: the rope
/// closes round the group at 176.4 s, and Ben is never pushed back, so he never leaves.
#[test]
#[ignore = "fails: without her slack 7 of seeds 1-8 still bind (the paper: none)"]
fn without_bonnies_slack_the_crossing_fails() {
    let mut p = params();
    p.bonnie.skip_slack = true;
    let bound: Vec<u64> = (1..=8)
        .filter(|&seed| {
            let r = run(seed, p).0;
            eprintln!("seed {seed} without the slack: {:?}", r.failure);
            r.success
        })
        .collect();
    assert!(bound.is_empty(), "bound without the slack: seeds {bound:?}");
}
