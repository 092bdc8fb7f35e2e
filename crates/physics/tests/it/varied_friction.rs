//! Friction that varies: floor patches (`FloorPatch`) and a body's own rope friction
//! (`BodyDef::rope_friction`). Each against the uniform case it must reduce to.

use physics::*;

const G: f64 = STANDARD_GRAVITY;
const MASS_KG: f64 = 10.0;
const MU_S: f64 = 0.5;
const MU_K: f64 = 0.4;

/// A 0.5 × 0.4 m box of 10 kg at the origin on floor μs 0.5, μk 0.4 scaled by `mu_scale`,
/// pushed at its centre along +x by `push` N, on `patches`.
fn pushed_box(mu_scale: f64, push: f64, patches: &[FloorPatch]) -> World {
    let mut b = WorldBuilder::new();
    b.add_body(
        BodyDef::rectangle(0.5, 0.4, MASS_KG, DVec2::ZERO, 0.0)
            .with_floor_friction(MU_S * mu_scale, MU_K * mu_scale),
    );
    for &p in patches {
        b.add_floor_patch(p);
    }
    let mut w = b.build().unwrap();
    w.set_body_wrench(BodyId::from_index(0), DVec2::new(push, 0.0), 0.0);
    w
}

fn patch(x: f64, y: f64, radius: f64, scale: f64) -> FloorPatch {
    FloorPatch {
        centre: DVec2::new(x, y),
        radius,
        scale,
    }
}

/// A patch under the whole box scales its sliding threshold μs·m·g: at 1.5·μs·m·g a box on
/// a patch of 2 holds, on the bare floor it slides; at 0.75·μs·m·g it slides on a patch of
/// 0.5 and holds on the bare floor.
#[test]
fn a_patch_under_the_whole_box_scales_its_threshold() {
    let threshold = MU_S * MASS_KG * G;
    let moved = |push: f64, patches: &[FloorPatch]| {
        let mut w = pushed_box(1.0, push, patches);
        w.step_n(100).unwrap();
        w.state().body_position[0].x
    };
    let under = [patch(0.0, 0.0, 0.5, 2.0)];
    assert_eq!(moved(1.5 * threshold, &under), 0.0, "held on the patch");
    assert!(moved(1.5 * threshold, &[]) > 0.01, "slides off it");
    let slippery = [patch(0.0, 0.0, 0.5, 0.5)];
    assert!(moved(0.75 * threshold, &slippery) > 0.01, "slides on ice");
    assert_eq!(moved(0.75 * threshold, &[]), 0.0, "held off it");
}

/// A box wholly on a patch of scale k slides as the same box with μs·k, μk·k on a bare
/// floor: the patch's share of the friction is exact (to rounding: its centre of friction is
/// computed, 1e-17 m off the centre of mass).
#[test]
fn a_box_wholly_on_a_patch_slides_as_one_with_scaled_friction() {
    let k = 1.6;
    let push = 1.2 * k * MU_S * MASS_KG * G;
    let mut on_patch = pushed_box(1.0, push, &[patch(0.0, 0.0, 1000.0, k)]);
    let mut scaled = pushed_box(k, push, &[]);
    for _ in 0..200 {
        on_patch.step().unwrap();
        scaled.step().unwrap();
    }
    let (a, b) = (on_patch.state(), scaled.state());
    assert!(
        b.body_position[0].x > 0.1,
        "it slid: {}",
        b.body_position[0]
    );
    let d = a.body_position[0].distance(b.body_position[0]);
    assert!(
        d < 1e-9,
        "{} vs {}: {d:e} m",
        a.body_position[0],
        b.body_position[0]
    );
    assert!((a.body_angle[0] - b.body_angle[0]).abs() < 1e-9);
}

