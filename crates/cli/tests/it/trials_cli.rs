//! `cordon trials`: one JSON line per trial in seed order, the same lines on a rerun and on
//! any number of jobs (wall-clock fields aside), a closing reliability summary, and bad input
//! refused with exit 2 naming the flag. At scale: `--out` files that resume after a torn line
//! or a `kill -9`, `--shard` runs that `trials merge` combines into the unsharded summary, and
//! merges that refuse overlapping or foreign files.

use crate::common::cordon;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Drops the fields that measure the machine, not the trial, at any depth.
fn without_wall_clock(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(k, _)| {
                    !matches!(
                        k.as_str(),
                        "wall_seconds" | "real_time_factor" | "jobs" | "throughput"
                    )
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
        (vec!["--runs", "2", "--shard", "2/2"], "--shard"),
        (vec!["--runs", "2", "--shard", "0/0"], "--shard"),
        (vec!["--runs", "2", "--shard", "1"], "--shard"),
        (vec!["--runs", "2", "--shard", "x/3"], "--shard"),
        (vec!["--runs", "2", "--shard", "-1/3"], "--shard"),
        (vec!["--runs", "2", "--shard", "1/2/3"], "--shard"),
        (vec!["--runs", "2", "--out", "/"], "--out"),
        (vec!["--runs", "2", "--progress", "sometimes"], "--progress"),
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

/// The cheap experiment of the tests below: `prebound`, plan `stage`, seeds 3..=6.
const CHEAP: [&str; 8] = [
    "trials",
    "prebound",
    "--plan",
    "stage",
    "--runs",
    "4",
    "--seed-start",
    "3",
];

/// The folder of one test, `name`.
fn scratch_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("cordon-trials-{}-{name}", std::process::id()))
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = scratch_path(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the cheap experiment with `extra` flags and checks its exit code.
fn cheap(extra: &[&str], code: i32) -> Output {
    let mut args = CHEAP.to_vec();
    args.extend(extra);
    let out = cordon(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    out
}

/// A trial file's lines as JSON, wall clock removed, in seed order.
fn lines_of(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.ends_with('\n'), "{} ends mid-line", path.display());
    let mut v: Vec<serde_json::Value> = text
        .lines()
        .map(|l| without_wall_clock(serde_json::from_str(l).expect("each line is JSON")))
        .collect();
    v.sort_by_key(|l| l["seed"].as_u64().unwrap());
    v
}

/// The uninterrupted run's lines and `--json` summary (wall clock removed), computed once.
fn reference() -> &'static (Vec<serde_json::Value>, serde_json::Value) {
    static REF: OnceLock<(Vec<serde_json::Value>, serde_json::Value)> = OnceLock::new();
    REF.get_or_init(|| {
        let dir = scratch("reference");
        let file = dir.join("all.jsonl");
        let out = cheap(&["--out", file.to_str().unwrap(), "--json"], 0);
        // With --out the lines go to the file and only the summary to stdout.
        let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let lines = lines_of(&file);
        assert_eq!(lines.len(), 4);
        assert_eq!(
            lines
                .iter()
                .map(|l| l["seed"].as_u64().unwrap())
                .collect::<Vec<_>>(),
            [3, 4, 5, 6]
        );
        for l in &lines {
            assert_eq!(l["schema_version"], 1);
            assert_eq!(l["scenario"], "prebound");
            assert!(l["scenario_hash"].as_str().unwrap().starts_with("sha256:"));
            assert_eq!(l["plan"], serde_json::json!(["stage"]));
        }
        assert_eq!(summary["trials"], 4);
        assert_eq!(summary["complete"], true);
        (lines, without_wall_clock(summary))
    })
}

#[test]
fn a_rerun_after_a_torn_last_line_drops_it_and_ends_as_an_uninterrupted_run() {
    let (want, want_summary) = reference();
    let dir = scratch("torn");
    let file = dir.join("t.jsonl");
    // One whole line and part of the next: a write cut short.
    let src = std::fs::read_to_string(scratch_path("reference").join("all.jsonl")).unwrap();
    let cut = src.find('\n').unwrap() + 1 + 40;
    std::fs::write(&file, &src[..cut]).unwrap();
    let out = cheap(&["--out", file.to_str().unwrap(), "--json"], 0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("torn last line"), "{err}");
    assert!(err.contains("1 done already, 3 to run"), "{err}");
    assert_eq!(&lines_of(&file), want);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["throughput"]["trials_resumed"], 1);
    assert_eq!(summary["throughput"]["trials_run"], 3);
    assert_eq!(&without_wall_clock(summary), want_summary);
}

