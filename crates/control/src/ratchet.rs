//! Ratcheting (paper section 2.3, Figure 2): translating a bound group towards the active
//! robot. Both robots start on opposite sides of the group, facing it, the rope taut.
//!
//! One iteration:
//! 1. The passive robot **tugs** (a short backwards pull); the active robot, waiting in
//!    translational compliance, **notices itself moving** by odometry and starts.
//! 2. The active robot **tows** (drives backwards, away from the group) the group and the
//!    passive robot, which is in translational compliance and towed towards the group.
//! 3. The passive robot **digs in** (full power against the motion) when it has come as far
//!    as its rope allows: in the first iteration when its bump ring touches a box; later when
//!    its odometry has travelled the length it measured in the first iteration. The active
//!    robot **notices the stop signal** as its measured speed below 0.65 of its command.
//! 4. **Release and reversal**: the active robot immediately drives back towards the group;
//!    the passive robot, its heels dug in long enough for the signal to be noticed, stops
//!    holding and waits 1.5 s compliant at low power (the paper: Fp = Fa < 1 lb), so the
//!    rope goes slack on both sides and will slip round the group rather than roll it back,
//!    and then pulls away from the group, towing the rope round the group, while the active
//!    robot approaches it, steering for its nearest sonar echo (the group; `aim`): until its
//!    bump ring touches a box in the first iteration, until its
//!    odometry has covered the length it measured then (or its bump ring touches a box) in
//!    later ones. There it digs in; the
//!    passive robot notices the stop signal and stops. The iteration is complete.

use crate::signals::{nearest_echo_bearing, tug_lost, MoveDetector, StopDetector};
use crate::{transition, Command, Controller, EventSink, Observation};

/// Half-width of the bump ring's front sector that counts as touching the group, rad.
const FRONT_BUMP_HALF_WIDTH_RAD: f64 = 1.2;

/// Whether the robot's front bump sector is pressed (it has reached the group), logging it
/// with the distance travelled, m, if so.
fn touched_group(obs: &Observation, travelled_m: f64, ev: &mut EventSink<'_>) -> bool {
    let touched = obs.bumped_towards(0.0, FRONT_BUMP_HALF_WIDTH_RAD);
    if touched {
        ev.emit(format!("bump: touching the group after {travelled_m:.3} m"));
    }
    touched
}

