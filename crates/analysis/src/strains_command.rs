//! `colony analyze strains RUN…`: strain counts, fractions and fates of one run, or the fates'
//! statistics over several runs or a sweep (docs/ANALYSIS.md, "Strains").
//!
//! One run (a run directory or a `.gsd` trajectory) gives `strains.csv` (counts and fractions
//! per frame) and `strains.json` (the same with each strain's fixation and extinction time).
//! Several runs, or a sweep root, give `strains_ensemble.csv` and `strains_ensemble.json`.
//! `--json` prints the JSON instead of writing files.

use crate::analyze_error::AnalyzeError;
use crate::input::default_out;
use crate::phylo::Phylo;
use crate::run_dir::{read_lineage_beside, select_frames, RunReader};
use crate::snapshot::Snapshot;
use crate::strain_ensemble::{ensemble_statistics, write_ensemble_csv, EnsembleStrain};
use crate::strain_space::{
    strain_space, write_clones_csv, write_front_csv, write_heterozygosity_csv, write_pairs_csv, write_radial_csv,
    write_sectors_csv, write_space_csv, StrainSpaceFrame, StrainSpaceParams,
};
use crate::strains::{count_strains, fates_json, StrainSeries};
use colony_format::fsutil::{write_atomic_bytes, NewOutputs};
use colony_format::layout::{discover_runs, DiscoverError, RunDir};
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What `colony analyze strains` is asked to do.
#[derive(Clone, Debug, PartialEq)]
pub struct StrainsOptions {
    /// One run (directory or .gsd), several run directories, or sweep roots.
    pub inputs: Vec<PathBuf>,
    /// Output directory (None: RUN/analysis, or ROOT/analysis for one sweep root).
    pub out: Option<PathBuf>,
    /// Frames to count (`--frames` syntax, [`select_frames`]); fates are read off these.
    pub frames: String,
    /// Print the result as JSON on stdout instead of writing files.
    pub json: bool,
    /// Also the spatial measures (one run only).
    pub spatial: bool,
    /// The spatial measures' parameters (defaults, but the front's depth from `--front-depth`).
    pub space: StrainSpaceParams,
    pub quiet: bool,
}

