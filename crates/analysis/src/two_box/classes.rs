//! Arrangement classes (cyclic sequences of hull corners), the paper's nine classes, and the
//! closed form of the perimeter of each class with its gradient.
//!
//! # Closed forms, derived from the sequence
//!
//! Walk a class's cyclic sequence. A pair of consecutive names from the *same* box is always
//! an edge of that box, so its hull edge has a constant length (1, w1, l2 or w2):
//!
//! > If two corners x, y of one rectangle are consecutive on the convex hull of the union,
//! > the line xy supports the union, so every corner of that rectangle lies on one side of
//! > it. The two other corners of a rectangle lie strictly on opposite sides of a diagonal,
//! > so xy is not a diagonal: x and y are adjacent, and the hull edge is the box edge.
//!
//! [`ArrangementClass::from_ccw`] enforces this (it refuses a sequence with a same-box
//! diagonal), so every class has a closed form. A pair from different boxes is a *bridge*
//! (a_i, b_j); its length follows from the law of cosines in the triangle a_i, b1, b_j:
//!
//! > |b_j − a_i|² = |b1 − a_i|² + |β_j|² + 2 (b1 − a_i)·R(θ)β_j,
//!
//! with b1 − a_i = (1 − p − x_i, −y_i) and β_j the corner's offset from b1 in B's frame
//! (b1 (0, 0), b2 (0, w2), b3 (l2, w2), b4 (l2, 0)). Its gradient is
//! ∂|·|/∂p = −((b1 − a_i)_x + (R(θ)β_j)_x)/|·| and ∂|·|/∂θ = (b1 − a_i)·R′(θ)β_j/|·|.
//! The closed form of a class is the sum of the constant edges and the bridges; it equals the
//! hull perimeter wherever (p, θ) is in the class.
//!
//! # Which classes exist: four inequalities
//!
//! For p ∈ [0, 1] and θ ∈ [0, π/2] the hull is always a1, a4, …, b3, …: a1 and a4 are the
//! only lowest points (A lies in y ≤ 0 down to −w1, B in y ≥ 0), b3 is the highest point,
//! and b1 = (1 − p, 0) lies on the segment a2a3, so it is never a hull vertex. The other
//! four corners are on the hull exactly when (strict inequalities; equality is a class
//! boundary of measure zero):
//!
//! - **a2** ⟺ w2 sin θ < 1 − p: B's leftmost corner b2 has x = 1 − p − w2 sin θ; if it is
//!   right of A's left side, a2 is the top of the leftmost line; if left of it, a2 is
//!   strictly right of the segment a1b2.
//! - **a3** ⟺ l2 cos θ < p: the mirror image (B's rightmost corner b4 has
//!   x = 1 − p + l2 cos θ).
//! - **b4** ⟺ l2 > p cos θ: if a3 is off the hull, b4 is the rightmost point; otherwise b4
//!   is off the hull iff it is left of a3→b3, and cross(b3 − a3, b4 − a3) = w2 (p cos θ − l2).
//! - **b2** ⟺ w2 > (1 − p) sin θ: the mirror image.
//!
//! Since l2 cos θ ≥ p implies l2 ≥ p cos θ, a3 and b4 are never both off the hull, and
//! likewise a2 and b2. That leaves 3 × 3 = 9 classes, the hull being
//! a1, a4, (a3), (b4), b3, (b2), (a2), the corners in parentheses being optional
//! ([`ArrangementClass::predict`]). Eight of them are the paper's A1–A3 and A5–A9. The
//! ninth, a1, a4, a3, b3, b2 (the paper would print it a3, a4, a1, b2, b3), is missing from
//! the paper's list; it needs l2 < p cos θ and w2 sin θ > 1 − p: a narrow B (l2 < 1)
//! leaning left past a2. The paper's A4 = a4, a1, a2, b2, b3 has both a3 and b4 off the
//! hull, which needs p = l2 cos θ and l2 = p cos θ, i.e. θ = 0 and p = l2: B flush on A
//! with their right sides aligned, where a3 = b4 lies on the hull edge a4b3. It is empty
//! for every generic (p, θ).

