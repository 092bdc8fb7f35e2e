//! Skills run on a rig, and their success in strict terms: what the robots' own event logs
//! say of the handshake, and what the world measured (never a controller's view).
//!
//! - **Ratchet iteration**: its handshake in step — the active robot noticed the passive
//!   robot's stop signal within the passive robot's dig-in (`signal_hold_s`) and not before
//!   it was sent, the passive robot noticed the active robot's stop signal within its dig-in
//!   (`dig_in_s`) and not before, and no phase timed out — the group's centre advanced by at
//!   least [`RATCHET_MIN_ADVANCE_M`] along the intended direction (from the passive robot
//!   towards the active one), and every box still inside the rope's loop at its end.
//! - **Floss stroke**: its handshake in step (the active robot noticed the passive robot's
//!   stop signal within its dig-in, not before it was sent, no timeout), the group turned by
//!   at least [`FLOSS_MIN_TURN_DEG`] with the sign opposite to the previous stroke's (the
//!   first stroke: either), every box still in the loop.
//! - **Binding**: every box enclosed by the loop, Ben at least [`BEN_CLEARANCE_M`] clear of
//!   the group's path to Clyde (the group's hull swept towards Clyde as far as Clyde), every
//!   robot's part finished, and no robot timed out.
//!
//! A failed task's [`TaskResult::failure`] says why, in the first failed rule's words
//! ([`ratchet_failure`], [`floss_failure`] and the binding's rules list them), and its
//! [`TaskResult::failure_kind`] names the rule without the numbers ([`FailureKind`]).

use crate::rig::{Rig, RunEnd};
use control::bind::{
    BenBind, BenParams, BenState, BonnieBind, BonnieParams, BonnieState, Calibrate,
    CalibrateParams, ClydeBind, ClydeParams, ClydeState,
};
use control::floss::{FlossParams, Flosser};
use control::ratchet::{RatchetActive, RatchetParams, RatchetPassive};
use control::{Controller, Event, Tensioner};
use physics::{DVec2, StepError};
use serde::Serialize;

/// Least advance of the group's centre per ratchet iteration for success, m.
pub const RATCHET_MIN_ADVANCE_M: f64 = 0.10;
/// Least turn of the group per floss stroke for success, degrees.
pub const FLOSS_MIN_TURN_DEG: f64 = 10.0;
/// Least gap between Ben's body and the group's path to Clyde after binding, m.
pub const BEN_CLEARANCE_M: f64 = 0.05;
/// Slack on a handshake's window for the control period in which a signal lands, s.
const WINDOW_SLACK_S: f64 = 1e-6;

/// Which rule a failed task broke: [`TaskResult::failure`] without its numbers, serialised
/// as a stable snake_case string (`"stop_signal_missed"`), so that failures can be counted
/// by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// A stop signal not noticed within the sender's dig-in, or never.
    StopSignalMissed,
    /// A stop noticed before the partner sent it.
    PrematureStop,
    /// The active robot never noticed the passive robot's tug, and the plan's time ran out.
    TugMissed,
    /// A phase or the plan timed out (`"timeout in <phase>"`).
    Timeout,
    /// A ratchet iteration advanced the group less than [`RATCHET_MIN_ADVANCE_M`].
    ShortAdvance,
    /// A floss stroke turned the group less than [`FLOSS_MIN_TURN_DEG`].
    ShortTurn,
    /// A floss stroke turned the group the same way as the stroke before.
    SameWayTurn,
    /// A box left the loop during a ratchet iteration or floss stroke.
    BoxLeftLoop,
    /// Binding or staging ended with a box outside the loop.
    BoxNotEnclosed,
    /// The rope does not cross itself: there is no loop.
    NoLoop,
    /// Ben ended binding in the group's path.
    BenInTheWay,
    /// Ben's scanner and rope detector showed no corner touched by the rope.
    NoCornerSeen,
    /// Ben crept to his corner and touched no rope.
    NoRopeAtCorner,
    /// A reason this classifier does not know (a bug: every reason this module writes has
    /// a kind).
    Other,
}

