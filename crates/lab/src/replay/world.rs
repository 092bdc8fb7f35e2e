//! Recording a [`physics::World`] directly: its bodies as boxes or robots, its pullers as
//! robots.
//!
//! [`WorldRecorder::new`] suits worlds without robots (the physics scenes);
//! [`WorldRecorder::with_pullers`] the scenario files of `cordon sim`, whose pullers may be
//! bodies; [`WorldRecorder::with_robot_bodies`] names the bodies that are robots, and
//! [`WorldRecorder::record_with_states`] takes their state labels.

use super::{robot_colour, BoxShape, Recorder, Replay, ReplayError, RobotShape, Role, Scene};
use crate::scenario::PullerSlot;
use geom::{DVec2, Pose};
use physics::{BodyId, Drive, Shape, World};

/// Radius a puller is drawn with, m (a puller is a point; this is a hand-sized marker).
pub const PULLER_RADIUS_M: f64 = 0.05;

/// Where a replay robot's pose comes from.
#[derive(Debug, Clone, Copy)]
enum RobotSource {
    /// A body named a robot by the caller (index into the world's bodies); its state label
    /// comes from [`WorldRecorder::record_with_states`].
    Named(usize),
    /// A disk body nobody named (index into the world's bodies); state label `"body"`.
    Body(usize),
    /// A puller (index into the world's pullers); state label from its drive.
    Puller(usize),
    /// A scenario's puller body (index into the world's bodies); state label from what
    /// drives it (`"fixed"`, `"force 12 N"`, `"drive 0.20 m/s"`).
    PullerBody(usize),
}

/// Records a [`World`] into a [`Replay`], straight from its state.
///
/// The robots of the replay are, in this order: the bodies named with
/// [`WorldRecorder::with_robot_bodies`] (in the order given), the other disk bodies
/// (`"body k"`, k the body's 1-based index, state `"body"`), and every puller, drawn as a
/// small disk (`"puller 1"`, …) whose state label is its drive: `"fixed"`, `"force 12 N"`
/// or `"drive 0.20 m/s"` ([`WorldRecorder::with_pullers`] adds a scenario's puller bodies
/// to them, drawn as their disks). Every other body (rectangles; polygons, drawn as their bounding
/// rectangle) is a box, `"box 1"`, `"box 2"`, … in body order. Rope nodes and tensions are
/// every rope's, in the world's order.
///
/// ```no_run
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let text = lab::scenario::built_in("tightening").unwrap();
/// let mut world = lab::scenario::load(text, &[])?.build_world()?;
/// let mut rec = lab::replay::WorldRecorder::new(&world, "three boxes", 30.0)?;
/// rec.record(&world)?;
/// while world.time() < 20.0 {
///     world.step()?;
///     rec.record(&world)?;
/// }
/// rec.recorder_mut().push_event(world.time(), "world", "done")?;
/// let replay = rec.finish(&world)?;
/// lab::replay::write_html(&replay, "three-boxes.html".as_ref())?;
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct WorldRecorder {
    recorder: Recorder,
    box_bodies: Vec<usize>,
    robots: Vec<RobotSource>,
    /// Robots named by the caller, the first `named` of `robots`.
    named: usize,
    // Per-frame scratch, reused so a recorded frame allocates only what it stores.
    box_poses: Vec<Pose>,
    robot_poses: Vec<Pose>,
    states: Vec<String>,
    nodes: Vec<DVec2>,
    tensions: Vec<f64>,
}

impl WorldRecorder {
    /// A recorder of `world` at `frame_rate_hz` frames per simulated second, titled
    /// `title`, with no body named a robot. Fails with [`ReplayError::Scene`] on a
    /// non-positive frame rate.
    pub fn new(
        world: &World,
        title: impl Into<String>,
        frame_rate_hz: f64,
    ) -> Result<Self, ReplayError> {
        Self::with_robot_bodies(world, title, frame_rate_hz, Vec::new())
    }

