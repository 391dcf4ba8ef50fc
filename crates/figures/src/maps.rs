//! Map panels in the colony's plane: rods coloured by a per-rod quantity, the director
//! over the scalar order S with the defects, and the flow over the vorticity.

use crate::error::FiguresError;
use crate::style::{self, BarFont, FONT, MAP_IN, MINUS_COLOR, PLUS_COLOR};
use colony_analysis::defects::Defect;
use colony_analysis::fields::Fields;
use colony_analysis::Snapshot;
use colony_render::geom::Path as GPath;
use colony_render::plot::{ArrowSpec, Axes, Colorbar, Corner, LineSpec, MarkerSpec, SeriesRodColors};
use colony_render::{Color, ColorMap, Drawing, Norm, ScalarMap, StrokeStyle};

/// A data-space box (x0, x1, y0, y1).
pub type Region = (f64, f64, f64, f64);

/// How the rods of a colony map are coloured.
pub enum Coloring {
    Orientation,
    /// Per-rod colours, their colour bar, and legend entries for special colours (e.g. grey: undefined).
    PerRod(Vec<Color>, Colorbar, Vec<(Color, String)>),
    /// Per-rod colours and a legend of (colour, label) instead of a bar (alleles).
    Categories(Vec<Color>, Vec<(Color, String)>),
}

/// Rods of `snap` as spherocylinders, coloured by `coloring`, with a colour bar (or a
/// legend) and optionally a magnified inset of `inset` in the upper-right corner; the run's
/// walls (run.json's `geometry`, if any) as dark grey lines over the rods.
pub fn colony_map(
    snap: &Snapshot,
    coloring: &Coloring,
    title: &str,
    inset: Option<Region>,
    geometry: Option<&serde_json::Value>,
) -> Result<Drawing, FiguresError> {
    let mut d = style::page(MAP_IN)?;
    let lim = style::colony_limits(snap);
    let rods = style::shapes(snap);
    let colors = match coloring {
        Coloring::Orientation => SeriesRodColors::Orientation(style::ORIENTATION_MAP),
        Coloring::PerRod(c, _, _) | Coloring::Categories(c, _) => SeriesRodColors::PerRod(c.clone()),
    };
    let mut ax = style::map_axes(lim, title).legend_at(Some(Corner::LowerRight));
    ax.rods(&rods, snap.diameter, colors.clone())?;
    let walls = crate::walls::polylines(geometry, lim);
    let wall_line = LineSpec { color: Color::rgb(60, 60, 60), width: 1.5, dash: None, label: None };
    for (xs, ys) in &walls {
        ax.line(xs, ys, wall_line.clone())?;
    }
    let area = d.bounds();
    let frame = match coloring {
        Coloring::Orientation => ax.render_with_colorbar(&mut d, area, &style::orientation_bar())?,
        Coloring::PerRod(_, bar, legend) => {
            legend_entries(&mut ax, legend)?;
            ax.render_with_colorbar(&mut d, area, bar)?
        }
        Coloring::Categories(_, legend) => {
            legend_entries(&mut ax, legend)?;
            ax.render(&mut d, area)?
        }
    };
    if let Some(r) = inset {
        let mut zoom =
            Axes::new().xlim(r.0, r.1).ylim(r.2, r.3).equal().hide_axes().background(Color::WHITE).legend_at(None);
        zoom.rods(&rods, snap.diameter, colors)?;
        for (xs, ys) in &walls {
            zoom.line(xs, ys, wall_line.clone())?;
        }
        let inset = zoom.render(&mut d, frame.inset(0.66, 0.66, 0.99, 0.99))?;
        d.stroke(GPath::rect(inset.plot), StrokeStyle::solid(Color::BLACK, d.pt(0.8)));
        frame.indicate_zoom(&mut d, &inset, Color::rgb(40, 40, 40));
    }
    Ok(d)
}