use super::params::{sin_cos, TwoBoxDims, TwoBoxError, Vertices};
use super::Name;
use geom::DVec2;
use serde::Serialize;
use std::fmt;

/// An arrangement class: the cyclic sequence of box corners on the convex hull,
/// counter-clockwise, rotated to start at its smallest name (a1 < a2 < … < b4), so that equal
/// classes compare equal and print the same way.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(transparent)]
pub struct ArrangementClass {
    names: Vec<Name>,
}

impl ArrangementClass {
    /// A class from its corners in counter-clockwise order (any rotation). Refuses fewer
    /// than three names, repeated names, and same-box neighbours that are not the two ends of
    /// a box edge (a hull never has a box diagonal as an edge; see the module docs). The
    /// error's field is `class`.
    pub fn from_ccw(names: &[Name]) -> Result<Self, TwoBoxError> {
        let n = names.len();
        if n < 3 {
            return Err(TwoBoxError::invalid(
                "class",
                format!("needs at least 3 corners, got {n}"),
            ));
        }
        for (i, a) in names.iter().enumerate() {
            if names[..i].contains(a) {
                return Err(TwoBoxError::invalid(
                    "class",
                    format!("corner {a} appears twice"),
                ));
            }
        }
        for k in 0..n {
            let (x, y) = (names[k], names[(k + 1) % n]);
            if x.is_a() == y.is_a() && !x.is_box_edge_with(y) {
                return Err(TwoBoxError::invalid(
                    "class",
                    format!(
                        "{x} and {y} are consecutive but are opposite corners of one box; \
                         a convex hull never has a box diagonal as an edge"
                    ),
                ));
            }
        }
        Ok(Self::canonical(names))
    }

    /// A class from the paper's printing order, which is clockwise in this module's frame:
    /// the sequence is reversed, then validated as [`ArrangementClass::from_ccw`].
    pub fn from_cw(names: &[Name]) -> Result<Self, TwoBoxError> {
        let reversed: Vec<Name> = names.iter().rev().copied().collect();
        Self::from_ccw(&reversed)
    }

    /// Parses a comma- or space-separated counter-clockwise list such as `"a1,a4,b4,b3"`.
    pub fn parse_ccw(text: &str) -> Result<Self, TwoBoxError> {
        let mut names = Vec::new();
        for part in text.split(|c: char| c == ',' || c.is_whitespace()) {
            if part.is_empty() {
                continue;
            }
            names.push(Name::parse(part).ok_or_else(|| {
                TwoBoxError::invalid("class", format!("unknown corner name {part:?}"))
            })?);
        }
        Self::from_ccw(&names)
    }

    /// Rotation to the smallest name, without validation (for hulls, which are valid).
    pub(crate) fn canonical(names: &[Name]) -> Self {
        let start = (0..names.len()).min_by_key(|&i| names[i]).unwrap_or(0);
        let mut v = names.to_vec();
        v.rotate_left(start);
        Self { names: v }
    }

    /// The corners, counter-clockwise, starting at the smallest name.
    pub fn names(&self) -> &[Name] {
        &self.names
    }

    /// Number of corners on the hull.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Always false (a class has at least three corners); present for API symmetry.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The same cycle traversed the other way (clockwise), canonicalised. This is how the
    /// paper prints its classes.
    pub fn reversed(&self) -> Self {
        let rev: Vec<Name> = self.names.iter().rev().copied().collect();
        Self::canonical(&rev)
    }

    /// True when `other` is the same cycle in either direction.
    pub fn same_cycle_up_to_reversal(&self, other: &ArrangementClass) -> bool {
        self == other || *self == other.reversed()
    }

    /// The paper's label of this class, if it is one of the nine printed in section 3.1.
    /// Matching is exact in orientation: the paper's sequences, reversed to
    /// counter-clockwise, are compared (see [`PaperClass::class`]).
    pub fn paper_label(&self) -> Option<PaperClass> {
        PaperClass::ALL.into_iter().find(|c| c.class() == *self)
    }

