//! Ben's part of binding (paper section 2.2, Figure 1): go to the corner of the box nearest
//! the rope and Bonnie, align with the box's diagonal through it, creep in until a claw
//! touches the rope, stop, then press the rope against the corner and hold; when the
//! retensioned rope pushes him back, back off and park (`BenParams::park`), out of the
//! way.
//!
//! Finding the corner is perception the paper does not detail: on waking Ben takes one range
//! scan and one look with his rope detector and picks the convex corner the rope touches
//! nearest Bonnie ([`crate::perception::ben_target`]); his approach point and heading follow
//! from it in his own odometry frame.

use super::moves::{DriveBy, GoTo};
use crate::signals::StopDetector;
use crate::{transition, Command, Controller, EventSink, Observation, OdoPose};

/// Numbers of Ben's binding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenParams {
    /// The code of the band Bonnie wears (her robot number, from 1): the corner nearest her
    /// is his.
    pub partner_marker: u8,
    /// How far from the corner, along its outward bisector, his front stops before
    /// creeping, m.
    pub approach_m: f64,
    /// Half his length, m: the approach point is `half_length_m + approach_m` out from the
    /// corner.
    pub half_length_m: f64,
    /// Travel speed, m/s, and power.
    pub speed_mps: f64,
    /// Travel power, fraction of full force.
    pub power: f64,
    /// Creeping speed towards the corner, m/s.
    pub creep_speed_mps: f64,
    /// Creeping power.
    pub creep_power: f64,
    /// Longest creep before giving up, m.
    pub creep_max_m: f64,
    /// Pause after the claw touched, s (Bonnie gives slack meanwhile).
    pub pause_s: f64,
    /// Pressing power against the corner, fraction of full force.
    pub press_power: f64,
    /// Holding power, fraction of full force: above what Clyde's crossing pulls through the
    /// rope, below Bonnie's retension, so that only the retension moves him.
    pub hold_power: f64,
    /// Being pushed back this far tells him the job is done, m.
    pub pushed_back_m: f64,
    /// So does Bonnie's band in his scan (once a second while he holds) having moved this
    /// far from where it was when he began to hold, m: more than her slack and drag
    /// (0.6 m), less than her move round after the retension (metres). On some groups the
    /// retension does not push him back.
    pub partner_moved_m: f64,
    /// How far he backs off afterwards before heading to his park, m.
    pub back_off_m: f64,
    /// Where he parks when done, in his odometry frame [forward, left] of where he started,
    /// m. It depends on the scene (it must be clear of the line along which the group is
    /// ratcheted next); a scenario sets it as `bind.ben_park_m` (docs/scenarios.md). Default
    /// [−0.5, −2.0] m.
    pub park: [f64; 2],
}

impl Default for BenParams {
    fn default() -> Self {
        Self {
            partner_marker: 1,
            approach_m: 0.3,
            half_length_m: 0.225,
            speed_mps: 0.15,
            power: 0.6,
            creep_speed_mps: 0.03,
            creep_power: 0.3,
            creep_max_m: 0.8,
            pause_s: 1.5,
            press_power: 0.1,
            hold_power: 0.14,
            pushed_back_m: 0.01,
            partner_moved_m: 1.0,
            back_off_m: 0.3,
            park: [-0.5, -2.0],
        }
    }
}

/// States of Ben's binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenState {
    /// Looking for the corner (one scan and one rope sighting).
    Look,
    /// Going to the approach point.
    Approach,
    /// Creeping towards the corner until a claw touches the rope.
    Creep,
    /// Stopped on the touch.
    Pause,
    /// Pressing the rope into the corner until stalled.
    Press,
    /// Holding the rope against the corner.
    Hold,
    /// Backing off.
    BackOff,
    /// Going to his park, out of the way.
    Home,
    /// Finished.
    Done,
    /// The creep found no rope.
    Failed,
}

