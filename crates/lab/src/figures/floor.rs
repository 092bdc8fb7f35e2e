//! A top-down snapshot of the floor in the replay's look: tan boxes, robots in their replay
//! colours with a heading tick and a name-and-state tag beside them, the rope drawn thick
//! and coloured by tension on a colour bar, metre axes.

use super::colormap::tension_colour;
use super::layout::{
    self, measure, plot_rect, text, x_ticks, AxesLayout, Frame, Rect, Theme, LABEL_SIZE, MARGIN,
    SMALL_SIZE, TEXT, TICK_SIZE,
};
use super::output::Figure;
use super::scene::equal_aspect;
use super::ticks::Ticks;
use super::{FigureError, Floor};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

pub(crate) struct FloorFigure<'a> {
    pub floor: &'a Floor,
}

/// The replay's box colours (`viewer.js`, `drawBoxes`).
const BOX_FILL: RGBColor = RGBColor(0xe0, 0xcf, 0xa9);
const BOX_EDGE: RGBColor = RGBColor(0x8a, 0x6d, 0x3b);
const BOX_TEXT: RGBColor = RGBColor(0x5b, 0x44, 0x20);
const ROBOT_EDGE: RGBColor = RGBColor(0x1d, 0x1d, 0x1d);
const BAR_W: f64 = 20.0;
const BAR_GAP: f64 = 22.0;
const TAG_SIZE: f64 = 15.0;

impl Figure for FloorFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<(), FigureError> {
        let f = self.floor;
        let (w, h) = root.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let top = layout::title(root, th, &f.title)?;
        let t_max = f.tension_scale_n;
        let t_ticks = Ticks::new(0.0, t_max, 6);
        let mut tw = 0;
        for &v in &t_ticks.values {
            tw = tw.max(measure(root, th, &t_ticks.label(v), TICK_SIZE)?.0);
        }
        let has_rope = !f.ropes.is_empty();
        let block = if has_rope {
            th.px(BAR_GAP + BAR_W + 11.0 + 12.0 + MARGIN) + tw + th.px(0.85 * LABEL_SIZE)
        } else {
            th.px(MARGIN)
        };
        let outer = Rect {
            l: th.px(MARGIN),
            t: top,
            r: w - block,
            b: h - th.px(MARGIN),
        };

