//! The scenario file's fields, with their units, defaults and valid ranges (docs/scenarios.md
//! is the same list).

use super::{err, Scenario, ScenarioError};
use serde::{Deserialize, Serialize};

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name, for reports and output file names (`cordon demo` names folders after it): 1 to
    /// [`MAX_NAME_BYTES`] bytes, not starting with `.`, without `/`, `\`, control characters
    /// (line breaks, NUL) or any of `<>:"|?*` ([`check_name`]).
    pub name: String,
    /// Seed of every random draw of a run (none in the physics yet), default 0.
    #[serde(default)]
    pub seed: u64,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The world: floor, gravity, timing.
    #[serde(default)]
    pub world: WorldSection,
    /// The boxes, `[[box]]`, numbered from 1.
    #[serde(default, rename = "box")]
    pub boxes: Vec<BoxSection>,
    /// The rope, if any.
    #[serde(default)]
    pub rope: Option<RopeSection>,
    /// The pullers, `[[puller]]`, numbered from 1.
    #[serde(default, rename = "puller")]
    pub pullers: Vec<PullerSection>,
    /// The robots, `[[robot]]`, numbered from 1.
    #[serde(default, rename = "robot")]
    pub robots: Vec<RobotSection>,
    /// The task plan for `cordon run`: `"stage"`, `"ratchet:N"`, `"floss:N"`. Default empty.
    #[serde(default)]
    pub plan: Vec<String>,
    /// Rate at which robot controllers run, Hz, in [1, 1000]. Default 20.
    #[serde(default = "default_control_rate")]
    pub control_rate_hz: f64,
    /// `[ratchet]`: the ratcheting protocol's numbers (every field optional; the count comes
    /// from the plan). docs/scenarios.md, `ratchet`.
    #[serde(default)]
    pub ratchet: control::ratchet::RatchetParams,
    /// `[floss]`: the flossing protocol's numbers, as `[ratchet]`.
    #[serde(default)]
    pub floss: control::floss::FlossParams,
    /// `[bind]`: the binding's scene-specific numbers (Ben's parking spot). Left out of
    /// the serialized file when every field has its default, so that a scenario's hash
    /// (`cordon trials`' experiment identity) is the same with and without the section.
    #[serde(default, skip_serializing_if = "BindSection::is_default")]
    pub bind: BindSection,
    /// `[faults]`: fault models drawn per trial, all off when absent
    /// ([`super::faults`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faults: Option<super::faults::FaultsSection>,
    /// `[sensors]`: the range scanner's and rope detector's numbers, defaults when absent
    /// ([`super::sensors`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<super::sensors::SensorsSection>,
}

/// Checks a protocol section field by field, by the unit its name ends in: `_power` a
/// fraction of full force in [0, 1], `_mps` a speed in (0, 5] m/s, `_radps` a turn rate in
/// (0, 10] rad/s, `_s` a duration in [0, 10⁴] s, `_m` a length in [0, 100] m; a switch is a
/// boolean (serde has already checked its type).
fn check_protocol<T: Serialize>(section: &str, params: &T) -> Result<(), ScenarioError> {
    let table = toml::Table::try_from(params)
        .map_err(|e| err(section, format!("cannot be read back: {e}")))?;
    for (name, value) in &table {
        let field = format!("{section}.{name}");
        if value.is_bool() {
            continue;
        }
        let Some(v) = value.as_float() else {
            return Err(err(field, "must be a number"));
        };
        if name.ends_with("_power") {
            finite_in(&field, v, 0.0, 1.0)?;
        } else if name.ends_with("_mps") {
            positive_le(&field, v, 5.0)?;
        } else if name.ends_with("_radps") {
            positive_le(&field, v, 10.0)?;
        } else if name.ends_with("_s") {
            finite_in(&field, v, 0.0, 1e4)?;
        } else if name.ends_with("_m") {
            finite_in(&field, v, 0.0, 100.0)?;
        } else {
            return Err(err(
                field,
                "has no unit this check knows (a bug: name it by its unit)",
            ));
        }
    }
    Ok(())
}

fn default_control_rate() -> f64 {
    20.0
}

