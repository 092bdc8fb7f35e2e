//! Ratcheting and flossing on the `prebound` scenario, their success measured in the world,
//! and the controller boundary.

use control::ratchet::{RatchetActive, RatchetParams};
use control::{Command, Controller, EventLog, EventSink, Observation};
use lab::scenario::{built_in, load};
use robots::tasks::{self, RATCHET_MIN_ADVANCE_M};

/// The `prebound` scenario with the `--set` overrides `set`, its rope staged taut (Bonnie is
/// robot 0, Clyde robot 1).
fn staged(set: &[String]) -> robots::Rig {
    let sc = load(built_in("prebound").expect("built-in"), set).expect("scenario loads");
    let mut rig = sc.build_rig().expect("scene builds");
    let st = tasks::stage_tension(&mut rig, [0, 1], 0.15, 30.0, &mut |_| {}).expect("steps");
    assert!(st.success, "staging failed: {st:?}");
    rig
}

#[test]
#[ignore = "tier 2: staging and two ratchet iterations"]
fn ratchet_advances_the_group_towards_the_active_robot() {
    let mut rig = staged(&[]);
    let p = RatchetParams {
        iterations: 2,
        ..Default::default()
    };
    let res = tasks::ratchet(&mut rig, 1, 0, p, 240.0, &mut |_| {}).expect("steps");
    for r in &res {
        eprintln!(
            "ratchet: success {} in {:.1} s, moved [{:.3}, {:.3}] m, turned {:.1}°",
            r.success, r.duration_s, r.displacement_m[0], r.displacement_m[1], r.rotation_deg
        );
    }
    // The group turns as it translates, as the paper says (the eprintln above shows it).
    assert_eq!(res.len(), 2);
    for r in &res {
        assert!(r.displacement_m[0] > 0.0, "did not advance: {r:?}");
        assert_eq!(r.enclosed, Some(true), "a box left the loop: {r:?}");
    }
    assert!(res[0].success, "{:?}", res[0]);
    assert!(res.iter().map(|r| r.displacement_m[0]).sum::<f64>() >= 2.0 * RATCHET_MIN_ADVANCE_M);
    // The protocol’s signals, as the paper has them, each noticed.
    let log = &rig.log;
    assert!(log.matching("tug noticed").count() >= 2);
    assert!(log.matching("stop signal noticed").count() >= 4);
    assert_eq!(
        log.matching("rope length measured").count(),
        2,
        "one per robot"
    );
}

#[test]
#[ignore = "tier 2: staging and two floss strokes"]
fn flossing_turns_the_group_back_and_forth() {
    let mut rig = staged(&[]);
    let p = control::floss::FlossParams {
        strokes: 2,
        ..Default::default()
    };
    let res = tasks::floss(&mut rig, 1, 0, p, 80.0, &mut |_| {}).expect("steps");
    for r in &res {
        eprintln!(
            "floss: success {} in {:.1} s, turned {:.1}°, moved [{:.3}, {:.3}] m",
            r.success, r.duration_s, r.rotation_deg, r.displacement_m[0], r.displacement_m[1]
        );
    }
    assert_eq!(res.len(), 2);
    assert!(res[0].rotation_deg.abs() >= tasks::FLOSS_MIN_TURN_DEG);
    assert!(res[1].rotation_deg.abs() >= tasks::FLOSS_MIN_TURN_DEG);
    assert!(
        res[0].rotation_deg.signum() != res[1].rotation_deg.signum(),
        "the strokes turned the same way"
    );
    assert!(res.iter().all(|r| r.success));
}

/// The paper: with a low battery the passive robot's signal is missed. At 45 % Bonnie's
/// tugs, the signal that starts Clyde's tow, no longer pull through the wrap to him: he
/// never notices one, she tugs again every 8.1 s, and the iteration fails. At 50 % a later
/// tug reaches him, and it is her stop signal that is missed: he tows on to the plan's
/// timeout (`cordon run prebound --plan stage,ratchet:1 --set robot.1.battery=0.5`); at
/// 60 % and above he notices both.
#[test]
#[ignore = "tier 2: staging and a ratchet iteration run to its 120 s timeout"]
fn a_low_battery_passive_robots_signal_is_missed() {
    let mut rig = staged(&["robot.1.battery=0.45".into()]);
    let p = RatchetParams {
        iterations: 1,
        ..Default::default()
    };
    let res = tasks::ratchet(&mut rig, 1, 0, p, 120.0, &mut |_| {}).expect("steps");
    let log = &rig.log.events;
    let count = |robot: &str, what: &str| {
        log.iter()
            .filter(|e| e.robot == robot && e.what.starts_with(what))
            .count()
    };
    assert_eq!(count("Bonnie", "tug sent"), 1, "Bonnie's first tug");
    assert!(count("Bonnie", "not towed: tug again") >= 3, "{log:?}");
    assert_eq!(count("Clyde", "tug noticed"), 0, "Clyde noticed a weak tug");
    assert_eq!(res.len(), 1);
    eprintln!("low battery: {:?}", res[0].failure);
    assert!(!res[0].success);
    let failure = res[0].failure.as_deref().unwrap_or("");
    assert!(failure.starts_with("tug missed"), "{failure}");
}

