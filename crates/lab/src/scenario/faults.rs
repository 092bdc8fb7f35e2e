//! `[faults]`: fault models drawn per trial. Every part is off when absent, and a scenario
//! without `[faults]` builds exactly the world and robots it builds without this module.
//!
//! ```toml
//! [faults.battery]
//! start = { min = 0.3, max = 1.0 }   # or a fixed level: start = 0.5
//! capacity_j = 20000.0
//! drain = 1.0
//!
//! [faults.sensors]
//! odometry_drift = 2.0
//! velocity_noise = 2.0
//! sonar_noise_m = 0.05
//! scanner_noise = { min = 1.0, max = 10.0 }
//! rope_noise = 10.0
//!
//! [faults.friction]
//! box_floor = { min = 0.3, max = 0.7 }
//! rope_box = { min = 0.2, max = 0.4 }
//! rope_each_box = { min = 0.1, max = 0.5 }
//!
//! [faults.floor]
//! patches = { min = 2, max = 6 }
//! radius_m = { min = 0.2, max = 0.6 }
//! friction_scale = { min = 0.3, max = 2.0 }
//! region_m = [-3.0, -3.0, 3.0, 3.0]
//! ```
//!
//! - `battery.start`: each robot's starting battery level, a fraction in [0, 1], drawn per
//!   robot per trial, uniform on [`min`, `max`] (or fixed). It replaces `robot.N.battery`.
//! - `battery.capacity_j`: a full battery's energy, J, in (0, 1e9]. Default 20000.
//! - `battery.drain`: J drawn from the battery per J of motor work (the drive train's inverse
//!   efficiency), in [0, 1000]. Default 0: the level stays at its start. With drain the level
//!   falls by drain × work / capacity as the robot's motors work ([`robots::battery`]), and the
//!   drive's force and torque limits fall with it.
//! - `sensors.odometry_drift`, `sensors.velocity_noise`: scale factors, in [0, 100], of the
//!   encoders' default scale error (σ 1 % forward, 2 % turning) and white noise per reading
//!   (σ 5 mm/s, 0.005 rad/s) ([`robots::sense`]). Default 1.
//! - `sensors.sonar_noise_m`: σ of Gaussian noise on every sonar reading, m, in [0, 1],
//!   fixed or drawn once per trial. The sonar is noiseless by default, so this is absolute.
//! - `sensors.scanner_noise`, `sensors.rope_noise`: scale factors, in [0, 100], of the range
//!   scanner's and the rope detector's σ (`[sensors]`, default 1 cm each), fixed or drawn
//!   once per trial.
//! - `friction.box_floor`: each box's static floor friction μs, in [0, 10], drawn per box per
//!   trial; its kinetic μk keeps the box's own μk/μs ratio. The physics has one floor
//!   friction per body, not per position, so this is the per-box form of floor patches.
//! - `friction.rope_box`: the rope's Coulomb friction on bodies, in [0, 10], drawn once per
//!   trial: the rope's own μ, on every body without one of its own.
//! - `friction.rope_each_box`: the rope's friction on each box, in [0, 10], drawn per box
//!   per trial (`box.N.rope_friction`); the robots keep the rope's μ.
//! - `floor.patches`: the number of circular floor patches, an integer in [0, 100], fixed or
//!   drawn per trial; each has its centre uniform in `floor.region_m` ([x0, y0, x1, y1], m;
//!   default the rectangle holding the boxes' and robots' start positions grown by 1 m),
//!   its radius (`floor.radius_m`, m, in (0, 100]) and its friction multiplier
//!   (`floor.friction_scale`, in [0, 10]) drawn per patch. A box's support point inside a
//!   patch has its μs and μk multiplied ([`physics::FloorPatch`]), a rope particle inside
//!   one its floor μ, and a robot on one has its tyres' grip scaled ([`robots::drive_for`]:
//!   below 1 its drive's force and torque limits and sideways grip fall with the
//!   multiplier; above 1 only the sideways grip grows). The robots' rolling resistance is
//!   not a floor property and the patches leave it alone.
//!
//! The draws come from a ChaCha8 stream of their own, seeded from the scenario's `seed`
//! (a trial's seed), so they are deterministic and independent of the sensor noise. The
//! faults added after the battery, the encoders and the per-trial frictions are drawn after
//! them, so a scenario's earlier draws do not change when one of them is switched on.

