//! The physical laws the world must reproduce, each run as an experiment against its analytic
//! value and reported as one [`LawRow`]. The same functions back `tests/it/laws.rs` (which
//! asserts on [`LawRow::pass`]) and `cordon validate` (which prints [`all`]), so what is
//! tested is what is reported.
//!
//! # Rows, errors and tolerances
//!
//! Every row holds `expected`, `measured`, `rel_error` and `tolerance` in the units named at
//! the end of its `law` text, and `pass` is exactly "`measured` is finite, `rel_error ≤
//! tolerance`, and the experiment's side conditions (listed in `note` when they fail) hold".
//! Two kinds of row:
//! - **relative** (the expected value is not zero: an acceleration, a ratio, a length):
//!   `rel_error = |measured − expected| / |expected|` and `tolerance` is a fraction (0.02 =
//!   2 %);
//! - **absolute** (the expected value is zero or a yes/no: a drift, an energy rise,
//!   determinism): a relative error is meaningless there, so `rel_error = |measured −
//!   expected|` in the law's own units and `tolerance` is in those units too (1 mm of drift
//!   is `tolerance = 0.001`). The `note` of such a row starts with "absolute".
//!
//! An experiment that cannot run (a build or step error, a rope that never slips) gives a
//! failing row with `measured = NaN` (`null` in JSON) and the reason in `note`; nothing here
//! panics.
//!
//! # Groups
//!
//! Every row belongs to a [`Group`]. [`Group::Law`] rows ([`all`]) are the engine's
//! validated laws: each holds under the default rope model, and `tests/laws.rs` asserts it.
//! [`Group::Resolution`] rows ([`resolution_rows`]) measure whether the rope's answers at
//! the resolution the scenes run (16 substeps, segments of 4-6 cm) are converged: the
//! tightening scene against 4× the substeps and half the segment length, the worst segment
//! strain in a wrap, and the capstan law round a box at the scenes' segment lengths
//! (issue 15). They are open: a failing one shows its measured value, not a widened bound.
//!
//! # Known gaps
//!
//! A row that fails is one of the engine's open problems, not a tolerance to widen. No law
//! row fails under the default rope model. The sliding wraps ([`sliding_wrap`]) are also run
//! under [`RopeModelOptions::CORRECTED`] (damping time 4.17 ms), where they hold too; under
//! [`RopeModelOptions::SWEPT`] (sharp corners and the drift sweep) three of them fail (round
//! a disk at μ = 0.3, 10 % low; round a box's corners at μ = 0 and 0.3; docs/physics.md,
//! *The rope model*).

use crate::{
    scenes, BodyDef, BodyId, DVec2, Drive, MassSpec, PullerDef, PullerId, RopeDef, RopeEnd, RopeId,
    RopeModelOptions, Shape, SolverParams, World, WorldBuilder, STANDARD_GRAVITY,
};
use serde::Serialize;
use std::f64::consts::PI;

/// The rigs' one rope.
const ROPE: RopeId = RopeId::from_index(0);
/// The rigs' first body (the box of the one-box rigs).
const BOX: BodyId = BodyId::from_index(0);

mod resolution;
pub use resolution::{
    capstan_at_resolution, resolution_rows, tightening_convergence, tightening_end,
    tightening_rows, tightening_worst_strain, CapstanMode, Refinement, TighteningEnd,
    RESOLUTION_SEGMENTS, ROBOT_SEGMENT, WRAP_SEGMENT,
};

const G: f64 = STANDARD_GRAVITY;

/// Which kind of row a [`LawRow`] is (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    /// One of the engine's validated laws (a failure is a regression).
    Law,
    /// A convergence measurement at the scenes' resolution (issue 15; open).
    Resolution,
}

/// One law: what it predicts, what the world did, and whether that is within tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawRow {
    /// The law and its experiment, ending with the units of the numbers in parentheses.
    pub law: String,
    /// The analytic value.
    pub expected: f64,
    /// The value the world produced (`NaN` when the experiment could not run).
    pub measured: f64,
    /// `|measured − expected| / |expected|` for a relative row, `|measured − expected|` (in
    /// the law's units) for an absolute row; see the module documentation.
    pub rel_error: f64,
    /// The largest acceptable `rel_error`, in the same sense.
    pub tolerance: f64,
    /// Whether the law holds: `measured` finite, `rel_error ≤ tolerance`, side conditions met.
    pub pass: bool,
    /// The experiment's details and any failed side condition.
    pub note: String,
    /// Whether the row is a validated law or a resolution measurement.
    pub group: Group,
}

/// How a row's error is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scale {
    /// `|measured − expected| / |expected|`.
    Relative,
    /// `|measured − expected|`, in the law's units.
    Absolute,
}

/// What an experiment measured.
struct Measured {
    value: f64,
    note: String,
    /// Side conditions that failed.
    violations: Vec<String>,
}

impl Measured {
    fn new(value: f64, note: String) -> Self {
        Self {
            value,
            note,
            violations: Vec::new(),
        }
    }

    /// Records `what` as a failed side condition unless `ok`.
    fn require(mut self, ok: bool, what: impl FnOnce() -> String) -> Self {
        if !ok {
            self.violations.push(what());
        }
        self
    }
}

