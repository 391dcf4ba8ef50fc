//! The range-expansion panels (docs/FIGURES.md, docs/GENETICS.md "Range expansions"): gen2, how
//! often a single mutant surfs — the share of runs whose mutant still holds rods at the colony's
//! front at the end, versus aspect ratio; gen3 and gen4, how a well-mixed start demixes — the
//! number of sectors, and the heterozygosity over its well-mixed value, versus radius, one curve
//! per aspect ratio.

use crate::error::FiguresError;
use crate::panel_options::PanelOptions;
use crate::plots;
use crate::run_set::RunSet;
use crate::source::RunSource;
use crate::style::fmt_num;
use colony_analysis::ring_heterozygosity::HeterozygosityRing;
use colony_analysis::sectors::SectorParams;
use colony_analysis::strain_ensemble::{mean_and_se, wilson_interval, Z_95};
use colony_render::plot::{Corner, LineSpec, Marker, MarkerSpec};
use colony_render::{Color, Drawing};

/// Per growth factor f, per aspect ratio in increasing order: (aspect ratio, runs, runs whose
/// mutant is at the front), and the front's depth (l0) of the first run.
pub type SurfingCounts = (Vec<(f64, Vec<(f64, usize, usize)>)>, f64);

/// The surfing counts of `set`: runs without a mutant are left out.
pub fn surfing_counts(set: &RunSet) -> Result<SurfingCounts, FiguresError> {
    let mut rows: Vec<(f64, f64, bool)> = Vec::new();
    let mut depth = None;
    for c in &set.runs {
        let (Some(m), Some((cells, d))) = (c.mutant()?, c.mutant_at_front()?) else { continue };
        depth.get_or_insert(d);
        rows.push((m.growth_factor, c.aspect_ratio(), cells > 0));
    }
    let mut fs: Vec<f64> = rows.iter().map(|r| r.0).collect();
    fs.sort_by(f64::total_cmp);
    fs.dedup();
    let out = fs
        .into_iter()
        .map(|f| {
            let mut ars: Vec<f64> = rows.iter().filter(|r| r.0 == f).map(|r| r.1).collect();
            ars.sort_by(f64::total_cmp);
            ars.dedup();
            let per_a = ars
                .into_iter()
                .map(|a| {
                    let v: Vec<bool> = rows.iter().filter(|r| r.0 == f && r.1 == a).map(|r| r.2).collect();
                    (a, v.len(), v.iter().filter(|&&s| s).count())
                })
                .collect();
            (f, per_a)
        })
        .collect();
    Ok((out, depth.unwrap_or(f64::NAN)))
}

pub fn gen2(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let (by_f, depth) = surfing_counts(set)?;
    if by_f.is_empty() {
        return Err(FiguresError::Unavailable(
            "no run has a single mutant ([assign_strains] mode = \"mutant\")".into(),
        ));
    }
    let mut ax = plots::axes(
        "aspect ratio l₀/d₀",
        "share of runs, mutant at the front",
        &format!("A single mutant within {} l₀ of the edge at the end", fmt_num(depth)),
    )
    .ylim(0.0, 1.05)
    .legend_at(Some(Corner::LowerLeft));
    for (k, (f, per_a)) in by_f.iter().enumerate() {
        let color = colony_render::color::palette(k);
        let (xs, ys): (Vec<f64>, Vec<f64>) = per_a.iter().map(|&(a, n, s)| (a, s as f64 / n as f64)).unzip();
        ax.line(&xs, &ys, LineSpec::new(color).width(1.0))?;
        for &(a, n, s) in per_a {
            let (lo, hi) = wilson_interval(s, n, Z_95).expect("every aspect ratio has a run");
            ax.line(&[a, a], &[lo, hi], LineSpec::new(color).width(1.5))?;
        }
        let runs: usize = per_a.iter().map(|p| p.1).sum();
        let label = format!("f = {} ({runs} runs), Wilson 95 %", fmt_num(*f));
        ax.scatter(&xs, &ys, MarkerSpec::new(color).marker(Marker::Circle).size(5.0).label(&label))?;
    }
    plots::finish(ax, true, "no mutant")
}

/// Rings of the chosen frame where at least this fraction of the points lies in a rod: inside
/// the colony, not the ragged edge.
pub const MIN_COVERED: f64 = 0.5;

/// Per aspect ratio in increasing order: the runs, and per ring radius r (l0, increasing) the
/// mean and standard error of a ring's value (the number of sectors, or H/H_mix) over the runs
/// whose ring at r is covered.
pub type SectorCurves = Vec<(f64, usize, Vec<(f64, f64, f64)>)>;

/// Whether `c` starts well mixed: two or more strains assigned at random (`mode = "fractions"`).
fn well_mixed(c: &RunSource) -> bool {
    let mixed = c.param("assign_strains").and_then(|a| a.get("mode")).and_then(|m| m.as_str()) == Some("fractions");
    mixed && c.param("strains").and_then(|s| s.as_array()).is_some_and(|s| s.len() >= 2)
}

