//! colony-render: the drawing layer for the figures of the `colony` study.
//!
//! * [`Drawing`] records drawing calls once; [`raster`] replays them into an anti-aliased
//!   PNG (tiny-skia) and [`svg`] into an SVG document, so both formats show the same thing.
//! * Text uses the embedded DejaVu Sans ([`text`]); no system fonts are consulted.
//! * [`draw_colony`] draws rods as real spherocylinders; [`ColorMap`] holds published,
//!   perceptually uniform maps (viridis, cividis, cmocean phase/balance, twilight).
//! * [`plot`] has axes (linear/log), lines, scatter, error bars, histograms, heat maps with
//!   colour bars, director segments, quiver arrows, markers, insets and a panel grid.
//!
//! # Example
//! ```
//! use colony_render::{Drawing, RodShape, RodColors, View, ColorMap, draw_colony, geom::Rect};
//! let mut d = Drawing::new(200, 100, 150.0).unwrap();
//! let rods = [RodShape { x: 0.0, y: 0.0, theta: 0.3, length: 1.5 }];
//! let view = View::fit(Rect::new(-1.0, -0.5, 1.0, 0.5), d.bounds()).unwrap();
//! draw_colony(&mut d, &rods, 0.1, &RodColors::Orientation(ColorMap::Phase), &view).unwrap();
//! let png = colony_render::raster::to_png(&d).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! assert!(colony_render::svg::to_svg(&d).unwrap().contains("<line"));
//! ```

pub mod color;
pub mod colormap;
pub mod drawing;
mod error;
pub mod geom;
pub mod plot;
pub mod raster;
pub mod rods;
pub mod svg;
pub mod text;

pub use color::Color;
pub use colormap::{orientation_color, ColorMap, Norm, ScalarMap};
pub use drawing::{Drawing, HAlign, StrokeStyle, TextStyle, VAlign};
pub use error::RenderError;
pub use rods::{colony_bounds, draw_colony, draw_colony_styled, Outline, RodColors, RodShape, View};

use std::path::Path as FsPath;

impl Drawing {
    /// Write the drawing to `path`, PNG or SVG by the extension.
    pub fn save(&self, path: impl AsRef<FsPath>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let bytes = match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
            Some("png") => raster::to_png(self)?,
            Some("svg") => svg::to_svg(self)?.into_bytes(),
            _ => return Err(RenderError::UnknownFormat { path: path.display().to_string() }),
        };
        std::fs::write(path, bytes).map_err(|source| RenderError::Io { path: path.display().to_string(), source })
    }

    /// Write a small indexed-colour PNG (≤ 256 colours, see [`raster::encode_png_indexed`]),
    /// e.g. for pictures embedded in documentation.
    pub fn save_png_compact(&self, path: impl AsRef<FsPath>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let bytes = raster::encode_png_indexed(&raster::render_rgba(self)?, self.dpi, 3)?;
        std::fs::write(path, bytes).map_err(|source| RenderError::Io { path: path.display().to_string(), source })
    }

    /// Write `<stem>.png` and `<stem>.svg`.
    pub fn save_both(&self, stem: impl AsRef<FsPath>) -> Result<(), RenderError> {
        let stem = stem.as_ref();
        self.save(stem.with_extension("png"))?;
        self.save(stem.with_extension("svg"))
    }
}
