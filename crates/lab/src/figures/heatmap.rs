//! Heat map with colour bar, overlay path and labelled marks.

use super::colormap::{viridis, NO_DATA};
use super::layout::{
    self, fit_size, legend, marker, measure, place_box, text, LabelBox, Marker, Rect, Symbol,
    Theme, LABEL_SIZE, MARGIN, SMALL_SIZE, TEXT, TICK_SIZE,
};
use super::output::Figure;
use super::ticks::Ticks;
use super::{Axes, FigureError, Grid};
use plotters::coord::Shift;
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

pub(crate) struct Heatmap<'a> {
    pub grid: &'a Grid,
    pub axes: &'a Axes,
    pub overlay: Option<&'a [(f64, f64)]>,
    pub marks: &'a [(f64, f64, String)],
}

const BAR_W: f64 = 24.0;
const BAR_GAP: f64 = 22.0;
const MARK_COLOR: RGBColor = RGBColor(228, 26, 28);
const HALO: RGBColor = RGBColor(15, 15, 15);
const NO_DATA_LABEL: &str = "no data";

/// The colour-bar range: the finite range of the grid, widened when it is a single value.
fn z_range(grid: &Grid) -> (f64, f64) {
    match grid.finite_range() {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi > lo => (lo, hi),
        Some((v, _)) => {
            let d = if v == 0.0 { 0.5 } else { v.abs() * 0.05 };
            (v - d, v + d)
        }
    }
}

/// For each of `n_out` output pixels along an axis of `n_in` cells, the half-open cell range
/// it shows: the nearest cell when magnifying, the cells under the pixel when minifying.
fn cell_ranges(n_in: usize, n_out: usize) -> Vec<(usize, usize)> {
    let k = n_in as f64 / n_out as f64;
    (0..n_out)
        .map(|o| {
            if n_in <= n_out {
                let c = (((o as f64 + 0.5) * k) as usize).min(n_in - 1);
                (c, c + 1)
            } else {
                let a = ((o as f64 * k).round() as usize).min(n_in - 1);
                let b = (((o + 1) as f64 * k).round() as usize).clamp(a + 1, n_in);
                (a, b)
            }
        })
        .collect()
}

/// The grid resampled to `w × h` pixels, row 0 at the top; each pixel the mean of the finite
/// cells it covers (NaN when none).
fn resample(grid: &Grid, w: usize, h: usize) -> Vec<f64> {
    let cols = cell_ranges(grid.nx, w);
    let rows = cell_ranges(grid.ny, h);
    let mut out = Vec::with_capacity(w * h);
    for py in 0..h {
        // Pixel row 0 is the top of the plot, i.e. the last grid rows.
        let (r0, r1) = rows[h - 1 - py];
        for &(c0, c1) in &cols {
            if r1 - r0 == 1 && c1 - c0 == 1 {
                out.push(grid.z[r0 * grid.nx + c0]);
                continue;
            }
            let (mut sum, mut n) = (0.0, 0u32);
            for iy in r0..r1 {
                for &v in &grid.z[iy * grid.nx + c0..iy * grid.nx + c1] {
                    if v.is_finite() {
                        sum += v;
                        n += 1;
                    }
                }
            }
            out.push(if n > 0 { sum / n as f64 } else { f64::NAN });
        }
    }
    out
}

fn rgb_image(values: impl Iterator<Item = f64>, lo: f64, hi: f64) -> Vec<u8> {
    let span = hi - lo;
    let mut buf = Vec::new();
    for v in values {
        let (r, g, b) = if v.is_finite() {
            viridis((v - lo) / span)
        } else {
            NO_DATA
        };
        buf.extend_from_slice(&[r, g, b]);
    }
    buf
}

fn blit<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: Rect,
    buf: Vec<u8>,
) -> Result<(), FigureError> {
    let size = (r.w() as u32, r.h() as u32);
    let elem = BitMapElement::with_owned_buffer((r.l, r.t), size, buf)
        .ok_or_else(|| FigureError::Plot("heat map buffer size mismatch".to_owned()))?;
    root.draw(&elem)?;
    Ok(())
}

impl Figure for Heatmap<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<(), FigureError> {
        let g = self.grid;
        let (w, h) = root.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let top = layout::title(root, th, &self.axes.title)?;

