//! Contacts: body–body and rope particle–body, each a non-penetration projection in the
//! position solve (XPBD, zero compliance) followed by a Coulomb friction solve on velocities.
//!
//! Friction is bounded by μ·λₙ/h, the normal impulse the projection just applied. Rope
//! particles that rest on a body (within a quarter of the rope's radius at the start of the
//! substep) instead stick or slide inside the chain solve, a sliding one at the capstan
//! bound of its own turn, which, node after node around the wrap, is the capstan law
//! T_high/T_low = e^(μφ): see `rope::solve_chain_velocities` (with
//! `SolverParams::rope_hold_resting` off, a friction force carried between substeps,
//! `rope::update_rope_friction`). Static
//! and kinetic friction share one coefficient for the rope (μ_rope) and for body pairs (the
//! geometric mean of the two bodies' coefficients).
//!
//! Polygon pairs (boxes) touch at up to two points per substep, clipped from the reference
//! and incident faces (as Box2D does), so that a box pressed flat against another cannot
//! see-saw about one point; pairs with a disk touch at parry's single closest point. Each
//! point is projected in turn.

use crate::model::{Model, RopeContact, RopeEnd, RopeModel};
use crate::state::State;
use crate::world::{
    body_kick, body_mobility, body_point_velocity, body_shift, perp, Rotations, Scratch,
};
use crate::DVec2;
use parry2d_f64::math::{Pose, Rotation};

/// A rope particle against a body, found in the position solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ParticleContact {
    particle: usize,
    pub body: usize,
    /// Contact point on the body, body frame, m.
    pub local: DVec2,
    /// Outward normal of the body at the contact, world frame.
    normal: DVec2,
    /// Normal positional impulse, kg·m (force × h²): the projection's plus the chain's.
    pub lambda: f64,
    /// Friction coefficient.
    mu: f64,
}

/// Two bodies in contact, found in the position solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BodyContact {
    a: usize,
    b: usize,
    /// Contact points, each in its own body's frame, m.
    local_a: DVec2,
    local_b: DVec2,
    /// Normal from a to b, world frame.
    normal: DVec2,
    /// Normal positional impulse, kg·m.
    lambda: f64,
    mu: f64,
    /// Friction impulse applied so far in this substep, N·s.
    friction: f64,
}

