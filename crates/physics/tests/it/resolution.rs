//! The resolution rows of `cordon validate` (`physics::validation::resolution_rows`) as
//! tests: whether the rope is converged at the resolution the scenes run (issue 15). Those
//! that fail are ignored with their measured gap (docs/physics-convergence.md).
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

fn tightening(refined: Refinement) -> [LawRow; 2] {
    let base = SolverParams::default();
    validation::tightening_convergence(&base, &validation::tightening_end(&base, 16, 110), refined)
}

#[test]
fn tightening_converges_in_the_segment_length() {
    tightening(Refinement::Segments).into_iter().for_each(check);
}

#[test]
#[ignore = "fails in one heading: hull perimeter 4.114 m at 16 substeps vs 4.111 m at 64 (0.08 %), a box heading 4.1° apart, bound 3° (issue 15)"]
fn tightening_converges_in_the_substeps() {
    tightening(Refinement::Substeps).into_iter().for_each(check);
}

#[test]
fn the_worst_segment_strain_in_the_tightening_wrap_is_bounded() {
    check(validation::tightening_worst_strain(
        &validation::tightening_end(&SolverParams::default(), 16, 110),
    ));
}

/// The capstan rows at one segment length and mode, all angles and coefficients.
fn capstan(mode: CapstanMode, seg: f64) {
    let base = SolverParams::default();
    let mut failed = Vec::new();
    for mu in validation::CAPSTAN_MUS {
        for phi in validation::CAPSTAN_ANGLES_DEG {
            let r = validation::capstan_at_resolution(&base, mode, mu, phi, seg);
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
fn the_capstan_holds_at_the_onset_of_slip_at_the_robot_scenes_segments() {
    capstan(CapstanMode::Onset, ROBOT_SEGMENT);
}

#[test]
fn the_capstan_holds_while_sliding_at_the_wrap_scenes_segments() {
    capstan(CapstanMode::Sliding, WRAP_SEGMENT);
}

#[test]
fn the_capstan_holds_at_the_onset_of_slip_at_the_wrap_scenes_segments() {
    capstan(CapstanMode::Onset, WRAP_SEGMENT);
}