/// True when `path` is one run: a `.gsd` file or a directory holding a trajectory.
fn is_one_run(path: &Path) -> bool {
    (path.is_file() && path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gsd"))) || RunDir::new(path).is_run()
}

/// The strain counts of the frames `frames` of the run at `path`; a run without a strain table
/// is bad input, named.
pub fn read_strains(path: &Path, frames: &str) -> Result<StrainSeries, AnalyzeError> {
    let (names, indices, snaps) = read_strain_frames(path, frames)?;
    count_strains(&names, &indices, &snaps)
        .map_err(|e| AnalyzeError::Input(format!("{}: strains: {e}", path.display())))
}

/// A run's strain names, the indices of the selected frames, and those frames.
type StrainFrames = (Vec<String>, Vec<usize>, Vec<Snapshot>);

/// Files to write: name and bytes.
type Files = Vec<(&'static str, Vec<u8>)>;

/// The strain names, frame indices and frames `frames` of the run at `path`.
fn read_strain_frames(path: &Path, frames: &str) -> Result<StrainFrames, AnalyzeError> {
    let r = RunReader::open(path)?;
    let indices = select_frames(frames, r.frame_count())?;
    let mut snaps = Vec::with_capacity(indices.len());
    let mut names = None;
    for &k in &indices {
        let (snap, n) = r.snapshot_and_strain_names(k)?;
        if names.is_none() {
            names = Some(n.ok_or_else(|| {
                AnalyzeError::Input(format!(
                    "{}: the run has no strain table (its particles/types is the single type `rod`); \
                     strains are counted in runs of `colony run` with [[strains]]",
                    path.display()
                ))
            })?);
        }
        snaps.push(snap);
    }
    Ok((names.expect("select_frames gives at least one frame"), indices, snaps))
}

/// The spatial measures of the frames `frames` of the run at `path` (τ when a lineage.csv lies
/// beside the trajectory), with the strain names.
pub fn read_strain_space(
    path: &Path,
    frames: &str,
    p: &StrainSpaceParams,
) -> Result<(Vec<String>, Vec<StrainSpaceFrame>), AnalyzeError> {
    let (names, indices, snaps) = read_strain_frames(path, frames)?;
    let lin = read_lineage_beside(RunReader::open(path)?.path())?;
    let ph = lin.as_ref().map(Phylo::new);
    let lineage = lin.as_ref().zip(ph.as_ref());
    let out = indices
        .iter()
        .zip(&snaps)
        .map(|(&k, s)| strain_space(s, k, names.len(), lineage, p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| AnalyzeError::Input(format!("{}: strains in space: {e}", path.display())))?;
    Ok((names, out))
}

/// The seven tables and the JSON of [`read_strain_space`]'s result, as (file name, bytes).
fn spatial_files(
    names: &[String],
    frames: &[StrainSpaceFrame],
    p: &StrainSpaceParams,
) -> Result<(Value, Files), AnalyzeError> {
    type Writer = fn(&[String], &[StrainSpaceFrame], &mut dyn Write) -> std::io::Result<()>;
    let tables: [(&'static str, Writer); 6] = [
        ("strain_space.csv", write_space_csv),
        ("strain_pairs.csv", write_pairs_csv),
        ("strain_radial.csv", write_radial_csv),
        ("strain_sectors.csv", |_, f, w| write_sectors_csv(f, w)),
        ("strain_heterozygosity.csv", |_, f, w| write_heterozygosity_csv(f, w)),
        ("strain_clones.csv", write_clones_csv),
    ];
    let mut files = Vec::new();
    for (name, write) in tables {
        let mut bytes = Vec::new();
        write(names, frames, &mut bytes).map_err(AnalyzeError::write(name))?;
        files.push((name, bytes));
    }
    let mut bytes = Vec::new();
    write_front_csv(names, frames, p.front.depth, &mut bytes).map_err(AnalyzeError::write("strain_front.csv"))?;
    files.push(("strain_front.csv", bytes));
    let v = json!({"names": names, "params": p, "frames": frames});
    files.push(("strain_space.json", pretty(&v)));
    Ok((v, files))
}

/// The JSON of one run: names, fates by name (as in summary.json), per frame counts and
/// fractions by name.
pub fn series_json(run: &Path, s: &StrainSeries) -> Value {
    let frames: Vec<Value> = s
        .frames
        .iter()
        .map(|f| {
            let by_name = |v: &dyn Fn(usize) -> Value| -> Value {
                Value::Object(s.names.iter().enumerate().map(|(k, n)| (n.clone(), v(k))).collect())
            };
            json!({"frame": f.frame, "time": f.time, "n_cells": f.n_cells,
                   "counts": by_name(&|k| json!(f.counts[k])), "fractions": by_name(&|k| json!(f.fraction(k)))})
        })
        .collect();
    let mut v = s.fates_json();
    v["run"] = json!(run.display().to_string());
    v["frames"] = Value::Array(frames);
    v
}

/// Runs `colony analyze strains`, printing JSON into `stdout` when asked. On an error nothing
/// it added under the output directory stays.
pub fn run_strains(o: &StrainsOptions, stdout: &mut dyn Write) -> Result<(), AnalyzeError> {
    let first = o.inputs.first().ok_or_else(|| AnalyzeError::Input("no RUN given".into()))?;
    for p in &o.inputs {
        if !p.exists() {
            return Err(AnalyzeError::Input(format!("{}: no such file or directory", p.display())));
        }
    }
    let one_run = o.inputs.len() == 1 && is_one_run(first);
    if o.spatial && !one_run {
        return Err(AnalyzeError::Input(
            "--spatial measures one run at a time (give one run directory or .gsd)".into(),
        ));
    }
    let (value, files) = if one_run {
        let s = read_strains(first, &o.frames)?;
        let mut v = series_json(first, &s);
        let mut csv = Vec::new();
        s.write_csv(&mut csv).map_err(AnalyzeError::write("strains.csv"))?;
        let mut files = vec![("strains.csv", csv), ("strains.json", pretty(&v))];
        if o.spatial {
            let (names, frames) = read_strain_space(first, &o.frames, &o.space)?;
            let (sv, sf) = spatial_files(&names, &frames, &o.space)?;
            v["spatial"] = sv;
            files.extend(sf);
        }
        (v, files)
    } else {
        let runs = discover_runs(&o.inputs).map_err(|e| match e {
            DiscoverError::NotADirectory(p) => AnalyzeError::Input(format!(
                "{}: not a run (neither a run directory, a .gsd trajectory nor a sweep root)",
                p.display()
            )),
            e => AnalyzeError::Input(e.to_string()),
        })?;
        let (v, rows) = ensemble(&runs, &o.frames)?;
        let mut csv = Vec::new();
        write_ensemble_csv(&rows, &mut csv).map_err(AnalyzeError::write("strains_ensemble.csv"))?;
        (v.clone(), vec![("strains_ensemble.csv", csv), ("strains_ensemble.json", pretty(&v))])
    };
    if o.json {
        let text = serde_json::to_string(&value).map_err(|e| AnalyzeError::Failure(e.to_string()))?;
        return writeln!(stdout, "{text}").map_err(AnalyzeError::write("<stdout>"));
    }
    let out = match (&o.out, o.inputs.len()) {
        (Some(d), _) => d.clone(),
        (None, 1) => default_out(first),
        (None, _) => return Err(AnalyzeError::Input("several RUNs: name the output directory with --out".into())),
    };
    let guard = NewOutputs::watch(&out);
    std::fs::create_dir_all(&out).map_err(AnalyzeError::write(&out))?;
    for (name, bytes) in files {
        let path = out.join(name);
        // replaced whole, as braid.csv is: a reader never sees half a table
        write_atomic_bytes(&path, &bytes).map_err(AnalyzeError::write(&path))?;
    }
    guard.keep();
    if !o.quiet {
        eprintln!("strains: results in {}", out.display());
    }
    Ok(())
}

fn pretty(v: &Value) -> Vec<u8> {
    let mut text = serde_json::to_string_pretty(v).expect("JSON values serialise");
    text.push('\n');
    text.into_bytes()
}

/// The ensemble JSON: the runs, the strain names, per strain the statistics, per run the fates.
/// Every run must have the same strain table (names in the same order).
fn ensemble(runs: &[PathBuf], frames: &str) -> Result<(Value, Vec<EnsembleStrain>), AnalyzeError> {
    let mut names: Option<(PathBuf, Vec<String>)> = None;
    let mut fates = Vec::with_capacity(runs.len());
    for run in runs {
        let s = read_strains(run, frames)?;
        match &names {
            None => names = Some((run.clone(), s.names.clone())),
            Some((first, n)) if *n != s.names => {
                return Err(AnalyzeError::Input(format!(
                    "{}: strains {:?} differ from {}'s {n:?}; an ensemble needs one strain table",
                    run.display(),
                    s.names,
                    first.display()
                )))
            }
            Some(_) => {}
        }
        fates.push(s.fates());
    }
    let (_, names) = names.expect("discover_runs gives at least one run");
    let per_run: Vec<Value> = runs
        .iter()
        .zip(&fates)
        .map(|(r, f)| json!({"run": r.display().to_string(), "fates": fates_json(&names, f)["fates"]}))
        .collect();
    let rows = ensemble_statistics(&fates);
    let v = json!({"runs": runs.len(), "names": names, "confidence": 0.95, "strains": rows, "per_run": per_run});
    Ok((v, rows))
}