/// Projects overlapping bodies apart along the contact normal.
pub(crate) fn solve_body_contacts(model: &Model, state: &mut State, scratch: &mut Scratch) {
    scratch.body_contacts.clear();
    let nb = model.bodies.len();
    for i in 0..nb {
        for j in i + 1..nb {
            let (bi, bj) = (&model.bodies[i], &model.bodies[j]);
            if bi.is_fixed() && bj.is_fixed() {
                continue;
            }
            let (xi, xj) = (state.body_position[i], state.body_position[j]);
            let reach = bi.bounding_radius + bj.bounding_radius;
            if xi.distance_squared(xj) > reach * reach {
                continue;
            }
            let (ai, aj) = (state.body_angle[i], state.body_angle[j]);
            let pose = |b: usize, x: DVec2, a: f64| {
                let rot = scratch.rotations.of(b, a);
                Pose::from_parts(x, Rotation::from_cos_sin_unchecked(rot.x, rot.y))
            };
            let pose_i = pose(i, xi, ai);
            let pose_j = pose(j, xj, aj);
            let pos12 = pose_i.inv_mul(&pose_j);
            let Some(m) = scratch.narrowphase.manifold(
                &pos12,
                &scratch.colliders[i],
                &scratch.colliders[j],
                0.0,
            ) else {
                continue;
            };
            let n = scratch.rotations.of(i, ai).rotate(m.normal1);
            let mu = (bi.contact_friction * bj.contact_friction).sqrt();
            // Each point in turn, its separation measured again along the shared normal
            // after the points before it moved the bodies (Gauss–Seidel).
            // Friction acts once per pair, at the points' centre with their summed normal
            // impulse.
            let rot_i = scratch.rotations.of(i, state.body_angle[i]);
            let rot_j = scratch.rotations.of(j, state.body_angle[j]);
            let mut arms = [(DVec2::ZERO, DVec2::ZERO); 2];
            let mut gaps = [0.0; 2];
            for (k, &(p1, p2, _)) in m.points[..m.count].iter().enumerate() {
                let (oi, oj) = (rot_i.rotate(p1), rot_j.rotate(p2));
                arms[k] = (oi, oj);
                gaps[k] = n.dot((state.body_position[j] + oj) - (state.body_position[i] + oi));
            }
            // K[a][b]: how much point b's gap closes per unit impulse at point a.
            let k_ab = |a: usize, b: usize| {
                let (ia, ja) = arms[a];
                let (ib, jb) = arms[b];
                bi.inv_mass
                    + bi.inv_inertia * geom::cross(ia, n) * geom::cross(ib, n)
                    + bj.inv_mass
                    + bj.inv_inertia * geom::cross(ja, n) * geom::cross(jb, n)
            };
            // Both points at once (a 2 × 2 solve, as Box2D's block solver): projected one
            // after the other, the second undoes part of the first and leaves the pair turned
            // a little each substep, which friction then turns into a creep along the face.
            let mut lambdas = [0.0; 2];
            let mut solved = false;
            if m.count == 2 && gaps[0] < 0.0 && gaps[1] < 0.0 {
                let (k11, k12, k22) = (k_ab(0, 0), k_ab(0, 1), k_ab(1, 1));
                let det = k11 * k22 - k12 * k12;
                if det > 1e-12 * k11 * k22 {
                    let l0 = (-gaps[0] * k22 + gaps[1] * k12) / det;
                    let l1 = (-gaps[1] * k11 + gaps[0] * k12) / det;
                    if l0 >= 0.0 && l1 >= 0.0 {
                        lambdas = [l0, l1];
                        solved = true;
                    }
                }
            }
            if !solved {
                // One point: the deepest (the other then clears, or is met next substep).
                let deepest = if m.count == 2 && gaps[1] < gaps[0] {
                    1
                } else {
                    0
                };
                let w = k_ab(deepest, deepest);
                if gaps[deepest] < 0.0 && w > 0.0 {
                    lambdas[deepest] = -gaps[deepest] / w;
                }
            }
            let mut sum = (DVec2::ZERO, DVec2::ZERO, 0.0, 0.0);
            for (k, &(p1, p2, _)) in m.points[..m.count].iter().enumerate() {
                let lambda = lambdas[k];
                if lambda <= 0.0 {
                    continue;
                }
                let (oi, oj) = arms[k];
                body_shift(model, state, i, -n * lambda, oi);
                body_shift(model, state, j, n * lambda, oj);
                sum = (sum.0 + p1, sum.1 + p2, sum.2 + lambda, sum.3 + 1.0);
            }
            if sum.3 == 0.0 {
                continue;
            }
            if scratch.body_contacts.len() < scratch.contact_limits[1] {
                scratch.body_contacts.push(BodyContact {
                    a: i,
                    b: j,
                    local_a: sum.0 / sum.3,
                    local_b: sum.1 / sum.3,
                    normal: n,
                    lambda: sum.2,
                    mu,
                    friction: 0.0,
                });
            } else {
                scratch.dropped_contacts += 1;
            }
        }
    }
}

/// How deep inside a [`RopeContact::WhenTaut`] body a rope particle counts as lying under
/// it rather than touching it, m.
const UNDER_DEPTH: f64 = 0.02;

/// A particle closer than this fraction of the rope radius to a body rests on it.
const REST_MARGIN: f64 = 0.25;

/// Particles per chunk of the rope-contact pass's broadphase.
const CHUNK: usize = 8;

/// How much nearer than its reach a body must be to a chunk's bounding circle to be tested
/// against the chunk's particles, m: the chunk stops culling once its projections have
/// moved particles and bodies this far.
const CULL_SLACK: f64 = 0.05;