/// The sector curves of the well-mixed runs of `set`.
pub fn sector_curves(set: &RunSet) -> Result<SectorCurves, FiguresError> {
    let mut runs: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    for c in set.runs.iter().filter(|c| well_mixed(c)) {
        let rings = c.sector_rings()?;
        runs.push((
            c.aspect_ratio(),
            rings.iter().filter(|g| g.covered >= MIN_COVERED).map(|g| (g.r, g.sectors as f64)).collect(),
        ));
    }
    Ok(ring_curves(runs))
}

/// The lag of panel gen4, in turns: 1/32, one of the analysis's default lags, so that the
/// tables' strain_heterozygosity.csv holds it; ≈ 2 l0 of arc at r = 10 l0.
pub const GEN4_LAG: f64 = 1.0 / 32.0;

/// H/H_mix at the lag `lag` (turns) per ring of the well-mixed runs of `set`, as
/// [`sector_curves`] (rings covered ≥ half, with H and a well-mixed H > 0).
pub fn heterozygosity_curves(set: &RunSet, lag: f64) -> Result<SectorCurves, FiguresError> {
    let mut runs: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    for c in set.runs.iter().filter(|c| well_mixed(c)) {
        let rings = c.heterozygosity_rings()?;
        runs.push((
            c.aspect_ratio(),
            rings
                .iter()
                .filter(|g| g.covered >= MIN_COVERED)
                .filter_map(|g| Some((g.r, mixing_ratio(g, lag)?)))
                .collect(),
        ));
    }
    Ok(ring_curves(runs))
}

/// H/H_mix of ring `g` at the lag `lag` (turns): None without H there or without a well-mixed H > 0.
fn mixing_ratio(g: &HeterozygosityRing, lag: f64) -> Option<f64> {
    let h = g.lags.iter().find(|h| h.lag == lag)?.h?;
    g.h_mixed.filter(|&m| m > 0.0).map(|m| h / m)
}

/// The bin width of panel gen5's expansion r − R0, in l0 (scripts/range-mixed-collect.py's bins).
pub const GEN5_BIN: f64 = 2.0;

/// H/H_mix at the lag `lag` (turns) against the expansion r − R0 (R0: [`RunSource::assignment_radius`])
/// of the well-mixed runs of `set`, in bins of `bin` l0 from r = R0 outward: each run's rings in a bin
/// (covered ≥ half, with H and a well-mixed H > 0, as gen4) averaged first, then per aspect ratio the
/// mean and standard error over the runs with a value in the bin, at the bin's centre. So colonies of
/// different R0 (a = 10 starts smaller than a = 2 at the same cell count) are compared at equal
/// expansion. A run without R0 (strains not assigned at a cell count) is left out.
pub fn expansion_curves(set: &RunSet, lag: f64, bin: f64) -> Result<SectorCurves, FiguresError> {
    let mut runs: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    for c in set.runs.iter().filter(|c| well_mixed(c)) {
        let Some(r0) = c.assignment_radius()? else { continue };
        let rings = c.heterozygosity_rings()?;
        let mut bins: Vec<(i64, f64, usize)> = Vec::new();
        for g in rings.iter().filter(|g| g.covered >= MIN_COVERED && g.r >= r0) {
            let Some(v) = mixing_ratio(g, lag) else { continue };
            let b = ((g.r - r0) / bin).floor() as i64;
            match bins.iter_mut().find(|e| e.0 == b) {
                Some(e) => (e.1, e.2) = (e.1 + v, e.2 + 1),
                None => bins.push((b, v, 1)),
            }
        }
        runs.push((
            c.aspect_ratio(),
            bins.into_iter().map(|(b, sum, n)| ((b as f64 + 0.5) * bin, sum / n as f64)).collect(),
        ));
    }
    Ok(ring_curves(runs))
}

/// Per aspect ratio in increasing order, per ring radius, mean and standard error over the runs
/// that have a value at that ring; `runs` is (aspect ratio, (r, value) per ring) per run.
fn ring_curves(runs: Vec<(f64, Vec<(f64, f64)>)>) -> SectorCurves {
    let mut ars: Vec<f64> = runs.iter().map(|r| r.0).collect();
    ars.sort_by(f64::total_cmp);
    ars.dedup();
    ars.into_iter()
        .map(|a| {
            let mine: Vec<&Vec<(f64, f64)>> = runs.iter().filter(|r| r.0 == a).map(|r| &r.1).collect();
            let mut radii: Vec<f64> = mine.iter().flat_map(|v| v.iter().map(|g| g.0)).collect();
            radii.sort_by(f64::total_cmp);
            radii.dedup();
            let curve = radii
                .into_iter()
                .map(|r| {
                    let v: Vec<f64> =
                        mine.iter().filter_map(|rings| rings.iter().find(|g| g.0 == r)).map(|g| g.1).collect();
                    // every radius comes from some run's ring, so v has at least one value
                    let (m, se) = mean_and_se(&v);
                    (r, m.expect("one run at least"), se.unwrap_or(0.0))
                })
                .collect();
            (a, mine.len(), curve)
        })
        .collect()
}

