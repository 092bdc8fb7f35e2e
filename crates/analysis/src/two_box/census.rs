//! Census of arrangement classes: which hull sequences occur over random box dimensions and
//! contacts, how often, and which of the paper's nine never do.
//!
//! Sampling: w1, l2, w2 log-uniform in [[`CENSUS_DIM_MIN`], [`CENSUS_DIM_MAX`]] (units of
//! l1) unless fixed ([`CensusOptions::with_fixed_dims`]), p uniform in [0, 1], θ uniform in
//! [0, θmax). The samples are drawn in fixed chunks of
//! [`CENSUS_CHUNK`], chunk k from a `ChaCha8Rng` seeded with the census seed on stream k, and
//! the chunks are merged in order, so the result depends only on (samples, seed, θmax), not
//! on the number of threads.

use super::classes::{ArrangementClass, PaperClass};
use super::params::{HullScratch, TwoBoxDims, TwoBoxError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;

/// Smallest sampled box dimension, units of l1.
pub const CENSUS_DIM_MIN: f64 = 0.02;
/// Largest sampled box dimension, units of l1.
pub const CENSUS_DIM_MAX: f64 = 20.0;
/// Samples per deterministic chunk (one RNG stream each).
pub const CENSUS_CHUNK: u64 = 8192;

/// Most samples a census takes (its memory does not grow with them; its time does, about
/// 2 s per 10⁶ samples on two cores).
pub const MAX_CENSUS_SAMPLES: u64 = 1_000_000_000;

/// What to sample: how many arrangements, the seed, and the largest angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CensusOptions {
    samples: u64,
    seed: u64,
    theta_max: f64,
    dims: Option<TwoBoxDims>,
}

impl CensusOptions {
    /// Validates `samples` ≥ 1 and `theta_max` ∈ (0, π/2] radians (the paper's choice is
    /// π/4; the full chart is π/2). Errors name `samples` or `theta_max`.
    pub fn new(samples: u64, seed: u64, theta_max: f64) -> Result<Self, TwoBoxError> {
        if samples == 0 {
            return Err(TwoBoxError::invalid("samples", "must be at least 1, got 0"));
        }
        if samples > MAX_CENSUS_SAMPLES {
            return Err(TwoBoxError::invalid(
                "samples",
                format!("must be at most {MAX_CENSUS_SAMPLES}, got {samples}"),
            ));
        }
        if !theta_max.is_finite() || theta_max <= 0.0 || theta_max > FRAC_PI_2 {
            return Err(TwoBoxError::invalid(
                "theta_max",
                format!("must be an angle in (0, π/2] rad, got {theta_max}"),
            ));
        }
        Ok(Self {
            samples,
            seed,
            theta_max,
            dims: None,
        })
    }

    /// The same census for one fixed pair of boxes: only (p, θ) is sampled.
    pub fn with_fixed_dims(mut self, dims: TwoBoxDims) -> Self {
        self.dims = Some(dims);
        self
    }

    /// The fixed box dimensions, if the census samples only (p, θ).
    pub fn fixed_dims(&self) -> Option<TwoBoxDims> {
        self.dims
    }

    /// Number of sampled arrangements.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The seed of the sampling.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Largest sampled θ, radians (exclusive).
    pub fn theta_max(&self) -> f64 {
        self.theta_max
    }
}

/// One sampled arrangement: box dimensions (units of l1) and contact (p in units of l1,
/// θ in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Width of box A.
    pub w1: f64,
    /// Length of box B.
    pub l2: f64,
    /// Width of box B.
    pub w2: f64,
    /// Distance from the contact to a3.
    pub p: f64,
    /// Angle of b1b4 to A's edge, degrees.
    pub theta_deg: f64,
}

/// The smallest and largest value of one quantity over the samples of a class.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    /// Smallest value seen.
    pub min: f64,
    /// Largest value seen.
    pub max: f64,
}

impl Range {
    fn point(x: f64) -> Self {
        Self { min: x, max: x }
    }

    fn merge(&mut self, other: Range) {
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }
}

/// Ranges of the sample coordinates over one class (same units as [`Sample`]), plus the
/// ratios that decide most classes: B's size relative to A's edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampleRanges {
    /// w1 range.
    pub w1: Range,
    /// l2 range.
    pub l2: Range,
    /// w2 range.
    pub w2: Range,
    /// p range.
    pub p: Range,
    /// θ range, degrees.
    pub theta_deg: Range,
}

impl SampleRanges {
    fn point(s: &Sample) -> Self {
        Self {
            w1: Range::point(s.w1),
            l2: Range::point(s.l2),
            w2: Range::point(s.w2),
            p: Range::point(s.p),
            theta_deg: Range::point(s.theta_deg),
        }
    }

    fn merge(&mut self, o: &SampleRanges) {
        self.w1.merge(o.w1);
        self.l2.merge(o.l2);
        self.w2.merge(o.w2);
        self.p.merge(o.p);
        self.theta_deg.merge(o.theta_deg);
    }
}

