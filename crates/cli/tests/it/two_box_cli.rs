//! `cordon analyze two-box | classes | two-box-minima`, run as the built binary.

use crate::common::cordon;

fn json(args: &[&str]) -> serde_json::Value {
    let out = cordon(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Bad input: exit code 2, nothing on stdout, the flag named on stderr.
fn refused(args: &[&str], flag: &str) {
    let out = cordon(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(flag), "{args:?}: {err}");
}

const BOX: [&str; 6] = ["--w1", "0.5", "--l2", "0.6", "--w2", "0.3"];

fn two_box(extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["analyze", "two-box"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.extend(BOX.iter().map(|s| s.to_string()));
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn two_box_json_has_the_documented_fields() {
    let args = two_box(&["--p", "0.5", "--theta-deg", "20", "--json"]);
    let v = json(&strs(&args));
    let perimeter = v["perimeter"].as_f64().unwrap();
    assert!((v["closed_form"].as_f64().unwrap() - perimeter).abs() < 1e-12);
    assert_eq!(v["class"], "A1");
    let hull: Vec<&str> = v["hull"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(hull, ["a1", "a4", "b4", "b3", "b2", "a2"]);
    assert_eq!(v["vertices"]["b1"][0].as_f64(), Some(0.5));
    assert_eq!(v["vertices"]["a1"][1].as_f64(), Some(-0.5));
    assert_eq!(v["vertices"].as_object().unwrap().len(), 8);
    assert!(v["gradient"]["p"].is_f64() && v["gradient"]["theta"].is_f64());
}

#[test]
fn two_box_class_is_null_outside_the_papers_nine() {
    // A narrow box leaning left past a2: a1, a4, a3, b3, b2 is not in the paper's list.
    let args = [
        "analyze",
        "two-box",
        "--w1",
        "1",
        "--l2",
        "0.1",
        "--w2",
        "3",
        "--p",
        "0.5",
        "--theta-deg",
        "30",
        "--json",
    ];
    let v = json(&args);
    assert!(v["class"].is_null());
    assert_eq!(v["hull"].as_array().unwrap().len(), 5);
}

#[test]
fn two_box_summary_is_human_readable() {
    let args = two_box(&["--p", "0.5", "--theta-deg", "20"]);
    let out = cordon(&strs(&args));
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("A1") && text.contains("perimeter") && text.contains("|a4b4|"));
}

#[test]
fn two_box_refuses_bad_input() {
    let base = |w1: &str, p: &str, t: &str| {
        vec![
            "analyze".to_string(),
            "two-box".into(),
            "--w1".into(),
            w1.into(),
            "--l2".into(),
            "0.6".into(),
            "--w2".into(),
            "0.3".into(),
            "--p".into(),
            p.into(),
            "--theta-deg".into(),
            t.into(),
        ]
    };
    for (w1, p, t, flag) in [
        ("0", "0.5", "20", "--w1"),
        ("-1", "0.5", "20", "--w1"),
        ("nan", "0.5", "20", "--w1"),
        ("inf", "0.5", "20", "--w1"),
        ("1e6", "0.5", "20", "--w1"),
        ("0.5", "1.5", "20", "--p"),
        ("0.5", "-0.1", "20", "--p"),
        ("0.5", "0.5", "91", "--theta-deg"),
        ("0.5", "0.5", "-1", "--theta-deg"),
    ] {
        refused(&strs(&base(w1, p, t)), flag);
    }
    refused(&["analyze", "two-box", "--w1", "1"], "--l2");
}

#[test]
fn classes_json_reports_the_census() {
    let v = json(&[
        "analyze",
        "classes",
        "--samples",
        "20000",
        "--seed",
        "3",
        "--theta-max-deg",
        "45",
        "--json",
    ]);
    assert_eq!(v["samples"], 20000);
    assert_eq!(v["seed"], 3);
    assert_eq!(v["theta_max_deg"].as_f64(), Some(45.0));
    let classes = v["classes"].as_array().unwrap();
    assert_eq!(classes.len(), 9);
    let total: u64 = classes.iter().map(|c| c["count"].as_u64().unwrap()).sum();
    assert_eq!(total, 20000);
    for c in classes {
        assert!(c["hull"].is_array() && c["example"]["theta_deg"].is_f64());
        assert!(c["paper_label"].is_string() || c["paper_label"].is_null());
    }
    assert_eq!(v["paper_classes_not_found"], serde_json::json!(["A4"]));
    // Deterministic.
    let again = json(&[
        "analyze",
        "classes",
        "--samples",
        "20000",
        "--seed",
        "3",
        "--theta-max-deg",
        "45",
        "--json",
    ]);
    assert_eq!(v, again);
}

#[test]
fn classes_of_one_box_pair() {
    let v = json(&[
        "analyze",
        "classes",
        "--samples",
        "5000",
        "--w1",
        "0.3",
        "--l2",
        "3",
        "--w2",
        "0.4",
        "--json",
    ]);
    assert_eq!(v["dims"]["l2"].as_f64(), Some(3.0));
    for c in v["classes"].as_array().unwrap() {
        assert_eq!(c["example"]["l2"].as_f64(), Some(3.0));
    }
}

#[test]
fn classes_refuses_bad_input() {
    refused(&["analyze", "classes", "--samples", "0"], "--samples");
    refused(
        &["analyze", "classes", "--theta-max-deg", "30"],
        "--theta-max-deg",
    );
    refused(
        &["analyze", "classes", "--theta-max-deg", "-45"],
        "--theta-max-deg",
    );
    refused(&["analyze", "classes", "--samples", "-3"], "--samples");
    refused(&["analyze", "classes", "--w1", "0.5"], "--l2");
    refused(
        &["analyze", "classes", "--w1", "0", "--l2", "1", "--w2", "1"],
        "--w1",
    );
}

#[test]
fn minima_json_lists_edge_edge_minima() {
    let mut args = vec!["analyze", "two-box-minima"];
    args.extend(BOX);
    args.push("--json");
    let v = json(&args);
    let minima = v["minima"].as_array().unwrap();
    assert_eq!(minima.len(), 2);
    for m in minima {
        assert_eq!(m["contact"], "edge-edge");
        assert_eq!(m["rigid_minimum"], true);
        assert!(m["chart_edge"].is_boolean());
        assert!(m["p"].is_f64() && m["theta_deg"].is_f64() && m["perimeter"].is_f64());
    }
    assert!((minima[0]["p"].as_f64().unwrap() - 0.8).abs() < 1e-9);
}

#[test]
fn minima_sweep_counts_contacts() {
    let v = json(&[
        "analyze",
        "two-box-minima",
        "--sweep",
        "3",
        "--seed",
        "5",
        "--json",
    ]);
    assert_eq!(v["dims_tested"], 3);
    let minima = v["minima"].as_u64().unwrap();
    assert!(minima >= 3);
    assert_eq!(v["not_edge_edge"], 0);
    assert!(v["examples"].is_array());
}

#[test]
fn minima_refuses_bad_input() {
    refused(&["analyze", "two-box-minima", "--sweep", "0"], "--sweep");
    refused(&["analyze", "two-box-minima", "--sweep", "-2"], "--sweep");
    refused(
        &["analyze", "two-box-minima", "--w1", "1", "--l2", "1"],
        "--w2",
    );
    refused(
        &[
            "analyze",
            "two-box-minima",
            "--w1",
            "0",
            "--l2",
            "1",
            "--w2",
            "1",
        ],
        "--w1",
    );
    refused(
        &[
            "analyze",
            "two-box-minima",
            "--w1",
            "1",
            "--l2",
            "1",
            "--w2",
            "2000",
        ],
        "--w2",
    );
    refused(
        &["analyze", "two-box-minima", "--sweep", "2", "--w1", "1"],
        "--w1",
    );
}
