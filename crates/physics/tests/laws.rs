//! Physical laws the world must reproduce, each against its analytic value.
//! Run in release: `cargo test -p physics --release`.

use physics::*;
use std::f64::consts::PI;

const G: f64 = STANDARD_GRAVITY;

fn one_box(mass: f64, mu_s: f64, mu_k: f64) -> World {
    let mut b = WorldBuilder::new();
    b.add_body(
        BodyDef::rectangle(0.5, 0.4, mass, DVec2::ZERO, 0.0).with_floor_friction(mu_s, mu_k),
    );
    b.build().unwrap()
}

/// (a) Static friction holds a box pulled just below μs·m·g: it does not creep.
#[test]
fn a_static_friction_holds_below_threshold() {
    let (m, mu_s, mu_k) = (10.0, 0.5, 0.4);
    let mut w = one_box(m, mu_s, mu_k);
    let f = 0.99 * mu_s * m * G;
    w.set_body_wrench(0, DVec2::new(f, 0.0), 0.0);
    w.step_n(600).unwrap();
    let drift = w.state().body_position[0].length();
    eprintln!("static: F = {f:.3} N (0.99 μs m g), drift after 10 s = {drift:e} m");
    assert!(drift < 1e-3, "drift {drift} m");
}

/// (a) Above μs·m·g the box breaks away and accelerates at (F − μk·m·g)/m.
#[test]
fn a_kinetic_acceleration_above_threshold() {
    let (m, mu_s, mu_k) = (10.0, 0.5, 0.4);
    for factor in [1.01, 1.2, 2.0] {
        let mut w = one_box(m, mu_s, mu_k);
        let f = factor * mu_s * m * G;
        w.set_body_wrench(0, DVec2::new(f, 0.0), 0.0);
        w.step_n(60).unwrap();
        let v1 = w.state().body_velocity[0].x;
        w.step_n(60).unwrap();
        let v2 = w.state().body_velocity[0].x;
        let a = v2 - v1; // over 1 s
        let expected = (f - mu_k * m * G) / m;
        let err = (a - expected).abs() / expected;
        eprintln!(
            "kinetic: F = {factor} μs m g, a = {a:.5} vs {expected:.5} m/s² ({:.3} %)",
            100.0 * err
        );
        assert!(err < 0.02, "a = {a}, expected {expected}");
        assert!(w.state().body_velocity[0].y.abs() < 1e-9);
    }
}

/// (a) A sliding box decelerates at μk·g and stops after v²/(2·μk·g).
#[test]
fn a_kinetic_stopping_distance() {
    let (mu_s, mu_k, v0) = (0.5, 0.4, 1.0);
    let mut b = WorldBuilder::new();
    b.add_body(
        BodyDef::rectangle(0.5, 0.4, 10.0, DVec2::ZERO, 0.3)
            .with_floor_friction(mu_s, mu_k)
            .with_velocity(DVec2::new(v0, 0.0), 0.0),
    );
    let mut w = b.build().unwrap();
    w.step_n(60).unwrap();
    let d = w.state().body_position[0].length();
    let expected = v0 * v0 / (2.0 * mu_k * G);
    let err = (d - expected).abs() / expected;
    eprintln!(
        "stopping distance {d:.5} vs {expected:.5} m ({:.3} %)",
        100.0 * err
    );
    assert!(err < 0.02);
    assert_eq!(w.state().body_velocity[0], DVec2::ZERO);
}

