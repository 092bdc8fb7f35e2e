//! Analyze-Config (paper Figure 5), generalised to N boxes, exhaustive.
//!
//! Box 1 is centred at the origin, axis-aligned. Box k (k ≥ 2) takes each orientation
//! θ = j·Δθ < 180° and each position on the outer boundary of the union of the
//! configuration-space obstacles of boxes 1..k−1 for box k at θ, sampled by the rule of
//! `DESIGN.md` ([`geom::boundary`]). The value of an arrangement is the perimeter of the
//! convex hull of all corners.
//!
//! The innermost loop (the last box along its boundary) is allocation-free and incremental:
//! the hull of the other boxes is fixed, so only the two bridges to the moving box change
//! ([`bridge_hull`]). Work is split across orientations of box 2 (rayon) and merged in a
//! fixed order, so results do not depend on the thread count.
//!
//! Discrete local minima: an arrangement whose value is at most that of every neighbour. A
//! neighbour changes one loop variable by one step: the position index along its boundary
//! (cyclically), or the orientation index (cyclically over [0°, 180°)); when a box's
//! orientation or position changes, every later box keeps its orientation and moves to the
//! sample of its new boundary nearest to its old centre (projected onto the boundary).
//! Minima are reported distinct up to the symmetries of box 1 (its rotations and
//! reflections about its centre) and the relabelling of equal boxes.

pub mod bridge_hull;
mod minima;

use crate::boxes::{BoxDims, PoseReport};
use crate::contact::MinimumKind;
use bridge_hull::BridgeHull;
use geom::minkowski::minkowski_sum_into;
use geom::union::{outer_boundary_into, UnionScratch};
use geom::{ClosedBoundary, DVec2, GeomError, Pose};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

/// Most boxes an enumeration accepts (the count grows as (Δθ⁻¹·res⁻¹)^(N−1)).
pub const MAX_BOXES: usize = 6;

/// Most orientations per box (Δθ ≥ 0.005°): each is a boundary held in memory at once.
pub const MAX_ORIENTATIONS: usize = 36_000;

/// Most values of the last box's (θ, p) slice, which each worker thread holds at once
/// (8 bytes each: 200 MB).
pub const MAX_SLICE_VALUES: f64 = 2.5e7;

/// Why an enumeration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnumerateError {
    /// A parameter is out of range; `field` names it (`boxes`, `dtheta`, `res`, ...).
    #[error("{field}: {reason}")]
    Invalid {
        /// The parameter at fault.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The estimated work ([`Estimate::work`]) exceeds the allowed maximum.
    #[error(
        "estimated {estimate:.3e} arrangements and {boundaries:.3e} boundaries, work {work:.3e} \
         arrangement-equivalents, exceeds the limit of {limit:.3e}"
    )]
    TooMany {
        /// Estimated arrangement count.
        estimate: f64,
        /// Estimated union boundaries.
        boundaries: f64,
        /// Estimated work, arrangements plus weighted boundaries ([`Estimate::work`]).
        work: f64,
        /// The limit in force.
        limit: f64,
    },
    /// A geometric construction failed (a bug or an extreme input).
    #[error("geometry: {0}")]
    Geometry(#[from] GeomError),
}

/// What to enumerate.
#[derive(Debug, Clone)]
pub struct Spec {
    boxes: Vec<BoxDims>,
    /// Orientation step, radians.
    dtheta: f64,
    /// Position resolution along boundaries, metres.
    res: f64,
    orientations: Vec<f64>,
}

