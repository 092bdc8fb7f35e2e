//! Floor friction: Coulomb, static and kinetic, through each body's support points.
//!
//! Per substep and body, on velocities (positions then follow the velocity change × h):
//!
//! 1. **Stick test.** The impulse that stops the body, (P, L) = (−m·v, −I·ω), is shared
//!    among the support points in the load-weighted least-norm way,
//!    fᵢ = (Nᵢ/N)·P + Nᵢ·rᵢ⊥·L / Σⱼ Nⱼ|rⱼ|² (exact because the centre of pressure is the
//!    centre of mass). If every |fᵢ| ≤ μ·Nᵢ·h the floor holds: the body stops exactly, so a
//!    body held by static friction does not creep. μ is μs for a body that was sticking
//!    and μk for one that was sliding (a sliding body stops when kinetic friction can stop
//!    it within the substep).
//! 2. **Sliding.** Otherwise each point feels μk·Nᵢ against its own velocity, summed into
//!    a force and torque on the body and applied implicitly (the velocities at the end of
//!    the substep set the directions; a few fixed-point iterations). Because the points are coupled through the body's mass *and* inertia,
//!    sliding and turning share the friction budget (a box pulled at a corner both slides
//!    and turns), instead of having separate linear and angular caps.
//!
//! Rope particles: each feels μ_floor·m·g against its velocity, the same way.

use crate::model::Model;
use crate::state::State;
use crate::world::{perp, Scratch};
use crate::DVec2;

pub(crate) fn solve_floor_friction(
    model: &Model,
    state: &mut State,
    scratch: &mut Scratch,
    h: f64,
) {
    let g = model.params.gravity;
    for (b, bm) in model.bodies.iter().enumerate() {
        if bm.is_fixed() || bm.support_points.is_empty() {
            continue;
        }
        let v0 = state.body_velocity[b];
        let w0 = state.body_angular_velocity[b];
        if v0 == DVec2::ZERO && w0 == 0.0 {
            state.body_sliding[b] = false;
            continue;
        }
        let rot = DVec2::from_angle(state.body_angle[b]);
        let ff = bm.floor_friction;
        let mu = if state.body_sliding[b] {
            ff.kinetic_coeff
        } else {
            ff.static_coeff
        };
        // 1. Stick test on the least-norm distribution.
        let total: f64 = bm.support_loads.iter().sum();
        let spin: f64 = bm
            .support_points
            .iter()
            .zip(&bm.support_loads)
            .map(|(p, n)| n * p.length_squared())
            .sum();
        let p_per_n = -v0 * (bm.mass / total);
        let l_per_spin = -w0 * bm.inertia / spin;
        let budget = mu * h;
        let holds = bm.support_points.iter().all(|&p| {
            let r = rot.rotate(p);
            (p_per_n + perp(r) * l_per_spin).length() <= budget
        });
        if holds {
            state.body_velocity[b] = DVec2::ZERO;
            state.body_angular_velocity[b] = 0.0;
            state.body_position[b] -= v0 * h;
            state.body_angle[b] -= w0 * h;
            state.body_sliding[b] = false;
            continue;
        }
        // 2. Kinetic: the implicit friction step ξ = ξ₀ − h·M⁻¹·F(ξ), where F sums
        // μk·Nᵢ against each point's velocity, by fixed-point iteration (Jacobi over the
        // points, so no point order biases the result).
        state.body_sliding[b] = true;
        let (im, ii) = (bm.inv_mass, bm.inv_inertia);
        let mut v = v0;
        let mut w = w0;
        for _ in 0..model.params.floor_iterations {
            let mut force = DVec2::ZERO;
            let mut torque = 0.0;
            for (&p, &load) in bm.support_points.iter().zip(&bm.support_loads) {
                let r = rot.rotate(p);
                let vp = v + perp(r) * w;
                let s = vp.length();
                if s > 0.0 {
                    let f = -vp * (ff.kinetic_coeff * load / s);
                    force += f;
                    torque += geom::cross(r, f);
                }
            }
            v = v0 + force * (im * h);
            w = w0 + torque * (ii * h);
        }
        // Friction cannot reverse the motion: if it would, the body stops.
        if v.dot(v0) * bm.mass + w * w0 * bm.inertia <= 0.0 {
            v = DVec2::ZERO;
            w = 0.0;
            state.body_sliding[b] = false;
        }
        state.body_velocity[b] = v;
        state.body_angular_velocity[b] = w;
        state.body_position[b] += (v - v0) * h;
        state.body_angle[b] += (w - w0) * h;
    }
    // Rope particles on the floor.
    // The impulse is bounded by μ·m·g·h and, like the chain's own, moves the particle with
    // its stabilised mass (see `rope`): under tension that mass is several times m, and a
    // bound on the velocity change alone let the floor hold 3.4× its Coulomb force in
    // tension (once the rope's strain was right, a 70 N rope read up to 71.1 N along it).
    for r in &model.ropes {
        for i in r.first..r.first + r.nodes() {
            if model.particle_inv_mass[i] == 0.0 {
                continue;
            }
            let dv_max =
                r.floor_friction * g * h * model.particle_mass[i] * scratch.chain.particle_w(i);
            let v = state.particle_velocity[i];
            let s = v.length();
            let dv = if s <= dv_max { -v } else { -v * (dv_max / s) };
            state.particle_velocity[i] += dv;
            state.particle_position[i] += dv * h;
        }
    }
}