        // Everything drawn, robots with room for their tags, decides the extent.
        let mut pts: Vec<(f64, f64)> = Vec::new();
        for b in &f.boxes {
            pts.extend(&b.corners);
        }
        for r in &f.robots {
            pts.extend(&r.outline);
        }
        for rope in &f.ropes {
            pts.extend(&rope.nodes);
        }
        pts.retain(|p| p.0.is_finite() && p.1.is_finite());
        let (x0, y0, x1, y1) = pts.iter().fold(
            (
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ),
            |(a, b, c, d), p| (a.min(p.0), b.min(p.1), c.max(p.0), d.max(p.1)),
        );
        let (x0, y0, x1, y1) = if x0.is_finite() {
            (x0, y0, x1, y1)
        } else {
            (-1.0, -1.0, 1.0, 1.0)
        };
        let pad = ((x1 - x0).max(y1 - y0) * 0.08).max(0.3);
        let data = ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad));
        let mut ax = AxesLayout {
            x_ticks: Ticks::new(data.0 .0, data.0 .1, 6),
            y_ticks: Ticks::new(data.1 .0, data.1 .1, 5),
            x_label: "x (m)",
            y_label: "y (m)",
        };
        let mut rect = outer;
        let mut ranges = data;
        for _ in 0..3 {
            rect = plot_rect(root, th, outer, &ax)?;
            ranges = equal_aspect(data.0, data.1, rect);
            let per = th.s * 95.0;
            let tx = (rect.w() as f64 / per).round().clamp(3.0, 12.0) as usize;
            let ty = (rect.h() as f64 / per).round().clamp(2.0, 12.0) as usize;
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

        // Boxes, with their label along the long side if it fits inside, else none.
        for b in &f.boxes {
            let px: Vec<(i32, i32)> = b.corners.iter().map(|p| frame.map(*p)).collect();
            if px.len() < 3 {
                continue;
            }
            root.draw(&Polygon::new(px.clone(), th.fill(BOX_FILL, 1.0)))?;
            let mut closed = px.clone();
            closed.push(px[0]);
            root.draw(&PathElement::new(closed, th.line(BOX_EDGE, 1.5)))?;
        }
        // The rope over the boxes: a white halo, then each segment in its tension colour.
        for rope in &f.ropes {
            for run in frame.map_polyline(&rope.nodes) {
                root.draw(&PathElement::new(run, th.line(WHITE, 6.5)))?;
            }
            for (j, seg) in rope.nodes.windows(2).enumerate() {
                let t = rope.tensions_n.get(j).copied().unwrap_or(0.0);
                let (r, g, b) = tension_colour(t, t_max);
                for run in frame.map_polyline(seg) {
                    root.draw(&PathElement::new(run, th.line(RGBColor(r, g, b), 3.5)))?;
                }
            }
        }
        for b in &f.boxes {
            box_label(root, th, &frame, b)?;
        }
        // Robots: filled in their colour, a dark edge and a white heading tick.
        let mut taken: Vec<Rect> = Vec::new();
        for r in &f.robots {
            let px: Vec<(i32, i32)> = r.outline.iter().map(|p| frame.map(*p)).collect();
            if px.len() < 3 {
                continue;
            }
            let (cr, cg, cb) = r.colour;
            root.draw(&Polygon::new(
                px.clone(),
                th.fill(RGBColor(cr, cg, cb), 1.0),
            ))?;
            let mut closed = px.clone();
            closed.push(px[0]);
            root.draw(&PathElement::new(closed, th.line(ROBOT_EDGE, 1.2)))?;
            let c = frame.map(r.centre);
            let tip = frame.map((
                r.centre.0 + 0.9 * r.front_m * r.heading_rad.cos(),
                r.centre.1 + 0.9 * r.front_m * r.heading_rad.sin(),
            ));
            root.draw(&PathElement::new(vec![c, tip], th.line(WHITE, 2.5)))?;
            taken.push(bounds(&px, th.px(3.0)));
        }
        for b in &f.boxes {
            let px: Vec<(i32, i32)> = b.corners.iter().map(|p| frame.map(*p)).collect();
            taken.push(bounds(&px, 0));
        }
        let rope_px: Vec<(i32, i32)> = f
            .ropes
            .iter()
            .flat_map(|r| r.nodes.iter().map(|p| frame.map(*p)))
            .collect();
        // Tags outside the robot, where they cover the fewest robots, boxes and rope nodes.
        let inner = Rect {
            l: rect.l + th.px(2.0),
            t: rect.t + th.px(2.0),
            r: rect.r - th.px(2.0),
            b: rect.b - th.px(2.0),
        };
        for r in &f.robots {
            let px: Vec<(i32, i32)> = r.outline.iter().map(|p| frame.map(*p)).collect();
            if px.len() < 3 {
                continue;
            }
            let own = bounds(&px, th.px(4.0));
            let (nw, lh) = measure(root, th, &r.name, TAG_SIZE)?;
            let (sw, _) = measure(root, th, &r.state, SMALL_SIZE)?;
            let pad = th.px(5.0);
            let tag_w = nw.max(sw) + 2 * pad;
            let lines = if r.state.is_empty() { 1 } else { 2 };
            let tag_h = lines * lh + (lines - 1) * th.px(4.0) + 2 * pad;
            let (cx, cy) = ((own.l + own.r) / 2, (own.t + own.b) / 2);
            let candidates = [
                (own.r, own.t - tag_h),
                (own.l - tag_w, own.t - tag_h),
                (own.r, own.b),
                (own.l - tag_w, own.b),
                (own.r, cy - tag_h / 2),
                (own.l - tag_w, cy - tag_h / 2),
                (cx - tag_w / 2, own.t - tag_h),
                (cx - tag_w / 2, own.b),
            ];
            let mut best = None;
            let mut best_cost = i64::MAX;
            for (i, &(l, t)) in candidates.iter().enumerate() {
                let cand = Rect {
                    l,
                    t,
                    r: l + tag_w,
                    b: t + tag_h,
                };
                let mut cost = i as i64;
                if !inner.contains_rect(&cand) {
                    cost += 100_000;
                }
                cost += 5_000 * taken.iter().filter(|o| o.overlaps(&cand)).count() as i64;
                cost += 200 * rope_px.iter().filter(|p| cand.contains(**p)).count() as i64;
                if cost < best_cost {
                    best_cost = cost;
                    best = Some(cand);
                }
            }
            let Some(tag) = best else { continue };
            taken.push(tag);
            let (cr, cg, cb) = r.colour;
            // A thin leader from the robot's outline to the nearest point of its tag.
            let near = (cx.clamp(tag.l, tag.r), cy.clamp(tag.t, tag.b));
            let (dx, dy) = ((near.0 - cx) as f64, (near.1 - cy) as f64);
            let dist = dx.hypot(dy);
            let rim = 0.5 * (own.w().min(own.h()) as f64) - th.s * 4.0;
            if dist > rim + th.s * 3.0 {
                let from = (
                    cx + (dx / dist * rim).round() as i32,
                    cy + (dy / dist * rim).round() as i32,
                );
                root.draw(&PathElement::new(
                    vec![from, near],
                    th.line(RGBColor(cr, cg, cb), 1.2),
                ))?;
            }
            root.draw(&Rectangle::new(
                [(tag.l, tag.t), (tag.r, tag.b)],
                th.fill(WHITE, 0.92),
            ))?;
            root.draw(&Rectangle::new(
                [(tag.l, tag.t), (tag.r, tag.b)],
                th.line(RGBColor(cr, cg, cb), 1.5),
            ))?;
            text(
                root,
                th,
                &r.name,
                TAG_SIZE,
                (tag.l + pad, tag.t + pad),
                (HPos::Left, VPos::Top),
                false,
                TEXT,
            )?;
            text(
                root,
                th,
                &r.state,
                SMALL_SIZE,
                (tag.l + pad, tag.t + pad + lh + th.px(4.0)),
                (HPos::Left, VPos::Top),
                false,
                RGBColor(60, 60, 60),
            )?;
        }

        // The tension colour bar, with its scale and what the scale is.
        if has_rope {
            let bar = Rect {
                l: th.snap(rect.r + th.px(BAR_GAP)),
                t: rect.t,
                r: th.snap(rect.r + th.px(BAR_GAP + BAR_W)),
                b: rect.b,
            };
            // Bands of 4 device pixels, each overlapping the next so no seam shows.
            let n = (bar.h() / 4).max(1);
            for j in 0..n {
                let v = t_max * (1.0 - (j as f64 + 0.5) / n as f64);
                let (r, g, b) = tension_colour(v, t_max);
                let (t0, t1) = (bar.t + bar.h() * j / n, bar.t + bar.h() * (j + 1) / n);
                root.draw(&Rectangle::new(
                    [(bar.l, t0), (bar.r, (t1 + 1).min(bar.b))],
                    ShapeStyle {
                        color: RGBColor(r, g, b).to_rgba(),
                        filled: true,
                        stroke_width: 0,
                    },
                ))?;
            }
            layout::border(root, th, bar)?;
            let tick = th.px(6.0);
            let axis = th.line(layout::FRAME, 1.0);
            for &v in &t_ticks.values {
                let y = bar.b - (v / t_max * bar.h() as f64).round() as i32;
                root.draw(&PathElement::new(vec![(bar.r, y), (bar.r + tick, y)], axis))?;
                text(
                    root,
                    th,
                    &t_ticks.label(v),
                    TICK_SIZE,
                    (bar.r + tick + th.px(5.0), y),
                    (HPos::Left, VPos::Center),
                    false,
                    TEXT,
                )?;
            }
            let label = format!("rope tension (N), {}", f.tension_scale_note);
            let size = layout::fit_size(root, th, &label, LABEL_SIZE, bar.h())?;
            text(
                root,
                th,
                &label,
                size,
                (
                    bar.r + tick + th.px(5.0) + tw + th.px(12.0) + th.px(0.85 * LABEL_SIZE) / 2,
                    (bar.t + bar.b) / 2,
                ),
                (HPos::Center, VPos::Center),
                true,
                TEXT,
            )?;
        }
        Ok(())
    }
}

