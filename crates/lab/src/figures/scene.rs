//! Scenes of labelled polygons at equal aspect ratio, with dashed outlines.

use super::layout::{
    self, dashed, plot_rect, x_ticks, AxesLayout, Frame, LabelBox, Rect, Theme, MARGIN,
};
use super::output::Figure;
use super::ticks::Ticks;
use super::{palette, Axes, FigureError, Shape};
use plotters::coord::Shift;
use plotters::prelude::*;

pub(crate) struct Scene<'a> {
    pub shapes: &'a [Shape],
    pub outlines: &'a [Vec<(f64, f64)>],
    pub axes: &'a Axes,
}

const OUTLINE: RGBColor = RGBColor(60, 60, 60);
const SHAPE_LABEL_SIZE: f64 = 17.0;

/// Area centroid of a simple polygon (vertex mean when the area vanishes).
fn centroid(v: &[(f64, f64)]) -> (f64, f64) {
    let n = v.len();
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (v[i], v[(i + 1) % n]);
        let c = p.0 * q.1 - q.0 * p.1;
        a += c;
        cx += (p.0 + q.0) * c;
        cy += (p.1 + q.1) * c;
    }
    let scale = v
        .iter()
        .fold(0.0f64, |m, p| m.max(p.0.abs()).max(p.1.abs()))
        .max(1e-300);
    if a.abs() > 1e-12 * scale * scale {
        (cx / (3.0 * a), cy / (3.0 * a))
    } else {
        let k = n.max(1) as f64;
        (
            v.iter().map(|p| p.0).sum::<f64>() / k,
            v.iter().map(|p| p.1).sum::<f64>() / k,
        )
    }
}

/// Widens `(x, y)` ranges symmetrically so one data unit has the same length in pixels on
/// both axes of `rect`.
pub(crate) fn equal_aspect(x: (f64, f64), y: (f64, f64), rect: Rect) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (rect.w().max(1) as f64, rect.h().max(1) as f64);
    let u = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let (cx, cy) = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
    (
        (cx - u * w / 2.0, cx + u * w / 2.0),
        (cy - u * h / 2.0, cy + u * h / 2.0),
    )
}

impl Figure for Scene<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<(), FigureError> {
        let (w, h) = root.dim_in_pixel();
        let top = layout::title(root, th, &self.axes.title)?;
        let pts = self
            .shapes
            .iter()
            .flat_map(|s| s.vertices.iter())
            .chain(self.outlines.iter().flatten())
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let bbox = pts.fold(None, |acc: Option<(f64, f64, f64, f64)>, p| {
            Some(match acc {
                None => (p.0, p.1, p.0, p.1),
                Some((a, b, c, d)) => (a.min(p.0), b.min(p.1), c.max(p.0), d.max(p.1)),
            })
        });
        let (x0, y0, x1, y1) = bbox.unwrap_or((0.0, 0.0, 1.0, 1.0));
        let span = (x1 - x0).max(y1 - y0);
        let pad = if span > 0.0 {
            span * 0.06
        } else {
            x0.abs().max(y0.abs()).max(1.0) * 0.1
        };
        let data = ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad));

        let outer = Rect {
            l: th.px(MARGIN),
            t: top,
            r: w as i32 - th.px(MARGIN + 6.0),
            b: h as i32 - th.px(MARGIN),
        };
        let targets = |r: Rect| {
            let per = th.s * 95.0;
            (
                (r.w() as f64 / per).round().clamp(3.0, 12.0) as usize,
                (r.h() as f64 / per).round().clamp(2.0, 12.0) as usize,
            )
        };
        let mut ranges = data;
        let mut ax = AxesLayout {
            x_ticks: Ticks::new(data.0 .0, data.0 .1, 6),
            y_ticks: Ticks::new(data.1 .0, data.1 .1, 5),
            x_label: &self.axes.x_label,
            y_label: &self.axes.y_label,
        };
        let mut rect = outer;
        for _ in 0..3 {
            rect = plot_rect(root, th, outer, &ax)?;
            ranges = equal_aspect(data.0, data.1, rect);
            let (tx, ty) = targets(rect);
            ax.x_ticks = x_ticks(root, th, ranges.0, tx, rect.w())?;
            ax.y_ticks = Ticks::new(ranges.1 .0, ranges.1 .1, ty);
        }
        layout::check_room(rect)?;
        let frame = Frame {
            rect,
            x: ranges.0,
            y: ranges.1,
        };
        layout::axes(root, th, &frame, &ax, true)?;

        for s in self.shapes {
            let v: Vec<(f64, f64)> = s
                .vertices
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            if v.is_empty() {
                continue;
            }
            let (r, g, b) = palette(s.color);
            let color = RGBColor(r, g, b);
            let px: Vec<(i32, i32)> = v.iter().map(|p| frame.map(*p)).collect();
            if s.filled && px.len() >= 3 {
                root.draw(&Polygon::new(px.clone(), th.fill(color, 0.28)))?;
            }
            let mut closed = px.clone();
            closed.push(px[0]);
            root.draw(&PathElement::new(closed, th.line(color, 2.0)))?;
        }
        for o in self.outlines {
            for run in frame.map_polyline(o) {
                dashed(root, th, &run, th.line(OUTLINE, 1.5), 8.0, 5.0)?;
            }
        }
        for s in self.shapes {
            let v: Vec<(f64, f64)> = s
                .vertices
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            if v.is_empty() || s.label.is_empty() {
                continue;
            }
            // A translucent box keeps the label readable over outlines and paths.
            let (bw, bh) = LabelBox::measure(root, th, &s.label, SHAPE_LABEL_SIZE)?;
            let (cx, cy) = frame.map(centroid(&v));
            LabelBox {
                rect: Rect {
                    l: cx - bw / 2,
                    t: cy - bh / 2,
                    r: cx - bw / 2 + bw,
                    b: cy - bh / 2 + bh,
                },
                text: s.label.clone(),
                size: SHAPE_LABEL_SIZE,
            }
            .draw(root, th)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centroid_of_square_and_segment() {
        let sq = [(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (1.0, 3.0)];
        assert_eq!(centroid(&sq), (2.0, 2.0));
        assert_eq!(centroid(&[(0.0, 0.0), (2.0, 0.0)]), (1.0, 0.0));
    }

    #[test]
    fn aspect_is_equal() {
        let r = Rect {
            l: 0,
            t: 0,
            r: 800,
            b: 400,
        };
        let (x, y) = equal_aspect((0.0, 1.0), (0.0, 1.0), r);
        assert!(((x.1 - x.0) / 800.0 - (y.1 - y.0) / 400.0).abs() < 1e-12);
        assert!(x.0 <= 0.0 && x.1 >= 1.0 && y.0 <= 0.0 && y.1 >= 1.0);
    }
}