/// Numbers of the ratcheting protocol (the paper's where it gives them).
///
/// A scenario's `[ratchet]` section sets any of these but the count, which the plan gives; every
/// field is optional (its default here).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RatchetParams {
    /// Iterations to run, ≥ 1.
    #[serde(skip)]
    pub iterations: usize,
    /// Speed of the tow (active) and of the pull (passive), m/s.
    pub tow_speed_mps: f64,
    /// Power of the tow, fraction of full force. Default 0.7 (105 N at full battery): the
    /// passive robot's dig-in (full power, 150 N) must out-hold it with a margin, or the
    /// stop signal is missed; at 0.8 (120 N) it is missed in one of 12 `paper` runs on the
    /// swept rope and, on a rope that grips only as hard as μ says (docs/physics.md, *The
    /// rope model*), whenever the group turns in its loop.
    pub tow_power: f64,
    /// Power of translational compliance while being towed, fraction of full force.
    pub compliance_power: f64,
    /// Power of the passive robot's pull away from the group after the release, fraction:
    /// low, so that it slides the slack rope round the group instead of dragging the group
    /// back (the paper: Fp = Fa < 1 lb in this phase).
    pub slip_power: f64,
    /// Power of the passive robot's compliance in its release (after the stop signal) and
    /// between iterations (the tension released), fraction; below `wait_power`, so the
    /// waiting active robot is not dragged.
    pub release_power: f64,
    /// Power of the active robot's compliance while it waits for the tug, fraction.
    pub wait_power: f64,
    /// Tug: speed (m/s, backwards), power (fraction) and duration (s).
    pub tug_speed_mps: f64,
    /// Power of the tug, fraction of full force.
    pub tug_power: f64,
    /// Duration of the tug, s.
    pub tug_s: f64,
    /// Odometry displacement that counts as a tug noticed, m.
    pub tug_threshold_m: f64,
    /// Speed at which the active robot returns towards the group after the stop signal, m/s.
    /// The pull's speed (`tow_speed_mps`), so that its strand, the robot steering for the
    /// group (`aim`), shortens as fast as the passive robot feeds rope round the group.
    /// Without the steering its strand shortens more slowly than it drives, draws taut
    /// before it arrives, and the passive robot, slowed, takes that for the stop signal (9
    /// of 36 iterations of `paper` on the corrected rope, `RopeModelOptions::CORRECTED`). A
    /// faster approach (0.13 m/s) keeps the strand slack but leaves the passive robot more
    /// slack to pull out than a 4 s `dig_in_s` lasts (docs/protocols.md).
    pub approach_speed_mps: f64,
    /// Power of the approach, fraction.
    pub approach_power: f64,
    /// How long the passive robot digs its heels in, s. The active robot's speed takes about
    /// 1.1 s to fall below 0.65 of its command against a dug-in robot whose strand is taut,
    /// then the 0.25 s debounce; but a passive robot stopped by its bump has slack between
    /// itself and the group, which the tow must take up first. 1.5 s is missed that way
    /// (the stop signal lost, the robots out of step) in seed 7 of `paper` on the corrected
    /// rope (`RopeModelOptions::CORRECTED`), and by a weak dig-in in seed 9 on the swept one;
    /// 3 s misses neither.
    pub signal_hold_s: f64,
    /// The passive robot's wait, tension released, before pulling away, s (the paper: about
    /// 1.5 s; from its stop signal to its pull that makes `signal_hold_s` + this, 4.5 s).
    pub release_delay_s: f64,
    /// How long the active robot digs in at the end of its approach (its stop signal), s:
    /// long enough for the passive robot to pull its strand taut against it and notice. A
    /// faster approach leaves more slack to pull out first: at 0.13 m/s, 4 s is noticed in
    /// none of 36 iterations of `paper`, and the passive robot pulls on into the active
    /// robot's next wait, which takes that pull for the next tug; 8 s is noticed in all 36.
    /// With the rope's friction in the chain solve (it grips the group by the capstan law)
    /// the passive robot's strand takes longer to draw taut round the group: 4 s is
    /// noticed in 19 of 72 iterations of `paper` seeds 1-24 (one 4.05 s after the dig-in
    /// began), 6 s in all 72 (docs/physics-rope-contact.md).
    pub dig_in_s: f64,
    /// Pause after an iteration before the next tug, s.
    pub pause_s: f64,
    /// Stop detector grace and debounce, s.
    pub stop_grace_s: f64,
    /// Stop detector debounce, s.
    pub stop_debounce_s: f64,
    /// Safety limit on the passive robot's towed travel in the first iteration (when no
    /// bump comes), m.
    pub first_travel_max_m: f64,
    /// Safety limit on the active robot's approach in the first iteration (when no bump
    /// comes), m: past the distance it starts from, 2.0-2.4 m from the group after binding
    /// on `paper` (at 1.5 m it took its travel for the length short of the group).
    pub first_approach_max_m: f64,
    /// Safety limit on the duration of one phase, s.
    pub phase_timeout_s: f64,
    /// The passive robot tugs again when, this long or longer after its tug, it has not been
    /// towed `towed_min_m` per this time on average, s: a tug lost in the rope (slack taken
    /// up, the rope slipping round the group) is retried rather than waited out.
    pub tug_retry_s: f64,
    /// Travel per `tug_retry_s` that counts as being towed, m (a tow at 0.1 m/s covers it in
    /// half a second; the rope's recoil after a tug moves the robot 1-3 cm).
    pub towed_min_m: f64,
    /// Whether the active robot steers for the group (its nearest sonar echo) while it
    /// approaches, so that it comes back along its strand and the strand, slack, shortens as
    /// fast as it drives. Without it the robot drives along its heading, which after binding
    /// points 37-42° off the group on `paper`; its strand draws taut before it arrives and
    /// the passive robot takes that for the stop signal (docs/protocols.md).
    pub aim: bool,
    /// Largest turn rate of the steering, rad/s (it turns at twice the echo's bearing).
    pub aim_rate_radps: f64,
}

