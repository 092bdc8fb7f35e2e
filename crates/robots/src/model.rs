//! Robot models: shape, mass, drive limits, the drive's own friction, sensors, and where the
//! rope is tied.

use physics::{BodyDef, DVec2, MassSpec, RopeContact, Shape};
use serde::{Deserialize, Serialize};

/// The two kinds of robot of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RobotKind {
    /// RWI B14 (Bonnie, Clyde): round, synchro drive, the rope tied on its waist rim.
    B14,
    /// RWI Pioneer (Ben): differential drive, a gripper whose tool catches the rope.
    Pioneer,
}

/// Everything about a robot that does not change while it runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotSpec {
    /// Which kind.
    pub kind: RobotKind,
    /// Outline: a disk of this radius (B14), m; 0 for a rectangle.
    pub radius_m: f64,
    /// Outline: a rectangle `[length along the heading, width]` (Pioneer), m.
    pub size_m: [f64; 2],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Forward force of the drive at full power and full battery, N.
    pub max_force_n: f64,
    /// Turning torque of the drive at full power and full battery, N·m.
    pub max_torque_nm: f64,
    /// Torque the steering resists while it holds its heading (a turn target of 0) at full
    /// power and full battery, N·m: the motor's torque plus its gear's resistance to being
    /// driven backwards, which in a geared steering is larger than the torque it turns with.
    /// At least `max_torque_nm`. Scaled by power and battery like the motor.
    pub hold_torque_nm: f64,
    /// Sideways grip of the wheels (they roll only along the heading), N. Not scaled by the
    /// battery: it is tyre friction, not motor power.
    pub lateral_grip_n: f64,
    /// The drive's own friction against turning: the breakaway torque of the steering, N·m.
    /// Rotational compliance is a turning bias just below it. Not scaled by the battery.
    pub turn_friction_nm: f64,
    /// Rolling resistance of the drive train as a floor friction coefficient (static and
    /// kinetic), dimensionless. 0 for both kinds: the floor's support-point friction couples
    /// sliding and turning (a body sliding forward turns easily), so as floor friction it would
    /// lower a moving robot's turning breakaway below the bias calibrated at rest, and a
    /// rotationally compliant robot would spin (measured at μ = 0.02: Clyde biased at the
    /// calibrated 0.32 turned 183° in 3.8 s on a slack rope). The drive's own friction acts on
    /// the turn axis alone (`turn_friction_nm`); forward, the motor's limit is net of it.
    pub rolling_coeff: f64,
    /// Bump ring sectors (0: no bump ring).
    pub bump_sectors: usize,
    /// Distance from the outline at which a bump sector closes, m.
    pub bump_range_m: f64,
    /// Sonar transducers, evenly around the robot (0: none).
    pub sonars: usize,
    /// Sonar range, m.
    pub sonar_range_m: f64,
    /// Full width of each transducer's beam, rad: a transducer reports the nearest echo
    /// anywhere in its cone, not only on its axis (a Polaroid ranger's beam is about 30°).
    pub sonar_beam_rad: f64,
    /// Whether it has a gripper with claw touch sensors (and a tool that catches the rope).
    pub gripper: bool,
    /// Its planar range scanner, if it carries one (not a sensor of the paper's robots).
    pub scanner: Option<ScannerSpec>,
    /// Its rope detector, if it carries one (not a sensor of the paper's robots).
    pub rope_detector: Option<RopeDetectorSpec>,
}

/// A planar range scanner on top of the robot, centred on it: rays fanned across the field
/// of view centred straight ahead, each returning the nearest box or robot (its plane lies
/// above the rope, so the rope is invisible to it), with Gaussian range noise.
/// docs/sensors.md.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScannerSpec {
    /// Largest range that returns, m.
    pub range_m: f64,
    /// Full field of view, rad, centred ahead.
    pub fov_rad: f64,
    /// Angle between neighbouring rays, rad.
    pub resolution_rad: f64,
    /// Standard deviation of the range noise per ray, m.
    pub noise_m: f64,
}

impl ScannerSpec {
    /// The default: 8 m, 270°, 0.5° resolution, σ 1 cm (a laser scanner of the Hokuyo or SICK
    /// kind).
    pub const DEFAULT: ScannerSpec = ScannerSpec {
        range_m: 8.0,
        fov_rad: 270.0 * std::f64::consts::PI / 180.0,
        resolution_rad: 0.5 * std::f64::consts::PI / 180.0,
        noise_m: 0.01,
    };
}

/// A rope detector (a camera picking out the rope): it reports the points of the rope within
/// its range and field of view that no box or robot hides from its centre, each with a
/// Gaussian position error. docs/sensors.md.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RopeDetectorSpec {
    /// Largest distance at which it sees the rope, m.
    pub range_m: f64,
    /// Full field of view, rad, centred ahead.
    pub fov_rad: f64,
    /// Standard deviation of each sighting's position, per axis, m.
    pub noise_m: f64,
}

impl RopeDetectorSpec {
    /// The default: 3 m, 120°, σ 1 cm.
    pub const DEFAULT: RopeDetectorSpec = RopeDetectorSpec {
        range_m: 3.0,
        fov_rad: 120.0 * std::f64::consts::PI / 180.0,
        noise_m: 0.01,
    };
}

