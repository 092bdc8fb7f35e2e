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
//! complete or not at all: everything is written into a staging folder inside it first and
//! moved in only once every act has ended ([`Staging`]).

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
    crate::output::check_out_dir("--out", &args.out)?;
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
        let text = crate::output::to_json_pretty(&demo)?;
        lab::atomic::write_atomic(&staging.path.join("summary.json"), (text + "\n").as_bytes())
            .map_err(|e| CliError::Failed(format!("cannot write summary.json: {e}")))?;
        staging.commit()?;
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

/// A hidden staging folder inside the output folder that the run writes into (inside, so
/// that it is on the same filesystem as the files it replaces, even when the output folder
/// is a mount point); removed on drop (an error, a panic, or a signal through
/// [`lab::atomic::remove_live_outputs`]) unless [`Staging::commit`] moved its contents in.
struct Staging {
    path: PathBuf,
    /// The outermost folder this run created for `out`, removed again if the run fails.
    created: Option<PathBuf>,
    out: PathBuf,
}

/// The names in an output folder that belong to a demo: an earlier run's are replaced whole.
fn is_demo_entry(name: &str) -> bool {
    name == "summary.json"
        || name == "snapshots"
        || (name.starts_with("replay-") && name.ends_with(".html"))
}

impl Staging {
    /// Creates `out` if needed and `.demo.cordon-<pid>-<nonce>.staging` in it; removes the
    /// staging folders of demos killed earlier (in `out`, and beside it where older versions
    /// staged).
    fn new(out: &Path) -> CliResult<Self> {
        crate::output::check_out_dir("--out", out)?;
        lab::atomic::remove_stale(&lab::atomic::parent_of(out));
        let created = crate::output::create_out_dir("--out", out)?;
        let path = lab::atomic::create_staging(out, "demo").map_err(|e| {
            if let Some(c) = &created {
                crate::output::remove_created_dirs(out, c);
            }
            CliError::Failed(format!("cannot create a staging folder: {e}"))
        })?;
        Ok(Self {
            path,
            created,
            out: out.to_path_buf(),
        })
    }

    /// Moves the staged files into `out`, complete or not at all: the earlier demo's files
    /// are first moved aside into the staging folder, then the new ones in (the summary
    /// last, so a folder with a `summary.json` holds one whole run); if a move fails, the
    /// new files are taken out again and the earlier ones put back.
    fn commit(mut self) -> CliResult<()> {
        let out = self.out.clone();
        let io = |what: &Path, e: std::io::Error| {
            CliError::Failed(format!("cannot move into {}: {e}", what.display()))
        };
        let aside = self.path.join("earlier");
        std::fs::create_dir(&aside).map_err(|e| io(&aside, e))?;
        let mut staged: Vec<std::ffi::OsString> = std::fs::read_dir(&self.path)
            .map_err(|e| io(&self.path, e))?
            .map(|e| e.map(|e| e.file_name()))
            .collect::<Result<_, _>>()
            .map_err(|e| io(&self.path, e))?;
        staged.retain(|n| n != "earlier");
        staged.sort_by_key(|n| n == "summary.json");
        let earlier: Vec<std::ffi::OsString> = std::fs::read_dir(&out)
            .map_err(|e| io(&out, e))?
            .filter_map(|e| e.ok().map(|e| e.file_name()))
            .filter(|n| is_demo_entry(&n.to_string_lossy()))
            .collect();
        // Undoes `moved` (pairs of from, to), newest first.
        let undo = |moved: &mut Vec<(PathBuf, PathBuf)>| {
            while let Some((from, to)) = moved.pop() {
                let _ = std::fs::rename(&to, &from);
            }
        };
        let mut moved_aside = Vec::new();
        // The summary first, so that a reader never sees a summary over half a folder.
        let mut earlier = earlier;
        earlier.sort_by_key(|n| n != "summary.json");
        for n in &earlier {
            let (from, to) = (out.join(n), aside.join(n));
            if let Err(e) = std::fs::rename(&from, &to) {
                undo(&mut moved_aside);
                return Err(io(&from, e));
            }
            moved_aside.push((from, to));
        }
        let mut moved_in = Vec::new();
        for n in &staged {
            let (from, to) = (self.path.join(n), out.join(n));
            if let Err(e) = std::fs::rename(&from, &to) {
                undo(&mut moved_in);
                undo(&mut moved_aside);
                return Err(io(&to, e));
            }
            moved_in.push((from, to));
        }
        self.created = None;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        lab::atomic::release_staging(&self.path);
        if let Some(c) = &self.created {
            crate::output::remove_created_dirs(&self.out, c);
        }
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
