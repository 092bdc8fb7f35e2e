//! The immutable model of a world: what the bodies, rope and pullers *are* (shape, mass,
//! friction, lengths), apart from where they are and how they move ([`crate::State`]).
//!
//! A [`Model`] is produced only by [`crate::WorldBuilder::build`], which validates every
//! number, so a model that exists is a model that is valid.

use crate::{BodyId, DVec2, PullerId};
use serde::{Deserialize, Serialize};

/// Standard gravity, m/s². Only the floor's normal load uses it: the world is planar.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The shape of a rigid body, in its own frame, centred on its centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A rectangle `length` (m, along the body's x) by `width` (m, along its y).
    Rectangle {
        /// Extent along the body's own x axis, m, > 0.
        length: f64,
        /// Extent along the body's own y axis, m, > 0.
        width: f64,
    },
    /// A disk of the given radius (m, > 0).
    Disk {
        /// Radius, m, > 0.
        radius: f64,
    },
    /// A convex polygon. Its vertices are re-centred on the polygon's area centroid when the
    /// body is built, so the body's position is always its centre of mass.
    Polygon(geom::ConvexPolygon),
}

impl Shape {
    /// Area, m².
    pub fn area(&self) -> f64 {
        match self {
            Shape::Rectangle { length, width } => length * width,
            Shape::Disk { radius } => std::f64::consts::PI * radius * radius,
            Shape::Polygon(p) => p.area(),
        }
    }

    /// The radius, m, to which the rope sees this shape's corners rounded when
    /// `SolverParams::rope_corner_radius` is `requested` m: a rectangle's, capped at a quarter
    /// of its shorter side; 0 for disks and polygons, whose outline the rope meets as it is.
    pub fn rope_corner_radius(&self, requested: f64) -> f64 {
        match self {
            Shape::Rectangle { length, width } if requested > 0.0 => {
                requested.min(0.25 * length.min(*width))
            }
            _ => 0.0,
        }
    }
}

/// How the mass of a body is given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum MassSpec {
    /// Areal density, kg/m² (a box's mass divided by its footprint), > 0.
    Density(f64),
    /// Total mass, kg, > 0.
    Mass(f64),
    /// An immovable body (a wall, a post, a capstan drum): infinite mass and inertia.
    Fixed,
}

/// When the rope collides with a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RopeContact {
    /// Never: the rope passes through (or under) it.
    Never,
    /// Always (a box, a wall, a gripper tool that catches the rope).
    Always,
    /// Only where the rope is taut, at least [`RopeContact::TAUT_TENSION`] N in a segment
    /// next to the particle: a slack rope lies flat on the floor and a robot drives over it,
    /// a taut one is lifted off the floor and meets the robot's body.
    WhenTaut,
}

impl RopeContact {
    /// Tension above which a rope is taut for [`RopeContact::WhenTaut`], N.
    pub const TAUT_TENSION: f64 = 2.0;

    /// Whether the rope collides with the body at all.
    pub fn ever(self) -> bool {
        self != RopeContact::Never
    }
}

/// Coulomb friction of a body on the floor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FloorFriction {
    /// Static coefficient μs (dimensionless, ≥ 0): the floor holds a body still as long as
    /// the friction it needs stays within μs·N at every support point.
    pub static_coeff: f64,
    /// Kinetic coefficient μk (dimensionless, 0 ≤ μk ≤ μs): a sliding support point feels
    /// μk·N against its velocity.
    pub kinetic_coeff: f64,
}

impl Default for FloorFriction {
    /// μs = 0.5, μk = 0.4 (cardboard on a hard floor, roughly).
    fn default() -> Self {
        Self {
            static_coeff: 0.5,
            kinetic_coeff: 0.4,
        }
    }
}

