//! The paper's signals as a robot notices them with its own sensors: a tug or a drag
//! noticed by odometry, the stop signal noticed as a speed drop, and timeouts.

use crate::{Observation, OdoPose, STOP_SIGNAL_RATIO};

/// Notices being moved: fires when odometry has moved more than `threshold_m` (m) from
/// where it was armed. The paper's tug ("just enough for the active robot to notice itself
/// moving") and Bonnie's "she has moved" are this detector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveDetector {
    /// Distance that counts as moved, m.
    pub threshold_m: f64,
    origin: Option<OdoPose>,
}

impl MoveDetector {
    /// A detector that fires beyond `threshold_m` m, not yet armed.
    pub fn new(threshold_m: f64) -> Self {
        Self {
            threshold_m,
            origin: None,
        }
    }

    /// Arms at the current odometry pose.
    pub fn arm(&mut self, obs: &Observation) {
        self.origin = Some(obs.odometry);
    }

    /// Whether armed.
    pub fn armed(&self) -> bool {
        self.origin.is_some()
    }

    /// The distance moved since armed, m (0 when not armed).
    pub fn moved_m(&self, obs: &Observation) -> f64 {
        self.origin.map_or(0.0, |o| obs.odometry.distance(&o))
    }

    /// Whether the robot has moved beyond the threshold since armed.
    pub fn fired(&self, obs: &Observation) -> bool {
        self.armed() && self.moved_m(obs) > self.threshold_m
    }
}

/// Notices the stop signal: the measured forward speed stays below
/// [`STOP_SIGNAL_RATIO`] × the commanded speed for `debounce_s` s, once `grace_s` s have
/// passed since the motion was commanded (the robot needs time to reach its speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopDetector {
    /// Time after arming before the detector listens, s.
    pub grace_s: f64,
    /// How long the speed must stay low, s.
    pub debounce_s: f64,
    armed_at: f64,
    low_since: Option<f64>,
}

impl StopDetector {
    /// A detector with the given grace and debounce times (s).
    pub fn new(grace_s: f64, debounce_s: f64) -> Self {
        Self {
            grace_s,
            debounce_s,
            armed_at: f64::INFINITY,
            low_since: None,
        }
    }

    /// Starts listening at `obs.time_s` + grace.
    pub fn arm(&mut self, obs: &Observation) {
        self.armed_at = obs.time_s;
        self.low_since = None;
    }

    /// Feeds one observation taken while `commanded_mps` (m/s) was commanded; true once the
    /// stop signal is noticed.
    pub fn update(&mut self, obs: &Observation, commanded_mps: f64) -> bool {
        if obs.time_s < self.armed_at + self.grace_s || commanded_mps == 0.0 {
            self.low_since = None;
            return false;
        }
        // Speed along the commanded direction; moving the wrong way counts as stopped.
        let along = obs.forward_velocity_mps * commanded_mps.signum();
        if along < STOP_SIGNAL_RATIO * commanded_mps.abs() {
            let since = *self.low_since.get_or_insert(obs.time_s);
            obs.time_s - since >= self.debounce_s
        } else {
            self.low_since = None;
            false
        }
    }
}

impl StopDetector {
    /// Whether it was never armed.
    pub fn armed_at_infinity(&self) -> bool {
        self.armed_at == f64::INFINITY
    }
}

/// Whether a robot waiting to be towed after its tug should take the tug as lost and tug
/// again: `elapsed_s` s after the tug it has travelled `towed_m` m, less than `min_m` m per
/// `retry_s` s on average. A tow (0.1-0.15 m/s) covers that many times over; a tug spent
/// taking up slack leaves the robot still, or creeping a few centimetres as the rope
/// settles, which a fixed threshold on the total (not the rate) takes for a tow once enough
/// time has passed (seed 11 of `paper` on the corrected rope, `RopeModelOptions::CORRECTED`,
/// creeps 5.8 cm in 40 s).
pub fn tug_lost(towed_m: f64, elapsed_s: f64, retry_s: f64, min_m: f64) -> bool {
    elapsed_s > retry_s && towed_m < min_m * elapsed_s / retry_s
}

/// Bearing of the nearest thing the sonar sees, rad in the robot's frame (0 ahead,
/// counter-clockwise positive), or `None` when nothing echoes. The transducers are
/// 360°/n apart, so the bearing is the mean of the nearest one's and those of its
/// neighbours that echo within `band_m` (m) of it: a group seen by two transducers is
/// aimed between them rather than at either.
pub fn nearest_echo_bearing(obs: &Observation, band_m: f64) -> Option<f64> {
    let n = obs.sonar_m.len();
    let (k0, r0) = obs
        .sonar_m
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let step = std::f64::consts::TAU / n as f64;
    let (mut sum, mut count) = (0.0, 0.0);
    // Walk outwards both ways while the neighbours stay within the band (offsets in steps),
    // each transducer counted once even when the whole ring is within it.
    for dir in [-1_i64, 1] {
        let mut off = if dir < 0 { 0 } else { 1 };
        while (off as usize) < n && (count as usize) < n {
            let k = (k0 as i64 + dir * off).rem_euclid(n as i64) as usize;
            if obs.sonar_m[k] > r0 + band_m {
                break;
            }
            sum += (dir * off) as f64 * step;
            count += 1.0;
            off += 1;
        }
    }
    let bearing = k0 as f64 * step + sum / count;
    Some((bearing + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::{nearest_echo_bearing, tug_lost};
    use crate::Observation;

    fn sonar(ranges: &[f64]) -> Observation {
        Observation {
            sonar_m: ranges.to_vec(),
            ..Default::default()
        }
    }

    #[test]
    fn the_nearest_echo_is_aimed_between_the_transducers_that_see_it() {
        let inf = f64::INFINITY;
        let q = std::f64::consts::FRAC_PI_2;
        assert_eq!(nearest_echo_bearing(&sonar(&[inf; 4]), 0.3), None);
        // One transducer (90°) sees it.
        let b = nearest_echo_bearing(&sonar(&[inf, 1.0, 3.0, inf]), 0.3).unwrap();
        assert!((b - q).abs() < 1e-12, "{b}");
        // Two (0° and 270°): between them, at −45°, across the wrap.
        let b = nearest_echo_bearing(&sonar(&[1.0, inf, inf, 1.1]), 0.3).unwrap();
        assert!((b + 0.5 * q).abs() < 1e-12, "{b}");
        // A far neighbour outside the band is not part of it.
        let b = nearest_echo_bearing(&sonar(&[1.0, 2.0, inf, inf]), 0.3).unwrap();
        assert!(b.abs() < 1e-12, "{b}");
        // Everything at one range (inside a ring of boxes): a finite bearing, each
        // transducer once.
        let b = nearest_echo_bearing(&sonar(&[1.0; 4]), 0.3).unwrap();
        assert!(b.is_finite() && b.abs() <= std::f64::consts::PI, "{b}");
    }

    #[test]
    fn a_tug_is_lost_by_the_rate_of_travel_not_its_total() {
        // Before the retry time nothing is judged.
        assert!(!tug_lost(0.0, 4.9, 5.0, 0.05));
        // Still, or creeping as the rope settles (seed 11: 5.8 cm in 40 s): lost.
        assert!(tug_lost(0.0, 5.1, 5.0, 0.05));
        assert!(tug_lost(0.058, 40.0, 5.0, 0.05));
        // Towed at 0.1 m/s, even from a late start: not lost.
        assert!(!tug_lost(0.1 * 4.0, 5.1, 5.0, 0.05));
        assert!(!tug_lost(0.1 * 35.0, 40.0, 5.0, 0.05));
    }
}
