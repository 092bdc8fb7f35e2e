//! Physical laws the world must reproduce, each against its analytic value. The experiments
//! live in `physics::validation` (the same code `cordon validate` reports); these tests
//! assert on each row's `pass`.
//! Run in release: `cargo test -p physics --release`.

use physics::validation::{self, LawRow};
use physics::*;

const G: f64 = STANDARD_GRAVITY;

/// Prints the row (for `--nocapture`) and asserts it passes.
fn check(row: LawRow) {
    eprintln!(
        "{}: expected {:.6e}, measured {:.6e}, error {:.3e} (tolerance {:.1e}) — {}",
        row.law, row.expected, row.measured, row.rel_error, row.tolerance, row.note
    );
    assert!(row.pass, "{row:#?}");
}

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
    check(validation::static_hold());
}

/// (a) Above μs·m·g the box breaks away and accelerates at (F − μk·m·g)/m.
#[test]
fn a_kinetic_acceleration_above_threshold() {
    for factor in validation::KINETIC_PULL_FACTORS {
        check(validation::kinetic_acceleration(factor));
    }
}

/// (a) A sliding box decelerates at μk·g and stops after v²/(2·μk·g).
#[test]
fn a_kinetic_stopping_distance() {
    check(validation::kinetic_stopping_distance());
}

/// (a) Kinetic friction stops a box pushed below μk·m·g even while it slides slowly and
/// turns, and then static friction holds it: no creep.
#[test]
fn a_kinetic_friction_stops_a_slow_turning_box() {
    check(validation::kinetic_hold());
}

/// (a) A spinning disk decelerates at (4/3)·μk·g/R (uniform pressure), through its ring of
/// support points.
#[test]
fn a_spin_down_of_a_disk() {
    check(validation::spin_down());
}

/// (a) A box wholly on a floor patch holds below k·μs·m·g and slides at (F − k·μk·m·g)/m
/// above it.
#[test]
fn a_floor_patch_scales_the_friction_laws() {
    check(validation::floor_patch());
}

/// (a) Sliding and turning couple: a box pulled sideways at a corner, hard enough to move,
/// both slides and turns; pulled through its centre, it only slides.
#[test]
fn a_corner_pull_slides_and_turns() {
    let mut w = one_box(10.0, 0.5, 0.4);
    let f = DVec2::new(0.0, 0.8 * 0.5 * 10.0 * G); // below μs·m·g for a central pull
    w.set_body_force_at(BodyId::from_index(0), f, DVec2::new(0.25, 0.2));
    w.step_n(30).unwrap();
    let s = w.state();
    eprintln!(
        "corner pull at 0.8 μs m g: v = {:?}, ω = {:.4}",
        s.body_velocity[0], s.body_angular_velocity[0]
    );
    assert!(s.body_angular_velocity[0].abs() > 1e-2, "did not turn");
    assert!(s.body_velocity[0].length() > 1e-3, "did not slide");
}

fn check_capstan(mu: f64) {
    let rows: Vec<LawRow> = validation::CAPSTAN_ANGLES_DEG
        .iter()
        .map(|&phi_deg| validation::capstan(mu, phi_deg))
        .collect();
    for row in &rows {
        eprintln!(
            "{}: {:.4} vs {:.4} ({:+.2} %) — {}",
            row.law,
            row.measured,
            row.expected,
            100.0 * (row.measured - row.expected) / row.expected,
            row.note
        );
    }
    for row in rows {
        assert!(row.pass, "{row:#?}");
    }
}

/// (b) The capstan law T_high/T_low = e^(μφ) at the onset of slip, from the multipliers,
/// μ = 0.1 (`cordon validate` prints the measured ratios: within 1.4 % at 90°, 180°, 360°).
#[test]
fn b_capstan_law_mu_0_1() {
    check_capstan(0.1);
}

/// (b) The capstan law at μ = 0.3 (measured within 1 % at 90°, 180°, 360°). It needs the
/// resting particles to carry their friction force into the chain solve: with a per-substep
/// impulse instead the ratios fall 22 %, 50 % and 71 % short; see
/// `physics::rope::update_rope_friction`.
#[test]
fn b_capstan_law_mu_0_3() {
    check_capstan(0.3);
}

/// (b) A frictionless rope slides round a disk with the same tension on both sides.
#[test]
fn b_frictionless_wrap_round_a_disk_holds_no_tension_difference() {
    check(validation::sliding_wrap(validation::WrapBody::Disk, 0.0));
}

