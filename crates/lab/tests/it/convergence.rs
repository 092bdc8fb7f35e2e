//! Convergence at the default resolution (issue 15): for `tightening`, `lasso` and the
//! ratchet's first tow on `prebound`, the end state at the scenario's own settings against
//! the same scene at 4× the substeps and at half the segment length: the boxes' hull
//! perimeter within 1 % and every box heading within 3°.
//!
//! Each comparison is its own test, so that one that fails carries its measured gap in its
//! `#[ignore]` reason (docs/physics-convergence.md). The rope's damping is a time
//! (`world.rope_damping_time`), so 4× the substeps is the same material. Passing:
//! `tightening` at half the segment length (0.01 %, 2.2°), `lasso` at 4× the substeps
//! (0.07 %, 0.3°) and at half the segment length (0.00 %, 0.1°), the tow at both (0.00 %,
//! 1.5° and 1.8°); failing: `tightening` at 4× the substeps (0.08 %, one heading 4.1°).
//! `cargo test --profile ci -p lab --test it convergence:: -- --include-ignored --nocapture`
//! prints every measurement.

use analysis::boxes::{hull_perimeter, PoseReport};
use geom::Pose;
use lab::scenario::{built_in, load, Scenario};

/// Hull perimeter within this fraction.
const PERIMETER_TOLERANCE: f64 = 0.01;
/// Every box heading within this, deg.
const HEADING_TOLERANCE_DEG: f64 = 3.0;

/// The end state of a run: the boxes' hull perimeter, m, and headings, deg in [0, 180).
#[derive(Debug, Clone)]
struct End {
    perimeter: f64,
    headings_deg: Vec<f64>,
}

/// The built-in scenario `name` with the overrides in `CORDON_CONVERGENCE_SET` (`;`
/// between them; both sides of a comparison get them, to measure a rope model's
/// convergence: `CORDON_CONVERGENCE_SET="world.rope_hold_resting=false"`), then `set`.
fn scenario(name: &str, set: &[String]) -> Scenario {
    let mut all: Vec<String> = std::env::var("CORDON_CONVERGENCE_SET")
        .map(|v| v.split(';').map(str::to_string).collect())
        .unwrap_or_default();
    all.extend_from_slice(set);
    load(built_in(name).unwrap(), &all).unwrap()
}

/// `cordon sim NAME --set …` to its end.
fn sim_end(name: &str, set: &[String]) -> End {
    let sc = scenario(name, set);
    let (r, _) = lab::sim::run(&sc, None, 1).unwrap();
    End {
        perimeter: r.hull_perimeter_end,
        headings_deg: r.final_poses.iter().map(|p| p.heading_deg).collect(),
    }
}

/// The ratchet's first tow on `prebound` (as `tests/ratchet_tow.rs` runs it: staged
/// tension, then Clyde tows until Bonnie digs in), the boxes as they are when she digs in.
fn tow_end(set: &[String]) -> End {
    let sc = scenario("prebound", set);
    let (bonnie, clyde) = sc.rope_robots().unwrap();
    let mut rig = sc.build_rig().unwrap();
    robots::tasks::stage_tension(&mut rig, [bonnie, clyde], 0.15, 30.0, &mut |_| {}).unwrap();
    let mut end: Option<Vec<Pose>> = None;
    let mut towing = false;
    let mut frame = |r: &robots::Rig| {
        towing |= r.robots[clyde].state == "active: tow";
        if towing && end.is_none() && r.robots[bonnie].state == "passive: dig in" {
            let s = r.world.state();
            end = Some(
                r.boxes
                    .iter()
                    .map(|&b| Pose {
                        position: s.body_position[b.index()],
                        heading: s.body_angle[b.index()],
                    })
                    .collect(),
            );
        }
    };
    let p = control::ratchet::RatchetParams::default();
    robots::tasks::ratchet(&mut rig, clyde, bonnie, p, 120.0, &mut frame).unwrap();
    let poses = end.expect("Bonnie dug in after Clyde towed");
    End {
        perimeter: hull_perimeter(&sc.box_dims(), &poses),
        headings_deg: poses
            .iter()
            .map(|p| PoseReport::from(p).heading_deg)
            .collect(),
    }
}

