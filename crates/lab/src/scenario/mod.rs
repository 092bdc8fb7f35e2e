//! Scenarios: what a simulation run is made of, as an editable TOML file.
//!
//! A file is read into [`ScenarioFile`] (serde, unknown fields refused, so a typo is an
//! error), `--set FIELD=VALUE` overrides are applied to the TOML table before that, and
//! [`ScenarioFile::validate`] turns it into a [`Scenario`]: a scenario that parsed and
//! validated is one the physics can build. Every error names the field by its dotted path
//! (`box.2.mass`, `rope.segments`; boxes and pullers are numbered from 1).

pub mod faults;
pub mod generate;
mod overrides;
mod schema;
pub mod sensors;

pub use generate::{generate, GenerateParams, GeneratedScene, SceneSummary};
pub use overrides::apply_overrides;
pub use schema::{
    check_name, BindSection, BoxSection, EndSpec, HoldSpec, PullerSection, RobotSection,
    RopeSection, ScenarioFile, WorldSection, MAX_NAME_BYTES, PULLER_RADIUS_RANGE_M,
};

use analysis::boxes::{hull_perimeter, BoxDims};
use geom::{DVec2, Pose};
use physics::{
    BodyDef, BodyDrive, BodyId, Drive, DriveFrame, MassSpec, PullerDef, PullerId, RopeContact,
    RopeDef, RopeEnd, RopeId, SolverParams, World, WorldBuilder,
};

/// A scenario error: the field (dotted path) and why it was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct ScenarioError {
    /// Dotted path of the field, e.g. `box.2.mass`; `file` for the file as a whole.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

/// A [`ScenarioError`] for `field`.
pub fn err(field: impl Into<String>, reason: impl Into<String>) -> ScenarioError {
    ScenarioError {
        field: field.into(),
        reason: reason.into(),
    }
}

/// The built-in scenarios: (name, TOML text). `cordon scenarios` lists them.
pub const BUILT_IN: &[(&str, &str)] = &[
    (
        "tightening",
        include_str!("../../../../scenarios/tightening.toml"),
    ),
    (
        "tightening-drives",
        include_str!("../../../../scenarios/tightening-drives.toml"),
    ),
    ("lasso", include_str!("../../../../scenarios/lasso.toml")),
    (
        "prebound",
        include_str!("../../../../scenarios/prebound.toml"),
    ),
    ("paper", include_str!("../../../../scenarios/paper.toml")),
];

/// The TOML text of a built-in scenario.
pub fn built_in(name: &str) -> Option<&'static str> {
    BUILT_IN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Parses TOML text with `--set` overrides (each `FIELD=VALUE`) and validates it.
pub fn load(text: &str, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    parse(text, overrides)?.validate()
}

/// Parses TOML text with `--set` overrides into a [`ScenarioFile`], not yet validated: a
/// caller that sets fields TOML cannot spell (a seed above 2⁶³ − 1) sets them here, then
/// calls [`ScenarioFile::validate`].
pub fn parse(text: &str, overrides: &[String]) -> Result<ScenarioFile, ScenarioError> {
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| err("file", format!("not valid TOML: {e}")))?;
    apply_overrides(&mut table, overrides)?;
    refuse_replaced_fields(&table)?;
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let field = dotted_path(e.path());
        let reason = e.into_inner().message().to_string();
        if field.is_empty() {
            err("file", reason)
        } else {
            err(&field, reason)
        }
    })
}

/// Refuses a field that a physical one replaced, naming its replacement (serde alone would
/// only say the field is unknown).
fn refuse_replaced_fields(table: &toml::Table) -> Result<(), ScenarioError> {
    let world = table.get("world").and_then(|w| w.as_table());
    if world.is_some_and(|w| w.contains_key("rope_drift_rate")) {
        return Err(err(
            "world.rope_drift_rate",
            "replaced by world.rope_damping_time, the rope's damping as a time, s: a drift \
             rate β at h = dt/substeps is the damping time h·(1/β − 1) (β = 0.4 at 16 \
             substeps of 1/60 s is 1.5625e-3 s)"
                .to_string(),
        ));
    }
    Ok(())
}

