//! `colony figures`: open the runs, draw the selected panels, write PNG + SVG.

use crate::error::FiguresError;
use crate::panels::{self, PanelOptions, RunSet};
use crate::run_data::discover_runs;
use crate::source::RunSource;
use crate::style::Output;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to draw.
#[derive(Clone, Debug, Default)]
pub struct FigureRequest {
    /// Run directories and/or sweep roots.
    pub dirs: Vec<PathBuf>,
    /// Comma-separated panel names or prefixes; None: all.
    pub panels: Option<String>,
    /// Frame of the single-frame panels (default: last).
    pub frame: Option<usize>,
    pub options: PanelOptions,
    /// Write SVG beside each PNG.
    pub svg: bool,
    /// Indexed ≤ 256-colour PNGs (smaller; for documentation).
    pub compact_png: bool,
}

/// One panel's outcome.
#[derive(Debug)]
pub struct PanelOutcome {
    pub id: &'static str,
    pub caption: &'static str,
    /// Files written (PNG, SVG), empty when skipped or failed.
    pub files: Vec<PathBuf>,
    /// Why it was not drawn: needs several runs, or the error.
    pub skipped: Option<String>,
    pub failed: bool,
    pub seconds: f64,
}

/// Open every run of `dirs` (a run directory, several, or sweep roots): from its trajectory,
/// or from its analysis tables when it has no trajectory.
pub fn open_runs(dirs: &[PathBuf], frame: Option<usize>) -> Result<RunSet, FiguresError> {
    if dirs.is_empty() {
        return Err(FiguresError::Usage("no run directory given".into()));
    }
    let found = discover_runs(dirs)?;
    let mut runs = Vec::with_capacity(found.len());
    for d in &found {
        // --frame names a frame of one run; with several runs each shows its last frame
        let f = if found.len() == 1 { frame } else { None };
        runs.push(RunSource::open(d, f)?);
    }
    Ok(RunSet::new(runs))
}

/// Write the data tables of panel `p` (if it has any) beside its image.
fn save_tables(out: &mut Output, p: &panels::PanelInfo, set: &RunSet, opt: &PanelOptions) -> Result<(), FiguresError> {
    let Some(tables) = p.tables else { return Ok(()) };
    for (suffix, text) in tables(set, opt)? {
        out.save_table(&format!("{}{suffix}", p.id), &text)?;
    }
    Ok(())
}

/// Draw the requested panels of `set` into `out_dir`. A panel that fails (e.g. no
/// lineage for τ) is reported and the others are still drawn; one whose runs lack what it
/// needs (a map of a run known only by its tables) is skipped with the reason.
pub fn draw_panels(set: &RunSet, req: &FigureRequest, out_dir: &Path) -> Result<Vec<PanelOutcome>, FiguresError> {
    let selected = panels::select(req.panels.as_deref())?;
    let mut out = Output::new(out_dir, req.svg)?;
    out.compact = req.compact_png;
    let mut results = Vec::new();
    for p in selected {
        let t0 = Instant::now();
        let before = out.written.len();
        let (skipped, failed) = match p.draw_from(set, &req.options) {
            Ok(Some(d)) => match out.save(&d, p.id).and_then(|()| save_tables(&mut out, p, set, &req.options)) {
                Ok(()) => (None, false),
                Err(e) => (Some(e.to_string()), true),
            },
            Ok(None) => (Some("needs several runs (a sweep or several run directories)".to_string()), false),
            Err(FiguresError::Unavailable(why)) => (Some(why), false),
            Err(e) => (Some(e.to_string()), true),
        };
        results.push(PanelOutcome {
            id: p.id,
            caption: p.caption,
            files: out.written[before..].to_vec(),
            skipped,
            failed,
            seconds: t0.elapsed().as_secs_f64(),
        });
    }
    Ok(results)
}
