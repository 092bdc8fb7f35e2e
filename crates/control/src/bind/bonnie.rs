//! Bonnie's part of binding (paper section 2.2, Figure 1): wake, translational compliance
//! until Ben's claw drags her, slack in two steps, wait for Clyde's crossing, retension
//! (which tells Ben to leave).
//!
//! The paper's last step, Bonnie moving 135° round to the side opposite Clyde, is not
//! here: in the plane, with no rope–rope contact, the crossing is no hitch, and moving
//! round (counter-clockwise) unwinds the loop she is part of (measured: the rope no longer
//! crosses itself once she has gone about 90°); see `robots::tasks::bind`.

use super::moves::DriveBy;
use crate::signals::{MoveDetector, StopDetector};
use crate::{transition, Command, Controller, EventSink, Observation};

/// Numbers of Bonnie's binding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BonnieParams {
    /// Translational compliance while Ben comes, fraction of full force.
    pub compliance_power: f64,
    /// Movement that counts as Ben's drag, m.
    pub dragged_m: f64,
    /// First slack, m (the paper: enough for Fp ≈ 1 lb).
    pub slack1_m: f64,
    /// Pause after the first slack, s (the paper: "a couple of seconds").
    pub slack_pause_s: f64,
    /// Second slack, m: her strand falls to the floor.
    pub slack2_m: f64,
    /// Speed of the slack moves, m/s.
    pub slack_speed_mps: f64,
    /// Wait after the second slack for Clyde's crossing, s.
    pub cross_wait_s: f64,
    /// Retension: backing speed, m/s.
    pub retension_speed_mps: f64,
    /// Retension: power, fraction of full force (sets the tension she ends at: 4 lb).
    pub retension_power: f64,
    /// Skip giving slack (a failure the tests inject: Clyde's crossing then fails).
    pub skip_slack: bool,
}

impl Default for BonnieParams {
    fn default() -> Self {
        Self {
            compliance_power: 0.05,
            dragged_m: 0.02,
            slack1_m: 0.08,
            slack_pause_s: 2.0,
            slack2_m: 0.5,
            slack_speed_mps: 0.05,
            cross_wait_s: 35.0,
            retension_speed_mps: 0.05,
            retension_power: 0.12,
            skip_slack: false,
        }
    }
}

/// States of Bonnie's binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BonnieState {
    /// Translationally compliant, waiting to be dragged.
    Compliant,
    /// Giving the first slack.
    Slack1,
    /// Pausing.
    SlackPause,
    /// Giving the second slack.
    Slack2,
    /// Dormant while Clyde crosses.
    WaitCross,
    /// Backing to retension.
    Retension,
    /// Finished.
    Done,
}

/// Bonnie's binding controller (from her wake-up on).
#[derive(Debug, Clone)]
pub struct BonnieBind {
    p: BonnieParams,
    state: BonnieState,
    since: f64,
    moved: MoveDetector,
    drive: Option<DriveBy>,
    stop: StopDetector,
}

impl BonnieBind {
    /// Bonnie's binding with the given numbers.
    pub fn new(p: BonnieParams) -> Self {
        Self {
            p,
            state: BonnieState::Compliant,
            since: 0.0,
            moved: MoveDetector::new(p.dragged_m),
            drive: None,
            stop: StopDetector::new(1.0, 1.0),
        }
    }

    /// The state.
    pub fn state(&self) -> BonnieState {
        self.state
    }
}

impl Controller for BonnieBind {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        loop {
            let next = match self.state {
                BonnieState::Compliant => {
                    if !self.moved.armed() {
                        self.moved.arm(obs);
                        self.since = t;
                        ev.emit("awake: translationally compliant");
                    }
                    if !self.moved.fired(obs) {
                        return Command::translationally_compliant(p.compliance_power);
                    }
                    ev.emit(format!(
                        "dragged {:.3} m: Ben is almost in position",
                        self.moved.moved_m(obs)
                    ));
                    if p.skip_slack {
                        BonnieState::WaitCross
                    } else {
                        self.drive = Some(DriveBy::new(p.slack1_m, p.slack_speed_mps, 1.0));
                        BonnieState::Slack1
                    }
                }
                BonnieState::Slack1 | BonnieState::Slack2 => {
                    if let Some(c) = self.drive.as_mut().and_then(|d| d.step(obs)) {
                        return c;
                    }
                    if self.state == BonnieState::Slack1 {
                        BonnieState::SlackPause
                    } else {
                        BonnieState::WaitCross
                    }
                }
                BonnieState::SlackPause => {
                    if t - self.since < p.slack_pause_s {
                        return Command::DORMANT;
                    }
                    self.drive = Some(DriveBy::new(p.slack2_m, p.slack_speed_mps, 1.0));
                    BonnieState::Slack2
                }
                BonnieState::WaitCross => {
                    if t - self.since < p.cross_wait_s {
                        return Command::DORMANT;
                    }
                    self.stop.arm(obs);
                    BonnieState::Retension
                }
                BonnieState::Retension => {
                    if !self.stop.update(obs, -p.retension_speed_mps) {
                        return Command::drive(-p.retension_speed_mps, p.retension_power);
                    }
                    ev.emit("rope retensioned: holding");
                    BonnieState::Done
                }
                BonnieState::Done => return Command::translationally_compliant(p.retension_power),
            };
            transition(&mut self.state, next, &mut self.since, t, ev);
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            BonnieState::Compliant => "translationally compliant",
            BonnieState::Slack1 => "giving slack (1)",
            BonnieState::SlackPause => "dormant: slack pause",
            BonnieState::Slack2 => "giving slack (2)",
            BonnieState::WaitCross => "dormant: waiting for the crossing",
            BonnieState::Retension => "retensioning",
            BonnieState::Done => "translationally compliant: holding the tension",
        }
    }

    fn done(&self) -> bool {
        self.state == BonnieState::Done
    }
}