impl Spec {
    /// Validates: 2..=[`MAX_BOXES`] boxes, Δθ in (0, π] radians, `res` positive metres and
    /// not below 1e-6 of the largest box side.
    pub fn new(boxes: Vec<BoxDims>, dtheta: f64, res: f64) -> Result<Self, EnumerateError> {
        let invalid = |field, reason: String| EnumerateError::Invalid { field, reason };
        if boxes.len() < 2 || boxes.len() > MAX_BOXES {
            return Err(invalid(
                "boxes",
                format!("need 2 to {MAX_BOXES} boxes, got {}", boxes.len()),
            ));
        }
        if !dtheta.is_finite() || dtheta <= 0.0 || dtheta > PI {
            return Err(invalid(
                "dtheta",
                format!("must be in (0°, 180°], got {}°", dtheta.to_degrees()),
            ));
        }
        let largest = boxes
            .iter()
            .fold(0.0f64, |m, b| m.max(b.length).max(b.width));
        if !res.is_finite() || res <= 0.0 {
            return Err(invalid(
                "res",
                format!("must be a positive number of metres, got {res}"),
            ));
        }
        if res < 1e-6 * largest {
            return Err(invalid(
                "res",
                format!("{res} m is below 1e-6 of the largest box side ({largest} m)"),
            ));
        }
        // Counted before anything is allocated: a tiny step would ask for billions.
        let count = ((PI - 1e-12) / dtheta).ceil();
        if count > MAX_ORIENTATIONS as f64 {
            return Err(invalid(
                "dtheta",
                format!(
                    "{}° gives {count:.3e} orientations per box, more than {MAX_ORIENTATIONS} \
                     (a step of at least {:.4}°)",
                    dtheta.to_degrees(),
                    180.0 / MAX_ORIENTATIONS as f64
                ),
            ));
        }
        let orientations = (0..)
            .map(|j| j as f64 * dtheta)
            .take_while(|&t| t < PI - 1e-12)
            .collect();
        Ok(Self {
            boxes,
            dtheta,
            res,
            orientations,
        })
    }

    /// The boxes, box 1 first.
    pub fn boxes(&self) -> &[BoxDims] {
        &self.boxes
    }

    /// Orientation samples θ = j·Δθ < π (radians).
    pub fn orientations(&self) -> &[f64] {
        &self.orientations
    }

    /// Position resolution, metres.
    pub fn res(&self) -> f64 {
        self.res
    }

    /// Orientation step, radians.
    pub fn dtheta(&self) -> f64 {
        self.dtheta
    }
}

/// One discrete local minimum.
#[derive(Debug, Clone, Serialize)]
pub struct LocalMinimum {
    /// Hull perimeter, metres.
    pub perimeter: f64,
    /// Poses of all boxes, box 1 first.
    pub poses: Vec<PoseReport>,
    /// Flush or jammed, at the enumeration's resolution (edges within Δθ/2, gaps within res/2).
    pub kind: MinimumKind,
    /// The continuous descent ([`crate::settle`]) from this arrangement: where it ends. A
    /// discrete minimum that is an artefact of the sampling moves on to a lower perimeter.
    pub settled: SettledMinimum,
}

/// Where [`crate::settle::settle`] takes a discrete minimum.
#[derive(Debug, Clone, Serialize)]
pub struct SettledMinimum {
    /// Hull perimeter at the end of the descent, metres.
    pub perimeter: f64,
    /// Flush or jammed at the settle tolerance (1 mm, 2 mrad).
    pub kind: MinimumKind,
    /// Largest distance (m) any box centre moved.
    pub moved: f64,
}

/// The result of an enumeration.
#[derive(Debug, Clone, Serialize)]
pub struct Enumeration {
    /// Smallest hull perimeter found, metres.
    pub min_perimeter: f64,
    /// The arrangement with the smallest perimeter.
    pub argmin: Arrangement,
    /// Number of arrangements evaluated.
    pub arrangements: u64,
    /// The count estimated before starting ([`estimate_arrangements`], 256 descents).
    pub estimated_arrangements: f64,
    /// The union boundaries estimated before starting ([`Estimate::boundaries`]).
    pub estimated_boundaries: f64,
    /// The candidates estimated before starting ([`Estimate::candidates`]).
    pub estimated_candidates: f64,
    /// The work estimated before starting, arrangement-equivalents ([`Estimate::work`]):
    /// what `max_arrangements` limits.
    pub estimated_work: f64,
    /// Wall-clock time of the enumeration, seconds.
    pub seconds: f64,
    /// `arrangements / seconds`.
    pub arrangements_per_second: f64,
    /// Worker threads used.
    pub threads: usize,
    /// Distinct discrete local minima, best first (at most the requested number).
    pub local_minima: Vec<LocalMinimum>,
    /// True when more distinct minima exist than were requested.
    pub local_minima_truncated: bool,
    /// Candidates (minima within their (θ, p) slice of the last box) examined for minima.
    pub minima_candidates: usize,
}

/// An arrangement, as reported.
#[derive(Debug, Clone, Serialize)]
pub struct Arrangement {
    /// Poses of all boxes, box 1 first.
    pub poses: Vec<PoseReport>,
}