/// Everything needed to add a rigid body to a world.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyDef {
    /// The body's outline, centred on its centre of mass.
    pub shape: Shape,
    /// Its mass (or density, or fixed).
    pub mass: MassSpec,
    /// Initial position of the centre of mass, m.
    pub position: DVec2,
    /// Initial heading, rad, counter-clockwise from +x.
    pub heading: f64,
    /// Initial velocity of the centre of mass, m/s.
    pub velocity: DVec2,
    /// Initial angular velocity, rad/s, counter-clockwise positive.
    pub angular_velocity: f64,
    /// Friction on the floor.
    pub floor_friction: FloorFriction,
    /// Coulomb coefficient (dimensionless, ≥ 0) for contacts with other bodies; a pair uses
    /// the geometric mean of its two coefficients. Default 0.4.
    pub contact_friction: f64,
    /// When rope particles collide with this body. Default [`RopeContact::Always`].
    pub rope_contact: RopeContact,
    /// Radius, m, ≥ 0, of a rectangle's rounded corners as the rope meets them (at most a
    /// quarter of its shorter side; ignored for disks and polygons). Default 0: sharp. The
    /// rope sees the larger of this and `SolverParams::rope_corner_radius`.
    pub corner_radius: f64,
    /// Coulomb coefficient (dimensionless, ≥ 0) of a rope on this body, in place of the
    /// rope's own [`RopeDef::body_friction`] (friction belongs to the pair of surfaces: a
    /// rope grips a cardboard box and a painted one differently). Default `None`: the rope's.
    pub rope_friction: Option<f64>,
    /// Whether the world's [`FloorPatch`]es change this body's floor friction. Default true.
    pub on_floor_patches: bool,
}

/// A circular patch of floor whose friction differs from the rest: a body's support point
/// inside it has its static and kinetic coefficients multiplied by `scale` (a damp spot, a
/// rug, a polished tile).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FloorPatch {
    /// Centre, m, world frame.
    pub centre: DVec2,
    /// Radius, m, > 0.
    pub radius: f64,
    /// Multiplier of the friction coefficients inside it (dimensionless, ≥ 0).
    pub scale: f64,
}

impl FloorPatch {
    /// The friction multiplier at world point `q` of the patches `patches`: the first patch
    /// holding `q` (on its rim included), in list order; 1 outside them all.
    pub fn scale_at(patches: &[FloorPatch], q: DVec2) -> f64 {
        patches
            .iter()
            .find(|p| (q - p.centre).length_squared() <= p.radius * p.radius)
            .map_or(1.0, |p| p.scale)
    }
}

impl BodyDef {
    /// A body of the given shape and mass at `position` (m) and `heading` (rad), at rest,
    /// with the default frictions.
    pub fn new(shape: Shape, mass: MassSpec, position: DVec2, heading: f64) -> Self {
        Self {
            shape,
            mass,
            position,
            heading,
            velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            floor_friction: FloorFriction::default(),
            contact_friction: 0.4,
            rope_contact: RopeContact::Always,
            corner_radius: 0.0,
            rope_friction: None,
            on_floor_patches: true,
        }
    }

    /// A `length × width` m box (length along its own x) of `mass` kg.
    pub fn rectangle(length: f64, width: f64, mass: f64, position: DVec2, heading: f64) -> Self {
        Self::new(
            Shape::Rectangle { length, width },
            MassSpec::Mass(mass),
            position,
            heading,
        )
    }

    /// A disk of `radius` m and `mass` kg.
    pub fn disk(radius: f64, mass: f64, position: DVec2) -> Self {
        Self::new(Shape::Disk { radius }, MassSpec::Mass(mass), position, 0.0)
    }

    /// Sets the floor friction coefficients (μs, μk).
    pub fn with_floor_friction(mut self, static_coeff: f64, kinetic_coeff: f64) -> Self {
        self.floor_friction = FloorFriction {
            static_coeff,
            kinetic_coeff,
        };
        self
    }

    /// Sets the initial velocity (m/s) and angular velocity (rad/s).
    pub fn with_velocity(mut self, velocity: DVec2, angular_velocity: f64) -> Self {
        self.velocity = velocity;
        self.angular_velocity = angular_velocity;
        self
    }
}

