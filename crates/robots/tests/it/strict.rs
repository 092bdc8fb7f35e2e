//! The strict success rules on synthetic event logs: a handshake in step passes, and each
//! way of falling out of step is named.

use control::floss::FlossParams;
use control::ratchet::RatchetParams;
use control::Event;
use robots::tasks::{bind_timeout, floss_failure, ratchet_failure, stop_handshake};

fn ev(time_s: f64, robot: &str, what: &str) -> Event {
    Event {
        time_s,
        robot: robot.to_string(),
        what: what.to_string(),
    }
}

/// One ratchet iteration in step, Clyde active, Bonnie passive (signal_hold_s 3, dig_in_s 4).
fn ratchet_in_step() -> Vec<Event> {
    vec![
        ev(0.0, "Bonnie", "tug sent"),
        ev(1.2, "Clyde", "tug noticed: moved 0.016 m"),
        ev(20.0, "Bonnie", "bump: touching the group after 1.1 m"),
        ev(20.0, "Bonnie", "stop signal sent: digging in"),
        ev(
            21.5,
            "Clyde",
            "stop signal noticed: 0.05 m/s of 0.1 commanded, towed 1.1 m",
        ),
        ev(45.0, "Clyde", "stop signal sent: digging in"),
        ev(
            46.3,
            "Bonnie",
            "stop signal noticed: 0.03 m/s of 0.1 commanded",
        ),
        ev(49.0, "Clyde", "iteration 1 done"),
    ]
}

#[test]
fn a_ratchet_iteration_in_step_passes() {
    let p = RatchetParams::default();
    assert_eq!(
        ratchet_failure(&ratchet_in_step(), "Clyde", "Bonnie", &p),
        None
    );
}

#[test]
fn a_stop_signal_noticed_after_the_dig_in_is_missed() {
    let p = RatchetParams::default();
    let mut e = ratchet_in_step();
    e[4].time_s = 23.5; // 3.5 s after the signal: Bonnie had stopped digging in at 23.0
    let f = ratchet_failure(&e, "Clyde", "Bonnie", &p).unwrap();
    assert!(f.starts_with("stop signal missed"), "{f}");
    // Never noticed: the active robot towed on into its timeout.
    let mut e = ratchet_in_step();
    e[4] = ev(61.2, "Clyde", "timeout: no stop signal while towing");
    let f = ratchet_failure(&e, "Clyde", "Bonnie", &p).unwrap();
    assert!(f.starts_with("stop signal missed"), "{f}");
}

#[test]
fn a_stop_noticed_before_it_was_sent_is_premature() {
    let p = RatchetParams::default();
    // Bonnie takes her strand drawing taut for Clyde's dig-in before he digs in.
    let mut e = ratchet_in_step();
    e[6].time_s = 40.0;
    e.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let f = ratchet_failure(&e, "Clyde", "Bonnie", &p).unwrap();
    assert!(f.starts_with("premature stop"), "{f}");
    // Clyde stops towing on a stall before Bonnie sent anything.
    let mut e = ratchet_in_step();
    e[4].time_s = 15.0;
    e.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let f = ratchet_failure(&e, "Clyde", "Bonnie", &p).unwrap();
    assert!(f.starts_with("premature stop"), "{f}");
}

#[test]
fn a_timed_out_phase_is_named() {
    let p = RatchetParams::default();
    let mut e = ratchet_in_step();
    e.insert(2, ev(19.9, "Bonnie", "timeout: towed"));
    assert_eq!(
        ratchet_failure(&e, "Clyde", "Bonnie", &p).as_deref(),
        Some("timeout in towed")
    );
    let mut e = ratchet_in_step();
    e.insert(5, ev(45.0, "Clyde", "timeout: approach"));
    assert_eq!(
        ratchet_failure(&e, "Clyde", "Bonnie", &p).as_deref(),
        Some("timeout in approach")
    );
    // The active robot never dug in at the end of its approach.
    let e: Vec<Event> = ratchet_in_step().into_iter().take(5).collect();
    assert_eq!(
        ratchet_failure(&e, "Clyde", "Bonnie", &p).as_deref(),
        Some("timeout in approach")
    );
}

#[test]
fn another_robots_events_do_not_count() {
    // Ben's words are not Bonnie's signal.
    let e = vec![
        ev(10.0, "Ben", "stop signal sent: digging in"),
        ev(11.0, "Clyde", "stop signal noticed: 0.05 m/s"),
    ];
    assert_eq!(
        stop_handshake(&e, "Bonnie", "Clyde", 3.0, f64::NEG_INFINITY),
        Err("premature stop".to_string())
    );
}

#[test]
fn a_floss_stroke_in_step_passes_and_out_of_step_fails() {
    let p = FlossParams::default(); // dig_in_s 3
    let stroke = vec![
        ev(5.0, "Bonnie", "tug sent"),
        ev(6.0, "Clyde", "tug noticed: moved 0.02 m"),
        ev(12.0, "Bonnie", "stop signal sent: digging in after 0.401 m"),
        ev(
            13.4,
            "Clyde",
            "stop signal noticed: 0.04 m/s of 0.15 commanded",
        ),
    ];
    assert_eq!(floss_failure(&stroke, "Clyde", "Bonnie", &p), None);
    let mut late = stroke.clone();
    late[3].time_s = 15.5;
    assert_eq!(
        floss_failure(&late, "Clyde", "Bonnie", &p).as_deref(),
        Some("stop signal missed")
    );
    let mut early = stroke.clone();
    early[3].time_s = 11.0;
    early.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    assert_eq!(
        floss_failure(&early, "Clyde", "Bonnie", &p).as_deref(),
        Some("premature stop")
    );
    let mut retension = stroke.clone();
    retension.insert(0, ev(4.0, "Clyde", "timeout: retension"));
    assert_eq!(
        floss_failure(&retension, "Clyde", "Bonnie", &p).as_deref(),
        Some("timeout in retension")
    );
}

#[test]
fn a_binding_robots_timeout_is_named() {
    let e = vec![
        ev(30.0, "Clyde", "turned 180°: stopping"),
        ev(200.0, "Clyde", "turn timed out 12° short"),
    ];
    assert_eq!(
        bind_timeout(&e, &["Bonnie", "Clyde", "Ben"]).as_deref(),
        Some("timeout in Clyde's turn (12° short)")
    );
    let e = vec![ev(90.0, "Clyde", "timeout: turned only 120°")];
    assert_eq!(
        bind_timeout(&e, &["Bonnie", "Clyde", "Ben"]).as_deref(),
        Some("timeout in Clyde's arc (turned only 120°)")
    );
    assert_eq!(bind_timeout(&e, &["Bonnie", "Ben"]), None);
}
