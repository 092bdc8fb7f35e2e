//! Skills run on a rig, and their success in the world's own terms.
//!
//! - **Ratchet iteration**: succeeds when the group's centre advanced by at least
//!   [`RATCHET_MIN_ADVANCE_M`] along the intended direction (from the passive robot towards
//!   the active one) and every box is still inside the rope's loop at its end.
//! - **Floss stroke**: succeeds when the group turned by at least [`FLOSS_MIN_TURN_DEG`]
//!   during it, with the sign opposite to the previous stroke's (the first stroke: either).

use crate::rig::{Rig, RunEnd};
use control::bind::{
    BenBind, BenParams, BenState, BonnieBind, BonnieParams, BonnieState, ClydeBind, ClydeParams,
    ClydeState,
};
use control::floss::{FlossParams, Flosser};
use control::ratchet::{RatchetActive, RatchetParams, RatchetPassive};
use control::{Controller, Event, Tensioner};
use physics::{DVec2, StepError};
use serde::Serialize;

/// Least advance of the group's centre per ratchet iteration for success, m.
pub const RATCHET_MIN_ADVANCE_M: f64 = 0.05;
/// Least turn of the group per floss stroke for success, degrees.
pub const FLOSS_MIN_TURN_DEG: f64 = 2.0;

/// One task of a plan (a ratchet iteration, a floss stroke, a binding) and how it went.
#[derive(Debug, Clone, Serialize)]
pub struct TaskResult {
    /// `ratchet`, `floss`, `bind` or `stage`.
    pub skill: String,
    /// Whether it met its success definition.
    pub success: bool,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Wall time it took, s.
    pub wall_seconds: f64,
    /// Simulated seconds per wall second.
    pub real_time_factor: f64,
    /// The group's centre displacement [dx, dy], m.
    pub displacement_m: [f64; 2],
    /// The group's turn (mean of the boxes' heading changes), degrees.
    pub rotation_deg: f64,
    /// Whether every box was inside the rope's loop at the end (null: no loop).
    pub enclosed: Option<bool>,
    /// Events of the task.
    pub events: Vec<Event>,
}

struct Snap {
    wall: std::time::Instant,
    t: f64,
    c: DVec2,
    a: f64,
    ev: usize,
}

fn snap(rig: &Rig) -> Snap {
    let (c, a) = rig.group_pose();
    Snap {
        wall: std::time::Instant::now(),
        t: rig.world.time(),
        c,
        a,
        ev: rig.log.events.len(),
    }
}

fn result(
    rig: &Rig,
    skill: &str,
    from: &Snap,
    success: impl Fn(DVec2, f64, Option<bool>) -> bool,
) -> TaskResult {
    let to = snap(rig);
    let d = to.c - from.c;
    let rot = (to.a - from.a).to_degrees();
    let enclosed = rig.loop_encloses_boxes();
    let wall = from.wall.elapsed().as_secs_f64();
    TaskResult {
        wall_seconds: wall,
        real_time_factor: if wall > 0.0 {
            (to.t - from.t) / wall
        } else {
            0.0
        },
        skill: skill.to_string(),
        success: success(d, rot, enclosed),
        duration_s: to.t - from.t,
        displacement_m: [d.x, d.y],
        rotation_deg: rot,
        enclosed,
        events: rig.log.events[from.ev..].to_vec(),
    }
}

/// Staging: both ends' robots back away at 0.1 m/s with `power` until the rope is taut and
/// holds them (at most `max_s` s). Not a skill of the paper; it sets up "the rope at
/// moderately high tension".
pub fn stage_tension(
    rig: &mut Rig,
    robots: [usize; 2],
    power: f64,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<TaskResult, StepError> {
    let from = snap(rig);
    let mut a = Tensioner::new(0.1, power, 3.0);
    let mut b = Tensioner::new(0.1, power, 3.0);
    let mut slots: Vec<Option<&mut dyn Controller>> = (0..rig.robots.len()).map(|_| None).collect();
    slots[robots[0]] = Some(&mut a);
    slots[robots[1]] = Some(&mut b);
    let end = rig.run(&mut slots, max_s, frame)?;
    Ok(result(rig, "stage", &from, |_, _, enc| {
        end == RunEnd::Done && enc == Some(true)
    }))
}

/// Ratchets the group towards `active` (robot index) with `passive` on the far side, for
/// `p.iterations` iterations; one [`TaskResult`] per iteration (an iteration ends when the
/// active robot finishes digging in). `max_s` bounds the whole run, s.
pub fn ratchet(
    rig: &mut Rig,
    active: usize,
    passive: usize,
    p: RatchetParams,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<Vec<TaskResult>, StepError> {
    let s = rig.world.state();
    let dir = (s.body_position[rig.robots[active].body]
        - s.body_position[rig.robots[passive].body])
        .normalize_or_zero();
    let mut a = RatchetActive::new(p);
    let mut b = RatchetPassive::new(p);
    let mut out = Vec::new();
    let t_end = rig.world.time() + max_s;
    let mut from = snap(rig);
    while out.len() < p.iterations && rig.world.time() < t_end {
        let done_before = a.iterations_done();
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        let mut watch = IterationWatch {
            inner: &mut a,
            stop_after: done_before + 1,
        };
        slots[active] = Some(&mut watch);
        let mut follow = Follower { inner: &mut b };
        slots[passive] = Some(&mut follow);
        let end = rig.run(&mut slots, t_end - rig.world.time(), frame)?;
        drop(slots);
        let timed_out = end == RunEnd::TimedOut && a.iterations_done() == done_before;
        out.push(result(rig, "ratchet", &from, |d, _, enc| {
            !timed_out && d.dot(dir) >= RATCHET_MIN_ADVANCE_M && enc == Some(true)
        }));
        from = snap(rig);
        if timed_out {
            break;
        }
    }
    Ok(out)
}

/// Wraps a controller so that it never keeps [`Rig::run`] going on its own account.
struct Follower<'a> {
    inner: &'a mut dyn Controller,
}

impl Controller for Follower<'_> {
    fn step(
        &mut self,
        obs: &control::Observation,
        ev: &mut control::EventSink<'_>,
    ) -> control::Command {
        self.inner.step(obs, ev)
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        true
    }
}

