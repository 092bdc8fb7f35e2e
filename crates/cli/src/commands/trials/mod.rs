//! `cordon trials`: a scenario's plan run once per seed, in parallel, one JSON line a trial,
//! then each skill's reliability (successes out of attempts, the paper's Figure 9); and
//! `cordon trials merge`, which combines the files of shards into that summary.
//!
//! A trial is `cordon run --seed N` without outputs ([`run::prepare`], [`run::execute`]): it
//! depends on its seed alone, so the lines are the same whatever `--jobs`, `--shard` or a
//! resume is, apart from the wall-clock fields.
//!
//! The parts: [`seeds`] (which seeds a run covers), [`mod@line`] (the line format and the
//! experiment's identity), [`store`] (trial files: append, read back, torn lines),
//! [`progress`] (stderr), [`summary`] (the closing summary and throughput), [`merge`].

pub mod line;
pub mod merge;
pub mod progress;
pub mod seeds;
pub mod store;
pub mod summary;

use crate::commands::demo::DEMO_SCENARIO;
use crate::commands::run::{self, Outputs, Prepared};
use crate::commands::scenarios::SceneFlags;
use crate::error::{CliError, CliResult};
use lab::scenario::SceneSummary;
use line::{Identity, TrialLine};
use progress::{Progress, ProgressMode};
use robots::plan::PlanReport;
use seeds::Shard;
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::PathBuf;
use std::sync::{mpsc, Arc};
use store::Appender;
use summary::{per_hour, RunThroughput, Throughput, TrialsSummary};

/// `trials`: its flags, or the `merge` subcommand.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct TrialsCommand {
    /// `merge`, or none to run trials.
    #[command(subcommand)]
    pub command: Option<TrialsSubcommand>,
    /// The flags of a run.
    #[command(flatten)]
    pub args: TrialsArgs,
}

/// Subcommands of `trials`.
#[derive(clap::Subcommand, Debug)]
pub enum TrialsSubcommand {
    /// Combine trial files (the shards of one experiment) into its summary: refuses lines of
    /// another scenario hash, plan or seed range and repeated seeds, and reports missing seeds
    /// (exit 1 when any is missing).
    Merge(merge::MergeArgs),
}

/// Flags of `trials`.
#[derive(clap::Args, Debug, Clone)]
pub struct TrialsArgs {
    /// A scenario TOML file, or the name of a built-in scenario (`cordon scenarios` lists
    /// them). Default: `paper`.
    #[arg(value_name = "SCENARIO", default_value = DEMO_SCENARIO)]
    pub scenario: String,
    /// Number of trials of the experiment (all shards together), in 1..=1000000: seeds S,
    /// S+1, ..., S+N-1.
    #[arg(long, value_name = "N", allow_negative_numbers = true, required = true)]
    pub runs: Option<u64>,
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
    /// Run only shard I of N (from 0): the seeds with (seed - S) mod N = I. For a Slurm job
    /// array or a Kubernetes Indexed Job; `trials merge` combines the shards' files.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Append each trial's line to FILE as it finishes (instead of printing the lines on
    /// stdout). A rerun with the same FILE skips the seeds already there: a killed run resumes.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// How to show progress on stderr: `auto` is a bar on a terminal and a plain line at most
    /// every 5 s otherwise.
    #[arg(long, value_enum, value_name = "HOW", default_value_t = ProgressMode::Auto)]
    pub progress: ProgressMode,
    /// End with the summary as one JSON object on stdout (after the trial lines, if they go
    /// to stdout) instead of a table on stderr.
    #[arg(long)]
    pub json: bool,
    /// Run one generated scene per seed instead of SCENARIO: trial N runs the scene of
    /// `cordon scenarios generate --seed N` (with the generator flags below) with sensor
    /// seed N; its line carries the scene's draws and hash (`scene`).
    #[arg(long, conflicts_with = "scenario")]
    pub generated: bool,
    /// The generator's distribution (only with --generated).
    #[command(flatten)]
    pub scene: SceneFlags,
}

