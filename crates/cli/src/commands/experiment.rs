//! `cordon experiment reliability`: the paper's Figure 9 under a battery fault. For each
//! starting battery level of a sweep, the scenario's plan runs once per seed through the
//! trials loop ([`crate::commands::trials::collect`], with `[faults.battery]` set by
//! `--set`), each level's lines in a file of their own in the output folder (so a killed run
//! resumes); then per level and skill the successes out of attempts with their Wilson 95 %
//! interval, the failures by kind, a summary (`summary.json`, `summary.md`) and a figure of
//! each skill's reliability against the starting level with the paper's rates marked
//! (`reliability.svg`, `reliability.png`).

use crate::commands::trials::{self, line::TrialLine, progress::ProgressMode, TrialsArgs};
use crate::error::{CliError, CliResult};
use lab::figures::{line_plot, Axes, Series};
use lab::stats::wilson95;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `experiment`'s subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum ExperimentCommand {
    /// Each skill's reliability against the robots' starting battery level (Figure 9), with
    /// Wilson 95 % intervals, failures by kind and the paper's rates marked.
    Reliability(ReliabilityArgs),
    /// Where boxes end after a lasso (and with --robots the robots' binding) pulls them tight,
    /// against the wrapping analysis' prediction: agreement, jammed ends, perimeter error.
    Binding(crate::commands::experiment_binding::BindingArgs),
}

/// Flags of `experiment reliability`.
#[derive(clap::Args, Debug)]
pub struct ReliabilityArgs {
    /// A scenario TOML file or a built-in name. Default: `prebound`.
    #[arg(value_name = "SCENARIO", default_value = "prebound")]
    pub scenario: String,
    /// Trials per battery level, in 1..=1000000 (seeds S..S+N-1 at every level).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub runs: u64,
    /// Starting battery levels of every robot, comma-separated fractions in [0, 1].
    #[arg(
        long,
        value_name = "L,L,...",
        default_value = "0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0"
    )]
    pub battery_levels: String,
    /// J drawn from the battery per J of motor work, in [0, 1000] (0: the level stays at its
    /// start).
    #[arg(
        long,
        value_name = "J/J",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub drain: f64,
    /// A sweep of the drain instead of `--drain`: comma-separated J/J, each in [0, 1000].
    /// Each drain's lines go in `DIR/drain-D/` (D as given).
    #[arg(long, value_name = "D,D,...", conflicts_with = "drain")]
    pub drains: Option<String>,
    /// Energy of a full battery, J, in (0, 1e9].
    #[arg(
        long,
        value_name = "J",
        default_value_t = 20_000.0,
        allow_negative_numbers = true
    )]
    pub capacity_j: f64,
    /// The task plan, replacing the scenario's (as `trials --plan`).
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// The first seed, S.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed_start: u64,
    /// Override a scenario field (as `trials --set`). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Trials at once, in 1..=1024. Default: the machine's cores.
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Folder for the trial lines, summary and figures (created if absent; rerun with the
    /// same flags to resume).
    #[arg(long, value_name = "DIR")]
    pub out_dir: PathBuf,
    /// Progress on stderr, as `trials --progress`.
    #[arg(long, value_enum, value_name = "HOW", default_value_t = ProgressMode::Auto)]
    pub progress: ProgressMode,
}

/// Runs an `experiment` subcommand.
pub fn dispatch(cmd: ExperimentCommand) -> CliResult<()> {
    match cmd {
        ExperimentCommand::Reliability(a) => reliability(a),
        ExperimentCommand::Binding(a) => crate::commands::experiment_binding::run(a),
    }
}

/// The paper's measured rates (section 4, Figure 9): (skill, successes, attempts).
pub const PAPER: [(&str, u64, u64); 2] = [("floss", 17, 18), ("ratchet", 13, 20)];

/// Successes out of attempts with the Wilson 95 % interval.
#[derive(Debug, Clone, Serialize)]
pub struct Rate {
    /// The skill.
    pub skill: String,
    /// Tasks of the skill run.
    pub attempts: u64,
    /// Of those, the ones that met the skill's success definition.
    pub successes: u64,
    /// successes / attempts (0 when none).
    pub rate: f64,
    /// Wilson 95 % interval [lower, upper] of the rate.
    pub wilson95: [f64; 2],
}

