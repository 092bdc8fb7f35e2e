//! A self-contained HTML replay of a run: one file, data inlined as JSON, that opens offline
//! in any browser and plays the run back (play, pause, scrub, speed, each robot's state, the
//! events on a timeline, the rope coloured by tension).
//!
//! # Using it
//!
//! The data model, [`Replay`], knows nothing of the physics: any run can fill it. A
//! [`Recorder`] is the usual way to build one: give it the static geometry (a [`Scene`]) and
//! a frame rate, feed it plain slices every step ([`Recorder::push_frame`] keeps only the
//! frames that are due) and events ([`Recorder::push_event`]), then [`Recorder::finish`] and
//! [`write_html`]:
//!
//! ```
//! use lab::replay::{BoxShape, Recorder, RobotShape, Scene};
//! use geom::{DVec2, Pose};
//!
//! let scene = Scene {
//!     title: "one box, one robot".into(),
//!     boxes: vec![BoxShape::new("box 1", 0.6, 0.4)],
//!     robots: vec![RobotShape::disk("A", 0.15, "#0072b2")],
//!     rope_segments: vec![2],
//! };
//! let mut rec = Recorder::new(scene, 30.0).unwrap();
//! for step in 0..60 {
//!     let t = step as f64 / 60.0;
//!     let boxes = [Pose::new(0.0, 0.0, 0.0)];
//!     let robots = [Pose::new(1.0, t, std::f64::consts::FRAC_PI_2)];
//!     let rope = [DVec2::new(0.3, 0.0), DVec2::new(0.6, 0.5 * t), DVec2::new(1.0, t)];
//!     rec.push_frame(t, &boxes, &robots, &["active"], &rope, &[10.0, 12.5]).unwrap();
//! }
//! rec.push_event(0.5, "A", "signal: tug").unwrap();
//! let replay = rec.finish().unwrap();
//! assert_eq!(replay.frames.len(), 30);
//! let html = lab::replay::render_html(&replay).unwrap();
//! assert!(html.contains("cordon-replay/2"));
//! // lab::replay::write_html(&replay, "run.html".as_ref()) writes it atomically.
//! ```
//!
//! For a [`physics::World`] whose bodies are the boxes and whose pullers hold the rope ends
//! (the scenario files of `cordon sim`), [`WorldRecorder`] maps the world onto a scene and
//! records it from the world's state; [`from_world_run`] steps a world for a duration and
//! returns its replay.
//!
//! # The embedded data
//!
//! The HTML carries the [`Replay`] serialised as JSON in
//! `<script type="application/json" id="replay-data">`, readable back with
//! [`embedded_json`] and `serde_json::from_str::<Replay>`. Frames are stored quantised (see
//! [`Frame`]): positions in whole millimetres, headings in milliradians, tensions in tenths
//! of a newton, so a value is within half a unit of what was pushed (0.5 mm, 0.5 mrad,
//! 0.05 N). In the JSON the frames are columns of delta-encoded integers packed into text
//! (the `wire` module's layout, decoded by the page), about 1 byte per rope coordinate and
//! frame: a 390 s run at 30 frames/s with a 141-node rope takes a few MB. The JSON's
//! `format` field is [`FORMAT`] and its `units` field spells the units out for a reader of
//! the file.
//!
//! # The page
//!
//! The floor is drawn with x right, y up (the world convention, angles counter-clockwise),
//! at first fitted to the boxes over the whole run (`docs/replay.md` describes the
//! controls: wheel zoom, drag pan, fit buttons, speeds up to 64×, played by wall-clock
//! time). URL parameters let a headless browser check it: `#t=12.5` shows the replay at
//! 12.5 s, `?play=1` (or `#play=1`) starts playing, `?speed=4` sets the speed, `?view=all`
//! fits everything instead of the group. When it has drawn, the page sets
//! `data-rendered="1"` on `<body>` (and `data-time` to the time shown); a script error sets
//! `data-error` and shows a red banner. `scripts/replay-screenshot.sh` uses both.

