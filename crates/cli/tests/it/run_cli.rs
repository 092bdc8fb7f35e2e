//! `cordon run`: bad input exits 2 naming the flag or field, and a short plan reports its
//! tasks, events and timing in JSON.

use crate::common::cordon;

#[test]
fn bad_input_exits_2_and_names_it() {
    for (args, needle) in [
        (vec!["run", "prebound", "--plan", "bind"], "--plan"),
        (vec!["run", "--plan", "ratchet:0"], "--plan"),
        (vec!["run", "--set", "robot.1.battery=2"], "robot.1.battery"),
        (vec!["run", "no-such-scenario"], "SCENARIO"),
        (vec!["run", "tightening"], "--plan"),
    ] {
        let out = cordon(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
    }
}

/// With no SCENARIO, `run` runs the built-in `paper` (its errors name the scenario).
#[test]
fn the_default_scenario_is_paper() {
    let out = cordon(&["run", "--set", "robot.1.battery=2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("paper: robot.1.battery"), "{err}");
}

#[test]
fn a_staged_plan_reports_json() {
    let out = cordon(&["run", "prebound", "--plan", "stage", "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = &v["tasks"][0];
    assert_eq!(t["skill"], "stage");
    assert_eq!(t["success"], true);
    assert_eq!(t["enclosed"], true);
    assert!(t["events"].as_array().unwrap().len() >= 2);
    assert!(v["sim_seconds"].as_f64().unwrap() > 1.0);
    assert!(v["real_time_factor"].as_f64().unwrap() > 0.0);
    assert!(v["wall_seconds"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_failed_task_exits_3_after_its_report() {
    // Flat batteries: staging succeeds (the rope is taut at once), the stroke turns nothing.
    let out = cordon(&[
        "run",
        "prebound",
        "--plan",
        "stage,floss:1",
        "--set",
        "robot.1.battery=0",
        "--set",
        "robot.2.battery=0",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["success"], false);
    assert_eq!(v["tasks"][1]["skill"], "floss");
    assert_eq!(v["tasks"][1]["success"], false);
    assert!(v["error"].is_null());
}
