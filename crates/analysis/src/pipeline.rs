//! Everything `colony analyze DIR` measures, with defaults, on one [`Input`].
//!
//! Per frame: continuum fields → defects (with the velocity field at each core),
//! orientational order, τ_i (when there is a lineage); frames are measured in parallel,
//! [`CHUNK`] at a time, so only that many frames' fields are in memory, besides the
//! velocity and mask of the current FTLE window. Over the frames, in frame order: defect
//! linking, motion and its distributions, per-charge MSD; FTLE over consecutive windows of
//! frames. The heterozygosity H0 (an ensemble of random two-allele assignments through the
//! lineage, or the table's own `allele` column) runs beside the frames when there is more
//! than one thread. Every result is combined in frame order, so it does not depend on the
//! number of threads.
//! Writing the results is [`crate::outputs`].

use crate::alleles::{heterozygosity_ensemble, mixing_from_alleles, Mixing, MixingError, MixingParams, MixingResult};
use crate::analyze_error::AnalyzeError;
use crate::defect_pipeline::{DefectAnalysis, DefectAnalysisParams, DefectPipeline};
use crate::defects::DefectParams;
use crate::fields::{FieldParams, Fields};
use crate::ftle::{ftle_of_frames, rod_area, FtleResult};
use crate::grid::GridSpec;
use crate::input::Input;
use crate::msd::{MsdParams, MsdResult};
use crate::order::{orientational_order, OrderParams, OrderResult};
use crate::phylo::{tau_map, Phylo, TauParams, TauResult};
use crate::strains::{strains_of_input, StrainSeries};
use crate::timings::Timings;
use crate::tracking::{DefectMotion, DefectTrack, FrameDefects, LinkParams, MotionDistributions};
use rayon::prelude::*;
use std::path::Path;

/// Which frames get their fields written as `.npy` grids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GridOutput {
    None,
    /// The last analysed frame (and the last FTLE window).
    Last,
    /// Every analysed frame and FTLE window.
    All,
}

/// FTLE over windows of frames.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FtleOptions {
    /// Frames per window; consecutive windows share their boundary frame
    /// (frames 0..w−1, w−1..2w−2, …); frames after the last full window are left out,
    /// unless there is no full window (then all frames, if at least 2, form one).
    /// Default 10 (T = 9 frame intervals, 0.45 at the default interval 0.05).
    pub window: usize,
    /// Tracers on every `seed_stride`-th grid point of the window's first mask. Default 2.
    pub seed_stride: usize,
    /// RK4 steps per frame interval (step = interval / steps). Default 8.
    pub steps_per_frame: usize,
}

impl Default for FtleOptions {
    fn default() -> Self {
        FtleOptions { window: 10, seed_stride: 2, steps_per_frame: 8 }
    }
}

/// Parameters of every measure (each module's defaults).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct AnalysisParams {
    pub fields: FieldParams,
    pub defects: DefectParams,
    pub link: LinkParams,
    pub msd: MsdParams,
    /// Histogram bins of the defect-motion distributions (0: [`crate::defect_pipeline::DEFAULT_BINS`]).
    pub bins: usize,
    pub order: OrderParams,
    pub tau: TauParams,
    pub mixing: MixingParams,
    pub ftle: FtleOptions,
}

impl AnalysisParams {
    /// The parameters of the defect measures (fields, defects, linking, MSD, bins).
    pub fn defect_params(&self) -> DefectAnalysisParams {
        DefectAnalysisParams {
            fields: self.fields.clone(),
            defects: self.defects.clone(),
            link: self.link.clone(),
            msd: self.msd.clone(),
            bins: self.bins,
        }
    }
}

/// What one frame gave.
#[derive(Clone, Debug)]
pub struct FrameResult {
    /// Index of the frame in the source.
    pub index: usize,
    pub time: f64,
    pub n_cells: usize,
    pub grid: GridSpec,
    /// Colony area from the field mask and from the rods (see `ftle`).
    pub mask_area: f64,
    pub rod_area: f64,
    /// Mean of the scalar order field S over the mask.
    pub s_field_mean: f64,
    pub order: OrderResult,
    pub tau: Option<TauResult>,
}