impl Rate {
    /// `successes` of `attempts` of `skill`, with the Wilson 95 % interval.
    pub fn new(skill: &str, successes: u64, attempts: u64) -> Self {
        let (lo, hi) = wilson95(successes, attempts);
        Self {
            skill: skill.to_string(),
            attempts,
            successes,
            rate: if attempts > 0 {
                successes as f64 / attempts as f64
            } else {
                0.0
            },
            wilson95: [lo, hi],
        }
    }
}

/// Failed tasks of one skill for one kind of reason.
#[derive(Debug, Clone, Serialize)]
pub struct Failures {
    /// The skill.
    pub skill: String,
    /// The task's `failure_kind` (`robots::tasks::FailureKind`: `stop_signal_missed`,
    /// `timeout`, ...; for a line without one, the kind of its `failure` text);
    /// `world_error` when the world failed; `missed_success_definition` when the line gives
    /// no reason.
    pub kind: String,
    /// The first of these tasks' `failure` texts (or the world's error), as an example.
    pub example: String,
    /// How many tasks.
    pub count: u64,
}

/// One battery level's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct Level {
    /// J drawn per J of motor work in this level's trials.
    pub drain: f64,
    /// Every robot's starting battery level, fraction.
    pub battery_start: f64,
    /// The file of this level's trial lines, relative to the output folder.
    pub trials_file: String,
    /// Trials with a line.
    pub trials: u64,
    /// Per skill, in order of first appearance.
    pub skills: Vec<Rate>,
    /// Per skill, the successes of the k-th task of the skill in a trial (k from 1): how the
    /// rate changes from the first iteration to the last as the battery drains.
    pub by_iteration: Vec<Vec<Rate>>,
    /// Failed tasks grouped by skill and kind.
    pub failures: Vec<Failures>,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ReliabilitySummary {
    /// `reliability`.
    pub experiment: &'static str,
    /// The scenario as given.
    pub scenario: String,
    /// The plan's items.
    pub plan: Vec<String>,
    /// First seed.
    pub seed_start: u64,
    /// Trials per level.
    pub runs: u64,
    /// J per J of motor work (the first of `drains`).
    pub drain: f64,
    /// The drains swept, J/J (one unless `--drains`).
    pub drains: Vec<f64>,
    /// A full battery, J.
    pub capacity_j: f64,
    /// The levels, in the order given.
    pub levels: Vec<Level>,
    /// The paper's rates with their intervals.
    pub paper: Vec<Rate>,
}

fn parse_levels(text: &str) -> CliResult<Vec<f64>> {
    let mut out = Vec::new();
    for item in text.split(',') {
        let v: f64 = item.trim().parse().map_err(|_| {
            CliError::input("--battery-levels", format!("`{item}` is not a number"))
        })?;
        if !(0.0..=1.0).contains(&v) {
            return Err(CliError::input(
                "--battery-levels",
                format!("{v} is outside [0, 1]"),
            ));
        }
        if out.contains(&v) {
            return Err(CliError::input(
                "--battery-levels",
                format!("{v} is given twice"),
            ));
        }
        out.push(v);
    }
    Ok(out)
}

fn parse_drains(a: &ReliabilityArgs) -> CliResult<Vec<f64>> {
    let Some(text) = &a.drains else {
        return Ok(vec![a.drain]);
    };
    let mut out = Vec::new();
    for item in text.split(',') {
        let v: f64 = item
            .trim()
            .parse()
            .map_err(|_| CliError::input("--drains", format!("`{item}` is not a number")))?;
        if !(v.is_finite() && (0.0..=1000.0).contains(&v)) {
            return Err(CliError::input(
                "--drains",
                format!("{v} is outside [0, 1000]"),
            ));
        }
        if out.contains(&v) {
            return Err(CliError::input("--drains", format!("{v} is given twice")));
        }
        out.push(v);
    }
    Ok(out)
}

fn trials_args(a: &ReliabilityArgs, level: f64, drain: f64, out: PathBuf) -> TrialsArgs {
    let mut set = a.set.clone();
    set.push(format!("faults.battery.start={level:?}"));
    set.push(format!("faults.battery.drain={drain:?}"));
    set.push(format!("faults.battery.capacity_j={:?}", a.capacity_j));
    TrialsArgs {
        scenario: a.scenario.clone(),
        runs: Some(a.runs),
        seed_start: a.seed_start,
        plan: a.plan.clone(),
        set,
        jobs: a.jobs,
        shard: None,
        out: Some(out),
        progress: a.progress,
        json: false,
        generated: false,
        scene: Default::default(),
    }
}

