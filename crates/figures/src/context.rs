//! What the panels of one run are drawn from, computed once on first use: the chosen
//! frame's snapshot, fields and defects; the defect tracks of the whole run; τ_i; alleles.

use crate::error::FiguresError;
use crate::run_data::RunData;
use colony_analysis::alleles::{allele_draw, heterozygosity_ensemble, inherit, MixingParams};
use colony_analysis::defect_pipeline::{analyze_defects, DefectAnalysis, DefectAnalysisParams};
use colony_analysis::defects::{find_defects, Defect, DefectParams};
use colony_analysis::fields::{compute_fields, FieldParams, Fields};
use colony_analysis::order::{orientational_order, OrderParams, OrderResult};
use colony_analysis::phylo::{tau_map, Phylo, TauParams, TauResult, TauSummary};
use colony_analysis::Snapshot;
use std::cell::OnceCell;

/// At most this many frames enter defect tracking (evenly spaced; frames further apart
/// than the linking distance allows simply give shorter tracks).
pub const MAX_TRACK_FRAMES: usize = 400;
/// At most this many frames enter the τ̄(t) curve.
pub const MAX_TAU_FRAMES: usize = 40;

/// The parameters of the defect tracks of [`RunContext::tracks`] (the defaults of colony-analysis).
pub fn track_params() -> DefectAnalysisParams {
    DefectAnalysisParams::default()
}

/// One run and its lazily computed analysis.
pub struct RunContext {
    pub run: RunData,
    /// The frame that single-frame panels show (default: the last).
    pub frame: usize,
    snap: OnceCell<Snapshot>,
    fields: OnceCell<Fields>,
    defects: OnceCell<Vec<Defect>>,
    tracks: OnceCell<DefectAnalysis>,
    phylo: OnceCell<Phylo>,
    tau: OnceCell<TauResult>,
    tau_time: OnceCell<Vec<TauSummary>>,
    order: OnceCell<OrderResult>,
    h0: OnceCell<Option<(f64, f64)>>,
}

impl RunContext {
    pub fn new(run: RunData, frame: Option<usize>) -> Result<RunContext, FiguresError> {
        let frame = match frame {
            Some(k) if k >= run.frame_count() => {
                return Err(FiguresError::Usage(format!(
                    "--frame {k}: {} has frames 0..{}",
                    run.dir.display(),
                    run.frame_count() - 1
                )))
            }
            Some(k) => k,
            None => run.last(),
        };
        Ok(RunContext {
            run,
            frame,
            snap: OnceCell::new(),
            fields: OnceCell::new(),
            defects: OnceCell::new(),
            tracks: OnceCell::new(),
            phylo: OnceCell::new(),
            tau: OnceCell::new(),
            tau_time: OnceCell::new(),
            order: OnceCell::new(),
            h0: OnceCell::new(),
        })
    }

