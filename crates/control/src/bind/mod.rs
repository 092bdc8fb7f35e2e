//! Binding (paper section 2.2, Figure 1): the calibration of rotational compliance
//! ([`Calibrate`]) and the compliantly walked arc ([`CompliantArc`]) that Clyde and Bonnie
//! both use, and each robot's part as a state machine ([`ClydeBind`], [`BonnieBind`],
//! [`BenBind`]), built of the odometry moves in [`moves`].
//!
//! **Calibration** ([`Calibrate`]): "Clyde first turns 90 degrees to face toward Bonnie, and
//! moves forward to release all tension in the rope (Fa = 0). He then measures the amount
//! of rotational power necessary to achieve rotational compliance [...] by searching among
//! power levels: he tries values of rotational power, until he finds the largest value that
//! doesn't cause the robot to freely rotate." Then he returns to his original position and
//! orientation. Free rotation is noticed by the encoders (turn rate above a threshold, or
//! the odometry heading drifting), so the power found is the largest bias the drive's own
//! friction holds — for the battery he has now.

mod ben;
mod bonnie;
mod clyde;
pub mod moves;

pub use ben::{BenBind, BenParams, BenState};
pub use bonnie::{BonnieBind, BonnieParams, BonnieState};
pub use clyde::{ClydeBind, ClydeParams, ClydeState};

use crate::{transition, Axis, Command, Controller, EventSink, Observation, OdoPose};

/// Numbers of the calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrateParams {
    /// Turn towards the partner before searching, rad (signed, counter-clockwise positive;
    /// the paper: 90°).
    pub face_turn_rad: f64,
    /// Forward distance that releases the rope's tension, m.
    pub slacken_m: f64,
    /// Drive speed for the slackening and the return, m/s.
    pub speed_mps: f64,
    /// Turn rate for facing and returning, rad/s.
    pub turn_rate_radps: f64,
    /// Power step of the search, fraction of full torque.
    pub step: f64,
    /// How long each power level is tried, s.
    pub trial_s: f64,
    /// Turn rate that counts as rotating freely, rad/s.
    pub free_rate_radps: f64,
    /// Heading change within a trial that counts as rotating freely, rad.
    pub free_turn_rad: f64,
    /// Sign of the bias searched: +1 counter-clockwise, −1 clockwise.
    pub sign: f64,
}

impl Default for CalibrateParams {
    fn default() -> Self {
        Self {
            face_turn_rad: std::f64::consts::FRAC_PI_2,
            slacken_m: 0.3,
            speed_mps: 0.1,
            turn_rate_radps: 0.5,
            step: 0.01,
            trial_s: 1.0,
            free_rate_radps: 0.05,
            free_turn_rad: 0.02,
            sign: 1.0,
        }
    }
}

/// States of the calibration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CalibrateState {
    /// Turning to face the partner.
    Face,
    /// Moving forward to release the rope's tension.
    Slacken,
    /// Trying power levels.
    Search,
    /// Settling after a level that turned him (held still before returning).
    Settle,
    /// Back the slackening distance.
    Return,
    /// Turning back to the original heading.
    Unface,
    /// Finished: [`Calibrate::power`] is the answer.
    Done,
}

/// The calibration routine (Clyde's in the paper; Bonnie runs it too, clockwise).
#[derive(Debug, Clone)]
pub struct Calibrate {
    p: CalibrateParams,
    state: CalibrateState,
    since: f64,
    started: bool,
    start: OdoPose,
    mark: OdoPose,
    level: f64,
    found: Option<f64>,
}

impl Calibrate {
    /// A calibration with the given numbers.
    pub fn new(p: CalibrateParams) -> Self {
        Self {
            p,
            state: CalibrateState::Face,
            since: 0.0,
            started: false,
            start: OdoPose::default(),
            mark: OdoPose::default(),
            level: 0.0,
            found: None,
        }
    }

    /// The state.
    pub fn state(&self) -> CalibrateState {
        self.state
    }

    /// The largest rotational power (fraction of full torque, signed as `sign`) that did not
    /// turn him, once found.
    pub fn power(&self) -> Option<f64> {
        self.found.map(|f| f * self.p.sign)
    }
}

fn turn_towards(from: f64, to: f64, rate: f64) -> Command {
    let e = to - from;
    let w = (2.0 * e).clamp(-rate, rate);
    Command {
        forward: Axis::HOLD,
        turn: Axis::Velocity {
            target: w,
            power: 1.0,
        },
    }
}

