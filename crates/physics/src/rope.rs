//! The rope: a chain of particles joined by distance constraints, solved *directly*.
//!
//! Each substep, before positions are predicted, one Thomas solve per rope finds the
//! impulses λ (N·s) of all its taut segments at once:
//!
//! ```text
//! (J M̃⁻¹ Jᵀ + β·α/h²) λ = −J v − β·C/h        (β = h/(h + τ), α = L/EA)
//! ```
//!
//! Along a chain J M̃⁻¹ Jᵀ is tridiagonal: row k couples to rows k ± 1 through the shared
//! particle, with off-diagonal −wₖ₊₁ (dₖ · dₖ₊₁). The end nodes may be a body point (inverse
//! effective mass 1/m + (r × d)²/I), a puller (1/M) or a fixed anchor (0), so the mass
//! ratio enters the matrix, not the iteration count. M̃ is the particle mass plus at least a
//! lumped geometric stiffness h²·(T₋ + T₊)/L, which keeps the tension's transverse pull
//! stable, smoothed along the rope (see `set_chain_masses`).
//! Slack segments (shorter than their rest length) are left out: a rope does not push.
//! The softness β·α/h² with the bias β·C/h is Catto's soft constraint for the spring EA/L
//! with the damper τ·EA/L, τ the rope's damping time (`SolverParams::rope_damping_time`):
//! a Kelvin–Voigt rope, T = EA·(ε + τ·dε/dt), the same material at every substep h. At
//! rest α̃·λ = −β·C/h, so the stretch is the elastic C = α·T. Impulses from outside the chain on a
//! particle (its friction on bodies and on the floor) move it with the same stabilised mass.
//! A particle resting on a body is held in the solve along the rope's normal there, and
//! sticks to the body (a fixed node) or slides at its capstan bound; up to four solves a
//! substep settle which (`begin_stick_slip`, `update_stick_slip`).
//! After positions are predicted one nonlinear Gauss–Seidel sweep removes the remaining
//! stretch beyond the elastic T/EA. Tension of segment k is −λₖ/h.
//!
//! The one coupling left out: when both ends are tied to the *same* body the system is
//! cyclic (corner entries through that body); the solver drops those two entries.

use crate::model::{Model, RopeEnd, RopeModel};
use crate::state::State;
use crate::world::{
    body_impulse, body_mobility, body_point_velocity, body_shift, perp, Rotations, Scratch,
};
use crate::DVec2;

/// Per-segment buffers of the chain solve (flat over all ropes).
#[derive(Debug, Clone)]
pub(crate) struct ChainScratch {
    /// Unit direction of each segment at the start of the pass.
    dir: Vec<DVec2>,
    /// Diagonal of J M⁻¹ Jᵀ + α̃.
    diag: Vec<f64>,
    /// Modified super-diagonal (Thomas c′).
    cp: Vec<f64>,
    /// Modified right-hand side, then the solution Δλ.
    dp: Vec<f64>,
    /// λ accumulated over this substep's passes, kg·m.
    lambda: Vec<f64>,
    /// Whether each row takes part in this pass (a rope pulls, it does not push).
    active: Vec<bool>,
    /// Each active row's position bias β·(ℓ − L)/h from the substep's first solve, m/s
    /// (the later passes of the stick–slip solve reuse it; positions do not change).
    bias: Vec<f64>,
    /// Tension of each segment in the previous substep, N (for the geometric stiffness).
    pub tension_prev: Vec<f64>,
    /// Inverse of each particle's stabilised mass in the chain solve, 1/kg (flat over
    /// particles); see [`ChainScratch::particle_w`].
    node_w: Vec<f64>,
    /// Per particle: the chain's positional impulse on it in this pass, kg·m.
    impulse: Vec<DVec2>,
    /// Per particle: the outward normal of the body it rests on, along which the chain
    /// solve holds it (zero if it moves freely); see [`solve_chain_velocities`].
    held: Vec<DVec2>,
    /// Per particle (`rope_hold_resting`): whether it sticks to the body it rests on in
    /// this substep's solve (kept from substep to substep as the contact's state).
    stuck: Vec<bool>,
    /// Per particle (`rope_hold_resting`): the friction impulse of a held particle that
    /// slides, along the body's tangent perp(normal), N·s (zero when stuck or free).
    slide: Vec<f64>,
    /// Per particle (`rope_hold_resting`): whether it has changed between sticking and
    /// sliding in this substep's passes (each may change once, so the passes cannot cycle).
    flipped: Vec<bool>,
    /// Per particle (`rope_hold_resting`): whether the last stick–slip update changed it
    /// (its mobility in the solve or its velocity), so that the stretch of chain it is on
    /// must be solved again.
    dirty: Vec<bool>,
    /// Per particle (`rope_hold_resting`): its [`capstan_factor`] (dimensionless) from this
    /// substep's directions, set after the first solve (the later passes do not move the
    /// particles).
    capstan: Vec<f64>,
    /// Per particle (`rope_hold_resting`): the friction coefficient `capstan` was computed
    /// for in the last substep, NaN if it was not held then. The directions do not change
    /// between that substep's solve and the next substep's start, so there the factor is
    /// reused rather than computed again (its atan2, tanh and cos were about 8 % of a trial).
    capstan_mu: Vec<f64>,
    /// The particles of the rope being solved that are held in this substep
    /// (`rope_hold_resting`), in order along it: the stick–slip passes visit only these.
    held_list: Vec<usize>,
    /// Per particle: the outward normal of the body it rested on (within a quarter of the
    /// rope's radius of it) after the last contact projection, zero if none; see
    /// [`update_rope_friction`].
    pub rest_normal: Vec<DVec2>,
    /// Per particle: the body it rests on, and the contact point in the body's frame, m.
    pub rest_body: Vec<usize>,
    pub rest_local: Vec<DVec2>,
    /// Per particle: the [`crate::RopeContact::WhenTaut`] body it lies under (it was
    /// inside that body's outline while slack), `usize::MAX` if none. It stays under until
    /// it is clear of the outline, so a strand that tautens under a robot is not snapped
    /// out across the body.
    pub under_body: Vec<usize>,
    /// Per segment: the body whose corner it wraps in this substep's chain solve
    /// (`SolverParams::rope_segment_contact`), `usize::MAX` if none; see
    /// `contact::find_segment_contacts`.
    pub corner_body: Vec<usize>,
    /// Per segment: the outward normal at the corner it wraps, world frame.
    pub corner_normal: Vec<DVec2>,
    /// Per segment: the centre of the corner it wraps, body frame, m.
    pub corner_local: Vec<DVec2>,
    /// Per segment: the radius of the circle the rope's centreline wraps at that corner
    /// (the corner's radius plus the rope's), m.
    pub corner_radius: Vec<f64>,
    /// Per segment: the straight segment's separation from the corner as the substep
    /// starts, m (negative: the corner is inside the rope, and the segment wraps it).
    pub corner_sep: Vec<f64>,
    /// Per segment: the turn the rope takes at the corner it wraps, rad (0 if none).
    pub corner_turn: Vec<f64>,
    /// Per segment: its direction at its end node k + 1 (`dir` is the one at node k; they
    /// differ where the segment wraps a corner).
    dir_b: Vec<DVec2>,
}

