//! Publication-quality figures in SVG and PNG: heat maps of potential slices with settling paths
//! (the paper's Figures 6-8), line plots, and scenes of box arrangements.
//!
//! Every function takes the output path and picks the format from its extension (`.svg` or
//! `.png`, see [`Format::from_path`]). Figures are 1000 × 750 (pixels for PNG, user units for
//! SVG). Text uses DejaVu Sans: PNG output rasterises it from a copy embedded in the binary
//! (no system font or fontconfig needed); SVG output names `font-family="DejaVu Sans,
//! sans-serif"` and leaves text as `<text>` elements.
//!
//! Files are written atomically: the figure is rendered in memory, written to a temporary file
//! in the destination directory and renamed over the destination, so an error never leaves a
//! partial file at `path` (an existing file there is left as it was).
//!
//! Units belong in the caller's axis labels (for example `"θ₃ (rad)"`).

mod colormap;
mod floor;
mod font;
mod heatmap;
mod layout;
mod lines;
mod output;
mod scene;
mod ticks;

use std::path::{Path, PathBuf};

pub use colormap::{tension_colour, viridis, TENSION_STOPS};

/// A regular grid of values `z[iy][ix]` over `x` in `[x_min, x_max]` (`nx` columns) and `y`
/// in `[y_min, y_max]` (`ny` rows).
///
/// The rectangle is divided into `nx × ny` equal cells; cell `(ix, iy)` covers
/// `x_min + ix·dx ..= x_min + (ix+1)·dx` and `y_min + iy·dy ..= y_min + (iy+1)·dy` with
/// `dx = (x_max − x_min)/nx`, `dy = (y_max − y_min)/ny`, so row `iy = 0` is at the bottom.
/// [`Grid::from_fn`] samples a function at the cell centres ([`Grid::cell_center`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Left edge of the grid, in data units.
    pub x_min: f64,
    /// Right edge of the grid, in data units; must be greater than `x_min`.
    pub x_max: f64,
    /// Bottom edge of the grid, in data units.
    pub y_min: f64,
    /// Top edge of the grid, in data units; must be greater than `y_min`.
    pub y_max: f64,
    /// Number of columns (cells along `x`), at least 1.
    pub nx: usize,
    /// Number of rows (cells along `y`), at least 1.
    pub ny: usize,
    /// Row-major values, `z[iy * nx + ix]`, length `nx * ny`. A non-finite value (NaN, ±∞)
    /// means "no data" and is drawn in grey.
    pub z: Vec<f64>,
}

impl Grid {
    /// Samples `f(x, y)` at the centres of an `nx × ny` grid of cells over
    /// `x_range.0..x_range.1` × `y_range.0..y_range.1`.
    pub fn from_fn(
        x_range: (f64, f64),
        y_range: (f64, f64),
        nx: usize,
        ny: usize,
        mut f: impl FnMut(f64, f64) -> f64,
    ) -> Grid {
        let mut grid = Grid {
            x_min: x_range.0,
            x_max: x_range.1,
            y_min: y_range.0,
            y_max: y_range.1,
            nx,
            ny,
            z: Vec::with_capacity(nx * ny),
        };
        for iy in 0..ny {
            for ix in 0..nx {
                let (x, y) = grid.cell_center(ix, iy);
                grid.z.push(f(x, y));
            }
        }
        grid
    }

    /// The data coordinates of the centre of cell `(ix, iy)`.
    pub fn cell_center(&self, ix: usize, iy: usize) -> (f64, f64) {
        let dx = (self.x_max - self.x_min) / self.nx as f64;
        let dy = (self.y_max - self.y_min) / self.ny as f64;
        (
            self.x_min + (ix as f64 + 0.5) * dx,
            self.y_min + (iy as f64 + 0.5) * dy,
        )
    }

