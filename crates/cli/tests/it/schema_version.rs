//! `schema_version`: every command's `--json` output is one object whose first field is
//! `"schema_version": 1`, the one version of cordon's JSON (docs/cli.md, *Conventions*);
//! `trials` gives it on every line. `validate`, `demo` and `analyze demo` are checked where
//! their own tests run them (analysis_cli, demo_cli).

use std::process::Command;

/// The version this build writes (crates/cli/src/output.rs, `SCHEMA_VERSION`).
const VERSION: u64 = 1;

/// Runs cordon with `args`, which must succeed; its stdout.
fn stdout(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(args)
        .output()
        .expect("cordon runs");
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// Checks that `text` is one JSON object that starts with `schema_version`.
fn versioned(args: &[&str], text: &str) {
    let v: serde_json::Value =
        serde_json::from_str(text).unwrap_or_else(|e| panic!("{args:?}: not one JSON object: {e}"));
    assert_eq!(v["schema_version"], VERSION, "{args:?}");
    assert!(
        text.trim_start()
            .strip_prefix('{')
            .is_some_and(|rest| rest.trim_start().starts_with("\"schema_version\"")),
        "{args:?}: schema_version is not the first field"
    );
}

#[test]
fn every_json_output_starts_with_the_schema_version() {
    let dir = std::env::temp_dir().join(format!("cordon-schema-test-{}", std::process::id()));
    let slice_out = dir.join("slice");
    let slice_out = slice_out.to_str().unwrap();
    let box_dims = ["--w1", "0.5", "--l2", "0.6", "--w2", "0.3"];
    let two_box: Vec<&str> = ["analyze", "two-box"]
        .into_iter()
        .chain(box_dims)
        .chain(["--p", "0.5", "--theta-deg", "20", "--json"])
        .collect();
    let minima: Vec<&str> = ["analyze", "two-box-minima"]
        .into_iter()
        .chain(box_dims)
        .chain(["--json"])
        .collect();
    let commands: Vec<Vec<&str>> = vec![
        two_box,
        minima,
        vec![
            "analyze",
            "classes",
            "--samples",
            "2000",
            "--seed",
            "3",
            "--json",
        ],
        vec![
            "analyze",
            "enumerate",
            "--boxes",
            "1.0x0.5,0.8x0.4,0.6x0.6",
            "--dtheta-deg",
            "30",
            "--res",
            "0.1",
            "--json",
        ],
        vec![
            "analyze",
            "settle",
            "--boxes",
            "1.0x0.5,0.8x0.4",
            "--poses",
            "0,0,0;0.2,0.8,30",
            "--json",
        ],
        vec![
            "analyze",
            "slice",
            "--dtheta-deg",
            "30",
            "--res",
            "0.1",
            "--out",
            slice_out,
            "--json",
        ],
        vec!["sim", "tightening", "--set", "world.duration=0.2", "--json"],
        vec![
            "run",
            "prebound",
            "--plan",
            "stage",
            "--set",
            "world.duration=2",
            "--json",
        ],
    ];
    for args in &commands {
        versioned(args, &stdout(args));
    }
    // `trials`: one line per trial, then the summary, each versioned.
    let args = [
        "trials", "prebound", "--runs", "1", "--plan", "stage", "--json",
    ];
    let text = stdout(&args);
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(lines.len() >= 2, "{text}");
    for line in lines {
        let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        assert_eq!(v["schema_version"], VERSION, "{line}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
