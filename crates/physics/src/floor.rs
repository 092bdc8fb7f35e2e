//! Floor friction: Coulomb, static and kinetic, through each body's support points.
//!
//! Per substep and body, on velocities (positions then follow the velocity change × h), the
//! implicit Coulomb step: support-point impulses pᵢ, each within μ·Nᵢ·h, that leave the
//! body with the least kinetic energy (the principle of maximum dissipation). At its
//! solution each point that still slides feels its full μ·Nᵢ exactly against its own
//! velocity, and the body stops when the floor can stop it within the substep. Because the
//! points are coupled through the body's mass *and* inertia, sliding and turning share the
//! friction budget (a box pulled at a corner both slides and turns), instead of having
//! separate linear and angular caps.
//!
//! 1. **Stick test.** The impulse that stops the body, (P, L) = (−m·v, −I·ω), is shared
//!    among the support points in the load-weighted least-norm way,
//!    fᵢ = (Nᵢ/N)·P + Nᵢ·rᵢ⊥·L / Σⱼ Nⱼ|rⱼ|² (exact because the centre of pressure is the
//!    centre of mass), on top of the impulses the points gave in the last substep
//!    ([`State::body_floor_impulse`]: a body held by the same load as then), and if that
//!    fails alone. If every point stays within μ·Nᵢ·h the floor holds: the body stops
//!    exactly, so a body held by static friction does not creep. μ is μs for a body that
//!    was sticking and μk for one that was sliding (a sliding body stops when kinetic
//!    friction can stop it within the substep).
//! 2. **The points' solve.** Otherwise projected Gauss–Seidel over the points, from the
//!    last substep's impulses, finds them with the same μ; after each sweep the stick test
//!    is asked again of the motion left, on top of the impulses found so far (the
//!    least-norm share is not the only way to stop a body that both slides and turns, and
//!    in the three-box loop a held box often needs another). If it holds the body stops
//!    exactly; if the sweeps converge first the body slides, and a body that was sticking
//!    breaks away and is solved again with μk.
//!
//! The points' solve, not a fixed-point iteration of the sliding step
//! (v ← v₀ − h·M⁻¹·F(v), F summing μk·Nᵢ against each point's velocity): at a few mm/s
//! with a little spin that map is discontinuous and does not converge; it flips the spin
//! and takes off as little as 80 % of μk·m·g, so a pull below μk·m·g keeps a body sliding
//! at 2-4 mm/s for ever (the three-box loop with 8 kg boxes, and one box pushed at
//! 0.8·μk·m·g: `validation::kinetic_hold`).
//!
//! **Floor patches** ([`crate::FloorPatch`]): a support point inside a patch has its μs and
//! μk multiplied by the patch's scale, which is the same as its load Nᵢ weighing kᵢ·Nᵢ in the
//! friction budget only (its share of the weight does not change). The stick test's share
//! is then weighted by wᵢ = kᵢ·Nᵢ about the centre of friction c = Σ wᵢ·rᵢ / Σ wᵢ, no longer
//! the centre of mass: fᵢ = (wᵢ/W)·P + wᵢ·(rᵢ − c)⊥·(L − c × P) / Σ wⱼ|rⱼ − c|², which
//! gives the body exactly the momentum P and angular momentum L (and is the least-norm
//! share in the weights 1/wᵢ). A body none of whose points lies in a patch, or one not
//! [`crate::BodyDef::on_floor_patches`], is solved exactly as without patches.
//!
//! Rope particles: each feels μ_floor·m·g against its velocity, the same way, with μ_floor
//! times the multiplier of the patch it lies in.

