//! Sensors: what each robot's [`Observation`] is made of, built from the world but holding
//! only what the robot's own hardware would measure.
//!
//! - **Odometry**: the wheel encoders measure the body's forward speed and turn rate (the
//!   wheels roll only along the heading, so sideways skid is invisible: odometry is blind to
//!   slip), each with a per-robot scale error drawn once (σ 1 % forward, 2 % turning: the
//!   drift) and white noise per reading (σ 5 mm/s, 0.005 rad/s); the pose is integrated from
//!   them every physics step, in the robot's own frame (start = origin, heading 0).
//! - **Bump ring**: a sector closes when a box or another robot is within `bump_range_m` of
//!   the outline in that sector's direction.
//! - **Claw touch** (gripper only): left or right closes when a rope node touches the front
//!   of the tool within 1 cm, on that side.
//! - **Sonar**: each transducer reports the nearest box or other robot within its cone
//!   (`RobotSpec::sonar_beam_rad`, a fan of rays from the centre 2.5° apart at most), up to
//!   the range, less the B14's radius; noiseless unless a fault gives it Gaussian noise per
//!   reading ([`NoiseScale::sonar_m`]; an echo stays an echo, noise does not make one).
//!
//! - **Range scanner** (`RobotSpec::scanner`, not a sensor of the paper's robots): a fan of
//!   rays from the centre across its field of view, each reading the nearest box or other
//!   robot within range plus Gaussian noise, and the code of the band a robot wears (its
//!   number from 1). Swept only when the controller asks (`Controller::wants_scan`).
//! - **Rope detector** (`RobotSpec::rope_detector`, not a sensor of the paper's robots):
//!   the rope's nodes within its range and field of view whose line of sight from the
//!   robot's centre no box or other robot crosses (the last 2 cm before the node excepted:
//!   a rope lies against the faces it touches), each with Gaussian noise per axis. Looked
//!   with only when the controller asks.
//!
//! Noise is drawn from ChaCha8 streams seeded from the scenario seed and the robot's index
//! (one for the encoders, one for the scanner and rope detector, so that looking does not
//! shift the encoders' draws, one for the sonar), so a run is deterministic for a seed.

use crate::model::{RobotKind, RobotSpec};
use control::{Observation, OdoPose};
use physics::{BodyId, DVec2, RopeId, Shape, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Standard deviations of the encoder noise.
const FORWARD_NOISE_MPS: f64 = 0.005;
const TURN_NOISE_RADPS: f64 = 0.005;
const FORWARD_SCALE_SIGMA: f64 = 0.01;
const TURN_SCALE_SIGMA: f64 = 0.02;

/// Scale factors of the default encoder noise (1: the defaults above; 0: none), each ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseScale {
    /// Of the odometry drift: the σ of the per-robot scale errors (1 % forward, 2 % turning).
    pub odometry_drift: f64,
    /// Of the white noise per reading (σ 5 mm/s forward, 0.005 rad/s turning).
    pub velocity_noise: f64,
    /// σ of the sonar's Gaussian noise per reading, m (absolute: the sonar's default is
    /// noiseless, so there is nothing to scale). Default 0.
    pub sonar_m: f64,
}

impl NoiseScale {
    /// The defaults.
    pub const DEFAULT: NoiseScale = NoiseScale {
        odometry_drift: 1.0,
        velocity_noise: 1.0,
        sonar_m: 0.0,
    };
}