/// Builds a row from an experiment's outcome.
fn row(
    law: String,
    expected: f64,
    tolerance: f64,
    scale: Scale,
    outcome: Result<Measured, String>,
) -> LawRow {
    let prefix = match scale {
        Scale::Relative => String::new(),
        Scale::Absolute => "absolute: rel_error = |measured − expected|; ".to_string(),
    };
    match outcome {
        Ok(m) => {
            let diff = (m.value - expected).abs();
            let rel_error = match scale {
                Scale::Relative => diff / expected.abs(),
                Scale::Absolute => diff,
            };
            let pass = m.value.is_finite() && rel_error <= tolerance && m.violations.is_empty();
            let mut note = format!("{prefix}{}", m.note);
            for v in &m.violations {
                note.push_str("; FAILED: ");
                note.push_str(v);
            }
            LawRow {
                law,
                expected,
                measured: m.value,
                rel_error,
                tolerance,
                pass,
                note,
                group: Group::Law,
            }
        }
        Err(reason) => LawRow {
            law,
            expected,
            measured: f64::NAN,
            rel_error: f64::NAN,
            tolerance,
            pass: false,
            note: format!("{prefix}experiment could not run: {reason}"),
            group: Group::Law,
        },
    }
}

fn build(b: WorldBuilder) -> Result<World, String> {
    b.build().map_err(|e| format!("build: {e}"))
}

fn steps(w: &mut World, n: usize) -> Result<(), String> {
    w.step_n(n).map_err(|e| format!("step: {e}"))
}

/// The box of the friction laws: 0.5 × 0.4 m, `mass` kg, at the origin.
fn one_box(mass: f64, mu_s: f64, mu_k: f64) -> Result<World, String> {
    let mut b = WorldBuilder::new();
    b.add_body(
        BodyDef::rectangle(0.5, 0.4, mass, DVec2::ZERO, 0.0).with_floor_friction(mu_s, mu_k),
    );
    build(b)
}

/// Box mass and floor friction of the friction laws.
const BOX_MASS: f64 = 10.0;
const MU_S: f64 = 0.5;
const MU_K: f64 = 0.4;

/// Static friction holds a 10 kg box pulled at 0.99·μs·m·g: its drift over 10 s is 0
/// (absolute, tolerance 1 mm).
pub fn static_hold() -> LawRow {
    let f = 0.99 * MU_S * BOX_MASS * G;
    let outcome = (|| {
        let mut w = one_box(BOX_MASS, MU_S, MU_K)?;
        w.set_body_wrench(BOX, DVec2::new(f, 0.0), 0.0);
        let n = (10.0 / w.model().params.timestep).round() as usize;
        steps(&mut w, n)?;
        let drift = w.state().body_position[0].length();
        Ok(Measured::new(
            drift,
            format!(
                "10 kg box, μs = {MU_S}, μk = {MU_K}, F = {f:.3} N = 0.99·μs·m·g for 10 s ({n} steps)"
            ),
        ))
    })();
    row(
        "static hold below μs·m·g: drift in 10 s at F = 0.99·μs·m·g (m)".into(),
        0.0,
        1e-3,
        Scale::Absolute,
        outcome,
    )
}

/// The pull factors (F / μs·m·g) of [`kinetic_acceleration`] in [`all`].
pub const KINETIC_PULL_FACTORS: [f64; 3] = [1.01, 1.2, 2.0];

/// Above μs·m·g a 10 kg box (μs 0.5, μk 0.4) pulled at `pull_factor`·μs·m·g breaks away and
/// accelerates at (F − μk·m·g)/m, measured from its velocity change over the second 1 s
/// (tolerance 2 %); it must not drift sideways.
pub fn kinetic_acceleration(pull_factor: f64) -> LawRow {
    let f = pull_factor * MU_S * BOX_MASS * G;
    let expected = (f - MU_K * BOX_MASS * G) / BOX_MASS;
    let outcome = (|| {
        let mut w = one_box(BOX_MASS, MU_S, MU_K)?;
        w.set_body_wrench(BOX, DVec2::new(f, 0.0), 0.0);
        let n = (1.0 / w.model().params.timestep).round() as usize;
        steps(&mut w, n)?;
        let v1 = w.state().body_velocity[0].x;
        steps(&mut w, n)?;
        let v2 = w.state().body_velocity[0].x;
        let a = (v2 - v1) / (n as f64 * w.model().params.timestep);
        let vy = w.state().body_velocity[0].y;
        Ok(Measured::new(
            a,
            format!("10 kg box, μs = {MU_S}, μk = {MU_K}, F = {f:.3} N, a from v(2 s) − v(1 s)"),
        )
        .require(vy.abs() < 1e-9, || {
            format!("sideways velocity {vy:e} m/s (≥ 1e-9)")
        }))
    })();
    row(
        format!("kinetic acceleration (F − μk·m·g)/m at F = {pull_factor}·μs·m·g (m/s²)"),
        expected,
        0.02,
        Scale::Relative,
        outcome,
    )
}

/// A box sliding at 1 m/s (μk 0.4) decelerates at μk·g and stops after v²/(2·μk·g)
/// (tolerance 2 %), then stays exactly still.
pub fn kinetic_stopping_distance() -> LawRow {
    let v0 = 1.0;
    let expected = v0 * v0 / (2.0 * MU_K * G);
    let outcome = (|| {
        let mut b = WorldBuilder::new();
        b.add_body(
            BodyDef::rectangle(0.5, 0.4, BOX_MASS, DVec2::ZERO, 0.3)
                .with_floor_friction(MU_S, MU_K)
                .with_velocity(DVec2::new(v0, 0.0), 0.0),
        );
        let mut w = build(b)?;
        let n = (1.0 / w.model().params.timestep).round() as usize;
        steps(&mut w, n)?;
        let d = w.state().body_position[0].length();
        let v = w.state().body_velocity[0];
        Ok(
            Measured::new(d, format!("10 kg box at 1 m/s, μk = {MU_K}, after 1 s"))
                .require(v == DVec2::ZERO, || format!("still moving after 1 s: {v}")),
        )
    })();
    row(
        "kinetic deceleration: stopping distance v²/(2·μk·g) from 1 m/s (m)".into(),
        expected,
        0.02,
        Scale::Relative,
        outcome,
    )
}

