//! [`WorldBuilder`]: collects definitions, validates every number, and builds a [`World`]
//! whose buffers are all allocated up front.

use crate::error::{invalid, BuildError};
use crate::mass;
use crate::model::{
    BodyDef, BodyModel, Drive, MassSpec, Model, PullerDef, PullerModel, RopeDef, RopeEnd,
    RopeModel, Shape, SolverParams,
};
use crate::state::State;
use crate::world::World;
use crate::{BodyId, DVec2, FloorPatch, PullerId, RopeId};

/// Collects bodies, ropes and pullers, then [`build`](WorldBuilder::build)s a world.
#[derive(Debug, Clone, Default)]
pub struct WorldBuilder {
    params: SolverParams,
    bodies: Vec<BodyDef>,
    ropes: Vec<RopeDef>,
    pullers: Vec<PullerDef>,
    floor_patches: Vec<FloorPatch>,
}

fn finite(field: &str, x: f64) -> Result<f64, BuildError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(field, format!("{x} is not finite")))
    }
}

fn positive(field: &str, x: f64) -> Result<f64, BuildError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(field, format!("{x} must be positive and finite")))
    }
}

fn non_negative(field: &str, x: f64) -> Result<f64, BuildError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(invalid(field, format!("{x} must be ≥ 0 and finite")))
    }
}

fn finite_vec(field: &str, v: DVec2) -> Result<DVec2, BuildError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(invalid(field, format!("{v} is not finite")))
    }
}

impl WorldBuilder {
    /// An empty world with default [`SolverParams`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Replaces the integration parameters.
    pub fn params(mut self, params: SolverParams) -> Self {
        self.params = params;
        self
    }

    /// Mutable access to the integration parameters.
    pub fn params_mut(&mut self) -> &mut SolverParams {
        &mut self.params
    }

    /// Adds a body; returns its handle.
    pub fn add_body(&mut self, def: BodyDef) -> BodyId {
        self.bodies.push(def);
        BodyId::from_index(self.bodies.len() - 1)
    }

    /// Adds a puller; returns its handle.
    pub fn add_puller(&mut self, def: PullerDef) -> PullerId {
        self.pullers.push(def);
        PullerId::from_index(self.pullers.len() - 1)
    }

    /// Adds a rope; returns its handle.
    pub fn add_rope(&mut self, def: RopeDef) -> RopeId {
        self.ropes.push(def);
        RopeId::from_index(self.ropes.len() - 1)
    }

    /// Adds a patch of floor with its own friction ([`FloorPatch`]); where patches overlap
    /// the one added first holds.
    pub fn add_floor_patch(&mut self, patch: FloorPatch) {
        self.floor_patches.push(patch);
    }