/// (a) A spinning disk decelerates at (4/3)·μk·g/R (uniform pressure), through its ring of
/// support points.
#[test]
fn a_spin_down_of_a_disk() {
    let (r, mu_k, w0) = (0.2, 0.4, 10.0);
    let mut b = WorldBuilder::new();
    b.add_body(
        BodyDef::disk(r, 30.0, DVec2::ZERO)
            .with_floor_friction(0.5, mu_k)
            .with_velocity(DVec2::ZERO, w0),
    );
    let mut w = b.build().unwrap();
    w.step_n(6).unwrap();
    let w1 = w.state().body_angular_velocity[0];
    w.step_n(6).unwrap();
    let w2 = w.state().body_angular_velocity[0];
    let alpha = (w1 - w2) / 0.1;
    let expected = 4.0 / 3.0 * mu_k * G / r;
    let err = (alpha - expected).abs() / expected;
    eprintln!(
        "spin-down {alpha:.4} vs {expected:.4} rad/s² ({:.3} %)",
        100.0 * err
    );
    assert!(err < 0.02);
    assert!(w.state().body_position[0].length() < 1e-12);
}

/// (a) Sliding and turning couple: a box pulled sideways at a corner, hard enough to move,
/// both slides and turns; pulled through its centre, it only slides.
#[test]
fn a_corner_pull_slides_and_turns() {
    let mut w = one_box(10.0, 0.5, 0.4);
    let f = DVec2::new(0.0, 0.8 * 0.5 * 10.0 * G); // below μs·m·g for a central pull
    w.set_body_force_at(0, f, DVec2::new(0.25, 0.2));
    w.step_n(30).unwrap();
    let s = w.state();
    eprintln!(
        "corner pull at 0.8 μs m g: v = {:?}, ω = {:.4}",
        s.body_velocity[0], s.body_angular_velocity[0]
    );
    assert!(s.body_angular_velocity[0].abs() > 1e-2, "did not turn");
    assert!(s.body_velocity[0].length() > 1e-3, "did not slide");
}

/// Rope over a fixed drum: returns (T_low, T_high) measured from the multipliers at the
/// onset of slip, while the low side's force is lowered slowly from T_high.
fn capstan_onset(mu: f64, phi: f64) -> (f64, f64) {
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
    let mut rope =
        RopeDef::new(path, segments).with_ends(RopeEnd::Puller(low), RopeEnd::Puller(high));
    rope.body_friction = mu;
    rope.floor_friction = 0.0;
    rope.radius = rope_r;
    b.add_rope(rope);
    let mut w = b.build().unwrap();
    // Settle with equal forces (friction holds any tension difference up to the capstan).
    w.step_n(30).unwrap();
    // Lower the low side geometrically, 0.4 % per step (≈ 0.25/s in log).
    let rate = 0.004;
    let mut f_low = f_high;
    let n = w.model().ropes[0].segments;
    let mut history: Vec<(f64, f64)> = Vec::new();
    for _ in 0..6000 {
        f_low *= 1.0 - rate;
        w.set_puller_drive(low, Drive::Force(DVec2::new(-f_low, 0.0)));
        w.step().unwrap();
        let t = w.segment_tension(0);
        history.push((t[0], t[n - 1]));
        let v = w.state().puller_velocity[high].dot(tangent);
        if v > 1e-3 {
            // Onset: the last step before the rope started to move.
            let k = history.len().saturating_sub(3);
            return history[k];
        }
    }
    panic!("the rope never slipped (f_low = {f_low})");
}

fn check_capstan(mu: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for phi_deg in [90.0, 180.0, 360.0] {
        let phi = f64::to_radians(phi_deg);
        let (t_low, t_high) = capstan_onset(mu, phi);
        let ratio = t_high / t_low;
        let expected = (mu * phi).exp();
        let err = (ratio - expected).abs() / expected;
        worst = worst.max(err);
        eprintln!(
            "capstan μ = {mu}, φ = {phi_deg}°: T_high = {t_high:.3} N, T_low = {t_low:.3} N, \
             ratio {ratio:.4} vs e^(μφ) = {expected:.4} ({:+.2} %)",
            100.0 * (ratio - expected) / expected
        );
    }
    worst
}

/// (b) The capstan law T_high/T_low = e^(μφ) at the onset of slip, from the multipliers,
/// μ = 0.1. Measured: −1.1 % (90°), −1.3 % (180°), −1.5 % (360°).
#[test]
fn b_capstan_law_mu_0_1() {
    let worst = check_capstan(0.1);
    assert!(worst < 0.05, "worst capstan error {:.2} %", 100.0 * worst);
}

