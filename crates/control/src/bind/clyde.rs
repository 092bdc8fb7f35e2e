//! Clyde's part of binding (paper section 2.2, Figure 1): calibrate, circle the group 180°
//! in rotational compliance, wait, cross over Bonnie's slack strand with 45° more, and turn
//! 90° to face the group as soon as the crossing has turned its 45° (the turn Bonnie's
//! retension completes), before Bonnie moves round: the two robots' final turns then never
//! overlap (overlapping, each wraps the rope round its rim against the other's, and both
//! creep).

use super::moves::TurnBy;
use super::{Calibrate, CalibrateParams, CompliantArc};
use crate::{transition, Command, Controller, EventSink, Observation};

/// Numbers of Clyde's binding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClydeParams {
    /// The calibration (counter-clockwise bias: the group is on his left).
    pub calibrate: CalibrateParams,
    /// Forward speed of the arcs, m/s.
    pub arc_speed_mps: f64,
    /// Forward power of the arcs, fraction of full force.
    pub arc_power: f64,
    /// First arc, rad of torso turn (the paper: 180°).
    pub circle_rad: f64,
    /// Wait after the first arc while Ben and Bonnie work, s (the paper: about 30 s).
    pub wait_s: f64,
    /// The crossing arc, rad (the paper: 45°).
    pub cross_rad: f64,
    /// Forward power of the crossing, fraction of full force: low, so that the tension he
    /// pulls stays near the paper's Fa ≈ 1 lb there.
    pub cross_power: f64,
    /// The crossing's bias as a fraction of the calibrated one: on the slack rope of the
    /// crossing the full bias lets the first tug spin him in place.
    pub cross_bias_scale: f64,
    /// Final turn to face the group, rad (counter-clockwise positive; the paper: 90°).
    pub face_rad: f64,
    /// Longest an arc may take, s.
    pub arc_timeout_s: f64,
}

impl Default for ClydeParams {
    fn default() -> Self {
        Self {
            calibrate: CalibrateParams::default(),
            arc_speed_mps: 0.1,
            arc_power: 0.15,
            circle_rad: std::f64::consts::PI,
            wait_s: 50.0,
            cross_rad: std::f64::consts::FRAC_PI_4,
            cross_power: 0.05,
            cross_bias_scale: 0.8,
            face_rad: std::f64::consts::FRAC_PI_2,
            arc_timeout_s: 120.0,
        }
    }
}

/// States of Clyde's binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClydeState {
    /// Calibrating rotational compliance.
    Calibrate,
    /// First arc round the group.
    Circle,
    /// Dormant, timed wait.
    Wait,
    /// Crossing arc.
    Cross,
    /// Turning to face the group.
    Face,
    /// Finished (dormant).
    Done,
    /// An arc timed out: dormant.
    Failed,
}

/// Clyde's binding controller.
#[derive(Debug, Clone)]
pub struct ClydeBind {
    p: ClydeParams,
    state: ClydeState,
    since: f64,
    calibrate: Calibrate,
    arc: Option<CompliantArc>,
    face: Option<TurnBy>,
}

impl ClydeBind {
    /// Clyde's binding with the given numbers.
    pub fn new(p: ClydeParams) -> Self {
        Self {
            p,
            state: ClydeState::Calibrate,
            since: 0.0,
            calibrate: Calibrate::new(p.calibrate),
            arc: None,
            face: None,
        }
    }

    /// The state.
    pub fn state(&self) -> ClydeState {
        self.state
    }

    fn start_arc(&mut self, turn_rad: f64, bias_scale: f64, power: f64) {
        let bias = self.calibrate.power().unwrap_or(0.0) * bias_scale;
        self.arc = Some(CompliantArc::new(
            bias,
            self.p.arc_speed_mps,
            power,
            turn_rad,
            self.p.arc_timeout_s,
        ));
    }
}

impl Controller for ClydeBind {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let t = obs.time_s;
        loop {
            let next = match self.state {
                ClydeState::Calibrate => {
                    let c = self.calibrate.step(obs, ev);
                    if !self.calibrate.done() {
                        return c;
                    }
                    self.start_arc(self.p.circle_rad, 1.0, self.p.arc_power);
                    ClydeState::Circle
                }
                ClydeState::Circle | ClydeState::Cross => {
                    let arc = self.arc.as_mut().expect("an arc runs in this state");
                    let c = arc.step(obs, ev);
                    if !arc.done() {
                        return c;
                    }
                    match (arc.turned(), self.state) {
                        (false, _) => ClydeState::Failed,
                        (true, ClydeState::Circle) => ClydeState::Wait,
                        _ => ClydeState::Face,
                    }
                }
                ClydeState::Wait => {
                    if t - self.since < self.p.wait_s {
                        return Command::DORMANT;
                    }
                    self.start_arc(
                        self.p.cross_rad,
                        self.p.cross_bias_scale,
                        self.p.cross_power,
                    );
                    ClydeState::Cross
                }
                ClydeState::Face => {
                    let turn = self.face.get_or_insert(TurnBy::new(self.p.face_rad, 0.3));
                    if let Some(c) = turn.step(obs, ev) {
                        return c;
                    }
                    ev.emit("facing the group");
                    ClydeState::Done
                }
                ClydeState::Done | ClydeState::Failed => return Command::DORMANT,
            };
            transition(&mut self.state, next, &mut self.since, t, ev);
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            ClydeState::Calibrate => self.calibrate.state_name(),
            ClydeState::Circle => "rotationally compliant: circling",
            ClydeState::Wait => "dormant: waiting",
            ClydeState::Cross => "rotationally compliant: crossing",
            ClydeState::Face => "turning to face the group",
            ClydeState::Done => "dormant",
            ClydeState::Failed => "dormant: arc timed out",
        }
    }

    fn done(&self) -> bool {
        matches!(self.state, ClydeState::Done | ClydeState::Failed)
    }
}
