//! Panel gen2: how often a single mutant surfs — the share of runs whose mutant still holds
//! rods at the colony's front at the end, versus aspect ratio (docs/FIGURES.md, docs/GENETICS.md
//! "Range expansions").

use crate::error::FiguresError;
use crate::panel_options::PanelOptions;
use crate::plots;
use crate::run_set::RunSet;
use crate::style::fmt_num;
use colony_analysis::strain_ensemble::{wilson_interval, Z_95};
use colony_render::plot::{Corner, LineSpec, Marker, MarkerSpec};
use colony_render::Drawing;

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