    /// Like [`WorldRecorder::new`], with `robots`: `(body index, how to draw it)` for each
    /// body that is a robot, in the order their states will be given to
    /// [`WorldRecorder::record_with_states`]. Fails with [`ReplayError::Scene`] when an
    /// index is not a body of `world` or is named twice.
    pub fn with_robot_bodies(
        world: &World,
        title: impl Into<String>,
        frame_rate_hz: f64,
        robots: Vec<(usize, RobotShape)>,
    ) -> Result<Self, ReplayError> {
        Self::build(world, title, frame_rate_hz, robots, None)
    }

    /// Like [`WorldRecorder::new`], for a scenario's world whose `[[puller]]`s are `pullers`
    /// ([`crate::scenario::Scenario::puller_slots`], in file order): puller k of the file is
    /// `"puller k"` whether it is a point (drawn as a small marker) or a body (drawn as its
    /// disk, with its heading), after the other disk bodies. Fails with
    /// [`ReplayError::Scene`] when a slot names a puller or body the world does not have.
    pub fn with_pullers(
        world: &World,
        title: impl Into<String>,
        frame_rate_hz: f64,
        pullers: &[PullerSlot],
    ) -> Result<Self, ReplayError> {
        Self::build(world, title, frame_rate_hz, Vec::new(), Some(pullers))
    }

    fn build(
        world: &World,
        title: impl Into<String>,
        frame_rate_hz: f64,
        robots: Vec<(usize, RobotShape)>,
        pullers: Option<&[PullerSlot]>,
    ) -> Result<Self, ReplayError> {
        let model = world.model();
        let named = robots.len();
        let mut is_robot = vec![false; model.bodies.len()];
        // Puller bodies are drawn with the pullers, not as boxes or anonymous disks.
        let mut is_puller = vec![false; model.bodies.len()];
        for slot in pullers.unwrap_or_default() {
            match *slot {
                PullerSlot::Body(i) if i < model.bodies.len() => is_puller[i] = true,
                PullerSlot::Point(k) if k < model.pullers.len() => {}
                other => {
                    return Err(ReplayError::Scene(format!(
                        "{other:?} is not in the world ({} bodies, {} pullers)",
                        model.bodies.len(),
                        model.pullers.len()
                    )))
                }
            }
        }
        let mut sources = Vec::new();
        let mut robot_shapes = Vec::new();
        for (i, shape) in robots {
            match is_robot.get_mut(i) {
                Some(r) if !*r => *r = true,
                Some(_) => {
                    return Err(ReplayError::Scene(format!(
                        "body {i} is named a robot twice"
                    )))
                }
                None => {
                    return Err(ReplayError::Scene(format!(
                        "body {i} is named a robot, the world has {} bodies",
                        model.bodies.len()
                    )))
                }
            }
            sources.push(RobotSource::Named(i));
            robot_shapes.push(shape);
        }
        let mut boxes = Vec::new();
        let mut box_bodies = Vec::new();
        for (i, body) in model.bodies.iter().enumerate() {
            if is_robot[i] || is_puller[i] {
                continue;
            }
            let label = format!("box {}", box_bodies.len() + 1);
            match &body.shape {
                Shape::Rectangle { length, width } => {
                    boxes.push(BoxShape::new(label, *length, *width));
                    box_bodies.push(i);
                }
                Shape::Polygon(p) => {
                    let (lo, hi) = p.vertices().iter().fold(
                        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
                    );
                    let size = hi - lo;
                    boxes.push(BoxShape::new(label, size.x, size.y));
                    box_bodies.push(i);
                }
                Shape::Disk { radius } => {
                    robot_shapes.push(
                        RobotShape::disk(
                            format!("body {}", i + 1),
                            *radius,
                            robot_colour(sources.len()),
                        )
                        .with_role(Role::Body),
                    );
                    sources.push(RobotSource::Body(i));
                }
            }
        }
        let all_points: Vec<PullerSlot>;
        let pullers = match pullers {
            Some(p) => p,
            None => {
                all_points = (0..model.pullers.len()).map(PullerSlot::Point).collect();
                &all_points
            }
        };
        for (k, slot) in pullers.iter().enumerate() {
            let (radius, source) = match *slot {
                PullerSlot::Point(p) => (PULLER_RADIUS_M, RobotSource::Puller(p)),
                PullerSlot::Body(b) => {
                    let radius = match model.bodies[b].shape {
                        Shape::Disk { radius } => radius,
                        _ => model.bodies[b].bounding_radius,
                    };
                    (radius, RobotSource::PullerBody(b))
                }
            };
            robot_shapes.push(
                RobotShape::disk(
                    format!("puller {}", k + 1),
                    radius,
                    robot_colour(sources.len()),
                )
                .with_role(Role::Puller),
            );
            sources.push(source);
        }
        let rope_segments: Vec<usize> = model.ropes.iter().map(|r| r.segments).collect();
        let scene = Scene {
            title: title.into(),
            boxes,
            robots: robot_shapes,
            rope_segments,
        };
        Ok(Self {
            recorder: Recorder::new(scene, frame_rate_hz)?,
            box_poses: Vec::with_capacity(box_bodies.len()),
            robot_poses: Vec::with_capacity(sources.len()),
            states: Vec::with_capacity(sources.len()),
            nodes: Vec::new(),
            tensions: Vec::new(),
            box_bodies,
            robots: sources,
            named,
        })
    }

