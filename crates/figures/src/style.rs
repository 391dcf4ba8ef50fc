//! Shared look of the panels: page size and resolution, colour maps and their bars, the
//! colony as rods, heat grids from analysis fields, and writing PNG + SVG.

use crate::error::FiguresError;
use colony_analysis::fields::Fields;
use colony_analysis::Snapshot;
use colony_render::plot::{Axes, Colorbar, HeatGrid};
use colony_render::{ColorMap, Drawing, Norm, RodShape, ScalarMap};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Resolution of every PNG (the issue asks for ≥ 150 dpi).
pub const DPI: f64 = 200.0;
/// Width × height (inches) of a plot panel and of a colony picture.
pub const PLOT_IN: (f64, f64) = (5.0, 3.8);
pub const MAP_IN: (f64, f64) = (5.4, 4.6);
/// Label font (pt) of the panels.
pub const FONT: f64 = 9.0;

/// Cyclic map for θ mod π (cmocean phase: perceptually uniform and cyclic).
pub const ORIENTATION_MAP: ColorMap = ColorMap::Phase;
/// Magenta of +1/2 heading arrows and red of −1/2 dots (the seed's Fig. 3d).
pub const PLUS_COLOR: colony_render::Color = colony_render::Color::rgb(230, 0, 200);
pub const MINUS_COLOR: colony_render::Color = colony_render::Color::rgb(220, 30, 30);
/// +1/2 blue and −1/2 orange in the distributions (the seed's Fig. 4).
pub const PLUS_HIST: colony_render::Color = colony_render::Color::rgb(31, 119, 180);
pub const MINUS_HIST: colony_render::Color = colony_render::Color::rgb(255, 127, 14);

/// A blank page of `size` inches at [`DPI`].
pub fn page(size: (f64, f64)) -> Result<Drawing, FiguresError> {
    Ok(Drawing::inches(size.0, size.1, DPI)?)
}

/// Where panels go, and what has been written.
pub struct Output {
    pub dir: PathBuf,
    /// Also write SVG (the figures command always does; movies and reports do not need it).
    pub svg: bool,
    /// Indexed (≤ 256-colour) PNGs, several times smaller, for documentation.
    pub compact: bool,
    pub written: Vec<PathBuf>,
}

impl Output {
    pub fn new(dir: &Path, svg: bool) -> Result<Output, FiguresError> {
        std::fs::create_dir_all(dir).map_err(FiguresError::io(dir))?;
        Ok(Output { dir: dir.to_path_buf(), svg, compact: false, written: Vec::new() })
    }
    /// Write `<dir>/<name>.png` (and `.svg`).
    pub fn save(&mut self, d: &Drawing, name: &str) -> Result<(), FiguresError> {
        let stem = self.dir.join(name);
        let png = stem.with_extension("png");
        if self.compact {
            d.save_png_compact(&png)?;
        } else {
            d.save(&png)?;
        }
        self.written.push(png);
        if self.svg {
            let svg = stem.with_extension("svg");
            d.save(&svg)?;
            self.written.push(svg);
        }
        Ok(())
    }
    /// Write a panel's data table `<dir>/<name>.csv` (atomically: no half-written table).
    pub fn save_table(&mut self, name: &str, text: &str) -> Result<(), FiguresError> {
        let path = self.dir.join(format!("{name}.csv"));
        colony_format::fsutil::write_atomic(&path, |w| std::io::Write::write_all(w, text.as_bytes()))
            .map_err(FiguresError::io(&path))?;
        self.written.push(path);
        Ok(())
    }
}

/// Rods of a snapshot as render shapes.
pub fn shapes(s: &Snapshot) -> Vec<RodShape> {
    s.rods.iter().map(|r| RodShape { x: r.x, y: r.y, theta: r.theta, length: r.length }).collect()
}

/// Square data limits holding every rod of `s` with a margin of 4 % (at least one d0).
pub fn colony_limits(s: &Snapshot) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for r in &s.rods {
        let h = 0.5 * r.length;
        x0 = x0.min(r.x - h);
        x1 = x1.max(r.x + h);
        y0 = y0.min(r.y - h);
        y1 = y1.max(r.y + h);
    }
    if !x0.is_finite() {
        return (-1.0, 1.0, -1.0, 1.0);
    }
    let half = 0.5 * (x1 - x0).max(y1 - y0);
    let m = (0.04 * 2.0 * half).max(s.diameter);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (cx - half - m, cx + half + m, cy - half - m, cy + half + m)
}

