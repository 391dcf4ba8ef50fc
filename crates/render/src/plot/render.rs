//! Rendering of [`Axes`]: limits, layout of the plot area, series, frame and ticks.

use super::legend::{draw_legend, LegendEntry, Swatch};
use super::marks::{draw_arrow, draw_marker};
use super::scale::{auto_limits, Scale, ScaleKind};
use super::spec::{ArrowSpec, LineSpec};
use super::{Axes, Series, SeriesRodColors};
use crate::drawing::{Drawing, HAlign, Image, StrokeStyle, TextStyle, VAlign};
use crate::geom::{pt, Path, Point, Rect};
use crate::rods::{colony_bounds, draw_colony, RodColors, View};
use crate::text::{metrics, text_width};
use crate::{Color, RenderError};

/// Space around a plot area, pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    pub left: f64,
    pub top: f64,
    pub right: f64,
    pub bottom: f64,
}

/// Draw several axes into `cells` with the same margins (the largest each side needs), so
/// plot areas of a row or grid of panels line up.
pub fn render_aligned(d: &mut Drawing, axes: &[&Axes], cells: &[Rect]) -> Result<Vec<Frame>, RenderError> {
    if axes.len() != cells.len() {
        return Err(RenderError::LengthMismatch { what: "panel cells", expected: axes.len(), got: cells.len() });
    }
    let mut m = Margins { left: 0.0, top: 0.0, right: 0.0, bottom: 0.0 };
    for a in axes {
        let k = a.margins(d)?;
        m = Margins {
            left: m.left.max(k.left),
            top: m.top.max(k.top),
            right: m.right.max(k.right),
            bottom: m.bottom.max(k.bottom),
        };
    }
    axes.iter().zip(cells).map(|(a, c)| a.render_at(d, c.inset(m.left, m.top, m.right, m.bottom))).collect()
}

/// Where an [`Axes`] was drawn: the plot area in pixels and the two scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub plot: Rect,
    pub x: Scale,
    pub y: Scale,
}

impl Frame {
    /// Pixel position of data point (x, y) (y up in data, down in pixels).
    pub fn to_px(&self, x: f64, y: f64) -> Point {
        pt(self.plot.x0 + self.x.frac(x) * self.plot.width(), self.plot.y1 - self.y.frac(y) * self.plot.height())
    }

    /// Pixels per data unit along x (meaningful for linear axes).
    pub fn px_per_unit(&self) -> f64 {
        self.plot.width() / (self.x.hi - self.x.lo)
    }

    /// A rectangle in axes fractions (0..1 from the bottom-left of the plot area), for insets.
    pub fn inset(&self, fx0: f64, fy0: f64, fx1: f64, fy1: f64) -> Rect {
        let p = &self.plot;
        Rect::new(p.x0 + fx0 * p.width(), p.y1 - fy0 * p.height(), p.x0 + fx1 * p.width(), p.y1 - fy1 * p.height())
    }

    /// Mark the data region shown by `inset` with a box on these axes and join the two
    /// nearest corner pairs of the box and the inset with thin lines.
    pub fn indicate_zoom(&self, d: &mut Drawing, inset: &Frame, color: Color) {
        let a = self.to_px(inset.x.lo, inset.y.lo);
        let b = self.to_px(inset.x.hi, inset.y.hi);
        let region = Rect::new(a.x, a.y, b.x, b.y);
        let st = StrokeStyle::solid(color, d.pt(0.8));
        d.stroke(Path::rect(region), st.clone());
        let corners = |r: &Rect| [pt(r.x0, r.y0), pt(r.x1, r.y0), pt(r.x0, r.y1), pt(r.x1, r.y1)];
        let (rc, ic) = (corners(&region), corners(&inset.plot));
        let mut pairs: Vec<(f64, usize)> = (0..4).map(|k| ((rc[k].x - ic[k].x).hypot(rc[k].y - ic[k].y), k)).collect();
        pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
        for &(_, k) in &pairs[..2] {
            d.stroke(Path::polyline(&[rc[k], ic[k]]), st.clone());
        }
    }
}

