//! Local minima of the two-box perimeter s(p, θ) on the closed chart p ∈ [0, 1],
//! θ ∈ [0, π/2], and a sweep over random box dimensions.
//!
//! Method: a grid scan (default 201 × 181) marks every grid point no higher than its
//! neighbours; each is refined by a bounded descent (projected gradient steps using the
//! class's closed-form gradient, then an eight-direction pattern search whose mesh is halved
//! down to [`MinimaOptions::mesh_tolerance`], then a Newton polish on the closed-form
//! gradient), checked to be a local minimum on the closed rectangle, and de-duplicated. The
//! four edges of the chart are also scanned in one dimension (2001 points each) for minima
//! certified by a positive inward derivative, whose basins can be narrower than the grid. Each minimum is then classified by its contact and tested
//! by [`rigid_check`], since a minimum on the chart's edge may be an artefact of the chart
//! (see [`super::rigid`]).

use super::census::draw_dims;
use super::classes::{ArrangementClass, Gradient, PaperClass};
use super::params::{HullScratch, TwoBoxDims, TwoBoxError};
use super::rigid::{rigid_check, RigidOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// Angle within which θ counts as 0 or π/2 (an edge-edge contact), radians.
pub const THETA_EDGE_TOL: f64 = 1e-6;
/// Distance within which p counts as 0 or 1 (a vertex-vertex contact), units of l1.
pub const P_EDGE_TOL: f64 = 1e-9;

/// Grid and convergence settings of [`find_minima`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MinimaOptions {
    /// Grid points along p ∈ [0, 1] (at least 3; smaller values are raised to 3).
    pub grid_p: usize,
    /// Grid points along θ ∈ [0, π/2] (at least 3; smaller values are raised to 3).
    pub grid_theta: usize,
    /// The refinement stops when the pattern-search mesh is below this (units of l1 for p,
    /// radians for θ).
    pub mesh_tolerance: f64,
    /// Settings of the rigid-perturbation test run on each minimum.
    pub rigid: RigidOptions,
}

impl Default for MinimaOptions {
    /// A 201 × 181 grid (0.005 in p, 0.5° in θ), mesh tolerance 1e-10, default rigid test.
    fn default() -> Self {
        Self {
            grid_p: 201,
            grid_theta: 181,
            mesh_tolerance: 1e-10,
            rigid: RigidOptions::default(),
        }
    }
}

/// The kind of contact between the boxes at a minimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum ContactKind {
    /// θ ∈ {0, π/2} (within [`THETA_EDGE_TOL`]) and the boxes share a segment of positive
    /// length: flush.
    #[serde(rename = "edge-edge")]
    EdgeEdge,
    /// θ strictly between 0 and π/2 and p ∈ (0, 1): B's corner b1 inside A's edge.
    #[serde(rename = "vertex-edge")]
    VertexEdge,
    /// p ∈ {0, 1} (within [`P_EDGE_TOL`]): b1 coincides with A's corner a3 or a2 and the
    /// boxes share only that point (at any θ, including θ = 0 at p = 0 and θ = π/2 at
    /// p = 1, where the edges are collinear but do not overlap).
    #[serde(rename = "vertex-vertex")]
    VertexVertex,
}

impl ContactKind {
    /// `"edge-edge"`, `"vertex-edge"` or `"vertex-vertex"`.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactKind::EdgeEdge => "edge-edge",
            ContactKind::VertexEdge => "vertex-edge",
            ContactKind::VertexVertex => "vertex-vertex",
        }
    }
}

