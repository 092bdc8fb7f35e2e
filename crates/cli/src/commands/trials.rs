//! `cordon trials`: a scenario's plan run once per seed, in parallel, one JSON line a trial in
//! seed order, then each skill's reliability (successes out of attempts, the paper's Figure 9).
//!
//! A trial is `cordon run --seed N` without outputs ([`run::prepare`], [`run::execute`]): it
//! depends on its seed alone, so the lines are the same whatever `--jobs` is, apart from the
//! wall-clock fields.

use crate::commands::demo::DEMO_SCENARIO;
use crate::commands::run::{self, rate, tally, Outputs, Prepared, SkillTally};
use crate::commands::scenarios::SceneFlags;
use crate::error::{CliError, CliResult};
use lab::scenario::SceneSummary;
use robots::plan::PlanReport;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::sync::{mpsc, Arc};

/// Flags of `trials`.
#[derive(clap::Args, Debug)]
pub struct TrialsArgs {
    /// A scenario TOML file, or the name of a built-in scenario (`cordon scenarios` lists
    /// them). Default: `paper`.
    #[arg(value_name = "SCENARIO", default_value = DEMO_SCENARIO)]
    pub scenario: String,
    /// Number of trials, in 1..=1000000: seeds S, S+1, ..., S+N-1.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub runs: u64,
    /// The first trial's sensor-noise seed, S.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub seed_start: u64,
    /// The task plan, comma-separated, replacing the scenario's `plan`: `bind` (needs a
    /// Pioneer), `stage`, `ratchet:N` (N iterations), `floss:N` (N strokes).
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// Override a field by its dotted path, validated like the file (`rope.friction=0`,
    /// `robot.1.battery=0.3`). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Trials run at once, in 1..=1024 (one thread each). Default: the machine's cores.
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// End with the reliability summary as one JSON object on stdout (after the trial
    /// lines) instead of a table on stderr.
    #[arg(long)]
    pub json: bool,
    /// Run one generated scene per seed instead of SCENARIO: trial N runs the scene of
    /// `cordon scenarios generate --seed N` (with the generator flags below) with sensor
    /// seed N; its line carries the scene's parameters and hash (`scene`).
    #[arg(long, conflicts_with = "scenario")]
    pub generated: bool,
    /// The generator's distribution (only with --generated).
    #[command(flatten)]
    pub scene: SceneFlags,
}

/// One task of a trial's line.
#[derive(Debug, Serialize)]
struct TrialTask {
    skill: String,
    success: bool,
    failure: Option<String>,
    duration_s: f64,
    displacement_m: [f64; 2],
    rotation_deg: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    advance_m: Option<f64>,
    enclosed: Option<bool>,
}

/// One trial's line.
#[derive(Debug, Serialize)]
struct TrialLine {
    seed: u64,
    /// The generated scene of this trial (`--generated`).
    #[serde(skip_serializing_if = "Option::is_none")]
    scene: Option<SceneSummary>,
    success: bool,
    /// The physics error that ended the trial early, if any.
    error: Option<String>,
    tasks: Vec<TrialTask>,
    sim_seconds: f64,
    wall_seconds: f64,
    real_time_factor: f64,
}

impl TrialLine {
    fn new(seed: u64, scene: Option<SceneSummary>, r: &PlanReport) -> Self {
        Self {
            seed,
            scene,
            success: r.success,
            error: r.error.clone(),
            tasks: r
                .tasks
                .iter()
                .map(|t| TrialTask {
                    skill: t.skill.clone(),
                    success: t.success,
                    failure: t.failure.clone(),
                    duration_s: t.duration_s,
                    displacement_m: t.displacement_m,
                    rotation_deg: t.rotation_deg,
                    advance_m: t.advance_m,
                    enclosed: t.enclosed,
                })
                .collect(),
            sim_seconds: r.sim_seconds,
            wall_seconds: r.wall_seconds,
            real_time_factor: r.real_time_factor,
        }
    }
}

/// The closing summary.
#[derive(Debug, Serialize)]
struct TrialsSummary {
    scenario: String,
    plan: Vec<String>,
    seed_start: u64,
    runs: u64,
    /// Trials in which every task succeeded.
    trials_succeeded: u64,
    /// Trials whose world failed (numerically) before the plan's end.
    world_failures: u64,
    /// Per skill over all trials: successes out of attempts, and its real-time factor.
    skills: Vec<SkillTally>,
    /// Simulated seconds of all trials.
    sim_seconds: f64,
    /// Wall time of the whole command, s.
    wall_seconds: f64,
    /// Simulated seconds per wall second of the whole command (all jobs together).
    real_time_factor: f64,
    jobs: usize,
}

/// What a trial runs: a scenario (file or built-in name) or one generated scene per seed.
#[derive(Debug, Clone)]
struct Input {
    scenario: String,
    plan: Option<String>,
    set: Vec<String>,
    generated: Option<SceneFlags>,
}

impl Input {
    /// Trial `seed`'s prepared run and, for a generated scene, its summary.
    fn prepare(&self, seed: u64) -> CliResult<(Prepared, Option<SceneSummary>)> {
        match &self.generated {
            None => run::prepare(&self.scenario, self.plan.as_deref(), &self.set, Some(seed))
                .map(|p| (p, None)),
            Some(flags) => {
                let g = SceneFlags::generate(&flags.params(seed, None)?)?;
                let label = format!("generated scene {seed}");
                run::prepare_text(&label, &g.text, self.plan.as_deref(), &self.set, Some(seed))
                    .map(|p| (p, Some(g.summary)))
            }
        }
    }
}