/// The bounding rectangle of `px`, grown by `grow` device pixels.
fn bounds(px: &[(i32, i32)], grow: i32) -> Rect {
    let (l, t, r, b) = px.iter().fold(
        (i32::MAX, i32::MAX, i32::MIN, i32::MIN),
        |(l, t, r, b), p| (l.min(p.0), t.min(p.1), r.max(p.0), b.max(p.1)),
    );
    Rect {
        l: l - grow,
        t: t - grow,
        r: r + grow,
        b: b + grow,
    }
}

/// A box's label at its centre when it fits inside the box's inscribed axis-aligned
/// rectangle (for a turned box, the part of it that is upright); else just its number, or
/// nothing.
fn box_label<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    th: &Theme,
    frame: &Frame,
    b: &super::FloorBox,
) -> Result<(), FigureError> {
    if b.corners.len() != 4 || b.label.is_empty() {
        return Ok(());
    }
    let c: Vec<(f64, f64)> = b.corners.iter().map(|p| frame.map_f(*p)).collect();
    let centre = (
        c.iter().map(|p| p.0).sum::<f64>() / 4.0,
        c.iter().map(|p| p.1).sum::<f64>() / 4.0,
    );
    let len = ((c[1].0 - c[0].0).powi(2) + (c[1].1 - c[0].1).powi(2)).sqrt();
    let wid = ((c[2].0 - c[1].0).powi(2) + (c[2].1 - c[1].1).powi(2)).sqrt();
    let angle = (c[1].1 - c[0].1).atan2(c[1].0 - c[0].0);
    let number: String = b.label.chars().filter(|c| c.is_ascii_digit()).collect();
    for candidate in [b.label.as_str(), number.as_str()] {
        if candidate.is_empty() {
            continue;
        }
        let (tw, th_) = measure(root, th, candidate, SMALL_SIZE)?;
        let margin = th.s * 4.0;
        if fits_upright(tw as f64, th_ as f64, len - margin, wid - margin, angle) {
            return text(
                root,
                th,
                candidate,
                SMALL_SIZE,
                (centre.0.round() as i32, centre.1.round() as i32),
                (HPos::Center, VPos::Center),
                false,
                BOX_TEXT,
            );
        }
    }
    Ok(())
}