/// One local minimum of s(p, θ) on the closed chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalMinimum {
    /// p, units of l1.
    pub p: f64,
    /// θ, radians.
    pub theta: f64,
    /// θ, degrees.
    pub theta_deg: f64,
    /// The hull perimeter there, units of l1.
    pub perimeter: f64,
    /// The contact between the boxes.
    pub contact: ContactKind,
    /// Length of the shared contact segment, units of l1 (0 for a vertex contact).
    pub overlap: f64,
    /// True when the minimum lies on the chart's edge (p ∈ {0, 1} or θ ∈ {0, π/2}): there the
    /// contact continues outside the chart, so being a minimum of s(p, θ) does not by itself
    /// make it a minimum of the two-box potential; see `rigid_minimum`.
    pub chart_edge: bool,
    /// True when the arrangement passes [`rigid_check`]: no nearby non-overlapping placement
    /// of box B (rotations about the contact and translations, pushed back into contact)
    /// has a lower perimeter. This is the honest answer to "is this a two-box minimum?".
    pub rigid_minimum: bool,
    /// The most negative perimeter change found by the rigid test, units of l1.
    pub rigid_worst_change: f64,
    /// The arrangement class at the minimum.
    pub hull: ArrangementClass,
    /// Its paper label, if any.
    pub paper_label: Option<PaperClass>,
    /// The class's closed-form gradient there (∂s/∂p, ∂s/∂θ per radian); non-zero only on
    /// the chart's edge, where it points out of the chart.
    pub gradient: Gradient,
}

/// The perimeter on the chart, with reusable buffers.
struct Objective {
    dims: TwoBoxDims,
    scratch: HullScratch,
    names: Vec<super::Name>,
}

impl Objective {
    fn new(dims: TwoBoxDims) -> Self {
        Self {
            dims,
            scratch: HullScratch::default(),
            names: Vec::with_capacity(8),
        }
    }

    fn value(&mut self, p: f64, theta: f64) -> f64 {
        self.dims.vertices(p, theta).hull_with(&mut self.scratch)
    }

    fn class(&mut self, p: f64, theta: f64) -> ArrangementClass {
        self.dims.vertices(p, theta).hull_with(&mut self.scratch);
        self.names.clear();
        self.names.extend(self.scratch.names());
        ArrangementClass::canonical(&self.names)
    }

    fn gradient(&mut self, p: f64, theta: f64) -> Gradient {
        self.class(p, theta)
            .closed_form(self.dims)
            .gradient(p, theta)
    }
}

fn clamp(p: f64, theta: f64) -> (f64, f64) {
    (p.clamp(0.0, 1.0), theta.clamp(0.0, FRAC_PI_2))
}

/// Bounded descent from (p, θ): projected gradient steps, then an eight-direction pattern
/// search with mesh halving, until the mesh is below `tol`.
fn refine(obj: &mut Objective, start: (f64, f64), h0: f64, tol: f64) -> (f64, f64, f64) {
    let (mut p, mut t) = start;
    let mut f = obj.value(p, t);
    let mut h = h0;
    let dirs: [(f64, f64); 8] = [
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ),
        (
            -std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ),
        (
            std::f64::consts::FRAC_1_SQRT_2,
            -std::f64::consts::FRAC_1_SQRT_2,
        ),
        (
            -std::f64::consts::FRAC_1_SQRT_2,
            -std::f64::consts::FRAC_1_SQRT_2,
        ),
    ];
    for _ in 0..20_000 {
        if h < tol {
            break;
        }
        let mut improved = false;
        // Projected gradient step with backtracking, step length up to 4·mesh.
        let mut g = obj.gradient(p, t);
        if (p <= 0.0 && g.p > 0.0) || (p >= 1.0 && g.p < 0.0) {
            g.p = 0.0;
        }
        if (t <= 0.0 && g.theta > 0.0) || (t >= FRAC_PI_2 && g.theta < 0.0) {
            g.theta = 0.0;
        }
        let gn = g.norm();
        if gn > 0.0 {
            let mut step = 4.0 * h / gn;
            for _ in 0..8 {
                let (np, nt) = clamp(p - step * g.p, t - step * g.theta);
                let nf = obj.value(np, nt);
                if nf < f {
                    (p, t, f) = (np, nt, nf);
                    improved = true;
                    break;
                }
                step *= 0.5;
            }
        }
        // Pattern poll.
        for (dp, dt) in dirs {
            let (np, nt) = clamp(p + h * dp, t + h * dt);
            if np == p && nt == t {
                continue;
            }
            let nf = obj.value(np, nt);
            if nf < f {
                (p, t, f) = (np, nt, nf);
                improved = true;
                break;
            }
        }
        if improved {
            h = (h * 2.0).min(h0);
        } else {
            h *= 0.5;
        }
    }
    (p, t, f)
}