/// The outcome of one level's lines.
pub fn level_outcome(battery_start: f64, drain: f64, file: &str, lines: &[&TrialLine]) -> Level {
    let mut skills: Vec<(String, u64, u64)> = Vec::new();
    let mut iters: BTreeMap<String, Vec<(u64, u64)>> = BTreeMap::new();
    let mut fails: BTreeMap<(String, String), (u64, String)> = BTreeMap::new();
    for l in lines {
        let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
        for t in &l.tasks {
            let k = match skills.iter().position(|s| s.0 == t.skill) {
                Some(k) => k,
                None => {
                    skills.push((t.skill.clone(), 0, 0));
                    skills.len() - 1
                }
            };
            skills[k].1 += u64::from(t.success);
            skills[k].2 += 1;
            let i = seen.entry(&t.skill).or_insert(0);
            let it = iters.entry(t.skill.clone()).or_default();
            if it.len() <= *i {
                it.push((0, 0));
            }
            it[*i].0 += u64::from(t.success);
            it[*i].1 += 1;
            *i += 1;
            if !t.success {
                let (kind, example) = match (&l.error, &t.failure) {
                    (Some(e), _) => ("world_error".to_string(), format!("world error: {e}")),
                    (None, Some(f)) => (
                        t.failure_kind.clone().unwrap_or_else(|| {
                            robots::tasks::FailureKind::of(f).as_str().to_string()
                        }),
                        f.clone(),
                    ),
                    (None, None) => (
                        "missed_success_definition".to_string(),
                        "missed success definition".to_string(),
                    ),
                };
                fails
                    .entry((t.skill.clone(), kind))
                    .or_insert((0, example))
                    .0 += 1;
            }
        }
    }
    Level {
        drain,
        battery_start,
        trials_file: file.to_string(),
        trials: lines.len() as u64,
        by_iteration: skills
            .iter()
            .map(|(s, _, _)| iters[s].iter().map(|&(k, n)| Rate::new(s, k, n)).collect())
            .collect(),
        skills: skills
            .iter()
            .map(|(s, k, n)| Rate::new(s, *k, *n))
            .collect(),
        failures: fails
            .into_iter()
            .map(|((skill, kind), (count, example))| Failures {
                skill,
                kind,
                example,
                count,
            })
            .collect(),
    }
}

fn reliability(a: ReliabilityArgs) -> CliResult<()> {
    let levels = parse_levels(&a.battery_levels)?;
    let drains = parse_drains(&a)?;
    if !(a.drain.is_finite() && (0.0..=1000.0).contains(&a.drain)) {
        return Err(CliError::input(
            "--drain",
            format!("must be in [0, 1000], got {}", a.drain),
        ));
    }
    if !(a.capacity_j.is_finite() && a.capacity_j > 0.0 && a.capacity_j <= 1e9) {
        return Err(CliError::input(
            "--capacity-j",
            format!("must be in (0, 1e9], got {}", a.capacity_j),
        ));
    }
    if a.out_dir.exists() && !a.out_dir.is_dir() {
        return Err(CliError::input(
            "--out-dir",
            format!("{} is a file, not a folder", a.out_dir.display()),
        ));
    }
    // Every level's flags are checked (by a trials run's own validation) before any runs.
    for &d in &drains {
        for &l in &levels {
            trials::check(&trials_args(&a, l, d, a.out_dir.join("check.jsonl")))?;
        }
    }
    std::fs::create_dir_all(&a.out_dir)
        .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", a.out_dir.display())))?;
    let mut out = Vec::new();
    let mut plan = Vec::new();
    let mut fault = None;
    for &d in &drains {
        let sub = if a.drains.is_some() {
            let sub = format!("drain-{d}/");
            std::fs::create_dir_all(a.out_dir.join(&sub)).map_err(|e| {
                CliError::Failed(format!("cannot create {}: {e}", a.out_dir.display()))
            })?;
            sub
        } else {
            String::new()
        };
        for &l in &levels {
            let file = format!(
                "{sub}trials-battery-{:03}.jsonl",
                (l * 100.0).round() as u32
            );
            eprintln!("cordon experiment reliability: drain {d}, battery {l}: {file}");
            let done = trials::collect(&trials_args(&a, l, d, a.out_dir.join(&file)))?;
            plan = done.summary.plan.clone();
            let lines: Vec<&TrialLine> = done.lines.values().collect();
            out.push(level_outcome(l, d, &file, &lines));
            if fault.is_none() {
                fault = done.fault;
            }
        }
    }
    let summary = ReliabilitySummary {
        experiment: "reliability",
        scenario: a.scenario.clone(),
        plan,
        seed_start: a.seed_start,
        runs: a.runs,
        drain: drains[0],
        drains: drains.clone(),
        capacity_j: a.capacity_j,
        levels: out,
        paper: PAPER.iter().map(|&(s, k, n)| Rate::new(s, k, n)).collect(),
    };
    write(&a.out_dir.join("summary.json"), &{
        let mut s = crate::output::to_json_pretty(&summary)?;
        s.push('\n');
        s
    })?;
    let table = markdown(&summary);
    write(&a.out_dir.join("summary.md"), &table)?;
    eprint!("{table}");
    for ext in ["svg", "png"] {
        figure(
            &a.out_dir.join(format!("reliability.{ext}")),
            &summary,
            None,
        )?;
        for (skill, _, _) in PAPER {
            if summary
                .levels
                .iter()
                .any(|l| l.skills.iter().any(|r| r.skill == skill))
            {
                figure(
                    &a.out_dir.join(format!("reliability-{skill}.{ext}")),
                    &summary,
                    Some(skill),
                )?;
            }
        }
    }
    match fault {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn write(path: &Path, text: &str) -> CliResult<()> {
    std::fs::write(path, text.as_bytes())
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))
}

