//! `[sensors]`: the scanner's and rope detector's numbers reach the robots that carry them,
//! and a value out of range is refused with its field's name.

use lab::scenario::{built_in, load};

#[test]
fn sensors_fields_reach_the_robots_that_carry_them() {
    let sc = load(
        built_in("paper").unwrap(),
        &[
            "sensors.scanner_noise_m=0.05".into(),
            "sensors.rope_fov_deg=90".into(),
        ],
    )
    .unwrap();
    let rig = sc.build_rig().unwrap();
    for r in &rig.robots {
        assert_eq!(r.spec.scanner.unwrap().noise_m, 0.05, "{}", r.name);
    }
    let ben = rig.robots.iter().find(|r| r.name == "Ben").unwrap();
    let fov = ben.spec.rope_detector.unwrap().fov_rad.to_degrees();
    assert!((fov - 90.0).abs() < 1e-9, "{fov}");
    // A B14 carries no rope detector, whatever [sensors] says.
    let bonnie = rig.robots.iter().find(|r| r.name == "Bonnie").unwrap();
    assert!(bonnie.spec.rope_detector.is_none());
}

#[test]
fn a_sensors_field_out_of_range_is_refused_by_name() {
    for (set, field) in [
        ("sensors.scanner_noise_m=2", "sensors.scanner_noise_m"),
        (
            "sensors.scanner_resolution_deg=0",
            "sensors.scanner_resolution_deg",
        ),
        ("sensors.rope_range_m=0", "sensors.rope_range_m"),
        ("sensors.scanner_fov_deg=400", "sensors.scanner_fov_deg"),
    ] {
        let e = load(built_in("paper").unwrap(), &[set.into()]).unwrap_err();
        assert_eq!(e.field, field, "{set}: {e}");
    }
    let e = load(built_in("paper").unwrap(), &["sensors.bogus=1".into()]).unwrap_err();
    assert_eq!(e.field, "sensors.bogus", "{e}");
}

#[test]
fn the_sensors_report_names_the_sensors_the_paper_did_not_have() {
    let rig = load(built_in("paper").unwrap(), &[])
        .unwrap()
        .build_rig()
        .unwrap();
    let report = robots::sense::rig_report(&rig);
    let get = |name: &str| report.iter().find(|s| s.sensor == name).unwrap();
    let scanner = get("range_scanner");
    assert!(!scanner.in_paper);
    assert_eq!(scanner.carried_by, ["Bonnie", "Clyde", "Ben"]);
    assert_eq!(scanner.noise, Some(0.01));
    assert_eq!(scanner.noise_unit, "m");
    let rope = get("rope_detector");
    assert!(!rope.in_paper);
    assert_eq!(rope.carried_by, ["Ben"]);
    assert!(get("sonar").in_paper);
    assert_eq!(get("bump_ring").carried_by, ["Bonnie", "Clyde"]);
}