/// Rope particle–body contacts (the particle is a disk of the rope's radius), after the
/// positions are predicted: projects particles out of the bodies they overlap, and marks
/// every particle touching or within `REST_MARGIN`·radius of a body as resting on it (for
/// this substep's friction update and the next substep's chain solve; one query serves
/// both, where a separate pass before the chain solve cost a fifth of the step).
///
/// The particles go in chunks of [`CHUNK`], and a body out of reach of a chunk's bounding
/// circle by more than [`CULL_SLACK`] is not tested against its particles: the per-pair
/// distance test, whose outcome the CPU could not predict, was most of this pass. The cull
/// is exact: a culled pair is one the per-pair test would have rejected, as long as the
/// chunk's projections have moved particles and bodies by less than the slack in all, and
/// from then on the chunk tests every pair.
pub(crate) fn solve_particle_contacts(model: &Model, state: &mut State, scratch: &mut Scratch) {
    for (ri, r) in model.ropes.iter().enumerate() {
        for i in r.first..r.first + r.nodes() {
            scratch.chain.rest_normal[i] = DVec2::ZERO;
        }
        let n = r.segments;
        let rope = RopePass {
            r,
            margin: REST_MARGIN * r.radius,
            s0: scratch.segment_first[ri],
            tied: [r.start, r.end].map(|end| match end {
                RopeEnd::Body { body, .. } => Some(body.index()),
                _ => None,
            }),
        };
        for chunk_start in (0..=n).step_by(CHUNK) {
            let chunk = chunk_start..(chunk_start + CHUNK).min(n + 1);
            let pos = &state.particle_position[r.first + chunk.start..r.first + chunk.end];
            let (lo, hi) = pos.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            );
            let centre = (lo + hi) * 0.5;
            let spread = (hi - lo).length() * 0.5;
            scratch.near_list.clear();
            for &b in &scratch.rope_bodies {
                let reach =
                    model.bodies[b].bounding_radius + r.radius + rope.margin + spread + CULL_SLACK;
                let near = !scratch.cull_rope_contacts
                    || centre.distance_squared(state.body_position[b]) <= reach * reach;
                scratch.near_bodies[b] = near;
                if near {
                    scratch.near_list.push(b);
                }
            }
            // How far the chunk's projections have moved particles and bodies so far, m.
            let mut moved = 0.0;
            for k in chunk {
                let i = r.first + k;
                if model.particle_inv_mass[i] == 0.0 {
                    continue;
                }
                // A culled body the particle lay under forgets it, as the per-pair test
                // does when the particle is out of its reach (no other body's test reads
                // whether it was that one).
                let under = scratch.chain.under_body[i];
                let forgot = under != usize::MAX
                    && moved < CULL_SLACK
                    && !scratch.near_bodies[under]
                    && !rope.tie_skips(k, under);
                if forgot {
                    scratch.chain.under_body[i] = usize::MAX;
                }
                // The near bodies, in order, while the cull holds; once it no longer does,
                // every body after the one that moved things past the slack.
                let mut exact_from = (moved >= CULL_SLACK).then_some(0);
                if exact_from.is_none() {
                    for j in 0..scratch.near_list.len() {
                        let b = scratch.near_list[j];
                        rope.particle_body(model, state, scratch, k, b, &mut moved);
                        if moved >= CULL_SLACK {
                            exact_from = Some(b + 1);
                            break;
                        }
                    }
                }
                let Some(from) = exact_from else { continue };
                if forgot && under >= from && scratch.chain.under_body[i] == usize::MAX {
                    scratch.chain.under_body[i] = under;
                }
                for j in 0..scratch.rope_bodies.len() {
                    let b = scratch.rope_bodies[j];
                    if b >= from {
                        rope.particle_body(model, state, scratch, k, b, &mut moved);
                    }
                }
            }
        }
    }
}

