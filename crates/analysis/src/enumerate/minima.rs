//! Discrete local minima of the enumeration (definitions in the parent module's docs).
//!
//! Found in two passes. While the last box's (θ, p) slice is in memory, every sample that is
//! no worse than its neighbours within the slice becomes a candidate. Afterwards the
//! candidates are taken best first; each one not already explained by a minimum found
//! (the same arrangement up to symmetry) is checked against its neighbours in the earlier
//! loops, which are rebuilt from their indices.

use super::{nearest_sample, sample_point, LocalMinimum, Run, Spec, Workspace};
use crate::boxes::{hull_perimeter, PoseReport};
use crate::contact::{classify, ContactTolerance};
use geom::{DVec2, GeomError, Pose};
use std::f64::consts::PI;

/// Values closer than this (m) count as equal when comparing with neighbours.
const TIE: f64 = 1e-9;

/// A sample that is a local minimum within its slice.
#[derive(Debug, Clone)]
pub(super) struct Candidate {
    value: f64,
    /// Loop indices (orientation, position) per box after the first.
    idx: Vec<u32>,
}

/// Pushes the in-slice minima of the last level held in `ws.values` / `ws.offsets`.
pub(super) fn slice_candidates(
    spec: &Spec,
    ws: &Workspace,
    prefix: &[u32],
    out: &mut Vec<Candidate>,
) {
    let n_theta = spec.orientations.len();
    let row = |j: usize| &ws.values[ws.offsets[j]..ws.offsets[j + 1]];
    for j in 0..n_theta {
        let values = row(j);
        let n = values.len();
        for i in 0..n {
            let v = values[i];
            let prev = values[if i == 0 { n - 1 } else { i - 1 }];
            let next = values[if i + 1 == n { 0 } else { i + 1 }];
            // No worse than the previous sample and strictly better than the next: of a
            // plateau only its last sample is examined (the rest share its value and its fate).
            if n > 1 && (v > prev + TIE || v >= next - TIE) {
                continue;
            }
            if n_theta > 1 {
                let c = sample_point(&ws.last_boundaries[j], spec.res, i);
                let worse_than = |jj: usize| {
                    let b = &ws.last_boundaries[jj];
                    v > row(jj)[nearest_sample(b, spec.res, c)] + TIE
                };
                if worse_than((j + 1) % n_theta) || worse_than((j + n_theta - 1) % n_theta) {
                    continue;
                }
            }
            let mut idx = prefix.to_vec();
            idx.extend([j as u32, i as u32]);
            out.push(Candidate { value: v, idx });
        }
    }
}

/// Checks candidates best first against all their neighbours; returns at most `max` distinct
/// minima and whether more remained.
pub(super) fn confirm(
    run: &Run<'_>,
    mut candidates: Vec<Candidate>,
    max: usize,
    ws: &mut Workspace,
) -> Result<(Vec<LocalMinimum>, bool), GeomError> {
    candidates.sort_by(|a, b| a.value.total_cmp(&b.value).then_with(|| a.idx.cmp(&b.idx)));
    let spec = run.spec;
    let symmetries = Symmetries::new(spec);
    let tol = ContactTolerance {
        distance: 0.5 * spec.res + 1e-9,
        angle: 0.5 * spec.dtheta + 1e-9,
    };
    let mut found: Vec<(Vec<Pose>, LocalMinimum)> = Vec::new();
    for cand in candidates {
        let Some(poses) = run.realize(&cand.idx, ws)? else {
            continue;
        };
        if found.iter().any(|(p, _)| symmetries.same(p, &poses)) {
            continue;
        }
        if !is_local_minimum(run, &cand, &poses, ws)? {
            continue;
        }
        if found.len() == max {
            return Ok((found.into_iter().map(|(_, m)| m).collect(), true));
        }
        let minimum = LocalMinimum {
            perimeter: cand.value,
            poses: poses.iter().map(PoseReport::from).collect(),
            kind: classify(spec.boxes(), &poses, tol),
            settled: settle_from(spec, &poses),
        };
        found.push((poses, minimum));
    }
    Ok((found.into_iter().map(|(_, m)| m).collect(), false))
}

/// Runs the continuous descent from a discrete minimum.
fn settle_from(spec: &Spec, poses: &[Pose]) -> super::SettledMinimum {
    use crate::settle::{settle, SettleOptions};
    let options = SettleOptions {
        max_path_points: 2,
        ..SettleOptions::default()
    };
    // Sampled arrangements touch without overlap, so the start is always accepted; should
    // rounding say otherwise, report the arrangement as it is.
    match settle(spec.boxes(), poses, &options) {
        Ok(s) => super::SettledMinimum {
            perimeter: s.final_state.perimeter,
            kind: s.kind,
            moved: poses
                .iter()
                .zip(&s.final_poses)
                .map(|(a, b)| a.position.distance(b.position))
                .fold(0.0, f64::max),
        },
        Err(_) => super::SettledMinimum {
            perimeter: hull_perimeter(spec.boxes(), poses),
            kind: crate::contact::classify(spec.boxes(), poses, crate::settle::settle_tolerance()),
            moved: 0.0,
        },
    }
}

