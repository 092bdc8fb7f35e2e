//! [`World`]: a [`Model`], its [`State`], and the preallocated scratch the solver works in.
//! [`World::step`] reads as the table of contents of the pipeline.

use crate::collide::{Collider, Narrowphase};
use crate::contact::{BodyContact, ParticleContact};
use crate::error::{Entity, StepError};
use crate::model::{BodyDrive, BodyModel, Drive, DriveFrame, Model, RopeEnd};
use crate::state::State;
use crate::{contact, floor, rope, BodyId, DVec2, PullerId, RopeId};
use std::cell::Cell;

/// A planar world: model, state and solver scratch. Built by [`crate::WorldBuilder`].
#[derive(Debug, Clone)]
pub struct World {
    pub(crate) model: Model,
    pub(crate) state: State,
    pub(crate) scratch: Scratch,
}

/// Buffers the step works in, all sized when the world is built (no allocation in a step).
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    pub colliders: Vec<Collider>,
    /// What the rope meets of each body: its collider with the corners rounded, and the
    /// rounding radius, m (see [`Collider::for_rope`]).
    pub rope_colliders: Vec<(Collider, f64)>,
    /// The corners the rope's segments meet (`SolverParams::rope_segment_contact`), flat
    /// over bodies: each a disk centre in the body's frame, m, and its outward direction
    /// (zero for a disk's centre); see [`Collider::rope_corners`].
    pub rope_corners: Vec<(DVec2, DVec2)>,
    /// Per body: its range in `rope_corners` and the corners' radius, m.
    pub rope_corner_span: Vec<(usize, usize, f64)>,
    pub narrowphase: Narrowphase,
    /// Positions and angles at the start of the substep.
    pub body_prev_position: Vec<DVec2>,
    pub body_prev_angle: Vec<f64>,
    pub particle_prev: Vec<DVec2>,
    pub puller_prev: Vec<DVec2>,
    /// First segment of each rope in the flat segment arrays.
    pub segment_first: Vec<usize>,
    /// Chain solver buffers, one entry per segment (flat over ropes).
    pub chain: rope::ChainScratch,
    /// Sum over the step's substeps of each segment's tension, N.
    pub tension_sum: Vec<f64>,
    pub start_force_sum: Vec<DVec2>,
    pub end_force_sum: Vec<DVec2>,
    pub drive_force_sum: Vec<DVec2>,
    /// Sums over the step's substeps of each body drive's force (drive frame, N) and torque.
    pub body_drive_force_sum: Vec<DVec2>,
    pub body_drive_torque_sum: Vec<f64>,
    /// Contacts found in this substep's position solve, for the friction solve.
    pub particle_contacts: Vec<ParticleContact>,
    pub body_contacts: Vec<BodyContact>,
    /// How many particle and body contacts a substep keeps (the buffers' capacity when
    /// built: a clone's `Vec`s have only their length's, and comparing against that
    /// dropped contacts, so a cloned world stepped differently from its original).
    pub contact_limits: [usize; 2],
    /// Per support point of the body the floor is solving: its arm in the world frame, m,
    /// and the impulse it started the substep with, N·s.
    pub floor_arm: Vec<DVec2>,
    pub floor_warm: Vec<DVec2>,
    /// Per support point of that body on floor patches: its load times the patch's
    /// friction multiplier, N (the friction it can give, over μ).
    pub floor_load: Vec<f64>,
    /// Contacts dropped because the buffers were full (a diagnostic, never expected).
    pub dropped_contacts: u64,
    /// Each body's rotation at its current angle.
    pub rotations: Rotations,
    /// The bodies the rope can touch, in order.
    pub rope_bodies: Vec<usize>,
    /// Per body: whether it is within reach of the rope chunk being tested; those that
    /// are, in order.
    pub near_bodies: Vec<bool>,
    pub near_list: Vec<usize>,
    /// Whether the rope-contact pass culls by chunk (always, but for the test that it
    /// changes nothing).
    pub cull_rope_contacts: bool,
}