/// Finds the corners rope `ri`'s segments wrap in this substep's chain solve (the
/// *segments* rope contact, `SolverParams::rope_segment_contact`): for each segment, the
/// deepest body corner inside its capsule ([`RopePass::segment_corner`]), kept in the
/// chain's buffers (`rope::ChainScratch::corner_*`). Positions as the substep starts.
pub(crate) fn find_segment_contacts(
    model: &Model,
    state: &State,
    scratch: &mut Scratch,
    ri: usize,
) {
    let r = &model.ropes[ri];
    let rope = RopePass {
        r,
        margin: r.radius,
        s0: scratch.segment_first[ri],
        tied: [r.start, r.end].map(|end| match end {
            RopeEnd::Body { body, .. } => Some(body.index()),
            _ => None,
        }),
    };
    for k in 0..r.segments {
        scratch.chain.corner_body[rope.s0 + k] = usize::MAX;
        for j in 0..scratch.rope_bodies.len() {
            let b = scratch.rope_bodies[j];
            rope.segment_corner(model, state, scratch, k, b);
        }
    }
}

/// Marks the particles either side of every segment–corner contact of this substep's chain
/// solve as resting on the body there (those not resting on a body already), so that the
/// rope's turn at them carries friction. After [`solve_particle_contacts`], which clears and
/// sets the particles' own.
pub(crate) fn mark_segment_rest(model: &Model, scratch: &mut Scratch) {
    for (ri, r) in model.ropes.iter().enumerate() {
        let s0 = scratch.segment_first[ri];
        let ch = &mut scratch.chain;
        for k in 0..r.segments {
            let b = ch.corner_body[s0 + k];
            if b == usize::MAX || ch.corner_turn[s0 + k] == 0.0 {
                continue;
            }
            for i in [r.first + k, r.first + k + 1] {
                if model.particle_inv_mass[i] > 0.0 && ch.rest_normal[i] == DVec2::ZERO {
                    ch.rest_normal[i] = ch.corner_normal[s0 + k];
                    ch.rest_body[i] = b;
                    ch.rest_local[i] = ch.corner_local[s0 + k];
                }
            }
        }
    }
}

/// One rope's constants in [`solve_particle_contacts`].
struct RopePass<'a> {
    r: &'a RopeModel,
    /// Distance within which a particle rests on a body, m.
    margin: f64,
    /// The rope's first segment in the flat segment arrays.
    s0: usize,
    /// The bodies the rope's start and end are tied to.
    tied: [Option<usize>; 2],
}

