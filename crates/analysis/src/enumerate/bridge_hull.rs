//! Perimeter of the convex hull of a fixed convex polygon H and a translated convex polygon
//! K + c, for many c in a row: the innermost loop of Analyze-Config.
//!
//! When neither contains the other, conv(H ∪ (K + c)) is a chain of H, a bridge to K + c, a
//! chain of K + c and a bridge back. A bridge is a common supporting line, which can be
//! checked locally (the four neighbours of its two ends lie on its left), so the bridges of
//! the previous sample are walked to the new ones in a few steps. Chains are read from prefix
//! sums of edge lengths. When the walk fails (K + c inside H, or degenerate contact), the hull
//! is computed in full and the bridges found there seed the next sample.
//!
//! Precondition: the hull has at most two bridges. Two convex polygons that overlap can have
//! four (a thin K across a corner of H), and then the walk may stop at one pair of the four.
//! In Analyze-Config this cannot happen: K + c touches but never overlaps the boxes whose hull
//! H is, so it can cross H's boundary only through H's bridge edges, and the touching boxes
//! separate the two pockets behind those edges.

use geom::{cross, orient, DVec2};

/// Incremental hull perimeter of H ∪ (K + c). Buffers are reused: no allocation once grown.
#[derive(Debug, Default, Clone)]
pub struct BridgeHull {
    h: Vec<DVec2>,
    /// `h_cum[i]`: arc length (m) along H from `h[0]` to `h[i]`, counter-clockwise.
    h_cum: Vec<f64>,
    h_len: f64,
    k: Vec<DVec2>,
    k_cum: Vec<f64>,
    k_len: f64,
    /// Bridges of the last sample: H[ia] → K[ja] and K[jb] → H[ib].
    warm: Option<[usize; 4]>,
    /// Orientation tolerance (m²) below which a point counts as on a line.
    eps: f64,
    points: Vec<DVec2>,
    order: Vec<usize>,
    hull: Vec<usize>,
    /// How many samples needed the full hull (for profiling and tests).
    pub fallbacks: u64,
}

/// Cyclic successor without an integer division (this is the innermost loop).
#[inline(always)]
fn next(i: usize, n: usize) -> usize {
    if i + 1 == n {
        0
    } else {
        i + 1
    }
}

/// Cyclic predecessor.
#[inline(always)]
fn prev(i: usize, n: usize) -> usize {
    if i == 0 {
        n - 1
    } else {
        i - 1
    }
}

/// Removes, until none is left, vertices within `tol` (m) of the segment joining their
/// neighbours (duplicates and near-collinear points), keeping at least three.
fn drop_flat_vertices(poly: &mut Vec<DVec2>, tol: f64) {
    let mut k = 0;
    let mut since_removal = 0;
    while poly.len() > 3 && since_removal < poly.len() {
        let n = poly.len();
        let (a, v, b) = (poly[(k + n - 1) % n], poly[k % n], poly[(k + 1) % n]);
        let ab = b - a;
        let len = ab.length();
        let d = if len > 0.0 {
            cross(ab, v - a).abs() / len
        } else {
            v.distance(a)
        };
        if d <= tol || v.distance(a) <= tol {
            poly.remove(k % n);
            since_removal = 0;
        } else {
            k = (k + 1) % n;
            since_removal += 1;
        }
    }
}

fn prefix(poly: &[DVec2], cum: &mut Vec<f64>) -> f64 {
    cum.clear();
    let mut s = 0.0;
    for i in 0..poly.len() {
        cum.push(s);
        s += poly[i].distance(poly[(i + 1) % poly.len()]);
    }
    s
}

impl BridgeHull {
    /// Sets the fixed polygon H (convex, counter-clockwise, strictly convex).
    ///
    /// Vertices closer than 1e-10 of the scene's size to the chord of their neighbours are
    /// dropped: corners of two boxes that touch corner to corner give hull vertices 1e-16 m
    /// apart, and the local bridge tests cannot tell such a pair apart (kept, they make the
    /// walk stop at a wrong pair and report perimeters far too small). Dropping
    /// them changes the perimeter by at most twice that distance.
    pub fn set_fixed(&mut self, h: &[DVec2]) {
        self.h.clear();
        self.h.extend_from_slice(h);
        let scale = h.iter().fold(1.0f64, |m, v| m.max(v.abs().max_element()));
        drop_flat_vertices(&mut self.h, 1e-10 * scale);
        self.h_len = prefix(&self.h, &mut self.h_cum);
        self.warm = None;
        self.eps = 1e-12 * scale * scale;
    }