    /// The class predicted by the four inequalities of the module docs, without computing a
    /// hull: a1, a4, then a3 if l2 cos θ < p, b4 if l2 > p cos θ, b3, b2 if
    /// w2 > (1 − p) sin θ, a2 if w2 sin θ < 1 − p. Equal to the hull's class for generic
    /// (p, θ) ∈ [0, 1] × [0, π/2] (at an equality the hull may drop a collinear corner or
    /// report a coincident one under another name).
    pub fn predict(dims: TwoBoxDims, p: f64, theta: f64) -> Self {
        let (s, c) = sin_cos(theta);
        let (l2, w2) = (dims.l2(), dims.w2());
        let mut names = vec![Name::A1, Name::A4];
        if l2 * c < p {
            names.push(Name::A3);
        }
        if l2 > p * c {
            names.push(Name::B4);
        }
        names.push(Name::B3);
        if w2 > (1.0 - p) * s {
            names.push(Name::B2);
        }
        if w2 * s < 1.0 - p {
            names.push(Name::A2);
        }
        Self::canonical(&names)
    }

    /// The closed-form perimeter of this class for box dimensions `dims`.
    pub fn closed_form(&self, dims: TwoBoxDims) -> ClosedForm {
        ClosedForm::new(self.clone(), dims)
    }
}

impl fmt::Display for ArrangementClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, n) in self.names.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            f.write_str(n.as_str())?;
        }
        Ok(())
    }
}

impl Vertices {
    /// The arrangement class of these corners: [`Vertices::hull_names`], canonicalised.
    pub fn class(&self) -> ArrangementClass {
        ArrangementClass::canonical(&self.hull_names())
    }
}

/// The nine arrangement classes printed in the paper (section 3.1), A1 … A9.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum PaperClass {
    /// a4, a1, a2, b2, b3, b4 (the arrangement of the paper's Figure 4).
    A1,
    /// a4, a1, a2, b3, b4.
    A2,
    /// a3, a4, a1, a2, b2, b3, b4.
    A3,
    /// a4, a1, a2, b2, b3. Empty for generic (p, θ): it needs a3 and b4 both off the hull,
    /// which happens only at θ = 0, p = l2 (B flush on A with right sides aligned; see the
    /// module docs). The census never finds it; a1, a4, a3, b3, b2 is found instead.
    A4,
    /// a3, a4, a1, a2, b3.
    A5,
    /// a3, a4, a1, a2, b3, b4.
    A6,
    /// a3, a4, a1, b2, b3, b4.
    A7,
    /// a3, a4, a1, a2, b2, b3.
    A8,
    /// a4, a1, b2, b3, b4.
    A9,
}

impl PaperClass {
    /// All nine, in the paper's numbering.
    pub const ALL: [PaperClass; 9] = [
        PaperClass::A1,
        PaperClass::A2,
        PaperClass::A3,
        PaperClass::A4,
        PaperClass::A5,
        PaperClass::A6,
        PaperClass::A7,
        PaperClass::A8,
        PaperClass::A9,
    ];

    /// The label, `"A1"` … `"A9"`.
    pub fn label(self) -> &'static str {
        match self {
            PaperClass::A1 => "A1",
            PaperClass::A2 => "A2",
            PaperClass::A3 => "A3",
            PaperClass::A4 => "A4",
            PaperClass::A5 => "A5",
            PaperClass::A6 => "A6",
            PaperClass::A7 => "A7",
            PaperClass::A8 => "A8",
            PaperClass::A9 => "A9",
        }
    }

    /// Parses `"A1"` … `"A9"` (case-insensitive).
    pub fn parse(text: &str) -> Option<PaperClass> {
        let upper = text.trim().to_ascii_uppercase();
        PaperClass::ALL.into_iter().find(|c| c.label() == upper)
    }

    /// The sequence exactly as the paper prints it. In this module's frame (a2 = (0, 0),
    /// a3 = (1, 0), B above A) every printed sequence runs *clockwise*, consistently with
    /// the paper naming each box's corners clockwise (a1 → a2 → a3 → a4).
    pub fn as_printed(self) -> &'static [Name] {
        use Name::*;
        match self {
            PaperClass::A1 => &[A4, A1, A2, B2, B3, B4],
            PaperClass::A2 => &[A4, A1, A2, B3, B4],
            PaperClass::A3 => &[A3, A4, A1, A2, B2, B3, B4],
            PaperClass::A4 => &[A4, A1, A2, B2, B3],
            PaperClass::A5 => &[A3, A4, A1, A2, B3],
            PaperClass::A6 => &[A3, A4, A1, A2, B3, B4],
            PaperClass::A7 => &[A3, A4, A1, B2, B3, B4],
            PaperClass::A8 => &[A3, A4, A1, A2, B2, B3],
            PaperClass::A9 => &[A4, A1, B2, B3, B4],
        }
    }

    /// The class in this module's convention: the printed sequence reversed to
    /// counter-clockwise and canonicalised (for A1: a1, a4, b4, b3, b2, a2).
    pub fn class(self) -> ArrangementClass {
        ArrangementClass::from_cw(self.as_printed()).expect("the paper's classes are valid")
    }
}

