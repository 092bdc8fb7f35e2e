//! Worlds for physics' own tests, benchmarks and [`crate::validation`], out of the core
//! API's way. [`three_boxes_loop`] is the `tightening` scenario (scenarios/tightening.toml)
//! built in code, since this crate cannot read scenario files: the lab crate's tests check
//! that the two are the same world bit for bit, and everything above the physics loads the
//! file.

use crate::DVec2;
use crate::{BodyDef, Drive, PullerDef, RopeDef, RopeEnd, SolverParams, World, WorldBuilder};

/// Three boxes in a row (0.6×0.4, 0.5×0.5 and 0.4×0.4 m, 5 kg each, μs 0.5, μk 0.4) with a
/// 6.98 m rope of `segments` segments laid in a U around them, its ends tied to two
/// pullers that pull in +y at `speed` m/s with at most `max_force` N per axis (the
/// benchmark uses 0.2 m/s and 40 N).
pub fn three_boxes_loop(segments: usize, speed: f64, max_force: f64) -> World {
    three_boxes_loop_of(5.0, segments, speed, max_force)
}

/// [`three_boxes_loop`] with boxes of `box_mass` kg each. Above 5.4 kg each (16.2 kg
/// together) the drives' full 2 × 39.7 N is below the group's static friction μs·m·g.
pub fn three_boxes_loop_of(box_mass: f64, segments: usize, speed: f64, max_force: f64) -> World {
    three_boxes_loop_with(
        SolverParams::default(),
        box_mass,
        segments,
        speed,
        max_force,
    )
}

/// [`three_boxes_loop_of`] under the solver parameters `params`.
pub fn three_boxes_loop_with(
    params: SolverParams,
    box_mass: f64,
    segments: usize,
    speed: f64,
    max_force: f64,
) -> World {
    let mut b = WorldBuilder::new().params(params);
    for (x, l, w) in [(-0.7, 0.6, 0.4), (0.0, 0.5, 0.5), (0.7, 0.4, 0.4)] {
        b.add_body(
            BodyDef::rectangle(l, w, box_mass, DVec2::new(x, 0.0), 0.0)
                .with_floor_friction(0.5, 0.4),
        );
    }
    let drive = Drive::Velocity {
        target: DVec2::new(0.0, speed),
        max_force: DVec2::splat(max_force),
    };
    let pa = b.add_puller(PullerDef::new(DVec2::new(-0.5, 1.8), drive));
    let pb = b.add_puller(PullerDef::new(DVec2::new(0.5, 1.8), drive));
    let path = vec![
        DVec2::new(-0.5, 1.8),
        DVec2::new(-1.15, 0.4),
        DVec2::new(-1.15, -0.4),
        DVec2::new(1.15, -0.4),
        DVec2::new(1.15, 0.4),
        DVec2::new(0.5, 1.8),
    ];
    b.add_rope(RopeDef::new(path, segments).with_ends(RopeEnd::Puller(pa), RopeEnd::Puller(pb)));
    b.build().expect("the three-box scene is valid")
}
