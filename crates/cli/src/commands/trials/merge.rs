//! `cordon trials merge`: the files of an experiment's shards (or of any split of its seeds)
//! combined into its summary.

use super::line::Identity;
use super::store::{self, Located};
use super::summary::{per_hour, MergedThroughput, Throughput, TrialsSummary};
use crate::error::{CliError, CliResult};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

/// Flags of `trials merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Trial files written by `trials --out` (a torn last line is dropped with a warning).
    #[arg(value_name = "FILES", required = true)]
    pub files: Vec<PathBuf>,
    /// Write every line, in seed order, to FILE (which must not exist yet).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `trials merge`.
pub fn run(args: MergeArgs) -> CliResult<()> {
    if let Some(out) = &args.out {
        if out.exists() {
            return Err(CliError::input(
                "--out",
                format!("{} exists; merge writes a new file", out.display()),
            ));
        }
    }
    crate::output::check_outputs(&[("--out", args.out.as_deref())])?;
    let mut id: Option<(Identity, String)> = None;
    let mut by_seed: BTreeMap<u64, (usize, Located)> = BTreeMap::new();
    for (k, path) in args.files.iter().enumerate() {
        let file = store::read(path, "FILES")?;
        if file.torn_len > 0 {
            eprintln!(
                "cordon trials merge: {}: dropped a torn last line ({} bytes, a write cut short)",
                path.display(),
                file.torn_len
            );
        }
        let Some(first) = file.lines.first() else {
            eprintln!("cordon trials merge: {}: no trial lines", path.display());
            continue;
        };
        let (ref_id, whose) = id.get_or_insert_with(|| {
            (
                first.line.identity(),
                format!("{} line {}'s", path.display(), first.number),
            )
        });
        let lines = store::check(file, path, "FILES", ref_id, whose)?;
        for (seed, l) in lines {
            if let Some((j, other)) = by_seed.get(&seed) {
                return Err(CliError::input(
                    "FILES",
                    format!(
                        "seed {seed} is in {} line {} and in {} line {}: the files overlap",
                        args.files[*j].display(),
                        other.number,
                        path.display(),
                        l.number
                    ),
                ));
            }
            by_seed.insert(seed, (k, l));
        }
    }
    let Some((id, _)) = id else {
        return Err(CliError::input("FILES", "the files hold no trial lines"));
    };
    let missing: Vec<u64> = (id.seed_start..=id.seed_end())
        .filter(|s| !by_seed.contains_key(s))
        .collect();
    let trial_wall: f64 = by_seed.values().map(|(_, l)| l.line.wall_seconds).sum();
    let throughput = Throughput::Merged(MergedThroughput {
        trial_wall_seconds: trial_wall,
        trials_per_core_hour: per_hour(by_seed.len() as u64, trial_wall / 3600.0),
    });
    let summary = TrialsSummary::new(
        &id,
        None,
        by_seed.values().map(|(_, l)| &l.line),
        missing,
        throughput,
    );
    if let Some(out) = &args.out {
        let mut text = String::new();
        for (_, l) in by_seed.values() {
            text += &l.line.to_json_line();
        }
        // Written whole under a temporary name, then renamed: never a partial merged file.
        lab::atomic::write_atomic(out, text.as_bytes())
            .map_err(|e| CliError::Failed(format!("cannot write {e}")))?;
    }
    let mut stdout = std::io::stdout().lock();
    if args.json {
        summary.write_json(&mut stdout)?;
    } else {
        write!(stdout, "{}", summary.table())
            .map_err(|e| CliError::Failed(format!("cannot write stdout: {e}")))?;
    }
    summary.verdict()
}
