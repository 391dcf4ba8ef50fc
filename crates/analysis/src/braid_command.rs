//! `colony analyze braid INPUT`: the braid of the +½ defect trajectories of a run, or of any
//! trajectory table, and its finite-time braiding exponent per window ([`crate::braid`]).
//!
//! INPUT is a run directory (its `analysis/tracks.csv` when there is one, else the defects
//! found and linked anew by [`DefectPipeline`] with the defaults of `colony analyze`), a `.gsd`
//! trajectory (linked anew), or a table: a plain `t,id,x,y` trajectory table or a tracks.csv
//! ([`crate::braid::tracks_csv`]). Files: `braid.csv` (one row per window) and `braid.json`
//! (the whole result), written atomically into `--out` (default: as `colony analyze`); with
//! `--json` the JSON goes to stdout instead.

use crate::analyze_error::AnalyzeError;
use crate::braid::tracks_csv::{read_tracks, TrackTableForm};
use crate::braid::{measure_braid, BraidParams, BraidResult, Trajectory};
use crate::defect_pipeline::DefectPipeline;
use crate::input::{default_out, is_run};
use crate::pipeline::AnalysisParams;
use crate::progress::Bar;
use crate::run_dir::RunReader;
use colony_format::fsutil::{write_atomic, NewOutputs};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Options of `colony analyze braid`.
#[derive(Clone, Debug, PartialEq)]
pub struct BraidOptions {
    /// Run directory, .gsd trajectory, or trajectory table (CSV).
    pub input: PathBuf,
    /// Output directory (None: [`default_out`] of the input).
    pub out: Option<PathBuf>,
    /// Window length in the input's time unit (None: the default of [`BraidParams`]).
    pub window: Option<f64>,
    /// Projection axis in degrees, counter-clockwise from x.
    pub axis_degrees: f64,
    /// Print the result as JSON on stdout instead of writing files.
    pub json: bool,
    /// No progress display on stderr.
    pub quiet: bool,
}

/// Where the trajectories came from.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TracksSource {
    /// A run's `analysis/tracks.csv` (+½ rows), or a tracks.csv given as the table.
    AnalysisTracks,
    /// A plain t,id,x,y table.
    Table,
    /// Defects found and linked anew from the run's frames.
    Relinked,
}

/// The file names of the outputs.
pub const BRAID_CSV: &str = "braid.csv";
pub const BRAID_JSON: &str = "braid.json";
/// Columns of braid.csv.
pub const BRAID_CSV_HEADER: &str =
    "window,t_start,t_end,strands,generators,collisions,max_pair_exchanges,log_stretch,ftbe,ids,word";

/// Runs `colony analyze braid`, writing what goes to stdout into `stdout`. A failure removes
/// what it had added under the output directory.
pub fn run_braid(o: &BraidOptions, stdout: &mut dyn Write) -> Result<(), AnalyzeError> {
    let out = o.out.clone().unwrap_or_else(|| default_out(&o.input));
    let guard = NewOutputs::watch(&out);
    braid(o, &out, stdout)?;
    guard.keep();
    Ok(())
}

fn braid(o: &BraidOptions, out: &Path, stdout: &mut dyn Write) -> Result<(), AnalyzeError> {
    if let Some(w) = o.window {
        if !(w.is_finite() && w > 0.0) {
            return Err(AnalyzeError::Input(format!("--window {w}: expected a finite time > 0")));
        }
    }
    if !o.axis_degrees.is_finite() {
        return Err(AnalyzeError::Input(format!("--axis {}: expected a finite angle in degrees", o.axis_degrees)));
    }
    let (trajectories, source) = load(&o.input, o.quiet)?;
    let name = o.input.display();
    if trajectories.is_empty() {
        return Err(AnalyzeError::Input(format!("{name}: no +1/2 trajectories to braid")));
    }
    let params = BraidParams { window: o.window, axis: o.axis_degrees.to_radians() };
    let res = measure_braid(&trajectories, &params).map_err(|e| AnalyzeError::Input(format!("{name}: braid: {e}")))?;
    let value = to_json(&res, &source, o.axis_degrees);
    let text = serde_json::to_string_pretty(&value).map_err(|e| AnalyzeError::Failure(e.to_string()))?;
    if o.json {
        writeln!(stdout, "{text}").map_err(AnalyzeError::write("<stdout>"))?;
        return Ok(());
    }
    std::fs::create_dir_all(out).map_err(AnalyzeError::write(out))?;
    let csv = out.join(BRAID_CSV);
    write_atomic(&csv, |w| write_braid_csv(&res, w)).map_err(AnalyzeError::write(&csv))?;
    let json = out.join(BRAID_JSON);
    write_atomic(&json, |w| writeln!(w, "{text}")).map_err(AnalyzeError::write(&json))?;
    if !o.quiet {
        let mean = res.ftbe_mean.map_or("-".into(), |m| format!("{m:.4}"));
        let std = res.ftbe_std.map_or("-".into(), |s| format!("{s:.4}"));
        eprintln!(
            "braid: {} windows of T = {}, {} with ≥ 3 strands, FTBE {mean} ± {std}, {} with a pair exchanged twice; results in {}",
            res.windows.len(),
            res.window,
            res.measured,
            res.windows_repeated,
            out.display()
        );
    }
    Ok(())
}

