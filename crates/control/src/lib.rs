//! cordon's robot controllers: the [`Observation`] a robot gets from its own sensors, the
//! [`Command`] it gives its own drive, the [`EventLog`] of signals and state changes, and the
//! paper's skills as explicit state machines implementing [`Controller`].
//!
//! # The boundary is a compile-time fact
//!
//! This crate depends on nothing but `serde`: the physics, the world, the other robots are
//! not in scope here, so no controller can read a rope tension, a box pose or another
//! robot's state — only what its [`Observation`] holds (clock, its own odometry, measured
//! velocities, bump ring, claw touch, sonar, battery). Robots talk to each other only through
//! the rope, as the paper's robots did: a tug noticed by odometry, a stop signal noticed as a
//! measured speed below 0.65 of the commanded one ([`STOP_SIGNAL_RATIO`]), a retension
//! noticed as being dragged, and timeouts.
//!
//! Units: SI throughout (m, s, rad, m/s, rad/s); powers are fractions of the drive's limit
//! at full battery, in [0, 1] (the paper's "power levels").

#![warn(missing_docs)]

pub mod bind;
pub mod floss;
pub mod perception;
pub mod ratchet;
pub mod signals;

use serde::{Deserialize, Serialize};

/// The paper's stop-signal threshold: the active robot takes a measured speed below this
/// fraction of its commanded speed as its partner digging in (section 2.3: "approx.
/// .65 Vmax").
pub const STOP_SIGNAL_RATIO: f64 = 0.65;

/// A planar pose as odometry reports it: position in m, heading in rad (counter-clockwise,
/// unwrapped), in the robot's own odometry frame (its start pose is the origin, heading 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct OdoPose {
    /// Forward of the start pose, m.
    pub x: f64,
    /// Left of the start pose, m.
    pub y: f64,
    /// Heading relative to the start, rad, counter-clockwise, not wrapped.
    pub heading: f64,
}

impl OdoPose {
    /// Distance between the positions of two poses, m.
    pub fn distance(&self, other: &OdoPose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// Displacement from `from` to `self` projected on `from`'s heading, m (positive when
    /// the robot moved forward of where it faced at `from`).
    pub fn forward_of(&self, from: &OdoPose) -> f64 {
        (self.x - from.x) * from.heading.cos() + (self.y - from.y) * from.heading.sin()
    }
}

/// Everything a controller may know: its own sensors, nothing else.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Observation {
    /// The robot's clock, s.
    pub time_s: f64,
    /// Pose integrated from its own wheel encoders (with noise and drift, blind to slip).
    pub odometry: OdoPose,
    /// Forward speed measured by the wheel encoders, m/s (positive forward).
    pub forward_velocity_mps: f64,
    /// Lateral speed measured by the encoders, m/s (positive left). Wheels that roll only
    /// along the heading (synchro and differential drives) cannot see sideways skid, so for
    /// both of cordon's robot kinds this reads 0.
    pub lateral_velocity_mps: f64,
    /// Turn rate measured by the encoders, rad/s (counter-clockwise positive).
    pub turn_rate_radps: f64,
    /// Bump ring: one contact switch per sector, sector 0 centred straight ahead, sectors
    /// counter-clockwise. Empty for a robot without bumpers.
    pub bump: Vec<bool>,
    /// Claw touch sensors (left, right); both false for a robot without a gripper.
    pub claw_touch: [bool; 2],
    /// Sonar ranges, m, one per transducer, transducer 0 straight ahead, counter-clockwise;
    /// `f64::INFINITY` when nothing echoes within range.
    pub sonar_m: Vec<f64>,
    /// Battery level, 0 (flat) to 1 (full).
    pub battery: f64,
    /// The planar range scanner's last sweep, when the robot carries one and its
    /// controller asked for it ([`Controller::wants_scan`]); robot frame, from its centre.
    pub scan: Option<Scan>,
    /// The rope detector's sightings: points on the rope it sees, robot frame [forward,
    /// left], m, in order along the rope; empty when it sees none, carries none, or was not
    /// asked ([`Controller::wants_scan`]).
    pub rope_seen_m: Vec<[f64; 2]>,
    /// Standard deviation of each rope sighting's position, m (the detector's data sheet).
    pub rope_noise_m: f64,
}

