//! Bonnie's part of binding (paper section 2.2, Figure 1): wake and turn towards the box
//! nearest her, translational compliance until Ben's claw drags her — or until her range
//! scan shows Ben has come to the group and stood still there
//! ([`BonnieParams::helper_still_s`]; on some groups his touch does not reach her through
//! the rope) — slack in two steps,
//! wait for Clyde's crossing, retension (which tells Ben to leave), then turn back, move
//! round the group in rotational compliance (135°) to the side opposite Clyde, and turn to
//! face the group.
//!
//! The rope is tied at her right rim; she moves round clockwise, the group on her right,
//! so her strand wraps further round the group (counter-clockwise she would unwind the
//! loop: in the plane, with no rope–rope contact, the crossing is no hitch).

use super::moves::{turn_to, DriveBy, TurnBy};
use super::CompliantArc;
use crate::signals::{MoveDetector, StopDetector};
use crate::{transition, Command, Controller, EventSink, Observation};

/// Numbers of Bonnie's binding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BonnieParams {
    /// Turn on waking when her scan shows no box, rad (counter-clockwise positive). With a
    /// box in her scan she turns to the bearing of the nearest
    /// ([`crate::perception::nearest_box_bearing`]).
    pub face_box_rad: f64,
    /// Translational compliance while Ben comes, fraction of full force.
    pub compliance_power: f64,
    /// Wait after turning before she listens for the drag, s.
    pub settle_s: f64,
    /// Movement that counts as Ben's drag, m.
    pub dragged_m: f64,
    /// The code of the band Ben wears (his robot number, from 1).
    pub helper_marker: u8,
    /// Ben in position, seen: his sighting has moved at least `helper_travel_m` from where
    /// she first saw him, m ...
    pub helper_travel_m: f64,
    /// ... and then stayed within `helper_still_m` (m) for `helper_still_s` s: longer than
    /// his longest turn on the spot (π at 0.5 rad/s, 6.3 s), so that only his pause, press
    /// and hold at the corner count.
    pub helper_still_m: f64,
    /// See `helper_still_m`, s.
    pub helper_still_s: f64,
    /// Period of her scans while she waits for Ben, s.
    pub scan_period_s: f64,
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
    /// Rotational compliance bias for moving round, signed fraction of full torque (from
    /// her own calibration; negative: clockwise).
    pub circle_bias: f64,
    /// Moving round: forward speed, m/s.
    pub circle_speed_mps: f64,
    /// Moving round: forward power, fraction of full force.
    pub circle_power: f64,
    /// Torso turn of the move round, rad (the paper: about 135°).
    pub circle_rad: f64,
    /// Longest the move round may take, s (derived from the scene by
    /// `robots::tasks::BindParams::for_scene`).
    pub circle_timeout_s: f64,
    /// Driving towards the group half-way through the last turn, m: the turn wraps the rope
    /// a quarter round her rim (0.27 m), which a taut rope would not give. (Backing along
    /// the move round instead takes her *away* from the group: it tightened the rope from
    /// 19 to 59 N and the turn stalled 73° short at 84 N, measured.)
    pub ease_m: f64,
    /// Final turn to face the group, rad (the paper: 90°; clockwise, the group on her
    /// right).
    pub face_group_rad: f64,
    /// Skip giving slack (a failure the tests inject: Clyde's crossing then fails): she
    /// holds still, dormant, for as long as each slack move would take, so the rest of the
    /// protocol keeps its timing.
    pub skip_slack: bool,
}

impl Default for BonnieParams {
    fn default() -> Self {
        Self {
            face_box_rad: -std::f64::consts::FRAC_PI_2,
            compliance_power: 0.05,
            settle_s: 2.0,
            dragged_m: 0.02,
            helper_marker: 3,
            helper_travel_m: 0.3,
            helper_still_m: 0.02,
            helper_still_s: 8.0,
            scan_period_s: 1.0,
            slack1_m: 0.08,
            slack_pause_s: 2.0,
            slack2_m: 0.5,
            slack_speed_mps: 0.05,
            cross_wait_s: 35.0,
            retension_speed_mps: 0.05,
            retension_power: 0.12,
            circle_bias: -0.23,
            circle_speed_mps: 0.1,
            circle_power: 0.15,
            circle_rad: 0.75 * std::f64::consts::PI,
            circle_timeout_s: 120.0,
            ease_m: 0.5,
            face_group_rad: -std::f64::consts::FRAC_PI_2,
            skip_slack: false,
        }
    }
}