/// `[bind]`: the numbers of binding (paper Figure 1) that depend on the scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BindSection {
    /// Where Ben parks when his part of binding is done, [forward m, left m] in the frame he
    /// starts in (his odometry's), each in [−100, 100] m. It has to be clear of the line
    /// along which the group is ratcheted next: parked where he starts, the paper scene's
    /// group is towed into him. Default [−0.5, −2.0] m ([`control::bind::BenParams`]'s
    /// default): 0.5 m behind and 2 m to the right of his start.
    pub ben_park_m: [f64; 2],
}

impl Default for BindSection {
    fn default() -> Self {
        Self {
            ben_park_m: control::bind::BenParams::default().park,
        }
    }
}

impl BindSection {
    /// Whether every field has its default.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Which rope end a robot holds (tied at the front of its waist rim).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HoldSpec {
    /// None.
    None,
    /// The rope's first node (`rope.start` must then be `"free"`).
    Start,
    /// The rope's last node (`rope.end` must then be `"free"`).
    End,
}

/// `[[robot]]`: a B14 (Bonnie, Clyde) or a Pioneer (Ben).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// Name, unique (the event log uses it).
    pub name: String,
    /// `"b14"` or `"pioneer"`.
    pub kind: robots::RobotKind,
    /// [x m, y m, heading deg].
    pub pose: [f64; 3],
    /// Battery level, in [0, 1] (scales the drive's force and torque). Default 1.
    #[serde(default = "default_battery")]
    pub battery: f64,
    /// The rope end tied to its waist rim: `"start"`, `"end"` or `"none"`. Default none.
    #[serde(default = "default_hold")]
    pub holds: HoldSpec,
    /// Where on the rim the rope is tied, degrees counter-clockwise from straight ahead, in
    /// [-360, 360]. Default 0 (the front).
    #[serde(default)]
    pub tie_deg: f64,
}

fn default_battery() -> f64 {
    1.0
}
fn default_hold() -> HoldSpec {
    HoldSpec::None
}

/// `[world]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldSection {
    /// Gravity, m/s², in [0, 100] (sets floor loads only). Default 9.81.
    pub gravity: f64,
    /// Step, s, in (0, 0.1]. Default 1/60.
    pub dt: f64,
    /// Substeps per step, 1..=1000. Default 16.
    pub substeps: usize,
    /// Simulated time, s, in (0, 1e5]. Default 10.
    pub duration: f64,
    /// Default static floor friction μs of the boxes, in [0, 10]. Default 0.5.
    pub floor_static_friction: f64,
    /// Default kinetic floor friction μk of the boxes, in [0, μs]. Default 0.4.
    pub floor_kinetic_friction: f64,
    /// Radius to which the rope sees every rectangle's corners rounded (the boxes', the
    /// Pioneer's), m, in [0, 1]. Default 0.078 (`physics::SolverParams::rope_corner_radius`).
    pub rope_corner_radius: f64,
    /// Whether the rope's drift projection sweep runs each substep. Default false.
    pub rope_drift_projection: bool,
    /// The rope's damping time τ, s, in [0, 1]: a Kelvin–Voigt rope, axial force
    /// EA·(ε + τ·dε/dt). Default 1.5625e-3 (`physics::SolverParams::rope_damping_time`; the
    /// chain solve then closes β = h/(h + τ) = 0.4 of a segment's stretch per substep at
    /// the default 16 substeps).
    pub rope_damping_time: f64,
    /// Whether the rope's segments meet the bodies' corners, with the capstan friction at
    /// every resting particle (`physics::SolverParams::rope_segment_contact`; experimental,
    /// see docs/physics-rope-contact.md). Default false.
    pub rope_segment_contact: bool,
    /// Whether the rope's resting contacts and their friction are solved inside the chain
    /// solve (`physics::SolverParams::rope_hold_resting`, see
    /// docs/physics-rope-contact.md). Default true.
    pub rope_hold_resting: bool,
}

impl Default for WorldSection {
    fn default() -> Self {
        Self {
            gravity: 9.81,
            dt: 1.0 / 60.0,
            substeps: 16,
            duration: 10.0,
            floor_static_friction: 0.5,
            floor_kinetic_friction: 0.4,
            rope_corner_radius: physics::RopeModelOptions::DEFAULT.corner_radius,
            rope_drift_projection: physics::RopeModelOptions::DEFAULT.drift_projection,
            rope_damping_time: physics::RopeModelOptions::DEFAULT.damping_time,
            rope_segment_contact: physics::RopeModelOptions::DEFAULT.segment_contact,
            rope_hold_resting: physics::RopeModelOptions::DEFAULT.hold_resting,
        }
    }
}

