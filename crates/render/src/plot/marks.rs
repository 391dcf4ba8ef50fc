//! Markers and arrows, drawn in pixels: shared by the plot series and their legend swatches.

use super::spec::{Marker, MarkerSpec};
use crate::drawing::{Drawing, StrokeStyle};
use crate::geom::{pt, Path, Point, Rect};
use crate::Color;

/// Filled marker path of diameter `size` px at p.
fn marker_path(m: Marker, p: Point, size: f64) -> Path {
    let r = 0.5 * size;
    match m {
        Marker::Circle => Path::circle(p, r),
        Marker::Square => Path::rect(Rect::new(p.x - 0.85 * r, p.y - 0.85 * r, p.x + 0.85 * r, p.y + 0.85 * r)),
        Marker::Triangle => {
            Path::polygon(&[pt(p.x, p.y - r), pt(p.x + 0.87 * r, p.y + 0.5 * r), pt(p.x - 0.87 * r, p.y + 0.5 * r)])
        }
        Marker::Cross => Path::new(), // stroked, see draw_marker
    }
}

pub(super) fn draw_marker(d: &mut Drawing, spec: &MarkerSpec, p: Point) {
    let size = d.pt(spec.size);
    if spec.marker == Marker::Cross {
        let r = 0.5 * size;
        let st = StrokeStyle::solid(spec.color, d.pt(1.2));
        d.stroke(Path::polyline(&[pt(p.x - r, p.y - r), pt(p.x + r, p.y + r)]), st.clone());
        d.stroke(Path::polyline(&[pt(p.x - r, p.y + r), pt(p.x + r, p.y - r)]), st);
    } else {
        d.fill(marker_path(spec.marker, p, size), spec.color);
    }
}

/// Arrow from a to b: shaft of width w px and a triangular head of length ≈ 4.5 w (at most
/// half the arrow) and half-width ≈ 1.8 w.
pub(super) fn draw_arrow(d: &mut Drawing, a: Point, b: Point, w: f64, color: Color) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len = dx.hypot(dy);
    if len.is_nan() || len <= 1e-9 {
        return;
    }
    let (ux, uy) = (dx / len, dy / len);
    let hl = (4.5 * w).min(0.5 * len).max(0.0);
    let hw = 1.8 * w * hl / (4.5 * w);
    let base = pt(b.x - hl * ux, b.y - hl * uy);
    d.stroke(Path::polyline(&[a, base]), StrokeStyle::solid(color, w));
    d.fill(Path::polygon(&[b, pt(base.x - hw * uy, base.y + hw * ux), pt(base.x + hw * uy, base.y - hw * ux)]), color);
}
