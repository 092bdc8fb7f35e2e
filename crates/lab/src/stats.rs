//! Statistics of trial outcomes.

/// The normal quantile of a two-sided 95 % interval, z = Φ⁻¹(0.975).
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval (Wilson 1927; Newcombe 1998, method 3, without continuity
/// correction) for `successes` out of `n` at normal quantile `z`: (lower, upper), each in
/// [0, 1]. With `n` = 0 it is the whole (0, 1).
pub fn wilson(successes: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let k = successes.min(n) as f64;
    let n = n as f64;
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    let lo = if k == 0.0 { 0.0 } else { centre - half };
    let hi = if k == n { 1.0 } else { centre + half };
    (lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0))
}

/// [`wilson`] at 95 %.
pub fn wilson95(successes: u64, n: u64) -> (f64, f64) {
    wilson(successes, n, Z95)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newcombe (1998), *Two-sided confidence intervals for the single proportion*, Stat.
    /// Med. 17:857–872, Table I, method 3 (the Wilson score interval), to 4 decimals.
    #[test]
    fn matches_newcombe_table() {
        for (k, n, lo, hi) in [
            (81, 263, 0.2553, 0.3662),
            (15, 148, 0.0624, 0.1605),
            (0, 20, 0.0, 0.1611),
            (1, 29, 0.0061, 0.1718),
        ] {
            let (a, b) = wilson95(k, n);
            assert!((a - lo).abs() < 5e-5, "{k}/{n}: lower {a} vs {lo}");
            assert!((b - hi).abs() < 5e-5, "{k}/{n}: upper {b} vs {hi}");
        }
    }

    #[test]
    fn all_successes_reach_one_and_none_is_uninformative() {
        let (lo, hi) = wilson95(10, 10);
        assert_eq!(hi, 1.0);
        assert!((lo - 0.7225).abs() < 5e-5, "{lo}");
        assert_eq!(wilson95(0, 0), (0.0, 1.0));
    }
}