/// Kinetic friction stops a box it can hold, however slowly it slides and turns: a 10 kg box
/// sliding at 5 mm/s and turning at 0.02 rad/s (μs 0.5, μk 0.4), pushed through its centre
/// along its motion at 0.8·μk·m·g, stops within milliseconds (at rest at 0.05 s; the net
/// 0.2·μk·m·g stops it in 6.4 ms) and stays still: its drift
/// from 1 s to 10 s is 0 (absolute, tolerance 1 mm). (Fixed-point iteration of the sliding
/// step kept it sliding at 2.5 mm/s for ever: at a few mm/s with a little spin it took off
/// only part of μk·m·g.)
pub fn kinetic_hold() -> LawRow {
    let f = 0.8 * MU_K * BOX_MASS * G;
    let outcome = (|| {
        let mut b = WorldBuilder::new();
        b.add_body(
            BodyDef::rectangle(0.5, 0.4, BOX_MASS, DVec2::ZERO, 0.0)
                .with_floor_friction(MU_S, MU_K)
                .with_velocity(DVec2::new(0.005, 0.0), 0.02),
        );
        let mut w = build(b)?;
        w.set_body_wrench(BOX, DVec2::new(f, 0.0), 0.0);
        let n = (1.0 / w.model().params.timestep).round() as usize;
        // The net 0.2·μk·m·g stops 5 mm/s in 6.4 ms: at rest after three 1/60 s steps.
        steps(&mut w, 3)?;
        let early = (
            w.state().body_velocity[0],
            w.state().body_angular_velocity[0],
        );
        steps(&mut w, n - 3)?;
        let x1 = w.state().body_position[0];
        steps(&mut w, 9 * n)?;
        let s = w.state();
        let drift = s.body_position[0].distance(x1);
        let (v, om) = (s.body_velocity[0], s.body_angular_velocity[0]);
        Ok(Measured::new(
            drift,
            format!(
                "10 kg box at 5 mm/s and 0.02 rad/s, μs = {MU_S}, μk = {MU_K}, F = {f:.3} N = 0.8·μk·m·g, from 1 s to 10 s"
            ),
        )
        .require(early.0 == DVec2::ZERO && early.1 == 0.0, || {
            format!(
                "still moving at 0.05 s: v = {} m/s, ω = {} rad/s",
                early.0, early.1
            )
        })
        .require(v == DVec2::ZERO && om == 0.0, || {
            format!("still moving at 10 s: v = {v} m/s, ω = {om} rad/s")
        }))
    })();
    row(
        "kinetic hold: drift in 1-10 s, box at 5 mm/s, 0.02 rad/s, F = 0.8·μk·m·g (m)".into(),
        0.0,
        1e-3,
        Scale::Absolute,
        outcome,
    )
}

/// A 0.2 m, 30 kg disk spinning at 10 rad/s (μk 0.4) decelerates at (4/3)·μk·g/R (uniform
/// pressure) through its ring of support points (tolerance 2 %), without moving its centre.
pub fn spin_down() -> LawRow {
    let (r, w0) = (0.2, 10.0);
    let expected = 4.0 / 3.0 * MU_K * G / r;
    let outcome = (|| {
        let mut b = WorldBuilder::new();
        b.add_body(
            BodyDef::disk(r, 30.0, DVec2::ZERO)
                .with_floor_friction(MU_S, MU_K)
                .with_velocity(DVec2::ZERO, w0),
        );
        let mut w = build(b)?;
        let n = 6;
        steps(&mut w, n)?;
        let w1 = w.state().body_angular_velocity[0];
        steps(&mut w, n)?;
        let w2 = w.state().body_angular_velocity[0];
        let alpha = (w1 - w2) / (n as f64 * w.model().params.timestep);
        let moved = w.state().body_position[0].length();
        Ok(Measured::new(
            alpha,
            format!("disk R = {r} m, 30 kg, ω₀ = {w0} rad/s, μk = {MU_K}, over 0.1 s"),
        )
        .require(moved < 1e-12, || format!("centre moved {moved:e} m")))
    })();
    row(
        "spin-down of a disk (4/3)·μk·g/R (rad/s²)".into(),
        expected,
        0.02,
        Scale::Relative,
        outcome,
    )
}

/// The friction multiplier of the patch in [`floor_patch`].
pub const PATCH_SCALE: f64 = 0.5;
/// The radius of that patch, centred on the box's start, m: the sliding box (about 2 m in
/// 2 s) stays on it.
const PATCH_RADIUS_M: f64 = 10.0;

