//! SVG back end: writes a [`Drawing`] as a standalone SVG 1.1 document. Shapes are vector
//! paths; text is `<text>` in the embedded font's family; images are inline PNG data URIs.

use crate::drawing::{Drawing, HAlign, Item, LineCap, StrokeStyle};
use crate::geom::{Path, Rect, Seg};
use crate::raster::{encode_png, outline_mix, RgbaImage};
use crate::text::{anchor_offset, FONT_FAMILY};
use crate::{Color, RenderError};
use std::collections::HashMap;
use std::fmt::Write;

/// Round to 2 decimals (0.01 px is far below visibility) to keep files small.
fn n(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if r == r.trunc() {
        format!("{}", r as i64)
    } else {
        format!("{r}")
    }
}

/// Escape text for XML character data and attribute values.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            _ => o.push(c),
        }
    }
    o
}

/// Standard base64 (RFC 4648 §4) with padding.
pub fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut o = String::with_capacity(data.len().div_ceil(3) * 4);
    for ch in data.chunks(3) {
        let b = [ch[0], *ch.get(1).unwrap_or(&0), *ch.get(2).unwrap_or(&0)];
        let v = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= ch.len() {
                o.push(A[(v >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                o.push('=');
            }
        }
    }
    o
}

fn path_data(p: &Path) -> String {
    let mut s = String::new();
    for seg in &p.segs {
        match *seg {
            Seg::MoveTo(q) => write!(s, "M{} {}", n(q.x), n(q.y)),
            Seg::LineTo(q) => write!(s, "L{} {}", n(q.x), n(q.y)),
            Seg::CubicTo(a, b, q) => {
                write!(s, "C{} {} {} {} {} {}", n(a.x), n(a.y), n(b.x), n(b.y), n(q.x), n(q.y))
            }
            Seg::Close => write!(s, "Z"),
        }
        .ok();
    }
    s
}

fn fill_attr(c: Color) -> String {
    if c.a == 255 {
        format!("fill=\"{}\"", c.hex())
    } else {
        format!("fill=\"{}\" fill-opacity=\"{}\"", c.hex(), n(c.alpha_f32() as f64))
    }
}

fn stroke_attr(st: &StrokeStyle) -> String {
    let mut s = format!("fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"", st.color.hex(), n(st.width));
    if st.color.a != 255 {
        write!(s, " stroke-opacity=\"{}\"", n(st.color.alpha_f32() as f64)).ok();
    }
    let cap = match st.cap {
        LineCap::Butt => None,
        LineCap::Round => Some("round"),
        LineCap::Square => Some("square"),
    };
    if let Some(c) = cap {
        write!(s, " stroke-linecap=\"{c}\"").ok();
    }
    s.push_str(" stroke-linejoin=\"round\"");
    if let Some(d) = &st.dash {
        let v: Vec<String> = d.iter().map(|&x| n(x)).collect();
        write!(s, " stroke-dasharray=\"{}\"", v.join(" ")).ok();
    }
    s
}

/// Write the drawing as an SVG document.
pub fn to_svg(d: &Drawing) -> Result<String, RenderError> {
    let mut s = String::new();
    let (w, h) = (d.width as f64, d.height as f64);
    writeln!(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>").ok();
    writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" \
         width=\"{}in\" height=\"{}in\" viewBox=\"0 0 {} {}\">",
        n(w / d.dpi),
        n(h / d.dpi),
        d.width,
        d.height
    )
    .ok();
    // clip paths, one per distinct rectangle
    let mut clip_ids: HashMap<[u64; 4], usize> = HashMap::new();
    let key = |r: &Rect| [r.x0.to_bits(), r.y0.to_bits(), r.x1.to_bits(), r.y1.to_bits()];
    let mut defs = String::new();
    for el in &d.elements {
        if let Some(r) = el.clip {
            let next = clip_ids.len();
            clip_ids.entry(key(&r)).or_insert_with(|| {
                writeln!(
                    defs,
                    "<clipPath id=\"c{next}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
                    n(r.x0),
                    n(r.y0),
                    n(r.width()),
                    n(r.height())
                )
                .ok();
                next
            });
        }
    }
    if !defs.is_empty() {
        writeln!(s, "<defs>\n{defs}</defs>").ok();
    }
    if d.background.a > 0 {
        writeln!(s, "<rect width=\"100%\" height=\"100%\" {}/>", fill_attr(d.background)).ok();
    }
    writeln!(s, "<g font-family=\"{}\">", escape(FONT_FAMILY)).ok();
    for el in &d.elements {
        let clip = el.clip.map(|r| format!(" clip-path=\"url(#c{})\"", clip_ids[&key(&r)])).unwrap_or_default();
        match &el.item {
            Item::Fill { path, color } => {
                writeln!(s, "<path d=\"{}\" {}{clip}/>", path_data(path), fill_attr(*color)).ok();
            }
            Item::Stroke { path, style } => {
                writeln!(s, "<path d=\"{}\" {}{clip}/>", path_data(path), stroke_attr(style)).ok();
            }
            Item::Text { pos, text, style } => {
                // Baseline offset from our metrics; horizontal anchoring by text-anchor so
                // it stays right if a viewer substitutes a font with other advances.
                let (_, dy) = anchor_offset(text, style);
                let anchor = match style.halign {
                    HAlign::Left => "start",
                    HAlign::Center => "middle",
                    HAlign::Right => "end",
                };
                let rot =
                    if style.rotation != 0.0 { format!(" rotate({})", n(-style.rotation)) } else { String::new() };
                writeln!(
                    s,
                    "<text transform=\"translate({} {}){rot}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\" {}{clip}>{}</text>",
                    n(pos.x),
                    n(pos.y),
                    n(dy),
                    n(style.size),
                    fill_attr(style.color),
                    escape(text)
                )
                .ok();
            }
            Item::Image { rect, image } => {
                let png = encode_png(
                    &RgbaImage { width: image.width, height: image.height, data: image.rgba.clone() },
                    d.dpi,
                )?;
                let rendering = if image.smooth {
                    ""
                } else {
                    " image-rendering=\"optimizeSpeed\" style=\"image-rendering:pixelated\""
                };
                writeln!(
                    s,
                    "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\"{rendering}{clip} \
                     xlink:href=\"data:image/png;base64,{}\"/>",
                    n(rect.x0),
                    n(rect.y0),
                    n(rect.width()),
                    n(rect.height()),
                    base64(&png)
                )
                .ok();
            }
            Item::Capsules(c) => {
                // A spherocylinder is exactly a segment stroked with round caps, width 2r.
                // With an outline each rod is a wide darker line under a narrower one, rod by
                // rod, so overlaps stack as in the raster back end.
                let inner = match c.outline {
                    Some((oc, ow)) if ow < c.radius => Some((oc, c.radius - ow)),
                    _ => None,
                };
                let full = n(2.0 * c.radius as f64);
                let w = if inner.is_some() { String::new() } else { format!(" stroke-width=\"{full}\"") };
                writeln!(s, "<g stroke-linecap=\"round\"{w}{clip}>").ok();
                for (i, a) in c.axes.iter().enumerate() {
                    let fill = c.colors[if c.colors.len() == 1 { 0 } else { i }];
                    let xy = format!(
                        "x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"",
                        n(a[0] as f64),
                        n(a[1] as f64),
                        n(a[2] as f64),
                        n(a[3] as f64)
                    );
                    match inner {
                        Some((oc, ri)) => {
                            let o = outline_mix(fill, oc).hex();
                            writeln!(s, "<line {xy} stroke=\"{o}\" stroke-width=\"{full}\"/>").ok();
                            writeln!(
                                s,
                                "<line {xy} stroke=\"{}\" stroke-width=\"{}\"/>",
                                fill.hex(),
                                n(2.0 * ri as f64)
                            )
                            .ok();
                        }
                        None => {
                            writeln!(s, "<line {xy} stroke=\"{}\"/>", fill.hex()).ok();
                        }
                    }
                }
                writeln!(s, "</g>").ok();
            }
        }
    }
    writeln!(s, "</g>\n</svg>").ok();
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        // RFC 4648 §10 test vectors
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }

    #[test]
    fn escapes_markup_and_rounds_numbers() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert_eq!(n(1.004), "1");
        assert_eq!(n(-2.346), "-2.35");
    }
}
