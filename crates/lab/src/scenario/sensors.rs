//! `[sensors]`: the numbers of the sensors that are not the paper's — the range scanner and
//! the rope detector — for every robot that carries one (docs/sensors.md). A run reports what
//! each robot carries in its `sensors` field ([`robots::sense::report`]).
//!
//! ```toml
//! [sensors]
//! scanner_noise_m = 0.02   # σ of each range, m
//! rope_noise_m = 0.03      # σ of each rope sighting, per axis, m
//! ```

use super::{err, ScenarioError};
use robots::model::{RopeDetectorSpec, ScannerSpec};
use serde::{Deserialize, Serialize};

/// `[sensors]`, every field optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsSection {
    /// Scanner range, m, in (0, 100]. Default 8.
    pub scanner_range_m: f64,
    /// Scanner field of view, degrees, in (0, 360], centred ahead. Default 270.
    pub scanner_fov_deg: f64,
    /// Angle between the scanner's rays, degrees, in [0.05, 10]. Default 0.5.
    pub scanner_resolution_deg: f64,
    /// σ of each scanner range, m, in [0, 1]. Default 0.01.
    pub scanner_noise_m: f64,
    /// Rope detector range, m, in (0, 100]. Default 3.
    pub rope_range_m: f64,
    /// Rope detector field of view, degrees, in (0, 360], centred ahead. Default 120.
    pub rope_fov_deg: f64,
    /// σ of each rope sighting's position per axis, m, in [0, 1]. Default 0.01.
    pub rope_noise_m: f64,
}

impl Default for SensorsSection {
    fn default() -> Self {
        let (s, r) = (ScannerSpec::DEFAULT, RopeDetectorSpec::DEFAULT);
        Self {
            scanner_range_m: s.range_m,
            scanner_fov_deg: s.fov_rad.to_degrees(),
            scanner_resolution_deg: s.resolution_rad.to_degrees(),
            scanner_noise_m: s.noise_m,
            rope_range_m: r.range_m,
            rope_fov_deg: r.fov_rad.to_degrees(),
            rope_noise_m: r.noise_m,
        }
    }
}

fn check(field: &str, v: f64, lo: f64, hi: f64, lo_open: bool) -> Result<(), ScenarioError> {
    let f = format!("sensors.{field}");
    if !v.is_finite() {
        return Err(err(f, format!("must be a finite number, got {v}")));
    }
    let below = if lo_open { v <= lo } else { v < lo };
    if below || v > hi {
        let open = if lo_open { "(" } else { "[" };
        return Err(err(f, format!("must be in {open}{lo}, {hi}], got {v}")));
    }
    Ok(())
}

impl SensorsSection {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check("scanner_range_m", self.scanner_range_m, 0.0, 100.0, true)?;
        check("scanner_fov_deg", self.scanner_fov_deg, 0.0, 360.0, true)?;
        check(
            "scanner_resolution_deg",
            self.scanner_resolution_deg,
            0.05,
            10.0,
            false,
        )?;
        check("scanner_noise_m", self.scanner_noise_m, 0.0, 1.0, false)?;
        check("rope_range_m", self.rope_range_m, 0.0, 100.0, true)?;
        check("rope_fov_deg", self.rope_fov_deg, 0.0, 360.0, true)?;
        check("rope_noise_m", self.rope_noise_m, 0.0, 1.0, false)?;
        Ok(())
    }

    /// The scanner these numbers describe.
    pub fn scanner(&self) -> ScannerSpec {
        ScannerSpec {
            range_m: self.scanner_range_m,
            fov_rad: self.scanner_fov_deg.to_radians(),
            resolution_rad: self.scanner_resolution_deg.to_radians(),
            noise_m: self.scanner_noise_m,
        }
    }

    /// The rope detector these numbers describe.
    pub fn rope_detector(&self) -> RopeDetectorSpec {
        RopeDetectorSpec {
            range_m: self.rope_range_m,
            fov_rad: self.rope_fov_deg.to_radians(),
            noise_m: self.rope_noise_m,
        }
    }

    /// `spec` with its scanner and rope detector (if it carries them) set to these numbers.
    pub fn apply(&self, mut spec: robots::RobotSpec) -> robots::RobotSpec {
        if spec.scanner.is_some() {
            spec.scanner = Some(self.scanner());
        }
        if spec.rope_detector.is_some() {
            spec.rope_detector = Some(self.rope_detector());
        }
        spec
    }
}