    /// The underlying recorder, e.g. to push events ([`Recorder::push_event`]).
    pub fn recorder_mut(&mut self) -> &mut Recorder {
        &mut self.recorder
    }

    /// The replay's robot names, in frame order (named bodies, other disk bodies, pullers).
    pub fn robot_names(&self) -> impl Iterator<Item = &str> {
        self.recorder.scene_robots().iter().map(|r| r.name.as_str())
    }

    /// Offers the world's current state; keeps it when a frame is due (see [`Recorder`]) and
    /// returns whether it did. Named robot bodies get the state label `"robot"`; use
    /// [`WorldRecorder::record_with_states`] to give theirs.
    pub fn record(&mut self, world: &World) -> Result<bool, ReplayError> {
        if !self.recorder.is_due(world.time()) {
            return Ok(false);
        }
        let states = vec!["robot"; self.named];
        self.record_with_states(world, &states)
    }

    /// Like [`WorldRecorder::record`], with the state label of each named robot body (in
    /// the order given to [`WorldRecorder::with_robot_bodies`]). Fails with
    /// [`ReplayError::Frame`] when the count is wrong.
    pub fn record_with_states<S: AsRef<str>>(
        &mut self,
        world: &World,
        states: &[S],
    ) -> Result<bool, ReplayError> {
        if !self.recorder.is_due(world.time()) {
            return Ok(false);
        }
        self.gather(world, states)?;
        self.recorder.push_frame(
            world.time(),
            &self.box_poses,
            &self.robot_poses,
            &self.states,
            &self.nodes,
            &self.tensions,
        )
    }

    /// Records the world's current state as the last frame (unless it is already the last
    /// frame) and returns the replay. Named robot bodies get the state labels of the last
    /// recorded frame (`"robot"` if there is none).
    pub fn finish(mut self, world: &World) -> Result<Replay, ReplayError> {
        let states: Vec<String> = match self.recorder.last_frame() {
            Some(f) => f.states[..self.named].to_vec(),
            None => vec!["robot".to_owned(); self.named],
        };
        self.gather(world, &states)?;
        self.recorder.force_frame(
            world.time(),
            &self.box_poses,
            &self.robot_poses,
            &self.states,
            &self.nodes,
            &self.tensions,
        )?;
        self.recorder.finish()
    }

