//! Legend box: one row per labelled series, with a swatch of its style.

use super::marks::{draw_arrow, draw_marker};
use super::spec::{Corner, LineSpec, MarkerSpec};
use crate::drawing::{Drawing, HAlign, StrokeStyle, TextStyle, VAlign};
use crate::geom::{pt, Path, Rect};
use crate::text::text_width;
use crate::Color;

pub(super) enum Swatch {
    Line(LineSpec),
    Marker(MarkerSpec),
    Patch(Color, Option<Color>),
    Arrow(Color, f64),
}

pub(super) struct LegendEntry {
    pub label: String,
    pub swatch: Swatch,
}

/// Draw the legend in `corner` of the plot area; `fs` is the text size in pixels.
pub(super) fn draw_legend(d: &mut Drawing, plot: Rect, entries: &[LegendEntry], corner: Corner, fs: f64) {
    let pad = 0.6 * fs;
    let row = 1.45 * fs;
    let sw = 2.2 * fs;
    let w = pad + sw + 0.6 * fs + entries.iter().map(|e| text_width(&e.label, fs)).fold(0.0, f64::max) + pad;
    let h = 2.0 * (0.5 * pad) + row * entries.len() as f64;
    let gap = 0.6 * fs;
    let x0 = match corner {
        Corner::UpperLeft | Corner::LowerLeft => plot.x0 + gap,
        _ => plot.x1 - gap - w,
    };
    let y0 = match corner {
        Corner::UpperLeft | Corner::UpperRight => plot.y0 + gap,
        _ => plot.y1 - gap - h,
    };
    let b = Rect::xywh(x0, y0, w, h);
    d.fill(Path::rect(b), Color::rgba(255, 255, 255, 220));
    d.stroke(Path::rect(b), StrokeStyle::solid(Color::rgb(190, 190, 190), d.pt(0.6)));
    for (k, e) in entries.iter().enumerate() {
        let cy = y0 + 0.5 * pad + (k as f64 + 0.5) * row;
        let (sx0, sx1) = (x0 + pad, x0 + pad + sw);
        match &e.swatch {
            Swatch::Line(s) => {
                let mut st = StrokeStyle::solid(s.color, d.pt(s.width));
                if let Some((on, off)) = s.dash {
                    st.dash = Some(vec![d.pt(on), d.pt(off)]);
                }
                d.stroke(Path::polyline(&[pt(sx0, cy), pt(sx1, cy)]), st);
            }
            Swatch::Marker(m) => draw_marker(d, m, pt(0.5 * (sx0 + sx1), cy)),
            Swatch::Patch(fill, edge) => {
                let r = Rect::new(sx0, cy - 0.4 * fs, sx1, cy + 0.4 * fs);
                d.fill(Path::rect(r), *fill);
                if let Some(e) = edge {
                    d.stroke(Path::rect(r), StrokeStyle::solid(*e, d.pt(0.8)));
                }
            }
            Swatch::Arrow(c, w) => {
                let w = d.pt(*w);
                draw_arrow(d, pt(sx0, cy), pt(sx1, cy), w, *c)
            }
        }
        d.text(pt(sx1 + 0.6 * fs, cy), &e.label, TextStyle::new(fs).align(HAlign::Left, VAlign::Middle));
    }
}