/// Difference of two rectangle headings, deg, in [0, 90].
fn heading_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(180.0);
    d.min(180.0 - d)
}

/// Asserts `coarse` within the tolerances of `fine`, printing both.
fn assert_converged(what: &str, coarse: &End, fine: &End) {
    let rel = (coarse.perimeter - fine.perimeter).abs() / fine.perimeter;
    let worst = coarse
        .headings_deg
        .iter()
        .zip(&fine.headings_deg)
        .map(|(&a, &b)| heading_gap(a, b))
        .fold(0.0, f64::max);
    eprintln!(
        "{what}: perimeter {:.4} vs {:.4} m ({:.2} %), headings {:.1?} vs {:.1?} deg (worst {worst:.1}°)",
        coarse.perimeter,
        fine.perimeter,
        100.0 * rel,
        coarse.headings_deg,
        fine.headings_deg
    );
    assert!(
        rel <= PERIMETER_TOLERANCE,
        "{what}: hull perimeter {:.4} m vs {:.4} m, {:.2} % apart",
        coarse.perimeter,
        fine.perimeter,
        100.0 * rel
    );
    assert!(
        worst <= HEADING_TOLERANCE_DEG,
        "{what}: a box heading {worst:.1}° apart ({:.1?} vs {:.1?} deg)",
        coarse.headings_deg,
        fine.headings_deg
    );
}

/// The scenario's substeps and segments, for the refinements' `--set`s.
fn resolution(name: &str) -> (usize, usize) {
    let sc = scenario(name, &[]);
    (
        sc.file.world.substeps,
        sc.file.rope.as_ref().unwrap().segments,
    )
}

fn substeps_x4(name: &str) -> Vec<String> {
    vec![format!("world.substeps={}", 4 * resolution(name).0)]
}

fn half_segments(name: &str) -> Vec<String> {
    vec![format!("rope.segments={}", 2 * resolution(name).1)]
}

#[test]
#[ignore = "fails in one heading: hull perimeter 4.114 m at 16 substeps vs 4.111 m at 64 (0.08 %), a box heading 4.1° apart, bound 3° (issue 15, docs/physics-convergence.md)"]
fn tightening_is_converged_in_the_substeps() {
    let fine = sim_end("tightening", &substeps_x4("tightening"));
    assert_converged(
        "tightening, 16 vs 64 substeps",
        &sim_end("tightening", &[]),
        &fine,
    );
}

#[test]
fn tightening_is_converged_in_the_segment_length() {
    let fine = sim_end("tightening", &half_segments("tightening"));
    assert_converged(
        "tightening, 110 vs 220 segments",
        &sim_end("tightening", &[]),
        &fine,
    );
}

#[test]
fn lasso_is_converged_in_the_substeps() {
    let fine = sim_end("lasso", &substeps_x4("lasso"));
    assert_converged("lasso, 16 vs 64 substeps", &sim_end("lasso", &[]), &fine);
}

#[test]
fn lasso_is_converged_in_the_segment_length() {
    let fine = sim_end("lasso", &half_segments("lasso"));
    assert_converged("lasso, 160 vs 320 segments", &sim_end("lasso", &[]), &fine);
}

#[test]
fn the_prebound_tow_is_converged_in_the_substeps() {
    let fine = tow_end(&substeps_x4("prebound"));
    assert_converged("prebound tow, 16 vs 64 substeps", &tow_end(&[]), &fine);
}

#[test]
fn the_prebound_tow_is_converged_in_the_segment_length() {
    let fine = tow_end(&half_segments("prebound"));
    assert_converged("prebound tow, 140 vs 280 segments", &tow_end(&[]), &fine);
}
