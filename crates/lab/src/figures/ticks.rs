//! Tick positions at "nice" steps (1, 2, 5 × 10ᵏ) and their labels.

/// Ticks inside `[lo, hi]` with a step chosen so that there are about `target` of them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ticks {
    pub values: Vec<f64>,
    step: f64,
}

impl Ticks {
    pub fn new(lo: f64, hi: f64, target: usize) -> Ticks {
        let span = hi - lo;
        if !(span.is_finite() && span > 0.0) {
            return Ticks {
                values: vec![lo],
                step: 1.0,
            };
        }
        let raw = span / target.max(1) as f64;
        let mag = 10f64.powf(raw.log10().floor());
        let norm = raw / mag;
        // The nice multiplier nearest to the raw step (on a log scale).
        let mult = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .min_by(|a: &f64, b: &f64| (a / norm).ln().abs().total_cmp(&(b / norm).ln().abs()))
            .unwrap_or(1.0);
        let step = mult * mag;
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        let values = (first..=last).map(|k| k as f64 * step).collect();
        Ticks { values, step }
    }

    /// Formats a tick value with as many decimals as the step needs; a proper minus sign;
    /// scientific notation for very large or very small magnitudes.
    pub fn label(&self, v: f64) -> String {
        format_with_step(v, self.step, self.max_abs())
    }

    fn max_abs(&self) -> f64 {
        self.values.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
    }
}

fn format_with_step(v: f64, step: f64, max_abs: f64) -> String {
    let step_exp = step.abs().log10().floor() as i32;
    let s = if max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-3) {
        let max_exp = max_abs.log10().floor() as i32;
        let decimals = (max_exp - step_exp).max(0) as usize;
        if v == 0.0 {
            "0".to_owned()
        } else {
            let s = format!("{:.*e}", decimals, v);
            // 1.50e5 -> 1.5×10⁵
            match s.split_once('e') {
                Some((m, e)) => format!("{}×10{}", trim_zeros(m), superscript(e)),
                None => s,
            }
        }
    } else {
        let decimals = (-step_exp).max(0) as usize;
        let s = format!("{:.*}", decimals, v);
        trim_zeros(&s).to_owned()
    };
    let s = if s == "-0" { "0".to_owned() } else { s };
    s.replace('-', "\u{2212}")
}

fn superscript(digits: &str) -> String {
    digits
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            c => c,
        })
        .collect()
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        let t = Ticks::new(0.0, 1.0, 5);
        assert_eq!(t.values.len(), 6);
        assert_eq!(t.label(0.2), "0.2");
        assert_eq!(t.label(1.0), "1");
        let t = Ticks::new(-3.2, 3.2, 6);
        assert_eq!(t.label(-2.0), "\u{2212}2");
        assert!(t.values.iter().all(|v| (-3.2..=3.2).contains(v)));
        let t = Ticks::new(-1e-9, 0.5, 5);
        assert_eq!(t.label(t.values[0]), "0");
        let t = Ticks::new(0.0, 3e6, 4);
        assert_eq!(t.label(1e6), "1×10⁶");
        let t = Ticks::new(-2e-4, 3e-4, 5);
        assert_eq!(t.label(-1e-4), "\u{2212}1×10⁻⁴");
        assert_eq!(t.label(3e-4), "3×10⁻⁴");
        let t = Ticks::new(1e6, 4e6, 6);
        assert_eq!(t.label(1.5e6), "1.5×10⁶");
        let t = Ticks::new(0.0, std::f64::consts::PI, 6);
        assert_eq!(t.label(t.values[1]), "0.5");
    }
}