/// The drive of a puller: a point mass that holds a rope end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Drive {
    /// Held at its position (an anchor; infinite mass).
    Fixed,
    /// A constant force, N, in the world frame.
    Force(DVec2),
    /// A velocity target, m/s, pursued per axis with at most `max_force` N on each axis
    /// (a motor: it stalls when the rope pulls harder than the limit).
    Velocity {
        /// Target velocity, m/s, world frame.
        target: DVec2,
        /// Force limit per world axis, N, ≥ 0.
        max_force: DVec2,
    },
}

/// The frame a [`BodyDrive`]'s velocity target and force limits are given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum DriveFrame {
    /// The body's own frame (x forward, y left): a robot's wheels turn with it.
    #[default]
    Body,
    /// The world frame: a bare drive whose axes stay put however its body turns (a
    /// scenario's puller body), so its per-axis limits are those of a point puller's
    /// [`Drive::Velocity`] whatever contacts do to its heading.
    World,
}

/// The wheels of a robot body: a velocity target for the body, in its own frame (or the
/// world's, see [`DriveFrame`]), pursued per degree of freedom with a force or torque limit
/// (the paper's "power"). Applied every substep after the contacts, like a puller's
/// [`Drive::Velocity`]; the floor friction of the body acts as well (set it to the drive
/// train's rolling resistance).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyDrive {
    /// Target velocity of the centre of mass, m/s, in the drive's frame (body frame: x
    /// forward, y left).
    pub velocity: DVec2,
    /// Target angular velocity, rad/s, counter-clockwise positive.
    pub angular_velocity: f64,
    /// Force limit along the frame's x and y axes, N, ≥ 0. A differential drive has a high
    /// lateral limit (wheels do not slide sideways), a synchro drive equal limits.
    pub max_force: DVec2,
    /// Torque limit, N·m, ≥ 0.
    pub max_torque: f64,
    /// The frame of `velocity` and `max_force`. Default [`DriveFrame::Body`].
    #[serde(default)]
    pub frame: DriveFrame,
}

impl BodyDrive {
    /// A drive that holds the body still with the given limits (a robot braking).
    pub fn hold(max_force: DVec2, max_torque: f64) -> Self {
        Self {
            velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            max_force,
            max_torque,
            frame: DriveFrame::Body,
        }
    }

    /// Whether every number is finite and every limit non-negative.
    pub fn is_valid(&self) -> bool {
        self.velocity.is_finite()
            && self.angular_velocity.is_finite()
            && self.max_force.is_finite()
            && self.max_torque.is_finite()
            && self.max_force.min_element() >= 0.0
            && self.max_torque >= 0.0
    }
}

/// A puller: a driven point mass that a rope end can be tied to (a test rig, or a stand-in
/// for a robot before the `robots` crate provides one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PullerDef {
    /// Initial position, m.
    pub position: DVec2,
    /// Mass, kg, > 0 (ignored for [`Drive::Fixed`]). Default 1 kg.
    pub mass: f64,
    /// How it moves.
    pub drive: Drive,
}

impl PullerDef {
    /// A 1 kg puller at `position` (m) with the given drive.
    pub fn new(position: DVec2, drive: Drive) -> Self {
        Self {
            position,
            mass: 1.0,
            drive,
        }
    }
}

/// What a rope end is tied to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum RopeEnd {
    /// Loose: the end particle is an ordinary rope particle.
    Free,
    /// Tied at `local` (m, in the body frame, relative to its centre of mass) on body `body`.
    Body {
        /// The body.
        body: BodyId,
        /// Attachment point in the body frame, m.
        local: DVec2,
    },
    /// Tied to a puller.
    Puller(PullerId),
}

