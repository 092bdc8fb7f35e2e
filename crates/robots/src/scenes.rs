//! Built-in scenes in code (the lab's scenario files build the same things from TOML).

use crate::model::RobotSpec;
use crate::rig::{Rig, Robot};
use crate::sense::Sensors;
use control::Command;
use physics::{BodyDef, DVec2, RopeDef, RopeEnd, SolverParams, WorldBuilder};

/// A box of the group: size [length, width] m, pose [x m, y m, heading deg], mass kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSpec {
    /// [length, width], m.
    pub size: [f64; 2],
    /// [x m, y m, heading deg].
    pub pose: [f64; 3],
    /// Mass, kg.
    pub mass: f64,
}

/// The pre-bound scene: the rope already looped once round the group with its strands
/// crossing, Bonnie (west) and Clyde (east) at its ends facing the group, for ratcheting and
/// flossing before binding works.
#[derive(Debug, Clone, PartialEq)]
pub struct PreboundScene {
    /// The boxes.
    pub boxes: Vec<BoxSpec>,
    /// Floor friction of the boxes (μs, μk).
    pub box_floor_friction: (f64, f64),
    /// Radius of the circle the loop is laid on, m (it must clear the boxes).
    pub loop_radius_m: f64,
    /// Distance of each robot's centre from the group's centre, m.
    pub robot_distance_m: f64,
    /// Lateral offset of both robots from the group's centre line, m (flossing pulls off
    /// centre to turn the group).
    pub robot_offset_m: f64,
    /// Rope segments.
    pub segments: usize,
    /// Rope–box friction μ (the capstan's).
    pub rope_friction: f64,
    /// Batteries of Bonnie and Clyde, 0–1.
    pub battery: [f64; 2],
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Control rate, Hz.
    pub control_rate_hz: f64,
    /// Physics substeps per 1/60 s step.
    pub substeps: usize,
}

impl Default for PreboundScene {
    /// Three small boxes (0.45 × 0.3, 0.35 × 0.3, 0.4 × 0.3 m, 3 kg each, μs 0.5 / μk 0.4)
    /// flush in a 0.8 × 0.6 m group (1 mm gaps; the bound state the paper observes), the loop laid on a 0.6 m circle, the robots 2.2 m from the
    /// centre, 140 segments, μ_rope 0.3, full batteries, seed 1, 20 Hz, 32 substeps
    /// (at 16 the loop round the group blows up within a minute of flossing: a box at
    /// 50 m/s at t = 52 s, measured).
    fn default() -> Self {
        Self {
            boxes: vec![
                BoxSpec {
                    size: [0.45, 0.3],
                    pose: [-0.1755, 0.1505, 0.0],
                    mass: 3.0,
                },
                BoxSpec {
                    size: [0.35, 0.3],
                    pose: [0.2255, 0.1505, 0.0],
                    mass: 3.0,
                },
                BoxSpec {
                    size: [0.4, 0.3],
                    pose: [0.0, -0.1505, 0.0],
                    mass: 3.0,
                },
            ],
            box_floor_friction: (0.5, 0.4),
            loop_radius_m: 0.6,
            robot_distance_m: 2.2,
            robot_offset_m: 0.0,
            segments: 140,
            rope_friction: 0.3,
            battery: [1.0, 1.0],
            seed: 1,
            control_rate_hz: 20.0,
            substeps: 32,
        }
    }
}

/// Names of the pre-bound scene's robots, in order.
pub const PREBOUND_ROBOTS: [&str; 2] = ["Bonnie", "Clyde"];

impl PreboundScene {
    /// Builds the rig: boxes are bodies 0..n, Bonnie body n (west, facing east), Clyde body
    /// n+1 (east, facing west). The rope runs from Bonnie's front rim up to the top of the
    /// loop circle, once clockwise round it, and on to Clyde's front rim, so the strands
    /// cross at the top.
    pub fn build(&self) -> Result<Rig, physics::BuildError> {
        let mut b = WorldBuilder::new().params(SolverParams {
            substeps: self.substeps,
            ..SolverParams::default()
        });
        let mut boxes = Vec::new();
        for bx in &self.boxes {
            boxes.push(
                b.add_body(
                    BodyDef::rectangle(
                        bx.size[0],
                        bx.size[1],
                        bx.mass,
                        DVec2::new(bx.pose[0], bx.pose[1]),
                        bx.pose[2].to_radians(),
                    )
                    .with_floor_friction(self.box_floor_friction.0, self.box_floor_friction.1),
                ),
            );
        }
        let spec = RobotSpec::b14();
        let d = self.robot_distance_m;
        let y0 = self.robot_offset_m;
        let bonnie = b.add_body(spec.body_def(DVec2::new(-d, y0), 0.0));
        let clyde = b.add_body(spec.body_def(DVec2::new(d, y0), std::f64::consts::PI));
        let rim = spec.front_rim();
        let r = self.loop_radius_m;
        let mut path = vec![DVec2::new(-d + rim.x, y0)];
        let n = 48;
        for k in 0..=n {
            let a = std::f64::consts::FRAC_PI_2 - std::f64::consts::TAU * k as f64 / n as f64;
            path.push(DVec2::new(r * a.cos(), r * a.sin()));
        }
        path.push(DVec2::new(d - rim.x, y0));
        let mut rope = RopeDef::new(path, self.segments).with_ends(
            RopeEnd::Body {
                body: bonnie,
                local: rim,
            },
            RopeEnd::Body {
                body: clyde,
                local: rim,
            },
        );
        rope.body_friction = self.rope_friction;
        let rope = b.add_rope(rope);
        let world = b.build()?;
        let robots = [(bonnie, 0), (clyde, 1)]
            .into_iter()
            .map(|(body, k)| Robot {
                name: PREBOUND_ROBOTS[k].to_string(),
                spec,
                body,
                battery: self.battery[k],
                sensors: Sensors::new(self.seed, k),
                obs: Default::default(),
                cmd: Command::DORMANT,
                state: "dormant",
            })
            .collect();
        Ok(Rig::new(
            world,
            robots,
            boxes,
            Some(rope),
            self.control_rate_hz,
        ))
    }
}