use super::{err, ScenarioError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A value drawn per trial: fixed, or uniform on [`min`, `max`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Draw {
    /// Always this value.
    Fixed(f64),
    /// Uniform on [min, max].
    Uniform(UniformRange),
}

/// `{ min = A, max = B }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformRange {
    /// Lower bound.
    pub min: f64,
    /// Upper bound, ≥ `min`.
    pub max: f64,
}

impl Draw {
    fn check(&self, field: &str, lo: f64, hi: f64) -> Result<(), ScenarioError> {
        match *self {
            Draw::Fixed(v) => super::schema::finite_in(field, v, lo, hi),
            Draw::Uniform(r) => {
                super::schema::finite_in(&format!("{field}.min"), r.min, lo, hi)?;
                super::schema::finite_in(&format!("{field}.max"), r.max, lo, hi)?;
                if r.max < r.min {
                    return Err(err(
                        format!("{field}.max"),
                        format!("{} is below min {}", r.max, r.min),
                    ));
                }
                Ok(())
            }
        }
    }

    fn sample(&self, rng: &mut ChaCha8Rng) -> f64 {
        match *self {
            Draw::Fixed(v) => v,
            Draw::Uniform(r) if r.max > r.min => rng.gen_range(r.min..=r.max),
            Draw::Uniform(r) => r.min,
        }
    }
}

/// `[faults]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultsSection {
    /// `[faults.battery]`: starting levels and drain.
    #[serde(default)]
    pub battery: Option<BatteryFaults>,
    /// `[faults.sensors]`: encoder noise scale factors.
    #[serde(default)]
    pub sensors: Option<SensorFaults>,
    /// `[faults.friction]`: friction drawn per trial.
    #[serde(default)]
    pub friction: Option<FrictionFaults>,
    /// `[faults.floor]`: floor patches with their own friction, drawn per trial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<FloorFaults>,
}

/// `[faults.battery]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryFaults {
    /// Starting level of each robot, fraction in [0, 1].
    pub start: Draw,
    /// Energy of a full battery, J, in (0, 1e9]. Default 20000.
    #[serde(default = "default_capacity")]
    pub capacity_j: f64,
    /// J drawn per J of motor work, in [0, 1000]. Default 0 (no drain).
    #[serde(default)]
    pub drain: f64,
}

fn default_capacity() -> f64 {
    20_000.0
}

/// `[faults.sensors]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorFaults {
    /// Scale of the odometry's scale error, in [0, 100]. Default 1.
    #[serde(default = "one")]
    pub odometry_drift: f64,
    /// Scale of the encoders' white noise, in [0, 100]. Default 1.
    #[serde(default = "one")]
    pub velocity_noise: f64,
    /// σ of the sonar's noise per reading, m, in [0, 1]. Default none (noiseless).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar_noise_m: Option<Draw>,
    /// Scale of the range scanner's σ, in [0, 100]. Default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scanner_noise: Option<Draw>,
    /// Scale of the rope detector's σ, in [0, 100]. Default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rope_noise: Option<Draw>,
}

fn one() -> f64 {
    1.0
}

/// `[faults.friction]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionFaults {
    /// Each box's static floor friction, drawn per box, in [0, 10].
    #[serde(default)]
    pub box_floor: Option<Draw>,
    /// The rope's friction on bodies, drawn per trial, in [0, 10].
    #[serde(default)]
    pub rope_box: Option<Draw>,
    /// The rope's friction on each box, drawn per box, in [0, 10].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rope_each_box: Option<Draw>,
}

/// A count drawn per trial: fixed, or uniform on the integers [`min`, `max`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CountDraw {
    /// Always this many.
    Fixed(u32),
    /// Uniform on {min, ..., max}.
    Uniform(CountRange),
}

/// `{ min = A, max = B }`, integers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CountRange {
    /// Fewest.
    pub min: u32,
    /// Most, ≥ `min`.
    pub max: u32,
}

/// Most floor patches a trial may draw.
pub const MAX_PATCHES: u32 = 100;

/// `[faults.floor]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloorFaults {
    /// How many patches, in [0, 100].
    pub patches: CountDraw,
    /// Each patch's radius, m, in (0, 100].
    pub radius_m: Draw,
    /// Each patch's friction multiplier, in [0, 10].
    pub friction_scale: Draw,
    /// Where the centres fall, [x0, y0, x1, y1] m (x0 < x1, y0 < y1, each within ±1e4).
    /// Default: the boxes' and robots' start positions' bounding rectangle grown by 1 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region_m: Option<[f64; 4]>,
}