/// Each body's rotation (cos θ, sin θ), recomputed only when its angle changed since the
/// last query: a substep asks for a body's rotation once per rope particle resting on it
/// and per contact, and `sin_cos` alone was a tenth of the step. The angle is compared bit
/// for bit, so the rotation is exactly `DVec2::from_angle(angle)`.
#[derive(Debug, Clone)]
pub(crate) struct Rotations(Vec<Cell<(u64, DVec2)>>);

impl Rotations {
    fn new(bodies: usize) -> Self {
        // A NaN's bits: no finite angle matches it, so the first query computes.
        Self(vec![Cell::new((f64::NAN.to_bits(), DVec2::X)); bodies])
    }

    /// The rotation of body `i` at `angle` (its current angle), rad.
    #[inline(always)]
    pub fn of(&self, i: usize, angle: f64) -> DVec2 {
        let cell = &self.0[i];
        let (bits, rot) = cell.get();
        if bits == angle.to_bits() {
            return rot;
        }
        let rot = DVec2::from_angle(angle);
        cell.set((angle.to_bits(), rot));
        rot
    }
}

/// `v` turned a quarter counter-clockwise.
#[inline(always)]
pub(crate) fn perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// Inverse effective mass of a body point at offset `r` (m) along unit direction `n`.
#[inline(always)]
pub(crate) fn body_mobility(b: &BodyModel, r: DVec2, n: DVec2) -> f64 {
    let rn = geom::cross(r, n);
    b.inv_mass + b.inv_inertia * rn * rn
}

/// Moves body `i` as a positional impulse `p` (kg·m) at offset `r` would.
#[inline(always)]
pub(crate) fn body_shift(model: &Model, state: &mut State, i: usize, p: DVec2, r: DVec2) {
    let b = &model.bodies[i];
    state.body_position[i] += p * b.inv_mass;
    state.body_angle[i] += b.inv_inertia * geom::cross(r, p);
}

/// Applies a velocity impulse `p` (N·s) at world offset `r` (m) to body `i`.
#[inline(always)]
pub(crate) fn body_impulse(model: &Model, state: &mut State, i: usize, p: DVec2, r: DVec2) {
    let b = &model.bodies[i];
    state.body_velocity[i] += p * b.inv_mass;
    state.body_angular_velocity[i] += b.inv_inertia * geom::cross(r, p);
}

/// Applies a velocity impulse `p` (N·s) at offset `r` to body `i`, and moves its position by
/// the velocity change times `h` so the substep's positions stay consistent with it.
#[inline(always)]
pub(crate) fn body_kick(model: &Model, state: &mut State, i: usize, p: DVec2, r: DVec2, h: f64) {
    let b = &model.bodies[i];
    let dv = p * b.inv_mass;
    let dw = b.inv_inertia * geom::cross(r, p);
    state.body_velocity[i] += dv;
    state.body_angular_velocity[i] += dw;
    state.body_position[i] += dv * h;
    state.body_angle[i] += dw * h;
}

/// Velocity of the point of body `i` at world offset `r`, m/s.
#[inline(always)]
pub(crate) fn body_point_velocity(state: &State, i: usize, r: DVec2) -> DVec2 {
    state.body_velocity[i] + perp(r) * state.body_angular_velocity[i]
}

