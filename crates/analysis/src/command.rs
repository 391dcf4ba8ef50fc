//! What `colony analyze` does, from plain options ([`AnalyzeCommand`]; the `colony` binary
//! parses its arguments into them).
//!
//! - `colony analyze INPUT [--out DIR] [--frames SEL]`: every measure, written as tables
//!   (see docs/ANALYSIS.md, "Outputs").
//! - `colony analyze {fields,defects,track,order,tau,mixing,ftle} INPUT [--json]`: one
//!   measure; `--json` prints it to stdout, otherwise its files go to `--out`.
//! - `colony analyze braid INPUT [--window T] [--axis DEG] [--json]`: the braid of the +½
//!   defect trajectories ([`crate::braid_command`]).
//! - `colony analyze strains RUN… [--json]`: strain counts, fractions and fates; over several
//!   runs or a sweep, fixation and extinction probabilities ([`crate::strains_command`]).
//!
//! INPUT is a `colony run` directory, a `.gsd` trajectory (lineage.csv beside it), or a
//! CSV rod table (`--diameter` unless it has a `diameter` column).

use crate::alleles::{heterozygosity_ensemble, mixing_from_alleles};
use crate::analyze_error::AnalyzeError;
use crate::braid_command::run_braid;
pub use crate::braid_command::BraidOptions;
use crate::defects::{find_defects, write_defects_csv, DefectList};
use crate::fields::{compute_fields, Fields};
pub use crate::input::default_out;
use crate::input::{load_input, Input};
use crate::outputs::write_outputs;
use crate::pipeline::{analyze, AnalysisParams, GridOutput};
pub use crate::progress::Bar;
use crate::strains_command::run_strains;
pub use crate::strains_command::StrainsOptions;
use crate::timings::Timings;
use crate::tracking::FrameDefects;
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `colony analyze` is asked to do.
#[derive(Clone, Debug)]
pub enum AnalyzeCommand {
    /// Every measure, written to `--out` (`colony analyze INPUT`).
    All(AnalyzeOptions),
    /// One measure (`colony analyze MEASURE INPUT`).
    Measure(Measure, MeasureOptions),
    /// The braid of the +½ defect trajectories (`colony analyze braid INPUT`; not part of
    /// `All`, whose outputs stay as they are).
    Braid(BraidOptions),
    /// Strain counts and fates of one run, or their statistics over runs
    /// (`colony analyze strains RUN…`; [`crate::strains_command`]).
    Strains(StrainsOptions),
}

/// `colony analyze INPUT`: everything.
#[derive(Clone, Debug)]
pub struct AnalyzeOptions {
    /// Run directory, .gsd trajectory or CSV rod table.
    pub input: PathBuf,
    pub common: CommonOptions,
    /// Which frames' continuum fields to write as .npy grids.
    pub grids: GridOutput,
    /// Also print summary.json to stdout.
    pub json: bool,
    /// Print the seconds spent in each stage on stderr ([`crate::timings`]).
    pub timings: bool,
}

/// Options shared by every form.
#[derive(Clone, Debug, PartialEq)]
pub struct CommonOptions {
    /// Output directory (None: [`default_out`] of the input).
    pub out: Option<PathBuf>,
    /// Frames to analyse (see [`crate::run_dir::select_frames`]). Default `all`.
    pub frames: String,
    /// Rod diameter d0 (length unit of the table); for tables without a `diameter` column.
    pub diameter: Option<f64>,
    /// Assignments in the two-allele ensemble. Default 10.
    pub ensemble: usize,
    /// Seed of the allele assignments. Default 1.
    pub seed: u64,
    /// FTLE window in frames (consecutive windows share a frame). Default 10.
    pub ftle_window: usize,
    /// No progress display on stderr.
    pub quiet: bool,
}

impl Default for CommonOptions {
    fn default() -> Self {
        CommonOptions {
            out: None,
            frames: "all".into(),
            diameter: None,
            ensemble: 10,
            seed: 1,
            ftle_window: 10,
            quiet: false,
        }
    }
}

/// One measure at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// Continuum fields (density, Q, velocity, S, director, vorticity, mask) as .npy grids.
    Fields,
    /// Topological defects (±1/2) with positions and +1/2 headings.
    Defects,
    /// Defect trajectories, their motion, distributions and MSD.
    Track,
    /// Orientational correlation g_N(r), ⟨cos 2Δθ⟩, S and the correlation length.
    Order,
    /// Phylogenetic distance τ_i and τ̄ (needs a lineage).
    Tau,
    /// Heterozygosity H0 = C_BY/A_B and its pair form (allele column, or ensemble via the lineage).
    Mixing,
    /// Finite-time Lyapunov exponents of the flow, raw and relative to the dilation.
    Ftle,
}

