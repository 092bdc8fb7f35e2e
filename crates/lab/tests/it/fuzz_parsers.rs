//! The parsers a user's text reaches, fuzzed (issue 19): scenario TOML, `--set`, the task
//! plan (`--plan`), `--boxes` and `--poses`. Arbitrary strings, and near-valid inputs made
//! from the built-in scenarios and the documented syntax with one thing wrong, must be
//! accepted or refused with an error: never a panic, an abort or a hang. A scenario that
//! validates must also build its world and rig.
//!
//! Runs in CI in seconds (`PROPTEST_CASES` raises the case count for a longer local run).

use lab::scenario::{self, BUILT_IN};
use proptest::prelude::*;

/// Values a hostile user types where a number, list or string belongs.
const HOSTILE: &[&str] = &[
    "inf",
    "-inf",
    "nan",
    "-nan",
    "0",
    "-0.0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999",
    "\"\"",
    "\"x\"",
    "[]",
    "[[]]",
    "{}",
    "true",
    "[1e308, -1e308]",
    "[nan, nan, nan]",
    "[0.0]",
    "[0.0, 0.0, 0.0, 0.0]",
    "\"free\"",
    "{ puller = 0 }",
    "{ puller = 99 }",
    "{ box = { index = 0, at = [0.0, 0.0] } }",
    "\"../../etc\"",
    "\"a\\u0000b\"",
    "1_000",
    "0x10",
    "1979-05-27",
    "'''x'''",
    "[\"stage\", \"ratchet:0\"]",
    "[\"floss:101\"]",
];

/// Dotted fields of the built-in scenarios, for `--set` (a few past the end, on purpose).
const FIELDS: &[&str] = &[
    "name",
    "seed",
    "plan",
    "control_rate_hz",
    "world.dt",
    "world.substeps",
    "world.duration",
    "world.gravity",
    "world.floor_static_friction",
    "world.floor_kinetic_friction",
    "world.rope_corner_radius",
    "world.rope_damping_time",
    "world.rope_drift_projection",
    "world.rope_hold_resting",
    "box.1.size",
    "box.1.pose",
    "box.1.mass",
    "box.1.fixed",
    "box.2.static_friction",
    "box.3.kinetic_friction",
    "box.4.mass",
    "box.0.mass",
    "rope.segments",
    "rope.length",
    "rope.stiffness",
    "rope.friction",
    "rope.radius",
    "rope.linear_density",
    "rope.path",
    "rope.start",
    "rope.end",
    "puller.1.position",
    "puller.1.velocity",
    "puller.1.max_force",
    "puller.1.radius",
    "puller.2.force",
    "puller.2.fixed",
    "robot.1.pose",
    "robot.1.kind",
    "robot.1.holds",
    "robot.1.tie_deg",
    "robot.2.battery",
    "robot.3.name",
    "ratchet.pull_power",
    "floss.stroke_m",
    "box.1.rope_friction",
    "faults.sensors.sonar_noise_m",
    "faults.sensors.scanner_noise",
    "faults.sensors.rope_noise",
    "faults.friction.rope_each_box",
    "faults.floor.patches",
    "faults.floor.radius_m",
    "faults.floor.friction_scale",
    "faults.floor.region_m",
    "x.y.z",
    "box",
    "rope",
    "robot.1",
    "box.1.pose.1",
];

/// Validation, then (if valid) the world and the rig: none may panic.
fn load_and_build(text: &str, overrides: &[String]) {
    if let Ok(sc) = scenario::load(text, overrides) {
        // Large but valid worlds are the physics' business; keep the fuzzing fast.
        let segments = sc.file.rope.as_ref().map_or(0, |r| r.segments);
        if segments <= 400 {
            let _ = sc.build_world();
            let _ = sc.build_rig();
        }
    }
}

