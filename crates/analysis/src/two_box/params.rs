//! Box dimensions, the contact parameters (p, θ) and the eight named vertices.
//!
//! All lengths are in units of box A's contact-edge length l1 (the paper rescales so that
//! l1 = 1), so with l1 = 1 m they are metres. Angles are radians.

use geom::DVec2;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;
use std::fmt;

/// Smallest accepted box dimension, in units of l1 (= metres when l1 = 1 m).
pub const MIN_DIM: f64 = 1e-3;
/// Largest accepted box dimension, in units of l1 (= metres when l1 = 1 m).
pub const MAX_DIM: f64 = 1e3;

/// Why a two-box input was refused: the field at fault and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwoBoxError {
    /// A parameter is out of its valid range (or not finite).
    #[error("{field}: {reason}")]
    Invalid {
        /// The parameter at fault, as named in this module (`w1`, `l2`, `w2`, `p`, `theta`,
        /// `samples`, `theta_max`, `class`, ...).
        field: &'static str,
        /// Why it was refused.
        reason: String,
    },
}

impl TwoBoxError {
    /// A refusal of `field` for `reason`.
    pub fn invalid(field: &'static str, reason: impl Into<String>) -> Self {
        Self::Invalid {
            field,
            reason: reason.into(),
        }
    }

    /// The parameter at fault.
    pub fn field(&self) -> &'static str {
        match self {
            Self::Invalid { field, .. } => field,
        }
    }

    /// Why it was refused.
    pub fn reason(&self) -> &str {
        match self {
            Self::Invalid { reason, .. } => reason,
        }
    }
}

/// The eight box corners, in the paper's names. The order of the variants (a1 < a2 < … <
/// b4) is the order used to break ties when two corners coincide and to canonicalise
/// arrangement classes.
///
/// Box A goes a1 → a2 → a3 → a4 around its boundary, box B b1 → b2 → b3 → b4; in this
/// module's frame both of these orders are *clockwise* (see [`TwoBoxDims::vertices`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Name {
    /// Box A, (0, −w1).
    A1,
    /// Box A, (0, 0): the end of the contact edge farther from the contact when p = 1.
    A2,
    /// Box A, (1, 0): the end of the contact edge from which p is measured.
    A3,
    /// Box A, (1, −w1).
    A4,
    /// Box B, the corner touching A's edge a2a3, at (1 − p, 0).
    B1,
    /// Box B, b1 + w2·(−sin θ, cos θ).
    B2,
    /// Box B, b2 + (b4 − b1): the corner opposite b1.
    B3,
    /// Box B, b1 + l2·(cos θ, sin θ).
    B4,
}

impl Name {
    /// All eight names, in order (the index of a name is its position here).
    pub const ALL: [Name; 8] = [
        Name::A1,
        Name::A2,
        Name::A3,
        Name::A4,
        Name::B1,
        Name::B2,
        Name::B3,
        Name::B4,
    ];

    /// Position in [`Name::ALL`] (0..8).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name as the paper writes it: `"a1"` … `"b4"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Name::A1 => "a1",
            Name::A2 => "a2",
            Name::A3 => "a3",
            Name::A4 => "a4",
            Name::B1 => "b1",
            Name::B2 => "b2",
            Name::B3 => "b3",
            Name::B4 => "b4",
        }
    }

    /// Parses `"a1"` … `"b4"` (case-insensitive).
    pub fn parse(text: &str) -> Option<Name> {
        let lower = text.trim().to_ascii_lowercase();
        Name::ALL.into_iter().find(|n| n.as_str() == lower)
    }

    /// True for a corner of box A.
    pub fn is_a(self) -> bool {
        self.index() < 4
    }

    /// Position of the corner within its own box's cycle (0..4): a1 → 0 … a4 → 3,
    /// b1 → 0 … b4 → 3.
    pub fn corner(self) -> usize {
        self.index() % 4
    }

    /// True when `self` and `other` are the two ends of one edge of the same box.
    pub fn is_box_edge_with(self, other: Name) -> bool {
        self.is_a() == other.is_a() && (self.corner() + 4 - other.corner()) % 4 % 2 == 1
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The sine and cosine of θ, with θ = π/2 mapped to exactly (1, 0) so that the θ = 90°
/// edge-edge contact is exactly flush (the library cosine of `FRAC_PI_2` is 6e-17).
pub(crate) fn sin_cos(theta: f64) -> (f64, f64) {
    if theta == FRAC_PI_2 {
        (1.0, 0.0)
    } else {
        theta.sin_cos()
    }
}

/// Validated dimensions of the two boxes, in units of l1 (box A's contact-edge length, set
/// to 1 as in the paper; with l1 = 1 m these are metres).
///
/// Box A is l1 × w1 = 1 × w1, box B is l2 × w2 (l2 along B's edge b1b4, w2 along b1b2).
/// Each dimension is finite and within [[`MIN_DIM`], [`MAX_DIM`]]; [`TwoBoxDims::new`] is the
/// only way in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwoBoxDims {
    w1: f64,
    l2: f64,
    w2: f64,
}