/// Newton polish of the free coordinates (those not held at a bound by an outward
/// gradient) on the closed-form gradient, with a finite-difference Hessian. Pattern search
/// alone stalls at ~1e-8 near a smooth minimum, where perimeter differences fall below the
/// rounding of the perimeter; the gradient has no such floor. A step is kept only if the
/// gradient shrinks and the perimeter does not rise beyond rounding.
fn polish(obj: &mut Objective, start: (f64, f64, f64)) -> (f64, f64, f64) {
    let (mut p, mut t, mut f) = start;
    let h = 1e-6;
    for _ in 0..20 {
        let g = obj.gradient(p, t);
        let free_p = !((p <= 0.0 && g.p >= 0.0) || (p >= 1.0 && g.p <= 0.0));
        let free_t = !((t <= 0.0 && g.theta >= 0.0) || (t >= FRAC_PI_2 && g.theta <= 0.0));
        if !free_p && !free_t {
            break;
        }
        // Central differences of the gradient (one-sided next to a bound).
        let diff = |obj: &mut Objective, dp: f64, dt: f64| -> (f64, f64) {
            let (p1, t1) = clamp(p + dp, t + dt);
            let (p0, t0) = clamp(p - dp, t - dt);
            let (g1, g0) = (obj.gradient(p1, t1), obj.gradient(p0, t0));
            let span = (p1 - p0) + (t1 - t0);
            ((g1.p - g0.p) / span, (g1.theta - g0.theta) / span)
        };
        let (step_p, step_t) = if free_p && free_t {
            let (hpp, htp) = diff(obj, h, 0.0);
            let (hpt, htt) = diff(obj, 0.0, h);
            let hpt = 0.5 * (hpt + htp);
            let det = hpp * htt - hpt * hpt;
            if !(hpp > 0.0 && det > 0.0) {
                break;
            }
            (
                -(htt * g.p - hpt * g.theta) / det,
                -(hpp * g.theta - hpt * g.p) / det,
            )
        } else if free_p {
            let (hpp, _) = diff(obj, h, 0.0);
            if hpp <= 0.0 {
                break;
            }
            (-g.p / hpp, 0.0)
        } else {
            let (_, htt) = diff(obj, 0.0, h);
            if htt <= 0.0 {
                break;
            }
            (0.0, -g.theta / htt)
        };
        let (np, nt) = clamp(p + step_p, t + step_t);
        let nf = obj.value(np, nt);
        let ng = obj.gradient(np, nt);
        let norm = |g: Gradient| {
            (if free_p { g.p * g.p } else { 0.0 }) + (if free_t { g.theta * g.theta } else { 0.0 })
        };
        if nf > f + 1e-14 * f.max(1.0) || norm(ng) >= norm(g) {
            break;
        }
        (p, t, f) = (np, nt, nf.min(f));
        if step_p.abs().max(step_t.abs()) < 1e-14 {
            break;
        }
    }
    (p, t, obj.value(p, t).min(f))
}

/// A lower point within a small radius of (p, θ), if any (the refined point was not a local
/// minimum on the closed rectangle).
fn lower_neighbour(obj: &mut Objective, p: f64, t: f64, f: f64) -> Option<(f64, f64, f64)> {
    let tol = 1e-13 * f.max(1.0);
    let mut best: Option<(f64, f64, f64)> = None;
    for r in [1e-8, 1e-6] {
        for k in 0..16 {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            let (np, nt) = clamp(p + r * a.cos(), t + r * a.sin());
            let nf = obj.value(np, nt);
            if nf < f - tol && best.is_none_or(|b| nf < b.2) {
                best = Some((np, nt, nf));
            }
        }
    }
    best
}

/// Points along each chart edge for [`edge_minima`].
const EDGE_SAMPLES: usize = 2001;

