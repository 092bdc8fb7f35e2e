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
    refused(
        &["faults.sensors.sonar_noise_m=1.5"],
        "faults.sensors.sonar_noise_m",
    );
    refused(
        &["faults.sensors.scanner_noise={ min = 5, max = 1 }"],
        "faults.sensors.scanner_noise.max",
    );
    refused(
        &["faults.sensors.rope_noise=-1"],
        "faults.sensors.rope_noise",
    );
    refused(
        &["faults.friction.rope_each_box={ min = -0.1, max = 0.5 }"],
        "faults.friction.rope_each_box.min",
    );
    refused(&["box.2.rope_friction=11"], "box.2.rope_friction");
    let floor = |field: &str, value: &str| {
        let mut v = vec![
            "faults.floor.patches=3".to_string(),
            "faults.floor.radius_m=0.3".to_string(),
            "faults.floor.friction_scale=2".to_string(),
        ];
        v.push(format!("{field}={value}"));
        v
    };
    for (field, value, named) in [
        ("faults.floor.patches", "101", "faults.floor.patches"),
        (
            "faults.floor.patches",
            "{ min = 5, max = 2 }",
            "faults.floor.patches.max",
        ),
        (
            "faults.floor.patches",
            "{ min = 0, max = 200 }",
            "faults.floor.patches.max",
        ),
        ("faults.floor.radius_m", "0", "faults.floor.radius_m"),
        (
            "faults.floor.radius_m",
            "{ min = 0.0, max = 0.5 }",
            "faults.floor.radius_m.min",
        ),
        (
            "faults.floor.friction_scale",
            "-0.5",
            "faults.floor.friction_scale",
        ),
        (
            "faults.floor.region_m",
            "[1.0, 0.0, 0.0, 1.0]",
            "faults.floor.region_m",
        ),
        (
            "faults.floor.region_m",
            "[0.0, 0.0, inf, 1.0]",
            "faults.floor.region_m",
        ),
    ] {
        let set = floor(field, value);
        let set: Vec<&str> = set.iter().map(|s| s.as_str()).collect();
        refused(&set, named);
    }
    // A floor without its radius is refused naming the section.
    let e = prebound(&["faults.floor.patches=3"]).unwrap_err();
    assert!(e.field.starts_with("faults.floor"), "{e}");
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
    assert!(j["floor_patches"].is_null(), "{j}");
}

/// The faults drawn after the first ones: the rope on each box, the sonar's, scanner's and
/// rope detector's noise, the floor patches. Each is recorded, applied to the world or the
/// robots, and leaves the earlier draws as they were.
#[test]
fn the_later_faults_are_drawn_recorded_and_applied() {
    let first = [
        "seed=4",
        "faults.battery.start={ min = 0.3, max = 1.0 }",
        "faults.friction.box_floor={ min = 0.2, max = 0.6 }",
    ];
    let later = [
        "faults.friction.rope_each_box={ min = 0.1, max = 0.5 }",
        "faults.sensors.sonar_noise_m={ min = 0.05, max = 0.2 }",
        "faults.sensors.scanner_noise=10",
        "faults.sensors.rope_noise=4",
        "faults.floor.patches={ min = 2, max = 6 }",
        "faults.floor.radius_m={ min = 0.2, max = 0.6 }",
        "faults.floor.friction_scale={ min = 0.3, max = 2.0 }",
    ];
    let base = prebound(&first).unwrap();
    let all: Vec<&str> = first.iter().chain(&later).copied().collect();
    let a = prebound(&all).unwrap();
    let (d0, d) = (base.fault_draw().unwrap(), a.fault_draw().unwrap());
    assert_eq!(d0.battery_start, d.battery_start, "earlier draws unchanged");
    assert_eq!(d0.box_floor_static_friction, d.box_floor_static_friction);
    let by_box = d.rope_friction_by_box.as_ref().unwrap();
    assert_eq!(by_box.len(), a.file.boxes.len());
    assert!(by_box.iter().all(|m| (0.1..=0.5).contains(m)));
    assert!(by_box.windows(2).any(|w| w[0] != w[1]), "{by_box:?}");
    let sonar = d.sonar_noise_m.unwrap();
    assert!((0.05..=0.2).contains(&sonar));
    assert_eq!((d.scanner_noise, d.rope_noise), (Some(10.0), Some(4.0)));
    let patches = d.floor_patches.as_ref().unwrap();
    assert!((2..=6).contains(&patches.len()), "{patches:?}");
    let region = a.patch_region();
    for p in patches {
        assert!(
            region[0] <= p.x_m && p.x_m <= region[2],
            "{p:?} in {region:?}"
        );
        assert!(
            region[1] <= p.y_m && p.y_m <= region[3],
            "{p:?} in {region:?}"
        );
        assert!((0.2..=0.6).contains(&p.radius_m) && (0.3..=2.0).contains(&p.friction_scale));
    }
    // Applied: the world's patches and the boxes' rope friction; the robots off the patches.
    let rig = a.build_rig().unwrap();
    let m = rig.world.model();
    assert_eq!(m.floor_patches.len(), patches.len());
    assert_eq!(m.floor_patches[0].radius, patches[0].radius_m);
    for (k, &mu) in by_box.iter().enumerate() {
        assert_eq!(m.bodies[rig.boxes[k].index()].rope_friction, Some(mu));
        assert!(m.bodies[rig.boxes[k].index()].on_floor_patches);
    }
    for r in &rig.robots {
        assert!(!m.bodies[r.body.index()].on_floor_patches);
        assert_eq!(m.bodies[r.body.index()].rope_friction, None);
        assert_eq!(r.sensors.noise().sonar_m, sonar);
        let base_spec = a.robot_spec(r.spec.kind);
        if let (Some(sc), Some(b)) = (r.spec.scanner, base_spec.scanner) {
            assert_eq!(sc.noise_m, 10.0 * b.noise_m);
        }
        if let (Some(det), Some(b)) = (r.spec.rope_detector, base_spec.rope_detector) {
            assert_eq!(det.noise_m, 4.0 * b.noise_m);
        }
    }
    // Recorded: the trial line's `faults` object carries them.
    let j = serde_json::to_value(&d).unwrap();
    assert!(j["floor_patches"][0]["radius_m"].is_number(), "{j}");
    assert!(j["rope_friction_by_box"][0].is_number(), "{j}");
    assert_eq!(j["scanner_noise"], 10.0);
    // And the sensors report shows the sonar's σ.
    let rep = robots::sense::rig_report(&rig);
    let s = rep.iter().find(|s| s.sensor == "sonar").unwrap();
    assert_eq!((s.noise, s.noise_unit.as_str()), (Some(sonar), "m"));
}

/// Off, the new faults leave the scenario's serialised form (its hash's input) as it was:
/// a `[faults]` with only the first faults encodes without the new keys.
#[test]
fn the_later_faults_off_leave_the_encoding_alone() {
    let a = prebound(&[
        "faults.sensors.odometry_drift=3",
        "faults.friction.rope_box=0.2",
    ])
    .unwrap();
    let j = serde_json::to_string(&a.file).unwrap();
    assert!(!j.contains("\"floor\""), "{j}");
    assert!(
        !j.contains("sonar_noise_m") && !j.contains("scanner_noise"),
        "{j}"
    );
    assert!(!j.contains("rope_each_box"), "{j}");
    assert!(!j.contains("\"rope_friction\""), "{j}");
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
