//! Shared drawing machinery: the output scale, text placement that looks the same in both
//! backends, plot frames with ticks and axis labels, legends and label boxes.
//!
//! plotters is used as a 2-D drawing layer only: every element is placed in device pixels
//! on the root area, so layout (and "no clipped text") is under this module's control.

use super::font::FAMILY;
use super::ticks::Ticks;
use super::FigureError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle, FontTransform};

/// Logical figure size (PNG pixels, SVG user units).
pub(crate) const WIDTH: u32 = 1000;
pub(crate) const HEIGHT: u32 = 750;

/// Font sizes in plotters' units (ascender-to-descender height in logical pixels).
pub(crate) const TITLE_SIZE: f64 = 25.0;
pub(crate) const LABEL_SIZE: f64 = 20.0;
pub(crate) const TICK_SIZE: f64 = 16.5;
pub(crate) const SMALL_SIZE: f64 = 15.5;

/// Outer margin around the figure content, logical pixels.
pub(crate) const MARGIN: f64 = 14.0;
const TICK_LEN: f64 = 6.0;
const TICK_GAP: f64 = 5.0;
const DESC_GAP: f64 = 10.0;

pub(crate) const TEXT: RGBColor = RGBColor(20, 20, 20);
pub(crate) const FRAME: RGBColor = RGBColor(40, 40, 40);
pub(crate) const GRID: RGBColor = RGBColor(226, 226, 226);

/// SVG `font-size` is plotters' size / 1.24 while the bitmap renderer scales the font so that
/// ascender − descender equals the size; for DejaVu Sans (ascent 1901, descent 483, 2048 units
/// per em) this factor makes the SVG glyphs as large as the PNG ones and as the layout assumes.
const SVG_FONT_FACTOR: f64 = 1.24 * 2048.0 / (1901.0 + 483.0);

/// How a figure is being rendered: `s` device pixels per logical pixel and whether the target
/// is the raster (PNG) backend.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Theme {
    pub s: f64,
    pub raster: bool,
}

impl Theme {
    /// A logical length in device pixels.
    pub fn px(&self, v: f64) -> i32 {
        (v * self.s).round() as i32
    }

    /// Rounds a device coordinate to a whole logical pixel, so 1-pixel frames stay crisp.
    pub fn snap(&self, v: i32) -> i32 {
        ((v as f64 / self.s).round() * self.s) as i32
    }

    /// A stroke width in device pixels, at least 1.
    pub fn stroke(&self, v: f64) -> u32 {
        (v * self.s).round().max(1.0) as u32
    }

    pub fn line(&self, color: RGBColor, width: f64) -> ShapeStyle {
        ShapeStyle {
            color: color.to_rgba(),
            filled: false,
            stroke_width: self.stroke(width),
        }
    }

    pub fn fill(&self, color: RGBColor, alpha: f64) -> ShapeStyle {
        ShapeStyle {
            color: color.mix(alpha),
            filled: true,
            stroke_width: 1,
        }
    }

    /// Text style for measuring (the size the layout assumes, in device pixels).
    fn measure_style(&self, size: f64) -> TextStyle<'static> {
        TextStyle::from(FontDesc::new(
            FontFamily::Name(FAMILY),
            size * self.s,
            FontStyle::Normal,
        ))
    }
}

/// Axis-aligned device-pixel rectangle, `r` and `b` exclusive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub l: i32,
    pub t: i32,
    pub r: i32,
    pub b: i32,
}

impl Rect {
    pub fn w(&self) -> i32 {
        self.r - self.l
    }
    pub fn h(&self) -> i32 {
        self.b - self.t
    }
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.l < o.r && o.l < self.r && self.t < o.b && o.t < self.b
    }
    pub fn contains_rect(&self, o: &Rect) -> bool {
        o.l >= self.l && o.r <= self.r && o.t >= self.t && o.b <= self.b
    }
    pub fn contains(&self, (x, y): (i32, i32)) -> bool {
        x >= self.l && x < self.r && y >= self.t && y < self.b
    }
}

/// A plot frame: the data ranges mapped onto a device-pixel rectangle (y up).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub rect: Rect,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