/// A box half on a rough patch, pushed at its centre, turns towards the rough side (its
/// centre of friction is off its centre of mass), where on a uniform floor it only slides;
/// and below its threshold it holds exactly still, without creeping.
#[test]
fn a_box_half_on_a_patch_turns_and_holds_without_creep() {
    // The patch covers the box's half y > 0 (a disk of 3 m whose rim runs along y = 0).
    let half = [patch(0.0, 3.0, 3.0, 3.0)];
    let mut w = pushed_box(1.0, 2.0 * MU_S * MASS_KG * G, &half);
    w.step_n(100).unwrap();
    let (x, a) = (w.state().body_position[0].x, w.state().body_angle[0]);
    assert!(x > 0.01, "slid: {x} m");
    // The rough side (+y) lags: the box turns counter-clockwise.
    assert!(a > 0.01, "turned {a} rad");
    let mut bare = pushed_box(1.0, 2.0 * MU_S * MASS_KG * G, &[]);
    bare.step_n(100).unwrap();
    // (To rounding: the bare floor's points turn it by 1e-10 rad.)
    assert!(bare.state().body_angle[0].abs() < 1e-6 * a);
    // Held: the same push at half the bare floor's threshold, with a torque.
    let mut held = pushed_box(1.0, 0.5 * MU_S * MASS_KG * G, &half);
    held.set_body_wrench(
        BodyId::from_index(0),
        DVec2::new(0.5 * MU_S * MASS_KG * G, 0.0),
        1.0,
    );
    held.step_n(200).unwrap();
    assert_eq!(held.state().body_position[0], DVec2::ZERO);
    assert_eq!(held.state().body_angle[0], 0.0);
}

/// Patches that lie away from every body, or that scale by 1, change no bit of a run; a body
/// with `on_floor_patches = false` ignores them.
#[test]
fn patches_away_or_ignored_change_nothing() {
    let push = 1.2 * MU_S * MASS_KG * G;
    let run = |patches: &[FloorPatch], on: bool| {
        let mut b = WorldBuilder::new();
        let mut def =
            BodyDef::rectangle(0.5, 0.4, MASS_KG, DVec2::ZERO, 0.3).with_floor_friction(MU_S, MU_K);
        def.on_floor_patches = on;
        b.add_body(def);
        for &p in patches {
            b.add_floor_patch(p);
        }
        let mut w = b.build().unwrap();
        w.set_body_wrench(BodyId::from_index(0), DVec2::new(push, 0.0), 0.5);
        w.step_n(150).unwrap();
        w.state().hash()
    };
    let bare = run(&[], true);
    assert_eq!(bare, run(&[patch(10.0, 10.0, 1.0, 3.0)], true));
    assert_eq!(bare, run(&[patch(0.0, 0.0, 2.0, 1.0)], true));
    assert_eq!(bare, run(&[patch(0.0, 0.0, 2.0, 3.0)], false));
    assert_ne!(bare, run(&[patch(0.0, 0.0, 2.0, 3.0)], true));
}