/// States of Bonnie's binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BonnieState {
    /// Turning towards the box nearest her.
    FaceBox,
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
    /// Turning back, the rope on her right.
    Unface,
    /// Moving round in rotational compliance.
    Circle,
    /// The first half of the turn to face the group.
    HalfFace,
    /// Driving a little towards the group to ease the rope.
    Ease,
    /// Turning the rest of the way to face the group.
    FaceGroup,
    /// Finished.
    Done,
    /// The move round timed out: dormant.
    Failed,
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
    start_heading: Option<f64>,
    face: Option<TurnBy>,
    /// Odometry heading that faces the group, rad (set when the move round ends).
    face_heading: Option<f64>,
    arc: Option<CompliantArc>,
    /// The turn towards the nearest box, rad, once her scan has been read.
    box_bearing: Option<f64>,
    /// Ben's first sighting, whether he has travelled since, and where and when he last
    /// moved (robot frame, m; s).
    helper_first: Option<[f64; 2]>,
    helper_travelled: bool,
    helper_still: Option<([f64; 2], f64)>,
    scanned_s: f64,
    scan_due: bool,
}

impl BonnieBind {
    /// Bonnie's binding with the given numbers.
    pub fn new(p: BonnieParams) -> Self {
        Self {
            p,
            state: BonnieState::FaceBox,
            since: 0.0,
            moved: MoveDetector::new(p.dragged_m),
            drive: None,
            stop: StopDetector::new(1.0, 1.0),
            start_heading: None,
            face: None,
            face_heading: None,
            arc: None,
            box_bearing: None,
            helper_first: None,
            helper_travelled: false,
            helper_still: None,
            scanned_s: f64::NEG_INFINITY,
            scan_due: false,
        }
    }

    /// Reads Ben's band in this scan, if any; true once he has travelled and then stood
    /// still long enough (she does not move meanwhile, so her frame is fixed).
    fn helper_in_position(&mut self, obs: &Observation) -> bool {
        let Some(scan) = obs.scan.as_ref() else {
            return false;
        };
        self.scanned_s = obs.time_s;
        let Some(at) = crate::perception::perceive(scan)
            .robots
            .iter()
            .find(|r| r.marker == self.p.helper_marker)
            .map(|r| r.at)
        else {
            return false;
        };
        let d = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        let first = *self.helper_first.get_or_insert(at);
        self.helper_travelled |= d(at, first) >= self.p.helper_travel_m;
        match self.helper_still {
            Some((q, since)) if d(at, q) <= self.p.helper_still_m => {
                self.helper_travelled && obs.time_s - since >= self.p.helper_still_s
            }
            _ => {
                self.helper_still = Some((at, obs.time_s));
                false
            }
        }
    }

    /// The state.
    pub fn state(&self) -> BonnieState {
        self.state
    }

    /// The length of the slack move under way, m.
    fn slack_move_m(&self) -> f64 {
        if self.state == BonnieState::Slack1 {
            self.p.slack1_m
        } else {
            self.p.slack2_m
        }
    }
}

