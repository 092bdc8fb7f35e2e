//! Line plots with a legend and labelled vertical marker lines.

use super::layout::{self, dashed, legend, LabelBox, Rect, Symbol, Theme, MARGIN, SMALL_SIZE};
use super::output::Figure;
use super::{palette, Axes, FigureError, Series};
use plotters::coord::Shift;
use plotters::prelude::*;

pub(crate) struct LinePlot<'a> {
    pub series: &'a [Series],
    pub axes: &'a Axes,
    pub vlines: &'a [(f64, String)],
}

/// Series with at most this many points also get a dot at each point.
const DOTS_UP_TO: usize = 40;
const LINE_W: f64 = 2.5;
const VLINE: RGBColor = RGBColor(90, 90, 90);

/// `lo..hi` padded by `pad` of its span on each side; a degenerate range is widened.
fn padded((lo, hi): (f64, f64), pad: f64) -> (f64, f64) {
    if hi > lo {
        let d = (hi - lo) * pad;
        (lo - d, hi + d)
    } else {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - d, hi + d)
    }
}

fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Points along the runs at most `step` pixels apart (for legend placement).
fn densify(runs: &[Vec<(i32, i32)>], step: f64, out: &mut Vec<(i32, i32)>) {
    for run in runs {
        out.extend(run.first().copied());
        for w in run.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (((b.0 - a.0).pow(2) + (b.1 - a.1).pow(2)) as f64).sqrt();
            let n = (len / step).ceil().max(1.0) as i32;
            for k in 1..=n {
                out.push((a.0 + (b.0 - a.0) * k / n, a.1 + (b.1 - a.1) * k / n));
            }
        }
    }
}

impl Figure for LinePlot<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<(), FigureError> {
        let (w, h) = root.dim_in_pixel();
        let top = layout::title(root, th, &self.axes.title)?;
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let xs = all()
            .filter(|p| p.1.is_finite())
            .map(|p| p.0)
            .chain(self.vlines.iter().map(|v| v.0));
        let x_range = padded(extent(xs).unwrap_or((0.0, 1.0)), 0.02);
        let ys = all().filter(|p| p.0.is_finite()).map(|p| p.1);
        let y_range = padded(extent(ys).unwrap_or((0.0, 1.0)), 0.06);

        let outer = Rect {
            l: th.px(MARGIN),
            t: top,
            r: w as i32 - th.px(MARGIN + 6.0),
            b: h as i32 - th.px(MARGIN),
        };
        let (frame, ax) = layout::fit_frame(
            root,
            th,
            outer,
            x_range,
            y_range,
            (&self.axes.x_label, &self.axes.y_label),
        )?;
        let rect = frame.rect;
        layout::axes(root, th, &frame, &ax, true)?;

        // Vertical marker lines and their labels, stacked at the top where they would collide.
        let mut label_boxes: Vec<Rect> = Vec::new();
        let mut label_texts: Vec<&str> = Vec::new();
        for (x, label) in self.vlines {
            if !x.is_finite() {
                continue;
            }
            let px = frame.map((*x, y_range.0)).0;
            if !(rect.l..=rect.r).contains(&px) {
                continue;
            }
            dashed(
                root,
                th,
                &[(px, rect.t), (px, rect.b)],
                th.line(VLINE, 1.5),
                7.0,
                4.0,
            )?;
            if label.is_empty() {
                continue;
            }
            let (bw, bh) = LabelBox::measure(root, th, label, SMALL_SIZE)?;
            let gap = th.px(4.0);
            let mut placed = None;
            for k in 0..8 {
                let t = rect.t + gap + k * (bh + th.px(3.0));
                let right = Rect {
                    l: px + gap,
                    t,
                    r: px + gap + bw,
                    b: t + bh,
                };
                let left = Rect {
                    l: px - gap - bw,
                    t,
                    r: px - gap,
                    b: t + bh,
                };
                let fits = |r: &Rect| {
                    r.l >= rect.l && r.r <= rect.r && !label_boxes.iter().any(|o| o.overlaps(r))
                };
                if fits(&right) {
                    placed = Some(right);
                    break;
                }
                if fits(&left) {
                    placed = Some(left);
                    break;
                }
            }
            let placed = placed.unwrap_or(Rect {
                l: (px + gap).min(rect.r - bw),
                t: rect.t + gap,
                r: (px + gap).min(rect.r - bw) + bw,
                b: rect.t + gap + bh,
            });
            label_boxes.push(placed);
            label_texts.push(label);
        }

        // Series.
        let mut busy = Vec::new();
        let mut entries = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            let (r, g, b) = palette(i);
            let color = RGBColor(r, g, b);
            let runs = frame.map_polyline(&s.points);
            for run in &runs {
                if run.len() > 1 {
                    root.draw(&PathElement::new(run.clone(), th.line(color, LINE_W)))?;
                }
            }
            let finite = s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .count();
            let dots = finite <= DOTS_UP_TO;
            if dots {
                for p in s
                    .points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                {
                    let q = frame.map(*p);
                    if rect.contains(q) {
                        root.draw(&Circle::new(q, th.px(3.5) as u32, th.fill(color, 1.0)))?;
                    }
                }
            }
            densify(&runs, th.s * 8.0, &mut busy);
            if !s.name.is_empty() {
                entries.push((
                    s.name.clone(),
                    Symbol::Line {
                        color,
                        width: LINE_W,
                        halo: None,
                        dot: dots,
                    },
                ));
            }
        }
        for (b, label) in label_boxes.iter().zip(&label_texts) {
            LabelBox {
                rect: *b,
                text: (*label).to_owned(),
                size: SMALL_SIZE,
            }
            .draw(root, th)?;
        }
        legend(root, th, rect, &entries, &busy, &label_boxes)?;
        Ok(())
    }
}
