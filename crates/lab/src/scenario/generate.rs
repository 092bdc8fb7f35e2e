//! Generated scenes: a group of boxes in general position at any heading and place, with
//! Bonnie, Clyde, Ben and the rope placed round it by the rule of the `paper` scene
//! (`docs/generated-scenes.md` states the distribution and the rule).
//!
//! [`generate`] is deterministic for its [`GenerateParams`] (its own ChaCha8 stream seeded
//! from `seed`) and returns the scenario's TOML text, which it has parsed and validated,
//! with a [`SceneSummary`] of what it drew.

use super::{err, load, Scenario, ScenarioError};
use analysis::boxes::{hull_perimeter, BoxDims};
use geom::{DVec2, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::fmt::Write as _;

/// The generator's parameters: what is drawn, from which ranges (uniformly, bounds
/// included). Every range is `(min, max)` with min ≤ max.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GenerateParams {
    /// Seed of the generator's own random stream (also the scenario's sensor-noise `seed`).
    pub seed: u64,
    /// Number of boxes, drawn uniformly from min..=max, each in 1..=8. Default 2..=5.
    pub boxes: (usize, usize),
    /// Each box's length and width (drawn independently), m, in [0.05, 2]. Default
    /// 0.2..0.6.
    pub side_m: (f64, f64),
    /// Each box's mass, kg, in (0, 1000]. Default 1.5..6.
    pub mass_kg: (f64, f64),
    /// Gap between a new box and the box it is placed beside, m, in [0, 0.5]. Default 0..0.1.
    pub gap_m: (f64, f64),
    /// Largest difference between two boxes' headings, degrees, in [0, 90]: each box's
    /// heading is the group's plus an offset drawn from [−spread/2, spread/2]. Default 25.
    pub spread_deg: f64,
    /// The group's heading, degrees, each bound in [−360, 720]. Default 0..360.
    pub heading_deg: (f64, f64),
    /// The group's centre, x and y drawn independently, m, each bound in [−1000, 1000].
    /// Default −5..5.
    pub centre_m: (f64, f64),
    /// The scenario's task plan. Default `bind`, `ratchet:3`, `floss:2`.
    pub plan: Vec<String>,
}

impl Default for GenerateParams {
    fn default() -> Self {
        Self {
            seed: 1,
            boxes: (2, 5),
            side_m: (0.2, 0.6),
            mass_kg: (1.5, 6.0),
            gap_m: (0.0, 0.1),
            spread_deg: 25.0,
            heading_deg: (0.0, 360.0),
            centre_m: (-5.0, 5.0),
            plan: vec!["bind".into(), "ratchet:3".into(), "floss:2".into()],
        }
    }
}

/// The rope's length beyond the group's hull perimeter, m: what the `paper` scene leaves
/// (its 5.5 m rope round a group of hull perimeter 2.8 m) for the two strands to the robots
/// and Clyde's circle.
pub const ROPE_BEYOND_HULL_M: f64 = 2.7;
/// Slack of the rope at the start (its length beyond the laid path), m, as in `paper`.
pub const ROPE_SLACK_M: f64 = 0.3;
/// The rope's line below the group's south edge (group frame), m, as in `paper`.
pub const ROPE_BELOW_M: f64 = 0.12;
/// Bonnie's centre below the group's south edge, m, as in `paper`.
pub const BONNIE_BELOW_M: f64 = 0.15;
/// Ben's centre west of the group's west edge and below its south edge, m, as in `paper`.
pub const BEN_OFFSET_M: (f64, f64) = (0.6, 1.2);
/// Rope segments per metre (`paper`: 140 for 5.5 m).
pub const SEGMENTS_PER_M: f64 = 140.0 / 5.5;
/// Tries to place one box before the generator gives up on the seed.
const PLACE_TRIES: usize = 500;

/// What a generated scene is: the draws, in a form for a trial's JSON line.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct SceneSummary {
    /// The generator's seed.
    pub seed: u64,
    /// FNV-1a 64-bit hash of the scenario's TOML text, hex: two scenes with the same hash
    /// are the same file.
    pub hash: String,
    /// Number of boxes.
    pub boxes: usize,
    /// Each box's [length, width], m, in file order.
    pub sizes_m: Vec<[f64; 2]>,
    /// Each box's mass, kg.
    pub masses_kg: Vec<f64>,
    /// Each box's heading relative to the group's, degrees.
    pub tilts_deg: Vec<f64>,
    /// Each box after the first: its gap to the box it was placed beside, m.
    pub gaps_m: Vec<f64>,
    /// The group's heading, degrees.
    pub heading_deg: f64,
    /// The centre of the group's bounding box (group frame), world [x, y], m.
    pub centre_m: [f64; 2],
    /// Perimeter of the convex hull of the boxes, m.
    pub hull_perimeter_m: f64,
    /// The rope's length, m.
    pub rope_length_m: f64,
}