/// Ben's binding controller (from his wake-up on).
#[derive(Debug, Clone)]
pub struct BenBind {
    p: BenParams,
    state: BenState,
    since: f64,
    go: GoTo,
    drive: Option<DriveBy>,
    stall: StopDetector,
    mark: OdoPose,
    started: bool,
    driving_home: bool,
    /// The corner he found, odometry frame, m.
    corner: Option<[f64; 2]>,
    /// Bonnie's first sighting while he holds, robot frame, m.
    partner_ref: Option<[f64; 2]>,
    scanned_s: f64,
    scan_due: bool,
}

impl BenBind {
    /// Ben's binding with the given numbers.
    pub fn new(p: BenParams) -> Self {
        Self {
            p,
            state: BenState::Look,
            since: 0.0,
            go: GoTo::new([0.0, 0.0], 0.0, p.speed_mps, p.power),
            drive: None,
            stall: StopDetector::new(1.0, 1.0),
            mark: OdoPose::default(),
            started: false,
            driving_home: false,
            corner: None,
            partner_ref: None,
            scanned_s: f64::NEG_INFINITY,
            scan_due: false,
        }
    }

    /// The state.
    pub fn state(&self) -> BenState {
        self.state
    }

    /// The corner he found on waking, in his odometry frame [x, y], m (`None` before he
    /// looked, or when he saw none).
    pub fn corner_odometry(&self) -> Option<[f64; 2]> {
        self.corner
    }
}

