//! The panels of Figs. 2–6: their names (each output file is named after its panel) and
//! how each is drawn from one run ([`RunContext`]: the maps, which need its trajectory) or
//! from several runs ([`RunSource`]: the aspect-ratio curves and pooled statistics, from a
//! trajectory or from analysis tables alike).

use crate::context::RunContext;
use crate::error::FiguresError;
use crate::maps::{self, Coloring, DefectMarks, Region};
use crate::nutrient_panels;
pub use crate::panel_options::PanelOptions;
use crate::plots;
use crate::range_panels;
pub use crate::run_set::RunSet;
use crate::source::RunSource;
pub use crate::style::fmt_num;
use crate::style::{self, BarFont, FONT, MINUS_HIST, PLUS_HIST};
use colony_render::color::{ALLELE_BLUE, ALLELE_YELLOW};
use colony_render::plot::{Colorbar, Corner, LineSpec, SeriesRodColors};
use colony_render::{Color, ColorMap, Drawing, Norm, ScalarMap};

/// How a panel is drawn from a run set.
pub type DrawFn = fn(&RunSet, &PanelOptions) -> Result<Drawing, FiguresError>;

/// The data tables a panel is drawn from, as (file-name suffix, CSV text): written beside its
/// image as `<panel><suffix>.csv`, so the figure can be redrawn from them.
pub type TablesFn = fn(&RunSet, &PanelOptions) -> Result<Vec<(&'static str, String)>, FiguresError>;

/// One panel: file stem, what it shows, whether it needs several runs, and how it is drawn.
pub struct PanelInfo {
    pub id: &'static str,
    pub caption: &'static str,
    pub multi_run: bool,
    pub draw: DrawFn,
    /// Its data tables, for the panels that write them.
    pub tables: Option<TablesFn>,
}

impl PanelInfo {
    /// Draws the panel from `set`; `Ok(None)` when it needs several runs and there is one.
    pub fn draw_from(&self, set: &RunSet, opt: &PanelOptions) -> Result<Option<Drawing>, FiguresError> {
        if self.multi_run && !set.is_multi() {
            return Ok(None);
        }
        (self.draw)(set, opt).map(Some)
    }
}

const fn p(id: &'static str, caption: &'static str, multi_run: bool, draw: DrawFn) -> PanelInfo {
    PanelInfo { id, caption, multi_run, draw, tables: None }
}

/// A panel that also writes the tables it is drawn from.
const fn pt(id: &'static str, caption: &'static str, draw: DrawFn, tables: TablesFn) -> PanelInfo {
    PanelInfo { id, caption, multi_run: false, draw, tables: Some(tables) }
}

/// Every panel, in figure order.
pub const PANELS: &[PanelInfo] = &[
    p("fig2a_colony_orientation", "Colony, rods coloured by orientation θ mod π (cyclic map).", false, fig2a),
    p("fig2b_director_order", "Director field (black segments) over the scalar order S; black dot: defect core nearest the centre.", false, fig2b),
    p("fig2c_flow_vorticity", "Flow field (arrows) over the vorticity ω (diverging map, symmetric limits); black dot: defect core.", false, fig2c),
    p("fig3a_snapshot", "Colony at about a quarter of its final size, coloured by orientation.", false, fig3a),
    p("fig3b_snapshot", "Colony at about half of its final size, coloured by orientation.", false, fig3b),
    p("fig3c_snapshot", "Colony at the chosen (default: last) frame, coloured by orientation.", false, fig3c),
    p("fig3d_director_defects", "Director over S with +1/2 defects (magenta arrows along their heading) and −1/2 defects (red dots); black box: region of panel e.", false, fig3d),
    p("fig3e_director_zoom", "Zoom of the black box of panel d.", false, fig3e),
    p("fig3f_orientational_order", "Orientational correlation g_N(r) = ⟨P₂(e_i·e_j)⟩, one curve per aspect ratio (1/4 = uncorrelated in 2D); none for l₀/d₀ ≤ 1, where every cell is a disk.", false, fig3f),
    p("fig3g_trajectories_plus", "Trajectories of +1/2 defects over the final colony (grey), coloured by start time.", false, fig3g),
    p("fig3h_trajectories_minus", "Trajectories of −1/2 defects over the final colony (grey), coloured by start time.", false, fig3h),
    p("fig4a_defect_speed", "Distribution of defect speed |v| (from trajectories), +1/2 and −1/2, means as dashed lines.", false, fig4a),
    p("fig4b_radial_velocity", "Distribution of the radial velocity v·r̂ (from trajectories), both charges, means dashed.", false, fig4b),
    p("fig4c_heading_velocity", "Velocity of +1/2 defects projected on their heading, from trajectories (black) and from the flow field (red).", false, fig4c),
    p("fig4d_heading_angle", "Heading of +1/2 defects relative to the radially outward direction.", false, fig4d),
    p("fig4e_defect_msd", "Mean-square displacement of +1/2 (solid) and −1/2 (dashed) defects, log–log, with a Δt² guide.", false, fig4e),
    p("fig5b_tau_map", "Per-cell phylogenetic distance τ_i (smallest aspect ratio when several runs), inset: centre magnified.", false, fig5b),
    p("fig5c_tau_map", "Per-cell τ_i of the largest aspect ratio, inset: centre magnified.", true, fig5c),
    p("fig5d_tau_time", "Colony average τ̄ versus time, one curve per aspect ratio.", false, fig5d),
    p("fig5e_tau_vs_aspect_ratio", "τ̄ at the end of each run versus aspect ratio; error bars: standard deviation over seeds, or of τ_i within the colony for a single seed.", true, fig5e),
    p("fig6a_alleles", "Two alleles (blue/yellow) assigned at N = 100 and inherited (smallest aspect ratio when several runs).", false, fig6a),
    p("fig6b_alleles", "Two alleles of the largest aspect ratio.", true, fig6b),
    p("fig6c_h0_vs_aspect_ratio", "Heterozygosity H0 = C_BY/A_B versus aspect ratio; error bars: standard deviation over seeds, or over the allele ensemble for a single seed.", true, fig6c),
    p("gen1_mutant_fraction_vs_aspect_ratio", "Final fraction of a single mutant (growth factor f, given to one cell when the colony first holds N0 cells: [assign_strains] mode = \"mutant\") versus aspect ratio, one curve per f: mean ± standard error over the runs; dashed, each f's well-mixed law (1/N0)·(N/N0)^(f−1) at the runs' mean final N.", true, gen1),
    p("gen2_surfing_vs_aspect_ratio", "Share of runs whose single mutant still has rods at the colony's front at the end (within the front depth, default 1 l₀, of the edge: docs/ANALYSIS.md \"Strains at the front\"; from a trajectory, or the tables' strain_front.csv) versus aspect ratio, one curve per f; bars: Wilson 95 % intervals.", true, range_panels::gen2),
    p("gen3_sectors_vs_radius", "Number of monoclonal sectors on rings of radius r (docs/ANALYSIS.md \"Sectors versus radius\") at the chosen frame, in runs whose cells are given two or more strains at random ([assign_strains] mode = \"fractions\"): one curve per aspect ratio, mean ± standard error over the runs whose ring lies inside the colony (≥ half its points in a rod). From a trajectory, or the tables' strain_sectors.csv.", true, range_panels::gen3),
    p("gen4_heterozygosity_vs_radius", "Heterozygosity on rings of radius r over its well-mixed value, H/H_mix at a lag of 1/32 turn (docs/ANALYSIS.md \"Heterozygosity on rings\"), at the chosen frame, in runs whose cells are given two or more strains at random: one curve per aspect ratio, mean ± standard error over the runs whose ring lies inside the colony (≥ half its points in a rod); 1 for a front that has not demixed. From a trajectory, or the tables' strain_heterozygosity.csv.", true, range_panels::gen4),
    p("gen5_heterozygosity_vs_expansion", "H/H_mix at a lag of 1/32 turn against the expansion r − R0 since the strains were assigned (R0 = √(mask area/π) at the first frame with [assign_strains] at_cells rods), in bins of 2 l0: each run's rings in a bin averaged first, then one curve per aspect ratio, mean ± standard error over the runs with a ring in the bin — colonies that start at different radii compared at equal expansion. From a trajectory, or the tables' strain_heterozygosity.csv and frames.csv.", true, range_panels::gen5),
    pt("nut1_concentration_map", "Nutrient concentration c/c∞ (viridis) at the latest field frame at or before the chosen frame, rods in faint white, the colony edge (farthest rod point per angular bin) in black, the reservoir circle dotted. Tables: the edge per angle, the named numbers.", nutrient_panels::concentration_map, nutrient_panels::concentration_tables),
    pt("nut2_growth_vs_edge_depth", "Growth factor m = ⟨c/(K+c)⟩ of each cell (its growth rate over its own g_i) binned by depth below the colony edge (0.5 l₀ bins, mean ± s.d.), c/c∞ at the cells (blue); red: the layer widths ℓ = √(DYK/(gρ)) (dashed) and ℓ_eff = ℓ√(2F(c_e)/K) (dotted) of docs/MODEL.md, grey: the measured ∫m d(depth). Tables: the bins, one row per cell, the named numbers.", nutrient_panels::growth_profile, nutrient_panels::growth_tables),
];

/// Panels selected by a comma-separated list of names or prefixes ("fig4", "fig3d"); all
/// when `list` is None.
pub fn select(list: Option<&str>) -> Result<Vec<&'static PanelInfo>, FiguresError> {
    let Some(list) = list else { return Ok(PANELS.iter().collect()) };
    let mut out: Vec<&'static PanelInfo> = Vec::new();
    for want in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let hits: Vec<&PanelInfo> = PANELS.iter().filter(|p| p.id.starts_with(want)).collect();
        if hits.is_empty() {
            let names: Vec<&str> = PANELS.iter().map(|p| p.id).collect();
            return Err(FiguresError::Usage(format!(
                "--panels: no panel is named {want:?}; panels: {}",
                names.join(", ")
            )));
        }
        for h in hits {
            if !out.iter().any(|o| o.id == h.id) {
                out.push(h);
            }
        }
    }
    Ok(out)
}