    /// Validates everything and builds the world.
    pub fn build(&self) -> Result<World, BuildError> {
        let p = &self.params;
        positive("params.timestep", p.timestep)?;
        if p.substeps == 0 {
            return Err(invalid("params.substeps", "must be ≥ 1"));
        }
        if p.floor_iterations == 0 {
            return Err(invalid("params.floor_iterations", "must be ≥ 1"));
        }
        non_negative("params.gravity", p.gravity)?;
        positive("params.max_speed", p.max_speed)?;
        positive("params.max_angular_speed", p.max_angular_speed)?;
        non_negative("params.rope_corner_radius", p.rope_corner_radius)?;
        for (k, patch) in self.floor_patches.iter().enumerate() {
            finite_vec(&format!("floor_patches[{k}].centre"), patch.centre)?;
            positive(&format!("floor_patches[{k}].radius"), patch.radius)?;
            non_negative(&format!("floor_patches[{k}].scale"), patch.scale)?;
        }
        non_negative("params.rope_damping_time", p.rope_damping_time)?;

        let mut bodies = Vec::with_capacity(self.bodies.len());
        for (i, d) in self.bodies.iter().enumerate() {
            bodies.push(self.body_model(i, d)?);
        }

        let mut pullers = Vec::with_capacity(self.pullers.len());
        for (i, d) in self.pullers.iter().enumerate() {
            let f = |s: &str| format!("pullers[{i}].{s}");
            finite_vec(&f("position"), d.position)?;
            let inv_mass = match d.drive {
                Drive::Fixed => 0.0,
                Drive::Force(force) => {
                    finite_vec(&f("drive.force"), force)?;
                    1.0 / positive(&f("mass"), d.mass)?
                }
                Drive::Velocity { target, max_force } => {
                    finite_vec(&f("drive.target"), target)?;
                    non_negative(&f("drive.max_force.x"), max_force.x)?;
                    non_negative(&f("drive.max_force.y"), max_force.y)?;
                    1.0 / positive(&f("mass"), d.mass)?
                }
            };
            pullers.push(PullerModel {
                mass: if inv_mass == 0.0 {
                    f64::INFINITY
                } else {
                    d.mass
                },
                inv_mass,
            });
        }

        let mut ropes = Vec::with_capacity(self.ropes.len());
        let mut particle_position = Vec::new();
        let mut particle_inv_mass = Vec::new();
        let mut particle_mass = Vec::new();
        let mut particle_rope = Vec::new();
        for (r, d) in self.ropes.iter().enumerate() {
            let f = |s: &str| format!("ropes[{r}].{s}");
            if d.segments == 0 {
                return Err(invalid(f("segments"), "must be ≥ 1"));
            }
            if d.path.len() < 2 {
                return Err(invalid(f("path"), "needs at least two points"));
            }
            for (k, q) in d.path.iter().enumerate() {
                finite_vec(&f(&format!("path[{k}]")), *q)?;
            }
            positive(&f("linear_density"), d.linear_density)?;
            positive(&f("radius"), d.radius)?;
            if d.axial_stiffness.is_nan() || d.axial_stiffness <= 0.0 {
                return Err(invalid(f("axial_stiffness"), "must be > 0 (or infinite)"));
            }
            non_negative(&f("body_friction"), d.body_friction)?;
            non_negative(&f("floor_friction"), d.floor_friction)?;
            for (name, end) in [("start", d.start), ("end", d.end)] {
                match end {
                    RopeEnd::Free => {}
                    RopeEnd::Body { body, local } => {
                        if body.index() >= bodies.len() {
                            return Err(invalid(
                                f(name),
                                format!("body {body} does not exist ({} bodies)", bodies.len()),
                            ));
                        }
                        finite_vec(&f(&format!("{name}.local")), local)?;
                    }
                    RopeEnd::Puller(k) => {
                        if k.index() >= pullers.len() {
                            return Err(invalid(
                                f(name),
                                format!("puller {k} does not exist ({} pullers)", pullers.len()),
                            ));
                        }
                    }
                }
            }
            // Snap the path's ends onto their anchors, then resample it evenly.
            let mut path = d.path.clone();
            let last = path.len() - 1;
            if let Some(a) = self.anchor_position(d.start) {
                path[0] = a;
            }
            if let Some(a) = self.anchor_position(d.end) {
                path[last] = a;
            }
            let arc: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
            match d.length {
                Some(l) => positive(&f("length"), l)?,
                None => positive(&f("path (arc length)"), arc)?,
            };
            let n = d.segments;
            let first = particle_position.len();
            // A rope as long as its path is laid with equal chords (taut, no hidden slack
            // at the path's corners); a longer one is spread evenly along the path.
            let (nodes, length) = match d.length {
                None => chord_resample(&path, n, arc),
                Some(l) => (
                    (0..=n)
                        .map(|k| point_at_arc(&path, arc * k as f64 / n as f64))
                        .collect(),
                    l,
                ),
            };
            let seg_mass = d.linear_density * length / n as f64;
            for (k, &q) in nodes.iter().enumerate() {
                particle_position.push(q);
                let tied =
                    (k == 0 && d.start != RopeEnd::Free) || (k == n && d.end != RopeEnd::Free);
                let m = if tied {
                    0.0
                } else if k == 0 || k == n {
                    0.5 * seg_mass
                } else {
                    seg_mass
                };
                particle_mass.push(m);
                particle_inv_mass.push(if m > 0.0 { 1.0 / m } else { 0.0 });
                particle_rope.push(r);
            }
            let segment_length = length / n as f64;
            let tie_clearance =
                [d.start, d.end].map(|e| tie_clearance(&bodies, e, d.radius, segment_length, n));
            ropes.push(RopeModel {
                first,
                segments: n,
                segment_length,
                length,
                linear_density: d.linear_density,
                radius: d.radius,
                axial_stiffness: d.axial_stiffness,
                segment_compliance: segment_length / d.axial_stiffness,
                body_friction: d.body_friction,
                floor_friction: d.floor_friction,
                start: d.start,
                end: d.end,
                tie_clearance,
            });
        }

        let nb = bodies.len();
        let np = particle_position.len();
        let nl = pullers.len();
        let nseg: usize = ropes.iter().map(|r| r.segments).sum();
        let state = State {
            time: 0.0,
            steps: 0,
            body_position: self.bodies.iter().map(|b| b.position).collect(),
            body_angle: self.bodies.iter().map(|b| b.heading).collect(),
            body_velocity: self
                .bodies
                .iter()
                .zip(&bodies)
                .map(|(b, m)| {
                    if m.is_fixed() {
                        DVec2::ZERO
                    } else {
                        b.velocity
                    }
                })
                .collect(),
            body_angular_velocity: self
                .bodies
                .iter()
                .zip(&bodies)
                .map(|(b, m)| {
                    if m.is_fixed() {
                        0.0
                    } else {
                        b.angular_velocity
                    }
                })
                .collect(),
            body_sliding: vec![false; nb],
            body_floor_impulse: bodies
                .iter()
                .map(|m| vec![DVec2::ZERO; m.support_points.len()])
                .collect(),
            body_force: vec![DVec2::ZERO; nb],
            body_torque: vec![0.0; nb],
            body_drive: vec![None; nb],
            body_drive_force: vec![DVec2::ZERO; nb],
            body_drive_torque: vec![0.0; nb],
            particle_position,
            particle_velocity: vec![DVec2::ZERO; np],
            particle_friction: vec![DVec2::ZERO; np],
            puller_position: self.pullers.iter().map(|p| p.position).collect(),
            puller_velocity: vec![DVec2::ZERO; nl],
            puller_drive: self.pullers.iter().map(|p| p.drive).collect(),
            segment_tension: vec![0.0; nseg],
            rope_start_force: vec![DVec2::ZERO; ropes.len()],
            rope_end_force: vec![DVec2::ZERO; ropes.len()],
            puller_drive_force: vec![DVec2::ZERO; nl],
        };
        let model = Model {
            params: *p,
            bodies,
            ropes,
            pullers,
            particle_inv_mass,
            particle_mass,
            particle_rope,
            floor_patches: self.floor_patches.clone(),
        };
        Ok(World::from_parts(model, state))
    }