impl Frame {
    pub fn map_f(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let r = &self.rect;
        (
            r.l as f64 + (x - self.x.0) / (self.x.1 - self.x.0) * r.w() as f64,
            r.b as f64 - (y - self.y.0) / (self.y.1 - self.y.0) * r.h() as f64,
        )
    }

    pub fn map(&self, p: (f64, f64)) -> (i32, i32) {
        let (x, y) = self.map_f(p);
        (x.round() as i32, y.round() as i32)
    }

    /// Maps a polyline, clipped to the frame, as device-pixel runs (one per visible piece).
    /// Non-finite points break the line.
    pub fn map_polyline(&self, pts: &[(f64, f64)]) -> Vec<Vec<(i32, i32)>> {
        let r = &self.rect;
        let bounds = (r.l as f64, r.t as f64, r.r as f64, r.b as f64);
        let mut runs: Vec<Vec<(i32, i32)>> = Vec::new();
        let mut cur: Vec<(i32, i32)> = Vec::new();
        let round = |(x, y): (f64, f64)| (x.round() as i32, y.round() as i32);
        let flush = |cur: &mut Vec<(i32, i32)>, runs: &mut Vec<Vec<(i32, i32)>>| {
            if !cur.is_empty() {
                runs.push(std::mem::take(cur));
            }
        };
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
                flush(&mut cur, &mut runs);
                continue;
            }
            match clip_segment(self.map_f(a), self.map_f(b), bounds) {
                Some((p, q, p_clipped, q_clipped)) => {
                    if p_clipped || cur.is_empty() {
                        flush(&mut cur, &mut runs);
                        cur.push(round(p));
                    }
                    cur.push(round(q));
                    if q_clipped {
                        flush(&mut cur, &mut runs);
                    }
                }
                None => flush(&mut cur, &mut runs),
            }
        }
        if pts.len() == 1 && pts[0].0.is_finite() && pts[0].1.is_finite() {
            let p = self.map(pts[0]);
            if r.contains(p) {
                cur.push(p);
            }
        }
        flush(&mut cur, &mut runs);
        runs
    }
}

/// A clipped segment: its ends and whether each was moved.
type Clipped = ((f64, f64), (f64, f64), bool, bool);

/// Liang–Barsky clipping of segment `p → q` to `(x0, y0, x1, y1)`; returns the clipped ends
/// and whether each end was moved.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    (x0, y0, x1, y1): (f64, f64, f64, f64),
) -> Option<Clipped> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let t = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    Some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
        t0 > 0.0,
        t1 < 1.0,
    ))
}

/// Device-pixel size `(width, height)` of `text` at `size`. The height is the visual height
/// of a line (cap top to descender), not plotters' box.
pub(crate) fn measure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    text: &str,
    size: f64,
) -> Result<(i32, i32), FigureError> {
    let h = th.px(0.85 * size);
    if text.is_empty() {
        return Ok((0, h));
    }
    let (w, _) = root.estimate_text_size(text, &th.measure_style(size))?;
    Ok((w as i32, h))
}

/// Draws `text` anchored at `pos` (device pixels). `rotated` turns it to read bottom to top
/// (anchors then refer to the unrotated text). Positions agree between SVG and PNG: the
/// bitmap font renderer draws glyphs higher than its layout box, which is corrected here.
#[allow(clippy::too_many_arguments)]
pub(crate) fn text<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    text: &str,
    size: f64,
    pos: (i32, i32),
    anchor: (HPos, VPos),
    rotated: bool,
    color: RGBColor,
) -> Result<(), FigureError> {
    if text.is_empty() {
        return Ok(());
    }
    let device = size * th.s * if th.raster { 1.0 } else { SVG_FONT_FACTOR };
    let mut font = FontDesc::new(FontFamily::Name(FAMILY), device, FontStyle::Normal);
    if rotated {
        font = font.transform(FontTransform::Rotate270);
    }
    let style = TextStyle::from(font)
        .color(&color)
        .pos(Pos::new(anchor.0, anchor.1));
    let (mut x, mut y) = pos;
    if th.raster {
        let k = match anchor.1 {
            VPos::Top => 0.15,
            VPos::Center => 0.20,
            VPos::Bottom => 0.07,
        };
        let d = (k * size * th.s).round() as i32;
        if rotated {
            x += d;
        } else {
            y += d;
        }
    }
    root.draw_text(text, &style, (x, y))?;
    Ok(())
}

