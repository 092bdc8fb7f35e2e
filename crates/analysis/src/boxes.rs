//! Boxes and arrangements of boxes.

use geom::{ConvexPolygon, DVec2, Pose};
use serde::Serialize;

/// Smallest box side accepted, metres.
pub const MIN_SIDE: f64 = 1e-3;
/// Largest box side accepted, metres.
pub const MAX_SIDE: f64 = 1e3;

/// Why a box or an arrangement was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoxError {
    /// A side is non-finite, non-positive or outside [`MIN_SIDE`, `MAX_SIDE`].
    #[error("box {index}: {reason}")]
    BadSide {
        /// 1-based index of the box in the list.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// The text could not be read as `LxW,LxW,...`.
    #[error("{0}")]
    Syntax(String),
}

/// A rectangular box: `length` (m) along its own x axis, `width` (m) along its y axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxDims {
    /// Side along the box's own x axis, metres.
    pub length: f64,
    /// Side along the box's own y axis, metres.
    pub width: f64,
}

impl BoxDims {
    /// Validates both sides: finite, within [`MIN_SIDE`, `MAX_SIDE`] metres.
    pub fn new(length: f64, width: f64) -> Result<Self, String> {
        for (name, v) in [("length", length), ("width", width)] {
            if !v.is_finite() {
                return Err(format!("{name} must be a finite number of metres, got {v}"));
            }
            if v <= 0.0 {
                return Err(format!("{name} must be positive, got {v} m"));
            }
            if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
                return Err(format!(
                    "{name} {v} m is outside [{MIN_SIDE}, {MAX_SIDE}] m"
                ));
            }
        }
        Ok(Self { length, width })
    }

    /// The box as a polygon centred at the origin at heading 0.
    pub fn polygon(&self) -> ConvexPolygon {
        ConvexPolygon::rectangle(self.length, self.width).expect("validated sides")
    }

    /// The four corners at `pose`, counter-clockwise.
    #[inline]
    pub fn corners(&self, pose: &Pose) -> [DVec2; 4] {
        let (hl, hw) = (0.5 * self.length, 0.5 * self.width);
        let r = DVec2::from_angle(pose.heading);
        let c = pose.position;
        [
            c + r.rotate(DVec2::new(-hl, -hw)),
            c + r.rotate(DVec2::new(hl, -hw)),
            c + r.rotate(DVec2::new(hl, hw)),
            c + r.rotate(DVec2::new(-hl, hw)),
        ]
    }

    /// Radius of gyration about the centre (m): sqrt((L² + W²) / 12).
    pub fn radius_of_gyration(&self) -> f64 {
        ((self.length * self.length + self.width * self.width) / 12.0).sqrt()
    }

    /// Perimeter, metres.
    pub fn perimeter(&self) -> f64 {
        2.0 * (self.length + self.width)
    }
}

/// Parses `LxW,LxW,...` (metres), e.g. `1.0x0.5,0.8x0.4,0.6x0.6`.
pub fn parse_boxes(text: &str) -> Result<Vec<BoxDims>, BoxError> {
    let text = text.trim();
    if text.is_empty() {
        return Err(BoxError::Syntax(
            "no boxes given; expected LxW,LxW,...".into(),
        ));
    }
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            let (l, w) = item.split_once(['x', 'X']).ok_or_else(|| {
                BoxError::Syntax(format!(
                    "box {}: `{item}` is not LxW (length x width in metres, e.g. 1.0x0.5)",
                    i + 1
                ))
            })?;
            let num = |s: &str, what: &str| {
                s.trim().parse::<f64>().map_err(|_| {
                    BoxError::Syntax(format!(
                        "box {}: {what} `{}` is not a number",
                        i + 1,
                        s.trim()
                    ))
                })
            };
            let (l, w) = (num(l, "length")?, num(w, "width")?);
            BoxDims::new(l, w).map_err(|reason| BoxError::BadSide {
                index: i + 1,
                reason,
            })
        })
        .collect()
}

/// Parses poses `x,y,deg;x,y,deg;...` (metres, metres, degrees) into [`Pose`]s (radians).
pub fn parse_poses(text: &str) -> Result<Vec<Pose>, String> {
    let text = text.trim();
    if text.is_empty() {
        return Err("no poses given; expected x,y,deg;x,y,deg;...".into());
    }
    text.split(';')
        .enumerate()
        .map(|(i, item)| {
            let parts: Vec<&str> = item.split(',').map(str::trim).collect();
            if parts.len() != 3 {
                return Err(format!(
                    "pose {}: `{}` is not x,y,deg (metres, metres, degrees)",
                    i + 1,
                    item.trim()
                ));
            }
            let mut v = [0.0; 3];
            for (k, (p, name)) in parts.iter().zip(["x", "y", "deg"]).enumerate() {
                let x: f64 = p
                    .parse()
                    .map_err(|_| format!("pose {}: {name} `{p}` is not a number", i + 1))?;
                if !x.is_finite() || x.abs() > 1e4 {
                    return Err(format!(
                        "pose {}: {name} must be finite and within ±1e4, got {x}",
                        i + 1
                    ));
                }
                v[k] = x;
            }
            Ok(Pose::new(v[0], v[1], v[2].to_radians()))
        })
        .collect()
}

/// All corners of an arrangement, box by box.
pub fn arrangement_corners(boxes: &[BoxDims], poses: &[Pose]) -> Vec<DVec2> {
    boxes
        .iter()
        .zip(poses)
        .flat_map(|(b, p)| b.corners(p))
        .collect()
}

/// The potential: perimeter (m) of the convex hull of all corners of an arrangement.
pub fn hull_perimeter(boxes: &[BoxDims], poses: &[Pose]) -> f64 {
    geom::hull_perimeter(&arrangement_corners(boxes, poses))
}

/// A pose as reported: position (m) and heading in degrees, normalised to [0, 180) for
/// rectangles (which are 180°-periodic).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseReport {
    /// Centre x, metres.
    pub x: f64,
    /// Centre y, metres.
    pub y: f64,
    /// Heading, degrees in [0, 180).
    pub heading_deg: f64,
}

impl From<&Pose> for PoseReport {
    fn from(p: &Pose) -> Self {
        let mut h = p.heading.to_degrees().rem_euclid(180.0);
        if h >= 180.0 - 1e-9 {
            h = 0.0;
        }
        Self {
            x: p.position.x,
            y: p.position.y,
            heading_deg: h,
        }
    }
}