/// Per-thread buffers: reused across the whole enumeration, so the loops do not allocate once
/// they have grown.
#[derive(Default)]
struct Workspace {
    neg_moving: Vec<DVec2>,
    obstacles: Vec<Vec<DVec2>>,
    union: UnionScratch,
    union_out: Vec<DVec2>,
    /// One boundary per level (box index), for the levels above the last.
    boundaries: Vec<ClosedBoundary>,
    /// The last box's boundary for each of its orientations.
    last_boundaries: Vec<ClosedBoundary>,
    /// The last box's values, orientation by orientation, and where each orientation starts.
    values: Vec<f64>,
    offsets: Vec<usize>,
    corners: Vec<DVec2>,
    hull_order: Vec<usize>,
    hull_idx: Vec<usize>,
    hull: Vec<DVec2>,
    bridge: BridgeHull,
}

/// What one branch of the enumeration found.
#[derive(Default)]
struct Tally {
    count: u64,
    best: Option<(f64, Vec<u32>, Vec<Pose>)>,
    candidates: Vec<minima::Candidate>,
}

impl Tally {
    fn merge(&mut self, other: Tally) {
        self.count += other.count;
        if let Some(b) = other.best {
            if self.best.as_ref().is_none_or(|s| better(&b, s)) {
                self.best = Some(b);
            }
        }
        self.candidates.extend(other.candidates);
    }
}

/// Strict order on (value, index) so that ties resolve the same way on any thread count.
fn better(a: &(f64, Vec<u32>, Vec<Pose>), b: &(f64, Vec<u32>, Vec<Pose>)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// Writes the outer boundary of the union of the obstacles of `placed` boxes (with dims
/// `placed_dims`) for a box `moving` at heading `theta` into `out`.
fn boundary_for(
    ws: &mut Workspace,
    placed_dims: &[BoxDims],
    placed: &[Pose],
    moving: &BoxDims,
    theta: f64,
    out: &mut ClosedBoundary,
) -> Result<(), GeomError> {
    let neg = moving.corners(&Pose::new(0.0, 0.0, theta));
    ws.neg_moving.clear();
    ws.neg_moving.extend(neg.iter().map(|&v| -v));
    if ws.obstacles.len() < placed.len() {
        ws.obstacles.resize(placed.len(), Vec::new());
    }
    for (j, (d, p)) in placed_dims.iter().zip(placed).enumerate() {
        minkowski_sum_into(&d.corners(p), &ws.neg_moving, &mut ws.obstacles[j]);
    }
    if placed.len() == 1 {
        return out.set(&ws.obstacles[0]);
    }
    let polys: [&[DVec2]; MAX_BOXES] = std::array::from_fn(|j| {
        if j < placed.len() {
            ws.obstacles[j].as_slice()
        } else {
            &[][..]
        }
    });
    outer_boundary_into(&polys[..placed.len()], &mut ws.union, &mut ws.union_out)?;
    out.set(&ws.union_out)
}

/// The sample index nearest to the projection of `p` onto `b` (DESIGN.md sampling at `res`).
fn nearest_sample(b: &ClosedBoundary, res: f64, p: DVec2) -> usize {
    let n = b.sample_count(res);
    let (s, _) = b.project(p);
    ((s * n as f64 / b.length()).round() as usize) % n
}

/// The sample point with index `i` of `b` at resolution `res`.
fn sample_point(b: &ClosedBoundary, res: f64, i: usize) -> DVec2 {
    let n = b.sample_count(res);
    b.point_at(i as f64 * b.length() / n as f64)
}

struct Run<'a> {
    spec: &'a Spec,
}