impl TwoBoxDims {
    /// Validates the dimensions w1 (A's width), l2 and w2 (B's length and width), each in
    /// units of l1, finite and within [1e-3, 1e3]. The error names the field.
    pub fn new(w1: f64, l2: f64, w2: f64) -> Result<Self, TwoBoxError> {
        for (field, value) in [("w1", w1), ("l2", l2), ("w2", w2)] {
            if !value.is_finite() {
                return Err(TwoBoxError::invalid(
                    field,
                    format!("must be a finite number, got {value}"),
                ));
            }
            if value <= 0.0 {
                return Err(TwoBoxError::invalid(
                    field,
                    format!("must be positive, got {value}"),
                ));
            }
            if !(MIN_DIM..=MAX_DIM).contains(&value) {
                return Err(TwoBoxError::invalid(
                    field,
                    format!("must be within [{MIN_DIM}, {MAX_DIM}] (units of l1 = 1), got {value}"),
                ));
            }
        }
        Ok(Self { w1, l2, w2 })
    }

    /// Width of box A (edges a1a2 and a3a4), units of l1.
    pub fn w1(&self) -> f64 {
        self.w1
    }

    /// Length of box B (edges b1b4 and b2b3), units of l1.
    pub fn l2(&self) -> f64 {
        self.l2
    }

    /// Width of box B (edges b1b2 and b3b4), units of l1.
    pub fn w2(&self) -> f64 {
        self.w2
    }

    /// Length of the box edge between two adjacent corners of one box (1, w1, l2 or w2), or
    /// `None` when `a` and `b` are not the two ends of a box edge.
    pub fn edge_length(&self, a: Name, b: Name) -> Option<f64> {
        if !a.is_box_edge_with(b) {
            return None;
        }
        // The lower corner index of the edge (with the wrap 3 → 0 as edge 3).
        let (lo, hi) = (a.corner().min(b.corner()), a.corner().max(b.corner()));
        let edge = if lo == 0 && hi == 3 { 3 } else { lo };
        Some(if a.is_a() {
            // a1a2 = w1, a2a3 = 1, a3a4 = w1, a4a1 = 1.
            if edge % 2 == 0 {
                self.w1
            } else {
                1.0
            }
        } else if edge % 2 == 0 {
            // b1b2 = w2, b3b4 = w2.
            self.w2
        } else {
            // b2b3 = l2, b4b1 = l2.
            self.l2
        })
    }

    /// Offset of a corner of box B from b1 in B's own frame (x along b1→b4, y along
    /// b1→b2), units of l1: b1 (0, 0), b2 (0, w2), b3 (l2, w2), b4 (l2, 0).
    /// `None` for a corner of box A.
    pub fn b_offset(&self, name: Name) -> Option<DVec2> {
        match name {
            Name::B1 => Some(DVec2::ZERO),
            Name::B2 => Some(DVec2::new(0.0, self.w2)),
            Name::B3 => Some(DVec2::new(self.l2, self.w2)),
            Name::B4 => Some(DVec2::new(self.l2, 0.0)),
            _ => None,
        }
    }

    /// Position of a corner of box A (fixed, independent of p and θ), units of l1:
    /// a1 (0, −w1), a2 (0, 0), a3 (1, 0), a4 (1, −w1). `None` for a corner of box B.
    pub fn a_position(&self, name: Name) -> Option<DVec2> {
        match name {
            Name::A1 => Some(DVec2::new(0.0, -self.w1)),
            Name::A2 => Some(DVec2::ZERO),
            Name::A3 => Some(DVec2::new(1.0, 0.0)),
            Name::A4 => Some(DVec2::new(1.0, -self.w1)),
            _ => None,
        }
    }

    /// The eight corners for contact parameters `p` (distance from the contact b1 to a3,
    /// units of l1) and `theta` (angle of B's edge b1b4 to A's edge a2a3, radians).
    ///
    /// Frame: a2 = (0, 0), e = +x along a2→a3, n = +y (A's outward normal on the contact
    /// edge), so a3 = (1, 0), a1 = (0, −w1), a4 = (1, −w1), b1 = (1 − p, 0),
    /// b4 = b1 + l2·(cos θ, sin θ), b2 = b1 + w2·(−sin θ, cos θ), b3 = b2 + (b4 − b1).
    /// The boxes touch without overlapping for p ∈ [0, 1] and θ ∈ [0, π/2]; the formulas are
    /// evaluated for any finite p and θ (the closed forms are differentiated there).
    pub fn vertices(&self, p: f64, theta: f64) -> Vertices {
        let (s, c) = sin_cos(theta);
        let b1 = DVec2::new(1.0 - p, 0.0);
        let along = DVec2::new(c, s) * self.l2;
        let across = DVec2::new(-s, c) * self.w2;
        let b4 = b1 + along;
        let b2 = b1 + across;
        let b3 = b2 + along;
        Vertices {
            points: [
                DVec2::new(0.0, -self.w1),
                DVec2::ZERO,
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, -self.w1),
                b1,
                b2,
                b3,
                b4,
            ],
        }
    }
}

