//! Fields → defects → tracks: the one orchestration of the defect measures over a run.
//!
//! [`DefectPipeline`] takes frames one at a time (computing each frame's continuum fields,
//! finding its defects and sampling the velocity field at their cores, so only one frame's
//! fields are in memory), then links the defects into trajectories and derives their motion,
//! its distributions and the per-charge MSD. `colony analyze` ([`crate::pipeline::analyze`])
//! feeds it while it measures the other per-frame quantities on the same fields;
//! [`analyze_defects`] runs it on a sequence of snapshots (colony-figures' defect panels).

use crate::defects::{find_defects, DefectParams};
use crate::fields::{compute_fields, FieldParams, Fields, FieldsError};
use crate::msd::{defect_msd, MsdParams, MsdResult};
use crate::snapshot::Snapshot;
use crate::tracking::{
    defect_motion, link_frames, motion_distributions, DefectMotion, DefectTrack, FrameDefects, LinkParams,
    MotionDistributions,
};

/// Histogram bins of the defect-motion distributions when the parameters say 0.
pub const DEFAULT_BINS: usize = 30;

/// Parameters of the whole defect pipeline ([`DefectPipeline`], [`analyze_defects`]).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct DefectAnalysisParams {
    pub fields: FieldParams,
    pub defects: DefectParams,
    pub link: LinkParams,
    pub msd: MsdParams,
    /// Histogram bins (0: [`DEFAULT_BINS`]).
    pub bins: usize,
}

impl DefectAnalysisParams {
    /// The number of histogram bins: `bins`, or [`DEFAULT_BINS`] when it is 0.
    pub fn histogram_bins(&self) -> usize {
        if self.bins == 0 {
            DEFAULT_BINS
        } else {
            self.bins
        }
    }
}

/// Everything measured on defects over a run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DefectAnalysis {
    pub frames: Vec<FrameDefects>,
    pub tracks: Vec<DefectTrack>,
    pub motion: Vec<DefectMotion>,
    pub plus: MotionDistributions,
    pub minus: MotionDistributions,
    pub msd_plus: MsdResult,
    pub msd_minus: MsdResult,
}

/// Fields → defects of each frame as it comes ([`DefectPipeline::push`]), then linking,
/// motion, distributions and per-charge MSD ([`DefectPipeline::finish`]).
#[derive(Clone, Debug)]
pub struct DefectPipeline {
    params: DefectAnalysisParams,
    frames: Vec<FrameDefects>,
}

impl DefectPipeline {
    pub fn new(params: DefectAnalysisParams) -> DefectPipeline {
        DefectPipeline { params, frames: Vec::new() }
    }

    /// The parameters it runs with.
    pub fn params(&self) -> &DefectAnalysisParams {
        &self.params
    }

    /// Computes the continuum fields of `snap` (the next frame; its time is `snap.time`),
    /// finds and records its defects with the velocity field at each core, and returns the
    /// fields for whatever else the caller measures on them.
    pub fn push(&mut self, snap: &Snapshot) -> Result<Fields, FieldsError> {
        let (d, f) = Self::measure(&self.params, snap)?;
        self.record(d);
        Ok(f)
    }

    /// What [`DefectPipeline::push`] computes for `snap` with `params`, without recording it:
    /// the frame's defects and its fields. Frames measured in parallel are then [`DefectPipeline::record`]ed
    /// in their order.
    pub fn measure(params: &DefectAnalysisParams, snap: &Snapshot) -> Result<(FrameDefects, Fields), FieldsError> {
        let f = compute_fields(snap, &params.fields)?;
        let d = find_defects(&f, &params.defects);
        Ok((FrameDefects::new(snap.time, snap.center_of_mass(), d, Some(&f)), f))
    }

    /// Records the defects of the next frame (as [`DefectPipeline::measure`] gave them).
    pub fn record(&mut self, defects: FrameDefects) {
        self.frames.push(defects);
    }

    /// The defects of the frames pushed so far.
    pub fn frames(&self) -> &[FrameDefects] {
        &self.frames
    }

    /// Links the defects of every pushed frame and measures their motion.
    pub fn finish(self) -> DefectAnalysis {
        let DefectPipeline { params, frames } = self;
        let tracks = link_frames(&frames, &params.link);
        let motion = defect_motion(&tracks, &frames);
        let bins = params.histogram_bins();
        let times: Vec<f64> = frames.iter().map(|f| f.time).collect();
        DefectAnalysis {
            plus: motion_distributions(&motion, 0.5, bins),
            minus: motion_distributions(&motion, -0.5, bins),
            msd_plus: defect_msd(&tracks, &times, 0.5, &params.msd),
            msd_minus: defect_msd(&tracks, &times, -0.5, &params.msd),
            frames,
            tracks,
            motion,
        }
    }
}

/// [`DefectPipeline`] over a sequence of frames (one frame's fields in memory at a time;
/// frame times from `Snapshot::time`).
pub fn analyze_defects<'a>(
    snaps: impl IntoIterator<Item = &'a Snapshot>,
    params: &DefectAnalysisParams,
) -> Result<DefectAnalysis, FieldsError> {
    let mut p = DefectPipeline::new(params.clone());
    for s in snaps {
        p.push(s)?;
    }
    Ok(p.finish())
}