impl Run<'_> {
    fn n(&self) -> usize {
        self.spec.boxes.len()
    }

    /// Enumerates every arrangement below the given prefix (boxes `..level` placed).
    fn descend(
        &self,
        level: usize,
        poses: &mut Vec<Pose>,
        idx: &mut Vec<u32>,
        ws: &mut Workspace,
        tally: &mut Tally,
    ) -> Result<(), GeomError> {
        if level == self.n() - 1 {
            return self.last_level(poses, idx, ws, tally);
        }
        for j in 0..self.spec.orientations.len() {
            self.place_orientation(level, j, poses, idx, ws, tally)?;
        }
        Ok(())
    }

    /// All positions of box `level` at orientation index `j`, and everything below.
    fn place_orientation(
        &self,
        level: usize,
        j: usize,
        poses: &mut Vec<Pose>,
        idx: &mut Vec<u32>,
        ws: &mut Workspace,
        tally: &mut Tally,
    ) -> Result<(), GeomError> {
        let spec = self.spec;
        let theta = spec.orientations[j];
        let mut boundary = std::mem::take(&mut ws.boundaries[level]);
        boundary_for(
            ws,
            &spec.boxes[..level],
            &poses[..level],
            &spec.boxes[level],
            theta,
            &mut boundary,
        )?;
        for (i, c) in boundary.samples(spec.res).enumerate() {
            poses.push(Pose {
                position: c,
                heading: theta,
            });
            idx.push(j as u32);
            idx.push(i as u32);
            self.descend(level + 1, poses, idx, ws, tally)?;
            idx.truncate(idx.len() - 2);
            poses.pop();
        }
        ws.boundaries[level] = boundary;
        Ok(())
    }

    /// The last box: every orientation and position, with the incremental hull, then the
    /// slice's local-minimum candidates.
    fn last_level(
        &self,
        poses: &[Pose],
        idx: &[u32],
        ws: &mut Workspace,
        tally: &mut Tally,
    ) -> Result<(), GeomError> {
        let spec = self.spec;
        let last = self.n() - 1;
        ws.corners.clear();
        for (d, p) in spec.boxes[..last].iter().zip(poses.iter()) {
            ws.corners.extend_from_slice(&d.corners(p));
        }
        geom::hull::convex_hull_indices_into(&ws.corners, &mut ws.hull_order, &mut ws.hull_idx);
        ws.hull.clear();
        ws.hull.extend(ws.hull_idx.iter().map(|&i| ws.corners[i]));
        let mut bridge = std::mem::take(&mut ws.bridge);
        bridge.set_fixed(&ws.hull);
        let n_theta = spec.orientations.len();
        if ws.last_boundaries.len() < n_theta {
            ws.last_boundaries
                .resize(n_theta, ClosedBoundary::default());
        }
        ws.values.clear();
        ws.offsets.clear();
        for j in 0..n_theta {
            let theta = spec.orientations[j];
            let mut boundary = std::mem::take(&mut ws.last_boundaries[j]);
            boundary_for(
                ws,
                &spec.boxes[..last],
                poses,
                &spec.boxes[last],
                theta,
                &mut boundary,
            )?;
            bridge.set_moving(&spec.boxes[last].corners(&Pose::new(0.0, 0.0, theta)));
            ws.offsets.push(ws.values.len());
            let (length, n) = (boundary.length(), boundary.sample_count(spec.res));
            for run in boundary.segment_runs(spec.res) {
                bridge.perimeters_on_segment(
                    run.start,
                    run.dir,
                    run.s0,
                    run.first,
                    run.end,
                    length,
                    n,
                    &mut ws.values,
                );
            }
            let row = &ws.values[ws.offsets[j]..];
            let (mut best_here, mut best_i) = (f64::INFINITY, 0);
            for (i, &v) in row.iter().enumerate() {
                if v < best_here {
                    best_here = v;
                    best_i = i;
                }
            }
            tally.count += (ws.values.len() - ws.offsets[j]) as u64;
            if tally.best.as_ref().is_none_or(|b| best_here < b.0) {
                let mut at = poses.to_vec();
                at.push(Pose {
                    position: sample_point(&boundary, spec.res, best_i),
                    heading: theta,
                });
                let mut id = idx.to_vec();
                id.extend([j as u32, best_i as u32]);
                tally.best = Some((best_here, id, at));
            }
            ws.last_boundaries[j] = boundary;
        }
        ws.offsets.push(ws.values.len());
        ws.bridge = bridge;
        minima::slice_candidates(spec, ws, idx, &mut tally.candidates);
        Ok(())
    }

    /// Rebuilds an arrangement from its loop indices, returning its poses, or None when an
    /// index is out of range.
    fn realize(&self, idx: &[u32], ws: &mut Workspace) -> Result<Option<Vec<Pose>>, GeomError> {
        let spec = self.spec;
        let mut poses = vec![Pose::default()];
        let mut b = ClosedBoundary::default();
        for level in 1..self.n() {
            let (j, i) = (
                idx[2 * (level - 1)] as usize,
                idx[2 * (level - 1) + 1] as usize,
            );
            let theta = spec.orientations[j];
            boundary_for(
                ws,
                &spec.boxes[..level],
                &poses,
                &spec.boxes[level],
                theta,
                &mut b,
            )?;
            if i >= b.sample_count(spec.res) {
                return Ok(None);
            }
            poses.push(Pose {
                position: sample_point(&b, spec.res, i),
                heading: theta,
            });
        }
        Ok(Some(poses))
    }
}

