//! Plot primitives: [`Axes`] collects series in data coordinates and renders them, with
//! ticks, labels and a legend, into a rectangle of a [`crate::Drawing`].
//!
//! # Example
//! ```
//! use colony_render::plot::{Axes, LineSpec};
//! use colony_render::{Color, Drawing};
//! let mut d = Drawing::inches(6.4, 4.8, 150.0).unwrap();
//! let t: Vec<f64> = (1..50).map(|i| i as f64 * 0.1).collect();
//! let msd: Vec<f64> = t.iter().map(|t| t * t).collect();
//! let mut ax = Axes::new().xlabel("t g / l₀").ylabel("MSD / l₀²").log_x().log_y();
//! ax.line(&t, &msd, LineSpec::new(Color::BLACK).label("+1/2")).unwrap();
//! let area = d.bounds();
//! let frame = ax.render(&mut d, area).unwrap();
//! assert!(frame.plot.width() > 600.0);
//! ```

mod colorbar;
mod hist;
mod layout;
mod legend;
mod marks;
mod render;
pub mod scale;
mod spec;

pub use colorbar::Colorbar;
pub use hist::{density, histogram, mean};
pub use layout::{grid, panel_label};
pub use render::{render_aligned, Frame, Margins};
pub use scale::{Scale, ScaleKind};
pub use spec::{ArrowSpec, Corner, HistSpec, LineSpec, Marker, MarkerSpec};

use crate::rods::RodShape;
use crate::{Color, RenderError, ScalarMap};

/// A scalar field on a regular grid covering [x0, x1] × [y0, y1]; `values[j·nx + i]` is
/// cell (i, j) with j = 0 the bottom row (smallest y). NaN cells are left transparent.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatGrid {
    pub nx: usize,
    pub ny: usize,
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    pub values: Vec<f64>,
}

impl HeatGrid {
    /// Grid with validation: values.len() = nx·ny, non-empty extent.
    pub fn new(nx: usize, ny: usize, extent: (f64, f64, f64, f64), values: Vec<f64>) -> Result<HeatGrid, RenderError> {
        if values.len() != nx * ny || nx == 0 || ny == 0 {
            return Err(RenderError::LengthMismatch {
                what: "heat grid values (nx·ny)",
                expected: nx * ny,
                got: values.len(),
            });
        }
        let (x0, x1, y0, y1) = extent;
        if !(x1 > x0 && y1 > y0) {
            return Err(RenderError::InvalidArgument { what: "heat grid extent", why: format!("{extent:?} is empty") });
        }
        Ok(HeatGrid { nx, ny, x0, x1, y0, y1, values })
    }
    /// Centre of cell (i, j).
    pub fn cell_center(&self, i: usize, j: usize) -> (f64, f64) {
        let dx = (self.x1 - self.x0) / self.nx as f64;
        let dy = (self.y1 - self.y0) / self.ny as f64;
        (self.x0 + (i as f64 + 0.5) * dx, self.y0 + (j as f64 + 0.5) * dy)
    }
}

/// Rod colouring owned by a plot series (see [`crate::RodColors`]).
#[derive(Debug, Clone, PartialEq)]
pub enum SeriesRodColors {
    Uniform(Color),
    PerRod(Vec<Color>),
    Orientation(crate::ColorMap),
}

/// One thing drawn in data coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum Series {
    Line {
        xs: Vec<f64>,
        ys: Vec<f64>,
        spec: LineSpec,
    },
    Scatter {
        xs: Vec<f64>,
        ys: Vec<f64>,
        spec: MarkerSpec,
    },
    ErrorBars {
        xs: Vec<f64>,
        ys: Vec<f64>,
        yerr: Vec<f64>,
        spec: MarkerSpec,
    },
    Hist {
        edges: Vec<f64>,
        counts: Vec<f64>,
        spec: HistSpec,
    },
    VLine {
        x: f64,
        spec: LineSpec,
    },
    HLine {
        y: f64,
        spec: LineSpec,
    },
    Heatmap {
        grid: HeatGrid,
        map: ScalarMap,
    },
    /// Headless segments of length `length` (data units) centred on the points: director field.
    Segments {
        xs: Vec<f64>,
        ys: Vec<f64>,
        angles: Vec<f64>,
        length: f64,
        spec: LineSpec,
    },
    /// Arrows from (x, y) to (x + s·u, y + s·v).
    Quiver {
        xs: Vec<f64>,
        ys: Vec<f64>,
        us: Vec<f64>,
        vs: Vec<f64>,
        scale: f64,
        spec: ArrowSpec,
    },
    /// Fixed-size arrows (length in pt) centred on the points along `angles`: e.g. +1/2 defects.
    Headings {
        xs: Vec<f64>,
        ys: Vec<f64>,
        angles: Vec<f64>,
        length: f64,
        spec: ArrowSpec,
    },
    Rods {
        rods: Vec<RodShape>,
        diameter: f64,
        colors: SeriesRodColors,
    },
    Rect {
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        spec: LineSpec,
    },
    Text {
        x: f64,
        y: f64,
        text: String,
        size: f64,
        color: Color,
    },
}