fn built_in() -> impl Strategy<Value = &'static str> {
    prop::sample::select(BUILT_IN.iter().map(|(_, t)| *t).collect::<Vec<_>>())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_as_a_scenario_file(text in "\\PC{0,400}") {
        load_and_build(&text, &[]);
    }

    #[test]
    fn arbitrary_toml_like_text_as_a_scenario_file(
        text in "(\\[\\[?[a-z]{1,6}\\]\\]?\n|[a-z_]{1,12} = [-0-9.e\\[\\], \"a-z]{0,20}\n){0,12}"
    ) {
        load_and_build(&text, &[]);
    }

    #[test]
    fn a_built_in_scenario_with_one_value_replaced(
        text in built_in(),
        line in any::<prop::sample::Index>(),
        value in prop::sample::select(HOSTILE),
    ) {
        let lines: Vec<&str> = text.lines().collect();
        let values: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].contains(" = ")).collect();
        let k = values[line.index(values.len())];
        let key = lines[k].split(" = ").next().unwrap();
        let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        edited[k] = format!("{key} = {value}");
        load_and_build(&edited.join("\n"), &[]);
    }

    #[test]
    fn a_built_in_scenario_cut_short_or_missing_a_line(
        text in built_in(),
        cut in any::<prop::sample::Index>(),
        drop_line in any::<prop::sample::Index>(),
    ) {
        let mut end = cut.index(text.len() + 1);
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        load_and_build(&text[..end], &[]);
        let lines: Vec<&str> = text.lines().collect();
        let k = drop_line.index(lines.len());
        let without: Vec<&str> = lines.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, l)| *l).collect();
        load_and_build(&without.join("\n"), &[]);
    }

    #[test]
    fn arbitrary_set_overrides(text in built_in(), sets in prop::collection::vec("\\PC{0,40}", 0..4)) {
        load_and_build(text, &sets);
    }

    #[test]
    fn near_valid_set_overrides(
        text in built_in(),
        field in prop::sample::select(FIELDS),
        value in prop::sample::select(HOSTILE),
        sep in prop::sample::select(&["=", " = ", "==", "=\n", ""][..]),
    ) {
        load_and_build(text, &[format!("{field}{sep}{value}")]);
    }

    #[test]
    fn near_valid_faults(
        text in built_in(),
        field in prop::sample::select(&[
            "faults.floor.patches",
            "faults.floor.radius_m",
            "faults.floor.friction_scale",
            "faults.floor.region_m",
            "faults.sensors.sonar_noise_m",
            "faults.sensors.scanner_noise",
            "faults.friction.rope_each_box",
        ][..]),
        value in prop::sample::select(HOSTILE),
    ) {
        // Every new fault switched on validly, then one of them replaced.
        let mut sets: Vec<String> = [
            "faults.floor.patches={ min = 1, max = 4 }",
            "faults.floor.radius_m={ min = 0.2, max = 0.6 }",
            "faults.floor.friction_scale={ min = 0.3, max = 2.0 }",
            "faults.sensors.sonar_noise_m=0.1",
            "faults.sensors.scanner_noise=10",
            "faults.friction.rope_each_box={ min = 0.1, max = 0.5 }",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        sets.push(format!("{field}={value}"));
        load_and_build(text, &sets);
    }

    #[test]
    fn arbitrary_plans(items in prop::collection::vec("\\PC{0,16}", 0..6)) {
        let _ = robots::plan::parse_plan(&items);
    }

    #[test]
    fn near_valid_plans(
        items in prop::collection::vec(
            (prop::sample::select(&["bind", "stage", "ratchet", "floss", "Floss", " ratchet", ""][..]),
             prop::option::of("-?[0-9]{0,22}|x| |:")),
            0..6,
        ),
    ) {
        let items: Vec<String> = items
            .into_iter()
            .map(|(name, count)| match count {
                Some(c) => format!("{name}:{c}"),
                None => name.to_string(),
            })
            .collect();
        if let Ok(steps) = robots::plan::parse_plan(&items) {
            prop_assert_eq!(steps.len(), items.len());
        }
    }

    #[test]
    fn arbitrary_boxes_and_poses(text in "\\PC{0,60}") {
        let _ = analysis::boxes::parse_boxes(&text);
        let _ = analysis::boxes::parse_poses(&text);
    }

    #[test]
    fn near_valid_boxes(
        sides in prop::collection::vec((prop::sample::select(HOSTILE), "[-0-9.e]{0,8}"), 0..8),
        sep in prop::sample::select(&["x", "X", "*", ""][..]),
    ) {
        let text: Vec<String> = sides.iter().map(|(a, b)| format!("{a}{sep}{b}")).collect();
        let _ = analysis::boxes::parse_boxes(&text.join(","));
    }

    #[test]
    fn near_valid_poses(
        poses in prop::collection::vec(prop::collection::vec(prop::sample::select(HOSTILE), 0..5), 0..5),
    ) {
        let text: Vec<String> = poses.iter().map(|p| p.join(",")).collect();
        let _ = analysis::boxes::parse_poses(&text.join(";"));
    }
}
