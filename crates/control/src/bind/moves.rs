//! Odometry-driven moves the binding robots string together: turn to a heading, drive a
//! distance, wait. Each is a small state of its own that a robot's state machine steps.

use crate::{Axis, Command, Observation, OdoPose};

/// Heading error within which a turn is finished, rad.
const TURN_TOLERANCE_RAD: f64 = 0.01;

/// Command that turns on the spot towards odometry heading `target` (rad) at up to
/// `rate_radps`; `None` once within tolerance and nearly still.
pub fn turn_to(obs: &Observation, target: f64, rate_radps: f64) -> Option<Command> {
    let e = target - obs.odometry.heading;
    if e.abs() < TURN_TOLERANCE_RAD && obs.turn_rate_radps.abs() < 0.05 {
        return None;
    }
    Some(Command {
        forward: Axis::HOLD,
        turn: Axis::Velocity {
            target: (2.0 * e).clamp(-rate_radps, rate_radps),
            power: 1.0,
        },
    })
}

/// Drives straight for a signed distance (m, negative: backwards) by odometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveBy {
    /// Signed distance, m.
    pub distance_m: f64,
    /// Speed, m/s (magnitude).
    pub speed_mps: f64,
    /// Power, fraction of full force.
    pub power: f64,
    start: Option<OdoPose>,
}

impl DriveBy {
    /// A drive of `distance_m` m at `speed_mps` m/s with `power`.
    pub fn new(distance_m: f64, speed_mps: f64, power: f64) -> Self {
        Self {
            distance_m,
            speed_mps,
            power,
            start: None,
        }
    }

    /// The command for this period; `None` once the distance is covered.
    pub fn step(&mut self, obs: &Observation) -> Option<Command> {
        let start = *self.start.get_or_insert(obs.odometry);
        let done = obs.odometry.forward_of(&start) * self.distance_m.signum();
        if done >= self.distance_m.abs() {
            return None;
        }
        Some(Command::drive(
            self.speed_mps.abs() * self.distance_m.signum(),
            self.power,
        ))
    }
}

/// Goes to a point of the odometry frame: turns to face it, drives to it, turns to a final
/// heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoTo {
    /// Target [x, y] in the odometry frame, m.
    pub target: [f64; 2],
    /// Heading to end at, rad, odometry frame.
    pub heading: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Power, fraction of full force.
    pub power: f64,
    /// Turn rate, rad/s.
    pub rate_radps: f64,
    leg: u8,
    drive: Option<DriveBy>,
}

impl GoTo {
    /// A move to `target` ending at `heading`.
    pub fn new(target: [f64; 2], heading: f64, speed_mps: f64, power: f64) -> Self {
        Self {
            target,
            heading,
            speed_mps,
            power,
            rate_radps: 0.5,
            leg: 0,
            drive: None,
        }
    }

    /// The command for this period; `None` once there.
    pub fn step(&mut self, obs: &Observation) -> Option<Command> {
        let o = obs.odometry;
        let (dx, dy) = (self.target[0] - o.x, self.target[1] - o.y);
        if self.leg == 0 {
            // Face the target (the bearing unwrapped next to the current heading).
            let bearing = dy.atan2(dx);
            let b = o.heading
                + (bearing - o.heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            match turn_to(obs, b, self.rate_radps) {
                Some(c) => return Some(c),
                None => {
                    self.leg = 1;
                    self.drive = Some(DriveBy::new(dx.hypot(dy), self.speed_mps, self.power));
                }
            }
        }
        if self.leg == 1 {
            match self.drive.as_mut().and_then(|d| d.step(obs)) {
                Some(c) => return Some(c),
                None => self.leg = 2,
            }
        }
        let h = o.heading
            + (self.heading - o.heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        turn_to(obs, h, self.rate_radps)
    }
}

/// Turns on the spot by a signed angle (rad) from where it starts; ends when there, when
/// the rope holds it, or when it has tried for [`TurnBy::timeout_s`], which it then reports.
///
/// Held is the paper's stop signal applied to the turn: the measured turn rate below
/// [`crate::STOP_SIGNAL_RATIO`] of the commanded one for `STALL_S` (a rope that lets the robot creep holds it as surely as one that stops it dead). The timeout follows from the turn itself: [`TIMEOUT_FACTOR`] times the free
/// turn's time plus [`TIMEOUT_MARGIN_S`], so it fires only on a turn that reads as moving
/// yet does not get there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnBy {
    /// Signed angle, rad (counter-clockwise positive).
    pub by_rad: f64,
    /// Turn rate, rad/s.
    pub rate_radps: f64,
    target: Option<f64>,
    started_s: Option<f64>,
    stalled_since: Option<f64>,
}

/// How long a commanded turn must stay held to end, s.
const STALL_S: f64 = 1.0;

/// Listening for a held turn starts this long after the turn does, s (the drive's spin-up).
const STALL_GRACE_S: f64 = 0.5;

/// A turn's timeout over its free duration `|by| / rate`.
pub const TIMEOUT_FACTOR: f64 = 3.0;

/// Added to a turn's timeout, s (the slow final approach to the target).
pub const TIMEOUT_MARGIN_S: f64 = 5.0;

impl TurnBy {
    /// A turn by `by_rad` at up to `rate_radps`.
    pub fn new(by_rad: f64, rate_radps: f64) -> Self {
        Self {
            by_rad,
            rate_radps,
            target: None,
            started_s: None,
            stalled_since: None,
        }
    }

    /// The longest this turn tries, s: [`TIMEOUT_FACTOR`] × |by| / rate +
    /// [`TIMEOUT_MARGIN_S`] (a free quarter turn at 0.3 rad/s takes 5.2 s; its timeout is
    /// 20.7 s).
    pub fn timeout_s(&self) -> f64 {
        TIMEOUT_FACTOR * self.by_rad.abs() / self.rate_radps.abs().max(1e-6) + TIMEOUT_MARGIN_S
    }

    /// The command for this period; `None` once turned or held.
    pub fn step(&mut self, obs: &Observation, ev: &mut crate::EventSink<'_>) -> Option<Command> {
        let target = *self
            .target
            .get_or_insert(obs.odometry.heading + self.by_rad);
        let c = turn_to(obs, target, self.rate_radps)?;
        let started = *self.started_s.get_or_insert(obs.time_s);
        if obs.time_s - started > self.timeout_s() {
            ev.emit(format!(
                "turn timed out {:.0}° short",
                (target - obs.odometry.heading).abs().to_degrees()
            ));
            return None;
        }
        // Held: turning at under the stop signal's fraction of the commanded rate, in the
        // commanded direction. That holds on the slow final approach too (the command
        // falls with the heading error, to 0.02 rad/s at the tolerance): a rope that stops
        // a turn 2° short holds it there.
        let commanded = c.turn.target();
        let along = obs.turn_rate_radps * commanded.signum();
        if obs.time_s - started < STALL_GRACE_S
            || along >= crate::STOP_SIGNAL_RATIO * commanded.abs()
        {
            self.stalled_since = None;
            return Some(c);
        }
        let since = *self.stalled_since.get_or_insert(obs.time_s);
        if obs.time_s - since < STALL_S {
            return Some(c);
        }
        ev.emit(format!(
            "turn held by the rope {:.0}° short",
            (target - obs.odometry.heading).abs().to_degrees()
        ));
        None
    }
}