/// Minima on the four edges of the chart, found in one dimension and certified to first
/// order: a local minimum along the edge (the closed-form derivative along the edge changes
/// sign there, located by bisection) whose inward derivative is strictly positive. Such a
/// minimum can have a basin far narrower than the grid (a tall thin box standing on A: the
/// inward slope is tiny and the perimeter falls after a micro-radian of tilt), so the 2-D
/// grid alone would miss it.
fn edge_minima(obj: &mut Objective) -> Vec<(f64, f64, f64)> {
    let n = EDGE_SAMPLES;
    let mut out = Vec::new();
    // (the edge varies p, the fixed coordinate's value)
    for (vary_p, fixed) in [(true, 0.0), (true, FRAC_PI_2), (false, 0.0), (false, 1.0)] {
        let hi = if vary_p { 1.0 } else { FRAC_PI_2 };
        let at = |k: usize| {
            if k == n - 1 {
                hi
            } else {
                hi * k as f64 / (n - 1) as f64
            }
        };
        let point = |x: f64| if vary_p { (x, fixed) } else { (fixed, x) };
        let along = |obj: &mut Objective, x: f64| {
            let (p, t) = point(x);
            let g = obj.gradient(p, t);
            if vary_p {
                g.p
            } else {
                g.theta
            }
        };
        let vals: Vec<f64> = (0..n)
            .map(|k| {
                let (p, t) = point(at(k));
                obj.value(p, t)
            })
            .collect();
        for k in 0..n {
            let left_ok = k == 0 || vals[k - 1] >= vals[k];
            let right_ok = k == n - 1 || vals[k + 1] >= vals[k];
            if !(left_ok && right_ok) {
                continue;
            }
            let x = if k == 0 || k == n - 1 {
                at(k)
            } else {
                let (mut a, mut b) = (at(k - 1), at(k + 1));
                if along(obj, a) < 0.0 && along(obj, b) > 0.0 {
                    for _ in 0..60 {
                        let m = 0.5 * (a + b);
                        if along(obj, m) < 0.0 {
                            a = m;
                        } else {
                            b = m;
                        }
                    }
                    let (pa, ta) = point(a);
                    let (pb, tb) = point(b);
                    if obj.value(pa, ta) <= obj.value(pb, tb) {
                        a
                    } else {
                        b
                    }
                } else {
                    at(k)
                }
            };
            let (p, t) = point(x);
            let g = obj.gradient(p, t);
            // Derivatives into the chart, across and (at a corner) along the edge.
            let inward = match (vary_p, fixed == 0.0) {
                (true, true) => g.theta,
                (true, false) => -g.theta,
                (false, true) => g.p,
                (false, false) => -g.p,
            };
            let along_ok = match k {
                0 => along(obj, x) >= 0.0,
                _ if k == n - 1 => along(obj, x) <= 0.0,
                _ => true,
            };
            if inward > 0.0 && along_ok {
                let f = obj.value(p, t);
                if f <= vals[k] {
                    out.push((p, t, f));
                }
            }
        }
    }
    out
}

/// Adds `point` to `found` unless one closer than 1e-6 (in p and in θ) is there; of two
/// such, the lower is kept.
fn merge(found: &mut Vec<(f64, f64, f64)>, point: (f64, f64, f64)) {
    match found
        .iter_mut()
        .find(|q| (q.0 - point.0).abs() < 1e-6 && (q.1 - point.1).abs() < 1e-6)
    {
        Some(q) => {
            if point.2 < q.2 {
                *q = point;
            }
        }
        None => found.push(point),
    }
}

/// All local minima of the perimeter s(p, θ) for box dimensions `dims` on the closed chart
/// p ∈ [0, 1], θ ∈ [0, π/2], lowest perimeter first. Points closer than 1e-6 (in p and in
/// θ) are reported once. Each minimum carries its contact kind, whether it lies on the
/// chart's edge, and the verdict of the rigid-perturbation test.
pub fn find_minima(dims: TwoBoxDims, opts: &MinimaOptions) -> Vec<LocalMinimum> {
    let (np, nt) = (opts.grid_p.max(3), opts.grid_theta.max(3));
    let mut obj = Objective::new(dims);
    let p_at = |i: usize| i as f64 / (np - 1) as f64;
    let t_at = |j: usize| {
        if j == nt - 1 {
            FRAC_PI_2
        } else {
            FRAC_PI_2 * j as f64 / (nt - 1) as f64
        }
    };
    let mut grid = vec![0.0; np * nt];
    for i in 0..np {
        for j in 0..nt {
            grid[i * nt + j] = obj.value(p_at(i), t_at(j));
        }
    }
    let mut found: Vec<(f64, f64, f64)> = Vec::new();
    let h0 = (1.0 / (np - 1) as f64).max(FRAC_PI_2 / (nt - 1) as f64);
    for i in 0..np {
        for j in 0..nt {
            let f = grid[i * nt + j];
            let mut is_candidate = true;
            'nb: for di in -1i64..=1 {
                for dj in -1i64..=1 {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    if (di, dj) == (0, 0) || ii < 0 || jj < 0 || ii >= np as i64 || jj >= nt as i64
                    {
                        continue;
                    }
                    if grid[ii as usize * nt + jj as usize] < f {
                        is_candidate = false;
                        break 'nb;
                    }
                }
            }
            if !is_candidate {
                continue;
            }
            let mut point = refine(&mut obj, (p_at(i), t_at(j)), h0, opts.mesh_tolerance);
            for _ in 0..5 {
                match lower_neighbour(&mut obj, point.0, point.1, point.2) {
                    Some(lower) => {
                        point = refine(&mut obj, (lower.0, lower.1), 1e-6, opts.mesh_tolerance)
                    }
                    None => break,
                }
            }
            if lower_neighbour(&mut obj, point.0, point.1, point.2).is_some() {
                continue;
            }
            let point = polish(&mut obj, point);
            merge(&mut found, point);
        }
    }
    for point in edge_minima(&mut obj) {
        merge(&mut found, point);
    }
    found.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.total_cmp(&b.0)));
    found
        .into_iter()
        .map(|(p, theta, perimeter)| describe(&mut obj, opts, p, theta, perimeter))
        .collect()
}