mod html;
mod recorder;
pub mod wire;
mod world;

pub use html::{embedded_json, render_html, write_html};
pub use recorder::Recorder;
pub use world::{from_world_run, WorldRecorder, PULLER_RADIUS_M};

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The value of the `format` field of the embedded JSON; bumped when the layout changes.
pub const FORMAT: &str = "cordon-replay/2";

/// Millimetres per metre: positions are stored as whole millimetres.
pub const MM_PER_M: f64 = 1000.0;
/// Milliradians per radian: headings are stored as whole milliradians.
pub const MRAD_PER_RAD: f64 = 1000.0;
/// Stored tension units per newton: tensions are stored as whole tenths of a newton.
pub const DECI_N_PER_N: f64 = 10.0;

/// A recorded run, ready for [`write_html`]: static geometry, frames and events.
///
/// Invariants (checked by [`Replay::validate`], which [`write_html`] calls): at least one
/// frame; frame times finite and strictly increasing; every frame has one pose per box and
/// per robot, one state label per robot, `sum(rope_segments) + ropes` rope nodes and
/// `sum(rope_segments)` tensions.
///
/// It serialises as the `wire` module's [`wire::Wire`] (frames delta-encoded), and
/// deserialises from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Always [`FORMAT`].
    pub format: String,
    /// The units of the stored numbers, for a reader of the JSON (see [`Units`]).
    pub units: Units,
    /// Title shown above the floor (and in the browser tab).
    pub title: String,
    /// Nominal interval between frames, s (1 / the recorder's frame rate).
    pub frame_dt_s: f64,
    /// Top of the rope's tension colour scale, N, when the caller fixes it (for a scenario,
    /// so that its runs and snapshots share one scale); `None`: the page fits the scale to
    /// the run's largest tension. The page's legend says which.
    pub tension_scale_n: Option<f64>,
    /// The boxes, in the order of [`Frame::boxes`].
    pub boxes: Vec<BoxShape>,
    /// The robots (or pullers), in the order of [`Frame::robots`].
    pub robots: Vec<RobotShape>,
    /// Segments of each rope, in the order their nodes are flattened in [`Frame::rope_mm`];
    /// rope `k` has `rope_segments[k] + 1` nodes. Empty when there is no rope.
    pub rope_segments: Vec<usize>,
    /// The frames, times strictly increasing.
    pub frames: Vec<Frame>,
    /// The events, sorted by time (ties keep the order they were pushed in).
    pub events: Vec<Event>,
}

/// The units of a [`Replay`]'s stored numbers, written into the JSON so the file explains
/// itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Units {
    /// Unit of times (`"s"`).
    pub time: String,
    /// Unit of stored positions (`"mm"`).
    pub position: String,
    /// Unit of stored headings (`"mrad"`, counter-clockwise from +x).
    pub heading: String,
    /// Unit of stored tensions (`"0.1 N"`).
    pub tension: String,
    /// Unit of shape dimensions (`"m"`).
    pub length: String,
}

impl Default for Units {
    fn default() -> Self {
        Self {
            time: "s".into(),
            position: "mm".into(),
            heading: "mrad".into(),
            tension: "0.1 N".into(),
            length: "m".into(),
        }
    }
}

/// The static geometry of a run, what [`Recorder::new`] needs to know before the first
/// frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Title shown above the floor.
    pub title: String,
    /// The boxes (rectangles), in the order their poses are pushed.
    pub boxes: Vec<BoxShape>,
    /// The robots, in the order their poses and states are pushed.
    pub robots: Vec<RobotShape>,
    /// Segments of each rope, in the order the ropes' nodes and tensions are flattened.
    pub rope_segments: Vec<usize>,
}

/// A box: a rectangle `length_m` along its own x axis by `width_m` along its y axis,
/// centred on its pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxShape {
    /// Label drawn at its centre (e.g. `"box 1"`).
    pub label: String,
    /// Extent along the box's own x axis, m, > 0.
    pub length_m: f64,
    /// Extent along the box's own y axis, m, > 0.
    pub width_m: f64,
}