/// A 10 kg box (μs 0.5, μk 0.4) wholly on a floor patch of multiplier k = [`PATCH_SCALE`]
/// feels its friction scaled by k: pulled at 0.99·k·μs·m·g it holds still for 2 s (side
/// condition: drift below 1 µm), and at 1.2·k·μs·m·g it accelerates at (F − k·μk·m·g)/m,
/// measured from its velocity change over the second 1 s (tolerance 2 %).
pub fn floor_patch() -> LawRow {
    let k = PATCH_SCALE;
    let f_hold = 0.99 * k * MU_S * BOX_MASS * G;
    let f_slide = 1.2 * k * MU_S * BOX_MASS * G;
    let expected = (f_slide - k * MU_K * BOX_MASS * G) / BOX_MASS;
    let on_patch = || {
        let mut b = WorldBuilder::new();
        b.add_body(
            BodyDef::rectangle(0.5, 0.4, BOX_MASS, DVec2::ZERO, 0.0)
                .with_floor_friction(MU_S, MU_K),
        );
        b.add_floor_patch(crate::FloorPatch {
            centre: DVec2::ZERO,
            radius: PATCH_RADIUS_M,
            scale: k,
        });
        build(b)
    };
    let outcome = (|| {
        let mut w = on_patch()?;
        w.set_body_wrench(BOX, DVec2::new(f_hold, 0.0), 0.0);
        let n = (1.0 / w.model().params.timestep).round() as usize;
        steps(&mut w, 2 * n)?;
        let drift = w.state().body_position[0].length();
        let mut w = on_patch()?;
        w.set_body_wrench(BOX, DVec2::new(f_slide, 0.0), 0.0);
        steps(&mut w, n)?;
        let v1 = w.state().body_velocity[0].x;
        steps(&mut w, n)?;
        let v2 = w.state().body_velocity[0].x;
        let a = (v2 - v1) / (n as f64 * w.model().params.timestep);
        Ok(Measured::new(
            a,
            format!(
                "10 kg box, μs = {MU_S}, μk = {MU_K}, on a patch of {k} (r = {PATCH_RADIUS_M} m): F = {f_slide:.3} N, a from v(2 s) − v(1 s); at {f_hold:.3} N it drifted {drift:.1e} m in 2 s"
            ),
        )
        .require(drift < 1e-6, || {
            format!("drifted {drift:e} m at 0.99·k·μs·m·g (≥ 1e-6)")
        }))
    })();
    row(
        format!(
            "floor patch ×{k}: held at 0.99·k·μs·m·g, kinetic acceleration (F − k·μk·m·g)/m at F = 1.2·k·μs·m·g (m/s²)"
        ),
        expected,
        0.02,
        Scale::Relative,
        outcome,
    )
}

/// The friction coefficients of [`capstan`] in [`all`].
pub const CAPSTAN_MUS: [f64; 2] = [0.1, 0.3];
/// The wrap angles of [`capstan`] in [`all`], degrees.
pub const CAPSTAN_ANGLES_DEG: [f64; 3] = [90.0, 180.0, 360.0];

/// A rope along `path` from puller `ends.0` to puller `ends.1`, rope–body friction `mu`, no
/// floor friction (the wrap experiments measure the body's friction alone), radius m.
fn rope_between_pullers(
    path: Vec<DVec2>,
    segments: usize,
    (start, end): (PullerId, PullerId),
    mu: f64,
    radius: f64,
) -> RopeDef {
    let mut rope =
        RopeDef::new(path, segments).with_ends(RopeEnd::Puller(start), RopeEnd::Puller(end));
    rope.body_friction = mu;
    rope.floor_friction = 0.0;
    rope.radius = radius;
    rope
}

/// Rope over a fixed 0.25 m drum, 50 N on the high side: (T_low, T_high) measured from the
/// multipliers at the onset of slip, while the low side's force is lowered slowly from 50 N.
fn capstan_onset(mu: f64, phi: f64) -> Result<(f64, f64), String> {
    let (drum, rope_r) = (0.25, 0.003);
    let rc = drum + rope_r;
    let f_high = 50.0;
    let straight = 0.5;
    let seg = 0.015;
    let mut path = vec![DVec2::new(-straight, -rc)];
    let arc_n = ((phi * rc) / seg).ceil() as usize;
    for k in 0..=arc_n {
        let a = -PI / 2.0 + phi * k as f64 / arc_n as f64;
        path.push(DVec2::from_angle(a) * rc);
    }
    let exit = -PI / 2.0 + phi;
    let tangent = DVec2::new(-exit.sin(), exit.cos());
    let p_end = DVec2::from_angle(exit) * rc + tangent * straight;
    path.push(p_end);
    let arc: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let segments = (arc / seg).round() as usize;

    let mut b = WorldBuilder::new();
    b.add_body(BodyDef::new(
        Shape::Disk { radius: drum },
        MassSpec::Fixed,
        DVec2::ZERO,
        0.0,
    ));
    let low = b.add_puller(PullerDef::new(
        path[0],
        Drive::Force(DVec2::new(-f_high, 0.0)),
    ));
    let high = b.add_puller(PullerDef::new(p_end, Drive::Force(tangent * f_high)));
    b.add_rope(rope_between_pullers(
        path,
        segments,
        (low, high),
        mu,
        rope_r,
    ));
    let mut w = build(b)?;
    // Settle with equal forces (friction holds any tension difference up to the capstan).
    steps(&mut w, 30)?;
    // Lower the low side geometrically, 0.4 % per step (≈ 0.25/s in log).
    let rate = 0.004;
    let mut f_low = f_high;
    let n = w.model().ropes[0].segments;
    // Onset of slip: the high end has slid `SLID` along its pull since the lowering began
    // (gross slip: the rope's elastic give over this range is under 0.5 mm). A speed
    // threshold (1 mm/s) was crossed by tension noise of ±0.1 N on the 1 kg rig before any
    // slip. The measurement is the (T_low, T_high) of two steps before.
    const SLID: f64 = 0.005;
    let start = w.state().puller_position[high.index()];
    let mut recent = [(f64::NAN, f64::NAN); 3];
    for k in 0..6000 {
        f_low *= 1.0 - rate;
        w.set_puller_drive(low, Drive::Force(DVec2::new(-f_low, 0.0)));
        steps(&mut w, 1)?;
        let t = w.segment_tension(ROPE);
        recent.rotate_left(1);
        recent[2] = (t[0], t[n - 1]);
        let slid = (w.state().puller_position[high.index()] - start).dot(tangent);
        if slid > SLID {
            // Two steps back (or the first step, if the rope slipped at once).
            return Ok(if k >= 2 { recent[0] } else { recent[2 - k] });
        }
    }
    Err(format!(
        "the rope never slipped (low side lowered to {f_low:.3} N)"
    ))
}