/// Data extent accumulator for one axis.
#[derive(Default)]
struct Extent {
    lo: f64,
    hi: f64,
    any: bool,
}

impl Extent {
    fn add(&mut self, v: f64, kind: ScaleKind) {
        if !(v.is_finite() && (kind == ScaleKind::Linear || v > 0.0)) {
            return;
        }
        if self.any {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        } else {
            (self.lo, self.hi, self.any) = (v, v, true);
        }
    }
}

fn stroke_of(d: &Drawing, s: &LineSpec) -> StrokeStyle {
    let mut st = StrokeStyle::solid(s.color, d.pt(s.width));
    if let Some((on, off)) = s.dash {
        st.dash = Some(vec![d.pt(on), d.pt(off)]);
    }
    st
}

impl Axes {
    fn extents(&self) -> (Extent, Extent, bool, bool) {
        let (kx, ky) = (self.x.kind, self.y.kind);
        let (mut ex, mut ey) = (Extent::default(), Extent::default());
        let (mut tight, mut hist) = (false, false);
        for s in &self.series {
            match s {
                Series::Line { xs, ys, .. } | Series::Scatter { xs, ys, .. } | Series::Headings { xs, ys, .. } => {
                    xs.iter().for_each(|&v| ex.add(v, kx));
                    ys.iter().for_each(|&v| ey.add(v, ky));
                }
                Series::ErrorBars { xs, ys, yerr, .. } => {
                    xs.iter().for_each(|&v| ex.add(v, kx));
                    for (y, e) in ys.iter().zip(yerr) {
                        ey.add(y - e.abs(), ky);
                        ey.add(y + e.abs(), ky);
                    }
                }
                Series::Hist { edges, counts, .. } => {
                    hist = true;
                    edges.iter().for_each(|&v| ex.add(v, kx));
                    counts.iter().for_each(|&v| ey.add(v, ky));
                    ey.add(0.0, ky);
                }
                Series::VLine { x, .. } => ex.add(*x, kx),
                Series::HLine { y, .. } => ey.add(*y, ky),
                Series::Heatmap { grid, .. } => {
                    tight = true;
                    ex.add(grid.x0, kx);
                    ex.add(grid.x1, kx);
                    ey.add(grid.y0, ky);
                    ey.add(grid.y1, ky);
                }
                Series::Segments { xs, ys, length, .. } => {
                    xs.iter().for_each(|&v| {
                        ex.add(v - 0.5 * length, kx);
                        ex.add(v + 0.5 * length, kx)
                    });
                    ys.iter().for_each(|&v| {
                        ey.add(v - 0.5 * length, ky);
                        ey.add(v + 0.5 * length, ky)
                    });
                }
                Series::Quiver { xs, ys, us, vs, scale, .. } => {
                    for i in 0..xs.len() {
                        ex.add(xs[i], kx);
                        ex.add(xs[i] + scale * us[i], kx);
                        ey.add(ys[i], ky);
                        ey.add(ys[i] + scale * vs[i], ky);
                    }
                }
                Series::Rods { rods, diameter, .. } => {
                    tight = true;
                    if let Some(b) = colony_bounds(rods, *diameter) {
                        ex.add(b.x0, kx);
                        ex.add(b.x1, kx);
                        ey.add(b.y0, ky);
                        ey.add(b.y1, ky);
                    }
                }
                Series::Rect { x0, y0, x1, y1, .. } => {
                    ex.add(*x0, kx);
                    ex.add(*x1, kx);
                    ey.add(*y0, ky);
                    ey.add(*y1, ky);
                }
                Series::Text { x, y, .. } => {
                    ex.add(*x, kx);
                    ey.add(*y, ky);
                }
            }
        }
        (ex, ey, tight, hist)
    }