impl Default for RatchetParams {
    fn default() -> Self {
        Self {
            iterations: 1,
            tow_speed_mps: 0.1,
            tow_power: 0.7,
            compliance_power: 0.25,
            slip_power: 0.3,
            release_power: 0.1,
            wait_power: 0.2,
            tug_speed_mps: 0.1,
            tug_power: 0.45,
            tug_s: 3.0,
            tug_threshold_m: 0.015,
            approach_speed_mps: 0.1,
            approach_power: 0.5,
            signal_hold_s: 3.0,
            release_delay_s: 1.5,
            dig_in_s: 6.0,
            pause_s: 3.0,
            stop_grace_s: 1.0,
            stop_debounce_s: 0.25,
            first_travel_max_m: 1.5,
            first_approach_max_m: 3.0,
            phase_timeout_s: 40.0,
            tug_retry_s: 5.0,
            towed_min_m: 0.05,
            aim: true,
            aim_rate_radps: 0.5,
        }
    }
}

/// Sonar band within which neighbouring echoes count as the same object, m.
const AIM_BAND_M: f64 = 0.3;

/// States of the active robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActiveState {
    /// Translationally compliant, watching odometry for the partner's tug.
    WaitTug,
    /// Towing the group and the partner, watching for the stop signal.
    Tow,
    /// Back towards the group (the rope slackens and slips), watching bump or distance.
    Approach,
    /// Digging in: the stop signal to the partner.
    DigIn,
    /// All iterations done.
    Done,
}

/// The active robot of ratcheting (the group moves towards it).
#[derive(Debug, Clone)]
pub struct RatchetActive {
    p: RatchetParams,
    state: ActiveState,
    since: f64,
    iteration: usize,
    tug: MoveDetector,
    stop: StopDetector,
    mark: crate::OdoPose,
    /// Approach length measured in the first iteration, m.
    approach_len: Option<f64>,
}

impl RatchetActive {
    /// A fresh active robot.
    pub fn new(p: RatchetParams) -> Self {
        Self {
            p,
            state: ActiveState::WaitTug,
            since: 0.0,
            iteration: 0,
            tug: MoveDetector::new(p.tug_threshold_m),
            stop: StopDetector::new(p.stop_grace_s, p.stop_debounce_s),
            mark: Default::default(),
            approach_len: None,
        }
    }

    /// The state.
    pub fn state(&self) -> ActiveState {
        self.state
    }

    /// The approach length it measured in the first iteration, m.
    pub fn measured_length_m(&self) -> Option<f64> {
        self.approach_len
    }

    /// Iterations completed.
    pub fn iterations_done(&self) -> usize {
        self.iteration
    }
}