impl BoxShape {
    /// A box `length_m` × `width_m` (m) labelled `label`.
    pub fn new(label: impl Into<String>, length_m: f64, width_m: f64) -> Self {
        Self {
            label: label.into(),
            length_m,
            width_m,
        }
    }
}

/// A robot's outline: a disk, or a rectangle whose front is its own +x axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum RobotKind {
    /// A disk of `radius_m`, m, > 0.
    Disk {
        /// Radius, m.
        radius_m: f64,
    },
    /// A rectangle `length_m` (m, along the robot's heading) by `width_m` (m).
    Rect {
        /// Extent along the robot's heading, m.
        length_m: f64,
        /// Extent across it, m.
        width_m: f64,
    },
}

impl RobotKind {
    /// Radius of the smallest disk around the shape's centre that holds it, m.
    pub fn bounding_radius_m(&self) -> f64 {
        match *self {
            RobotKind::Disk { radius_m } => radius_m,
            RobotKind::Rect { length_m, width_m } => 0.5 * length_m.hypot(width_m),
        }
    }
}

/// What a [`RobotShape`] stands for, so the page names it rightly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// A robot with a controller (Bonnie, Clyde, Ben).
    #[default]
    Robot,
    /// A scenario's puller: a point or body driven along a set velocity or force.
    Puller,
    /// A disk body of the world that is neither.
    Body,
}

/// A robot (or a puller, or a disk body): its name, outline, colour and role.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotShape {
    /// Name drawn beside it and used by [`Event::robot`] (e.g. `"A"`, `"helper"`).
    pub name: String,
    /// Its outline (`{"kind": "disk", "radius_m": …}` or `{"kind": "rect", …}` in the JSON).
    pub shape: RobotKind,
    /// Fill colour, a CSS colour such as `"#0072b2"`; also its events' colour.
    pub colour: String,
    /// What it is (`"robot"`, `"puller"` or `"body"` in the JSON; default robot).
    #[serde(default)]
    pub role: Role,
}

impl RobotShape {
    /// A disk robot of `radius_m` (m).
    pub fn disk(name: impl Into<String>, radius_m: f64, colour: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            shape: RobotKind::Disk { radius_m },
            colour: colour.into(),
            role: Role::Robot,
        }
    }

    /// A rectangular robot `length_m` (m, along its heading) by `width_m` (m).
    pub fn rect(
        name: impl Into<String>,
        length_m: f64,
        width_m: f64,
        colour: impl Into<String>,
    ) -> Self {
        Self {
            name: name.into(),
            shape: RobotKind::Rect { length_m, width_m },
            colour: colour.into(),
            role: Role::Robot,
        }
    }

    /// The same shape with `role`.
    pub fn with_role(mut self, role: Role) -> Self {
        self.role = role;
        self
    }
}

/// The colour of robot `i` in a colour-blind-safe palette (Okabe–Ito, without the yellow
/// that vanishes on the light floor), for callers that have no colours of their own.
pub fn robot_colour(i: usize) -> &'static str {
    const P: [&str; 6] = [
        "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#56b4e9", "#e69f00",
    ];
    P[i % P.len()]
}

/// A pose stored quantised: position in whole millimetres, heading in whole milliradians
/// (counter-clockwise from +x, not wrapped). In the JSON it is the array
/// `[x_mm, y_mm, heading_mrad]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(from = "[i32; 3]", into = "[i32; 3]")]
pub struct QPose {
    /// x, mm.
    pub x_mm: i32,
    /// y, mm.
    pub y_mm: i32,
    /// Heading, mrad.
    pub heading_mrad: i32,
}

