//! A run known only by its `colony analyze` tables (`RUN/analysis/`), as a study commits them:
//! run.json and the small tables, no trajectory and no lineage. What the across-run panels
//! need is read when the run is opened, so a malformed table is bad input (exit 2) naming
//! the file, line and column before anything is drawn.
//!
//! Every quantity is the one the trajectory path computes ([`crate::context::RunContext`]),
//! read instead of recomputed: the last analysed frame's g_N(r), τ̄ and H0 (frames.csv), τ̄(t)
//! at the same ≤ [`MAX_TAU_FRAMES`] sampled frames, and the defect motion rows and MSDs that
//! Fig. 4 pools.

use crate::context::MAX_TAU_FRAMES;
use crate::error::FiguresError;
use crate::run_data::sample_evenly;
use crate::table_parse::{self, FrameRow};
use colony_analysis::msd::MsdResult;
use colony_analysis::order::Curve;
use colony_analysis::phylo::TauSummary;
use colony_analysis::tracking::DefectMotion;
use colony_format::{run_json, RunDir, RunJson};
use std::path::{Path, PathBuf};

/// The tables' file names inside `RUN/analysis/`, as crates/analysis `outputs.rs` writes them.
pub const FRAMES_CSV: &str = "frames.csv";
pub const ORDER_CSV: &str = "order.csv";
pub const TAU_TIME_CSV: &str = "tau_time.csv";
pub const TRACKS_CSV: &str = "tracks.csv";
pub const MSD_PLUS_CSV: &str = "msd_plus.csv";
pub const MSD_MINUS_CSV: &str = "msd_minus.csv";

/// The defect tables of a run: what Fig. 4 pools.
pub struct DefectTables {
    /// tracks.csv: one row per defect per frame of its track.
    pub motion: Vec<DefectMotion>,
    pub msd_plus: MsdResult,
    pub msd_minus: MsdResult,
}

/// One run's analysis tables, parsed.
pub struct RunTables {
    pub dir: PathBuf,
    pub run_json: Option<RunJson>,
    aspect_ratio: f64,
    /// Frames of the trajectory the analysis read: run.json's `frames`, at least the last
    /// analysed index + 1.
    frame_count: usize,
    /// frames.csv, one row per analysed frame (never empty).
    pub frames: Vec<FrameRow>,
    /// g_N(r) of the last analysed frame (order.csv).
    pub order: Curve,
    /// tau_time.csv, one row per row of `frames` (None: the analysis had no lineage).
    pub tau_time: Option<Vec<TauSummary>>,
    /// tracks.csv with msd_plus.csv and msd_minus.csv (None: no tracks.csv).
    pub defects: Option<DefectTables>,
    /// summary.json's named numbers (null where undefined).
    pub summary: serde_json::Map<String, serde_json::Value>,
}

fn input(path: &Path, message: impl Into<String>) -> FiguresError {
    FiguresError::Input { path: path.display().to_string(), message: message.into() }
}

/// Whether `dir` holds the tables of `colony analyze` (its summary.json).
pub fn has_tables(dir: &Path) -> bool {
    RunDir::new(dir).summary().is_file()
}

