// Scratch probe (not committed): prebound stage + one ratchet iteration, printing the tow.
use lab::scenario::{built_in, load};
fn env(k: &str, d: f64) -> f64 {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}
fn main() {
    let sets: Vec<String> = std::env::var("SETS")
        .map(|v| {
            v.split(';')
                .filter(|s| !s.is_empty())
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default();
    let sc = load(
        built_in(&std::env::var("SCEN").unwrap_or("prebound".into())).unwrap(),
        &sets,
    )
    .unwrap();
    let mut rig = sc.build_rig().unwrap();
    let mut nothing = |_: &robots::Rig| {};
    robots::tasks::stage_tension(&mut rig, [0, 1], 0.3, 30.0, &mut nothing).unwrap();
    let p = control::ratchet::RatchetParams {
        iterations: env("IT", 1.0) as usize,
        compliance_power: env("COMP", 0.25),
        tow_power: env("TOW", 0.8),
        tow_speed_mps: env("TOWV", 0.1),
        ..Default::default()
    };
    let mut last = -1.0;
    let mut frame = |r: &robots::Rig| {
        let t = r.world.time();
        if t - last < env("DT", 1.0) {
            return;
        }
        last = t;
        let s = r.world.state();
        let (c, a) = r.group_pose();
        let rope = r.rope.unwrap();
        let ten = r.world.segment_tension(rope);
        let bp = s.body_position[r.robots[0].body];
        let cp = s.body_position[r.robots[1].body];
        let mx = ten.iter().cloned().fold(0.0, f64::max);
        println!(
            "t {:6.1} B {:6.3} C {:6.3} grp ({:6.3},{:6.3}) {:7.1}° Tb {:5.1} Tc {:5.1} Tmax {:5.1} Fb {:6.1} Fc {:6.1}  {} | {}",
            t, bp.x, cp.x, c.x, c.y, a.to_degrees(), ten[0], ten[ten.len() - 1], mx,
            s.body_drive_force[r.robots[0].body].length(), s.body_drive_force[r.robots[1].body].length(),
            r.robots[0].state, r.robots[1].state
        );
    };
    if std::env::var("FLOSS").is_ok() {
        let res = robots::tasks::ratchet(&mut rig, 1, 0, p, 400.0, &mut nothing).unwrap();
        for r in res {
            println!("{} {:?} {:.1}", r.success, r.displacement_m, r.rotation_deg);
        }
        let fp = control::floss::FlossParams {
            strokes: 4,
            ..Default::default()
        };
        let res = robots::tasks::floss(&mut rig, 1, 0, fp, 400.0, &mut frame).unwrap();
        for r in res {
            println!("{} {:?} {:.1}", r.success, r.displacement_m, r.rotation_deg);
        }
        return;
    }
    let res = robots::tasks::ratchet(&mut rig, 1, 0, p, 120.0, &mut frame).unwrap();
    for r in res {
        println!("{} {:?} {:.1}", r.success, r.displacement_m, r.rotation_deg);
    }
}
