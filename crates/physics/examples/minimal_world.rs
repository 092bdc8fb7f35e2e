//! A world of your own: a 10 kg box on the floor, pulled east by a rope tied to the middle
//! of its east face, whose far end a drive pulls at 0.2 m/s with at most 60 N. Prints,
//! twice a simulated second, the box's position, its speed and the rope's tension, for 6 s.
//!
//! `cargo run -p physics --example minimal_world`
//!
//! The box's floor friction is μs 0.5, μk 0.4: it sticks until the rope pulls more than
//! μs·m·g = 0.5 · 10 kg · 9.81 m/s² ≈ 49 N, then slides with the drive, the rope holding
//! μk·m·g ≈ 39 N. The rope starts 0.1 m slack, so it first draws taut.

use physics::{BodyDef, DVec2, Drive, PullerDef, RopeDef, RopeEnd, WorldBuilder};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut b = WorldBuilder::new();
    // A 0.5 × 0.4 m box of 10 kg at the origin, heading 0 rad.
    let bx = b.add_body(
        BodyDef::rectangle(0.5, 0.4, 10.0, DVec2::ZERO, 0.0).with_floor_friction(0.5, 0.4),
    );
    // A point puller 1.5 m east of the box's face, driven east at 0.2 m/s, 60 N at most per
    // axis.
    let drive = Drive::Velocity {
        target: DVec2::new(0.2, 0.0),
        max_force: DVec2::splat(60.0),
    };
    let puller = b.add_puller(PullerDef::new(DVec2::new(1.75, 0.0), drive));
    // A 1.6 m rope of 40 segments from the middle of the box's east face (body-local
    // [0.25, 0] m) to the puller, laid straight: 0.1 m longer than the gap, so slack.
    let mut rope = RopeDef::new(vec![DVec2::new(0.25, 0.0), DVec2::new(1.75, 0.0)], 40).with_ends(
        RopeEnd::Body {
            body: bx,
            local: DVec2::new(0.25, 0.0),
        },
        RopeEnd::Puller(puller),
    );
    rope.length = Some(1.6);
    let rope = b.add_rope(rope);
    // The default solver: 1/60 s steps of 16 substeps.
    let mut world = b.build()?;
    println!("   t (s)    box x (m)   speed (m/s)   max tension (N)");
    let mut next_print = 0.0;
    while world.time() < 6.0 - 1e-9 {
        if world.time() >= next_print - 1e-9 {
            let s = world.state();
            let tension = world
                .segment_tension(rope)
                .iter()
                .fold(0.0_f64, |m, &t| m.max(t));
            println!(
                "{:8.2} {:12.4} {:13.4} {:17.2}",
                world.time(),
                s.body_position[bx.index()].x,
                s.body_velocity[bx.index()].length(),
                tension
            );
            next_print += 0.5;
        }
        world.step()?;
    }
    Ok(())
}