/// Heterozygosity: from random assignments through the lineage, or given by the table.
#[derive(Clone, Debug)]
pub enum MixingOutcome {
    /// The seed's ensemble; `frames` of the result are the analysed frames at or after the
    /// assignment frame.
    Ensemble(MixingResult),
    /// `allele` column of a table: one result per analysed frame, (frame position, result).
    Given(Vec<(usize, Mixing)>),
}

/// Everything measured.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub params: AnalysisParams,
    pub frames: Vec<FrameResult>,
    pub defects: Vec<FrameDefects>,
    pub tracks: Vec<DefectTrack>,
    pub motion: Vec<DefectMotion>,
    pub plus: MotionDistributions,
    pub minus: MotionDistributions,
    pub msd_plus: MsdResult,
    pub msd_minus: MsdResult,
    pub mixing: Option<MixingOutcome>,
    /// One per FTLE window, with the source indices of its first and last frame.
    pub ftle: Vec<(usize, usize, FtleResult)>,
    /// Measures left out and why (no lineage, no velocities, too few cells, …).
    pub notes: Vec<String>,
    /// Seconds per stage (`colony analyze --timings`).
    pub timings: Timings,
    /// Strain counts per frame, for a run with a strain table (`strains.csv`).
    pub strains: Option<StrainSeries>,
}

/// Progress callback: (what, done, total).
pub type Progress<'a> = &'a mut dyn FnMut(&str, usize, usize);

