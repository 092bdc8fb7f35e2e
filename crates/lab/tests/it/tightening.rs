//! The tightening check of the physics issue: a lasso around three boxes, pulled from both
//! ends, from 10 random starts, against `analysis::settle` from the same starts.

/// NOT REPRODUCED, for the paper's reason. The issue asks for the simulated end state to
/// agree with the potential's descent (same touching pairs, perimeters within 2 %) in at
/// least 8 of 10 starts. Measured (seed 1, the default rope, under which every law of
/// `cordon validate` holds): 1 of 10 (docs/results/tightening-test.txt). Four end with all
/// three boxes touching, as the descent always does; the other six with one pair fewer
/// touching, held by the rope's friction at a box. The perimeters are 0.6-9.5 % from the
/// descent's. `CORDON_TIGHTENING_SET="world.rope_hold_resting=false"` runs the same starts
/// with the rope's friction outside the chain solve (3 of 10 agree there).
/// `cargo test --release -p lab --test it -- --ignored --nocapture
/// tightening::lasso_ends_where_the_potential_settles` prints each trial. Why each start disagrees (still moving, jammed by friction,
/// or the descent stopping in a higher valley than the lasso finds): docs/binding.md, from
/// `cordon experiment binding --groups tightening --runs 10`.
#[test]
#[ignore = "fails: 1 of 10 starts agree, 8 asked (docs/binding.md)"]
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

/// `physics::scenes::three_boxes_loop`, physics' own copy of the `tightening` scene for its
/// tests and benchmarks (the physics crate cannot read scenario files), is the file's world
/// bit for bit: the same state after 2 s, at 110 and at 40 segments.
#[test]
fn physics_three_boxes_loop_is_the_tightening_file() {
    for segments in [110, 40] {
        let text = lab::scenario::built_in("tightening").unwrap();
        let mut file = lab::scenario::load(text, &[format!("rope.segments={segments}")])
            .unwrap()
            .build_world()
            .unwrap();
        let mut code = physics::scenes::three_boxes_loop(segments, 0.2, 40.0);
        assert_eq!(file.state().hash(), code.state().hash(), "at the start");
        file.step_n(120).unwrap();
        code.step_n(120).unwrap();
        assert_eq!(
            file.state().hash(),
            code.state().hash(),
            "{segments} segments"
        );
    }
}