/// `size`, reduced (down to 60 %) so that `text` fits in `max_w` device pixels if it can.
pub(crate) fn fit_size<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    text: &str,
    size: f64,
    max_w: i32,
) -> Result<f64, FigureError> {
    let w = measure(root, th, text, size)?.0;
    if w <= max_w || w == 0 {
        return Ok(size);
    }
    Ok((size * max_w as f64 / w as f64).max(size * 0.6))
}

/// Draws the title centred at the top (smaller if it is too long); returns the y just below.
pub(crate) fn title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    title: &str,
) -> Result<i32, FigureError> {
    let top = th.px(MARGIN);
    if title.is_empty() {
        return Ok(top);
    }
    let (w, _) = root.dim_in_pixel();
    let size = fit_size(root, th, title, TITLE_SIZE, w as i32 - 2 * th.px(MARGIN))?;
    text(
        root,
        th,
        title,
        size,
        (w as i32 / 2, top),
        (HPos::Center, VPos::Top),
        false,
        TEXT,
    )?;
    Ok(top + th.px(0.85 * TITLE_SIZE) + th.px(12.0))
}

/// What sits around a plot rectangle: tick labels and axis descriptions.
pub(crate) struct AxesLayout<'a> {
    pub x_ticks: Ticks,
    pub y_ticks: Ticks,
    pub x_label: &'a str,
    pub y_label: &'a str,
}

/// Target tick counts for a plot of `w × h` device pixels.
pub(crate) fn tick_targets(th: &Theme, w: i32, h: i32) -> (usize, usize) {
    let x = (w as f64 / (th.s * 110.0)).round().clamp(3.0, 10.0) as usize;
    let y = (h as f64 / (th.s * 75.0)).round().clamp(3.0, 10.0) as usize;
    (x, y)
}

/// Ticks for an x axis of `width` device pixels over `range`: about `target` of them, fewer
/// if their labels would crowd (less than one label's width of space between neighbours).
pub(crate) fn x_ticks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    range: (f64, f64),
    mut target: usize,
    width: i32,
) -> Result<Ticks, FigureError> {
    loop {
        let ticks = Ticks::new(range.0, range.1, target);
        let mut widest = 0;
        for &v in &ticks.values {
            widest = widest.max(measure(root, th, &ticks.label(v), TICK_SIZE)?.0);
        }
        let n = ticks.values.len() as i32;
        let needed = n * (widest + th.px(14.0)) * 3 / 2;
        if needed <= width || target <= 2 {
            return Ok(ticks);
        }
        target -= 1;
    }
}

/// Fits the axes of a plot over `x` × `y` (data units) into `outer`: tick counts follow the
/// rectangle they leave (two rounds), and the plot must keep at least 10 pixels each way.
pub(crate) fn fit_frame<'a, DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    outer: Rect,
    x: (f64, f64),
    y: (f64, f64),
    labels: (&'a str, &'a str),
) -> Result<(Frame, AxesLayout<'a>), FigureError> {
    let mut ax = AxesLayout {
        x_ticks: Ticks::new(x.0, x.1, 6),
        y_ticks: Ticks::new(y.0, y.1, 6),
        x_label: labels.0,
        y_label: labels.1,
    };
    for _ in 0..2 {
        let rect = plot_rect(root, th, outer, &ax)?;
        let (tx, ty) = tick_targets(th, rect.w(), rect.h());
        ax.x_ticks = x_ticks(root, th, x, tx, rect.w())?;
        ax.y_ticks = Ticks::new(y.0, y.1, ty);
    }
    let rect = plot_rect(root, th, outer, &ax)?;
    check_room(rect)?;
    Ok((Frame { rect, x, y }, ax))
}

/// Refuses a plot rectangle that the labels have squeezed below 10 pixels.
pub(crate) fn check_room(rect: Rect) -> Result<(), FigureError> {
    if rect.w() < 10 || rect.h() < 10 {
        return Err(FigureError::Plot(
            "labels leave no room for the plot".to_owned(),
        ));
    }
    Ok(())
}

