//! Closed polylines and arc-length sampling.
//!
//! The sampling rule is fixed by `DESIGN.md` so that two implementations of Analyze-Config
//! enumerate the same arrangements: a closed boundary of length L gets
//! n = max(1, ⌊L / res⌋) samples at arc lengths i·L/n, i = 0..n−1, walking counter-clockwise
//! from the boundary vertex of smallest y (ties within 1e-9 m: smallest x). cordon adds one
//! tie rule the design left open: L / res within 1e-9 below an integer counts as that
//! integer ([`sample_count`]).

use crate::{DVec2, GeomError};

/// A closed polyline, counter-clockwise, starting at its lowest vertex, with cumulative arc
/// lengths.
#[derive(Debug, Clone, Default)]
pub struct ClosedBoundary {
    points: Vec<DVec2>,
    /// `cumulative[i]` = arc length (m) from `points[0]` to `points[i]`; one more entry than
    /// points, the last being the total length.
    cumulative: Vec<f64>,
}

impl ClosedBoundary {
    /// A boundary through `points` (closed implicitly), re-started at its lowest vertex.
    pub fn new(points: &[DVec2]) -> Result<Self, GeomError> {
        let mut b = Self::default();
        b.set(points)?;
        Ok(b)
    }

    /// Re-initialises in place (allocation-free once grown).
    pub fn set(&mut self, points: &[DVec2]) -> Result<(), GeomError> {
        if points.len() < 2 {
            return Err(GeomError::Degenerate(format!(
                "boundary of {} points",
                points.len()
            )));
        }
        if points.iter().any(|p| !p.is_finite()) {
            return Err(GeomError::NonFinite);
        }
        let start = crate::lowest_point_index(points).unwrap_or(0);
        self.points.clear();
        self.points.extend_from_slice(&points[start..]);
        self.points.extend_from_slice(&points[..start]);
        self.cumulative.clear();
        let mut s = 0.0;
        self.cumulative.push(0.0);
        let n = self.points.len();
        for i in 0..n {
            s += self.points[i].distance(self.points[(i + 1) % n]);
            self.cumulative.push(s);
        }
        Ok(())
    }

    /// The vertices, counter-clockwise from the lowest.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// Total length, metres.
    #[inline]
    pub fn length(&self) -> f64 {
        *self.cumulative.last().unwrap_or(&0.0)
    }

    /// Number of samples at resolution `res` (m): max(1, ⌊L / res⌋).
    #[inline]
    pub fn sample_count(&self, res: f64) -> usize {
        sample_count(self.length(), res)
    }

    /// The point at arc length `s` (m) from the start, wrapping around.
    pub fn point_at(&self, s: f64) -> DVec2 {
        let total = self.length();
        let s = s.rem_euclid(total.max(f64::MIN_POSITIVE));
        let seg = self
            .cumulative
            .partition_point(|&c| c <= s)
            .saturating_sub(1);
        let seg = seg.min(self.points.len() - 1);
        self.point_on_segment(seg, s)
    }

    #[inline]
    fn point_on_segment(&self, seg: usize, s: f64) -> DVec2 {
        let n = self.points.len();
        let (a, b) = (self.points[seg], self.points[(seg + 1) % n]);
        let (c0, c1) = (self.cumulative[seg], self.cumulative[seg + 1]);
        let t = if c1 > c0 { (s - c0) / (c1 - c0) } else { 0.0 };
        a.lerp(b, t)
    }