impl RunTables {
    /// Reads run.json (for the aspect ratio) and the tables of `dir/analysis/`.
    pub fn open(dir: &Path) -> Result<RunTables, FiguresError> {
        let run = RunDir::new(dir);
        let analysis = run.analysis();
        let json_path = run.run_json();
        let run_json = match json_path.is_file() {
            true => Some(run_json::read(&json_path).map_err(|e| input(&json_path, e.to_string()))?),
            false => None,
        };
        let aspect_ratio = run_json
            .as_ref()
            .and_then(|j| j.param("aspect_ratio")?.as_f64())
            .filter(|a| a.is_finite() && *a >= 1.0)
            .ok_or_else(|| {
                input(
                    &json_path,
                    format!(
                        "params.aspect_ratio (a number ≥ 1) is needed: {} has no {} to measure it from",
                        dir.display(),
                        colony_format::layout::TRAJECTORY
                    ),
                )
            })?;
        let summary_path = run.summary();
        let text = std::fs::read_to_string(&summary_path).map_err(FiguresError::io(&summary_path))?;
        let summary = match serde_json::from_str(&text) {
            Ok(serde_json::Value::Object(m)) => m,
            Ok(_) => return Err(input(&summary_path, "expected a JSON object")),
            Err(e) => return Err(input(&summary_path, e.to_string())),
        };
        let frames_path = analysis.join(FRAMES_CSV);
        let frames = table_parse::frames_csv(&frames_path)?;
        if frames.is_empty() {
            return Err(input(&frames_path, "no analysed frame (a header and no rows)"));
        }
        let order = table_parse::order_csv(&analysis.join(ORDER_CSV))?;
        let tau_path = analysis.join(TAU_TIME_CSV);
        let tau_time = match tau_path.is_file() {
            true => Some(consistent_tau_time(&tau_path, table_parse::tau_time_csv(&tau_path)?, &frames)?),
            false => None,
        };
        let tracks = analysis.join(TRACKS_CSV);
        let defects = match tracks.is_file() {
            true => Some(DefectTables {
                motion: table_parse::tracks_csv(&tracks)?,
                msd_plus: table_parse::msd_csv(&analysis.join(MSD_PLUS_CSV))?,
                msd_minus: table_parse::msd_csv(&analysis.join(MSD_MINUS_CSV))?,
            }),
            false => None,
        };
        let last_index = frames.last().map_or(0, |f| f.frame);
        let written = run_json.as_ref().map_or(0, |j| usize::try_from(j.frames).unwrap_or(usize::MAX));
        Ok(RunTables {
            dir: dir.to_path_buf(),
            run_json,
            aspect_ratio,
            frame_count: written.max(last_index + 1),
            frames,
            order,
            tau_time,
            defects,
            summary,
        })
    }

    /// Aspect ratio l0/d0 (run.json's `params.aspect_ratio`).
    pub fn aspect_ratio(&self) -> f64 {
        self.aspect_ratio
    }
    /// The last analysed frame, whose measures stand for the run.
    pub fn last(&self) -> &FrameRow {
        self.frames.last().expect("frames.csv has rows (checked on open)")
    }
    /// A number of summary.json (None when absent, null or not a number).
    pub fn summary_value(&self, key: &str) -> Option<f64> {
        self.summary.get(key)?.as_f64()
    }

    /// τ̄(t) at the frames the trajectory path samples, [`MAX_TAU_FRAMES`] evenly spaced
    /// over the run's frames (those of them the analysis measured).
    pub fn tau_time_sampled(&self) -> Result<Vec<TauSummary>, FiguresError> {
        let rows = self.tau_time.as_ref().ok_or_else(|| {
            FiguresError::Unavailable(format!(
                "{} has no {TAU_TIME_CSV} (analysed without a lineage)",
                self.dir.join(colony_format::layout::ANALYSIS_DIR).display()
            ))
        })?;
        let want = sample_evenly(self.frame_count, MAX_TAU_FRAMES);
        Ok(self
            .frames
            .iter()
            .zip(rows)
            .filter(|(f, _)| want.binary_search(&f.frame).is_ok())
            .map(|(_, t)| t.clone())
            .collect())
    }
}

/// tau_time.csv has one row per analysed frame (frames.csv), at the same times.
fn consistent_tau_time(
    path: &Path,
    rows: Vec<TauSummary>,
    frames: &[FrameRow],
) -> Result<Vec<TauSummary>, FiguresError> {
    if rows.len() != frames.len() {
        return Err(input(
            path,
            format!("{} rows, but {FRAMES_CSV} has {} (one row per analysed frame in each)", rows.len(), frames.len()),
        ));
    }
    if let Some((k, (t, f))) = rows.iter().zip(frames).enumerate().find(|(_, (t, f))| t.time != f.time) {
        return Err(input(
            path,
            format!("data row {}: time {} differs from {FRAMES_CSV}'s {} (frame {})", k + 1, t.time, f.time, f.frame),
        ));
    }
    Ok(rows)
}
