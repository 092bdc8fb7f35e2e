//! The runner: a world with robots in it, stepped under their controllers.
//!
//! Every physics step each robot's encoders are read (odometry); at the control rate each
//! robot's [`Observation`] is built, its controller (if any) is called, and its [`Command`]
//! becomes the body's [`BodyDrive`] plus a turning bias torque (see [`drive_for`]). Events
//! go to the rig's [`EventLog`], stamped with the robot's name and the time.

use crate::battery::{motor_work_j, Drain};
use crate::model::RobotSpec;
use crate::sense::Sensors;
use control::{Axis, Command, Controller, EventLog, Observation};
use physics::{BodyDrive, BodyId, DVec2, RopeId, StepError, World};

/// A robot in a rig.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Name (Bonnie, Clyde, Ben).
    pub name: String,
    /// What it is.
    pub spec: RobotSpec,
    /// Its body in the world.
    pub body: BodyId,
    /// Battery level, 0–1: scales the drive's force and torque limits.
    pub battery: f64,
    /// How the battery drains with the motors' work (`None`: it does not).
    pub drain: Option<Drain>,
    /// Motor work done so far, J ([`crate::battery::motor_work_j`], summed every step).
    pub motor_work_j: f64,
    /// The turning bias torque now applied, N·m.
    bias_nm: f64,
    /// Its sensors.
    pub sensors: Sensors,
    /// Its last observation.
    pub obs: Observation,
    /// Its last command.
    pub cmd: Command,
    /// Its controller's state name at the last control period.
    pub state: &'static str,
}

impl Robot {
    /// A dormant robot called `name`, of `spec`, on body `body`, with `battery` (0–1) and
    /// the sensors of robot number `index` of a run seeded with `seed`.
    pub fn new(
        name: impl Into<String>,
        spec: RobotSpec,
        body: BodyId,
        battery: f64,
        seed: u64,
        index: usize,
    ) -> Self {
        Self {
            name: name.into(),
            spec,
            body,
            battery,
            drain: None,
            motor_work_j: 0.0,
            bias_nm: 0.0,
            sensors: Sensors::new(seed, index),
            obs: Default::default(),
            cmd: Command::DORMANT,
            state: "dormant",
        }
    }
}

impl Robot {
    /// Adds the motor work of the step just taken (of `dt` s) and drains the battery by it.
    fn spend(&mut self, world: &World, dt: f64) {
        let s = world.state();
        let a = s.body_angle[self.body.index()];
        let v = s.body_velocity[self.body.index()];
        let w = motor_work_j(
            s.body_drive_force[self.body.index()].x,
            v.x * a.cos() + v.y * a.sin(),
            s.body_drive_torque[self.body.index()],
            self.bias_nm,
            s.body_angular_velocity[self.body.index()],
            dt,
        );
        self.motor_work_j += w;
        if let Some(d) = self.drain {
            self.battery = d.after(self.battery, w);
        }
    }
}

/// The body drive and turning bias torque (N·m) that carry out `cmd` on a robot of `spec`
/// with `battery` (0–1) on floor whose friction multiplier under it is `grip` (1 on the lab's
/// floor, a [`physics::FloorPatch`]'s scale on one).
///
/// The tyres' grip scales with the floor's friction: the drive's limits below were measured
/// on the lab's floor, where the tyres carry the motor's full force, so at `grip` k < 1 the
/// forward force, turning torque and holding torque limits are k times theirs (the wheels
/// slip at k times the force) and the sideways grip is k times `lateral_grip_n`; on rougher
/// floor (k > 1) the sideways grip grows with k while the motor's limits stay (a rougher
/// floor does not make the motor stronger). The steering's own friction
/// (`turn_friction_nm`) is in the gears, not on the floor, and does not change.
///
/// - Forward [`Axis::Velocity`]: the target with a limit of power × battery × full force
///   (the motor's net force: the drive train's rolling resistance is the body's floor
///   friction). [`Axis::Bias`] forward: a constant force of power × battery × full force
///   (a velocity target of ±1 m/s it never reaches under load).
/// - Turn [`Axis::Velocity`]: the target with power × battery × full torque; a target of
///   exactly 0 (holding the heading) with power × battery × the steering's holding torque
///   (`hold_torque_nm`).
///   [`Axis::Bias`]: the steering's own friction (a hold at `turn_friction_nm`, not scaled
///   by the battery) and a motor torque of power × battery × full torque, so the robot turns
///   only when the rope adds enough torque to break away: rotational compliance.
/// - Sideways: held at the wheels' grip.
pub fn drive_for(spec: &RobotSpec, battery: f64, grip: f64, cmd: &Command) -> (BodyDrive, f64) {
    let grip = if grip.is_finite() { grip.max(0.0) } else { 1.0 };
    // The battery and the tyres' slip both scale the motor's limits.
    let b = battery.clamp(0.0, 1.0) * grip.min(1.0);
    let (vx, fx) = match cmd.forward {
        Axis::Velocity { target, power } => (target, power.clamp(0.0, 1.0) * b * spec.max_force_n),
        Axis::Bias { power } => (power.signum(), power.abs().min(1.0) * b * spec.max_force_n),
    };
    let (w, tmax, bias) = match cmd.turn {
        Axis::Velocity { target, power } => {
            let full = if target == 0.0 {
                spec.hold_torque_nm
            } else {
                spec.max_torque_nm
            };
            (target, power.clamp(0.0, 1.0) * b * full, 0.0)
        }
        Axis::Bias { power } => (
            0.0,
            spec.turn_friction_nm,
            power.clamp(-1.0, 1.0) * b * spec.max_torque_nm,
        ),
    };
    let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
    (
        BodyDrive {
            velocity: DVec2::new(finite(vx), 0.0),
            angular_velocity: finite(w),
            max_force: DVec2::new(finite(fx), grip * spec.lateral_grip_n),
            max_torque: finite(tmax),
            frame: physics::DriveFrame::Body,
        },
        finite(bias),
    )
}

