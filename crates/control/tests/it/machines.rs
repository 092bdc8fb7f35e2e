//! The skills' state machines under scripted observations: each test feeds a controller
//! the sensor readings a robot would get and checks the commands and events it answers with.

use control::floss::{FlossParams, FlossState, Flosser};
use control::ratchet::{ActiveState, PassiveState, RatchetActive, RatchetParams, RatchetPassive};
use control::signals::{MoveDetector, StopDetector};
use control::{Axis, Command, Controller, EventLog, Observation, OdoPose, STOP_SIGNAL_RATIO};

const DT: f64 = 0.05;

fn obs(t: f64, x: f64, v: f64) -> Observation {
    Observation {
        time_s: t,
        odometry: OdoPose {
            x,
            y: 0.0,
            heading: 0.0,
        },
        forward_velocity_mps: v,
        bump: vec![false; 8],
        battery: 1.0,
        ..Default::default()
    }
}

/// A scripted robot: integrates its own odometry from the speed the script gives it.
struct Script {
    t: f64,
    x: f64,
    log: EventLog,
}

impl Script {
    fn new() -> Self {
        Self {
            t: 0.0,
            x: 0.0,
            log: EventLog::new(),
        }
    }
    /// One control period at measured speed `v` (m/s), optionally bumped ahead.
    fn tick(&mut self, c: &mut dyn Controller, v: f64, bump: bool) -> Command {
        self.x += v * DT;
        let mut o = obs(self.t, self.x, v);
        o.bump[0] = bump;
        let cmd = c.step(&o, &mut self.log.sink("R", self.t));
        self.t += DT;
        cmd
    }
}

fn forward_target(c: &Command) -> f64 {
    c.forward.target()
}

fn forward_power(c: &Command) -> f64 {
    match c.forward {
        Axis::Velocity { power, .. } => power,
        Axis::Bias { power } => power,
    }
}

#[test]
fn move_detector_fires_beyond_threshold_only() {
    let mut d = MoveDetector::new(0.02);
    let o0 = obs(0.0, 1.0, 0.0);
    assert!(!d.fired(&o0), "unarmed detector fired");
    d.arm(&o0);
    assert!(!d.fired(&obs(1.0, 1.019, 0.0)));
    assert!(d.fired(&obs(1.0, 1.021, 0.0)));
    assert!(
        d.fired(&obs(1.0, 0.979, 0.0)),
        "moving backwards is moving too"
    );
}

#[test]
fn stop_detector_uses_the_papers_ratio_after_grace_and_debounce() {
    let mut d = StopDetector::new(1.0, 0.25);
    d.arm(&obs(0.0, 0.0, 0.0));
    let cmd = -0.2;
    // During the grace period a standing robot is not a stop signal.
    assert!(!d.update(&obs(0.5, 0.0, 0.0), cmd));
    // Just above the ratio: never.
    let above = -(STOP_SIGNAL_RATIO + 0.01) * 0.2;
    for k in 0..40 {
        assert!(!d.update(&obs(1.0 + k as f64 * DT, 0.0, above), cmd));
    }
    // Just below: after the debounce, not before.
    let below = -(STOP_SIGNAL_RATIO - 0.01) * 0.2;
    let t0 = 3.0;
    assert!(!d.update(&obs(t0, 0.0, below), cmd));
    assert!(!d.update(&obs(t0 + 0.2, 0.0, below), cmd));
    assert!(d.update(&obs(t0 + 0.25, 0.0, below), cmd));
}

