//! What `colony figures`, `colony report` and `colony movie` do, from plain options (the
//! `colony` binary parses its arguments into them and prints the outcomes).

use crate::error::FiguresError;
use crate::figures::{draw_panels, open_runs, FigureRequest, PanelOutcome};
use crate::maps::Region;
use crate::movie::{write_movie, MovieColor, MovieFormat, MovieReport, MovieRequest};
use crate::panels::{PanelOptions, PANELS};
use crate::report::{write_report, ReportOutcome};
use std::path::PathBuf;

/// The names of every panel, in figure order.
pub fn panel_names() -> Vec<&'static str> {
    PANELS.iter().map(|p| p.id).collect()
}

/// Parses a zoom box `X0,X1,Y0,Y1` (in l0) for `--zoom`.
pub fn parse_zoom(s: &str) -> Result<Region, FiguresError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| FiguresError::Usage(format!("--zoom {s:?}: expected four numbers X0,X1,Y0,Y1")))?;
    if v.len() != 4 || !v.iter().all(|x| x.is_finite()) || v[1] <= v[0] || v[3] <= v[2] {
        return Err(FiguresError::Usage(format!(
            "--zoom {s:?}: expected four finite numbers X0,X1,Y0,Y1 with X0 < X1 and Y0 < Y1"
        )));
    }
    Ok((v[0], v[1], v[2], v[3]))
}

/// `colony figures DIR...`.
#[derive(Clone, Debug, Default)]
pub struct FiguresOptions {
    /// Run directories and/or sweep roots (at least one).
    pub dirs: Vec<PathBuf>,
    /// Output directory (None: FIRST_DIR/figures).
    pub out: Option<PathBuf>,
    /// Comma-separated panel names or prefixes; None: all.
    pub panels: Option<String>,
    /// Frame of the single-frame panels of a single run (None: the last).
    pub frame: Option<usize>,
    /// Zoom box of Fig. 3d/e (None: around the defect nearest the centre).
    pub zoom: Option<Region>,
    /// Write SVG beside each PNG.
    pub svg: bool,
    /// Indexed ≤ 256-colour PNGs (smaller; for documentation).
    pub compact_png: bool,
}

impl FiguresOptions {
    /// Where the figures go: `--out`, else FIRST_DIR/figures (None without a directory).
    pub fn out_dir(&self) -> Option<PathBuf> {
        self.out.clone().or_else(|| Some(self.dirs.first()?.join(colony_format::layout::FIGURES_DIR)))
    }
}

/// What `colony figures` drew.
#[derive(Debug)]
pub struct FiguresOutcome {
    /// The output directory.
    pub out: PathBuf,
    /// Every selected panel, in figure order.
    pub panels: Vec<PanelOutcome>,
}

impl FiguresOutcome {
    /// Panels drawn (not skipped, not failed).
    pub fn drawn(&self) -> usize {
        self.panels.iter().filter(|r| r.skipped.is_none()).count()
    }
    /// Panels that failed (panels needing several runs are skipped, not failed).
    pub fn failed(&self) -> usize {
        self.panels.iter().filter(|r| r.failed).count()
    }
}

fn no_dirs() -> FiguresError {
    FiguresError::Usage("no run directory given".into())
}

/// Draws the selected panels of the runs into the output directory.
pub fn make_figures(opts: &FiguresOptions) -> Result<FiguresOutcome, FiguresError> {
    let out = opts.out_dir().ok_or_else(no_dirs)?;
    let req = FigureRequest {
        dirs: opts.dirs.clone(),
        panels: opts.panels.clone(),
        frame: opts.frame,
        options: PanelOptions { zoom: opts.zoom },
        svg: opts.svg,
        compact_png: opts.compact_png,
    };
    crate::panels::select(req.panels.as_deref())?;
    let set = open_runs(&req.dirs, req.frame)?;
    let panels = draw_panels(&set, &req, &out)?;
    Ok(FiguresOutcome { out, panels })
}

/// `colony report DIR...`.
#[derive(Clone, Debug, Default)]
pub struct ReportOptions {
    /// Run directories and/or sweep roots (at least one).
    pub dirs: Vec<PathBuf>,
    /// Report directory (None: FIRST_DIR/report).
    pub out: Option<PathBuf>,
    /// Comma-separated panel names or prefixes; None: all.
    pub panels: Option<String>,
}

impl ReportOptions {
    /// Where the report goes: `--out`, else FIRST_DIR/report (None without a directory).
    pub fn out_dir(&self) -> Option<PathBuf> {
        self.out.clone().or_else(|| Some(self.dirs.first()?.join(colony_format::layout::REPORT_DIR)))
    }
}

/// Writes the HTML report with every selected panel.
pub fn make_report(opts: &ReportOptions) -> Result<ReportOutcome, FiguresError> {
    let out = opts.out_dir().ok_or_else(no_dirs)?;
    let req = FigureRequest {
        dirs: opts.dirs.clone(),
        panels: opts.panels.clone(),
        frame: None,
        options: PanelOptions::default(),
        svg: true,
        compact_png: false,
    };
    crate::panels::select(req.panels.as_deref())?;
    write_report(&req, &out)
}

/// `colony movie DIR`.
#[derive(Clone, Debug)]
pub struct MovieOptions {
    /// A `colony run` directory.
    pub dir: PathBuf,
    pub color: MovieColor,
    /// Output .gif or .mp4 (None: DIR/movie_<color>.gif).
    pub out: Option<PathBuf>,
    /// At most this many frames, evenly spaced (≥ 1).
    pub frames: usize,
    /// Width and height in pixels (64..=4096).
    pub size: u32,
    /// Frames per second, in (0, 100].
    pub fps: f64,
}

impl MovieOptions {
    /// The movie file: `--out`, else DIR/movie_<color>.gif.
    pub fn out_file(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| self.dir.join(format!("movie_{}.gif", self.color.name())))
    }
}

/// Renders and encodes the movie (the format from the output's extension).
pub fn make_movie(opts: &MovieOptions) -> Result<MovieReport, FiguresError> {
    let dir = opts.dir.clone();
    let color = opts.color;
    let out = opts.out_file();
    let format = match out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("gif") => MovieFormat::Gif,
        Some("mp4") => MovieFormat::Mp4,
        _ => return Err(FiguresError::Usage(format!("--out {}: the movie must end in .gif or .mp4", out.display()))),
    };
    let (fps, size, frames) = (opts.fps, opts.size, opts.frames);
    if !(fps.is_finite() && fps > 0.0 && fps <= 100.0) {
        return Err(FiguresError::Usage(format!("--fps {fps}: expected a number in (0, 100]")));
    }
    if !(64..=4096).contains(&size) {
        return Err(FiguresError::Usage(format!("--size {size}: expected 64..4096 pixels")));
    }
    if frames == 0 {
        return Err(FiguresError::Usage("--frames 0: expected at least 1".into()));
    }
    write_movie(&MovieRequest { dir, out, color, format, max_frames: frames, size, fps })
}
