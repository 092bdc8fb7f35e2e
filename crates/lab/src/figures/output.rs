//! Rendering a figure in memory and writing the file atomically.

use super::font;
use super::layout::{Theme, HEIGHT, WIDTH};
use super::{FigureError, Format};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// PNG figures are drawn at this many device pixels per output pixel and box-filtered down,
/// which anti-aliases every edge.
const SUPERSAMPLE: u32 = 3;

/// SVG figures are drawn in a viewBox this many times finer than their logical size, since
/// plotters' SVG coordinates are integers: lines stay smooth and the embedded heat-map raster
/// is sharper.
const SVG_UNITS: u32 = 2;

/// Something that draws itself on a `WIDTH × HEIGHT` logical canvas scaled by `th.s`.
pub(crate) trait Figure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<(), FigureError>;
}

/// Renders `fig` in `format` and writes it to `path` atomically.
pub(crate) fn write<F: Figure>(path: &Path, format: Format, fig: &F) -> Result<(), FigureError> {
    font::ensure_registered();
    let bytes = match format {
        Format::Svg => render_svg(fig)?,
        Format::Png => render_png(fig)?,
    };
    write_atomic(path, &bytes)
}

fn render_svg<F: Figure>(fig: &F) -> Result<Vec<u8>, FigureError> {
    let mut svg = String::new();
    let (w, h) = (WIDTH * SVG_UNITS, HEIGHT * SVG_UNITS);
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        fig.draw(
            &root,
            &Theme {
                s: SVG_UNITS as f64,
                raster: false,
            },
        )?;
        root.present()?;
    }
    // Keep the finer viewBox but declare the logical size.
    let from = format!("<svg width=\"{w}\" height=\"{h}\"");
    let to = format!("<svg width=\"{WIDTH}\" height=\"{HEIGHT}\"");
    if !svg.starts_with(&from) {
        return Err(FigureError::Plot(
            "unexpected SVG header from plotters".to_owned(),
        ));
    }
    svg.replace_range(..from.len(), &to);
    Ok(svg.into_bytes())
}

fn render_png<F: Figure>(fig: &F) -> Result<Vec<u8>, FigureError> {
    let (w, h) = (WIDTH * SUPERSAMPLE, HEIGHT * SUPERSAMPLE);
    let mut big = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut big, (w, h)).into_drawing_area();
        fig.draw(
            &root,
            &Theme {
                s: SUPERSAMPLE as f64,
                raster: true,
            },
        )?;
        root.present()?;
    }
    let small = downsample(&big, w as usize, h as usize, SUPERSAMPLE as usize);
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Default, FilterType::Adaptive)
        .write_image(&small, WIDTH, HEIGHT, image::ColorType::Rgb8)
        .map_err(|e| FigureError::Plot(format!("PNG encoding: {e}")))?;
    Ok(out)
}

/// Box-filters an RGB image of `w × h` by `k` in both directions.
fn downsample(src: &[u8], w: usize, h: usize, k: usize) -> Vec<u8> {
    let (ow, oh) = (w / k, h / k);
    let mut out = vec![0u8; ow * oh * 3];
    let n = (k * k) as u32;
    for oy in 0..oh {
        for ox in 0..ow {
            let mut acc = [0u32; 3];
            for dy in 0..k {
                let row = (oy * k + dy) * w;
                for dx in 0..k {
                    let i = (row + ox * k + dx) * 3;
                    acc[0] += src[i] as u32;
                    acc[1] += src[i + 1] as u32;
                    acc[2] += src[i + 2] as u32;
                }
            }
            let o = (oy * ow + ox) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + n / 2) / n) as u8;
            }
        }
    }
    out
}

/// [`crate::atomic::write_atomic`], with this module's error.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    crate::atomic::write_atomic(path, bytes).map_err(|e| FigureError::Io {
        path: e.path,
        source: e.source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsample_averages() {
        // 2×2 image of one black and three white pixels -> one pixel of 191.
        let src = [0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255];
        assert_eq!(downsample(&src, 2, 2, 2), vec![191, 191, 191]);
    }
}