        // Colour bar block on the right: gap, bar, ticks, labels, description.
        let (zlo, zhi) = z_range(g);
        let z_ticks = Ticks::new(zlo, zhi, 7);
        let mut zw = 0;
        for &v in &z_ticks.values {
            zw = zw.max(measure(root, th, &z_ticks.label(v), TICK_SIZE)?.0);
        }
        let desc_h = th.px(0.85 * LABEL_SIZE);
        let mut block = th.px(BAR_GAP + BAR_W + 6.0 + 5.0) + zw + th.px(MARGIN);
        if !self.axes.z_label.is_empty() {
            block += th.px(12.0) + desc_h;
        }
        let holes = g.z.iter().any(|v| !v.is_finite());
        if holes {
            let no_data_w = measure(root, th, NO_DATA_LABEL, SMALL_SIZE)?.0;
            block = block.max(th.px(BAR_GAP + BAR_W + 6.0 + MARGIN) + no_data_w);
        }
        let outer = Rect {
            l: th.px(MARGIN),
            t: top,
            r: w - block,
            b: h - th.px(MARGIN),
        };

        let (frame, ax) = layout::fit_frame(
            root,
            th,
            outer,
            (g.x_min, g.x_max),
            (g.y_min, g.y_max),
            (&self.axes.x_label, &self.axes.y_label),
        )?;
        let rect = frame.rect;

        // The map, as one image.
        let values = resample(g, rect.w() as usize, rect.h() as usize);
        blit(root, rect, rgb_image(values.into_iter(), zlo, zhi))?;
        layout::axes(root, th, &frame, &ax, false)?;

        // Overlay path.
        let mut busy: Vec<(i32, i32)> = Vec::new();
        let mut entries = Vec::new();
        let start_m = Marker::Circle {
            fill: WHITE,
            edge: HALO,
        };
        let end_m = Marker::Square {
            fill: WHITE,
            edge: HALO,
        };
        let mut ends = Vec::new();
        if let Some(path) = self.overlay {
            let runs = frame.map_polyline(path);
            for run in &runs {
                root.draw(&PathElement::new(run.clone(), th.line(HALO, 5.0)))?;
            }
            for run in &runs {
                root.draw(&PathElement::new(run.clone(), th.line(WHITE, 2.5)))?;
                busy.extend_from_slice(run);
            }
            if !runs.is_empty() {
                entries.push((
                    "path".to_owned(),
                    Symbol::Line {
                        color: WHITE,
                        width: 2.5,
                        halo: Some(HALO),
                        dot: false,
                    },
                ));
            }
            let mut finite = path
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            let first = finite.next();
            let last = finite.next_back();
            // (point, marker, radius, legend label); only those inside the plot are drawn.
            // The end square is larger than a mark's cross, so both show when a path ends at
            // a mark.
            let candidates = [(first, start_m, 6.5, "start"), (last, end_m, 7.5, "end")];
            for (p, m, radius, label) in candidates {
                let Some(p) = p else { continue };
                let q = frame.map(p);
                if rect.contains(q) {
                    ends.push((q, m, radius));
                    entries.push((label.to_owned(), Symbol::Marker(m)));
                }
            }
        }
        for &(q, m, radius) in &ends {
            marker(root, th, m, q, radius)?;
        }

        // Marks.
        let mark_m = Marker::Cross {
            color: MARK_COLOR,
            halo: WHITE,
        };
        let marks: Vec<((i32, i32), &str)> = self
            .marks
            .iter()
            .filter(|(x, y, _)| x.is_finite() && y.is_finite())
            .map(|(x, y, l)| (frame.map((*x, *y)), l.as_str()))
            .filter(|(q, _)| rect.contains(*q))
            .collect();
        for &(q, _) in &marks {
            marker(root, th, mark_m, q, 5.0)?;
            busy.push(q);
        }
        let legend_rect = legend(root, th, rect, &entries, &busy, &[])?;