/// A deserializer's path in the scenario's own spelling: dotted, arrays of tables counted
/// from 1 (`box.2.mass`), as `--set` takes them.
fn dotted_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    path.iter()
        .filter_map(|seg| match seg {
            Segment::Seq { index } => Some((index + 1).to_string()),
            Segment::Map { key } => Some(key.clone()),
            Segment::Enum { variant } => Some(variant.clone()),
            Segment::Unknown => None,
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// What the world made of a file's `[[puller]]`: a point puller or a body.
///
/// A puller body is a disk (the file's `radius`, `mass`, its own floor friction, the
/// default box contact friction 0.4) added after the boxes and robots, in file order,
/// facing along its force or velocity target, with the rope tied at its centre. The rope meets it only where taut, as it meets a robot
/// ([`RopeContact::WhenTaut`]), and never near its own tie
/// ([`physics::RopeModel::tie_clearance`]). Its drive:
/// - `fixed`: an immovable body (a post; `mass` unused, as for a point puller);
/// - `force`: a constant external force on its centre, set when the world is built;
/// - `velocity` + `max_force`: a [`BodyDrive`] in the **world** frame with the same per-axis
///   limits as a point puller's [`Drive::Velocity`]. The world frame, not the body's, so
///   that a box rubbing the disk and spinning it does not turn the drive's axes; the disk
///   keeps its inertia (a turning rim against a box is real contact friction), and the
///   drive holds its heading with at most `radius · max(max_force)` N·m, the most its
///   wheels could push at the rim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PullerSlot {
    /// A point puller: index among the world's pullers.
    Point(usize),
    /// A puller body: index among the world's bodies.
    Body(usize),
}

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// What was read (after overrides).
    pub file: ScenarioFile,
}

impl Scenario {
    /// Simulated duration, s.
    pub fn duration(&self) -> f64 {
        self.file.world.duration
    }

    /// Box dimensions, in file order.
    pub fn box_dims(&self) -> Vec<BoxDims> {
        self.file
            .boxes
            .iter()
            .map(|b| BoxDims::new(b.size[0], b.size[1]).expect("validated"))
            .collect()
    }

    /// Initial box poses (heading in radians).
    pub fn box_poses(&self) -> Vec<Pose> {
        self.file
            .boxes
            .iter()
            .map(|b| Pose::new(b.pose[0], b.pose[1], b.pose[2].to_radians()))
            .collect()
    }

    /// Hull perimeter of the boxes at the start, m.
    pub fn start_perimeter(&self) -> f64 {
        hull_perimeter(&self.box_dims(), &self.box_poses())
    }

    /// What each `[[puller]]` is in the world built from this scenario, in file order.
    pub fn puller_slots(&self) -> Vec<PullerSlot> {
        let f = &self.file;
        let (mut points, mut bodies) = (0, f.boxes.len() + f.robots.len());
        f.pullers
            .iter()
            .map(|p| {
                let (counter, slot): (&mut usize, fn(usize) -> PullerSlot) = match p.radius {
                    Some(_) => (&mut bodies, PullerSlot::Body),
                    None => (&mut points, PullerSlot::Point),
                };
                *counter += 1;
                slot(*counter - 1)
            })
            .collect()
    }

    /// Number of bodies before the puller bodies: the boxes, then the robots.
    pub fn non_puller_bodies(&self) -> usize {
        self.file.boxes.len() + self.file.robots.len()
    }

    /// The faults this scenario's trial (its `seed`) draws; `None` without `[faults]`.
    pub fn fault_draw(&self) -> Option<faults::FaultDraw> {
        let f = &self.file;
        let names: Vec<String> = f.robots.iter().map(|r| r.name.clone()).collect();
        f.faults
            .as_ref()
            .map(|fa| fa.draw(f.seed, &names, f.boxes.len(), self.patch_region()))
    }

