//! Binding on the paper scene, the robots' poses, states and the rope's end tensions printed
//! every few simulated seconds, then the outcome and the event log:
//!
//! `cargo run --release -p robots --example bind -- [SEED] [PRINT_EVERY_S]` (defaults 1, 2).
//!
//! Environment overrides, for experiments: `SKIP_SLACK=1` (Bonnie gives no slack),
//! `HOLD=` Ben's holding power, `CPOW=` Clyde's crossing power, `CROSS=` the crossing's
//! bias scale, `WAKE=` when Bonnie and Ben wake (s).
use robots::scenes::PaperScene;
use robots::Rig;

fn main() {
    let arg = |k: usize, d: f64| -> f64 {
        std::env::args()
            .nth(k)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<f64>().ok());
    let scene = PaperScene {
        seed: arg(1, 1.0) as u64,
        ..Default::default()
    };
    let every = arg(2, 2.0);
    let mut rig = scene.build().unwrap();
    let mut p = robots::tasks::BindParams::default();
    p.bonnie.skip_slack = std::env::var("SKIP_SLACK").is_ok();
    p.ben.hold_power = env("HOLD").unwrap_or(p.ben.hold_power);
    p.clyde.cross_power = env("CPOW").unwrap_or(p.clyde.cross_power);
    p.clyde.cross_bias_scale = env("CROSS").unwrap_or(p.clyde.cross_bias_scale);
    p.wake_s = env("WAKE").unwrap_or(p.wake_s);
    let mut last = -10.0;
    let mut frame = |r: &Rig| {
        if r.world.time() - last >= every {
            last = r.world.time();
            let s = r.world.state();
            let p = |k: usize| {
                let b = r.robots[k].body;
                format!(
                    "{:>6} ({:6.2},{:6.2},{:5.0}°) {:<26}",
                    r.robots[k].name,
                    s.body_position[b].x,
                    s.body_position[b].y,
                    s.body_angle[b].to_degrees(),
                    r.robots[k].state
                )
            };
            let t = r.world.segment_tension(r.rope.unwrap());
            println!(
                "t {:5.1} {} {} {} T[start] {:5.1} T[end] {:5.1} max {:5.1} enc {:?}",
                r.world.time(),
                p(0),
                p(1),
                p(2),
                t[0],
                t[t.len() - 1],
                r.max_tension(),
                r.loop_encloses_boxes()
            );
        }
    };
    let r = robots::tasks::bind(&mut rig, [0, 1, 2], p, 500.0, &mut frame).unwrap();
    let end = (r.success, r.enclosed);
    println!("{end:?} at {:.1}", rig.world.time());
    for e in &rig.log.events {
        println!("{:7.2} {:>6}: {}", e.time_s, e.robot, e.what);
    }
}