/// (b) Sliding, the capstan ratio round a disk is e^(μφ) (measured 2.572 against 2.566 at
/// μ = 0.3).
#[test]
fn b_sliding_capstan_round_a_disk() {
    check(validation::sliding_wrap(validation::WrapBody::Disk, 0.3));
}

/// (b) A frictionless rope slides over a box's two corners with no tension difference
/// (measured 0.998), the corners rounded for the rope to two segments
/// (`SolverParams::rope_corner_radius`).
#[test]
fn b_frictionless_wrap_round_a_box_holds_no_tension_difference() {
    check(validation::sliding_wrap(validation::WrapBody::Box, 0.0));
}

/// (b) The sliding capstan ratio over a box's two corners is e^(μφ) (measured 2.614).
#[test]
fn b_sliding_capstan_round_a_box() {
    check(validation::sliding_wrap(validation::WrapBody::Box, 0.3));
}

/// (b) Rounded to one segment length, the corners still let a frictionless rope slide as
/// round a disk (measured 1.02); at μ = 0.3 the sliding ratio then reads 1.80 against 2.57
/// (too little of the turn lies on the arc), hence two segments by default.
#[test]
fn b_frictionless_wrap_round_corners_rounded_to_one_segment() {
    check(validation::sliding_wrap_with(
        validation::WrapBody::Box,
        0.0,
        physics::RopeModelOptions {
            corner_radius: 0.039,
            ..physics::RopeModelOptions::DEFAULT
        },
    ));
}

/// (b) The wrap laws do not depend on the chain's drift rate: they hold under
/// `RopeModelOptions::CORRECTED` (β = 0.2) too.
#[test]
fn b_wrap_laws_hold_at_the_lower_drift_rate() {
    for (body, mu) in validation::SLIDING_WRAPS {
        check(validation::sliding_wrap_with(
            body,
            mu,
            physics::RopeModelOptions::CORRECTED,
        ));
    }
}

/// (b) The swept rope model (`RopeModelOptions::SWEPT`: sharp corners, the drift sweep on)
/// breaks the wrap laws, and this test keeps the record that it does: a chain of straight
/// segments cannot turn round a sharp corner (the segment across it cuts the corner and the
/// turn is taken at a particle on a face, whose contact normal is the face's), so a
/// frictionless rope holds 2.96 over a box's two corners; and the sweep moves particles
/// along the rope outside the friction model, so round a disk the sliding ratio at μ = 0.3
/// is 2.30 against 2.57.
#[test]
fn b_the_swept_rope_breaks_the_wrap_laws() {
    let swept = physics::RopeModelOptions::SWEPT;
    let disk = validation::sliding_wrap_with(validation::WrapBody::Disk, 0.3, swept);
    let corners = validation::sliding_wrap_with(validation::WrapBody::Box, 0.0, swept);
    assert!(!disk.pass && disk.measured < 2.4, "{disk:?}");
    assert!(!corners.pass && corners.measured > 2.0, "{corners:?}");
}

/// (c) A rope held at one end and pulled with 70 N at the other stretches under 1 %, and its
/// multipliers (every segment, and the force on the anchor) read 70 N.
#[test]
fn c_rope_stretch_at_70_newtons() {
    check(validation::rope_stretch());
    check(validation::rope_tension());
}

/// (c) The elastic part: strain = T/EA (measured 0.3501 % against 0.35 %). It was 5× T/EA
/// while the velocity solve's softness was α/h² with a bias rate of 0.2: at rest that gives
/// C = α·T/0.2; the softness is now 0.2·α/h² (see `rope`).
#[test]
fn c_rope_strain_is_elastic() {
    check(validation::rope_elastic_strain());
}

/// (c) The mass ratio that breaks naive chains: a 30 kg box dragged through a 0.9 g-particle
/// rope by a 70 N pull keeps the rope under 1 % stretch.
#[test]
fn c_rope_drags_a_heavy_box_without_stretching() {
    check(validation::rope_drags_heavy_box());
}

/// A rope's pull reaches a box through contact: a box towed by a rope looped round it
/// accelerates with its tow at (F − μk·m·g)/(m + pullers + rope).
#[test]
fn rope_tows_a_box_through_contact() {
    check(validation::rope_tows_box_through_contact());
}

