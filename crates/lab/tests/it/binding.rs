//! `lab::binding`: the lasso built round a generated group, and the comparison's own
//! definitions checked on ends whose answer is known (the prediction itself, the start).

use analysis::boxes::hull_perimeter;
use lab::binding::{compare, lasso_scene, predict, LASSO_MARGIN_M};
use lab::scenario::generate::{generate, GenerateParams};

fn group(seed: u64) -> (Vec<analysis::boxes::BoxDims>, Vec<geom::Pose>, Vec<f64>) {
    let g = generate(&GenerateParams {
        seed,
        boxes: (3, 3),
        ..GenerateParams::default()
    })
    .unwrap();
    let masses = g.scenario.file.boxes.iter().map(|b| b.mass).collect();
    (g.scenario.box_dims(), g.scenario.box_poses(), masses)
}

/// The lasso scene validates, keeps the group's shape (moved to the origin), and its loop
/// clears every corner by the margin.
#[test]
fn the_lasso_round_a_generated_group_is_a_valid_scene_clear_of_the_boxes() {
    for seed in 1..=5 {
        let (dims, start, masses) = group(seed);
        let text = lasso_scene("t", seed, &dims, &start, &masses);
        let sc = lab::scenario::load(&text, &[]).unwrap();
        let poses = sc.box_poses();
        assert!(
            (hull_perimeter(&dims, &poses) - hull_perimeter(&dims, &start)).abs() < 1e-9,
            "seed {seed}: the group changed shape"
        );
        let path = &sc.file.rope.as_ref().unwrap().path;
        // The loop's points (all but the two ends at the drives) lie on one circle.
        let r = (path[1][0].powi(2) + path[1][1].powi(2)).sqrt();
        let reach = dims
            .iter()
            .zip(&poses)
            .flat_map(|(d, p)| d.corners(p))
            .map(|c| c.length())
            .fold(0.0, f64::max);
        assert!(
            r >= reach + LASSO_MARGIN_M - 0.05,
            "seed {seed}: loop radius {r} m, farthest corner {reach} m"
        );
    }
}

/// The prediction compared with itself agrees and is not jammed; the start (gaps between the
/// boxes, far from a minimum) is jammed by the same test.
#[test]
fn the_prediction_agrees_with_itself_and_the_start_is_not_a_minimum() {
    for seed in 1..=3 {
        let (dims, start, _) = group(seed);
        let p = predict(&dims, &start).unwrap();
        assert!(p.converged, "seed {seed}");
        let own = compare(&dims, &p.poses, 0.0, &p, None);
        assert!(own.agree, "seed {seed}: {own:?}");
        assert!(!own.jammed, "seed {seed}: {own:?}");
        assert!(own.relax_drop.unwrap().abs() < 1e-6, "seed {seed}: {own:?}");
        let s = compare(&dims, &start, 0.0, &p, None);
        assert!(!s.agree && s.jammed, "seed {seed}: {s:?}");
        assert_eq!(s.cause.as_deref(), Some("jammed"));
    }
}
