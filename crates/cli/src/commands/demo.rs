//! `cordon demo`: the paper's experiment end to end, the robots carrying out its plan, with
//! a summary, phase snapshots and replays in one output folder.
//!
//! By default the experiment runs in two acts ([`DEFAULT_ACTS`]): the paper's, bind,
//! ratchet:3 and floss:2 on `paper`; then stage, ratchet:3 and floss:2 on `prebound`, a
//! group the rope is laid round with the robots holding it at their fronts, for comparison
//! (on `paper` the strands leave the bound group at one corner and it rocks on the rope as
//! it is ratcheted; docs/findings.md). `--scenario` or `--plan` runs one act.
//!
//! Each act is `cordon run`'s ([`run::prepare`], [`run::execute`]); the folder appears
//! complete or not at all: everything is written into a staging folder next to it first and
//! moved in only once every act has ended.

use crate::commands::run::{self, Outputs, RunSummary};
use crate::error::{CliError, CliResult};
use crate::output::print_json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The built-in scenario `demo` runs one act on when only `--plan` is given, and `trials`
/// runs by default.
pub const DEMO_SCENARIO: &str = "paper";

/// The default demo's acts: (built-in scenario, plan).
pub const DEFAULT_ACTS: [(&str, &str); 2] = [
    ("paper", "bind,ratchet:3,floss:2"),
    ("prebound", "stage,ratchet:3,floss:2"),
];

/// Flags of `demo`.
#[derive(clap::Args, Debug)]
pub struct DemoArgs {
    /// Run one act on this scenario, a TOML file or the name of a built-in one (`cordon
    /// scenarios` lists them), with its own plan or `--plan`. Default: the two acts, `paper`
    /// (bind, ratchet:3, floss:2) then `prebound` (stage, ratchet:3, floss:2).
    #[arg(long, value_name = "NAME|FILE")]
    pub scenario: Option<String>,
    /// Output folder: `summary.json`, `snapshots/<act>-<scenario>/NN-<phase>.svg`,
    /// `replay-<act>-<scenario>.html`. Written only once the run has ended; files of an
    /// earlier demo there are replaced.
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Seed of the robots' sensor noise (replaces the scenario's `seed`).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Override a field by its dotted path, validated like the file (`rope.friction=0`,
    /// `robot.1.battery=0.3`). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Run one act with this task plan, comma-separated, replacing the scenario's `plan`
    /// (on `paper` unless `--scenario` is given): `bind` (needs a Pioneer), `stage`,
    /// `ratchet:N` (N iterations), `floss:N` (N strokes).
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// Print the summary as JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `summary.json`: each act's summary, and the whole run's.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DemoSummary {
    /// Each act: scenario, plan, seed, tasks, per-skill tallies, its timing.
    pub acts: Vec<RunSummary>,
    /// Whether every task of every act succeeded.
    pub success: bool,
    /// Simulated time over all acts, s.
    pub sim_seconds: f64,
    /// Wall time of the acts, which run at once (one thread each), s.
    pub wall_seconds: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
}