    /// The sample points of the DESIGN.md rule at resolution `res` (m), in order.
    pub fn samples(&self, res: f64) -> Samples<'_> {
        let n = self.sample_count(res);
        Samples {
            boundary: self,
            n,
            i: 0,
            seg: 0,
        }
    }

    /// The samples of [`ClosedBoundary::samples`] grouped by the straight segment they lie on,
    /// for loops that exploit straightness (each run's points are `start + (s_i − s0)·dir`).
    pub fn segment_runs(&self, res: f64) -> impl Iterator<Item = SegmentRun> + '_ {
        let n = self.sample_count(res);
        let step = self.length() / n as f64;
        let last = self.points.len() - 1;
        let mut i = 0usize;
        (0..self.points.len()).filter_map(move |seg| {
            let first = i;
            let end_arc = self.cumulative[seg + 1];
            // One past the last sample with i·step < end_arc, computed rather than walked
            // (this runs once per segment of every boundary in the enumeration), then nudged
            // so that the comparison is exactly the one `Samples` makes.
            let mut end = if seg == last {
                n
            } else {
                ((end_arc / step).ceil().max(0.0) as usize).clamp(i, n)
            };
            while end > i && seg != last && ((end - 1) as f64 * step) >= end_arc {
                end -= 1;
            }
            while end < n && seg != last && (end as f64 * step) < end_arc {
                end += 1;
            }
            i = end;
            if i == first {
                return None;
            }
            let a = self.points[seg];
            let b = self.points[(seg + 1) % self.points.len()];
            Some(SegmentRun {
                start: a,
                dir: (b - a).normalize_or_zero(),
                s0: self.cumulative[seg],
                first,
                end: i,
            })
        })
    }

    /// The arc length (m) of the boundary point nearest to `p`, and that distance (m).
    pub fn project(&self, p: DVec2) -> (f64, f64) {
        let n = self.points.len();
        // Squared distances in the loop; one square root at the end.
        let (mut best_s, mut best_d2) = (0.0, f64::INFINITY);
        for i in 0..n {
            let a = self.points[i];
            let b = if i + 1 == n {
                self.points[0]
            } else {
                self.points[i + 1]
            };
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            let d2 = p.distance_squared(a + ab * t);
            if d2 < best_d2 {
                best_d2 = d2;
                best_s = self.cumulative[i] + t * (self.cumulative[i + 1] - self.cumulative[i]);
            }
        }
        (best_s, best_d2.sqrt())
    }
}

/// The samples `first..end` of a boundary that lie on one straight segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentRun {
    /// The segment's first point, metres.
    pub start: DVec2,
    /// Unit direction of the segment.
    pub dir: DVec2,
    /// Arc length (m) of `start` from the boundary's start.
    pub s0: f64,
    /// First sample index on this segment.
    pub first: usize,
    /// One past the last sample index on this segment.
    pub end: usize,
}

/// Number of samples on a closed boundary of length `length` (m) at resolution `res` (m):
/// max(1, ⌊L / res⌋), where a ratio within [`COUNT_TIE`] below an integer counts as that
/// integer. Boxes of round dimensions give boundaries whose length is an exact multiple of
/// `res`; without the tie rule, rounding in the last bit of L decides the count, and two
/// implementations of the same loop disagree.
#[inline]
pub fn sample_count(length: f64, res: f64) -> usize {
    ((length / res + COUNT_TIE).floor() as usize).max(1)
}

/// Tolerance of [`sample_count`] on L / res (dimensionless).
pub const COUNT_TIE: f64 = 1e-9;

/// Iterator over the sample points of a [`ClosedBoundary`], walking its segments once.
#[derive(Debug, Clone)]
pub struct Samples<'a> {
    boundary: &'a ClosedBoundary,
    n: usize,
    i: usize,
    seg: usize,
}

impl Iterator for Samples<'_> {
    type Item = DVec2;

    #[inline]
    fn next(&mut self) -> Option<DVec2> {
        if self.i >= self.n {
            return None;
        }
        let b = self.boundary;
        let s = self.i as f64 * b.length() / self.n as f64;
        while self.seg + 1 < b.points.len() && b.cumulative[self.seg + 1] <= s {
            self.seg += 1;
        }
        self.i += 1;
        Some(b.point_on_segment(self.seg, s))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.n - self.i, Some(self.n - self.i))
    }
}

impl ExactSizeIterator for Samples<'_> {}