/// (d) A world left alone stays exactly still.
#[test]
fn d_world_left_alone_stays_still() {
    check(validation::rest());
}

/// (d) Without a source, kinetic energy never grows: boxes thrown into each other and into
/// a slack rope only lose energy.
#[test]
fn d_energy_never_grows_without_a_source() {
    check(validation::energy_never_grows());
}

/// (e) Two runs of the same world give bit-identical states.
#[test]
fn e_determinism() {
    check(validation::determinism());
}

/// `validation::all` runs every law once, in its fixed order, and every row is consistent:
/// `pass` exactly when the measurement is finite and within tolerance (side conditions can
/// only fail a row), errors non-negative, tolerances finite.
#[test]
fn validation_rows_are_consistent() {
    let t0 = std::time::Instant::now();
    let rows = validation::all();
    let elapsed = t0.elapsed();
    for r in &rows {
        eprintln!(
            "{:<90} {:>13.6e} {:>13.6e} {:>10.3e} {:>8.1e} {}",
            r.law,
            r.expected,
            r.measured,
            r.rel_error,
            r.tolerance,
            if r.pass { "pass" } else { "FAIL" }
        );
    }
    eprintln!("validation::all: {} rows in {elapsed:?}", rows.len());
    assert_eq!(
        rows.len(),
        1 + validation::KINETIC_PULL_FACTORS.len()
            + 4 // stopping distance, kinetic hold, spin-down, floor patch
            + validation::CAPSTAN_MUS.len() * validation::CAPSTAN_ANGLES_DEG.len()
            + 2 * validation::SLIDING_WRAPS.len() // the default rope and the corrected option
            + 8
    );
    assert!(rows[0].law.starts_with("static hold"));
    assert!(rows.last().unwrap().law.starts_with("determinism"));
    let mut laws: Vec<&str> = rows.iter().map(|r| r.law.as_str()).collect();
    laws.sort_unstable();
    laws.dedup();
    assert_eq!(laws.len(), rows.len(), "two rows share a law text");
    for r in &rows {
        assert!(r.law.trim_end().ends_with(')'), "no units: {}", r.law);
        assert!(r.tolerance.is_finite() && r.tolerance >= 0.0, "{r:?}");
        if r.pass {
            assert!(
                r.measured.is_finite() && r.rel_error <= r.tolerance,
                "{r:?}"
            );
        }
        if r.measured.is_finite() {
            assert!(r.rel_error >= 0.0, "{r:?}");
            if r.rel_error > r.tolerance {
                assert!(!r.pass, "{r:?}");
            }
        }
    }
}

/// The three-box scene does what it should: the pullers drag the bound group in +y. The rope
/// turns 90° round each of the outer boxes' four corners on its way, so the bottom strand
/// that pushes the middle box pulls with 40 N / e^(0.3·π) ≈ 15.6 N at most, under the
/// 24.5 N that box needs to slide (μs·m·g): the outer boxes move, the middle one barely
/// (measured after 10 s: 0.20, 0.04, 0.19 m).
#[test]
fn pullers_drag_the_bound_group() {
    let mut w = scenes::three_boxes_loop(110, 0.2, 40.0);
    w.step_n(600).unwrap();
    let s = w.state();
    let ys: Vec<f64> = s.body_position.iter().map(|p| p.y).collect();
    let t = w.segment_tension(RopeId::from_index(0));
    let tmax = t.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "after 10 s: box y = {ys:?}, pullers {:?}, max tension {tmax:.2} N, rope strain {:.4} %, dropped contacts {}",
        s.puller_position,
        100.0 * (w.rope_length(RopeId::from_index(0)) / w.model().ropes[0].length - 1.0),
        w.dropped_contacts()
    );
    assert!(ys[0] > 0.1 && ys[2] > 0.1, "the outer boxes did not move");
    assert!(ys.iter().sum::<f64>() / 3.0 > 0.1, "the group did not move");
}

/// With 8 kg boxes the loop's pull, the drives' 2 × 39.7 N, is below the group's kinetic
/// friction (μk·m·g = 94 N) and static friction (118 N): once the loop is tight the group
/// stands still (asserted: under 1 mm/s and 1 mm of drift; measured: exactly 0). It needs
/// the floor's implicit friction step solved exactly: a fixed-point iteration of it lets
/// the boxes creep on in the drives' direction at 3-4 mm/s (the floor takes off 80-96 % of
/// μk·m·g from boxes sliding at a few mm/s with a little spin).
#[test]
fn heavy_bound_group_stands_still() {
    heavy_bound_group_stands_still_under(SolverParams::default());
}