/// A generated scene: its TOML text (parsed and validated), the scenario, and the summary.
#[derive(Debug, Clone)]
pub struct GeneratedScene {
    /// The scenario file's text.
    pub text: String,
    /// The scenario it validates to.
    pub scenario: Scenario,
    /// What was drawn.
    pub summary: SceneSummary,
}

fn check_range(field: &str, (lo, hi): (f64, f64), min: f64, max: f64) -> Result<(), ScenarioError> {
    for v in [lo, hi] {
        if !v.is_finite() || v < min || v > max {
            return Err(err(field, format!("{v} is outside [{min}, {max}]")));
        }
    }
    if lo > hi {
        return Err(err(
            field,
            format!("the minimum {lo} exceeds the maximum {hi}"),
        ));
    }
    Ok(())
}

impl GenerateParams {
    /// Checks every range; errors name the parameter as the CLI flag spells it without its
    /// dashes (`boxes`, `side-m`, `mass-kg`, `gap-m`, `spread-deg`, `heading-deg`,
    /// `centre-m`, `plan`).
    pub fn check(&self) -> Result<(), ScenarioError> {
        let (a, b) = self.boxes;
        if a == 0 || b > 8 || a > b {
            return Err(err(
                "boxes",
                format!("must be a range within 1..=8 with min ≤ max, got {a}..{b}"),
            ));
        }
        check_range("side-m", self.side_m, 0.05, 2.0)?;
        check_range("mass-kg", self.mass_kg, 1e-6, 1000.0)?;
        check_range("gap-m", self.gap_m, 0.0, 0.5)?;
        check_range("spread-deg", (self.spread_deg, self.spread_deg), 0.0, 90.0)?;
        check_range("heading-deg", self.heading_deg, -360.0, 720.0)?;
        check_range("centre-m", self.centre_m, -1000.0, 1000.0)?;
        robots::plan::parse_plan(&self.plan).map_err(|e| err("plan", e))?;
        Ok(())
    }
}

/// Draws a uniform value from `(lo, hi)` (exactly `lo` when they are equal), rounded to a
/// multiple of `step` and kept within the range, so that the file reads as it was drawn.
fn draw(rng: &mut ChaCha8Rng, (lo, hi): (f64, f64), step: f64) -> f64 {
    let v = if hi > lo { rng.gen_range(lo..=hi) } else { lo };
    let per = (1.0 / step).round();
    ((v * per).round() / per).clamp(lo, hi)
}

/// A box of the group in the group's frame.
struct Placed {
    dims: BoxDims,
    pose: Pose,
    mass: f64,
}

impl Placed {
    fn corners(&self) -> [DVec2; 4] {
        self.dims.corners(&self.pose)
    }
}