impl World {
    pub(crate) fn from_parts(model: Model, state: State) -> Self {
        let nb = model.bodies.len();
        let np = model.particle_count();
        let nseg: usize = model.ropes.iter().map(|r| r.segments).sum();
        let mut segment_first = Vec::with_capacity(model.ropes.len());
        let mut acc = 0;
        for r in &model.ropes {
            segment_first.push(acc);
            acc += r.segments;
        }
        let rope_bodies: Vec<usize> = (0..nb)
            .filter(|&b| model.bodies[b].rope_contact.ever())
            .collect();
        let max_support = model
            .bodies
            .iter()
            .map(|b| b.support_points.len())
            .max()
            .unwrap_or(0);
        // A particle touches at most a couple of bodies at once; room for four each.
        let contact_limits = [
            np * rope_bodies.len().min(4) + 1,
            nb * nb.saturating_sub(1) / 2 + 1,
        ];
        let rope_colliders: Vec<(Collider, f64)> = model
            .bodies
            .iter()
            .map(|b| {
                Collider::for_rope(
                    &b.shape,
                    b.rope_corner_radius(model.params.rope_corner_radius),
                )
            })
            .collect();
        let mut rope_corners = Vec::new();
        let mut rope_corner_span = Vec::with_capacity(nb);
        for c in &rope_colliders {
            let from = rope_corners.len();
            let radius = c.0.rope_corners(c.1, &mut rope_corners);
            rope_corner_span.push((from, rope_corners.len(), radius));
        }
        let scratch = Scratch {
            rope_corners,
            rope_corner_span,
            colliders: model
                .bodies
                .iter()
                .map(|b| Collider::new(&b.shape))
                .collect(),
            rope_colliders,
            narrowphase: Narrowphase::new(),
            body_prev_position: state.body_position.clone(),
            body_prev_angle: state.body_angle.clone(),
            particle_prev: state.particle_position.clone(),
            puller_prev: state.puller_position.clone(),
            segment_first,
            chain: rope::ChainScratch::new(nseg, np),
            tension_sum: vec![0.0; nseg],
            start_force_sum: vec![DVec2::ZERO; model.ropes.len()],
            end_force_sum: vec![DVec2::ZERO; model.ropes.len()],
            drive_force_sum: vec![DVec2::ZERO; model.pullers.len()],
            body_drive_force_sum: vec![DVec2::ZERO; nb],
            body_drive_torque_sum: vec![0.0; nb],
            particle_contacts: Vec::with_capacity(contact_limits[0]),
            body_contacts: Vec::with_capacity(contact_limits[1]),
            contact_limits,
            floor_arm: vec![DVec2::ZERO; max_support],
            floor_warm: vec![DVec2::ZERO; max_support],
            floor_load: vec![0.0; max_support],
            dropped_contacts: 0,
            rotations: Rotations::new(nb),
            rope_bodies,
            near_bodies: vec![false; nb],
            near_list: Vec::with_capacity(nb),
            cull_rope_contacts: true,
        };
        let mut w = Self {
            model,
            state,
            scratch,
        };
        w.sync_tied_nodes();
        w
    }

