//! [`Recorder`]: builds a [`Replay`] from plain slices pushed every step, keeping the frames
//! that are due at the chosen frame rate.

use super::{
    check_count, check_scene_parts, quantise, Event, Frame, QPose, Replay, ReplayError, Scene,
    Units, DECI_N_PER_N, FORMAT, MM_PER_M,
};
use geom::{DVec2, Pose};

/// Times are stored to the microsecond: short decimals in the JSON, which parse back to
/// the same `f64`.
fn round_time(time_s: f64) -> f64 {
    (time_s * 1e6).round() / 1e6
}

/// Records a run into a [`Replay`].
///
/// Times (of frames and events) are rounded to the microsecond when pushed.
///
/// Push every step (or as often as is convenient) with [`Recorder::push_frame`]: it keeps a
/// frame when the time has reached the next multiple of the frame interval after the first
/// frame (so a 30 frames/s recording of 60 Hz steps keeps every other step, and the average
/// rate is exact even when the steps do not divide the interval). [`Recorder::is_due`] tells
/// beforehand, for callers whose state labels cost something to gather.
#[derive(Debug, Clone)]
pub struct Recorder {
    replay: Replay,
    /// Time of the first frame, s (the grid of due times starts there).
    first_time_s: Option<f64>,
    /// Time from which the next frame is due, s.
    next_due_s: f64,
    nodes: usize,
    segments: usize,
}

impl Recorder {
    /// A recorder of `scene` at `frame_rate_hz` frames per simulated second (> 0; 30 is a
    /// good choice: smooth, and about 1 MB per 20 s with a 110-node rope).
    ///
    /// Fails with [`ReplayError::Scene`] on a non-positive frame rate or shape dimension,
    /// or a rope of no segment.
    pub fn new(scene: Scene, frame_rate_hz: f64) -> Result<Self, ReplayError> {
        if !(frame_rate_hz.is_finite() && frame_rate_hz > 0.0) {
            return Err(ReplayError::Scene(format!(
                "the frame rate must be positive and finite, got {frame_rate_hz} frames/s"
            )));
        }
        check_scene_parts(&scene.boxes, &scene.robots, &scene.rope_segments)?;
        let segments = scene.rope_segments.iter().sum();
        let nodes = scene.rope_segments.iter().map(|s| s + 1).sum();
        Ok(Self {
            replay: Replay {
                format: FORMAT.to_owned(),
                units: Units::default(),
                title: scene.title,
                frame_dt_s: 1.0 / frame_rate_hz,
                tension_scale_n: None,
                boxes: scene.boxes,
                robots: scene.robots,
                rope_segments: scene.rope_segments,
                frames: Vec::new(),
                events: Vec::new(),
            },
            first_time_s: None,
            next_due_s: f64::NEG_INFINITY,
            nodes,
            segments,
        })
    }

    /// Fixes the top of the page's tension colour scale at `max_n` (N, > 0 and finite;
    /// otherwise [`ReplayError::Scene`]) instead of fitting it to the run.
    pub fn set_tension_scale_n(&mut self, max_n: f64) -> Result<(), ReplayError> {
        if !(max_n.is_finite() && max_n > 0.0) {
            return Err(ReplayError::Scene(format!(
                "the tension scale must be positive and finite, got {max_n} N"
            )));
        }
        self.replay.tension_scale_n = Some(max_n);
        Ok(())
    }

    /// Interval between frames, s.
    pub fn frame_dt_s(&self) -> f64 {
        self.replay.frame_dt_s
    }

    /// Frames recorded so far.
    pub fn frame_count(&self) -> usize {
        self.replay.frames.len()
    }

    /// Time of the last recorded frame, s, if any.
    pub fn last_time_s(&self) -> Option<f64> {
        self.replay.frames.last().map(|f| f.time_s)
    }

    /// The last recorded frame, if any.
    pub fn last_frame(&self) -> Option<&Frame> {
        self.replay.frames.last()
    }

    /// The scene's robots, in frame order.
    pub fn scene_robots(&self) -> &[super::RobotShape] {
        &self.replay.robots
    }

    /// Whether [`Recorder::push_frame`] at `time_s` (s) would keep the frame.
    pub fn is_due(&self, time_s: f64) -> bool {
        let time_s = round_time(time_s);
        match self.last_time_s() {
            None => true,
            Some(last) => time_s > last && time_s >= self.next_due_s,
        }
    }

    /// Offers the state at `time_s` (s); keeps it as a frame when it is due (see
    /// [`Recorder`]) and returns whether it did.
    ///
    /// - `boxes`: each box's pose (m, rad), in the scene's order;
    /// - `robots`: each robot's pose (m, rad; heading = the robot's front, its own +x);
    /// - `states`: each robot's state label;
    /// - `rope_nodes`: every rope's nodes, m, flattened rope after rope
    ///   (`rope_segments[k] + 1` nodes for rope `k`; a [`physics::World`]'s
    ///   `state().particle_position` is laid out so);
    /// - `tensions_n`: every rope segment's tension, N, flattened the same way
    ///   (`state().segment_tension`).
    ///
    /// Fails with [`ReplayError::Frame`], keeping nothing, when a count does not match the
    /// scene, a value is not finite, or `time_s` is before the last frame (checked only for
    /// frames that are due, so that not-due steps cost a comparison).
    pub fn push_frame<S: AsRef<str>>(
        &mut self,
        time_s: f64,
        boxes: &[Pose],
        robots: &[Pose],
        states: &[S],
        rope_nodes: &[DVec2],
        tensions_n: &[f64],
    ) -> Result<bool, ReplayError> {
        let time_s = round_time(time_s);
        if let Some(last) = self.last_time_s() {
            if time_s < last || time_s.is_nan() {
                return Err(ReplayError::Frame {
                    time_s,
                    reason: format!("time goes backwards (last frame at {last} s)"),
                });
            }
        }
        if !self.is_due(time_s) {
            return Ok(false);
        }
        self.record(time_s, boxes, robots, states, rope_nodes, tensions_n)?;
        Ok(true)
    }

