//! Scenarios: what a simulation run is made of, as an editable TOML file.
//!
//! A file is read into [`ScenarioFile`] (serde, unknown fields refused, so a typo is an
//! error), `--set FIELD=VALUE` overrides are applied to the TOML table before that, and
//! [`ScenarioFile::validate`] turns it into a [`Scenario`]: a scenario that parsed and
//! validated is one the physics can build. Every error names the field by its dotted path
//! (`box.2.mass`, `rope.segments`; boxes and pullers are numbered from 1).

mod overrides;
mod schema;

pub use overrides::apply_overrides;
pub use schema::{
    BoxSection, EndSpec, HoldSpec, PullerSection, RobotSection, RopeSection, ScenarioFile,
    WorldSection,
};

use analysis::boxes::{hull_perimeter, BoxDims};
use geom::{DVec2, Pose};
use physics::{
    BodyDef, Drive, MassSpec, PullerDef, RopeDef, RopeEnd, SolverParams, World, WorldBuilder,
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
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| err("file", format!("not valid TOML: {e}")))?;
    apply_overrides(&mut table, overrides)?;
    let file: ScenarioFile = table
        .try_into()
        .map_err(|e: toml::de::Error| err("file", e.message().to_string()))?;
    file.validate()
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

    /// Builds the physics world.
    pub fn build_world(&self) -> Result<World, ScenarioError> {
        self.build_parts().map(|(w, _, _)| w)
    }

    /// Builds the world with its robots as a [`robots::Rig`]: boxes are bodies 1..=n in
    /// file order, then the robots; each robot's sensor noise is seeded from `seed` and its
    /// number.
    pub fn build_rig(&self) -> Result<robots::Rig, ScenarioError> {
        let (world, bodies, rope) = self.build_parts()?;
        let f = &self.file;
        let rigs = f
            .robots
            .iter()
            .zip(&bodies)
            .enumerate()
            .map(|(k, (r, &body))| robots::Robot {
                name: r.name.clone(),
                spec: robots::RobotSpec::of(r.kind),
                body,
                battery: r.battery,
                sensors: robots::sense::Sensors::new(f.seed, k),
                obs: Default::default(),
                cmd: control::Command::DORMANT,
                state: "dormant",
            })
            .collect();
        Ok(robots::Rig::new(
            world,
            rigs,
            (0..f.boxes.len()).collect(),
            rope,
            f.control_rate_hz,
        ))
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
    fn build_parts(&self) -> Result<(World, Vec<usize>, Option<usize>), ScenarioError> {
        let f = &self.file;
        let mut b = WorldBuilder::new().params(SolverParams {
            timestep: f.world.dt,
            substeps: f.world.substeps,
            gravity: f.world.gravity,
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
            if bx.fixed {
                def.mass = MassSpec::Fixed;
            }
            b.add_body(def);
        }
        let mut robot_bodies = Vec::new();
        for r in &f.robots {
            let spec = robots::RobotSpec::of(r.kind);
            robot_bodies.push(
                b.add_body(spec.body_def(DVec2::new(r.pose[0], r.pose[1]), r.pose[2].to_radians())),
            );
        }
        for p in &f.pullers {
            let drive = match (p.fixed, p.force, p.velocity) {
                (true, _, _) => Drive::Fixed,
                (_, Some(force), _) => Drive::Force(DVec2::from(force)),
                (_, _, Some(v)) => Drive::Velocity {
                    target: DVec2::from(v),
                    max_force: DVec2::from(p.max_force.expect("validated")),
                },
                _ => unreachable!("validated: a puller has exactly one drive"),
            };
            b.add_puller(PullerDef {
                position: DVec2::from(p.position),
                mass: p.mass,
                drive,
            });
        }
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
                EndSpec::Puller(i) => RopeEnd::Puller(i - 1),
                EndSpec::Box { index, at } => RopeEnd::Body {
                    body: index - 1,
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
        let world = b.build().map_err(|e| match e {
            physics::BuildError::Invalid { field, reason } => err(field, reason),
        })?;
        Ok((world, robot_bodies, rope))
    }
}