impl ChainScratch {
    pub fn new(segments: usize, particles: usize) -> Self {
        Self {
            active: vec![false; segments],
            bias: vec![0.0; segments],
            tension_prev: vec![0.0; segments],
            node_w: vec![0.0; particles],
            impulse: vec![DVec2::ZERO; particles],
            held: vec![DVec2::ZERO; particles],
            stuck: vec![false; particles],
            slide: vec![0.0; particles],
            flipped: vec![false; particles],
            dirty: vec![false; particles],
            capstan: vec![0.0; particles],
            capstan_mu: vec![f64::NAN; particles],
            held_list: Vec::with_capacity(particles),
            rest_normal: vec![DVec2::ZERO; particles],
            rest_body: vec![0; particles],
            under_body: vec![usize::MAX; particles],
            rest_local: vec![DVec2::ZERO; particles],
            dir: vec![DVec2::ZERO; segments],
            diag: vec![0.0; segments],
            cp: vec![0.0; segments],
            dp: vec![0.0; segments],
            lambda: vec![0.0; segments],
            corner_body: vec![usize::MAX; segments],
            corner_normal: vec![DVec2::ZERO; segments],
            corner_local: vec![DVec2::ZERO; segments],
            corner_radius: vec![0.0; segments],
            corner_sep: vec![0.0; segments],
            corner_turn: vec![0.0; segments],
            dir_b: vec![DVec2::ZERO; segments],
        }
    }

    /// Inverse of the mass particle `i` moves with in this substep, 1/kg: its stabilised
    /// mass in the chain solve (set each substep before anything else acts on it). Every
    /// other impulse on a particle (contacts, their friction, the floor's) must go through
    /// it too, or the chain's tensions feel that impulse at the wrong size.
    pub fn particle_w(&self, i: usize) -> f64 {
        self.node_w[i]
    }

    /// Where particle `i` rests on its body (`rest_body`, `rest_local`): the contact
    /// point's offset from the body's centre in the world frame now, m.
    #[inline(always)]
    fn rest_offset(&self, rot: &Rotations, state: &State, i: usize) -> DVec2 {
        let b = self.rest_body[i];
        rot.of(b, state.body_angle[b]).rotate(self.rest_local[i])
    }
}

/// Node `k` (0..=segments) of rope `r`: its ends as tied (at their anchors' current poses),
/// the interior as particles.
#[inline(always)]
fn rope_nodes(state: &State, rot: &Rotations, r: &RopeModel) -> impl Fn(usize) -> Node + Copy {
    let (n, first) = (r.segments, r.first);
    let start = end_node(state, rot, r.start, first);
    let end = end_node(state, rot, r.end, first + n);
    move |k| {
        if k == 0 {
            start
        } else if k == n {
            end
        } else {
            Node::Particle(first + k)
        }
    }
}

/// Where a node is and how it moves.
#[derive(Clone, Copy)]
enum Node {
    Particle(usize),
    Body { body: usize, offset: DVec2 },
    Puller(usize),
}

#[inline(always)]
fn end_node(state: &State, rot: &Rotations, end: RopeEnd, particle: usize) -> Node {
    match end {
        RopeEnd::Free => Node::Particle(particle),
        RopeEnd::Body { body, local } => Node::Body {
            body: body.index(),
            offset: rot
                .of(body.index(), state.body_angle[body.index()])
                .rotate(local),
        },
        RopeEnd::Puller(p) => Node::Puller(p.index()),
    }
}

#[inline(always)]
fn node_position(state: &State, node: Node) -> DVec2 {
    match node {
        Node::Particle(i) => state.particle_position[i],
        Node::Body { body, offset } => state.body_position[body] + offset,
        Node::Puller(p) => state.puller_position[p],
    }
}

/// A node's inverse effective mass along `n`; `w` are the rope's particles' (from `first`).
#[inline(always)]
fn node_mobility(model: &Model, w: &[f64], first: usize, node: Node, n: DVec2) -> f64 {
    match node {
        Node::Particle(i) => w[i - first],
        Node::Body { body, offset } => body_mobility(&model.bodies[body], offset, n),
        Node::Puller(p) => model.pullers[p].inv_mass,
    }
}

#[inline(always)]
fn node_velocity(state: &State, node: Node) -> DVec2 {
    match node {
        Node::Particle(i) => state.particle_velocity[i],
        Node::Body { body, offset } => body_point_velocity(state, body, offset),
        Node::Puller(p) => state.puller_velocity[p],
    }
}

/// Applies a velocity impulse `p` (N·s) to a body or puller node; accumulates a particle's
/// impulse for [`apply_particle_impulses`] (`impulse` are the rope's, from particle `first`).
#[inline(always)]
fn node_kick(
    model: &Model,
    impulse: &mut [DVec2],
    first: usize,
    state: &mut State,
    node: Node,
    p: DVec2,
) {
    match node {
        Node::Particle(i) => impulse[i - first] += p,
        Node::Body { body, offset } => body_impulse(model, state, body, p, offset),
        Node::Puller(k) => state.puller_velocity[k] += p * model.pullers[k].inv_mass,
    }
}

/// Moves a node as the positional impulse `p` (kg·m) would (drift correction).
#[inline(always)]
fn node_shift(model: &Model, ch: &ChainScratch, state: &mut State, node: Node, p: DVec2) {
    match node {
        Node::Particle(i) => state.particle_position[i] += p * ch.node_w[i],
        Node::Body { body, offset } => body_shift(model, state, body, p, offset),
        Node::Puller(k) => state.puller_position[k] += p * model.pullers[k].inv_mass,
    }
}