fn ar_label(c: &RunSource) -> String {
    format!("l₀/d₀ = {}", fmt_num(c.aspect_ratio()))
}

/// The run's walls (run.json's `geometry`), drawn in the rod maps.
fn geometry(c: &RunContext) -> Option<&serde_json::Value> {
    c.run.run_json.as_ref().and_then(|j| j.geometry.as_ref())
}

fn time_title(c: &RunContext, frame: usize, what: &str) -> String {
    format!("{what}t = {:.3} l₀/g, N = {}", c.run.times[frame], c.run.counts[frame])
}

/// Draw panel `id` from `set` (see [`PanelInfo::draw_from`]).
pub fn draw(id: &str, set: &RunSet, opt: &PanelOptions) -> Result<Option<Drawing>, FiguresError> {
    match PANELS.iter().find(|p| p.id == id) {
        Some(p) => p.draw_from(set, opt),
        None => Err(FiguresError::Usage(format!("unknown panel {id}"))),
    }
}

fn fig2a(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let r = set.reference().trajectory()?;
    maps::colony_map(r.snap()?, &Coloring::Orientation, &time_title(r, r.frame, ""), None, geometry(r))
}

/// Fig. 2b/c: the reference frame's fields, marked at the defect core nearest the centre.
fn fig2_field(set: &RunSet, director: bool) -> Result<Drawing, FiguresError> {
    let r = set.reference().trajectory()?;
    let s = r.snap()?;
    let core = maps::nearest_defect(r.defects()?, s.center_of_mass());
    let marks = core.map(DefectMarks::Core).unwrap_or(DefectMarks::None);
    let lim = style::colony_limits(s);
    let title = time_title(r, r.frame, "");
    if director {
        maps::director_map(r.fields()?, lim, &marks, &title, None, 30.0)
    } else {
        maps::flow_map(r.fields()?, lim, &marks, &title)
    }
}