        let mut taken: Vec<Rect> = legend_rect.into_iter().collect();
        let r = th.px(8.0);
        taken.extend(marks.iter().map(|&((x, y), _)| Rect {
            l: x - r,
            t: y - r,
            r: x + r,
            b: y + r,
        }));
        for &((x, y), _, _) in &ends {
            taken.push(Rect {
                l: x - r,
                t: y - r,
                r: x + r,
                b: y + r,
            });
        }
        let inner = Rect {
            l: rect.l + th.px(3.0),
            t: rect.t + th.px(3.0),
            r: rect.r - th.px(3.0),
            b: rect.b - th.px(3.0),
        };
        for &(q, label) in &marks {
            if label.is_empty() {
                continue;
            }
            let size = LabelBox::measure(root, th, label, SMALL_SIZE)?;
            let placed = place_box(th, q, size, inner, &taken);
            taken.push(placed);
            LabelBox {
                rect: placed,
                text: label.to_owned(),
                size: SMALL_SIZE,
            }
            .draw(root, th)?;
        }

        // Colour bar.
        let bar = Rect {
            l: th.snap(rect.r + th.px(BAR_GAP)),
            t: rect.t,
            r: th.snap(rect.r + th.px(BAR_GAP + BAR_W)),
            b: rect.b,
        };
        let bh = bar.h().max(1) as usize;
        let column = (0..bh).map(|j| zhi - (j as f64 + 0.5) / bh as f64 * (zhi - zlo));
        let mut buf = Vec::with_capacity(bh * bar.w() as usize * 3);
        for row in rgb_image(column, zlo, zhi).chunks(3) {
            for _ in 0..bar.w() {
                buf.extend_from_slice(row);
            }
        }
        blit(root, bar, buf)?;
        layout::border(root, th, bar)?;
        let tick = th.px(6.0);
        let gap = th.px(5.0);
        let axis = th.line(layout::FRAME, 1.0);
        for &v in &z_ticks.values {
            let y = bar.b - ((v - zlo) / (zhi - zlo) * bar.h() as f64).round() as i32;
            root.draw(&PathElement::new(vec![(bar.r, y), (bar.r + tick, y)], axis))?;
            text(
                root,
                th,
                &z_ticks.label(v),
                TICK_SIZE,
                (bar.r + tick + gap, y),
                (HPos::Left, VPos::Center),
                false,
                TEXT,
            )?;
        }
        let z_size = fit_size(
            root,
            th,
            &self.axes.z_label,
            LABEL_SIZE,
            bar.h() + th.px(2.0 * MARGIN),
        )?;
        text(
            root,
            th,
            &self.axes.z_label,
            z_size,
            (
                bar.r + tick + gap + zw + th.px(12.0) + desc_h / 2,
                (bar.t + bar.b) / 2,
            ),
            (HPos::Center, VPos::Center),
            true,
            TEXT,
        )?;
        if holes {
            let sw = Rect {
                l: bar.l,
                t: bar.b + th.px(14.0),
                r: bar.r,
                b: bar.b + th.px(30.0),
            };
            let (r, gg, b) = NO_DATA;
            root.draw(&Rectangle::new(
                [(sw.l, sw.t), (sw.r, sw.b)],
                th.fill(RGBColor(r, gg, b), 1.0),
            ))?;
            layout::border(root, th, sw)?;
            text(
                root,
                th,
                NO_DATA_LABEL,
                SMALL_SIZE,
                (sw.r + th.px(6.0), (sw.t + sw.b) / 2),
                (HPos::Left, VPos::Center),
                false,
                TEXT,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_cover_all_cells() {
        for (n_in, n_out) in [(3, 10), (10, 3), (1000, 777), (600, 1500), (1, 5)] {
            let r = cell_ranges(n_in, n_out);
            assert_eq!(r.len(), n_out);
            assert!(r.iter().all(|&(a, b)| a < b && b <= n_in));
            if n_in > n_out {
                assert_eq!(r[0].0, 0);
                assert_eq!(r[n_out - 1].1, n_in);
                assert!(r.windows(2).all(|w| w[0].1 == w[1].0));
            }
        }
    }

    #[test]
    fn resample_averages_and_flips() {
        let g = Grid {
            x_min: 0.0,
            x_max: 2.0,
            y_min: 0.0,
            y_max: 2.0,
            nx: 2,
            ny: 2,
            z: vec![1.0, 3.0, f64::NAN, 5.0],
        };
        let one = resample(&g, 1, 1);
        assert_eq!(one, vec![3.0]);
        let two = resample(&g, 2, 2);
        assert!(two[0].is_nan()); // top-left is row 1, column 0
        assert_eq!(&two[1..], &[5.0, 1.0, 3.0]);
    }
}