/// The direct velocity solve of every rope: one Thomas solve per rope of
/// (J M̃⁻¹ Jᵀ + β·α/h²) λ = −J v − β·C/h over its taut segments, λ the impulses (N·s). Accumulates
/// tensions (−λ/h) and end forces.
pub(crate) fn solve_chain_velocities(
    model: &Model,
    state: &mut State,
    scratch: &mut Scratch,
    h: f64,
) {
    let inv_h = 1.0 / h;
    for (ri, r) in model.ropes.iter().enumerate() {
        let n = r.segments;
        let s0 = scratch.segment_first[ri];
        let first = r.first;
        let node = rope_nodes(state, &scratch.rotations, r);
        // Soft-constraint softness for stiffness EA/L and damping τ·EA/L (Catto 2011):
        // β = h/(h + τ); at rest α̃·λ = −β·C/h, so α̃ = β·α/h² gives the elastic stretch
        // C = α·T.
        let beta = model.params.rope_drift_rate();
        let alpha = beta * r.segment_compliance * inv_h * inv_h;
        if model.params.rope_segment_contact {
            crate::contact::find_segment_contacts(model, state, scratch, ri);
        }
        let ch = &mut scratch.chain;
        // Geometric stiffness, lumped (Tournier et al. 2015): in the chain solve a particle
        // weighs its mass times 1 + γ, γ ≥ h²·(T₋ + T₊)/(L·m), which makes the tension's
        // transverse pull implicit. Without it a zig-zag grows whenever T·h²/(m·L) > 1
        // (transverse waves faster than a segment per substep). See [`set_chain_masses`]
        // for why γ is smoothed along the rope.
        set_chain_masses(model, ch, r, s0, h, |_, t| t);
        // The friction each resting particle carries (see [`update_rope_friction`]) acts in
        // this substep's solve, so that the chain's tensions feel it: T changes across the
        // particle by as much as its friction holds. Its reaction goes to the body.
        for k in 0..=n {
            let i = first + k;
            let f = state.particle_friction[i];
            if f == DVec2::ZERO {
                continue;
            }
            if ch.rest_normal[i] == DVec2::ZERO || model.particle_inv_mass[i] == 0.0 {
                state.particle_friction[i] = DVec2::ZERO;
                continue;
            }
            state.particle_velocity[i] += f * (h * ch.node_w[i]);
            let body = ch.rest_body[i];
            let bm = &model.bodies[body];
            if !bm.is_fixed() {
                let off = ch.rest_offset(&scratch.rotations, state, i);
                body_impulse(model, state, body, -f * h, off);
            }
        }
        for k in 0..=n {
            ch.impulse[first + k] = DVec2::ZERO;
        }
        let (start, end) = (node(0), node(n));
        let corners = model.params.rope_segment_contact;
        let rot = &scratch.rotations;
        let corners = corners.then_some(rot);
        // With `rope_hold_resting`, the resting contacts and their friction are inside the
        // solve: a particle resting on a body is held along the rope's normal there, and
        // either sticks to the body (a fixed node of the chain) or slides with its capstan
        // friction; the passes settle which (`begin_stick_slip`, `update_stick_slip`).
        // (Off, `held` stays zero and the solve's scalar path runs: no cost.)
        let hold = model.params.rope_hold_resting;
        if hold {
            begin_stick_slip(model, state, ch, rot, r, s0, h);
            solve_chain_system::<true>(
                model, state, ch, r, s0, start, end, alpha, beta, inv_h, corners,
            );
            for &i in &ch.held_list {
                let mu = friction_of(model, r, ch.rest_body[i]);
                ch.capstan[i] = capstan_factor(ch, s0 + i - first, mu);
                ch.capstan_mu[i] = mu;
            }
            for _ in 1..STICK_SLIP_PASSES {
                let released = release_pulled_off(state, ch, r, s0);
                if !(update_stick_slip(state, ch, rot, r, s0, h) || released) {
                    break;
                }
                if corners.is_some() {
                    // Pulley rows read the bodies' corners: solve the whole chain again.
                    solve_chain_system::<true>(
                        model, state, ch, r, s0, start, end, alpha, beta, inv_h, corners,
                    );
                } else {
                    resolve_dirty_stretches(model, state, ch, r, s0, start, end, alpha);
                }
            }
        } else {
            solve_chain_system::<false>(
                model, state, ch, r, s0, start, end, alpha, beta, inv_h, corners,
            );
        }
        let rows = s0..s0 + n;
        let dp = &ch.dp[rows.clone()];
        let dir = &ch.dir[rows.clone()];
        let dir_b = &ch.dir_b[rows.clone()];
        // Apply: row k kicks node k by −dₖλₖ and node k+1 by +d′ₖλₖ (d′ = d but where the
        // segment wraps a corner).
        let impulse = &mut ch.impulse[first..first + n + 1];
        let lambda = &mut ch.lambda[rows.clone()];
        let tension_sum = &mut scratch.tension_sum[rows];
        for k in 0..n {
            let l = dp[k];
            lambda[k] = l;
            let (p, q) = (dir[k] * l, dir_b[k] * l);
            if k == 0 {
                node_kick(model, impulse, first, state, start, -p);
            } else {
                impulse[k] += -p;
            }
            if k + 1 == n {
                node_kick(model, impulse, first, state, end, q);
            } else {
                impulse[k + 1] += q;
            }
            tension_sum[k] -= l * inv_h;
        }
        if model.params.rope_segment_contact {
            apply_corner_impulses(model, state, ch, &scratch.rotations, r, s0);
        }
        // A taut segment has λ < 0: the start anchor is pulled along +d₀, the end anchor
        // along −dₙ₋₁.
        scratch.start_force_sum[ri] -= ch.dir[s0] * (ch.dp[s0] * inv_h);
        scratch.end_force_sum[ri] += ch.dir_b[s0 + n - 1] * (ch.dp[s0 + n - 1] * inv_h);
        apply_particle_impulses(model, state, scratch, first, n);
    }
}

/// Most chain solves per substep for the resting particles' stick and slip
/// (`rope_hold_resting`): the first, then one more each time a particle is released,
/// starts or stops sliding, or a sliding one's friction changes by more than
/// [`SLIDE_TOLERANCE`].
const STICK_SLIP_PASSES: usize = 4;

/// Relative change of a sliding particle's friction bound below which the solve is not
/// repeated for it.
const SLIDE_TOLERANCE: f64 = 0.02;

/// Sets up the resting particles of rope `r` for the chain solve with friction inside it
/// (`rope_hold_resting`). Each particle resting on a body is *held* along the body's
/// outward normal. One that stuck in the previous substep, or has just come to rest, or
/// moves along the body by less than [`STICK_SPEED`], *sticks*: it moves with the body's
/// point under it and the solve treats it as a fixed node (the body takes its chain
/// impulse), so the rope's tensions either side of it are whatever the segments' stretch
/// holds, as on a real stuck wrap. One that slides carries the friction impulse of its
/// capstan bound against its sliding, from the previous substep's tensions; the passes of
/// [`update_stick_slip`] correct both.
fn begin_stick_slip(
    model: &Model,
    state: &mut State,
    ch: &mut ChainScratch,
    rot: &Rotations,
    r: &RopeModel,
    s0: usize,
    h: f64,
) {
    let (n, first) = (r.segments, r.first);
    ch.held_list.clear();
    for k in 0..=n {
        let i = first + k;
        let nrm = if k > 0 && k < n && model.particle_inv_mass[i] > 0.0 {
            hold_direction(state, i, ch.rest_normal[i])
        } else {
            DVec2::ZERO
        };
        ch.held[i] = nrm;
        if nrm == DVec2::ZERO {
            ch.stuck[i] = false;
            ch.capstan_mu[i] = f64::NAN;
            continue;
        }
        // The passes read slide, flipped and dirty of held particles only.
        ch.held_list.push(i);
        ch.slide[i] = 0.0;
        ch.flipped[i] = false;
        ch.dirty[i] = false;
        let b = ch.rest_body[i];
        let off = ch.rest_offset(rot, state, i);
        let t = perp(nrm);
        let v_body = body_point_velocity(state, b, off);
        // Resting: no speed along the normal relative to the body (the contact
        // projection's push-out would otherwise carry on as an outward speed that the
        // held solve never takes away, stretching the rope at every corner).
        let vn = (state.particle_velocity[i] - v_body).dot(nrm);
        state.particle_velocity[i] -= nrm * vn;
        let vt = (state.particle_velocity[i] - v_body).dot(t);
        let mu = friction_of(model, r, b);
        let factor = if ch.capstan_mu[i] == mu {
            ch.capstan[i]
        } else {
            capstan_factor(ch, s0 + k, mu)
        };
        let bound = capstan_impulse(
            ch.tension_prev[s0 + k - 1],
            ch.tension_prev[s0 + k],
            factor,
            h,
        );
        if bound <= 0.0 {
            // Where the rope does not turn (along a face) it has no friction to stick with.
            ch.stuck[i] = false;
        } else if ch.stuck[i] || vt.abs() < STICK_SPEED {
            ch.stuck[i] = true;
            stick_to_body(state, i, t, vt);
        } else {
            // Sliding: friction against the sliding, at the last substep's bound.
            ch.stuck[i] = false;
            set_slide(state, ch, i, t, -vt.signum() * bound);
        }
    }
}

