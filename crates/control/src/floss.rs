//! Flossing (paper section 2.4, Figure 3): a tug of war over the bound group that turns it
//! back and forth. The protocol is symmetric: both robots run the same [`Flosser`], one
//! starting active, the other passive, on opposite sides of the group facing it.
//!
//! - The starting passive robot **tugs**; the active one notices itself moving and starts.
//! - **Active**: drives backwards (away from the group), towing the partner and dragging the
//!   rope round the group, which turns it; it watches for the stop signal (measured speed
//!   below 0.65 of its command). On the signal it becomes **passive**.
//! - **Passive**: translationally compliant, towed towards the group; when its odometry says
//!   it has been towed a stroke's length, it **digs in** (the stop signal), waits, and becomes
//!   **active**, pulling the other way.
//!
//! Each stroke ends with a stop signal; each robot counts strokes and stops after `strokes`.
//!
//! Before the start tug each robot **retensions** on its own: it backs away from the group at
//! low power until the rope holds it (a [`crate::Tensioner`]). Flossing, like ratcheting,
//! starts from a taut rope; after a ratchet the active robot's strand lies slack from its
//! approach, and a start tug into that slack drags the group instead of reaching the partner.

use crate::signals::{tug_lost, MoveDetector, StopDetector};
use crate::{transition, Command, Controller, EventSink, Observation, Tensioner};

/// Numbers of the flossing protocol.
///
/// A scenario's `[floss]` section sets any of these but the count, which the plan gives; every
/// field is optional (its default here).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlossParams {
    /// Strokes to run in total (both robots), ≥ 1.
    #[serde(skip)]
    pub strokes: usize,
    /// Speed of the active pull, m/s.
    pub pull_speed_mps: f64,
    /// Power of the active pull, fraction of full force.
    pub pull_power: f64,
    /// Power of translational compliance while towed, fraction.
    pub compliance_power: f64,
    /// Power of the waiting robot's compliance before the first tug, fraction.
    pub wait_power: f64,
    /// Length a passive robot lets itself be towed before it digs in, m.
    pub stroke_m: f64,
    /// Tug speed (m/s), power (fraction), duration (s) and noticed threshold (m).
    pub tug_speed_mps: f64,
    /// Power of the tug, fraction.
    pub tug_power: f64,
    /// Duration of the tug, s.
    pub tug_s: f64,
    /// Odometry displacement that counts as a tug noticed, m.
    pub tug_threshold_m: f64,
    /// How long the passive robot digs in before pulling, s.
    pub dig_in_s: f64,
    /// Stop detector grace, s.
    pub stop_grace_s: f64,
    /// Stop detector debounce, s.
    pub stop_debounce_s: f64,
    /// Safety limit on one stroke, s.
    pub stroke_timeout_s: f64,
    /// The starting passive robot tugs again when, this long or longer after its tug, it has
    /// not been towed `towed_min_m` per this time on average, s, as in ratcheting: a tug
    /// spent taking up the slack the last skill left is retried rather than waited out.
    pub tug_retry_s: f64,
    /// Travel per `tug_retry_s` that counts as being towed, m.
    pub towed_min_m: f64,
    /// Whether each robot retensions the rope (backs away until it holds) before the start.
    pub retension: bool,
    /// Speed of the retension, m/s.
    pub retension_speed_mps: f64,
    /// Power of the retension, fraction of full force: low (0.15: 22 N at full battery), so
    /// that the tension it leaves neither moves the group nor tows the partner, who retensions
    /// at the same power and then waits compliant at `wait_power`. Nothing synchronises the
    /// two: a start tug sent while the partner still retensions drags it, which its tensioner
    /// takes for the rope holding it, and it notices the rest of the 3 s tug (on `paper` the
    /// two go taut within about a second of each other).
    pub retension_power: f64,
    /// How long the robot's speed must stay low before the rope counts as holding it, s.
    pub retension_settle_s: f64,
}

impl Default for FlossParams {
    fn default() -> Self {
        Self {
            strokes: 2,
            pull_speed_mps: 0.15,
            pull_power: 0.8,
            compliance_power: 0.3,
            wait_power: 0.2,
            stroke_m: 0.4,
            tug_speed_mps: 0.1,
            tug_power: 0.45,
            tug_s: 3.0,
            tug_threshold_m: 0.015,
            dig_in_s: 3.0,
            stop_grace_s: 1.0,
            stop_debounce_s: 0.25,
            stroke_timeout_s: 40.0,
            tug_retry_s: 5.0,
            towed_min_m: 0.05,
            retension: true,
            retension_speed_mps: 0.1,
            retension_power: 0.15,
            retension_settle_s: 3.0,
        }
    }
}

/// States of a flossing robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlossState {
    /// Backing away at low power until the rope holds it; then the start.
    Retension,
    /// Starting active: compliant, waiting for the partner's tug.
    WaitTug,
    /// Starting passive: the start tug.
    Tug,
    /// Active: pulling away from the group.
    Pull,
    /// Passive: towed.
    Towed,
    /// Passive: digging in (the stop signal), then it becomes active.
    DigIn,
    /// All strokes done.
    Done,
}

/// One robot's flossing controller.
#[derive(Debug, Clone)]
pub struct Flosser {
    p: FlossParams,
    state: FlossState,
    since: f64,
    started: bool,
    /// When the start came, s: the controller's first step, or the end of its retension (the
    /// start tug's retries stop a stroke timeout on).
    started_at_s: f64,
    strokes: usize,
    noticed: usize,
    tug: MoveDetector,
    stop: StopDetector,
    mark: crate::OdoPose,
    /// The retension's controller, and the state it leads to.
    tensioner: Tensioner,
    start_state: FlossState,
}