    /// Sets the moving polygon K about its reference point (convex, counter-clockwise).
    pub fn set_moving(&mut self, k: &[DVec2]) {
        self.k.clear();
        self.k.extend_from_slice(k);
        self.k_len = prefix(&self.k, &mut self.k_cum);
        self.warm = None;
    }

    /// Perimeter (m) of conv(H ∪ (K + c)).
    #[inline]
    pub fn perimeter(&mut self, c: DVec2) -> f64 {
        if let Some([ia, ja, jb, ib]) = self.warm {
            if let (Some((ia, ja)), Some((jb, ib))) =
                (self.walk_in(c, ia, ja), self.walk_out(c, jb, ib))
            {
                self.warm = Some([ia, ja, jb, ib]);
                return self.perimeter_from_bridges(c, ia, ja, jb, ib);
            }
        }
        self.full(c)
    }

    /// Perimeters at the samples of one straight boundary segment: for sample indices
    /// `i_begin..i_end`, arc length s_i = i·length/n and point c = a + (s_i − s0)·u (u a unit
    /// vector), pushed onto `out`.
    ///
    /// Along a straight segment every bridge test is linear in the arc length, so after one
    /// walk the stretch over which both bridges stay valid is known in closed form, and the
    /// samples inside it cost two distances each.
    #[allow(clippy::too_many_arguments)]
    pub fn perimeters_on_segment(
        &mut self,
        a: DVec2,
        u: DVec2,
        s0: f64,
        i_begin: usize,
        i_end: usize,
        length: f64,
        n: usize,
        out: &mut Vec<f64>,
    ) {
        let step = length / n as f64;
        let mut i = i_begin;
        while i < i_end {
            let s = i as f64 * step;
            let c = a + (s - s0) * u;
            let bridges = self.warm.and_then(|[ia, ja, jb, ib]| {
                let inb = self.walk_in(c, ia, ja)?;
                let outb = self.walk_out(c, jb, ib)?;
                Some([inb.0, inb.1, outb.0, outb.1])
            });
            let Some([ia, ja, jb, ib]) = bridges else {
                out.push(self.full(c));
                i += 1;
                continue;
            };
            self.warm = Some([ia, ja, jb, ib]);
            // How far (in arc length past s) all eight bridge tests stay satisfied.
            let reach = self.valid_reach(c, u, ia, ja, jb, ib);
            let s_end = s + reach;
            let mut h_chain = self.h_cum[ia] - self.h_cum[ib];
            if h_chain < 0.0 {
                h_chain += self.h_len;
            }
            let mut k_chain = self.k_cum[jb] - self.k_cum[ja];
            if k_chain < 0.0 {
                k_chain += self.k_len;
            }
            let chains = h_chain + k_chain;
            let (pa, ka, kb, pb) = (self.h[ia], self.k[ja], self.k[jb], self.h[ib]);
            loop {
                let s = i as f64 * step;
                let c = a + (s - s0) * u;
                out.push(chains + pa.distance(ka + c) + (kb + c).distance(pb));
                i += 1;
                if i >= i_end || (i as f64 * step) > s_end {
                    break;
                }
            }
        }
    }

