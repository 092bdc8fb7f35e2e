//! The resolution rows of `cordon validate` (`physics::validation::resolution_rows`) as
//! tests: whether the rope is converged at the resolution the scenes run (issue 15). Those
//! that fail are ignored with their measured gap (docs/physics-convergence.md). The `hold`
//! module runs the same rows with the resting contacts and friction inside the chain solve
//! (`SolverParams::rope_hold_resting`, experimental; docs/physics-rope-contact.md).
//! `cargo test --profile ci -p physics --test it resolution:: -- --include-ignored` runs all.

use physics::validation::{self, CapstanMode, LawRow, Refinement, ROBOT_SEGMENT, WRAP_SEGMENT};
use physics::SolverParams;

fn check(row: LawRow) {
    assert!(
        row.pass,
        "{}: expected {}, measured {}, error {} > {}; {}",
        row.law, row.expected, row.measured, row.rel_error, row.tolerance, row.note
    );
}

fn tightening_with(base: &SolverParams, refined: Refinement) -> [LawRow; 2] {
    validation::tightening_convergence(base, &validation::tightening_end(base, 16, 110), refined)
}

fn tightening(refined: Refinement) -> [LawRow; 2] {
    tightening_with(&SolverParams::default(), refined)
}

#[test]
fn tightening_converges_in_the_segment_length() {
    tightening(Refinement::Segments).into_iter().for_each(check);
}

#[test]
#[ignore = "fails: hull perimeter 3.764 m at 16 substeps vs 4.091 m at 64 (8.0 %), a box heading 33.4° apart (issue 15)"]
fn tightening_converges_in_the_substeps() {
    tightening(Refinement::Substeps).into_iter().for_each(check);
}

#[test]
#[ignore = "fails: a segment of the tightening wrap reaches 20.7 % strain at 42.5 N, bound 1 % (issue 15)"]
fn the_worst_segment_strain_in_the_tightening_wrap_is_bounded() {
    check(validation::tightening_worst_strain(
        &validation::tightening_end(&SolverParams::default(), 16, 110),
    ));
}

/// The capstan rows at one segment length and mode, all angles and coefficients.
fn capstan(mode: CapstanMode, seg: f64) {
    capstan_with(&SolverParams::default(), mode, seg);
}

fn capstan_with(base: &SolverParams, mode: CapstanMode, seg: f64) {
    let mut failed = Vec::new();
    for mu in validation::CAPSTAN_MUS {
        for phi in validation::CAPSTAN_ANGLES_DEG {
            let r = validation::capstan_at_resolution(base, mode, mu, phi, seg);
            eprintln!("{}: {:.4} vs {:.4}", r.law, r.measured, r.expected);
            if !r.pass {
                failed.push(format!("{} measured {:.4}", r.law, r.measured));
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("; "));
}

#[test]
fn the_capstan_holds_while_sliding_at_the_robot_scenes_segments() {
    capstan(CapstanMode::Sliding, ROBOT_SEGMENT);
}

#[test]
#[ignore = "fails: onset of slip at 3.9 cm segments +9.2 % (μ 0.1, 360°), +7.2 % (μ 0.3, 180°), +9.9 % (μ 0.3, 360°) (issue 15)"]
fn the_capstan_holds_at_the_onset_of_slip_at_the_robot_scenes_segments() {
    capstan(CapstanMode::Onset, ROBOT_SEGMENT);
}

#[test]
#[ignore = "fails: sliding at 6.3 cm segments +7.3 % (μ 0.3, 180°), +16.3 % (μ 0.3, 360°) (issue 15)"]
fn the_capstan_holds_while_sliding_at_the_wrap_scenes_segments() {
    capstan(CapstanMode::Sliding, WRAP_SEGMENT);
}

#[test]
#[ignore = "fails: onset of slip at 6.3 cm segments +7.4 % (μ 0.1, 90°), +9.7 % / +9.4 % / +17.0 % (μ 0.3, 90° / 180° / 360°) (issue 15)"]
fn the_capstan_holds_at_the_onset_of_slip_at_the_wrap_scenes_segments() {
    capstan(CapstanMode::Onset, WRAP_SEGMENT);
}

/// The same rows with the resting contacts and their friction inside the chain solve.
mod hold {
    use super::*;

    fn hold() -> SolverParams {
        SolverParams {
            rope_hold_resting: true,
            ..SolverParams::default()
        }
    }

    #[test]
    fn tightening_converges_in_the_segment_length() {
        tightening_with(&hold(), Refinement::Segments)
            .into_iter()
            .for_each(check);
    }

    #[test]
    #[ignore = "fails in the headings only: hull perimeter 4.114 m at 16 substeps vs 4.111 m at 64 (0.08 %), a box heading 4.1° apart, bound 3° (issue 15)"]
    fn tightening_converges_in_the_substeps() {
        tightening_with(&hold(), Refinement::Substeps)
            .into_iter()
            .for_each(check);
    }

    #[test]
    fn the_worst_segment_strain_in_the_tightening_wrap_is_bounded() {
        check(validation::tightening_worst_strain(
            &validation::tightening_end(&hold(), 16, 110),
        ));
    }

    #[test]
    fn the_capstan_holds_at_the_onset_of_slip_at_the_robot_scenes_segments() {
        capstan_with(&hold(), CapstanMode::Onset, ROBOT_SEGMENT);
    }

    #[test]
    fn the_capstan_holds_while_sliding_at_the_robot_scenes_segments() {
        capstan_with(&hold(), CapstanMode::Sliding, ROBOT_SEGMENT);
    }

    #[test]
    fn the_capstan_holds_at_the_onset_of_slip_at_the_wrap_scenes_segments() {
        capstan_with(&hold(), CapstanMode::Onset, WRAP_SEGMENT);
    }

    #[test]
    fn the_capstan_holds_while_sliding_at_the_wrap_scenes_segments() {
        capstan_with(&hold(), CapstanMode::Sliding, WRAP_SEGMENT);
    }
}