impl RopePass<'_> {
    /// Whether node `k` does not collide with body `b`: particles next to a node tied to a
    /// body do not (more of them for a tie inside it: `RopeModel::tie_clearance`).
    #[inline(always)]
    fn tie_skips(&self, k: usize, b: usize) -> bool {
        let [clear_start, clear_end] = self.r.tie_clearance;
        (k <= clear_start && self.tied[0] == Some(b))
            || (k + clear_end >= self.r.segments && self.tied[1] == Some(b))
    }

    /// The contact of node `k` with body `b`: projection out of it, resting on it, lying
    /// under it. Adds to `moved` how far the projection moved the particle and the body, m.
    #[inline(always)]
    fn particle_body(
        &self,
        model: &Model,
        state: &mut State,
        scratch: &mut Scratch,
        k: usize,
        b: usize,
        moved: &mut f64,
    ) {
        if self.tie_skips(k, b) {
            return;
        }
        let (r, n, s0, margin) = (self.r, self.r.segments, self.s0, self.margin);
        let i = r.first + k;
        let bm = &model.bodies[b];
        let xb = state.body_position[b];
        let p = state.particle_position[i];
        let reach = bm.bounding_radius + r.radius + margin;
        if p.distance_squared(xb) > reach * reach {
            if scratch.chain.under_body[i] == b {
                scratch.chain.under_body[i] = usize::MAX;
            }
            return;
        }
        let rot = scratch.rotations.of(b, state.body_angle[b]);
        let local = DVec2::new(rot.x, -rot.y).rotate(p - xb);
        let Some(c) =
            scratch
                .narrowphase
                .rope_contact(&scratch.rope_colliders[b], local, r.radius + margin)
        else {
            if scratch.chain.under_body[i] == b {
                scratch.chain.under_body[i] = usize::MAX;
            }
            return;
        };
        let dist = c.dist + margin;
        if dist >= margin {
            if scratch.chain.under_body[i] == b {
                scratch.chain.under_body[i] = usize::MAX;
            }
            return;
        }
        if bm.rope_contact == RopeContact::WhenTaut {
            // Tension on either side of the particle in the last substep, N.
            let tension = &scratch.chain.tension_prev;
            let taut = (k > 0 && tension[s0 + k - 1] >= RopeContact::TAUT_TENSION)
                || (k < n && tension[s0 + k] >= RopeContact::TAUT_TENSION);
            // A rope that was under a robot when it went taut stays under it until it is
            // clear of the outline (projecting it out across the body would fling it).
            if !taut && dist < 0.0 {
                scratch.chain.under_body[i] = b;
            }
            if !taut || scratch.chain.under_body[i] == b || dist < -UNDER_DEPTH {
                if dist > 0.0 && scratch.chain.under_body[i] == b {
                    scratch.chain.under_body[i] = usize::MAX;
                }
                return;
            }
        }
        let nrm = rot.rotate(c.normal1);
        let off = rot.rotate(c.point1);
        let ch = &mut scratch.chain;
        if ch.rest_normal[i] == DVec2::ZERO {
            ch.rest_normal[i] = nrm;
            ch.rest_body[i] = b;
            ch.rest_local[i] = c.point1;
        }
        if dist >= 0.0 {
            return;
        }
        // The particle moves with the stabilised mass the chain moved it with (see `rope`):
        // with its true mass it would hand the body only m/m̃ of the chain's push (a box
        // towed by a rope looped round it got 80 % of 2T, measured).
        let wp = ch.particle_w(i);
        let w = wp + body_mobility(bm, off, nrm);
        let lambda = -dist / w;
        state.particle_position[i] += nrm * (lambda * wp);
        *moved += lambda * (wp + bm.inv_mass);
        if !bm.is_fixed() {
            body_shift(model, state, b, -nrm * lambda, off);
        }
        if scratch.particle_contacts.len() < scratch.contact_limits[0] {
            scratch.particle_contacts.push(ParticleContact {
                particle: i,
                body: b,
                local: c.point1,
                normal: nrm,
                lambda,
                mu: bm.rope_friction.unwrap_or(r.body_friction),
            });
        } else {
            scratch.dropped_contacts += 1;
        }
    }
}

impl RopePass<'_> {
    /// The contact of segment `k` (nodes `k`, `k + 1`) with the corners of body `b`
    /// (`SolverParams::rope_segment_contact`): the segment is a capsule of the rope's
    /// radius, a corner a disk (`Scratch::rope_corners`). Where the closest point of the
    /// segment to a corner lies strictly inside the segment (an end is the particle's own
    /// contact) and the capsule holds the corner, the segment wraps it in the chain solve
    /// if it is the segment's deepest corner so far: kept are the body, the normal from the
    /// corner to the segment (world frame; the side the rope wraps), the corner's centre
    /// (body frame, m), the radius the rope's centreline wraps it at (the corner's plus
    /// the rope's, m) and the separation (m, negative).
    #[inline(always)]
    fn segment_corner(
        &self,
        model: &Model,
        state: &State,
        scratch: &mut Scratch,
        k: usize,
        b: usize,
    ) {
        if self.tie_skips(k, b) || self.tie_skips(k + 1, b) {
            return;
        }
        let (r, margin) = (self.r, self.margin);
        let (ia, ib) = (r.first + k, r.first + k + 1);
        let bm = &model.bodies[b];
        let xb = state.body_position[b];
        let (pa, pb) = (state.particle_position[ia], state.particle_position[ib]);
        let (lo, hi, rho) = scratch.rope_corner_span[b];
        let reach = bm.bounding_radius + 0.5 * r.segment_length + r.radius + margin;
        let reach = reach + 0.5 * (pa.distance(pb) - r.segment_length).max(0.0);
        if (0.5 * (pa + pb)).distance_squared(xb) > reach * reach {
            return;
        }
        let ch = &scratch.chain;
        if bm.rope_contact == RopeContact::WhenTaut {
            let taut = ch.tension_prev[self.s0 + k] >= RopeContact::TAUT_TENSION;
            if !taut || ch.under_body[ia] == b || ch.under_body[ib] == b {
                return;
            }
        }
        let rot = scratch.rotations.of(b, state.body_angle[b]);
        let to_local = |p: DVec2| DVec2::new(rot.x, -rot.y).rotate(p - xb);
        let (la, lb) = (to_local(pa), to_local(pb));
        let d = lb - la;
        let len2 = d.length_squared();
        if len2 < 1e-24 {
            return;
        }
        let reach = r.radius + rho;
        let row = self.s0 + k;
        for &(v, outward) in &scratch.rope_corners[lo..hi] {
            let t = (v - la).dot(d) / len2;
            if !(1e-9..=1.0 - 1e-9).contains(&t) {
                continue;
            }
            let q = la + d * t;
            let diff = q - v;
            let dist = diff.length();
            // The normal from the corner to the segment, flipped when the segment cuts
            // the corner (its point nearest the corner lies inside the body; the corner
            // then lies beyond it).
            let (mut nrm, mut gap) = if dist > 1e-12 {
                (diff / dist, dist)
            } else {
                (perp(d).normalize(), 0.0)
            };
            if outward != DVec2::ZERO && nrm.dot(outward) < 0.0 {
                // The segment cuts this corner only if the corner and the body's centre
                // lie either side of its line.
                let cut = geom::cross(d, v - la) * geom::cross(d, -la) < 0.0;
                if !cut || !scratch.rope_colliders[b].0.contains_local(q) {
                    continue;
                }
                nrm = -nrm;
                gap = -gap;
            }
            let sep = gap - reach;
            let ch = &scratch.chain;
            if sep >= 0.0 || (ch.corner_body[row] != usize::MAX && sep >= ch.corner_sep[row]) {
                continue;
            }
            let ch = &mut scratch.chain;
            ch.corner_body[row] = b;
            ch.corner_normal[row] = rot.rotate(nrm);
            ch.corner_local[row] = v;
            ch.corner_radius[row] = reach;
            ch.corner_sep[row] = sep;
        }
    }
}

