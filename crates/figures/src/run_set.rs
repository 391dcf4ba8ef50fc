//! The runs a figure set is drawn from, ordered by aspect ratio, and what the across-run
//! panels take from several of them: one run per aspect ratio, groups of runs, the defect
//! statistics of Fig. 4 pooled over a group.

use crate::context::track_params;
use crate::error::FiguresError;
use crate::source::RunSource;
use colony_analysis::msd::{pool_msd, MsdResult};
use colony_analysis::tracking::{motion_distributions, MotionDistributions};

/// Aspect ratios closer than this are the same (they come from run.json or 1/d0).
const SAME_ASPECT_RATIO: f64 = 1e-9;

/// The runs of a figure set, ordered by aspect ratio (stable: sweep task order within one).
pub struct RunSet {
    pub runs: Vec<RunSource>,
}

/// Defect statistics of Fig. 4 pooled over every run of one aspect ratio (the seed
/// averages over 10 independent runs): motion rows are concatenated before binning; MSDs
/// are averaged lag by lag, weighted by their pair counts.
pub struct PooledDefects {
    pub plus: MotionDistributions,
    pub minus: MotionDistributions,
    pub msd_plus: MsdResult,
    pub msd_minus: MsdResult,
    /// For the titles: " (k runs)" when pooled over several runs, and the aspect ratio when it
    /// is not the largest of the set (its larger ones have no defect tables); else empty.
    pub pooled_note: String,
}

impl RunSet {
    pub fn new(mut runs: Vec<RunSource>) -> RunSet {
        runs.sort_by(|a, b| a.aspect_ratio().total_cmp(&b.aspect_ratio()));
        RunSet { runs }
    }
    pub fn smallest(&self) -> &RunSource {
        &self.runs[0]
    }
    pub fn largest(&self) -> &RunSource {
        self.runs.last().expect("a run set is never empty")
    }
    /// The run of the per-run panels (Figs. 2–4): the largest aspect ratio.
    pub fn reference(&self) -> &RunSource {
        self.largest()
    }
    pub fn is_multi(&self) -> bool {
        self.runs.len() > 1
    }
    /// One run per distinct aspect ratio (the first of each), for curves "per aspect ratio".
    pub fn one_per_aspect_ratio(&self) -> Vec<&RunSource> {
        self.groups().into_iter().map(|(_, g)| g[0]).collect()
    }
    /// Runs grouped by aspect ratio (sorted).
    pub fn groups(&self) -> Vec<(f64, Vec<&RunSource>)> {
        let mut out: Vec<(f64, Vec<&RunSource>)> = Vec::new();
        for r in &self.runs {
            let a = r.aspect_ratio();
            match out.last_mut() {
                Some((b, v)) if (a - *b).abs() <= SAME_ASPECT_RATIO => v.push(r),
                _ => out.push((a, vec![r])),
            }
        }
        out
    }

    /// Fig. 4's statistics pooled over the runs of the largest aspect ratio that has defect
    /// data (every run with a trajectory has; a run known by its tables has when they include
    /// tracks.csv), over those of its runs that have it.
    pub fn pooled_defects(&self) -> Result<PooledDefects, FiguresError> {
        let with: Vec<&RunSource> = self.runs.iter().filter(|r| r.has_defects()).collect();
        let Some(top) = with.last().map(|r| r.aspect_ratio()) else {
            return Err(FiguresError::Unavailable(format!(
                "no run has defect tracks (a {} or the analysis table {})",
                colony_format::layout::TRAJECTORY,
                crate::tables::TRACKS_CSV
            )));
        };
        let runs: Vec<&RunSource> =
            with.into_iter().filter(|r| (r.aspect_ratio() - top).abs() <= SAME_ASPECT_RATIO).collect();
        let mut rows = Vec::new();
        let (mut plus, mut minus) = (Vec::new(), Vec::new());
        for r in &runs {
            let d = r.defects()?;
            rows.extend(d.motion.iter().cloned());
            plus.push(d.msd_plus);
            minus.push(d.msd_minus);
        }
        let params = track_params();
        let bins = params.histogram_bins();
        let mut notes = Vec::new();
        if runs.len() > 1 {
            notes.push(format!("{} runs", runs.len()));
        }
        if (self.largest().aspect_ratio() - top).abs() > SAME_ASPECT_RATIO {
            notes.push(format!("l₀/d₀ = {}", crate::style::fmt_num(top)));
        }
        Ok(PooledDefects {
            plus: motion_distributions(&rows, 0.5, bins),
            minus: motion_distributions(&rows, -0.5, bins),
            msd_plus: pool_msd(&plus, &params.msd),
            msd_minus: pool_msd(&minus, &params.msd),
            pooled_note: if notes.is_empty() { String::new() } else { format!(" ({})", notes.join(", ")) },
        })
    }
}