impl FailureKind {
    /// The kind of a [`TaskResult::failure`] text written by this module.
    pub fn of(failure: &str) -> FailureKind {
        let f = failure;
        if f.starts_with("stop signal missed") {
            FailureKind::StopSignalMissed
        } else if f.starts_with("premature stop") {
            FailureKind::PrematureStop
        } else if f.starts_with("tug missed") {
            FailureKind::TugMissed
        } else if f.starts_with("timeout in") {
            FailureKind::Timeout
        } else if f.starts_with("advanced ") {
            FailureKind::ShortAdvance
        } else if f.starts_with("turned ") && f.contains("less than") {
            FailureKind::ShortTurn
        } else if f.starts_with("turned ") && f.contains("the same way") {
            FailureKind::SameWayTurn
        } else if f.starts_with("box ") && f.ends_with("left the loop") {
            FailureKind::BoxLeftLoop
        } else if f.starts_with("box ")
            && (f.ends_with("is not in the loop") || f.ends_with("is outside the loop"))
        {
            FailureKind::BoxNotEnclosed
        } else if f == "the rope has no loop" {
            FailureKind::NoLoop
        } else if f.contains("is in the group's way") {
            FailureKind::BenInTheWay
        } else if f.contains("sees no corner touched by the rope") {
            FailureKind::NoCornerSeen
        } else if f.contains("found no rope at the corner") {
            FailureKind::NoRopeAtCorner
        } else {
            FailureKind::Other
        }
    }

    /// The snake_case name, as serialised.
    pub fn as_str(self) -> &'static str {
        match self {
            FailureKind::StopSignalMissed => "stop_signal_missed",
            FailureKind::PrematureStop => "premature_stop",
            FailureKind::TugMissed => "tug_missed",
            FailureKind::Timeout => "timeout",
            FailureKind::ShortAdvance => "short_advance",
            FailureKind::ShortTurn => "short_turn",
            FailureKind::SameWayTurn => "same_way_turn",
            FailureKind::BoxLeftLoop => "box_left_loop",
            FailureKind::BoxNotEnclosed => "box_not_enclosed",
            FailureKind::NoLoop => "no_loop",
            FailureKind::BenInTheWay => "ben_in_the_way",
            FailureKind::NoCornerSeen => "no_corner_seen",
            FailureKind::NoRopeAtCorner => "no_rope_at_corner",
            FailureKind::Other => "other",
        }
    }
}

/// One task of a plan (a ratchet iteration, a floss stroke, a binding) and how it went.
#[derive(Debug, Clone, Serialize)]
pub struct TaskResult {
    /// `ratchet`, `floss`, `bind` or `stage`.
    pub skill: String,
    /// Whether it met its success definition.
    pub success: bool,
    /// Why it failed, in the first failed rule's words (`"stop signal missed"`, `"premature
    /// stop"`, `"timeout in tow"`, `"box 2 left the loop"`, ...); null when it succeeded.
    pub failure: Option<String>,
    /// The rule `failure` names, without its numbers; null when it succeeded.
    pub failure_kind: Option<FailureKind>,
    /// Binding: how far the corner Ben sensed lies from the corner the true rope touches
    /// first from Bonnie's end, m (a judge's figure, never a controller's); null for the
    /// other skills, or when either corner is missing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub perception_error_m: Option<f64>,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Wall time it took, s.
    pub wall_seconds: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// The group's centre displacement [dx, dy], m.
    pub displacement_m: [f64; 2],
    /// The group's turn (mean of the boxes' heading changes), degrees.
    pub rotation_deg: f64,
    /// Ratchet: the group's advance along the intended direction (passive → active robot),
    /// m; null for the other skills.
    pub advance_m: Option<f64>,
    /// Whether every box was inside the rope's loop at the end (null: no loop).
    pub enclosed: Option<bool>,
    /// Events of the task.
    pub events: Vec<Event>,
}

struct Snap {
    wall: std::time::Instant,
    t: f64,
    c: DVec2,
    a: f64,
    ev: usize,
}

fn snap(rig: &Rig) -> Snap {
    let (c, a) = rig.group_pose();
    Snap {
        wall: std::time::Instant::now(),
        t: rig.world.time(),
        c,
        a,
        ev: rig.log.events.len(),
    }
}

/// What a task's judge sees: the group's motion, the loop, the task's events.
struct Outcome<'a> {
    d: DVec2,
    rot_deg: f64,
    outside: Option<Vec<usize>>,
    events: &'a [Event],
}

