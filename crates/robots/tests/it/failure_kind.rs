//! Failure kinds: every reason the strict rules write has a stable kind without its numbers,
//! so that a reliability summary counts one rule once, not once per number.

use control::ratchet::RatchetParams;
use control::Event;
use robots::tasks::{bind_timeout, ratchet_failure, FailureKind};

fn ev(time_s: f64, robot: &str, what: &str) -> Event {
    Event {
        time_s,
        robot: robot.to_string(),
        what: what.to_string(),
    }
}

#[test]
fn each_reason_has_its_kind_whatever_its_numbers() {
    use FailureKind::*;
    let cases = [
        ("stop signal missed (the tow's end)", StopSignalMissed),
        ("stop signal missed", StopSignalMissed),
        ("premature stop (the approach's end)", PrematureStop),
        (
            "tug missed: timeout in ratchet (the plan's 400 s; the active robot towing)",
            TugMissed,
        ),
        (
            "timeout in ratchet (the plan's 400 s; the active robot towing)",
            Timeout,
        ),
        ("timeout in approach", Timeout),
        ("timeout in Clyde's turn (14° short)", Timeout),
        ("timeout in Clyde's turn (3° short)", Timeout),
        ("timeout in bind: Bonnie still in `moving round`", Timeout),
        ("advanced 0.041 m, less than 0.1 m", ShortAdvance),
        ("advanced -0.200 m, less than 0.1 m", ShortAdvance),
        ("turned 2.0°, less than 10°", ShortTurn),
        (
            "turned 35.1°, the same way as the stroke before",
            SameWayTurn,
        ),
        ("box 2 left the loop", BoxLeftLoop),
        ("box 1 is not in the loop", BoxNotEnclosed),
        ("box 3 is outside the loop", BoxNotEnclosed),
        ("the rope has no loop", NoLoop),
        (
            "Ben is in the group's way (0.012 m from its path to Clyde, less than 0.05 m)",
            BenInTheWay,
        ),
        ("Ben sees no corner touched by the rope", NoCornerSeen),
        ("Ben found no rope at the corner", NoRopeAtCorner),
    ];
    for (text, kind) in cases {
        assert_eq!(FailureKind::of(text), kind, "{text}");
        assert_ne!(kind, Other);
    }
    assert_eq!(FailureKind::of("something new"), Other);
    // Serialised as the snake_case names `as_str` gives.
    for (_, kind) in cases {
        let json = serde_json::to_string(&kind).unwrap();
        assert_eq!(json, format!("\"{}\"", kind.as_str()));
    }
}

#[test]
fn the_rules_own_texts_classify() {
    let p = RatchetParams::default();
    // No stop signal at all: missed at the tow's end.
    let e = vec![ev(0.0, "Bonnie", "tug sent")];
    let f = ratchet_failure(&e, "Clyde", "Bonnie", &p).unwrap();
    assert_eq!(FailureKind::of(&f), FailureKind::StopSignalMissed, "{f}");
    // Noticed before it was sent.
    let e = vec![
        ev(
            1.0,
            "Clyde",
            "stop signal noticed: 0.01 m/s of 0.1 commanded",
        ),
        ev(5.0, "Bonnie", "stop signal sent: digging in"),
    ];
    let f = ratchet_failure(&e, "Clyde", "Bonnie", &p).unwrap();
    assert_eq!(FailureKind::of(&f), FailureKind::PrematureStop, "{f}");
    // A binding turn's timeout.
    let f = bind_timeout(&[ev(3.0, "Clyde", "turn timed out 12° short")], &["Clyde"]).unwrap();
    assert_eq!(FailureKind::of(&f), FailureKind::Timeout, "{f}");
}