impl RobotSpec {
    /// The RWI B14: Ø 0.34 m, 30 kg, synchro drive.
    ///
    /// Drive: 150 N forward at full power (a B14 pulls a 4–15 lb rope with margin), 8 N·m of
    /// turning and 30 N·m of holding a heading (the full pull on the 0.17 m rim is 25.5 N·m:
    /// with the rope tied at the side it must hold that to pull straight); wheels grip
    /// sideways to μ ≈ 0.6 (176 N); steering breakaway 1.9 N·m (23.75 %
    /// of full torque: not a round power level, as on a real drive; at exactly 25 % the
    /// calibration's 1 % search lands on breakaway itself, and a robot biased there turns on
    /// its own), so a few newtons on the 0.17 m rim turn a robot biased just below it; no
    /// rolling resistance (see `rolling_coeff`). Bump ring of 8 sectors closing at 1 cm, 16
    /// sonars to 5 m; a range scanner ([`ScannerSpec::DEFAULT`]).
    pub fn b14() -> Self {
        Self {
            kind: RobotKind::B14,
            radius_m: 0.17,
            size_m: [0.34, 0.34],
            mass_kg: 30.0,
            max_force_n: 150.0,
            max_torque_nm: 8.0,
            hold_torque_nm: 30.0,
            lateral_grip_n: 0.6 * 30.0 * physics::STANDARD_GRAVITY,
            turn_friction_nm: 1.9,
            rolling_coeff: 0.0,
            bump_sectors: 8,
            bump_range_m: 0.01,
            sonars: 16,
            sonar_range_m: 5.0,
            sonar_beam_rad: 30f64.to_radians(),
            gripper: false,
            scanner: Some(ScannerSpec::DEFAULT),
            rope_detector: None,
        }
    }

    /// The RWI Pioneer with its gripper: 0.45 × 0.38 m, 9 kg, differential drive.
    ///
    /// Drive: 60 N forward, 6 N·m turning at full power; sideways grip μ ≈ 0.6 (53 N);
    /// steering (differential) friction 0.5 N·m; no rolling resistance; no bump ring, 8 sonars
    /// to 5 m, claw touch sensors on the gripper tool at its front; a range scanner
    /// ([`ScannerSpec::DEFAULT`]) and a rope detector ([`RopeDetectorSpec::DEFAULT`]).
    pub fn pioneer() -> Self {
        Self {
            kind: RobotKind::Pioneer,
            radius_m: 0.0,
            size_m: [0.45, 0.38],
            mass_kg: 9.0,
            max_force_n: 60.0,
            max_torque_nm: 6.0,
            hold_torque_nm: 6.0,
            lateral_grip_n: 0.6 * 9.0 * physics::STANDARD_GRAVITY,
            turn_friction_nm: 0.5,
            rolling_coeff: 0.0,
            bump_sectors: 0,
            bump_range_m: 0.01,
            sonars: 8,
            sonar_range_m: 5.0,
            sonar_beam_rad: 30f64.to_radians(),
            gripper: true,
            scanner: Some(ScannerSpec::DEFAULT),
            rope_detector: Some(RopeDetectorSpec::DEFAULT),
        }
    }

    /// The spec of a kind.
    pub fn of(kind: RobotKind) -> Self {
        match kind {
            RobotKind::B14 => Self::b14(),
            RobotKind::Pioneer => Self::pioneer(),
        }
    }

    /// The physics body at `position` (m) and `heading` (rad). A B14's body meets the rope
    /// only where the rope is taut (a slack rope lies on the floor under it); the Pioneer's
    /// gripper tool always catches it.
    pub fn body_def(&self, position: DVec2, heading: f64) -> BodyDef {
        let shape = match self.kind {
            RobotKind::B14 => Shape::Disk {
                radius: self.radius_m,
            },
            RobotKind::Pioneer => Shape::Rectangle {
                length: self.size_m[0],
                width: self.size_m[1],
            },
        };
        let mut def = BodyDef::new(shape, MassSpec::Mass(self.mass_kg), position, heading)
            .with_floor_friction(self.rolling_coeff, self.rolling_coeff);
        def.rope_contact = if self.gripper {
            RopeContact::Always
        } else {
            RopeContact::WhenTaut
        };
        def.contact_friction = 0.3;
        def
    }

    /// The point on the waist rim straight ahead, body frame, m (where cordon ties the rope
    /// for ratcheting and flossing: the robot faces the group and the rope runs to it).
    pub fn front_rim(&self) -> DVec2 {
        DVec2::new(self.half_length(), 0.0)
    }

    /// The point on the waist rim at `angle` rad from straight ahead (counter-clockwise),
    /// body frame, m (a disk's rim; for a rectangle the point on its outline in that
    /// direction).
    pub fn rim_at(&self, angle: f64) -> DVec2 {
        let d = DVec2::from_angle(angle);
        match self.kind {
            RobotKind::B14 => d * self.radius_m,
            RobotKind::Pioneer => {
                let sx = 0.5 * self.size_m[0] / d.x.abs().max(1e-12);
                let sy = 0.5 * self.size_m[1] / d.y.abs().max(1e-12);
                d * sx.min(sy)
            }
        }
    }

    /// Half the extent along the heading, m.
    pub fn half_length(&self) -> f64 {
        match self.kind {
            RobotKind::B14 => self.radius_m,
            RobotKind::Pioneer => 0.5 * self.size_m[0],
        }
    }
}
