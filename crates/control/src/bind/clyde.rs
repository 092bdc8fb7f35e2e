//! Clyde's part of binding (paper section 2.2, Figure 1): calibrate, circle the group 180°
//! in rotational compliance, wait until his range scan shows Bonnie has given her slack
//! (her band's sighting moved [`ClydeParams::slack_seen_m`] from where it was when he
//! stopped; the paper's fixed wait, its footnote's "sensing operation"), cross over Bonnie's slack strand with 45° more, and turn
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
    /// The code of the band Bonnie wears (her robot number, from 1): he watches her in his
    /// scan for her slack.
    pub partner_marker: u8,
    /// How far Bonnie's sighting must have moved from where it was when his first arc
    /// ended for her slack to count as given, m (her two slack moves are 0.58 m).
    pub slack_seen_m: f64,
    /// Longest wait for her slack, s after binding starts (a timeout derived from the
    /// scene, `robots::tasks::BindParams::for_scene`): he then crosses and logs the timeout.
    pub cross_by_s: f64,
    /// Period of his scans while he waits, s.
    pub scan_period_s: f64,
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
            partner_marker: 1,
            slack_seen_m: 0.35,
            cross_by_s: 220.0,
            scan_period_s: 1.0,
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
    /// Dormant, watching Bonnie for her slack.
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
    /// When binding started for him, s.
    start_s: Option<f64>,
    /// Bonnie's sighting when he first saw her in the wait, robot frame, m.
    partner_ref: Option<[f64; 2]>,
    /// When he last scanned, s.
    scanned_s: f64,
    scan_due: bool,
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
            start_s: None,
            partner_ref: None,
            scanned_s: f64::NEG_INFINITY,
            scan_due: false,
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
        let t0 = *self.start_s.get_or_insert(t);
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
                    // He stands still, so his robot frame is fixed while he watches.
                    if let Some(scan) = obs.scan.as_ref() {
                        self.scanned_s = t;
                        let seen = crate::perception::perceive(scan)
                            .robots
                            .iter()
                            .find(|r| r.marker == self.p.partner_marker)
                            .map(|r| r.at);
                        if let Some(at) = seen {
                            let r = *self.partner_ref.get_or_insert(at);
                            let moved = (at[0] - r[0]).hypot(at[1] - r[1]);
                            if moved >= self.p.slack_seen_m {
                                ev.emit(format!(
                                    "Bonnie moved {moved:.2} m in his scan: her slack is given, crossing"
                                ));
                                self.scan_due = false;
                                self.start_arc(
                                    self.p.cross_rad,
                                    self.p.cross_bias_scale,
                                    self.p.cross_power,
                                );
                                transition(
                                    &mut self.state,
                                    ClydeState::Cross,
                                    &mut self.since,
                                    t,
                                    ev,
                                );
                                continue;
                            }
                        }
                    }
                    if t - t0 < self.p.cross_by_s {
                        self.scan_due = t - self.scanned_s >= self.p.scan_period_s;
                        return Command::DORMANT;
                    }
                    ev.emit("timeout: wait for Bonnie's slack");
                    self.scan_due = false;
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
            ClydeState::Wait => "dormant: watching for Bonnie's slack",
            ClydeState::Cross => "rotationally compliant: crossing",
            ClydeState::Face => "turning to face the group",
            ClydeState::Done => "dormant",
            ClydeState::Failed => "dormant: arc timed out",
        }
    }

    fn done(&self) -> bool {
        matches!(self.state, ClydeState::Done | ClydeState::Failed)
    }

    fn wants_scan(&self) -> bool {
        self.state == ClydeState::Wait && self.scan_due
    }
}