/// Optional axis limits and scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisSpec {
    pub kind: ScaleKind,
    pub lim: Option<(f64, f64)>,
}

/// A set of axes: labels, scales, series and legend placement.
#[derive(Debug, Clone, PartialEq)]
pub struct Axes {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub x: AxisSpec,
    pub y: AxisSpec,
    /// Same number of pixels per data unit on both axes (for colony pictures and fields).
    pub equal_aspect: bool,
    pub legend: Option<Corner>,
    /// Font size of tick labels (pt); axis labels are 1.1×, titles 1.2×.
    pub font_pt: f64,
    /// Draw the frame, ticks and tick labels.
    pub show_axes: bool,
    /// Fill of the plot area (None: transparent).
    pub background: Option<Color>,
    pub series: Vec<Series>,
}

impl Default for Axes {
    fn default() -> Self {
        Axes::new()
    }
}

fn check_len(what: &'static str, a: usize, b: usize) -> Result<(), RenderError> {
    if a != b {
        return Err(RenderError::LengthMismatch { what, expected: a, got: b });
    }
    Ok(())
}

impl Axes {
    /// Empty linear axes, 10 pt tick labels, legend in the upper right.
    pub fn new() -> Axes {
        Axes {
            title: String::new(),
            xlabel: String::new(),
            ylabel: String::new(),
            x: AxisSpec { kind: ScaleKind::Linear, lim: None },
            y: AxisSpec { kind: ScaleKind::Linear, lim: None },
            equal_aspect: false,
            legend: Some(Corner::UpperRight),
            font_pt: 10.0,
            show_axes: true,
            background: None,
            series: Vec::new(),
        }
    }
    pub fn title(mut self, s: &str) -> Axes {
        self.title = s.to_string();
        self
    }
    pub fn xlabel(mut self, s: &str) -> Axes {
        self.xlabel = s.to_string();
        self
    }
    pub fn ylabel(mut self, s: &str) -> Axes {
        self.ylabel = s.to_string();
        self
    }
    pub fn log_x(mut self) -> Axes {
        self.x.kind = ScaleKind::Log;
        self
    }
    pub fn log_y(mut self) -> Axes {
        self.y.kind = ScaleKind::Log;
        self
    }
    pub fn xlim(mut self, lo: f64, hi: f64) -> Axes {
        self.x.lim = Some((lo, hi));
        self
    }
    pub fn ylim(mut self, lo: f64, hi: f64) -> Axes {
        self.y.lim = Some((lo, hi));
        self
    }
    pub fn equal(mut self) -> Axes {
        self.equal_aspect = true;
        self
    }
    pub fn legend_at(mut self, c: Option<Corner>) -> Axes {
        self.legend = c;
        self
    }
    pub fn font(mut self, pt: f64) -> Axes {
        self.font_pt = pt;
        self
    }
    pub fn hide_axes(mut self) -> Axes {
        self.show_axes = false;
        self
    }
    pub fn background(mut self, c: Color) -> Axes {
        self.background = Some(c);
        self
    }

