//! `cordon demo` as a user runs it: a short plan writes its summary, snapshots and replay;
//! a plan whose task fails still writes them and exits 3; bad input exits 2 naming the flag,
//! with nothing written.

use crate::common::cordon;
use std::path::{Path, PathBuf};

/// A fresh folder for one test; its `out` child is the demo's output folder.
pub(crate) fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cordon-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap()
}

/// Names of the files in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_short_plan_writes_summary_snapshots_and_replay() {
    let dir = scratch("demo-short");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let run = cordon(&[
        "demo",
        "--scenario",
        "prebound",
        "--plan",
        "stage,ratchet:1",
        "--seed",
        "2",
        "--out",
        o,
    ]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(0), "{err}");
    assert!(
        err.contains("scenario `prebound`"),
        "says which scenario ran: {err}"
    );
    let table = String::from_utf8_lossy(&run.stdout);
    assert!(table.contains("ratchet") && table.contains("real-time factor"));
    assert!(
        table.contains("act 1 of 1: scenario `prebound`, plan stage,ratchet:1, seed 2"),
        "the table says which act it is: {table}"
    );

    let whole = summary(&out);
    assert_eq!(whole["acts"].as_array().unwrap().len(), 1);
    assert_eq!(whole["success"], true);
    let v = &whole["acts"][0];
    assert_eq!(v["scenario"], "prebound");
    assert_eq!(v["seed"], 2);
    assert_eq!(v["plan"], serde_json::json!(["stage", "ratchet:1"]));
    assert_eq!(v["success"], true);
    assert!(v["error"].is_null());
    let tasks = v["tasks"].as_array().unwrap();
    assert_eq!(tasks.len(), 2);
    for (t, skill) in tasks.iter().zip(["stage", "ratchet"]) {
        assert_eq!(t["skill"], skill);
        assert!(t["success"].is_boolean());
        assert!(t["duration_s"].as_f64().unwrap() > 0.0);
        assert_eq!(t["displacement_m"].as_array().unwrap().len(), 2);
        assert!(t["rotation_deg"].is_f64());
        assert!(!t["events"].as_array().unwrap().is_empty());
    }
    for key in ["sim_seconds", "wall_seconds", "real_time_factor"] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    let skills = v["skills"].as_array().unwrap();
    assert_eq!(skills.len(), 2);
    for s in skills {
        assert_eq!(s["attempts"], 1);
        assert!(s["real_time_factor"].as_f64().unwrap() > 0.0);
    }

    let snaps = out.join("snapshots").join("1-prebound");
    assert_eq!(names(&out.join("snapshots")), ["1-prebound"]);
    assert_eq!(
        names(&snaps),
        ["00-start.svg", "01-stage.svg", "02-ratchet-1.svg"]
    );
    for f in names(&snaps) {
        let svg = std::fs::read_to_string(snaps.join(&f)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{f}"
        );
        for text in ["x (m)", "y (m)", "rope tension (N)", "Bonnie", "Clyde"] {
            assert!(svg.contains(text), "{f} lacks {text:?}");
        }
    }
    let html = std::fs::read_to_string(out.join("replay-1-prebound.html")).unwrap();
    assert!(html.contains("Bonnie") && html.contains("rope taut"));
    // The last frame shows each robot's state after its last event: a robot whose last
    // state change went to Done is "done" there.
    let replay: lab::replay::Replay =
        serde_json::from_str(lab::replay::embedded_json(&html).unwrap()).unwrap();
    let last = replay.frames.last().unwrap();
    let mut done = 0;
    for (k, robot) in replay.robots.iter().enumerate() {
        let change = replay
            .events
            .iter()
            .rev()
            .find(|e| e.robot == robot.name && e.what.starts_with("state: "));
        if change.is_some_and(|e| e.what.ends_with("→ Done")) {
            assert_eq!(last.states[k], "done", "{}", robot.name);
            done += 1;
        }
    }
    assert!(
        done > 0,
        "no robot finished with a Done state: nothing checked"
    );
    // Nothing but the three outputs, and no staging folder left beside them.
    assert_eq!(
        names(&out),
        ["replay-1-prebound.html", "snapshots", "summary.json"]
    );
    assert_eq!(names(&dir), ["out"]);

    // A shorter plan into the same folder replaces the earlier snapshots rather than mixing.
    let again = cordon(&[
        "demo",
        "--scenario",
        "prebound",
        "--plan",
        "stage",
        "--out",
        o,
    ]);
    assert_eq!(again.status.code(), Some(0));
    assert_eq!(
        names(&out.join("snapshots").join("1-prebound")),
        ["00-start.svg", "01-stage.svg"]
    );
    assert_eq!(
        summary(&out)["acts"][0]["tasks"].as_array().unwrap().len(),
        1
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failed_task_still_writes_and_exits_3() {
    let dir = scratch("demo-fail");
    let out = dir.join("out");
    // Flat batteries: the rope is taut at once (staging succeeds), but no stroke turns the group.
    let run = cordon(&[
        "demo",
        "--scenario",
        "prebound",
        "--plan",
        "stage,floss:1",
        "--set",
        "robot.1.battery=0",
        "--set",
        "robot.2.battery=0",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(3), "{err}");
    assert!(err.contains("floss"), "{err}");
    let printed: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let v = summary(&out);
    assert_eq!(v["success"], false);
    assert_eq!(v["acts"][0]["tasks"][1]["success"], false);
    assert_eq!(printed["acts"], v["acts"]);
    assert!(out.join("replay-1-prebound.html").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_names_the_flag_and_writes_nothing() {
    let dir = scratch("demo-bad");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    for (args, needle) in [
        (vec!["--plan", "floss:101"], "--plan"),
        (vec!["--plan", "ratchet:0"], "--plan"),
        (vec!["--plan", "jump"], "--plan"),
        (vec!["--set", "robot.1.battery=2"], "robot.1.battery"),
        (vec!["--set", "nonsense"], "--set"),
        (vec!["--scenario", "no-such-scenario"], "--scenario"),
        (vec!["--seed", "-1"], "--seed"),
        (vec!["--scenario", "tightening"], "--plan"),
    ] {
        let mut full = vec!["demo", "--out", o];
        full.extend(&args);
        let run = cordon(&full);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` does not name {needle}"
        );
        assert!(run.stdout.is_empty(), "{args:?} printed on stdout");
        assert!(!out.exists(), "{args:?} wrote its output folder");
    }
    let run = cordon(&["demo", "--out", file.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--out"));
    assert_eq!(names(&dir), ["a-file"]);
    let _ = std::fs::remove_dir_all(&dir);
}