/// `[[box]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSection {
    /// [length, width], m, each in [1e-3, 1e3]: length along the box's own x.
    pub size: [f64; 2],
    /// [x m, y m, heading deg]. Default [0, 0, 0].
    #[serde(default)]
    pub pose: [f64; 3],
    /// Mass, kg, in (0, 1e5].
    pub mass: f64,
    /// Static floor friction μs (default: the world's).
    #[serde(default)]
    pub static_friction: Option<f64>,
    /// Kinetic floor friction μk ≤ μs (default: the world's).
    #[serde(default)]
    pub kinetic_friction: Option<f64>,
    /// Box–box contact friction, in [0, 10]. Default 0.4.
    #[serde(default = "default_contact_friction")]
    pub contact_friction: f64,
    /// Held still (a wall or a post). Default false.
    #[serde(default)]
    pub fixed: bool,
    /// Radius of the box's rounded corners as the rope meets them, m, in [0, a quarter of
    /// the shorter side]. Default 0: sharp. The rope sees the larger of this and
    /// `world.rope_corner_radius` (`physics::BodyDef::corner_radius`).
    #[serde(default)]
    pub corner_radius: f64,
    /// The rope's Coulomb friction on this box, in [0, 10], in place of `rope.friction`
    /// (`physics::BodyDef::rope_friction`). Default: the rope's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rope_friction: Option<f64>,
}

fn default_contact_friction() -> f64 {
    0.4
}

/// What a rope end is tied to: `"free"`, `{ puller = N }` or `{ box = { index = N, at = [x, y] } }`
/// (numbers from 1; `at` in the box's frame, m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum EndSpec {
    /// Loose.
    Free,
    /// Tied to puller N (from 1).
    Puller(usize),
    /// Tied to box `index` (from 1) at `at` (m, box frame).
    Box {
        /// Box number, from 1.
        index: usize,
        /// Attachment point in the box frame, m.
        at: [f64; 2],
    },
}

/// `[rope]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RopeSection {
    /// Rest length, m, in (0, 1e3]; default: the path's length. The path may not be longer.
    #[serde(default)]
    pub length: Option<f64>,
    /// Segments, 1..=10000.
    pub segments: usize,
    /// Rope–object Coulomb friction μ (the capstan's μ), in [0, 10]. Default 0.3.
    #[serde(default = "default_rope_friction")]
    pub friction: f64,
    /// Rope–floor friction, in [0, 10]. Default 0.3.
    #[serde(default = "default_rope_friction")]
    pub floor_friction: f64,
    /// Mass per length, kg/m, in (0, 10]. Default 0.05.
    #[serde(default = "default_density")]
    pub linear_density: f64,
    /// Radius, m, in (0, 0.1]. Default 0.003.
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// Axial stiffness EA, N, in (0, 1e12]. Default 2e4 (0.35 % strain at 70 N).
    #[serde(default = "default_stiffness")]
    pub stiffness: f64,
    /// The initial path, [[x, y], ...] in m, at least 2 points, from the start end.
    pub path: Vec<[f64; 2]>,
    /// What the first end is tied to. Default "free".
    #[serde(default = "free")]
    pub start: EndSpec,
    /// What the last end is tied to. Default "free".
    #[serde(default = "free")]
    pub end: EndSpec,
}

fn default_rope_friction() -> f64 {
    0.3
}
fn default_density() -> f64 {
    0.05
}
fn default_radius() -> f64 {
    0.003
}
fn default_stiffness() -> f64 {
    2e4
}
fn free() -> EndSpec {
    EndSpec::Free
}