fn fig2b(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig2_field(set, true)
}

fn fig2c(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig2_field(set, false)
}

/// Fig. 3a–c: the colony at the first frame with 1/`divisor` of the chosen frame's cells
/// (None: the chosen frame).
fn fig3_snapshot(set: &RunSet, divisor: Option<usize>) -> Result<Drawing, FiguresError> {
    let r = set.reference().trajectory()?;
    let n = r.run.counts[r.frame];
    let k = match divisor {
        Some(q) => r.run.frame_with_at_least(n / q).min(r.frame),
        None => r.frame,
    };
    let s = if k == r.frame { r.snap()?.clone() } else { r.run.snapshot(k)? };
    maps::colony_map(&s, &Coloring::Orientation, &time_title(r, k, ""), None, geometry(r))
}

fn fig3a(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig3_snapshot(set, Some(4))
}

fn fig3b(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig3_snapshot(set, Some(2))
}

fn fig3c(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig3_snapshot(set, None)
}

/// Fig. 3d/e: director over S with the defects, whole colony (with the zoom box) or zoomed.
fn fig3_director(set: &RunSet, opt: &PanelOptions, zoomed: bool) -> Result<Drawing, FiguresError> {
    let r = set.reference().trajectory()?;
    let s = r.snap()?;
    let defs = r.defects()?;
    let lim = style::colony_limits(s);
    let zoom = opt.zoom.unwrap_or_else(|| default_zoom(s, defs));
    let marks = DefectMarks::Charges(defs);
    let title = time_title(r, r.frame, "");
    if !zoomed {
        maps::director_map(r.fields()?, lim, &marks, &title, Some(zoom), 34.0)
    } else {
        maps::director_map(r.fields()?, zoom, &marks, "zoom of the box in panel d", None, 24.0)
    }
}