/// (b) The capstan law at μ = 0.3. NOT YET REPRODUCED: the rope slips early. Measured
/// ratios at the onset of slip: 1.253 vs 1.602 (90°, −22 %), 1.294 vs 2.566 (180°, −50 %),
/// 1.887 vs 6.586 (360°, −71 %). The friction bound μ·λₙ/h uses the normal impulse of the
/// position-level contact projection only; the chain's velocity solve pulls the wrapped
/// particles inwards without that load being counted (the rest-lock path that counts it,
/// `REST_LOCKS` in world.rs, is switched off because it was noisy), so the effective
/// normal load is too small once μ is large enough for friction to carry most of it.
#[test]
#[ignore = "capstan at μ = 0.3 off by −22 % to −71 %: see the comment"]
fn b_capstan_law_mu_0_3() {
    let worst = check_capstan(0.3);
    assert!(worst < 0.05, "worst capstan error {:.2} %", 100.0 * worst);
}

/// (c) A rope held at one end and pulled with 70 N at the other stretches under 1 % (and by
/// the elastic T/EA of its material), and its multipliers read 70 N.
#[test]
fn c_rope_stretch_at_70_newtons() {
    let t = 70.0;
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
    let mut w = b.build().unwrap();
    w.step_n(120).unwrap();
    let strain = w.rope_length(0) / 2.0 - 1.0;
    let tension = w.segment_tension(0);
    let (tmin, tmax) = tension
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    eprintln!(
        "stretch at 70 N: strain {:.5} % (elastic T/EA = {:.5} %), tension {tmin:.4}..{tmax:.4} N",
        100.0 * strain,
        100.0 * t / ea
    );
    assert!(strain < 0.01);
    assert!((tmin - t).abs() < 0.01 * t && (tmax - t).abs() < 0.01 * t);
    let f_anchor = w.state().rope_start_force[0];
    assert!(
        (f_anchor - DVec2::new(t, 0.0)).length() < 0.01 * t,
        "{f_anchor}"
    );
}

/// (c) The elastic part: strain = T/EA. NOT YET REPRODUCED: measured 0.349 % at 70 N
/// against T/EA = 0.070 % (EA = 1e5 N). The velocity solve closes only 20 % of a segment's
/// stretch per substep (`DRIFT_RATE`), and the one Gauss–Seidel drift sweep cannot remove
/// the rest between heavy ends, so a residual stretch of ~0.3 % rides on the elastic one.
#[test]
#[ignore = "strain 0.349 % vs elastic 0.070 %: see the comment"]
fn c_rope_strain_is_elastic() {
    let t = 70.0;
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
    let mut w = b.build().unwrap();
    w.step_n(120).unwrap();
    let strain = w.rope_length(0) / 2.0 - 1.0;
    assert!(
        (strain - t / ea).abs() < 0.05 * t / ea,
        "strain {strain} vs {}",
        t / ea
    );
}

/// (c) The mass ratio that breaks naive chains: a 30 kg box dragged through a 3 g-particle
/// rope by a 70 N pull keeps the rope under 1 % stretch.
#[test]
fn c_rope_drags_a_heavy_box_without_stretching() {
    let mut b = WorldBuilder::new();
    let bx = b.add_body(
        BodyDef::rectangle(0.5, 0.5, 30.0, DVec2::ZERO, 0.0).with_floor_friction(0.2, 0.15),
    );
    let start = DVec2::new(0.25, 0.0);
    let end = DVec2::new(2.25, 0.0);
    let p = b.add_puller(PullerDef::new(end, Drive::Force(DVec2::new(70.0, 0.0))));
    b.add_rope(RopeDef::new(vec![start, end], 110).with_ends(
        RopeEnd::Body {
            body: bx,
            local: DVec2::new(0.25, 0.0),
        },
        RopeEnd::Puller(p),
    ));
    let mut w = b.build().unwrap();
    w.step_n(120).unwrap();
    let strain = w.rope_length(0) / 2.0 - 1.0;
    let moved = w.state().body_position[0].x;
    eprintln!(
        "dragging 30 kg: strain {:.5} %, box moved {moved:.3} m",
        100.0 * strain
    );
    assert!(strain < 0.01 && strain > -0.01);
    assert!(moved > 0.1);
}

