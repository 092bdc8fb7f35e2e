//! `[faults]`: parsed, validated by field, drawn deterministically per seed, applied to the
//! world and robots; absent, nothing changes.

use lab::scenario::{built_in, load};

fn prebound(set: &[&str]) -> Result<lab::scenario::Scenario, lab::scenario::ScenarioError> {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load(built_in("prebound").unwrap(), &set)
}

fn refused(set: &[&str], field: &str) {
    match prebound(set) {
        Ok(_) => panic!("{set:?} was accepted"),
        Err(e) => assert_eq!(e.field, field, "{set:?}: `{e}`"),
    }
}

#[test]
fn bad_fault_values_are_refused_by_field() {
    refused(&["faults.battery.start=1.5"], "faults.battery.start");
    refused(
        &["faults.battery.start={ min = 0.8, max = 0.3 }"],
        "faults.battery.start.max",
    );
    refused(
        &["faults.battery.start={ min = -0.1, max = 0.3 }"],
        "faults.battery.start.min",
    );
    refused(
        &["faults.battery.start=0.5", "faults.battery.capacity_j=0"],
        "faults.battery.capacity_j",
    );
    refused(
        &["faults.battery.start=0.5", "faults.battery.drain=-1"],
        "faults.battery.drain",
    );
    refused(
        &["faults.sensors.odometry_drift=-2"],
        "faults.sensors.odometry_drift",
    );
    refused(
        &["faults.friction.box_floor={ min = 0.2, max = 11 }"],
        "faults.friction.box_floor.max",
    );
    refused(
        &["faults.friction.rope_box=nan"],
        "faults.friction.rope_box",
    );
    // A typo is an unknown field, named by its path.
    let e = prebound(&["faults.battery.strat=0.5"]).unwrap_err();
    assert!(e.field.starts_with("faults.battery"), "{e}");
}

#[test]
fn draws_are_per_seed_deterministic_and_applied() {
    let set = [
        "faults.battery.start={ min = 0.3, max = 1.0 }",
        "faults.battery.drain=2.0",
        "faults.battery.capacity_j=5000",
        "faults.friction.box_floor={ min = 0.2, max = 0.6 }",
        "faults.friction.rope_box=0.25",
        "faults.sensors.velocity_noise=3",
    ];
    let with_seed = |s: u64| {
        let mut v: Vec<&str> = set.to_vec();
        let seed = format!("seed={s}");
        v.push(&seed);
        prebound(&v).unwrap()
    };
    let a = with_seed(1);
    let d = a.fault_draw().expect("faults drawn");
    assert_eq!(Some(d.clone()), with_seed(1).fault_draw());
    assert_ne!(Some(d.clone()), with_seed(2).fault_draw());
    let levels = d.battery_start.as_ref().unwrap();
    assert_eq!(levels.len(), a.file.robots.len());
    assert!(levels.values().all(|l| (0.3..=1.0).contains(l)));
    let mus = d.box_floor_static_friction.as_ref().unwrap();
    assert_eq!(mus.len(), a.file.boxes.len());
    assert!(mus.iter().all(|m| (0.2..=0.6).contains(m)));
    assert_eq!(d.rope_friction, Some(0.25));
    assert_eq!(d.velocity_noise, Some(3.0));
    let rig = a.build_rig().unwrap();
    for r in &rig.robots {
        assert_eq!(r.battery, levels[&r.name]);
        let dr = r.drain.expect("drain set");
        assert_eq!((dr.capacity_j, dr.drain), (5000.0, 2.0));
    }
    let m = rig.world.model();
    for (k, &mu) in mus.iter().enumerate() {
        assert_eq!(
            m.bodies[rig.boxes[k].index()].floor_friction.static_coeff,
            mu
        );
    }
    assert_eq!(m.ropes[rig.rope.unwrap().index()].body_friction, 0.25);
    // The draw travels as JSON (the trial line's `faults` object).
    let j = serde_json::to_value(&d).unwrap();
    assert!(j["battery_start"]["Bonnie"].is_number(), "{j}");
}

#[test]
fn no_faults_no_draw_and_the_same_hash_input() {
    let a = prebound(&[]).unwrap();
    assert!(a.fault_draw().is_none());
    let j = serde_json::to_value(&a.file).unwrap();
    assert!(
        j.get("faults").is_none(),
        "absent faults are not serialised: {j}"
    );
    let rig = a.build_rig().unwrap();
    assert!(rig.robots.iter().all(|r| r.drain.is_none()));
}