/// One robot's sensor state: its odometry integrator and noise stream.
#[derive(Debug, Clone)]
pub struct Sensors {
    rng: ChaCha8Rng,
    noise: NoiseScale,
    forward_scale: f64,
    turn_scale: f64,
    pose: OdoPose,
    /// Encoder readings summed over the current control period, and their count.
    sum_forward: f64,
    sum_turn: f64,
    samples: u32,
    last_forward: f64,
    last_turn: f64,
    /// What the sonar's rays can meet, rebuilt each observation (kept to reuse its buffer).
    ray_targets: Vec<RayTarget>,
    /// The scanner's and rope detector's noise stream.
    look_rng: ChaCha8Rng,
    /// The sonar's noise stream (drawn from only when `noise.sonar_m` > 0).
    sonar_rng: ChaCha8Rng,
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller.
    let u1: f64 = rng.gen_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl Sensors {
    /// Sensors for robot number `index` of a run seeded with `seed`.
    pub fn new(seed: u64, index: usize) -> Self {
        Self::with_noise(seed, index, NoiseScale::DEFAULT)
    }

    /// Sensors for robot number `index` of a run seeded with `seed`, their noise scaled by
    /// `noise` (the same draws as [`Sensors::new`], scaled).
    pub fn with_noise(seed: u64, index: usize, noise: NoiseScale) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(
            seed ^ (0x9e37_79b9_7f4a_7c15u64.wrapping_mul(index as u64 + 1)),
        );
        let forward_scale = 1.0 + FORWARD_SCALE_SIGMA * noise.odometry_drift * normal(&mut rng);
        let turn_scale = 1.0 + TURN_SCALE_SIGMA * noise.odometry_drift * normal(&mut rng);
        Self {
            rng,
            noise,
            forward_scale,
            turn_scale,
            pose: OdoPose::default(),
            sum_forward: 0.0,
            sum_turn: 0.0,
            samples: 0,
            last_forward: 0.0,
            last_turn: 0.0,
            ray_targets: Vec::new(),
            look_rng: ChaCha8Rng::seed_from_u64(
                seed ^ (0x5851_f42d_4c95_7f2du64.wrapping_mul(index as u64 + 1)),
            ),
            sonar_rng: ChaCha8Rng::seed_from_u64(
                seed ^ (0x2545_f491_4f6c_dd1du64.wrapping_mul(index as u64 + 1)),
            ),
        }
    }

    /// The noise scales these sensors were built with.
    pub fn noise(&self) -> NoiseScale {
        self.noise
    }

    /// The odometry pose now.
    pub fn odometry(&self) -> OdoPose {
        self.pose
    }

    /// Reads the encoders of body `body` after a physics step of `dt` s and integrates.
    pub fn integrate(&mut self, world: &World, body: BodyId, dt: f64) {
        let s = world.state();
        let a = s.body_angle[body.index()];
        let v = s.body_velocity[body.index()];
        let forward = v.x * a.cos() + v.y * a.sin();
        let vn = self.noise.velocity_noise;
        let f = forward * self.forward_scale + FORWARD_NOISE_MPS * vn * normal(&mut self.rng);
        let w = s.body_angular_velocity[body.index()] * self.turn_scale
            + TURN_NOISE_RADPS * vn * normal(&mut self.rng);
        let mid = self.pose.heading + 0.5 * w * dt;
        self.pose.x += f * dt * mid.cos();
        self.pose.y += f * dt * mid.sin();
        self.pose.heading += w * dt;
        self.sum_forward += f;
        self.sum_turn += w;
        self.samples += 1;
    }

    /// The measured speeds over the control period now ending (mean of its readings), and
    /// starts the next period.
    fn take_speeds(&mut self) -> (f64, f64) {
        if self.samples > 0 {
            self.last_forward = self.sum_forward / self.samples as f64;
            self.last_turn = self.sum_turn / self.samples as f64;
        }
        self.sum_forward = 0.0;
        self.sum_turn = 0.0;
        self.samples = 0;
        (self.last_forward, self.last_turn)
    }