/// Computes everything on `input`. When `grids` is `Some((dir, which))`, the fields of the
/// chosen frames are written there as `frame_<index>/<name>.npy` (+ JSON sidecar) while
/// they are in memory, and FTLE grids as `ftle_<first>_<last>/{ftle,ftle_relative}.npy`.
pub fn analyze(
    input: &Input,
    params: &AnalysisParams,
    grids: Option<(&Path, GridOutput)>,
    progress: Progress,
) -> Result<Analysis, AnalyzeError> {
    let n = input.frames.len();
    if n == 0 {
        return Err(AnalyzeError::Input(format!("{}: no frames to analyse", input.path.display())));
    }
    // counted first: a strain table that does not fit the frames is bad input, found before the work
    let strains = strains_of_input(input)?;
    let mut notes = Vec::new();
    let mut timings = Timings::default();
    let phylo = match &input.lineage {
        Some(lin) if input.frames.iter().all(|f| f.rods.iter().all(|r| r.id.is_some())) => Some((lin, Phylo::new(lin))),
        Some(_) => {
            notes.push("tau: some rods have no cell id".to_string());
            None
        }
        None => {
            notes.push("tau: no lineage (lineage.csv or id/parent columns)".to_string());
            None
        }
    };
    let moving = input.has_velocity();
    if !moving {
        notes.push("ftle: the input has no velocities".to_string());
    }
    let window = params.ftle.window.max(2);
    let mut win: Vec<(f64, Fields)> = Vec::new();
    let mut win_first = 0usize;
    let mut ftle = Vec::new();
    let mut frames = Vec::with_capacity(n);
    let defect_params = params.defect_params();
    let mut defect_pipeline = DefectPipeline::new(defect_params.clone());
    let grid_dir = |k: usize| {
        grids.filter(|(_, w)| *w == GridOutput::All || (*w == GridOutput::Last && k + 1 == n)).map(|(d, _)| d)
    };
    let ctx = |k: usize, what: &str, e: &dyn std::fmt::Display| {
        AnalyzeError::Input(format!("{}: {what}: {e}", input.frame_name(k)))
    };
    // Everything of frame k that needs no other frame: fields, defects and the velocity at
    // their cores, the grids, order, τ. Errors in the order one frame after the other meets them.
    let measure = |k: usize| -> Result<Measured, AnalyzeError> {
        let snap = &input.frames[k];
        let mut times = Timings::default();
        let (defects, f) = times
            .time("fields+defects", || DefectPipeline::measure(&defect_params, snap))
            .map_err(|e| ctx(k, "fields", &e))?;
        if let Some(dir) = grid_dir(k) {
            let sub = dir.join(format!("frame_{}", input.indices[k]));
            times.time("grids", || {
                std::fs::create_dir_all(&sub).map_err(AnalyzeError::write(&sub))?;
                f.write_npy(&sub, "").map_err(|e| AnalyzeError::Failure(format!("{}: {e}", sub.display())))
            })?;
        }
        let order =
            times.time("order", || orientational_order(snap, &params.order)).map_err(|e| ctx(k, "order", &e))?;
        let tau = match &phylo {
            Some((lin, ph)) => {
                Some(times.time("tau", || tau_map(snap, lin, ph, &params.tau)).map_err(|e| ctx(k, "tau", &e))?)
            }
            None => None,
        };
        let in_mask: Vec<f64> =
            f.s.iter().zip(&f.mask).filter(|(s, m)| **m && s.is_finite()).map(|(s, _)| *s).collect();
        let result = FrameResult {
            index: input.indices[k],
            time: snap.time,
            n_cells: snap.rods.len(),
            grid: f.spec,
            mask_area: f.mask_area(),
            rod_area: rod_area(snap),
            s_field_mean: if in_mask.is_empty() {
                f64::NAN
            } else {
                in_mask.iter().sum::<f64>() / in_mask.len() as f64
            },
            order,
            tau,
        };
        Ok(Measured { defects, result, flow: moving.then(|| slim(f)), times })
    };
    // The H0 ensemble needs no fields: with more than one thread it runs beside the frames
    // (its own frames in parallel); with one, after them (so that each stage's time is its own).
    let mut mixing_out = None;
    let run_mixing = || {
        let mut t = Timings::default();
        let mut mixing_notes = Vec::new();
        let m = t.time("mixing", || mixing(input, params, &mut mixing_notes));
        (m, mixing_notes, t)
    };
    let beside = rayon::current_num_threads() > 1;
    rayon::in_place_scope(|scope| -> Result<(), AnalyzeError> {
        if beside {
            scope.spawn(|_| mixing_out = Some(run_mixing()));
        }
        // Frames in parallel, CHUNK at a time (bounding the fields in memory), then used in order.
        for chunk in (0..n).collect::<Vec<_>>().chunks(CHUNK) {
            progress("frames", chunk[0], n);
            let measured: Vec<Result<Measured, AnalyzeError>> = chunk.par_iter().map(|&k| measure(k)).collect();
            for (&k, m) in chunk.iter().zip(measured) {
                let Measured { defects, result, flow, times } = m?;
                timings.merge(&times);
                defect_pipeline.record(defects);
                let snap_time = result.time;
                frames.push(result);
                let Some(f) = flow else { continue };
                if win.is_empty() {
                    win_first = input.indices[k];
                }
                win.push((snap_time, f));
                // A shorter last window only when there is no full one: short T makes noisy FTLEs.
                if win.len() == window || (k + 1 == n && win.len() >= 2 && ftle.is_empty()) {
                    let refs: Vec<(f64, &Fields)> = win.iter().map(|(t, f)| (*t, f)).collect();
                    let dt = (refs[1..].iter().zip(&refs).map(|(b, a)| b.0 - a.0).fold(f64::INFINITY, f64::min))
                        / params.ftle.steps_per_frame.max(1) as f64;
                    let r = timings
                        .time("ftle", || ftle_of_frames(&refs, params.ftle.seed_stride, dt))
                        .map_err(|e| ctx(k, "ftle", &e))?;
                    let last = input.indices[k];
                    if let Some(dir) =
                        grid_dir(k).or_else(|| grids.filter(|(_, w)| *w == GridOutput::All).map(|(d, _)| d))
                    {
                        let sub = dir.join(format!("ftle_{win_first}_{last}"));
                        timings.time("grids", || {
                            std::fs::create_dir_all(&sub).map_err(AnalyzeError::write(&sub))?;
                            for (name, g) in [("ftle", r.grid()), ("ftle_relative", r.relative_grid())] {
                                g.write_npy(&sub.join(format!("{name}.npy")), name)
                                    .map_err(|e| AnalyzeError::Failure(format!("{}: {e}", sub.display())))?;
                            }
                            Ok::<(), AnalyzeError>(())
                        })?;
                    }
                    ftle.push((win_first, last, r));
                    let keep = win.pop().expect("window has frames");
                    win.clear();
                    win_first = last;
                    win.push(keep);
                }
            }
        }
        progress("frames", n, n);
        progress("mixing", 0, 1);
        Ok(())
    })?;
    if moving && ftle.is_empty() {
        notes.push("ftle: needs at least two frames".to_string());
    }
    let DefectAnalysis { frames: defects, tracks, motion, plus, minus, msd_plus, msd_minus } =
        timings.time("tracking+msd", || defect_pipeline.finish());
    let (mixing, mixing_notes, mixing_time) = mixing_out.unwrap_or_else(run_mixing);
    notes.extend(mixing_notes);
    timings.merge(&mixing_time);
    let mixing = mixing?;
    progress("mixing", 1, 1);
    Ok(Analysis {
        strains,
        params: params.clone(),
        plus,
        minus,
        msd_plus,
        msd_minus,
        frames,
        defects,
        tracks,
        motion,
        mixing,
        ftle,
        notes,
        timings,
    })
}

