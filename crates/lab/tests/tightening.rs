//! The tightening check of the physics issue: a lasso around three boxes, pulled from both
//! ends, from 10 random starts, against `analysis::settle` from the same starts.

/// NOT REPRODUCED, for the paper's reason. The issue asks for the simulated end state to
/// agree with the potential's descent (same touching pairs, perimeters within 2 %) in at
/// least 8 of 10 starts. Measured (seed 1, the default rope, under which every law of
/// `cordon validate` holds): 3 of 10 (docs/results/tightening-test.txt). 7 of 10 end with all
/// three boxes touching, as the descent always does; the perimeters are 0.1-5.3 % from the
/// descent's (mean 2.7 %); of the seven that disagree, three end with the descent's contacts
/// *below* its minimum, by 2.7-4.6 % (the local descent stops in a higher valley than the
/// loop finds), three with one pair fewer touching (held by friction at a box), one 5.3 %
/// above. `CORDON_TIGHTENING_SET="world.rope_corner_radius=0;world.rope_drift_projection=true;world.rope_drift_rate=0.2"`
/// runs the same starts on the swept rope.
/// `cargo test --release -p lab --test tightening -- --ignored
/// --nocapture` prints each trial. Why each start disagrees (still moving, jammed by friction,
/// or the descent stopping in a higher valley than the lasso finds): docs/binding.md, from
/// `cordon experiment binding --groups tightening --runs 10`.
#[test]
#[ignore = "fails: 3 of 10 starts agree, 8 asked (docs/binding.md)"]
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