impl Measure {
    /// Every measure, in the order of `colony analyze --help`.
    pub const ALL: [Measure; 7] = [
        Measure::Fields,
        Measure::Defects,
        Measure::Track,
        Measure::Order,
        Measure::Tau,
        Measure::Mixing,
        Measure::Ftle,
    ];

    /// The sub-command's name.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Fields => "fields",
            Measure::Defects => "defects",
            Measure::Track => "track",
            Measure::Order => "order",
            Measure::Tau => "tau",
            Measure::Mixing => "mixing",
            Measure::Ftle => "ftle",
        }
    }
}

/// Options of a single measure.
#[derive(Clone, Debug)]
pub struct MeasureOptions {
    /// Run directory, .gsd trajectory or CSV rod table.
    pub input: PathBuf,
    pub common: CommonOptions,
    /// Print the result as JSON on stdout instead of writing files.
    pub json: bool,
}

/// Runs `colony analyze` (JSON goes to stdout).
pub fn run_analyze(cmd: &AnalyzeCommand) -> Result<(), AnalyzeError> {
    run_analyze_with(cmd, &mut std::io::stdout().lock())
}

/// [`run_analyze`] writing what would go to stdout into `stdout`. On an error, every file
/// and directory it had added under the output directory is removed again (no partial
/// outputs; see docs/OUTPUT.md, "What a bad input gets").
pub fn run_analyze_with(cmd: &AnalyzeCommand, stdout: &mut dyn Write) -> Result<(), AnalyzeError> {
    let (input, common) = match cmd {
        AnalyzeCommand::All(a) => (&a.input, &a.common),
        AnalyzeCommand::Measure(_, a) => (&a.input, &a.common),
        AnalyzeCommand::Braid(b) => return run_braid(b, stdout),
        AnalyzeCommand::Strains(s) => return run_strains(s, stdout),
    };
    let out = common.out.clone().unwrap_or_else(|| default_out(input));
    let guard = colony_format::fsutil::NewOutputs::watch(&out);
    match cmd {
        AnalyzeCommand::All(a) => run_all(a, stdout),
        AnalyzeCommand::Measure(m, a) => run_measure(*m, a, stdout),
        AnalyzeCommand::Braid(b) => run_braid(b, stdout),
        AnalyzeCommand::Strains(s) => run_strains(s, stdout),
    }?;
    guard.keep();
    Ok(())
}

/// Largest `--ensemble`: the assignments are held at once (one label per cell each), so
/// the limit bounds memory at ~80 kB per cell; checked before any input is read.
pub const MAX_ENSEMBLE: usize = 10_000;

fn params(c: &CommonOptions) -> Result<AnalysisParams, AnalyzeError> {
    let mut p = AnalysisParams::default();
    if c.ensemble == 0 || c.ensemble > MAX_ENSEMBLE {
        return Err(AnalyzeError::Input(format!("--ensemble {}: expected 1..={MAX_ENSEMBLE} assignments", c.ensemble)));
    }
    if c.ftle_window < 2 {
        return Err(AnalyzeError::Input("--ftle-window must be at least 2 frames".into()));
    }
    if let Some(d) = c.diameter {
        if !(d.is_finite() && d > 0.0) {
            return Err(AnalyzeError::Input(format!("--diameter {d} must be finite and > 0")));
        }
    }
    p.mixing.ensemble = c.ensemble;
    p.mixing.seed = c.seed;
    p.ftle.window = c.ftle_window;
    Ok(p)
}

fn run_all(a: &AnalyzeOptions, stdout: &mut dyn Write) -> Result<(), AnalyzeError> {
    let path = a.input.as_path();
    let p = params(&a.common)?;
    let started = Instant::now();
    let mut timings = Timings::default();
    let input = timings.time("read", || load_input(path, a.common.diameter, &a.common.frames, p.mixing.n_min))?;
    let out = a.common.out.clone().unwrap_or_else(|| default_out(path));
    let grids = out.join("grids");
    let mut bar = Bar::new(a.common.quiet);
    let res = analyze(&input, &p, Some((&grids, a.grids)), &mut |s, k, n| bar.update(s, k, n))?;
    bar.finish();
    timings.merge(&res.timings);
    timings.time("outputs", || write_outputs(&res, &out))?;
    if a.json {
        let text =
            serde_json::to_string_pretty(&Value::Object(crate::outputs::summary(&res))).expect("summary serialises");
        writeln!(stdout, "{text}").map_err(AnalyzeError::write("<stdout>"))?;
    }
    if !a.common.quiet {
        for n in &res.notes {
            eprintln!("note: {n}");
        }
        eprintln!(
            "analysed {} frames in {:.1} s; results in {}",
            input.frames.len(),
            started.elapsed().as_secs_f64(),
            out.display()
        );
    }
    if a.timings {
        eprint!("{}", timings.table(started.elapsed()));
    }
    Ok(())
}

