//! The closing summary of a trials run or a merge: each skill's successes out of attempts
//! (the paper's Figure 9), world failures, missing seeds, and the throughput.

use super::line::{Identity, TrialLine, TrialTask, SCHEMA_VERSION};
use crate::commands::run::{self, SkillTally};
use crate::error::{CliError, CliResult};
use lab::stats::wilson95;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;

/// How fast the trials ran. A run measures its own wall clock; a merge only has the trials'
/// own wall times.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum Throughput {
    /// Of one `trials` process.
    Run(RunThroughput),
    /// Of merged files: from the lines' `wall_seconds`.
    Merged(MergedThroughput),
}

/// Throughput of one `trials` process.
#[derive(Debug, Serialize)]
pub struct RunThroughput {
    /// Wall time of the command, s.
    pub wall_seconds: f64,
    /// Trials run at once (`--jobs`).
    pub jobs: usize,
    /// Cores the machine offers this process (its available parallelism).
    pub cores: usize,
    /// Cores the run occupied, min(jobs, cores).
    pub cores_used: usize,
    /// Trials this process ran (not read back from `--out`).
    pub trials_run: u64,
    /// Trials read back from `--out` and not rerun.
    pub trials_resumed: u64,
    /// `trials_run` per hour of wall time.
    pub trials_per_hour: f64,
    /// `trials_run` per core-hour, the hours of wall time times `cores_used`.
    pub trials_per_core_hour: f64,
    /// CPU time (user and system, all threads) the process spent while the trials ran, s;
    /// null where the platform does not say.
    pub cpu_seconds: Option<f64>,
    /// `trials_run` per hour of `cpu_seconds`: the throughput a core gives when it is not
    /// shared (on a loaded machine `trials_per_core_hour` is lower).
    pub trials_per_cpu_hour: Option<f64>,
    /// Simulated seconds of the trials run per wall second (all jobs together).
    pub real_time_factor: f64,
}

/// Throughput of merged trial files.
#[derive(Debug, Serialize)]
pub struct MergedThroughput {
    /// The trials' wall times summed, s: the thread-seconds they took.
    pub trial_wall_seconds: f64,
    /// Trials per hour of `trial_wall_seconds`: trials per core-hour when every trial had a
    /// core to itself.
    pub trials_per_core_hour: f64,
}

/// The summary of the trials of one experiment (all of it or a shard's share).
#[derive(Debug, Serialize)]
pub struct TrialsSummary {
    /// [`SCHEMA_VERSION`] of the lines summarised.
    pub schema_version: u32,
    /// The scenario's `name`.
    pub scenario: String,
    /// The resolved scenario's hash (the trial lines').
    pub scenario_hash: String,
    /// The plan's items.
    pub plan: Vec<String>,
    /// The experiment's first seed.
    pub seed_start: u64,
    /// The experiment's number of trials, all shards together.
    pub runs: u64,
    /// `I/N` when the summary covers one shard, null for the whole experiment.
    pub shard: Option<String>,
    /// Trials summarised (lines present).
    pub trials: u64,
    /// Trials in which every task succeeded.
    pub trials_succeeded: u64,
    /// Wilson 95 % interval of `trials_succeeded` out of `trials`, [low, high] as fractions.
    pub trials_wilson95: [f64; 2],
    /// Trials whose world failed (numerically) before the plan's end.
    pub world_failures: u64,
    /// Whether every seed covered has its line.
    pub complete: bool,
    /// Seeds covered without a line, ascending.
    pub missing_seeds: Vec<u64>,
    /// Per skill over all trials: successes out of attempts, and its real-time factor.
    pub skills: Vec<SkillTally>,
    /// Per skill, in the order of `skills`: the success rate with its Wilson 95 % interval
    /// and the failures counted by kind.
    pub reliability: Vec<SkillReliability>,
    /// Simulated seconds of all trials.
    pub sim_seconds: f64,
    /// How fast they ran.
    pub throughput: Throughput,
}

/// One skill's reliability over the trials summarised (the paper's Figure 9 with its
/// interval).
#[derive(Debug, Serialize)]
pub struct SkillReliability {
    /// `bind`, `stage`, `ratchet` or `floss`.
    pub skill: String,
    /// Tasks of this skill that met their success definition.
    pub successes: u64,
    /// Tasks of this skill run.
    pub attempts: u64,
    /// `successes / attempts` (0 when none ran).
    pub rate: f64,
    /// Wilson 95 % interval of the rate, [low, high].
    pub wilson95: [f64; 2],
    /// Failed tasks by `failure_kind` (`unknown` for a line without one), in name order.
    pub failures_by_kind: BTreeMap<String, u64>,
}