    /// The value of cell `(ix, iy)`, `z[iy * nx + ix]`.
    ///
    /// # Panics
    /// If the cell is outside the grid.
    pub fn get(&self, ix: usize, iy: usize) -> f64 {
        assert!(
            ix < self.nx && iy < self.ny,
            "cell ({ix}, {iy}) outside the grid"
        );
        self.z[iy * self.nx + ix]
    }

    /// The smallest and largest finite values, or `None` when no value is finite.
    pub fn finite_range(&self) -> Option<(f64, f64)> {
        self.z
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(None, |acc, v| match acc {
                None => Some((v, v)),
                Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
            })
    }

    fn validate(&self) -> Result<(), FigureError> {
        let bad = |msg: String| Err(FigureError::InvalidData(msg));
        if self.nx == 0 || self.ny == 0 {
            return bad(format!(
                "grid is {} × {} cells; need at least 1 × 1",
                self.nx, self.ny
            ));
        }
        if self.z.len() != self.nx * self.ny {
            return bad(format!(
                "grid has {} values for {} × {} cells (expected {})",
                self.z.len(),
                self.nx,
                self.ny,
                self.nx * self.ny
            ));
        }
        let finite = [self.x_min, self.x_max, self.y_min, self.y_max]
            .iter()
            .all(|v| v.is_finite());
        if !finite || self.x_max <= self.x_min || self.y_max <= self.y_min {
            return bad(format!(
                "grid extent x {}..{}, y {}..{} is not a finite rectangle with min < max",
                self.x_min, self.x_max, self.y_min, self.y_max
            ));
        }
        Ok(())
    }
}

/// Title and axis labels of a figure. Units are part of the label text.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Axes {
    /// Figure title, drawn centred above the plot (empty: no title).
    pub title: String,
    /// Label under the x axis.
    pub x_label: String,
    /// Label left of the y axis, reading bottom to top.
    pub y_label: String,
    /// Colour bar label of a heat map, right of the colour bar (unused by other figures).
    pub z_label: String,
}

impl Axes {
    /// Builds the labels from string slices.
    pub fn new(title: &str, x_label: &str, y_label: &str, z_label: &str) -> Axes {
        Axes {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            z_label: z_label.to_owned(),
        }
    }
}

/// An output file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Scalable vector graphics (`.svg`), text as `<text>` elements.
    Svg,
    /// Portable network graphics (`.png`), 1000 × 750 pixels, RGB.
    Png,
}

impl Format {
    /// The file extensions accepted by [`Format::from_path`].
    pub const EXTENSIONS: [&'static str; 2] = ["svg", "png"];

    /// Picks the format from the path's extension, case-insensitively: `.svg` or `.png`.
    ///
    /// # Errors
    /// [`FigureError::UnsupportedExtension`] for any other extension or none.
    pub fn from_path(path: &Path) -> Result<Format, FigureError> {
        let ext = path.extension().and_then(|e| e.to_str());
        match ext.map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(FigureError::UnsupportedExtension {
                path: path.to_path_buf(),
                extension: path.extension().map(|e| e.to_string_lossy().into_owned()),
            }),
        }
    }

    /// The canonical file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

/// A named series of a line plot: `y(x)` as points, drawn in order. Non-finite points break
/// the line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Legend entry (empty: the series has no legend entry).
    pub name: String,
    /// The points `(x, y)` in data units.
    pub points: Vec<(f64, f64)>,
}

/// A polygon of a [`scene`], in data units.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shape {
    /// Vertices in order (either orientation); the polygon is closed implicitly.
    pub vertices: Vec<(f64, f64)>,
    /// Text drawn at the polygon's centroid (empty: no label).
    pub label: String,
    /// Index into the colour-blind-safe palette (wraps around), see [`palette`].
    pub color: usize,
    /// Fill the polygon with a translucent tint of its colour (the outline is always drawn).
    pub filled: bool,
}