use crate::model::{BodyModel, Model};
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
        let p = &mut state.body_floor_impulse[b][..];
        if v0 == DVec2::ZERO && w0 == 0.0 {
            state.body_sliding[b] = false;
            p.iter_mut().for_each(|p| *p = DVec2::ZERO);
            continue;
        }
        let rot = scratch.rotations.of(b, state.body_angle[b]);
        let n = bm.support_points.len();
        let arms = &mut scratch.floor_arm[..n];
        for (a, &q) in arms.iter_mut().zip(&bm.support_points) {
            *a = rot.rotate(q);
        }
        let patched = bm.on_floor_patches && !model.floor_patches.is_empty() && {
            let at = state.body_position[b];
            let w = &mut scratch.floor_load[..n];
            let mut any = false;
            for ((wi, &load), &r) in w.iter_mut().zip(&bm.support_loads).zip(arms.iter()) {
                let k = crate::FloorPatch::scale_at(&model.floor_patches, at + r);
                any |= k != 1.0;
                *wi = k * load;
            }
            any
        };
        let body = if patched {
            Support::weighted(bm, arms, &scratch.floor_load[..n])
        } else {
            Support::new(bm, arms)
        };
        if body.total <= 0.0 {
            // Every support point on a frictionless patch: nothing holds the body.
            state.body_sliding[b] = true;
            p.iter_mut().for_each(|p| *p = DVec2::ZERO);
            continue;
        }
        let ff = bm.floor_friction;
        let sliding = state.body_sliding[b];
        let mu = if sliding {
            ff.kinetic_coeff
        } else {
            ff.static_coeff
        };
        let sweeps = model.params.floor_iterations;
        // 1. Stick test: on the last substep's impulses (a body held by the same load as
        // then), then on the least-norm share alone.
        body.clamp(p, mu * h);
        let can_stop = body.can_stop(v0, w0, mu * h);
        let mut held = false;
        if can_stop {
            let warm = &mut scratch.floor_warm[..p.len()];
            warm.copy_from_slice(p);
            let (v, w) = body.after(p, v0, w0);
            held = body.try_stop(p, v, w, mu * h);
            if !held {
                p.iter_mut().for_each(|p| *p = DVec2::ZERO);
                held = body.try_stop(p, v0, w0, mu * h);
                if !held {
                    p.copy_from_slice(warm);
                }
            }
        }
        let slide = if held {
            None
        } else {
            // 2. The points' solve, from the last substep's impulses; a body that was
            // sticking and breaks away slides with μk (which cannot stop it either).
            match body.solve(p, v0, w0, mu * h, sweeps, can_stop) {
                Some(_) if !sliding => {
                    let budget = ff.kinetic_coeff * h;
                    body.clamp(p, budget);
                    body.solve(p, v0, w0, budget, sweeps, false)
                }
                slide => slide,
            }
        };
        let (v, w) = slide.unwrap_or((DVec2::ZERO, 0.0));
        state.body_sliding[b] = slide.is_some();
        state.body_velocity[b] = v;
        state.body_angular_velocity[b] = w;
        state.body_position[b] += (v - v0) * h;
        state.body_angle[b] += (w - w0) * h;
    }
    // Rope particles on the floor.
    // The impulse is bounded by μ·m·g·h and, like the chain's own, moves the particle with
    // its stabilised mass (see `rope`): under tension that mass is several times m, and a
    // bound on the velocity change alone lets the floor hold 3.4× its Coulomb force in
    // tension (a 70 N rope reads up to 71.1 N along it).
    for r in &model.ropes {
        for i in r.first..r.first + r.nodes() {
            if model.particle_inv_mass[i] == 0.0 {
                continue;
            }
            let scale =
                crate::FloorPatch::scale_at(&model.floor_patches, state.particle_position[i]);
            let dv_max = r.floor_friction
                * scale
                * g
                * h
                * model.particle_mass[i]
                * scratch.chain.particle_w(i);
            let v = state.particle_velocity[i];
            let s = v.length();
            let dv = if s <= dv_max { -v } else { -v * (dv_max / s) };
            state.particle_velocity[i] += dv;
            state.particle_position[i] += dv * h;
        }
    }
}

