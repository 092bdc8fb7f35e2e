//! The battery drain model: a robot's battery level falls with the work its motors do.
//!
//! The level is a fraction in [0, 1] of a full battery's energy `capacity_j` (J). Each
//! physics step the robot's motor work is integrated from its drive's force × velocity
//! (forward force × forward speed, turning torque × turn rate, the turning bias torque ×
//! turn rate, each taken as a magnitude: the motors spend energy whether they push or brake),
//! and the level falls by `drain` × work / `capacity_j`, where `drain` (J drawn from the
//! battery per J of motor work, ≥ 0) is the inverse of the drive train's efficiency. The
//! drive's force and torque limits are the level times their full-battery values
//! ([`crate::drive_for`]), applied at the next control period.

/// How a robot's battery drains with use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drain {
    /// Energy of a full battery, J, > 0.
    pub capacity_j: f64,
    /// Energy drawn from the battery per joule of motor work, J/J, ≥ 0 (0: no drain).
    pub drain: f64,
}

impl Drain {
    /// The level after `work_j` J of motor work from `level`: never below 0, never above
    /// `level`.
    pub fn after(&self, level: f64, work_j: f64) -> f64 {
        if self.capacity_j.is_nan() || self.capacity_j <= 0.0 || !work_j.is_finite() {
            return level;
        }
        (level - self.drain * work_j.abs() / self.capacity_j).clamp(0.0, level.max(0.0))
    }
}

/// Motor work of one step of `dt` s, J: |F·v| + |(τ_drive + τ_bias)·ω| with the drive's forward
/// force `force_n` (N), the forward speed `speed_mps` (m/s), the drive's turning torque
/// `drive_torque_nm` and bias torque `bias_torque_nm` (N·m) and the turn rate `turn_radps`.
pub fn motor_work_j(
    force_n: f64,
    speed_mps: f64,
    drive_torque_nm: f64,
    bias_torque_nm: f64,
    turn_radps: f64,
    dt: f64,
) -> f64 {
    let w = ((force_n * speed_mps).abs()
        + (drive_torque_nm * turn_radps).abs()
        + (bias_torque_nm * turn_radps).abs())
        * dt;
    if w.is_finite() {
        w
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{drive_for, RobotSpec};
    use control::Command;

    #[test]
    fn drain_lowers_the_level_by_work_over_capacity() {
        let d = Drain {
            capacity_j: 1000.0,
            drain: 2.0,
        };
        assert!((d.after(0.8, 100.0) - 0.6).abs() < 1e-12);
        // Braking work drains too; a flat battery stays flat.
        assert!((d.after(0.8, -100.0) - 0.6).abs() < 1e-12);
        assert_eq!(d.after(0.1, 1e6), 0.0);
        let off = Drain {
            capacity_j: 1000.0,
            drain: 0.0,
        };
        assert_eq!(off.after(0.7, 500.0), 0.7);
    }

    #[test]
    fn a_drained_battery_lowers_the_drive_limit() {
        let spec = RobotSpec::b14();
        let d = Drain {
            capacity_j: 5000.0,
            drain: 1.0,
        };
        let cmd = Command::drive(0.3, 1.0);
        let mut level = 1.0;
        let full = drive_for(&spec, level, 1.0, &cmd).0.max_force.x;
        // Ten steps of a full-force push at 0.3 m/s for 1 s each.
        for _ in 0..10 {
            level = d.after(level, motor_work_j(full, 0.3, 0.0, 0.0, 0.0, 1.0));
        }
        let later = drive_for(&spec, level, 1.0, &cmd).0.max_force.x;
        let expected = full * (1.0 - 10.0 * full * 0.3 / 5000.0);
        assert!(later < full, "{later} vs {full}");
        assert!((later - expected).abs() < 1e-9, "{later} vs {expected}");
    }
}