impl fmt::Display for PaperClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// A hull edge between consecutive corners of the same box: a box edge of constant length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxEdge {
    /// First corner (counter-clockwise order).
    pub from: Name,
    /// Second corner.
    pub to: Name,
    /// Its length, units of l1 (1, w1, l2 or w2).
    pub length: f64,
    /// The length's symbol: `"1"`, `"w1"`, `"l2"` or `"w2"`.
    pub symbol: &'static str,
}

/// A hull edge between a corner of A and a corner of B, whose length depends on (p, θ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bridge {
    /// The corner of box A.
    pub a: Name,
    /// The corner of box B.
    pub b: Name,
    /// True when the hull runs from `a` to `b` (counter-clockwise), false when from `b`
    /// to `a`.
    pub a_first: bool,
}

/// A gradient of a perimeter with respect to the contact parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gradient {
    /// ∂s/∂p (dimensionless: units of l1 per unit of l1).
    pub p: f64,
    /// ∂s/∂θ, units of l1 per radian.
    pub theta: f64,
}

impl Gradient {
    /// Euclidean norm of (∂s/∂p, ∂s/∂θ), treating p and θ (radians) as commensurate.
    pub fn norm(&self) -> f64 {
        self.p.hypot(self.theta)
    }
}

/// The closed-form perimeter s(p, θ) of one arrangement class for fixed box dimensions:
/// the sum of the constant box edges of the sequence plus one law-of-cosines distance per
/// bridge (see the module docs). It is a function on all of (p, θ); it equals the hull
/// perimeter where (p, θ) is in the class.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedForm {
    class: ArrangementClass,
    dims: TwoBoxDims,
    edges: Vec<BoxEdge>,
    bridges: Vec<Bridge>,
    /// Per bridge: the A corner's fixed position, and the B corner's offset β in B's frame.
    terms: Vec<(DVec2, DVec2)>,
    constant: f64,
}

/// The symbol of a box-edge length.
fn edge_symbol(a: Name, b: Name) -> &'static str {
    let (lo, hi) = (a.corner().min(b.corner()), a.corner().max(b.corner()));
    let even = lo % 2 == 0 && !(lo == 0 && hi == 3);
    match (a.is_a(), even) {
        (true, true) => "w1",
        (true, false) => "1",
        (false, true) => "w2",
        (false, false) => "l2",
    }
}

impl ClosedForm {
    fn new(class: ArrangementClass, dims: TwoBoxDims) -> Self {
        let names = class.names();
        let n = names.len();
        let mut edges = Vec::new();
        let mut bridges = Vec::new();
        let mut terms = Vec::new();
        for k in 0..n {
            let (x, y) = (names[k], names[(k + 1) % n]);
            if x.is_a() == y.is_a() {
                let length = dims
                    .edge_length(x, y)
                    .expect("a validated class has only box edges between same-box corners");
                edges.push(BoxEdge {
                    from: x,
                    to: y,
                    length,
                    symbol: edge_symbol(x, y),
                });
            } else {
                let (a, b, a_first) = if x.is_a() {
                    (x, y, true)
                } else {
                    (y, x, false)
                };
                bridges.push(Bridge { a, b, a_first });
                terms.push((
                    dims.a_position(a).expect("an A corner"),
                    dims.b_offset(b).expect("a B corner"),
                ));
            }
        }
        let constant = edges.iter().map(|e| e.length).sum();
        Self {
            class,
            dims,
            edges,
            bridges,
            terms,
            constant,
        }
    }

