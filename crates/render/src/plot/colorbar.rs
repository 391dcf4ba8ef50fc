//! Vertical colour bar with ticks and a rotated label, placed right of a plot area.

use super::render::Frame;
use super::scale::{Scale, ScaleKind};
use super::Axes;
use crate::drawing::{Drawing, HAlign, Image, StrokeStyle, TextStyle, VAlign};
use crate::geom::{pt, Path, Rect};
use crate::text::{metrics, text_width};
use crate::{Color, RenderError, ScalarMap};

/// A colour bar for a [`ScalarMap`]: gradient over its norm limits, ticks, label.
#[derive(Debug, Clone, PartialEq)]
pub struct Colorbar {
    pub map: ScalarMap,
    pub label: String,
    /// Tick label size (pt).
    pub font_pt: f64,
    /// Bar width (pt).
    pub width_pt: f64,
    /// Explicit (value, label) ticks instead of automatic ones (e.g. 0, π/2, π).
    pub ticks: Option<Vec<(f64, String)>>,
}

impl Colorbar {
    pub fn new(map: ScalarMap, label: &str) -> Colorbar {
        Colorbar { map, label: label.to_string(), font_pt: 10.0, width_pt: 11.0, ticks: None }
    }

    /// Use explicit ticks.
    pub fn with_ticks(mut self, ticks: &[(f64, &str)]) -> Colorbar {
        self.ticks = Some(ticks.iter().map(|(v, l)| (*v, l.to_string())).collect());
        self
    }

    /// The ticks drawn: explicit ones inside the limits, or automatic ones.
    fn tick_list(&self) -> Vec<(f64, Option<String>)> {
        let sc = self.scale();
        let eps = 1e-9 * (sc.hi - sc.lo);
        match &self.ticks {
            Some(t) => t
                .iter()
                .filter(|(v, _)| *v >= sc.lo - eps && *v <= sc.hi + eps)
                .map(|(v, l)| (*v, Some(l.clone())))
                .collect(),
            None => sc.ticks().into_iter().map(|t| (t.value, t.label)).collect(),
        }
    }

    fn scale(&self) -> Scale {
        let (lo, hi) = (self.map.norm.lo, self.map.norm.hi);
        let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, lo + 0.5) };
        Scale { kind: ScaleKind::Linear, lo, hi }
    }

    /// Total width (px) the bar, its ticks and label need.
    pub fn total_width(&self, d: &Drawing) -> f64 {
        let fs = d.pt(self.font_pt);
        let m = metrics();
        let widest =
            self.tick_list().iter().filter_map(|t| t.1.as_ref()).map(|l| text_width(l, fs)).fold(0.0, f64::max);
        let label = if self.label.is_empty() { 0.0 } else { d.pt(3.5) + 1.1 * fs * (m.ascender + m.descender) };
        d.pt(8.0) + d.pt(self.width_pt) + d.pt(3.5) * 2.0 + widest + label
    }

    /// Draw the bar spanning the plot area's height, starting `gap` right of `plot`.
    pub fn draw(&self, d: &mut Drawing, plot: Rect) -> Result<(), RenderError> {
        let fs = d.pt(self.font_pt);
        let (gap, bw, tick, pad) = (d.pt(8.0), d.pt(self.width_pt), d.pt(3.5), d.pt(3.5));
        let bar = Rect::new(plot.x1 + gap, plot.y0, plot.x1 + gap + bw, plot.y1);
        let n = 256;
        let sc = self.scale();
        let mut rgba = Vec::with_capacity(n * 4);
        for k in (0..n).rev() {
            let v = sc.lo + (k as f64 + 0.5) / n as f64 * (sc.hi - sc.lo);
            let c = self.map.color(v);
            rgba.extend_from_slice(&[c.r, c.g, c.b, 255]);
        }
        d.image(bar, Image { width: 1, height: n as u32, rgba, smooth: true })?;
        let axis = StrokeStyle::solid(Color::BLACK, d.pt(0.8));
        d.stroke(Path::rect(bar), axis.clone());
        let mut widest: f64 = 0.0;
        for (value, label) in self.tick_list() {
            let y = bar.y1 - sc.frac(value) * bar.height();
            d.stroke(Path::polyline(&[pt(bar.x1, y), pt(bar.x1 + tick, y)]), axis.clone());
            if let Some(l) = &label {
                widest = widest.max(text_width(l, fs));
                d.text(pt(bar.x1 + tick + pad, y), l, TextStyle::new(fs).align(HAlign::Left, VAlign::Middle));
            }
        }
        if !self.label.is_empty() {
            let m = metrics();
            let ls = 1.1 * fs;
            let x = bar.x1 + tick + pad + widest + pad + ls * m.ascender;
            d.text(
                pt(x, bar.center().y),
                &self.label,
                TextStyle::new(ls).align(HAlign::Center, VAlign::Baseline).rotated(90.0),
            );
        }
        Ok(())
    }
}

impl Axes {
    /// Render the axes into `outer` leaving room on the right for `bar`, then draw the bar
    /// alongside the plot area.
    pub fn render_with_colorbar(&self, d: &mut Drawing, outer: Rect, bar: &Colorbar) -> Result<Frame, RenderError> {
        let w = bar.total_width(d);
        let frame = self.render(d, outer.inset(0.0, 0.0, w, 0.0))?;
        bar.draw(d, frame.plot)?;
        Ok(frame)
    }
}