/// The code of the retro-reflective band robot number `index` (from 0) wears: its number
/// from 1, as the other robots' scanners read it (255 for the 255th robot on).
pub fn marker_code(index: usize) -> u8 {
    u8::try_from(index + 1).unwrap_or(u8::MAX)
}

/// A world with robots, boxes and a rope, and the event log of what the robots did.
#[derive(Debug, Clone)]
pub struct Rig {
    /// The physics.
    pub world: World,
    /// The robots.
    pub robots: Vec<Robot>,
    /// Bodies that are boxes (the manipulandum).
    pub boxes: Vec<BodyId>,
    /// The rope, if any.
    pub rope: Option<RopeId>,
    /// Control rate, Hz (controllers run at most this often, on physics step boundaries).
    pub control_rate_hz: f64,
    /// What the robots signalled and noticed.
    pub log: EventLog,
    next_control_s: f64,
}

/// Why [`Rig::run`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunEnd {
    /// Every controller reported done.
    Done,
    /// The time limit came first.
    TimedOut,
}

impl Rig {
    /// A rig over `world` with `robots`; `boxes` and `rope` name the manipulandum.
    pub fn new(
        world: World,
        robots: Vec<Robot>,
        boxes: Vec<BodyId>,
        rope: Option<RopeId>,
        control_rate_hz: f64,
    ) -> Self {
        let mut rig = Self {
            world,
            robots,
            boxes,
            rope,
            control_rate_hz,
            log: EventLog::new(),
            next_control_s: 0.0,
        };
        for i in 0..rig.robots.len() {
            rig.command(i, Command::DORMANT);
        }
        rig
    }

    /// Index of the robot called `name`.
    pub fn robot(&self, name: &str) -> Option<usize> {
        self.robots.iter().position(|r| r.name == name)
    }

    /// Applies `cmd` to robot `i`'s drive.
    pub fn command(&mut self, i: usize, cmd: Command) {
        let r = &mut self.robots[i];
        let at = self.world.state().body_position[r.body.index()];
        let grip = self.world.floor_scale_at(at);
        let (drive, bias) = drive_for(&r.spec, r.battery, grip, &cmd);
        r.cmd = cmd;
        r.bias_nm = bias;
        self.world.set_body_drive(r.body, Some(drive));
        self.world.set_body_wrench(r.body, DVec2::ZERO, bias);
    }

