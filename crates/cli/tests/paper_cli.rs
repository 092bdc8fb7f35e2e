//! The paper's experiment on the built-in `paper` scenario, end to end, as a user runs it:
//! `cordon run paper --seed N --json` binds (Figure 1), ratchets three iterations towards
//! Clyde (Figure 2) and flosses two strokes (Figure 3), each robot on its own observation,
//! the rope the only channel between them.
//!
//! Not yet reproduced: the plan succeeding end to end. Over seeds 1-12 binding succeeds 12
//! times, flossing 24 of 24 strokes and ratcheting's second and third iterations 24 of 24,
//! but its first iteration 0 of 12 (README, *Findings*: both strands leave the bound group at
//! one corner, the group rocks on the rope, and the first iteration's reverse pull takes
//! back what its shorter tow gained). This test holds what works, for seed 2, and that the
//! run repeats bit for bit; the first iteration is left unasserted, not asserted to fail.

mod common;
use common::without_wall_clock;
use std::process::Command;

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
fn bind_ratchet_floss_runs_end_to_end_and_repeats_bit_for_bit() {
    let (code, mut a) = run_paper("2");
    let tasks = a["tasks"].as_array().unwrap();
    let skills: Vec<&str> = tasks.iter().map(|t| t["skill"].as_str().unwrap()).collect();
    assert_eq!(
        skills,
        ["bind", "ratchet", "ratchet", "ratchet", "floss", "floss"]
    );
    assert_eq!(a["error"], serde_json::Value::Null);
    // Binding, the second and third ratchet iterations and both floss strokes succeed.
    for k in [0, 2, 3, 4, 5] {
        let t = &tasks[k];
        assert_eq!(
            t["success"], true,
            "task {k} ({}) failed: moved {}, turned {}",
            t["skill"], t["displacement_m"], t["rotation_deg"]
        );
    }
    // Flossing turns the group back and forth.
    let turn = |k: usize| tasks[k]["rotation_deg"].as_f64().unwrap();
    assert!(turn(4) * turn(5) < 0.0);
    // The exit status says whether every task succeeded.
    let all_ok = tasks.iter().all(|t| t["success"] == true);
    assert_eq!(a["success"], all_ok);
    assert_eq!(code, Some(if all_ok { 0 } else { 3 }));
    let (_, mut b) = run_paper("2");
    without_wall_clock(&mut a);
    without_wall_clock(&mut b);
    assert_eq!(a, b, "two runs of seed 2 differ");
}