/// The trajectories of `input` and where they came from.
fn load(input: &Path, quiet: bool) -> Result<(Vec<Trajectory>, TracksSource), AnalyzeError> {
    if !input.exists() {
        return Err(AnalyzeError::Input(format!("{}: no such file or directory", input.display())));
    }
    if is_run(input) {
        let tracks = input.join(colony_format::layout::ANALYSIS_DIR).join("tracks.csv");
        if input.is_dir() && tracks.is_file() {
            let (trs, _) = read_tracks(&tracks)?;
            return Ok((trs, TracksSource::AnalysisTracks));
        }
        return Ok((relink(input, quiet)?, TracksSource::Relinked));
    }
    let (trs, form) = read_tracks(input)?;
    let source = match form {
        TrackTableForm::Plain => TracksSource::Table,
        TrackTableForm::AnalysisTracks => TracksSource::AnalysisTracks,
    };
    Ok((trs, source))
}

/// The +½ trajectories of a run found anew: fields → defects → tracks over every frame, with
/// the parameters of `colony analyze` (one frame's fields in memory at a time).
fn relink(path: &Path, quiet: bool) -> Result<Vec<Trajectory>, AnalyzeError> {
    let r = RunReader::open(path)?;
    let n = r.frame_count();
    let mut pipe = DefectPipeline::new(AnalysisParams::default().defect_params());
    let mut bar = Bar::new(quiet);
    for k in 0..n {
        bar.update("frames", k, n);
        let snap = r.snapshot(k)?;
        pipe.push(&snap).map_err(|e| {
            AnalyzeError::Input(format!("{} frame {k} (t = {}): fields: {e}", path.display(), snap.time))
        })?;
    }
    bar.update("frames", n, n);
    bar.finish();
    let res = pipe.finish();
    let times: Vec<f64> = res.frames.iter().map(|f| f.time).collect();
    Ok(res
        .tracks
        .iter()
        .filter(|t| t.charge > 0.0)
        .map(|t| Trajectory {
            id: t.id as u64,
            t: t.points.iter().map(|p| times[p.frame]).collect(),
            xy: t.points.iter().map(|p| [p.x, p.y]).collect(),
        })
        .collect())
}

/// A JSON number or null (None, NaN, ±inf).
fn num(v: Option<f64>) -> serde_json::Value {
    v.filter(|x| x.is_finite()).and_then(serde_json::Number::from_f64).map_or(serde_json::Value::Null, Into::into)
}

/// The result as JSON: parameters, summary over windows, and every window.
pub fn to_json(res: &BraidResult, source: &TracksSource, axis_degrees: f64) -> serde_json::Value {
    let windows: Vec<serde_json::Value> = res
        .windows
        .iter()
        .map(|w| {
            serde_json::json!({
                "window": w.index, "t_start": w.t_start, "t_end": w.t_end, "strands": w.strands,
                "generators": w.word.len(), "collisions": w.collisions,
                "max_pair_exchanges": w.max_pair_exchanges, "log_stretch": num(w.log_stretch), "ftbe": num(w.ftbe),
                "ids": w.ids, "word": w.word,
            })
        })
        .collect();
    serde_json::json!({
        "source": source,
        "trajectories": res.trajectories,
        "window": res.window,
        "axis_degrees": axis_degrees,
        "windows_total": res.windows.len(),
        "windows_measured": res.measured,
        "min_strands": crate::braid::MIN_STRANDS,
        "ftbe_mean": num(res.ftbe_mean),
        "ftbe_std": num(res.ftbe_std),
        "generators_total": res.generators_total,
        "log_stretch_mean": num(res.log_stretch_mean),
        "windows_repeated": res.windows_repeated,
        "windows": windows,
    })
}

/// braid.csv: one row per window ([`BRAID_CSV_HEADER`]); `ids` and `word` are space-separated,
/// log_stretch and ftbe empty for windows with fewer than 3 strands.
pub fn write_braid_csv(res: &BraidResult, w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "{BRAID_CSV_HEADER}")?;
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    let join = |v: Vec<String>| v.join(" ");
    for r in &res.windows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.index,
            r.t_start,
            r.t_end,
            r.strands,
            r.word.len(),
            r.collisions,
            r.max_pair_exchanges,
            opt(r.log_stretch),
            opt(r.ftbe),
            join(r.ids.iter().map(u64::to_string).collect()),
            join(r.word.iter().map(i32::to_string).collect()),
        )?;
    }
    Ok(())
}