/// Records every observation and command of the controller it wraps.
struct Recorder<C> {
    inner: C,
    trace: Vec<(Observation, Command)>,
}

impl<C: Controller> Controller for Recorder<C> {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let c = self.inner.step(obs, ev);
        self.trace.push((obs.clone(), c));
        c
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        self.inner.done()
    }
}

#[test]
#[ignore = "tier 2: staging and 40 s of ratcheting, recorded"]
fn a_controller_sees_only_its_observations() {
    // Clyde's active ratchet controller in the pre-bound world, recorded for 40 s.
    let mut rig = staged(&[]);
    let p = RatchetParams::default();
    let mut clyde = Recorder {
        inner: RatchetActive::new(p),
        trace: vec![],
    };
    let mut bonnie = control::ratchet::RatchetPassive::new(p);
    let first_event = rig.log.events.len();
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut bonnie), Some(&mut clyde)];
        rig.run(&mut slots, 40.0, &mut |_| {}).expect("steps");
    }
    assert!(clyde.trace.len() > 400, "{}", clyde.trace.len());
    let moved = clyde.trace.iter().any(|(_, c)| c.forward.target() != 0.0);
    assert!(moved, "the recording never left the first state");
    // A different world: no boxes, no partner, only a fixed script of observations (the
    // recording). A fresh controller given the same observations commands the same, bit for
    // bit, and logs the same events: nothing else reaches it.
    let mut fresh = RatchetActive::new(p);
    let mut log = EventLog::new();
    for (obs, cmd) in &clyde.trace {
        let c = fresh.step(obs, &mut log.sink("Clyde", obs.time_s));
        assert_eq!(c, *cmd, "at t = {}", obs.time_s);
    }
    let original: Vec<_> = rig.log.events[first_event..]
        .iter()
        .filter(|e| e.robot == "Clyde")
        .map(|e| (e.time_s, e.what.clone()))
        .collect();
    let replayed: Vec<_> = log
        .events
        .iter()
        .map(|e| (e.time_s, e.what.clone()))
        .collect();
    assert_eq!(original, replayed);
    // And the world under it can be swapped: the same controller state machine driven in a
    // two-robot world with no boxes still reads only observations (it compiles against
    // `control`, which has no physics in scope) and runs there.
    let mut other = robots::testing::two_b14_on_a_rope(2.0, 0.05, [1.0, 1.0], 3);
    let mut c2 = RatchetActive::new(p);
    let mut b2 = control::ratchet::RatchetPassive::new(p);
    {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![Some(&mut b2), Some(&mut c2)];
        other.run(&mut slots, 10.0, &mut |_| {}).expect("steps");
    }
    assert!(other.log.matching("tug noticed").count() == 1);
}

/// With a frictionless rope the paper expects no advance: the rope slides round the group
/// instead of gripping it. Three iterations at μ = 0 and at the scene's μ = 0.3, side by side.
/// At μ = 0 every iteration fails for the paper's reason, the group not advancing
/// ([`RATCHET_MIN_ADVANCE_M`]): seed 1 measures +0.014, −0.069 and −0.059 m. At μ = 0.3 each
/// iteration advances it 0.10 m or more (0.529, 0.203 and 0.333 m along x, turning it
/// 103-161° each); under the strict rules the third is still a failure, of its handshake
/// (`premature stop (the approach's end)`: Bonnie takes her strand drawing taut for
/// Clyde's dig-in), which is the protocols' to fix, not this contrast's.
#[test]
#[ignore = "tier 2: two stagings and six ratchet iterations"]
fn without_rope_friction_ratcheting_no_longer_advances() {
    let run = |rope_friction: f64| {
        let mut rig = staged(&[format!("rope.friction={rope_friction}")]);
        let p = RatchetParams {
            iterations: 3,
            ..Default::default()
        };
        tasks::ratchet(&mut rig, 1, 0, p, 360.0, &mut |_| {}).expect("steps")
    };
    let frictionless = run(0.0);
    let gripping = run(0.3);
    for (mu, res) in [(0.0, &frictionless), (0.3, &gripping)] {
        for r in res {
            eprintln!(
                "μ = {mu}: success {} ({:?}) moved [{:.3}, {:.3}] m, turned {:.1}°",
                r.success, r.failure, r.displacement_m[0], r.displacement_m[1], r.rotation_deg
            );
        }
    }
    assert_eq!(frictionless.len(), 3, "an iteration timed out");
    for r in &frictionless {
        assert!(!r.success, "advanced without friction: {r:?}");
        let failure = r.failure.as_deref().unwrap_or("");
        assert!(failure.starts_with("advanced"), "{failure}");
    }
    assert_eq!(gripping.len(), 3);
    for r in &gripping {
        assert!(
            r.advance_m.unwrap() >= RATCHET_MIN_ADVANCE_M,
            "did not advance with friction: {r:?}"
        );
    }
    let along = |res: &[tasks::TaskResult]| res.iter().map(|r| r.displacement_m[0]).sum::<f64>();
    assert!(
        along(&frictionless) < 0.1 * along(&gripping),
        "{} m without friction against {} m with",
        along(&frictionless),
        along(&gripping)
    );
}