/// The summary as a Markdown table: per level and skill, successes/attempts, rate and
/// interval, and the failures by kind.
pub fn markdown(s: &ReliabilitySummary) -> String {
    let pct = |r: &Rate| {
        format!(
            "{}/{} ({:.1} %, {:.1}–{:.1} %)",
            r.successes,
            r.attempts,
            100.0 * r.rate,
            100.0 * r.wilson95[0],
            100.0 * r.wilson95[1]
        )
    };
    let skills: Vec<String> = {
        let mut v: Vec<String> = Vec::new();
        for l in &s.levels {
            for r in &l.skills {
                if !v.contains(&r.skill) {
                    v.push(r.skill.clone());
                }
            }
        }
        v
    };
    let sweep = s.drains.len() > 1;
    let drains: Vec<String> = s.drains.iter().map(|d| d.to_string()).collect();
    let mut t = format!(
        "Scenario `{}`, plan `{}`, {} trials per level (seeds {}..={}), drain {} J/J, capacity {} J. \
         Successes/attempts (rate, Wilson 95 % interval).\n\n|{} battery start |",
        s.scenario,
        s.plan.join(","),
        s.runs,
        s.seed_start,
        s.seed_start + s.runs.saturating_sub(1),
        drains.join(", "),
        s.capacity_j,
        if sweep { " drain (J/J) |" } else { "" }
    );
    for k in &skills {
        t += &format!(" {k} |");
    }
    t += " failures |\n|---|";
    t += &"---|".repeat(skills.len() + 1 + usize::from(sweep));
    t.push('\n');
    for l in &s.levels {
        if sweep {
            t += &format!("| {} ", l.drain);
        }
        t += &format!("| {:.0} % |", 100.0 * l.battery_start);
        for k in &skills {
            match l.skills.iter().find(|r| &r.skill == k) {
                Some(r) => t += &format!(" {} |", pct(r)),
                None => t += " – |",
            }
        }
        let f: Vec<String> = l
            .failures
            .iter()
            .map(|f| format!("{} {}: {}", f.skill, f.kind, f.count))
            .collect();
        t += &format!(
            " {} |\n",
            if f.is_empty() {
                "none".into()
            } else {
                f.join("; ")
            }
        );
    }
    t += if sweep { "| | paper |" } else { "| paper |" };
    for k in &skills {
        match s.paper.iter().find(|r| &r.skill == k) {
            Some(r) => t += &format!(" {} |", pct(r)),
            None => t += " – |",
        }
    }
    t += " |\n";
    t
}