    /// Builds the observation of robot `me` (body `body`, spec `spec`, `battery` 0–1) into
    /// `obs`, reusing its buffers. `others` are the bodies of the other robots and
    /// `other_markers` the codes of the bands they wear; `look`: sweep the scanner and the
    /// rope detector too.
    #[allow(clippy::too_many_arguments)]
    pub fn observe(
        &mut self,
        world: &World,
        body: BodyId,
        spec: &RobotSpec,
        battery: f64,
        boxes: &[BodyId],
        others: &[BodyId],
        other_markers: &[u8],
        rope: Option<RopeId>,
        look: bool,
        obs: &mut Observation,
    ) {
        let (f, w) = self.take_speeds();
        let s = world.state();
        let c = s.body_position[body.index()];
        let a = s.body_angle[body.index()];
        obs.time_s = world.time();
        obs.odometry = self.pose;
        obs.forward_velocity_mps = f;
        obs.lateral_velocity_mps = 0.0;
        obs.turn_rate_radps = w;
        obs.battery = battery;
        // Bump ring.
        obs.bump.clear();
        obs.bump.resize(spec.bump_sectors, false);
        if spec.bump_sectors > 0 {
            for &o in boxes.iter().chain(others) {
                let (d, dir) = distance_to_body(world, o, c);
                if d.is_finite() && d - spec.radius_m <= spec.bump_range_m {
                    let local = (dir.to_angle() - a).rem_euclid(std::f64::consts::TAU);
                    let width = std::f64::consts::TAU / spec.bump_sectors as f64;
                    let k = ((local + 0.5 * width) / width).floor() as usize % spec.bump_sectors;
                    obs.bump[k] = true;
                }
            }
        }
        // Claw touch: rope nodes at the tool's front face.
        obs.claw_touch = [false, false];
        if spec.gripper {
            if let Some(r) = rope {
                let rot = DVec2::from_angle(-a);
                let front = 0.5 * spec.size_m[0];
                for &p in world.rope_nodes(r) {
                    let l = rot.rotate(p - c);
                    if l.x >= front - 0.002
                        && l.x <= front + 0.01
                        && l.y.abs() <= 0.5 * spec.size_m[1]
                    {
                        obs.claw_touch[if l.y >= 0.0 { 0 } else { 1 }] = true;
                    }
                }
            }
        }
        // Sonar.
        obs.sonar_m.clear();
        self.ray_targets.clear();
        self.ray_targets
            .extend(boxes.iter().chain(others).map(|&o| ray_target(world, o)));
        // Each cone as a fan of rays, at most 2.5° apart, edges included. (A beam outside
        // [0, 2π] is clamped to it; a NaN one sees along the axis only.)
        let beam = spec.sonar_beam_rad.clamp(0.0, std::f64::consts::TAU);
        let fan = (beam / 2.5f64.to_radians()).ceil() as usize;
        for k in 0..spec.sonars {
            let axis = a + k as f64 * std::f64::consts::TAU / spec.sonars as f64;
            let mut best = f64::INFINITY;
            for j in 0..=fan {
                let off = if fan == 0 {
                    0.0
                } else {
                    beam * (j as f64 / fan as f64 - 0.5)
                };
                let dir = DVec2::from_angle(axis + off);
                for t in &self.ray_targets {
                    best = best.min(t.distance(c, dir));
                }
            }
            let start = match spec.kind {
                RobotKind::B14 => spec.radius_m,
                RobotKind::Pioneer => 0.0,
            };
            let r = best - start;
            obs.sonar_m.push(if r <= spec.sonar_range_m {
                if self.noise.sonar_m > 0.0 {
                    (r + self.noise.sonar_m * normal(&mut self.sonar_rng)).max(0.0)
                } else {
                    r.max(0.0)
                }
            } else {
                f64::INFINITY
            });
        }
        // Scanner (the sonar's ray targets: boxes, then the other robots).
        obs.scan = None;
        obs.rope_seen_m.clear();
        obs.rope_noise_m = spec.rope_detector.map_or(0.0, |d| d.noise_m);
        if !look {
            return;
        }
        if let Some(sc) = spec.scanner {
            let step = sc.resolution_rad.max(1e-4);
            let n = (sc.fov_rad.clamp(0.0, std::f64::consts::TAU) / step).floor() as usize + 1;
            let start = -0.5 * step * (n - 1) as f64;
            let mut scan = control::Scan {
                start_rad: start,
                step_rad: step,
                ranges_m: Vec::with_capacity(n),
                marker: Vec::with_capacity(n),
                noise_m: sc.noise_m,
            };
            for k in 0..n {
                let dir = DVec2::from_angle(a + start + k as f64 * step);
                let (mut best, mut code) = (f64::INFINITY, 0u8);
                for (j, t) in self.ray_targets.iter().enumerate() {
                    let d = t.distance(c, dir);
                    if d < best {
                        best = d;
                        code = if j < boxes.len() {
                            0
                        } else {
                            other_markers.get(j - boxes.len()).copied().unwrap_or(0)
                        };
                    }
                }
                if best <= sc.range_m {
                    let r = best + sc.noise_m * normal(&mut self.look_rng);
                    scan.ranges_m.push(r.max(0.0));
                    scan.marker.push(code);
                } else {
                    scan.ranges_m.push(f64::INFINITY);
                    scan.marker.push(0);
                }
            }
            obs.scan = Some(scan);
        }
        if let (Some(det), Some(r)) = (spec.rope_detector, rope) {
            let rot = DVec2::from_angle(-a);
            for &p in world.rope_nodes(r) {
                let l = rot.rotate(p - c);
                let dist = l.length();
                if dist > det.range_m || dist <= 0.0 || l.y.atan2(l.x).abs() > 0.5 * det.fov_rad {
                    continue;
                }
                let dir = (p - c) / dist;
                let hidden = self
                    .ray_targets
                    .iter()
                    .any(|t| t.distance(c, dir) < dist - ROPE_SIGHT_CLEARANCE_M);
                if hidden {
                    continue;
                }
                let ex = det.noise_m * normal(&mut self.look_rng);
                let ey = det.noise_m * normal(&mut self.look_rng);
                obs.rope_seen_m.push([l.x + ex, l.y + ey]);
            }
        }
    }
}