    /// The default region of floor patches' centres, [x0, y0, x1, y1] m: the rectangle
    /// holding the boxes' and robots' start positions, grown by
    /// [`faults::PATCH_REGION_MARGIN_M`] (a unit square about the origin grown so when there
    /// are neither).
    pub fn patch_region(&self) -> [f64; 4] {
        let f = &self.file;
        let points = f
            .boxes
            .iter()
            .map(|b| [b.pose[0], b.pose[1]])
            .chain(f.robots.iter().map(|r| [r.pose[0], r.pose[1]]));
        let mut r = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for [x, y] in points {
            r = [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)];
        }
        if r[0] > r[2] {
            r = [0.0; 4];
        }
        let m = faults::PATCH_REGION_MARGIN_M;
        [r[0] - m, r[1] - m, r[2] + m, r[3] + m]
    }

    /// The file with its drawn faults applied: robot batteries, box floor friction (μk kept
    /// at the box's μk/μs ratio), rope friction.
    fn faulted_file(&self) -> std::borrow::Cow<'_, ScenarioFile> {
        let Some(d) = self.fault_draw() else {
            return std::borrow::Cow::Borrowed(&self.file);
        };
        let mut f = self.file.clone();
        if let Some(levels) = &d.battery_start {
            for r in &mut f.robots {
                if let Some(&l) = levels.get(&r.name) {
                    r.battery = l;
                }
            }
        }
        if let Some(mus) = &d.box_floor_static_friction {
            let (ws, wk) = (
                f.world.floor_static_friction,
                f.world.floor_kinetic_friction,
            );
            for (b, &mu) in f.boxes.iter_mut().zip(mus) {
                let s = b.static_friction.unwrap_or(ws);
                let k = b.kinetic_friction.unwrap_or(wk);
                let ratio = if s > 0.0 {
                    (k / s).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                b.static_friction = Some(mu);
                b.kinetic_friction = Some(mu * ratio);
            }
        }
        if let (Some(mu), Some(rope)) = (d.rope_friction, f.rope.as_mut()) {
            rope.friction = mu;
        }
        if let Some(mus) = &d.rope_friction_by_box {
            for (b, &mu) in f.boxes.iter_mut().zip(mus) {
                b.rope_friction = Some(mu);
            }
        }
        std::borrow::Cow::Owned(f)
    }

    /// Builds the physics world.
    pub fn build_world(&self) -> Result<World, ScenarioError> {
        self.build_parts().map(|(w, _, _)| w)
    }

    /// Builds the world with its robots as a [`robots::Rig`]: boxes are bodies 1..=n in
    /// file order, then the robots; each robot's sensor noise is seeded from `seed` and its
    /// number.
    pub fn build_rig(&self) -> Result<robots::Rig, ScenarioError> {
        let (world, bodies, rope) = self.build_parts()?;
        let faulted = self.faulted_file();
        let f: &ScenarioFile = &faulted;
        let battery = f.faults.as_ref().and_then(|fa| fa.battery);
        let noise = f.faults.as_ref().and_then(|fa| fa.sensors);
        let drawn = self.fault_draw().unwrap_or_default();
        let rigs = f
            .robots
            .iter()
            .zip(&bodies)
            .enumerate()
            .map(|(k, (r, &body))| {
                let mut spec = self.robot_spec(r.kind);
                if let (Some(k), Some(sc)) = (drawn.scanner_noise, spec.scanner.as_mut()) {
                    sc.noise_m *= k;
                }
                if let (Some(k), Some(det)) = (drawn.rope_noise, spec.rope_detector.as_mut()) {
                    det.noise_m *= k;
                }
                let mut robot =
                    robots::Robot::new(r.name.clone(), spec, body, r.battery, f.seed, k);
                if let Some(b) = battery.filter(|b| b.drain > 0.0) {
                    robot.drain = Some(robots::battery::Drain {
                        capacity_j: b.capacity_j,
                        drain: b.drain,
                    });
                }
                if let Some(n) = noise {
                    robot.sensors = robots::sense::Sensors::with_noise(
                        f.seed,
                        k,
                        robots::sense::NoiseScale {
                            odometry_drift: n.odometry_drift,
                            velocity_noise: n.velocity_noise,
                            sonar_m: drawn.sonar_noise_m.unwrap_or(0.0),
                        },
                    );
                }
                robot
            })
            .collect();
        Ok(robots::Rig::new(
            world,
            rigs,
            // The boxes are the world's first bodies, in file order (`build_parts`).
            (0..f.boxes.len()).map(BodyId::from_index).collect(),
            rope,
            f.control_rate_hz,
        ))
    }

    /// The numbers of binding: its delays and timeouts derived from this scene
    /// ([`Scenario::bind_scene`], `robots::tasks::BindParams::for_scene`), with the
    /// scenario's `[bind]` fields.
    pub fn bind_params(&self) -> robots::tasks::BindParams {
        let scene = self.bind_scene().unwrap_or(robots::tasks::BindScene::EMPTY);
        let mut p = robots::tasks::BindParams::for_scene(&scene);
        p.ben.park = self.file.bind.ben_park_m;
        p
    }

    /// The distances binding's timing is derived from: the rope's start robot (Bonnie), its
    /// end robot (Clyde) and the first robot with a gripper (Ben), each from the centre of
    /// the boxes' corners' bounding box, m, at the start. `None` without boxes or without
    /// those three robots.
    pub fn bind_scene(&self) -> Option<robots::tasks::BindScene> {
        let f = &self.file;
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for b in &f.boxes {
            let (c, s) = (b.pose[2].to_radians().cos(), b.pose[2].to_radians().sin());
            for (u, v) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                let (x, y) = (0.5 * b.size[0] * u, 0.5 * b.size[1] * v);
                let p = [b.pose[0] + c * x - s * y, b.pose[1] + s * x + c * y];
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        if f.boxes.is_empty() {
            return None;
        }
        let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let from = |r: &RobotSection| (r.pose[0] - centre[0]).hypot(r.pose[1] - centre[1]);
        let (bonnie, clyde) = self.rope_robots()?;
        let ben = f
            .robots
            .iter()
            .enumerate()
            .find(|(k, r)| *k != bonnie && *k != clyde && self.robot_spec(r.kind).gripper)?;
        Some(robots::tasks::BindScene {
            clyde_radius_m: from(&f.robots[clyde]),
            bonnie_radius_m: from(&f.robots[bonnie]),
            ben_distance_m: from(ben.1),
        })
    }

    /// The protocols' numbers of this scenario's plan: `[ratchet]`, `[floss]`, `[bind]`.
    pub fn plan_params(&self) -> robots::plan::PlanParams {
        robots::plan::PlanParams {
            ratchet: self.file.ratchet,
            floss: self.file.floss,
            bind: self.bind_params(),
        }
    }

    /// The spec of a robot of `kind` in this scenario: the kind's, with `[sensors]` applied.
    pub fn robot_spec(&self, kind: robots::RobotKind) -> robots::RobotSpec {
        self.file
            .sensors
            .unwrap_or_default()
            .apply(robots::RobotSpec::of(kind))
    }

    /// The robot holding the rope's start and the one holding its end (indices among the
    /// robots), if both exist.
    pub fn rope_robots(&self) -> Option<(usize, usize)> {
        let r = &self.file.robots;
        let s = r.iter().position(|x| x.holds == HoldSpec::Start)?;
        let e = r.iter().position(|x| x.holds == HoldSpec::End)?;
        Some((s, e))
    }

    /// The world, the robots' body indices and the rope's index.
    fn build_parts(&self) -> Result<(World, Vec<BodyId>, Option<RopeId>), ScenarioError> {
        let faulted = self.faulted_file();
        let f: &ScenarioFile = &faulted;
        let mut b = WorldBuilder::new().params(SolverParams {
            timestep: f.world.dt,
            substeps: f.world.substeps,
            gravity: f.world.gravity,
            rope_corner_radius: f.world.rope_corner_radius,
            rope_drift_projection: f.world.rope_drift_projection,
            rope_damping_time: f.world.rope_damping_time,
            rope_segment_contact: f.world.rope_segment_contact,
            rope_hold_resting: f.world.rope_hold_resting,
            ..SolverParams::default()
        });
        for bx in &f.boxes {
            let mut def = BodyDef::rectangle(
                bx.size[0],
                bx.size[1],
                bx.mass,
                DVec2::new(bx.pose[0], bx.pose[1]),
                bx.pose[2].to_radians(),
            )
            .with_floor_friction(
                bx.static_friction.unwrap_or(f.world.floor_static_friction),
                bx.kinetic_friction
                    .unwrap_or(f.world.floor_kinetic_friction),
            );
            def.contact_friction = bx.contact_friction;
            def.corner_radius = bx.corner_radius;
            def.rope_friction = bx.rope_friction;
            if bx.fixed {
                def.mass = MassSpec::Fixed;
            }
            b.add_body(def);
        }
        let mut robot_bodies = Vec::new();
        for r in &f.robots {
            let spec = robots::RobotSpec::of(r.kind);
            let mut def = spec.body_def(DVec2::new(r.pose[0], r.pose[1]), r.pose[2].to_radians());
            // A robot's floor friction is its drive's rolling resistance, not a property of
            // the floor; the patches reach its tyres through its drive's limits instead
            // (`robots::drive_for`'s grip).
            def.on_floor_patches = false;
            robot_bodies.push(b.add_body(def));
        }
        if let Some(patches) = self.fault_draw().and_then(|d| d.floor_patches) {
            for p in patches {
                b.add_floor_patch(physics::FloorPatch {
                    centre: DVec2::new(p.x_m, p.y_m),
                    radius: p.radius_m,
                    scale: p.friction_scale,
                });
            }
        }
        // Puller bodies' drives are set once the world exists; (body, drive) for each.
        let mut body_drives = Vec::new();
        for (k, p) in f.pullers.iter().enumerate() {
            let drive = match (p.fixed, p.force, p.velocity) {
                (true, _, _) => Drive::Fixed,
                (_, Some(force), _) => Drive::Force(DVec2::from(force)),
                (_, _, Some(v)) => Drive::Velocity {
                    target: DVec2::from(v),
                    max_force: DVec2::from(p.max_force.expect("validated")),
                },
                _ => unreachable!("validated: a puller has exactly one drive"),
            };
            let position = DVec2::from(p.position);
            match p.radius {
                None => {
                    b.add_puller(PullerDef {
                        position,
                        mass: p.mass,
                        drive,
                    });
                }
                Some(radius) => {
                    let (mu_s, mu_k) = p.floor_friction();
                    let mut def =
                        BodyDef::disk(radius, p.mass, position).with_floor_friction(mu_s, mu_k);
                    def.rope_contact = RopeContact::WhenTaut;
                    // A puller is a stand-in for a hand, not an object on the floor.
                    def.on_floor_patches = false;
                    // Facing along its drive, as a point puller's marker is drawn: the
                    // heading changes nothing else (a disk, tied at its centre, driven in
                    // the world frame).
                    let along = match drive {
                        Drive::Fixed => DVec2::ZERO,
                        Drive::Force(f) => f,
                        Drive::Velocity { target, .. } => target,
                    };
                    if along != DVec2::ZERO {
                        def.heading = along.y.atan2(along.x);
                    }
                    if drive == Drive::Fixed {
                        def.mass = MassSpec::Fixed;
                    }
                    body_drives.push((k, b.add_body(def), drive, radius));
                }
            }
        }
        let slots = self.puller_slots();
        let mut rope = None;
        if let Some(r) = &f.rope {
            let holder = |which: HoldSpec| {
                f.robots
                    .iter()
                    .position(|x| x.holds == which)
                    .map(|k| RopeEnd::Body {
                        body: robot_bodies[k],
                        local: robots::RobotSpec::of(f.robots[k].kind)
                            .rim_at(f.robots[k].tie_deg.to_radians()),
                    })
            };
            let end = |e: &EndSpec| match e {
                EndSpec::Free => RopeEnd::Free,
                EndSpec::Puller(i) => match slots[i - 1] {
                    PullerSlot::Point(k) => RopeEnd::Puller(PullerId::from_index(k)),
                    PullerSlot::Body(body) => RopeEnd::Body {
                        body: BodyId::from_index(body),
                        local: DVec2::ZERO,
                    },
                },
                EndSpec::Box { index, at } => RopeEnd::Body {
                    body: BodyId::from_index(index - 1),
                    local: DVec2::from(*at),
                },
            };
            let mut def =
                RopeDef::new(r.path.iter().map(|&p| DVec2::from(p)).collect(), r.segments)
                    .with_ends(
                        holder(HoldSpec::Start).unwrap_or_else(|| end(&r.start)),
                        holder(HoldSpec::End).unwrap_or_else(|| end(&r.end)),
                    );
            def.length = r.length;
            def.linear_density = r.linear_density;
            def.radius = r.radius;
            def.axial_stiffness = r.stiffness;
            def.body_friction = r.friction;
            def.floor_friction = r.floor_friction;
            rope = Some(b.add_rope(def));
        }
        let mut world = b.build().map_err(|e| match e {
            physics::BuildError::Invalid { field, reason } => err(field, reason),
        })?;
        for (k, body, drive, radius) in body_drives {
            match drive {
                Drive::Fixed => {}
                Drive::Force(force) => world.set_body_wrench(body, force, 0.0),
                Drive::Velocity { target, max_force } => {
                    let ok = world.set_body_drive(
                        body,
                        Some(BodyDrive {
                            velocity: target,
                            angular_velocity: 0.0,
                            max_force,
                            max_torque: radius * max_force.max_element(),
                            frame: DriveFrame::World,
                        }),
                    );
                    if !ok {
                        return Err(err(
                            format!("puller.{}.max_force", k + 1),
                            "the physics refused this drive (a limit is negative or not finite)",
                        ));
                    }
                }
            }
        }
        Ok((world, robot_bodies, rope))
    }
}