/// One sweep of a planar range scanner: ray `k` points at `start_rad + k·step_rad` (robot
/// frame, 0 = ahead, counter-clockwise) and reads `ranges_m[k]` from the robot's centre, m
/// (`f64::INFINITY`: no return within range).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Scan {
    /// Bearing of the first ray, rad.
    pub start_rad: f64,
    /// Angle between neighbouring rays, rad.
    pub step_rad: f64,
    /// Range per ray, m.
    pub ranges_m: Vec<f64>,
    /// Per ray, the code of the retro-reflective band it returned from (every robot wears
    /// one, coded with its number from 1), 0 for anything else.
    pub marker: Vec<u8>,
    /// Standard deviation of the range noise, m (the scanner's data sheet).
    pub noise_m: f64,
}

impl Observation {
    /// Whether any bump sector is pressed.
    pub fn bumped(&self) -> bool {
        self.bump.iter().any(|&b| b)
    }

    /// Whether a bump sector within `half_width` rad of `direction` (rad, robot frame, 0 =
    /// ahead) is pressed.
    pub fn bumped_towards(&self, direction: f64, half_width: f64) -> bool {
        let n = self.bump.len();
        (0..n).any(|k| {
            let a = k as f64 * std::f64::consts::TAU / n as f64;
            let d = (a - direction + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            self.bump[k] && d.abs() <= half_width
        })
    }
}

/// What one degree of freedom of the drive does.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Axis {
    /// Pursue a velocity target (m/s forward, rad/s for turning) with at most `power` of the
    /// drive's full force (torque), power in [0, 1], scaled by the battery. Holding still is
    /// a target of 0 (a turn target of 0 holds with the steering's holding torque, which a
    /// geared steering has more of than it turns with); *translational compliance* is a
    /// target of 0 at a power so low that the rope tows the robot; *digging in* is a target
    /// of 0 (or backwards) at full power.
    Velocity {
        /// Target, m/s or rad/s.
        target: f64,
        /// Fraction of the full force or torque, [0, 1].
        power: f64,
    },
    /// Apply a constant motor effort of `power` (signed, fraction of full, in [−1, 1],
    /// scaled by the battery) with no velocity control: only the drive's own friction
    /// resists. *Rotational compliance* is a turning bias just under the breakaway torque,
    /// so that a small rope torque turns the robot.
    Bias {
        /// Signed fraction of the full force or torque, [−1, 1].
        power: f64,
    },
}

impl Axis {
    /// Hold still at full power.
    pub const HOLD: Axis = Axis::Velocity {
        target: 0.0,
        power: 1.0,
    };

    /// The commanded velocity, m/s or rad/s (0 for a bias).
    pub fn target(&self) -> f64 {
        match *self {
            Axis::Velocity { target, .. } => target,
            Axis::Bias { .. } => 0.0,
        }
    }
}

/// A robot's command to its own drive for the next control period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Forward degree of freedom (along the heading).
    pub forward: Axis,
    /// Turning degree of freedom.
    pub turn: Axis,
}

impl Command {
    /// Dormant: stationary, holding at full power (the paper: "exerts no forces directly on
    /// the manipulandum"; it may act as a fixture for the rope).
    pub const DORMANT: Command = Command {
        forward: Axis::HOLD,
        turn: Axis::HOLD,
    };

    /// Drive forward at `speed` m/s (negative: backwards) with `power` of full force, not
    /// turning (turn held at full power).
    pub fn drive(speed: f64, power: f64) -> Command {
        Command {
            forward: Axis::Velocity {
                target: speed,
                power,
            },
            turn: Axis::HOLD,
        }
    }

    /// Translational compliance: hold forward at `power` (low), turn held at full power.
    pub fn translationally_compliant(power: f64) -> Command {
        Self::drive(0.0, power)
    }

    /// Turn on the spot at `rate` rad/s with full power.
    pub fn turn(rate: f64) -> Command {
        Command {
            forward: Axis::HOLD,
            turn: Axis::Velocity {
                target: rate,
                power: 1.0,
            },
        }
    }
}

/// One entry of the event log: a signal sent or noticed, or a state change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time, s (the robot's clock).
    pub time_s: f64,
    /// The robot's name.
    pub robot: String,
    /// What happened, in words (`"tug noticed: moved 0.031 m"`, `"state: tow → release"`).
    pub what: String,
}

