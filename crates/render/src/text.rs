//! The embedded font (DejaVu Sans, `assets/DejaVuSans.ttf`, Bitstream Vera licence in
//! `assets/DejaVuSans-LICENSE.txt`): metrics for layout and glyph outlines for raster text.
//! No system font lookup happens at build or run time.

use crate::drawing::{HAlign, TextStyle, VAlign};
use crate::geom::{pt, Path, Point};
use std::sync::OnceLock;
use ttf_parser::{Face, OutlineBuilder};

/// The bytes of the embedded font file.
pub static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The family name SVG output refers to (same metrics as the embedded font).
pub const FONT_FAMILY: &str = "DejaVu Sans, Bitstream Vera Sans, Verdana, sans-serif";

fn face() -> &'static Face<'static> {
    static FACE: OnceLock<Face<'static>> = OnceLock::new();
    // The font is compiled in and known good; a parse failure is a build defect.
    FACE.get_or_init(|| Face::parse(FONT_BYTES, 0).expect("embedded DejaVuSans.ttf parses"))
}

/// Vertical font metrics in em (fractions of the font size).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Height of capital letters above the baseline.
    pub cap_height: f64,
    /// Ascender above the baseline (positive).
    pub ascender: f64,
    /// Descender below the baseline (positive number).
    pub descender: f64,
}

/// Metrics of the embedded font.
pub fn metrics() -> Metrics {
    let f = face();
    let upm = f.units_per_em() as f64;
    // DejaVu's OS/2 table (version 1) has no cap height: use the top of "H".
    let cap = f
        .capital_height()
        .map(|c| c as f64)
        .or_else(|| f.glyph_index('H').and_then(|g| f.glyph_bounding_box(g)).map(|b| b.y_max as f64))
        .unwrap_or(0.73 * upm);
    Metrics { cap_height: cap / upm, ascender: f.ascender() as f64 / upm, descender: -(f.descender() as f64) / upm }
}

/// Advance width of `text` at font size `size` (pixels), without kerning.
pub fn text_width(text: &str, size: f64) -> f64 {
    let f = face();
    let upm = f.units_per_em() as f64;
    let units: f64 = text
        .chars()
        .map(|c| {
            let g = f.glyph_index(c).unwrap_or(ttf_parser::GlyphId(0));
            f.glyph_hor_advance(g).unwrap_or(0) as f64
        })
        .sum();
    units * size / upm
}

/// Offset (dx, dy) from the anchor to the start of the baseline, in the text's own
/// (unrotated, y-down) frame, for the given alignment.
pub fn anchor_offset(text: &str, style: &TextStyle) -> (f64, f64) {
    let w = text_width(text, style.size);
    let m = metrics();
    let dx = match style.halign {
        HAlign::Left => 0.0,
        HAlign::Center => -0.5 * w,
        HAlign::Right => -w,
    };
    let dy = match style.valign {
        VAlign::Top => m.cap_height * style.size,
        VAlign::Middle => 0.5 * m.cap_height * style.size,
        VAlign::Baseline => 0.0,
        VAlign::Bottom => -m.descender * style.size,
    };
    (dx, dy)
}

/// Glyph outlines of `text` placed at `pos` with `style`'s size, alignment and rotation,
/// as one path in drawing coordinates (fill it with the non-zero rule).
pub fn text_path(text: &str, pos: Point, style: &TextStyle) -> Path {
    let f = face();
    let s = style.size / f.units_per_em() as f64;
    let (dx, dy) = anchor_offset(text, style);
    let (sin, cos) = style.rotation.to_radians().sin_cos();
    let mut b =
        Builder { path: Path::new(), cur: pt(0.0, 0.0), start: pt(0.0, 0.0), pen: 0.0, s, dx, dy, cos, sin, pos };
    for c in text.chars() {
        let g = f.glyph_index(c).unwrap_or(ttf_parser::GlyphId(0));
        f.outline_glyph(g, &mut b);
        b.pen += f.glyph_hor_advance(g).unwrap_or(0) as f64;
    }
    b.path
}