/// Everything needed to add a rope.
#[derive(Debug, Clone, PartialEq)]
pub struct RopeDef {
    /// Initial positions of the rope's nodes, m, from the start end to the finish end, at
    /// least two. The rope is resampled into `segments` equal pieces along this polyline, so
    /// any polyline of the right shape will do; its arc length is the rope's rest length
    /// unless `length` is given.
    pub path: Vec<DVec2>,
    /// Rest length, m, > 0; `None` means the arc length of `path`.
    pub length: Option<f64>,
    /// Number of segments (distance constraints), ≥ 1. Nodes = segments + 1.
    pub segments: usize,
    /// Mass per unit length, kg/m, > 0. Default 0.05 kg/m (a 6 mm braided rope).
    pub linear_density: f64,
    /// Radius of the rope (and of each particle as a collision disk), m, > 0. Default 3 mm.
    pub radius: f64,
    /// Axial stiffness EA, N (force per unit strain), > 0, or infinite for an inextensible
    /// rope. Default 2·10⁴ N: 0.35 % strain at 70 N, a braided rope's order.
    pub axial_stiffness: f64,
    /// Coulomb coefficient μ_rope of the rope on bodies (dimensionless, ≥ 0). Default 0.3.
    /// This is the μ of the capstan law T_high/T_low = e^(μφ).
    pub body_friction: f64,
    /// Coulomb coefficient of the rope on the floor (dimensionless, ≥ 0), against the
    /// particles' own weight. Default 0.3.
    pub floor_friction: f64,
    /// What the first node is tied to.
    pub start: RopeEnd,
    /// What the last node is tied to.
    pub end: RopeEnd,
}

impl RopeDef {
    /// A rope along `path` with `segments` segments, free ends and the default material.
    pub fn new(path: Vec<DVec2>, segments: usize) -> Self {
        Self {
            path,
            length: None,
            segments,
            linear_density: 0.05,
            radius: 0.003,
            axial_stiffness: 2e4,
            body_friction: 0.3,
            floor_friction: 0.3,
            start: RopeEnd::Free,
            end: RopeEnd::Free,
        }
    }

    /// Ties the two ends.
    pub fn with_ends(mut self, start: RopeEnd, end: RopeEnd) -> Self {
        self.start = start;
        self.end = end;
        self
    }
}

