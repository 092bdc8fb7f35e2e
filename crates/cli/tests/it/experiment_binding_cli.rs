//! `cordon experiment binding` and the drain sweep of `cordon experiment reliability` on a
//! tiny size: their files, the summary against the lines, resuming, and bad flags refused
//! (exit 2, nothing written).

use crate::common::cordon;
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cordon-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn a_tiny_binding_run_writes_lines_summary_and_figures_and_resumes() {
    let dir = temp("binding");
    let d = dir.to_str().unwrap();
    let args = [
        "experiment",
        "binding",
        "--runs",
        "2",
        "--enumerate-dtheta-deg",
        "30",
        "--enumerate-res",
        "0.05",
        "--jobs",
        "1",
        "--out",
        d,
    ];
    let out = cordon(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "trials.jsonl",
        "summary.json",
        "summary.md",
        "perimeter-error.svg",
        "perimeter-error.png",
        "relax-drop.svg",
        "relax-drop.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let ls = lines(&dir.join("trials.jsonl"));
    assert_eq!(
        ls.iter()
            .map(|l| l["seed"].as_u64().unwrap())
            .collect::<Vec<_>>(),
        [1, 2]
    );
    let mut agree = 0;
    let mut jammed = 0;
    for l in &ls {
        let e = &l["lasso"];
        let err = e["perimeter_error"].as_f64().unwrap();
        let p = e["perimeter"].as_f64().unwrap();
        let q = l["prediction"]["perimeter"].as_f64().unwrap();
        assert!(((p - q) / q - err).abs() < 1e-12, "{l}");
        // Agreement is the stated rule: the same touching pairs, perimeters within 2 %.
        let same = e["contacts"] == l["prediction"]["contacts"] && err.abs() <= 0.02;
        assert_eq!(e["agree"].as_bool().unwrap(), same, "{l}");
        assert_eq!(e["cause"].is_null(), same, "{l}");
        agree += u64::from(same);
        let drop = e["relax_drop"].as_f64().unwrap();
        jammed += u64::from(drop > 0.01);
        assert_eq!(e["jammed"].as_bool().unwrap(), drop > 0.01, "{l}");
        assert!(e["nearest_minimum"]["rank"].as_u64().unwrap() >= 1, "{l}");
        assert_eq!(l["scene"]["boxes"], 3, "{l}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let lasso = &s["lasso"];
    assert_eq!(lasso["groups"], 2);
    assert_eq!(lasso["agree"]["successes"], agree);
    assert_eq!(lasso["jammed"]["successes"], jammed);
    for r in [&lasso["agree"], &lasso["jammed"]] {
        let (lo, hi, rate) = (
            r["wilson95"][0].as_f64().unwrap(),
            r["wilson95"][1].as_f64().unwrap(),
            r["rate"].as_f64().unwrap(),
        );
        assert!(lo <= rate && rate <= hi && lo < hi, "{r}");
    }
    assert!(s["robots"].is_null());
    // A rerun with the same flags runs nothing and leaves the same lines.
    let before = std::fs::read_to_string(dir.join("trials.jsonl")).unwrap();
    let again = cordon(&args);
    assert!(again.status.success());
    assert!(!String::from_utf8_lossy(&again.stderr).contains("done ("));
    assert_eq!(
        std::fs::read_to_string(dir.join("trials.jsonl")).unwrap(),
        before
    );
    // Other flags into the same folder are refused.
    let mut other = args.to_vec();
    other[3] = "3";
    other.push("--no-enumerate");
    let refused = cordon(&other);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--out"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_binding_flags_are_refused_naming_the_flag() {
    for (extra, flag) in [
        (vec!["--runs", "0"], "--runs"),
        (
            vec!["--runs", "1", "--enumerate-res", "0"],
            "--enumerate-res",
        ),
        (
            vec!["--runs", "1", "--enumerate-dtheta-deg", "200"],
            "--enumerate-dtheta-deg",
        ),
        (vec!["--runs", "1", "--box-count", "1"], "--box-count"),
        (vec!["--runs", "1", "--gap-m", "0.2..0.1"], "--gap-m"),
        (
            vec!["--runs", "1", "--groups", "tightening", "--robots"],
            "--robots",
        ),
        (
            vec!["--runs", "1", "--groups", "tightening", "--box-count", "3"],
            "--groups",
        ),
        (
            vec!["--runs", "1", "--lasso-set", "world.nonsense=1"],
            "--lasso-set",
        ),
        (vec!["--runs", "1", "--jobs", "0"], "--jobs"),
    ] {
        let dir = temp("binding-bad");
        let mut args = vec!["experiment", "binding", "--out", dir.to_str().unwrap()];
        args.extend(extra.iter().copied());
        let out = cordon(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(flag), "{extra:?}: {err}");
        assert!(!dir.exists(), "{extra:?} wrote {}", dir.display());
    }
}

#[test]
fn the_tightening_groups_are_the_lasso_check_starts() {
    let dir = temp("binding-tight");
    let out = cordon(&[
        "experiment",
        "binding",
        "--groups",
        "tightening",
        "--runs",
        "1",
        "--no-enumerate",
        "--jobs",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = &lines(&dir.join("trials.jsonl"))[0];
    // crates/lab/tests/tightening.rs, first start (docs/results/tightening-test.txt):
    // perimeter 3.764 -> sim 3.403 / settle 3.425; the lasso ends with two pairs touching,
    // the descent with three.
    assert!(
        (l["start_perimeter"].as_f64().unwrap() - 3.764).abs() < 5e-4,
        "{l}"
    );
    assert!(
        (l["lasso"]["perimeter"].as_f64().unwrap() - 3.403).abs() < 5e-4,
        "{l}"
    );
    assert!(
        (l["prediction"]["perimeter"].as_f64().unwrap() - 3.425).abs() < 5e-4,
        "{l}"
    );
    assert!(l["enumeration"].is_null());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_drain_sweep_writes_a_folder_per_drain_and_a_level_per_cell() {
    let dir = temp("rel-drains");
    let d = dir.to_str().unwrap();
    let out = cordon(&[
        "experiment",
        "reliability",
        "prebound",
        "--runs",
        "1",
        "--battery-levels",
        "1.0",
        "--drains",
        "0,5",
        "--plan",
        "floss:1",
        "--jobs",
        "1",
        "--progress",
        "off",
        "--out-dir",
        d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "drain-0/trials-battery-100.jsonl",
        "drain-5/trials-battery-100.jsonl",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let l = &lines(&dir.join("drain-5/trials-battery-100.jsonl"))[0];
    assert_eq!(l["faults"]["battery_drain"], 5.0);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["drains"], serde_json::json!([0.0, 5.0]));
    let drains: Vec<f64> = s["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["drain"].as_f64().unwrap())
        .collect();
    assert_eq!(drains, [0.0, 5.0]);
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(md.contains("| drain (J/J) | battery start |"), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
    for bad in ["1,x", "0,2000", "1,1"] {
        let dir = temp("rel-drains-bad");
        let out = cordon(&[
            "experiment",
            "reliability",
            "--runs",
            "1",
            "--drains",
            bad,
            "--out-dir",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("--drains"),
            "{bad}"
        );
        assert!(!dir.exists());
    }
}
