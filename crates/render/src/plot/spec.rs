//! Styles of plot series. Sizes are in points (1/72 in) and scale with the dpi.

use crate::Color;

/// Line style of a series: colour, width (pt), optional dash (on, off in pt), legend label.
#[derive(Debug, Clone, PartialEq)]
pub struct LineSpec {
    pub color: Color,
    pub width: f64,
    pub dash: Option<(f64, f64)>,
    pub label: Option<String>,
}

impl LineSpec {
    /// Solid 1.5 pt line.
    pub fn new(color: Color) -> LineSpec {
        LineSpec { color, width: 1.5, dash: None, label: None }
    }
    pub fn width(mut self, pt: f64) -> LineSpec {
        self.width = pt;
        self
    }
    /// Dashed, 4 pt on / 2.5 pt off.
    pub fn dashed(mut self) -> LineSpec {
        self.dash = Some((4.0, 2.5));
        self
    }
    /// Dotted, 1 pt on / 2 pt off.
    pub fn dotted(mut self) -> LineSpec {
        self.dash = Some((1.0, 2.0));
        self
    }
    pub fn label(mut self, s: &str) -> LineSpec {
        self.label = Some(s.to_string());
        self
    }
}

/// Marker shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Square,
    Triangle,
    Cross,
}

/// Marker style: shape, size (diameter, pt), fill colour, label.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerSpec {
    pub marker: Marker,
    pub size: f64,
    pub color: Color,
    pub label: Option<String>,
}

impl MarkerSpec {
    /// 5 pt circles.
    pub fn new(color: Color) -> MarkerSpec {
        MarkerSpec { marker: Marker::Circle, size: 5.0, color, label: None }
    }
    pub fn marker(mut self, m: Marker) -> MarkerSpec {
        self.marker = m;
        self
    }
    pub fn size(mut self, pt: f64) -> MarkerSpec {
        self.size = pt;
        self
    }
    pub fn label(mut self, s: &str) -> MarkerSpec {
        self.label = Some(s.to_string());
        self
    }
}

/// Histogram bar style: fill, edge colour, label.
#[derive(Debug, Clone, PartialEq)]
pub struct HistSpec {
    pub fill: Color,
    pub edge: Option<Color>,
    pub label: Option<String>,
}

impl HistSpec {
    /// Translucent fill (alpha 0.55) with an opaque edge in the same colour, so two
    /// overlapping histograms stay readable.
    pub fn new(color: Color) -> HistSpec {
        HistSpec { fill: color.with_alpha(0.55), edge: Some(color), label: None }
    }
    pub fn label(mut self, s: &str) -> HistSpec {
        self.label = Some(s.to_string());
        self
    }
}

/// Arrow style for quiver plots and heading markers: colour, shaft width (pt).
#[derive(Debug, Clone, PartialEq)]
pub struct ArrowSpec {
    pub color: Color,
    pub width: f64,
    pub label: Option<String>,
}

impl ArrowSpec {
    pub fn new(color: Color) -> ArrowSpec {
        ArrowSpec { color, width: 1.0, label: None }
    }
    pub fn width(mut self, pt: f64) -> ArrowSpec {
        self.width = pt;
        self
    }
    pub fn label(mut self, s: &str) -> ArrowSpec {
        self.label = Some(s.to_string());
        self
    }
}

/// Where the legend box goes inside the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
}
