//! Raster back end: replays a [`Drawing`] into an anti-aliased tiny-skia pixmap and
//! encodes PNG (with the dpi recorded in the pHYs chunk).

use crate::drawing::{Capsules, Drawing, Image, Item, LineCap, StrokeStyle};
use crate::geom::{Path, Rect, Seg};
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
    let mut pm =
        sk::Pixmap::new(d.width, d.height).ok_or(RenderError::InvalidSize { field: "width", value: d.width as f64 })?;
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
    let Some(mut src) = sk::Pixmap::new(img.width, img.height) else {
        return;
    };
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

/// Rasterise capsules analytically from the distance δ of each pixel centre to the rod's
/// axis segment (the exact spherocylinder test δ ≤ r), with a one-pixel linear coverage
/// ramp: coverage = clamp(r + ½ − δ, 0, 1). Rods thinner than a pixel (r < ½) get the ramp
/// 2r·clamp(1 − δ, 0, 1), which keeps the covered area per unit length equal to 2r.
/// The outline is the outer band r − w < δ ≤ r, coloured [`outline_mix`].
///
/// This is ~20× faster than filling Bézier outlines (25,000 rods in a few tens of ms).
fn draw_capsules(pm: &mut sk::Pixmap, c: &Capsules, mask: Option<&sk::Mask>) {
    let (w, h) = (pm.width() as usize, pm.height() as usize);
    let r = c.radius;
    let ow = c.outline.map(|(_, ow)| ow.min(r)).unwrap_or(0.0);
    let mask = mask.map(|m| m.data());
    let data = pm.data_mut();
    for (i, a) in c.axes.iter().enumerate() {
        let fill = c.colors[if c.colors.len() == 1 { 0 } else { i }];
        let line = c.outline.map(|(oc, _)| outline_mix(fill, oc)).unwrap_or(fill);
        let fillf = [fill.r as f32, fill.g as f32, fill.b as f32];
        let linef = [line.r as f32, line.g as f32, line.b as f32];
        let [x0, y0, x1, y1] = *a;
        let reach = r + 1.0;
        // beyond this squared distance the coverage is zero
        let edge = if r >= 0.5 { r + 0.5 } else { 1.0 };
        let edge2 = edge * edge;
        let bx0 = (x0.min(x1) - reach).floor().max(0.0) as usize;
        let by0 = (y0.min(y1) - reach).floor().max(0.0) as usize;
        let bx1 = ((x0.max(x1) + reach).ceil().max(0.0) as usize).min(w);
        let by1 = ((y0.max(y1) + reach).ceil().max(0.0) as usize).min(h);
        let (dx, dy) = (x1 - x0, y1 - y0);
        let l2 = dx * dx + dy * dy;
        let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
        // unit normal of the axis: only pixels within `reach` of the axis line matter,
        // which bounds each row to a short x-interval for non-horizontal rods.
        let len = l2.sqrt();
        let (nx, ny) = if len > 0.0 { (-dy / len, dx / len) } else { (0.0, 1.0) };
        for py in by0..by1 {
            let cy = py as f32 + 0.5 - y0;
            let (mut rx0, mut rx1) = (bx0, bx1);
            if nx.abs() > 0.2 {
                // |nx·cx + ny·cy| ≤ reach  ⇔  cx ∈ [(−reach − ny·cy)/nx, (reach − ny·cy)/nx]
                let (ea, eb) = ((-reach - ny * cy) / nx, (reach - ny * cy) / nx);
                let (lo, hi) = (ea.min(eb) + x0 - 0.5, ea.max(eb) + x0 - 0.5);
                rx0 = rx0.max(lo.floor().max(0.0) as usize);
                rx1 = rx1.min(hi.ceil().max(0.0) as usize + 1);
            }
            for px in rx0..rx1 {
                let cx = px as f32 + 0.5 - x0;
                let t = ((cx * dx + cy * dy) * inv).clamp(0.0, 1.0);
                let (ex, ey) = (cx - t * dx, cy - t * dy);
                let d2 = ex * ex + ey * ey;
                if d2 >= edge2 {
                    continue;
                }
                let dist = d2.sqrt();
                let mut cov = if r >= 0.5 { (r + 0.5 - dist).min(1.0) } else { 2.0 * r * (1.0 - dist) };
                let idx = py * w + px;
                if let Some(m) = mask {
                    cov *= m[idx] as f32 / 255.0;
                }
                // colour: the outline band blends into the fill over one pixel
                let col = if ow > 0.0 && dist > r - ow - 0.5 {
                    let f = (r - ow + 0.5 - dist).clamp(0.0, 1.0);
                    [0, 1, 2].map(|k| linef[k] + f * (fillf[k] - linef[k]))
                } else {
                    fillf
                };
                let alpha = cov * fill.a as f32 / 255.0;
                let p = &mut data[4 * idx..4 * idx + 4];
                // src-over onto premultiplied destination
                for k in 0..3 {
                    p[k] = (col[k] * alpha + p[k] as f32 * (1.0 - alpha) + 0.5) as u8;
                }
                p[3] = (255.0 * alpha + p[3] as f32 * (1.0 - alpha) + 0.5) as u8;
            }
        }
    }
}

/// Opaque outline colour of a rod: `outline` composited over `fill` by its alpha, so a
/// translucent black outline darkens each rod's own colour (the same in PNG and SVG).
pub fn outline_mix(fill: Color, outline: Color) -> Color {
    let a = outline.a as f32 / 255.0;
    let m = |f: u8, o: u8| (f as f32 + a * (o as f32 - f as f32)).round() as u8;
    Color::rgb(m(fill.r, outline.r), m(fill.g, outline.g), m(fill.b, outline.b))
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
        enc.set_compression(png::Compression::Default);
        // per-row filter choice: 20–40 % smaller files for plots and colonies
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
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

/// Encode as an indexed (≤ 256 colour) PNG, quantised with NeuQuant (Dekker 1994, via the
/// `color_quant` crate; `sample` 1 = best, 30 = fastest). Colonies coloured by a map
/// compress 2–4× better this way, at the cost of slightly stepped anti-aliasing.
pub fn encode_png_indexed(img: &RgbaImage, dpi: f64, sample: i32) -> Result<Vec<u8>, RenderError> {
    let nq = color_quant::NeuQuant::new(sample.clamp(1, 30), 256, &img.data);
    let map = nq.color_map_rgba();
    let indices: Vec<u8> = img.data.chunks_exact(4).map(|c| nq.index_of(c) as u8).collect();
    let rgb: Vec<u8> = map.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2]]).collect();
    let alpha: Vec<u8> = map.chunks_exact(4).map(|c| c[3]).collect();
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, img.width, img.height);
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_palette(rgb);
        if alpha.iter().any(|&a| a != 255) {
            enc.set_trns(alpha);
        }
        enc.set_compression(png::Compression::Best);
        let ppm = (dpi / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions { xppu: ppm, yppu: ppm, unit: png::Unit::Meter }));
        let mut w = enc.write_header().map_err(|e| RenderError::Png(e.to_string()))?;
        w.write_image_data(&indices).map_err(|e| RenderError::Png(e.to_string()))?;
    }
    Ok(out)
}