    /// Line (polyline, e.g. a trajectory) through the points; NaN values break the line.
    pub fn line(&mut self, xs: &[f64], ys: &[f64], spec: LineSpec) -> Result<&mut Self, RenderError> {
        check_len("line ys", xs.len(), ys.len())?;
        self.series.push(Series::Line { xs: xs.to_vec(), ys: ys.to_vec(), spec });
        Ok(self)
    }
    pub fn scatter(&mut self, xs: &[f64], ys: &[f64], spec: MarkerSpec) -> Result<&mut Self, RenderError> {
        check_len("scatter ys", xs.len(), ys.len())?;
        self.series.push(Series::Scatter { xs: xs.to_vec(), ys: ys.to_vec(), spec });
        Ok(self)
    }
    /// Markers with symmetric vertical error bars y ± yerr.
    pub fn errorbar(
        &mut self,
        xs: &[f64],
        ys: &[f64],
        yerr: &[f64],
        spec: MarkerSpec,
    ) -> Result<&mut Self, RenderError> {
        check_len("errorbar ys", xs.len(), ys.len())?;
        check_len("errorbar yerr", xs.len(), yerr.len())?;
        self.series.push(Series::ErrorBars { xs: xs.to_vec(), ys: ys.to_vec(), yerr: yerr.to_vec(), spec });
        Ok(self)
    }
    /// Bars between consecutive `edges` (edges.len() = counts.len() + 1), see [`histogram`].
    pub fn hist(&mut self, edges: &[f64], counts: &[f64], spec: HistSpec) -> Result<&mut Self, RenderError> {
        check_len("histogram edges (counts + 1)", counts.len() + 1, edges.len())?;
        self.series.push(Series::Hist { edges: edges.to_vec(), counts: counts.to_vec(), spec });
        Ok(self)
    }
    /// Vertical line at x across the plot (e.g. a mean).
    pub fn vline(&mut self, x: f64, spec: LineSpec) -> &mut Self {
        self.series.push(Series::VLine { x, spec });
        self
    }
    pub fn hline(&mut self, y: f64, spec: LineSpec) -> &mut Self {
        self.series.push(Series::HLine { y, spec });
        self
    }
    /// Heat map of a scalar grid through `map` (linear axes).
    pub fn heatmap(&mut self, grid: HeatGrid, map: ScalarMap) -> &mut Self {
        self.series.push(Series::Heatmap { grid, map });
        self
    }
    /// Director field: headless segments of `length` (data units) along `angles` (radians).
    pub fn segments(
        &mut self,
        xs: &[f64],
        ys: &[f64],
        angles: &[f64],
        length: f64,
        spec: LineSpec,
    ) -> Result<&mut Self, RenderError> {
        check_len("segment ys", xs.len(), ys.len())?;
        check_len("segment angles", xs.len(), angles.len())?;
        self.series.push(Series::Segments { xs: xs.to_vec(), ys: ys.to_vec(), angles: angles.to_vec(), length, spec });
        Ok(self)
    }
    /// Quiver arrows from (x, y) to (x + scale·u, y + scale·v) in data units.
    pub fn quiver(
        &mut self,
        xs: &[f64],
        ys: &[f64],
        us: &[f64],
        vs: &[f64],
        scale: f64,
        spec: ArrowSpec,
    ) -> Result<&mut Self, RenderError> {
        check_len("quiver ys", xs.len(), ys.len())?;
        check_len("quiver us", xs.len(), us.len())?;
        check_len("quiver vs", xs.len(), vs.len())?;
        self.series.push(Series::Quiver {
            xs: xs.to_vec(),
            ys: ys.to_vec(),
            us: us.to_vec(),
            vs: vs.to_vec(),
            scale,
            spec,
        });
        Ok(self)
    }
    /// Arrow markers of `length_pt` centred on the points, pointing along `angles`
    /// (radians, data frame): e.g. +1/2 defects along their heading.
    pub fn headings(
        &mut self,
        xs: &[f64],
        ys: &[f64],
        angles: &[f64],
        length_pt: f64,
        spec: ArrowSpec,
    ) -> Result<&mut Self, RenderError> {
        check_len("heading ys", xs.len(), ys.len())?;
        check_len("heading angles", xs.len(), angles.len())?;
        self.series.push(Series::Headings {
            xs: xs.to_vec(),
            ys: ys.to_vec(),
            angles: angles.to_vec(),
            length: length_pt,
            spec,
        });
        Ok(self)
    }
    /// Rods as spherocylinders in data coordinates (use with [`Axes::equal`]).
    pub fn rods(
        &mut self,
        rods: &[RodShape],
        diameter: f64,
        colors: SeriesRodColors,
    ) -> Result<&mut Self, RenderError> {
        if let SeriesRodColors::PerRod(c) = &colors {
            check_len("rod colours", rods.len(), c.len())?;
        }
        self.series.push(Series::Rods { rods: rods.to_vec(), diameter, colors });
        Ok(self)
    }
    /// Rectangle outline in data coordinates (e.g. the zoom box of an inset).
    pub fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, spec: LineSpec) -> &mut Self {
        self.series.push(Series::Rect { x0: x0.min(x1), y0: y0.min(y1), x1: x0.max(x1), y1: y0.max(y1), spec });
        self
    }
    /// Text at a data point (size in pt).
    pub fn text(&mut self, x: f64, y: f64, text: &str, size_pt: f64, color: Color) -> &mut Self {
        self.series.push(Series::Text { x, y, text: text.to_string(), size: size_pt, color });
        self
    }
}