/// Runs `trials`.
pub fn run(args: TrialsArgs) -> CliResult<()> {
    if !args.generated {
        let s = &args.scene;
        for (flag, given) in [
            ("--boxes", s.boxes.is_some()),
            ("--box-count", s.box_count.is_some()),
            ("--side-m", s.side_m.is_some()),
            ("--mass-kg", s.mass_kg.is_some()),
            ("--gap-m", s.gap_m.is_some()),
            ("--spread-deg", s.spread_deg.is_some()),
            ("--heading-deg", s.heading_deg.is_some()),
            ("--centre-m", s.centre_m.is_some()),
        ] {
            if given {
                return Err(CliError::input(flag, "only meaningful with --generated"));
            }
        }
    }
    if !(1..=1_000_000).contains(&args.runs) {
        return Err(CliError::input(
            "--runs",
            format!("must be in 1..=1000000, got {}", args.runs),
        ));
    }
    if args.seed_start.checked_add(args.runs - 1).is_none() {
        return Err(CliError::input(
            "--seed-start",
            format!(
                "the last seed, {} + {} - 1, overflows a 64-bit seed",
                args.seed_start, args.runs
            ),
        ));
    }
    let jobs = match args.jobs {
        Some(j) if (1..=1024).contains(&j) => j,
        Some(j) => {
            return Err(CliError::input(
                "--jobs",
                format!("must be in 1..=1024, got {j}"),
            ))
        }
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    // Validates every flag once, before any trial starts or prints.
    let input = Arc::new(Input {
        scenario: args.scenario.clone(),
        plan: args.plan.clone(),
        set: args.set.clone(),
        generated: args.generated.then(|| args.scene.clone()),
    });
    let (first, _) = input.prepare(args.seed_start)?;
    let sc = first.scenario.clone();
    drop(first);
    // A generated run has a scene per seed: it is named by the generator.
    let name = if args.generated {
        "generated".to_string()
    } else {
        sc.file.name.clone()
    };
    eprintln!(
        "cordon trials: scenario `{}`, plan {}, seeds {}..={}, {jobs} jobs",
        name,
        sc.file.plan.join(","),
        args.seed_start,
        args.seed_start + (args.runs - 1)
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start {jobs} threads: {e}")))?;
    let wall = std::time::Instant::now();
    type Outcome = CliResult<(PlanReport, Option<SceneSummary>)>;
    let (tx, rx) = mpsc::channel::<(u64, Outcome)>();
    for seed in args.seed_start..=args.seed_start + (args.runs - 1) {
        let (tx, input) = (tx.clone(), Arc::clone(&input));
        // FIFO, so seeds start in order and lines can be printed soon after they finish.
        pool.spawn_fifo(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                input
                    .prepare(seed)
                    .and_then(|(p, scene)| run::execute(p, Outputs::default()).map(|r| (r, scene)))
            }))
            .unwrap_or_else(|_| Err(CliError::Failed(format!("trial {seed} panicked"))));
            let _ = tx.send((seed, r));
        });
    }
    drop(tx);
    let mut pending = BTreeMap::new();
    let mut next = args.seed_start;
    let mut skills = Vec::new();
    let (mut succeeded, mut world_failures, mut sim) = (0, 0, 0.0);
    let mut stdout = std::io::stdout().lock();
    let mut fault = None;
    for (seed, r) in rx {
        pending.insert(seed, r);
        while let Some(r) = pending.remove(&next) {
            match r {
                Ok((report, scene)) => {
                    let line = serde_json::to_string(&TrialLine::new(next, scene, &report))
                        .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
                    writeln!(stdout, "{line}")
                        .and_then(|_| stdout.flush())
                        .map_err(|e| CliError::Failed(format!("cannot write stdout: {e}")))?;
                    tally(&mut skills, &report.tasks);
                    succeeded += u64::from(report.success);
                    world_failures += u64::from(report.error.is_some());
                    sim += report.sim_seconds;
                }
                // Keep going: the other trials' lines are still worth having.
                Err(e) => {
                    eprintln!("error: trial {next}: {e}");
                    fault.get_or_insert(e);
                }
            }
            next += 1;
        }
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let summary = TrialsSummary {
        scenario: name.clone(),
        plan: sc.file.plan.clone(),
        seed_start: args.seed_start,
        runs: args.runs,
        trials_succeeded: succeeded,
        world_failures,
        skills,
        sim_seconds: sim,
        wall_seconds: wall_s,
        real_time_factor: rate(sim, wall_s),
        jobs,
    };
    if args.json {
        let line = serde_json::to_string(&summary)
            .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
        writeln!(stdout, "{line}")
            .map_err(|e| CliError::Failed(format!("cannot write stdout: {e}")))?;
    } else {
        eprintln!("{:<8} {:>9} {:>8}", "skill", "successes", "rate");
        for s in &summary.skills {
            eprintln!(
                "{:<8} {:>9} {:>7.0}%   (real-time factor {:.1})",
                s.skill,
                format!("{}/{}", s.successes, s.attempts),
                100.0 * s.successes as f64 / s.attempts.max(1) as f64,
                s.real_time_factor
            );
        }
        eprintln!(
            "{}/{} trials succeeded, {} world failures; {:.0} s simulated in {:.2} s on {} jobs \
             (real-time factor {:.1}, {:.2} trials/s)",
            summary.trials_succeeded,
            summary.runs,
            summary.world_failures,
            summary.sim_seconds,
            summary.wall_seconds,
            summary.jobs,
            summary.real_time_factor,
            summary.runs as f64 / wall_s.max(1e-9)
        );
    }
    if let Some(e) = fault {
        return Err(e);
    }
    if world_failures > 0 {
        return Err(CliError::Failed(format!(
            "{world_failures} of {} trials' worlds failed (their lines carry the error)",
            args.runs
        )));
    }
    Ok(())
}