    /// Fills the scratch buffers from the world's state and the named robots' `states`.
    fn gather<S: AsRef<str>>(&mut self, world: &World, states: &[S]) -> Result<(), ReplayError> {
        if states.len() != self.named {
            return Err(ReplayError::Frame {
                time_s: world.time(),
                reason: format!(
                    "{} robot states, {} bodies were named robots",
                    states.len(),
                    self.named
                ),
            });
        }
        let s = world.state();
        let pose = |i: usize| Pose {
            position: s.body_position[i],
            heading: s.body_angle[i],
        };
        self.box_poses.clear();
        self.box_poses
            .extend(self.box_bodies.iter().map(|&i| pose(i)));
        self.robot_poses.clear();
        self.states.clear();
        let mut named = states.iter();
        for r in &self.robots {
            match *r {
                RobotSource::Named(i) => {
                    self.robot_poses.push(pose(i));
                    let label = named.next().expect("counted above");
                    self.states.push(label.as_ref().to_owned());
                }
                RobotSource::Body(i) => {
                    self.robot_poses.push(pose(i));
                    self.states.push("body".into());
                }
                RobotSource::Puller(k) => {
                    self.robot_poses.push(Pose {
                        position: s.puller_position[k],
                        // A puller has no heading; point the marker along its drive.
                        heading: drive_heading(&s.puller_drive[k]),
                    });
                    self.states.push(drive_label(&s.puller_drive[k]));
                }
                RobotSource::PullerBody(i) => {
                    self.robot_poses.push(pose(i));
                    self.states
                        .push(body_drive_label(world, BodyId::from_index(i)));
                }
            }
        }
        self.nodes.clear();
        self.tensions.clear();
        for rope in world.rope_ids() {
            self.nodes.extend_from_slice(world.rope_nodes(rope));
            self.tensions.extend_from_slice(world.segment_tension(rope));
        }
        Ok(())
    }
}

/// A puller's state label: what its drive does.
fn drive_label(d: &Drive) -> String {
    match d {
        Drive::Fixed => "fixed".into(),
        Drive::Force(f) => format!("force {:.0} N", f.length()),
        Drive::Velocity { target, .. } => format!("drive {:.2} m/s", target.length()),
    }
}

/// A puller body's state label, from what drives it, in the words of [`drive_label`].
fn body_drive_label(world: &World, body: BodyId) -> String {
    let s = world.state();
    if world.model().bodies[body.index()].is_fixed() {
        "fixed".into()
    } else if let Some(d) = s.body_drive[body.index()] {
        format!("drive {:.2} m/s", d.velocity.length())
    } else {
        format!("force {:.0} N", s.body_force[body.index()].length())
    }
}

/// Direction a puller's marker points, rad: along its force or velocity target (+x when
/// fixed or still).
fn drive_heading(d: &Drive) -> f64 {
    let v = match d {
        Drive::Fixed => DVec2::ZERO,
        Drive::Force(f) => *f,
        Drive::Velocity { target, .. } => *target,
    };
    if v.length_squared() > 0.0 {
        v.y.atan2(v.x)
    } else {
        0.0
    }
}

/// Steps `world` until its time reaches `duration_s` (s) and returns the replay, recorded at
/// `frame_rate_hz` with [`WorldRecorder`] (first frame the world as given, last frame where
/// the run stopped). A step failure ends the run early: the replay then holds the frames up
/// to the failure and a `"world"` event saying what failed, so the replay shows how it went
/// wrong; the error itself is in the event's text.
pub fn from_world_run(
    world: &mut World,
    title: impl Into<String>,
    duration_s: f64,
    frame_rate_hz: f64,
) -> Result<Replay, ReplayError> {
    let mut rec = WorldRecorder::new(world, title, frame_rate_hz)?;
    rec.record(world)?;
    // Half a step of slack so that rounding in the summed time does not add a step.
    let end = duration_s - 0.5 * world.model().params.timestep;
    while world.time() < end {
        if let Err(e) = world.step() {
            let t = world.time();
            rec.recorder
                .push_event(t, "world", format!("step failed: {e}"))?;
            // The failed step's state may not be finite: end on the last good frame.
            return rec.recorder.finish();
        }
        rec.record(world)?;
    }
    rec.finish(world)
}