/// Integration parameters, with meaning, unit and default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverParams {
    /// Step length, s, > 0. Default 1/60 s.
    pub timestep: f64,
    /// Substeps per step, ≥ 1. Default 16, so h = 1/960 s.
    pub substeps: usize,
    /// Most Gauss–Seidel sweeps over a body's support points in its implicit floor friction
    /// (the solve usually ends sooner, on convergence or when the floor holds the body),
    /// ≥ 1. Default 64.
    pub floor_iterations: usize,
    /// Gravity, m/s², ≥ 0: it only sets the floor's normal loads. Default 9.81.
    pub gravity: f64,
    /// Speed above which a body, particle or puller is declared exploded, m/s. Default 50.
    pub max_speed: f64,
    /// Angular speed above which a body is declared exploded, rad/s. Default 200.
    pub max_angular_speed: f64,
    /// Radius, m, ≥ 0, to which the rope sees every rectangle's corners rounded (the boxes'
    /// and the Pioneer's; at most a quarter of the shorter side). Default 0.078 (two of the
    /// robot scenes' 3.9 cm segments). A chain of straight segments cannot turn round a
    /// sharp corner (0): the segment across it cuts the corner and the turn is taken at a
    /// particle on a face, so a frictionless rope holds a tension difference there (a 2.96
    /// ratio over a box's two corners under [`RopeModelOptions::SWEPT`]). Rounded to one
    /// segment length it slides as round a disk, but the sliding capstan ratio at μ = 0.3
    /// falls to 1.80 against 2.57; at two, every wrap law holds (docs/physics.md, *The rope
    /// model*).
    #[serde(default = "default_rope_corner_radius")]
    pub rope_corner_radius: f64,
    /// Whether each substep ends the rope's velocity solve with one nonlinear projection
    /// sweep of its taut segments (the *rope drift* stage of [`World::step`](crate::World::step)).
    /// Default false. The sweep moves particles along the rope outside the friction model,
    /// so a rope sliding round a body loses grip: the sliding capstan ratio round a disk at
    /// μ = 0.3 is 2.30 with it and 2.57 (exact) without; [`RopeModelOptions::SWEPT`] turns
    /// it on.
    #[serde(default)]
    pub rope_drift_projection: bool,
    /// The rope's damping as a time τ, s, finite and ≥ 0: its retardation time as a
    /// Kelvin–Voigt material, axial force T = EA·(ε + τ·dε/dt), so each segment is the
    /// spring EA/L with the damper τ·EA/L. Default 1.5625 ms. The chain's velocity solve is
    /// the soft constraint of that spring and damper (Catto's soft step): it closes the
    /// fraction β = h/(h + τ) of a segment's remaining stretch each substep h (a Baumgarte
    /// bias; β = 0.4 at the default 16 substeps of 1/60 s), so changing `substeps` changes
    /// β and not the material. Without the drift sweep only this bias removes the stretch
    /// that rope–body contacts make when they push particles out: at 4.17 ms (β = 0.2 at 16
    /// substeps) the rope breathes (a robot takes a taut rope 5.0 cm inside;
    /// [`RopeModelOptions::CORRECTED`]), at 1.5625 ms it does not; at 0 (β = 1, no damping)
    /// the chain and the contacts excite each other.
    #[serde(default = "default_rope_damping_time")]
    pub rope_damping_time: f64,
    /// Whether the rope's *segments* meet bodies, not only its particles (the *segments*
    /// rope contact, [`RopeModelOptions::SEGMENTS`]; experimental). Default false. On: a
    /// segment whose capsule (the rope's radius round it) holds a body's corner (a
    /// rectangle's corner, rounded by its corner radius; a polygon's vertex; a disk's
    /// centre with its radius) *wraps* it in the chain's own velocity solve: its row is a
    /// pulley whose length runs from its first node along the tangent to the corner's
    /// circle (radius: the corner's plus the rope's), round the arc and out along the
    /// tangent to its second node, so one tension runs round a frictionless corner at any
    /// segment length and the body takes the rope's push there. Every resting particle
    /// carries the *capstan* friction of its own turn (each node of a wrapping segment
    /// takes half of the corner's turn): where the rope turns by Δθ at a particle between
    /// tensions T₋ and T₊, friction holds |T₊ − T₋| up to (T₋ + T₊)·tanh(μ·Δθ/2), which is
    /// T₊/T₋ ≤ e^(μ·Δθ) exactly. Off: particles alone meet bodies, with Coulomb friction
    /// μ·N on the chain's push N into the body. What it holds: docs/physics-rope-contact.md.
    #[serde(default)]
    pub rope_segment_contact: bool,
    /// Whether the rope's resting contacts and their friction are solved inside the chain's
    /// velocity solve. Default true.
    ///
    /// On, a particle resting on a body is held along the rope's normal there (no speed
    /// into or off the body; one the rope would pull off is released and the rope solved
    /// again), and it either *sticks* (a fixed node of the chain, moving with the body,
    /// which takes its chain impulse) or *slides* with friction at its capstan bound
    /// (T₊/T₋ = e^(μ·Δθ) over its turn Δθ) against its sliding. Up to four solves a
    /// substep settle which, as an active set. The capstan law holds within 2 % at the
    /// onset of slip and while sliding at 3.9 and 6.3 cm segments, and `tightening` ends
    /// the same at 4× the substeps and at half the segment length
    /// (docs/physics-rope-contact.md).
    ///
    /// Off ([`RopeModelOptions::OUTSIDE_FRICTION`]), the solve moves resting particles as
    /// if free, the contact projection after it pushes them back out, and friction is a
    /// force each particle carries from substep to substep (an integral controller). Where
    /// a segment's chord cuts a rounded corner the solve and the projection undo each
    /// other every substep, and that segment stretches by O(h) (20 % at 16 substeps in
    /// `tightening`); the end state of a wrap depends on the substep count. A step costs
    /// about two thirds of the default's.
    #[serde(default = "default_rope_hold_resting")]
    pub rope_hold_resting: bool,
}

