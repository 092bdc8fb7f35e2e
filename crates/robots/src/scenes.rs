//! Built-in scenes in code (the lab's scenario files build the same things from TOML).

use crate::model::RobotSpec;
use crate::rig::{Rig, Robot};
use physics::{BodyDef, DVec2, RopeDef, RopeEnd, RopeModelOptions, SolverParams, WorldBuilder};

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
/// flossing without binding first.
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
    /// The rope model (default [`RopeModelOptions::DEFAULT`]; docs/physics.md, *The rope
    /// model*, for the others).
    pub rope_model: RopeModelOptions,
}

impl Default for PreboundScene {
    /// Three small boxes (0.45 × 0.3, 0.35 × 0.3, 0.4 × 0.3 m, 3 kg each, μs 0.5 / μk 0.4)
    /// flush in a 0.8 × 0.6 m group (1 mm gaps; the bound state the paper observes), the loop laid on a 0.6 m circle, the robots 2.2 m from the
    /// centre, 140 segments, μ_rope 0.3, full batteries, seed 1, 20 Hz, 16 substeps (the
    /// plans succeed as at 32, at half the cost).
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
            substeps: 16,
            rope_model: RopeModelOptions::DEFAULT,
        }
    }
}

/// Adds `boxes` to `b` with floor friction (μs, μk); their body indices, in order.
fn add_boxes(b: &mut WorldBuilder, boxes: &[BoxSpec], (mu_s, mu_k): (f64, f64)) -> Vec<usize> {
    boxes
        .iter()
        .map(|bx| {
            b.add_body(
                BodyDef::rectangle(
                    bx.size[0],
                    bx.size[1],
                    bx.mass,
                    DVec2::new(bx.pose[0], bx.pose[1]),
                    bx.pose[2].to_radians(),
                )
                .with_floor_friction(mu_s, mu_k),
            )
        })
        .collect()
}

/// Names of the pre-bound scene's robots, in order.
pub const PREBOUND_ROBOTS: [&str; 2] = ["Bonnie", "Clyde"];