    fn scales(&self) -> Result<(Scale, Scale), RenderError> {
        let (ex, ey, tight, hist) = self.extents();
        let margin = if tight { 0.0 } else { 0.05 };
        let make =
            |spec: &super::AxisSpec, e: &Extent, sticky_zero: bool, name: &'static str| -> Result<Scale, RenderError> {
                let (lo, hi) = match spec.lim {
                    Some(l) => l,
                    None if e.any => {
                        let (mut lo, hi) = auto_limits(spec.kind, e.lo, e.hi, margin);
                        if sticky_zero && spec.kind == ScaleKind::Linear && e.lo == 0.0 {
                            lo = 0.0;
                        }
                        (lo, hi)
                    }
                    None => match spec.kind {
                        ScaleKind::Linear => (0.0, 1.0),
                        ScaleKind::Log => (1.0, 10.0),
                    },
                };
                if !(lo.is_finite() && hi.is_finite() && hi > lo) || (spec.kind == ScaleKind::Log && lo <= 0.0) {
                    return Err(RenderError::InvalidArgument {
                        what: name,
                        why: format!("limits [{lo}, {hi}] are empty, inverted or not positive on a log axis"),
                    });
                }
                Ok(Scale { kind: spec.kind, lo, hi })
            };
        Ok((make(&self.x, &ex, false, "x axis limits")?, make(&self.y, &ey, hist, "y axis limits")?))
    }

    /// [`Axes::render`] into the whole drawing.
    pub fn render_full(&self, d: &mut Drawing) -> Result<Frame, RenderError> {
        let area = d.bounds();
        self.render(d, area)
    }

    /// Room (pixels) needed around the plot area for ticks, tick labels, axis labels and
    /// title, measured with the embedded font.
    pub fn margins(&self, d: &Drawing) -> Result<Margins, RenderError> {
        let (xs, ys) = self.scales()?;
        let fs = d.pt(self.font_pt);
        let ls = 1.1 * fs;
        let tick = d.pt(3.5);
        let pad = d.pt(3.5);
        let m = metrics();
        let (xt, yt) = (xs.ticks(), ys.ticks());
        let label_w = |t: &[super::scale::Tick]| {
            t.iter().filter_map(|t| t.label.as_ref()).map(|l| text_width(l, fs)).fold(0.0, f64::max)
        };
        let (left, bottom, top, right) = if self.show_axes {
            let left = pad
                + tick
                + pad
                + label_w(&yt)
                + if self.ylabel.is_empty() { 0.0 } else { pad + ls * (m.ascender + m.descender) };
            let bottom = tick
                + pad
                + fs * (m.cap_height + m.descender)
                + pad
                + if self.xlabel.is_empty() { 0.0 } else { ls * (m.ascender + m.descender) };
            // room for the top y tick label (half a cap height) and for the last x label
            let top = if self.title.is_empty() { pad + 0.5 * fs } else { 1.2 * fs * (m.ascender + m.descender) + pad };
            let last_x = xt.iter().rev().find_map(|t| t.label.as_ref().map(|l| (t.value, text_width(l, fs))));
            let right = last_x.map(|(v, w)| if xs.frac(v) > 0.98 { 0.5 * w + pad } else { pad }).unwrap_or(pad);
            (left, bottom, top, right.max(pad))
        } else {
            let top = if self.title.is_empty() { 0.0 } else { 1.2 * fs * (m.ascender + m.descender) + pad };
            (0.0, 0.0, top, 0.0)
        };
        Ok(Margins { left, top, right, bottom })
    }

    /// Lay out and draw the axes into `outer` (which includes room for tick labels, axis
    /// labels and title). Returns the [`Frame`] for placing insets, colour bars or extra
    /// drawing in data coordinates.
    pub fn render(&self, d: &mut Drawing, outer: Rect) -> Result<Frame, RenderError> {
        let m = self.margins(d)?;
        self.render_at(d, outer.inset(m.left, m.top, m.right, m.bottom))
    }

    /// Draw with the plot area (inside the frame) at `plot`; labels go outside it. With
    /// [`Axes::equal`] the area shrinks about its centre to keep one data unit square.
    pub fn render_at(&self, d: &mut Drawing, plot: Rect) -> Result<Frame, RenderError> {
        let (xs, ys) = self.scales()?;
        let fs = d.pt(self.font_pt);
        let tick = d.pt(3.5);
        let pad = d.pt(3.5);
        let mut plot = plot;
        if self.equal_aspect {
            // shrink the box (not the limits) so one data unit has the same length on x and y
            let (wx, wy) = (xs.hi - xs.lo, ys.hi - ys.lo);
            let s = (plot.width() / wx).min(plot.height() / wy);
            let (w, h) = (s * wx, s * wy);
            let c = plot.center();
            plot = Rect::new(c.x - 0.5 * w, c.y - 0.5 * h, c.x + 0.5 * w, c.y + 0.5 * h);
        }
        let frame = Frame { plot, x: xs, y: ys };
        if let Some(bg) = self.background {
            d.fill(Path::rect(plot), bg);
        }
        d.push_clip(plot);
        let mut legend = Vec::new();
        for s in &self.series {
            self.draw_series(d, &frame, s, &mut legend)?;
        }
        d.pop_clip();
        if self.show_axes {
            self.draw_frame(d, &frame, fs, tick, pad);
        }
        if !self.title.is_empty() {
            let st = TextStyle::new(1.2 * fs).align(HAlign::Center, VAlign::Bottom);
            d.text(pt(plot.center().x, plot.y0 - pad), &self.title, st);
        }
        if let (Some(corner), false) = (self.legend, legend.is_empty()) {
            draw_legend(d, plot, &legend, corner, 0.9 * fs);
        }
        Ok(frame)
    }

    fn draw_frame(&self, d: &mut Drawing, f: &Frame, fs: f64, tick: f64, pad: f64) {
        let p = f.plot;
        let axis = StrokeStyle::solid(Color::BLACK, d.pt(0.8));
        d.stroke(Path::rect(p), axis.clone());
        let minor = tick * 0.55;
        let st = TextStyle::new(fs);
        for t in f.x.ticks() {
            let x = f.to_px(t.value, f.y.lo).x;
            let len = if t.label.is_some() { tick } else { minor };
            d.stroke(Path::polyline(&[pt(x, p.y1), pt(x, p.y1 + len)]), axis.clone());
            if let Some(l) = &t.label {
                d.text(pt(x, p.y1 + tick + pad), l, st.align(HAlign::Center, VAlign::Top));
            }
        }
        let mut widest: f64 = 0.0;
        for t in f.y.ticks() {
            let y = f.to_px(f.x.lo, t.value).y;
            let len = if t.label.is_some() { tick } else { minor };
            d.stroke(Path::polyline(&[pt(p.x0 - len, y), pt(p.x0, y)]), axis.clone());
            if let Some(l) = &t.label {
                widest = widest.max(text_width(l, fs));
                d.text(pt(p.x0 - tick - pad, y), l, st.align(HAlign::Right, VAlign::Middle));
            }
        }
        let m = metrics();
        let ls = 1.1 * fs;
        if !self.xlabel.is_empty() {
            let y = p.y1 + tick + pad + fs * (m.cap_height + m.descender) + pad;
            d.text(pt(p.center().x, y), &self.xlabel, TextStyle::new(ls).align(HAlign::Center, VAlign::Top));
        }
        if !self.ylabel.is_empty() {
            // rotated 90°: the glyphs' ascender side faces left, the descender side right,
            // so the baseline sits one descender left of the tick labels
            let x = p.x0 - tick - pad - widest - pad - ls * m.descender;
            d.text(
                pt(x, p.center().y),
                &self.ylabel,
                TextStyle::new(ls).align(HAlign::Center, VAlign::Baseline).rotated(90.0),
            );
        }
    }

    fn draw_series(
        &self,
        d: &mut Drawing,
        f: &Frame,
        s: &Series,
        legend: &mut Vec<LegendEntry>,
    ) -> Result<(), RenderError> {
        let ok = |x: f64, y: f64| f.x.valid(x) && f.y.valid(y);
        match s {
            Series::Line { xs, ys, spec } => {
                let st = stroke_of(d, spec);
                let mut run: Vec<Point> = Vec::new();
                for (&x, &y) in xs.iter().zip(ys) {
                    if ok(x, y) {
                        run.push(f.to_px(x, y));
                    } else {
                        d.stroke(Path::polyline(&run), st.clone());
                        run.clear();
                    }
                }
                d.stroke(Path::polyline(&run), st);
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Line(spec.clone()) });
                }
            }
            Series::Scatter { xs, ys, spec } => {
                for (&x, &y) in xs.iter().zip(ys) {
                    if ok(x, y) {
                        draw_marker(d, spec, f.to_px(x, y));
                    }
                }
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Marker(spec.clone()) });
                }
            }
            Series::ErrorBars { xs, ys, yerr, spec } => {
                let st = StrokeStyle::solid(spec.color, d.pt(1.0));
                let cap = d.pt(0.5 * spec.size + 1.0);
                for i in 0..xs.len() {
                    let (x, y, e) = (xs[i], ys[i], yerr[i].abs());
                    if !ok(x, y) {
                        continue;
                    }
                    let (lo, hi) = (y - e, y + e);
                    let a = f.to_px(x, if f.y.valid(lo) { lo } else { f.y.lo });
                    let b = f.to_px(x, hi);
                    if e > 0.0 {
                        d.stroke(Path::polyline(&[a, b]), st.clone());
                        for q in [a, b] {
                            d.stroke(Path::polyline(&[pt(q.x - cap, q.y), pt(q.x + cap, q.y)]), st.clone());
                        }
                    }
                    draw_marker(d, spec, f.to_px(x, y));
                }
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Marker(spec.clone()) });
                }
            }
            Series::Hist { edges, counts, spec } => {
                let base = if f.y.kind == ScaleKind::Log { f.y.lo } else { 0.0 };
                let mut outline = Vec::new();
                for (k, &c) in counts.iter().enumerate() {
                    let (x0, x1) = (edges[k], edges[k + 1]);
                    if !(f.x.valid(x0) && f.x.valid(x1)) {
                        continue;
                    }
                    let top = if f.y.valid(c) && c > base { c } else { base };
                    let (a, b) = (f.to_px(x0, base), f.to_px(x1, top));
                    if top > base {
                        d.fill(Path::rect(Rect::new(a.x, a.y, b.x, b.y)), spec.fill);
                    }
                    if outline.is_empty() {
                        outline.push(a);
                    }
                    outline.push(pt(a.x, b.y));
                    outline.push(b);
                    outline.push(pt(b.x, a.y));
                }
                if let Some(e) = spec.edge {
                    d.stroke(Path::polyline(&outline), StrokeStyle::solid(e, d.pt(1.0)));
                }
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Patch(spec.fill, spec.edge) });
                }
            }
            Series::VLine { x, spec } => {
                if f.x.valid(*x) {
                    let px = f.to_px(*x, f.y.lo).x;
                    d.stroke(Path::polyline(&[pt(px, f.plot.y0), pt(px, f.plot.y1)]), stroke_of(d, spec));
                }
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Line(spec.clone()) });
                }
            }
            Series::HLine { y, spec } => {
                if f.y.valid(*y) {
                    let py = f.to_px(f.x.lo, *y).y;
                    d.stroke(Path::polyline(&[pt(f.plot.x0, py), pt(f.plot.x1, py)]), stroke_of(d, spec));
                }
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Line(spec.clone()) });
                }
            }
            Series::Heatmap { grid, map } => {
                let mut rgba = Vec::with_capacity(grid.nx * grid.ny * 4);
                for j in (0..grid.ny).rev() {
                    for i in 0..grid.nx {
                        let c = map.color(grid.values[j * grid.nx + i]);
                        rgba.extend_from_slice(&[c.r, c.g, c.b, c.a]);
                    }
                }
                let (a, b) = (f.to_px(grid.x0, grid.y0), f.to_px(grid.x1, grid.y1));
                d.image(
                    Rect::new(a.x, a.y, b.x, b.y),
                    Image { width: grid.nx as u32, height: grid.ny as u32, rgba, smooth: false },
                )?;
            }
            Series::Segments { xs, ys, angles, length, spec } => {
                let st = stroke_of(d, spec).with_cap(crate::drawing::LineCap::Round);
                let h = 0.5 * length;
                // one path with many sub-paths keeps the SVG small
                let mut path = Path::new();
                for i in 0..xs.len() {
                    let (s, c) = angles[i].sin_cos();
                    let (x, y) = (xs[i], ys[i]);
                    if ok(x, y) && angles[i].is_finite() {
                        path.move_to(f.to_px(x - h * c, y - h * s)).line_to(f.to_px(x + h * c, y + h * s));
                    }
                }
                d.stroke(path, st);
                if let Some(l) = &spec.label {
                    legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Line(spec.clone()) });
                }
            }
            Series::Quiver { xs, ys, us, vs, scale, spec } => {
                let w = d.pt(spec.width);
                for i in 0..xs.len() {
                    let (x, y) = (xs[i], ys[i]);
                    let (x2, y2) = (x + scale * us[i], y + scale * vs[i]);
                    if ok(x, y) && ok(x2, y2) {
                        draw_arrow(d, f.to_px(x, y), f.to_px(x2, y2), w, spec.color);
                    }
                }
                push_arrow_legend(legend, spec);
            }
            Series::Headings { xs, ys, angles, length, spec } => {
                let (w, h) = (d.pt(spec.width), 0.5 * d.pt(*length));
                for i in 0..xs.len() {
                    if !(ok(xs[i], ys[i]) && angles[i].is_finite()) {
                        continue;
                    }
                    let c = f.to_px(xs[i], ys[i]);
                    // data-frame angle → pixel direction (y flips)
                    let (s, co) = angles[i].sin_cos();
                    let (ux, uy) = (co, -s);
                    draw_arrow(d, pt(c.x - h * ux, c.y - h * uy), pt(c.x + h * ux, c.y + h * uy), w, spec.color);
                }
                push_arrow_legend(legend, spec);
            }
            Series::Rods { rods, diameter, colors } => {
                let view = View {
                    world_center: pt(0.5 * (f.x.lo + f.x.hi), 0.5 * (f.y.lo + f.y.hi)),
                    center: f.plot.center(),
                    scale: f.px_per_unit(),
                };
                let c = match colors {
                    SeriesRodColors::Uniform(c) => RodColors::Uniform(*c),
                    SeriesRodColors::PerRod(v) => RodColors::PerRod(v),
                    SeriesRodColors::Orientation(m) => RodColors::Orientation(*m),
                };
                draw_colony(d, rods, *diameter, &c, &view)?;
            }
            Series::Rect { x0, y0, x1, y1, spec } => {
                let (a, b) = (f.to_px(*x0, *y0), f.to_px(*x1, *y1));
                d.stroke(Path::rect(Rect::new(a.x, a.y, b.x, b.y)), stroke_of(d, spec));
            }
            Series::Text { x, y, text, size, color } => {
                if ok(*x, *y) {
                    d.text(
                        f.to_px(*x, *y),
                        text,
                        TextStyle::new(d.pt(*size)).color(*color).align(HAlign::Center, VAlign::Middle),
                    );
                }
            }
        }
        Ok(())
    }
}

fn push_arrow_legend(legend: &mut Vec<LegendEntry>, spec: &ArrowSpec) {
    if let Some(l) = &spec.label {
        legend.push(LegendEntry { label: l.clone(), swatch: Swatch::Arrow(spec.color, spec.width) });
    }
}