fn result(
    rig: &Rig,
    skill: &str,
    from: &Snap,
    advance_dir: Option<DVec2>,
    judge: impl Fn(&Outcome) -> Option<String>,
) -> TaskResult {
    let to = snap(rig);
    let d = to.c - from.c;
    let rot = (to.a - from.a).to_degrees();
    let outside = rig.boxes_outside_loop();
    let events = &rig.log.events[from.ev..];
    let failure = judge(&Outcome {
        d,
        rot_deg: rot,
        outside: outside.clone(),
        events,
    });
    let wall = from.wall.elapsed().as_secs_f64();
    TaskResult {
        wall_seconds: wall,
        real_time_factor: if wall > 0.0 {
            (to.t - from.t) / wall
        } else {
            0.0
        },
        skill: skill.to_string(),
        success: failure.is_none(),
        failure_kind: failure.as_deref().map(FailureKind::of),
        failure,
        perception_error_m: None,
        duration_s: to.t - from.t,
        displacement_m: [d.x, d.y],
        rotation_deg: rot,
        advance_m: advance_dir.map(|u| d.dot(u)),
        enclosed: outside.map(|o| o.is_empty()),
        events: events.to_vec(),
    }
}

/// The loop rule: `None` when every box is in the loop, else `"box K left the loop"` (the
/// first, numbered from 1) or `"the rope has no loop"`.
fn loop_failure(outside: &Option<Vec<usize>>, verb: &str) -> Option<String> {
    match outside {
        None => Some("the rope has no loop".to_string()),
        Some(o) => o.first().map(|k| format!("box {} {verb}", k + 1)),
    }
}

/// The phase a controller's timeout event names: `"timeout: approach"` → `approach`,
/// `"timeout: no stop signal while towing"` → `tow`, `"... while pulling"` → `pull`.
fn timeout_phase(what: &str) -> Option<String> {
    let rest = what.strip_prefix("timeout: ")?;
    Some(
        match rest {
            r if r.contains("while towing") => "tow",
            r if r.contains("while pulling") => "pull",
            r => r,
        }
        .to_string(),
    )
}

/// First event of `robot` whose text starts with `prefix`, at or after `after_s`.
fn first_event<'a>(
    events: &'a [Event],
    robot: &str,
    prefix: &str,
    after_s: f64,
) -> Option<&'a Event> {
    events
        .iter()
        .find(|e| e.robot == robot && e.what.starts_with(prefix) && e.time_s >= after_s)
}

/// One stop-signal handshake, read from the event log: `sender` sent it (its first `"stop
/// signal sent"` at or after `after_s`) and held it `hold_s` s; `receiver` must notice it
/// (its first `"stop signal noticed"` at or after `after_s`) neither before it was sent
/// (`"premature stop"`) nor after the hold ended or never (`"stop signal missed"`). Returns
/// the sending time when in step.
pub fn stop_handshake(
    events: &[Event],
    sender: &str,
    receiver: &str,
    hold_s: f64,
    after_s: f64,
) -> Result<f64, String> {
    let sent = first_event(events, sender, "stop signal sent", after_s).map(|e| e.time_s);
    let noticed = first_event(events, receiver, "stop signal noticed", after_s).map(|e| e.time_s);
    match (sent, noticed) {
        (_, None) => Err("stop signal missed".to_string()),
        (None, Some(_)) => Err("premature stop".to_string()),
        (Some(s), Some(n)) if n + WINDOW_SLACK_S < s => Err("premature stop".to_string()),
        (Some(s), Some(n)) if n > s + hold_s + WINDOW_SLACK_S => {
            Err("stop signal missed".to_string())
        }
        (Some(s), Some(_)) => Ok(s),
    }
}

/// The first timeout either robot logged in `events`: `"timeout in <phase>"`.
fn timeout_failure(events: &[Event], robots: &[&str]) -> Option<String> {
    events
        .iter()
        .filter(|e| robots.contains(&e.robot.as_str()))
        .find_map(|e| timeout_phase(&e.what))
        .map(|phase| format!("timeout in {phase}"))
}

/// The handshake rules of one ratchet iteration, from its events: the passive robot's stop
/// signal noticed by the active one within `p.signal_hold_s`, then the active robot's
/// (sent at the end of its approach) noticed by the passive one within `p.dig_in_s`, no
/// phase timed out. `None` when in step; else `"stop signal missed"`, `"premature stop"`,
/// `"timeout in <phase>"` (`tow`, `towed`, `approach`, `pull`).
pub fn ratchet_failure(
    events: &[Event],
    active: &str,
    passive: &str,
    p: &RatchetParams,
) -> Option<String> {
    let start = f64::NEG_INFINITY;
    // Towing: the passive robot's dig-in stops the active robot's tow.
    let sent = match stop_handshake(events, passive, active, p.signal_hold_s, start) {
        Ok(s) => s,
        Err(e) => return Some(format!("{e} (the tow's end)")),
    };
    // The approach: the active robot's dig-in stops the passive robot's pull. The passive
    // robot's notice counts from its own stop signal on (a notice before it belongs to the
    // previous iteration).
    let back = events
        .iter()
        .find(|e| e.robot == active && e.what.starts_with("stop signal sent") && e.time_s >= sent)
        .map(|e| e.time_s);
    match back {
        None => return Some("timeout in approach".to_string()),
        Some(_) => {
            if let Err(e) = stop_handshake(events, active, passive, p.dig_in_s, sent) {
                return Some(format!("{e} (the approach's end)"));
            }
        }
    }
    timeout_failure(events, &[active, passive])
}