impl PreboundScene {
    /// Builds the rig: boxes are bodies 0..n, Bonnie body n (west, facing east), Clyde body
    /// n+1 (east, facing west). The rope runs from Bonnie's front rim up to the top of the
    /// loop circle, once clockwise round it, and on to Clyde's front rim, so the strands
    /// cross at the top.
    pub fn build(&self) -> Result<Rig, physics::BuildError> {
        let mut b = WorldBuilder::new().params(
            SolverParams {
                substeps: self.substeps,
                ..SolverParams::default()
            }
            .with_rope_model(self.rope_model),
        );
        let boxes = add_boxes(&mut b, &self.boxes, self.box_floor_friction);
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
            .map(|(body, k)| {
                Robot::new(
                    PREBOUND_ROBOTS[k],
                    spec,
                    body,
                    self.battery[k],
                    self.seed,
                    k,
                )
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

/// A robot of the paper scene: where it starts and where the rope is tied to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// [x m, y m, heading deg].
    pub pose: [f64; 3],
    /// Battery, 0–1.
    pub battery: f64,
    /// Where the rope's end is tied on its waist rim, degrees from straight ahead
    /// (counter-clockwise); `None`: not tied.
    pub tie_deg: Option<f64>,
}

/// The paper's experiment (section 2, Figure 1): three boxes, Bonnie and Clyde at the ends
/// of a 5.5 m rope that runs straight past the group's south side, Ben (the Pioneer helper)
/// waiting south-west of the group.
///
/// The paper gives no box sizes. cordon uses the pre-bound scene's group (0.45 × 0.3,
/// 0.35 × 0.3 and 0.4 × 0.3 m, flush in a 0.8 × 0.6 m block, hull perimeter 2.8 m): a
/// 5.5 m rope wrapped three sides round it (2.2 m) leaves 3.3 m for the two strands, so
/// Clyde's arc stays within about 1.5 m of the group and the crossing within reach.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperScene {
    /// The boxes.
    pub boxes: Vec<BoxSpec>,
    /// Floor friction of the boxes (μs, μk).
    pub box_floor_friction: (f64, f64),
    /// Rope length, m.
    pub rope_length_m: f64,
    /// Rope segments.
    pub segments: usize,
    /// Points the rope's initial path runs through between Bonnie and Clyde, [x, y] m.
    pub rope_via: Vec<[f64; 2]>,
    /// Rope–box friction μ.
    pub rope_friction: f64,
    /// Bonnie (holds the rope's start), Clyde (its end), Ben (the helper, not tied).
    pub robots: [Placement; 3],
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Control rate, Hz.
    pub control_rate_hz: f64,
    /// Physics substeps per 1/60 s step.
    pub substeps: usize,
    /// The rope model (default [`RopeModelOptions::DEFAULT`]; docs/physics.md, *The rope
    /// model*, for the others).
    pub rope_model: RopeModelOptions,
}

/// Names of the paper scene's robots, in order.
pub const PAPER_ROBOTS: [&str; 3] = ["Bonnie", "Clyde", "Ben"];

impl Default for PaperScene {
    /// The pre-bound scene's boxes; Bonnie at (−2.8, −0.45) facing north, the rope tied at
    /// her right rim; the rope laid under the group (through (∓0.3, −0.42)) to Clyde, who
    /// faces north with it tied at his left rim, 0.3 m of it slack (his calibration's
    /// quarter turn swings the tie point round his back, which a taut rope would not
    /// allow); Ben at (−1.0, −1.5) facing north. Each circling robot has the group on the
    /// side its rope is tied: Clyde on his left (counter-clockwise), Bonnie on her right.
    ///
    /// Bonnie stands 0.45 m south of the group's centre so that Clyde's 180° circle ends
    /// short of her strand, "less than two feet from the length of rope running from Bonnie
    /// to the box nearest to her", and his 45° move crosses it. At (−2.8, −0.15) he would end
    /// his circle on top of it (0.10 m from his centre), leaving no crossing to fail.
    fn default() -> Self {
        let pre = PreboundScene::default();
        let (slack, length) = (0.3, 5.5);
        let r = RobotSpec::b14().radius_m;
        let bonnie = [-2.8, -0.45];
        let via = vec![[-0.3, -0.42], [0.3, -0.42]];
        // Clyde where the rope, run Bonnie → via → Clyde's left rim, is `slack` short of
        // its length.
        let first = (bonnie[0] + r - via[0][0]).hypot(bonnie[1] - via[0][1]);
        let clyde_x = via[1][0] + (length - slack - first - (via[1][0] - via[0][0])) + r;
        Self {
            boxes: pre.boxes,
            box_floor_friction: pre.box_floor_friction,
            rope_length_m: length,
            segments: 140,
            rope_via: via.clone(),
            rope_friction: pre.rope_friction,
            robots: [
                Placement {
                    pose: [bonnie[0], bonnie[1], 90.0],
                    battery: 1.0,
                    tie_deg: Some(-90.0),
                },
                Placement {
                    pose: [clyde_x, via[1][1], 90.0],
                    battery: 1.0,
                    tie_deg: Some(90.0),
                },
                Placement {
                    pose: [-1.0, -1.5, 90.0],
                    battery: 1.0,
                    tie_deg: None,
                },
            ],
            seed: 1,
            control_rate_hz: 20.0,
            substeps: 16,
            rope_model: RopeModelOptions::DEFAULT,
        }
    }
}

impl PaperScene {
    /// Builds the rig: boxes are bodies 0..n, then Bonnie, Clyde, Ben (robots 0, 1, 2). The
    /// rope runs from Bonnie's tie point through the `rope_via` points to Clyde's, its length
    /// `rope_length_m`.
    pub fn build(&self) -> Result<Rig, physics::BuildError> {
        let mut b = WorldBuilder::new().params(
            SolverParams {
                substeps: self.substeps,
                ..SolverParams::default()
            }
            .with_rope_model(self.rope_model),
        );
        let boxes = add_boxes(&mut b, &self.boxes, self.box_floor_friction);
        let specs = [RobotSpec::b14(), RobotSpec::b14(), RobotSpec::pioneer()];
        let bodies: Vec<usize> = self
            .robots
            .iter()
            .zip(&specs)
            .map(|(p, spec)| {
                b.add_body(spec.body_def(DVec2::new(p.pose[0], p.pose[1]), p.pose[2].to_radians()))
            })
            .collect();
        let tie = |k: usize| {
            let p = &self.robots[k];
            let local = specs[k].rim_at(p.tie_deg.unwrap_or(0.0).to_radians());
            let world = DVec2::new(p.pose[0], p.pose[1])
                + local.rotate(DVec2::from_angle(p.pose[2].to_radians()));
            (local, world)
        };
        let (l0, w0) = tie(0);
        let (l1, w1) = tie(1);
        let mut path = vec![w0];
        path.extend(self.rope_via.iter().map(|v| DVec2::new(v[0], v[1])));
        path.push(w1);
        let mut rope = RopeDef::new(path, self.segments).with_ends(
            RopeEnd::Body {
                body: bodies[0],
                local: l0,
            },
            RopeEnd::Body {
                body: bodies[1],
                local: l1,
            },
        );
        rope.length = Some(self.rope_length_m);
        rope.body_friction = self.rope_friction;
        let rope = b.add_rope(rope);
        let world = b.build()?;
        let robots = (0..3)
            .map(|k| {
                Robot::new(
                    PAPER_ROBOTS[k],
                    specs[k],
                    bodies[k],
                    self.robots[k].battery,
                    self.seed,
                    k,
                )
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