/// The plot rectangle inside `outer` leaving room for ticks, tick labels and axis labels;
/// `outer.r` is the right edge available to the plot (tick labels may overhang it by half
/// their width, which is reserved).
pub(crate) fn plot_rect<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    outer: Rect,
    ax: &AxesLayout,
) -> Result<Rect, FigureError> {
    let tick_h = th.px(0.85 * TICK_SIZE);
    let mut y_w = 0;
    for v in &ax.y_ticks.values {
        y_w = y_w.max(measure(root, th, &ax.y_ticks.label(*v), TICK_SIZE)?.0);
    }
    let last_x = ax.x_ticks.values.last().copied().unwrap_or(0.0);
    let first_x = ax.x_ticks.values.first().copied().unwrap_or(0.0);
    let x_last_w = measure(root, th, &ax.x_ticks.label(last_x), TICK_SIZE)?.0;
    let x_first_w = measure(root, th, &ax.x_ticks.label(first_x), TICK_SIZE)?.0;
    let desc_h = th.px(0.85 * LABEL_SIZE);
    let tick = th.px(TICK_LEN + TICK_GAP);
    let mut l = outer.l + y_w + tick;
    if !ax.y_label.is_empty() {
        l += desc_h + th.px(DESC_GAP);
    }
    l = l.max(outer.l + x_first_w / 2);
    let mut b = outer.b - tick_h - tick;
    if !ax.x_label.is_empty() {
        b -= desc_h + th.px(DESC_GAP);
    }
    let t = outer.t + tick_h / 2 + th.px(2.0);
    let r = outer.r - x_last_w / 2;
    Ok(Rect {
        l: th.snap(l),
        t: th.snap(t),
        r: th.snap(r),
        b: th.snap(b),
    })
}

/// Draws grid lines (optional), the frame, ticks, tick labels and axis labels of `frame`.
pub(crate) fn axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    frame: &Frame,
    ax: &AxesLayout,
    grid: bool,
) -> Result<(), FigureError> {
    let r = frame.rect;
    let tick = th.px(TICK_LEN);
    let gap = th.px(TICK_GAP);
    let axis = th.line(FRAME, 1.0);
    let in_x = |v: f64| v >= frame.x.0.min(frame.x.1) && v <= frame.x.0.max(frame.x.1);
    let in_y = |v: f64| v >= frame.y.0.min(frame.y.1) && v <= frame.y.0.max(frame.y.1);
    if grid {
        let g = th.line(GRID, 1.0);
        for &v in ax.x_ticks.values.iter().filter(|v| in_x(**v)) {
            let x = frame.map((v, frame.y.0)).0;
            root.draw(&PathElement::new(vec![(x, r.t), (x, r.b)], g))?;
        }
        for &v in ax.y_ticks.values.iter().filter(|v| in_y(**v)) {
            let y = frame.map((frame.x.0, v)).1;
            root.draw(&PathElement::new(vec![(r.l, y), (r.r, y)], g))?;
        }
    }
    let mut y_w = 0;
    for &v in ax.x_ticks.values.iter().filter(|v| in_x(**v)) {
        let x = frame.map((v, frame.y.0)).0;
        root.draw(&PathElement::new(vec![(x, r.b), (x, r.b + tick)], axis))?;
        text(
            root,
            th,
            &ax.x_ticks.label(v),
            TICK_SIZE,
            (x, r.b + tick + gap),
            (HPos::Center, VPos::Top),
            false,
            TEXT,
        )?;
    }
    for &v in ax.y_ticks.values.iter().filter(|v| in_y(**v)) {
        let y = frame.map((frame.x.0, v)).1;
        root.draw(&PathElement::new(vec![(r.l - tick, y), (r.l, y)], axis))?;
        let label = ax.y_ticks.label(v);
        y_w = y_w.max(measure(root, th, &label, TICK_SIZE)?.0);
        text(
            root,
            th,
            &label,
            TICK_SIZE,
            (r.l - tick - gap, y),
            (HPos::Right, VPos::Center),
            false,
            TEXT,
        )?;
    }
    border(root, th, r)?;
    let desc_h = th.px(0.85 * LABEL_SIZE);
    let tick_h = th.px(0.85 * TICK_SIZE);
    let x_size = fit_size(
        root,
        th,
        ax.x_label,
        LABEL_SIZE,
        r.w() + th.px(2.0 * MARGIN),
    )?;
    text(
        root,
        th,
        ax.x_label,
        x_size,
        ((r.l + r.r) / 2, r.b + tick + gap + tick_h + th.px(DESC_GAP)),
        (HPos::Center, VPos::Top),
        false,
        TEXT,
    )?;
    let y_size = fit_size(
        root,
        th,
        ax.y_label,
        LABEL_SIZE,
        r.h() + th.px(2.0 * MARGIN),
    )?;
    text(
        root,
        th,
        ax.y_label,
        y_size,
        (
            r.l - tick - gap - y_w - th.px(DESC_GAP) - desc_h / 2,
            (r.t + r.b) / 2,
        ),
        (HPos::Center, VPos::Center),
        true,
        TEXT,
    )?;
    Ok(())
}