/// Wraps the active ratchet robot so that [`Rig::run`] returns after each iteration.
struct IterationWatch<'a> {
    inner: &'a mut RatchetActive,
    stop_after: usize,
}

impl Controller for IterationWatch<'_> {
    fn step(
        &mut self,
        obs: &control::Observation,
        ev: &mut control::EventSink<'_>,
    ) -> control::Command {
        self.inner.step(obs, ev)
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        self.inner.iterations_done() >= self.stop_after
    }
}

/// Flosses the group: `first_active` pulls first, `first_passive` tugs to start it; one
/// [`TaskResult`] per stroke (a stroke ends when its active robot notices the stop signal).
pub fn floss(
    rig: &mut Rig,
    first_active: usize,
    first_passive: usize,
    p: FlossParams,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<Vec<TaskResult>, StepError> {
    let mut a = Flosser::new(p, true);
    let mut b = Flosser::new(p, false);
    let mut out: Vec<TaskResult> = Vec::new();
    let t_end = rig.world.time() + max_s;
    let mut from = snap(rig);
    let mut prev_sign = 0.0;
    for stroke in 0..p.strokes {
        // The stroke's active robot counts it when it notices the stop signal.
        let (act, pas) = if stroke % 2 == 0 {
            (first_active, first_passive)
        } else {
            (first_passive, first_active)
        };
        let _ = pas;
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        let (fa, fb): (&mut Flosser, &mut Flosser) = (&mut a, &mut b);
        let (watch_a, watch_b) = if act == first_active {
            (Some(stroke / 2 + 1), None)
        } else {
            (None, Some(stroke / 2 + 1))
        };
        let mut wa = StrokeWatch {
            inner: fa,
            noticed_target: watch_a,
        };
        let mut wb = StrokeWatch {
            inner: fb,
            noticed_target: watch_b,
        };
        slots[first_active] = Some(&mut wa);
        slots[first_passive] = Some(&mut wb);
        let end = rig.run(&mut slots, (t_end - rig.world.time()).max(0.0), frame)?;
        drop(slots);
        let timed_out = end == RunEnd::TimedOut;
        let ps = prev_sign;
        let r = result(rig, "floss", &from, |_, rot, _| {
            !timed_out && rot.abs() >= FLOSS_MIN_TURN_DEG && rot.signum() != ps
        });
        prev_sign = r.rotation_deg.signum();
        out.push(r);
        from = snap(rig);
        if timed_out {
            break;
        }
    }
    // Let the last passive finish digging in.
    let mut slots: Vec<Option<&mut dyn Controller>> = (0..rig.robots.len()).map(|_| None).collect();
    slots[first_active] = Some(&mut a);
    slots[first_passive] = Some(&mut b);
    rig.run(&mut slots, 5.0, frame)?;
    Ok(out)
}

/// Wraps a flosser so that [`Rig::run`] returns when it has noticed its `noticed_target`-th
/// stop signal (`None`: never on its own account).
struct StrokeWatch<'a> {
    inner: &'a mut Flosser,
    noticed_target: Option<usize>,
}

impl Controller for StrokeWatch<'_> {
    fn step(
        &mut self,
        obs: &control::Observation,
        ev: &mut control::EventSink<'_>,
    ) -> control::Command {
        self.inner.step(obs, ev)
    }
    fn state_name(&self) -> &'static str {
        self.inner.state_name()
    }
    fn done(&self) -> bool {
        match self.noticed_target {
            Some(k) => self.inner.signals_noticed() >= k,
            None => true,
        }
    }
}

