//! `cordon run`: a scenario's robots carry out a task plan (bind, stage, ratchet:N, floss:N).

use crate::commands::sim::{read, validate};
use crate::error::{CliError, CliResult};
use crate::output::print_json;
use lab::figures;
use lab::replay;
use lab::scenario::Scenario;
use robots::plan::{parse_plan, run_plan, PlanReport, PlanStep};
use robots::tasks::TaskResult;
use robots::Rig;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Flags of `run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A scenario TOML file, or the name of a built-in scenario (`cordon scenarios` lists them).
    #[arg(value_name = "SCENARIO", default_value = crate::commands::demo::DEMO_SCENARIO)]
    pub scenario: String,
    /// The task plan, comma-separated, replacing the scenario's `plan`: `bind` (needs a
    /// Pioneer), `stage`, `ratchet:N` (N iterations towards the robot holding the rope's end),
    /// `floss:N` (N strokes).
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// Override a field by its dotted path, validated like the file (`rope.friction=0`,
    /// `robot.1.battery=0.3`). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Seed of the robots' sensor noise (replaces the scenario's `seed`), in 0..=2⁶⁴ − 1.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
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
            .map(|(k, &b)| match m.bodies[b.index()].shape {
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
            .map(|r| vec![m.ropes[r.index()].segments])
            .unwrap_or_default(),
    }
}

/// Pushes the rig's current state as a replay frame if one is due.
fn record(rec: &mut replay::Recorder, rig: &Rig, force: bool) -> Result<(), replay::ReplayError> {
    let s = rig.world.state();
    let pose = |b: physics::BodyId| geom::Pose {
        position: s.body_position[b.index()],
        heading: s.body_angle[b.index()],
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

/// A scenario loaded with its overrides and a validated plan, its rig built: ready to run.
pub struct Prepared {
    /// The scenario after `--set`, `--seed` and `--plan`.
    pub scenario: Scenario,
    /// The plan's items, in order.
    pub steps: Vec<PlanStep>,
    rig: Rig,
    bonnie: usize,
    clyde: usize,
}

/// Loads `scenario` (a file or a built-in name) with the overrides `set`, then `seed` and
/// `plan` (comma-separated items, replacing the scenario's), and builds its rig. Every error
/// is bad input naming the flag or field (`--plan`, `SCENARIO`, `prebound: robot.1.battery`).
pub fn prepare(
    scenario: &str,
    plan: Option<&str>,
    set: &[String],
    seed: Option<u64>,
) -> CliResult<Prepared> {
    finish(scenario, read(scenario, set)?, plan, seed)
}

/// As [`prepare`], for a scenario given as TOML `text` (a generated scene), named `label`
/// in errors.
pub fn prepare_text(
    label: &str,
    text: &str,
    plan: Option<&str>,
    set: &[String],
    seed: Option<u64>,
) -> CliResult<Prepared> {
    let file = lab::scenario::parse(text, set).map_err(|e| {
        if e.field == "--set" {
            CliError::input("--set", e.reason)
        } else {
            CliError::input(format!("{label}: {}", e.field), e.reason)
        }
    })?;
    finish(label, file, plan, seed)
}

/// Sets `seed` and `plan` on a scenario file as read, validates it and builds its rig.
fn finish(
    name: &str,
    mut file: lab::scenario::ScenarioFile,
    plan: Option<&str>,
    seed: Option<u64>,
) -> CliResult<Prepared> {
    // The seed and plan are set on the file as read, not as `--set` text: a seed above
    // 2⁶³ − 1 has no TOML spelling, and a plan's errors quote the items the user typed.
    if let Some(seed) = seed {
        file.seed = seed;
    }
    if let Some(plan) = plan {
        file.plan = plan.split(',').map(|s| s.trim().to_string()).collect();
    }
    let sc = validate(name, file).map_err(|e| match (e, plan) {
        (CliError::Input { field, reason }, Some(_)) if field.ends_with(": plan") => {
            CliError::input("--plan", reason)
        }
        (e, _) => e,
    })?;
    prepared(name, sc)
}

/// The plan and rig of a loaded scenario.
fn prepared(scenario: &str, sc: Scenario) -> CliResult<Prepared> {
    let steps = parse_plan(&sc.file.plan).map_err(|e| CliError::input("--plan", e))?;
    if steps.is_empty() {
        return Err(CliError::input(
            "--plan",
            "the plan is empty: give --plan or a scenario with `plan`",
        ));
    }
    let (bonnie, clyde) = sc.rope_robots().ok_or_else(|| {
        CliError::input(
            scenario,
            "needs two robots holding the rope's ends (`holds = \"start\"` and `\"end\"`)",
        )
    })?;
    let rig = sc
        .build_rig()
        .map_err(|e| CliError::input(format!("{scenario}: {}", e.field), e.reason))?;
    Ok(Prepared {
        scenario: sc,
        steps,
        rig,
        bonnie,
        clyde,
    })
}

