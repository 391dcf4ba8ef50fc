//! Where one run's panels come from: its trajectory ([`RunContext`], everything computed from
//! the frames and the lineage) or only its analysis tables ([`RunTables`], as a study commits
//! them). The across-run panels (g_N(r), τ̄(t), τ̄ and H0 versus aspect ratio, the pooled
//! defect statistics) ask a [`RunSource`] and get the same numbers from either; the per-run
//! maps need the trajectory ([`RunSource::trajectory`]).

use crate::context::RunContext;
use crate::error::FiguresError;
use crate::run_data::RunData;
use crate::table_parse;
use crate::tables::{has_tables, RunTables};
use colony_analysis::fields::{compute_fields, FieldParams};
use colony_analysis::msd::MsdResult;
use colony_analysis::order::Curve;
use colony_analysis::phylo::TauSummary;
use colony_analysis::ring_heterozygosity::{heterozygosity_versus_radius, HeterozygosityParams, HeterozygosityRing};
use colony_analysis::sectors::{sectors_versus_radius, Ring, SectorParams};
use colony_analysis::segregation::centre_and_radius;
use colony_analysis::strain_front::{strain_front, FrontParams};
use colony_analysis::tracking::DefectMotion;
use colony_format::{RunDir, RunJson};
use std::borrow::Cow;
use std::path::Path;

/// One run, read from its trajectory or from its analysis tables.
pub enum RunSource {
    Trajectory(Box<RunContext>),
    Tables(Box<RunTables>),
}

/// A run's single mutant ([`RunSource::mutant`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mutant {
    pub growth_factor: f64,
    pub fraction: f64,
    pub cells: usize,
}

/// The defect data Fig. 4 pools over runs: motion rows and per-charge MSD curves.
pub struct DefectData<'a> {
    pub motion: &'a [DefectMotion],
    pub msd_plus: &'a MsdResult,
    pub msd_minus: &'a MsdResult,
}

impl RunSource {
    /// Opens `dir` from its trajectory when it has one (`frame`: the single-frame panels'
    /// frame), else from its analysis tables (which hold the last analysed frame only).
    pub fn open(dir: &Path, frame: Option<usize>) -> Result<RunSource, FiguresError> {
        if RunDir::new(dir).is_run() || !has_tables(dir) {
            return Ok(RunSource::Trajectory(Box::new(RunContext::new(RunData::open(dir)?, frame)?)));
        }
        if let Some(k) = frame {
            return Err(FiguresError::Usage(format!(
                "--frame {k}: {} has no {} (only the analysis tables, which hold its last analysed frame)",
                dir.display(),
                colony_format::layout::TRAJECTORY
            )));
        }
        Ok(RunSource::Tables(Box::new(RunTables::open(dir)?)))
    }

    pub fn dir(&self) -> &Path {
        match self {
            RunSource::Trajectory(c) => &c.run.dir,
            RunSource::Tables(t) => &t.dir,
        }
    }
    /// Aspect ratio l0/d0.
    pub fn aspect_ratio(&self) -> f64 {
        match self {
            RunSource::Trajectory(c) => c.run.aspect_ratio(),
            RunSource::Tables(t) => t.aspect_ratio(),
        }
    }
    pub fn run_json(&self) -> Option<&RunJson> {
        match self {
            RunSource::Trajectory(c) => c.run.run_json.as_ref(),
            RunSource::Tables(t) => t.run_json.as_ref(),
        }
    }
    /// A parameter from run.json's `params`.
    pub fn param(&self, key: &str) -> Option<&serde_json::Value> {
        self.run_json()?.param(key)
    }
    /// (time, number of cells) of the frame the run's numbers stand for: the chosen frame of
    /// a trajectory, the last analysed frame of the tables.
    pub fn time_and_cells(&self) -> (f64, usize) {
        match self {
            RunSource::Trajectory(c) => (c.run.times[c.frame], c.run.counts[c.frame]),
            RunSource::Tables(t) => (t.last().time, t.last().n_cells),
        }
    }

