//! `cordon trials`: one JSON line per trial in seed order, the same lines on a rerun and on
//! any number of jobs (wall-clock fields aside), a closing reliability summary, and bad input
//! refused with exit 2 naming the flag.

use std::process::{Command, Output};

fn cordon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(args)
        .output()
        .expect("cordon runs")
}

/// Drops the fields that measure the machine, not the trial, at any depth.
fn without_wall_clock(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(k, _)| {
                    !matches!(k.as_str(), "wall_seconds" | "real_time_factor" | "jobs")
                })
                .map(|(k, v)| (k, without_wall_clock(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.into_iter().map(without_wall_clock).collect()),
        v => v,
    }
}

/// Runs a short trials command and returns its stdout lines as JSON, wall clock removed.
fn trials(jobs: &str) -> Vec<serde_json::Value> {
    let out = cordon(&[
        "trials",
        "prebound",
        "--runs",
        "2",
        "--seed-start",
        "7",
        "--plan",
        "stage,floss:1",
        "--jobs",
        jobs,
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| without_wall_clock(serde_json::from_str(l).expect("each line is JSON")))
        .collect()
}

#[test]
fn two_runs_give_two_lines_in_seed_order_and_the_same_output_again() {
    let a = trials("2");
    assert_eq!(a.len(), 3, "two trial lines and the summary");
    for (line, seed) in a.iter().zip([7, 8]) {
        assert_eq!(line["seed"], seed);
        assert!(line["success"].is_boolean());
        let tasks = line["tasks"].as_array().unwrap();
        assert_eq!(tasks.len(), 2);
        assert_eq!(tasks[0]["skill"], "stage");
        assert_eq!(tasks[1]["skill"], "floss");
        for t in tasks {
            for key in ["success", "duration_s", "displacement_m", "rotation_deg"] {
                assert!(t.get(key).is_some(), "task lacks {key}");
            }
        }
    }
    let s = &a[2];
    assert_eq!(s["runs"], 2);
    assert_eq!(s["seed_start"], 7);
    let skills = s["skills"].as_array().unwrap();
    assert_eq!(skills[0]["skill"], "stage");
    assert_eq!(skills[0]["attempts"], 2);
    assert_eq!(skills[1]["skill"], "floss");
    assert_eq!(skills[1]["attempts"], 2);
    // Deterministic per seed: a rerun, and a run on one thread, print the same.
    assert_eq!(a, trials("2"));
    assert_eq!(a, trials("1"));
}

#[test]
fn the_wall_clock_fields_are_there() {
    let out = cordon(&["trials", "prebound", "--runs", "1", "--plan", "stage"]);
    assert_eq!(out.status.code(), Some(0));
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(line["wall_seconds"].as_f64().unwrap() > 0.0);
    assert!(line["real_time_factor"].as_f64().unwrap() > 0.0);
    // Without --json the reliability table goes to stderr, stdout holding only the lines.
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1/1"), "{err}");
}

#[test]
fn bad_input_exits_2_and_names_the_flag() {
    for (args, needle) in [
        (vec!["--runs", "0"], "--runs"),
        (vec!["--runs", "-2"], "--runs"),
        (vec!["--runs", "2", "--seed-start", "-1"], "--seed-start"),
        (vec!["--runs", "2", "--jobs", "0"], "--jobs"),
        (
            vec!["--runs", "2", "--seed-start", "18446744073709551615"],
            "--seed-start",
        ),
        (vec!["--runs", "2", "--plan", "ratchet:x"], "--plan"),
        (
            vec!["--runs", "2", "--set", "robot.2.battery=-1"],
            "robot.2.battery",
        ),
        (vec!["--plan", "stage"], "--runs"),
    ] {
        let mut full = vec!["trials", "prebound"];
        full.extend(&args);
        let out = cordon(&full);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` does not name {needle}"
        );
        assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
    }
}