fn describe(
    obj: &mut Objective,
    opts: &MinimaOptions,
    p: f64,
    theta: f64,
    perimeter: f64,
) -> LocalMinimum {
    let dims = obj.dims;
    let at_zero = theta <= THETA_EDGE_TOL;
    let at_right = theta >= FRAC_PI_2 - THETA_EDGE_TOL;
    let p_end = p <= P_EDGE_TOL || p >= 1.0 - P_EDGE_TOL;
    let overlap = if at_zero {
        p.min(dims.l2())
    } else if at_right {
        (1.0 - p).min(dims.w2())
    } else {
        0.0
    }
    .max(0.0);
    let overlap = if overlap <= P_EDGE_TOL { 0.0 } else { overlap };
    let contact = if (at_zero || at_right) && overlap > 0.0 {
        ContactKind::EdgeEdge
    } else if p_end {
        ContactKind::VertexVertex
    } else {
        ContactKind::VertexEdge
    };
    let rigid = rigid_check(dims, p, theta, &opts.rigid);
    let hull = obj.class(p, theta);
    let gradient = hull.closed_form(dims).gradient(p, theta);
    LocalMinimum {
        p,
        theta,
        theta_deg: theta.to_degrees(),
        perimeter,
        contact,
        overlap,
        chart_edge: at_zero || at_right || p_end,
        rigid_minimum: rigid.is_minimum,
        rigid_worst_change: rigid.worst_change,
        paper_label: hull.paper_label(),
        hull,
        gradient,
    }
}

/// Most dimension triples a sweep tests (it holds every triple's minima; each takes about
/// 50 ms of one core).
pub const MAX_SWEEP: u64 = 100_000;

/// Settings of [`sweep_minima`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepOptions {
    dims: u64,
    seed: u64,
    max_examples: usize,
    minima: MinimaOptions,
}

impl SweepOptions {
    /// `dims` ≥ 1 random dimension triples (w1, l2, w2 log-uniform in [0.02, 20] units of
    /// l1, as the census) from `seed`, keeping up to `max_examples` examples in each example
    /// list of [`Sweep`]. The error names `sweep`.
    pub fn new(
        dims: u64,
        seed: u64,
        max_examples: usize,
        minima: MinimaOptions,
    ) -> Result<Self, TwoBoxError> {
        if dims == 0 {
            return Err(TwoBoxError::invalid(
                "sweep",
                "must test at least 1 dimension triple, got 0",
            ));
        }
        if dims > MAX_SWEEP {
            return Err(TwoBoxError::invalid(
                "sweep",
                format!("must test at most {MAX_SWEEP} dimension triples, got {dims}"),
            ));
        }
        Ok(Self {
            dims,
            seed,
            max_examples,
            minima,
        })
    }
}

/// One example minimum of a sweep, with its box dimensions (units of l1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepExample {
    /// Width of box A.
    pub w1: f64,
    /// Length of box B.
    pub l2: f64,
    /// Width of box B.
    pub w2: f64,
    /// The minimum.
    pub minimum: LocalMinimum,
}