/// Collects glyph outlines, mapping font units (y up) to rotated drawing pixels.
struct Builder {
    path: Path,
    cur: Point,
    start: Point,
    pen: f64,
    s: f64,
    dx: f64,
    dy: f64,
    cos: f64,
    sin: f64,
    pos: Point,
}

impl Builder {
    fn map(&self, x: f32, y: f32) -> Point {
        // local frame: x right, y down, baseline start at (dx, dy)
        let lx = self.dx + (self.pen + x as f64) * self.s;
        let ly = self.dy - y as f64 * self.s;
        // counter-clockwise on screen (y down): x' = x cos + y sin, y' = −x sin + y cos
        pt(self.pos.x + lx * self.cos + ly * self.sin, self.pos.y - lx * self.sin + ly * self.cos)
    }
}

impl OutlineBuilder for Builder {
    fn move_to(&mut self, x: f32, y: f32) {
        let p = self.map(x, y);
        self.path.move_to(p);
        self.cur = p;
        self.start = p;
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let p = self.map(x, y);
        self.path.line_to(p);
        self.cur = p;
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        // Exact degree elevation: c1 = p0 + 2/3 (q − p0), c2 = p + 2/3 (q − p).
        let (q, p, p0) = (self.map(x1, y1), self.map(x, y), self.cur);
        let c1 = pt(p0.x + 2.0 / 3.0 * (q.x - p0.x), p0.y + 2.0 / 3.0 * (q.y - p0.y));
        let c2 = pt(p.x + 2.0 / 3.0 * (q.x - p.x), p.y + 2.0 / 3.0 * (q.y - p.y));
        self.path.cubic_to(c1, c2, p);
        self.cur = p;
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (c1, c2, p) = (self.map(x1, y1), self.map(x2, y2), self.map(x, y));
        self.path.cubic_to(c1, c2, p);
        self.cur = p;
    }
    fn close(&mut self) {
        self.path.close();
        self.cur = self.start;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Seg;

    #[test]
    fn metrics_match_dejavu_sans() {
        // DejaVu Sans: 2048 units/em, ascender 1901, descender −483, cap height 1493.
        let m = metrics();
        assert!((m.ascender - 1901.0 / 2048.0).abs() < 1e-9);
        assert!((m.descender - 483.0 / 2048.0).abs() < 1e-9);
        assert!((m.cap_height - 1493.0 / 2048.0).abs() < 1e-9);
        // advance of "0" is 1303 units in DejaVu Sans; widths add up without kerning.
        assert!((text_width("0", 2048.0) - 1303.0).abs() < 1e-9);
        assert!((text_width("00", 10.0) - 2.0 * text_width("0", 10.0)).abs() < 1e-12);
        assert!(text_width("l₀ θ τ ² −", 10.0) > 0.0);
    }

    fn bbox(p: &Path) -> (f64, f64, f64, f64) {
        let mut b = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for s in &p.segs {
            if let Seg::MoveTo(q) | Seg::LineTo(q) | Seg::CubicTo(_, _, q) = *s {
                b = (b.0.min(q.x), b.1.min(q.y), b.2.max(q.x), b.3.max(q.y));
            }
        }
        b
    }

    #[test]
    fn alignment_and_rotation_place_glyphs() {
        let st = TextStyle::new(20.0).align(HAlign::Center, VAlign::Top);
        let (x0, y0, x1, y1) = bbox(&text_path("H", pt(100.0, 50.0), &st));
        // "H" is a capital: top at the anchor, centred horizontally.
        assert!((y0 - 50.0).abs() < 0.05, "{y0}");
        assert!((y1 - (50.0 + metrics().cap_height * 20.0)).abs() < 0.05);
        assert!(((x0 + x1) / 2.0 - 100.0).abs() < 0.5);
        // Rotated 90° CCW: the text runs upwards, so its extent is vertical.
        let st = TextStyle::new(20.0).rotated(90.0);
        let (x0, y0, x1, y1) = bbox(&text_path("HHHH", pt(100.0, 100.0), &st));
        assert!(y1 - y0 > 3.0 * (x1 - x0), "{x0} {y0} {x1} {y1}");
        assert!(y1 <= 100.5 && x1 <= 100.5);
    }
}