/// Validated contact parameters: p ∈ [0, 1] (distance from b1 to a3 along A's edge, units
/// of l1) and θ ∈ [0, π/2] (radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    p: f64,
    theta: f64,
}

impl Contact {
    /// Validates p ∈ [0, 1] (units of l1) and θ ∈ [0, π/2] (radians); the error names `p` or
    /// `theta`.
    pub fn new(p: f64, theta: f64) -> Result<Self, TwoBoxError> {
        if !p.is_finite() || !(0.0..=1.0).contains(&p) {
            return Err(TwoBoxError::invalid(
                "p",
                format!("must be a finite number in [0, 1], got {p}"),
            ));
        }
        if !theta.is_finite() || !(0.0..=FRAC_PI_2).contains(&theta) {
            return Err(TwoBoxError::invalid(
                "theta",
                format!("must be a finite angle in [0, π/2] rad, got {theta}"),
            ));
        }
        Ok(Self { p, theta })
    }

    /// [`Contact::new`] with θ in degrees, θ ∈ [0°, 90°] (90° maps exactly to π/2).
    pub fn from_degrees(p: f64, theta_deg: f64) -> Result<Self, TwoBoxError> {
        if !theta_deg.is_finite() || !(0.0..=90.0).contains(&theta_deg) {
            return Err(TwoBoxError::invalid(
                "theta_deg",
                format!("must be a finite angle in [0, 90] degrees, got {theta_deg}"),
            ));
        }
        let theta = if theta_deg == 90.0 {
            FRAC_PI_2
        } else {
            theta_deg.to_radians().min(FRAC_PI_2)
        };
        Self::new(p, theta)
    }

    /// Distance from the contact b1 to a3, units of l1, in [0, 1].
    pub fn p(&self) -> f64 {
        self.p
    }

    /// Angle of B's edge b1b4 to A's edge, radians, in [0, π/2].
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// The same angle in degrees.
    pub fn theta_deg(&self) -> f64 {
        self.theta.to_degrees()
    }
}

/// The eight corners of one two-box arrangement, indexed by [`Name`]; coordinates in units
/// of l1 in the frame of [`TwoBoxDims::vertices`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertices {
    points: [DVec2; 8],
}

impl Vertices {
    /// The position of one corner.
    pub fn get(&self, name: Name) -> DVec2 {
        self.points[name.index()]
    }

    /// All eight positions, in [`Name::ALL`] order.
    pub fn as_array(&self) -> &[DVec2; 8] {
        &self.points
    }

    /// (name, position) pairs in [`Name::ALL`] order.
    pub fn iter(&self) -> impl Iterator<Item = (Name, DVec2)> + '_ {
        Name::ALL.into_iter().map(|n| (n, self.points[n.index()]))
    }

    /// Names of the convex-hull vertices, counter-clockwise, starting at the lowest point
    /// (smallest y, then smallest x; this is always a1). The hull is strictly convex:
    /// corners lying on a hull edge are left out. When corners coincide (b1 = a3 at p = 0,
    /// b1 = a2 at p = 1, b2 = a2 at θ = π/2 with p = 1 − w2, b4 = a3 at θ = 0 with p = l2)
    /// the first name in a1..b4 order is the one kept; in this chart such a shared point
    /// always lies inside the hull or on a straight hull edge, so neither name is reported.
    pub fn hull_names(&self) -> Vec<Name> {
        let mut scratch = HullScratch::default();
        self.hull_with(&mut scratch);
        scratch.names().collect()
    }

    /// Perimeter of the convex hull of the eight corners (the wrapping potential), units of
    /// l1.
    pub fn hull_perimeter(&self) -> f64 {
        self.hull_with(&mut HullScratch::default())
    }

    /// Allocation-free hull: writes the hull's corner indices (as [`Vertices::hull_names`])
    /// into `scratch` and returns the hull perimeter (units of l1).
    pub(crate) fn hull_with(&self, scratch: &mut HullScratch) -> f64 {
        geom::hull::convex_hull_indices_into(&self.points, &mut scratch.order, &mut scratch.idx);
        let idx = &scratch.idx;
        let n = idx.len();
        (0..n)
            .map(|k| self.points[idx[k]].distance(self.points[idx[(k + 1) % n]]))
            .sum()
    }
}

/// Reusable buffers for [`Vertices::hull_with`].
#[derive(Debug, Default, Clone)]
pub(crate) struct HullScratch {
    order: Vec<usize>,
    idx: Vec<usize>,
}

impl HullScratch {
    /// The names of the last hull computed, counter-clockwise from the lowest point.
    pub(crate) fn names(&self) -> impl Iterator<Item = Name> + '_ {
        self.idx.iter().map(|&i| Name::ALL[i])
    }
}
