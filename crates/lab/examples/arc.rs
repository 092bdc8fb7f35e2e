//! Clyde's rotationally compliant arc round the group (binding, phase 1), printed once a
//! simulated second: `cargo run --release -p lab --example arc -- [bias] [power] [slack_m] [half_distance_m] [y_m]`.
use control::bind::CompliantArc;
use control::Controller;
use physics::{DVec2, RopeDef, RopeEnd, WorldBuilder};
use robots::{Rig, Robot, RobotSpec};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let bias = a.first().copied().unwrap_or(0.32);
    let power = a.get(1).copied().unwrap_or(0.15);
    let slack = a.get(2).copied().unwrap_or(0.0);
    let half = a.get(3).copied().unwrap_or(1.2);
    let y = a.get(4).copied().unwrap_or(-0.55);
    // The `prebound` scenario's boxes, on a rope of their own.
    let scene = lab::scenario::load(lab::scenario::built_in("prebound").unwrap(), &[])
        .unwrap()
        .file;
    let spec = RobotSpec::b14();
    let mut b = WorldBuilder::new().params(physics::SolverParams {
        substeps: 32,
        ..Default::default()
    });
    let mut boxes = vec![];
    for bx in &scene.boxes {
        boxes.push(
            b.add_body(
                physics::BodyDef::rectangle(
                    bx.size[0],
                    bx.size[1],
                    bx.mass,
                    DVec2::new(bx.pose[0], bx.pose[1]),
                    0.0,
                )
                .with_floor_friction(0.5, 0.4),
            ),
        );
    }
    let bonnie = b.add_body(spec.body_def(DVec2::new(-half, y), 0.0));
    let clyde = b.add_body(spec.body_def(DVec2::new(half, y), std::f64::consts::FRAC_PI_2));
    let left = spec.rim_at(std::f64::consts::FRAC_PI_2);
    let p0 = DVec2::new(-half + spec.radius_m, y);
    let p1 = DVec2::new(half - spec.radius_m, y);
    let mut rope = RopeDef::new(vec![p0, p1], 80).with_ends(
        RopeEnd::Body {
            body: bonnie,
            local: spec.front_rim(),
        },
        RopeEnd::Body {
            body: clyde,
            local: left,
        },
    );
    rope.length = Some(p0.distance(p1) + slack);
    let rope = b.add_rope(rope);
    let world = b.build().unwrap();
    let robots = [("Bonnie", bonnie), ("Clyde", clyde)]
        .into_iter()
        .enumerate()
        .map(|(k, (n, body))| Robot::new(n, spec, body, 1.0, 1, k))
        .collect();
    let mut rig = Rig::new(world, robots, boxes, Some(rope), 20.0);
    let mut arc = CompliantArc::new(bias, 0.1, power, std::f64::consts::PI, 90.0);
    let mut last = -1.0;
    let r = {
        let mut slots: Vec<Option<&mut dyn Controller>> = vec![None, Some(&mut arc)];
        rig.run(&mut slots, 90.0, &mut |r: &Rig| {
            if r.world.time() - last >= 2.0 {
                last = r.world.time();
                let s = r.world.state();
                let (g, _) = r.group_pose();
                println!(
                    "t={:5.1} C=({:.2},{:.2}) h={:6.1}° T={:5.1} g=({:.3},{:.3}) loop={:?}",
                    r.world.time(),
                    s.body_position[clyde.index()].x,
                    s.body_position[clyde.index()].y,
                    s.body_angle[clyde.index()].to_degrees(),
                    r.max_tension(),
                    g.x,
                    g.y,
                    r.loop_encloses_boxes()
                );
            }
        })
    };
    println!("{r:?} turned={}", arc.turned());
    for e in &rig.log.events {
        println!("  {:7.2} {:7} {}", e.time_s, e.robot, e.what);
    }
}