    fn anchor_position(&self, end: RopeEnd) -> Option<DVec2> {
        match end {
            RopeEnd::Free => None,
            RopeEnd::Body { body, local } => {
                let b = &self.bodies[body.index()];
                Some(b.position + DVec2::from_angle(b.heading).rotate(local))
            }
            RopeEnd::Puller(k) => Some(self.pullers[k.index()].position),
        }
    }

    fn body_model(&self, i: usize, d: &BodyDef) -> Result<BodyModel, BuildError> {
        let f = |s: &str| format!("bodies[{i}].{s}");
        finite_vec(&f("position"), d.position)?;
        finite(&f("heading"), d.heading)?;
        finite_vec(&f("velocity"), d.velocity)?;
        finite(&f("angular_velocity"), d.angular_velocity)?;
        match &d.shape {
            Shape::Rectangle { length, width } => {
                positive(&f("shape.length"), *length)?;
                positive(&f("shape.width"), *width)?;
            }
            Shape::Disk { radius } => {
                positive(&f("shape.radius"), *radius)?;
            }
            Shape::Polygon(_) => {}
        }
        let shape = match &d.shape {
            Shape::Polygon(_) => {
                let v = mass::centred_vertices(&d.shape).expect("polygon has vertices");
                Shape::Polygon(
                    geom::ConvexPolygon::new(v).map_err(|e| invalid(f("shape"), e.to_string()))?,
                )
            }
            s => s.clone(),
        };
        let ff = d.floor_friction;
        non_negative(&f("floor_friction.static_coeff"), ff.static_coeff)?;
        non_negative(&f("floor_friction.kinetic_coeff"), ff.kinetic_coeff)?;
        if ff.kinetic_coeff > ff.static_coeff {
            return Err(invalid(
                f("floor_friction.kinetic_coeff"),
                format!(
                    "{} exceeds the static coefficient {}",
                    ff.kinetic_coeff, ff.static_coeff
                ),
            ));
        }
        non_negative(&f("contact_friction"), d.contact_friction)?;
        non_negative(&f("corner_radius"), d.corner_radius)?;
        if let Some(mu) = d.rope_friction {
            non_negative(&f("rope_friction"), mu)?;
        }
        let m = match d.mass {
            MassSpec::Density(rho) => Some(positive(&f("mass.density"), rho)? * shape.area()),
            MassSpec::Mass(m) => Some(positive(&f("mass.mass"), m)?),
            MassSpec::Fixed => None,
        };
        let (mass, inertia, inv_mass, inv_inertia, support_points, support_loads) = match m {
            Some(m) => {
                let inertia = mass::inertia(&shape, m);
                let (pts, loads) = mass::support_points(&shape, m * self.params.gravity);
                (m, inertia, 1.0 / m, 1.0 / inertia, pts, loads)
            }
            None => (f64::INFINITY, f64::INFINITY, 0.0, 0.0, vec![], vec![]),
        };
        let support_steps = support_points
            .iter()
            .map(|q| 1.0 / (inv_mass + inv_inertia * q.length_squared()))
            .collect();
        let support_total = support_loads.iter().sum();
        Ok(BodyModel {
            bounding_radius: mass::bounding_radius(&shape),
            shape,
            mass,
            inertia,
            inv_mass,
            inv_inertia,
            floor_friction: ff,
            contact_friction: d.contact_friction,
            rope_contact: d.rope_contact,
            corner_radius: d.corner_radius,
            rope_friction: d.rope_friction,
            on_floor_patches: d.on_floor_patches,
            support_points,
            support_loads,
            support_steps,
            support_total,
        })
    }
}