/// Bad patches are refused, naming the field.
#[test]
fn bad_patches_are_refused() {
    for (p, field) in [
        (patch(0.0, 0.0, 0.0, 1.0), "floor_patches[0].radius"),
        (patch(0.0, 0.0, 1.0, -1.0), "floor_patches[0].scale"),
        (patch(f64::NAN, 0.0, 1.0, 1.0), "floor_patches[0].centre"),
    ] {
        let mut b = WorldBuilder::new();
        b.add_floor_patch(p);
        match b.build() {
            Err(BuildError::Invalid { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{p:?} accepted: {:?}", other.map(|_| ())),
        }
    }
    let mut b = WorldBuilder::new();
    let mut def = BodyDef::disk(0.2, 1.0, DVec2::ZERO);
    def.rope_friction = Some(-0.1);
    b.add_body(def);
    assert!(b.build().is_err());
}

/// A rope over a fixed drum pulled by 20 N on one side and 12 N on the other: the drum's own
/// rope friction `drum_mu` (None: the rope's `rope_mu`) decides whether it holds (e^(μπ)
/// against 1.67). Returns the hash of the state after 50 steps and how far the heavy end
/// fell, m.
fn drum(rope_mu: f64, drum_mu: Option<f64>) -> (u64, f64) {
    let r = 0.25 + 0.003;
    let mut b = WorldBuilder::new();
    let mut d = BodyDef::disk(0.25, 1.0, DVec2::ZERO);
    d.mass = MassSpec::Fixed;
    d.rope_friction = drum_mu;
    b.add_body(d);
    let heavy = b.add_puller(PullerDef::new(
        DVec2::new(-r, -0.5),
        Drive::Force(DVec2::new(0.0, -20.0)),
    ));
    let light = b.add_puller(PullerDef::new(
        DVec2::new(r, -0.5),
        Drive::Force(DVec2::new(0.0, -12.0)),
    ));
    let mut path = vec![DVec2::new(-r, -0.5)];
    for k in 0..=40 {
        let a = std::f64::consts::PI * (1.0 - k as f64 / 40.0);
        path.push(DVec2::from_angle(a) * r);
    }
    path.push(DVec2::new(r, -0.5));
    let mut rope = RopeDef::new(path, 80).with_ends(RopeEnd::Puller(heavy), RopeEnd::Puller(light));
    rope.body_friction = rope_mu;
    rope.floor_friction = 0.0;
    b.add_rope(rope);
    let mut w = b.build().unwrap();
    w.step_n(50).unwrap();
    let fell = -0.5 - w.state().puller_position[heavy.index()].y;
    (w.state().hash(), fell)
}

/// A body's own rope friction replaces the rope's on it exactly (the same bits as a rope of
/// that friction), and it is what decides the capstan: μ 0.5 holds 20 N against 12 N
/// (e^(0.5π) = 4.8 > 1.67), μ 0.1 lets it slip (e^(0.1π) = 1.37).
#[test]
fn a_bodys_own_rope_friction_replaces_the_ropes() {
    let (grippy, held) = drum(0.5, None);
    assert_eq!(grippy, drum(0.1, Some(0.5)).0);
    assert_eq!(grippy, drum(0.5, Some(0.5)).0);
    let (slippery, fell) = drum(0.5, Some(0.1));
    assert_eq!(slippery, drum(0.1, None).0);
    assert!(held.abs() < 0.02, "held: fell {held} m");
    assert!(fell > 0.05, "slipped: fell {fell} m");
}

/// A rope's floor friction follows the patches under it: a 2 m rope (0.1 kg, floor μ 0.3)
/// dragged along its length by a 1 kg puller at 5 N accelerates at
/// (F − k·μ·m_rope·g)/(m_puller + m_rope) on a patch of multiplier k under all of it, within
/// 2 %: frictionless at k = 0, three times the drag at k = 3, the bare floor's at k = 1.
#[test]
fn a_rope_on_a_patch_drags_with_the_patch_friction() {
    let (force, puller_kg, mu) = (5.0, 1.0, 0.3);
    let accel = |patches: &[FloorPatch]| {
        let mut b = WorldBuilder::new();
        let p = b.add_puller(PullerDef {
            position: DVec2::ZERO,
            mass: puller_kg,
            drive: Drive::Force(DVec2::new(-force, 0.0)),
        });
        let mut rope = RopeDef::new(vec![DVec2::ZERO, DVec2::new(2.0, 0.0)], 40)
            .with_ends(RopeEnd::Puller(p), RopeEnd::Free);
        rope.floor_friction = mu;
        let rope_kg = rope.linear_density * 2.0;
        b.add_rope(rope);
        for &q in patches {
            b.add_floor_patch(q);
        }
        let mut w = b.build().unwrap();
        let n = (1.0 / w.model().params.timestep).round() as usize;
        w.step_n(n).unwrap();
        let v1 = w.state().puller_velocity[0].x;
        w.step_n(n).unwrap();
        let v2 = w.state().puller_velocity[0].x;
        ((v1 - v2) / (n as f64 * w.model().params.timestep), rope_kg)
    };
    for k in [0.0, 1.0, 3.0] {
        let patches = if k == 1.0 {
            vec![]
        } else {
            vec![patch(0.0, 0.0, 100.0, k)]
        };
        let (a, rope_kg) = accel(&patches);
        let expected = (force - k * mu * rope_kg * G) / (puller_kg + rope_kg);
        assert!(
            (a - expected).abs() < 0.02 * expected,
            "k = {k}: {a:.4} m/s² vs {expected:.4}"
        );
    }
}