/// The stretch of a rope sighting's line of sight next to the rope that may pass through a
/// body (the rope lies against the faces it touches), m.
const ROPE_SIGHT_CLEARANCE_M: f64 = 0.02;

/// World corners of a rectangle body, counter-clockwise.
fn corners(world: &World, body: BodyId) -> Option<[DVec2; 4]> {
    let s = world.state();
    let Shape::Rectangle { length, width } = world.model().bodies[body.index()].shape else {
        return None;
    };
    let (c, rot) = (
        s.body_position[body.index()],
        DVec2::from_angle(s.body_angle[body.index()]),
    );
    let (hx, hy) = (0.5 * length, 0.5 * width);
    Some([
        c + rot.rotate(DVec2::new(hx, hy)),
        c + rot.rotate(DVec2::new(-hx, hy)),
        c + rot.rotate(DVec2::new(-hx, -hy)),
        c + rot.rotate(DVec2::new(hx, -hy)),
    ])
}

/// Distance (m) from point `p` to body `body`'s outline and the unit direction from `p`
/// towards its nearest point.
fn distance_to_body(world: &World, body: BodyId, p: DVec2) -> (f64, DVec2) {
    let s = world.state();
    match world.model().bodies[body.index()].shape {
        Shape::Disk { radius } => {
            let d = s.body_position[body.index()] - p;
            let l = d.length();
            (l - radius, if l > 0.0 { d / l } else { DVec2::X })
        }
        Shape::Rectangle { .. } => {
            let q = corners(world, body).expect("rectangle");
            let mut best = (f64::INFINITY, DVec2::X);
            for i in 0..4 {
                let (a, b) = (q[i], q[(i + 1) % 4]);
                let ab = b - a;
                let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                let n = a + ab * t - p;
                let l = n.length();
                if l < best.0 {
                    best = (l, if l > 0.0 { n / l } else { DVec2::X });
                }
            }
            best
        }
        Shape::Polygon(_) => (f64::INFINITY, DVec2::X),
    }
}

/// A body as the sonar's rays see it, its pose taken once per observation.
#[derive(Debug, Clone, Copy)]
enum RayTarget {
    /// A disk: centre (m) and radius (m).
    Disk { centre: DVec2, radius: f64 },
    /// A rectangle's world corners, counter-clockwise, m.
    Rectangle([DVec2; 4]),
    /// A shape the sonar does not see.
    Unseen,
}

fn ray_target(world: &World, body: BodyId) -> RayTarget {
    match world.model().bodies[body.index()].shape {
        Shape::Disk { radius } => RayTarget::Disk {
            centre: world.state().body_position[body.index()],
            radius,
        },
        Shape::Rectangle { .. } => RayTarget::Rectangle(corners(world, body).expect("rectangle")),
        Shape::Polygon(_) => RayTarget::Unseen,
    }
}

impl RayTarget {
    /// Distance (m) along the unit ray `p + t·dir` to the target, or infinity.
    fn distance(&self, p: DVec2, dir: DVec2) -> f64 {
        match *self {
            RayTarget::Disk { centre, radius } => {
                let m = p - centre;
                let b = m.dot(dir);
                let c = m.length_squared() - radius * radius;
                let disc = b * b - c;
                if disc < 0.0 {
                    return f64::INFINITY;
                }
                let t = -b - disc.sqrt();
                if t >= 0.0 {
                    t
                } else {
                    f64::INFINITY
                }
            }
            RayTarget::Rectangle(q) => {
                let mut best = f64::INFINITY;
                for i in 0..4 {
                    let (a, b) = (q[i], q[(i + 1) % 4]);
                    let e = b - a;
                    let den = geom::cross(dir, e);
                    if den.abs() < 1e-12 {
                        continue;
                    }
                    let t = geom::cross(a - p, e) / den;
                    let u = geom::cross(a - p, dir) / den;
                    if t >= 0.0 && (0.0..=1.0).contains(&u) {
                        best = best.min(t);
                    }
                }
                best
            }
            RayTarget::Unseen => f64::INFINITY,
        }
    }
}