/// What a plan's run writes as it goes; the default writes nothing (a trial).
#[derive(Debug, Default, Clone, Copy)]
pub struct Outputs<'a> {
    /// Folder for an SVG snapshot at the start and after each plan item
    /// ([`snapshot_name`]); it must exist.
    pub svg_dir: Option<&'a Path>,
    /// The HTML replay's file, written at the end (also after a world failure, to show it).
    pub html: Option<&'a Path>,
}

/// The file name of the snapshot after the plan item `item` (`ratchet:3`), the `k`-th
/// (0 is the start, `item` then ignored): `00-start.svg`, `01-stage.svg`, `02-ratchet-3.svg`.
pub fn snapshot_name(k: usize, item: &str) -> String {
    if k == 0 {
        return "00-start.svg".to_string();
    }
    let label: String = item
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    format!("{k:02}-{label}.svg")
}

/// Runs a prepared plan item by item, writing `out` as it goes. A world that fails ends the
/// run with the report's `error` set (not an `Err`); `Err` is an output that could not be
/// written.
pub fn execute(p: Prepared, out: Outputs) -> CliResult<PlanReport> {
    execute_rig(p, out).map(|(report, _)| report)
}

/// [`execute`], returning the rig as the run left it (its world's end state) beside the
/// report.
pub fn execute_rig(p: Prepared, out: Outputs) -> CliResult<(PlanReport, Rig)> {
    let Prepared {
        scenario: sc,
        steps,
        mut rig,
        bonnie,
        clyde,
    } = p;
    let scale_n = tension_scale_n(&rig, bonnie, clyde);
    let mut recorder = match out.html {
        Some(_) => {
            let mut rec = replay::Recorder::new(replay_scene(&rig, &sc.file.name), 30.0)
                .map_err(|e| CliError::Failed(format!("replay: {e}")))?;
            rec.set_tension_scale_n(scale_n)
                .map_err(|e| CliError::Failed(format!("replay: {e}")))?;
            Some(rec)
        }
        None => None,
    };
    let mut replay_error: Option<replay::ReplayError> = None;
    if let Some(rec) = recorder.as_mut() {
        if let Err(e) = record(rec, &rig, true) {
            replay_error = Some(e);
        }
    }
    if let Some(dir) = out.svg_dir {
        snapshot(&dir.join(snapshot_name(0, "start")), &rig, "start", scale_n)?;
    }
    let mut total = PlanReport {
        tasks: vec![],
        success: true,
        error: None,
        sim_seconds: 0.0,
        wall_seconds: 0.0,
        real_time_factor: 0.0,
        state_hash: robots::plan::state_hash(&rig),
        sensors: robots::sense::rig_report(&rig),
    };
    for (k, step) in steps.iter().enumerate() {
        // `parse_plan` makes one step of each item, so the items label the steps.
        let item = sc.file.plan.get(k).map_or("step", |s| s.as_str());
        let r = run_plan(
            &mut rig,
            std::slice::from_ref(step),
            bonnie,
            clyde,
            &sc.plan_params(),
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
        total.state_hash = r.state_hash;
        if let Some(dir) = out.svg_dir {
            snapshot(
                &dir.join(snapshot_name(k + 1, item)),
                &rig,
                &format!("after {}", item.trim()),
                scale_n,
            )?;
        }
        if r.error.is_some() {
            total.error = r.error;
            break;
        }
    }
    if let (Some(path), Some(mut rec)) = (out.html, recorder) {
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
    total.real_time_factor = rate(total.sim_seconds, total.wall_seconds);
    Ok((total, rig))
}

/// Simulated seconds per wall second (0 when no wall time was measured).
pub fn rate(sim_seconds: f64, wall_seconds: f64) -> f64 {
    if wall_seconds > 0.0 {
        sim_seconds / wall_seconds
    } else {
        0.0
    }
}

/// One skill's tasks summed: how many, how many succeeded, and how fast they simulated.
#[derive(Debug, Clone, Serialize)]
pub struct SkillTally {
    /// `stage`, `bind`, `ratchet` or `floss`.
    pub skill: String,
    /// Tasks of this skill run (a ratchet:3 is three).
    pub attempts: usize,
    /// Of those, the ones that met the skill's success definition.
    pub successes: usize,
    /// Simulated time of those tasks, s.
    pub sim_seconds: f64,
    /// Wall time of those tasks, s.
    pub wall_seconds: f64,
    /// Simulated seconds per wall second over those tasks.
    pub real_time_factor: f64,
}

/// Adds `tasks` to `tallies`, one tally per skill in order of first appearance.
pub fn tally(tallies: &mut Vec<SkillTally>, tasks: &[TaskResult]) {
    for t in tasks {
        add_attempt(tallies, &t.skill, t.success, t.duration_s, t.wall_seconds);
    }
}

/// Adds one attempt of `skill` (its success, simulated `duration_s` s and `wall_s` s of wall
/// time) to `tallies`, opening the skill's tally on its first attempt.
pub fn add_attempt(
    tallies: &mut Vec<SkillTally>,
    skill: &str,
    success: bool,
    duration_s: f64,
    wall_s: f64,
) {
    let k = match tallies.iter().position(|s| s.skill == skill) {
        Some(k) => k,
        None => {
            tallies.push(SkillTally {
                skill: skill.to_string(),
                attempts: 0,
                successes: 0,
                sim_seconds: 0.0,
                wall_seconds: 0.0,
                real_time_factor: 0.0,
            });
            tallies.len() - 1
        }
    };
    let s = &mut tallies[k];
    s.attempts += 1;
    s.successes += usize::from(success);
    s.sim_seconds += duration_s;
    s.wall_seconds += wall_s;
    s.real_time_factor = rate(s.sim_seconds, s.wall_seconds);
}

/// The report of `run --json` and of `demo`'s `summary.json`: which scenario, plan and seed
/// ran, the plan's report, and each skill's tally.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// The scenario's `name`.
    pub scenario: String,
    /// The plan as run.
    pub plan: Vec<String>,
    /// The sensor-noise seed.
    pub seed: u64,
    /// Tasks, success, error, sim and wall seconds, real-time factor.
    #[serde(flatten)]
    pub report: PlanReport,
    /// Per skill: attempts, successes, its real-time factor.
    pub skills: Vec<SkillTally>,
    /// The faults the run drew (`[faults]`); absent when the scenario has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<lab::scenario::faults::FaultDraw>,
}

impl RunSummary {
    /// The summary of `report`, a run of `sc`.
    pub fn new(sc: &Scenario, report: PlanReport) -> Self {
        let mut skills = Vec::new();
        tally(&mut skills, &report.tasks);
        Self {
            scenario: sc.file.name.clone(),
            plan: sc.file.plan.clone(),
            seed: sc.file.seed,
            report,
            skills,
            faults: sc.fault_draw(),
        }
    }

    /// Prints the task table, each skill's real-time factor and the whole run's on stdout.
    pub fn print_table(&self) {
        println!(
            "{:<8} {:>7} {:>9} {:>16} {:>11} {:>10} {:>8}  failure",
            "skill",
            "success",
            "time (s)",
            "moved [dx, dy] m",
            "advance (m)",
            "turn (°)",
            "enclosed"
        );
        for t in &self.report.tasks {
            println!(
                "{:<8} {:>7} {:>9.1} {:>16} {:>11} {:>10.1} {:>8}  {}",
                t.skill,
                t.success,
                t.duration_s,
                format!("[{:.3}, {:.3}]", t.displacement_m[0], t.displacement_m[1]),
                t.advance_m.map_or("-".to_string(), |a| format!("{a:.3}")),
                t.rotation_deg,
                t.enclosed.map_or("-".to_string(), |e| e.to_string()),
                t.failure.as_deref().unwrap_or("")
            );
        }
        for s in &self.skills {
            println!(
                "{:<8} {}/{} succeeded, {:.1} s simulated in {:.2} s (real-time factor {:.1})",
                s.skill, s.successes, s.attempts, s.sim_seconds, s.wall_seconds, s.real_time_factor
            );
        }
        println!(
            "{:.1} s simulated in {:.2} s (real-time factor {:.1})",
            self.report.sim_seconds, self.report.wall_seconds, self.report.real_time_factor
        );
    }

    /// The exit status the run's outcome maps to: `Ok` when every task succeeded, 1
    /// ([`CliError::Failed`]) when the world failed, 3 ([`CliError::Unsuccessful`]) when the
    /// plan ran to its end but a task missed its success definition.
    pub fn outcome(&self) -> CliResult<()> {
        if let Some(e) = &self.report.error {
            return Err(CliError::Failed(format!("the world failed: {e}")));
        }
        if !self.report.success {
            let failed: Vec<String> = self
                .report
                .tasks
                .iter()
                .enumerate()
                .filter(|(_, t)| !t.success)
                .map(|(k, t)| {
                    format!(
                        "task {} ({}: {})",
                        k + 1,
                        t.skill,
                        t.failure.as_deref().unwrap_or("failed")
                    )
                })
                .collect();
            return Err(CliError::Unsuccessful(format!(
                "the plan ran, but {} of {} tasks failed: {}",
                failed.len(),
                self.report.tasks.len(),
                failed.join(", ")
            )));
        }
        Ok(())
    }
}

/// Runs `run`.
pub fn run(args: RunArgs) -> CliResult<()> {
    let p = prepare(&args.scenario, args.plan.as_deref(), &args.set, args.seed)?;
    let sc = p.scenario.clone();
    crate::output::check_outputs(&[("--html", args.html.as_deref())])?;
    if let Some(dir) = &args.svg_dir {
        crate::output::check_out_dir("--svg-dir", dir)?;
    }
    let created = match &args.svg_dir {
        Some(dir) => crate::output::create_out_dir("--svg-dir", dir)?,
        None => None,
    };
    // Every output waits in the batch until the plan has run (a failed task still writes
    // them; an output that cannot be written writes none).
    let batch = lab::atomic::Batch::begin();
    let report = execute(
        p,
        Outputs {
            svg_dir: args.svg_dir.as_deref(),
            html: args.html.as_deref(),
        },
    );
    let report = match report.and_then(|r| crate::output::commit(batch).map(|()| r)) {
        Ok(r) => r,
        Err(e) => {
            if let (Some(dir), Some(created)) = (&args.svg_dir, created) {
                // Made by this run and left empty: gone again.
                crate::output::remove_created_dirs(dir, &created);
            }
            return Err(e);
        }
    };
    let summary = RunSummary::new(&sc, report);
    if args.json {
        print_json(&summary)?;
    } else {
        summary.print_table();
    }
    summary.outcome()
}

/// The top of the tension colour scale of a rig's replay and snapshots, N: the full drive
/// forces of the two robots holding the rope's ends added (the most they can pull against
/// each other with), rounded up to a multiple of 50 N. Fixed by the scenario's robots, not
/// by the run, so every snapshot and the replay of a scenario share one scale.
pub fn tension_scale_n(rig: &Rig, bonnie: usize, clyde: usize) -> f64 {
    let f = rig.robots[bonnie].spec.max_force_n + rig.robots[clyde].spec.max_force_n;
    ((f / 50.0).ceil() * 50.0).max(50.0)
}

/// The floor as the replay shows it: tan boxes, robots in their replay colours with their
/// states, the rope coloured by tension on the scenario's fixed scale.
fn snapshot(path: &Path, rig: &Rig, what: &str, scale_n: f64) -> CliResult<()> {
    let s = rig.world.state();
    let boxes = rig
        .boxes
        .iter()
        .enumerate()
        .map(|(k, &b)| figures::FloorBox {
            corners: robots::metrics::body_corners(&rig.world, b)
                .iter()
                .map(|v| (v.x, v.y))
                .collect(),
            label: format!("box {}", k + 1),
        })
        .collect();
    let robots = rig
        .robots
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let c = s.body_position[r.body.index()];
            let a = s.body_angle[r.body.index()];
            let outline: Vec<(f64, f64)> = match r.spec.kind {
                robots::RobotKind::Pioneer => robots::metrics::body_corners(&rig.world, r.body)
                    .iter()
                    .map(|v| (v.x, v.y))
                    .collect(),
                robots::RobotKind::B14 => (0..48)
                    .map(|i| {
                        let p =
                            c + physics::DVec2::from_angle(std::f64::consts::TAU * i as f64 / 48.0)
                                * r.spec.radius_m;
                        (p.x, p.y)
                    })
                    .collect(),
            };
            figures::FloorRobot {
                name: r.name.clone(),
                state: r.state.to_string(),
                outline,
                centre: (c.x, c.y),
                heading_rad: a,
                front_m: r.spec.half_length(),
                colour: figures::hex_colour(replay::robot_colour(k)),
            }
        })
        .collect();
    let ropes = rig
        .rope
        .map(|rope| {
            vec![figures::FloorRope {
                nodes: rig
                    .world
                    .rope_nodes(rope)
                    .iter()
                    .map(|v| (v.x, v.y))
                    .collect(),
                tensions_n: rig.world.segment_tension(rope).to_vec(),
            }]
        })
        .unwrap_or_default();
    let floor = figures::Floor {
        title: format!("{what}, t = {:.1} s", rig.world.time()),
        boxes,
        robots,
        ropes,
        tension_scale_n: scale_n,
        tension_scale_note: "scale fixed for the scenario".into(),
    };
    figures::floor(path, &floor).map_err(|e| CliError::Failed(format!("cannot write figure: {e}")))
}