/// The handshake rules of one floss stroke, from its events: the passive robot's stop
/// signal (after its stroke's tow) noticed by the active one within `p.dig_in_s`, nothing
/// timed out. `None` when in step; else `"stop signal missed"`, `"premature stop"`,
/// `"timeout in <phase>"` (`retension`, `towed`, `pull`).
pub fn floss_failure(
    events: &[Event],
    active: &str,
    passive: &str,
    p: &FlossParams,
) -> Option<String> {
    if let Err(e) = stop_handshake(events, passive, active, p.dig_in_s, f64::NEG_INFINITY) {
        return Some(e);
    }
    timeout_failure(events, &[active, passive])
}

/// Staging: both ends' robots back away at 0.1 m/s with `power` until the rope is taut and
/// holds them (at most `max_s` s). Not a skill of the paper; it sets up "the rope at
/// moderately high tension".
pub fn stage_tension(
    rig: &mut Rig,
    robots: [usize; 2],
    power: f64,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<TaskResult, StepError> {
    let from = snap(rig);
    let mut a = Tensioner::new(0.1, power, 3.0);
    let mut b = Tensioner::new(0.1, power, 3.0);
    let mut slots: Vec<Option<&mut dyn Controller>> = (0..rig.robots.len()).map(|_| None).collect();
    slots[robots[0]] = Some(&mut a);
    slots[robots[1]] = Some(&mut b);
    let end = rig.run(&mut slots, max_s, frame)?;
    Ok(result(rig, "stage", &from, None, |o| {
        if end != RunEnd::Done {
            return Some("timeout in staging".to_string());
        }
        loop_failure(&o.outside, "is outside the loop")
    }))
}

/// Ratchets the group towards `active` (robot index) with `passive` on the far side, for
/// `p.iterations` iterations; one [`TaskResult`] per iteration (an iteration ends when the
/// active robot finishes digging in). `max_s` bounds the whole run, s.
pub fn ratchet(
    rig: &mut Rig,
    active: usize,
    passive: usize,
    p: RatchetParams,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<Vec<TaskResult>, StepError> {
    let s = rig.world.state();
    let dir = (s.body_position[rig.robots[active].body.index()]
        - s.body_position[rig.robots[passive].body.index()])
    .normalize_or_zero();
    let mut a = RatchetActive::new(p);
    let mut b = RatchetPassive::new(p);
    let mut out = Vec::new();
    let t_end = rig.world.time() + max_s;
    let mut from = snap(rig);
    while out.len() < p.iterations && rig.world.time() < t_end {
        let done_before = a.iterations_done();
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        let mut watch = IterationWatch {
            inner: &mut a,
            stop_after: done_before + 1,
        };
        slots[active] = Some(&mut watch);
        let mut follow = Follower { inner: &mut b };
        slots[passive] = Some(&mut follow);
        let end = rig.run(&mut slots, t_end - rig.world.time(), frame)?;
        drop(slots);
        let timed_out = end == RunEnd::TimedOut && a.iterations_done() == done_before;
        let (an, pn) = (&rig.robots[active].name, &rig.robots[passive].name);
        out.push(result(rig, "ratchet", &from, Some(dir), |o| {
            if timed_out {
                // A start signal the active robot never noticed is the reason it waited.
                let tugged = o
                    .events
                    .iter()
                    .any(|e| &e.robot == an && e.what.starts_with("tug noticed"));
                return Some(format!(
                    "{}timeout in ratchet (the plan's {max_s:.0} s; the active robot {})",
                    if tugged { "" } else { "tug missed: " },
                    rig.robots[active].state
                ));
            }
            if let Some(f) = ratchet_failure(o.events, an, pn, &p) {
                return Some(f);
            }
            let adv = o.d.dot(dir);
            if adv < RATCHET_MIN_ADVANCE_M {
                return Some(format!(
                    "advanced {adv:.3} m, less than {RATCHET_MIN_ADVANCE_M} m"
                ));
            }
            loop_failure(&o.outside, "left the loop")
        }));
        from = snap(rig);
        if timed_out {
            break;
        }
    }
    Ok(out)
}

/// Wraps a controller so that it never keeps [`Rig::run`] going on its own account.
struct Follower<'a> {
    inner: &'a mut dyn Controller,
}

impl Controller for Follower<'_> {
    fn step(
        &mut self,
        obs: &control::Observation,
        ev: &mut control::EventSink<'_>,
    ) -> control::Command {
        self.inner.step(obs, ev)
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        true
    }
}