/// The reliability of each skill in `tallies`' order, counted from `lines`.
fn reliability<'a>(
    tallies: &[SkillTally],
    lines: impl IntoIterator<Item = &'a TrialLine>,
) -> Vec<SkillReliability> {
    let mut out: Vec<SkillReliability> = tallies
        .iter()
        .map(|t| SkillReliability {
            skill: t.skill.clone(),
            successes: t.successes as u64,
            attempts: t.attempts as u64,
            rate: t.successes as f64 / t.attempts.max(1) as f64,
            wilson95: {
                let (lo, hi) = wilson95(t.successes as u64, t.attempts as u64);
                [lo, hi]
            },
            failures_by_kind: BTreeMap::new(),
        })
        .collect();
    for task in lines.into_iter().flat_map(|l| &l.tasks) {
        if task.success {
            continue;
        }
        if let Some(r) = out.iter_mut().find(|r| r.skill == task.skill) {
            let kind = task.failure_kind.as_deref().unwrap_or("unknown");
            *r.failures_by_kind.entry(kind.to_string()).or_insert(0) += 1;
        }
    }
    out
}

/// Adds `tasks` to `tallies`, one tally per skill in order of first appearance.
fn tally(tallies: &mut Vec<SkillTally>, tasks: &[TrialTask]) {
    for t in tasks {
        run::add_attempt(tallies, &t.skill, t.success, t.duration_s, t.wall_seconds);
    }
}

impl TrialsSummary {
    /// The summary of `lines` (in seed order) of the experiment `id`; `missing` are the seeds
    /// covered without a line.
    pub fn new<'a>(
        id: &Identity,
        shard: Option<String>,
        lines: impl IntoIterator<Item = &'a TrialLine>,
        missing: Vec<u64>,
        throughput: Throughput,
    ) -> Self {
        let mut s = TrialsSummary {
            schema_version: SCHEMA_VERSION,
            scenario: id.scenario.clone(),
            scenario_hash: id.scenario_hash.clone(),
            plan: id.plan.clone(),
            seed_start: id.seed_start,
            runs: id.runs,
            shard,
            trials: 0,
            trials_succeeded: 0,
            trials_wilson95: [0.0, 1.0],
            world_failures: 0,
            complete: missing.is_empty(),
            missing_seeds: missing,
            skills: Vec::new(),
            reliability: Vec::new(),
            sim_seconds: 0.0,
            throughput,
        };
        let lines: Vec<&TrialLine> = lines.into_iter().collect();
        for l in &lines {
            s.trials += 1;
            s.trials_succeeded += u64::from(l.success);
            s.world_failures += u64::from(l.error.is_some());
            s.sim_seconds += l.sim_seconds;
            tally(&mut s.skills, &l.tasks);
        }
        let (lo, hi) = wilson95(s.trials_succeeded, s.trials);
        s.trials_wilson95 = [lo, hi];
        s.reliability = reliability(&s.skills, lines.iter().copied());
        s
    }

    /// Writes the summary as one JSON line on `out`.
    pub fn write_json(&self, out: &mut impl Write) -> CliResult<()> {
        let line = serde_json::to_string(self)
            .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
        writeln!(out, "{line}").map_err(|e| CliError::Failed(format!("cannot write: {e}")))
    }

    /// The summary as a table for people.
    pub fn table(&self) -> String {
        let mut t = format!(
            "{:<8} {:>9} {:>8} {:>15}  failures by kind\n",
            "skill", "successes", "rate", "Wilson 95 %"
        );
        for (s, r) in self.skills.iter().zip(&self.reliability) {
            let kinds: Vec<String> = r
                .failures_by_kind
                .iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect();
            t += &format!(
                "{:<8} {:>9} {:>7.1}% {:>15}  {}   (real-time factor {:.1})\n",
                s.skill,
                format!("{}/{}", s.successes, s.attempts),
                100.0 * r.rate,
                format!(
                    "{:.1}-{:.1} %",
                    100.0 * r.wilson95[0],
                    100.0 * r.wilson95[1]
                ),
                if kinds.is_empty() {
                    "-".to_string()
                } else {
                    kinds.join(", ")
                },
                s.real_time_factor
            );
        }
        let shard = self
            .shard
            .as_ref()
            .map_or(String::new(), |s| format!(" (shard {s})"));
        t += &format!(
            "{}/{} trials succeeded{shard} (Wilson 95 % {:.1}-{:.1} %), {} world failures, {} seeds missing; {:.0} s simulated\n",
            self.trials_succeeded,
            self.trials,
            100.0 * self.trials_wilson95[0],
            100.0 * self.trials_wilson95[1],
            self.world_failures,
            self.missing_seeds.len(),
            self.sim_seconds,
        );
        match &self.throughput {
            Throughput::Run(r) => {
                let cpu = r
                    .trials_per_cpu_hour
                    .map_or(String::new(), |c| format!(", {c:.0} per CPU-hour"));
                t += &format!(
                    "{} trials run ({} resumed) in {:.1} s on {} jobs, {} cores: {:.0} trials/hour, \
                     {:.0} trials per core-hour{cpu} (real-time factor {:.1})\n",
                    r.trials_run,
                    r.trials_resumed,
                    r.wall_seconds,
                    r.jobs,
                    r.cores,
                    r.trials_per_hour,
                    r.trials_per_core_hour,
                    r.real_time_factor
                )
            }
            Throughput::Merged(m) => {
                t += &format!(
                    "{:.0} s of trial wall time: {:.0} trials per core-hour\n",
                    m.trial_wall_seconds, m.trials_per_core_hour
                )
            }
        }
        t
    }

    /// The exit status the summary calls for: an error when a world failed or seeds are
    /// missing (the summary has been printed first).
    pub fn verdict(&self) -> CliResult<()> {
        if self.world_failures > 0 {
            return Err(CliError::Failed(format!(
                "{} of {} trials' worlds failed (their lines carry the error)",
                self.world_failures, self.trials
            )));
        }
        if !self.missing_seeds.is_empty() {
            let n = self.missing_seeds.len();
            let shown: Vec<String> = self
                .missing_seeds
                .iter()
                .take(10)
                .map(|s| s.to_string())
                .collect();
            let more = if n > 10 { ", ..." } else { "" };
            return Err(CliError::Failed(format!(
                "{n} seeds have no trial line: {}{more}",
                shown.join(", ")
            )));
        }
        Ok(())
    }
}

