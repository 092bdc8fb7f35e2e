//! The trial line: one JSON object per trial, the unit that `--out` files, resume, shards and
//! `trials merge` deal in, and the identity (scenario hash, plan, seed range) that says which
//! experiment a line belongs to.

use lab::scenario::faults::FaultDraw;
use lab::scenario::{GenerateParams, Scenario, SceneSummary};
use robots::plan::PlanReport;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The version of the line format, cordon's one JSON version. A reader refuses lines of
/// another version.
pub use crate::output::SCHEMA_VERSION;

/// One task of a trial's line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialTask {
    /// `bind`, `stage`, `ratchet` or `floss`.
    pub skill: String,
    /// Whether the task met its skill's success definition.
    pub success: bool,
    /// Why the task failed (null when it succeeded).
    #[serde(default)]
    pub failure: Option<String>,
    /// The rule `failure` names, without its numbers (`robots::tasks::FailureKind`, snake
    /// case: `stop_signal_missed`, `timeout`, ...); absent when the task succeeded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure_kind: Option<String>,
    /// Binding: how far Ben's sensed corner lies from the true one, m (absent for the other
    /// skills).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perception_error_m: Option<f64>,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Wall time the task took, s (measures the machine, not the trial).
    pub wall_seconds: f64,
    /// The group's centre displacement [dx, dy], m.
    pub displacement_m: [f64; 2],
    /// The group's turn (mean of the boxes' heading changes), degrees.
    pub rotation_deg: f64,
    /// A ratchet iteration's advance of the group towards the active robot, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advance_m: Option<f64>,
    /// Whether every box was inside the rope's loop at the end (null: no loop).
    pub enclosed: Option<bool>,
}

/// Which experiment a line belongs to: two lines may share a file, a resume or a merge only
/// when these are equal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Identity {
    /// The scenario's `name`.
    pub scenario: String,
    /// [`scenario_hash`] of the resolved scenario.
    pub scenario_hash: String,
    /// The plan's items.
    pub plan: Vec<String>,
    /// The experiment's first seed.
    pub seed_start: u64,
    /// The experiment's number of trials (all shards together).
    pub runs: u64,
}

impl Identity {
    /// The identity of trials of `sc` (after `--set` and `--plan`) over seeds
    /// `seed_start .. seed_start + runs`.
    pub fn new(sc: &Scenario, seed_start: u64, runs: u64) -> Self {
        Self {
            scenario: sc.file.name.clone(),
            scenario_hash: scenario_hash(sc),
            plan: sc.file.plan.clone(),
            seed_start,
            runs,
        }
    }

    /// The identity of trials of one generated scene per seed (`--generated`): named
    /// `generated`, its hash that of the generator's parameters (seed set to 0) and the
    /// `--set` overrides, since each seed's scenario differs.
    pub fn generated(
        params: &GenerateParams,
        set: &[String],
        plan: Vec<String>,
        seed_start: u64,
        runs: u64,
    ) -> Self {
        let mut p = params.clone();
        p.seed = 0;
        p.plan.clear();
        // Plain data: encoding cannot fail.
        let json = serde_json::to_string(&(&p, set)).expect("generator parameters encode");
        Self {
            scenario: "generated".to_string(),
            scenario_hash: sha256_16(&json),
            plan,
            seed_start,
            runs,
        }
    }

    /// The last seed of the experiment (validated not to overflow when the run started).
    pub fn seed_end(&self) -> u64 {
        self.seed_start + (self.runs - 1)
    }

    /// The first field in which `self` (this run) and `other` (a line's) differ, as
    /// (field, this run's value, the line's value).
    pub fn difference(&self, other: &Identity) -> Option<(&'static str, String, String)> {
        if self.scenario_hash != other.scenario_hash {
            return Some((
                "scenario_hash",
                format!("{} (`{}`)", self.scenario_hash, self.scenario),
                format!("{} (`{}`)", other.scenario_hash, other.scenario),
            ));
        }
        if self.plan != other.plan {
            return Some(("plan", self.plan.join(","), other.plan.join(",")));
        }
        if (self.seed_start, self.runs) != (other.seed_start, other.runs) {
            return Some((
                "seed_start/runs",
                format!("{}/{}", self.seed_start, self.runs),
                format!("{}/{}", other.seed_start, other.runs),
            ));
        }
        None
    }
}