/// Runs `trials` or `trials merge`.
pub fn dispatch(cmd: TrialsCommand) -> CliResult<()> {
    match cmd.command {
        Some(TrialsSubcommand::Merge(args)) => merge::run(args),
        None => run(cmd.args),
    }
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
    fn new(args: &TrialsArgs) -> Self {
        Self {
            scenario: args.scenario.clone(),
            plan: args.plan.clone(),
            set: args.set.clone(),
            generated: args.generated.then(|| args.scene.clone()),
        }
    }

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

/// The validated flags of a run.
struct Plan {
    input: Arc<Input>,
    id: Identity,
    shard: Option<Shard>,
    jobs: usize,
    /// The seeds this run covers (its shard's share), ascending.
    seeds: Vec<u64>,
}

/// Checks every flag and the scenario, before anything runs or is written.
fn validate(args: &TrialsArgs) -> CliResult<Plan> {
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
    let runs = args
        .runs
        .ok_or_else(|| CliError::input("--runs", "is required"))?;
    if !(1..=1_000_000).contains(&runs) {
        return Err(CliError::input(
            "--runs",
            format!("must be in 1..=1000000, got {runs}"),
        ));
    }
    if args.seed_start.checked_add(runs - 1).is_none() {
        return Err(CliError::input(
            "--seed-start",
            format!(
                "the last seed, {} + {runs} - 1, overflows a 64-bit seed",
                args.seed_start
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
        None => cores(),
    };
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    if let Some(p) = &args.out {
        if p.is_dir() {
            return Err(CliError::input(
                "--out",
                format!("{} is a folder, not a file", p.display()),
            ));
        }
    }
    let input = Input::new(args);
    let (first, _) = input.prepare(args.seed_start)?;
    let id = match &input.generated {
        None => Identity::new(&first.scenario, args.seed_start, runs),
        Some(flags) => Identity::generated(
            &flags.params(args.seed_start, None)?,
            &args.set,
            first.scenario.file.plan.clone(),
            args.seed_start,
            runs,
        ),
    };
    drop(first);
    let seeds = shard
        .unwrap_or(Shard::ALL)
        .seeds(args.seed_start, runs)
        .collect();
    Ok(Plan {
        input: Arc::new(input),
        id,
        shard,
        jobs,
        seeds,
    })
}

/// Checks the flags and scenario of a run without running it.
pub fn check(args: &TrialsArgs) -> CliResult<()> {
    validate(args).map(|_| ())
}

/// The cores this process may use.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// CPU time of this process so far (user and system, all threads), s.
#[cfg(unix)]
fn cpu_seconds() -> Option<f64> {
    // SAFETY: getrusage writes into the zeroed struct it is given and reads nothing else.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return None;
    }
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    Some(t(u.ru_utime) + t(u.ru_stime))
}

/// CPU time is not measured off Unix.
#[cfg(not(unix))]
fn cpu_seconds() -> Option<f64> {
    None
}

/// Where the lines go: appended to `--out`, or printed on stdout in seed order.
enum Sink {
    File(Appender),
    Stdout {
        next: usize,
        pending: BTreeMap<u64, Option<TrialLine>>,
    },
}

impl Sink {
    /// Takes a finished trial's line (`None`: the trial failed to run and has no line).
    fn put(&mut self, seed: u64, line: Option<&TrialLine>, seeds: &[u64]) -> CliResult<()> {
        match self {
            Sink::File(f) => match line {
                Some(l) => f.append(l),
                None => Ok(()),
            },
            Sink::Stdout { next, pending } => {
                pending.insert(seed, line.cloned());
                let mut out = std::io::stdout().lock();
                while let Some(l) = seeds.get(*next).and_then(|s| pending.remove(s)) {
                    if let Some(l) = l {
                        out.write_all(l.to_json_line().as_bytes())
                            .and_then(|_| out.flush())
                            .map_err(|e| CliError::Failed(format!("cannot write stdout: {e}")))?;
                    }
                    *next += 1;
                }
                Ok(())
            }
        }
    }
}

/// Opens `--out` (or stdout) and reads back the trials already done: lines of this
/// experiment, by seed. A torn last line is cut off; lines of another experiment are refused.
fn open_sink(args: &TrialsArgs, id: &Identity) -> CliResult<(Sink, BTreeMap<u64, TrialLine>)> {
    let Some(path) = &args.out else {
        return Ok((
            Sink::Stdout {
                next: 0,
                pending: BTreeMap::new(),
            },
            BTreeMap::new(),
        ));
    };
    let existing = if path.exists() {
        Some(store::read(path, "--out")?)
    } else {
        None
    };
    let (done, torn) = match existing {
        Some(f) => {
            let (complete, torn) = (f.complete_len, f.torn_len);
            let done = store::check(f, path, "--out", id, "this run's")?;
            (done, (torn > 0).then_some((complete, torn)))
        }
        None => (BTreeMap::new(), None),
    };
    let mut appender = Appender::open(path)?;
    if let Some((complete, bytes)) = torn {
        eprintln!(
            "cordon trials: {}: dropped a torn last line ({bytes} bytes, a write cut short); \
             its trial runs again",
            path.display()
        );
        appender.truncate(complete)?;
    }
    let done = done.into_iter().map(|(s, l)| (s, l.line)).collect();
    Ok((Sink::File(appender), done))
}

/// Runs `trials`.
pub fn run(args: TrialsArgs) -> CliResult<()> {
    let done = collect(&args)?;
    if args.json {
        done.summary.write_json(&mut std::io::stdout().lock())?;
    } else {
        eprint!("{}", done.summary.table());
    }
    if let Some(e) = done.fault {
        return Err(e);
    }
    done.summary.verdict()
}

/// What a run of trials gave: its summary, every line of the experiment it holds (read back
/// or run), and the first error that kept a trial from having a line.
pub struct Collected {
    /// The closing summary.
    pub summary: TrialsSummary,
    /// The lines, by seed.
    pub lines: BTreeMap<u64, TrialLine>,
    /// The first trial that failed to run, if any.
    pub fault: Option<CliError>,
}

/// Runs the trials of `args` (resuming `--out`) and collects them, printing nothing on
/// stdout but the lines when there is no `--out`: the loop `trials` and `experiment` share.
pub fn collect(args: &TrialsArgs) -> CliResult<Collected> {
    let args = args.clone();
    let plan = validate(&args)?;
    let id = &plan.id;
    let (mut sink, mut done) = open_sink(&args, id)?;
    // Lines in the file for seeds outside this shard stay there, out of this summary.
    let mine: BTreeSet<u64> = plan.seeds.iter().copied().collect();
    let foreign = done.keys().filter(|s| !mine.contains(s)).count();
    done.retain(|s, _| mine.contains(s));
    let todo: Vec<u64> = plan
        .seeds
        .iter()
        .copied()
        .filter(|s| !done.contains_key(s))
        .collect();
    let shard = plan.shard.map_or(String::new(), |s| format!(", shard {s}"));
    eprintln!(
        "cordon trials: scenario `{}` ({}), plan {}, seeds {}..={}{shard}: {} trials, {} done \
         already, {} to run on {} jobs",
        id.scenario,
        id.scenario_hash,
        id.plan.join(","),
        id.seed_start,
        id.seed_end(),
        plan.seeds.len(),
        done.len(),
        todo.len(),
        plan.jobs
    );
    if foreign > 0 {
        eprintln!(
            "cordon trials: {foreign} lines of the output file belong to other shards; they \
             stay, outside this summary"
        );
    }
    let (wall, cpu0) = (std::time::Instant::now(), cpu_seconds());
    let mut progress = Progress::new(args.progress, todo.len() as u64, done.len() as u64);
    let ran = run_seeds(&plan, &todo, &mut sink, &mut progress)?;
    progress.finish();
    let wall_s = wall.elapsed().as_secs_f64();
    let cpu_s = cpu_seconds().zip(cpu0).map(|(end, start)| end - start);
    let (mut fault, mut new_sim) = (None, 0.0);
    let trials_run = ran.values().filter(|r| r.is_ok()).count() as u64;
    for (seed, r) in ran {
        match r {
            Ok(l) => {
                new_sim += l.sim_seconds;
                done.insert(seed, l);
            }
            Err(e) => {
                fault.get_or_insert(e);
            }
        }
    }
    let used = plan.jobs.min(cores());
    let throughput = Throughput::Run(RunThroughput {
        wall_seconds: wall_s,
        jobs: plan.jobs,
        cores: cores(),
        cores_used: used,
        trials_run,
        trials_resumed: (plan.seeds.len() - todo.len()) as u64,
        trials_per_hour: per_hour(trials_run, wall_s / 3600.0),
        trials_per_core_hour: per_hour(trials_run, wall_s / 3600.0 * used as f64),
        cpu_seconds: cpu_s,
        trials_per_cpu_hour: cpu_s.map(|c| per_hour(trials_run, c / 3600.0)),
        real_time_factor: run::rate(new_sim, wall_s),
    });
    let missing = plan
        .seeds
        .iter()
        .copied()
        .filter(|s| !done.contains_key(s))
        .collect();
    let summary = TrialsSummary::new(
        id,
        plan.shard.map(|s| s.to_string()),
        done.values(),
        missing,
        throughput,
    );
    Ok(Collected {
        summary,
        lines: done,
        fault,
    })
}

/// Runs the trials `todo` on `plan.jobs` threads, handing each line to `sink` as it finishes;
/// returns each seed's line, or the error that kept it from having one.
fn run_seeds(
    plan: &Plan,
    todo: &[u64],
    sink: &mut Sink,
    progress: &mut Progress,
) -> CliResult<BTreeMap<u64, CliResult<TrialLine>>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.jobs)
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start {} threads: {e}", plan.jobs)))?;
    type Ran = (
        PlanReport,
        Option<SceneSummary>,
        Option<lab::scenario::faults::FaultDraw>,
    );
    let (tx, rx) = mpsc::channel::<(u64, CliResult<Ran>)>();
    for &seed in todo {
        let (tx, input) = (tx.clone(), Arc::clone(&plan.input));
        // FIFO, so seeds start in order and stdout lines can be printed soon after they finish.
        pool.spawn_fifo(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                input.prepare(seed).and_then(|(p, scene)| {
                    let faults = p.scenario.fault_draw();
                    run::execute(p, Outputs::default()).map(|r| (r, scene, faults))
                })
            }))
            .unwrap_or_else(|_| Err(CliError::Failed(format!("trial {seed} panicked"))));
            let _ = tx.send((seed, r));
        });
    }
    drop(tx);
    let mut ran = BTreeMap::new();
    for (seed, r) in rx {
        let r =
            r.map(|(report, scene, faults)| TrialLine::new(&plan.id, seed, scene, &report, faults));
        match &r {
            Ok(l) => sink.put(seed, Some(l), todo)?,
            Err(e) => {
                // Keep going: the other trials' lines are still worth having.
                progress.println(&format!("error: trial {seed}: {e}"));
                sink.put(seed, None, todo)?;
            }
        }
        progress.tick();
        ran.insert(seed, r);
    }
    Ok(ran)
}