/// Numbers of binding: each robot's, and when Bonnie and Ben wake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BindParams {
    /// Clyde's.
    pub clyde: ClydeParams,
    /// Bonnie's.
    pub bonnie: BonnieParams,
    /// Ben's (the approach point and heading are filled in when he wakes).
    pub ben: BenParams,
    /// When Bonnie and Ben wake, s after binding starts (the paper's timing delay: Clyde's
    /// calibration and first arc are over by then).
    pub wake_s: f64,
    /// How far from the corner, along the diagonal, Ben's front stops before creeping, m.
    pub approach_m: f64,
}

impl Default for BindParams {
    fn default() -> Self {
        Self {
            clyde: ClydeParams::default(),
            bonnie: BonnieParams::default(),
            ben: BenParams::default(),
            wake_s: 120.0,
            approach_m: 0.3,
        }
    }
}

/// The corner Ben goes for, "the corner of the box nearest to both the rope and to
/// Bonnie": walking the rope from Bonnie's end (the rope's start), the first node within
/// `CORNER_TOUCH_M` of a box corner names it. Returns the corner and the unit diagonal of
/// its box pointing out through it; `None` when the rope touches no corner.
pub fn ben_corner(rig: &Rig) -> Option<(DVec2, DVec2)> {
    const CORNER_TOUCH_M: f64 = 0.05;
    let rope = rig.rope?;
    let s = rig.world.state();
    let corners: Vec<(DVec2, DVec2)> = rig
        .boxes
        .iter()
        .flat_map(|&b| {
            let centre = s.body_position[b];
            crate::metrics::body_corners(&rig.world, b)
                .into_iter()
                .map(move |c| (c, (c - centre).normalize_or_zero()))
        })
        .collect();
    rig.world.rope_nodes(rope).iter().find_map(|n| {
        corners
            .iter()
            .filter(|(c, _)| c.distance(*n) < CORNER_TOUCH_M)
            .min_by(|a, b| a.0.distance(*n).total_cmp(&b.0.distance(*n)))
            .copied()
    })
}

/// Binding (paper Figure 1) with robots `bonnie`, `clyde`, `ben` (rig indices). Clyde
/// starts alone; at `p.wake_s` Bonnie and Ben wake (the paper's timing delay), Ben given
/// the approach point of [`ben_corner`] in his own odometry frame (the perception the
/// paper does not detail). Succeeds when the rope crosses itself and the loop so formed
/// encloses every box, every robot's part finished, within `max_s` s.
pub fn bind(
    rig: &mut Rig,
    [bonnie, clyde, ben]: [usize; 3],
    p: BindParams,
    max_s: f64,
    frame: &mut dyn FnMut(&Rig),
) -> Result<TaskResult, StepError> {
    let from = snap(rig);
    let t_end = rig.world.time() + max_s;
    let mut c = ClydeBind::new(p.clyde);
    {
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        slots[clyde] = Some(&mut c);
        rig.run(&mut slots, p.wake_s.min(max_s), frame)?;
    }
    let target = ben_corner(rig).map(|(corner, diag)| {
        let r = &rig.robots[ben];
        let s = rig.world.state();
        let front = r.spec.half_length() + p.approach_m;
        let world_point = corner + diag * front;
        let world_heading = (-diag).to_angle();
        // World → odometry: the transform that takes his true pose now to his odometry now.
        let odo = r.sensors.odometry();
        let (x, a) = (s.body_position[r.body], s.body_angle[r.body]);
        let q = (world_point - x).rotate(DVec2::from_angle(odo.heading - a));
        (
            [odo.x + q.x, odo.y + q.y],
            odo.heading + (world_heading - a),
        )
    });
    let mut ok = target.is_some();
    if let Some((approach, heading)) = target {
        rig.log
            .sink(&rig.robots[ben].name, rig.world.time())
            .emit("found the corner nearest the rope and Bonnie");
        let mut bo = BonnieBind::new(p.bonnie);
        let mut be = BenBind::new(BenParams {
            approach,
            heading,
            ..p.ben
        });
        let mut slots: Vec<Option<&mut dyn Controller>> =
            (0..rig.robots.len()).map(|_| None).collect();
        slots[clyde] = Some(&mut c);
        slots[bonnie] = Some(&mut bo);
        slots[ben] = Some(&mut be);
        let end = rig.run(&mut slots, (t_end - rig.world.time()).max(0.0), frame)?;
        drop(slots);
        ok = end == RunEnd::Done
            && c.state() == ClydeState::Done
            && be.state() == BenState::Done
            && bo.state() == BonnieState::Done;
    }
    Ok(result(rig, "bind", &from, |_, _, enc| {
        ok && enc == Some(true)
    }))
}