    /// The chosen frame.
    pub fn snap(&self) -> Result<&Snapshot, FiguresError> {
        get_or_try(&self.snap, || self.run.snapshot(self.frame))
    }
    pub fn fields(&self) -> Result<&Fields, FiguresError> {
        get_or_try(&self.fields, || {
            compute_fields(self.snap()?, &FieldParams::default())
                .map_err(|e| FiguresError::analysis(format!("fields of frame {}", self.frame), e))
        })
    }
    pub fn defects(&self) -> Result<&[Defect], FiguresError> {
        get_or_try(&self.defects, || Ok(find_defects(self.fields()?, &DefectParams::default()))).map(|v| v.as_slice())
    }
    /// Defects of every (sampled) frame, linked into tracks, with motion statistics.
    pub fn tracks(&self) -> Result<&DefectAnalysis, FiguresError> {
        get_or_try(&self.tracks, || {
            let idx = self.run.sampled_frames(MAX_TRACK_FRAMES);
            let mut snaps = Vec::with_capacity(idx.len());
            for &k in &idx {
                snaps.push(self.run.snapshot(k)?);
            }
            analyze_defects(snaps.iter(), &track_params()).map_err(|e| FiguresError::analysis("defect tracking", e))
        })
    }
    fn phylo(&self) -> Result<&Phylo, FiguresError> {
        get_or_try(&self.phylo, || Ok(Phylo::new(self.run.lineage()?)))
    }
    /// τ_i of the chosen frame.
    pub fn tau(&self) -> Result<&TauResult, FiguresError> {
        get_or_try(&self.tau, || {
            tau_map(self.snap()?, self.run.lineage()?, self.phylo()?, &TauParams::default())
                .map_err(|e| FiguresError::analysis("τ map", e))
        })
    }
    /// τ̄ at up to [`MAX_TAU_FRAMES`] frames.
    pub fn tau_time(&self) -> Result<&[TauSummary], FiguresError> {
        get_or_try(&self.tau_time, || {
            let (lin, ph) = (self.run.lineage()?, self.phylo()?);
            let mut out = Vec::new();
            for k in self.run.sampled_frames(MAX_TAU_FRAMES) {
                let s = self.run.snapshot(k)?;
                out.push(
                    tau_map(&s, lin, ph, &TauParams::default()).map_err(|e| FiguresError::analysis("τ̄(t)", e))?.summary,
                );
            }
            Ok(out)
        })
        .map(|v| v.as_slice())
    }
    /// g_N(r) of the chosen frame (r up to 5 l0).
    pub fn order(&self) -> Result<&OrderResult, FiguresError> {
        get_or_try(&self.order, || {
            orientational_order(self.snap()?, &OrderParams::default()).map_err(|e| FiguresError::analysis("g_N(r)", e))
        })
    }

    /// Alleles of the chosen frame's rods for assignment `k` of the seed's ensemble
    /// (coloured at the first frame with ≥ 100 cells, inherited through the lineage):
    /// 0 blue, 1 yellow, None for a rod not descended from a coloured cell (or when the
    /// run never reaches 100 cells before the chosen frame: then there is no assignment).
    pub fn alleles(&self, k: u64) -> Result<Vec<Option<u32>>, FiguresError> {
        let p = MixingParams::default();
        let lin = self.run.lineage()?;
        let at = self.run.frame_with_at_least(p.n_min);
        let snap = self.snap()?;
        if at > self.frame || self.run.counts[at] < p.n_min {
            return Ok(vec![None; snap.rods.len()]);
        }
        let founders = self.run.snapshot(at)?;
        let given: Vec<(usize, u32)> =
            founders.rods.iter().filter_map(|r| Some((lin.node(r.id?)?, allele_draw(p.seed, k, r.id?)))).collect();
        let lab = inherit(lin, &given);
        Ok(snap.rods.iter().map(|r| r.id.and_then(|id| lin.node(id)).and_then(|n| lab[n])).collect())
    }

    /// H0 mean and standard deviation over the seed's ensemble of 10 assignments at the
    /// chosen frame; None when the colony never reaches 100 cells.
    pub fn h0(&self) -> Result<Option<(f64, f64)>, FiguresError> {
        get_or_try(&self.h0, || {
            let p = MixingParams::default();
            let at = self.run.frame_with_at_least(p.n_min);
            if at > self.frame || self.run.counts[at] < p.n_min {
                return Ok(None);
            }
            let frames = if at == self.frame {
                vec![self.snap()?.clone()]
            } else {
                vec![self.run.snapshot(at)?, self.snap()?.clone()]
            };
            let res = heterozygosity_ensemble(&frames, self.run.lineage()?, &p)
                .map_err(|e| FiguresError::analysis("heterozygosity H0", e))?;
            let last = res.frames.last();
            Ok(last.and_then(|f| Some((f.h0_mean?, f.h0_sd.unwrap_or(0.0)))))
        })
        .copied()
    }
}

/// `OnceCell::get_or_try_init` is not stable yet.
fn get_or_try<T>(cell: &OnceCell<T>, f: impl FnOnce() -> Result<T, FiguresError>) -> Result<&T, FiguresError> {
    if let Some(v) = cell.get() {
        return Ok(v);
    }
    let v = f()?;
    Ok(cell.get_or_init(|| v))
}
