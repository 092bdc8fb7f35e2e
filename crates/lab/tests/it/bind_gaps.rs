//! What binding does not reproduce of the paper yet, each test ignored with its gap.

use crate::e2e::bind::{params, run};

/// The paper: if Bonnie skips giving slack, Clyde's crossing fails. The cause is reproduced
/// (`e2e::bind`: he runs into her taut strand at about 21 N), the failure is not: without
/// her slack, Clyde crossing when he did with it, the rope still closes round every box in
/// 8 of seeds 1-8 (16 substeps). He pushes on against the strand and gets across.
#[test]
#[ignore = "fails: without her slack the loop still encloses every box in 8 of seeds 1-8 (the paper: none)"]
fn without_bonnies_slack_the_crossing_fails() {
    let bound: Vec<u64> = (1..=8)
        .filter(|&seed| {
            // Clyde crosses when he did with the slack: waiting for a slack his scan never
            // shows, he would change his timing as well.
            let with = run(seed, params()).0;
            let mut p = params();
            p.bonnie.skip_slack = true;
            p.clyde.cross_by_s = with
                .events
                .iter()
                .find(|e| e.robot == "Clyde" && e.what.contains("Wait → Cross"))
                .map_or(p.clyde.cross_by_s, |e| e.time_s);
            let r = run(seed, p).0;
            eprintln!(
                "seed {seed} without the slack: enclosed {:?} ({:?})",
                r.enclosed, r.failure
            );
            // Bound: the loop round every box. Not `success`: Clyde's crossing by his
            // timer logs the wait's timeout, which the judge counts whatever the crossing
            // did.
            r.enclosed == Some(true)
        })
        .collect();
    assert!(bound.is_empty(), "bound without the slack: seeds {bound:?}");
}