impl Controller for Calibrate {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        if !self.started {
            self.started = true;
            self.since = t;
            self.start = obs.odometry;
            ev.emit("calibration: facing the partner");
        }
        let elapsed = t - self.since;
        let h = obs.odometry.heading;
        match self.state {
            CalibrateState::Face => {
                let target = self.start.heading + p.face_turn_rad;
                if (target - h).abs() < 0.01 && obs.turn_rate_radps.abs() < 0.05 {
                    self.mark = obs.odometry;
                    transition(
                        &mut self.state,
                        CalibrateState::Slacken,
                        &mut self.since,
                        t,
                        ev,
                    );
                } else {
                    return turn_towards(h, target, p.turn_rate_radps);
                }
            }
            CalibrateState::Slacken => {
                if obs.odometry.distance(&self.mark) >= p.slacken_m {
                    self.level = p.step;
                    self.mark = obs.odometry;
                    transition(
                        &mut self.state,
                        CalibrateState::Search,
                        &mut self.since,
                        t,
                        ev,
                    );
                }
            }
            CalibrateState::Search => {
                let turned = (h - self.mark.heading).abs();
                if obs.turn_rate_radps.abs() > p.free_rate_radps || turned > p.free_turn_rad {
                    let best = (self.level - p.step).max(0.0);
                    self.found = Some(best);
                    ev.emit(format!(
                        "calibration: {:.2} turned freely ({:.3} rad/s); rotational compliance at {best:.2}",
                        self.level,
                        obs.turn_rate_radps
                    ));
                    transition(
                        &mut self.state,
                        CalibrateState::Settle,
                        &mut self.since,
                        t,
                        ev,
                    );
                } else if elapsed >= p.trial_s {
                    if self.level + p.step > 1.0 + 1e-9 {
                        self.found = Some(self.level);
                        ev.emit("calibration: full power does not turn him");
                        transition(
                            &mut self.state,
                            CalibrateState::Settle,
                            &mut self.since,
                            t,
                            ev,
                        );
                    } else {
                        self.level += p.step;
                        self.since = t;
                        self.mark = obs.odometry;
                    }
                }
            }
            CalibrateState::Settle => {
                if elapsed >= 0.5 && obs.turn_rate_radps.abs() < 0.05 {
                    self.mark = obs.odometry;
                    transition(
                        &mut self.state,
                        CalibrateState::Return,
                        &mut self.since,
                        t,
                        ev,
                    );
                }
            }
            CalibrateState::Return => {
                if obs.odometry.distance(&self.mark) >= p.slacken_m {
                    transition(
                        &mut self.state,
                        CalibrateState::Unface,
                        &mut self.since,
                        t,
                        ev,
                    );
                }
            }
            CalibrateState::Unface => {
                if (self.start.heading - h).abs() < 0.01 && obs.turn_rate_radps.abs() < 0.05 {
                    transition(
                        &mut self.state,
                        CalibrateState::Done,
                        &mut self.since,
                        t,
                        ev,
                    );
                } else {
                    return turn_towards(h, self.start.heading, p.turn_rate_radps);
                }
            }
            CalibrateState::Done => {}
        }
        match self.state {
            CalibrateState::Slacken => Command::drive(p.speed_mps, 0.5),
            CalibrateState::Search => Command {
                forward: Axis::HOLD,
                turn: Axis::Bias {
                    power: p.sign * self.level,
                },
            },
            CalibrateState::Return => {
                // Back along the slackening line: his heading is that of the search's end,
                // so drive in the direction of the original mark.
                Command::drive(-p.speed_mps, 0.5)
            }
            _ => Command::DORMANT,
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            CalibrateState::Face => "calibrate: face partner",
            CalibrateState::Slacken => "calibrate: slacken",
            CalibrateState::Search => "calibrate: search",
            CalibrateState::Settle => "calibrate: settle",
            CalibrateState::Return => "calibrate: return",
            CalibrateState::Unface => "calibrate: turn back",
            CalibrateState::Done => "done",
        }
    }

    fn done(&self) -> bool {
        self.state == CalibrateState::Done
    }
}

/// The rotationally compliant walk round the group (Clyde's in binding's phase 1 and his
/// crossing; Bonnie's move round): a turning bias
/// of the calibrated power (just under breakaway), driving forward; the rope's pull on his
/// waist rim adds the torque that turns him, so he follows a (piecewise) circle round the
/// group. He stops when his odometry says his torso has turned `turn_rad` (the paper: 180°
/// for the first phase, 45° for the crossing).
#[derive(Debug, Clone)]
pub struct CompliantArc {
    bias: f64,
    speed_mps: f64,
    power: f64,
    turn_rad: f64,
    timeout_s: f64,
    start: Option<(f64, f64)>,
    done: bool,
    completed: bool,
}

impl CompliantArc {
    /// Drive at `speed_mps` (m/s) with `power` (fraction of full force), turning bias
    /// `bias` (signed fraction of full torque, from [`Calibrate::power`]), until the heading
    /// changed by `turn_rad` (rad, magnitude) or `timeout_s` s passed.
    pub fn new(bias: f64, speed_mps: f64, power: f64, turn_rad: f64, timeout_s: f64) -> Self {
        Self {
            bias,
            speed_mps,
            power,
            turn_rad,
            timeout_s,
            start: None,
            done: false,
            completed: false,
        }
    }

    /// Whether the turn was completed (false while running, and after a timeout).
    pub fn turned(&self) -> bool {
        self.completed
    }
}

impl Controller for CompliantArc {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let (h0, t0) = *self.start.get_or_insert_with(|| {
            ev.emit(format!(
                "rotational compliance at {:.2}: moving forward",
                self.bias
            ));
            (obs.odometry.heading, obs.time_s)
        });
        if !self.done {
            let turned = (obs.odometry.heading - h0).abs();
            if turned >= self.turn_rad {
                self.done = true;
                self.completed = true;
                ev.emit(format!("turned {:.0}°: stopping", turned.to_degrees()));
            } else if obs.time_s - t0 > self.timeout_s {
                self.done = true;
                ev.emit(format!("timeout: turned only {:.0}°", turned.to_degrees()));
            }
        }
        if self.done {
            return Command::DORMANT;
        }
        Command {
            forward: Axis::Velocity {
                target: self.speed_mps,
                power: self.power,
            },
            turn: Axis::Bias { power: self.bias },
        }
    }

    fn state_name(&self) -> &'static str {
        if self.done {
            "dormant"
        } else {
            "rotationally compliant"
        }
    }

    fn done(&self) -> bool {
        self.done
    }
}