/// Under `RopeModelOptions::CORRECTED` (β = 0.2, otherwise the default rope) the group
/// stands still too (measured 1.9e-7 m/s, 2.6e-7 m), because the rope–box friction
/// (`rope::update_rope_friction`) measures the particles' sliding from the velocities the
/// substep ends with; measured against a box the floor has not yet held, the group creeps
/// at 2.0 cm/s.
#[test]
fn at_the_lower_drift_rate_the_heavy_bound_group_stands_still_too() {
    heavy_bound_group_stands_still_under(
        SolverParams::default().with_rope_model(RopeModelOptions::CORRECTED),
    );
}

fn heavy_bound_group_stands_still_under(params: SolverParams) {
    let (fastest, drift) = heavy_bound_group_motion(params);
    eprintln!("from 20 s to 40 s: fastest box {fastest:e} m/s, largest drift {drift:e} m");
    assert!(fastest < 1e-3, "a box moves at {fastest} m/s");
    assert!(drift < 1e-3, "a box crept {drift} m");
}

/// The 8 kg bound group from 20 s to 40 s: its fastest box speed, m/s, and largest drift, m.
fn heavy_bound_group_motion(params: SolverParams) -> (f64, f64) {
    let mut w = scenes::three_boxes_loop_with(params, 8.0, 110, 0.2, 40.0);
    let dt = w.model().params.timestep;
    w.step_n((20.0 / dt).round() as usize).unwrap();
    let start = w.state().body_position.clone();
    let mut fastest: f64 = 0.0;
    let mut weakest_pull = f64::INFINITY;
    for _ in 0..(20.0 / dt).round() as usize {
        w.step().unwrap();
        let s = w.state();
        for v in &s.body_velocity {
            fastest = fastest.max(v.length());
        }
        for f in &s.puller_drive_force {
            weakest_pull = weakest_pull.min(f.y);
        }
    }
    // The drives pull with their full 40 N (along y) all the while.
    assert!(weakest_pull > 39.0, "a drive pulls {weakest_pull} N only");
    let s = w.state();
    let drift = s
        .body_position
        .iter()
        .zip(&start)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    (fastest, drift)
}

/// The rope bound around the three boxes stays under 1 % stretch (measured 0.683 % after
/// 10 s at ≈ 46 N peak tension, 110 segments, 0.2 m/s, 40 N pullers; T/EA is 0.23 %, the
/// rest comes with the rope–box contacts). Under `RopeModelOptions::SWEPT` it was 1.20 %.
#[test]
fn bound_rope_stretches_under_one_percent() {
    let w = bound_rope_after_10_s(SolverParams::default());
    let strain = w.rope_length(RopeId::from_index(0)) / w.model().ropes[0].length - 1.0;
    eprintln!("strain after 10 s: {:.3} %", 100.0 * strain);
    assert!(strain < 0.01, "strain {strain}");
}

fn bound_rope_after_10_s(params: SolverParams) -> World {
    let mut w = scenes::three_boxes_loop_with(params, 5.0, 110, 0.2, 40.0);
    w.step_n(600).unwrap();
    w
}

/// A box pushed flat against a wall at 100 N rests on it without sinking in or rocking (two
/// contact points per face, solved together). It arrives at 2.2 m/s: at the impact it may
/// reach at most one substep's travel past the face, after that 0.1 mm.
#[test]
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
    let h = w.model().substep();
    w.set_body_wrench(bx, DVec2::new(100.0, 0.0), 0.0);
    let (mut impact, mut resting, mut fastest): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for step in 0..240 {
        fastest = fastest.max(w.state().body_velocity[bx.index()].length());
        w.step().unwrap();
        // Overlap: how far the box's corners reach past the wall's face at x = 0.9.
        let s = w.state();
        let rot = DVec2::from_angle(s.body_angle[bx.index()]);
        for c in [(-0.25, -0.2), (0.25, -0.2), (0.25, 0.2), (-0.25, 0.2)] {
            let p = s.body_position[bx.index()] + rot.rotate(DVec2::new(c.0, c.1));
            let past = p.x - 0.9;
            if step < 60 {
                impact = impact.max(past);
            } else {
                resting = resting.max(past);
            }
        }
    }
    let s = w.state();
    eprintln!(
        "box on wall: impact at {fastest:.2} m/s reaches {impact:e} m, resting {resting:e} m, \
         final v {:?} ω {:e}",
        s.body_velocity[bx.index()],
        s.body_angular_velocity[bx.index()]
    );
    assert!(
        impact < fastest * h,
        "impact overlap {impact} m at {fastest} m/s"
    );
    assert!(resting < 1e-4, "resting overlap {resting} m");
    assert!(
        s.body_velocity[bx.index()].length() < 1e-6,
        "still moving: {:?}",
        s.body_velocity[bx.index()]
    );
    assert!(s.body_angular_velocity[bx.index()].abs() < 1e-6, "rocking");
}