/// Each skill's rate against the starting level, one line per drain with its Wilson 95 %
/// intervals as vertical bars in the same colour, and the paper's rate with its interval
/// bounds as horizontal lines; `only` draws one skill.
fn figure(path: &Path, s: &ReliabilitySummary, only: Option<&str>) -> CliResult<()> {
    let xs: Vec<f64> = s.levels.iter().map(|l| 100.0 * l.battery_start).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let mut series = Vec::new();
    for p in s.paper.iter().filter(|p| only.is_none_or(|k| k == p.skill)) {
        if !s
            .levels
            .iter()
            .any(|l| l.skills.iter().any(|r| r.skill == p.skill))
        {
            continue;
        }
        let flat = |y: f64| vec![(x0, 100.0 * y), (x1.max(x0 + 1e-9), 100.0 * y)];
        let nd = s.drains.len().max(1);
        for (j, &d) in s.drains.iter().enumerate() {
            // Several drains: each drawn a little to the side, so that the bars do not overlap.
            let dx = (j as f64 - 0.5 * (nd as f64 - 1.0)) * 0.8;
            let levels: Vec<&Level> = s.levels.iter().filter(|l| l.drain == d).collect();
            let label = if nd > 1 {
                format!("{}, drain {d} J/J", p.skill)
            } else {
                p.skill.clone()
            };
            let mut points: Vec<(f64, f64)> = levels
                .iter()
                .map(|l| {
                    let r = l.skills.iter().find(|r| r.skill == p.skill);
                    (
                        100.0 * l.battery_start + dx,
                        r.map_or(f64::NAN, |r| 100.0 * r.rate),
                    )
                })
                .collect();
            for l in &levels {
                let r = l.skills.iter().find(|r| r.skill == p.skill);
                let x = 100.0 * l.battery_start + dx;
                points.push((f64::NAN, f64::NAN));
                points.push((x, r.map_or(f64::NAN, |r| 100.0 * r.wilson95[0])));
                points.push((x, r.map_or(f64::NAN, |r| 100.0 * r.wilson95[1])));
            }
            series.push(Series {
                name: format!("{label}, 95 % intervals"),
                points,
            });
        }
        let mut paper = flat(p.rate);
        for y in p.wilson95 {
            paper.push((f64::NAN, f64::NAN));
            paper.extend(flat(y));
        }
        series.push(Series {
            name: format!(
                "paper {} {}/{} ({:.1} %) and its 95 % interval",
                p.skill,
                p.successes,
                p.attempts,
                100.0 * p.rate
            ),
            points: paper,
        });
    }
    let axes = Axes::new(
        &format!(
            "{} reliability against starting battery ({}, drain {} J/J)",
            only.unwrap_or("Skill"),
            s.scenario,
            s.drains
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        "starting battery level (%)",
        "tasks succeeded (%)",
        "",
    );
    line_plot(path, &series, &axes, &[])
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(seed: u64, failure: &str, kind: Option<&str>) -> TrialLine {
        let kind = kind.map_or(String::new(), |k| format!(r#","failure_kind":"{k}""#));
        serde_json::from_str(&format!(
            r#"{{"schema_version":1,"scenario":"paper","scenario_hash":"h","plan":["bind"],"seed_start":1,"runs":3,"seed":{seed},"success":false,"error":null,"tasks":[{{"skill":"bind","success":false,"failure":"{failure}"{kind},"duration_s":1.0,"wall_seconds":1.0,"displacement_m":[0.0,0.0],"rotation_deg":0.0,"enclosed":true}}],"sim_seconds":1.0,"wall_seconds":1.0,"real_time_factor":1.0}}"#
        ))
        .unwrap()
    }

    #[test]
    fn failures_group_by_kind_not_by_their_numbers() {
        let lines = [
            line(1, "timeout in Clyde's turn (14° short)", Some("timeout")),
            line(2, "timeout in Clyde's turn (37° short)", Some("timeout")),
            // A line without `failure_kind`: the kind of its text.
            line(3, "timeout in Bonnie's turn (1° short)", None),
        ];
        let refs: Vec<&TrialLine> = lines.iter().collect();
        let l = level_outcome(1.0, 0.0, "f", &refs);
        assert_eq!(l.failures.len(), 1, "{:?}", l.failures);
        assert_eq!(l.failures[0].kind, "timeout");
        assert_eq!(l.failures[0].count, 3);
        assert_eq!(l.failures[0].example, "timeout in Clyde's turn (14° short)");
    }
}