/// The capstan law T_high/T_low = e^(μφ) for a rope wrapped `phi_deg` degrees round a fixed
/// drum with rope–drum friction `mu`, from the segment tensions at the onset of slip
/// (tolerance 5 %).
pub fn capstan(mu: f64, phi_deg: f64) -> LawRow {
    let phi = phi_deg.to_radians();
    let expected = (mu * phi).exp();
    let outcome = capstan_onset(mu, phi).map(|(t_low, t_high)| {
        Measured::new(
            t_high / t_low,
            format!(
                "drum R = 0.25 m, 50 N high side, low side lowered 0.4 %/step; at onset \
                 (the high end slid 5 mm) T_high = {t_high:.3} N, T_low = {t_low:.3} N"
            ),
        )
    });
    row(
        format!("capstan ratio T_high/T_low = e^(μφ), μ = {mu}, φ = {phi_deg}° (ratio)"),
        expected,
        0.05,
        Scale::Relative,
        outcome,
    )
}

/// What a rope is slid round in [`sliding_wrap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrapBody {
    /// A fixed disk of radius 0.2 m.
    Disk,
    /// A fixed 0.4 × 0.4 m box: the 180° wrap turns over two 90° corners.
    Box,
}

/// The rope slid round a fixed body at 0.1 m/s: in along the top from the left, round the
/// right side, out along the bottom to the left (a 180° wrap), the leading end on a
/// velocity puller, the trailing end held back with 20 N; 3.9 cm segments and 32 substeps
/// (the robot scenes'), no floor friction. Returns the leading and trailing tensions, N,
/// averaged over 8 s of steady sliding.
fn sliding_wrap_tensions(
    body: WrapBody,
    mu: f64,
    rope: RopeModelOptions,
) -> Result<(f64, f64), String> {
    let (half, rope_r, seg, hold) = (0.2, 0.003, 0.039, 20.0);
    let mut b = WorldBuilder::new().params(
        SolverParams {
            substeps: 32,
            ..SolverParams::default()
        }
        .with_rope_model(rope),
    );
    let shape = match body {
        WrapBody::Disk => Shape::Disk { radius: half },
        WrapBody::Box => Shape::Rectangle {
            length: 2.0 * half,
            width: 2.0 * half,
        },
    };
    b.add_body(BodyDef::new(shape, MassSpec::Fixed, DVec2::ZERO, 0.0));
    let y = half + rope_r;
    let mut path = vec![DVec2::new(-1.5, y)];
    match body {
        WrapBody::Box => path.extend([
            DVec2::new(half, y),
            DVec2::new(y, 0.0),
            DVec2::new(half, -y),
        ]),
        WrapBody::Disk => {
            path.push(DVec2::new(0.0, y));
            for k in 1..12 {
                let a = PI / 2.0 - PI * k as f64 / 12.0;
                path.push(DVec2::from_angle(a) * y);
            }
            path.push(DVec2::new(0.0, -y));
        }
    }
    path.push(DVec2::new(-1.5, -y));
    let len: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let limit = DVec2::new(500.0, 500.0);
    let lead = b.add_puller(PullerDef::new(
        path[0],
        Drive::Velocity {
            target: DVec2::ZERO,
            max_force: limit,
        },
    ));
    let trail = b.add_puller(PullerDef::new(
        *path.last().expect("a path"),
        Drive::Force(DVec2::new(-hold, 0.0)),
    ));
    let segments = (len / seg).round() as usize;
    b.add_rope(rope_between_pullers(
        path,
        segments,
        (lead, trail),
        mu,
        rope_r,
    ));
    let mut w = build(b)?;
    steps(&mut w, 60)?;
    w.set_puller_drive(
        lead,
        Drive::Velocity {
            target: DVec2::new(-0.1, 0.0),
            max_force: limit,
        },
    );
    steps(&mut w, 120)?;
    let (mut lead_sum, mut trail_sum, n) = (0.0, 0.0, 480);
    for _ in 0..n {
        steps(&mut w, 1)?;
        let t = w.segment_tension(ROPE);
        lead_sum += t[0];
        trail_sum += t[t.len() - 1];
    }
    let slid = w.state().puller_position[lead.index()].x - (-1.5);
    if slid > -0.7 {
        return Err(format!(
            "the rope did not slide (the lead moved {slid:.3} m)"
        ));
    }
    Ok((lead_sum / n as f64, trail_sum / n as f64))
}

/// The capstan law while sliding, T_lead/T_trail = e^(μπ), for a rope slid round a fixed
/// disk or box (180°). Over a box the whole turn happens at two corners.
pub fn sliding_wrap(body: WrapBody, mu: f64) -> LawRow {
    sliding_wrap_with(body, mu, RopeModelOptions::DEFAULT)
}

/// The options a law row runs under where they differ from the defaults, as a tag for its
/// text (empty for the defaults).
fn describe_rope(rope: RopeModelOptions) -> String {
    let d = RopeModelOptions::DEFAULT;
    let mut parts = Vec::new();
    if rope.corner_radius != d.corner_radius {
        parts.push(if rope.corner_radius > 0.0 {
            format!("corners rounded to {} m", rope.corner_radius)
        } else {
            "sharp corners".to_string()
        });
    }
    if rope.drift_projection != d.drift_projection {
        parts.push(if rope.drift_projection {
            "drift sweep on".to_string()
        } else {
            "no drift sweep".to_string()
        });
    }
    if rope.damping_time != d.damping_time {
        parts.push(format!("damping time {:.3} ms", rope.damping_time * 1e3));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" [option: {}]", parts.join(", "))
    }
}