/// One measure: compute, then print JSON or write files.
fn run_measure(m: Measure, a: &MeasureOptions, stdout: &mut dyn Write) -> Result<(), AnalyzeError> {
    let name = m.name();
    let mut p = params(&a.common)?;
    let input = load_input(&a.input, a.common.diameter, &a.common.frames, p.mixing.n_min)?;
    let out = a.common.out.clone().unwrap_or_else(|| default_out(&a.input));
    let mut bar = Bar::new(a.common.quiet);
    let value = match m {
        Measure::Fields => fields_cmd(&input, &p, (!a.json).then_some(out.as_path()), &mut bar)?,
        Measure::Defects => defects_cmd(&input, &p, (!a.json).then_some(out.as_path()), &mut bar)?,
        Measure::Order => order_cmd(&input, &p, (!a.json).then_some(out.as_path()))?,
        Measure::Tau => tau_cmd(&input, &p, (!a.json).then_some(out.as_path()))?,
        Measure::Mixing => mixing_cmd(&input, &p, (!a.json).then_some(out.as_path()))?,
        // track and ftle: the pipeline without the genetic measures
        Measure::Track | Measure::Ftle => {
            p.mixing.n_min = usize::MAX;
            let mut lean = input.clone();
            lean.lineage = None;
            lean.assignment = None;
            for f in &mut lean.frames {
                f.rods.iter_mut().for_each(|r| r.allele = None);
            }
            let grids = (!a.json && m == Measure::Ftle).then(|| out.join("grids"));
            let res = analyze(&lean, &p, grids.as_deref().map(|g| (g, GridOutput::Last)), &mut |s, k, n| {
                bar.update(s, k, n)
            })?;
            if m == Measure::Track {
                track_value(&res, (!a.json).then_some(out.as_path()))?
            } else {
                ftle_value(&res, (!a.json).then_some(out.as_path()))?
            }
        }
    };
    bar.finish();
    if a.json {
        let text = serde_json::to_string(&value).map_err(|e| AnalyzeError::Failure(e.to_string()))?;
        writeln!(stdout, "{text}").map_err(AnalyzeError::write("<stdout>"))?;
    } else if !a.common.quiet {
        eprintln!("{name}: results in {}", out.display());
    }
    Ok(())
}

/// One value per analysed frame: the value itself for a single frame, else
/// `{"frames": [{"frame": index, "time": t, …value's keys…}, …]}`.
fn per_frame(input: &Input, values: Vec<Value>) -> Value {
    if values.len() == 1 {
        return values.into_iter().next().expect("one value");
    }
    let frames = values
        .into_iter()
        .enumerate()
        .map(|(k, v)| {
            let mut o = serde_json::Map::new();
            o.insert("frame".into(), json!(input.indices[k]));
            o.insert("time".into(), json!(input.frames[k].time));
            match v {
                Value::Object(m) => o.extend(m),
                other => {
                    o.insert("value".into(), other);
                }
            }
            Value::Object(o)
        })
        .collect();
    json!({ "frames": Value::Array(frames) })
}

fn to_value<T: serde::Serialize>(v: &T) -> Value {
    serde_json::to_value(v).expect("results serialise")
}

fn make_dir(d: &Path) -> Result<(), AnalyzeError> {
    std::fs::create_dir_all(d).map_err(AnalyzeError::write(d))
}

fn frame_fields(input: &Input, p: &AnalysisParams, k: usize) -> Result<Fields, AnalyzeError> {
    compute_fields(&input.frames[k], &p.fields)
        .map_err(|e| AnalyzeError::Input(format!("{}: fields: {e}", input.frame_name(k))))
}

