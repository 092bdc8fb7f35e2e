//! Issue 19: what a hostile run found, one regression test per row of its table.
//!
//! About 300 bad inputs were tried; most were refused well (exit 2, the field named, nothing
//! written). These were not: huge counts that panicked or aborted on allocation, fine steps
//! that allocated gigabytes before any estimate, an estimate that predicted arrangements but
//! not the boundaries that cost the time, robots placed on boxes that exploded at the first
//! step, an infinite stiffness accepted, a valid 64-bit seed refused, scenario names that
//! became paths, outputs that replaced a symlink or device node, dropped the last write's
//! error, overwrote a user's `results.partial`, were written before a later output's path was
//! found bad, lost a demo across filesystems or left staging folders behind when killed,
//! a `--set` value whose second line vanished, a `--plan` error quoting cordon's rewrite,
//! and `analyze slice --out FILE` exiting 1. (The `rope.segments=1000` row belongs to the
//! physics' stability work.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn cordon(args: &[&str]) -> Output {
    cordon_in(Path::new("."), args)
}

fn cordon_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cordon"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("cordon runs")
}

/// A fresh folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cordon-i19-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2, no panic, and the message names `flag`.
fn refused(o: &Output, flag: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "no panic: {err}");
    assert!(err.contains(flag), "names {flag}: {err}");
}

/// Names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A PID that no process has now (a child that has exited and been reaped).
fn dead_pid() -> u32 {
    let mut c = Command::new("true").spawn().expect("`true` runs");
    let pid = c.id();
    c.wait().unwrap();
    pid
}

const FIVE_BOXES: &str = "1x0.5,0.8x0.4,0.6x0.6,0.5x0.5,0.4x0.3";
const SIX_BOXES: &str = "1x0.5,0.8x0.4,0.6x0.6,0.5x0.5,0.4x0.3,0.3x0.3";

#[test]
fn two_box_minima_sweep_u64_max_is_refused_not_a_panic() {
    let o = cordon(&[
        "analyze",
        "two-box-minima",
        "--sweep",
        "18446744073709551615",
    ]);
    refused(&o, "--sweep");
}

#[test]
fn classes_samples_u64_max_is_refused_not_an_abort() {
    let o = cordon(&["analyze", "classes", "--samples", "18446744073709551615"]);
    refused(&o, "--samples");
}

#[test]
fn slice_dtheta_1e_6_is_refused_by_estimate() {
    let dir = scratch("slice-dtheta");
    let o = cordon_in(&dir, &["analyze", "slice", "--dtheta-deg", "1e-6"]);
    refused(&o, "--dtheta-deg");
    // The positions too: the finest --res at a fine (accepted) step is refused by the count.
    let o = cordon_in(
        &dir,
        &["analyze", "slice", "--dtheta-deg", "0.05", "--res", "1e-4"],
    );
    refused(&o, "--res");
    assert!(names(&dir).is_empty(), "nothing written: {:?}", names(&dir));
}

#[test]
fn enumerate_dtheta_1e_6_and_1e_9_are_refused_before_allocating_naming_dtheta() {
    for step in ["1e-6", "1e-9"] {
        let o = cordon(&[
            "analyze",
            "enumerate",
            "--boxes",
            "1x0.5,0.8x0.4,0.6x0.6",
            "--dtheta-deg",
            step,
            "--res",
            "0.02",
        ]);
        refused(&o, "--dtheta-deg");
    }
    // A fine --res with two boxes: the last box's slice is counted before it is built.
    let o = cordon(&[
        "analyze",
        "enumerate",
        "--boxes",
        "1x0.5,0.8x0.4",
        "--dtheta-deg",
        "0.01",
        "--res",
        "1e-6",
    ]);
    refused(&o, "--res");
}

#[test]
fn analyze_demo_dtheta_1e_6_names_dtheta_not_res() {
    let dir = scratch("analyze-demo-dtheta");
    let o = cordon_in(&dir, &["analyze", "demo", "--dtheta-deg", "1e-6"]);
    refused(&o, "--dtheta-deg");
    assert!(!stderr(&o).contains("--res:"), "{}", stderr(&o));
    assert!(names(&dir).is_empty(), "nothing written: {:?}", names(&dir));
}