fn fig3d(set: &RunSet, opt: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig3_director(set, opt, false)
}

fn fig3e(set: &RunSet, opt: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig3_director(set, opt, true)
}

fn fig3f(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let mut sets = Vec::new();
    // at l0/d0 ≤ 1 every cell is a disk (tip-to-tip length ≤ l0 ≤ d0): its orientation is a label that
    // no torque turns, so its g_N ≡ 1 would say nothing about order
    for c in set.one_per_aspect_ratio().into_iter().filter(|c| c.aspect_ratio() > 1.0) {
        let g = c.g_n()?;
        let ys: Vec<f64> = g.value.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
        sets.push((ar_label(c), g.r.clone(), ys));
    }
    let mut ax =
        plots::axes("distance r / l₀", "g_N(r)", "orientational correlation").legend_at(Some(Corner::UpperRight));
    let has = plots::curves(&mut ax, &sets)?;
    ax.hline(0.25, LineSpec::new(Color::GREY).dotted().label("uncorrelated (1/4)"));
    plots::finish(ax, has, "no rod pairs")
}

fn fig3g(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    trajectories(set.reference().trajectory()?, 0.5)
}

fn fig3h(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    trajectories(set.reference().trajectory()?, -0.5)
}

/// Which distribution of Fig. 4a–d.
#[derive(Clone, Copy, PartialEq, Eq)]
enum MotionPanel {
    Speed,
    Radial,
    Heading,
    HeadingAngle,
}

/// Fig. 4a–d: distributions of the defect motion, pooled over the reference aspect ratio.
fn fig4_distribution(set: &RunSet, which: MotionPanel) -> Result<Drawing, FiguresError> {
    let a = &set.pooled_defects()?;
    let (mut ax, hists) = match which {
        MotionPanel::Speed => (
            plots::axes("defect speed |v| / g", "probability density", &format!("{}{}", "defect speed", a.pooled_note)),
            vec![(&a.plus.speed_track, "+1/2", PLUS_HIST), (&a.minus.speed_track, "−1/2", MINUS_HIST)],
        ),
        MotionPanel::Radial => (
            plots::axes(
                "radial velocity v·r̂ / g",
                "probability density",
                &format!("{}{}", "radial defect velocity", a.pooled_note),
            ),
            vec![(&a.plus.radial_track, "+1/2", PLUS_HIST), (&a.minus.radial_track, "−1/2", MINUS_HIST)],
        ),
        MotionPanel::Heading => (
            plots::axes(
                "velocity along heading v·p / g",
                "probability density",
                &format!("{}{}", "+1/2 defects: v·p", a.pooled_note),
            ),
            vec![
                (&a.plus.heading_track, "trajectory", Color::BLACK),
                (&a.plus.heading_field, "flow field", Color::rgb(220, 30, 30)),
            ],
        ),
        MotionPanel::HeadingAngle => (
            plots::axes(
                "heading angle to radial direction / rad",
                "probability density",
                &format!("{}{}", "+1/2 heading relative to r̂", a.pooled_note),
            ),
            vec![(&a.plus.heading_angle, "+1/2", PLUS_HIST)],
        ),
    };
    ax = ax.legend_at(Some(Corner::UpperRight));
    let has = plots::histograms(&mut ax, &hists)?;
    if which == MotionPanel::HeadingAngle && has {
        let pi = std::f64::consts::PI;
        ax = ax.xlim(-pi, pi);
        // isotropic headings: uniform density 1/(2π)
        ax.hline(1.0 / (2.0 * pi), LineSpec::new(Color::GREY).dotted().label("isotropic 1/(2π)"));
    }
    plots::finish(ax, has, "no defect tracked over two frames")
}