#[test]
fn a_rerun_after_kill_9_mid_run_skips_the_trials_done_and_ends_as_an_uninterrupted_run() {
    let (want, _) = reference();
    let dir = scratch("kill");
    let file = dir.join("k.jsonl");
    let mut args = CHEAP.to_vec();
    args.extend(["--jobs", "1", "--out", file.to_str().unwrap()]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it (SIGKILL) once the first line is there, with the next trial in flight.
    let start = Instant::now();
    while std::fs::read_to_string(&file).map_or(0, |t| t.lines().count()) == 0 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no line in 120 s"
        );
        assert!(child.try_wait().unwrap().is_none(), "ended before the kill");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = std::fs::read_to_string(&file).unwrap().lines().count();
    assert!((1..4).contains(&kept), "{kept} lines survived the kill");
    let out = cheap(&["--out", file.to_str().unwrap()], 0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("{kept} done already")), "{err}");
    assert_eq!(&lines_of(&file), want);
}

#[test]
fn shards_merged_give_the_unsharded_lines_and_summary() {
    let (want, want_summary) = reference();
    let dir = scratch("shards");
    let mut files = Vec::new();
    for i in 0..3 {
        let f = dir.join(format!("shard-{i}.jsonl"));
        let shard = format!("{i}/3");
        let out = cheap(
            &["--out", f.to_str().unwrap(), "--shard", &shard, "--json"],
            0,
        );
        let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(s["shard"], shard.as_str());
        // Seeds 3..=6 over 3 shards: 3 and 6, 4, 5.
        assert_eq!(s["trials"], [2, 1, 1][i]);
        files.push(f.to_str().unwrap().to_string());
    }
    let merged = dir.join("merged.jsonl");
    let mut args = vec![
        "trials",
        "merge",
        "--json",
        "--out",
        merged.to_str().unwrap(),
    ];
    args.extend(files.iter().map(|s| s.as_str()));
    let out = cordon(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        summary["throughput"]["trials_per_core_hour"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert_eq!(&without_wall_clock(summary), want_summary);
    assert_eq!(&lines_of(&merged), want);
    // The merged file is the whole experiment: it merges on its own to the same summary.
    let out = cordon(&["trials", "merge", "--json", merged.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let again: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(&without_wall_clock(again), want_summary);
}

#[test]
fn merge_refuses_repeated_seeds_and_foreign_files_and_reports_missing_seeds() {
    let dir = scratch("merge");
    let a = dir.join("a.jsonl");
    cheap(&["--out", a.to_str().unwrap(), "--shard", "1/4"], 0);
    let a = a.to_str().unwrap();
    // The same seeds twice.
    let out = cordon(&["trials", "merge", a, a]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("seed 4") && err.contains("overlap"), "{err}");
    assert!(out.stdout.is_empty());
    // A shard of another scenario: the same flags but one override.
    let b = dir.join("b.jsonl");
    cheap(
        &[
            "--out",
            b.to_str().unwrap(),
            "--shard",
            "2/4",
            "--set",
            "rope.friction=0.25",
        ],
        0,
    );
    let out = cordon(&["trials", "merge", a, b.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("scenario_hash") && err.contains("b.jsonl"),
        "{err}"
    );
    // One shard alone: the summary names the missing seeds, exit 1.
    let out = cordon(&["trials", "merge", "--json", a]);
    assert_eq!(out.status.code(), Some(1));
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(s["complete"], false);
    assert_eq!(s["missing_seeds"], serde_json::json!([3, 5, 6]));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("3 seeds have no trial line"), "{err}");
}

#[test]
fn a_rerun_into_a_file_of_another_experiment_is_refused_and_writes_nothing() {
    let dir = scratch("foreign");
    let f = dir.join("f.jsonl");
    cheap(&["--out", f.to_str().unwrap(), "--shard", "3/4"], 0);
    let before = std::fs::read(&f).unwrap();
    for (extra, needle) in [
        (
            ["--set", "rope.friction=0.25", "--runs", "4"],
            "scenario_hash",
        ),
        (["--plan", "stage,stage", "--runs", "4"], "plan"),
        (["--plan", "stage", "--runs", "5"], "seed_start/runs"),
    ] {
        let mut args = vec!["trials", "prebound", "--seed-start", "3"];
        args.extend(["--out", f.to_str().unwrap()]);
        if extra[0] != "--plan" {
            args.extend(["--plan", "stage"]);
        }
        args.extend(&extra);
        let out = cordon(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains("--out") && err.contains("f.jsonl") && err.contains(needle),
            "{extra:?}: {err}"
        );
        assert_eq!(
            std::fs::read(&f).unwrap(),
            before,
            "{extra:?} changed the file"
        );
    }
    // A line that is whole but not a trial line is refused by number, not dropped.
    std::fs::write(&f, [&before[..], b"{\"seed\": 1}\n"].concat()).unwrap();
    let out = cheap(&["--out", f.to_str().unwrap()], 2);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 2"), "{err}");
}