#[test]
fn ratchet_active_waits_for_tug_then_tows_until_stop_signal() {
    let p = RatchetParams {
        iterations: 2,
        ..Default::default()
    };
    let mut a = RatchetActive::new(p);
    let mut s = Script::new();
    // Standing still: it waits, compliant.
    for _ in 0..40 {
        let c = s.tick(&mut a, 0.0, false);
        assert_eq!(a.state(), ActiveState::WaitTug);
        assert_eq!(forward_target(&c), 0.0);
        assert!((forward_power(&c) - p.wait_power).abs() < 1e-12);
    }
    // Dragged forward by the tug: it notices and tows backwards.
    let mut c = Command::DORMANT;
    for _ in 0..10 {
        c = s.tick(&mut a, 0.1, false);
    }
    assert_eq!(a.state(), ActiveState::Tow);
    assert!(forward_target(&c) < 0.0, "tows away from the group");
    assert_eq!(s.log.matching("tug noticed").count(), 1);
    // Towing at the commanded speed: no stop signal.
    for _ in 0..100 {
        s.tick(&mut a, -p.tow_speed_mps, false);
    }
    assert_eq!(a.state(), ActiveState::Tow);
    // The partner digs in: speed drops below 0.65 of the command, noticed after the
    // debounce.
    let mut ticks = 0;
    while a.state() == ActiveState::Tow {
        s.tick(&mut a, -0.3 * p.tow_speed_mps, false);
        ticks += 1;
        assert!(ticks < 100, "stop signal not noticed");
    }
    assert!(ticks as f64 * DT >= p.stop_debounce_s);
    assert_eq!(a.state(), ActiveState::Approach);
    // Approaching, it bumps the group: that length is measured, and it digs in.
    for _ in 0..30 {
        s.tick(&mut a, p.approach_speed_mps, false);
    }
    let c = s.tick(&mut a, p.approach_speed_mps, true);
    assert_eq!(a.state(), ActiveState::DigIn);
    assert_eq!(c, Command::DORMANT, "digging in holds at full power");
    let len = a.measured_length_m().expect("length measured");
    assert!(
        (len - 31.0 * p.approach_speed_mps * DT).abs() < 1e-9,
        "{len}"
    );
    // After digging in, the next iteration waits for the next tug.
    for _ in 0..((p.dig_in_s / DT) as usize + 2) {
        s.tick(&mut a, 0.0, false);
    }
    assert_eq!(a.state(), ActiveState::WaitTug);
    assert_eq!(a.iterations_done(), 1);
}

#[test]
fn ratchet_active_uses_measured_length_from_the_second_iteration() {
    let p = RatchetParams {
        iterations: 2,
        stop_grace_s: 0.2,
        ..Default::default()
    };
    let mut a = RatchetActive::new(p);
    let mut s = Script::new();
    let run_to_approach = |a: &mut RatchetActive, s: &mut Script| {
        while a.state() != ActiveState::Tow {
            s.tick(a, 0.1, false);
        }
        while a.state() == ActiveState::Tow {
            s.tick(a, 0.0, false);
        }
    };
    run_to_approach(&mut a, &mut s);
    let mut n = 0;
    while a.state() == ActiveState::Approach {
        s.tick(&mut a, 0.1, n == 20);
        n += 1;
    }
    let len = a.measured_length_m().unwrap();
    while a.state() != ActiveState::WaitTug {
        s.tick(&mut a, 0.0, false);
    }
    run_to_approach(&mut a, &mut s);
    // Second approach: no bump; it stops when odometry has covered the measured length.
    let start = s.x;
    while a.state() == ActiveState::Approach {
        s.tick(&mut a, 0.1, false);
    }
    let covered = s.x - start;
    assert!(
        covered >= len - 1e-9 && covered <= len + 0.1 * DT + 1e-9,
        "{covered} vs {len}"
    );
}

