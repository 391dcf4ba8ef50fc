//! The nutrient panels (issue 20; docs/FIGURES.md, "Nutrient panels"): the field c/c∞ with the
//! colony's edge and rods, and the growth factor against depth below the edge with the
//! reaction–diffusion layer width of docs/MODEL.md. Both show the latest field frame at or before
//! the chosen frame, and write the tables they are drawn from (`<panel>*.csv`) beside the image.
//! A run without a nutrient field skips them, saying so.

use crate::context::RunContext;
use crate::error::FiguresError;
use crate::nutrient_data::{field_frame_for, profile, NutrientField, Profile};
use crate::panel_options::PanelOptions;
use crate::plots;
use crate::run_set::RunSet;
use crate::style::{self, BarFont, FONT, MAP_IN};
use colony_format::trajectory::TrajectoryReader;
use colony_format::RunDir;
use colony_render::plot::{Colorbar, Corner, HeatGrid, LineSpec, SeriesRodColors};
use colony_render::{Color, ColorMap, Drawing, Norm, ScalarMap};

/// What both panels are drawn from: the run, its field frame and the profile there.
struct Inputs<'a> {
    run: &'a RunContext,
    field: NutrientField,
    profile: Profile,
}

fn inputs(set: &RunSet) -> Result<Inputs<'_>, FiguresError> {
    let run = set.reference().trajectory()?;
    let dir = &run.run.dir;
    let k = field_frame_for(dir, run.frame)?;
    let field = NutrientField::read(dir, k)?;
    let path = RunDir::new(dir).trajectory();
    let bad =
        |e: colony_format::FrameError| FiguresError::Input { path: path.display().to_string(), message: e.to_string() };
    let reader = TrajectoryReader::open(&path).map_err(bad)?;
    if k as usize >= reader.frame_count() {
        return Err(FiguresError::Input {
            path: RunDir::new(dir).nutrient_json(k).display().to_string(),
            message: format!("a field for frame {k}, but the trajectory has {} frames", reader.frame_count()),
        });
    }
    let frame = reader.read(k as usize).map_err(bad)?;
    let param = |key: &str| run.run.param("nutrient").and_then(|n| n.get(key)).and_then(|v| v.as_f64());
    let profile = profile(&frame, &field, param("diffusion"), param("yield"));
    Ok(Inputs { run, field, profile })
}

fn title(i: &Inputs, what: &str) -> String {
    let p = &i.profile;
    format!("{what}frame {}, t = {:.3} l₀/g, N = {}", p.frame, p.time, p.cells.len())
}

/// nut1: c/c∞ on the grid (viridis 0…1) inside the reservoir circle's box, the rods as faint white
/// shapes, the colony's edge (black) and the reservoir circle (white, dotted), walls as in every map.
pub fn concentration_map(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let i = inputs(set)?;
    let g = &i.field.grid;
    let snap = i.run.run.snapshot(i.profile.frame as usize)?;
    let (cx, cy, r) = (g.centre[0], g.centre[1], g.radius);
    let lim = (cx - r, cx + r, cy - r, cy + r);
    let h = g.spacing;
    let ext = (
        g.origin[0] - 0.5 * h,
        g.origin[0] + (g.nx - 1) as f64 * h + 0.5 * h,
        g.origin[1] - 0.5 * h,
        g.origin[1] + (g.ny - 1) as f64 * h + 0.5 * h,
    );
    let values: Vec<f64> = i.field.c.iter().map(|c| c / g.c_inf).collect();
    let sm = ScalarMap::new(ColorMap::Viridis, Norm::new(0.0, 1.0));
    let mut d = style::page(MAP_IN)?;
    let mut ax = style::map_axes(lim, &title(&i, "nutrient c/c∞, ")).legend_at(Some(Corner::LowerRight));
    ax.heatmap(HeatGrid::new(g.nx, g.ny, ext, values)?, sm);
    ax.rods(&style::shapes(&snap), snap.diameter, SeriesRodColors::Uniform(Color::WHITE.with_alpha(0.3)))?;
    let (ex, ey) = i.profile.edge.polyline();
    ax.line(&ex, &ey, LineSpec::new(Color::BLACK).width(1.4).label("colony edge"))?;
    let circle = |k: usize| std::f64::consts::TAU * k as f64 / 180.0;
    let (rx, ry): (Vec<f64>, Vec<f64>) =
        (0..=180).map(|k| (cx + r * circle(k).cos(), cy + r * circle(k).sin())).unzip();
    ax.line(&rx, &ry, LineSpec::new(Color::WHITE).dotted().width(1.2).label("reservoir c = c∞"))?;
    let geometry = i.run.run.run_json.as_ref().and_then(|j| j.geometry.as_ref());
    for (xs, ys) in crate::walls::polylines(geometry, lim) {
        ax.line(&xs, &ys, LineSpec { color: Color::rgb(60, 60, 60), width: 1.5, dash: None, label: None })?;
    }
    let area = d.bounds();
    ax.render_with_colorbar(&mut d, area, &Colorbar::new(sm, "nutrient concentration c / c∞").font(FONT))?;
    Ok(d)
}

