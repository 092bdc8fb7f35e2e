//! Figure output: every figure kind as SVG and PNG, format selection, atomic writes.

use lab::figures::{self, Axes, FigureError, Format, Grid, Series, Shape};
use std::fs;
use std::path::{Path, PathBuf};

/// A fresh, empty directory for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lab-figures-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn potential(x: f64, y: f64) -> f64 {
    let well = |cx: f64, cy: f64, d: f64, w: f64| {
        -d * (-((x - cx).powi(2) + (y - cy).powi(2)) / (2.0 * w * w)).exp()
    };
    0.08 * (x * x + y * y)
        + well(-1.2, 0.6, 1.4, 0.6)
        + well(1.3, -0.4, 1.0, 0.5)
        + well(0.2, 1.5, 0.7, 0.4)
}

fn sample_grid(nx: usize, ny: usize) -> Grid {
    Grid::from_fn((-3.0, 3.0), (-2.0, 2.5), nx, ny, potential)
}

/// Gradient descent on `potential` from `start` (a stand-in for a settling path).
fn descent(start: (f64, f64)) -> Vec<(f64, f64)> {
    let mut p = start;
    let mut path = vec![p];
    let h = 1e-5;
    for _ in 0..400 {
        let gx = (potential(p.0 + h, p.1) - potential(p.0 - h, p.1)) / (2.0 * h);
        let gy = (potential(p.0, p.1 + h) - potential(p.0, p.1 - h)) / (2.0 * h);
        if gx.hypot(gy) < 1e-3 {
            break;
        }
        p = (p.0 - 0.05 * gx, p.1 - 0.05 * gy);
        path.push(p);
    }
    path
}

/// Local minima of a grid (strictly lower than the 8 neighbours), as labelled marks.
fn grid_minima(g: &Grid) -> Vec<(f64, f64, String)> {
    let mut out = Vec::new();
    for iy in 1..g.ny - 1 {
        for ix in 1..g.nx - 1 {
            let v = g.get(ix, iy);
            let lower = (-1i32..=1).all(|dy| {
                (-1i32..=1).all(|dx| {
                    (dx == 0 && dy == 0)
                        || v < g.get((ix as i32 + dx) as usize, (iy as i32 + dy) as usize)
                })
            });
            if lower {
                let (x, y) = g.cell_center(ix, iy);
                out.push((x, y, format!("min {v:.2}")));
            }
        }
    }
    out
}

fn rect(cx: f64, cy: f64, w: f64, h: f64, angle: f64) -> Vec<(f64, f64)> {
    let (s, c) = angle.sin_cos();
    [(-w, -h), (w, -h), (w, h), (-w, h)]
        .iter()
        .map(|&(x, y)| (cx + 0.5 * (c * x - s * y), cy + 0.5 * (s * x + c * y)))
        .collect()
}

fn sample_shapes() -> (Vec<Shape>, Vec<Vec<(f64, f64)>>) {
    let boxes = [
        (0.0, 0.0, 2.0, 1.0, 0.0),
        (1.6, 0.95, 1.2, 0.9, 0.35),
        (-1.5, 0.9, 1.0, 1.0, -0.6),
        (5.0, 0.0, 2.0, 1.0, 0.0),
        (5.0, 1.0, 1.2, 0.9, 0.0),
        (6.1, 0.45, 1.0, 1.0, 0.0),
    ];
    let shapes: Vec<Shape> = boxes
        .iter()
        .enumerate()
        .map(|(i, &(cx, cy, w, h, a))| Shape {
            vertices: rect(cx, cy, w, h, a),
            label: format!("box {}", i % 3 + 1),
            color: i % 3,
            filled: i < 3,
        })
        .collect();
    let hull = vec![
        (-1.0, -0.5),
        (1.0, -0.5),
        (2.3, 0.9),
        (1.6, 1.6),
        (-1.5, 1.6),
        (-2.2, 0.9),
        (-1.0, -0.5),
    ];
    (shapes, vec![hull])
}