/// How far the default region of floor patches reaches past the boxes and robots, m.
pub const PATCH_REGION_MARGIN_M: f64 = 1.0;

/// One floor patch a trial drew.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PatchDraw {
    /// Centre, m.
    pub x_m: f64,
    /// Centre, m.
    pub y_m: f64,
    /// Radius, m.
    pub radius_m: f64,
    /// Multiplier of the friction coefficients inside it.
    pub friction_scale: f64,
}

impl FaultsSection {
    /// Checks every field's range, naming it (`faults.battery.start.min`).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        use super::schema::finite_in;
        if let Some(b) = &self.battery {
            b.start.check("faults.battery.start", 0.0, 1.0)?;
            finite_in("faults.battery.capacity_j", b.capacity_j, 0.0, 1e9)?;
            if b.capacity_j <= 0.0 {
                return Err(err("faults.battery.capacity_j", "must be positive, got 0"));
            }
            finite_in("faults.battery.drain", b.drain, 0.0, 1000.0)?;
        }
        if let Some(s) = &self.sensors {
            finite_in(
                "faults.sensors.odometry_drift",
                s.odometry_drift,
                0.0,
                100.0,
            )?;
            finite_in(
                "faults.sensors.velocity_noise",
                s.velocity_noise,
                0.0,
                100.0,
            )?;
            if let Some(d) = &s.sonar_noise_m {
                d.check("faults.sensors.sonar_noise_m", 0.0, 1.0)?;
            }
            if let Some(d) = &s.scanner_noise {
                d.check("faults.sensors.scanner_noise", 0.0, 100.0)?;
            }
            if let Some(d) = &s.rope_noise {
                d.check("faults.sensors.rope_noise", 0.0, 100.0)?;
            }
        }
        if let Some(f) = &self.friction {
            if let Some(d) = &f.box_floor {
                d.check("faults.friction.box_floor", 0.0, 10.0)?;
            }
            if let Some(d) = &f.rope_box {
                d.check("faults.friction.rope_box", 0.0, 10.0)?;
            }
            if let Some(d) = &f.rope_each_box {
                d.check("faults.friction.rope_each_box", 0.0, 10.0)?;
            }
        }
        if let Some(fl) = &self.floor {
            let (lo, hi) = match fl.patches {
                CountDraw::Fixed(n) => (n, n),
                CountDraw::Uniform(r) => (r.min, r.max),
            };
            let field = match fl.patches {
                CountDraw::Fixed(_) => "faults.floor.patches",
                CountDraw::Uniform(_) if hi > MAX_PATCHES => "faults.floor.patches.max",
                CountDraw::Uniform(_) => "faults.floor.patches.min",
            };
            if hi > MAX_PATCHES || lo > MAX_PATCHES {
                return Err(err(
                    field,
                    format!("must be at most {MAX_PATCHES}, got {}", hi.max(lo)),
                ));
            }
            if lo > hi {
                return Err(err(
                    "faults.floor.patches.max",
                    format!("{hi} is below min {lo}"),
                ));
            }
            fl.radius_m.check("faults.floor.radius_m", 0.0, 100.0)?;
            let min_radius = match fl.radius_m {
                Draw::Fixed(v) => ("faults.floor.radius_m", v),
                Draw::Uniform(r) => ("faults.floor.radius_m.min", r.min),
            };
            if min_radius.1 <= 0.0 {
                return Err(err(min_radius.0, "must be positive, got 0"));
            }
            fl.friction_scale
                .check("faults.floor.friction_scale", 0.0, 10.0)?;
            if let Some(r) = fl.region_m {
                for v in r {
                    finite_in("faults.floor.region_m", v, -1e4, 1e4)?;
                }
                if r[2] <= r[0] || r[3] <= r[1] {
                    return Err(err(
                        "faults.floor.region_m",
                        format!(
                            "[{}, {}, {}, {}] is empty: it is [x0, y0, x1, y1] with x0 < x1 and y0 < y1",
                            r[0], r[1], r[2], r[3]
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether any fault is set.
    pub fn any(&self) -> bool {
        self.battery.is_some()
            || self.sensors.is_some()
            || self.friction.is_some()
            || self.floor.is_some()
    }

    /// The faults of the trial seeded `seed`, for robots `robots` (names, in file order) and
    /// `boxes` boxes, floor patches in `region` ([x0, y0, x1, y1] m) unless
    /// `floor.region_m` is set. The draws are made in a fixed order from their own stream:
    /// batteries in robot order, box floors in box order, the rope; then the rope on each box
    /// in box order, the sonar's, scanner's and rope detector's noise, and the floor patches
    /// (their count, then per patch its centre x, y, radius and multiplier).
    pub fn draw(&self, seed: u64, robots: &[String], boxes: usize, region: [f64; 4]) -> FaultDraw {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xfa17_5eed_0b5e_55ed);
        let mut d = FaultDraw::default();
        if let Some(b) = &self.battery {
            d.battery_start = Some(
                robots
                    .iter()
                    .map(|n| (n.clone(), b.start.sample(&mut rng)))
                    .collect(),
            );
            d.battery_capacity_j = Some(b.capacity_j);
            d.battery_drain = Some(b.drain);
        }
        if let Some(s) = &self.sensors {
            d.odometry_drift = Some(s.odometry_drift);
            d.velocity_noise = Some(s.velocity_noise);
        }
        if let Some(f) = &self.friction {
            if let Some(bf) = &f.box_floor {
                d.box_floor_static_friction =
                    Some((0..boxes).map(|_| bf.sample(&mut rng)).collect());
            }
            if let Some(rf) = &f.rope_box {
                d.rope_friction = Some(rf.sample(&mut rng));
            }
        }
        if let Some(each) = self.friction.as_ref().and_then(|f| f.rope_each_box) {
            d.rope_friction_by_box = Some((0..boxes).map(|_| each.sample(&mut rng)).collect());
        }
        if let Some(s) = &self.sensors {
            d.sonar_noise_m = s.sonar_noise_m.map(|x| x.sample(&mut rng));
            d.scanner_noise = s.scanner_noise.map(|x| x.sample(&mut rng));
            d.rope_noise = s.rope_noise.map(|x| x.sample(&mut rng));
        }
        if let Some(fl) = &self.floor {
            let n = match fl.patches {
                CountDraw::Fixed(n) => n,
                CountDraw::Uniform(r) if r.max > r.min => rng.gen_range(r.min..=r.max),
                CountDraw::Uniform(r) => r.min,
            };
            let [x0, y0, x1, y1] = fl.region_m.unwrap_or(region);
            d.floor_patches = Some(
                (0..n)
                    .map(|_| PatchDraw {
                        x_m: rng.gen_range(x0..=x1),
                        y_m: rng.gen_range(y0..=y1),
                        radius_m: fl.radius_m.sample(&mut rng),
                        friction_scale: fl.friction_scale.sample(&mut rng),
                    })
                    .collect(),
            );
        }
        d
    }
}

/// The faults one trial drew (the `faults` object of a trial line and of `cordon run
/// --json`); a field is null when its fault is off.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FaultDraw {
    /// Each robot's starting battery level (0–1), by name.
    pub battery_start: Option<BTreeMap<String, f64>>,
    /// A full battery's energy, J.
    pub battery_capacity_j: Option<f64>,
    /// J drawn per J of motor work.
    pub battery_drain: Option<f64>,
    /// Scale of the odometry's scale error.
    pub odometry_drift: Option<f64>,
    /// Scale of the encoders' white noise.
    pub velocity_noise: Option<f64>,
    /// Each box's static floor friction μs, in box order.
    pub box_floor_static_friction: Option<Vec<f64>>,
    /// The rope's friction on bodies.
    pub rope_friction: Option<f64>,
    /// The rope's friction on each box, in box order.
    #[serde(default)]
    pub rope_friction_by_box: Option<Vec<f64>>,
    /// σ of the sonar's noise per reading, m.
    #[serde(default)]
    pub sonar_noise_m: Option<f64>,
    /// Scale of the range scanner's σ.
    #[serde(default)]
    pub scanner_noise: Option<f64>,
    /// Scale of the rope detector's σ.
    #[serde(default)]
    pub rope_noise: Option<f64>,
    /// The floor patches, in the order drawn (the first holds where they overlap).
    #[serde(default)]
    pub floor_patches: Option<Vec<PatchDraw>>,
}
