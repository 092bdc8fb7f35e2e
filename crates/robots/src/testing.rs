//! Small scenes and controllers for tests and experiments.

use crate::model::RobotSpec;
use crate::rig::{Rig, Robot};
use control::{Command, Controller, EventSink, Observation};
use physics::{DVec2, FloorPatch, RopeDef, RopeEnd, WorldBuilder};

/// Two B14s, Bonnie at (−d/2, 0) facing east and Clyde at (d/2, 0) facing west, tied front
/// rim to front rim by a straight rope of `slack_m` m more than the gap (40 segments), with
/// the given batteries; nothing else in the world.
pub fn two_b14_on_a_rope(d: f64, slack_m: f64, battery: [f64; 2], seed: u64) -> Rig {
    two_b14_on_a_rope_over(d, slack_m, battery, seed, &[])
}

/// [`two_b14_on_a_rope`] on a floor with `patches`.
pub fn two_b14_on_a_rope_over(
    d: f64,
    slack_m: f64,
    battery: [f64; 2],
    seed: u64,
    patches: &[FloorPatch],
) -> Rig {
    let spec = RobotSpec::b14();
    let mut b = WorldBuilder::new();
    for &p in patches {
        b.add_floor_patch(p);
    }
    let bonnie = b.add_body(spec.body_def(DVec2::new(-0.5 * d, 0.0), 0.0));
    let clyde = b.add_body(spec.body_def(DVec2::new(0.5 * d, 0.0), std::f64::consts::PI));
    let rim = spec.front_rim();
    let a = DVec2::new(-0.5 * d + rim.x, 0.0);
    let z = DVec2::new(0.5 * d - rim.x, 0.0);
    let gap = z.x - a.x;
    let mut rope = RopeDef::new(vec![a, z], 40).with_ends(
        RopeEnd::Body {
            body: bonnie,
            local: rim,
        },
        RopeEnd::Body {
            body: clyde,
            local: rim,
        },
    );
    rope.length = Some(gap + slack_m);
    let rope = b.add_rope(rope);
    let world = b.build().expect("a valid two-robot scene");
    let robots = [("Bonnie", bonnie), ("Clyde", clyde)]
        .into_iter()
        .enumerate()
        .map(|(k, (name, body))| Robot::new(name.to_string(), spec, body, battery[k], seed, k))
        .collect();
    Rig::new(world, robots, vec![], Some(rope), 20.0)
}

/// A controller that always gives the same command and records what it observed.
#[derive(Debug, Clone)]
pub struct Constant {
    /// The command.
    pub cmd: Command,
    /// Every observation it was given.
    pub seen: Vec<Observation>,
}

impl Constant {
    /// Always `cmd`.
    pub fn new(cmd: Command) -> Self {
        Self { cmd, seen: vec![] }
    }
}

impl Controller for Constant {
    fn step(&mut self, obs: &Observation, _events: &mut EventSink<'_>) -> Command {
        self.seen.push(obs.clone());
        self.cmd
    }
    fn state_name(&self) -> &'static str {
        "constant"
    }
    fn done(&self) -> bool {
        false
    }
}
