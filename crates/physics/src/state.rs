//! The mutable state of a world: where everything is, how it moves, the loads applied to it,
//! and the forces the last step measured. Flat, index-addressed arrays (structure of arrays),
//! in the order things were added to the [`crate::WorldBuilder`].

use crate::model::{BodyDrive, Drive};
use crate::DVec2;

/// Positions, velocities, inputs and measured forces.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Simulated time, s.
    pub time: f64,
    /// Number of steps taken.
    pub steps: u64,

    /// Body centre-of-mass positions, m.
    pub body_position: Vec<DVec2>,
    /// Body headings, rad (counter-clockwise, not wrapped).
    pub body_angle: Vec<f64>,
    /// Body centre-of-mass velocities, m/s.
    pub body_velocity: Vec<DVec2>,
    /// Body angular velocities, rad/s.
    pub body_angular_velocity: Vec<f64>,
    /// Whether each body was sliding on the floor at the end of the last substep (its floor
    /// friction is then kinetic until it sticks again).
    pub body_sliding: Vec<bool>,
    /// Floor friction impulse on each of each body's support points in the last substep,
    /// N·s, world frame (per body, in the order of its [`crate::BodyModel::support_points`]):
    /// where the next substep's floor solve starts.
    pub body_floor_impulse: Vec<Vec<DVec2>>,
    /// External force on each body's centre of mass, N, world frame (an input: it persists
    /// until changed).
    pub body_force: Vec<DVec2>,
    /// External torque on each body, N·m (an input).
    pub body_torque: Vec<f64>,
    /// Each body's wheels, if any (an input: see [`crate::World::set_body_drive`]).
    pub body_drive: Vec<Option<BodyDrive>>,
    /// Force each body's drive exerted over the last step, N, in the drive's frame (the
    /// body's, or the world's for a [`crate::DriveFrame::World`] drive; mean over the
    /// substeps; zero without a drive).
    pub body_drive_force: Vec<DVec2>,
    /// Torque each body's drive exerted over the last step, N·m (mean).
    pub body_drive_torque: Vec<f64>,

    /// Rope particle positions, m (all ropes, flat; a tied node mirrors its anchor).
    pub particle_position: Vec<DVec2>,
    /// Rope particle velocities, m/s.
    pub particle_velocity: Vec<DVec2>,
    /// Static-or-kinetic friction force each rope particle resting on a body carries from
    /// it, N, world frame (the solver's memory of the friction it needs; zero off a body).
    pub particle_friction: Vec<DVec2>,

    /// Puller positions, m.
    pub puller_position: Vec<DVec2>,
    /// Puller velocities, m/s.
    pub puller_velocity: Vec<DVec2>,
    /// Puller drives (an input: change them between steps).
    pub puller_drive: Vec<Drive>,

    /// Measured tension of every rope segment over the last step, N (flat over ropes; rope
    /// `r`'s segments start at [`crate::World::segment_range`]). Mean over the step's
    /// substeps of λ/h². Positive when stretched. For logging and analysis only.
    pub segment_tension: Vec<f64>,
    /// Force each rope's start node exerts on what it is tied to, N (mean over the step).
    pub rope_start_force: Vec<DVec2>,
    /// Force each rope's end node exerts on what it is tied to, N (mean over the step).
    pub rope_end_force: Vec<DVec2>,
    /// Force each puller's drive exerted over the last step, N (mean; the constant force for
    /// a force drive, the motor force for a velocity drive, zero when fixed).
    pub puller_drive_force: Vec<DVec2>,
}

impl State {
    /// A 64-bit FNV-1a hash of every number in the state, bit for bit. Two runs of the same
    /// world on the same build must give the same hash.
    pub fn hash(&self) -> u64 {
        let mut h = Fnv::new();
        h.f(self.time);
        h.u(self.steps);
        for v in self
            .body_position
            .iter()
            .chain(&self.body_velocity)
            .chain(&self.particle_position)
            .chain(&self.particle_velocity)
            .chain(&self.particle_friction)
            .chain(&self.puller_position)
            .chain(&self.puller_velocity)
            .chain(&self.rope_start_force)
            .chain(&self.rope_end_force)
            .chain(&self.puller_drive_force)
            .chain(&self.body_drive_force)
            .chain(self.body_floor_impulse.iter().flatten())
        {
            h.f(v.x);
            h.f(v.y);
        }
        for &a in self
            .body_angle
            .iter()
            .chain(&self.body_angular_velocity)
            .chain(&self.segment_tension)
            .chain(&self.body_drive_torque)
        {
            h.f(a);
        }
        for &s in &self.body_sliding {
            h.u(s as u64);
        }
        h.0
    }
}

struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn u(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f(&mut self, x: f64) {
        self.u(x.to_bits());
    }
}
