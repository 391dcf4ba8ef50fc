//! A retained list of drawing calls that both back ends ([`crate::raster`], [`crate::svg`])
//! replay, so PNG and SVG come from exactly the same calls.

use crate::geom::{Path, Point, Rect};
use crate::Color;
use crate::RenderError;

/// How a stroke ends at open path ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineCap {
    Butt,
    Round,
    Square,
}

/// Stroke style. Widths and dash lengths are in drawing pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeStyle {
    pub color: Color,
    pub width: f64,
    /// On/off lengths; `None` for a solid line.
    pub dash: Option<Vec<f64>>,
    pub cap: LineCap,
}

impl StrokeStyle {
    /// Solid stroke with butt caps.
    pub fn solid(color: Color, width: f64) -> StrokeStyle {
        StrokeStyle { color, width, dash: None, cap: LineCap::Butt }
    }
    /// Dashed stroke (`on`, `off` lengths in pixels).
    pub fn dashed(color: Color, width: f64, on: f64, off: f64) -> StrokeStyle {
        StrokeStyle { color, width, dash: Some(vec![on, off]), cap: LineCap::Butt }
    }
    pub fn with_cap(mut self, cap: LineCap) -> StrokeStyle {
        self.cap = cap;
        self
    }
}

/// Horizontal text anchor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HAlign {
    Left,
    Center,
    Right,
}

/// Vertical text anchor: the anchor point is at the cap-height top, the middle of the
/// capitals, the baseline, or the bottom of the descenders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VAlign {
    Top,
    Middle,
    Baseline,
    Bottom,
}

/// Text style. `size` is in drawing pixels (use [`Drawing::pt`] to convert points).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextStyle {
    pub size: f64,
    pub color: Color,
    pub halign: HAlign,
    pub valign: VAlign,
    /// Counter-clockwise rotation on screen, degrees (90 = reads bottom to top).
    pub rotation: f64,
}

impl TextStyle {
    pub fn new(size: f64) -> TextStyle {
        TextStyle { size, color: Color::BLACK, halign: HAlign::Left, valign: VAlign::Baseline, rotation: 0.0 }
    }
    pub fn align(mut self, h: HAlign, v: VAlign) -> TextStyle {
        self.halign = h;
        self.valign = v;
        self
    }
    pub fn rotated(mut self, degrees: f64) -> TextStyle {
        self.rotation = degrees;
        self
    }
    pub fn color(mut self, c: Color) -> TextStyle {
        self.color = c;
        self
    }
}

/// An RGBA image (straight alpha, row-major, top row first) stretched over a rectangle.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
    /// Nearest-neighbour (crisp cells) when false; bilinear when true.
    pub smooth: bool,
}

/// A batch of spherocylinders sharing one radius (the fast path for colonies).
#[derive(Debug, Clone, PartialEq)]
pub struct Capsules {
    /// Axis end points (x0, y0, x1, y1) in drawing pixels; tip-to-tip length is |axis| + 2 r.
    pub axes: Vec<[f32; 4]>,
    pub radius: f32,
    pub colors: Vec<Color>,
    /// Outline colour and width in pixels, drawn inside the capsule.
    pub outline: Option<(Color, f32)>,
}

/// One drawing call.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Fill { path: Path, color: Color },
    Stroke { path: Path, style: StrokeStyle },
    Text { pos: Point, text: String, style: TextStyle },
    Image { rect: Rect, image: Image },
    Capsules(Capsules),
}

/// A drawing call with the clip rectangle in force when it was made.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub item: Item,
    pub clip: Option<Rect>,
}

/// A figure being drawn: pixel size, nominal dpi, background and the list of calls.
///
/// Coordinates are pixels of the output at `dpi` (x right, y down); the SVG writes the same
/// numbers as user units with the physical size width/dpi inches.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawing {
    pub width: u32,
    pub height: u32,
    pub dpi: f64,
    pub background: Color,
    pub elements: Vec<Element>,
    clip_stack: Vec<Rect>,
}

/// Largest side accepted, in pixels (keeps a typo from allocating gigabytes).
pub const MAX_SIDE: u32 = 16_384;

impl Drawing {
    /// Empty drawing of `width` × `height` pixels at `dpi`, white background.
    pub fn new(width: u32, height: u32, dpi: f64) -> Result<Drawing, RenderError> {
        for (field, v) in [("width", width), ("height", height)] {
            if v == 0 || v > MAX_SIDE {
                return Err(RenderError::InvalidSize { field, value: v as f64 });
            }
        }
        if !(dpi.is_finite() && dpi > 0.0) {
            return Err(RenderError::InvalidSize { field: "dpi", value: dpi });
        }
        Ok(Drawing { width, height, dpi, background: Color::WHITE, elements: Vec::new(), clip_stack: Vec::new() })
    }

