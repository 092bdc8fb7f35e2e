//! `cordon demo`: the paper's experiment end to end on the default scenario, the robots
//! carrying out its plan (bind, ratchet, floss), with a summary, phase snapshots and a replay
//! in one output folder.
//!
//! The run itself is `cordon run`'s ([`run::prepare`], [`run::execute`]); this command adds
//! the default scenario and the folder, which appears complete or not at all: everything is
//! written into a staging folder next to it first and moved in only once the run has ended.

use crate::commands::run::{self, Outputs, RunSummary};
use crate::error::{CliError, CliResult};
use crate::output::print_json;
use lab::scenario::BUILT_IN;
use std::path::{Path, PathBuf};

/// The built-in scenario `demo` and `trials` run by default: `paper` (three boxes, Bonnie,
/// Clyde and Ben, the paper's plan) once it is built in, `prebound` until then. Evaluated at
/// compile time from [`BUILT_IN`], so registering `paper` switches it with no edit here.
pub const DEMO_SCENARIO: &str = if is_built_in("paper") {
    "paper"
} else {
    "prebound"
};

/// Whether `name` is among [`BUILT_IN`] (a `const fn`: `str` equality is not const yet).
const fn is_built_in(name: &str) -> bool {
    let mut i = 0;
    while i < BUILT_IN.len() {
        let (a, b) = (BUILT_IN[i].0.as_bytes(), name.as_bytes());
        if a.len() == b.len() {
            let mut j = 0;
            while j < a.len() && a[j] == b[j] {
                j += 1;
            }
            if j == a.len() {
                return true;
            }
        }
        i += 1;
    }
    false
}

/// Flags of `demo`.
#[derive(clap::Args, Debug)]
pub struct DemoArgs {
    /// A scenario TOML file, or the name of a built-in scenario (`cordon scenarios` lists
    /// them). Default: `paper`, or `prebound` in a build without it.
    #[arg(long, value_name = "NAME|FILE", default_value = DEMO_SCENARIO)]
    pub scenario: String,
    /// Output folder: `summary.json`, `snapshots/NN-<phase>.svg`, `replay.html`. Written
    /// only once the run has ended; files of an earlier demo there are replaced.
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Seed of the robots' sensor noise (replaces the scenario's `seed`).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Override a field by its dotted path, validated like the file (`rope.friction=0`,
    /// `robot.1.battery=0.3`). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// The task plan, comma-separated, replacing the scenario's `plan`: `bind` (needs a
    /// Pioneer), `stage`, `ratchet:N` (N iterations), `floss:N` (N strokes).
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// Print the summary as JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `demo`.
pub fn run(args: DemoArgs) -> CliResult<()> {
    if args.out.exists() && !args.out.is_dir() {
        return Err(CliError::input(
            "--out",
            format!("{} is not a folder", args.out.display()),
        ));
    }
    let p =
        run::prepare(&args.scenario, args.plan.as_deref(), &args.set, args.seed).map_err(|e| {
            match e {
                // `run` takes the scenario as a positional SCENARIO, `demo` as --scenario.
                CliError::Input { field, reason } if field == "SCENARIO" => {
                    CliError::input("--scenario", reason)
                }
                e => e,
            }
        })?;
    let sc = p.scenario.clone();
    let fallback = if args.scenario == DEMO_SCENARIO && DEMO_SCENARIO != "paper" {
        " (this build has no `paper` scenario; prebound starts bound)"
    } else {
        ""
    };
    eprintln!(
        "cordon demo: scenario `{}`{fallback}, plan {}, seed {}",
        sc.file.name,
        sc.file.plan.join(","),
        sc.file.seed
    );
    let staging = Staging::new(&args.out)?;
    let snapshots = staging.path.join("snapshots");
    std::fs::create_dir(&snapshots)
        .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", snapshots.display())))?;
    let replay = staging.path.join("replay.html");
    let report = run::execute(
        p,
        Outputs {
            svg_dir: Some(&snapshots),
            html: Some(&replay),
        },
    )?;
    let summary = RunSummary::new(&sc, report);
    let wrote = if summary.report.error.is_none() {
        let text = serde_json::to_string_pretty(&summary)
            .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
        std::fs::write(staging.path.join("summary.json"), text + "\n")
            .map_err(|e| CliError::Failed(format!("cannot write summary.json: {e}")))?;
        staging.commit(&args.out)?;
        true
    } else {
        // A world that failed mid-plan leaves no demo (dropping `staging` removes it).
        false
    };
    if args.json {
        print_json(&summary)?;
    } else {
        summary.print_table();
    }
    if wrote {
        eprintln!(
            "  wrote {0}/summary.json, {0}/snapshots/ ({1} SVGs), {0}/replay.html",
            args.out.display(),
            sc.file.plan.len() + 1
        );
    } else {
        eprintln!(
            "  nothing written to {}; `cordon run --html FILE` replays the failure",
            args.out.display()
        );
    }
    summary.outcome()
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
        for name in ["snapshots", "replay.html", "summary.json"] {
            let to = out.join(name);
            std::fs::rename(self.path.join(name), &to).map_err(|e| io(&to, e))?;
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
    fn the_default_scenario_is_paper_once_built_in() {
        assert!(is_built_in("prebound"));
        assert!(!is_built_in("prebound2") && !is_built_in("prebo") && !is_built_in(""));
        let want = if lab::scenario::built_in("paper").is_some() {
            "paper"
        } else {
            "prebound"
        };
        assert_eq!(DEMO_SCENARIO, want);
    }

    #[test]
    fn snapshots_are_named_after_the_plan_items() {
        assert_eq!(run::snapshot_name(0, "whatever"), "00-start.svg");
        assert_eq!(run::snapshot_name(2, " ratchet:3"), "02-ratchet-3.svg");
        assert_eq!(run::snapshot_name(11, "Floss:2"), "11-floss-2.svg");
    }
}