    /// The trajectory-backed run, or why a panel that needs per-cell data is skipped.
    pub fn trajectory(&self) -> Result<&RunContext, FiguresError> {
        match self {
            RunSource::Trajectory(c) => Ok(c),
            RunSource::Tables(t) => Err(FiguresError::Unavailable(format!(
                "{} has no {} (only the tables of `colony analyze`); this panel needs per-cell data",
                t.dir.display(),
                colony_format::layout::TRAJECTORY
            ))),
        }
    }

    /// g_N(r) of the chosen frame (order.csv: the last analysed frame).
    pub fn g_n(&self) -> Result<&Curve, FiguresError> {
        match self {
            RunSource::Trajectory(c) => Ok(&c.order()?.g_n),
            RunSource::Tables(t) => Ok(&t.order),
        }
    }
    /// τ̄ at up to [`crate::context::MAX_TAU_FRAMES`] evenly spaced frames.
    pub fn tau_time(&self) -> Result<Cow<'_, [TauSummary]>, FiguresError> {
        match self {
            RunSource::Trajectory(c) => Ok(Cow::Borrowed(c.tau_time()?)),
            RunSource::Tables(t) => Ok(Cow::Owned(t.tau_time_sampled()?)),
        }
    }
    /// (τ̄, s.d. of τ_i) of the chosen frame (frames.csv: `tau_mean`, `tau_sd` of the last row,
    /// which summary.json copies as `tau_bar`, `tau_sd`).
    pub fn tau_bar(&self) -> Result<(Option<f64>, Option<f64>), FiguresError> {
        match self {
            RunSource::Trajectory(c) => c.tau().map(|t| (t.summary.tau_mean, t.summary.tau_sd)),
            RunSource::Tables(t) => Ok((t.last().tau_mean, t.last().tau_sd)),
        }
    }
    /// H0 mean and s.d. over the allele ensemble at the chosen frame (frames.csv: `H0`, `H0_sd`
    /// of the last row, summary.json's `H0_mean`, `H0_sd`); None below 100 cells.
    pub fn h0(&self) -> Result<Option<(f64, f64)>, FiguresError> {
        match self {
            RunSource::Trajectory(c) => c.h0(),
            RunSource::Tables(t) => Ok(t.last().h0.map(|m| (m, t.last().h0_sd.unwrap_or(0.0)))),
        }
    }

    /// The single mutant of a run with `[assign_strains] mode = "mutant"` at the chosen frame
    /// (the tables: summary.json's `strains.fates`, which is the last frame): its strain's
    /// growth factor f, its fraction of the cells, and the number of cells. None for a run
    /// without a mutant.
    pub fn mutant(&self) -> Result<Option<Mutant>, FiguresError> {
        let Some((k, strain, _)) = self.mutant_strain()? else { return Ok(None) };
        let bad = |what: &str| self.bad_run_json(what);
        let growth_factor = strain.get("growth_factor").and_then(|g| g.as_f64()).unwrap_or(1.0);
        let (fraction, cells) = match self {
            RunSource::Trajectory(c) => {
                let s = c.snap()?;
                let m = s.rods.iter().filter(|r| r.strain == Some(k as u32)).count();
                (m as f64 / s.rods.len().max(1) as f64, s.rods.len())
            }
            RunSource::Tables(t) => {
                let name = strain.get("name").and_then(|n| n.as_str()).ok_or_else(|| bad("strains[].name"))?;
                let f = t.summary.get("strains").and_then(|s| s.get("fates")).and_then(|f| f.get(name));
                let fraction = f.and_then(|f| f.get("final_fraction")).and_then(|v| v.as_f64()).ok_or_else(|| {
                    FiguresError::Unavailable(format!("{}: summary.json has no strains.fates.{name}", t.dir.display()))
                })?;
                (fraction, t.last().n_cells)
            }
        };
        Ok(Some(Mutant { growth_factor, fraction, cells }))
    }

    fn bad_run_json(&self, what: &str) -> FiguresError {
        FiguresError::Unavailable(format!("{}: run.json's {what} is not as colony writes it", self.dir().display()))
    }

    /// The single mutant's strain index, its row of run.json's strain table and the table's
    /// length; None for a run without `[assign_strains] mode = "mutant"`.
    fn mutant_strain(&self) -> Result<Option<(usize, &serde_json::Value, usize)>, FiguresError> {
        let (Some(assign), Some(strains)) = (self.param("assign_strains"), self.param("strains")) else {
            return Ok(None);
        };
        if assign.get("mode").and_then(|m| m.as_str()) != Some("mutant") {
            return Ok(None);
        }
        let k =
            assign.get("mutant").and_then(|m| m.as_u64()).ok_or_else(|| self.bad_run_json("assign_strains.mutant"))?
                as usize;
        let table = strains.as_array().ok_or_else(|| self.bad_run_json("strains"))?;
        let strain = table.get(k).ok_or_else(|| self.bad_run_json("strains"))?;
        Ok(Some((k, strain, table.len())))
    }

    /// The rings of the sectors versus radius at the chosen frame (docs/ANALYSIS.md "Sectors
    /// versus radius", its defaults): measured on the trajectory, or the last frame's rows of the
    /// tables' `strain_sectors.csv` (of `colony analyze strains RUN --spatial`).
    pub fn sector_rings(&self) -> Result<Vec<Ring>, FiguresError> {
        match self {
            RunSource::Trajectory(c) => {
                let strains = self.param("strains").and_then(|s| s.as_array()).map_or(0, |s| s.len());
                let s = c.snap()?;
                let (centre, _) = centre_and_radius(s);
                sectors_versus_radius(s, strains, centre, &SectorParams::default())
                    .map_err(|e| FiguresError::Unavailable(format!("{}: sectors: {e}", c.run.dir.display())))
            }
            RunSource::Tables(t) => {
                let path = RunDir::new(&t.dir).analysis().join("strain_sectors.csv");
                if !path.is_file() {
                    return Err(FiguresError::Unavailable(format!(
                        "{} has no analysis/strain_sectors.csv (`colony analyze strains RUN --spatial` writes it)",
                        t.dir.display()
                    )));
                }
                Ok(table_parse::last_sectors_csv(&path)?)
            }
        }
    }

    /// The heterozygosity on rings at the chosen frame (docs/ANALYSIS.md, "Heterozygosity on
    /// rings"): measured on the trajectory at the default lags, or read from the last frame of
    /// the tables' `strain_heterozygosity.csv`.
    pub fn heterozygosity_rings(&self) -> Result<Vec<HeterozygosityRing>, FiguresError> {
        match self {
            RunSource::Trajectory(c) => {
                let strains = self.param("strains").and_then(|s| s.as_array()).map_or(0, |s| s.len());
                let s = c.snap()?;
                let (centre, _) = centre_and_radius(s);
                heterozygosity_versus_radius(s, strains, centre, &HeterozygosityParams::default())
                    .map_err(|e| FiguresError::Unavailable(format!("{}: heterozygosity: {e}", c.run.dir.display())))
            }
            RunSource::Tables(t) => {
                let path = RunDir::new(&t.dir).analysis().join("strain_heterozygosity.csv");
                if !path.is_file() {
                    return Err(FiguresError::Unavailable(format!(
                        "{} has no analysis/strain_heterozygosity.csv (`colony analyze strains RUN --spatial` writes it)",
                        t.dir.display()
                    )));
                }
                Ok(table_parse::last_heterozygosity_csv(&path)?)
            }
        }
    }

    /// The colony's radius when its strains were assigned, R0 = √(A/π) with A the fields' mask area
    /// at the first frame of at least `[assign_strains] at_cells` rods (frames.csv: the first such
    /// row's `mask_area`). None for a run whose strains are not assigned at a cell count.
    pub fn assignment_radius(&self) -> Result<Option<f64>, FiguresError> {
        let Some(at) = self.param("assign_strains").and_then(|a| a.get("at_cells")).and_then(|n| n.as_u64()) else {
            return Ok(None);
        };
        let area = match self {
            RunSource::Trajectory(c) => {
                let k = c.run.frame_with_at_least(at as usize);
                if c.run.counts[k] < at as usize {
                    // no frame reached the assignment: nothing to measure
                    None
                } else {
                    let snap = c.run.snapshot(k)?;
                    let fields = compute_fields(&snap, &FieldParams::default())
                        .map_err(|e| FiguresError::analysis(format!("fields of frame {k}"), e))?;
                    Some(fields.mask_area())
                }
            }
            RunSource::Tables(t) => t.frames.iter().find(|f| f.n_cells >= at as usize).and_then(|f| f.mask_area),
        };
        Ok(area.map(|a| (a / std::f64::consts::PI).sqrt()))
    }

    /// The single mutant's rods at the colony's front at the chosen frame and the depth that
    /// defines the front (docs/ANALYSIS.md, "Strains at the front"): measured on the trajectory
    /// at the default depth, or read from the last row of the tables' `strain_front.csv` (which
    /// `colony analyze strains RUN --spatial` writes). None for a run without a mutant.
    pub fn mutant_at_front(&self) -> Result<Option<(usize, f64)>, FiguresError> {
        let Some((k, strain, strains)) = self.mutant_strain()? else { return Ok(None) };
        match self {
            RunSource::Trajectory(c) => {
                let p = FrontParams::default();
                let f = strain_front(c.snap()?, strains, &p).map_err(|e| {
                    FiguresError::Unavailable(format!("{}: strains at the front: {e}", c.run.dir.display()))
                })?;
                Ok(Some((f.counts[k], p.depth)))
            }
            RunSource::Tables(t) => {
                let name =
                    strain.get("name").and_then(|n| n.as_str()).ok_or_else(|| self.bad_run_json("strains[].name"))?;
                let path = RunDir::new(&t.dir).analysis().join("strain_front.csv");
                if !path.is_file() {
                    return Err(FiguresError::Unavailable(format!(
                        "{} has no analysis/strain_front.csv (`colony analyze strains RUN --spatial` writes it)",
                        t.dir.display()
                    )));
                }
                let rows = table_parse::front_csv(&path, name)?;
                let last = rows.iter().max_by_key(|r| r.frame).ok_or_else(|| FiguresError::Input {
                    path: path.display().to_string(),
                    message: "no rows".into(),
                })?;
                Ok(Some((last.count, last.depth)))
            }
        }
    }

    /// Whether the run can give defect statistics (a trajectory always can; tables when
    /// they include tracks.csv).
    pub fn has_defects(&self) -> bool {
        match self {
            RunSource::Trajectory(_) => true,
            RunSource::Tables(t) => t.defects.is_some(),
        }
    }
    /// Motion rows and MSD curves of the run's defect tracks.
    pub fn defects(&self) -> Result<DefectData<'_>, FiguresError> {
        match self {
            RunSource::Trajectory(c) => {
                let a = c.tracks()?;
                Ok(DefectData { motion: &a.motion, msd_plus: &a.msd_plus, msd_minus: &a.msd_minus })
            }
            RunSource::Tables(t) => {
                let d = t.defects.as_ref().ok_or_else(|| {
                    FiguresError::Unavailable(format!("{} has no {}", t.dir.display(), crate::tables::TRACKS_CSV))
                })?;
                Ok(DefectData { motion: &d.motion, msd_plus: &d.msd_plus, msd_minus: &d.msd_minus })
            }
        }
    }
}