fn fig4a(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig4_distribution(set, MotionPanel::Speed)
}

fn fig4b(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig4_distribution(set, MotionPanel::Radial)
}

fn fig4c(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig4_distribution(set, MotionPanel::Heading)
}

fn fig4d(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    fig4_distribution(set, MotionPanel::HeadingAngle)
}

fn fig4e(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let a = set.pooled_defects()?;
    plots::msd_panel(&a.msd_plus, &a.msd_minus, &format!("defect mean-square displacement{}", a.pooled_note))
}

fn fig5b(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    tau_panel(set.smallest())
}

fn fig5c(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    tau_panel(set.largest())
}

fn fig5d(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let mut sets = Vec::new();
    for c in set.one_per_aspect_ratio() {
        let t = c.tau_time()?;
        sets.push((
            ar_label(c),
            t.iter().map(|s| s.time).collect(),
            t.iter().map(|s| s.tau_mean.unwrap_or(f64::NAN)).collect(),
        ));
    }
    let mut ax = plots::axes("time t / (l₀/g)", "mean phylogenetic distance τ̄", "τ̄ versus time")
        .legend_at(Some(Corner::UpperLeft));
    let has = plots::curves(&mut ax, &sets)?;
    plots::finish(ax, has, "no cell has a related neighbour")
}

fn fig5e(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let pts = per_group(set, |c| {
        let (mean, sd) = c.tau_bar()?;
        Ok(mean.map(|m| (m, sd.unwrap_or(0.0))))
    })?;
    let mut ax = plots::axes("aspect ratio l₀/d₀", "τ̄ at the end of the run", "τ̄ versus aspect ratio")
        .legend_at(Some(Corner::LowerRight));
    let has = plots::error_curve(&mut ax, &pts, "τ̄ ± s.d.")?;
    plots::finish(ax, has, "no τ̄")
}

fn fig6a(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    allele_panel(set.smallest())
}

fn fig6b(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    allele_panel(set.largest())
}

fn fig6c(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let pts = per_group(set, |c| c.h0())?;
    let mut ax = plots::axes("aspect ratio l₀/d₀", "heterozygosity H₀ / l₀⁻¹", "H₀ versus aspect ratio")
        .legend_at(Some(Corner::LowerRight));
    let has = plots::error_curve(&mut ax, &pts, "H₀ ± s.d.")?;
    plots::finish(ax, has, "no run reached 100 cells")
}

/// One run's mutant for [`gen1`]: (aspect ratio, mutant fraction, cells, N0).
type MutantRow = (f64, f64, usize, f64);