/// The categorical palette used for series and shapes (Okabe–Ito, colour-blind safe), as RGB;
/// index `i` is used modulo its length.
pub fn palette(i: usize) -> (u8, u8, u8) {
    const P: [(u8, u8, u8); 8] = [
        (0, 114, 178),   // blue
        (213, 94, 0),    // vermillion
        (0, 158, 115),   // bluish green
        (230, 159, 0),   // orange
        (204, 121, 167), // reddish purple
        (86, 180, 233),  // sky blue
        (0, 0, 0),       // black
        (240, 228, 66),  // yellow
    ];
    P[i % P.len()]
}

/// Errors of figure output.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The path's extension is not one of [`Format::EXTENSIONS`].
    #[error(
        "unsupported figure extension {} for {}: use .svg or .png",
        .extension.as_deref().map(|e| format!("\".{e}\"")).unwrap_or_else(|| "(none)".to_owned()),
        .path.display()
    )]
    UnsupportedExtension {
        /// The rejected path.
        path: PathBuf,
        /// Its extension, if it has one.
        extension: Option<String>,
    },
    /// Reading or writing a file failed.
    #[error("cannot write figure {}: {source}", .path.display())]
    Io {
        /// The file being written (the destination, or the temporary file next to it).
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The data cannot be drawn (empty or inconsistent grid, non-finite extent, ...).
    #[error("invalid figure data: {0}")]
    InvalidData(String),
    /// The plotting library or the PNG encoder failed.
    #[error("plotting failed: {0}")]
    Plot(String),
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for FigureError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        FigureError::Plot(e.to_string())
    }
}

/// Writes a heat map of `grid` with a colour bar (viridis, labelled `axes.z_label`).
///
/// `overlay`, if given, is a polyline in data coordinates (e.g. a settling path) drawn over the
/// map in white with a dark halo, with a circle at its first point and a square at its last
/// (explained in a small legend). Each of `marks` is a point `(x, y, label)` (e.g. a local
/// minimum) drawn as a red cross with its label beside it. Non-finite grid values are grey.
///
/// Large grids are resampled to the plot's pixel resolution (averaging the cells that fall
/// into a pixel), and the map is embedded as one raster image, in SVG too.
///
/// # Errors
/// Unsupported extension, invalid grid (see [`Grid`]), I/O or plotting failure.
pub fn heatmap(
    path: &Path,
    grid: &Grid,
    axes: &Axes,
    overlay: Option<&[(f64, f64)]>,
    marks: &[(f64, f64, String)],
) -> Result<(), FigureError> {
    let format = Format::from_path(path)?;
    grid.validate()?;
    let fig = heatmap::Heatmap {
        grid,
        axes,
        overlay,
        marks,
    };
    output::write(path, format, &fig)
}

/// Writes a line plot of one or more named series `y(x)`, with a legend of the named series
/// and optional vertical marker lines `(x, label)` drawn dashed with their label at the top.
///
/// Axis ranges cover all finite points and marker lines. Series with few points also get
/// point markers.
///
/// # Errors
/// Unsupported extension, I/O or plotting failure.
pub fn line_plot(
    path: &Path,
    series: &[Series],
    axes: &Axes,
    vlines: &[(f64, String)],
) -> Result<(), FigureError> {
    let format = Format::from_path(path)?;
    let fig = lines::LinePlot {
        series,
        axes,
        vlines,
    };
    output::write(path, format, &fig)
}

/// Writes a scene of polygons with equal aspect ratio (one data unit is as long on both axes):
/// e.g. the box outlines of an arrangement, or several arrangements side by side, titled
/// `axes.title` with `axes.x_label` and `axes.y_label` on the axes (`axes.z_label` unused).
///
/// Each [`Shape`] is outlined in its palette colour, optionally filled with a translucent tint,
/// and labelled at its centroid. `outlines` are extra polylines drawn dashed and thinner in
/// dark grey (e.g. a convex hull; repeat the first vertex to close one).
///
/// # Errors
/// Unsupported extension, I/O or plotting failure.
pub fn scene(
    path: &Path,
    shapes: &[Shape],
    outlines: &[Vec<(f64, f64)>],
    axes: &Axes,
) -> Result<(), FigureError> {
    let format = Format::from_path(path)?;
    let fig = scene::Scene {
        shapes,
        outlines,
        axes,
    };
    output::write(path, format, &fig)
}