impl Controller for RatchetActive {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        let elapsed = t - self.since;
        match self.state {
            ActiveState::WaitTug => {
                if !self.tug.armed() {
                    self.tug.arm(obs);
                }
                if self.tug.fired(obs) {
                    ev.emit(format!("tug noticed: moved {:.3} m", self.tug.moved_m(obs)));
                    self.tug = MoveDetector::new(p.tug_threshold_m);
                    self.stop.arm(obs);
                    self.mark = obs.odometry;
                    transition(&mut self.state, ActiveState::Tow, &mut self.since, t, ev);
                }
            }
            ActiveState::Tow => {
                if self.stop.update(obs, -p.tow_speed_mps) {
                    ev.emit(format!(
                        "stop signal noticed: {:.3} m/s of {:.3} commanded, towed {:.3} m",
                        obs.forward_velocity_mps.abs(),
                        p.tow_speed_mps,
                        obs.odometry.distance(&self.mark)
                    ));
                    self.mark = obs.odometry;
                    transition(
                        &mut self.state,
                        ActiveState::Approach,
                        &mut self.since,
                        t,
                        ev,
                    );
                } else if elapsed > p.phase_timeout_s {
                    ev.emit("timeout: no stop signal while towing");
                    self.mark = obs.odometry;
                    transition(
                        &mut self.state,
                        ActiveState::Approach,
                        &mut self.since,
                        t,
                        ev,
                    );
                }
            }
            ActiveState::Approach => {
                let travelled = obs.odometry.distance(&self.mark);
                let arrived = match self.approach_len {
                    None => {
                        let touched = touched_group(obs, travelled, ev);
                        let capped = !touched && travelled > p.first_approach_max_m;
                        if capped {
                            ev.emit(format!(
                                "no bump within {:.2} m: taking that as the length",
                                p.first_approach_max_m
                            ));
                        }
                        if touched || capped {
                            self.approach_len = Some(travelled);
                            ev.emit(format!("rope length measured: {travelled:.3} m"));
                        }
                        touched || capped
                    }
                    // The measured length spares the bump, but a bump still stops it: a
                    // length that was the first iteration's cap, or a group that has come
                    // closer, would otherwise have it shove the group back.
                    Some(len) => travelled >= len || touched_group(obs, travelled, ev),
                };
                if arrived || elapsed > p.phase_timeout_s {
                    if !arrived {
                        ev.emit("timeout: approach");
                    }
                    ev.emit("stop signal sent: digging in");
                    transition(&mut self.state, ActiveState::DigIn, &mut self.since, t, ev);
                }
            }
            ActiveState::DigIn => {
                if elapsed >= p.dig_in_s {
                    self.iteration += 1;
                    ev.emit(format!("iteration {} done", self.iteration));
                    let next = if self.iteration >= p.iterations {
                        ActiveState::Done
                    } else {
                        ActiveState::WaitTug
                    };
                    transition(&mut self.state, next, &mut self.since, t, ev);
                }
            }
            ActiveState::Done => {}
        }
        match self.state {
            ActiveState::WaitTug => Command::translationally_compliant(p.wait_power),
            ActiveState::Tow => Command::drive(-p.tow_speed_mps, p.tow_power),
            ActiveState::Approach => {
                let mut cmd = Command::drive(p.approach_speed_mps, p.approach_power);
                if p.aim {
                    // Steer for the group: its strand, slack, then shortens as fast as it drives.
                    if let Some(b) = nearest_echo_bearing(obs, AIM_BAND_M) {
                        cmd.turn = crate::Axis::Velocity {
                            target: (2.0 * b)
                                .clamp(-p.aim_rate_radps.abs(), p.aim_rate_radps.abs()),
                            power: 1.0,
                        };
                    }
                }
                cmd
            }
            ActiveState::DigIn | ActiveState::Done => Command::DORMANT,
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            ActiveState::WaitTug => "active: wait for tug",
            ActiveState::Tow => "active: tow",
            ActiveState::Approach => "active: approach",
            ActiveState::DigIn => "active: dig in",
            ActiveState::Done => "done",
        }
    }

    fn done(&self) -> bool {
        self.state == ActiveState::Done
    }
}

/// States of the passive robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassiveState {
    /// The start signal: a short pull backwards.
    Tug,
    /// Translationally compliant, towed towards the group.
    Towed,
    /// Digging in: the stop signal.
    DigIn,
    /// Waiting with the tension released (compliant at low power) while the active robot
    /// returns towards the group: the rope goes slack on both sides.
    Release,
    /// Pulling away from the group; the rope slips round it.
    Pull,
    /// Pause between iterations, the tension released (compliant at low power).
    Pause,
    /// All iterations done.
    Done,
}

/// The passive robot of ratcheting.
#[derive(Debug, Clone)]
pub struct RatchetPassive {
    p: RatchetParams,
    state: PassiveState,
    since: f64,
    started: bool,
    iteration: usize,
    stop: StopDetector,
    mark: crate::OdoPose,
    /// Towed length measured in the first iteration, m.
    towed_len: Option<f64>,
}

impl RatchetPassive {
    /// A fresh passive robot.
    pub fn new(p: RatchetParams) -> Self {
        Self {
            p,
            state: PassiveState::Tug,
            since: 0.0,
            started: false,
            iteration: 0,
            stop: StopDetector::new(p.stop_grace_s, p.stop_debounce_s),
            mark: Default::default(),
            towed_len: None,
        }
    }

    /// The state.
    pub fn state(&self) -> PassiveState {
        self.state
    }

    /// The towed length it measured in the first iteration, m.
    pub fn measured_length_m(&self) -> Option<f64> {
        self.towed_len
    }
}