/// A fingerprint of the resolved scenario: `sha256:` and the first 16 hex digits of the
/// SHA-256 of its JSON encoding with `seed` set to 0 and `plan` emptied (a trial sets its own
/// seed; the plan is a field of its own). Any `--set` that changes a field changes the hash;
/// the same file and overrides give the same hash on every machine.
pub fn scenario_hash(sc: &Scenario) -> String {
    let mut file = sc.file.clone();
    file.seed = 0;
    file.plan.clear();
    // A ScenarioFile is plain data (strings, numbers, tables): encoding cannot fail.
    let json = serde_json::to_string(&file).expect("a scenario encodes as JSON");
    sha256_16(&json)
}

/// `sha256:` and the first 16 hex digits of the SHA-256 of `text`.
fn sha256_16(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    let hex: String = digest[..8].iter().map(|b| format!("{b:02x}")).collect();
    format!("sha256:{hex}")
}

/// One trial's line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialLine {
    /// [`SCHEMA_VERSION`] of the writer.
    pub schema_version: u32,
    /// The scenario's `name`.
    pub scenario: String,
    /// [`scenario_hash`] of the resolved scenario.
    pub scenario_hash: String,
    /// The plan's items.
    pub plan: Vec<String>,
    /// The experiment's first seed.
    pub seed_start: u64,
    /// The experiment's number of trials.
    pub runs: u64,
    /// This trial's seed.
    pub seed: u64,
    /// The generated scene of this trial (`--generated`): its draws and hash.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<SceneSummary>,
    /// Whether every task succeeded and the world stepped without error.
    pub success: bool,
    /// The physics error that ended the trial early, if any.
    pub error: Option<String>,
    /// The tasks, in plan order.
    pub tasks: Vec<TrialTask>,
    /// Simulated time, s.
    pub sim_seconds: f64,
    /// Wall time of the trial, s (measures the machine).
    pub wall_seconds: f64,
    /// Simulated seconds per wall second (measures the machine).
    pub real_time_factor: f64,
    /// The faults the trial drew (`[faults]`); absent from the line when the scenario has
    /// none, so lines of scenes without faults are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faults: Option<FaultDraw>,
    /// What each robot carried: sensor, whether the paper's robots had it, range, field of
    /// view, noise (`robots::sense::SensorReport`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<robots::sense::SensorReport>,
}

impl TrialLine {
    /// The line of the trial `seed` of the experiment `id`, which drew `faults`.
    pub fn new(
        id: &Identity,
        seed: u64,
        scene: Option<SceneSummary>,
        r: &PlanReport,
        faults: Option<FaultDraw>,
    ) -> Self {
        Self {
            schema_version: SCHEMA_VERSION,
            scenario: id.scenario.clone(),
            scenario_hash: id.scenario_hash.clone(),
            plan: id.plan.clone(),
            seed_start: id.seed_start,
            runs: id.runs,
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
                    failure_kind: t.failure_kind.map(|k| k.as_str().to_string()),
                    perception_error_m: t.perception_error_m,
                    duration_s: t.duration_s,
                    wall_seconds: t.wall_seconds,
                    displacement_m: t.displacement_m,
                    rotation_deg: t.rotation_deg,
                    advance_m: t.advance_m,
                    enclosed: t.enclosed,
                })
                .collect(),
            sim_seconds: r.sim_seconds,
            wall_seconds: r.wall_seconds,
            real_time_factor: r.real_time_factor,
            faults,
            sensors: r.sensors.clone(),
        }
    }

    /// The experiment this line belongs to.
    pub fn identity(&self) -> Identity {
        Identity {
            scenario: self.scenario.clone(),
            scenario_hash: self.scenario_hash.clone(),
            plan: self.plan.clone(),
            seed_start: self.seed_start,
            runs: self.runs,
        }
    }

    /// The line as JSON text ending in a newline, ready for one `write`.
    pub fn to_json_line(&self) -> String {
        // Plain data: encoding cannot fail.
        let mut s = serde_json::to_string(self).expect("a trial line encodes as JSON");
        s.push('\n');
        s
    }
}