/// [`sliding_wrap`] under the given rope-model options.
pub fn sliding_wrap_with(body: WrapBody, mu: f64, rope: RopeModelOptions) -> LawRow {
    let what = match body {
        WrapBody::Disk => "a disk",
        WrapBody::Box => "a box's two corners",
    };
    let outcome = sliding_wrap_tensions(body, mu, rope).map(|(lead, trail)| {
        Measured::new(
            lead / trail,
            format!(
                "slid at 0.1 m/s against 20 N, 3.9 cm segments, 32 substeps; \
                 T_lead = {lead:.2} N, T_trail = {trail:.2} N (means over 8 s)"
            ),
        )
    });
    row(
        format!(
            "sliding wrap round {what}, μ = {mu}, φ = 180°: T_lead/T_trail = e^(μφ){} (ratio)",
            describe_rope(rope)
        ),
        (mu * PI).exp(),
        0.05,
        Scale::Relative,
        outcome,
    )
}

/// The bodies and coefficients of [`sliding_wrap`] in [`all`].
pub const SLIDING_WRAPS: [(WrapBody, f64); 4] = [
    (WrapBody::Disk, 0.0),
    (WrapBody::Disk, 0.3),
    (WrapBody::Box, 0.0),
    (WrapBody::Box, 0.3),
];

/// The held-rope experiment: a 2 m, 110-segment rope, one end on a fixed puller, the other
/// pulled with `t` N for 2 s. Returns the world and the rope's axial stiffness EA (N).
fn held_rope(t: f64) -> Result<(World, f64), String> {
    let mut b = WorldBuilder::new();
    let anchor = b.add_puller(PullerDef::new(DVec2::ZERO, Drive::Fixed));
    let pull = b.add_puller(PullerDef::new(
        DVec2::new(2.0, 0.0),
        Drive::Force(DVec2::new(t, 0.0)),
    ));
    let rope = RopeDef::new(vec![DVec2::ZERO, DVec2::new(2.0, 0.0)], 110)
        .with_ends(RopeEnd::Puller(anchor), RopeEnd::Puller(pull));
    let ea = rope.axial_stiffness;
    b.add_rope(rope);
    let mut w = build(b)?;
    steps(&mut w, 120)?;
    Ok((w, ea))
}

/// The pull of the rope laws, N (the paper's robots pull up to about 70 N).
const ROPE_PULL: f64 = 70.0;

/// A 2 m rope held at one end and pulled with 70 N at the other stretches under 1 %: its
/// length is 2 m within 1 %.
pub fn rope_stretch() -> LawRow {
    let outcome = held_rope(ROPE_PULL).map(|(w, ea)| {
        let len = w.rope_length(ROPE);
        Measured::new(
            len,
            format!(
                "110 segments, EA = {ea:.0} N, after 2 s: strain {:.4} % (elastic T/EA = {:.4} %)",
                100.0 * (len / 2.0 - 1.0),
                100.0 * ROPE_PULL / ea
            ),
        )
    });
    row(
        "rope stretch at 70 N: length of a 2 m rope (m)".into(),
        2.0,
        0.01,
        Scale::Relative,
        outcome,
    )
}

/// The same rope's tension, read from the constraint multipliers: every segment and the force
/// on the anchor read 70 N within 1 %. `measured` is the reading farthest from 70 N.
pub fn rope_tension() -> LawRow {
    let outcome = held_rope(ROPE_PULL).map(|(w, _)| {
        let tension = w.segment_tension(ROPE);
        let (tmin, tmax) = tension
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let anchor = w.state().rope_start_force[0];
        let mut worst = tmin;
        for x in [tmax, anchor.x] {
            if (x - ROPE_PULL).abs() > (worst - ROPE_PULL).abs() {
                worst = x;
            }
        }
        let off_axis = anchor.y.abs();
        Measured::new(
            worst,
            format!(
                "segments {tmin:.4}..{tmax:.4} N, anchor force ({:.4}, {:.4}) N",
                anchor.x, anchor.y
            ),
        )
        .require(off_axis < 0.01 * ROPE_PULL, || {
            format!("anchor force off the rope's axis by {off_axis:.4} N (≥ 1 %)")
        })
    });
    row(
        "rope tension from the multipliers at 70 N: worst segment or anchor reading (N)".into(),
        ROPE_PULL,
        0.01,
        Scale::Relative,
        outcome,
    )
}

/// The elastic part of the stretch: the held rope's strain is T/EA (tolerance 5 %).
pub fn rope_elastic_strain() -> LawRow {
    // EA is a material constant; take it from the definition so the expectation does not
    // depend on the experiment running.
    let ea = RopeDef::new(vec![DVec2::ZERO, DVec2::X], 1).axial_stiffness;
    let outcome = held_rope(ROPE_PULL).map(|(w, ea)| {
        let strain = w.rope_length(ROPE) / 2.0 - 1.0;
        Measured::new(
            strain,
            format!(
                "2 m, 110 segments, EA = {ea:.0} N, 70 N for 2 s: strain {:.4} % vs T/EA {:.4} %",
                100.0 * strain,
                100.0 * ROPE_PULL / ea
            ),
        )
    });
    row(
        "rope elastic strain T/EA at 70 N (strain)".into(),
        ROPE_PULL / ea,
        0.05,
        Scale::Relative,
        outcome,
    )
}