/// Estimates the number of arrangements by Knuth's tree-size estimator: random descents
/// through the loops, multiplying the branching factors (unbiased; `probes` descents).
pub fn estimate_arrangements(spec: &Spec, probes: usize, seed: u64) -> Result<f64, EnumerateError> {
    estimate(spec, probes, seed).map(|e| e.arrangements)
}

/// What [`estimate`] predicts of an enumeration, before it runs (in memory bounded by the
/// box count and one slice of the last box, itself checked against [`MAX_SLICE_VALUES`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// Arrangements evaluated (the leaves of the loops).
    pub arrangements: f64,
    /// Union boundaries built while enumerating: one per orientation of every box below
    /// each placed prefix.
    pub boundaries: f64,
    /// Candidates for a local minimum (minima within their slice of the last box), each
    /// checked against its neighbours by rebuilding boundaries.
    pub candidates: f64,
    /// Work in units of one arrangement ([`work`]): what `Options::max_arrangements` limits.
    pub work: f64,
    /// Largest (θ, p) slice of the last box met by the probes, values.
    pub largest_slice: f64,
}

/// Cost of one obstacle of a union boundary, in arrangements: with many boxes and coarse
/// steps the boundaries and the candidates' checks, not the arrangements, set the run time.
pub const BOUNDARY_COST: f64 = 150.0;

/// Boundaries rebuilt per candidate and per box after the first, on average, to check it
/// against its neighbours.
pub const CANDIDATE_BOUNDARIES: f64 = 4.0;

/// The work model of [`Estimate::work`], in arrangement-equivalents, for `n` boxes:
/// `arrangements + BOUNDARY_COST · (n − 1) · (boundaries + CANDIDATE_BOUNDARIES · (n − 1) ·
/// candidates)`. It predicts the wall time within a factor of about 3 from 3 to 5 boxes
/// (`estimated_work` against `seconds` in `cordon analyze enumerate --json`).
pub fn work(n: usize, arrangements: f64, boundaries: f64, candidates: f64) -> f64 {
    let k = n.saturating_sub(1) as f64;
    arrangements + BOUNDARY_COST * k * (boundaries + CANDIDATE_BOUNDARIES * k * candidates)
}

/// Knuth's estimator ([`estimate_arrangements`]) extended: `probes` random descents through
/// the loops above the last box, each ending with the last box's whole slice, evaluated as
/// the enumeration does (its arrangements and its candidates, exactly), every count weighted
/// by the product of the branching factors above it. Refuses a slice larger than
/// [`MAX_SLICE_VALUES`] before building it (the error names `res` or `dtheta`, the finer).
pub fn estimate(spec: &Spec, probes: usize, seed: u64) -> Result<Estimate, EnumerateError> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = spec.boxes.len();
    let mut ws = Workspace {
        boundaries: vec![ClosedBoundary::default(); n],
        ..Workspace::default()
    };
    let mut b = ClosedBoundary::default();
    let n_theta = spec.orientations.len();
    let run = Run { spec };
    let (mut arrangements, mut boundaries, mut candidates) = (0.0, 0.0, 0.0);
    let mut largest = 0.0f64;
    let idx = vec![0u32; 2 * n];
    // With two boxes every descent is the same one; with large slices, a few descents past
    // 2e7 evaluated values are enough (the estimate stays unbiased: each probe is).
    let probes = if n == 2 { 1 } else { probes.max(1) };
    let mut done = 0usize;
    let mut evaluated = 0u64;
    for _ in 0..probes {
        if done >= 16 && evaluated > 20_000_000 {
            break;
        }
        done += 1;
        let mut poses = vec![Pose::default()];
        let mut product = 1.0;
        for level in 1..n {
            // Every node at this level builds one boundary per orientation.
            boundaries += product * n_theta as f64;
            let theta = spec.orientations[rng.gen_range(0..n_theta)];
            boundary_for(
                &mut ws,
                &spec.boxes[..level],
                &poses,
                &spec.boxes[level],
                theta,
                &mut b,
            )?;
            let samples = b.sample_count(spec.res);
            if level == n - 1 {
                let slice = (n_theta * samples) as f64;
                largest = largest.max(slice);
                if slice > MAX_SLICE_VALUES {
                    return Err(EnumerateError::Invalid {
                        field: if samples > n_theta { "res" } else { "dtheta" },
                        reason: format!(
                            "the last box's slice would hold about {slice:.3e} values per \
                             thread ({n_theta} orientations × {samples} positions), more than \
                             {MAX_SLICE_VALUES:.1e}"
                        ),
                    });
                }
                let mut tally = Tally::default();
                run.last_level(&poses, &idx[..2 * (n - 2)], &mut ws, &mut tally)?;
                evaluated += tally.count;
                arrangements += product * tally.count as f64;
                candidates += product * tally.candidates.len() as f64;
                break;
            }
            product *= (n_theta * samples) as f64;
            let i = rng.gen_range(0..samples);
            poses.push(Pose {
                position: sample_point(&b, spec.res, i),
                heading: theta,
            });
        }
    }
    let p = done as f64;
    let (arrangements, boundaries, candidates) = (arrangements / p, boundaries / p, candidates / p);
    Ok(Estimate {
        arrangements,
        boundaries,
        candidates,
        work: work(n, arrangements, boundaries, candidates),
        largest_slice: largest,
    })
}