    /// The arc length over which bridges (ia, ja) and (jb, ib), valid at `c`, stay valid as
    /// c moves along unit direction `u`: each test is f(t) = f(0) + β·t ≥ −eps with constant β.
    #[inline]
    fn valid_reach(&self, c: DVec2, u: DVec2, ia: usize, ja: usize, jb: usize, ib: usize) -> f64 {
        let (n, m) = (self.h.len(), self.k.len());
        let mut reach = f64::INFINITY;
        let mut limit = |f: f64, beta: f64| {
            if beta < 0.0 {
                reach = reach.min((f + self.eps) / -beta);
            }
        };
        // Bridge in: P = H[ia] fixed, Q = K[ja] + c.
        let p = self.h[ia];
        let q = self.k[ja] + c;
        for x in [self.k[next(ja, m)], self.k[prev(ja, m)]] {
            let e = x - self.k[ja];
            limit(cross(q - p, e), cross(u, e));
        }
        for x in [self.h[next(ia, n)], self.h[prev(ia, n)]] {
            limit(orient(p, q, x), cross(u, x - p));
        }
        // Bridge out: Q = K[jb] + c, P = H[ib] fixed.
        let q = self.k[jb] + c;
        let p = self.h[ib];
        for x in [self.h[next(ib, n)], self.h[prev(ib, n)]] {
            limit(orient(q, p, x), cross(u, p - x));
        }
        for x in [self.k[next(jb, m)], self.k[prev(jb, m)]] {
            let e = x - self.k[jb];
            limit(cross(p - q, e), -cross(u, e));
        }
        reach
    }

    #[inline]
    fn perimeter_from_bridges(&self, c: DVec2, ia: usize, ja: usize, jb: usize, ib: usize) -> f64 {
        let mut h_chain = self.h_cum[ia] - self.h_cum[ib];
        if h_chain < 0.0 {
            h_chain += self.h_len;
        }
        let mut k_chain = self.k_cum[jb] - self.k_cum[ja];
        if k_chain < 0.0 {
            k_chain += self.k_len;
        }
        h_chain
            + k_chain
            + self.h[ia].distance(self.k[ja] + c)
            + (self.k[jb] + c).distance(self.h[ib])
    }

    /// Walks the bridge H[i] → K[j] + c until both polygons lie on its left.
    #[inline]
    fn walk_in(&self, c: DVec2, mut i: usize, mut j: usize) -> Option<(usize, usize)> {
        let (n, m) = (self.h.len(), self.k.len());
        for _ in 0..2 * (n + m) {
            let p = self.h[i];
            let q = self.k[j] + c;
            let (jn, jp) = (next(j, m), prev(j, m));
            let (inx, ip) = (next(i, n), prev(i, n));
            if (q - p).length_squared() <= self.eps {
                return None;
            }
            if orient(p, q, self.k[jn] + c) < -self.eps {
                j = jn;
            } else if orient(p, q, self.k[jp] + c) < -self.eps {
                j = jp;
            } else if orient(p, q, self.h[inx]) < -self.eps {
                i = inx;
            } else if orient(p, q, self.h[ip]) < -self.eps {
                i = ip;
            } else {
                return Some((i, j));
            }
        }
        None
    }

    /// Walks the bridge K[j] + c → H[i] until both polygons lie on its left.
    #[inline]
    fn walk_out(&self, c: DVec2, mut j: usize, mut i: usize) -> Option<(usize, usize)> {
        let (n, m) = (self.h.len(), self.k.len());
        for _ in 0..2 * (n + m) {
            let q = self.k[j] + c;
            let p = self.h[i];
            let (jn, jp) = (next(j, m), prev(j, m));
            let (inx, ip) = (next(i, n), prev(i, n));
            if (q - p).length_squared() <= self.eps {
                return None;
            }
            if orient(q, p, self.h[inx]) < -self.eps {
                i = inx;
            } else if orient(q, p, self.h[ip]) < -self.eps {
                i = ip;
            } else if orient(q, p, self.k[jn] + c) < -self.eps {
                j = jn;
            } else if orient(q, p, self.k[jp] + c) < -self.eps {
                j = jp;
            } else {
                return Some((j, i));
            }
        }
        None
    }