/// Runs `demo`.
pub fn run(args: DemoArgs) -> CliResult<()> {
    if args.out.exists() && !args.out.is_dir() {
        return Err(CliError::input(
            "--out",
            format!("{} is not a folder", args.out.display()),
        ));
    }
    let acts: Vec<(String, Option<String>)> = match (&args.scenario, &args.plan) {
        (None, None) => DEFAULT_ACTS
            .iter()
            .map(|(s, p)| (s.to_string(), Some(p.to_string())))
            .collect(),
        (scenario, plan) => vec![(
            scenario
                .clone()
                .unwrap_or_else(|| DEMO_SCENARIO.to_string()),
            plan.clone(),
        )],
    };
    // Every act is prepared (and its input checked) before anything runs or is written.
    let mut prepared = Vec::new();
    for (scenario, plan) in &acts {
        let p = run::prepare(scenario, plan.as_deref(), &args.set, args.seed).map_err(|e| {
            match e {
                // `run` takes the scenario as a positional SCENARIO, `demo` as --scenario.
                CliError::Input { field, reason } if field == "SCENARIO" => {
                    CliError::input("--scenario", reason)
                }
                e => e,
            }
        })?;
        prepared.push(p);
    }
    let staging = Staging::new(&args.out)?;
    let snapshots = staging.path.join("snapshots");
    std::fs::create_dir(&snapshots)
        .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", snapshots.display())))?;
    // Every act's folders first, then the acts at once, one thread each: they are separate
    // worlds (a demo on two cores takes as long as its longer act, not the two together).
    let mut runs = Vec::new();
    for (k, p) in prepared.iter().enumerate() {
        let sc = p.scenario.clone();
        let name = format!("{}-{}", k + 1, sc.file.name);
        eprintln!(
            "cordon demo: act {} of {}, scenario `{}`, plan {}, seed {}",
            k + 1,
            acts.len(),
            sc.file.name,
            sc.file.plan.join(","),
            sc.file.seed
        );
        let dir = snapshots.join(&name);
        std::fs::create_dir(&dir)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", dir.display())))?;
        let replay = staging.path.join(format!("replay-{name}.html"));
        runs.push((sc, dir, replay));
    }
    let started = Instant::now();
    let reports: Vec<_> = std::thread::scope(|s| {
        let acts: Vec<_> = prepared
            .into_iter()
            .zip(&runs)
            .map(|(p, (_, dir, replay))| {
                s.spawn(move || {
                    run::execute(
                        p,
                        Outputs {
                            svg_dir: Some(dir),
                            html: Some(replay),
                        },
                    )
                })
            })
            .collect();
        acts.into_iter()
            .map(|a| a.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let elapsed_s = started.elapsed().as_secs_f64();
    let mut summaries = Vec::new();
    let n_acts = runs.len();
    for (k, ((sc, ..), report)) in runs.iter().zip(reports).enumerate() {
        let summary = RunSummary::new(sc, report?);
        if !args.json {
            if k > 0 {
                println!();
            }
            println!("{}", act_heading(k, n_acts, &summary));
            summary.print_table();
        }
        let failed = summary.report.error.is_some();
        summaries.push(summary);
        // A world that failed ends the demo there, as it would have in sequence.
        if failed {
            break;
        }
    }
    let sim: f64 = summaries.iter().map(|a| a.report.sim_seconds).sum();
    let wall = elapsed_s;
    let demo = DemoSummary {
        success: summaries.len() == acts.len() && summaries.iter().all(|a| a.report.success),
        sim_seconds: sim,
        wall_seconds: wall,
        real_time_factor: if wall > 0.0 { sim / wall } else { 0.0 },
        acts: summaries,
    };
    let world_failed = demo.acts.iter().any(|a| a.report.error.is_some());
    if !world_failed {
        let text = serde_json::to_string_pretty(&demo)
            .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
        std::fs::write(staging.path.join("summary.json"), text + "\n")
            .map_err(|e| CliError::Failed(format!("cannot write summary.json: {e}")))?;
        staging.commit(&args.out)?;
    }
    if args.json {
        print_json(&demo)?;
    } else if demo.acts.len() > 1 {
        println!();
        println!(
            "the experiment: {:.1} s simulated in {:.2} s (real-time factor {:.1})",
            demo.sim_seconds, demo.wall_seconds, demo.real_time_factor
        );
    }
    if world_failed {
        // A world that failed mid-plan leaves no demo (dropping `staging` removes it).
        eprintln!(
            "  nothing written to {}; `cordon run --html FILE` replays the failure",
            args.out.display()
        );
    } else {
        eprintln!(
            "  wrote {0}/summary.json, {0}/snapshots/, {0}/replay-*.html",
            args.out.display()
        );
    }
    // A world failure outranks a failed task, whichever act it came in.
    if let Some(a) = demo.acts.iter().find(|a| a.report.error.is_some()) {
        return a.outcome();
    }
    for a in &demo.acts {
        a.outcome()?;
    }
    Ok(())
}

/// The line above an act's table: which act, scenario, plan and seed it is.
fn act_heading(k: usize, n: usize, s: &RunSummary) -> String {
    format!(
        "act {} of {n}: scenario `{}`, plan {}, seed {}",
        k + 1,
        s.scenario,
        s.plan.join(","),
        s.seed
    )
}

/// A hidden folder next to the output folder that the run writes into; removed on drop
/// (an error or a panic) unless [`Staging::commit`] moved its contents into place.
struct Staging {
    path: PathBuf,
}

impl Staging {
    /// Creates `.<name>.<pid>.staging` beside `out` (same filesystem, so moves are renames).
    fn new(out: &Path) -> CliResult<Self> {
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = out
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "demo".to_string());
        std::fs::create_dir_all(&parent)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", parent.display())))?;
        let path = parent.join(format!(".{name}.{}.staging", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir(&path)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", path.display())))?;
        Ok(Self { path })
    }

    /// Moves the staged files into `out`. The old `summary.json` goes first and the new one
    /// comes last, so a folder with a `summary.json` always holds one whole run.
    fn commit(self, out: &Path) -> CliResult<()> {
        let io = |what: &Path, e: std::io::Error| {
            CliError::Failed(format!("cannot move into {}: {e}", what.display()))
        };
        std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
        let summary = out.join("summary.json");
        if summary.exists() {
            std::fs::remove_file(&summary).map_err(|e| io(&summary, e))?;
        }
        // An earlier demo's snapshots may name other phases: replace the folder whole.
        let snapshots = out.join("snapshots");
        if snapshots.exists() {
            std::fs::remove_dir_all(&snapshots).map_err(|e| io(&snapshots, e))?;
        }
        // Earlier replays, then every staged file but the summary, then the summary.
        for e in std::fs::read_dir(out).map_err(|e| io(out, e))? {
            let p = e.map_err(|e| io(out, e))?.path();
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            if name.is_some_and(|n| n.starts_with("replay-") && n.ends_with(".html")) {
                std::fs::remove_file(&p).map_err(|e| io(&p, e))?;
            }
        }
        let mut staged: Vec<PathBuf> = std::fs::read_dir(&self.path)
            .map_err(|e| io(&self.path, e))?
            .map(|e| e.map(|e| e.path()))
            .collect::<Result<_, _>>()
            .map_err(|e| io(&self.path, e))?;
        staged.sort_by_key(|p| p.file_name() == Some(std::ffi::OsStr::new("summary.json")));
        for from in staged {
            let to = out.join(from.file_name().expect("a staged file has a name"));
            std::fs::rename(&from, &to).map_err(|e| io(&to, e))?;
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_acts_are_built_in() {
        assert!(lab::scenario::built_in(DEMO_SCENARIO).is_some());
        for (s, _) in DEFAULT_ACTS {
            assert!(lab::scenario::built_in(s).is_some(), "{s}");
        }
    }

    #[test]
    fn snapshots_are_named_after_the_plan_items() {
        assert_eq!(run::snapshot_name(0, "whatever"), "00-start.svg");
        assert_eq!(run::snapshot_name(2, " ratchet:3"), "02-ratchet-3.svg");
        assert_eq!(run::snapshot_name(11, "Floss:2"), "11-floss-2.svg");
    }
}