fn check_png(path: &Path) {
    let bytes = fs::read(path).unwrap();
    assert!(bytes.len() > 1000, "{} is too small", path.display());
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    let img = image::load_from_memory(&bytes).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (1000, 750));
    let first = *img.get_pixel(0, 0);
    assert!(img.pixels().any(|p| *p != first), "uniform image");
    // The title (top band, centred) has dark anti-aliased text pixels: the embedded font
    // rendered.
    let dark = (300..700)
        .flat_map(|x| (5..45).map(move |y| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c < 90))
        .count();
    assert!(dark > 100, "no title text in {}", path.display());
}

fn check_svg(path: &Path, title: &str) {
    let svg = fs::read_to_string(path).unwrap();
    assert!(svg.starts_with("<svg"), "not an SVG");
    assert!(svg.contains(title), "title missing from {}", path.display());
    assert!(svg.contains("font-family=\"DejaVu Sans, sans-serif\""));
    assert!(svg.trim_end().ends_with("</svg>"));
}

fn no_temp_files(dir: &Path) {
    for e in fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "temporary file {name} left behind");
    }
}

#[test]
fn heatmap_svg_and_png() {
    let dir = temp_dir("heatmap");
    let mut g = sample_grid(120, 90);
    g.z[5] = f64::NAN;
    let axes = Axes::new("Potential slice", "p₃ (m)", "θ₃ (rad)", "perimeter (m)");
    let path = descent((2.5, 2.0));
    let marks = grid_minima(&g);
    for ext in ["svg", "png"] {
        let out = dir.join(format!("slice.{ext}"));
        figures::heatmap(&out, &g, &axes, Some(&path), &marks).unwrap();
        match ext {
            "svg" => {
                check_svg(&out, "Potential slice");
                let svg = fs::read_to_string(&out).unwrap();
                assert!(svg.contains("perimeter (m)"));
                assert!(svg.contains("<image"), "the map is one embedded image");
            }
            _ => check_png(&out),
        }
    }
    no_temp_files(&dir);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn line_plot_svg_and_png() {
    let dir = temp_dir("lines");
    let xs: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    let series = vec![
        Series {
            name: "perimeter".into(),
            points: xs.iter().map(|&x| (x, 6.0 + (x * 0.8).sin())).collect(),
        },
        Series {
            name: "hull area".into(),
            points: xs
                .iter()
                .map(|&x| (x, 4.0 + 0.5 * (x * 1.3).cos()))
                .collect(),
        },
        Series {
            name: "few points".into(),
            points: vec![(1.0, 5.0), (3.0, 5.5), (f64::NAN, 1.0), (6.0, 4.5)],
        },
    ];
    let axes = Axes::new("Perimeter along the run", "t (s)", "length (m)", "");
    let vlines = vec![(2.0, "contact".to_owned()), (2.3, "settled".to_owned())];
    for ext in ["svg", "png"] {
        let out = dir.join(format!("lines.{ext}"));
        figures::line_plot(&out, &series, &axes, &vlines).unwrap();
        match ext {
            "svg" => check_svg(&out, "Perimeter along the run"),
            _ => check_png(&out),
        }
    }
    // Degenerate input still draws.
    let out = dir.join("empty.png");
    let empty_axes = Axes::new("Nothing here", "x", "y", "");
    figures::line_plot(&out, &[], &empty_axes, &[]).unwrap();
    check_png(&out);
    no_temp_files(&dir);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scene_svg_and_png() {
    let dir = temp_dir("scene");
    let (shapes, outlines) = sample_shapes();
    for ext in ["svg", "png"] {
        let out = dir.join(format!("scene.{ext}"));
        let axes = Axes::new("Three boxes & their hull", "x (m)", "y (m)", "");
        figures::scene(&out, &shapes, &outlines, &axes).unwrap();
        match ext {
            // The SVG escapes '&' and names both axes with their unit.
            "svg" => {
                check_svg(&out, "Three boxes &amp; their hull");
                check_svg(&out, "x (m)");
                check_svg(&out, "y (m)");
            }
            _ => check_png(&out),
        }
    }
    no_temp_files(&dir);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn format_from_extension() {
    assert_eq!(
        Format::from_path(Path::new("a/b.svg")).unwrap(),
        Format::Svg
    );
    assert_eq!(Format::from_path(Path::new("b.PNG")).unwrap(), Format::Png);
    let err = Format::from_path(Path::new("out/fig.jpg")).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, FigureError::UnsupportedExtension { .. }));
    assert!(msg.contains(".jpg") && msg.contains("out/fig.jpg"), "{msg}");
    assert!(msg.contains(".svg") && msg.contains(".png"), "{msg}");
    let msg = Format::from_path(Path::new("noext"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("noext"), "{msg}");
}

#[test]
fn errors_leave_no_file() {
    let dir = temp_dir("errors");
    let axes = Axes::new("t", "x", "y", "z");
    let g = sample_grid(4, 3);

    let bad_ext = dir.join("slice.jpg");
    let err = figures::heatmap(&bad_ext, &g, &axes, None, &[]).unwrap_err();
    assert!(
        matches!(err, FigureError::UnsupportedExtension { .. }),
        "{err}"
    );
    assert!(!bad_ext.exists());

    let mut bad = g.clone();
    bad.z.pop();
    let out = dir.join("bad.png");
    let err = figures::heatmap(&out, &bad, &axes, None, &[]).unwrap_err();
    assert!(matches!(err, FigureError::InvalidData(_)), "{err}");
    assert!(!out.exists());

    // An existing figure survives a failed rewrite.
    figures::heatmap(&out, &g, &axes, None, &[]).unwrap();
    let before = fs::read(&out).unwrap();
    let mut flat = g.clone();
    flat.x_max = flat.x_min;
    assert!(figures::heatmap(&out, &flat, &axes, None, &[]).is_err());
    assert_eq!(fs::read(&out).unwrap(), before);

    let missing = dir.join("no/such/dir/fig.svg");
    let err = figures::scene(&missing, &[], &[], &Axes::new("x", "", "", "")).unwrap_err();
    assert!(matches!(err, FigureError::Io { .. }), "{err}");
    assert!(err.to_string().contains("no/such/dir"), "{err}");
    no_temp_files(&dir);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn heatmap_edge_cases() {
    let dir = temp_dir("edges");
    let axes = Axes::new("Edge cases", "x", "y", "");
    // One cell, constant; all NaN; overlay partly outside; marks outside.
    let one = Grid {
        x_min: 0.0,
        x_max: 1.0,
        y_min: 0.0,
        y_max: 1.0,
        nx: 1,
        ny: 1,
        z: vec![2.0],
    };
    let overlay = [(-1.0, 0.5), (0.5, 0.5), (0.5, 2.0)];
    let marks = [
        (5.0, 5.0, "outside".to_owned()),
        (0.5, 0.5, "centre".to_owned()),
    ];
    figures::heatmap(&dir.join("one.png"), &one, &axes, Some(&overlay), &marks).unwrap();
    let nan = Grid {
        z: vec![f64::NAN; 6],
        nx: 3,
        ny: 2,
        ..one.clone()
    };
    figures::heatmap(&dir.join("nan.svg"), &nan, &axes, Some(&[]), &[]).unwrap();
    check_png(&dir.join("one.png"));
    fs::remove_dir_all(&dir).unwrap();
}

/// Renders the sample figures for a visual check:
/// `FIGURES_CHECK_DIR=/tmp/figures-check cargo test -p lab --release --test it -- --ignored
/// figures::render_samples`
#[test]
#[ignore = "a tool, not a check: renders the sample figures into $FIGURES_CHECK_DIR to look at"]
fn render_samples() {
    let dir = PathBuf::from(
        std::env::var("FIGURES_CHECK_DIR").unwrap_or_else(|_| "/tmp/figures-check".into()),
    );
    fs::create_dir_all(&dir).unwrap();
    let g = sample_grid(600, 400);
    let axes = Axes::new(
        "Perimeter of the three-box hull (slice at p₂, θ₂ fixed)",
        "p₃ along the c-obstacle boundary (m)",
        "θ₃ (rad)",
        "hull perimeter (m)",
    );
    let path = descent((2.6, 2.2));
    let marks = grid_minima(&g);
    for ext in ["png", "svg"] {
        let t = std::time::Instant::now();
        figures::heatmap(
            &dir.join(format!("heatmap.{ext}")),
            &g,
            &axes,
            Some(&path),
            &marks,
        )
        .unwrap();
        eprintln!("heatmap 600×400 {ext}: {:?}", t.elapsed());
    }
    let big = sample_grid(1000, 1000);
    let t = std::time::Instant::now();
    figures::heatmap(&dir.join("heatmap-1000.png"), &big, &axes, None, &[]).unwrap();
    eprintln!("heatmap 1000×1000 png: {:?}", t.elapsed());
    // Holes (no data), a coarse grid, a path leaving the plot, a mark near the corner.
    let mut holes = sample_grid(30, 20);
    for iy in 0..holes.ny {
        for ix in 0..holes.nx {
            if ix + iy > 38 || (ix as i32 - 8).pow(2) + (iy as i32 - 5).pow(2) < 6 {
                holes.z[iy * holes.nx + ix] = f64::NAN;
            }
        }
    }
    let leaving = [(0.0, 0.0), (1.0, 1.0), (4.0, 3.0)];
    let corner = [(2.9, 2.4, "corner mark".to_owned())];
    let axes_h = Axes::new("Coarse grid with holes", "x", "y", "");
    figures::heatmap(
        &dir.join("holes.png"),
        &holes,
        &axes_h,
        Some(&leaving),
        &corner,
    )
    .unwrap();

    let xs: Vec<f64> = (0..300).map(|i| i as f64 * 0.04).collect();
    let series = vec![
        Series {
            name: "perimeter".into(),
            points: xs
                .iter()
                .map(|&x| (x, 6.0 + (x * 0.8).sin() * (-x / 8.0).exp()))
                .collect(),
        },
        Series {
            name: "rope tension".into(),
            points: xs
                .iter()
                .map(|&x| (x, 4.0 + 0.6 * (x * 1.3).cos()))
                .collect(),
        },
        Series {
            name: "samples".into(),
            points: (0..12).map(|i| (i as f64, 5.0 + 0.1 * i as f64)).collect(),
        },
    ];
    let vlines = vec![
        (2.0, "contact".to_owned()),
        (2.4, "jammed".to_owned()),
        (9.5, "settled".to_owned()),
    ];
    let axes = Axes::new("Flossing run", "time (s)", "length (m)", "");
    for ext in ["png", "svg"] {
        figures::line_plot(&dir.join(format!("lines.{ext}")), &series, &axes, &vlines).unwrap();
    }
    // Awkward labels: huge and tiny magnitudes, long texts.
    let stress = Grid::from_fn((-2.0e-4, 3.0e-4), (1.0e6, 4.0e6), 50, 40, |x, y| {
        x * y * 1e3
    });
    let long = Axes::new(
        "A very long title that keeps going and going to check that it is shrunk to fit the figure width",
        "a rather long x axis label with units in parentheses (micrometres per second squared)",
        "a long y label (N·m)",
        "colour bar label that is long (J)",
    );
    figures::heatmap(&dir.join("stress-heatmap.png"), &stress, &long, None, &[]).unwrap();
    let tiny = vec![Series {
        name: String::new(),
        points: (0..50)
            .map(|i| (1e6 + i as f64 * 2e4, 1e-5 * (i as f64).sqrt()))
            .collect(),
    }];
    figures::line_plot(
        &dir.join("stress-lines.png"),
        &tiny,
        &long,
        &[(1.5e6, "x".into())],
    )
    .unwrap();
    let (shapes, outlines) = sample_shapes();
    for ext in ["png", "svg"] {
        figures::scene(
            &dir.join(format!("scene.{ext}")),
            &shapes,
            &outlines,
            &Axes::new(
                "Arrangements: jammed (left) and settled (right)",
                "x (m)",
                "y (m)",
                "",
            ),
        )
        .unwrap();
    }
}
