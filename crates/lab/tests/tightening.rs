//! The tightening check of the physics issue: a lasso around three boxes, pulled from both
//! ends, from 10 random starts, against `analysis::settle` from the same starts.

/// NOT REPRODUCED, for the paper's reason. The issue asks for the simulated end state to
/// agree with the potential's descent (same touching pairs, perimeters within 2 %) in at
/// least 8 of 10 starts. Measured on 2026-12-13 (seed 1), with the capstan law reproduced
/// (`cordon validate`): 0 of 10. The descent always ends with all three boxes touching
/// (3.35-3.59 m). The simulated loops end with the pullers stalled at their 40 N limit and
/// the loop's far side held by friction at the boxes' corners (12 N against 40 N from the
/// built-in start): 2 of 10 end with all three touching, both below the descent's minimum
/// (3.47 vs 3.55 m, 3.46 vs 3.57 m); 7 with one or two pairs touching; 1 with none.
/// Rerun 2026-12-13 23:58 after the floor fix: the same (0 of 10; 2 all touching). The
/// corners' grip is an artifact (the sliding wrap round a box in `cordon validate`: a
/// frictionless rope holds a 2.96 ratio over two corners); with the rope seeing the corners
/// rounded to one segment (`CORDON_TIGHTENING_SET=world.rope_corner_radius=0.039`): 2 of 10
/// agree, 6 of 10 end with all three touching, and the simulated perimeters are on average
/// 3.0 % from the descent's (5.9 % with sharp corners), three of them below it (a lower
/// minimum than the descent's). Under the corrected rope model, where every wrap law holds
/// (`CORDON_TIGHTENING_SET="world.rope_corner_radius=0.078;world.rope_drift_projection=false"`,
/// 2026-12-14): 3 of 10 agree, 8 of 10 all touching, 7 of 10 with the descent's contacts,
/// perimeters 2.3 % from the descent's on average; three of the seven that disagree end
/// with the descent's contacts below its minimum, by 2.9-4.6 %.
/// `cargo test --release -p lab --test tightening -- --ignored
/// --nocapture` prints each trial.
#[test]
#[ignore]
fn lasso_ends_where_the_potential_settles() {
    // CORDON_TIGHTENING_SET="world.rope_corner_radius=0.039" runs the same starts with
    // overrides (separated by `;`, since values may hold commas).
    let sets: Vec<String> = std::env::var("CORDON_TIGHTENING_SET")
        .map(|v| v.split(';').map(str::to_string).collect())
        .unwrap_or_default();
    let trials = lab::tightening::run_trials_with(10, 1, &sets).unwrap();
    for t in &trials {
        eprintln!(
            "perimeter {:.3} -> sim {:.3} / settle {:.3}; touching {:?} vs {:?}; agree {}",
            t.start_perimeter,
            t.sim_perimeter,
            t.settle_perimeter,
            t.sim_contacts,
            t.settle_contacts,
            t.agree
        );
    }
    let agree = trials.iter().filter(|t| t.agree).count();
    assert!(agree >= 8, "{agree} of 10 agree");
}

/// The lasso binds: from the file's start, the hull perimeter falls and the run comes to rest.
#[test]
fn the_lasso_tightens_from_its_built_in_start() {
    let s = lab::scenario::load(lab::scenario::built_in("lasso").unwrap(), &[]).unwrap();
    let (r, _) = lab::sim::run(&s, None, 1).unwrap();
    assert!(
        r.hull_perimeter_end < r.hull_perimeter_start - 0.3,
        "{} -> {}",
        r.hull_perimeter_start,
        r.hull_perimeter_end
    );
    assert!(
        r.max_box_speed_end < 1e-3,
        "boxes still moving at {} m/s",
        r.max_box_speed_end
    );
}