/// One sensor in a run's `sensors` report.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorReport {
    /// `odometry`, `bump_ring`, `sonar`, `claw_touch`, `range_scanner`, `rope_detector`.
    pub sensor: String,
    /// Whether the paper's robots had it (the scanner and rope detector are cordon's).
    pub in_paper: bool,
    /// The robots carrying it, by name, in file order.
    pub carried_by: Vec<String>,
    /// Range, m (null: not a ranging sensor).
    pub range_m: Option<f64>,
    /// Full field of view, degrees (null: not a ranging sensor).
    pub fov_deg: Option<f64>,
    /// σ of its noise, in `noise_unit` (null: noiseless).
    pub noise: Option<f64>,
    /// The unit of `noise`: `m` (a range or a position), `fraction` (odometry's scale
    /// error, forward); empty when noiseless.
    pub noise_unit: String,
}

/// The sensors of robots `(name, spec)`, each sensor carried by at least one of them: a
/// run's `sensors` report.
pub fn report(robots: &[(String, RobotSpec)]) -> Vec<SensorReport> {
    let by = |pred: &dyn Fn(&RobotSpec) -> bool| -> Vec<String> {
        robots
            .iter()
            .filter(|(_, s)| pred(s))
            .map(|(n, _)| n.clone())
            .collect()
    };
    let first =
        |pred: &dyn Fn(&RobotSpec) -> bool| robots.iter().map(|(_, s)| *s).find(|s| pred(s));
    let mut out = Vec::new();
    let odo = by(&|_| true);
    if !odo.is_empty() {
        out.push(SensorReport {
            sensor: "odometry".into(),
            in_paper: true,
            carried_by: odo,
            range_m: None,
            fov_deg: None,
            noise: Some(0.01),
            noise_unit: "fraction".into(),
        });
    }
    let bump = by(&|s| s.bump_sectors > 0);
    if !bump.is_empty() {
        out.push(SensorReport {
            sensor: "bump_ring".into(),
            in_paper: true,
            carried_by: bump,
            range_m: None,
            fov_deg: Some(360.0),
            noise: None,
            noise_unit: "".into(),
        });
    }
    if let Some(s) = first(&|s| s.sonars > 0) {
        out.push(SensorReport {
            sensor: "sonar".into(),
            in_paper: true,
            carried_by: by(&|s| s.sonars > 0),
            range_m: Some(s.sonar_range_m),
            fov_deg: Some(s.sonar_beam_rad.to_degrees()),
            noise: None,
            noise_unit: "".into(),
        });
    }
    let claws = by(&|s| s.gripper);
    if !claws.is_empty() {
        out.push(SensorReport {
            sensor: "claw_touch".into(),
            in_paper: true,
            carried_by: claws,
            range_m: None,
            fov_deg: None,
            noise: None,
            noise_unit: "".into(),
        });
    }
    if let Some(sc) = first(&|s| s.scanner.is_some()).and_then(|s| s.scanner) {
        out.push(SensorReport {
            sensor: "range_scanner".into(),
            in_paper: false,
            carried_by: by(&|s| s.scanner.is_some()),
            range_m: Some(sc.range_m),
            fov_deg: Some(sc.fov_rad.to_degrees()),
            noise: Some(sc.noise_m),
            noise_unit: "m".into(),
        });
    }
    if let Some(d) = first(&|s| s.rope_detector.is_some()).and_then(|s| s.rope_detector) {
        out.push(SensorReport {
            sensor: "rope_detector".into(),
            in_paper: false,
            carried_by: by(&|s| s.rope_detector.is_some()),
            range_m: Some(d.range_m),
            fov_deg: Some(d.fov_rad.to_degrees()),
            noise: Some(d.noise_m),
            noise_unit: "m".into(),
        });
    }
    out
}

/// The `sensors` report of the robots of `rig`, with the sonar's noise when a fault gives
/// it some (the largest σ among the robots).
pub fn rig_report(rig: &crate::Rig) -> Vec<SensorReport> {
    let robots: Vec<(String, RobotSpec)> = rig
        .robots
        .iter()
        .map(|r| (r.name.clone(), r.spec))
        .collect();
    let mut out = report(&robots);
    let sonar = rig
        .robots
        .iter()
        .map(|r| r.sensors.noise().sonar_m)
        .fold(0.0, f64::max);
    if sonar > 0.0 {
        for s in out.iter_mut().filter(|s| s.sensor == "sonar") {
            s.noise = Some(sonar);
            s.noise_unit = "m".into();
        }
    }
    out
}