pub fn gen3(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let curves = sector_curves(set)?;
    require_mixed_runs(&curves)?;
    let mut ax = plots::axes("radius r / l₀", "sectors on the ring of radius r", "Sectors versus radius at the end")
        .legend_at(Some(Corner::UpperRight));
    // a sector is counted from where it is min_run wide, so a ring holds at most 2πr/min_run
    let min_run = SectorParams::default().min_run;
    // drawn up to where it passes the highest point by a fifth, so that it does not set the scale
    let top = curves.iter().flat_map(|c| c.2.iter().map(|p| p.1 + p.2)).fold(1.0, f64::max);
    let r_max = curves.iter().flat_map(|c| c.2.iter().map(|p| p.0)).fold(0.0, f64::max);
    let r_cap = r_max.min(1.2 * top * min_run / std::f64::consts::TAU);
    let ceiling: Vec<f64> = (0..=50).map(|k| r_cap * k as f64 / 50.0).collect();
    let cap: Vec<f64> = ceiling.iter().map(|r| std::f64::consts::TAU * r / min_run).collect();
    let label = format!("2πr/min_run, min_run = {} l₀", fmt_num(min_run));
    ax.line(&ceiling, &cap, LineSpec::new(Color::rgb(150, 150, 150)).dashed().width(1.0).label(&label))?;
    finish_ring_curves(ax, &curves)
}

pub fn gen4(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let curves = heterozygosity_curves(set, GEN4_LAG)?;
    require_mixed_runs(&curves)?;
    let title = format!("Heterozygosity at a lag of 1/{} turn", fmt_num(1.0 / GEN4_LAG));
    let mut ax =
        plots::axes("radius r / l₀", "H / H_mix on the ring of radius r", &title).legend_at(Some(Corner::LowerRight));
    // 1: two points a lag apart are no more alike than two cells drawn at random
    let r_max = curves.iter().flat_map(|c| c.2.iter().map(|p| p.0)).fold(0.0, f64::max);
    let label = "well mixed, H = H_mix";
    ax.line(&[0.0, r_max], &[1.0, 1.0], LineSpec::new(Color::rgb(150, 150, 150)).dashed().width(1.0).label(label))?;
    finish_ring_curves(ax, &curves)
}

pub fn gen5(set: &RunSet, _: &PanelOptions) -> Result<Drawing, FiguresError> {
    let curves = expansion_curves(set, GEN4_LAG, GEN5_BIN)?;
    require_mixed_runs(&curves)?;
    let title = format!("Heterozygosity at equal expansion, lag 1/{} turn", fmt_num(1.0 / GEN4_LAG));
    let x_label = format!("expansion r − R₀ / l₀ (bins of {} l₀)", fmt_num(GEN5_BIN));
    let mut ax = plots::axes(&x_label, "H / H_mix on the rings", &title).legend_at(Some(Corner::LowerLeft));
    let x_max = curves.iter().flat_map(|c| c.2.iter().map(|p| p.0)).fold(0.0, f64::max) + 0.5 * GEN5_BIN;
    let label = "well mixed, H = H_mix";
    ax.line(&[0.0, x_max], &[1.0, 1.0], LineSpec::new(Color::rgb(150, 150, 150)).dashed().width(1.0).label(label))?;
    finish_ring_curves(ax, &curves)
}

/// The error of gen3, gen4 and gen5 for a set without a well-mixed run.
fn require_mixed_runs(curves: &SectorCurves) -> Result<(), FiguresError> {
    if curves.is_empty() {
        return Err(FiguresError::Unavailable(
            "no run starts well mixed ([assign_strains] mode = \"fractions\" with two or more strains)".into(),
        ));
    }
    Ok(())
}

/// gen3's and gen4's curves, one per aspect ratio, onto `ax`, and the finished drawing.
fn finish_ring_curves(mut ax: colony_render::plot::Axes, curves: &SectorCurves) -> Result<Drawing, FiguresError> {
    let mut has = false;
    for (k, (a, runs, curve)) in curves.iter().enumerate() {
        let color = colony_render::color::palette(k);
        let label = format!("l₀/d₀ = {} ({runs} runs)", fmt_num(*a));
        has |= plots::error_curve_in(&mut ax, curve, &label, color)?;
    }
    plots::finish(ax, has, "no ring of a well-mixed run lies inside its colony")
}