impl QPose {
    /// Quantises a pose given in metres and radians (rounding to nearest; values beyond
    /// ±2.1·10⁶ m or rad saturate). The values must be finite ([`Recorder`] checks).
    pub fn from_si(x_m: f64, y_m: f64, heading_rad: f64) -> Self {
        Self {
            x_mm: quantise(x_m, MM_PER_M),
            y_mm: quantise(y_m, MM_PER_M),
            heading_mrad: quantise(heading_rad, MRAD_PER_RAD),
        }
    }

    /// x, m.
    pub fn x_m(&self) -> f64 {
        self.x_mm as f64 / MM_PER_M
    }

    /// y, m.
    pub fn y_m(&self) -> f64 {
        self.y_mm as f64 / MM_PER_M
    }

    /// Heading, rad.
    pub fn heading_rad(&self) -> f64 {
        self.heading_mrad as f64 / MRAD_PER_RAD
    }
}

impl From<[i32; 3]> for QPose {
    fn from(a: [i32; 3]) -> Self {
        Self {
            x_mm: a[0],
            y_mm: a[1],
            heading_mrad: a[2],
        }
    }
}

impl From<QPose> for [i32; 3] {
    fn from(p: QPose) -> Self {
        [p.x_mm, p.y_mm, p.heading_mrad]
    }
}

/// `value × per_unit` rounded to the nearest integer; saturates at the i32 range (Rust's
/// float-to-int `as` saturates).
pub(crate) fn quantise(value: f64, per_unit: f64) -> i32 {
    (value * per_unit).round() as i32
}

/// One frame of a [`Replay`], stored quantised (see the module docs for the error bounds).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Simulated time, s, to the microsecond.
    pub time_s: f64,
    /// Each box's pose, in the order of [`Replay::boxes`].
    pub boxes: Vec<QPose>,
    /// Each robot's pose, in the order of [`Replay::robots`].
    pub robots: Vec<QPose>,
    /// Each robot's state label (e.g. `"active"`, `"passive"`, `"dormant"`, a skill state).
    pub states: Vec<String>,
    /// Rope node positions flattened `[x0, y0, x1, y1, …]`, mm, ropes one after the other.
    pub rope_mm: Vec<i32>,
    /// Tension of each rope segment, in tenths of a newton, ropes one after the other.
    pub tension_dn: Vec<i32>,
}

impl Frame {
    /// Rope node `i` (flattened over ropes), m.
    pub fn rope_node_m(&self, i: usize) -> (f64, f64) {
        (
            self.rope_mm[2 * i] as f64 / MM_PER_M,
            self.rope_mm[2 * i + 1] as f64 / MM_PER_M,
        )
    }

    /// Tension of segment `i` (flattened over ropes), N.
    pub fn tension_n(&self, i: usize) -> f64 {
        self.tension_dn[i] as f64 / DECI_N_PER_N
    }
}

/// Something that happened at an instant: a signal, a state change, a failure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// When, s, to the microsecond.
    pub time_s: f64,
    /// Who: a robot's [`RobotShape::name`], or `"world"` for the world itself.
    pub robot: String,
    /// What, as a short text (e.g. `"tug sent"`, `"state: binding → ratcheting"`).
    pub what: String,
}