    /// Drawing of a physical size in inches at `dpi` (6.4 × 4.8 in at 150 dpi → 960 × 720 px).
    pub fn inches(width_in: f64, height_in: f64, dpi: f64) -> Result<Drawing, RenderError> {
        let px = |v: f64, field| {
            let p = (v * dpi).round();
            if p.is_finite() && p >= 1.0 && p <= MAX_SIDE as f64 {
                Ok(p as u32)
            } else {
                Err(RenderError::InvalidSize { field, value: v })
            }
        };
        Drawing::new(px(width_in, "width_in")?, px(height_in, "height_in")?, dpi)
    }

    /// The whole drawing area.
    pub fn bounds(&self) -> Rect {
        Rect::new(0.0, 0.0, self.width as f64, self.height as f64)
    }

    /// Points (1/72 in) to drawing pixels at this dpi.
    pub fn pt(&self, points: f64) -> f64 {
        points * self.dpi / 72.0
    }

    /// Restrict later calls to `r` (intersected with the clip in force) until [`Self::pop_clip`].
    pub fn push_clip(&mut self, r: Rect) {
        let r = match self.clip_stack.last() {
            Some(c) => Rect {
                x0: r.x0.max(c.x0),
                y0: r.y0.max(c.y0),
                x1: r.x1.min(c.x1).max(r.x0.max(c.x0)),
                y1: r.y1.min(c.y1).max(r.y0.max(c.y0)),
            },
            None => r,
        };
        self.clip_stack.push(r);
    }

    /// Undo the latest [`Self::push_clip`] (no-op when none is in force).
    pub fn pop_clip(&mut self) {
        self.clip_stack.pop();
    }

    fn push(&mut self, item: Item) {
        self.elements.push(Element { item, clip: self.clip_stack.last().copied() });
    }

    pub fn fill(&mut self, path: Path, color: Color) {
        if !path.is_empty() && color.a > 0 {
            self.push(Item::Fill { path, color });
        }
    }

    pub fn stroke(&mut self, path: Path, style: StrokeStyle) {
        if !path.is_empty() && style.color.a > 0 && style.width > 0.0 {
            self.push(Item::Stroke { path, style });
        }
    }

    pub fn text(&mut self, pos: Point, text: &str, style: TextStyle) {
        if !text.is_empty() {
            self.push(Item::Text { pos, text: text.to_string(), style });
        }
    }

    /// Stretch an RGBA image over `rect`. Errors if the buffer is not width·height·4 bytes.
    pub fn image(&mut self, rect: Rect, image: Image) -> Result<(), RenderError> {
        let want = image.width as usize * image.height as usize * 4;
        if image.width == 0 || image.height == 0 || image.rgba.len() != want {
            return Err(RenderError::LengthMismatch {
                what: "image rgba buffer",
                expected: want,
                got: image.rgba.len(),
            });
        }
        self.push(Item::Image { rect, image });
        Ok(())
    }

    /// Add a batch of capsules. Errors if `colors` is neither length 1 nor one per axis.
    pub fn capsules(&mut self, c: Capsules) -> Result<(), RenderError> {
        if c.colors.len() != c.axes.len() && c.colors.len() != 1 {
            return Err(RenderError::LengthMismatch {
                what: "capsule colours",
                expected: c.axes.len(),
                got: c.colors.len(),
            });
        }
        if !c.axes.is_empty() {
            self.push(Item::Capsules(c));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_figure_size_and_validation() {
        let d = Drawing::inches(6.4, 4.8, 150.0).unwrap();
        assert_eq!((d.width, d.height), (960, 720));
        assert!((d.pt(72.0) - 150.0).abs() < 1e-12);
        assert!(matches!(Drawing::new(0, 10, 100.0), Err(RenderError::InvalidSize { field: "width", .. })));
        assert!(Drawing::inches(6.4, f64::NAN, 150.0).is_err());
        assert!(Drawing::new(10, 10, -1.0).is_err());
    }

    #[test]
    fn clips_nest_by_intersection() {
        let mut d = Drawing::new(100, 100, 72.0).unwrap();
        d.push_clip(Rect::new(0.0, 0.0, 50.0, 50.0));
        d.push_clip(Rect::new(25.0, 25.0, 75.0, 75.0));
        d.fill(Path::rect(Rect::new(0.0, 0.0, 10.0, 10.0)), Color::BLACK);
        d.pop_clip();
        d.pop_clip();
        d.fill(Path::rect(Rect::new(0.0, 0.0, 10.0, 10.0)), Color::BLACK);
        assert_eq!(d.elements[0].clip, Some(Rect::new(25.0, 25.0, 50.0, 50.0)));
        assert_eq!(d.elements[1].clip, None);
    }

    #[test]
    fn bad_buffers_are_errors() {
        let mut d = Drawing::new(10, 10, 72.0).unwrap();
        let img = Image { width: 2, height: 2, rgba: vec![0; 15], smooth: false };
        assert!(matches!(d.image(d.bounds(), img), Err(RenderError::LengthMismatch { expected: 16, got: 15, .. })));
        let c = Capsules { axes: vec![[0.0; 4]; 3], radius: 1.0, colors: vec![Color::BLACK; 2], outline: None };
        assert!(d.capsules(c).is_err());
    }
}