/// A 1-logical-pixel frame drawn just outside `r` (so it never covers the plot's contents).
pub(crate) fn border<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    r: Rect,
) -> Result<(), FigureError> {
    let w = th.px(1.0).max(1);
    let c = th.fill(FRAME, 1.0);
    root.draw(&Rectangle::new([(r.l - w, r.t - w), (r.r + w, r.t)], c))?;
    root.draw(&Rectangle::new([(r.l - w, r.b), (r.r + w, r.b + w)], c))?;
    root.draw(&Rectangle::new([(r.l - w, r.t), (r.l, r.b)], c))?;
    root.draw(&Rectangle::new([(r.r, r.t), (r.r + w, r.b)], c))?;
    Ok(())
}

/// Draws a polyline in device pixels as dashes of `dash` on, `gap` off (logical pixels).
pub(crate) fn dashed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    pts: &[(i32, i32)],
    style: ShapeStyle,
    dash: f64,
    gap: f64,
) -> Result<(), FigureError> {
    let (on, off) = (dash * th.s, gap * th.s);
    let period = on + off;
    let mut phase = 0.0f64; // distance travelled along the pattern
    for w in pts.windows(2) {
        let (a, b) = (
            (w[0].0 as f64, w[0].1 as f64),
            (w[1].0 as f64, w[1].1 as f64),
        );
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        if len == 0.0 {
            continue;
        }
        let at = |d: f64| {
            let t = (d / len).clamp(0.0, 1.0);
            (
                (a.0 + t * (b.0 - a.0)).round() as i32,
                (a.1 + t * (b.1 - a.1)).round() as i32,
            )
        };
        let mut d = 0.0;
        while d < len {
            let p = phase % period;
            if p < on {
                let end = (d + on - p).min(len);
                root.draw(&PathElement::new(vec![at(d), at(end)], style))?;
                phase += end - d;
                d = end;
            } else {
                let end = (d + period - p).min(len);
                phase += end - d;
                d = end;
            }
        }
    }
    Ok(())
}

/// A text label with a translucent white box behind it, anchored at its top-left corner.
pub(crate) struct LabelBox {
    pub rect: Rect,
    pub text: String,
    pub size: f64,
}

impl LabelBox {
    pub fn measure<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
        text: &str,
        size: f64,
    ) -> Result<(i32, i32), FigureError> {
        let (w, h) = measure(root, th, text, size)?;
        Ok((w + th.px(8.0), h + th.px(6.0)))
    }

    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<(), FigureError> {
        let r = self.rect;
        root.draw(&Rectangle::new(
            [(r.l, r.t), (r.r, r.b)],
            th.fill(WHITE, 0.82),
        ))?;
        text(
            root,
            th,
            &self.text,
            self.size,
            ((r.l + r.r) / 2, (r.t + r.b) / 2),
            (HPos::Center, VPos::Center),
            false,
            TEXT,
        )
    }
}