/// The direction along which interior particle `i`, resting on a body whose outward
/// normal there is `body_normal` (zero if it does not rest), is held: the rope's own
/// outward normal at the particle, −(b − a)/|b − a| for the directions a, b of its two
/// segments, where the rope turns round the body there; the body's normal where it runs
/// straight. Held along the rope's normal, the contact's push lies along the bisector of
/// the two segments and friction along the rope's tangent, so a frictionless particle
/// passes one tension from segment to segment and friction changes it by the capstan law;
/// held along the body's normal where the rope turns off a face, the push would change
/// the tension by the cosine of the turn (1/cos Δθ: 6 % over a corner of 6.3 cm
/// segments).
fn hold_direction(state: &State, i: usize, body_normal: DVec2) -> DVec2 {
    if body_normal == DVec2::ZERO {
        return DVec2::ZERO;
    }
    let p = &state.particle_position;
    let a = (p[i] - p[i - 1]).normalize_or_zero();
    let b = (p[i + 1] - p[i]).normalize_or_zero();
    match (a - b).try_normalize() {
        Some(n) if (a - b).length() > ROPE_TURN_FOR_HOLD && n.dot(body_normal) > 0.0 => n,
        _ => body_normal,
    }
}

/// |b − a| of a particle's two segment directions (about its turn in radians) above
/// which [`hold_direction`] holds it along the rope's normal rather than the body's.
const ROPE_TURN_FOR_HOLD: f64 = 1e-3;

/// Relative speed along the body below which a particle that comes to rest on it sticks,
/// m/s.
const STICK_SPEED: f64 = 1e-4;

/// Sets held particle `i`'s friction impulse along the body's tangent `t` to `slide` (N·s),
/// moving it by the change.
#[inline(always)]
fn set_slide(state: &mut State, ch: &mut ChainScratch, i: usize, t: DVec2, slide: f64) {
    state.particle_velocity[i] += t * ((slide - ch.slide[i]) * ch.node_w[i]);
    ch.slide[i] = slide;
}

/// Makes particle `i` move with the body along its tangent `t`: takes away its relative
/// tangential speed `vt` (m/s).
#[inline(always)]
fn stick_to_body(state: &mut State, i: usize, t: DVec2, vt: f64) {
    state.particle_velocity[i] -= t * vt;
}

/// The rope's friction coefficient on body `b`: the body's own, else the rope's.
#[inline(always)]
fn friction_of(model: &Model, r: &RopeModel, b: usize) -> f64 {
    model.bodies[b].rope_friction.unwrap_or(r.body_friction)
}

/// The capstan bound of a particle between two segments as an impulse along the rope's
/// tangent over the substep, N·s: (T₋ + T₊)·tanh(μ·Δθ/2)·cos(Δθ₀/2)·h, with the
/// segments' tensions `t_before` and `t_after` (T₋, T₊), N, and `factor` the particle's
/// [`capstan_factor`] tanh(μ·Δθ/2)·cos(Δθ₀/2): Δθ the turn the rope takes at it (plus
/// half of each neighbouring pulley row's turn, as in [`capstan_bound`]) and Δθ₀ its own
/// turn there. The two segments meet the tangent (their bisector) at Δθ₀/2, so an impulse
/// F along it changes the tension by F/cos(Δθ₀/2): the bound lets T₊ − T₋ reach
/// (T₋ + T₊)·tanh(μ·Δθ/2), i.e. T₊/T₋ = e^(μ·Δθ), whatever the segment length.
#[inline(always)]
fn capstan_impulse(t_before: f64, t_after: f64, factor: f64, h: f64) -> f64 {
    (t_before + t_after).max(0.0) * factor * h
}

/// tanh(μ·Δθ/2)·cos(Δθ₀/2) of [`capstan_impulse`] for the particle between segments
/// `row − 1` and `row`, from the segments' current directions.
#[inline(always)]
fn capstan_factor(ch: &ChainScratch, row: usize, mu: f64) -> f64 {
    let (own, shared) = node_turn(ch, row);
    (0.5 * mu * (own + shared)).tanh() * (0.5 * own).cos()
}

/// The turn the rope takes at the particle between segments `row − 1` and `row`, rad: its
/// own, between the two segments' directions, and its share of the neighbouring pulley
/// rows' frictionless turns (half of each; `rope_segment_contact`), which its friction
/// carries.
#[inline(always)]
fn node_turn(ch: &ChainScratch, row: usize) -> (f64, f64) {
    let (u0, u1) = (ch.dir_b[row - 1], ch.dir[row]);
    let shared = 0.5 * (ch.corner_turn[row - 1] + ch.corner_turn[row]);
    (geom::cross(u0, u1).abs().atan2(u0.dot(u1)), shared)
}

/// The chain impulse the solve just found on interior node `k` of rope `r` (rows from
/// `s0`), N·s.
#[inline(always)]
fn chain_impulse_on(ch: &ChainScratch, s0: usize, k: usize) -> DVec2 {
    ch.dir_b[s0 + k - 1] * ch.dp[s0 + k - 1] - ch.dir[s0 + k] * ch.dp[s0 + k]
}

/// After a chain solve, the stick–slip state of rope `r`'s held particles, as an active
/// set: a sticking particle whose chain impulse along the body exceeds its capstan bound
/// (from this solve's tensions) starts to slide with that bound against the pull; a
/// sliding one that the solve would turn back sticks; a sliding one's friction follows
/// the bound. True if any changed enough to solve again.
fn update_stick_slip(
    state: &mut State,
    ch: &mut ChainScratch,
    rot: &Rotations,
    r: &RopeModel,
    s0: usize,
    h: f64,
) -> bool {
    let inv_h = 1.0 / h;
    let mut any = false;
    for j in 0..ch.held_list.len() {
        let i = ch.held_list[j];
        let k = i - r.first;
        let nrm = ch.held[i];
        if nrm == DVec2::ZERO {
            continue;
        }
        let t = perp(nrm);
        let pull = chain_impulse_on(ch, s0, k).dot(t);
        let b = ch.rest_body[i];
        let (t0, t1) = (-ch.dp[s0 + k - 1] * inv_h, -ch.dp[s0 + k] * inv_h);
        let bound = capstan_impulse(t0, t1, ch.capstan[i], h);
        let mut changed = false;
        if ch.stuck[i] {
            if pull.abs() > bound && !ch.flipped[i] {
                ch.stuck[i] = false;
                ch.flipped[i] = true;
                set_slide(state, ch, i, t, -pull.signum() * bound);
                changed = true;
            }
        } else {
            let off = ch.rest_offset(rot, state, i);
            let vt = (state.particle_velocity[i] - body_point_velocity(state, b, off)).dot(t);
            let after = vt + pull * ch.node_w[i];
            // Friction acts against the sliding: the particle slides along −sign(slide),
            // or, without friction so far, the way this solve moves it.
            let sliding = if ch.slide[i] != 0.0 {
                -ch.slide[i].signum()
            } else {
                after.signum()
            };
            if after * sliding <= 0.0 && ch.slide[i] != 0.0 && !ch.flipped[i] {
                // The friction would turn it back: it sticks.
                let unfrictioned = vt - ch.slide[i] * ch.node_w[i];
                set_slide(state, ch, i, t, 0.0);
                ch.stuck[i] = true;
                ch.flipped[i] = true;
                stick_to_body(state, i, t, unfrictioned);
                changed = true;
            } else {
                let new = -sliding * bound;
                if (new - ch.slide[i]).abs() > SLIDE_TOLERANCE * ch.slide[i].abs() {
                    set_slide(state, ch, i, t, new);
                    changed = true;
                }
            }
        }
        ch.dirty[i] |= changed;
        any |= changed;
    }
    any
}

