//! The paper's experiment on the built-in `paper` scenario, end to end, as a user runs it:
//! `cordon run paper --seed N --json` binds (Figure 1), ratchets three iterations towards
//! Clyde (Figure 2) and flosses two strokes (Figure 3), each robot on its own observation,
//! the rope the only channel between them.
//!
//! The claim, for seed 2: the plan bind, ratchet:3, floss:2 succeeds end to end (exit
//! status 0), every ratchet handshake in step, and the run ends in its committed state.

use std::process::Command;

/// The world's state at the end of `cordon run paper --seed 2` (`state_hash`). It changes
/// when the physics, a robot or a controller changes; the failure prints the new one.
const SEED_2_HASH: &str = "4f893801ee4ed21a";

fn run_paper(seed: &str) -> (Option<i32>, serde_json::Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(["run", "paper", "--seed", seed, "--json"])
        .output()
        .expect("cordon runs");
    let v = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!("{e}: {}", String::from_utf8_lossy(&out.stderr));
    });
    (out.status.code(), v)
}

#[test]
#[ignore = "tier 2: the paper's whole plan, bind, ratchet:3, floss:2"]
fn bind_ratchet_floss_runs_end_to_end_in_its_committed_state() {
    let (code, a) = run_paper("2");
    let tasks = a["tasks"].as_array().unwrap();
    let skills: Vec<&str> = tasks.iter().map(|t| t["skill"].as_str().unwrap()).collect();
    assert_eq!(
        skills,
        ["bind", "ratchet", "ratchet", "ratchet", "floss", "floss"]
    );
    assert_eq!(a["error"], serde_json::Value::Null);
    // Every task succeeds: binding, the three ratchet iterations, both floss strokes.
    for (k, t) in tasks.iter().enumerate() {
        assert_eq!(
            t["success"], true,
            "task {k} ({}) failed: moved {}, turned {}",
            t["skill"], t["displacement_m"], t["rotation_deg"]
        );
    }
    assert_eq!(a["success"], true);
    assert_eq!(code, Some(0));
    // Each ratchet iteration ends as the paper has it: Clyde digs in at the group and Bonnie,
    // pulling the rope round it, notices that stop signal while he holds it (not a false
    // one before, nor his next tow after).
    let events = |k: usize| tasks[k]["events"].as_array().unwrap().clone();
    for k in 1..=3 {
        let ev = events(k);
        let at = |robot: &str, what: &str| -> Vec<f64> {
            ev.iter()
                .filter(|e| e["robot"] == robot && e["what"].as_str().unwrap().contains(what))
                .map(|e| e["time_s"].as_f64().unwrap())
                .collect()
        };
        let sent = at("Clyde", "stop signal sent");
        let done = at("Clyde", "done");
        let noticed = at("Bonnie", "stop signal noticed");
        assert_eq!((sent.len(), done.len()), (1, 1), "task {k}: {ev:?}");
        assert!(
            noticed.iter().any(|&t| sent[0] <= t && t <= done[0]),
            "task {k}: Bonnie did not notice Clyde's dig-in ({:.2}-{:.2} s) while he held it: {noticed:?}",
            sent[0],
            done[0]
        );
    }
    // Flossing turns the group back and forth.
    let turn = |k: usize| tasks[k]["rotation_deg"].as_f64().unwrap();
    assert!(turn(4) * turn(5) < 0.0);
    assert_eq!(
        a["state_hash"], SEED_2_HASH,
        "seed 2 ended in another state"
    );
}