/// Compares the candidate with every neighbour in every loop.
fn is_local_minimum(
    run: &Run<'_>,
    cand: &Candidate,
    poses: &[Pose],
    ws: &mut Workspace,
) -> Result<bool, GeomError> {
    let spec = run.spec;
    let n_theta = spec.orientations.len() as u32;
    for level in 1..spec.boxes().len() {
        let (jk, ik) = (2 * (level - 1), 2 * (level - 1) + 1);
        let n_pos = {
            let mut b = geom::ClosedBoundary::default();
            super::boundary_for(
                ws,
                &spec.boxes()[..level],
                &poses[..level],
                &spec.boxes()[level],
                poses[level].heading,
                &mut b,
            )?;
            b.sample_count(spec.res) as u32
        };
        let i = cand.idx[ik];
        let j = cand.idx[jk];
        let moves: [(usize, u32); 4] = [
            (ik, (i + 1) % n_pos),
            (ik, (i + n_pos - 1) % n_pos),
            (jk, (j + 1) % n_theta),
            (jk, (j + n_theta - 1) % n_theta),
        ];
        for (slot, value) in moves {
            if (slot == ik && n_pos <= 1) || (slot == jk && n_theta <= 1) {
                continue;
            }
            let neighbour = neighbour_poses(run, poses, &cand.idx, level, slot, value, ws)?;
            let v = hull_perimeter(spec.boxes(), &neighbour);
            if cand.value > v + TIE {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The neighbour that sets loop slot `slot` (of box `level`) to `value`; later boxes keep
/// their orientation and take the sample nearest their old centre.
fn neighbour_poses(
    run: &Run<'_>,
    poses: &[Pose],
    idx: &[u32],
    level: usize,
    slot: usize,
    value: u32,
    ws: &mut Workspace,
) -> Result<Vec<Pose>, GeomError> {
    let spec = run.spec;
    let mut out: Vec<Pose> = poses[..level].to_vec();
    let mut b = geom::ClosedBoundary::default();
    // `k` is a level: it indexes the boxes, the old poses and the loop slots alike.
    #[allow(clippy::needless_range_loop)]
    for k in level..spec.boxes().len() {
        let (jk, ik) = (2 * (k - 1), 2 * (k - 1) + 1);
        let j = if jk == slot { value } else { idx[jk] } as usize;
        let theta = spec.orientations[j];
        super::boundary_for(
            ws,
            &spec.boxes()[..k],
            &out,
            &spec.boxes()[k],
            theta,
            &mut b,
        )?;
        let i = if ik == slot {
            value as usize % b.sample_count(spec.res)
        } else {
            nearest_sample(&b, spec.res, poses[k].position)
        };
        out.push(Pose {
            position: sample_point(&b, spec.res, i),
            heading: theta,
        });
    }
    Ok(out)
}

/// A linear map of the plane and the map of headings it induces.
type Symmetry = (fn(DVec2) -> DVec2, fn(f64) -> f64);

/// The symmetries under which two arrangements are the same: box 1's own (rotations by π,
/// and π/2 for a square; reflections in its axes) and permutations of equal later boxes.
struct Symmetries {
    /// Linear maps of the plane, each with the map of headings it induces.
    maps: Vec<Symmetry>,
    /// Permutations of box indices 1..n that map each box to an equal one.
    permutations: Vec<Vec<usize>>,
    /// Heading period (rad) of each box: π for a rectangle, π/2 for a square.
    periods: Vec<f64>,
    pos_tol: f64,
    ang_tol: f64,
}

impl Symmetries {
    fn new(spec: &Spec) -> Self {
        let b0 = spec.boxes()[0];
        let mut maps: Vec<Symmetry> = vec![
            (|p| p, |h| h),
            (|p| -p, |h| h + PI),
            (|p| DVec2::new(p.x, -p.y), |h| -h),
            (|p| DVec2::new(-p.x, p.y), |h| PI - h),
        ];
        if (b0.length - b0.width).abs() <= 1e-12 * b0.length {
            maps.push((|p| DVec2::new(-p.y, p.x), |h| h + 0.5 * PI));
            maps.push((|p| DVec2::new(p.y, -p.x), |h| h - 0.5 * PI));
            maps.push((|p| DVec2::new(p.y, p.x), |h| 0.5 * PI - h));
            maps.push((|p| DVec2::new(-p.y, -p.x), |h| -0.5 * PI - h));
        }
        let n = spec.boxes().len();
        let mut permutations = Vec::new();
        permute(&mut (1..n).collect::<Vec<_>>(), 0, &mut |p| {
            let equal = p.iter().enumerate().all(|(k, &m)| {
                let (a, b) = (spec.boxes()[k + 1], spec.boxes()[m]);
                a == b
            });
            if equal {
                permutations.push(p.to_vec());
            }
        });
        let periods = spec
            .boxes()
            .iter()
            .map(|b| {
                if (b.length - b.width).abs() <= 1e-12 * b.length {
                    0.5 * PI
                } else {
                    PI
                }
            })
            .collect();
        Self {
            maps,
            permutations,
            periods,
            pos_tol: 3.0 * spec.res + 1e-9,
            ang_tol: 1.5 * spec.dtheta + 1e-9,
        }
    }

    fn same(&self, a: &[Pose], b: &[Pose]) -> bool {
        let angle_close = |x: f64, y: f64, period: f64| {
            let d = (x - y).rem_euclid(period);
            d.min(period - d) <= self.ang_tol
        };
        self.maps.iter().any(|(map_p, map_h)| {
            self.permutations.iter().any(|perm| {
                perm.iter().enumerate().all(|(k, &m)| {
                    let pa = &a[k + 1];
                    let pb = &b[m];
                    pa.position.distance(map_p(pb.position)) <= self.pos_tol
                        && angle_close(pa.heading, map_h(pb.heading), self.periods[k + 1])
                })
            })
        })
    }
}

fn permute(items: &mut Vec<usize>, k: usize, visit: &mut impl FnMut(&[usize])) {
    if k == items.len() {
        visit(items);
        return;
    }
    for i in k..items.len() {
        items.swap(k, i);
        permute(items, k + 1, visit);
        items.swap(k, i);
    }
}