fn default_rope_damping_time() -> f64 {
    RopeModelOptions::DEFAULT.damping_time
}

fn default_rope_hold_resting() -> bool {
    RopeModelOptions::DEFAULT.hold_resting
}

fn default_rope_corner_radius() -> f64 {
    RopeModelOptions::DEFAULT.corner_radius
}

impl Default for SolverParams {
    fn default() -> Self {
        Self {
            timestep: 1.0 / 60.0,
            substeps: 16,
            floor_iterations: 64,
            gravity: STANDARD_GRAVITY,
            max_speed: 50.0,
            max_angular_speed: 200.0,
            rope_corner_radius: RopeModelOptions::DEFAULT.corner_radius,
            rope_drift_projection: RopeModelOptions::DEFAULT.drift_projection,
            rope_damping_time: RopeModelOptions::DEFAULT.damping_time,
            rope_segment_contact: RopeModelOptions::DEFAULT.segment_contact,
            rope_hold_resting: RopeModelOptions::DEFAULT.hold_resting,
        }
    }
}

/// The rope-model options of [`SolverParams`] (`rope_corner_radius`, `rope_drift_projection`,
/// `rope_damping_time`, `rope_segment_contact`) as one value: the default rope, under which every law of
/// `cordon validate` and `tests/it/laws.rs` holds, and two others kept to compare against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RopeModelOptions {
    /// `SolverParams::rope_corner_radius`, m.
    pub corner_radius: f64,
    /// `SolverParams::rope_drift_projection`.
    pub drift_projection: bool,
    /// `SolverParams::rope_damping_time`, s.
    pub damping_time: f64,
    /// `SolverParams::rope_segment_contact`.
    pub segment_contact: bool,
    /// `SolverParams::rope_hold_resting`.
    pub hold_resting: bool,
}

impl RopeModelOptions {
    /// The solver's defaults: corners rounded to 0.078 m (two of the robot scenes'
    /// segments), no drift sweep, the rope's damping time 1.5625 ms (the chain closing 0.4
    /// of the stretch per substep at 16 substeps of 1/60 s). Every
    /// wrap law holds (the sliding capstan round a disk and round a box, a frictionless
    /// rope sliding freely), and so do the settling ones: a heavy bound group stands still,
    /// a taut rope stays out of a robot, the bound rope stretches under 1 %.
    pub const DEFAULT: Self = Self {
        corner_radius: 0.078,
        drift_projection: false,
        damping_time: 1.5625e-3,
        segment_contact: false,
        hold_resting: true,
    };
    /// [`Self::DEFAULT`] with friction outside the chain solve
    /// (`SolverParams::rope_hold_resting` off): each resting particle carries a friction
    /// force from substep to substep and the contact projection pushes it out after the
    /// solve. The capstan holds while sliding at 3.9 cm segments, but a segment straddling
    /// a rounded corner stretches by O(h) and the end state of a wrap depends on the
    /// substep count (docs/physics-convergence.md).
    pub const OUTSIDE_FRICTION: Self = Self {
        hold_resting: false,
        ..Self::DEFAULT
    };
    /// [`Self::DEFAULT`] with the damping time 1/240 s ≈ 4.17 ms (the chain closing 0.2 of
    /// the stretch per substep at 16 substeps of 1/60 s): the wrap laws hold, but the rope
    /// breathes (a robot takes a taut rope 5.0 cm inside).
    pub const CORRECTED: Self = Self {
        damping_time: 1.0 / 240.0,
        ..Self::DEFAULT
    };
    /// Sharp corners, the drift sweep on, damping time 1/240 s (β = 0.2 at 16 substeps):
    /// the settling laws hold, but the rope grips
    /// too little while it slides round a disk (2.30 against e^(0.3π) = 2.57) and too much
    /// round a box's corners (2.96 with no friction at all), so at μ = 0 the ratchet still
    /// advances the group (docs/physics.md, *The rope model*).
    pub const SWEPT: Self = Self {
        corner_radius: 0.0,
        drift_projection: true,
        damping_time: 1.0 / 240.0,
        segment_contact: false,
        hold_resting: false,
    };
    /// The *segments* rope contact (`SolverParams::rope_segment_contact`): the rope's
    /// segments wrap the bodies' corners as pulley rows of the chain solve and every
    /// resting particle carries the capstan friction of its own turn; corners sharp unless a body rounds its own
    /// ([`BodyDef::corner_radius`]), the default damping time.
    pub const SEGMENTS: Self = Self {
        corner_radius: 0.0,
        drift_projection: false,
        damping_time: 1.5625e-3,
        segment_contact: true,
        hold_resting: false,
    };
}