/// nut1's tables: the edge per angular bin and the named numbers.
pub fn concentration_tables(set: &RunSet, _: &PanelOptions) -> Result<Vec<(&'static str, String)>, FiguresError> {
    let i = inputs(set)?;
    Ok(vec![("_edge", i.profile.edge_csv()), ("_summary", i.profile.summary_csv())])
}

/// nut2: the cells' Monod factor m = ⟨c/(K + c)⟩ (their growth rate over their own rate g_i)
/// binned by depth below the edge, mean ± s.d. per bin, and c/c∞ at the cells; vertical lines at
/// the layer widths ℓ and ℓ_eff of docs/MODEL.md and the measured ∫ m d(depth).
pub fn growth_profile(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let i = inputs(set)?;
    let p = &i.profile;
    let l = &p.layer;
    let mut ax = plots::axes(
        "depth below the colony edge / l₀",
        "growth factor m = ⟨c/(K+c)⟩, c/c∞",
        &title(&i, "growth vs depth, "),
    )
    .legend_at(Some(Corner::UpperRight));
    let mid = |b: &crate::nutrient_data::DepthBin| 0.5 * (b.lo + b.hi);
    let filled: Vec<_> = p.bins.iter().filter(|b| b.cells > 0).collect();
    let pts: Vec<(f64, f64, f64)> =
        filled.iter().map(|b| (mid(b), b.monod_mean, if b.monod_sd.is_finite() { b.monod_sd } else { 0.0 })).collect();
    let has = plots::error_curve_in(&mut ax, &pts, "growth factor m (mean ± s.d.)", Color::BLACK)?;
    let (xs, cs): (Vec<f64>, Vec<f64>) = filled.iter().map(|b| (mid(b), b.c_mean)).unzip();
    ax.line(&xs, &cs, LineSpec::new(Color::rgb(31, 119, 180)).width(1.3).label("c/c∞ at the cells"))?;
    let red = Color::rgb(214, 39, 40);
    if let (Some(ell), Some(eff)) = (l.ell, l.ell_eff) {
        ax.vline(ell, LineSpec::new(red).dashed().label(&format!("ℓ = √(DYK/(gρ)) = {ell:.2} l₀")));
        ax.vline(eff, LineSpec::new(red).dotted().label(&format!("ℓ_eff = ℓ√(2F(c_e)/K) = {eff:.2} l₀")));
    }
    ax.vline(
        l.ell_measured,
        LineSpec::new(Color::GREY).dotted().label(&format!("measured ∫m d(depth) = {:.2} l₀", l.ell_measured)),
    );
    plots::finish(ax.ylim(0.0, 1.05), has, "no cells")
}

/// nut2's tables: the binned profile, one row per cell, the named numbers.
pub fn growth_tables(set: &RunSet, _: &PanelOptions) -> Result<Vec<(&'static str, String)>, FiguresError> {
    let i = inputs(set)?;
    let p = &i.profile;
    Ok(vec![("", p.bins_csv()), ("_cells", p.cells_csv()), ("_summary", p.summary_csv())])
}
