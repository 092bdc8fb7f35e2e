//! The tightening experiment: a lasso around three boxes pulled from both ends, from random
//! starts, compared with the potential's own descent (`analysis::settle`) from the same start.
//! The paper (section 4) compares its binding runs with its simulator's predictions the same
//! way; friction, which the potential does not know, is where they may differ.

use crate::scenario::{self, Scenario, ScenarioError};
use analysis::boxes::{hull_perimeter, BoxDims};
use analysis::contact::sat_gap;
use analysis::settle::{settle, SettleOptions};
use geom::Pose;
use rand::{Rng, SeedableRng};
use serde::Serialize;

/// Gap (m) under which two boxes count as touching at the end of a simulated run: the rope's
/// diameter, since a rope strand can sit between two boxes.
pub const SIM_TOUCH: f64 = 0.006;

/// One start and its two outcomes.
#[derive(Debug, Clone, Serialize)]
pub struct TighteningTrial {
    /// Start poses: x, y (m), heading (deg).
    pub start: Vec<[f64; 3]>,
    /// Hull perimeter at the start, m.
    pub start_perimeter: f64,
    /// Hull perimeter at the end of the simulated run, m.
    pub sim_perimeter: f64,
    /// Hull perimeter where the descent of the potential ends, m.
    pub settle_perimeter: f64,
    /// Touching pairs (1-based) at the end of the simulated run.
    pub sim_contacts: Vec<[usize; 2]>,
    /// Touching pairs (1-based) where the descent ends.
    pub settle_contacts: Vec<[usize; 2]>,
    /// Same contacts and perimeters within 2 %.
    pub agree: bool,
    /// Fastest box at the end of the run, m/s.
    pub sim_final_speed: f64,
}

/// Touching pairs (1-based, in order) of boxes at `poses`: separating-axis gap at most `tol`, m.
pub fn touching(dims: &[BoxDims], poses: &[Pose], tol: f64) -> Vec<[usize; 2]> {
    let corners: Vec<_> = dims.iter().zip(poses).map(|(d, p)| d.corners(p)).collect();
    let mut out = Vec::new();
    for i in 0..dims.len() {
        for j in i + 1..dims.len() {
            if sat_gap(&corners[i], &corners[j]) <= tol {
                out.push([i + 1, j + 1]);
            }
        }
    }
    out
}

/// Random non-overlapping starts for the lasso's boxes: centres within 0.45 m of the origin,
/// any heading, at least 2 cm apart (seeded, deterministic).
pub fn random_starts(base: &Scenario, count: usize, seed: u64) -> Vec<Vec<Pose>> {
    let dims = base.box_dims();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut starts = Vec::new();
    while starts.len() < count {
        let poses: Vec<Pose> = (0..dims.len())
            .map(|_| {
                let r = 0.45 * rng.gen::<f64>().sqrt();
                let a = rng.gen::<f64>() * std::f64::consts::TAU;
                Pose::new(
                    r * a.cos(),
                    r * a.sin(),
                    rng.gen::<f64>() * std::f64::consts::PI,
                )
            })
            .collect();
        let gaps = touching(&dims, &poses, 0.02);
        if gaps.is_empty() {
            starts.push(poses);
        }
    }
    starts
}

/// Runs the built-in `lasso` from each start and settles the potential from the same start.
pub fn run_trials(count: usize, seed: u64) -> Result<Vec<TighteningTrial>, ScenarioError> {
    run_trials_with(count, seed, &[])
}

/// [`run_trials`] with scenario overrides (`FIELD=VALUE`, as `cordon sim --set`) applied to
/// every start, e.g. `world.rope_corner_radius=0.039`.
pub fn run_trials_with(
    count: usize,
    seed: u64,
    overrides: &[String],
) -> Result<Vec<TighteningTrial>, ScenarioError> {
    let text = scenario::built_in("lasso").expect("built-in");
    let base = scenario::load(text, overrides)?;
    let dims = base.box_dims();
    let mut trials = Vec::new();
    for start in random_starts(&base, count, seed) {
        let sets: Vec<String> = overrides
            .iter()
            .cloned()
            .chain(start.iter().enumerate().map(|(k, p)| {
                format!(
                    "box.{}.pose=[{}, {}, {}]",
                    k + 1,
                    p.position.x,
                    p.position.y,
                    p.heading.to_degrees()
                )
            }))
            .collect();
        let sc = scenario::load(text, &sets)?;
        let (report, world) =
            crate::sim::run(&sc, None, 1).map_err(|e| scenario::err("run", e.to_string()))?;
        let s = world.state();
        let sim_poses: Vec<Pose> = (0..dims.len())
            .map(|i| Pose {
                position: s.body_position[i],
                heading: s.body_angle[i],
            })
            .collect();
        let settled = settle(&dims, &start, &SettleOptions::default())
            .map_err(|e| scenario::err("settle", e.to_string()))?;
        let sim_perimeter = hull_perimeter(&dims, &sim_poses);
        let settle_perimeter = settled.final_state.perimeter;
        let sim_contacts = touching(&dims, &sim_poses, SIM_TOUCH);
        let settle_contacts = touching(&dims, &settled.final_poses, 1e-6);
        let agree = sim_contacts == settle_contacts
            && (sim_perimeter - settle_perimeter).abs() <= 0.02 * settle_perimeter;
        trials.push(TighteningTrial {
            start: start
                .iter()
                .map(|p| [p.position.x, p.position.y, p.heading.to_degrees()])
                .collect(),
            start_perimeter: report.hull_perimeter_start,
            sim_perimeter,
            settle_perimeter,
            sim_contacts,
            settle_contacts,
            agree,
            sim_final_speed: report.max_box_speed_end,
        });
    }
    Ok(trials)
}