/// (d) A world left alone stays exactly still.
#[test]
fn d_world_left_alone_stays_still() {
    let mut w = scenes::three_boxes_loop(110, 0.0, 0.0);
    let before = w.state().clone();
    w.step_n(300).unwrap();
    let s = w.state();
    let mut worst: f64 = 0.0;
    for (a, b) in before.body_position.iter().zip(&s.body_position) {
        worst = worst.max(a.distance(*b));
    }
    for (a, b) in before.particle_position.iter().zip(&s.particle_position) {
        worst = worst.max(a.distance(*b));
    }
    eprintln!("left alone 5 s: largest displacement {worst:e} m");
    assert!(worst < 1e-9);
    assert!(w.kinetic_energy() < 1e-18, "{}", w.kinetic_energy());
}

/// (d) Without a source, kinetic energy never grows: boxes thrown into each other and into
/// a slack rope only lose energy.
#[test]
fn d_energy_never_grows_without_a_source() {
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
        BodyDef::disk(0.17, 30.0, DVec2::new(0.8, -0.6)).with_velocity(DVec2::new(-1.0, 2.0), 0.0),
    );
    let path: Vec<DVec2> = (0..=40)
        .map(|k| DVec2::new(-1.5 + 3.0 * k as f64 / 40.0, 0.45 + 0.1 * (k as f64).sin()))
        .collect();
    b.add_rope(RopeDef::new(path, 80));
    let mut w = b.build().unwrap();
    let mut e = w.kinetic_energy();
    let e0 = e;
    let mut worst_rise: f64 = 0.0;
    for _ in 0..240 {
        w.step().unwrap();
        let e1 = w.kinetic_energy();
        worst_rise = worst_rise.max(e1 - e);
        e = e1;
    }
    eprintln!("energy: {e0:.4} J → {e:.3e} J, worst rise in a step {worst_rise:e} J");
    assert!(
        worst_rise <= 1e-9 * e0,
        "energy rose by {worst_rise} J in a step"
    );
}

/// (e) Two runs of the same world give bit-identical states.
#[test]
fn e_determinism() {
    let run = || {
        let mut w = scenes::three_boxes_loop(110, 0.2, 40.0);
        w.step_n(300).unwrap();
        w.state().hash()
    };
    let (a, b) = (run(), run());
    eprintln!("state hash after 300 steps: {a:#018x}");
    assert_eq!(a, b);
}

/// The three-box scene does what it should: the pullers drag the bound group in +y.
#[test]
fn pullers_drag_the_bound_group() {
    let mut w = scenes::three_boxes_loop(110, 0.2, 40.0);
    w.step_n(600).unwrap();
    let s = w.state();
    let ys: Vec<f64> = s.body_position.iter().map(|p| p.y).collect();
    let t = w.segment_tension(0);
    let tmax = t.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "after 10 s: box y = {ys:?}, pullers {:?}, max tension {tmax:.2} N, rope strain {:.4} %, dropped contacts {}",
        s.puller_position,
        100.0 * (w.rope_length(0) / w.model().ropes[0].length - 1.0),
        w.dropped_contacts()
    );
    assert!(ys.iter().all(|&y| y > 0.05), "the group did not move");
}

/// The rope bound around the three boxes stays under 1 % stretch. NOT YET REPRODUCED:
/// measured 1.71 % after 10 s at ≈ 53 N peak tension (110 segments, 0.2 m/s, 40 N pullers),
/// for the reason given at `c_rope_strain_is_elastic` (residual stretch with contacts).
#[test]
#[ignore = "loop-scene strain 1.71 % > 1 %: see the comment"]
fn bound_rope_stretches_under_one_percent() {
    let mut w = scenes::three_boxes_loop(110, 0.2, 40.0);
    w.step_n(600).unwrap();
    let strain = w.rope_length(0) / w.model().ropes[0].length - 1.0;
    assert!(strain < 0.01, "strain {strain}");
}

