//! Binding's delays and timeouts come from the scene (`robots::tasks::BindParams::for_scene`,
//! `lab::scenario::Scenario::bind_scene`), not from constants fixed for `paper`.

use lab::scenario::{built_in, generate, load, GenerateParams};
use robots::tasks::{BindParams, BindScene, CALIBRATION_S, TIMING_MARGIN};

fn paper() -> lab::scenario::Scenario {
    load(built_in("paper").expect("built-in"), &[]).unwrap()
}

/// The `paper` scene's binding distances, read from scenarios/paper.toml.
fn paper_scene() -> BindScene {
    paper()
        .bind_scene()
        .expect("paper has Bonnie, Clyde, Ben and boxes")
}

#[test]
fn the_paper_scenes_distances_are_measured_from_its_file() {
    let s = paper_scene();
    // Clyde 2.77 m, Bonnie 2.84 m, Ben 1.80 m from the group's centre in scenarios/paper.toml.
    for (got, want, what) in [
        (s.clyde_radius_m, 2.772, "Clyde"),
        (s.bonnie_radius_m, 2.836, "Bonnie"),
        (s.ben_distance_m, 1.803, "Ben"),
    ] {
        assert!((got - want).abs() < 1e-3, "{what}: {got} m, want {want} m");
    }
}

#[test]
fn the_wake_is_the_calibration_and_clydes_half_circle_with_its_margin() {
    let scene = paper_scene();
    let p = BindParams::for_scene(&scene);
    // 1.1 × (45 s + π × 2.772 m / 0.1 m/s) = 145.3 s.
    let want = TIMING_MARGIN * (CALIBRATION_S + std::f64::consts::PI * scene.clyde_radius_m / 0.1);
    assert!((p.wake_s - want).abs() < 1e-9, "{} s", p.wake_s);
    assert!((p.wake_s - 145.3).abs() < 0.1, "{} s", p.wake_s);
    // Clyde waits for Bonnie's slack past the wake, and the bind's limit covers every phase.
    assert!(p.clyde.cross_by_s > p.wake_s + 60.0, "{p:?}");
    assert!(
        p.max_s > p.clyde.cross_by_s + p.bonnie.circle_timeout_s,
        "{p:?}"
    );
}

/// Robots standing farther from the group (a larger group: its rope is longer) get every
/// delay and timeout longer, in proportion to the distances they travel.
#[test]
fn a_larger_scene_gets_longer_delays_and_timeouts() {
    let small = BindParams::for_scene(&paper_scene());
    let g = generate(&GenerateParams {
        seed: 3,
        boxes: (5, 5),
        side_m: (0.55, 0.6),
        ..GenerateParams::default()
    })
    .unwrap();
    let sc = load(&g.text, &[]).unwrap();
    let scene = sc.bind_scene().unwrap();
    assert!(
        scene.clyde_radius_m > paper_scene().clyde_radius_m + 0.3,
        "{scene:?}"
    );
    let big = sc.bind_params();
    assert_eq!(
        big,
        BindParams::for_scene(&scene),
        "the scenario's are the scene's"
    );
    for (what, s, b) in [
        ("wake", small.wake_s, big.wake_s),
        (
            "Clyde's arcs' timeout",
            small.clyde.arc_timeout_s,
            big.clyde.arc_timeout_s,
        ),
        (
            "Clyde's wait for the slack",
            small.clyde.cross_by_s,
            big.clyde.cross_by_s,
        ),
        (
            "Bonnie's move round",
            small.bonnie.circle_timeout_s,
            big.bonnie.circle_timeout_s,
        ),
        ("binding's limit", small.max_s, big.max_s),
    ] {
        assert!(b > s, "{what}: {b} s on the large scene, {s} s on paper");
    }
    // The arc's timeout is twice π R / v.
    let want = 2.0 * std::f64::consts::PI * scene.clyde_radius_m / 0.1;
    assert!((big.clyde.arc_timeout_s - want).abs() < 1e-9);
}