/// The mass ratio that breaks naive chains: a 30 kg box dragged through a 110-segment,
/// 0.9 g-particle rope by a 70 N pull for 2 s keeps the rope's 2 m within 1 %, and moves.
pub fn rope_drags_heavy_box() -> LawRow {
    let outcome = (|| {
        let mut b = WorldBuilder::new();
        let bx = b.add_body(
            BodyDef::rectangle(0.5, 0.5, 30.0, DVec2::ZERO, 0.0).with_floor_friction(0.2, 0.15),
        );
        let start = DVec2::new(0.25, 0.0);
        let end = DVec2::new(2.25, 0.0);
        let p = b.add_puller(PullerDef::new(
            end,
            Drive::Force(DVec2::new(ROPE_PULL, 0.0)),
        ));
        b.add_rope(RopeDef::new(vec![start, end], 110).with_ends(
            RopeEnd::Body {
                body: bx,
                local: DVec2::new(0.25, 0.0),
            },
            RopeEnd::Puller(p),
        ));
        let mut w = build(b)?;
        steps(&mut w, 120)?;
        let moved = w.state().body_position[0].x;
        Ok(Measured::new(
            w.rope_length(ROPE),
            format!("30 kg box, μk = 0.15, after 2 s: box moved {moved:.3} m"),
        )
        .require(moved > 0.1, || format!("box moved only {moved:.4} m")))
    })();
    row(
        "rope stretch dragging a 30 kg box at 70 N: length of a 2 m rope (m)".into(),
        2.0,
        0.01,
        Scale::Relative,
        outcome,
    )
}

/// A rope's pull reaches a body through contact, not only through a tie: a 5 kg box
/// (μs 0.5, μk 0.4) with a rope laid in a U round its far side, both ends pulled by 1 kg
/// force pullers with 1.2·μs·m·g in all, accelerates with its tow at
/// (F − μk·m·g)/(m + 2 kg + m_rope) (rope–floor μ 0; a from v(5 s) − v(2 s); tolerance 5 %).
/// The lumped geometric stiffness (see `rope`) adds some inertia to the taut rope's
/// particles, which slows the tow by a little (−2 % here). Contacts move a particle with the
/// same stabilised mass as the chain solve does: with its true mass instead, the box gets
/// about 80 % of the rope's pull (a = 0.54 instead of 1.3 m/s², measured).
pub fn rope_tows_box_through_contact() -> LawRow {
    let (m, f) = (5.0, 1.2 * MU_S * 5.0 * G);
    let outcome = (|| {
        let mut b = WorldBuilder::new();
        b.add_body(
            BodyDef::rectangle(0.5, 0.5, m, DVec2::ZERO, 0.0).with_floor_friction(MU_S, MU_K),
        );
        let (a0, a1) = (DVec2::new(-0.2, 1.5), DVec2::new(0.2, 1.5));
        let pull = Drive::Force(DVec2::new(0.0, f / 2.0));
        let p0 = b.add_puller(PullerDef::new(a0, pull));
        let p1 = b.add_puller(PullerDef::new(a1, pull));
        let path = vec![a0, DVec2::new(-0.26, -0.26), DVec2::new(0.26, -0.26), a1];
        let mut rope = RopeDef::new(path, 110).with_ends(RopeEnd::Puller(p0), RopeEnd::Puller(p1));
        rope.floor_friction = 0.0;
        let density = rope.linear_density;
        b.add_rope(rope);
        let mut w = build(b)?;
        let n = (1.0 / w.model().params.timestep).round() as usize;
        steps(&mut w, 2 * n)?;
        let v1 = w.state().body_velocity[0].y;
        steps(&mut w, 3 * n)?;
        let v2 = w.state().body_velocity[0].y;
        let a = (v2 - v1) / (3.0 * n as f64 * w.model().params.timestep);
        Ok((a, w.model().ropes[0].length * density))
    })();
    let m_rope = outcome.as_ref().map_or(0.0, |&(_, mr)| mr);
    let expected = (f - MU_K * m * G) / (m + 2.0 + m_rope);
    row(
        "rope tow through contact: (F − μk·m·g)/(m + pullers + rope) (m/s²)".into(),
        expected,
        0.05,
        Scale::Relative,
        outcome.map(|(a, _)| {
            Measured::new(
                a,
                format!(
                    "5 kg box, μs = {MU_S}, μk = {MU_K}, rope in a U round it, F = {f:.3} N on two 1 kg pullers, rope {m_rope:.3} kg"
                ),
            )
        }),
    )
}

/// A world left alone (the three-box scene with idle pullers) stays still: the largest
/// displacement of any body or rope particle over 5 s is 0 (absolute, tolerance 1 nm), and
/// the kinetic energy stays below 1e-18 J.
pub fn rest() -> LawRow {
    let outcome = (|| {
        let mut w = scenes::three_boxes_loop(110, 0.0, 0.0);
        let before = w.state().clone();
        steps(&mut w, 300)?;
        let s = w.state();
        let mut worst: f64 = 0.0;
        for (a, b) in before.body_position.iter().zip(&s.body_position) {
            worst = worst.max(a.distance(*b));
        }
        for (a, b) in before.particle_position.iter().zip(&s.particle_position) {
            worst = worst.max(a.distance(*b));
        }
        let e = w.kinetic_energy();
        Ok(Measured::new(
            worst,
            format!(
                "three boxes bound by a 110-segment rope, idle pullers, 5 s; kinetic energy {e:e} J"
            ),
        )
        .require(e < 1e-18, || format!("kinetic energy {e:e} J ≥ 1e-18 J")))
    })();
    row(
        "rest: largest displacement of a world left alone for 5 s (m)".into(),
        0.0,
        1e-9,
        Scale::Absolute,
        outcome,
    )
}