/// An invisible marker per (colour, label) gives a legend entry.
fn legend_entries(ax: &mut Axes, legend: &[(Color, String)]) -> Result<(), FiguresError> {
    for (c, label) in legend {
        ax.scatter(&[f64::NAN], &[f64::NAN], MarkerSpec::new(*c).size(7.0).label(label))?;
    }
    Ok(())
}

/// A square box of side `frac` × the colony's extent centred on its centre of mass.
pub fn centre_box(snap: &Snapshot, frac: f64) -> Region {
    let lim = style::colony_limits(snap);
    let (cx, cy) = snap.center_of_mass();
    let h = 0.5 * frac * (lim.1 - lim.0);
    (cx - h, cx + h, cy - h, cy + h)
}

/// Which defects to mark and how.
pub enum DefectMarks<'a> {
    None,
    /// +1/2 as magenta arrows along their heading, −1/2 as red dots (Fig. 3d).
    Charges(&'a [Defect]),
    /// One defect core as a black filled circle (Fig. 2).
    Core(&'a Defect),
}

fn add_defects(ax: &mut Axes, marks: &DefectMarks) -> Result<(), FiguresError> {
    match marks {
        DefectMarks::None => {}
        DefectMarks::Charges(defs) => {
            let plus: Vec<&Defect> = defs.iter().filter(|d| d.charge > 0.0).collect();
            let minus: Vec<&Defect> = defs.iter().filter(|d| d.charge < 0.0).collect();
            let (px, py, pa): (Vec<f64>, Vec<f64>, Vec<f64>) = plus
                .iter()
                .map(|d| {
                    let h = d.heading.unwrap_or([1.0, 0.0]);
                    (d.x, d.y, h[1].atan2(h[0]))
                })
                .fold((vec![], vec![], vec![]), |mut a, (x, y, t)| {
                    a.0.push(x);
                    a.1.push(y);
                    a.2.push(t);
                    a
                });
            if !px.is_empty() {
                ax.headings(&px, &py, &pa, 16.0, ArrowSpec::new(PLUS_COLOR).width(1.8).label("+1/2 (heading)"))?;
            }
            if !minus.is_empty() {
                let mx: Vec<f64> = minus.iter().map(|d| d.x).collect();
                let my: Vec<f64> = minus.iter().map(|d| d.y).collect();
                ax.scatter(&mx, &my, MarkerSpec::new(MINUS_COLOR).size(7.0).label("−1/2"))?;
            }
        }
        DefectMarks::Core(d) => {
            let name = if d.charge > 0.0 { "+1/2 defect core" } else { "−1/2 defect core" };
            ax.scatter(&[d.x], &[d.y], MarkerSpec::new(Color::BLACK).size(9.0).label(name))?;
        }
    }
    Ok(())
}

/// The defect closest to (cx, cy), if any.
pub fn nearest_defect(defs: &[Defect], c: (f64, f64)) -> Option<&Defect> {
    defs.iter().min_by(|a, b| {
        let da = (a.x - c.0).hypot(a.y - c.1);
        let db = (b.x - c.0).hypot(b.y - c.1);
        da.total_cmp(&db)
    })
}

/// Director (black headless segments) over the scalar order S (viridis, 0..1), defects
/// marked, inside `lim`; `zoom` draws a black box (the region shown by a zoom panel);
/// about `across` segments span the view.
pub fn director_map(
    f: &Fields,
    lim: Region,
    marks: &DefectMarks,
    title: &str,
    zoom: Option<Region>,
    across: f64,
) -> Result<Drawing, FiguresError> {
    let mut d = style::page(MAP_IN)?;
    let sm = ScalarMap::new(ColorMap::Viridis, Norm::new(0.0, 1.0));
    let mut ax = style::map_axes(lim, title).legend_at(Some(Corner::LowerRight));
    ax.heatmap(style::masked_grid(f, &f.s)?, sm);
    let width = lim.1 - lim.0;
    let step = style::step_for(f, width, across);
    let (xs, ys, th) = style::sample_points(f, step, |k| f.angle[k].is_finite().then_some(f.angle[k]));
    let seg = 0.8 * step as f64 * f.spec.spacing;
    ax.segments(&xs, &ys, &th, seg, LineSpec::new(Color::BLACK).width(0.9))?;
    add_defects(&mut ax, marks)?;
    if let Some(z) = zoom {
        ax.rect(z.0, z.2, z.1, z.3, LineSpec::new(Color::BLACK).width(1.6));
    }
    let area = d.bounds();
    ax.render_with_colorbar(&mut d, area, &Colorbar::new(sm, "scalar order parameter S").font(FONT))?;
    Ok(d)
}

/// Flow field (black arrows) over the vorticity ω = ∂x v_y − ∂y v_x (cmocean balance,
/// symmetric limits at the 99th percentile of |ω| inside the colony, so that a few edge
/// points do not wash the map out), defect core marked.
pub fn flow_map(f: &Fields, lim: Region, marks: &DefectMarks, title: &str) -> Result<Drawing, FiguresError> {
    let mut d = style::page(MAP_IN)?;
    let inside = f.vorticity.iter().zip(&f.mask).filter(|(_, &m)| m).map(|(w, _)| w.abs());
    let wmax = style::quantile(inside, 0.99).filter(|w| *w > 0.0).unwrap_or(1.0);
    let sm = ScalarMap::new(ColorMap::Balance, Norm::symmetric(wmax));
    let mut ax = style::map_axes(lim, title).legend_at(Some(Corner::LowerRight));
    ax.heatmap(style::masked_grid(f, &f.vorticity)?, sm);
    let width = lim.1 - lim.0;
    let step = style::step_for(f, width, 22.0);
    let (xs, ys, v) =
        style::sample_points(f, step, |k| (f.vx[k].is_finite() && f.vy[k].is_finite()).then_some((f.vx[k], f.vy[k])));
    let vmax = v.iter().map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
    // the fastest arrow spans 1.6 sampling steps
    let scale = if vmax > 0.0 { 1.6 * step as f64 * f.spec.spacing / vmax } else { 1.0 };
    let us: Vec<f64> = v.iter().map(|p| p.0).collect();
    let vs: Vec<f64> = v.iter().map(|p| p.1).collect();
    ax.quiver(&xs, &ys, &us, &vs, scale, ArrowSpec::new(Color::rgb(20, 20, 20)).width(0.7))?;
    add_defects(&mut ax, marks)?;
    let area = d.bounds();
    let bar = Colorbar::new(sm, "vorticity ω / (g/l₀)").font(FONT);
    // speed scale: the speed of the longest arrow
    ax.title = format!("{title}; longest arrow |v| = {vmax:.2} g");
    ax.render_with_colorbar(&mut d, area, &bar)?;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use colony_analysis::snapshot::Rod;

    /// A run's walls are drawn over the rods (the SVG gains their lines, in the wall colour);
    /// without a geometry the map is what it was.
    #[test]
    fn walls_are_drawn_in_the_rod_map() {
        let snap = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0), Rod::new(0.0, 0.3, 0.1, 0.8)], 0.2, 1.0);
        let g = serde_json::json!({"units": "l0", "walls": [
            {"kind": "line", "point": [0.0, -0.5], "direction": [1.0, 0.0]},
            {"kind": "circle", "center": [0.4, 0.0], "radius": 0.1, "inside": false}
        ]});
        let svg = |geometry| {
            colony_render::svg::to_svg(&colony_map(&snap, &Coloring::Orientation, "t", None, geometry).unwrap())
                .unwrap()
        };
        let (plain, walled) = (svg(None), svg(Some(&g)));
        assert_eq!(plain, svg(None));
        assert_ne!(plain, walled);
        let grey = "#3c3c3c";
        assert!(!plain.contains(grey) && walled.matches(grey).count() >= 2, "{}", walled.matches(grey).count());
    }
}
