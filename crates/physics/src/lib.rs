//! The planar world of cordon: rigid bodies on a frictional floor, body and rope contacts,
//! a near-inextensible rope tied to bodies or pullers, and the rope's tension.
//!
//! Seen from above: x right, y up, angles counter-clockwise; SI units and `f64` throughout.
//! Gravity only enters as each body's (and rope particle's) normal load on the floor.
//!
//! # Pipeline
//!
//! A [`WorldBuilder`] validates a description into an immutable [`Model`] and an initial
//! [`State`]; [`World::step`] advances them by one timestep of `substeps` substeps, each:
//! integrate → body contacts → rope (direct chain solve, rope–body contacts) → velocities →
//! drives → contact friction → floor friction → tied nodes. One file per stage:
//! [`rope`] (the chain), `contact` (non-penetration and Coulomb friction),
//! `floor` (support-point floor friction), `collide` (parry narrow phase), `mass`
//! (inertia and support points), `world` (the step).
//!
//! # Why XPBD, and why a direct chain solve
//!
//! The rope weighs 0.05 kg/m: a 2 m rope in 110 segments has 0.9 g particles, a 7 m rope in
//! 110 segments 3 g particles, tied to 10–30 kg boxes and robots — mass ratios of 1:3000 to
//! 1:30000. Force-based chains need springs stiff enough to hold 70 N with under 1 %
//! stretch, k ≳ 70 N / (0.01 · 6 cm) ≈ 1.1·10⁵ N/m per segment on a 3 g particle: a period
//! 2π√(m/k) ≈ 1 ms, so an explicit spring chain needs sub-millisecond steps and still rings.
//! XPBD (Macklin et al. 2016; *Small Steps*, 2019; Müller et al. 2020) treats the rope as
//! constraints with a physical compliance α = L/EA, is stable, gets its accuracy from small
//! substeps (h = 1/960 s by default), and makes contacts and friction projections whose
//! multipliers are forces (λ/h²), which is how tensions are measured. Floor friction, body
//! contacts and rope–body contacts here are XPBD-style substepped projections.
//!
//! The chain itself is *not* solved by XPBD's Gauss–Seidel sweep: a sweep moves a pull by
//! one segment, and between heavy ends the residual stretch per substep is of order
//! T·h²/m_particle (70 N · (1/960 s)² / 0.9 g ≈ 8 cm per 1.8 cm segment, i.e. it does not
//! converge at all). Each substep instead solves all of a rope's segments together, a
//! tridiagonal (Thomas) solve at the *velocity* level, O(n), exact whatever the mass ratio
//! (see [`rope`]). Why this form, measured in tests/it/laws.rs:
//! - a position-level linearised solve overshoots transversally at nearly straight kinks
//!   (a 1° kink under 50 N explodes within 3 steps); the velocity level does not;
//! - the tension's transverse pull is explicit in the segment directions, unstable when
//!   T·h²/(m·L) > 1 (4.7 for 70 N on 0.9 g, 1.8 cm segments); a lumped geometric stiffness
//!   (Tournier et al. 2015) makes it stable at any tension.
//!
//! Measured: a 2 m, 110-segment rope held at 70 N reads 69.95–70.05 N from its multipliers
//! and stretches 0.3501 %, T/EA at EA = 2·10⁴ N; a 30 kg box dragged at 70 N through 0.9 g
//! particles: 0.34 %.
//!
//! Box2D v3's soft step (Catto, *Solver2D*, 2024) is the alternative; its Gauss–Seidel
//! relaxation has the same one-segment-per-iteration propagation between light links and
//! heavy bodies, so it would need the same direct chain solve.
//!
//! # Getting started
//!
//! `cargo run -p physics --example minimal_world` builds a box, a rope and a driven puller
//! and prints the box's motion and the rope's tension as it runs (crates/physics/examples).
//! The core API is the crate root's re-exports; [`scenes`] (worlds for this crate's tests
//! and benchmarks) and [`validation`] (the experiments behind `cordon validate`) stand
//! aside from it. [`WorldBuilder::add_body`], [`WorldBuilder::add_puller`] and
//! [`WorldBuilder::add_rope`] return typed handles ([`BodyId`], [`PullerId`], [`RopeId`])
//! that the [`World`]'s methods and [`RopeEnd`] take; the [`State`]'s flat arrays are indexed
//! by a handle's [`BodyId::index`].
//!
//! # Determinism and allocation
//!
//! No hash maps, no clocks, no threads inside a step: the same world stepped the same way
//! gives a bit-identical [`State::hash`]. All buffers are sized when the world is built; a
//! step does not allocate (tests/alloc.rs counts).

#![warn(missing_docs)]

mod builder;
mod collide;
mod contact;
mod error;
mod floor;
mod ids;
mod mass;
pub mod model;
pub mod rope;
// Out of the core API's way: worlds for this crate's tests and benchmarks, and the laws of
// `cordon validate`.
pub mod scenes;
mod state;
pub mod validation;
mod world;

pub use builder::WorldBuilder;
pub use error::{BuildError, Entity, StepError};
pub use glam::DVec2;
pub use ids::{BodyId, PullerId, RopeId};
pub use model::{
    BodyDef, BodyDrive, BodyModel, Drive, DriveFrame, FloorFriction, FloorPatch, MassSpec, Model,
    PullerDef, PullerModel, RopeContact, RopeDef, RopeEnd, RopeModel, RopeModelOptions, Shape,
    SolverParams, STANDARD_GRAVITY,
};
pub use state::State;
pub use world::World;