/// A body's support points as the floor's solve sees them: world-frame arms, loads, mass.
struct Support<'a> {
    arms: &'a [DVec2],
    /// Each point's Gauss–Seidel step, 1/(1/m + |r|²/I), kg.
    steps: &'a [f64],
    loads: &'a [f64],
    mass: f64,
    inertia: f64,
    inv_mass: f64,
    inv_inertia: f64,
    /// Σ Nᵢ, N; Σ Nᵢ·|rᵢ|, N·m; Σ Nᵢ·|rᵢ − c|², N·m² (loads weighted by floor patches).
    total: f64,
    reach: f64,
    spin: f64,
    /// The centre of friction c, world-frame arm from the centre of mass, m, when floor
    /// patches move it off the centre of mass; `None`: at it (c = 0).
    centre: Option<DVec2>,
}

impl<'a> Support<'a> {
    fn new(bm: &'a BodyModel, arms: &'a [DVec2]) -> Self {
        let loads = &bm.support_loads[..];
        Self {
            arms,
            steps: &bm.support_steps,
            loads,
            mass: bm.mass,
            inertia: bm.inertia,
            inv_mass: bm.inv_mass,
            inv_inertia: bm.inv_inertia,
            total: bm.support_total,
            reach: arms.iter().zip(loads).map(|(r, n)| n * r.length()).sum(),
            spin: arms
                .iter()
                .zip(loads)
                .map(|(r, n)| n * r.length_squared())
                .sum(),
            centre: None,
        }
    }

    /// The support of `bm` with the points' friction loads `weights` (N: each load times
    /// its floor patch's multiplier) in place of their loads.
    fn weighted(bm: &'a BodyModel, arms: &'a [DVec2], weights: &'a [f64]) -> Self {
        let total: f64 = weights.iter().sum();
        let centre = if total > 0.0 {
            arms.iter()
                .zip(weights)
                .map(|(&r, &w)| r * w)
                .sum::<DVec2>()
                / total
        } else {
            DVec2::ZERO
        };
        Self {
            arms,
            steps: &bm.support_steps,
            loads: weights,
            mass: bm.mass,
            inertia: bm.inertia,
            inv_mass: bm.inv_mass,
            inv_inertia: bm.inv_inertia,
            total,
            reach: arms.iter().zip(weights).map(|(r, w)| w * r.length()).sum(),
            spin: arms
                .iter()
                .zip(weights)
                .map(|(&r, w)| w * (r - centre).length_squared())
                .sum(),
            centre: Some(centre),
        }
    }

    /// Clamps each impulse in `p` to μ·Nᵢ·h (`budget` = μ·h).
    fn clamp(&self, p: &mut [DVec2], budget: f64) {
        for (pi, &load) in p.iter_mut().zip(self.loads) {
            *pi = pi.clamp_length_max(budget * load);
        }
    }

    /// The body's velocity and angular velocity after the impulses `p` from (`v0`, `w0`).
    fn after(&self, p: &[DVec2], v0: DVec2, w0: f64) -> (DVec2, f64) {
        let (mut v, mut w) = (v0, w0);
        for (&r, &pi) in self.arms.iter().zip(p) {
            v += pi * self.inv_mass;
            w += geom::cross(r, pi) * self.inv_inertia;
        }
        (v, w)
    }

    /// Whether the floor could stop a body moving at (`v0`, `w0`) at all: the momentum and
    /// the angular momentum each within what all the points together give,
    /// m·|v| ≤ μ·h·Σ Nᵢ and I·|ω| ≤ μ·h·Σ Nᵢ·|rᵢ| (`budget` = μ·h), both necessary.
    fn can_stop(&self, v0: DVec2, w0: f64, budget: f64) -> bool {
        let limit = budget * (1.0 + STOP_ROUNDING);
        self.mass * v0.length() <= limit * self.total
            && self.inertia * w0.abs() <= limit * self.reach
    }