    /// Builds robot `i`'s observation; `look`: with its scanner's and rope detector's
    /// readings.
    fn observe(&mut self, i: usize, look: bool) {
        let (others, markers): (Vec<BodyId>, Vec<u8>) = self
            .robots
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(j, r)| (r.body, marker_code(j)))
            .unzip();
        let r = &mut self.robots[i];
        r.sensors.observe(
            &self.world,
            r.body,
            &r.spec,
            r.battery,
            &self.boxes,
            &others,
            &markers,
            self.rope,
            look,
            &mut r.obs,
        );
    }

    /// Steps the world under `controllers` (one slot per robot, `None`: dormant) until all
    /// given controllers are done or `max_s` s of simulated time have passed; `frame` is
    /// called after every physics step.
    pub fn run(
        &mut self,
        controllers: &mut [Option<&mut dyn Controller>],
        max_s: f64,
        frame: &mut dyn FnMut(&Rig),
    ) -> Result<RunEnd, StepError> {
        let dt = self.world.model().params.timestep;
        let period = 1.0 / self.control_rate_hz.max(1e-6);
        let t_end = self.world.time() + max_s;
        self.next_control_s = self.world.time();
        loop {
            if self.world.time() + 1e-9 >= self.next_control_s {
                self.next_control_s += period;
                if self.next_control_s < self.world.time() {
                    self.next_control_s = self.world.time() + period;
                }
                for i in 0..self.robots.len() {
                    let look = controllers
                        .get(i)
                        .and_then(|c| c.as_ref())
                        .is_some_and(|c| c.wants_scan());
                    self.observe(i, look);
                    let cmd = match controllers.get_mut(i).and_then(|c| c.as_mut()) {
                        Some(c) => {
                            let r = &self.robots[i];
                            let mut sink = self.log.sink(&r.name, r.obs.time_s);
                            let cmd = c.step(&r.obs, &mut sink);
                            self.robots[i].state = c.state_name();
                            cmd
                        }
                        None => {
                            self.robots[i].state = "dormant";
                            Command::DORMANT
                        }
                    };
                    self.command(i, cmd);
                }
                let all_done = controllers.iter().flatten().all(|c| c.done());
                if all_done {
                    return Ok(RunEnd::Done);
                }
            }
            if self.world.time() >= t_end {
                return Ok(RunEnd::TimedOut);
            }
            self.world.step()?;
            for r in &mut self.robots {
                r.sensors.integrate(&self.world, r.body, dt);
                r.spend(&self.world, dt);
            }
            frame(self);
        }
    }

    /// The group's pose: the mean of the box centres (m) and the mean of the box headings
    /// (rad, unwrapped), world frame.
    pub fn group_pose(&self) -> (DVec2, f64) {
        let s = self.world.state();
        let n = self.boxes.len().max(1) as f64;
        let c = self
            .boxes
            .iter()
            .map(|&b| s.body_position[b.index()])
            .fold(DVec2::ZERO, |a, b| a + b)
            / n;
        let a = self
            .boxes
            .iter()
            .map(|&b| s.body_angle[b.index()])
            .sum::<f64>()
            / n;
        (c, a)
    }

    /// Whether the rope crosses itself and the loop so formed encloses every box (every box
    /// corner inside the loop polygon or touching it, [`crate::metrics::encloses`]); `None` when the rope does not cross itself.
    pub fn loop_encloses_boxes(&self) -> Option<bool> {
        self.boxes_outside_loop().map(|out| out.is_empty())
    }

    /// The boxes (indices into [`Rig::boxes`], from 0) the rope's loop does not enclose, as
    /// [`Rig::loop_encloses_boxes`] judges them; `None` when the rope does not cross itself.
    pub fn boxes_outside_loop(&self) -> Option<Vec<usize>> {
        let rope = self.rope?;
        let nodes = self.world.rope_nodes(rope);
        let lp = crate::metrics::first_loop(nodes)?;
        let rm = &self.world.model().ropes[rope.index()];
        let model = self.world.model();
        Some(
            self.boxes
                .iter()
                .enumerate()
                .filter(|&(_, &b)| {
                    // A corner the rope sees rounded to ρ lies (√2 − 1)·ρ outside the arc it wraps.
                    let rho =
                        model.bodies[b.index()].rope_corner_radius(model.params.rope_corner_radius);
                    let tol = 0.5 * rm.segment_length
                        + rm.radius
                        + (std::f64::consts::SQRT_2 - 1.0) * rho;
                    !crate::metrics::encloses(&self.world, &lp, b, tol)
                })
                .map(|(k, _)| k)
                .collect(),
        )
    }

    /// Largest segment tension of the rope, N (for reports and checks, never controllers).
    pub fn max_tension(&self) -> f64 {
        self.rope.map_or(0.0, |r| {
            self.world
                .segment_tension(r)
                .iter()
                .fold(0.0_f64, |a, &b| a.max(b))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RobotSpec;

    #[test]
    fn the_floor_under_a_robot_scales_its_tyres_grip() {
        let spec = RobotSpec::b14();
        let cmd = Command {
            forward: Axis::Velocity {
                target: 0.3,
                power: 1.0,
            },
            turn: Axis::Velocity {
                target: 0.5,
                power: 1.0,
            },
        };
        let (lab, _) = drive_for(&spec, 0.8, 1.0, &cmd);
        assert_eq!(lab.max_force.x, 0.8 * spec.max_force_n);
        assert_eq!(lab.max_force.y, spec.lateral_grip_n);
        assert_eq!(lab.max_torque, 0.8 * spec.max_torque_nm);
        // Slippery floor: every limit on the floor falls with the grip.
        let (ice, _) = drive_for(&spec, 0.8, 0.25, &cmd);
        assert!((ice.max_force.x - 0.25 * lab.max_force.x).abs() < 1e-12);
        assert!((ice.max_force.y - 0.25 * lab.max_force.y).abs() < 1e-12);
        assert!((ice.max_torque - 0.25 * lab.max_torque).abs() < 1e-12);
        // Rough floor: more sideways grip, the motor no stronger.
        let (rough, _) = drive_for(&spec, 0.8, 3.0, &cmd);
        assert_eq!(rough.max_force.x, lab.max_force.x);
        assert_eq!(rough.max_torque, lab.max_torque);
        assert!((rough.max_force.y - 3.0 * lab.max_force.y).abs() < 1e-9);
        // Nonsense grip reads as the lab's floor, never as a NaN limit.
        assert_eq!(drive_for(&spec, 0.8, f64::NAN, &cmd).0, lab);
    }
}