/// One class found by the census.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCount {
    /// The hull corners, counter-clockwise from the smallest name.
    pub hull: ArrangementClass,
    /// The paper's label, when it is one of the nine printed classes.
    pub paper_label: Option<PaperClass>,
    /// Number of samples in the class.
    pub count: u64,
    /// The first sample (in sampling order) that fell in the class.
    pub example: Sample,
    /// Ranges of the samples in the class.
    pub ranges: SampleRanges,
}

/// The result of [`census`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Census {
    /// Number of sampled arrangements.
    pub samples: u64,
    /// The seed.
    pub seed: u64,
    /// Largest sampled θ, degrees (exclusive).
    pub theta_max_deg: f64,
    /// The fixed box dimensions, or `None` when they were sampled too.
    pub dims: Option<TwoBoxDims>,
    /// The classes found, most frequent first (ties: by sequence).
    pub classes: Vec<ClassCount>,
    /// The paper's classes that no sample fell in.
    pub paper_classes_not_found: Vec<PaperClass>,
}

/// Per-chunk tally: class → (count, first sample, ranges).
type Tally = BTreeMap<ArrangementClass, (u64, Sample, SampleRanges)>;

/// Draws one sample from `rng` (the census distribution).
pub(crate) fn draw_dims(rng: &mut ChaCha8Rng) -> TwoBoxDims {
    let (lo, hi) = (CENSUS_DIM_MIN.ln(), CENSUS_DIM_MAX.ln());
    let w1 = rng.gen_range(lo..hi).exp();
    let l2 = rng.gen_range(lo..hi).exp();
    let w2 = rng.gen_range(lo..hi).exp();
    TwoBoxDims::new(w1, l2, w2).expect("census dimensions are within the valid range")
}

fn run_chunk(opts: &CensusOptions, chunk: u64) -> Tally {
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    rng.set_stream(chunk);
    let start = chunk * CENSUS_CHUNK;
    let n = CENSUS_CHUNK.min(opts.samples - start);
    let mut tally = Tally::new();
    let mut scratch = HullScratch::default();
    let mut names = Vec::with_capacity(8);
    for _ in 0..n {
        let dims = match opts.dims {
            Some(d) => d,
            None => draw_dims(&mut rng),
        };
        let p = rng.gen_range(0.0..=1.0);
        let theta = rng.gen_range(0.0..opts.theta_max);
        dims.vertices(p, theta).hull_with(&mut scratch);
        names.clear();
        names.extend(scratch.names());
        let class = ArrangementClass::canonical(&names);
        let sample = Sample {
            w1: dims.w1(),
            l2: dims.l2(),
            w2: dims.w2(),
            p,
            theta_deg: theta.to_degrees(),
        };
        match tally.get_mut(&class) {
            Some((count, _, ranges)) => {
                *count += 1;
                ranges.merge(&SampleRanges::point(&sample));
            }
            None => {
                tally.insert(class, (1, sample, SampleRanges::point(&sample)));
            }
        }
    }
    tally
}

/// Counts the arrangement classes of `opts.samples()` random two-box arrangements (see the
/// module docs for the distribution). Deterministic in (samples, seed, θmax); runs the
/// chunks in parallel with rayon.
pub fn census(opts: &CensusOptions) -> Census {
    let chunks = opts.samples.div_ceil(CENSUS_CHUNK);
    // Reduced as the chunks finish, in chunk order (rayon's reduce keeps the order of an
    // indexed iterator), so memory does not grow with the samples and the example of each
    // class is its first in chunk order, whatever the thread count.
    let total = (0..chunks)
        .into_par_iter()
        .map(|k| run_chunk(opts, k))
        .reduce(Tally::new, |mut total, tally| {
            for (class, (count, sample, ranges)) in tally {
                match total.get_mut(&class) {
                    Some((c, _, r)) => {
                        *c += count;
                        r.merge(&ranges);
                    }
                    None => {
                        total.insert(class, (count, sample, ranges));
                    }
                }
            }
            total
        });
    let mut classes: Vec<ClassCount> = total
        .into_iter()
        .map(|(hull, (count, example, ranges))| ClassCount {
            paper_label: hull.paper_label(),
            hull,
            count,
            example,
            ranges,
        })
        .collect();
    classes.sort_by(|a, b| b.count.cmp(&a.count).then_with(|| a.hull.cmp(&b.hull)));
    let paper_classes_not_found = PaperClass::ALL
        .into_iter()
        .filter(|pc| !classes.iter().any(|c| c.paper_label == Some(*pc)))
        .collect();
    Census {
        samples: opts.samples,
        seed: opts.seed,
        theta_max_deg: opts.theta_max.to_degrees(),
        dims: opts.dims,
        classes,
        paper_classes_not_found,
    }
}