/// Whether an upright `w × h` rectangle fits inside a `len × wid` rectangle turned by
/// `angle` (rad), both centred at the same point: its projections on the turned rectangle's
/// axes must fit (the replay page's `boxLabel` uses the same rule).
pub(crate) fn fits_upright(w: f64, h: f64, len: f64, wid: f64, angle: f64) -> bool {
    let (c, s) = (angle.cos().abs(), angle.sin().abs());
    w * c + h * s <= len && w * s + h * c <= wid
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_fit_upright_in_turned_boxes() {
        // Upright, a 60 × 20 label fits a 70 × 30 box; a quarter turn and it does not.
        assert!(fits_upright(60.0, 20.0, 70.0, 30.0, 0.0));
        assert!(!fits_upright(
            60.0,
            20.0,
            70.0,
            30.0,
            std::f64::consts::FRAC_PI_2
        ));
        // A 60 × 40 box holds a 50 × 10 label upright but not turned by 45°.
        assert!(fits_upright(50.0, 10.0, 60.0, 40.0, 0.0));
        assert!(!fits_upright(
            50.0,
            10.0,
            60.0,
            40.0,
            std::f64::consts::FRAC_PI_4
        ));
        // A number fits where the whole label does not ("pox 3" is not drawn).
        assert!(fits_upright(10.0, 13.0, 30.0, 30.0, 0.5));
    }
}