/// Without a source, kinetic energy never grows: boxes and a disk thrown into each other and
/// into a slack rope for 4 s. `measured` is the largest rise in one step (expected 0,
/// absolute, tolerance 1e-9 of the initial energy).
pub fn energy_never_grows() -> LawRow {
    let build_scene = || {
        let mut b = WorldBuilder::new();
        b.add_body(
            BodyDef::rectangle(0.6, 0.4, 5.0, DVec2::new(-0.8, 0.0), 0.2)
                .with_velocity(DVec2::new(2.0, 0.1), 1.0),
        );
        b.add_body(BodyDef::rectangle(
            0.5,
            0.5,
            5.0,
            DVec2::new(0.0, 0.05),
            0.0,
        ));
        b.add_body(
            BodyDef::disk(0.17, 30.0, DVec2::new(0.8, -0.6))
                .with_velocity(DVec2::new(-1.0, 2.0), 0.0),
        );
        let path: Vec<DVec2> = (0..=40)
            .map(|k| DVec2::new(-1.5 + 3.0 * k as f64 / 40.0, 0.45 + 0.1 * (k as f64).sin()))
            .collect();
        b.add_rope(RopeDef::new(path, 80));
        build(b)
    };
    let world = build_scene();
    let e0 = world
        .as_ref()
        .map(|w| w.kinetic_energy())
        .unwrap_or(f64::NAN);
    let outcome = world.and_then(|mut w| {
        let mut e = e0;
        let mut worst_rise: f64 = 0.0;
        for _ in 0..240 {
            steps(&mut w, 1)?;
            let e1 = w.kinetic_energy();
            worst_rise = worst_rise.max(e1 - e);
            e = e1;
        }
        Ok(Measured::new(
            worst_rise,
            format!("two boxes, a disk and a slack rope, 4 s: energy {e0:.4} J → {e:.3e} J"),
        ))
    });
    row(
        "energy never grows without a source: largest rise of kinetic energy in a step (J)".into(),
        0.0,
        1e-9 * e0,
        Scale::Absolute,
        outcome,
    )
}

/// Two runs of the same world (the three-box scene pulled at 0.2 m/s, 40 N, for 5 s) end in
/// bit-identical states: `measured` is 1 when both the [`crate::State::hash`]es and the whole
/// states are equal, 0 otherwise (expected 1, absolute, tolerance 0).
pub fn determinism() -> LawRow {
    let run = || -> Result<crate::State, String> {
        let mut w = scenes::three_boxes_loop(110, 0.2, 40.0);
        steps(&mut w, 300)?;
        Ok(w.state().clone())
    };
    let outcome = run().and_then(|a| {
        let b = run()?;
        let (ha, hb) = (a.hash(), b.hash());
        let same = ha == hb && a == b;
        Ok(Measured::new(
            if same { 1.0 } else { 0.0 },
            format!("state hashes {ha:#018x} and {hb:#018x} after 300 steps"),
        ))
    });
    row(
        "determinism: two runs bit-identical (1 = yes, 0 = no)".into(),
        1.0,
        0.0,
        Scale::Absolute,
        outcome,
    )
}

/// Every law, in a fixed order: static hold, kinetic acceleration (for each of
/// [`KINETIC_PULL_FACTORS`]), stopping distance, kinetic hold, spin-down, floor patch,
/// capstan (for each
/// of [`CAPSTAN_MUS`] × [`CAPSTAN_ANGLES_DEG`]), sliding wraps ([`SLIDING_WRAPS`]), rope
/// stretch, rope tension, elastic strain, heavy-box drag, tow through contact, rest, energy,
/// determinism. About a second in release.
pub fn all() -> Vec<LawRow> {
    let mut rows = vec![static_hold()];
    rows.extend(
        KINETIC_PULL_FACTORS
            .iter()
            .map(|&f| kinetic_acceleration(f)),
    );
    rows.push(kinetic_stopping_distance());
    rows.push(kinetic_hold());
    rows.push(spin_down());
    rows.push(floor_patch());
    for mu in CAPSTAN_MUS {
        for phi in CAPSTAN_ANGLES_DEG {
            rows.push(capstan(mu, phi));
        }
    }
    rows.extend(SLIDING_WRAPS.iter().map(|&(b, mu)| sliding_wrap(b, mu)));
    rows.extend(
        SLIDING_WRAPS
            .iter()
            .map(|&(b, mu)| sliding_wrap_with(b, mu, RopeModelOptions::CORRECTED)),
    );
    rows.push(rope_stretch());
    rows.push(rope_tension());
    rows.push(rope_elastic_strain());
    rows.push(rope_drags_heavy_box());
    rows.push(rope_tows_box_through_contact());
    rows.push(rest());
    rows.push(energy_never_grows());
    rows.push(determinism());
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_and_absolute_rows() {
        let r = row(
            "x (m)".into(),
            2.0,
            0.01,
            Scale::Relative,
            Ok(Measured::new(2.01, String::new())),
        );
        assert!((r.rel_error - 0.005).abs() < 1e-12 && r.pass);
        let r = row(
            "x (m)".into(),
            0.0,
            1e-3,
            Scale::Absolute,
            Ok(Measured::new(-2e-3, String::new())),
        );
        assert!((r.rel_error - 2e-3).abs() < 1e-15 && !r.pass);
        assert!(r.note.starts_with("absolute"));
    }

    #[test]
    fn side_conditions_and_errors_fail_the_row() {
        let r = row(
            "x (m)".into(),
            1.0,
            0.1,
            Scale::Relative,
            Ok(Measured::new(1.0, "ran".into()).require(false, || "it wobbled".into())),
        );
        assert!(!r.pass && r.rel_error == 0.0 && r.note.contains("FAILED: it wobbled"));
        let r = row(
            "x (m)".into(),
            1.0,
            0.1,
            Scale::Relative,
            Err("step: boom".into()),
        );
        assert!(!r.pass && r.measured.is_nan() && r.note.contains("boom"));
        let r = row(
            "x (m)".into(),
            1.0,
            0.1,
            Scale::Relative,
            Ok(Measured::new(f64::NAN, String::new())),
        );
        assert!(!r.pass);
    }
}
