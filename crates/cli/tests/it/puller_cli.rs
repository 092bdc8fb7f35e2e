//! `cordon sim` with puller bodies: a bad `radius` exits 2 naming the field; a run draws
//! the bodies in its figure.

use crate::common::cordon;

#[test]
fn bad_puller_bodies_exit_2_and_name_the_field() {
    for (set, field) in [
        (vec!["puller.1.radius=0"], "puller.1.radius"),
        (vec!["puller.2.radius=-1"], "puller.2.radius"),
        (
            vec!["puller.2.floor_static_friction=0.5"],
            "puller.2.floor_static_friction",
        ),
        (
            vec!["puller.1.radius=0.2", "puller.1.position=[0.0, 0.3]"],
            "puller.1.position",
        ),
    ] {
        let mut args = vec!["sim", "tightening"];
        for s in &set {
            args.extend(["--set", s]);
        }
        let out = cordon(&args);
        assert_eq!(out.status.code(), Some(2), "{set:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field), "{set:?}: {err}");
        assert!(out.stdout.is_empty(), "{set:?} printed on stdout");
    }
}

#[test]
fn a_run_draws_puller_bodies_as_disks() {
    let dir = std::env::temp_dir().join(format!("cordon-puller-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("end.svg");
    let out = cordon(&[
        "sim",
        "tightening-drives",
        "--set",
        "world.duration=0.5",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("puller 1") && text.contains("puller 2"),
        "the pullers are labelled"
    );
    // Three boxes of 4 corners and two disks (polygons of many vertices), by vertex count.
    let mut counts: Vec<usize> = text
        .split("<polygon")
        .skip(1)
        .map(|p| {
            let points = p.split("points=\"").nth(1).unwrap_or("");
            points
                .split('"')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect();
    counts.sort_unstable();
    assert_eq!(counts.len(), 5, "{counts:?}");
    assert_eq!(counts[..3], [4, 4, 4], "{counts:?}");
    assert!(counts[3..].iter().all(|&n| n >= 24), "disks: {counts:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