#[test]
fn ratchet_passive_tugs_is_towed_digs_in_releases_and_pulls_gently() {
    let p = RatchetParams::default();
    let mut b = RatchetPassive::new(p);
    let mut s = Script::new();
    let c = s.tick(&mut b, 0.0, false);
    assert_eq!(b.state(), PassiveState::Tug);
    assert!(
        forward_target(&c) < 0.0,
        "the tug pulls away from the group"
    );
    assert_eq!(s.log.matching("tug sent").count(), 1);
    while b.state() == PassiveState::Tug {
        s.tick(&mut b, -p.tug_speed_mps, false);
    }
    assert_eq!(b.state(), PassiveState::Towed);
    // Towed forward until its bump ring touches a box.
    for _ in 0..50 {
        let c = s.tick(&mut b, 0.15, false);
        assert!((forward_power(&c) - p.compliance_power).abs() < 1e-12);
    }
    let c = s.tick(&mut b, 0.15, true);
    assert_eq!(b.state(), PassiveState::DigIn);
    assert_eq!(c, Command::DORMANT);
    assert!(b.measured_length_m().unwrap() > 0.0);
    // Holds the stop signal, then waits the release delay with the tension released
    // (compliant at low power, not dug in) before pulling away.
    let t_dig = s.t;
    while b.state() == PassiveState::DigIn {
        s.tick(&mut b, 0.0, false);
    }
    assert!((s.t - t_dig - p.signal_hold_s).abs() <= DT + 1e-9);
    assert_eq!(b.state(), PassiveState::Release);
    let t_release = s.t;
    while b.state() == PassiveState::Release {
        let c = s.tick(&mut b, 0.0, false);
        if b.state() == PassiveState::Release {
            assert_eq!(forward_target(&c), 0.0);
            assert!((forward_power(&c) - p.release_power).abs() < 1e-12);
        }
    }
    assert!((s.t - t_release - p.release_delay_s).abs() <= DT + 1e-9);
    let c = s.tick(&mut b, -p.tow_speed_mps, false);
    assert_eq!(b.state(), PassiveState::Pull);
    assert!(forward_target(&c) < 0.0);
    assert!(
        (forward_power(&c) - p.slip_power).abs() < 1e-12,
        "the pull is gentle"
    );
    // Partner digs in: it notices and releases.
    for _ in 0..40 {
        s.tick(&mut b, -p.tow_speed_mps, false);
    }
    for _ in 0..20 {
        s.tick(&mut b, 0.0, false);
    }
    assert_eq!(b.state(), PassiveState::Done);
    assert_eq!(s.log.matching("stop signal noticed").count(), 1);
}

#[test]
fn flossers_alternate_roles_on_the_stop_signal() {
    let p = FlossParams {
        strokes: 3,
        retension: false,
        ..Default::default()
    };
    let mut a = Flosser::new(p, true);
    let mut s = Script::new();
    // Tugged: it starts pulling.
    while a.state() == FlossState::WaitTug {
        s.tick(&mut a, 0.1, false);
    }
    assert_eq!(a.state(), FlossState::Pull);
    for _ in 0..60 {
        s.tick(&mut a, -p.pull_speed_mps, false);
    }
    // Stop signal: it becomes the passive one, towed.
    for _ in 0..20 {
        s.tick(&mut a, 0.0, false);
    }
    assert_eq!(a.state(), FlossState::Towed);
    assert_eq!(a.strokes(), 1);
    // Towed a stroke's length: it digs in, then pulls.
    let start = s.x;
    while a.state() == FlossState::Towed {
        s.tick(&mut a, 0.2, false);
    }
    assert!(s.x - start >= p.stroke_m);
    assert_eq!(a.state(), FlossState::DigIn);
    while a.state() == FlossState::DigIn {
        s.tick(&mut a, 0.0, false);
    }
    assert_eq!(a.state(), FlossState::Pull);
    assert_eq!(a.strokes(), 2);
    for _ in 0..60 {
        s.tick(&mut a, -p.pull_speed_mps, false);
    }
    for _ in 0..20 {
        s.tick(&mut a, 0.0, false);
    }
    assert_eq!(a.state(), FlossState::Done);
    assert_eq!(a.signals_noticed(), 2);
}

/// The starting passive flosser tugs again when nobody tows it, as the ratchet's does, but
/// only until a stroke timeout after it started; a stroke's passive robot never re-tugs.
#[test]
fn flosser_retries_an_unanswered_start_tug() {
    let p = FlossParams {
        strokes: 2,
        retension: false,
        ..Default::default()
    };
    let mut b = Flosser::new(p, false);
    let mut s = Script::new();
    let mut tugs = 0;
    let mut was_tug = true;
    // Nobody answers: it stands still for two stroke timeouts.
    while s.t < 2.0 * p.stroke_timeout_s {
        let cmd = s.tick(&mut b, 0.0, false);
        let tugging = b.state() == FlossState::Tug;
        if tugging && !was_tug {
            tugs += 1;
            assert!(
                forward_target(&cmd) < 0.0,
                "a tug drives away from the group"
            );
        }
        was_tug = tugging;
    }
    // Retry k comes (just after) k·(tug_s + tug_retry_s) from the start, while that is
    // within the stroke timeout: 8, 16, 24, 32 s with the defaults.
    let period = p.tug_s + p.tug_retry_s;
    let expected = (p.stroke_timeout_s / period).ceil() as usize - 1;
    assert_eq!(tugs, expected, "retries within the first stroke timeout");
    assert_eq!(s.log.matching("not towed: tug again").count(), expected);
    // Then it gives up waiting and digs in: the stroke times out as before.
    assert_ne!(b.state(), FlossState::Tug);
    assert!(s.log.matching("timeout: towed").count() >= 1);
}