/// Solves again, after a stick–slip update, the stretches of rope `r`'s chain (rows from
/// `s0`) that hold a changed particle (`ChainScratch::dirty`), and clears the marks. A
/// stuck particle is a fixed node (no mobility), so the chain falls apart at the stuck
/// particles into stretches that do not couple: each is its own tridiagonal system, and
/// solving only the changed ones gives, bit for bit, what solving the whole chain again
/// would. The rows' directions, activity and position bias are the first solve's (the
/// positions have not moved); only the mobilities and velocities are read again. Not for
/// pulley rows (`rope_segment_contact`), whose bodies' corners the first solve read.
#[allow(clippy::too_many_arguments)]
fn resolve_dirty_stretches(
    model: &Model,
    state: &State,
    ch: &mut ChainScratch,
    r: &RopeModel,
    s0: usize,
    start: Node,
    end: Node,
    alpha: f64,
) {
    let (n, first) = (r.segments, r.first);
    // Stretch [a, b) of rows: from node a (the start, or a stuck particle) to node b (the
    // end, or the next stuck particle). Only held particles can be stuck or dirty, so the
    // boundaries are among them and the end.
    let mut a = 0;
    let mut dirty = false;
    for j in 0..=ch.held_list.len() {
        let node = ch.held_list.get(j).map_or(n, |&i| i - first);
        let i = first + node;
        let here = node < n && ch.dirty[i];
        dirty |= here;
        if node < n && !ch.stuck[i] {
            continue;
        }
        if dirty && node > a {
            solve_rows::<true>(model, state, ch, r, s0, start, end, alpha, a, node);
        }
        // A stuck particle that changed bounds the next stretch too.
        dirty = here;
        a = node;
    }
    for j in 0..ch.held_list.len() {
        let i = ch.held_list[j];
        ch.dirty[i] = false;
    }
}

/// Releases the held particles of rope `r` (rows from `s0`) whose chain impulse of the
/// solve just made pulls them off their body (a contact pushes, it does not pull); true if
/// any was released. A released particle moves freely in the next solve, with neither
/// stick nor friction.
fn release_pulled_off(state: &mut State, ch: &mut ChainScratch, r: &RopeModel, s0: usize) -> bool {
    let mut any = false;
    for j in 0..ch.held_list.len() {
        let i = ch.held_list[j];
        let n = ch.held[i];
        if n == DVec2::ZERO {
            continue;
        }
        if chain_impulse_on(ch, s0, i - r.first).dot(n) > 0.0 {
            ch.held[i] = DVec2::ZERO;
            ch.stuck[i] = false;
            set_slide(state, ch, i, perp(n), 0.0);
            ch.dirty[i] = true;
            any = true;
        }
    }
    any
}

/// Most difference of the stabilised mass factors 1 + γ of two neighbouring particles
/// (dimensionless; see `set_chain_masses`). Below it the smoothing changes nothing: the
/// bound groups' wraps (γ ≤ 0.5 at 40 N on 6.4 cm segments) keep each particle's own
/// factor, while a whipping rope's (γ of 10-100 at the hundreds of newtons of a jerk)
/// are smoothed.
pub const GEOMETRIC_MASS_GRADIENT: f64 = 0.5;

/// Sets the inverse stabilised mass of each interior particle of rope `r` (segments from
/// `s0`): its mass times 1 + γₖ, where γₖ is the geometric stiffness of its two segments'
/// tensions `t(segment, previous tension)`, h²·(T₋ + T₊)/(L·mₖ), raised where needed so
/// that neighbours' factors differ by at most [`GEOMETRIC_MASS_GRADIENT`]. The ends keep
/// their own inverse masses.
///
/// Why smoothed: the solve projects the velocities in the metric of the masses it uses,
/// and masses not proportional to the true ones let that projection raise the true kinetic
/// energy (a segment's impulse ±p changes its two particles' momentum by
/// p·(mₐ/m̃ₐ − m_b/m̃_b)). Factors following each particle's own tension jump from
/// neighbour to neighbour in a whipping rope, and it fed on that energy until it exploded:
/// a 2 m rope of 1-1.5 cm segments bent 90° in free space, one end pulled at 20 N and the
/// other moved away at 5 mm/s, within 2 s; the tightening loop at 1000 segments at 0.53 s.
/// One factor for the whole rope (the largest) also holds them, but it makes the slack
/// parts of a wrap as heavy as the taut ones and the 8 kg bound group then creeps 0.22 m
/// in 20 s; a limit on the factors' ratio (1.02-1.1) rather than their difference made it
/// creep 4 mm at 1.02 and held the bent ropes only up to about 1.1.
#[inline(always)]
fn set_chain_masses(
    model: &Model,
    ch: &mut ChainScratch,
    r: &RopeModel,
    s0: usize,
    h: f64,
    t: impl Fn(usize, f64) -> f64,
) {
    let (n, first) = (r.segments, r.first);
    let g = h * h / r.segment_length;
    // node_w holds the factors 1 + γ first, then their inverse masses.
    let mut t_prev = t(0, ch.tension_prev[s0]);
    for k in 1..n {
        let i = first + k;
        let t_next = t(k, ch.tension_prev[s0 + k]);
        let m = model.particle_mass[i];
        ch.node_w[i] = 1.0
            + if m > 0.0 {
                g * (t_prev + t_next) / m
            } else {
                0.0
            };
        t_prev = t_next;
    }
    let step = GEOMETRIC_MASS_GRADIENT;
    for i in first + 2..first + n {
        ch.node_w[i] = ch.node_w[i].max(ch.node_w[i - 1] - step);
    }
    for i in (first + 1..(first + n).saturating_sub(1)).rev() {
        ch.node_w[i] = ch.node_w[i].max(ch.node_w[i + 1] - step);
    }
    for i in first + 1..first + n {
        ch.node_w[i] = model.particle_inv_mass[i] / ch.node_w[i];
    }
    for i in [first, first + n] {
        ch.node_w[i] = model.particle_inv_mass[i];
    }
}

/// How one rope's particles move in its chain solve: their stabilised inverse masses,
/// holds and sticks (`ChainScratch::node_w`, `held`, `stuck`, sliced to the rope's nodes,
/// node 0 at its first). The holds and sticks apply only under `HOLD`
/// (`SolverParams::rope_hold_resting`).
#[derive(Clone, Copy)]
struct ParticleMobility<'a, const HOLD: bool> {
    w: &'a [f64],
    held: &'a [DVec2],
    stuck: &'a [bool],
}

impl<'a, const HOLD: bool> ParticleMobility<'a, HOLD> {
    #[inline(always)]
    fn new(node_w: &'a [f64], held: &'a [DVec2], stuck: &'a [bool], r: &RopeModel) -> Self {
        let nodes = r.first..r.first + r.segments + 1;
        Self {
            w: &node_w[nodes.clone()],
            held: &held[nodes.clone()],
            stuck: &stuck[nodes],
        }
    }