/// `[[puller]]`: an experimenter's hand, a wall or a bare drive holding a rope end. Exactly
/// one of `fixed = true`, `force` or `velocity` (with `max_force`).
///
/// Without `radius` a puller is a point mass that nothing but the rope touches. With
/// `radius` it is a disk body of its own (mass `mass`, a uniform disk's inertia) with the
/// rope tied at its centre: it rests on the floor with its own friction, collides with the
/// boxes, robots and other puller bodies, and its drive acts on the body (see
/// [`super::PullerSlot`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PullerSection {
    /// Start position [x, y], m (the centre of its body, with `radius`).
    pub position: [f64; 2],
    /// Mass, kg, in (0, 1e4]. Default 1.
    #[serde(default = "default_puller_mass")]
    pub mass: f64,
    /// Radius of the puller's body, m, in [0.01, 10]. Default: none (a point puller).
    #[serde(default)]
    pub radius: Option<f64>,
    /// Static floor friction μs of the puller's body, in [0, 10], only with `radius`.
    /// Default 0: a bare drive's wheels roll and its motor holds the velocity (a `force`
    /// puller body then slides as freely as a point puller).
    #[serde(default)]
    pub floor_static_friction: Option<f64>,
    /// Kinetic floor friction μk of the puller's body, in [0, μs], only with `radius`.
    /// Default: μs if given, else 0.
    #[serde(default)]
    pub floor_kinetic_friction: Option<f64>,
    /// Held at its position.
    #[serde(default)]
    pub fixed: bool,
    /// A constant force [fx, fy], N.
    #[serde(default)]
    pub force: Option<[f64; 2]>,
    /// A target velocity [vx, vy], m/s, held with at most `max_force` per axis.
    #[serde(default)]
    pub velocity: Option<[f64; 2]>,
    /// Per-axis force limit [fx, fy], N, ≥ 0, required with `velocity`.
    #[serde(default)]
    pub max_force: Option<[f64; 2]>,
}

fn default_puller_mass() -> f64 {
    1.0
}

/// Valid radii of a puller's body, m: from a hand-sized post to a large drive.
pub const PULLER_RADIUS_RANGE_M: (f64, f64) = (0.01, 10.0);

impl PullerSection {
    /// Floor friction (μs, μk) of the puller's body, defaults applied: μs 0, μk μs.
    pub fn floor_friction(&self) -> (f64, f64) {
        let mu_s = self.floor_static_friction.unwrap_or(0.0);
        (mu_s, self.floor_kinetic_friction.unwrap_or(mu_s))
    }
}

/// Longest scenario name, bytes.
pub const MAX_NAME_BYTES: usize = 100;

/// A scenario name is safe to use as (part of) a file name on every common filesystem: 1 to
/// [`MAX_NAME_BYTES`] bytes, not starting with `.` (no `..`, no hidden files), without path
/// separators (`/`, `\`), control characters (NUL, line breaks) or the characters Windows
/// refuses in names (`<>:"|?*`). Names are refused rather than rewritten, so a name in a
/// report is the name in the file.
pub fn check_name(name: &str) -> Result<(), ScenarioError> {
    let refuse = |why: String| Err(err("name", format!("{name:?} {why}")));
    if name.trim().is_empty() {
        return refuse("is empty".into());
    }
    if name.len() > MAX_NAME_BYTES {
        return refuse(format!("is longer than {MAX_NAME_BYTES} bytes"));
    }
    if name.starts_with('.') {
        return refuse("starts with `.` (names become file names)".into());
    }
    if let Some(c) = name
        .chars()
        .find(|&c| c.is_control() || "/\\<>:\"|?*".contains(c))
    {
        return refuse(format!(
            "contains {c:?}, which a file name may not (names become file names)"
        ));
    }
    Ok(())
}