/// Each flosser first backs away at low power until the rope holds it (its speed stays
/// below 0.65 of the command for the settle time), then starts: the active one waits for
/// the tug, the passive one tugs.
#[test]
fn flossers_retension_before_the_start() {
    let p = FlossParams::default();
    for starts_active in [true, false] {
        let mut f = Flosser::new(p, starts_active);
        let mut s = Script::new();
        // Backing freely at the commanded speed: still retensioning, at low power.
        for _ in 0..100 {
            let c = s.tick(&mut f, -p.retension_speed_mps, false);
            assert_eq!(f.state(), FlossState::Retension);
            assert!(forward_target(&c) < 0.0, "backs away from the group");
            assert!((forward_power(&c) - p.retension_power).abs() < 1e-12);
        }
        // The rope holds it: it starts once the settle time has passed, not before.
        let held_at = s.t;
        while f.state() == FlossState::Retension {
            s.tick(&mut f, 0.0, false);
            assert!(s.t < held_at + p.retension_settle_s + 1.0, "never started");
        }
        assert!(s.t >= held_at + p.retension_settle_s);
        let expected = if starts_active {
            FlossState::WaitTug
        } else {
            FlossState::Tug
        };
        assert_eq!(f.state(), expected);
        assert_eq!(s.log.matching("rope taut").count(), 1);
    }
}

/// The active ratchet robot steers for its nearest sonar echo (the group) while it
/// approaches, turning at twice the echo's bearing up to `aim_rate_radps`; with `aim` off
/// it holds its heading, and it never steers while it tows.
#[test]
fn ratchet_active_steers_for_the_group_by_sonar_as_it_approaches() {
    let inf = f64::INFINITY;
    for aim in [true, false] {
        let p = RatchetParams {
            aim,
            stop_grace_s: 0.2,
            ..Default::default()
        };
        let mut a = RatchetActive::new(p);
        let mut log = EventLog::new();
        let mut t = 0.0;
        // The group echoes at +22.5° (transducer 1 of 16) all the while.
        let mut sonar = vec![inf; 16];
        sonar[1] = 1.5;
        let mut step = |a: &mut RatchetActive, x: f64, v: f64| {
            let mut o = obs(t, x, v);
            o.sonar_m = sonar.clone();
            let c = a.step(&o, &mut log.sink("R", t));
            t += DT;
            c
        };
        // Tugged, it tows without steering; the stop signal sends it back.
        let mut x = 0.0;
        while a.state() != ActiveState::Tow {
            x += 0.1 * DT;
            step(&mut a, x, 0.1);
        }
        let c = step(&mut a, x, -p.tow_speed_mps);
        assert_eq!(c.turn.target(), 0.0, "steered while towing");
        while a.state() == ActiveState::Tow {
            step(&mut a, x, 0.0);
        }
        assert_eq!(a.state(), ActiveState::Approach);
        let c = step(&mut a, x, p.approach_speed_mps);
        assert_eq!(c.forward.target(), p.approach_speed_mps);
        let want = if aim {
            (2.0 * 22.5f64.to_radians()).min(p.aim_rate_radps)
        } else {
            0.0
        };
        assert!(
            (c.turn.target() - want).abs() < 1e-12,
            "aim {aim}: turn {} rad/s, want {want}",
            c.turn.target()
        );
    }
}

