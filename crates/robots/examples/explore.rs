//! Exploration of the pre-bound scene: stages the rope, then ratchets or flosses, printing
//! the scene once a simulated second, each task's result and the event log.
//!
//! ```sh
//! cargo run --release -p robots --example explore -- ratchet mu=0.3 bat0=0.6
//! cargo run --release -p robots --example explore -- floss stroke=0.3
//! ```
//!
//! Keys: `mu` (rope–box μ), `mass` (kg per box), `bat0`/`bat1` (Bonnie's, Clyde's battery),
//! `offset` (m), `sub` (substeps), `seed`, `speed` (m/s), `tugp`, `comp`, `towp`, `slip`,
//! `wait` (powers, fractions), `stroke` (m), `n` (iterations or strokes).
use robots::scenes::PreboundScene;
use robots::tasks;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("ratchet");
    let mut sc = PreboundScene::default();
    let mut rp = control::ratchet::RatchetParams {
        iterations: 3,
        ..Default::default()
    };
    let mut fp = control::floss::FlossParams {
        strokes: 4,
        ..Default::default()
    };
    for kv in args.iter().skip(2) {
        let Some((k, v)) = kv.split_once('=') else {
            eprintln!("`{kv}` is not KEY=VALUE");
            std::process::exit(2);
        };
        let Ok(v) = v.parse::<f64>() else {
            eprintln!("`{kv}`: not a number");
            std::process::exit(2);
        };
        match k {
            "mu" => sc.rope_friction = v,
            "mass" => sc.boxes.iter_mut().for_each(|b| b.mass = v),
            "bat0" => sc.battery[0] = v,
            "bat1" => sc.battery[1] = v,
            "offset" => sc.robot_offset_m = v,
            "sub" => sc.substeps = v as usize,
            "seed" => sc.seed = v as u64,
            "speed" => {
                rp.tow_speed_mps = v;
                rp.approach_speed_mps = v;
                fp.pull_speed_mps = v;
            }
            "tugp" => rp.tug_power = v,
            "comp" => {
                rp.compliance_power = v;
                fp.compliance_power = v;
            }
            "towp" => {
                rp.tow_power = v;
                fp.pull_power = v;
            }
            "slip" => rp.slip_power = v,
            "wait" => {
                rp.wait_power = v;
                fp.wait_power = v;
            }
            "stroke" => fp.stroke_m = v,
            "n" => {
                rp.iterations = v as usize;
                fp.strokes = v as usize;
            }
            _ => {
                eprintln!("unknown key `{k}`");
                std::process::exit(2);
            }
        }
    }
    let mut rig = match sc.build() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let t0 = std::time::Instant::now();
    let mut last = -1.0;
    let mut frame = |r: &robots::Rig| {
        if r.world.time() - last < 1.0 {
            return;
        }
        last = r.world.time();
        let (c, a) = r.group_pose();
        let s = r.world.state();
        let rb: Vec<String> = r
            .robots
            .iter()
            .map(|x| {
                format!(
                    "{}@({:.2},{:.2}) v={:.3} F={:.0} [{}]",
                    &x.name[..1],
                    s.body_position[x.body].x,
                    s.body_position[x.body].y,
                    x.obs.forward_velocity_mps,
                    s.body_drive_force[x.body].x,
                    x.state
                )
            })
            .collect();
        eprintln!(
            "t={:5.1} g=({:.3},{:.3}) {:6.1}° T={:5.1} {}",
            r.world.time(),
            c.x,
            c.y,
            a.to_degrees(),
            r.max_tension(),
            rb.join(" ")
        );
    };
    let mut out = match tasks::stage_tension(&mut rig, [0, 1], 0.15, 30.0, &mut frame) {
        Ok(t) => vec![t],
        Err(e) => {
            eprintln!("staging: {e}");
            std::process::exit(1);
        }
    };
    let res = match what {
        "ratchet" => tasks::ratchet(&mut rig, 1, 0, rp, 400.0, &mut frame),
        "floss" => tasks::floss(&mut rig, 1, 0, fp, 400.0, &mut frame),
        _ => Ok(vec![]),
    };
    match res {
        Ok(r) => out.extend(r),
        Err(e) => println!("world failed: {e}"),
    }
    for r in &out {
        println!(
            "{} success={} dur={:.1} disp=[{:.3},{:.3}] rot={:.2} enc={:?}",
            r.skill,
            r.success,
            r.duration_s,
            r.displacement_m[0],
            r.displacement_m[1],
            r.rotation_deg,
            r.enclosed
        );
    }
    for e in &rig.log.events {
        println!("  {:7.2} {:7} {}", e.time_s, e.robot, e.what);
    }
    let w = t0.elapsed().as_secs_f64();
    println!(
        "sim {:.1} s wall {:.2} s rtf {:.1}",
        rig.world.time(),
        w,
        rig.world.time() / w
    );
}
