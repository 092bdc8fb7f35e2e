//! Running a scenario's world for its duration: the figures a run reports, and its trace.

use crate::scenario::{PullerSlot, Scenario};
use analysis::boxes::{hull_perimeter, PoseReport};
use geom::Pose;
use serde::Serialize;
use std::io::Write;

/// What a run reports (`cordon sim --json`).
#[derive(Debug, Clone, Serialize)]
pub struct SimReport {
    /// Scenario name.
    pub scenario: String,
    /// Simulated time, s.
    pub sim_seconds: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time of the stepping, s.
    pub wall_seconds: f64,
    /// sim_seconds / wall_seconds.
    pub real_time_factor: f64,
    /// Largest rope strain over the run, (length − rest) / rest (0 without a rope).
    pub max_stretch: f64,
    /// Largest segment tension at the end, N.
    pub max_tension_end: f64,
    /// Box poses at the end, heading in degrees in [0, 180).
    pub final_poses: Vec<PoseReport>,
    /// Fastest box at the end, m/s (a settled scene is below 1e-3).
    pub max_box_speed_end: f64,
    /// Hull perimeter of the boxes at the start, m.
    pub hull_perimeter_start: f64,
    /// Hull perimeter of the boxes at the end, m.
    pub hull_perimeter_end: f64,
    /// Final state hash (bit-identical runs give equal hashes).
    pub state_hash: String,
}

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scenario could not be built.
    #[error("{0}")]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// The numerics failed (NaN, explosion): when and where.
    #[error("the simulation failed: {0}")]
    Step(#[from] physics::StepError),
    /// The replay could not be recorded or written.
    #[error("{0}")]
    Replay(#[from] crate::replay::ReplayError),
    /// The trace could not be written.
    #[error("cannot write the trace {path}: {source}")]
    Trace {
        /// The trace file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// One line of the trace (JSON lines).
#[derive(Serialize)]
struct TraceLine<'a> {
    t: f64,
    /// Every body but the puller bodies: [x m, y m, heading deg].
    boxes: Vec<[f64; 3]>,
    /// Every puller in file order, m (a puller body's centre).
    pullers: Vec<geom::DVec2>,
    rope: &'a [geom::DVec2],
    max_tension: f64,
}

/// Where each puller is, m, in file order (a puller body's centre).
pub fn puller_positions(slots: &[PullerSlot], world: &physics::World) -> Vec<geom::DVec2> {
    let s = world.state();
    slots
        .iter()
        .map(|slot| match *slot {
            PullerSlot::Point(k) => s.puller_position[k],
            PullerSlot::Body(b) => s.body_position[b],
        })
        .collect()
}

/// Frames per simulated second of the HTML replay of `cordon sim --html`.
pub const REPLAY_FRAME_RATE_HZ: f64 = 30.0;

/// Runs `scenario` for its duration. With `trace`, writes a JSON line every `trace_every`
/// steps to a temporary file that replaces `trace` only when the run succeeds
/// ([`crate::atomic::OutputFile`]; inside a [`crate::atomic::Batch`], when it commits).
pub fn run(
    scenario: &Scenario,
    trace: Option<&std::path::Path>,
    trace_every: u64,
) -> Result<(SimReport, physics::World), SimError> {
    run_with_replay(scenario, trace, trace_every, None)
}

/// [`run`], and with `html` also a self-contained HTML replay of the run
/// ([`crate::replay`], [`REPLAY_FRAME_RATE_HZ`] frames per simulated second), written only
/// when the run succeeds.
pub fn run_with_replay(
    scenario: &Scenario,
    trace: Option<&std::path::Path>,
    trace_every: u64,
    html: Option<&std::path::Path>,
) -> Result<(SimReport, physics::World), SimError> {
    let mut world = scenario.build_world()?;
    let slots = scenario.puller_slots();
    let mut recorder = match html {
        Some(_) => {
            let mut r = crate::replay::WorldRecorder::with_pullers(
                &world,
                scenario.file.name.clone(),
                REPLAY_FRAME_RATE_HZ,
                &slots,
            )?;
            r.record(&world)?;
            Some(r)
        }
        None => None,
    };
    // Puller bodies come last among the bodies; the trace's `boxes` and the report's box
    // speed leave them out.
    let nb = scenario.non_puller_bodies();
    let dt = scenario.file.world.dt;
    let steps = (scenario.duration() / dt).round().max(1.0) as u64;
    let first_rope = world.rope_ids().next();
    let rest = world.model().ropes.first().map(|r| r.length);
    let trace_error = |e: crate::atomic::AtomicWriteError| SimError::Trace {
        path: e.path,
        source: e.source,
    };
    let mut writer = match trace {
        Some(path) => Some(crate::atomic::OutputFile::create(path).map_err(trace_error)?),
        None => None,
    };
    let mut max_stretch = 0.0f64;
    let started = std::time::Instant::now();
    let result: Result<(), SimError> = (|| {
        for step in 0..steps {
            world.step()?;
            if let Some(r) = recorder.as_mut() {
                r.record(&world)?;
            }
            if let (Some(rest), Some(rope)) = (rest, first_rope) {
                max_stretch = max_stretch.max(world.rope_length(rope) / rest - 1.0);
            }
            if let Some(w) = writer.as_mut() {
                if step % trace_every.max(1) == 0 {
                    let s = world.state();
                    let line = TraceLine {
                        t: s.time,
                        boxes: (0..nb)
                            .map(|i| {
                                [
                                    s.body_position[i].x,
                                    s.body_position[i].y,
                                    s.body_angle[i].to_degrees(),
                                ]
                            })
                            .collect(),
                        pullers: puller_positions(&slots, &world),
                        rope: &s.particle_position,
                        max_tension: s.segment_tension.iter().fold(0.0, |m, &t| m.max(t)),
                    };
                    let text = serde_json::to_string(&line).expect("trace lines encode");
                    writeln!(w, "{text}").map_err(|source| SimError::Trace {
                        path: w.target().to_path_buf(),
                        source,
                    })?;
                }
            }
        }
        Ok(())
    })();
    let wall = started.elapsed().as_secs_f64();
    // Dropped unfinished on an error: the temporary file goes, the target stays as it was.
    result?;
    if let Some(w) = writer {
        w.finish().map_err(trace_error)?;
    }
    if let (Some(r), Some(path)) = (recorder, html) {
        let replay = r.finish(&world)?;
        crate::replay::write_html(&replay, path)?;
    }
    let s = world.state();
    let dims = scenario.box_dims();
    let poses: Vec<Pose> = (0..dims.len())
        .map(|i| Pose {
            position: s.body_position[i],
            heading: s.body_angle[i],
        })
        .collect();
    let report = SimReport {
        scenario: scenario.file.name.clone(),
        sim_seconds: s.time,
        steps: s.steps,
        wall_seconds: wall,
        real_time_factor: s.time / wall.max(1e-12),
        max_stretch,
        max_tension_end: s.segment_tension.iter().fold(0.0, |m, &t| m.max(t)),
        final_poses: poses.iter().map(PoseReport::from).collect(),
        max_box_speed_end: s.body_velocity[..nb]
            .iter()
            .fold(0.0, |m: f64, v| m.max(v.length())),
        hull_perimeter_start: scenario.start_perimeter(),
        hull_perimeter_end: if dims.is_empty() {
            0.0
        } else {
            hull_perimeter(&dims, &poses)
        },
        state_hash: format!("{:016x}", s.hash()),
    };
    Ok((report, world))
}
