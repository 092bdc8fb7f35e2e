//! The `cordon analyze enumerate | settle | slice | demo` commands as a user runs them: JSON fields,
//! exit codes, and that bad input is refused with the flag named and nothing on stdout.

use crate::common::cordon;
use std::process::Output;

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Asserts exit code 2, empty stdout, and that stderr names `flag`.
fn refused(args: &[&str], flag: &str) {
    let out = cordon(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    assert!(
        err.contains(flag),
        "{args:?}: stderr `{err}` does not name {flag}"
    );
}

#[test]
fn enumerate_prints_the_documented_fields() {
    let v = json(&cordon(&[
        "analyze",
        "enumerate",
        "--boxes",
        "1.0x0.5,0.8x0.4,0.6x0.6",
        "--dtheta-deg",
        "30",
        "--res",
        "0.1",
        "--json",
    ]));
    for field in [
        "min_perimeter",
        "argmin",
        "arrangements",
        "seconds",
        "arrangements_per_second",
        "local_minima",
    ] {
        assert!(v.get(field).is_some(), "missing {field}");
    }
    assert_eq!(v["argmin"]["poses"].as_array().unwrap().len(), 3);
    let m = &v["local_minima"][0];
    assert!(m["kind"] == "flush" || m["kind"] == "jammed");
    assert!(v["arrangements"].as_u64().unwrap() > 1000);
}

#[test]
fn enumerate_refuses_bad_input() {
    let base = ["analyze", "enumerate", "--boxes"];
    let run = |boxes: &str, d: &str, r: &str, flag: &str| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend([boxes, "--dtheta-deg", d, "--res", r]);
        refused(&a, flag);
    };
    run("1.0x0.5,0.8", "15", "0.1", "--boxes");
    run("1.0x0.5,0.8x-1", "15", "0.1", "--boxes");
    run("1.0x0.5,0.8xnan", "15", "0.1", "--boxes");
    run("1.0x0.5,0.8x1e9", "15", "0.1", "--boxes");
    run("1.0x0.5", "15", "0.1", "--boxes");
    run("1.0x0.5,0.8x0.4", "0", "0.1", "--dtheta-deg");
    run("1.0x0.5,0.8x0.4", "15", "0", "--res");
    run("1.0x0.5,0.8x0.4", "15", "-0.1", "--res");
    run(
        "1.0x0.5,0.8x0.4,0.6x0.6",
        "1",
        "0.001",
        "--max-arrangements",
    );
    refused(
        &[
            "analyze",
            "enumerate",
            "--boxes",
            "1x1,1x1",
            "--dtheta-deg",
            "15",
        ],
        "--res",
    );
}

#[test]
fn settle_descends_and_refuses_overlap() {
    let v = json(&cordon(&[
        "analyze",
        "settle",
        "--boxes",
        "1.0x0.5,0.8x0.4",
        "--poses",
        "0,0,0;0.2,0.8,30",
        "--json",
    ]));
    let path = v["path"].as_array().unwrap();
    let per: Vec<f64> = path
        .iter()
        .map(|p| p["perimeter"].as_f64().unwrap())
        .collect();
    assert!(
        per.windows(2).all(|w| w[1] <= w[0]),
        "perimeter never increases"
    );
    assert!(v["final"]["perimeter"].as_f64().unwrap() < per[0]);
    assert!(v["kind"] == "flush" || v["kind"] == "jammed");
    refused(
        &[
            "analyze",
            "settle",
            "--boxes",
            "1x1,1x1",
            "--poses",
            "0,0,0;0.5,0,0",
        ],
        "--poses",
    );
    refused(
        &[
            "analyze",
            "settle",
            "--boxes",
            "1x1,1x1",
            "--poses",
            "0,0,0;3,0",
        ],
        "--poses",
    );
    refused(
        &[
            "analyze", "settle", "--boxes", "1x1,1x1", "--poses", "0,0,0",
        ],
        "--poses",
    );
    refused(
        &[
            "analyze",
            "settle",
            "--boxes",
            "1x1,1x1",
            "--poses",
            "0,0,0;3,0,0",
            "--fixed",
            "3",
        ],
        "--fixed",
    );
    refused(
        &[
            "analyze",
            "settle",
            "--boxes",
            "1x1,1x1",
            "--poses",
            "0,0,0;3,0,0",
            "--svg",
            "/tmp/x.gif",
        ],
        "--svg",
    );
}