/// Runs a quarter turn at 0.3 rad/s whose robot turns at `rate(t)` rad/s (its odometry
/// heading integrates it, `heading_gain` of it: 0 for a turn that reads as turning and gets
/// nowhere); returns when it ended and the log.
fn scripted_turn(rate: impl Fn(f64) -> f64, heading_gain: f64) -> (f64, EventLog) {
    use control::bind::moves::TurnBy;
    let mut turn = TurnBy::new(std::f64::consts::FRAC_PI_2, 0.3);
    let mut log = EventLog::new();
    let (mut t, mut heading) = (0.0, 0.0);
    while t < 120.0 {
        let mut o = obs(t, 0.0, 0.0);
        o.odometry.heading = heading;
        o.turn_rate_radps = rate(t);
        if turn.step(&o, &mut log.sink("R", t)).is_none() {
            break;
        }
        heading += heading_gain * rate(t) * DT;
        t += DT;
    }
    (t, log)
}

/// A turn the rope lets creep (0.025 rad/s against 0.3 commanded, under the stop signal's
/// 0.65) is held: it ends after 1 s of it, not at a timeout.
#[test]
fn a_creeping_turn_is_held_by_the_rope() {
    let (t, log) = scripted_turn(|t| if t < 2.0 { 0.3 } else { 0.025 }, 1.0);
    assert!((2.9..3.2).contains(&t), "the turn ended at {t:.2} s");
    assert_eq!(log.matching("turn held by the rope").count(), 1);
    assert_eq!(log.matching("turn timed out").count(), 0);
}

/// Near its target the command falls with the heading error; a rope that stops the turn
/// there (2° short) holds it too, where a free turn goes on to the target.
#[test]
fn a_turn_stopped_just_short_is_held_and_a_free_one_arrives() {
    // Free: the robot turns at the rate commanded (2 × error, at most 0.3 rad/s).
    let (t_free, log) = {
        use control::bind::moves::TurnBy;
        let mut turn = TurnBy::new(std::f64::consts::FRAC_PI_2, 0.3);
        let mut log = EventLog::new();
        let (mut t, mut heading, mut rate) = (0.0, 0.0, 0.0);
        while t < 60.0 {
            let mut o = obs(t, 0.0, 0.0);
            o.odometry.heading = heading;
            o.turn_rate_radps = rate;
            let Some(c) = turn.step(&o, &mut log.sink("R", t)) else {
                break;
            };
            rate = c.turn.target();
            heading += rate * DT;
            t += DT;
        }
        (t, log)
    };
    assert_eq!(log.matching("turn held").count(), 0, "{:?}", log.events);
    assert_eq!(log.matching("turn timed out").count(), 0);
    assert!(t_free < 10.0, "a free quarter turn took {t_free:.1} s");
    // Stopped about 2° short (to the control period): no turn rate at all from there on.
    let stop = std::f64::consts::FRAC_PI_2 - 2f64.to_radians();
    let stop_t = stop / 0.3;
    let (t, log) = scripted_turn(move |t| if t < stop_t { 0.3 } else { 0.0 }, 1.0);
    assert_eq!(
        log.matching("turn held by the rope").count(),
        1,
        "{:?}",
        log.events
    );
    assert!(t < stop_t + 1.5, "held at {t:.2} s");
}

/// A turn that reads as turning briskly yet gets nowhere (its odometry heading stuck)
/// gives up at its timeout, derived from the turn: 3 × (π/2 / 0.3 rad/s) + 5 s = 20.7 s.
#[test]
fn a_turn_that_gets_nowhere_times_out_at_its_derived_timeout() {
    let (t, log) = scripted_turn(|_| 0.3, 0.0);
    let want = 3.0 * std::f64::consts::FRAC_PI_2 / 0.3 + 5.0;
    assert!(
        (t - want).abs() < 0.1,
        "the turn ended at {t:.2} s, want {want:.2}"
    );
    assert_eq!(log.matching("turn timed out").count(), 1);
}

#[test]
fn event_sink_stamps_robot_and_time() {
    let mut log = EventLog::new();
    log.sink("Clyde", 1.5).emit("x");
    assert_eq!(log.events[0].robot, "Clyde");
    assert_eq!(log.events[0].time_s, 1.5);
    assert_eq!(log.events[0].what, "x");
}