/// Picks where a box of `size` goes next to `anchor` (device pixels): the first of the
/// candidate offsets that keeps it inside `bounds` and clear of `taken`, else the least bad.
pub(crate) fn place_box(
    th: &Theme,
    anchor: (i32, i32),
    size: (i32, i32),
    bounds: Rect,
    taken: &[Rect],
) -> Rect {
    let (w, h) = size;
    let d = th.px(9.0);
    let (x, y) = anchor;
    let candidates = [
        (x + d, y - d - h),
        (x - d - w, y - d - h),
        (x + d, y + d),
        (x - d - w, y + d),
        (x + d, y - h / 2),
        (x - d - w, y - h / 2),
        (x - w / 2, y - d - h - th.px(2.0)),
        (x - w / 2, y + d + th.px(2.0)),
    ];
    let mut best = None;
    let mut best_cost = i64::MAX;
    for (i, &(l, t)) in candidates.iter().enumerate() {
        let r = Rect {
            l,
            t,
            r: l + w,
            b: t + h,
        };
        let mut cost = i as i64;
        if !bounds.contains_rect(&r) {
            cost += 1000;
        }
        cost += 100 * taken.iter().filter(|o| o.overlaps(&r)).count() as i64;
        if cost < best_cost {
            best_cost = cost;
            best = Some(r);
        }
    }
    let mut r = best.unwrap_or(Rect {
        l: x,
        t: y,
        r: x + w,
        b: y + h,
    });
    // Keep it inside the bounds whatever happens.
    let dx = (bounds.l - r.l).max(0) - (r.r - bounds.r).max(0);
    let dy = (bounds.t - r.t).max(0) - (r.b - bounds.b).max(0);
    r.l += dx;
    r.r += dx;
    r.t += dy;
    r.b += dy;
    r
}

/// One legend entry's symbol.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Symbol {
    /// A line segment (with a halo colour under it, if any) and optionally a dot on it.
    Line {
        color: RGBColor,
        width: f64,
        halo: Option<RGBColor>,
        dot: bool,
    },
    /// A marker, as drawn by [`marker`].
    Marker(Marker),
}

/// Point markers.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Marker {
    /// Filled circle with an outline.
    Circle { fill: RGBColor, edge: RGBColor },
    /// Filled square with an outline.
    Square { fill: RGBColor, edge: RGBColor },
    /// A diagonal cross with a halo.
    Cross { color: RGBColor, halo: RGBColor },
}

/// Draws `m` centred at `p` (device pixels) with logical radius `radius`.
pub(crate) fn marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    m: Marker,
    p: (i32, i32),
    radius: f64,
) -> Result<(), FigureError> {
    let r = th.px(radius);
    let e = th.px(1.5).max(1);
    match m {
        Marker::Circle { fill, edge } => {
            root.draw(&Circle::new(p, (r + e) as u32, th.fill(edge, 1.0)))?;
            root.draw(&Circle::new(p, r as u32, th.fill(fill, 1.0)))?;
        }
        Marker::Square { fill, edge } => {
            let q = (r as f64 * 0.9) as i32;
            root.draw(&Rectangle::new(
                [(p.0 - q - e, p.1 - q - e), (p.0 + q + e, p.1 + q + e)],
                th.fill(edge, 1.0),
            ))?;
            root.draw(&Rectangle::new(
                [(p.0 - q, p.1 - q), (p.0 + q, p.1 + q)],
                th.fill(fill, 1.0),
            ))?;
        }
        Marker::Cross { color, halo } => {
            let a = vec![(p.0 - r, p.1 - r), (p.0 + r, p.1 + r)];
            let b = vec![(p.0 - r, p.1 + r), (p.0 + r, p.1 - r)];
            for (c, w) in [(halo, 5.5), (color, 2.5)] {
                root.draw(&PathElement::new(a.clone(), th.line(c, w)))?;
                root.draw(&PathElement::new(b.clone(), th.line(c, w)))?;
            }
        }
    }
    Ok(())
}