    /// The immutable model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The multiplier of the floor's friction at world point `p` (m): that of the first
    /// [`crate::FloorPatch`] holding it, 1 outside them all (dimensionless).
    pub fn floor_scale_at(&self, p: DVec2) -> f64 {
        crate::FloorPatch::scale_at(&self.model.floor_patches, p)
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Every body's handle, in the order the bodies were added.
    pub fn body_ids(&self) -> impl ExactSizeIterator<Item = BodyId> {
        (0..self.model.bodies.len()).map(BodyId::from_index)
    }

    /// Every puller's handle, in the order the pullers were added.
    pub fn puller_ids(&self) -> impl ExactSizeIterator<Item = PullerId> {
        (0..self.model.pullers.len()).map(PullerId::from_index)
    }

    /// Every rope's handle, in the order the ropes were added.
    pub fn rope_ids(&self) -> impl ExactSizeIterator<Item = RopeId> {
        (0..self.model.ropes.len()).map(RopeId::from_index)
    }

    /// Range of rope `rope`'s segments in [`State::segment_tension`].
    pub fn segment_range(&self, rope: RopeId) -> std::ops::Range<usize> {
        let f = self.scratch.segment_first[rope.index()];
        f..f + self.model.ropes[rope.index()].segments
    }

    /// Tension of each segment of rope `rope` over the last step, N (logging only).
    pub fn segment_tension(&self, rope: RopeId) -> &[f64] {
        &self.state.segment_tension[self.segment_range(rope)]
    }

    /// Positions of rope `rope`'s nodes, m.
    pub fn rope_nodes(&self, rope: RopeId) -> &[DVec2] {
        let r = &self.model.ropes[rope.index()];
        &self.state.particle_position[r.first..r.first + r.nodes()]
    }

    /// Current length of rope `rope` along its nodes, m.
    pub fn rope_length(&self, rope: RopeId) -> f64 {
        self.rope_nodes(rope)
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .sum()
    }

    /// Sets the external force (N, world frame, on the centre of mass) and torque (N·m) on
    /// body `body`. They persist until changed.
    pub fn set_body_wrench(&mut self, body: BodyId, force: DVec2, torque: f64) {
        self.state.body_force[body.index()] = force;
        self.state.body_torque[body.index()] = torque;
    }

    /// Sets a persistent external force (N, world frame) applied at `local` (m, body frame).
    pub fn set_body_force_at(&mut self, body: BodyId, force: DVec2, local: DVec2) {
        let r = DVec2::from_angle(self.state.body_angle[body.index()]).rotate(local);
        self.set_body_wrench(body, force, geom::cross(r, force));
    }

    /// Changes puller `puller`'s drive. Changing a fixed puller to a moving drive (or back)
    /// is not allowed, since its mass is part of the model; such a change is ignored and
    /// returns false.
    pub fn set_puller_drive(&mut self, puller: PullerId, drive: Drive) -> bool {
        let fixed = self.model.pullers[puller.index()].inv_mass == 0.0;
        if fixed != matches!(drive, Drive::Fixed) {
            return false;
        }
        self.state.puller_drive[puller.index()] = drive;
        true
    }

    /// Sets (or, with `None`, removes) body `body`'s wheels. Ignored, returning false, for a
    /// fixed body or a drive with a non-finite number or a negative limit.
    pub fn set_body_drive(&mut self, body: BodyId, drive: Option<BodyDrive>) -> bool {
        if self.model.bodies[body.index()].is_fixed() || drive.is_some_and(|d| !d.is_valid()) {
            return false;
        }
        self.state.body_drive[body.index()] = drive;
        true
    }

    /// Elastic energy of rope `rope`'s stretched segments, J: ½·(EA/L)·(ℓ − L)² per segment
    /// longer than its rest length L (a slack segment stores none).
    pub fn rope_elastic_energy(&self, rope: RopeId) -> f64 {
        let r = &self.model.ropes[rope.index()];
        let k = r.axial_stiffness / r.segment_length;
        self.rope_nodes(rope)
            .windows(2)
            .map(|p| {
                let c = (p[0].distance(p[1]) - r.segment_length).max(0.0);
                0.5 * k * c * c
            })
            .sum()
    }

    /// Kinetic energy of everything, J.
    pub fn kinetic_energy(&self) -> f64 {
        let m = &self.model;
        let s = &self.state;
        let mut e = 0.0;
        for (i, b) in m.bodies.iter().enumerate() {
            if !b.is_fixed() {
                e += 0.5 * b.mass * s.body_velocity[i].length_squared()
                    + 0.5 * b.inertia * s.body_angular_velocity[i].powi(2);
            }
        }
        for (i, &pm) in m.particle_mass.iter().enumerate() {
            e += 0.5 * pm * s.particle_velocity[i].length_squared();
        }
        for (i, p) in m.pullers.iter().enumerate() {
            if p.inv_mass > 0.0 {
                e += 0.5 * p.mass * s.puller_velocity[i].length_squared();
            }
        }
        e
    }

    /// Contacts dropped because a buffer was full since the world was built (expected 0).
    pub fn dropped_contacts(&self) -> u64 {
        self.scratch.dropped_contacts
    }

    /// Advances the world by one timestep.
    ///
    /// Each of the `substeps` substeps of length h runs, in order:
    /// 1. **integrate**: external forces into velocities;
    /// 2. **rope velocities**: the direct (tridiagonal) velocity solve of every rope, with
    ///    each particle resting on a body sticking to it or sliding at its capstan bound,
    ///    settled in up to four solves (`SolverParams::rope_hold_resting`; off, the
    ///    friction force each resting particle carries instead) (with
    ///    `SolverParams::rope_segment_contact`, segments holding a body's corner wrap it
    ///    as pulley rows of this solve);
    /// 3. **predict** positions from velocities;
    /// 4. **rope drift**: one nonlinear projection sweep removes the chain's second-order
    ///    stretch (unless `SolverParams::rope_drift_projection` is off);
    /// 5. **body contacts**: body–body penetration projected out, two points per face;
    /// 6. **rope contacts**: particles projected out of bodies, and those resting on one
    ///    found (and the nodes of wrapping segments);
    /// 7. **velocities** from the positions' change over the substep;
    /// 8. **drives**: velocity pullers' force-limited motors;
    /// 9. **contact friction**: Coulomb on every contact found, bounded by μ·λₙ/h;
    /// 10. **floor friction**: every body's support points and every rope particle, then
    ///     a second pass of the body pairs' friction (their total still within μ·λₙ/h);
    /// 11. **body drives**: robot wheels, force-limited, after the floor;
    /// 12. **rope friction** (`SolverParams::rope_hold_resting` off): resting rope
    ///     particles update the friction force they carry (bounded by μ·N), from their
    ///     sliding on the body as the substep ends;
    /// 13. **tied nodes** follow their anchors.
    ///
    /// Then the step's forces are averaged and the state is checked for numerical trouble.
    pub fn step(&mut self) -> Result<(), StepError> {
        let h = self.model.substep();
        self.begin_step();
        for _ in 0..self.model.params.substeps {
            self.integrate_velocities(h);
            self.scratch.particle_contacts.clear();
            rope::solve_chain_velocities(&self.model, &mut self.state, &mut self.scratch, h);
            self.predict_positions(h);
            if self.model.params.rope_drift_projection {
                rope::project_chain_drift(&self.model, &mut self.state, &mut self.scratch, h);
            }
            contact::solve_body_contacts(&self.model, &mut self.state, &mut self.scratch);
            contact::solve_particle_contacts(&self.model, &mut self.state, &mut self.scratch);
            if self.model.params.rope_segment_contact {
                contact::mark_segment_rest(&self.model, &mut self.scratch);
            }
            self.update_velocities(h);
            self.solve_drives(h);
            // Body-pair friction before and after the floor's: a box pressed against
            // another and sliding on the floor needs both to stop (one pass each left a box
            // pressed on a wall creeping along it at 4.5 mm/s).
            contact::solve_contact_friction(&self.model, &mut self.state, &mut self.scratch, h);
            floor::solve_floor_friction(&self.model, &mut self.state, &mut self.scratch, h);
            contact::solve_body_friction(
                &self.model,
                &mut self.state,
                &mut self.scratch.body_contacts,
                &self.scratch.rotations,
                h,
            );
            self.solve_body_drives(h);
            // From the velocities the substep ends with: a body the floor holds is still.
            // With the friction inside the chain solve there is no force to carry.
            if !self.model.params.rope_hold_resting {
                rope::update_rope_friction(&self.model, &mut self.state, &self.scratch, h);
            }
            rope::end_substep(&mut self.scratch, h);
            self.sync_tied_nodes();
        }
        self.end_step();
        self.check()
    }

    /// Runs `n` steps, stopping at the first error.
    pub fn step_n(&mut self, n: usize) -> Result<(), StepError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    fn begin_step(&mut self) {
        let s = &mut self.scratch;
        s.tension_sum.iter_mut().for_each(|t| *t = 0.0);
        s.start_force_sum.iter_mut().for_each(|t| *t = DVec2::ZERO);
        s.end_force_sum.iter_mut().for_each(|t| *t = DVec2::ZERO);
        s.drive_force_sum.iter_mut().for_each(|t| *t = DVec2::ZERO);
        s.body_drive_force_sum
            .iter_mut()
            .for_each(|t| *t = DVec2::ZERO);
        s.body_drive_torque_sum.iter_mut().for_each(|t| *t = 0.0);
    }

    fn end_step(&mut self) {
        let n = self.model.params.substeps as f64;
        let (s, st) = (&self.scratch, &mut self.state);
        for (t, sum) in st.segment_tension.iter_mut().zip(&s.tension_sum) {
            *t = sum / n;
        }
        for (t, sum) in st.rope_start_force.iter_mut().zip(&s.start_force_sum) {
            *t = *sum / n;
        }
        for (t, sum) in st.rope_end_force.iter_mut().zip(&s.end_force_sum) {
            *t = *sum / n;
        }
        for (t, sum) in st.puller_drive_force.iter_mut().zip(&s.drive_force_sum) {
            *t = *sum / n;
        }
        for (t, sum) in st.body_drive_force.iter_mut().zip(&s.body_drive_force_sum) {
            *t = *sum / n;
        }
        for (t, sum) in st
            .body_drive_torque
            .iter_mut()
            .zip(&s.body_drive_torque_sum)
        {
            *t = *sum / n;
        }
        st.time += self.model.params.timestep;
        st.steps += 1;
    }

    fn integrate_velocities(&mut self, h: f64) {
        let (m, s) = (&self.model, &mut self.state);
        for (i, b) in m.bodies.iter().enumerate() {
            if !b.is_fixed() {
                s.body_velocity[i] += s.body_force[i] * (b.inv_mass * h);
                s.body_angular_velocity[i] += s.body_torque[i] * (b.inv_inertia * h);
            }
        }
        for (i, p) in m.pullers.iter().enumerate() {
            match s.puller_drive[i] {
                Drive::Fixed => s.puller_velocity[i] = DVec2::ZERO,
                Drive::Force(f) => s.puller_velocity[i] += f * (p.inv_mass * h),
                Drive::Velocity { .. } => {}
            }
        }
    }

    fn predict_positions(&mut self, h: f64) {
        let (m, s, sc) = (&self.model, &mut self.state, &mut self.scratch);
        for (i, b) in m.bodies.iter().enumerate() {
            sc.body_prev_position[i] = s.body_position[i];
            sc.body_prev_angle[i] = s.body_angle[i];
            if !b.is_fixed() {
                s.body_position[i] += s.body_velocity[i] * h;
                s.body_angle[i] += s.body_angular_velocity[i] * h;
            }
        }
        for i in 0..m.particle_count() {
            sc.particle_prev[i] = s.particle_position[i];
            if m.particle_inv_mass[i] > 0.0 {
                s.particle_position[i] += s.particle_velocity[i] * h;
            }
        }
        for i in 0..m.pullers.len() {
            sc.puller_prev[i] = s.puller_position[i];
            s.puller_position[i] += s.puller_velocity[i] * h;
        }
    }

    fn update_velocities(&mut self, h: f64) {
        let (m, s, sc) = (&self.model, &mut self.state, &self.scratch);
        let inv_h = 1.0 / h;
        for (i, b) in m.bodies.iter().enumerate() {
            if !b.is_fixed() {
                s.body_velocity[i] = (s.body_position[i] - sc.body_prev_position[i]) * inv_h;
                s.body_angular_velocity[i] = (s.body_angle[i] - sc.body_prev_angle[i]) * inv_h;
            }
        }
        for i in 0..m.particle_count() {
            if m.particle_inv_mass[i] > 0.0 {
                s.particle_velocity[i] = (s.particle_position[i] - sc.particle_prev[i]) * inv_h;
            }
        }
        for (i, p) in m.pullers.iter().enumerate() {
            if p.inv_mass > 0.0 {
                s.puller_velocity[i] = (s.puller_position[i] - sc.puller_prev[i]) * inv_h;
            }
        }
    }

    fn solve_drives(&mut self, h: f64) {
        let (m, s, sc) = (&self.model, &mut self.state, &mut self.scratch);
        for (i, p) in m.pullers.iter().enumerate() {
            match s.puller_drive[i] {
                Drive::Fixed => {}
                Drive::Force(f) => sc.drive_force_sum[i] += f,
                Drive::Velocity { target, max_force } => {
                    let lim = max_force * (h * p.inv_mass);
                    let dv = (target - s.puller_velocity[i]).clamp(-lim, lim);
                    s.puller_velocity[i] += dv;
                    s.puller_position[i] += dv * h;
                    sc.drive_force_sum[i] += dv * (p.mass / h);
                }
            }
        }
    }

    /// Body drives (robot wheels), after floor friction.
    fn solve_body_drives(&mut self, h: f64) {
        let (m, s, sc) = (&self.model, &mut self.state, &mut self.scratch);
        // The velocity change toward the target in the body frame, clamped per axis to what the
        // force limit gives in one substep. After floor friction, so a drive that has the
        // power holds its target exactly.
        for (i, b) in m.bodies.iter().enumerate() {
            let Some(d) = s.body_drive[i] else { continue };
            if b.is_fixed() {
                continue;
            }
            // The drive's frame; the world's is the identity rotation (exact: X rotates
            // nothing).
            let rot = match d.frame {
                DriveFrame::Body => sc.rotations.of(i, s.body_angle[i]),
                DriveFrame::World => DVec2::X,
            };
            let v_body = DVec2::new(rot.x, -rot.y).rotate(s.body_velocity[i]);
            let lim = d.max_force * (h * b.inv_mass);
            let dv_body = (d.velocity - v_body).clamp(-lim, lim);
            let dv = rot.rotate(dv_body);
            s.body_velocity[i] += dv;
            s.body_position[i] += dv * h;
            let wlim = d.max_torque * h * b.inv_inertia;
            let dw = (d.angular_velocity - s.body_angular_velocity[i]).clamp(-wlim, wlim);
            s.body_angular_velocity[i] += dw;
            s.body_angle[i] += dw * h;
            sc.body_drive_force_sum[i] += dv_body * (b.mass / h);
            sc.body_drive_torque_sum[i] += dw * (b.inertia / h);
        }
    }

    /// Puts every tied rope node on its anchor, with the anchor's velocity.
    pub(crate) fn sync_tied_nodes(&mut self) {
        let (m, s, rot) = (&self.model, &mut self.state, &self.scratch.rotations);
        for r in &m.ropes {
            for (end, k) in [(r.start, r.first), (r.end, r.first + r.segments)] {
                match end {
                    RopeEnd::Free => {}
                    RopeEnd::Body { body, local } => {
                        let body = body.index();
                        let off = rot.of(body, s.body_angle[body]).rotate(local);
                        s.particle_position[k] = s.body_position[body] + off;
                        s.particle_velocity[k] = body_point_velocity(s, body, off);
                    }
                    RopeEnd::Puller(p) => {
                        s.particle_position[k] = s.puller_position[p.index()];
                        s.particle_velocity[k] = s.puller_velocity[p.index()];
                    }
                }
            }
        }
    }

    fn check(&self) -> Result<(), StepError> {
        let (m, s) = (&self.model, &self.state);
        let time = s.time;
        let vmax = m.params.max_speed;
        let wmax = m.params.max_angular_speed;
        let speed_check = |entity: Entity, x: DVec2, v: DVec2| -> Result<(), StepError> {
            if !(x.is_finite() && v.is_finite()) {
                return Err(StepError::NonFinite { entity, time });
            }
            let speed = v.length();
            if speed > vmax {
                return Err(StepError::Exploded {
                    entity,
                    time,
                    speed,
                    limit: vmax,
                });
            }
            Ok(())
        };
        for i in 0..m.bodies.len() {
            let entity = Entity::Body(i);
            speed_check(entity, s.body_position[i], s.body_velocity[i])?;
            let (a, w) = (s.body_angle[i], s.body_angular_velocity[i]);
            if !(a.is_finite() && w.is_finite()) {
                return Err(StepError::NonFinite { entity, time });
            }
            if w.abs() > wmax {
                return Err(StepError::Exploded {
                    entity,
                    time,
                    speed: w.abs(),
                    limit: wmax,
                });
            }
        }
        for (ri, r) in m.ropes.iter().enumerate() {
            for node in 0..r.nodes() {
                let k = r.first + node;
                speed_check(
                    Entity::Particle { rope: ri, node },
                    s.particle_position[k],
                    s.particle_velocity[k],
                )?;
            }
        }
        for i in 0..m.pullers.len() {
            speed_check(
                Entity::Puller(i),
                s.puller_position[i],
                s.puller_velocity[i],
            )?;
        }
        Ok(())
    }
}