impl Controller for RatchetPassive {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        if !self.started {
            self.started = true;
            self.since = t;
            ev.emit("tug sent");
        }
        let elapsed = t - self.since;
        match self.state {
            PassiveState::Tug => {
                if elapsed >= p.tug_s {
                    self.mark = obs.odometry;
                    transition(&mut self.state, PassiveState::Towed, &mut self.since, t, ev);
                }
            }
            PassiveState::Towed => {
                let towed = obs.odometry.distance(&self.mark);
                if tug_lost(towed, elapsed, p.tug_retry_s, p.towed_min_m) {
                    ev.emit("not towed: tug again");
                    transition(&mut self.state, PassiveState::Tug, &mut self.since, t, ev);
                    return Command::drive(-p.tug_speed_mps, p.tug_power);
                }
                let signal = match self.towed_len {
                    None => {
                        if touched_group(obs, towed, ev) {
                            true
                        } else if towed > p.first_travel_max_m {
                            ev.emit(format!("no bump within {:.2} m", p.first_travel_max_m));
                            true
                        } else {
                            false
                        }
                    }
                    Some(len) => towed >= len || touched_group(obs, towed, ev),
                };
                if signal || elapsed > p.phase_timeout_s {
                    if !signal {
                        ev.emit("timeout: towed");
                    }
                    if self.towed_len.is_none() {
                        self.towed_len = Some(towed);
                        ev.emit(format!("rope length measured: {towed:.3} m"));
                    }
                    ev.emit("stop signal sent: digging in");
                    transition(&mut self.state, PassiveState::DigIn, &mut self.since, t, ev);
                }
            }
            PassiveState::DigIn => {
                if elapsed >= p.signal_hold_s {
                    transition(
                        &mut self.state,
                        PassiveState::Release,
                        &mut self.since,
                        t,
                        ev,
                    );
                }
            }
            PassiveState::Release => {
                if elapsed >= p.release_delay_s {
                    self.stop.arm(obs);
                    transition(&mut self.state, PassiveState::Pull, &mut self.since, t, ev);
                }
            }
            PassiveState::Pull => {
                if self.stop.update(obs, -p.tow_speed_mps) {
                    ev.emit(format!(
                        "stop signal noticed: {:.3} m/s of {:.3} commanded",
                        obs.forward_velocity_mps.abs(),
                        p.tow_speed_mps
                    ));
                    self.iteration += 1;
                    let next = if self.iteration >= p.iterations {
                        PassiveState::Done
                    } else {
                        PassiveState::Pause
                    };
                    transition(&mut self.state, next, &mut self.since, t, ev);
                } else if elapsed > p.phase_timeout_s {
                    ev.emit("timeout: no stop signal while pulling");
                    self.iteration += 1;
                    let next = if self.iteration >= p.iterations {
                        PassiveState::Done
                    } else {
                        PassiveState::Pause
                    };
                    transition(&mut self.state, next, &mut self.since, t, ev);
                }
            }
            PassiveState::Pause => {
                if elapsed >= p.pause_s {
                    ev.emit("tug sent");
                    transition(&mut self.state, PassiveState::Tug, &mut self.since, t, ev);
                }
            }
            PassiveState::Done => {}
        }
        match self.state {
            PassiveState::Tug => Command::drive(-p.tug_speed_mps, p.tug_power),
            PassiveState::Towed => Command::translationally_compliant(p.compliance_power),
            // "Digs its heels in": full power against the motion, Vp → 0.
            PassiveState::DigIn => Command::DORMANT,
            PassiveState::Pull => Command::drive(-p.tow_speed_mps, p.slip_power),
            PassiveState::Release | PassiveState::Pause | PassiveState::Done => {
                Command::translationally_compliant(p.release_power)
            }
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            PassiveState::Tug => "passive: tug",
            PassiveState::Towed => "passive: towed",
            PassiveState::DigIn => "passive: dig in",
            PassiveState::Release => "passive: release",
            PassiveState::Pull => "passive: pull away",
            PassiveState::Pause => "passive: pause",
            PassiveState::Done => "done",
        }
    }

    fn done(&self) -> bool {
        self.state == PassiveState::Done
    }
}