    /// Like [`Recorder::push_frame`] but keeps the frame whether or not it is due: use it
    /// for the last state of a run, so the replay ends where the run ended. A frame at the
    /// same time as the last one replaces it (and `Ok(false)` says no frame was added): the
    /// state labels may have changed after the last step (a controller that finished in its
    /// last control period), and the last frame must show the run's final states.
    pub fn force_frame<S: AsRef<str>>(
        &mut self,
        time_s: f64,
        boxes: &[Pose],
        robots: &[Pose],
        states: &[S],
        rope_nodes: &[DVec2],
        tensions_n: &[f64],
    ) -> Result<bool, ReplayError> {
        let time_s = round_time(time_s);
        if let Some(last) = self.last_time_s() {
            if time_s == last {
                let kept = self.replay.frames.pop().expect("a last frame exists");
                let next_due_s = self.next_due_s;
                if let Err(e) = self.record(time_s, boxes, robots, states, rope_nodes, tensions_n) {
                    self.replay.frames.push(kept);
                    return Err(e);
                }
                self.next_due_s = next_due_s;
                return Ok(false);
            }
            if time_s < last || time_s.is_nan() {
                return Err(ReplayError::Frame {
                    time_s,
                    reason: format!("time goes backwards (last frame at {last} s)"),
                });
            }
        }
        self.record(time_s, boxes, robots, states, rope_nodes, tensions_n)?;
        Ok(true)
    }

    /// Adds an event at `time_s` (s) by `robot` (a robot's name, or `"world"`). Events may
    /// come in any order; [`Recorder::finish`] sorts them by time. Fails with
    /// [`ReplayError::Frame`] on a non-finite time.
    pub fn push_event(
        &mut self,
        time_s: f64,
        robot: impl Into<String>,
        what: impl Into<String>,
    ) -> Result<(), ReplayError> {
        let what = what.into();
        let time_s = round_time(time_s);
        if !time_s.is_finite() {
            return Err(ReplayError::Frame {
                time_s,
                reason: format!("event {what:?} has a non-finite time"),
            });
        }
        self.replay.events.push(Event {
            time_s,
            robot: robot.into(),
            what,
        });
        Ok(())
    }

    /// The replay, events sorted by time. Fails with [`ReplayError::Empty`] when no frame
    /// was recorded.
    pub fn finish(mut self) -> Result<Replay, ReplayError> {
        if self.replay.frames.is_empty() {
            return Err(ReplayError::Empty);
        }
        // Stable: events at the same instant keep the order they were pushed in.
        self.replay
            .events
            .sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        Ok(self.replay)
    }

    /// Checks and stores one frame, and moves the next due time on.
    fn record<S: AsRef<str>>(
        &mut self,
        time_s: f64,
        boxes: &[Pose],
        robots: &[Pose],
        states: &[S],
        rope_nodes: &[DVec2],
        tensions_n: &[f64],
    ) -> Result<(), ReplayError> {
        let bad = |reason: String| ReplayError::Frame { time_s, reason };
        if !time_s.is_finite() {
            return Err(bad("the time is not finite".into()));
        }
        let r = &self.replay;
        check_count("box poses", boxes.len(), r.boxes.len()).map_err(bad)?;
        check_count("robot poses", robots.len(), r.robots.len()).map_err(bad)?;
        check_count("robot states", states.len(), r.robots.len()).map_err(bad)?;
        check_count("rope nodes", rope_nodes.len(), self.nodes).map_err(bad)?;
        check_count("segment tensions", tensions_n.len(), self.segments).map_err(bad)?;
        let finite_pose = |p: &Pose| p.position.is_finite() && p.heading.is_finite();
        if let Some(i) = boxes.iter().position(|p| !finite_pose(p)) {
            return Err(bad(format!("box {} has a non-finite pose", i + 1)));
        }
        if let Some(i) = robots.iter().position(|p| !finite_pose(p)) {
            return Err(bad(format!("robot {} has a non-finite pose", i + 1)));
        }
        if let Some(i) = rope_nodes.iter().position(|p| !p.is_finite()) {
            return Err(bad(format!("rope node {i} is not finite")));
        }
        if let Some(i) = tensions_n.iter().position(|t| !t.is_finite()) {
            return Err(bad(format!("the tension of segment {i} is not finite")));
        }
        let q = |p: &Pose| QPose::from_si(p.position.x, p.position.y, p.heading);
        let mut rope_mm = Vec::with_capacity(2 * rope_nodes.len());
        for p in rope_nodes {
            rope_mm.push(quantise(p.x, MM_PER_M));
            rope_mm.push(quantise(p.y, MM_PER_M));
        }
        self.replay.frames.push(Frame {
            time_s,
            boxes: boxes.iter().map(q).collect(),
            robots: robots.iter().map(q).collect(),
            states: states.iter().map(|s| s.as_ref().to_owned()).collect(),
            rope_mm,
            tension_dn: tensions_n
                .iter()
                .map(|&t| quantise(t, DECI_N_PER_N))
                .collect(),
        });
        // Due times lie on a grid from the first frame, so the average rate is exact; a
        // relative tolerance absorbs the rounding of step times summed in f64.
        let dt = self.replay.frame_dt_s;
        let first = *self.first_time_s.get_or_insert(time_s);
        let k = ((time_s - first) / dt + 1e-6).floor() + 1.0;
        self.next_due_s = first + k * dt - 1e-6 * dt;
        Ok(())
    }
}
