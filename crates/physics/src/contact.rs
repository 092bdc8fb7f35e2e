//! Contacts: body–body and rope particle–body, each a non-penetration projection in the
//! position solve (XPBD, zero compliance) followed by a Coulomb friction solve on velocities.
//!
//! Friction is bounded by μ·λₙ/h, the normal impulse the projection just applied. Rope
//! particles that rest on a body (within a quarter of the rope's radius at the start of the
//! substep) instead carry a friction force that the chain solve sees, bounded by μ times the
//! chain's own push into the body (≈ T·Δφ per particle), which, node after node around the
//! wrap, is the capstan law T_high/T_low = e^(μφ): see `rope::update_rope_friction`. Static
//! and kinetic friction share one coefficient for the rope (μ_rope) and for body pairs (the
//! geometric mean of the two bodies' coefficients).
//!
//! Polygon pairs (boxes) touch at up to two points per substep, clipped from the reference
//! and incident faces (as Box2D does), so that a box pressed flat against another cannot
//! see-saw about one point; pairs with a disk touch at parry's single closest point. Each
//! point is projected in turn.

use crate::model::{Model, RopeContact, RopeEnd};
use crate::state::State;
use crate::world::{body_kick, body_mobility, body_point_velocity, body_shift, perp, Scratch};
use crate::DVec2;
use parry2d_f64::math::Pose;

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
            let pose_i = Pose::new(xi, ai);
            let pose_j = Pose::new(xj, aj);
            let pos12 = pose_i.inv_mul(&pose_j);
            let Some(m) = scratch.narrowphase.manifold(
                &pos12,
                &scratch.colliders[i],
                &scratch.colliders[j],
                0.0,
            ) else {
                continue;
            };
            let n = DVec2::from_angle(ai).rotate(m.normal1);
            let mu = (bi.contact_friction * bj.contact_friction).sqrt();
            // Each point in turn, its separation measured again along the shared normal
            // after the points before it moved the bodies (Gauss–Seidel).
            // Friction acts once per pair, at the points' centre with their summed normal
            // impulse.
            let rot_i = DVec2::from_angle(state.body_angle[i]);
            let rot_j = DVec2::from_angle(state.body_angle[j]);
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
            if scratch.body_contacts.len() < scratch.body_contacts.capacity() {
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

/// Rope particle–body contacts (the particle is a disk of the rope's radius), after the
/// positions are predicted: projects particles out of the bodies they overlap, and marks
/// every particle touching or within `REST_MARGIN`·radius of a body as resting on it (for
/// this substep's friction update and the next substep's chain solve; one query serves
/// both, where a separate pass before the chain solve cost a fifth of the step).
pub(crate) fn solve_particle_contacts(model: &Model, state: &mut State, scratch: &mut Scratch) {
    for (ri, r) in model.ropes.iter().enumerate() {
        for i in r.first..r.first + r.nodes() {
            scratch.chain.rest_normal[i] = DVec2::ZERO;
        }
        let margin = REST_MARGIN * r.radius;
        let n = r.segments;
        // Particles next to a node tied to a body do not collide with that body (more of
        // them for a tie inside it: `RopeModel::tie_clearance`).
        let [clear_start, clear_end] = r.tie_clearance;
        let tied_start = match r.start {
            RopeEnd::Body { body, .. } => Some(body),
            _ => None,
        };
        let tied_end = match r.end {
            RopeEnd::Body { body, .. } => Some(body),
            _ => None,
        };
        for k in 0..=n {
            let i = r.first + k;
            if model.particle_inv_mass[i] == 0.0 {
                continue;
            }
            // The particle moves with the stabilised mass the chain moved it with (see
            // `rope`): with its true mass it would hand the body only m/m̃ of the chain's
            // push (a box towed by a rope looped round it got 80 % of 2T, measured).
            let wp = scratch.chain.particle_w(i);
            // Tension on either side of the particle in the last substep, N.
            let s0 = scratch.segment_first[ri];
            let taut = (k > 0
                && scratch.chain.tension_prev[s0 + k - 1] >= RopeContact::TAUT_TENSION)
                || (k < n && scratch.chain.tension_prev[s0 + k] >= RopeContact::TAUT_TENSION);
            for (b, bm) in model.bodies.iter().enumerate() {
                let touches = match bm.rope_contact {
                    RopeContact::Never => false,
                    RopeContact::Always => true,
                    // A slack particle is still tested, to know whether it lies under.
                    RopeContact::WhenTaut => true,
                };
                if !touches
                    || (k <= clear_start && tied_start == Some(b))
                    || (k + clear_end >= n && tied_end == Some(b))
                {
                    continue;
                }
                let xb = state.body_position[b];
                let p = state.particle_position[i];
                let reach = bm.bounding_radius + r.radius + margin;
                if p.distance_squared(xb) > reach * reach {
                    if scratch.chain.under_body[i] == b {
                        scratch.chain.under_body[i] = usize::MAX;
                    }
                    continue;
                }
                let rot = DVec2::from_angle(state.body_angle[b]);
                let local = DVec2::new(rot.x, -rot.y).rotate(p - xb);
                let Some(c) = scratch.narrowphase.rope_contact(
                    &scratch.rope_colliders[b],
                    local,
                    r.radius + margin,
                ) else {
                    if scratch.chain.under_body[i] == b {
                        scratch.chain.under_body[i] = usize::MAX;
                    }
                    continue;
                };
                let dist = c.dist + margin;
                if dist >= margin {
                    if scratch.chain.under_body[i] == b {
                        scratch.chain.under_body[i] = usize::MAX;
                    }
                    continue;
                }
                if bm.rope_contact == RopeContact::WhenTaut {
                    // A rope that was under a robot when it went taut stays under it until it
                    // is clear of the outline (projecting it out across the body would fling
                    // it).
                    if !taut && dist < 0.0 {
                        scratch.chain.under_body[i] = b;
                    }
                    if !taut || scratch.chain.under_body[i] == b || dist < -UNDER_DEPTH {
                        if dist > 0.0 && scratch.chain.under_body[i] == b {
                            scratch.chain.under_body[i] = usize::MAX;
                        }
                        continue;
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
                    continue;
                }
                let w = wp + body_mobility(bm, off, nrm);
                let lambda = -dist / w;
                state.particle_position[i] += nrm * (lambda * wp);
                if !bm.is_fixed() {
                    body_shift(model, state, b, -nrm * lambda, off);
                }
                if scratch.particle_contacts.len() < scratch.particle_contacts.capacity() {
                    scratch.particle_contacts.push(ParticleContact {
                        particle: i,
                        body: b,
                        local: c.point1,
                        normal: nrm,
                        lambda,
                        mu: r.body_friction,
                    });
                } else {
                    scratch.dropped_contacts += 1;
                }
            }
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
    solve_body_friction(model, state, &mut scratch.body_contacts, h);
    solve_particle_friction(model, state, scratch, h);
}

/// Coulomb friction of the body pairs, one more pass: each contact's friction impulse
/// accumulates over the passes of a substep and its total stays within μ·λₙ/h.
pub(crate) fn solve_body_friction(
    model: &Model,
    state: &mut State,
    contacts: &mut [BodyContact],
    h: f64,
) {
    let inv_h = 1.0 / h;
    for c in contacts {
        let (a, b) = (c.a, c.b);
        let oa = DVec2::from_angle(state.body_angle[a]).rotate(c.local_a);
        let ob = DVec2::from_angle(state.body_angle[b]).rotate(c.local_b);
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
/// of the substep are left to `rope::update_rope_friction`.
fn solve_particle_friction(model: &Model, state: &mut State, scratch: &Scratch, h: f64) {
    let inv_h = 1.0 / h;
    for c in &scratch.particle_contacts {
        let (i, b) = (c.particle, c.body);
        if scratch.chain.rest_normal[i] != DVec2::ZERO {
            continue;
        }
        let bm = &model.bodies[b];
        let off = DVec2::from_angle(state.body_angle[b]).rotate(c.local);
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