    /// The full hull of H ∪ (K + c); also seeds the bridges for the next sample.
    fn full(&mut self, c: DVec2) -> f64 {
        self.fallbacks += 1;
        let n = self.h.len();
        self.points.clear();
        self.points.extend_from_slice(&self.h);
        self.points.extend(self.k.iter().map(|&v| v + c));
        geom::hull::convex_hull_indices_into(&self.points, &mut self.order, &mut self.hull);
        let len = self.hull.len();
        let mut perimeter = 0.0;
        let (mut bridge_in, mut bridge_out, mut count) = (None, None, 0);
        for s in 0..len {
            let (a, b) = (self.hull[s], self.hull[(s + 1) % len]);
            perimeter += self.points[a].distance(self.points[b]);
            match (a < n, b < n) {
                (true, false) => {
                    bridge_in = Some((a, b - n));
                    count += 1;
                }
                (false, true) => {
                    bridge_out = Some((a - n, b));
                    count += 1;
                }
                _ => {}
            }
        }
        self.warm = match (bridge_in, bridge_out, count) {
            (Some((ia, ja)), Some((jb, ib)), 2) => Some([ia, ja, jb, ib]),
            // K + c inside H (or touching it at a point): keep the last seed.
            _ => self.warm.or(Some([0, 0, 0, 0])),
        };
        perimeter
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geom::{hull_perimeter, ConvexPolygon, Pose};

    #[test]
    fn agrees_with_the_full_hull_along_a_path() {
        let h = ConvexPolygon::rectangle(2.0, 1.0)
            .unwrap()
            .transformed(&Pose::new(0.1, -0.2, 0.3));
        let k = ConvexPolygon::rectangle(0.7, 0.3)
            .unwrap()
            .transformed(&Pose::new(0.0, 0.0, 1.1));
        let mut bh = BridgeHull::default();
        bh.set_fixed(h.vertices());
        bh.set_moving(k.vertices());
        // A loop around H, close enough that the bridges change often but never overlapping it.
        for s in 0..2000 {
            let t = s as f64 * 0.01;
            let c = DVec2::new(1.55 * t.cos(), 1.0 * t.sin()) * (1.0 + 0.1 * (3.0 * t).sin());
            let mut pts = h.vertices().to_vec();
            pts.extend(k.vertices().iter().map(|&v| v + c));
            let expect = hull_perimeter(&pts);
            let got = bh.perimeter(c);
            assert!((got - expect).abs() < 1e-10, "at {c:?}: {got} vs {expect}");
        }
        assert!(bh.fallbacks < 20, "{} fallbacks", bh.fallbacks);
    }

    #[test]
    fn segment_runs_agree_with_the_full_hull() {
        let h = geom::convex_hull(&[
            DVec2::new(-1.0, -0.4),
            DVec2::new(0.9, -0.5),
            DVec2::new(1.2, 0.3),
            DVec2::new(0.2, 0.8),
            DVec2::new(-0.8, 0.5),
        ]);
        let mut bh = BridgeHull::default();
        bh.set_fixed(&h);
        for (k, heading) in [0.0, 0.7, 1.9, 3.0].into_iter().enumerate() {
            let moving = ConvexPolygon::rectangle(0.5 + 0.3 * k as f64, 0.2)
                .unwrap()
                .transformed(&Pose::new(0.0, 0.0, heading));
            bh.set_moving(moving.vertices());
            // A closed path around H, clear of it (H lies within 1.3 m of the origin, K within 0.6 m
            // of its centre).
            let square = [
                DVec2::new(-2.0, -1.9),
                DVec2::new(2.1, -2.0),
                DVec2::new(2.2, 1.9),
                DVec2::new(-1.9, 2.0),
            ];
            let boundary = geom::ClosedBoundary::new(&square).unwrap();
            let (length, n) = (boundary.length(), boundary.sample_count(0.013));
            let mut values = Vec::new();
            for run in boundary.segment_runs(0.013) {
                bh.perimeters_on_segment(
                    run.start,
                    run.dir,
                    run.s0,
                    run.first,
                    run.end,
                    length,
                    n,
                    &mut values,
                );
            }
            let expected: Vec<f64> = boundary
                .samples(0.013)
                .map(|c| {
                    let mut pts = h.clone();
                    pts.extend(moving.vertices().iter().map(|&v| v + c));
                    hull_perimeter(&pts)
                })
                .collect();
            assert_eq!(values.len(), expected.len());
            for (i, (a, b)) in values.iter().zip(&expected).enumerate() {
                assert!(
                    (a - b).abs() < 1e-9,
                    "heading {heading}, sample {i}: {a} vs {b}"
                );
            }
        }
    }
}