impl Controller for BenBind {
    fn step(&mut self, obs: &Observation, ev: &mut EventSink<'_>) -> Command {
        let p = self.p;
        let t = obs.time_s;
        if !self.started {
            self.started = true;
            self.since = t;
            ev.emit("awake: looking for the corner");
        }
        let touch = obs.claw_touch[0] || obs.claw_touch[1];
        loop {
            let next = match self.state {
                BenState::Look => match crate::perception::ben_target(obs, p.partner_marker) {
                    None => {
                        let (corners, sightings, gap) = crate::perception::corner_search(obs);
                        ev.emit(format!(
                            "no corner touched by the rope in sight ({corners} corners, \
                             {sightings} rope sightings, the nearest {gap:.2} m from a corner)"
                        ));
                        BenState::Failed
                    }
                    Some((corner, partner_seen)) => {
                        // Robot frame → odometry frame, by his own odometry pose now.
                        let o = obs.odometry;
                        let (c, s) = (o.heading.cos(), o.heading.sin());
                        let to_odo = |v: [f64; 2]| [c * v[0] - s * v[1], s * v[0] + c * v[1]];
                        let reach = p.half_length_m + p.approach_m;
                        let local = [
                            corner.at[0] + corner.out[0] * reach,
                            corner.at[1] + corner.out[1] * reach,
                        ];
                        let q = to_odo(local);
                        let k = to_odo(corner.at);
                        self.corner = Some([o.x + k[0], o.y + k[1]]);
                        let heading = o.heading + (-corner.out[1]).atan2(-corner.out[0]);
                        ev.emit(format!(
                            "corner found at [{:.3}, {:.3}] m ahead/left{}: going to it",
                            corner.at[0],
                            corner.at[1],
                            if partner_seen {
                                ", the one nearest Bonnie"
                            } else {
                                ", nearest himself (Bonnie not in sight)"
                            }
                        ));
                        self.go =
                            GoTo::new([o.x + q[0], o.y + q[1]], heading, p.speed_mps, p.power);
                        BenState::Approach
                    }
                },
                BenState::Approach => {
                    if let Some(c) = self.go.step(obs) {
                        if !touch {
                            return c;
                        }
                    }
                    self.mark = obs.odometry;
                    BenState::Creep
                }
                BenState::Creep => {
                    if touch {
                        ev.emit(format!(
                            "{} claw touched the rope: stopping",
                            if obs.claw_touch[0] { "left" } else { "right" }
                        ));
                        BenState::Pause
                    } else if obs.odometry.forward_of(&self.mark) > p.creep_max_m {
                        ev.emit("no rope found");
                        BenState::Failed
                    } else {
                        return Command::drive(p.creep_speed_mps, p.creep_power);
                    }
                }
                BenState::Pause => {
                    if t - self.since < p.pause_s {
                        return Command::DORMANT;
                    }
                    self.stall.arm(obs);
                    BenState::Press
                }
                BenState::Press => {
                    if !self.stall.update(obs, p.creep_speed_mps) {
                        return Command::drive(p.creep_speed_mps, p.press_power);
                    }
                    ev.emit("rope against the corner: holding");
                    self.mark = obs.odometry;
                    BenState::Hold
                }
                BenState::Hold => {
                    let back = -obs.odometry.forward_of(&self.mark);
                    // He holds still, so his robot frame is fixed while he watches her.
                    let mut partner_moved = None;
                    if let Some(scan) = obs.scan.as_ref() {
                        self.scanned_s = t;
                        if let Some(at) = crate::perception::perceive(scan)
                            .robots
                            .iter()
                            .find(|r| r.marker == p.partner_marker)
                            .map(|r| r.at)
                        {
                            let r = *self.partner_ref.get_or_insert(at);
                            let d = (at[0] - r[0]).hypot(at[1] - r[1]);
                            if d >= p.partner_moved_m {
                                partner_moved = Some(d);
                            }
                        }
                    }
                    if let Some(d) = partner_moved {
                        ev.emit(format!(
                            "Bonnie moved {d:.2} m in his scan: job done, leaving"
                        ));
                    } else if back < p.pushed_back_m {
                        self.scan_due = t - self.scanned_s >= 1.0;
                        return Command::translationally_compliant(p.hold_power);
                    } else {
                        ev.emit(format!("pushed back {back:.3} m: job done, leaving"));
                    }
                    self.scan_due = false;
                    self.drive = Some(DriveBy::new(-p.back_off_m, p.speed_mps, p.power));
                    BenState::BackOff
                }
                BenState::BackOff => {
                    if let Some(c) = self.drive.as_mut().and_then(|d| d.step(obs)) {
                        return c;
                    }
                    self.go = GoTo::new(p.park, obs.odometry.heading, p.speed_mps, p.power);
                    self.stall.arm(obs);
                    BenState::Home
                }
                BenState::Home => match self.go.step(obs) {
                    None => BenState::Done,
                    Some(c) => {
                        // Driving but held (a robot in the way, measured by his encoders):
                        // he is out of the rope's way already, so he stops where he is.
                        let commanded = c.forward.target();
                        // Listen from the start of the drive leg, not of the turn before it.
                        if commanded != 0.0 && !self.driving_home {
                            self.driving_home = true;
                            self.stall.arm(obs);
                        }
                        if commanded != 0.0 && self.stall.update(obs, commanded) {
                            ev.emit("way to the park blocked: staying here");
                            BenState::Done
                        } else {
                            return c;
                        }
                    }
                },
                BenState::Done | BenState::Failed => return Command::DORMANT,
            };
            transition(&mut self.state, next, &mut self.since, t, ev);
        }
    }

    fn state_name(&self) -> &'static str {
        match self.state {
            BenState::Look => "looking for the corner",
            BenState::Approach => "going to the corner",
            BenState::Creep => "creeping to the rope",
            BenState::Pause => "stopped on the rope",
            BenState::Press => "pressing the rope into the corner",
            BenState::Hold => "holding the rope",
            BenState::BackOff => "backing off",
            BenState::Home => "going to park",
            BenState::Done => "dormant",
            BenState::Failed => "dormant: no corner or no rope found",
        }
    }

    fn done(&self) -> bool {
        matches!(self.state, BenState::Done | BenState::Failed)
    }

    fn wants_scan(&self) -> bool {
        self.state == BenState::Look || (self.state == BenState::Hold && self.scan_due)
    }
}