#[test]
fn slice_writes_its_figures_and_refuses_bad_input() {
    let dir = std::env::temp_dir().join(format!("cordon-slice-test-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let v = json(&cordon(&[
        "analyze",
        "slice",
        "--dtheta-deg",
        "10",
        "--res",
        "0.05",
        "--out",
        d,
        "--json",
    ]));
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 8);
    for f in files {
        let p = std::path::Path::new(f.as_str().unwrap());
        let bytes = std::fs::read(p).unwrap();
        if p.extension().unwrap() == "png" {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        } else {
            assert!(String::from_utf8_lossy(&bytes).contains("<svg"));
        }
    }
    assert!(
        v["path"]["final_perimeter"].as_f64().unwrap()
            <= v["path"]["start_perimeter"].as_f64().unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
    let bad = dir.join("bad");
    let b = bad.to_str().unwrap();
    refused(&["analyze", "slice", "--res", "0", "--out", b], "--res");
    refused(
        &["analyze", "slice", "--boxes", "1x1,1x1", "--out", b],
        "--boxes",
    );
    refused(
        &["analyze", "slice", "--start", "1,2", "--out", b],
        "--start",
    );
    refused(
        &["analyze", "slice", "--theta2-deg", "inf", "--out", b],
        "--theta2-deg",
    );
    assert!(!bad.exists(), "a refused command wrote its output folder");
}

#[test]
fn analyze_demo_writes_its_summary_and_figures() {
    let dir = std::env::temp_dir().join(format!("cordon-analyze-demo-test-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let out = cordon(&[
        "analyze",
        "demo",
        "--out",
        d,
        "--dtheta-deg",
        "30",
        "--res",
        "0.1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    for key in ["boxes", "two_box", "enumeration", "slice"] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(
        summary["two_box"]["census"]["paper_classes_not_found"][0],
        "A4"
    );
    for f in [
        "figure6-slice.png",
        "figure7-profile.svg",
        "figure8-path.png",
        "figure8-scene.svg",
    ] {
        assert!(dir.join("figures").join(f).exists(), "{f} missing");
    }
    let _ = std::fs::remove_dir_all(&dir);
    refused(&["analyze", "demo", "--res", "-1", "--out", d], "--res");
}

#[test]
fn sim_reports_and_refuses_bad_input() {
    let dir = std::env::temp_dir().join(format!("cordon-sim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("run.jsonl");
    let html = dir.join("run.html");
    let v = json(&cordon(&[
        "sim",
        "tightening",
        "--set",
        "world.duration=1",
        "--json",
        "--trace",
        trace.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ]));
    // The replay holds the run: 1 s at 30 frames/s, plus the first frame.
    let page = std::fs::read_to_string(&html).unwrap();
    let data = lab::replay::embedded_json(&page).expect("the page embeds its data");
    let replay: lab::replay::Replay = serde_json::from_str(data).unwrap();
    assert_eq!(replay.frames.len(), 31);
    refused(
        &[
            "sim",
            "tightening",
            "--html",
            dir.join("run.htm").to_str().unwrap(),
        ],
        "--html",
    );
    for f in [
        "sim_seconds",
        "wall_seconds",
        "real_time_factor",
        "max_stretch",
        "final_poses",
        "hull_perimeter_start",
        "hull_perimeter_end",
    ] {
        assert!(v.get(f).is_some(), "missing {f}");
    }
    assert_eq!(v["final_poses"].as_array().unwrap().len(), 3);
    let lines = std::fs::read_to_string(&trace).unwrap();
    assert_eq!(lines.lines().count(), 10, "60 steps traced every 6th");
    refused(
        &["sim", "tightening", "--set", "box.2.mass=-3"],
        "box.2.mass",
    );
    refused(
        &["sim", "tightening", "--set", "rope.frction=0.1"],
        "frction",
    );
    refused(&["sim", "no-such-scenario.toml"], "SCENARIO");
    let bad = dir.join("bad.jsonl");
    refused(
        &[
            "sim",
            "tightening",
            "--set",
            "rope.segments=0",
            "--trace",
            bad.to_str().unwrap(),
        ],
        "rope.segments",
    );
    assert!(!bad.exists(), "a refused run wrote a trace");
    let _ = std::fs::remove_dir_all(&dir);
    let out = cordon(&["scenarios", "show", "tightening"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("[[box]]"));
}

#[test]
fn validate_reports_every_law_and_exits_by_the_verdict() {
    let out = cordon(&["validate", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(v["schema_version"], 1);
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.len() >= 10);
    for r in rows {
        for f in ["law", "expected", "measured", "rel_error", "pass"] {
            assert!(r.get(f).is_some(), "row lacks {f}");
        }
    }
    let failed = v["failed"].as_u64().unwrap();
    assert_eq!(v["passed"].as_u64().unwrap() + failed, rows.len() as u64);
    // Only a failing law exits 1; the resolution rows (issue 15) are open.
    let laws_failed = v["laws"]["failed"].as_u64().unwrap();
    assert_eq!(
        laws_failed + v["resolution"]["failed"].as_u64().unwrap(),
        failed
    );
    assert_eq!(
        out.status.code(),
        Some(if laws_failed == 0 { 0 } else { 1 })
    );
}
