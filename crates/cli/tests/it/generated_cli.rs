//! Generated scenes through the CLI: `scenarios generate` prints a scene that `run` runs,
//! `trials --generated` runs one scene per seed with its hash in each line, and bad flags
//! are refused with exit 2 naming the flag, nothing written.

use crate::common::cordon;

#[test]
fn a_generated_scene_runs_through_the_cli() {
    let dir = std::env::temp_dir().join(format!("cordon-generated-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scene.toml");
    let out = cordon(&[
        "scenarios",
        "generate",
        "--seed",
        "3",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = cordon(&["scenarios", "generate", "--seed", "3"]);
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        String::from_utf8(printed.stdout).unwrap(),
        "--out writes what stdout prints"
    );
    // Staging (Bonnie and Clyde back away until the rope holds them) is short; the run
    // reports each task with its `failure` field.
    let out = cordon(&["run", file.to_str().unwrap(), "--plan", "stage", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    assert_eq!(v["scenario"], "generated-3");
    let task = &v["tasks"][0];
    assert_eq!(task["skill"], "stage");
    assert!(task.get("failure").is_some(), "{task}");
    assert!(task["duration_s"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn trials_run_one_generated_scene_per_seed() {
    let out = cordon(&[
        "trials",
        "--generated",
        "--box-count",
        "3",
        "--runs",
        "2",
        "--seed-start",
        "11",
        "--plan",
        "stage",
        "--jobs",
        "2",
    ]);
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2, "{}", String::from_utf8_lossy(&out.stderr));
    for (line, seed) in lines.iter().zip([11, 12]) {
        assert_eq!(line["seed"], seed);
        assert_eq!(line["scene"]["seed"], seed);
        assert_eq!(line["scene"]["boxes"], 3);
        assert_eq!(line["scene"]["hash"].as_str().unwrap().len(), 16);
    }
    assert_ne!(lines[0]["scene"]["hash"], lines[1]["scene"]["hash"]);
}

#[test]
fn bad_generator_flags_are_refused_by_name() {
    for (args, flag) in [
        (
            vec!["scenarios", "generate", "--seed", "1", "--boxes", "0..3"],
            "--boxes",
        ),
        (
            vec!["scenarios", "generate", "--seed", "1", "--box-count", "9"],
            "--box-count",
        ),
        (
            vec![
                "scenarios",
                "generate",
                "--seed",
                "1",
                "--side-m",
                "0.6..0.2",
            ],
            "--side-m",
        ),
        (
            vec!["scenarios", "generate", "--seed", "1", "--mass-kg", "heavy"],
            "--mass-kg",
        ),
        (
            vec![
                "scenarios",
                "generate",
                "--seed",
                "1",
                "--gap-m",
                "-0.1..0.1",
            ],
            "--gap-m",
        ),
        (
            vec![
                "scenarios",
                "generate",
                "--seed",
                "1",
                "--spread-deg",
                "NaN",
            ],
            "--spread-deg",
        ),
        (
            vec!["scenarios", "generate", "--seed", "1", "--plan", "dance"],
            "--plan",
        ),
        (
            vec!["trials", "paper", "--runs", "1", "--boxes", "2..3"],
            "--boxes",
        ),
        (
            vec![
                "scenarios",
                "generate",
                "--seed",
                "1",
                "--out",
                "/nonexistent-cordon-dir/scene.toml",
            ],
            "--out",
        ),
    ] {
        let out = cordon(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?} wrote output");
    }
}