impl Controller for BonnieBind {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        loop {
            let h0 = *self.start_heading.get_or_insert(obs.odometry.heading);
            let next = match self.state {
                BonnieState::FaceBox => {
                    let turn = *self.box_bearing.get_or_insert_with(|| {
                        match crate::perception::nearest_box_bearing(obs) {
                            Some(b) => {
                                ev.emit(format!(
                                    "nearest box at {:.1}° in her scan: turning to it",
                                    b.to_degrees()
                                ));
                                b
                            }
                            None => {
                                ev.emit("no box in her scan: turning the default");
                                p.face_box_rad
                            }
                        }
                    });
                    match turn_to(obs, h0 + turn, 0.3) {
                        Some(c) => return c,
                        None => BonnieState::Compliant,
                    }
                }
                BonnieState::Compliant => {
                    // Armed once the turn's own tug on the rope has died away.
                    if !self.moved.armed() && t - self.since >= p.settle_s {
                        self.moved.arm(obs);
                        ev.emit("translationally compliant: waiting to be dragged");
                    }
                    let seen = self.helper_in_position(obs);
                    if self.moved.fired(obs) {
                        ev.emit(format!(
                            "dragged {:.3} m: Ben is almost in position",
                            self.moved.moved_m(obs)
                        ));
                    } else if seen && self.moved.armed() {
                        ev.emit(format!(
                            "Ben still at the group in her scan for {:.0} s: he is in position",
                            p.helper_still_s
                        ));
                    } else {
                        self.scan_due = t - self.scanned_s >= p.scan_period_s;
                        return Command::translationally_compliant(p.compliance_power);
                    }
                    self.scan_due = false;
                    self.drive =
                        (!p.skip_slack).then(|| DriveBy::new(p.slack1_m, p.slack_speed_mps, 1.0));
                    BonnieState::Slack1
                }
                BonnieState::Slack1 | BonnieState::Slack2 => {
                    if p.skip_slack {
                        // The injected failure: she holds still for as long as the slack
                        // move would take, so every later timing is the protocol's own.
                        if t - self.since < self.slack_move_m() / p.slack_speed_mps {
                            return Command::DORMANT;
                        }
                    } else if let Some(c) = self.drive.as_mut().and_then(|d| d.step(obs)) {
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
                    self.drive =
                        (!p.skip_slack).then(|| DriveBy::new(p.slack2_m, p.slack_speed_mps, 1.0));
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
                    ev.emit("rope retensioned");
                    BonnieState::Unface
                }
                BonnieState::Unface => match turn_to(obs, h0, 0.3) {
                    Some(c) => return c,
                    None => {
                        self.arc = Some(CompliantArc::new(
                            p.circle_bias,
                            p.circle_speed_mps,
                            p.circle_power,
                            p.circle_rad,
                            p.circle_timeout_s,
                        ));
                        BonnieState::Circle
                    }
                },
                BonnieState::HalfFace | BonnieState::FaceGroup => {
                    let face = *self
                        .face_heading
                        .get_or_insert(obs.odometry.heading + p.face_group_rad);
                    let by = match self.state {
                        BonnieState::HalfFace => 0.5 * p.face_group_rad,
                        _ => face - obs.odometry.heading,
                    };
                    let turn = self.face.get_or_insert(TurnBy::new(by, 0.3));
                    if let Some(c) = turn.step(obs, ev) {
                        return c;
                    }
                    self.face = None;
                    if self.state == BonnieState::HalfFace {
                        self.drive = Some(DriveBy::new(p.ease_m, p.slack_speed_mps, 0.5));
                        BonnieState::Ease
                    } else {
                        ev.emit("facing the group");
                        BonnieState::Done
                    }
                }
                BonnieState::Circle => {
                    let arc = self.arc.as_mut().expect("an arc runs in this state");
                    let c = arc.step(obs, ev);
                    if !arc.done() {
                        return c;
                    }
                    if !arc.turned() {
                        BonnieState::Failed
                    } else {
                        BonnieState::HalfFace
                    }
                }
                BonnieState::Ease => {
                    if let Some(c) = self.drive.as_mut().and_then(|d| d.step(obs)) {
                        return c;
                    }
                    BonnieState::FaceGroup
                }
                BonnieState::Done | BonnieState::Failed => return Command::DORMANT,
            };
            transition(&mut self.state, next, &mut self.since, t, ev);
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            BonnieState::FaceBox => "turning to the box",
            BonnieState::Compliant => "translationally compliant",
            BonnieState::Slack1 => "giving slack (1)",
            BonnieState::SlackPause => "dormant: slack pause",
            BonnieState::Slack2 => "giving slack (2)",
            BonnieState::WaitCross => "dormant: waiting for the crossing",
            BonnieState::Retension => "retensioning",
            BonnieState::Unface => "turning back",
            BonnieState::Circle => "rotationally compliant: moving round",
            BonnieState::HalfFace => "turning half-way to the group",
            BonnieState::Ease => "easing the rope",
            BonnieState::FaceGroup => "turning to face the group",
            BonnieState::Done => "dormant",
            BonnieState::Failed => "dormant: move round timed out",
        }
    }

    fn done(&self) -> bool {
        self.state == BonnieState::Done
    }

    fn wants_scan(&self) -> bool {
        (self.state == BonnieState::FaceBox && self.box_bearing.is_none())
            || (self.state == BonnieState::Compliant && self.scan_due)
    }
}
