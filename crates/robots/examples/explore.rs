//! Exploration: stage, ratchet, floss on the pre-bound scene, printing what happens.
use robots::scenes::PreboundScene;
use robots::tasks;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() > 1 && args[1] == "stage" {}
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
        let (k, v) = kv.split_once('=').unwrap();
        let v: f64 = v.parse().unwrap();
        match k {
            "mu" => sc.rope_friction = v,
            "mass" => sc.boxes.iter_mut().for_each(|b| b.mass = v),
            "bat0" => sc.battery[0] = v,
            "offset" => sc.robot_offset_m = v,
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
            "sub" => sc.substeps = v as usize,
            "speed" => {
                rp.tow_speed_mps = v;
                rp.approach_speed_mps = 1.2 * v;
                fp.pull_speed_mps = v;
            }
            "seed" => sc.seed = v as u64,
            _ => panic!("{k}"),
        }
    }
    let mut rig = sc.build().unwrap();
    let t0 = std::time::Instant::now();
    let mut last = -1.0;
    let mut frame = |r: &robots::Rig| {
        if r.world.time() - last >= 1.0 || (r.world.time() > 6.4 && r.world.time() < 7.6) {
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
        }
    };
    let st = tasks::stage_tension(&mut rig, [0, 1], 0.15, 30.0, &mut frame).unwrap();
    let nodes = rig.world.rope_nodes(0);
    eprintln!(
        "crossing {:?} of {}",
        robots::metrics::first_crossing(nodes),
        nodes.len()
    );
    for (k, p) in nodes.iter().enumerate().step_by(5) {
        eprint!("{k}:({:.2},{:.2}) ", p.x, p.y);
    }
    eprintln!();
    if let Some(lp) = robots::metrics::first_loop(nodes) {
        for &b in &rig.boxes {
            for c in robots::metrics::body_corners(&rig.world, b) {
                eprint!(
                    "{}:{:.3} ",
                    robots::metrics::inside(&lp, c),
                    robots::metrics::distance_to_boundary(&lp, c)
                );
            }
            eprintln!();
        }
    }
    eprintln!(
        "stage: {:?} enc {:?} {:?} {:.1}s",
        st.success, st.enclosed, st.displacement_m, st.duration_s
    );
    let (b, c) = (rig.robot("Bonnie").unwrap(), rig.robot("Clyde").unwrap());
    if what == "stage" {
        return;
    }
    let res = match what {
        "ratchet" => tasks::ratchet(&mut rig, c, b, rp, 300.0, &mut frame).unwrap(),
        _ => tasks::floss(&mut rig, c, b, fp, 300.0, &mut frame).unwrap(),
    };
    for r in &res {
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
