//! Line, histogram and error-bar panels: the defect distributions and MSD (Fig. 4),
//! g_N(r) (Fig. 3f), τ̄(t) and τ̄, H0 versus aspect ratio (Figs. 5d, 5e, 6c).

use crate::error::FiguresError;
use crate::style::{self, FONT, PLOT_IN};
use colony_analysis::tracking::Histogram;
use colony_render::color::palette;
use colony_render::plot::{Axes, Corner, HistSpec, LineSpec, Marker, MarkerSpec};
use colony_render::{Color, Drawing};

/// Plot axes in the panels' font.
pub fn axes(xlabel: &str, ylabel: &str, title: &str) -> Axes {
    Axes::new().font(FONT).xlabel(xlabel).ylabel(ylabel).title(title)
}

/// Render `ax` on a plot-sized page; an axes without data gets a "no data" note and unit
/// limits instead of failing (e.g. a run too short to hold any defect track).
pub fn finish(mut ax: Axes, has_data: bool, why: &str) -> Result<Drawing, FiguresError> {
    let mut d = style::page(PLOT_IN)?;
    if !has_data {
        ax.series.clear();
        ax = ax.xlim(0.0, 1.0).ylim(0.0, 1.0).legend_at(None);
        ax.x.kind = colony_render::plot::ScaleKind::Linear;
        ax.y.kind = colony_render::plot::ScaleKind::Linear;
        ax.text(0.5, 0.5, &format!("no data: {why}"), FONT, Color::rgb(120, 120, 120));
    }
    let area = d.bounds();
    ax.render(&mut d, area)?;
    Ok(d)
}

/// Probability-density histograms with their means as dashed vertical lines (legend says
/// the mean and the number of samples).
pub fn histograms(ax: &mut Axes, hists: &[(&Histogram, &str, Color)]) -> Result<bool, FiguresError> {
    let mut any = false;
    for (h, name, c) in hists {
        if h.n == 0 || !h.density.iter().all(|v| v.is_finite()) {
            continue;
        }
        any = true;
        ax.hist(&h.edges, &h.density, HistSpec::new(*c).label(&format!("{name} (n = {})", h.n)))?;
        if h.mean.is_finite() {
            ax.vline(h.mean, LineSpec::new(*c).dashed().width(1.8).label(&format!("mean {name} = {:.3}", h.mean)));
        }
    }
    Ok(any)
}

/// A set of (label, xs, ys) curves, NaN-free points only, each in its palette colour.
pub fn curves(ax: &mut Axes, sets: &[(String, Vec<f64>, Vec<f64>)]) -> Result<bool, FiguresError> {
    let mut any = false;
    for (k, (label, xs, ys)) in sets.iter().enumerate() {
        let (x, y): (Vec<f64>, Vec<f64>) =
            xs.iter().zip(ys).filter(|(a, b)| a.is_finite() && b.is_finite()).map(|(a, b)| (*a, *b)).unzip();
        if x.is_empty() {
            continue;
        }
        any = true;
        ax.line(&x, &y, LineSpec::new(palette(k)).width(1.6).label(label))?;
    }
    Ok(any)
}

/// Markers with error bars joined by a thin line: (x, mean, error) points.
pub fn error_curve(ax: &mut Axes, pts: &[(f64, f64, f64)], label: &str) -> Result<bool, FiguresError> {
    error_curve_in(ax, pts, label, palette(0))
}

/// [`error_curve`] in colour `color`.
pub fn error_curve_in(ax: &mut Axes, pts: &[(f64, f64, f64)], label: &str, color: Color) -> Result<bool, FiguresError> {
    let pts: Vec<&(f64, f64, f64)> = pts.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
    if pts.is_empty() {
        return Ok(false);
    }
    let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let es: Vec<f64> = pts.iter().map(|p| if p.2.is_finite() { p.2 } else { 0.0 }).collect();
    ax.line(&xs, &ys, LineSpec::new(color).width(1.0))?;
    ax.errorbar(&xs, &ys, &es, MarkerSpec::new(color).marker(Marker::Circle).size(5.0).label(label))?;
    Ok(true)
}

/// MSD of both charges on log–log axes with a t² guide through the first +1/2 point
/// (or −1/2 when there is no +1/2 curve).
pub fn msd_panel(
    plus: &colony_analysis::msd::MsdResult,
    minus: &colony_analysis::msd::MsdResult,
    title: &str,
) -> Result<Drawing, FiguresError> {
    let mut ax = axes("lag time Δt / (l₀/g)", "MSD / l₀²", title).log_x().log_y().legend_at(Some(Corner::UpperLeft));
    let clean = |m: &colony_analysis::msd::MsdResult| -> (Vec<f64>, Vec<f64>) {
        m.lag_time
            .iter()
            .zip(&m.msd)
            .filter(|(t, v)| **t > 0.0 && **v > 0.0 && v.is_finite())
            .map(|(t, v)| (*t, *v))
            .unzip()
    };
    let (tp, mp) = clean(plus);
    let (tm, mm) = clean(minus);
    if !tp.is_empty() {
        ax.line(&tp, &mp, LineSpec::new(style::PLUS_HIST).width(1.8).label("+1/2"))?;
    }
    if !tm.is_empty() {
        ax.line(&tm, &mm, LineSpec::new(style::MINUS_HIST).width(1.8).dashed().label("−1/2"))?;
    }
    let (t, m) = if !tp.is_empty() { (&tp, &mp) } else { (&tm, &mm) };
    let has = !t.is_empty();
    if has {
        let (t0, m0) = (t[0], m[0]);
        let tmax = t.iter().chain(tm.iter()).cloned().fold(t0, f64::max);
        let gt: Vec<f64> = (0..20).map(|i| t0 * (tmax / t0).powf(i as f64 / 19.0)).collect();
        let gm: Vec<f64> = gt.iter().map(|x| m0 * (x / t0).powi(2)).collect();
        ax.line(&gt, &gm, LineSpec::new(Color::BLACK).width(1.0).label("∝ Δt²"))?;
    }
    finish(ax, has, "no defect tracked over two frames")
}