/// Options of [`enumerate`].
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Refuse when the estimated work ([`Estimate::work`], in arrangements) exceeds this.
    pub max_arrangements: f64,
    /// Report at most this many distinct local minima.
    pub max_minima: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            max_arrangements: 2e10,
            max_minima: 20,
        }
    }
}

/// Runs the exhaustive enumeration on the current rayon pool.
pub fn enumerate(spec: &Spec, options: Options) -> Result<Enumeration, EnumerateError> {
    let predicted = estimate(spec, 256, 1)?;
    if predicted.work > options.max_arrangements {
        return Err(EnumerateError::TooMany {
            estimate: predicted.arrangements,
            boundaries: predicted.boundaries,
            work: predicted.work,
            limit: options.max_arrangements,
        });
    }
    let estimate = predicted.arrangements;
    let started = std::time::Instant::now();
    let run = Run { spec };
    let n = spec.boxes.len();
    let new_workspace = || Workspace {
        boundaries: vec![ClosedBoundary::default(); n],
        ..Workspace::default()
    };
    let parts: Vec<Result<Tally, GeomError>> = if n == 2 {
        // Box 2 is already the last box: its whole (θ, p) slice is one piece of work.
        let mut tally = Tally::default();
        let result = run.descend(
            1,
            &mut vec![Pose::default()],
            &mut Vec::new(),
            &mut new_workspace(),
            &mut tally,
        );
        vec![result.map(|()| tally)]
    } else {
        (0..spec.orientations.len())
            .into_par_iter()
            .map_init(new_workspace, |ws, j| {
                let mut tally = Tally::default();
                let mut poses = vec![Pose::default()];
                let mut idx = Vec::with_capacity(2 * n);
                run.place_orientation(1, j, &mut poses, &mut idx, ws, &mut tally)?;
                Ok(tally)
            })
            .collect()
    };
    let mut tally = Tally::default();
    for part in parts {
        tally.merge(part?);
    }
    let seconds_enumerating = started.elapsed().as_secs_f64();
    let (min_perimeter, _, best_poses) = tally.best.clone().expect("at least one arrangement");
    let candidates = tally.candidates.len();
    let (local_minima, truncated) = minima::confirm(
        &run,
        std::mem::take(&mut tally.candidates),
        options.max_minima,
        &mut new_workspace(),
    )?;
    let seconds = started.elapsed().as_secs_f64();
    Ok(Enumeration {
        min_perimeter,
        argmin: Arrangement {
            poses: best_poses.iter().map(PoseReport::from).collect(),
        },
        arrangements: tally.count,
        estimated_arrangements: estimate,
        estimated_boundaries: predicted.boundaries,
        estimated_candidates: predicted.candidates,
        estimated_work: predicted.work,
        seconds,
        arrangements_per_second: tally.count as f64 / seconds_enumerating.max(1e-9),
        threads: rayon::current_num_threads(),
        local_minima,
        local_minima_truncated: truncated,
        minima_candidates: candidates,
    })
}