    /// Inverse mass, 1/kg, of interior particle `k` along the unit direction `u`: its
    /// stabilised one, without the part along the normal it is held along, and none at all
    /// when it sticks.
    #[inline(always)]
    fn along(&self, k: usize, u: DVec2) -> f64 {
        if HOLD {
            if self.stuck[k] {
                return 0.0;
            }
            let nrm = self.held[k];
            self.w[k] * (1.0 - nrm.dot(u).powi(2))
        } else {
            self.w[k]
        }
    }

    /// The off-diagonal, 1/kg, between the row reaching interior particle `k` along `a`
    /// and the row leaving it along `b`: −W(k) projected on both, nothing through a stuck
    /// particle and nothing along the normal it is held along.
    #[inline(always)]
    fn coupling(&self, k: usize, a: DVec2, b: DVec2) -> f64 {
        let c = a.dot(b);
        if HOLD {
            let nrm = self.held[k];
            let free = if self.stuck[k] { 0.0 } else { self.w[k] };
            -free * (c - a.dot(nrm) * b.dot(nrm))
        } else {
            -self.w[k] * c
        }
    }
}

/// The diagonal's mobility part, 1/kg, of row `k` of rope `r`'s chain, whose segment
/// leaves node k along `ua` and reaches node k + 1 along `ub`: its ends `start` and `end`
/// as tied, its interior particles as [`ParticleMobility::along`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn row_mobility<const HOLD: bool>(
    model: &Model,
    p: &ParticleMobility<HOLD>,
    r: &RopeModel,
    start: Node,
    end: Node,
    k: usize,
    ua: DVec2,
    ub: DVec2,
) -> f64 {
    let wa = if k == 0 {
        node_mobility(model, p.w, r.first, start, ua)
    } else {
        p.along(k, ua)
    };
    let wb = if k + 1 == r.segments {
        node_mobility(model, p.w, r.first, end, ub)
    } else {
        p.along(k + 1, ub)
    };
    wa + wb
}

/// One solve of rope `r`'s chain (rows `s0..s0 + n`) with the particles' current
/// stabilised masses: directions, active rows, diagonal and right-hand side from the
/// current positions and velocities, then the Thomas sweep. Leaves λ (N·s) in `ch.dp`.
///
/// With `corners` (the bodies' rotations, given for the *segments* rope contact) a
/// segment whose straight capsule holds a body's corner (`ChainScratch::corner_body`)
/// *wraps* it: its row is a pulley, the length ℓ = |A − T₁| + R·Δθ + |T₂ − B| of the path
/// from its node A along the tangent to the corner's circle (radius R, the corner's plus
/// the rope's), round the arc and out along the tangent to its node B, with the Jacobian
/// −u_a on A, +u_b on B and u_a − u_b on the body at the corner's centre (u_a, u_b the two
/// tangent directions, Δθ the turn between them). The tension is the same either side of
/// the corner, as over a frictionless corner; the body takes the push T·(u_b − u_a); the
/// row's bias closes ℓ − L as a straight segment's closes its stretch, so the corner is
/// kept out of the rope by the rope's own stiffness. Where the corner just touches the
/// capsule the pulley row is the straight one, so the switch is continuous. The system
/// stays scalar tridiagonal: rows k and k + 1 still share only node k + 1 (off-diagonal
/// −w·(u_b,k · u_a,k+1)).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn solve_chain_system<const HOLD: bool>(
    model: &Model,
    state: &State,
    ch: &mut ChainScratch,
    r: &RopeModel,
    s0: usize,
    start: Node,
    end: Node,
    alpha: f64,
    beta: f64,
    inv_h: f64,
    corners: Option<&Rotations>,
) {
    let (n, first) = (r.segments, r.first);
    // Directions, diagonal and right-hand side. The interior nodes are particles, read
    // from their arrays as slices; only the two ends go through `Node`.
    let nodes = first..first + n + 1;
    let (pos, vel) = (
        &state.particle_position[nodes.clone()],
        &state.particle_velocity[nodes.clone()],
    );
    let mobility = ParticleMobility::<HOLD>::new(&ch.node_w, &ch.held, &ch.stuck, r);
    let rows = s0..s0 + n;
    let dir = &mut ch.dir[rows.clone()];
    let dir_b = &mut ch.dir_b[rows.clone()];
    let active = &mut ch.active[rows.clone()];
    let diag = &mut ch.diag[rows.clone()];
    let dp = &mut ch.dp[rows.clone()];
    let corner_body = &ch.corner_body[rows.clone()];
    let corner_local = &ch.corner_local[rows.clone()];
    let corner_radius = &ch.corner_radius[rows.clone()];
    let corner_normal = &ch.corner_normal[rows.clone()];
    let corner_turn = &mut ch.corner_turn[rows.clone()];
    let bias = &mut ch.bias[rows];
    let mut pa = node_position(state, start);
    let mut va = node_velocity(state, start);
    let mut prev_u = DVec2::X;
    for k in 0..n {
        let (pb, vb) = if k + 1 < n {
            (pos[k + 1], vel[k + 1])
        } else {
            (node_position(state, end), node_velocity(state, end))
        };
        let d = pb - pa;
        let len = d.length();
        let u = if len > 1e-12 { d / len } else { prev_u };
        // The wrapped corner, if any: its body, the offset of its centre from the body's
        // centre, m, the directions in and out (tangent to the corner's circle), and the
        // wrapped path's length, m.
        let wrap = if let Some(rot) = corners.filter(|_| corner_body[k] != usize::MAX) {
            let b = corner_body[k];
            let off = rot.of(b, state.body_angle[b]).rotate(corner_local[k]);
            let c = state.body_position[b] + off;
            let (radius, nrm) = (corner_radius[k], corner_normal[k]);
            match (tangent(pa, c, radius, nrm), tangent(pb, c, radius, nrm)) {
                (Some((ua, la)), Some((wb, lb))) => {
                    let ub = -wb;
                    let turn = geom::cross(ua, ub).abs().atan2(ua.dot(ub));
                    Some((b, off, ua, ub, la + lb + radius * turn, turn))
                }
                _ => None,
            }
        } else {
            None
        };
        let (ua, ub, len) = match wrap {
            Some((_, _, ua, ub, l, _)) => (ua, ub, l),
            None => (u, u, len),
        };
        dir[k] = ua;
        dir_b[k] = ub;
        corner_turn[k] = wrap.map_or(0.0, |w| w.5);
        prev_u = ub;
        // A rope pulls, it does not push: a segment is in the solve only when taut
        // (within rounding of its length or longer).
        let on = len - r.segment_length > -1e-9 * r.segment_length;
        active[k] = on;
        if on {
            diag[k] = row_mobility(model, &mobility, r, start, end, k, ua, ub) + alpha;
            // Velocity error plus the position error it must close within the substep;
            // with the compliance on the diagonal the steady state is C = α·T (elastic).
            let mut jv = if wrap.is_some() {
                ub.dot(vb) - ua.dot(va)
            } else {
                u.dot(vb - va)
            };
            if let Some((b, off, ua, ub, _, _)) = wrap {
                let j = ua - ub;
                diag[k] += body_mobility(&model.bodies[b], off, j.normalize_or_zero())
                    * j.length_squared();
                jv += j.dot(body_point_velocity(state, b, off));
            }
            let b = beta * (len - r.segment_length) * inv_h;
            bias[k] = b;
            dp[k] = -jv - b;
        } else {
            diag[k] = 1.0;
            dp[k] = 0.0;
        }
        pa = pb;
        va = vb;
    }
    thomas_sweep::<HOLD>(ch, r, s0, 0, n);
}