impl SolverParams {
    /// The fraction β = h/(h + τ) of a rope segment's remaining stretch the chain's
    /// velocity solve closes per substep h, from the damping time τ
    /// (`rope_damping_time`). Written 1/(1 + τ/h) so that the default 1.5625 ms at 16
    /// substeps of 1/60 s gives 0.4 to the bit.
    pub fn rope_drift_rate(&self) -> f64 {
        let h = self.timestep / self.substeps as f64;
        1.0 / (1.0 + self.rope_damping_time / h)
    }

    /// These parameters with the rope model `rope`.
    pub fn with_rope_model(self, rope: RopeModelOptions) -> Self {
        Self {
            rope_corner_radius: rope.corner_radius,
            rope_drift_projection: rope.drift_projection,
            rope_damping_time: rope.damping_time,
            rope_segment_contact: rope.segment_contact,
            rope_hold_resting: rope.hold_resting,
            ..self
        }
    }
}

/// A body as the solver sees it (cold, read-only data).
#[derive(Debug, Clone)]
pub struct BodyModel {
    /// The shape, centred on the centre of mass (polygon vertices re-centred).
    pub shape: Shape,
    /// Mass, kg (infinite for a fixed body).
    pub mass: f64,
    /// Moment of inertia about the centre of mass, kg·m² (infinite for a fixed body).
    pub inertia: f64,
    /// 1/mass, 1/kg (0 for a fixed body).
    pub inv_mass: f64,
    /// 1/inertia, 1/(kg·m²) (0 for a fixed body).
    pub inv_inertia: f64,
    /// Floor friction.
    pub floor_friction: FloorFriction,
    /// Coulomb coefficient for body–body contacts.
    pub contact_friction: f64,
    /// When rope particles collide with it.
    pub rope_contact: RopeContact,
    /// Its own corner radius for the rope, m ([`BodyDef::corner_radius`]).
    pub corner_radius: f64,
    /// The rope's friction on it in place of the rope's own ([`BodyDef::rope_friction`]).
    pub rope_friction: Option<f64>,
    /// Whether floor patches act on it ([`BodyDef::on_floor_patches`]).
    pub on_floor_patches: bool,
    /// Radius of the smallest centred disk holding the shape, m (broad phase).
    pub bounding_radius: f64,
    /// Floor support points, body frame, m (empty for a fixed body).
    pub support_points: Vec<DVec2>,
    /// Normal load carried by each support point, N (sums to m·g).
    pub support_loads: Vec<f64>,
    /// Each support point's Gauss–Seidel step in the floor's solve, 1/(1/m + |r|²/I), kg
    /// (it depends on the point's distance from the centre only, so on nothing that moves).
    pub(crate) support_steps: Vec<f64>,
    /// Σ Nᵢ, N, summed in the points' order.
    pub(crate) support_total: f64,
}

