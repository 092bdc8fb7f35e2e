//! Task plans: `bind`, `stage`, `ratchet:N`, `floss:N` run in order on a rig, with one
//! report.

use crate::rig::Rig;
use crate::tasks::{self, TaskResult};
use control::floss::FlossParams;
use control::ratchet::RatchetParams;
use serde::Serialize;

/// One item of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PlanStep {
    /// Both rope robots back away until the rope is taut (staging, not a skill).
    Stage,
    /// Binding (paper Figure 1): needs a third robot with a gripper (Ben).
    Bind,
    /// N ratchet iterations towards Clyde.
    Ratchet(usize),
    /// N floss strokes, Clyde pulling first.
    Floss(usize),
}

/// Parses plan items (`bind`, `stage`, `ratchet:3`, `floss:2`; `ratchet` alone is one
/// iteration), refusing unknown items and counts outside 1..=100.
pub fn parse_plan(items: &[String]) -> Result<Vec<PlanStep>, String> {
    let mut out = Vec::new();
    for item in items {
        let item = item.trim();
        let (name, count) = match item.split_once(':') {
            Some((n, c)) => {
                let c: usize = c
                    .trim()
                    .parse()
                    .map_err(|_| format!("`{item}`: the count after `:` must be a whole number"))?;
                (n.trim(), Some(c))
            }
            None => (item, None),
        };
        if let Some(c) = count {
            if c == 0 || c > 100 {
                return Err(format!("`{item}`: the count must be in 1..=100"));
            }
        }
        let step = match (name, count) {
            ("stage", None) => PlanStep::Stage,
            ("bind", None) => PlanStep::Bind,
            ("ratchet", c) => PlanStep::Ratchet(c.unwrap_or(1)),
            ("floss", c) => PlanStep::Floss(c.unwrap_or(1)),
            _ => {
                return Err(format!(
                    "`{item}` is not a plan item (bind, stage, ratchet:N, floss:N)"
                ))
            }
        };
        out.push(step);
    }
    Ok(out)
}

/// What a plan run produced.
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// Every task, in order (a ratchet:N gives N tasks, a floss:N N tasks).
    pub tasks: Vec<TaskResult>,
    /// Whether every task succeeded and the world stepped without error.
    pub success: bool,
    /// The physics error that ended the run early, if any.
    pub error: Option<String>,
    /// Simulated time, s.
    pub sim_seconds: f64,
    /// Wall time, s.
    pub wall_seconds: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// The world's state when the plan ends, [`physics::State::hash`] as 16 hex digits: the
    /// same scenario and seed give the same hash on the same platform, so a committed hash
    /// checks a run's determinism without running it twice.
    pub state_hash: String,
    /// What each robot carries ([`crate::sense::report`]).
    pub sensors: Vec<crate::sense::SensorReport>,
}

/// [`physics::State::hash`] of `rig`'s world as 16 hex digits.
pub fn state_hash(rig: &Rig) -> String {
    format!("{:016x}", rig.world.state().hash())
}

/// Time limits of one plan item, s of simulated time.
const STAGE_MAX_S: f64 = 30.0;
const RATCHET_MAX_S_PER_ITERATION: f64 = 120.0;
const FLOSS_MAX_S_PER_STROKE: f64 = 40.0;

/// The protocols' numbers a plan runs with (a scenario's: `lab::scenario::Scenario::plan_params`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanParams {
    /// Ratcheting's (the iteration count comes from the plan).
    pub ratchet: RatchetParams,
    /// Flossing's (the stroke count comes from the plan).
    pub floss: FlossParams,
    /// Binding's.
    pub bind: tasks::BindParams,
}

/// Runs `steps` on `rig`, `bonnie` and `clyde` being the robots at the rope's start and end
/// (the group is ratcheted towards Clyde; Clyde pulls first in flossing), with the protocols'
/// numbers `params`. `frame` is called after every physics step.
pub fn run_plan(
    rig: &mut Rig,
    steps: &[PlanStep],
    bonnie: usize,
    clyde: usize,
    params: &PlanParams,
    frame: &mut dyn FnMut(&Rig),
) -> PlanReport {
    let wall = std::time::Instant::now();
    let t0 = rig.world.time();
    let mut out = Vec::new();
    let mut error = None;
    for step in steps {
        let r = match *step {
            PlanStep::Stage => tasks::stage_tension(rig, [bonnie, clyde], 0.15, STAGE_MAX_S, frame)
                .map(|t| vec![t]),
            PlanStep::Bind => match (0..rig.robots.len())
                .find(|&k| k != bonnie && k != clyde && rig.robots[k].spec.gripper)
            {
                Some(ben) => tasks::bind(
                    rig,
                    [bonnie, clyde, ben],
                    params.bind,
                    params.bind.max_s,
                    frame,
                )
                .map(|t| vec![t]),
                None => {
                    error = Some(
                        "`bind` needs a third robot with a gripper (a Pioneer, Ben)".to_string(),
                    );
                    break;
                }
            },
            PlanStep::Ratchet(n) => tasks::ratchet(
                rig,
                clyde,
                bonnie,
                RatchetParams {
                    iterations: n,
                    ..params.ratchet
                },
                RATCHET_MAX_S_PER_ITERATION * n as f64,
                frame,
            ),
            PlanStep::Floss(n) => tasks::floss(
                rig,
                clyde,
                bonnie,
                FlossParams {
                    strokes: n,
                    ..params.floss
                },
                FLOSS_MAX_S_PER_STROKE * n as f64,
                frame,
            ),
        };
        match r {
            Ok(t) => out.extend(t),
            Err(e) => {
                error = Some(e.to_string());
                break;
            }
        }
    }
    let sim = rig.world.time() - t0;
    let wall_s = wall.elapsed().as_secs_f64();
    PlanReport {
        success: error.is_none() && out.iter().all(|t| t.success),
        tasks: out,
        error,
        sim_seconds: sim,
        wall_seconds: wall_s,
        real_time_factor: if wall_s > 0.0 { sim / wall_s } else { 0.0 },
        state_hash: state_hash(rig),
        sensors: crate::sense::rig_report(rig),
    }
}