/// Frames measured at once (in parallel) before they are used in order.
const CHUNK: usize = 8;

/// What [`analyze`] measures on one frame on its own.
struct Measured {
    defects: FrameDefects,
    result: FrameResult,
    /// The fields FTLE needs ([`slim`]), when the input moves.
    flow: Option<Fields>,
    times: Timings,
}

/// Only what `ftle_of_frames` reads (velocity, mask, grid), so a window of frames costs
/// ~17 bytes per grid point instead of ~110.
fn slim(f: Fields) -> Fields {
    Fields {
        density: Vec::new(),
        qxx_raw: Vec::new(),
        qxy_raw: Vec::new(),
        vx_raw: Vec::new(),
        vy_raw: Vec::new(),
        qxx: Vec::new(),
        qxy: Vec::new(),
        s: Vec::new(),
        angle: Vec::new(),
        vorticity: Vec::new(),
        ..f
    }
}

/// H0 from the table's alleles, else the seed's ensemble through the lineage; `None`
/// (with a note) when neither is possible.
fn mixing(
    input: &Input,
    params: &AnalysisParams,
    notes: &mut Vec<String>,
) -> Result<Option<MixingOutcome>, AnalyzeError> {
    let bad = |e: MixingError| AnalyzeError::Input(format!("{}: mixing: {e}", input.path.display()));
    if input.has_alleles() {
        // Frames in parallel; the first error in frame order.
        let given = input
            .frames
            .par_iter()
            .enumerate()
            .map(|(k, f)| mixing_from_alleles(f, &params.mixing).map(|m| (k, m)))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Result<Vec<_>, _>>()
            .map_err(bad)?;
        return Ok(Some(MixingOutcome::Given(given)));
    }
    let Some(lin) = &input.lineage else {
        notes.push("mixing: no lineage and no allele column".to_string());
        return Ok(None);
    };
    let Some((a_index, a_snap)) = &input.assignment else {
        let largest = input.frames.iter().map(|f| f.rods.len()).max().unwrap_or(0);
        notes.push(format!("mixing: no frame has n_min = {} cells (largest analysed: {largest})", params.mixing.n_min));
        return Ok(None);
    };
    // The assignment frame, then the analysed frames after it.
    let later: Vec<usize> = (0..input.frames.len()).filter(|&k| input.indices[k] > *a_index).collect();
    let selected_assignment = input.indices.contains(a_index);
    if later.is_empty() && !selected_assignment {
        notes.push("mixing: every analysed frame precedes the allele assignment frame".to_string());
        return Ok(None);
    }
    let mut list = vec![a_snap.clone()];
    list.extend(later.iter().map(|&k| input.frames[k].clone()));
    let mut res = heterozygosity_ensemble(&list, lin, &params.mixing).map_err(bad)?;
    if !selected_assignment {
        res.frames.remove(0);
    }
    Ok(Some(MixingOutcome::Ensemble(res)))
}