impl Flosser {
    /// A flosser that starts active (`true`) or passive.
    pub fn new(p: FlossParams, starts_active: bool) -> Self {
        let start_state = if starts_active {
            FlossState::WaitTug
        } else {
            FlossState::Tug
        };
        Self {
            p,
            state: if p.retension {
                FlossState::Retension
            } else {
                start_state
            },
            start_state,
            tensioner: Tensioner::new(
                p.retension_speed_mps,
                p.retension_power,
                p.retension_settle_s,
            ),
            since: 0.0,
            started: false,
            started_at_s: 0.0,
            strokes: 0,
            noticed: 0,
            tug: MoveDetector::new(p.tug_threshold_m),
            stop: StopDetector::new(p.stop_grace_s, p.stop_debounce_s),
            mark: Default::default(),
        }
    }

    /// The state.
    pub fn state(&self) -> FlossState {
        self.state
    }

    /// Strokes this robot has seen end (as sender or receiver of the stop signal).
    pub fn strokes(&self) -> usize {
        self.strokes
    }

    /// Stop signals this robot has noticed as the active one.
    pub fn signals_noticed(&self) -> usize {
        self.noticed
    }

    fn end_stroke(&mut self, next: FlossState, t: f64, ev: &mut EventSink<'_>) {
        self.strokes += 1;
        ev.emit(format!("stroke {} done", self.strokes));
        let next = if self.strokes >= self.p.strokes {
            FlossState::Done
        } else {
            next
        };
        transition(&mut self.state, next, &mut self.since, t, ev);
    }
}

impl Controller for Flosser {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        if !self.started {
            self.started = true;
            self.since = t;
            self.started_at_s = t;
            if self.state == FlossState::Tug {
                ev.emit("tug sent");
            }
        }
        if self.state == FlossState::Retension {
            let cmd = self.tensioner.step(obs, ev);
            if !self.tensioner.done() {
                if t - self.since < p.stroke_timeout_s {
                    return cmd;
                }
                ev.emit("timeout: retension");
            }
            // The start tug's retries count from here.
            self.started_at_s = t;
            transition(&mut self.state, self.start_state, &mut self.since, t, ev);
            if self.state == FlossState::Tug {
                ev.emit("tug sent");
            }
        }
        let elapsed = t - self.since;
        match self.state {
            FlossState::Retension => {}
            FlossState::WaitTug => {
                if !self.tug.armed() {
                    self.tug.arm(obs);
                }
                if self.tug.fired(obs) {
                    ev.emit(format!("tug noticed: moved {:.3} m", self.tug.moved_m(obs)));
                    self.stop.arm(obs);
                    transition(&mut self.state, FlossState::Pull, &mut self.since, t, ev);
                }
            }
            FlossState::Tug => {
                if elapsed >= p.tug_s {
                    self.mark = obs.odometry;
                    transition(&mut self.state, FlossState::Towed, &mut self.since, t, ev);
                }
            }
            FlossState::Pull => {
                if self.stop.update(obs, -p.pull_speed_mps) {
                    ev.emit(format!(
                        "stop signal noticed: {:.3} m/s of {:.3} commanded",
                        obs.forward_velocity_mps.abs(),
                        p.pull_speed_mps
                    ));
                    self.noticed += 1;
                    self.mark = obs.odometry;
                    self.end_stroke(FlossState::Towed, t, ev);
                } else if elapsed > p.stroke_timeout_s {
                    ev.emit("timeout: no stop signal while pulling");
                    self.mark = obs.odometry;
                    self.end_stroke(FlossState::Towed, t, ev);
                }
            }
            FlossState::Towed => {
                let towed = obs.odometry.distance(&self.mark);
                // Only the start tug is retried: later strokes start on the stop signal.
                let retrying = self.strokes == 0 && t - self.started_at_s < p.stroke_timeout_s;
                if retrying && tug_lost(towed, elapsed, p.tug_retry_s, p.towed_min_m) {
                    ev.emit("not towed: tug again");
                    transition(&mut self.state, FlossState::Tug, &mut self.since, t, ev);
                    return Command::drive(-p.tug_speed_mps, p.tug_power);
                }
                if towed >= p.stroke_m || elapsed > p.stroke_timeout_s {
                    if towed < p.stroke_m {
                        ev.emit("timeout: towed");
                    }
                    ev.emit(format!("stop signal sent: digging in after {towed:.3} m"));
                    transition(&mut self.state, FlossState::DigIn, &mut self.since, t, ev);
                }
            }
            FlossState::DigIn => {
                if elapsed >= p.dig_in_s {
                    self.stop.arm(obs);
                    self.end_stroke(FlossState::Pull, t, ev);
                }
            }
            FlossState::Done => {}
        }
        match self.state {
            FlossState::Retension => Command::translationally_compliant(p.retension_power),
            FlossState::WaitTug => Command::translationally_compliant(p.wait_power),
            FlossState::Tug => Command::drive(-p.tug_speed_mps, p.tug_power),
            FlossState::Pull => Command::drive(-p.pull_speed_mps, p.pull_power),
            FlossState::Towed => Command::translationally_compliant(p.compliance_power),
            FlossState::DigIn | FlossState::Done => Command::DORMANT,
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            FlossState::Retension => "retensioning",
            FlossState::WaitTug => "active: wait for tug",
            FlossState::Tug => "passive: tug",
            FlossState::Pull => "active: pull",
            FlossState::Towed => "passive: towed",
            FlossState::DigIn => "passive: dig in",
            FlossState::Done => "done",
        }
    }

    fn done(&self) -> bool {
        self.state == FlossState::Done
    }
}