/// Coulomb friction on every contact found in this substep, on velocities (positions follow
/// the velocity change × h). Static and kinetic in one: the tangential impulse that would
/// stop the relative sliding, clamped to μ·λₙ/h.
pub(crate) fn solve_contact_friction(
    model: &Model,
    state: &mut State,
    scratch: &mut Scratch,
    h: f64,
) {
    solve_body_friction(
        model,
        state,
        &mut scratch.body_contacts,
        &scratch.rotations,
        h,
    );
    solve_particle_friction(model, state, scratch, h);
}

/// Coulomb friction of the body pairs, one more pass: each contact's friction impulse
/// accumulates over the passes of a substep and its total stays within μ·λₙ/h.
pub(crate) fn solve_body_friction(
    model: &Model,
    state: &mut State,
    contacts: &mut [BodyContact],
    rotations: &Rotations,
    h: f64,
) {
    let inv_h = 1.0 / h;
    for c in contacts {
        let (a, b) = (c.a, c.b);
        let oa = rotations.of(a, state.body_angle[a]).rotate(c.local_a);
        let ob = rotations.of(b, state.body_angle[b]).rotate(c.local_b);
        let t = perp(c.normal);
        let vrel = body_point_velocity(state, b, ob) - body_point_velocity(state, a, oa);
        let vt = vrel.dot(t);
        let w = body_mobility(&model.bodies[a], oa, t) + body_mobility(&model.bodies[b], ob, t);
        if w <= 0.0 {
            continue;
        }
        let limit = c.mu * c.lambda * inv_h;
        let total = (c.friction - vt / w).clamp(-limit, limit);
        let j = total - c.friction;
        c.friction = total;
        body_kick(model, state, b, t * j, ob, h);
        body_kick(model, state, a, -t * j, oa, h);
    }
}