#[test]
fn six_boxes_at_90_deg_half_metre_are_refused_by_a_work_estimate_that_predicts_the_cost() {
    // Five boxes run, and the estimate made before they ran predicts what they did.
    let o = cordon(&[
        "analyze",
        "enumerate",
        "--boxes",
        FIVE_BOXES,
        "--dtheta-deg",
        "90",
        "--res",
        "0.5",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (est, got) = (
        v["estimated_arrangements"].as_f64().unwrap(),
        v["arrangements"].as_f64().unwrap(),
    );
    assert!((est / got - 1.0).abs() < 0.05, "estimate {est} of {got}");
    let (est, got) = (
        v["estimated_candidates"].as_f64().unwrap(),
        v["minima_candidates"].as_f64().unwrap(),
    );
    assert!((est / got - 1.0).abs() < 0.05, "estimate {est} of {got}");
    // Six boxes: the boundaries and candidates, not the arrangements, make it long; refused
    // by the estimate, before any of it runs.
    let started = Instant::now();
    let o = cordon(&[
        "analyze",
        "enumerate",
        "--boxes",
        SIX_BOXES,
        "--dtheta-deg",
        "90",
        "--res",
        "0.5",
    ]);
    refused(&o, "--max-arrangements");
    assert!(stderr(&o).contains("boundaries"), "{}", stderr(&o));
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "the refusal comes from the estimate, not from running"
    );
}

#[test]
fn a_robot_on_a_box_or_two_overlapping_robots_are_refused_at_validation() {
    let o = cordon(&[
        "sim",
        "prebound",
        "--set",
        "robot.1.holds=\"none\"",
        "--set",
        "robot.1.pose=[-0.1755, 0.1505, 0.0]",
    ]);
    refused(&o, "robot.1.pose");
    let err = stderr(&o);
    assert!(
        err.contains("robot 1 (Bonnie, b14) overlaps box 1"),
        "numbered from 1, kind named: {err}"
    );
    let o = cordon(&[
        "sim",
        "prebound",
        "--set",
        "robot.2.holds=\"none\"",
        "--set",
        "robot.2.pose=[-2.0, 0.0, 0.0]",
    ]);
    refused(&o, "robot.2.pose");
    assert!(
        stderr(&o).contains("robot 2 (Clyde, b14) overlaps robot 1 (Bonnie, b14)"),
        "{}",
        stderr(&o)
    );
    // The Pioneer's rectangle, on `paper`.
    let o = cordon(&["run", "paper", "--set", "robot.3.pose=[0.0, 0.0, 0.0]"]);
    refused(&o, "robot.3.pose");
    assert!(stderr(&o).contains("pioneer"), "{}", stderr(&o));
}

#[test]
fn rope_stiffness_inf_and_every_non_finite_value_are_refused() {
    for (field, value) in [
        ("rope.stiffness", "inf"),
        ("rope.stiffness", "nan"),
        ("rope.friction", "-inf"),
        ("rope.length", "inf"),
        ("world.dt", "nan"),
        ("box.1.mass", "inf"),
        ("box.1.pose", "[0.0, nan, 0.0]"),
        ("puller.1.position", "[inf, 0.0]"),
    ] {
        let o = cordon(&["sim", "tightening", "--set", &format!("{field}={value}")]);
        refused(&o, field);
    }
    for (field, value) in [("robot.1.tie_deg", "inf"), ("robot.2.battery", "nan")] {
        let o = cordon(&["sim", "prebound", "--set", &format!("{field}={value}")]);
        refused(&o, field);
    }
}

#[test]
fn run_seed_u64_max_is_accepted_and_an_invalid_seed_names_seed() {
    let o = cordon(&[
        "run",
        "prebound",
        "--plan",
        "stage",
        "--seed",
        "18446744073709551615",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["seed"].as_u64(), Some(u64::MAX));
    for bad in ["18446744073709551616", "-1", "x"] {
        let o = cordon(&["run", "prebound", "--plan", "stage", "--seed", bad]);
        refused(&o, "--seed");
    }
}

#[test]
fn a_scenario_named_with_a_slash_or_nul_is_refused_at_validation() {
    let dir = scratch("names");
    let text = cordon(&["scenarios", "show", "prebound"]).stdout;
    let text = String::from_utf8(text).unwrap();
    for (k, name) in [
        "my/scene",
        "a\\u0000b",
        "..",
        ".hidden",
        "a\\nb",
        "back\\\\slash",
    ]
    .iter()
    .enumerate()
    {
        let file = dir.join(format!("s{k}.toml"));
        std::fs::write(
            &file,
            text.replace("name = \"prebound\"", &format!("name = \"{name}\"")),
        )
        .unwrap();
        let out = dir.join(format!("out{k}"));
        let o = cordon(&[
            "demo",
            "--scenario",
            file.to_str().unwrap(),
            "--plan",
            "stage",
            "--out",
            out.to_str().unwrap(),
        ]);
        refused(&o, "name");
        assert!(!out.exists(), "nothing written for {name}");
    }
}

#[test]
fn trace_and_html_through_a_symlink_write_through_and_keep_the_link() {
    let dir = scratch("symlink");
    std::fs::write(dir.join("real.jsonl"), "the user's\n").unwrap();
    std::os::unix::fs::symlink("real.jsonl", dir.join("link.jsonl")).unwrap();
    std::os::unix::fs::symlink("real.html", dir.join("link.html")).unwrap();
    std::fs::write(dir.join("real.html"), "old").unwrap();
    let o = cordon_in(
        &dir,
        &[
            "sim",
            "--set",
            "world.duration=0.2",
            "--trace",
            "link.jsonl",
            "--html",
            "link.html",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for (link, target) in [("link.jsonl", "real.jsonl"), ("link.html", "real.html")] {
        let md = std::fs::symlink_metadata(dir.join(link)).unwrap();
        assert!(md.file_type().is_symlink(), "{link} is still a link");
        assert_eq!(
            std::fs::read_link(dir.join(link)).unwrap(),
            Path::new(target)
        );
    }
    let trace = std::fs::read_to_string(dir.join("real.jsonl")).unwrap();
    assert!(trace.starts_with("{\"t\":"), "written through: {trace:.40}");
    assert!(std::fs::read_to_string(dir.join("real.html"))
        .unwrap()
        .contains("<html"));
    // A link to nothing is refused before the run.
    std::os::unix::fs::symlink("missing/x.jsonl", dir.join("dangling.jsonl")).unwrap();
    let o = cordon_in(&dir, &["sim", "--trace", "dangling.jsonl"]);
    refused(&o, "--trace");
}

#[test]
fn trace_into_a_fifo_writes_through_and_never_replaces_the_node() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let o = cordon(&[
        "sim",
        "--set",
        "world.duration=0.2",
        "--trace",
        fifo.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let got = reader.join().unwrap();
    assert!(got.starts_with("{\"t\":"), "the reader got the trace");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    assert_eq!(names(&dir), ["pipe"], "no temporary file left");
    // /dev/null: written to, still a character device.
    let o = cordon(&["sim", "--set", "world.duration=0.2", "--trace", "/dev/null"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
}

#[test]
fn trace_on_a_full_disk_exits_1() {
    // /dev/full fails every write with ENOSPC, the last one included.
    let o = cordon(&["sim", "--set", "world.duration=0.2", "--trace", "/dev/full"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("No space left"), "{err}");
    let o = cordon(&["sim", "--set", "world.duration=0.2", "--html", "/dev/full"]);
    assert_eq!(o.status.code(), Some(2), "an html replay must end in .html");
}

#[test]
fn trace_results_jsonl_leaves_the_users_results_partial_alone() {
    let dir = scratch("partial");
    std::fs::write(dir.join("results.partial"), "mine").unwrap();
    std::fs::write(dir.join(".results.jsonl.tmp"), "mine too").unwrap();
    let o = cordon_in(
        &dir,
        &[
            "sim",
            "--set",
            "world.duration=0.2",
            "--trace",
            "results.jsonl",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("results.partial")).unwrap(),
        "mine"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join(".results.jsonl.tmp")).unwrap(),
        "mine too"
    );
    assert_eq!(
        names(&dir),
        [".results.jsonl.tmp", "results.jsonl", "results.partial"]
    );
}

#[test]
fn sim_trace_with_html_or_svg_into_a_missing_folder_writes_nothing() {
    let dir = scratch("all-or-none");
    for bad in [
        ["--html", "nodir/r.html"],
        ["--svg", "nodir/r.svg"],
        ["--trace", "nodir/t.jsonl"],
    ] {
        let o = cordon_in(
            &dir,
            &[
                "sim", "--trace", "t.jsonl", "--svg", "s.svg", bad[0], bad[1],
            ],
        );
        refused(&o, bad[0]);
        assert!(names(&dir).is_empty(), "nothing written: {:?}", names(&dir));
    }
    // The same file twice is refused too.
    let o = cordon_in(&dir, &["sim", "--trace", "x.html", "--html", "./x.html"]);
    refused(&o, "--html");
    // A run that fails after its outputs were checked leaves none of them: a puller driven
    // at 100 m/s makes the world fail at its first step.
    let o = cordon_in(
        &dir,
        &[
            "sim",
            "--set",
            "puller.1.velocity=[0.0, 100.0]",
            "--set",
            "puller.1.max_force=[1e6, 1e6]",
            "--set",
            "world.dt=0.1",
            "--set",
            "world.substeps=1",
            "--trace",
            "t.jsonl",
            "--svg",
            "s.svg",
            "--html",
            "r.html",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("exploded"), "{}", stderr(&o));
    assert!(names(&dir).is_empty(), "nothing written: {:?}", names(&dir));
}

#[test]
#[ignore = "needs root to mount a tmpfs (run as root: cargo test -- --ignored)"]
fn demo_out_on_another_filesystem_keeps_the_folder_complete() {
    let dir = scratch("xdev");
    let out = dir.join("out");
    std::fs::create_dir(&out).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64m", "tmpfs"])
        .arg(&out)
        .status()
        .is_ok_and(|s| s.success());
    assert!(mounted, "mount a tmpfs on {}", out.display());
    let o = out.to_str().unwrap();
    let args = [
        "demo",
        "--scenario",
        "prebound",
        "--plan",
        "stage",
        "--out",
        o,
    ];
    let first = cordon(&args);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    let second = cordon(&[
        "demo",
        "--scenario",
        "prebound",
        "--plan",
        "stage,ratchet:1",
        "--out",
        o,
    ]);
    let kept = names(&out);
    let _ = Command::new("umount").arg(&out).status();
    assert!(
        matches!(second.status.code(), Some(0) | Some(3)),
        "{}",
        stderr(&second)
    );
    assert!(kept.contains(&"summary.json".to_string()), "{kept:?}");
    assert!(!kept.iter().any(|n| n.ends_with(".staging")), "{kept:?}");
}

/// Starts `demo` on the default acts into `out` and waits until its staging folder exists.
fn start_demo(out: &Path) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(["demo", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(60) {
        if out.exists() && names(out).iter().any(|n| n.ends_with(".staging")) {
            return child;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    panic!("no staging folder appeared");
}

#[test]
fn demo_killed_by_sigint_or_sigterm_cleans_up_and_a_later_run_removes_stale_staging() {
    let dir = scratch("killed");
    let out = dir.join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("summary.json"), "{\"earlier\": true}").unwrap();
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let child = start_demo(&out);
        let killed = Command::new("kill")
            .args([&format!("-{sig}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "SIG{sig}: {}", stderr(&o));
        assert_eq!(names(&out), ["summary.json"], "SIG{sig}: staging removed");
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "{\"earlier\": true}",
            "the earlier result survives"
        );
    }
    // SIGKILL cannot be caught: what a killed run left, a later run removes (a dead PID's).
    let pid = dead_pid();
    let stale = [
        out.join(format!(".demo.cordon-{pid}-1f.staging")),
        dir.join(format!(".out.{pid}.staging")),
    ];
    for s in &stale {
        std::fs::create_dir(s).unwrap();
        std::fs::write(s.join("replay.html"), "9 MB of it").unwrap();
    }
    let stale_tmp = dir.join(format!(".t.jsonl.cordon-{pid}-2a.tmp"));
    std::fs::write(&stale_tmp, "half a trace").unwrap();
    let o = cordon(&[
        "demo",
        "--scenario",
        "prebound",
        "--plan",
        "stage",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for s in &stale {
        assert!(!s.exists(), "{} removed", s.display());
    }
    let o = cordon_in(
        &dir,
        &["sim", "--set", "world.duration=0.2", "--trace", "t.jsonl"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stale_tmp.exists(), "the stale temporary file removed");
    assert!(names(&out).contains(&"snapshots".to_string()));
}

#[test]
fn set_value_with_a_newline_is_refused() {
    let o = cordon(&["sim", "--set", "rope.friction=0.3\nname=\"x\""]);
    refused(&o, "--set");
    assert!(stderr(&o).contains("line break"), "{}", stderr(&o));
}

#[test]
fn plan_error_quotes_what_the_user_typed() {
    let o = cordon(&["run", "prebound", "--plan", "stage\""]);
    refused(&o, "--plan");
    let err = stderr(&o);
    assert!(err.contains("`stage\"`"), "quotes the item typed: {err}");
    assert!(!err.contains("plan=["), "not cordon's rewrite: {err}");
    let o = cordon(&["run", "prebound", "--plan", "stage,ratchet:x"]);
    assert!(stderr(&o).contains("`ratchet:x`"), "{}", stderr(&o));
}

#[test]
fn analyze_slice_out_an_existing_file_exits_2() {
    let dir = scratch("slice-out-file");
    std::fs::write(dir.join("taken"), "a file").unwrap();
    let o = cordon_in(&dir, &["analyze", "slice", "--out", "taken"]);
    refused(&o, "--out");
    assert_eq!(
        std::fs::read_to_string(dir.join("taken")).unwrap(),
        "a file"
    );
    let o = cordon_in(&dir, &["analyze", "slice", "--out", "taken/sub"]);
    refused(&o, "--out");
}