/// Equal-aspect axes labelled in l0 over `lim`.
pub fn map_axes(lim: (f64, f64, f64, f64), title: &str) -> Axes {
    Axes::new().equal().font(FONT).xlim(lim.0, lim.1).ylim(lim.2, lim.3).xlabel("x / l₀").ylabel("y / l₀").title(title)
}

/// Colour bar of rod orientation θ mod π with ticks at multiples of π/4.
pub fn orientation_bar() -> Colorbar {
    Colorbar::new(ScalarMap::new(ORIENTATION_MAP, Norm::new(0.0, PI)), "rod orientation θ mod π")
        .with_ticks(&[(0.0, "0"), (0.25 * PI, "π/4"), (0.5 * PI, "π/2"), (0.75 * PI, "3π/4"), (PI, "π")])
        .font(FONT)
}

/// Colour-bar font helper (the bar's tick size follows the panel font).
pub trait BarFont {
    fn font(self, pt: f64) -> Self;
}
impl BarFont for Colorbar {
    fn font(mut self, pt: f64) -> Colorbar {
        self.font_pt = pt;
        self
    }
}

/// A field of `f` (row-major on its grid) as a heat grid; points outside the colony mask
/// are NaN, so they stay transparent.
///
/// Grid point (i, j) sits at origin + (i, j)·h, so the heat-map cell of that point spans
/// ±h/2 around it: extent [x(0) − h/2, x(nx−1) + h/2].
pub fn masked_grid(f: &Fields, values: &[f64]) -> Result<HeatGrid, FiguresError> {
    let sp = &f.spec;
    let h = sp.spacing;
    let v: Vec<f64> = values.iter().zip(&f.mask).map(|(&v, &m)| if m { v } else { f64::NAN }).collect();
    let ext = (sp.origin[0] - 0.5 * h, sp.x(sp.nx - 1) + 0.5 * h, sp.origin[1] - 0.5 * h, sp.y(sp.ny - 1) + 0.5 * h);
    Ok(HeatGrid::new(sp.nx, sp.ny, ext, v)?)
}

/// Grid points inside the mask, every `step`-th in each direction, with the values of
/// `pick(index)`: (xs, ys, picked).
pub fn sample_points<T>(
    f: &Fields,
    step: usize,
    mut pick: impl FnMut(usize) -> Option<T>,
) -> (Vec<f64>, Vec<f64>, Vec<T>) {
    let sp = &f.spec;
    let step = step.max(1);
    let (mut xs, mut ys, mut vs) = (Vec::new(), Vec::new(), Vec::new());
    let (oi, oj) = ((sp.nx % step) / 2, (sp.ny % step) / 2);
    for j in (oj..sp.ny).step_by(step) {
        for i in (oi..sp.nx).step_by(step) {
            let k = sp.index(i, j);
            if !f.mask[k] {
                continue;
            }
            if let Some(v) = pick(k) {
                xs.push(sp.x(i));
                ys.push(sp.y(j));
                vs.push(v);
            }
        }
    }
    (xs, ys, vs)
}

/// Sampling step so that about `across` samples span the data range `width`.
pub fn step_for(f: &Fields, width: f64, across: f64) -> usize {
    ((width / across) / f.spec.spacing).round().max(1.0) as usize
}

/// The `q`-quantile (0..1) of the finite values (nearest rank); None if there are none.
pub fn quantile(values: impl IntoIterator<Item = f64>, q: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let k = ((q.clamp(0.0, 1.0) * (v.len() - 1) as f64).round()) as usize;
    Some(v[k])
}

/// A number without trailing zeros (10, 2.5, 0.25).
pub fn fmt_num(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_nearest_rank() {
        let v = [5.0, 1.0, f64::NAN, 3.0, 2.0, 4.0];
        assert_eq!(quantile(v, 0.0), Some(1.0));
        assert_eq!(quantile(v, 1.0), Some(5.0));
        assert_eq!(quantile(v, 0.5), Some(3.0));
        assert_eq!(quantile([f64::NAN], 0.5), None);
    }

    #[test]
    fn limits_are_square_and_hold_every_rod() {
        let mut s = Snapshot::new(
            vec![colony_analysis::Rod::new(0.0, 0.0, 0.0, 1.0), colony_analysis::Rod::new(4.0, 1.0, 0.0, 1.0)],
            0.1,
            0.0,
        );
        let (x0, x1, y0, y1) = colony_limits(&s);
        assert!((x1 - x0 - (y1 - y0)).abs() < 1e-12);
        assert!(x0 < -0.5 && x1 > 4.5 && y0 < -0.5 && y1 > 1.5);
        s.rods.clear();
        assert_eq!(colony_limits(&s), (-1.0, 1.0, -1.0, 1.0));
    }
}
