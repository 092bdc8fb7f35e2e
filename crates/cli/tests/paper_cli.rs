//! The paper's experiment on the built-in `paper` scenario, end to end, as a user runs it:
//! `cordon run paper --seed N --json` binds (Figure 1), ratchets three iterations towards
//! Clyde (Figure 2) and flosses two strokes (Figure 3), each robot on its own observation,
//! the rope the only channel between them.
//!
//! The claim, for seed 2: the plan bind, ratchet:3, floss:2 succeeds end to end
//! (exit status 0), and the run repeats bit for bit. (11 of seeds 1-12 succeed; seed 9
//! misses a stop signal: README, *Findings*.)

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
    // Flossing turns the group back and forth.
    let turn = |k: usize| tasks[k]["rotation_deg"].as_f64().unwrap();
    assert!(turn(4) * turn(5) < 0.0);
    let (_, mut b) = run_paper("2");
    without_wall_clock(&mut a);
    without_wall_clock(&mut b);
    assert_eq!(a, b, "two runs of seed 2 differ");
}