/// Wraps the active ratchet robot so that [`Rig::run`] returns after each iteration.
struct IterationWatch<'a> {
    inner: &'a mut RatchetActive,
    stop_after: usize,
}

impl Controller for IterationWatch<'_> {
    fn step(
        &mut self,
        obs: &control::Observation,
        ev: &mut control::EventSink<'_>,
    ) -> control::Command {
        self.inner.step(obs, ev)
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        self.inner.iterations_done() >= self.stop_after
    }
}

/// Flosses the group: `first_active` pulls first, `first_passive` tugs to start it; one
/// [`TaskResult`] per stroke (a stroke ends when its active robot notices the stop signal).
pub fn floss(
    rig: &mut Rig,
    first_active: usize,
    first_passive: usize,
    p: FlossParams,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<Vec<TaskResult>, StepError> {
    let mut a = Flosser::new(p, true);
    let mut b = Flosser::new(p, false);
    let mut out: Vec<TaskResult> = Vec::new();
    let t_end = rig.world.time() + max_s;
    let mut from = snap(rig);
    let mut prev_sign = 0.0;
    for stroke in 0..p.strokes {
        // The stroke's active robot counts it when it notices the stop signal.
        let (act, pas) = if stroke % 2 == 0 {
            (first_active, first_passive)
        } else {
            (first_passive, first_active)
        };
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        let (fa, fb): (&mut Flosser, &mut Flosser) = (&mut a, &mut b);
        let (watch_a, watch_b) = if act == first_active {
            (Some(stroke / 2 + 1), None)
        } else {
            (None, Some(stroke / 2 + 1))
        };
        let mut wa = StrokeWatch {
            inner: fa,
            noticed_target: watch_a,
        };
        let mut wb = StrokeWatch {
            inner: fb,
            noticed_target: watch_b,
        };
        slots[first_active] = Some(&mut wa);
        slots[first_passive] = Some(&mut wb);
        let end = rig.run(&mut slots, (t_end - rig.world.time()).max(0.0), frame)?;
        drop(slots);
        let timed_out = end == RunEnd::TimedOut;
        let ps = prev_sign;
        let (an, pn) = (&rig.robots[act].name, &rig.robots[pas].name);
        let r = result(rig, "floss", &from, None, |o| {
            if let Some(f) = floss_failure(o.events, an, pn, &p) {
                return Some(f);
            }
            if timed_out {
                return Some(format!("timeout in floss (the plan's {max_s:.0} s)"));
            }
            if o.rot_deg.abs() < FLOSS_MIN_TURN_DEG {
                return Some(format!(
                    "turned {:.1}°, less than {FLOSS_MIN_TURN_DEG}°",
                    o.rot_deg
                ));
            }
            if o.rot_deg.signum() == ps {
                return Some(format!(
                    "turned {:.1}°, the same way as the stroke before",
                    o.rot_deg
                ));
            }
            loop_failure(&o.outside, "left the loop")
        });
        prev_sign = r.rotation_deg.signum();
        out.push(r);
        from = snap(rig);
        if timed_out {
            break;
        }
    }
    // Let the last passive finish digging in.
    let mut slots: Vec<Option<&mut dyn Controller>> = (0..rig.robots.len()).map(|_| None).collect();
    slots[first_active] = Some(&mut a);
    slots[first_passive] = Some(&mut b);
    rig.run(&mut slots, 5.0, frame)?;
    Ok(out)
}

/// Wraps a flosser so that [`Rig::run`] returns when it has noticed its `noticed_target`-th
/// stop signal (`None`: never on its own account).
struct StrokeWatch<'a> {
    inner: &'a mut Flosser,
    noticed_target: Option<usize>,
}