impl BodyModel {
    /// The radius, m, to which the rope sees this body's corners rounded when the solver's
    /// `SolverParams::rope_corner_radius` is `solver` m: the larger of that and the body's
    /// own, through [`Shape::rope_corner_radius`].
    pub fn rope_corner_radius(&self, solver: f64) -> f64 {
        self.shape
            .rope_corner_radius(solver.max(self.corner_radius))
    }

    /// Whether the body never moves.
    pub fn is_fixed(&self) -> bool {
        self.inv_mass == 0.0
    }
}

/// A rope as the solver sees it.
#[derive(Debug, Clone)]
pub struct RopeModel {
    /// Index of its first node in the world's particle arrays.
    pub first: usize,
    /// Number of segments; nodes = segments + 1.
    pub segments: usize,
    /// Rest length of one segment, m.
    pub segment_length: f64,
    /// Rest length of the whole rope, m.
    pub length: f64,
    /// Mass per length, kg/m.
    pub linear_density: f64,
    /// Radius, m.
    pub radius: f64,
    /// Axial stiffness EA, N (infinite: inextensible).
    pub axial_stiffness: f64,
    /// Compliance of one segment, m/N (= segment length / EA).
    pub segment_compliance: f64,
    /// Coulomb coefficient on bodies (unless a body has its own, [`BodyModel::rope_friction`]).
    pub body_friction: f64,
    /// Coulomb coefficient on the floor.
    pub floor_friction: f64,
    /// What the first node is tied to.
    pub start: RopeEnd,
    /// What the last node is tied to.
    pub end: RopeEnd,
    /// For the start and the end: the nodes `0..=k`, counted from that end, that do not
    /// collide with the body the end is tied to. 1 for a tie on the body's outline (the
    /// node beside the tie would otherwise be pushed against it); for a tie inside the body
    /// (a puller body tied at its centre) as many as a straight rope needs to leave it, so
    /// the rope is not projected out of its own anchor. Unused for other ends.
    pub tie_clearance: [usize; 2],
}

impl RopeModel {
    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.segments + 1
    }
}

/// A puller as the solver sees it.
#[derive(Debug, Clone, Copy)]
pub struct PullerModel {
    /// Mass, kg (infinite when fixed).
    pub mass: f64,
    /// 1/mass, 1/kg (0 when fixed).
    pub inv_mass: f64,
}

/// The immutable description of a world.
#[derive(Debug, Clone)]
pub struct Model {
    /// Integration parameters.
    pub params: SolverParams,
    /// Rigid bodies, in the order added.
    pub bodies: Vec<BodyModel>,
    /// Ropes, in the order added.
    pub ropes: Vec<RopeModel>,
    /// Pullers, in the order added.
    pub pullers: Vec<PullerModel>,
    /// Inverse mass of every rope particle, 1/kg (0 for a node tied to a body or puller,
    /// whose motion is that of its anchor).
    pub particle_inv_mass: Vec<f64>,
    /// Mass of every rope particle, kg (0 for a tied node).
    pub particle_mass: Vec<f64>,
    /// Which rope each particle belongs to.
    pub particle_rope: Vec<usize>,
    /// Patches of the floor with their own friction ([`FloorPatch`]); empty: a uniform floor.
    pub floor_patches: Vec<FloorPatch>,
}

impl Model {
    /// Substep length h = timestep / substeps, s.
    pub fn substep(&self) -> f64 {
        self.params.timestep / self.params.substeps as f64
    }

    /// Number of rope particles (all ropes, tied nodes included).
    pub fn particle_count(&self) -> usize {
        self.particle_inv_mass.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rope_corner_radius_is_capped_and_only_for_rectangles() {
        let r = Shape::Rectangle {
            length: 0.8,
            width: 0.2,
        };
        assert_eq!(r.rope_corner_radius(0.0), 0.0);
        assert_eq!(r.rope_corner_radius(0.03), 0.03);
        assert_eq!(
            r.rope_corner_radius(0.2),
            0.05,
            "a quarter of the shorter side"
        );
        assert_eq!(Shape::Disk { radius: 0.3 }.rope_corner_radius(0.1), 0.0);
    }
}
