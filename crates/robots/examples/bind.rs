//! Binding on the paper scene, printed once every two simulated seconds:
//! `cargo run --release -p robots --example bind`.
use robots::scenes::PaperScene;
use robots::Rig;

fn main() {
    let arg = |k: usize, d: f64| -> f64 {
        std::env::args()
            .nth(k)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let mut scene = PaperScene::default();
    scene.robots[0].pose[1] = arg(2, scene.robots[0].pose[1]);
    let every = arg(4, 2.0);
    scene.seed = arg(5, 1.0) as u64;
    let mut rig = scene.build().unwrap();
    let mut p = robots::tasks::BindParams::default();
    p.bonnie.skip_slack = std::env::var("SKIP_SLACK").is_ok();
    if let Some(x) = std::env::var("CROSS").ok().and_then(|v| v.parse().ok()) {
        p.clyde.cross_bias_scale = x;
    }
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
    let wake: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(p.wake_s);
    let r = robots::tasks::bind(
        &mut rig,
        [0, 1, 2],
        robots::tasks::BindParams { wake_s: wake, ..p },
        500.0,
        &mut frame,
    )
    .unwrap();
    let end = (r.success, r.enclosed);
    println!("{end:?} at {:.1}", rig.world.time());
    for e in &rig.log.events {
        println!("{:7.2} {:>6}: {}", e.time_s, e.robot, e.what);
    }
}