    /// Whether the floor can stop a body that, after the impulses `p` (N·s), still moves at
    /// (`v`, `w`): the least-norm share of the impulse that stops it (see the module
    /// documentation), added to `p`, must keep every point within μ·Nᵢ·h (`budget` = μ·h),
    /// up to [`STOP_ROUNDING`]. If it can, `p` becomes those stopping impulses.
    fn try_stop(&self, p: &mut [DVec2], v: DVec2, w: f64, budget: f64) -> bool {
        let p_per_n = -v * (self.mass / self.total);
        let (c, l_per_spin) = match self.centre {
            None => (DVec2::ZERO, -w * self.inertia / self.spin),
            // A spin of 0 (all the friction at one point) cannot stop a turn: the points'
            // solve takes the body.
            Some(_) if self.spin <= 0.0 => return false,
            Some(c) => (
                c,
                (-w * self.inertia - geom::cross(c, -v * self.mass)) / self.spin,
            ),
        };
        let limit = budget * (1.0 + STOP_ROUNDING);
        let share = |r: DVec2, load: f64| (p_per_n + perp(r - c) * l_per_spin) * load;
        let ok = self
            .arms
            .iter()
            .zip(self.loads)
            .zip(p.iter())
            .all(|((&r, &load), &pi)| (pi + share(r, load)).length() <= limit * load);
        if ok {
            for ((&r, &load), pi) in self.arms.iter().zip(self.loads).zip(p.iter_mut()) {
                *pi += share(r, load);
            }
        }
        ok
    }

    /// The implicit Coulomb step of the body on its support points: the impulses pᵢ, each
    /// within μ·Nᵢ·h (`budget` = μ·h), that minimise its kinetic energy after the substep,
    /// ½‖ξ‖²_M with ξ = ξ₀ + M⁻¹ Σ Jᵢᵀ pᵢ. Projected Gauss–Seidel over the points from the
    /// impulses in `p` (updated in place): each point's step is 1/λ_max of its 2 × 2
    /// mobility (1/m + |r|²/I), a scalar, so that at the fixed point each saturated impulse
    /// is exactly against its point's velocity. At most `sweeps` sweeps; after each, if
    /// `may_stop`, the stick test on what is left. Returns `None` when the floor stops the
    /// body (`p` then holds the stopping impulses), else its velocity and angular velocity.
    fn solve(
        &self,
        p: &mut [DVec2],
        v0: DVec2,
        w0: f64,
        budget: f64,
        sweeps: usize,
        may_stop: bool,
    ) -> Option<(DVec2, f64)> {
        let (im, ii) = (self.inv_mass, self.inv_inertia);
        let (mut v, mut w) = self.after(p, v0, w0);
        // A sweep's change, as a point at the body's radius of gyration sees it, against
        // what the whole budget μ·N·h changes the speed by.
        let gyration2 = self.inertia * im;
        let fraction = if may_stop {
            STOP_TOLERANCE
        } else {
            SLIDE_TOLERANCE
        };
        let tol = fraction * budget * self.total * im;
        for _ in 0..sweeps {
            let (v_start, w_start) = (v, w);
            for (((&r, &load), &step), pi) in self
                .arms
                .iter()
                .zip(self.loads)
                .zip(self.steps)
                .zip(p.iter_mut())
            {
                let vp = v + perp(r) * w;
                let next = (*pi - vp * step).clamp_length_max(budget * load);
                let d = next - *pi;
                *pi = next;
                v += d * im;
                w += geom::cross(r, d) * ii;
            }
            if may_stop && self.try_stop(p, v, w, budget) {
                return None;
            }
            let change2 = (v - v_start).length_squared() + (w - w_start).powi(2) * gyration2;
            if change2 <= tol * tol {
                break;
            }
        }
        Some((v, w))
    }
}

/// How far past μ·Nᵢ·h, relatively, a point's impulse may go when the stick test completes
/// the points' solve. A body held at its limit has points at exactly μ·Nᵢ·h; what the
/// sweeps leave of its motion (10⁻⁹ of it or less) would otherwise push them past it by
/// rounding and break the body away.
const STOP_ROUNDING: f64 = 1e-9;

/// The points' solve stops when a sweep changes the body's velocity by no more than this
/// fraction of what its whole friction budget μ·N·h changes it by: for a body the floor
/// might stop, so that one it can hold is not let go for want of sweeps (the stick test
/// after each sweep ends the solve then)...
const STOP_TOLERANCE: f64 = 1e-12;

/// ... and for one it cannot stop this substep (its momentum or angular momentum beyond
/// what all the points give), whose velocity it only has to get right.
const SLIDE_TOLERANCE: f64 = 1e-6;