pub(super) fn finite_in(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ScenarioError> {
    if !v.is_finite() {
        return Err(err(field, format!("must be a finite number, got {v}")));
    }
    if v < lo || v > hi {
        return Err(err(field, format!("{v} is outside [{lo}, {hi}]")));
    }
    Ok(())
}

fn positive_le(field: &str, v: f64, hi: f64) -> Result<(), ScenarioError> {
    finite_in(field, v, 0.0, hi)?;
    if v <= 0.0 {
        return Err(err(field, format!("must be positive, got {v}")));
    }
    Ok(())
}

impl ScenarioFile {
    /// Checks every field and the scene as a whole (no overlapping boxes, a rope path no
    /// longer than the rope, every puller holding a rope end, ends naming things that exist).
    pub fn validate(self) -> Result<Scenario, ScenarioError> {
        check_name(&self.name)?;
        let w = &self.world;
        finite_in("world.gravity", w.gravity, 0.0, 100.0)?;
        positive_le("world.dt", w.dt, 0.1)?;
        if w.substeps == 0 || w.substeps > 1000 {
            return Err(err(
                "world.substeps",
                format!("must be in 1..=1000, got {}", w.substeps),
            ));
        }
        positive_le("world.duration", w.duration, 1e5)?;
        finite_in("world.rope_corner_radius", w.rope_corner_radius, 0.0, 1.0)?;
        finite_in("world.rope_damping_time", w.rope_damping_time, 0.0, 1.0)?;
        finite_in(
            "world.floor_static_friction",
            w.floor_static_friction,
            0.0,
            10.0,
        )?;
        finite_in(
            "world.floor_kinetic_friction",
            w.floor_kinetic_friction,
            0.0,
            w.floor_static_friction,
        )
        .map_err(|e| err(e.field, format!("{} (μk may not exceed μs)", e.reason)))?;
        for (k, b) in self.boxes.iter().enumerate() {
            let f = |name: &str| format!("box.{}.{name}", k + 1);
            for v in b.size {
                finite_in(&f("size"), v, 1e-3, 1e3)?;
            }
            for v in b.pose {
                finite_in(&f("pose"), v, -1e4, 1e4)?;
            }
            positive_le(&f("mass"), b.mass, 1e5)?;
            let mu_s = b.static_friction.unwrap_or(w.floor_static_friction);
            finite_in(&f("static_friction"), mu_s, 0.0, 10.0)?;
            let mu_k = b
                .kinetic_friction
                .unwrap_or(w.floor_kinetic_friction.min(mu_s));
            finite_in(&f("kinetic_friction"), mu_k, 0.0, mu_s)
                .map_err(|e| err(e.field, format!("{} (μk may not exceed μs)", e.reason)))?;
            finite_in(&f("contact_friction"), b.contact_friction, 0.0, 10.0)?;
            if let Some(mu) = b.rope_friction {
                finite_in(&f("rope_friction"), mu, 0.0, 10.0)?;
            }
            let quarter = 0.25 * b.size[0].min(b.size[1]);
            finite_in(&f("corner_radius"), b.corner_radius, 0.0, quarter).map_err(|e| {
                err(
                    e.field,
                    format!("{} (at most a quarter of the shorter side)", e.reason),
                )
            })?;
        }
        self.check_overlaps()?;
        for (k, p) in self.pullers.iter().enumerate() {
            let f = |name: &str| format!("puller.{}.{name}", k + 1);
            for v in p.position {
                finite_in(&f("position"), v, -1e4, 1e4)?;
            }
            positive_le(&f("mass"), p.mass, 1e4)?;
            let drives = p.fixed as u8 + p.force.is_some() as u8 + p.velocity.is_some() as u8;
            if drives != 1 {
                return Err(err(
                    format!("puller.{}", k + 1),
                    "needs exactly one of `fixed = true`, `force = [fx, fy]` or `velocity = [vx, vy]`",
                ));
            }
            if let Some(force) = p.force {
                for v in force {
                    finite_in(&f("force"), v, -1e6, 1e6)?;
                }
            }
            if let Some(v) = p.velocity {
                for x in v {
                    finite_in(&f("velocity"), x, -100.0, 100.0)?;
                }
                let m = p
                    .max_force
                    .ok_or_else(|| err(f("max_force"), "required with `velocity`"))?;
                for x in m {
                    finite_in(&f("max_force"), x, 0.0, 1e6)?;
                }
            } else if p.max_force.is_some() {
                return Err(err(f("max_force"), "only meaningful with `velocity`"));
            }
            match p.radius {
                Some(r) => {
                    finite_in(
                        &f("radius"),
                        r,
                        PULLER_RADIUS_RANGE_M.0,
                        PULLER_RADIUS_RANGE_M.1,
                    )?;
                    let (mu_s, mu_k) = p.floor_friction();
                    finite_in(&f("floor_static_friction"), mu_s, 0.0, 10.0)?;
                    finite_in(&f("floor_kinetic_friction"), mu_k, 0.0, mu_s).map_err(|e| {
                        err(e.field, format!("{} (μk may not exceed μs)", e.reason))
                    })?;
                }
                None => {
                    for (name, v) in [
                        ("floor_static_friction", p.floor_static_friction),
                        ("floor_kinetic_friction", p.floor_kinetic_friction),
                    ] {
                        if v.is_some() {
                            return Err(err(
                                f(name),
                                "only meaningful with `radius` (a point puller has no body on the floor)",
                            ));
                        }
                    }
                }
            }
        }
        self.check_puller_overlaps()?;
        let mut held = vec![false; self.pullers.len()];
        if let Some(r) = &self.rope {
            if r.segments == 0 || r.segments > 10_000 {
                return Err(err(
                    "rope.segments",
                    format!("must be in 1..=10000, got {}", r.segments),
                ));
            }
            finite_in("rope.friction", r.friction, 0.0, 10.0)?;
            finite_in("rope.floor_friction", r.floor_friction, 0.0, 10.0)?;
            positive_le("rope.linear_density", r.linear_density, 10.0)?;
            positive_le("rope.radius", r.radius, 0.1)?;
            positive_le("rope.stiffness", r.stiffness, 1e12)?;
            if r.path.len() < 2 {
                return Err(err("rope.path", "needs at least 2 points"));
            }
            for p in &r.path {
                for v in p {
                    finite_in("rope.path", *v, -1e4, 1e4)?;
                }
            }
            let arc: f64 = r
                .path
                .windows(2)
                .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
                .sum();
            if arc <= 0.0 {
                return Err(err("rope.path", "has zero length"));
            }
            if let Some(len) = r.length {
                positive_le("rope.length", len, 1e3)?;
                if arc > len * (1.0 + 1e-9) {
                    return Err(err(
                        "rope.path",
                        format!("is {arc:.4} m long, longer than the rope ({len} m)"),
                    ));
                }
            }
            for (name, e) in [("rope.start", &r.start), ("rope.end", &r.end)] {
                match e {
                    EndSpec::Free => {}
                    EndSpec::Puller(i) => {
                        if *i == 0 || *i > self.pullers.len() {
                            return Err(err(
                                name,
                                format!("there is no puller {i} (pullers are numbered from 1)"),
                            ));
                        }
                        held[i - 1] = true;
                    }
                    EndSpec::Box { index, at } => {
                        if *index == 0 || *index > self.boxes.len() {
                            return Err(err(
                                name,
                                format!("there is no box {index} (boxes are numbered from 1)"),
                            ));
                        }
                        for v in at {
                            finite_in(name, *v, -1e3, 1e3)?;
                        }
                    }
                }
            }
        }
        self.check_robots()?;
        if let Some(fa) = &self.faults {
            fa.validate()?;
        }
        if let Some(se) = &self.sensors {
            se.validate()?;
        }
        if let Some(k) = held.iter().position(|h| !h) {
            return Err(err(
                format!("puller.{}", k + 1),
                "is attached to nothing: no rope end names it",
            ));
        }
        Ok(Scenario { file: self })
    }

    fn check_robots(&self) -> Result<(), ScenarioError> {
        finite_in("control_rate_hz", self.control_rate_hz, 1.0, 1000.0)?;
        check_protocol("ratchet", &self.ratchet)?;
        check_protocol("floss", &self.floss)?;
        for v in self.bind.ben_park_m {
            finite_in("bind.ben_park_m", v, -100.0, 100.0)?;
        }
        match robots::plan::parse_plan(&self.plan) {
            Err(e) => return Err(err("plan", e)),
            Ok(steps)
                if steps.contains(&robots::plan::PlanStep::Bind)
                    && !self
                        .robots
                        .iter()
                        .any(|r| r.kind == robots::RobotKind::Pioneer) =>
            {
                return Err(err(
                    "plan",
                    "`bind` needs a Pioneer helper (Ben: `kind = \"pioneer\"`) among the robots",
                ))
            }
            Ok(_) => {}
        }
        for (k, r) in self.robots.iter().enumerate() {
            let f = |name: &str| format!("robot.{}.{name}", k + 1);
            if r.name.trim().is_empty() {
                return Err(err(f("name"), "must not be empty"));
            }
            if self.robots[..k].iter().any(|o| o.name == r.name) {
                return Err(err(
                    f("name"),
                    format!("`{}` is used by an earlier robot", r.name),
                ));
            }
            for v in r.pose {
                finite_in(&f("pose"), v, -1e4, 1e4)?;
            }
            finite_in(&f("battery"), r.battery, 0.0, 1.0)?;
            finite_in(&f("tie_deg"), r.tie_deg, -360.0, 360.0)?;
            if r.holds != HoldSpec::None {
                let Some(rope) = &self.rope else {
                    return Err(err(f("holds"), "there is no rope"));
                };
                let (spec, point) = match r.holds {
                    HoldSpec::Start => (&rope.start, rope.path[0]),
                    _ => (&rope.end, rope.path[rope.path.len() - 1]),
                };
                if *spec != EndSpec::Free {
                    return Err(err(
                        f("holds"),
                        "that rope end is already tied elsewhere (set it to \"free\")",
                    ));
                }
                if self.robots[..k].iter().any(|o| o.holds == r.holds) {
                    return Err(err(f("holds"), "an earlier robot holds that end"));
                }
                let rim = robots::RobotSpec::of(r.kind).rim_at(r.tie_deg.to_radians());
                let h = r.pose[2].to_radians();
                let want = [
                    r.pose[0] + rim.x * h.cos() - rim.y * h.sin(),
                    r.pose[1] + rim.x * h.sin() + rim.y * h.cos(),
                ];
                let d = ((point[0] - want[0]).powi(2) + (point[1] - want[1]).powi(2)).sqrt();
                if d > 0.01 {
                    return Err(err(
                        "rope.path",
                        format!(
                            "its {} point must be at robot {}'s tie point on its rim [{:.4}, {:.4}] (it is {d:.3} m away)",
                            if r.holds == HoldSpec::Start { "first" } else { "last" },
                            r.name,
                            want[0],
                            want[1]
                        ),
                    ));
                }
            }
        }
        self.check_robot_overlaps()
    }

    /// Robots may not start overlapping a box, a puller body or an earlier robot (the contact
    /// solve would fling them apart on the first step). Poses checked.
    fn check_robot_overlaps(&self) -> Result<(), ScenarioError> {
        let corners = self.box_corners();
        let outlines: Vec<Outline> = self.robots.iter().map(Outline::of_robot).collect();
        for (k, (r, o)) in self.robots.iter().zip(&outlines).enumerate() {
            let field = format!("robot.{}.pose", k + 1);
            let who = format!("robot {} ({}, {})", k + 1, r.name, kind_name(r.kind));
            for (j, box_corners) in corners.iter().enumerate() {
                let gap = o.gap(&Outline::Polygon(*box_corners));
                if gap < -1e-9 {
                    return Err(err(
                        field,
                        format!("{who} overlaps box {} by {:.4} m at the start", j + 1, -gap),
                    ));
                }
            }
            for (j, p) in self.pullers.iter().enumerate() {
                let Some(radius) = p.radius else { continue };
                let gap = o.gap(&Outline::Disk(geom::DVec2::from(p.position), radius));
                if gap < -1e-9 {
                    return Err(err(
                        field,
                        format!(
                            "{who} overlaps puller {}'s body by {:.4} m at the start",
                            j + 1,
                            -gap
                        ),
                    ));
                }
            }
            for (j, (q, oq)) in self.robots[..k].iter().zip(&outlines).enumerate() {
                let gap = o.gap(oq);
                if gap < -1e-9 {
                    return Err(err(
                        field,
                        format!(
                            "{who} overlaps robot {} ({}, {}) by {:.4} m at the start",
                            j + 1,
                            q.name,
                            kind_name(q.kind),
                            -gap
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Corners of every box at its start pose (sizes and poses checked).
    fn box_corners(&self) -> Vec<[geom::DVec2; 4]> {
        self.boxes
            .iter()
            .map(|b| {
                analysis::boxes::BoxDims::new(b.size[0], b.size[1])
                    .expect("sizes checked")
                    .corners(&geom::Pose::new(
                        b.pose[0],
                        b.pose[1],
                        b.pose[2].to_radians(),
                    ))
            })
            .collect()
    }

    /// Puller bodies may not start overlapping a box or an earlier puller body (the contact
    /// solve would fling them apart on the first step). Positions and radii checked.
    fn check_puller_overlaps(&self) -> Result<(), ScenarioError> {
        let corners = self.box_corners();
        for (k, p) in self.pullers.iter().enumerate() {
            let Some(r) = p.radius else { continue };
            let c = geom::DVec2::from(p.position);
            let field = format!("puller.{}.position", k + 1);
            for (j, box_corners) in corners.iter().enumerate() {
                let gap = disk_box_gap(c, r, box_corners);
                if gap < -1e-9 {
                    return Err(err(
                        field,
                        format!(
                            "puller {}'s body (radius {r} m) overlaps box {} by {:.4} m at the start",
                            k + 1,
                            j + 1,
                            -gap
                        ),
                    ));
                }
            }
            for (j, q) in self.pullers[..k].iter().enumerate() {
                let Some(rq) = q.radius else { continue };
                let gap = c.distance(geom::DVec2::from(q.position)) - r - rq;
                if gap < -1e-9 {
                    return Err(err(
                        field,
                        format!(
                            "puller {}'s body overlaps puller {}'s by {:.4} m at the start",
                            k + 1,
                            j + 1,
                            -gap
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn check_overlaps(&self) -> Result<(), ScenarioError> {
        let corners = self.box_corners();
        for i in 0..corners.len() {
            for j in i + 1..corners.len() {
                let gap = analysis::contact::sat_gap(&corners[i], &corners[j]);
                if gap < -1e-9 {
                    return Err(err(
                        format!("box.{}.pose", j + 1),
                        format!(
                            "box {} overlaps box {} by {:.4} m at the start",
                            j + 1,
                            i + 1,
                            -gap
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A body's outline at its start pose, for the overlap checks.
enum Outline {
    /// Centre and radius, m.
    Disk(geom::DVec2, f64),
    /// Corners in order, m.
    Polygon([geom::DVec2; 4]),
}

impl Outline {
    fn of_robot(r: &RobotSection) -> Self {
        let spec = robots::RobotSpec::of(r.kind);
        let c = geom::DVec2::new(r.pose[0], r.pose[1]);
        match r.kind {
            robots::RobotKind::B14 => Self::Disk(c, spec.radius_m),
            robots::RobotKind::Pioneer => Self::Polygon(
                analysis::boxes::BoxDims::new(spec.size_m[0], spec.size_m[1])
                    .expect("the Pioneer's outline is a valid rectangle")
                    .corners(&geom::Pose::new(c.x, c.y, r.pose[2].to_radians())),
            ),
        }
    }

    /// Signed gap between two outlines, m: negative when they overlap.
    fn gap(&self, other: &Outline) -> f64 {
        match (self, other) {
            (Self::Disk(a, ra), Self::Disk(b, rb)) => a.distance(*b) - ra - rb,
            (Self::Disk(c, r), Self::Polygon(p)) | (Self::Polygon(p), Self::Disk(c, r)) => {
                disk_box_gap(*c, *r, p)
            }
            (Self::Polygon(a), Self::Polygon(b)) => analysis::contact::sat_gap(a, b),
        }
    }
}

/// The kind's name as a scenario file spells it.
fn kind_name(kind: robots::RobotKind) -> &'static str {
    match kind {
        robots::RobotKind::B14 => "b14",
        robots::RobotKind::Pioneer => "pioneer",
    }
}

/// Signed gap between a disk (centre `c`, radius `r`, m) and a convex quadrilateral given by
/// its corners in order, m: negative when they overlap.
fn disk_box_gap(c: geom::DVec2, r: f64, corners: &[geom::DVec2; 4]) -> f64 {
    // Signed distance of the centre to the box: the largest of its signed distances to the
    // four edge lines when inside (negative), else the distance to the nearest edge point.
    let centroid = corners.iter().copied().sum::<geom::DVec2>() / 4.0;
    let mut inside = f64::NEG_INFINITY;
    let mut nearest = f64::INFINITY;
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        let e = b - a;
        // Outward normal, whichever way the corners turn.
        let mut n = geom::DVec2::new(e.y, -e.x).normalize();
        if n.dot(centroid - a) > 0.0 {
            n = -n;
        }
        inside = inside.max(n.dot(c - a));
        let t = ((c - a).dot(e) / e.length_squared()).clamp(0.0, 1.0);
        nearest = nearest.min(c.distance(a + e * t));
    }
    let d = if inside <= 0.0 { inside } else { nearest };
    d - r
}