/// Trials per hour of `hours` (0 when no time was measured).
pub fn per_hour(trials: u64, hours: f64) -> f64 {
    if hours > 0.0 {
        trials as f64 / hours
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(seed: u64, bind_ok: bool, ratchet: &[Option<&str>]) -> TrialLine {
        let task = |skill: &str, kind: Option<&str>| {
            serde_json::json!({
                "skill": skill, "success": kind.is_none(), "failure": kind,
                "failure_kind": kind, "duration_s": 1.0, "wall_seconds": 0.1,
                "displacement_m": [0.0, 0.0], "rotation_deg": 0.0, "enclosed": true
            })
        };
        let mut tasks = vec![task("bind", (!bind_ok).then_some("timeout"))];
        tasks.extend(ratchet.iter().map(|k| task("ratchet", *k)));
        serde_json::from_value(serde_json::json!({
            "schema_version": SCHEMA_VERSION, "scenario": "s", "scenario_hash": "sha256:0",
            "plan": ["bind", "ratchet:2"], "seed_start": 1, "runs": 3, "seed": seed,
            "success": bind_ok && ratchet.iter().all(Option::is_none), "error": null,
            "tasks": tasks, "sim_seconds": 3.0, "wall_seconds": 0.3, "real_time_factor": 10.0
        }))
        .expect("a trial line")
    }

    #[test]
    fn the_summary_gives_each_skill_its_interval_and_its_failures_by_kind() {
        let lines = [
            line(1, true, &[None, None]),
            line(2, false, &[Some("stop_signal_missed"), None]),
            line(
                3,
                true,
                &[Some("stop_signal_missed"), Some("premature_stop")],
            ),
        ];
        let id = Identity {
            scenario: "s".into(),
            scenario_hash: "sha256:0".into(),
            plan: vec!["bind".into(), "ratchet:2".into()],
            seed_start: 1,
            runs: 3,
        };
        let th = Throughput::Merged(MergedThroughput {
            trial_wall_seconds: 0.9,
            trials_per_core_hour: 12000.0,
        });
        let s = TrialsSummary::new(&id, None, &lines, vec![], th);
        assert_eq!(s.trials_succeeded, 1);
        let (lo, hi) = wilson95(1, 3);
        assert_eq!(s.trials_wilson95, [lo, hi]);
        let bind = &s.reliability[0];
        assert_eq!(
            (bind.skill.as_str(), bind.successes, bind.attempts),
            ("bind", 2, 3)
        );
        assert_eq!(bind.failures_by_kind.get("timeout"), Some(&1));
        let ratchet = &s.reliability[1];
        assert_eq!((ratchet.successes, ratchet.attempts), (3, 6));
        assert_eq!(ratchet.failures_by_kind.get("stop_signal_missed"), Some(&2));
        assert_eq!(ratchet.failures_by_kind.get("premature_stop"), Some(&1));
        assert!(
            (ratchet.wilson95[0] - 0.1876).abs() < 1e-3,
            "{:?}",
            ratchet.wilson95
        );
        let table = s.table();
        // Kinds in name order.
        assert!(
            table.contains("premature_stop 1, stop_signal_missed 2"),
            "{table}"
        );
    }
}