impl Controller for StrokeWatch<'_> {
    fn step(
        &mut self,
        obs: &control::Observation,
        ev: &mut control::EventSink<'_>,
    ) -> control::Command {
        self.inner.step(obs, ev)
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        match self.noticed_target {
            Some(k) => self.inner.signals_noticed() >= k,
            None => true,
        }
    }
}

/// Numbers of binding: each robot's, and when Bonnie and Ben wake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BindParams {
    /// Clyde's.
    pub clyde: ClydeParams,
    /// Bonnie's.
    pub bonnie: BonnieParams,
    /// Ben's (the approach point and heading are filled in when he wakes).
    pub ben: BenParams,
    /// When Bonnie and Ben wake, s after binding starts (the paper's timing delay: Clyde's
    /// calibration and first arc are over by then).
    pub wake_s: f64,
    /// How far from the corner, along its outward bisector, Ben's front stops before
    /// creeping, m.
    pub approach_m: f64,
    /// The plan's limit on the whole binding, s.
    pub max_s: f64,
}

/// What binding's timing is derived from: the distances of the robots from the group at the
/// start, from the scene (never handed to a controller as such: only the timeouts and
/// delays derived from them are).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BindScene {
    /// Clyde's centre to the group's centre, m: the radius of his first arc, at most.
    pub clyde_radius_m: f64,
    /// Bonnie's centre to the group's centre, m: the radius of her move round, at most.
    pub bonnie_radius_m: f64,
    /// Ben's centre to the group's centre, m.
    pub ben_distance_m: f64,
}

impl BindScene {
    /// A scene with every robot at the group's centre: the timing of a scenario that has no
    /// boxes or not the three robots, where binding has nothing to do.
    pub const EMPTY: BindScene = BindScene {
        clyde_radius_m: 0.0,
        bonnie_radius_m: 0.0,
        ben_distance_m: 0.0,
    };
}

/// The longest Clyde's calibration takes at full battery, s: the quarter turn and back
/// (2 × 3.1 s at 0.5 rad/s), the slackening and back (2 × 3 s), 24 power levels of 1 s up
/// to the steering's breakaway at 23.75 %, settling; 40.4 s measured on `paper`.
pub const CALIBRATION_S: f64 = 45.0;

/// Each derived duration over its estimate (the arcs' radii shrink as the rope wraps the
/// group, so an estimate from the starting radius is already long).
pub const TIMING_MARGIN: f64 = 1.1;

impl BindParams {
    /// Binding's numbers for a scene: the defaults, with every delay and timeout derived
    /// from the robots' distances and speeds instead of fixed for `paper`:
    ///
    /// - Bonnie and Ben wake (`wake_s`) when Clyde's calibration ([`CALIBRATION_S`]) and
    ///   his 180° arc of radius at most `clyde_radius_m` at his arc speed are over, ×
    ///   [`TIMING_MARGIN`];
    /// - Clyde's arcs time out at twice the first arc's estimate;
    /// - Clyde waits for Bonnie's slack until `wake_s` plus Ben's budget: two legs of his
    ///   distance at his speed (there and to the approach point), four quarter turns at
    ///   0.5 rad/s, his longest creep, pause and press (10 s), then Bonnie's two slack moves
    ///   and her pause, × [`TIMING_MARGIN`];
    /// - Bonnie's move round (135° of radius at most `bonnie_radius_m`) times out at twice
    ///   its estimate;
    /// - the whole binding (`max_s`) is the sum of the phases' limits.
    pub fn for_scene(scene: &BindScene) -> BindParams {
        let (clyde, bonnie, ben) = (
            ClydeParams::default(),
            BonnieParams::default(),
            BenParams::default(),
        );
        let arc_s = std::f64::consts::PI * scene.clyde_radius_m / clyde.arc_speed_mps;
        let wake_s = TIMING_MARGIN * (CALIBRATION_S + arc_s);
        let ben_s = 2.0 * scene.ben_distance_m / ben.speed_mps
            + 4.0 * std::f64::consts::FRAC_PI_2 / 0.5
            + ben.creep_max_m / ben.creep_speed_mps
            + ben.pause_s
            + 10.0
            + (bonnie.slack1_m + bonnie.slack2_m) / bonnie.slack_speed_mps
            + bonnie.slack_pause_s;
        let cross_by_s = wake_s + TIMING_MARGIN * ben_s;
        let move_round_s = bonnie.circle_rad * scene.bonnie_radius_m / bonnie.circle_speed_mps;
        let circle_timeout_s = 2.0 * move_round_s;
        let arc_timeout_s = 2.0 * arc_s;
        // The crossing ends under Bonnie's retension, after her wait; then her move round
        // and her final turns (each at most its own timeout, about 20 s) and the ease.
        let max_s = cross_by_s + bonnie.cross_wait_s + arc_timeout_s + circle_timeout_s + 60.0;
        BindParams {
            clyde: ClydeParams {
                cross_by_s,
                arc_timeout_s,
                ..clyde
            },
            bonnie: BonnieParams {
                circle_timeout_s,
                ..bonnie
            },
            ben,
            wake_s,
            approach_m: 0.3,
            max_s,
        }
    }
}

