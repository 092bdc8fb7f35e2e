//! Two boxes in the paper's (p, θ) contact parametrisation (section 3.1 of Donald, Gariepy
//! and Rus): corners, convex hull, arrangement classes with derived closed forms, the census
//! of classes, and the local minima of the perimeter.
//!
//! # Parametrisation
//!
//! Lengths are in units of l1, the length of box A's contact edge (the paper rescales so
//! that l1 = 1; read them as metres for l1 = 1 m). Angles are radians, except in fields
//! spelled `_deg`.
//!
//! Box A (1 × w1) has the contact edge a2 → a3. Frame: a2 = (0, 0), e = +x, n = +y (A's
//! outward normal on that edge), so a3 = (1, 0), a1 = (0, −w1), a4 = (1, −w1). Box B
//! (l2 × w2) touches the edge with its corner b1 = a2 + (1 − p)·e, so p ∈ [0, 1] is the
//! distance from the contact to a3. With θ ∈ [0, π/2] the angle of B's edge b1b4 to A's edge:
//!
//! ```text
//! b4 = b1 + l2·(cos θ·e + sin θ·n)
//! b2 = b1 + w2·(−sin θ·e + cos θ·n)
//! b3 = b2 + (b4 − b1)
//! ```
//!
//! Box B then lies in y ≥ 0 and box A in y ≤ 0, so the boxes touch and never overlap.
//! θ = 0 and θ = π/2 are the two edge-edge contacts at b1 (the paper restricts θ < π/4 by
//! its choice of edge; the census reports where that matters).
//!
//! In this frame the corners a1 → a2 → a3 → a4 and b1 → b2 → b3 → b4 run clockwise, and so
//! do the paper's printed class sequences; this module reports hulls counter-clockwise and
//! compares with the paper's classes reversed ([`PaperClass::class`]).
//!
//! # Modules
//! - [`params`]: validated dimensions and contacts, corner names and coordinates;
//! - [`classes`]: arrangement classes, the paper's nine, closed forms and gradients;
//! - [`census`](mod@census): which classes occur over random dimensions;
//! - [`minima`]: local minima of the perimeter over the (p, θ) rectangle, and a sweep;
//! - [`rigid`]: the rigid-perturbation test that tells a true two-box minimum from an
//!   artefact of the chart's edge.

pub mod census;
pub mod classes;
pub mod minima;
pub mod params;
pub mod rigid;

pub use census::{
    census, Census, CensusOptions, ClassCount, Range, Sample, SampleRanges, MAX_CENSUS_SAMPLES,
};
pub use classes::{ArrangementClass, BoxEdge, Bridge, ClosedForm, Gradient, PaperClass};
pub use minima::{
    find_minima, sweep_minima, ContactKind, LocalMinimum, MinimaOptions, Sweep, SweepExample,
    SweepOptions, MAX_SWEEP,
};
pub use params::{Contact, Name, TwoBoxDims, TwoBoxError, Vertices, MAX_DIM, MIN_DIM};
pub use rigid::{rigid_check, RigidCheck, RigidOptions};

use serde::Serialize;
use std::collections::BTreeMap;

/// Everything about one two-box arrangement, as reported by `cordon analyze two-box`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The box dimensions, units of l1.
    pub dims: TwoBoxDims,
    /// p, units of l1.
    pub p: f64,
    /// θ, degrees.
    pub theta_deg: f64,
    /// Perimeter of the convex hull of the eight corners (direct computation), units of l1.
    pub perimeter: f64,
    /// The hull corners, counter-clockwise from a1 (the arrangement class).
    pub hull: ArrangementClass,
    /// The paper's label of the class, if it is one of the nine.
    pub class: Option<PaperClass>,
    /// The corner coordinates, name → [x, y], units of l1.
    pub vertices: BTreeMap<&'static str, [f64; 2]>,
    /// The class's closed form s(p, θ) evaluated at the contact, units of l1.
    pub closed_form: f64,
    /// The closed form written out, e.g. `1 + 2·w1 + |a3b3| + |b3a2|`.
    pub formula: String,
    /// Gradient of the closed form: ∂s/∂p, and ∂s/∂θ per radian.
    pub gradient: Gradient,
}

/// Evaluates one arrangement: hull, class, perimeter, closed form and its gradient.
pub fn evaluate(dims: TwoBoxDims, contact: Contact) -> Evaluation {
    let (p, theta) = (contact.p(), contact.theta());
    let vertices = dims.vertices(p, theta);
    let hull = vertices.class();
    let form = hull.closed_form(dims);
    let (closed_form, gradient) = form.value_and_gradient(p, theta);
    Evaluation {
        dims,
        p,
        theta_deg: contact.theta_deg(),
        perimeter: vertices.hull_perimeter(),
        class: hull.paper_label(),
        vertices: vertices
            .iter()
            .map(|(n, v)| (n.as_str(), [v.x, v.y]))
            .collect(),
        closed_form,
        formula: form.formula(),
        gradient,
        hull,
    }
}