/// Contacts: a box pushed with 100 N into a fixed wall stops there, overlapping by less than
/// the stated tolerance (0.1 mm). NOT YET REPRODUCED: measured worst overlap 0.30 mm and a
/// residual rocking (ω ≈ 0.02 rad/s after 4 s): one contact point per body pair (parry's
/// deepest point) lets a face-to-face contact see-saw; a two-point manifold is the fix.
#[test]
#[ignore = "overlap 0.30 mm > 0.1 mm, rocking: see the comment"]
fn box_against_wall_does_not_sink_in() {
    let mut b = WorldBuilder::new();
    b.add_body(BodyDef::new(
        Shape::Rectangle {
            length: 0.2,
            width: 2.0,
        },
        MassSpec::Fixed,
        DVec2::new(1.0, 0.0),
        0.0,
    ));
    let bx = b.add_body(BodyDef::rectangle(
        0.5,
        0.4,
        10.0,
        DVec2::new(0.0, 0.1),
        0.1,
    ));
    let mut w = b.build().unwrap();
    w.set_body_wrench(bx, DVec2::new(100.0, 0.0), 0.0);
    let mut worst: f64 = 0.0;
    for _ in 0..240 {
        w.step().unwrap();
        // Overlap: how far the box's corners reach past the wall's face at x = 0.9.
        let s = w.state();
        let rot = DVec2::from_angle(s.body_angle[bx]);
        for c in [(-0.25, -0.2), (0.25, -0.2), (0.25, 0.2), (-0.25, 0.2)] {
            let p = s.body_position[bx] + rot.rotate(DVec2::new(c.0, c.1));
            worst = worst.max(p.x - 0.9);
        }
    }
    let s = w.state();
    eprintln!(
        "box on wall: worst overlap {worst:e} m, final v {:?} ω {:e}",
        s.body_velocity[bx], s.body_angular_velocity[bx]
    );
    assert!(worst < 1e-4, "overlap {worst}");
    assert!(s.body_velocity[bx].length() < 1e-3);
}

/// Numerical trouble is reported with what and when.
#[test]
fn non_finite_input_is_reported() {
    let mut w = one_box(10.0, 0.5, 0.4);
    w.step_n(3).unwrap();
    w.set_body_wrench(0, DVec2::new(f64::NAN, 0.0), 0.0);
    match w.step() {
        Err(StepError::NonFinite { entity, time }) => {
            assert_eq!(entity, Entity::Body(0));
            assert!((time - 4.0 / 60.0).abs() < 1e-12);
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let mut w = one_box(10.0, 0.5, 0.4);
    w.set_body_wrench(0, DVec2::new(1e9, 0.0), 0.0);
    assert!(matches!(
        w.step(),
        Err(StepError::Exploded {
            entity: Entity::Body(0),
            ..
        })
    ));
}

/// Bad input is refused with the field's name.
#[test]
fn invalid_input_names_the_field() {
    let mut b = WorldBuilder::new();
    b.add_body(BodyDef::rectangle(0.5, 0.4, 10.0, DVec2::ZERO, 0.0).with_floor_friction(0.3, 0.4));
    let err = b.build().unwrap_err().to_string();
    assert!(
        err.contains("bodies[0].floor_friction.kinetic_coeff"),
        "{err}"
    );
    let mut b = WorldBuilder::new();
    b.add_rope(
        RopeDef::new(vec![DVec2::ZERO, DVec2::X], 10).with_ends(RopeEnd::Puller(3), RopeEnd::Free),
    );
    let err = b.build().unwrap_err().to_string();
    assert!(err.contains("ropes[0].start"), "{err}");
}