fn gen1(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    // (f, its runs) in order of f
    let mut by_f: Vec<(f64, Vec<MutantRow>)> = Vec::new();
    for c in &set.runs {
        let Some(m) = c.mutant()? else { continue };
        let n0 = c.param("assign_strains").and_then(|a| a.get("at_cells")).and_then(|v| v.as_f64()).unwrap_or(100.0);
        let row = (c.aspect_ratio(), m.fraction, m.cells, n0);
        match by_f.iter_mut().find(|(f, _)| *f == m.growth_factor) {
            Some((_, rows)) => rows.push(row),
            None => by_f.push((m.growth_factor, vec![row])),
        }
    }
    if by_f.is_empty() {
        return Err(FiguresError::Unavailable(
            "no run has a single mutant ([assign_strains] mode = \"mutant\")".into(),
        ));
    }
    by_f.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut ax = plots::axes("aspect ratio l₀/d₀", "mutant fraction at the end", "A single mutant's final fraction")
        .legend_at(Some(Corner::UpperRight));
    let mut has = false;
    for (k, (f, rows)) in by_f.iter().enumerate() {
        let color = colony_render::color::palette(k);
        let pts = mean_and_error_by_aspect_ratio(rows);
        has |= plots::error_curve_in(&mut ax, &pts, &format!("f = {} ({} runs)", fmt_num(*f), rows.len()), color)?;
        let n = rows.iter().map(|r| r.2 as f64).sum::<f64>() / rows.len() as f64;
        let n0 = rows[0].3;
        ax.hline((1.0 / n0) * (n / n0).powf(f - 1.0), LineSpec::new(color).dashed().width(1.0));
    }
    plots::finish(ax, has, "no mutant")
}