/// Assembles rows `a..b` of rope `r`'s chain (rows from `s0`) again from the directions,
/// activity and position bias the substep's first [`solve_chain_system`] left, with the
/// particles' current mobilities and velocities, and solves them (`a` at the start node
/// or a stuck particle, `b` at the end node or a stuck particle, so that they do not
/// couple to the rows outside). Straight rows only: no pulley rows.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn solve_rows<const HOLD: bool>(
    model: &Model,
    state: &State,
    ch: &mut ChainScratch,
    r: &RopeModel,
    s0: usize,
    start: Node,
    end: Node,
    alpha: f64,
    a: usize,
    b: usize,
) {
    let (n, first) = (r.segments, r.first);
    let vel = &state.particle_velocity[first..first + n + 1];
    let mobility = ParticleMobility::<HOLD>::new(&ch.node_w, &ch.held, &ch.stuck, r);
    let rows = s0..s0 + n;
    let dir = &ch.dir[rows.clone()];
    let active = &ch.active[rows.clone()];
    let bias = &ch.bias[rows.clone()];
    let diag = &mut ch.diag[rows.clone()];
    let dp = &mut ch.dp[rows];
    let velocity = |k: usize| {
        if k == 0 {
            node_velocity(state, start)
        } else if k == n {
            node_velocity(state, end)
        } else {
            vel[k]
        }
    };
    for k in a..b {
        if !active[k] {
            diag[k] = 1.0;
            dp[k] = 0.0;
            continue;
        }
        let u = dir[k];
        diag[k] = row_mobility(model, &mobility, r, start, end, k, u, u) + alpha;
        let jv = u.dot(velocity(k + 1) - velocity(k));
        dp[k] = -jv - bias[k];
    }
    thomas_sweep::<HOLD>(ch, r, s0, a, b);
}

/// The Thomas solve of rows `a..b` of rope `r`'s chain (rows from `s0`), assembled in
/// `diag` and `dp`: leaves λ (N·s) in `dp`. Off-diagonal between rows k and k + 1:
/// −dₖ·W(k + 1)·dₖ₊₁, through the particle between them (none through a stuck one, and
/// none across `a` or `b`, which start or end the chain or are stuck).
#[inline(always)]
fn thomas_sweep<const HOLD: bool>(
    ch: &mut ChainScratch,
    r: &RopeModel,
    s0: usize,
    a: usize,
    b: usize,
) {
    let n = r.segments;
    let mobility = ParticleMobility::<HOLD>::new(&ch.node_w, &ch.held, &ch.stuck, r);
    let rows = s0..s0 + n;
    let dir = &ch.dir[rows.clone()];
    let dir_b = &ch.dir_b[rows.clone()];
    let active = &ch.active[rows.clone()];
    let diag = &ch.diag[rows.clone()];
    let dp = &mut ch.dp[rows.clone()];
    let cp = &mut ch.cp[rows];
    let mut prev_c = 0.0;
    let mut prev_d = 0.0;
    let mut prev_off = 0.0;
    for k in a..b {
        let m = diag[k] - prev_off * prev_c;
        let off = if k + 1 < b && active[k] && active[k + 1] {
            mobility.coupling(k + 1, dir_b[k], dir[k + 1])
        } else {
            0.0
        };
        let c = off / m;
        let d = (dp[k] - prev_off * prev_d) / m;
        cp[k] = c;
        dp[k] = d;
        prev_c = c;
        prev_d = d;
        prev_off = off;
    }
    // Back substitution: dp becomes λ (the row below carried in a register, not
    // reloaded from the store just made).
    if b > a {
        let mut below = dp[b - 1];
        for k in (a..b - 1).rev() {
            let l = dp[k] - cp[k] * below;
            dp[k] = l;
            below = l;
        }
    }
}

/// The tangent from point `p` to the circle of centre `c` and radius `radius` (m) that
/// touches it on the side of `side` (a unit direction from the centre): the unit direction
/// from `p` to the tangent point and the distance to it, m. None when `p` lies inside the
/// circle.
#[inline(always)]
fn tangent(p: DVec2, c: DVec2, radius: f64, side: DVec2) -> Option<(DVec2, f64)> {
    let e = c - p;
    let d = e.length();
    if d <= radius * (1.0 + 1e-9) || d < 1e-12 {
        return None;
    }
    let e = e / d;
    let s = radius / d;
    let cos = (1.0 - s * s).sqrt();
    let len = d * cos;
    let (u1, u2) = (e * cos + perp(e) * s, e * cos - perp(e) * s);
    let side_of = |u: DVec2| (p + u * len - c).dot(side);
    Some(if side_of(u1) >= side_of(u2) {
        (u1, len)
    } else {
        (u2, len)
    })
}

/// Gives the bodies whose corners rope `r`'s segments wrap their push: λ·(u_a − u_b) at
/// the corner (λ < 0 when taut, so the push is T·(u_b − u_a), into the body).
fn apply_corner_impulses(
    model: &Model,
    state: &mut State,
    ch: &ChainScratch,
    rot: &Rotations,
    r: &RopeModel,
    s0: usize,
) {
    for row in s0..s0 + r.segments {
        let b = ch.corner_body[row];
        if b == usize::MAX || ch.corner_turn[row] == 0.0 || !ch.active[row] {
            continue;
        }
        if model.bodies[b].is_fixed() {
            continue;
        }
        let p = (ch.dir[row] - ch.dir_b[row]) * ch.dp[row];
        let off = rot.of(b, state.body_angle[b]).rotate(ch.corner_local[row]);
        body_impulse(model, state, b, p, off);
    }
}

/// Gives the rope's particles their chain impulses.
fn apply_particle_impulses(
    model: &Model,
    state: &mut State,
    scratch: &Scratch,
    first: usize,
    n: usize,
) {
    let ch = &scratch.chain;
    let hold = model.params.rope_hold_resting;
    for i in first..=first + n {
        if model.particle_inv_mass[i] > 0.0 {
            let (p, nrm) = (ch.impulse[i], ch.held[i]);
            if !hold || nrm == DVec2::ZERO {
                state.particle_velocity[i] += p * ch.node_w[i];
                continue;
            }
            // Held along its body's normal: the particle takes the tangential part, the
            // body the normal part and the friction's reaction, at the contact point. A
            // particle that sticks moves with the body, which takes all of it.
            let pn = nrm * p.dot(nrm);
            let (to_particle, to_body) = if ch.stuck[i] {
                (DVec2::ZERO, p)
            } else {
                (p - pn, pn - perp(nrm) * ch.slide[i])
            };
            state.particle_velocity[i] += to_particle * ch.node_w[i];
            let b = ch.rest_body[i];
            let bm = &model.bodies[b];
            if !bm.is_fixed() {
                let off = ch.rest_offset(&scratch.rotations, state, i);
                body_impulse(model, state, b, to_body, off);
            }
        }
    }
}

