//! `cordon run`: a scenario's robots carry out a task plan (stage, ratchet:N, floss:N).

use crate::commands::sim::load;
use crate::error::{CliError, CliResult};
use crate::output::print_json;
use lab::figures::{self, Shape};
use lab::replay;
use robots::plan::{parse_plan, run_plan, PlanReport};
use robots::Rig;
use std::path::{Path, PathBuf};

/// Flags of `run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A scenario TOML file, or the name of a built-in scenario (`cordon scenarios` lists them).
    #[arg(value_name = "SCENARIO", default_value = "prebound")]
    pub scenario: String,
    /// The task plan, comma-separated, replacing the scenario's `plan`: `stage`, `ratchet:N`
    /// (N iterations towards the robot holding the rope's end), `floss:N` (N strokes).
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// Override a field by its dotted path, validated like the file (`rope.friction=0`,
    /// `robot.1.battery=0.3`). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Seed of the robots' sensor noise (replaces the scenario's `seed`).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Print the report as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write an SVG snapshot of the scene at the start and after each plan item here.
    #[arg(long, value_name = "DIR")]
    pub svg_dir: Option<PathBuf>,
    /// Write a self-contained HTML replay of the run (30 frames/s: boxes, robots with their
    /// states, the rope coloured by tension, the events on a timeline) to this file.
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
}

/// The replay's scene for a rig: its boxes, robots and rope.
fn replay_scene(rig: &Rig, title: &str) -> replay::Scene {
    let m = rig.world.model();
    replay::Scene {
        title: title.to_string(),
        boxes: rig
            .boxes
            .iter()
            .enumerate()
            .map(|(k, &b)| match m.bodies[b].shape {
                physics::Shape::Rectangle { length, width } => {
                    replay::BoxShape::new(format!("box {}", k + 1), length, width)
                }
                _ => replay::BoxShape::new(format!("box {}", k + 1), 0.1, 0.1),
            })
            .collect(),
        robots: rig
            .robots
            .iter()
            .enumerate()
            .map(|(k, r)| match r.spec.kind {
                robots::RobotKind::B14 => {
                    replay::RobotShape::disk(&r.name, r.spec.radius_m, replay::robot_colour(k))
                }
                robots::RobotKind::Pioneer => replay::RobotShape::rect(
                    &r.name,
                    r.spec.size_m[0],
                    r.spec.size_m[1],
                    replay::robot_colour(k),
                ),
            })
            .collect(),
        rope_segments: rig
            .rope
            .map(|r| vec![m.ropes[r].segments])
            .unwrap_or_default(),
    }
}

/// Pushes the rig's current state as a replay frame if one is due.
fn record(rec: &mut replay::Recorder, rig: &Rig, force: bool) -> Result<(), replay::ReplayError> {
    let s = rig.world.state();
    let pose = |b: usize| geom::Pose {
        position: s.body_position[b],
        heading: s.body_angle[b],
    };
    let boxes: Vec<geom::Pose> = rig.boxes.iter().map(|&b| pose(b)).collect();
    let robots: Vec<geom::Pose> = rig.robots.iter().map(|r| pose(r.body)).collect();
    let states: Vec<&str> = rig.robots.iter().map(|r| r.state).collect();
    let (nodes, tensions): (&[physics::DVec2], &[f64]) = match rig.rope {
        Some(r) => (rig.world.rope_nodes(r), rig.world.segment_tension(r)),
        None => (&[], &[]),
    };
    let t = rig.world.time();
    if force {
        rec.force_frame(t, &boxes, &robots, &states, nodes, tensions)?;
    } else if rec.is_due(t) {
        rec.push_frame(t, &boxes, &robots, &states, nodes, tensions)?;
    }
    Ok(())
}