/// The result of [`sweep_minima`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// Number of dimension triples tested.
    pub dims_tested: u64,
    /// The seed of the dimensions.
    pub seed: u64,
    /// Total number of chart minima found.
    pub minima: u64,
    /// Minima with an edge-edge contact.
    pub edge_edge: u64,
    /// Minima with a vertex-edge contact (interior of the chart).
    pub vertex_edge: u64,
    /// Minima with a vertex-vertex contact (p ∈ {0, 1}).
    pub vertex_vertex: u64,
    /// Minima that are not edge-edge (vertex-edge + vertex-vertex).
    pub not_edge_edge: u64,
    /// Minima on the chart's edge.
    pub chart_edge: u64,
    /// Minima that pass the rigid-perturbation test (true two-box minima).
    pub rigid_minima: u64,
    /// Edge-edge minima that pass the rigid test.
    pub edge_edge_rigid: u64,
    /// Minima that are not edge-edge yet pass the rigid test: counterexamples to the
    /// paper's claim that two-box minima are edge-edge.
    pub not_edge_edge_rigid: u64,
    /// Dimension triples with at least one non-edge-edge minimum that passes the rigid
    /// test.
    pub dims_with_not_edge_edge_rigid: u64,
    /// Examples of non-edge-edge minima (those passing the rigid test first), in sweep
    /// order.
    pub examples: Vec<SweepExample>,
    /// Examples of minima that fail the rigid test (artefacts of the chart's edge), in
    /// sweep order.
    pub not_rigid_examples: Vec<SweepExample>,
}

/// Finds the minima for `opts`' random dimension triples (in parallel; deterministic in the
/// seed) and counts them by contact kind and by the rigid test.
pub fn sweep_minima(opts: &SweepOptions) -> Sweep {
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let all_dims: Vec<TwoBoxDims> = (0..opts.dims).map(|_| draw_dims(&mut rng)).collect();
    let results: Vec<Vec<LocalMinimum>> = all_dims
        .par_iter()
        .map(|d| find_minima(*d, &opts.minima))
        .collect();
    let count = |pred: &dyn Fn(&LocalMinimum) -> bool| {
        results.iter().flatten().filter(|m| pred(m)).count() as u64
    };
    let not_ee = |m: &LocalMinimum| m.contact != ContactKind::EdgeEdge;
    let mut rigid_examples = Vec::new();
    let mut other_examples = Vec::new();
    let mut not_rigid_examples = Vec::new();
    for (d, mins) in all_dims.iter().zip(&results) {
        for m in mins {
            let ex = SweepExample {
                w1: d.w1(),
                l2: d.l2(),
                w2: d.w2(),
                minimum: m.clone(),
            };
            if !m.rigid_minimum && not_rigid_examples.len() < opts.max_examples {
                not_rigid_examples.push(ex.clone());
            }
            if !not_ee(m) {
                continue;
            }
            if m.rigid_minimum {
                rigid_examples.push(ex);
            } else {
                other_examples.push(ex);
            }
        }
    }
    let examples = rigid_examples
        .into_iter()
        .chain(other_examples)
        .take(opts.max_examples)
        .collect();
    Sweep {
        dims_tested: opts.dims,
        seed: opts.seed,
        minima: count(&|_| true),
        edge_edge: count(&|m| m.contact == ContactKind::EdgeEdge),
        vertex_edge: count(&|m| m.contact == ContactKind::VertexEdge),
        vertex_vertex: count(&|m| m.contact == ContactKind::VertexVertex),
        not_edge_edge: count(&not_ee),
        chart_edge: count(&|m| m.chart_edge),
        rigid_minima: count(&|m| m.rigid_minimum),
        edge_edge_rigid: count(&|m| m.contact == ContactKind::EdgeEdge && m.rigid_minimum),
        not_edge_edge_rigid: count(&|m| not_ee(m) && m.rigid_minimum),
        dims_with_not_edge_edge_rigid: results
            .iter()
            .filter(|mins| mins.iter().any(|m| not_ee(m) && m.rigid_minimum))
            .count() as u64,
        examples,
        not_rigid_examples,
    }
}