/// Why a replay could not be recorded or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReplayError {
    /// The replay has no frame: there is nothing to play.
    #[error("the replay has no frame: record at least one frame before writing it")]
    Empty,
    /// The scene or the recorder's settings are invalid (a non-positive size or frame rate).
    #[error("invalid replay scene: {0}")]
    Scene(String),
    /// A pushed frame or event does not fit the scene (wrong count, non-finite value, time
    /// going backwards).
    #[error("invalid replay frame at t = {time_s} s: {reason}")]
    Frame {
        /// The frame's (or event's) time, s.
        time_s: f64,
        /// What is wrong with it.
        reason: String,
    },
    /// Writing the HTML file failed.
    #[error("cannot write the replay {}: {source}", .path.display())]
    Io {
        /// The file being written (the destination, or the temporary file next to it).
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl Serialize for Replay {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        wire::Wire::from(self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Replay {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = wire::Wire::deserialize(d)?;
        Replay::try_from(w).map_err(serde::de::Error::custom)
    }
}

impl Replay {
    /// Total rope nodes per frame: each rope has one node more than segments.
    pub fn rope_nodes(&self) -> usize {
        self.rope_segments.iter().map(|s| s + 1).sum()
    }

    /// Time of the last frame minus that of the first, s (0 with one frame or none).
    pub fn duration_s(&self) -> f64 {
        match (self.frames.first(), self.frames.last()) {
            (Some(a), Some(b)) => b.time_s - a.time_s,
            _ => 0.0,
        }
    }

    /// Checks the invariants listed on [`Replay`]: [`ReplayError::Empty`] without frames,
    /// [`ReplayError::Scene`] or [`ReplayError::Frame`] naming the first problem otherwise.
    pub fn validate(&self) -> Result<(), ReplayError> {
        check_scene_parts(&self.boxes, &self.robots, &self.rope_segments)?;
        if let Some(t) = self.tension_scale_n {
            if !(t.is_finite() && t > 0.0) {
                return Err(ReplayError::Scene(format!(
                    "tension_scale_n must be positive and finite, got {t} N"
                )));
            }
        }
        if !(self.frame_dt_s.is_finite() && self.frame_dt_s > 0.0) {
            return Err(ReplayError::Scene(format!(
                "frame_dt_s must be positive and finite, got {}",
                self.frame_dt_s
            )));
        }
        if self.frames.is_empty() {
            return Err(ReplayError::Empty);
        }
        let nodes = self.rope_nodes();
        let segments: usize = self.rope_segments.iter().sum();
        let mut last = f64::NEG_INFINITY;
        for f in &self.frames {
            let bad = |reason: String| ReplayError::Frame {
                time_s: f.time_s,
                reason,
            };
            if !f.time_s.is_finite() || f.time_s <= last {
                return Err(bad(format!(
                    "frame times must be finite and strictly increasing (previous {last} s)"
                )));
            }
            last = f.time_s;
            check_count("box poses", f.boxes.len(), self.boxes.len()).map_err(bad)?;
            check_count("robot poses", f.robots.len(), self.robots.len()).map_err(bad)?;
            check_count("robot states", f.states.len(), self.robots.len()).map_err(bad)?;
            check_count("rope coordinates", f.rope_mm.len(), 2 * nodes).map_err(bad)?;
            check_count("segment tensions", f.tension_dn.len(), segments).map_err(bad)?;
        }
        for e in &self.events {
            if !e.time_s.is_finite() {
                return Err(ReplayError::Frame {
                    time_s: e.time_s,
                    reason: format!("event {:?} has a non-finite time", e.what),
                });
            }
        }
        Ok(())
    }
}

/// `Err` naming `what` when `got != want`.
pub(crate) fn check_count(what: &str, got: usize, want: usize) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!("{got} {what}, the scene has {want}"))
    }
}

/// Checks that every size in a scene is positive and finite.
pub(crate) fn check_scene_parts(
    boxes: &[BoxShape],
    robots: &[RobotShape],
    rope_segments: &[usize],
) -> Result<(), ReplayError> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    for b in boxes {
        if !positive(b.length_m) || !positive(b.width_m) {
            return Err(ReplayError::Scene(format!(
                "box {:?} must have a positive finite length and width, got {} × {} m",
                b.label, b.length_m, b.width_m
            )));
        }
    }
    for r in robots {
        let ok = match r.shape {
            RobotKind::Disk { radius_m } => positive(radius_m),
            RobotKind::Rect { length_m, width_m } => positive(length_m) && positive(width_m),
        };
        if !ok {
            return Err(ReplayError::Scene(format!(
                "robot {:?} must have positive finite dimensions, got {:?}",
                r.name, r.shape
            )));
        }
    }
    if let Some(k) = rope_segments.iter().position(|&s| s == 0) {
        return Err(ReplayError::Scene(format!(
            "rope {} has no segment (a rope needs at least one)",
            k + 1
        )));
    }
    Ok(())
}