/// Coulomb friction of rope particles on bodies, one pass, as for body pairs. Particles resting on a body since the start
/// of the substep are left to the chain solve's stick and slip (or, with
/// `SolverParams::rope_hold_resting` off, to `rope::update_rope_friction`).
fn solve_particle_friction(model: &Model, state: &mut State, scratch: &Scratch, h: f64) {
    let inv_h = 1.0 / h;
    for c in &scratch.particle_contacts {
        let (i, b) = (c.particle, c.body);
        if scratch.chain.rest_normal[i] != DVec2::ZERO {
            continue;
        }
        let bm = &model.bodies[b];
        let off = scratch.rotations.of(b, state.body_angle[b]).rotate(c.local);
        let t = perp(c.normal);
        let vrel = state.particle_velocity[i] - body_point_velocity(state, b, off);
        let vt = vrel.dot(t);
        let wp = scratch.chain.particle_w(i);
        let w = wp + body_mobility(bm, off, t);
        let limit = c.mu * c.lambda * inv_h;
        let j = (-vt / w).clamp(-limit, limit);
        let dv = t * (j * wp);
        state.particle_velocity[i] += dv;
        state.particle_position[i] += dv * h;
        if !bm.is_fixed() {
            body_kick(model, state, b, -t * j, off, h);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::RopeContact;
    use crate::{BodyDef, DVec2, Drive, PullerDef, RopeDef, RopeEnd, World, WorldBuilder};

    /// Two boxes, four pebbles and a robot-like disk (rope contact only when taut) in a U of
    /// rope that two pullers draw in +y: the rope goes taut under the disk and round the
    /// boxes, and sweeps the pebbles along.
    fn loop_with_robot() -> World {
        let mut b = WorldBuilder::new();
        for x in [-0.35, 0.35] {
            b.add_body(BodyDef::rectangle(
                0.5,
                0.4,
                5.0,
                DVec2::new(x, 0.0),
                0.3 * x,
            ));
        }
        // Pebbles on the strands, smaller than a chunk: for them the chunk's own size
        // decides whether it is in reach.
        for (x, y) in [(-0.76, 1.0), (0.74, 1.0), (0.0, -0.43), (0.5, -0.37)] {
            b.add_body(BodyDef::disk(0.03, 0.5, DVec2::new(x, y)));
        }
        let mut robot = BodyDef::disk(0.17, 20.0, DVec2::new(-0.9, 0.1));
        robot.rope_contact = RopeContact::WhenTaut;
        b.add_body(robot);
        let drive = Drive::Velocity {
            target: DVec2::new(0.0, 0.2),
            max_force: DVec2::splat(40.0),
        };
        let pa = b.add_puller(PullerDef::new(DVec2::new(-0.5, 1.8), drive));
        let pb = b.add_puller(PullerDef::new(DVec2::new(0.5, 1.8), drive));
        let path = [
            (-0.5, 1.8),
            (-0.9, 0.4),
            (-0.9, -0.4),
            (0.9, -0.4),
            (0.9, 0.4),
            (0.5, 1.8),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        b.add_rope(
            RopeDef::new(path.to_vec(), 110).with_ends(RopeEnd::Puller(pa), RopeEnd::Puller(pb)),
        );
        b.build().unwrap()
    }

    /// Both worlds step 300 times, then must agree bit for bit.
    fn assert_same_after_steps(mut a: World, mut b: World) {
        for _ in 0..300 {
            a.step().unwrap();
            b.step().unwrap();
        }
        let (a, b) = (a.state(), b.state());
        assert!(
            a.body_position[0].distance(DVec2::new(-0.35, 0.0)) > 1e-3,
            "the boxes moved"
        );
        assert!(
            a.segment_tension.iter().any(|&t| t > 10.0),
            "the rope is taut"
        );
        assert_eq!(a.particle_position, b.particle_position);
        assert_eq!(a.body_position, b.body_position);
        assert_eq!(a.body_angle, b.body_angle);
        assert_eq!(a.segment_tension, b.segment_tension);
    }

    #[test]
    fn a_cloned_world_steps_as_its_original() {
        let w = loop_with_robot();
        assert_same_after_steps(w.clone(), w);
    }

    #[test]
    fn the_chunk_cull_changes_no_bit_of_the_rope_contacts() {
        let mut exact = loop_with_robot();
        exact.scratch.cull_rope_contacts = false;
        assert_same_after_steps(loop_with_robot(), exact);
    }
}