/// The corner Ben goes for, "the corner of the box nearest to both the rope and to
/// Bonnie": walking the rope from Bonnie's end (the rope's start), the first node within
/// `CORNER_TOUCH_M` of a box corner names it. Returns the corner and the unit diagonal of
/// its box pointing out through it; `None` when the rope touches no corner.
pub fn ben_corner(rig: &Rig) -> Option<(DVec2, DVec2)> {
    const CORNER_TOUCH_M: f64 = 0.05;
    let rope = rig.rope?;
    let s = rig.world.state();
    let corners: Vec<(DVec2, DVec2)> = rig
        .boxes
        .iter()
        .flat_map(|&b| {
            let centre = s.body_position[b.index()];
            crate::metrics::body_corners(&rig.world, b)
                .into_iter()
                .map(move |c| (c, (c - centre).normalize_or_zero()))
        })
        .collect();
    rig.world.rope_nodes(rope).iter().find_map(|n| {
        corners
            .iter()
            .filter(|(c, _)| c.distance(*n) < CORNER_TOUCH_M)
            .min_by(|a, b| a.0.distance(*n).total_cmp(&b.0.distance(*n)))
            .copied()
    })
}

/// Binding (paper Figure 1) with robots `bonnie`, `clyde`, `ben` (rig indices). Clyde
/// starts alone; at `p.wake_s` Bonnie and Ben wake (the paper's timing delay), Bonnie
/// turning to the box nearest her in her scan, Ben going for the corner his scan and rope
/// detector show (`control::perception`; the perception the paper does not detail).
/// [`ben_corner`] is the truth his corner is judged against
/// ([`TaskResult::perception_error_m`]). Succeeds when the rope crosses itself and the loop so formed
/// encloses every box, every robot's part finished, within `max_s` s.
pub fn bind(
    rig: &mut Rig,
    [bonnie, clyde, ben]: [usize; 3],
    p: BindParams,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<TaskResult, StepError> {
    let from = snap(rig);
    let t_end = rig.world.time() + max_s;
    let mut c = ClydeBind::new(ClydeParams {
        partner_marker: crate::rig::marker_code(bonnie),
        ..p.clyde
    });
    // Bonnie calibrates her own rotational compliance (clockwise) while Clyde does: the
    // paper does not say where her power for the move round comes from. The rope is slack
    // at the start, so she needs neither to face Clyde nor to slacken it.
    let mut bonnie_cal = Calibrate::new(CalibrateParams {
        face_turn_rad: 0.0,
        slacken_m: 0.0,
        sign: -1.0,
        ..CalibrateParams::default()
    });
    {
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        slots[clyde] = Some(&mut c);
        slots[bonnie] = Some(&mut bonnie_cal);
        rig.run(&mut slots, p.wake_s.min(max_s), frame)?;
    }
    // What Ben's perception will be judged against: the corner the true rope touches first
    // from Bonnie's end (never handed to a controller), and his odometry frame now.
    let truth = ben_corner(rig);
    let odo_frame = {
        let r = &rig.robots[ben];
        let s = rig.world.state();
        (
            r.sensors.odometry(),
            s.body_position[r.body.index()],
            s.body_angle[r.body.index()],
        )
    };
    // Bonnie finds the box nearest her with her scanner, Ben his corner with his scanner
    // and rope detector (`control::perception`), each on waking.
    let mut bo = BonnieBind::new(BonnieParams {
        circle_bias: bonnie_cal.power().unwrap_or(p.bonnie.circle_bias),
        helper_marker: crate::rig::marker_code(ben),
        ..p.bonnie
    });
    let mut be = BenBind::new(BenParams {
        partner_marker: crate::rig::marker_code(bonnie),
        approach_m: p.approach_m,
        half_length_m: rig.robots[ben].spec.half_length(),
        ..p.ben
    });
    let end = {
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        slots[clyde] = Some(&mut c);
        slots[bonnie] = Some(&mut bo);
        slots[ben] = Some(&mut be);
        rig.run(&mut slots, (t_end - rig.world.time()).max(0.0), frame)?
    };
    // Ben's sensed corner in the world, through his odometry frame at waking.
    let perception_error_m = be.corner_odometry().zip(truth).map(|(q, (corner, _))| {
        let (odo, x, a) = odo_frame;
        let d = DVec2::new(q[0] - odo.x, q[1] - odo.y).rotate(DVec2::from_angle(a - odo.heading));
        (x + d).distance(corner)
    });
    let names = |k: usize| rig.robots[k].name.clone();
    // Why the robots' parts did not all finish, if they did not.
    let unfinished = if be.state() == BenState::Failed {
        Some(if be.corner_odometry().is_none() {
            format!("{} sees no corner touched by the rope", names(ben))
        } else {
            format!("{} found no rope at the corner", names(ben))
        })
    } else {
        [
            (clyde, c.state() == ClydeState::Done, c.state_name()),
            (bonnie, bo.state() == BonnieState::Done, bo.state_name()),
            (ben, be.state() == BenState::Done, be.state_name()),
        ]
        .into_iter()
        .find(|(_, done, _)| !done)
        .map(|(k, _, state)| format!("timeout in bind: {} still in `{state}`", names(k)))
        .or_else(|| (end != RunEnd::Done).then(|| "timeout in bind".to_string()))
    };
    let names: Vec<String> = rig.robots.iter().map(|r| r.name.clone()).collect();
    let ben_gap = ben_clearance(rig, bonnie, clyde, ben);
    let mut r = result(rig, "bind", &from, None, |o| {
        if let Some(f) = loop_failure(&o.outside, "is not in the loop") {
            return Some(f);
        }
        if let Some(f) = &unfinished {
            return Some(f.clone());
        }
        let all: Vec<&str> = names.iter().map(|n| n.as_str()).collect();
        if let Some(f) = bind_timeout(o.events, &all) {
            return Some(f);
        }
        (ben_gap < BEN_CLEARANCE_M).then(|| {
            format!(
                "{} is in the group's way ({ben_gap:.3} m from its path to {}, less than {BEN_CLEARANCE_M} m)",
                names[ben], names[clyde]
            )
        })
    });
    r.perception_error_m = perception_error_m;
    Ok(r)
}

/// The first timeout a binding robot logged: `"timeout: turned only 120°"` (an arc's) →
/// `"timeout in Clyde's arc (turned only 120°)"`, `"turn timed out 12° short"` → `"timeout
/// in Clyde's turn (12° short)"`.
pub fn bind_timeout(events: &[Event], robots: &[&str]) -> Option<String> {
    events
        .iter()
        .filter(|e| robots.contains(&e.robot.as_str()))
        .find_map(|e| {
            let (what, detail) = if let Some(rest) = e.what.strip_prefix("timeout: ") {
                if rest.starts_with("turned only") {
                    ("arc", rest)
                } else {
                    (rest, "")
                }
            } else {
                e.what.split_once(" timed out ")?
            };
            Some(if detail.is_empty() {
                format!("timeout in {}'s {what}", e.robot)
            } else {
                format!("timeout in {}'s {what} ({})", e.robot, detail.trim())
            })
        })
}

/// The gap between Ben's body and the group's path to Clyde, m: the convex hull of the
/// boxes' corners swept along the ratchet's direction (Bonnie → Clyde) as far as Clyde's
/// centre lies ahead of the group's centre. Negative when Ben overlaps it.
pub fn ben_clearance(rig: &Rig, bonnie: usize, clyde: usize, ben: usize) -> f64 {
    let s = rig.world.state();
    let (pb, pc) = (
        s.body_position[rig.robots[bonnie].body.index()],
        s.body_position[rig.robots[clyde].body.index()],
    );
    let dir = (pc - pb).normalize_or_zero();
    let (centre, _) = rig.group_pose();
    let reach = (pc - centre).dot(dir).max(0.0);
    let corners: Vec<DVec2> = rig
        .boxes
        .iter()
        .flat_map(|&b| crate::metrics::body_corners(&rig.world, b))
        .collect();
    let mut swept = corners.clone();
    swept.extend(corners.iter().map(|&c| c + dir * reach));
    let hull = geom::convex_hull(&swept);
    let ben_body = crate::metrics::body_corners(&rig.world, rig.robots[ben].body);
    geom::polygon::convex_gap(&ben_body, &hull)
}