/// Runs `run`.
pub fn run(args: RunArgs) -> CliResult<()> {
    let mut set = args.set.clone();
    if let Some(seed) = args.seed {
        set.push(format!("seed={seed}"));
    }
    if let Some(plan) = &args.plan {
        let items: Vec<String> = plan
            .split(',')
            .map(|s| format!("\"{}\"", s.trim()))
            .collect();
        set.push(format!("plan=[{}]", items.join(", ")));
    }
    let sc = load(&args.scenario, &set).map_err(|e| match (e, &args.plan) {
        (CliError::Input { field, reason }, Some(_)) if field.ends_with(": plan") => {
            CliError::input("--plan", reason)
        }
        (e, _) => e,
    })?;
    let steps = parse_plan(&sc.file.plan).map_err(|e| CliError::input("--plan", e))?;
    if steps.is_empty() {
        return Err(CliError::input(
            "--plan",
            "the plan is empty: give --plan or a scenario with `plan`",
        ));
    }
    let (bonnie, clyde) = sc.rope_robots().ok_or_else(|| {
        CliError::input(
            &args.scenario,
            "needs two robots holding the rope's ends (`holds = \"start\"` and `\"end\"`)",
        )
    })?;
    let mut rig = sc
        .build_rig()
        .map_err(|e| CliError::input(format!("{}: {}", args.scenario, e.field), e.reason))?;
    let mut recorder = match &args.html {
        Some(_) => Some(
            replay::Recorder::new(replay_scene(&rig, &sc.file.name), 30.0)
                .map_err(|e| CliError::Failed(format!("replay: {e}")))?,
        ),
        None => None,
    };
    let mut replay_error: Option<replay::ReplayError> = None;
    if let Some(rec) = recorder.as_mut() {
        if let Err(e) = record(rec, &rig, true) {
            replay_error = Some(e);
        }
    }
    if let Some(dir) = &args.svg_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", dir.display())))?;
        snapshot(&dir.join("00-start.svg"), &rig, "start")?;
    }
    let mut total = PlanReport {
        tasks: vec![],
        success: true,
        error: None,
        sim_seconds: 0.0,
        wall_seconds: 0.0,
        real_time_factor: 0.0,
    };
    for (k, step) in steps.iter().enumerate() {
        let r = run_plan(
            &mut rig,
            std::slice::from_ref(step),
            bonnie,
            clyde,
            Default::default(),
            Default::default(),
            &mut |r: &Rig| {
                if let (Some(rec), None) = (recorder.as_mut(), replay_error.as_ref()) {
                    if let Err(e) = record(rec, r, false) {
                        replay_error = Some(e);
                    }
                }
            },
        );
        total.success &= r.success;
        total.sim_seconds += r.sim_seconds;
        total.wall_seconds += r.wall_seconds;
        total.tasks.extend(r.tasks);
        if let Some(dir) = &args.svg_dir {
            let label = format!("{step:?}").to_lowercase().replace(['(', ')'], "-");
            let name = format!("{:02}-{}.svg", k + 1, label.trim_end_matches('-'));
            snapshot(&dir.join(name), &rig, &format!("after {step:?}"))?;
        }
        if r.error.is_some() {
            total.error = r.error;
            break;
        }
    }
    if let (Some(path), Some(mut rec)) = (&args.html, recorder) {
        if let Some(e) = replay_error {
            return Err(CliError::Failed(format!("replay: {e}")));
        }
        let fail = |e: replay::ReplayError| CliError::Failed(format!("replay: {e}"));
        record(&mut rec, &rig, true).map_err(fail)?;
        for e in &rig.log.events {
            rec.push_event(e.time_s, &e.robot, &e.what).map_err(fail)?;
        }
        let rp = rec.finish().map_err(fail)?;
        replay::write_html(&rp, path)
            .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))?;
    }
    total.real_time_factor = if total.wall_seconds > 0.0 {
        total.sim_seconds / total.wall_seconds
    } else {
        0.0
    };
    if args.json {
        print_json(&total)?;
    } else {
        println!(
            "{:<8} {:>7} {:>9} {:>16} {:>10} {:>8}",
            "skill", "success", "time (s)", "moved [dx, dy] m", "turn (°)", "enclosed"
        );
        for t in &total.tasks {
            println!(
                "{:<8} {:>7} {:>9.1} {:>16} {:>10.1} {:>8}",
                t.skill,
                t.success,
                t.duration_s,
                format!("[{:.3}, {:.3}]", t.displacement_m[0], t.displacement_m[1]),
                t.rotation_deg,
                t.enclosed.map_or("-".to_string(), |e| e.to_string())
            );
        }
        println!(
            "{:.1} s simulated in {:.2} s (real-time factor {:.1})",
            total.sim_seconds, total.wall_seconds, total.real_time_factor
        );
    }
    if let Some(e) = &total.error {
        return Err(CliError::Failed(format!("the world failed: {e}")));
    }
    Ok(())
}

/// Boxes filled, robots as 16-gons (or rectangles) with a heading tick, the rope as a line.
fn snapshot(path: &Path, rig: &Rig, what: &str) -> CliResult<()> {
    let s = rig.world.state();
    let mut shapes = Vec::new();
    for (k, &b) in rig.boxes.iter().enumerate() {
        shapes.push(Shape {
            vertices: robots::metrics::body_corners(&rig.world, b)
                .iter()
                .map(|v| (v.x, v.y))
                .collect(),
            label: format!("{}", k + 1),
            color: k,
            filled: true,
        });
    }
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for (k, r) in rig.robots.iter().enumerate() {
        let c = s.body_position[r.body];
        let a = s.body_angle[r.body];
        let n = 16;
        let vertices = (0..n)
            .map(|i| {
                let p = c + r
                    .spec
                    .rim_at(std::f64::consts::TAU * i as f64 / n as f64)
                    .rotate(physics::DVec2::from_angle(a));
                (p.x, p.y)
            })
            .collect();
        shapes.push(Shape {
            vertices,
            label: r.name.clone(),
            color: 4 + k,
            filled: false,
        });
        let tip = c + physics::DVec2::from_angle(a) * r.spec.half_length();
        lines.push(vec![(c.x, c.y), (tip.x, tip.y)]);
    }
    if let Some(rope) = rig.rope {
        lines.push(
            rig.world
                .rope_nodes(rope)
                .iter()
                .map(|v| (v.x, v.y))
                .collect(),
        );
    }
    let title = format!("{what}, t = {:.1} s", rig.world.time());
    figures::scene(path, &shapes, &lines, &title)
        .map_err(|e| CliError::Failed(format!("cannot write figure: {e}")))
}