/// How deep inside a body a tie must be before nodes past the one beside it are kept off
/// that body, m: a tie on the outline (a robot's rim, computed with rounding) is not inside.
const TIE_INSIDE_M: f64 = 1e-6;

/// [`RopeModel::tie_clearance`] of one end of a rope of `radius` (m) and `segments`
/// segments of `segment_length` (m): 1, or for a tie deeper than [`TIE_INSIDE_M`] inside its
/// body, every node k with k·segment_length ≤ depth + radius (the nodes of a straight rope
/// still touching the body), at most `segments`.
fn tie_clearance(
    bodies: &[BodyModel],
    end: RopeEnd,
    radius: f64,
    segment_length: f64,
    segments: usize,
) -> usize {
    let RopeEnd::Body { body, local } = end else {
        return 1;
    };
    let mut np = crate::collide::Narrowphase::new();
    let collider = crate::collide::Collider::new(&bodies[body.index()].shape);
    // A zero-radius probe: its signed distance is the tie point's (negative inside).
    let depth = np
        .particle_contact(&collider, local, 0.0)
        .map_or(0.0, |c| -c.dist);
    if depth <= TIE_INSIDE_M {
        return 1;
    }
    let reach = ((depth + radius) / segment_length).floor();
    (reach as usize).clamp(1, segments)
}

/// n + 1 nodes along `path` joined by n equal chords, the last node on the path's end,
/// and the chord length times n (the rope's rest length).
fn chord_resample(path: &[DVec2], n: usize, arc: f64) -> (Vec<DVec2>, f64) {
    let end = *path.last().expect("path has points");
    // Walk n chords of length `l`; returns the nodes and how far short of the end the walk
    // stopped (arc length left, m).
    let walk = |l: f64| -> (Vec<DVec2>, f64) {
        let mut nodes = Vec::with_capacity(n + 1);
        let (mut seg, mut p) = (0usize, path[0]);
        nodes.push(p);
        for _ in 0..n {
            // First point along the path beyond p at distance l from p.
            loop {
                if seg + 1 >= path.len() {
                    nodes.push(end);
                    break;
                }
                let (a, b) = (path[seg], path[seg + 1]);
                let (d, f) = (b - a, a - p);
                // |f + t d| = l, the larger root, t in [0, 1].
                let (qa, qb, qc) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - l * l);
                let disc = qb * qb - 4.0 * qa * qc;
                if qa > 0.0 && disc >= 0.0 {
                    let t = (-qb + disc.sqrt()) / (2.0 * qa);
                    if (0.0..=1.0).contains(&t) && (a + d * t - p).dot(d) >= 0.0 {
                        p = a + d * t;
                        nodes.push(p);
                        break;
                    }
                }
                seg += 1;
            }
        }
        let last = *nodes.last().expect("nodes");
        let mut left = last.distance(path[(seg + 1).min(path.len() - 1)]);
        for w in path[(seg + 1).min(path.len() - 1)..].windows(2) {
            left += w[0].distance(w[1]);
        }
        (nodes, left)
    };
    let (mut lo, mut hi) = (0.5 * arc / n as f64, arc / n as f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let (nodes, left) = walk(mid);
        if nodes.len() == n + 1 && left > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (mut nodes, _) = walk(lo);
    nodes.truncate(n + 1);
    while nodes.len() < n + 1 {
        nodes.push(end);
    }
    nodes[n] = end;
    let length: f64 = nodes.windows(2).map(|w| w[0].distance(w[1])).sum();
    (nodes, length)
}

/// The point at arc length `s` (m) along a polyline.
fn point_at_arc(path: &[DVec2], s: f64) -> DVec2 {
    let mut left = s;
    for w in path.windows(2) {
        let l = w[0].distance(w[1]);
        if left <= l && l > 0.0 {
            return w[0].lerp(w[1], left / l);
        }
        left -= l;
    }
    *path.last().expect("path has points")
}
