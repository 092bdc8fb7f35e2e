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
//!
//! [faults.friction]
//! box_floor = { min = 0.3, max = 0.7 }
//! rope_box = { min = 0.2, max = 0.4 }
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
//!   (σ 5 mm/s, 0.005 rad/s) ([`robots::sense`]). Default 1. The sonar has no noise model.
//! - `friction.box_floor`: each box's static floor friction μs, in [0, 10], drawn per box per
//!   trial; its kinetic μk keeps the box's own μk/μs ratio. The physics has one floor
//!   friction per body, not per position, so this is the per-box form of floor patches.
//! - `friction.rope_box`: the rope's Coulomb friction on bodies, in [0, 10], drawn once per
//!   trial (the physics has one rope–body friction per rope, not one per box).
//!
//! The draws come from a ChaCha8 stream of their own, seeded from the scenario's `seed`
//! (a trial's seed), so they are deterministic and independent of the sensor noise.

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
        }
        if let Some(f) = &self.friction {
            if let Some(d) = &f.box_floor {
                d.check("faults.friction.box_floor", 0.0, 10.0)?;
            }
            if let Some(d) = &f.rope_box {
                d.check("faults.friction.rope_box", 0.0, 10.0)?;
            }
        }
        Ok(())
    }

    /// Whether any fault is set.
    pub fn any(&self) -> bool {
        self.battery.is_some() || self.sensors.is_some() || self.friction.is_some()
    }

    /// The faults of the trial seeded `seed`, for robots `robots` (names, in file order) and
    /// `boxes` boxes. The draws are made in a fixed order (batteries in robot order, then box
    /// floors in box order, then the rope) from their own stream.
    pub fn draw(&self, seed: u64, robots: &[String], boxes: usize) -> FaultDraw {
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
}