/// A top-down snapshot of a run's floor for [`floor`]: what the HTML replay shows at one
/// instant, in its colours.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Floor {
    /// Title drawn above the plot.
    pub title: String,
    /// The boxes.
    pub boxes: Vec<FloorBox>,
    /// The robots (or pullers).
    pub robots: Vec<FloorRobot>,
    /// The ropes.
    pub ropes: Vec<FloorRope>,
    /// Top of the tension colour scale, N (> 0).
    pub tension_scale_n: f64,
    /// What the scale is, printed with the colour bar's label (e.g. `"scale fixed for the
    /// scenario"`, `"scale fitted to this snapshot"`).
    pub tension_scale_note: String,
}

/// A box of a [`Floor`]: a rectangle's four corners (m, in order) and its label (`"box 3"`;
/// drawn inside the box when it fits, else only its number, else not at all).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FloorBox {
    /// Corners, m, in order round the rectangle.
    pub corners: Vec<(f64, f64)>,
    /// Label.
    pub label: String,
}

/// A robot of a [`Floor`]: its outline filled in its colour, a heading tick, and a tag with
/// its name and state placed outside it, clear of the rope where there is room.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FloorRobot {
    /// Name, first line of its tag.
    pub name: String,
    /// State, second line of its tag.
    pub state: String,
    /// Outline, m (a polygon; a disk as a many-sided one).
    pub outline: Vec<(f64, f64)>,
    /// Centre, m.
    pub centre: (f64, f64),
    /// Heading, rad, counter-clockwise from +x.
    pub heading_rad: f64,
    /// Distance from the centre to its front, m (the heading tick's length).
    pub front_m: f64,
    /// Fill colour, sRGB (the replay's: [`crate::replay::robot_colour`]).
    pub colour: (u8, u8, u8),
}

/// A rope of a [`Floor`]: its nodes (m) and the tension of each segment (N), drawn thick
/// and coloured by tension as in the replay.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FloorRope {
    /// Nodes, m.
    pub nodes: Vec<(f64, f64)>,
    /// Tension of each segment, N (one fewer than nodes).
    pub tensions_n: Vec<f64>,
}

/// Writes a [`Floor`] snapshot: equal aspect, axes `x (m)` and `y (m)`, the rope coloured by
/// tension with a colour bar from 0 to `tension_scale_n` N.
///
/// # Errors
/// Unsupported extension, a non-positive tension scale ([`FigureError::InvalidData`]), I/O
/// or plotting failure.
pub fn floor(path: &Path, floor: &Floor) -> Result<(), FigureError> {
    let format = Format::from_path(path)?;
    if !(floor.tension_scale_n.is_finite() && floor.tension_scale_n > 0.0) {
        return Err(FigureError::InvalidData(format!(
            "the tension scale must be positive and finite, got {} N",
            floor.tension_scale_n
        )));
    }
    output::write(path, format, &floor::FloorFigure { floor })
}

/// `"#rrggbb"` as sRGB, or mid grey when it is not such a colour.
pub fn hex_colour(hex: &str) -> (u8, u8, u8) {
    let h = hex.trim_start_matches('#');
    let part = |i: usize| h.get(i..i + 2).and_then(|s| u8::from_str_radix(s, 16).ok());
    match (h.len(), part(0), part(2), part(4)) {
        (6, Some(r), Some(g), Some(b)) => (r, g, b),
        _ => (128, 128, 128),
    }
}