/// A legend box with `entries` placed inside `plot` where it hides the fewest of
/// `points` (device pixels) and none of `avoid`.
pub(crate) fn legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    plot: Rect,
    entries: &[(String, Symbol)],
    points: &[(i32, i32)],
    avoid: &[Rect],
) -> Result<Option<Rect>, FigureError> {
    if entries.is_empty() {
        return Ok(None);
    }
    let pad = th.px(8.0);
    let sym_w = th.px(30.0);
    let row_h = th.px(SMALL_SIZE * 1.25);
    let mut text_w = 0;
    for (label, _) in entries {
        text_w = text_w.max(measure(root, th, label, SMALL_SIZE)?.0);
    }
    let w = pad * 2 + sym_w + th.px(8.0) + text_w;
    let h = pad * 2 + row_h * entries.len() as i32;
    let inset = th.px(10.0);
    let (xl, xc, xr) = (
        plot.l + inset,
        (plot.l + plot.r - w) / 2,
        plot.r - inset - w,
    );
    let (yt, yc, yb) = (
        plot.t + inset,
        (plot.t + plot.b - h) / 2,
        plot.b - inset - h,
    );
    // Corners first, then edge centres, then the middle (ties go to the earlier one).
    let corners = [
        (xr, yt),
        (xl, yt),
        (xr, yb),
        (xl, yb),
        (xc, yt),
        (xc, yb),
        (xl, yc),
        (xr, yc),
        (xc, yc),
    ];
    let mut best = None;
    let mut best_cost = usize::MAX;
    for (i, &(l, t)) in corners.iter().enumerate() {
        let r = Rect {
            l,
            t,
            r: l + w,
            b: t + h,
        };
        // Count points near the box too: a line just at its edge is hidden by the frame.
        let grown = Rect {
            l: r.l - pad,
            t: r.t - pad,
            r: r.r + pad,
            b: r.b + pad,
        };
        let hidden = points.iter().filter(|p| grown.contains(**p)).count();
        let cost = hidden * 10 + 100_000 * avoid.iter().filter(|o| o.overlaps(&r)).count() + i;
        if cost < best_cost {
            best_cost = cost;
            best = Some(r);
        }
    }
    let Some(r) = best else { return Ok(None) };
    root.draw(&Rectangle::new(
        [(r.l, r.t), (r.r, r.b)],
        th.fill(WHITE, 0.88),
    ))?;
    root.draw(&Rectangle::new(
        [(r.l, r.t), (r.r, r.b)],
        th.line(RGBColor(170, 170, 170), 1.0),
    ))?;
    for (k, (label, sym)) in entries.iter().enumerate() {
        let cy = r.t + pad + row_h * k as i32 + row_h / 2;
        let x0 = r.l + pad;
        match *sym {
            Symbol::Line {
                color,
                width,
                halo,
                dot,
            } => {
                let seg = vec![(x0, cy), (x0 + sym_w, cy)];
                if let Some(hc) = halo {
                    root.draw(&PathElement::new(seg.clone(), th.line(hc, width + 2.5)))?;
                }
                root.draw(&PathElement::new(seg, th.line(color, width)))?;
                if dot {
                    root.draw(&Circle::new(
                        (x0 + sym_w / 2, cy),
                        th.px(3.5) as u32,
                        th.fill(color, 1.0),
                    ))?;
                }
            }
            Symbol::Marker(m) => marker(root, th, m, (x0 + sym_w / 2, cy), 5.5)?,
        }
        text(
            root,
            th,
            label,
            SMALL_SIZE,
            (x0 + sym_w + th.px(8.0), cy),
            (HPos::Left, VPos::Center),
            false,
            TEXT,
        )?;
    }
    Ok(Some(r))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping() {
        let b = (0.0, 0.0, 10.0, 10.0);
        assert!(clip_segment((-5.0, -5.0), (-1.0, 20.0), b).is_none());
        let (p, q, pc, qc) = clip_segment((-5.0, 5.0), (5.0, 5.0), b).unwrap();
        assert_eq!((p, q, pc, qc), ((0.0, 5.0), (5.0, 5.0), true, false));
        let frame = Frame {
            rect: Rect {
                l: 0,
                t: 0,
                r: 100,
                b: 100,
            },
            x: (0.0, 1.0),
            y: (0.0, 1.0),
        };
        // In, out, in again: two runs.
        let runs = frame.map_polyline(&[(0.1, 0.5), (1.5, 0.5), (0.9, 0.5), (0.8, 0.5)]);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(10, 50), (100, 50)]);
        assert_eq!(runs[1], vec![(100, 50), (90, 50), (80, 50)]);
        let runs = frame.map_polyline(&[(0.1, 0.1), (f64::NAN, 0.5), (0.2, 0.2), (0.3, 0.3)]);
        assert_eq!(runs, vec![vec![(20, 80), (30, 70)]]);
    }
}