/// (aspect ratio, mean, standard error of the mean) of the fractions, per aspect ratio in
/// increasing order (error 0 for a single run).
fn mean_and_error_by_aspect_ratio(rows: &[MutantRow]) -> Vec<(f64, f64, f64)> {
    let mut ars: Vec<f64> = rows.iter().map(|r| r.0).collect();
    ars.sort_by(f64::total_cmp);
    ars.dedup();
    ars.into_iter()
        .map(|a| {
            let v: Vec<f64> = rows.iter().filter(|r| r.0 == a).map(|r| r.1).collect();
            let n = v.len() as f64;
            let m = v.iter().sum::<f64>() / n;
            let se =
                if v.len() > 1 { (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt() } else { 0.0 };
            (a, m, se)
        })
        .collect()
}

/// (aspect ratio, mean, error) per group: with several runs in a group, the mean and
/// sample standard deviation of the per-run values; with one, its value and its own
/// spread (τ_i within the colony, H0 over the allele ensemble).
fn per_group(
    set: &RunSet,
    f: impl Fn(&RunSource) -> Result<Option<(f64, f64)>, FiguresError>,
) -> Result<Vec<(f64, f64, f64)>, FiguresError> {
    let mut out = Vec::new();
    for (a, runs) in set.groups() {
        let mut vals = Vec::new();
        for c in runs {
            if let Some(v) = f(c)? {
                vals.push(v);
            }
        }
        match vals.len() {
            0 => {}
            1 => out.push((a, vals[0].0, vals[0].1)),
            n => {
                let m = vals.iter().map(|v| v.0).sum::<f64>() / n as f64;
                let sd = (vals.iter().map(|v| (v.0 - m).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
                out.push((a, m, sd));
            }
        }
    }
    Ok(out)
}

/// Zoom region: a square of a quarter of the colony's width (at least 3 l0) around the
/// defect nearest the centre of mass (the centre itself when there is none).
fn default_zoom(s: &colony_analysis::Snapshot, defs: &[colony_analysis::defects::Defect]) -> Region {
    let lim = style::colony_limits(s);
    let com = s.center_of_mass();
    let c = maps::nearest_defect(defs, com).map(|d| (d.x, d.y)).unwrap_or(com);
    let h = 0.5 * (0.25 * (lim.1 - lim.0)).max(3.0).min(lim.1 - lim.0);
    (c.0 - h, c.0 + h, c.1 - h, c.1 + h)
}

fn trajectories(r: &RunContext, charge: f64) -> Result<Drawing, FiguresError> {
    let a = r.tracks()?;
    let s = r.snap()?;
    let lim = style::colony_limits(s);
    let name = if charge > 0.0 { "+1/2" } else { "−1/2" };
    let mut ax = style::map_axes(lim, &format!("{name} defect trajectories")).legend_at(None);
    ax.rods(&style::shapes(s), s.diameter, SeriesRodColors::Uniform(Color::rgb(225, 225, 225)))?;
    let times: Vec<f64> = a.frames.iter().map(|f| f.time).collect();
    let (t0, t1) = (times.first().copied().unwrap_or(0.0), times.last().copied().unwrap_or(1.0));
    let sm = ScalarMap::new(ColorMap::Viridis, Norm::new(t0, if t1 > t0 { t1 } else { t0 + 1.0 }));
    let mut n = 0;
    for tr in a.tracks.iter().filter(|t| t.charge == charge && t.points.len() >= 2) {
        let xs: Vec<f64> = tr.points.iter().map(|p| p.x).collect();
        let ys: Vec<f64> = tr.points.iter().map(|p| p.y).collect();
        let c = sm.color(times[tr.points[0].frame]);
        ax.line(&xs, &ys, LineSpec::new(c).width(1.3))?;
        ax.scatter(&xs[xs.len() - 1..], &ys[ys.len() - 1..], colony_render::plot::MarkerSpec::new(c).size(3.0))?;
        n += 1;
    }
    ax.title = format!("{name} defect trajectories ({n} tracks)");
    let mut d = style::page(style::MAP_IN)?;
    let area = d.bounds();
    ax.render_with_colorbar(&mut d, area, &Colorbar::new(sm, "track start time t / (l₀/g)").font(FONT))?;
    Ok(d)
}

fn tau_panel(src: &RunSource) -> Result<Drawing, FiguresError> {
    let c = src.trajectory()?;
    let t = c.tau()?;
    let vals: Vec<f64> = t.cells.iter().filter_map(|x| x.tau).collect();
    let lo = style::quantile(vals.iter().copied(), 0.0).unwrap_or(0.0);
    let hi = style::quantile(vals.iter().copied(), 1.0).unwrap_or(1.0);
    let sm = ScalarMap::new(ColorMap::Viridis, Norm::new(lo, if hi > lo { hi } else { lo + 1.0 }));
    let colors: Vec<Color> = t.cells.iter().map(|x| x.tau.map(|v| sm.color(v)).unwrap_or(Color::GREY)).collect();
    let bar = Colorbar::new(sm, "phylogenetic distance τ_i (generations)").font(FONT);
    let s = c.snap()?;
    let title = format!("{}, τ̄ = {:.2}", ar_label(src), t.summary.tau_mean.unwrap_or(f64::NAN));
    let mut legend = Vec::new();
    if t.cells.iter().any(|x| x.tau.is_none()) {
        legend.push((Color::GREY, "τ_i undefined (no related neighbour)".to_string()));
    }
    maps::colony_map(s, &Coloring::PerRod(colors, bar, legend), &title, Some(maps::centre_box(s, 0.2)), geometry(c))
}

fn allele_panel(src: &RunSource) -> Result<Drawing, FiguresError> {
    let c = src.trajectory()?;
    let al = c.alleles(0)?;
    let colors: Vec<Color> = al
        .iter()
        .map(|a| match a {
            Some(0) => ALLELE_BLUE,
            Some(_) => ALLELE_YELLOW,
            None => Color::GREY,
        })
        .collect();
    let mut legend = vec![(ALLELE_BLUE, "allele B".to_string()), (ALLELE_YELLOW, "allele Y".to_string())];
    if al.iter().any(|a| a.is_none()) {
        legend.push((Color::GREY, "unassigned (N < 100)".to_string()));
    }
    let h0 = c.h0()?.map(|(m, s)| format!(", H₀ = {m:.2} ± {s:.2}")).unwrap_or_default();
    let title = format!("{}{h0}", ar_label(src));
    maps::colony_map(c.snap()?, &Coloring::Categories(colors, legend), &title, None, geometry(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean and standard error of the mean per aspect ratio, against values worked by hand.
    #[test]
    fn mutant_fractions_are_averaged_per_aspect_ratio() {
        let rows = [(5.0, 0.01, 100, 100.0), (2.0, 0.03, 100, 100.0), (5.0, 0.02, 100, 100.0), (5.0, 0.03, 100, 100.0)];
        let pts = mean_and_error_by_aspect_ratio(&rows);
        assert_eq!(pts.len(), 2);
        assert_eq!(pts[0], (2.0, 0.03, 0.0));
        // 0.01, 0.02, 0.03: mean 0.02, s.d. 0.01, s.e. 0.01/√3
        assert_eq!(pts[1].0, 5.0);
        assert!((pts[1].1 - 0.02).abs() < 1e-15);
        assert!((pts[1].2 - 0.01 / 3f64.sqrt()).abs() < 1e-15, "{:?}", pts[1]);
    }
}