/// Removes the rope's remaining stretch after the positions are predicted (the velocity
/// solve is exact to first order; this takes out the second-order drift): one nonlinear
/// Gauss–Seidel sweep of exact distance projections over the taut segments.
pub(crate) fn project_chain_drift(model: &Model, state: &mut State, scratch: &mut Scratch, h: f64) {
    let inv_h = 1.0 / h;
    for (ri, r) in model.ropes.iter().enumerate() {
        let n = r.segments;
        let s0 = scratch.segment_first[ri];
        let node = rope_nodes(state, &scratch.rotations, r);
        let ch = &scratch.chain;
        for k in 0..n {
            let (a, b) = (node(k), node(k + 1));
            let d = node_position(state, b) - node_position(state, a);
            let len = d.length();
            // Target: the rest length plus the elastic stretch at the last tension.
            let target = r.segment_length
                * (1.0 + (-ch.lambda[s0 + k] * inv_h).max(0.0) / r.axial_stiffness);
            let c = len - target;
            if c <= 0.0 || len < 1e-12 {
                continue;
            }
            let u = d / len;
            let w = node_mobility(model, &ch.node_w, 0, a, u)
                + node_mobility(model, &ch.node_w, 0, b, u);
            if w <= 0.0 {
                continue;
            }
            // Bodies have moved since the offsets were taken; the drift is tiny, so the
            // offsets from the start of the substep are good enough for its correction.
            let p = u * (c / w);
            node_shift(model, ch, state, a, p);
            node_shift(model, ch, state, b, -p);
        }
    }
}

/// Records this substep's tensions for the next substep's geometric stiffness.
pub(crate) fn end_substep(scratch: &mut Scratch, h: f64) {
    let ch = &mut scratch.chain;
    for (t, l) in ch.tension_prev.iter_mut().zip(&ch.lambda) {
        *t = (-l / h).max(0.0);
    }
}

/// Friction of rope particles resting on bodies, as a force each carries from substep to
/// substep (an integral controller on their sliding). Updated at the end of the substep,
/// after the floor's friction and the drives, from the velocities the substep ends with.
///
/// Why not the contact friction every other contact gets (the impulse that stops the
/// particle, clamped to μ·λₙ/h)? A particle weighs grams and the rope's tension comes from
/// 10–30 kg ends: stopping the particle stops a few grams, and the next chain solve sets it
/// moving again with the whole rope. The rope then slips long before the capstan law says
/// (measured: T_high/T_low = 1.25, 1.29, 1.89 against e^(μφ) = 1.60, 2.57, 6.59 at μ = 0.3).
/// A force that the chain solve sees changes the tensions instead, as friction does on a
/// real wrap: each substep it grows by what would stop the particle's sliding on the body,
/// with the pair's effective mass along the tangent, 1/(w̃ + w_body) (w̃ the particle's
/// stabilised inverse mass, as every contact's impulse has it), and it is clamped to μ·N,
/// with N the chain's own push of the particle into the body. Stuck, the forces settle to a
/// distribution that holds; sliding, they sit at μ·N against the motion; the rope slips as
/// a whole when every one is at its bound, which is the capstan law.
///
/// The gain is the particle's own, not the rope's: the chain's coupling only makes a
/// particle harder to move along its tangent (W − W Jᵀ A⁻¹ J W ⪯ W), so the resting
/// particles updated together do not overshoot (up to the bodies' coupling of the
/// particles on one body, w_body ≪ w̃). The rope's sliding mass shared among them
/// (0.4 kg a particle on `prebound`, against the 2-5 g a particle moves with) made the
/// forces ring between ±μN and the ratchet's tow depend on the substep (0.28 / 0.46 /
/// 0.26 m at 16 / 32 / 64). And the sliding is measured after the floor has held the body:
/// before it, a box that the floor holds still moves by the substep's net push on it
/// (≈ 3 mm/s on the 8 kg bound group), the particles seemed to slip against it for ever,
/// the forces wound up against each other until the wrap gave way at a corner, and the
/// box twitched at 1-2 cm/s every few seconds.
pub(crate) fn update_rope_friction(model: &Model, state: &mut State, scratch: &Scratch, h: f64) {
    let inv_h = 1.0 / h;
    for (ri, r) in model.ropes.iter().enumerate() {
        let n = r.segments;
        let s0 = scratch.segment_first[ri];
        let first = r.first;
        let ch = &scratch.chain;
        for k in 1..n {
            let i = first + k;
            let nrm = ch.rest_normal[i];
            if nrm == DVec2::ZERO || model.particle_inv_mass[i] == 0.0 {
                continue;
            }
            let b = ch.rest_body[i];
            let bm = &model.bodies[b];
            // The chain's pull on the particle, N, and its part into the body.
            let pull = (ch.dir[s0 + k] * ch.lambda[s0 + k]
                - ch.dir_b[s0 + k - 1] * ch.lambda[s0 + k - 1])
                * -inv_h;
            let load = (-pull.dot(nrm)).max(0.0);
            let t = perp(nrm);
            let off = ch.rest_offset(&scratch.rotations, state, i);
            let mu = friction_of(model, r, b);
            let (t, bound) = if model.params.rope_segment_contact {
                capstan_bound(ch, s0 + k, mu, load, t, inv_h)
            } else {
                (t, mu * load)
            };
            let vt = (state.particle_velocity[i] - body_point_velocity(state, b, off)).dot(t);
            // The pair's effective mass along the tangent.
            let m = 1.0 / (ch.node_w[i] + body_mobility(bm, off, t));
            let f = (state.particle_friction[i].dot(t) - vt * m * inv_h).clamp(-bound, bound);
            state.particle_friction[i] = t * f;
        }
    }
}

/// The capstan friction of the particle between segments `row − 1` and `row` (the
/// *segments* rope contact, `SolverParams::rope_segment_contact`): the direction it acts
/// along, the rope's own tangent there (the bisector of the two segments; `fallback` when
/// the rope folds back on itself), and its bound, N. Where the rope turns by Δθ at the
/// particle between tensions T₋ and T₊ (both ≥ 0), friction holds |T₊ − T₋| up to
/// (T₋ + T₊)·tanh(μ·Δθ/2), i.e. T₊/T₋ ≤ e^(μ·Δθ): the capstan law over the turn the rope
/// takes at that node, exact for any turn, where Coulomb's μ·N with N = (T₋ + T₊)·sin(Δθ/2)
/// (for T₋ ≈ T₊) falls short at a corner (1.54 against e^(0.3·π/2) = 1.60 over a 90°
/// corner at μ = 0.3). A segment that wraps a corner turns there without friction (its
/// row is a pulley, one tension), so each of its two nodes takes half of that turn into
/// its own Δθ: over a wrap the turns still add up to φ. Zero when the chain does not
/// press the particle on the body (`load`, N, ≤ 0) and neither segment wraps a corner.
fn capstan_bound(
    ch: &ChainScratch,
    row: usize,
    mu: f64,
    load: f64,
    fallback: DVec2,
    inv_h: f64,
) -> (DVec2, f64) {
    let (u0, u1) = (ch.dir_b[row - 1], ch.dir[row]);
    let tangent = (u0 + u1).try_normalize().unwrap_or(fallback);
    let (own, shared) = node_turn(ch, row);
    if load <= 0.0 && shared == 0.0 {
        return (tangent, 0.0);
    }
    let (t0, t1) = (
        (-ch.lambda[row - 1] * inv_h).max(0.0),
        (-ch.lambda[row] * inv_h).max(0.0),
    );
    (tangent, (t0 + t1) * (0.5 * mu * (own + shared)).tanh())
}