/// Places `dims` at heading `heading` (rad) beside `beside`, on the side `side` (0-3, in
/// `beside`'s frame: +x, +y, −x, −y), offset sideways by `lateral` (−1..1, of the sum of
/// their half-extents across), so that their gap is `gap` m (to 1e-9 m, never less).
/// `None` when the two start apart at zero distance along that side (no contact to back off).
fn place_beside(
    beside: &Placed,
    dims: BoxDims,
    heading: f64,
    side: usize,
    lateral: f64,
    gap: f64,
) -> Option<Pose> {
    let dir = beside.pose.heading + side as f64 * std::f64::consts::FRAC_PI_2;
    let (u, v) = (
        DVec2::from_angle(dir),
        DVec2::from_angle(dir + std::f64::consts::FRAC_PI_2),
    );
    let across = |d: &BoxDims, h: f64| {
        // Half-extent of a box at heading h along v.
        let (c, s) = (
            DVec2::from_angle(h),
            DVec2::from_angle(h + std::f64::consts::FRAC_PI_2),
        );
        0.5 * (d.length * c.dot(v).abs() + d.width * s.dot(v).abs())
    };
    let offset =
        lateral * 0.8 * (across(&beside.dims, beside.pose.heading) + across(&dims, heading));
    let origin = beside.pose.position + v * offset;
    let a = beside.corners();
    let gap_at = |t: f64| {
        let p = origin + u * t;
        geom::polygon::convex_gap(&a, &dims.corners(&Pose::new(p.x, p.y, heading)))
    };
    let (mut lo, mut hi) = (0.0, 10.0);
    if gap_at(lo) >= gap || gap_at(hi) < gap {
        return None;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if gap_at(mid) >= gap {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let p = origin + u * hi;
    Some(Pose::new(p.x, p.y, heading))
}

/// FNV-1a, 64 bits.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Generates a scene (see the module and `docs/generated-scenes.md`). Errors name a
/// parameter that is out of range ([`GenerateParams::check`]), or `seed` when no
/// arrangement was found for it (with boxes this small and gaps this narrow, not seen).
pub fn generate(p: &GenerateParams) -> Result<GeneratedScene, ScenarioError> {
    p.check()?;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let n = rng.gen_range(p.boxes.0..=p.boxes.1);
    let heading_deg = draw(&mut rng, p.heading_deg, 0.01);
    let centre = DVec2::new(
        draw(&mut rng, p.centre_m, 0.001),
        draw(&mut rng, p.centre_m, 0.001),
    );
    let half_spread = 0.5 * p.spread_deg;
    let mut placed: Vec<Placed> = Vec::with_capacity(n);
    let mut gaps = Vec::new();
    for k in 0..n {
        let dims = BoxDims::new(
            draw(&mut rng, p.side_m, 0.001),
            draw(&mut rng, p.side_m, 0.001),
        )
        .map_err(|e| err("side-m", e))?;
        let mass = draw(&mut rng, p.mass_kg, 0.01);
        let tilt = draw(&mut rng, (-half_spread, half_spread), 0.01).to_radians();
        if k == 0 {
            placed.push(Placed {
                dims,
                pose: Pose::new(0.0, 0.0, tilt),
                mass,
            });
            continue;
        }
        let mut found = None;
        for _ in 0..PLACE_TRIES {
            let j = rng.gen_range(0..k);
            let side = rng.gen_range(0..4usize);
            let lateral = rng.gen_range(-1.0..=1.0);
            let gap = draw(&mut rng, p.gap_m, 0.0005);
            let Some(pose) = place_beside(&placed[j], dims, tilt, side, lateral, gap) else {
                continue;
            };
            let corners = dims.corners(&pose);
            let clear = placed
                .iter()
                .enumerate()
                .all(|(i, q)| i == j || geom::polygon::convex_gap(&q.corners(), &corners) >= 0.0);
            if clear {
                found = Some((pose, gap));
                break;
            }
        }
        let Some((pose, gap)) = found else {
            return Err(err(
                "seed",
                format!("no place found for box {} in {PLACE_TRIES} tries", k + 1),
            ));
        };
        gaps.push(gap);
        placed.push(Placed { dims, pose, mass });
    }
    // The group's frame: its bounding box centred on the origin.
    let corners: Vec<DVec2> = placed.iter().flat_map(|b| b.corners()).collect();
    let (min, max) = corners.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), c| (lo.min(*c), hi.max(*c)),
    );
    let mid = 0.5 * (min + max);
    for b in &mut placed {
        b.pose.position -= mid;
    }
    let (min, max) = (min - mid, max - mid);
    let dims: Vec<BoxDims> = placed.iter().map(|b| b.dims).collect();
    let poses: Vec<Pose> = placed.iter().map(|b| b.pose).collect();
    let perimeter = hull_perimeter(&dims, &poses);
    let rope_length = perimeter + ROPE_BEYOND_HULL_M;
    let segments = (rope_length * SEGMENTS_PER_M).round() as usize;

    // The robots and the rope in the group frame (the `paper` rule).
    let r = robots::RobotSpec::b14().radius_m;
    let width = max.x - min.x;
    let rope_y = min.y - ROPE_BELOW_M;
    let laid = rope_length - ROPE_SLACK_M;
    let bonnie_tie = DVec2::new(min.x - 0.5 * (laid - width), min.y - BONNIE_BELOW_M);
    let bonnie = bonnie_tie - DVec2::new(r, 0.0);
    let via = [
        DVec2::new(min.x + 0.1, rope_y),
        DVec2::new(max.x - 0.1, rope_y),
    ];
    let used = bonnie_tie.distance(via[0]) + via[0].distance(via[1]);
    let clyde_tie = DVec2::new(via[1].x + (laid - used), rope_y);
    let clyde = clyde_tie + DVec2::new(r, 0.0);
    let ben = DVec2::new(min.x - BEN_OFFSET_M.0, min.y - BEN_OFFSET_M.1);

    // To the world.
    let phi = heading_deg.to_radians();
    let rot = DVec2::from_angle(phi);
    let world = |q: DVec2| centre + rot.rotate(q);
    let north_deg = heading_deg + 90.0;
    let fmt_pt = |q: DVec2| {
        let w = world(q);
        format!("[{}, {}]", w.x, w.y)
    };

    let mut t = String::new();
    let plan: Vec<String> = p.plan.iter().map(|s| format!("{s:?}")).collect();
    let _ = writeln!(
        t,
        "# Generated by `cordon scenarios generate --seed {}` (docs/generated-scenes.md):",
        p.seed
    );
    let _ = writeln!(
        t,
        "# boxes {}..{}, sides {}..{} m, masses {}..{} kg, gaps {}..{} m, spread {} deg,",
        p.boxes.0,
        p.boxes.1,
        p.side_m.0,
        p.side_m.1,
        p.mass_kg.0,
        p.mass_kg.1,
        p.gap_m.0,
        p.gap_m.1,
        p.spread_deg
    );
    let _ = writeln!(
        t,
        "# group heading {}..{} deg, centre {}..{} m. {n} boxes, hull perimeter {perimeter:.4} m,",
        p.heading_deg.0, p.heading_deg.1, p.centre_m.0, p.centre_m.1
    );
    let _ = writeln!(
        t,
        "# rope {rope_length:.4} m (hull + {ROPE_BEYOND_HULL_M} m); the robots placed as in `paper`."
    );
    let _ = writeln!(t, "name = \"generated-{}\"", p.seed);
    let _ = writeln!(t, "seed = {}", p.seed);
    let _ = writeln!(t, "control_rate_hz = 20.0");
    let _ = writeln!(t, "plan = [{}]", plan.join(", "));
    let _ = writeln!(t);
    let _ = writeln!(t, "[world]");
    let _ = writeln!(t, "substeps = 16");
    let _ = writeln!(t, "duration = 400.0");
    let _ = writeln!(t, "floor_static_friction = 0.5");
    let _ = writeln!(t, "floor_kinetic_friction = 0.4");
    for b in &placed {
        let c = world(b.pose.position);
        let _ = writeln!(t);
        let _ = writeln!(t, "[[box]]");
        let _ = writeln!(t, "size = [{}, {}]", b.dims.length, b.dims.width);
        let _ = writeln!(
            t,
            "pose = [{}, {}, {}]",
            c.x,
            c.y,
            heading_deg + b.pose.heading.to_degrees()
        );
        let _ = writeln!(t, "mass = {}", b.mass);
    }
    let _ = writeln!(t);
    let _ = writeln!(t, "[rope]");
    let _ = writeln!(t, "length = {rope_length}");
    let _ = writeln!(t, "segments = {segments}");
    let _ = writeln!(t, "friction = 0.3");
    let _ = writeln!(t, "floor_friction = 0.3");
    let _ = writeln!(
        t,
        "path = [{}, {}, {}, {}]",
        fmt_pt(bonnie_tie),
        fmt_pt(via[0]),
        fmt_pt(via[1]),
        fmt_pt(clyde_tie)
    );
    for (name, kind, at, tie) in [
        ("Bonnie", "b14", bonnie, Some(("start", -90.0))),
        ("Clyde", "b14", clyde, Some(("end", 90.0))),
        ("Ben", "pioneer", ben, None),
    ] {
        let w = world(at);
        let _ = writeln!(t);
        let _ = writeln!(t, "[[robot]]");
        let _ = writeln!(t, "name = \"{name}\"");
        let _ = writeln!(t, "kind = \"{kind}\"");
        let _ = writeln!(t, "pose = [{}, {}, {north_deg}]", w.x, w.y);
        if let Some((holds, deg)) = tie {
            let _ = writeln!(t, "holds = \"{holds}\"");
            let _ = writeln!(t, "tie_deg = {deg:.1}");
        }
    }
    let scenario = load(&t, &[]).map_err(|e| {
        err(
            "seed",
            format!("the generated scene does not validate (a bug): {e}"),
        )
    })?;
    let summary = SceneSummary {
        seed: p.seed,
        hash: format!("{:016x}", fnv1a(&t)),
        boxes: n,
        sizes_m: placed
            .iter()
            .map(|b| [b.dims.length, b.dims.width])
            .collect(),
        masses_kg: placed.iter().map(|b| b.mass).collect(),
        tilts_deg: placed.iter().map(|b| b.pose.heading.to_degrees()).collect(),
        gaps_m: gaps,
        heading_deg,
        centre_m: [centre.x, centre.y],
        hull_perimeter_m: perimeter,
        rope_length_m: rope_length,
    };
    Ok(GeneratedScene {
        text: t,
        scenario,
        summary,
    })
}