fn fields_cmd(input: &Input, p: &AnalysisParams, out: Option<&Path>, bar: &mut Bar) -> Result<Value, AnalyzeError> {
    let n = input.frames.len();
    let mut values = Vec::new();
    for k in 0..n {
        bar.update("frames", k, n);
        let f = frame_fields(input, p, k)?;
        if let Some(o) = out {
            let sub = o.join("grids").join(format!("frame_{}", input.indices[k]));
            make_dir(&sub)?;
            f.write_npy(&sub, "").map_err(|e| AnalyzeError::Failure(format!("{}: {e}", sub.display())))?;
        }
        let inside = |v: &[f64]| {
            let s: Vec<f64> = v.iter().zip(&f.mask).filter(|(x, m)| **m && x.is_finite()).map(|(x, _)| *x).collect();
            if s.is_empty() {
                Value::Null
            } else {
                json!(s.iter().sum::<f64>() / s.len() as f64)
            }
        };
        values.push(json!({
            "grid": {"origin": f.spec.origin, "spacing": f.spec.spacing, "shape": [f.spec.ny, f.spec.nx]},
            "sigma": f.sigma,
            "mask_area": f.mask_area(),
            "S_mean": inside(&f.s),
            "density_mean": inside(&f.density),
            "vorticity_mean": inside(&f.vorticity),
        }));
    }
    bar.update("frames", n, n);
    Ok(per_frame(input, values))
}

fn defects_cmd(input: &Input, p: &AnalysisParams, out: Option<&Path>, bar: &mut Bar) -> Result<Value, AnalyzeError> {
    let n = input.frames.len();
    let mut lists = Vec::new();
    for k in 0..n {
        bar.update("frames", k, n);
        lists.push(find_defects(&frame_fields(input, p, k)?, &p.defects));
    }
    bar.update("frames", n, n);
    if let Some(o) = out {
        make_dir(o)?;
        let path = o.join("defects.csv");
        let write = || -> std::io::Result<()> {
            let mut w = std::io::BufWriter::new(std::fs::File::create(&path)?);
            writeln!(w, "{}", crate::defects::DEFECT_CSV_HEADER)?;
            for (k, d) in lists.iter().enumerate() {
                write_defects_csv(&mut w, input.indices[k], input.frames[k].time, d, false)?;
            }
            w.flush()
        };
        write().map_err(AnalyzeError::write(&path))?;
    }
    Ok(per_frame(input, lists.into_iter().map(|defects| to_value(&DefectList { defects })).collect()))
}