/// The run's event log, in the order events were emitted.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EventLog {
    /// Events, oldest first.
    pub events: Vec<Event>,
}

impl EventLog {
    /// An empty log.
    pub fn new() -> Self {
        Self::default()
    }

    /// A sink that stamps events with `robot` and `time_s` (s).
    pub fn sink<'a>(&'a mut self, robot: &'a str, time_s: f64) -> EventSink<'a> {
        EventSink {
            log: self,
            robot,
            time_s,
        }
    }

    /// Events whose text contains `needle`.
    pub fn matching<'a>(&'a self, needle: &'a str) -> impl Iterator<Item = &'a Event> + 'a {
        self.events.iter().filter(move |e| e.what.contains(needle))
    }
}

/// Where a controller writes its events: the runner stamps them with the robot and time.
#[derive(Debug)]
pub struct EventSink<'a> {
    log: &'a mut EventLog,
    robot: &'a str,
    time_s: f64,
}

impl EventSink<'_> {
    /// Records `what` now.
    pub fn emit(&mut self, what: impl Into<String>) {
        self.log.events.push(Event {
            time_s: self.time_s,
            robot: self.robot.to_string(),
            what: what.into(),
        });
    }
}

/// A robot's brain for one skill: it sees only its own [`Observation`] and answers with a
/// [`Command`] for its own drive, once per control period.
pub trait Controller {
    /// One control period: read the observation, log what was noticed or changed, command.
    fn step(&mut self, obs: &Observation, events: &mut EventSink<'_>) -> Command;

    /// The current state's name (for the replay and the log).
    fn state_name(&self) -> &'static str;

    /// Whether the skill has finished for this robot (it then holds dormant).
    fn done(&self) -> bool;

    /// Whether the next observation should carry a range scan and rope sightings (they cost
    /// a sweep of rays; most states need neither). Default: no.
    fn wants_scan(&self) -> bool {
        false
    }
}

/// A controller that is always dormant (a robot with no part in the current skill).
#[derive(Debug, Clone, Default)]
pub struct Dormant;

impl Controller for Dormant {
    fn step(&mut self, _obs: &Observation, _events: &mut EventSink<'_>) -> Command {
        Command::DORMANT
    }

    fn state_name(&self) -> &'static str {
        "dormant"
    }

    fn done(&self) -> bool {
        true
    }
}

/// Moves a state machine to `next`, logging `"state: a → b"` when it changes.
pub(crate) fn transition<S: Copy + PartialEq + std::fmt::Debug>(
    state: &mut S,
    next: S,
    since: &mut f64,
    now: f64,
    events: &mut EventSink<'_>,
) {
    if *state != next {
        events.emit(format!("state: {:?} → {:?}", *state, next));
        *state = next;
        *since = now;
    }
}

/// Staging, not a skill of the paper: backs away from the group at `speed_mps` (m/s) with
/// `power` (fraction of full force) until its measured speed has stayed below 0.65 of the
/// command for `settle_s` s (the rope is taut at the force the power gives), then holds.
/// Scenes that start "bound, the rope at moderately high tension" use it.
#[derive(Debug, Clone)]
pub struct Tensioner {
    speed_mps: f64,
    power: f64,
    stop: signals::StopDetector,
    taut: bool,
}

impl Tensioner {
    /// A tensioner backing at `speed_mps` m/s with `power` until stalled for `settle_s` s.
    pub fn new(speed_mps: f64, power: f64, settle_s: f64) -> Self {
        Self {
            speed_mps,
            power,
            stop: signals::StopDetector::new(1.0, settle_s),
            taut: false,
        }
    }
}

impl Controller for Tensioner {
    fn step(&mut self, obs: &Observation, events: &mut EventSink<'_>) -> Command {
        if self.stop.armed_at_infinity() {
            self.stop.arm(obs);
        }
        if !self.taut && self.stop.update(obs, -self.speed_mps) {
            self.taut = true;
            events.emit("rope taut: holding");
        }
        if self.taut {
            Command::translationally_compliant(self.power)
        } else {
            Command::drive(-self.speed_mps, self.power)
        }
    }

    fn state_name(&self) -> &'static str {
        if self.taut {
            "staging: taut"
        } else {
            "staging: tensioning"
        }
    }

    fn done(&self) -> bool {
        self.taut
    }
}
