//! Raster back end: replays a [`Drawing`] into an anti-aliased tiny-skia pixmap and
//! encodes PNG (with the dpi recorded in the pHYs chunk).

use crate::drawing::{Capsules, Drawing, Image, Item, LineCap, StrokeStyle};
use crate::geom::{pt, Path, Rect, Seg};
use crate::text;
use crate::{Color, RenderError};
use tiny_skia as sk;

/// Straight-alpha RGBA pixels of a rendered drawing (row-major, top row first).
#[derive(Debug, Clone, PartialEq)]
pub struct RgbaImage {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u8>,
}

impl RgbaImage {
    /// Pixel (x, y) as a [`Color`]; None outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<Color> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = 4 * (y as usize * self.width as usize + x as usize);
        let d = &self.data[i..i + 4];
        Some(Color::rgba(d[0], d[1], d[2], d[3]))
    }
}

fn paint(c: Color) -> sk::Paint<'static> {
    let mut p = sk::Paint::default();
    p.set_color_rgba8(c.r, c.g, c.b, c.a);
    p.anti_alias = true;
    p
}

/// Convert our path to a tiny-skia path (None when degenerate, e.g. a lone move-to).
fn sk_path(p: &Path) -> Option<sk::Path> {
    let mut b = sk::PathBuilder::new();
    for s in &p.segs {
        match *s {
            Seg::MoveTo(q) => b.move_to(q.x as f32, q.y as f32),
            Seg::LineTo(q) => b.line_to(q.x as f32, q.y as f32),
            Seg::CubicTo(c1, c2, q) => {
                b.cubic_to(c1.x as f32, c1.y as f32, c2.x as f32, c2.y as f32, q.x as f32, q.y as f32)
            }
            Seg::Close => b.close(),
        }
    }
    b.finish()
}

fn sk_stroke(st: &StrokeStyle) -> sk::Stroke {
    sk::Stroke {
        width: st.width as f32,
        line_cap: match st.cap {
            LineCap::Butt => sk::LineCap::Butt,
            LineCap::Round => sk::LineCap::Round,
            LineCap::Square => sk::LineCap::Square,
        },
        line_join: sk::LineJoin::Round,
        dash: st.dash.as_ref().and_then(|d| sk::StrokeDash::new(d.iter().map(|&v| v as f32).collect(), 0.0)),
        ..Default::default()
    }
}

/// Clip masks are rebuilt only when the clip rectangle changes between calls.
struct ClipCache {
    rect: Option<Rect>,
    mask: Option<sk::Mask>,
}

impl ClipCache {
    fn get(&mut self, clip: Option<Rect>, w: u32, h: u32) -> Option<&sk::Mask> {
        if clip != self.rect {
            self.rect = clip;
            self.mask = clip.and_then(|r| {
                let mut m = sk::Mask::new(w, h)?;
                let path = sk_path(&Path::rect(r))?;
                m.fill_path(&path, sk::FillRule::Winding, false, sk::Transform::identity());
                Some(m)
            });
        }
        self.mask.as_ref()
    }
}

/// Render to a premultiplied tiny-skia pixmap.
pub fn render_pixmap(d: &Drawing) -> Result<sk::Pixmap, RenderError> {
    let mut pm = sk::Pixmap::new(d.width, d.height)
        .ok_or(RenderError::InvalidSize { field: "width", value: d.width as f64 })?;
    let bg = d.background;
    pm.fill(sk::Color::from_rgba8(bg.r, bg.g, bg.b, bg.a));
    let mut clips = ClipCache { rect: None, mask: None };
    let id = sk::Transform::identity();
    for el in &d.elements {
        let mask = clips.get(el.clip, d.width, d.height);
        match &el.item {
            Item::Fill { path, color } => {
                if let Some(p) = sk_path(path) {
                    pm.fill_path(&p, &paint(*color), sk::FillRule::Winding, id, mask);
                }
            }
            Item::Stroke { path, style } => {
                if let Some(p) = sk_path(path) {
                    pm.stroke_path(&p, &paint(style.color), &sk_stroke(style), id, mask);
                }
            }
            Item::Text { pos, text: s, style } => {
                if let Some(p) = sk_path(&text::text_path(s, *pos, style)) {
                    pm.fill_path(&p, &paint(style.color), sk::FillRule::Winding, id, mask);
                }
            }
            Item::Image { rect, image } => draw_image(&mut pm, *rect, image, mask),
            Item::Capsules(c) => draw_capsules(&mut pm, c, mask),
        }
    }
    Ok(pm)
}