fn order_cmd(input: &Input, p: &AnalysisParams, out: Option<&Path>) -> Result<Value, AnalyzeError> {
    let res = (0..input.frames.len())
        .map(|k| {
            crate::order::orientational_order(&input.frames[k], &p.order)
                .map_err(|e| AnalyzeError::Input(format!("{}: order: {e}", input.frame_name(k))))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(o) = out {
        make_dir(o)?;
        let path = o.join("order.csv");
        let f = std::fs::File::create(&path).map_err(AnalyzeError::write(&path))?;
        crate::order::write_order_csv(res.last().expect("frames"), std::io::BufWriter::new(f))
            .map_err(AnalyzeError::write(&path))?;
        let path = o.join("order_frames.csv");
        let mut text = String::from("frame,time,n,S,director,correlation_length\n");
        for (k, r) in res.iter().enumerate() {
            let xi = r.correlation_length.map(|v| v.to_string()).unwrap_or_default();
            text += &format!("{},{},{},{},{},{xi}\n", input.indices[k], input.frames[k].time, r.n, r.s, r.director);
        }
        std::fs::write(&path, text).map_err(AnalyzeError::write(&path))?;
    }
    Ok(per_frame(input, res.iter().map(to_value).collect()))
}

fn tau_cmd(input: &Input, p: &AnalysisParams, out: Option<&Path>) -> Result<Value, AnalyzeError> {
    let lin = input.lineage.as_ref().ok_or_else(|| {
        AnalyzeError::Input(format!(
            "{}: tau needs a lineage (lineage.csv beside the trajectory, or `id` and `parent` columns)",
            input.path.display()
        ))
    })?;
    let ph = crate::phylo::Phylo::new(lin);
    let res = (0..input.frames.len())
        .map(|k| {
            crate::phylo::tau_map(&input.frames[k], lin, &ph, &p.tau)
                .map_err(|e| AnalyzeError::Input(format!("{}: tau: {e}", input.frame_name(k))))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(o) = out {
        make_dir(o)?;
        let path = o.join("tau_cells.csv");
        let f = std::fs::File::create(&path).map_err(AnalyzeError::write(&path))?;
        crate::phylo::write_tau_cells_csv(res.last().expect("frames"), std::io::BufWriter::new(f))
            .map_err(AnalyzeError::write(&path))?;
        let path = o.join("tau_time.csv");
        let rows: Vec<_> = res.iter().map(|r| r.summary.clone()).collect();
        let f = std::fs::File::create(&path).map_err(AnalyzeError::write(&path))?;
        crate::phylo::write_tau_time_csv(&rows, std::io::BufWriter::new(f)).map_err(AnalyzeError::write(&path))?;
    }
    Ok(per_frame(input, res.iter().map(to_value).collect()))
}

fn mixing_cmd(input: &Input, p: &AnalysisParams, out: Option<&Path>) -> Result<Value, AnalyzeError> {
    let bad = |e: crate::alleles::MixingError| AnalyzeError::Input(format!("{}: mixing: {e}", input.path.display()));
    if input.has_alleles() {
        let res = input
            .frames
            .iter()
            .map(|f| mixing_from_alleles(f, &p.mixing))
            .collect::<Result<Vec<_>, _>>()
            .map_err(bad)?;
        if let Some(o) = out {
            make_dir(o)?;
            let path = o.join("mixing.csv");
            let mut text = Vec::new();
            let rows = input.frames.iter().zip(&res).map(|(f, m)| (f.time, f.rods.len(), m));
            crate::alleles::write_given_mixing_csv(rows, &mut text).expect("writing to memory");
            std::fs::write(&path, text).map_err(AnalyzeError::write(&path))?;
        }
        return Ok(per_frame(input, res.iter().map(to_value).collect()));
    }
    let lin = input.lineage.as_ref().ok_or_else(|| {
        AnalyzeError::Input(format!(
            "{}: mixing needs an `allele` column, or a lineage for random assignments",
            input.path.display()
        ))
    })?;
    let Some((a_index, a_snap)) = &input.assignment else {
        return Err(AnalyzeError::Input(format!(
            "{}: mixing: no frame has n_min = {} cells",
            input.path.display(),
            p.mixing.n_min
        )));
    };
    let mut list = vec![a_snap.clone()];
    list.extend((0..input.frames.len()).filter(|&k| input.indices[k] > *a_index).map(|k| input.frames[k].clone()));
    let mut res = heterozygosity_ensemble(&list, lin, &p.mixing).map_err(bad)?;
    if !input.indices.contains(a_index) {
        res.frames.remove(0);
    }
    res.assignment_frame = *a_index;
    if let Some(o) = out {
        make_dir(o)?;
        let path = o.join("mixing.csv");
        let f = std::fs::File::create(&path).map_err(AnalyzeError::write(&path))?;
        crate::alleles::write_mixing_csv(&res, std::io::BufWriter::new(f)).map_err(AnalyzeError::write(&path))?;
    }
    Ok(to_value(&res))
}

fn track_value(res: &crate::pipeline::Analysis, out: Option<&Path>) -> Result<Value, AnalyzeError> {
    if let Some(o) = out {
        write_outputs(res, o)?;
    }
    let frames: Vec<&FrameDefects> = res.defects.iter().collect();
    Ok(json!({
        "frames": frames.iter().enumerate().map(|(k, f)| json!({"frame": res.frames[k].index, "time": f.time, "defects": to_value(&f.defects)})).collect::<Vec<_>>(),
        "tracks": to_value(&res.tracks),
        "motion": to_value(&res.motion),
        "distributions": {"plus": to_value(&res.plus), "minus": to_value(&res.minus)},
        "msd_plus": to_value(&res.msd_plus),
        "msd_minus": to_value(&res.msd_minus),
    }))
}

fn ftle_value(res: &crate::pipeline::Analysis, out: Option<&Path>) -> Result<Value, AnalyzeError> {
    if res.ftle.is_empty() {
        let why: Vec<&str> = res.notes.iter().filter(|n| n.starts_with("ftle")).map(|n| n.as_str()).collect();
        return Err(AnalyzeError::Input(format!(
            "no FTLE computed ({}); it needs at least two frames with velocities",
            why.join("; ")
        )));
    }
    if let Some(o) = out {
        write_outputs(res, o)?;
    }
    let s = crate::outputs::summary(res);
    let windows: Vec<Value> = res
        .ftle
        .iter()
        .map(|(a, b, r)| {
            json!({"frame_first": a, "frame_last": b, "t0": r.params.t0, "duration": r.params.duration, "n": r.n,
                   "mean": r.mean, "median": r.median, "std": r.std, "max": r.max,
                   "dilation_rate": r.dilation_rate, "mean_relative": r.mean_relative})
        })
        .collect();
    Ok(
        json!({"windows": windows, "ftle_mean": s["ftle_mean"], "ftle_relative_mean": s["ftle_relative_mean"], "dilation_rate": s["dilation_rate"]}),
    )
}