    /// The class this is the closed form of.
    pub fn class(&self) -> &ArrangementClass {
        &self.class
    }

    /// The box dimensions it was built for.
    pub fn dims(&self) -> TwoBoxDims {
        self.dims
    }

    /// The constant part: the summed lengths of the box edges on the hull, units of l1.
    pub fn constant(&self) -> f64 {
        self.constant
    }

    /// The box edges on the hull (constant lengths), in sequence order.
    pub fn edges(&self) -> &[BoxEdge] {
        &self.edges
    }

    /// The bridges between the boxes (lengths depending on p and θ), in sequence order.
    pub fn bridges(&self) -> &[Bridge] {
        &self.bridges
    }

    /// s(p, θ), units of l1; p in units of l1, θ in radians.
    pub fn value(&self, p: f64, theta: f64) -> f64 {
        self.value_and_gradient(p, theta).0
    }

    /// (∂s/∂p, ∂s/∂θ per radian) at (p, θ). Where a bridge has zero length its
    /// contribution to the gradient is taken as zero.
    pub fn gradient(&self, p: f64, theta: f64) -> Gradient {
        self.value_and_gradient(p, theta).1
    }

    /// s(p, θ) and its gradient together.
    pub fn value_and_gradient(&self, p: f64, theta: f64) -> (f64, Gradient) {
        let (s, c) = sin_cos(theta);
        let mut value = self.constant;
        let mut grad = Gradient { p: 0.0, theta: 0.0 };
        for &(a_pos, beta) in &self.terms {
            let (len, dp, dt) = bridge_length(a_pos, beta, p, s, c);
            value += len;
            grad.p += dp;
            grad.theta += dt;
        }
        (value, grad)
    }

    /// The formula in the paper's style, e.g. `1 + 2·w1 + |a3b3| + |b3a2|` for A5: the
    /// constant box edges grouped by symbol (1, w1, l2, w2), then the bridges in sequence
    /// order, each written from its first to its second corner counter-clockwise.
    pub fn formula(&self) -> String {
        let mut parts = Vec::new();
        for symbol in ["1", "w1", "l2", "w2"] {
            let k = self.edges.iter().filter(|e| e.symbol == symbol).count();
            match k {
                0 => {}
                1 => parts.push(symbol.to_string()),
                _ if symbol == "1" => parts.push(k.to_string()),
                _ => parts.push(format!("{k}·{symbol}")),
            }
        }
        for b in &self.bridges {
            let (x, y) = if b.a_first { (b.a, b.b) } else { (b.b, b.a) };
            parts.push(format!("|{x}{y}|"));
        }
        parts.join(" + ")
    }
}

/// Length of the bridge from A's corner at `a_pos` to B's corner with offset `beta`, by the
/// law of cosines, and its partial derivatives (∂/∂p, ∂/∂θ per radian); `s`, `c` = sin θ,
/// cos θ.
fn bridge_length(a_pos: DVec2, beta: DVec2, p: f64, s: f64, c: f64) -> (f64, f64, f64) {
    // d = b1 − a_i; R(θ)β and its θ-derivative R′(θ)β.
    let d = DVec2::new(1.0 - p - a_pos.x, -a_pos.y);
    let r_beta = DVec2::new(beta.x * c - beta.y * s, beta.x * s + beta.y * c);
    let dr_beta = DVec2::new(-beta.x * s - beta.y * c, beta.x * c - beta.y * s);
    let squared = d.length_squared() + beta.length_squared() + 2.0 * d.dot(r_beta);
    let len = squared.max(0.0).sqrt();
    if len > 0.0 {
        (len, -(d.x + r_beta.x) / len, d.dot(dr_beta) / len)
    } else {
        (0.0, 0.0, 0.0)
    }
}