fn draw_image(pm: &mut sk::Pixmap, rect: Rect, img: &Image, mask: Option<&sk::Mask>) {
    let Some(mut src) = sk::Pixmap::new(img.width, img.height) else { return };
    for (px, c) in src.pixels_mut().iter_mut().zip(img.rgba.chunks_exact(4)) {
        let a = c[3] as u16;
        let pre = |v: u8| ((v as u16 * a + 127) / 255) as u8;
        if let Some(p) = sk::PremultipliedColorU8::from_rgba(pre(c[0]), pre(c[1]), pre(c[2]), c[3]) {
            *px = p;
        }
    }
    let quality = if img.smooth { sk::FilterQuality::Bilinear } else { sk::FilterQuality::Nearest };
    let pp = sk::PixmapPaint { quality, ..Default::default() };
    let t = sk::Transform::from_row(
        (rect.width() / img.width as f64) as f32,
        0.0,
        0.0,
        (rect.height() / img.height as f64) as f32,
        rect.x0 as f32,
        rect.y0 as f32,
    );
    pm.draw_pixmap(0, 0, src.as_ref(), &pp, t, mask);
}

/// Each capsule is filled as a closed outline (rectangle + two semicircular caps) with
/// anti-aliasing; an outline is a darker capsule under a smaller one.
fn draw_capsules(pm: &mut sk::Pixmap, c: &Capsules, mask: Option<&sk::Mask>) {
    let id = sk::Transform::identity();
    let r = c.radius as f64;
    let (w, h) = (pm.width() as f64, pm.height() as f64);
    for (i, a) in c.axes.iter().enumerate() {
        let [x0, y0, x1, y1] = a.map(|v| v as f64);
        // cull capsules entirely outside the pixmap
        if x0.max(x1) + r < 0.0 || x0.min(x1) - r > w || y0.max(y1) + r < 0.0 || y0.min(y1) - r > h {
            continue;
        }
        let col = c.colors[if c.colors.len() == 1 { 0 } else { i }];
        let (pa, pb) = (pt(x0, y0), pt(x1, y1));
        match c.outline {
            Some((oc, ow)) if (ow as f64) < r => {
                if let Some(p) = sk_path(&Path::capsule(pa, pb, r)) {
                    pm.fill_path(&p, &paint(oc), sk::FillRule::Winding, id, mask);
                }
                if let Some(p) = sk_path(&Path::capsule(pa, pb, r - ow as f64)) {
                    pm.fill_path(&p, &paint(col), sk::FillRule::Winding, id, mask);
                }
            }
            _ => {
                if let Some(p) = sk_path(&Path::capsule(pa, pb, r)) {
                    pm.fill_path(&p, &paint(col), sk::FillRule::Winding, id, mask);
                }
            }
        }
    }
}

/// Render to straight-alpha RGBA pixels.
pub fn render_rgba(d: &Drawing) -> Result<RgbaImage, RenderError> {
    let pm = render_pixmap(d)?;
    let mut data = Vec::with_capacity(pm.pixels().len() * 4);
    for p in pm.pixels() {
        let c = p.demultiply();
        data.extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
    }
    Ok(RgbaImage { width: d.width, height: d.height, data })
}

/// Encode straight-alpha RGBA pixels as PNG with `dpi` in the pHYs chunk. Fully opaque
/// images are written as RGB (smaller files).
pub fn encode_png(img: &RgbaImage, dpi: f64) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, img.width, img.height);
        let opaque = img.data.chunks_exact(4).all(|c| c[3] == 255);
        enc.set_color(if opaque { png::ColorType::Rgb } else { png::ColorType::Rgba });
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        let ppm = (dpi / 0.0254).round() as u32; // pixels per metre
        enc.set_pixel_dims(Some(png::PixelDimensions { xppu: ppm, yppu: ppm, unit: png::Unit::Meter }));
        let mut w = enc.write_header().map_err(|e| RenderError::Png(e.to_string()))?;
        let res = if opaque {
            let rgb: Vec<u8> = img.data.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2]]).collect();
            w.write_image_data(&rgb)
        } else {
            w.write_image_data(&img.data)
        };
        res.map_err(|e| RenderError::Png(e.to_string()))?;
    }
    Ok(out)
}

/// Render and encode as PNG bytes.
pub fn to_png(d: &Drawing) -> Result<Vec<u8>, RenderError> {
    encode_png(&render_rgba(d)?, d.dpi)
}
