//! `cordon experiment reliability` on a tiny size: its files, the summary's rates and
//! intervals, the faults in each trial line, and bad flags refused (exit 2, nothing written).

use crate::common::cordon;

#[test]
fn a_tiny_reliability_run_writes_lines_summary_and_figures() {
    let dir = std::env::temp_dir().join(format!("cordon-rel-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let out = cordon(&[
        "experiment",
        "reliability",
        "prebound",
        "--runs",
        "1",
        "--battery-levels",
        "0.6",
        "--drain",
        "1",
        "--plan",
        "floss:1",
        "--set",
        "faults.floor.patches=2",
        "--set",
        "faults.floor.radius_m=0.3",
        "--set",
        "faults.floor.friction_scale=1.5",
        "--set",
        "faults.sensors.sonar_noise_m=0.05",
        "--set",
        "faults.friction.rope_each_box={ min = 0.2, max = 0.4 }",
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
        "summary.json",
        "summary.md",
        "reliability.svg",
        "reliability.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let level = &s["levels"][0];
    assert_eq!(level["battery_start"], 0.6);
    let floss = &level["skills"][0];
    assert_eq!(floss["skill"], "floss");
    assert_eq!(floss["attempts"], 1);
    let k = floss["successes"].as_u64().unwrap();
    let lo = floss["wilson95"][0].as_f64().unwrap();
    // Wilson 95 % of 1/1 is [0.2065, 1]; of 0/1 [0, 0.7935].
    assert!(
        if k == 1 {
            (lo - 0.2065).abs() < 1e-3
        } else {
            lo == 0.0
        },
        "{floss}"
    );
    assert_eq!(s["paper"][0]["successes"], 17);
    let line = std::fs::read_to_string(dir.join(level["trials_file"].as_str().unwrap())).unwrap();
    let l: serde_json::Value = serde_json::from_str(line.lines().next().unwrap()).unwrap();
    assert_eq!(l["faults"]["battery_start"]["Bonnie"], 0.6);
    assert_eq!(l["faults"]["battery_drain"], 1.0);
    // The later fault models are recorded too.
    let patches = l["faults"]["floor_patches"]
        .as_array()
        .expect("patches recorded");
    assert_eq!(patches.len(), 2, "{l}");
    assert_eq!(patches[0]["radius_m"], 0.3);
    assert_eq!(patches[1]["friction_scale"], 1.5);
    assert_eq!(l["faults"]["sonar_noise_m"], 0.05);
    assert_eq!(
        l["faults"]["rope_friction_by_box"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert!(l["faults"]["scanner_noise"].is_null(), "{l}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_flags_are_refused_naming_the_flag_and_nothing_is_written() {
    let dir = std::env::temp_dir().join(format!("cordon-rel-bad-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    for (args, flag) in [
        (vec!["--battery-levels", "0.5,1.5"], "--battery-levels"),
        (vec!["--battery-levels", "x"], "--battery-levels"),
        (vec!["--drain", "-1"], "--drain"),
        (vec!["--capacity-j", "0"], "--capacity-j"),
        (
            vec!["--set", "faults.sensors.velocity_noise=-5"],
            "faults.sensors.velocity_noise",
        ),
        (
            vec![
                "--set",
                "faults.floor.patches=3",
                "--set",
                "faults.floor.radius_m=0.3",
                "--set",
                "faults.floor.friction_scale=-1",
            ],
            "faults.floor.friction_scale",
        ),
    ] {
        let mut a = vec!["experiment", "reliability", "--runs", "1", "--out-dir", d];
        a.extend(args);
        let out = cordon(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains(flag), "{a:?}: {err}");
        assert!(!dir.exists(), "{a:?} wrote {d}");
    }
}