/// Numerical trouble is reported with what and when.
#[test]
fn non_finite_input_is_reported() {
    let mut w = one_box(10.0, 0.5, 0.4);
    w.step_n(3).unwrap();
    w.set_body_wrench(BodyId::from_index(0), DVec2::new(f64::NAN, 0.0), 0.0);
    match w.step() {
        Err(StepError::NonFinite { entity, time }) => {
            assert_eq!(entity, Entity::Body(0));
            assert!((time - 4.0 / 60.0).abs() < 1e-12);
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let mut w = one_box(10.0, 0.5, 0.4);
    w.set_body_wrench(BodyId::from_index(0), DVec2::new(1e9, 0.0), 0.0);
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
    let mut b = WorldBuilder::new().params(SolverParams {
        rope_corner_radius: -0.01,
        ..SolverParams::default()
    });
    b.add_body(BodyDef::rectangle(0.5, 0.4, 1.0, DVec2::ZERO, 0.0));
    let e = b.build().unwrap_err().to_string();
    assert!(e.contains("params.rope_corner_radius"), "{e}");
    for tau in [-1e-3, f64::INFINITY, f64::NAN] {
        let mut b = WorldBuilder::new().params(SolverParams {
            rope_damping_time: tau,
            ..SolverParams::default()
        });
        b.add_body(BodyDef::rectangle(0.5, 0.4, 1.0, DVec2::ZERO, 0.0));
        let e = b.build().unwrap_err().to_string();
        assert!(e.contains("params.rope_damping_time"), "{tau}: {e}");
    }
    let mut b = WorldBuilder::new();
    b.add_body(BodyDef::rectangle(0.5, 0.4, 10.0, DVec2::ZERO, 0.0).with_floor_friction(0.3, 0.4));
    let err = b.build().unwrap_err().to_string();
    assert!(
        err.contains("bodies[0].floor_friction.kinetic_coeff"),
        "{err}"
    );
    for radius in [-0.01, f64::NAN] {
        let mut b = WorldBuilder::new();
        let mut def = BodyDef::rectangle(0.5, 0.4, 1.0, DVec2::ZERO, 0.0);
        def.corner_radius = radius;
        b.add_body(def);
        let err = b.build().unwrap_err().to_string();
        assert!(err.contains("bodies[0].corner_radius"), "{radius}: {err}");
    }
    let mut b = WorldBuilder::new();
    b.add_rope(
        RopeDef::new(vec![DVec2::ZERO, DVec2::X], 10)
            .with_ends(RopeEnd::Puller(PullerId::from_index(3)), RopeEnd::Free),
    );
    let err = b.build().unwrap_err().to_string();
    assert!(err.contains("ropes[0].start"), "{err}");
}

/// A body drive is a force-limited motor: below its target speed it pushes with its full
/// limit (minus kinetic floor friction), it holds the target once reached, and its force is
/// reported in the body frame. A 10 kg body heading 90°, 50 N limit, μk = 0.2:
/// a = (50 − 0.2·10·g)/10 ≈ 3.04 m/s² along world +y.
#[test]
fn f_body_drive_is_a_force_limited_motor() {
    let mut b = WorldBuilder::new();
    let mut def = BodyDef::disk(0.2, 10.0, DVec2::ZERO).with_floor_friction(0.2, 0.2);
    def.heading = 90f64.to_radians();
    let body = b.add_body(def);
    let mut w = b.build().unwrap();
    assert!(w.set_body_drive(
        body,
        Some(BodyDrive {
            velocity: DVec2::new(1.0, 0.0),
            angular_velocity: 0.0,
            max_force: DVec2::new(50.0, 50.0),
            max_torque: 5.0,
            frame: physics::DriveFrame::Body,
        })
    ));
    w.step_n(6).unwrap(); // 0.1 s, well before the 1 m/s target
    let v = w.state().body_velocity[body.index()];
    let expected = (50.0 - 0.2 * 10.0 * G) / 10.0 * 0.1;
    assert!(v.x.abs() < 1e-9, "no sideways motion: {v}");
    assert!(
        (v.y - expected).abs() < 0.02 * expected,
        "v = {v}, expected {expected} m/s along +y"
    );
    let f = w.state().body_drive_force[body.index()];
    assert!(
        (f.x - 50.0).abs() < 1e-6 && f.y.abs() < 1e-9,
        "drive force {f}"
    );
    w.step_n(60).unwrap();
    let v = w.state().body_velocity[body.index()];
    assert!((v.y - 1.0).abs() < 1e-6, "holds the target: {v}");
    // Holding 1 m/s against kinetic friction takes μk·m·g.
    let f = w.state().body_drive_force[body.index()];
    assert!(
        (f.x - 0.2 * 10.0 * G).abs() < 0.01 * 0.2 * 10.0 * G,
        "drive force {f}"
    );
    // A non-finite or negative drive is refused.
    assert!(!w.set_body_drive(body, Some(BodyDrive::hold(DVec2::new(-1.0, 0.0), 1.0))));
}

/// A robot's body meets the rope only where the rope is taut: a robot driving across a
/// slack rope passes over it and leaves it where it lay; driving into the same rope pulled
/// taut (30 N), it pushes the rope ahead of it and nothing of the rope gets inside it.
#[test]
fn f_rope_meets_a_robot_only_when_taut() {
    rope_meets_a_robot_only_when_taut_under(SolverParams::default());
}

/// Under `RopeModelOptions::CORRECTED` (β = 0.2) the taut rope ended 5.0 cm inside the
/// robot; the default's β = 0.4 keeps it out (the test above).
fn rope_meets_a_robot_only_when_taut_under(params: SolverParams) {
    let run = |pull: f64| {
        let mut b = WorldBuilder::new().params(params);
        let mut disk = BodyDef::disk(0.17, 30.0, DVec2::ZERO);
        disk.rope_contact = RopeContact::WhenTaut;
        let robot = b.add_body(disk);
        let fixed = b.add_puller(PullerDef::new(DVec2::new(-1.0, 0.3), Drive::Fixed));
        let hand = b.add_puller(PullerDef::new(
            DVec2::new(1.0, 0.3),
            Drive::Force(DVec2::new(pull, 0.0)),
        ));
        let mut rope = RopeDef::new(vec![DVec2::new(-1.0, 0.3), DVec2::new(1.0, 0.3)], 80)
            .with_ends(RopeEnd::Puller(fixed), RopeEnd::Puller(hand));
        rope.length = Some(if pull > 0.0 { 2.0 } else { 2.1 });
        b.add_rope(rope);
        let mut w = b.build().unwrap();
        // Heading +y, 0.3 m/s for 2 s: the robot's centre ends 0.3 m past the rope line.
        let mut drive = BodyDrive::hold(DVec2::new(300.0, 300.0), 20.0);
        drive.velocity = DVec2::new(0.0, 0.3);
        assert!(w.set_body_drive(robot, Some(drive)));
        let mut deepest = 0.0f64;
        for _ in 0..120 {
            w.step().unwrap();
            let c = w.state().body_position[robot.index()];
            for p in w.rope_nodes(RopeId::from_index(0)) {
                deepest = deepest.max(0.17 - p.distance(c));
            }
        }
        let highest = w
            .rope_nodes(RopeId::from_index(0))
            .iter()
            .map(|p| p.y)
            .fold(f64::MIN, f64::max);
        (deepest, highest, w.state().body_position[robot.index()])
    };
    let (deepest, highest, at) = run(0.0);
    assert!(at.y > 0.55, "the robot crossed the slack rope: at {at}");
    assert!(
        deepest > 0.1,
        "the slack rope lay under the robot (depth {deepest} m)"
    );
    assert!(
        highest < 0.31,
        "the slack rope stayed where it lay (top {highest} m)"
    );
    let (deepest, highest, _) = run(30.0);
    assert!(
        deepest < 0.003,
        "a taut rope stays out of the robot (depth {deepest} m)"
    );
    assert!(
        highest > 0.45,
        "the robot pushed the taut rope ahead (top {highest} m)"
    );
}
