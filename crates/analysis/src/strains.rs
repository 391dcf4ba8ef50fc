//! Strain counts and fractions versus time, and each strain's fate in one run: the time it
//! fixes or goes extinct (docs/ANALYSIS.md, "Strains").
//!
//! The strain of a rod is the trajectory's `particles/typeid` ([`crate::Rod::strain`]), its
//! name the matching entry of `particles/types`. Fates are read off the analysed frames only:
//! a strain is *fixed* from the first analysed frame after which its fraction is 1 in every
//! analysed frame to the end, *extinct* from the first after which its count is 0 to the end.
//! A strain that still has fraction 1 (or count 0) only at the last frame counts as fixed
//! (extinct) at that frame's time: the run's end is all a trajectory can tell.

use crate::snapshot::Snapshot;
use serde::Serialize;
use std::io::Write;

/// Why the strains of a run cannot be counted. All of these are bad input.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StrainError {
    #[error("frame {frame}: rod {rod} has no strain although the run has a strain table")]
    Missing { frame: usize, rod: usize },
    #[error("frame {frame}: rod {rod} has strain {strain} but the table names only {names} strains")]
    OutOfTable { frame: usize, rod: usize, strain: u32, names: usize },
    #[error("no frame to count")]
    NoFrames,
}

/// The number of rods of each strain in one frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrainCounts {
    /// Index of the frame in the source.
    pub frame: usize,
    pub time: f64,
    pub n_cells: usize,
    /// Rods of strain k, k in table order.
    pub counts: Vec<usize>,
}

impl StrainCounts {
    /// count_k / n_cells; `None` for an empty frame, where a fraction means nothing.
    pub fn fraction(&self, k: usize) -> Option<f64> {
        (self.n_cells > 0).then(|| self.counts[k] as f64 / self.n_cells as f64)
    }
}

/// Counts of every analysed frame, with the strain names.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrainSeries {
    pub names: Vec<String>,
    pub frames: Vec<StrainCounts>,
}

/// One strain's fate in one run (times in the run's unit, l0/g).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrainFate {
    pub name: String,
    /// Time of the first analysed frame from which on the strain's fraction is 1.
    pub fixation_time: Option<f64>,
    /// Time of the first analysed frame from which on the strain's count is 0.
    pub extinction_time: Option<f64>,
    pub final_count: usize,
    /// `None` when the last frame is empty.
    pub final_fraction: Option<f64>,
}

/// The strain series of an analysed input: `Ok(None)` when it has no strain table (a run without
/// `[[strains]]`, a rod table); errors name the input.
pub fn strains_of_input(input: &crate::input::Input) -> Result<Option<StrainSeries>, crate::AnalyzeError> {
    let Some(names) = &input.strain_names else { return Ok(None) };
    count_strains(names, &input.indices, &input.frames)
        .map(Some)
        .map_err(|e| crate::AnalyzeError::Input(format!("{}: strains: {e}", input.path.display())))
}

/// `{"names": names, "fates": {NAME: fate, …}}` (see [`StrainSeries::fates_json`]).
pub fn fates_json(names: &[String], fates: &[StrainFate]) -> serde_json::Value {
    let by_name = fates.iter().map(|f| (f.name.clone(), serde_json::to_value(f).expect("fates serialise"))).collect();
    serde_json::json!({ "names": names, "fates": serde_json::Value::Object(by_name) })
}

/// Counts the strains of `frames` (with their source `indices`) against the table `names`.
pub fn count_strains(names: &[String], indices: &[usize], frames: &[Snapshot]) -> Result<StrainSeries, StrainError> {
    if frames.is_empty() {
        return Err(StrainError::NoFrames);
    }
    let mut out = Vec::with_capacity(frames.len());
    for (&frame, snap) in indices.iter().zip(frames) {
        let mut counts = vec![0usize; names.len()];
        for (rod, r) in snap.rods.iter().enumerate() {
            let strain = r.strain.ok_or(StrainError::Missing { frame, rod })?;
            let slot = counts.get_mut(strain as usize).ok_or(StrainError::OutOfTable {
                frame,
                rod,
                strain,
                names: names.len(),
            })?;
            *slot += 1;
        }
        out.push(StrainCounts { frame, time: snap.time, n_cells: snap.rods.len(), counts });
    }
    Ok(StrainSeries { names: names.to_vec(), frames: out })
}

impl StrainSeries {
    /// Each strain's fixation and extinction time and its final count and fraction.
    pub fn fates(&self) -> Vec<StrainFate> {
        let last = self.frames.last().expect("a series has frames");
        (0..self.names.len())
            .map(|k| StrainFate {
                name: self.names[k].clone(),
                fixation_time: self.holds_from(|f| f.n_cells > 0 && f.counts[k] == f.n_cells),
                extinction_time: self.holds_from(|f| f.counts[k] == 0),
                final_count: last.counts[k],
                final_fraction: last.fraction(k),
            })
            .collect()
    }

    /// The time of the first frame of the unbroken run of frames, ending at the last, in which
    /// `holds` is true; `None` when it is false at the last frame.
    fn holds_from(&self, holds: impl Fn(&StrainCounts) -> bool) -> Option<f64> {
        let unbroken = self.frames.iter().rev().take_while(|f| holds(f)).count();
        (unbroken > 0).then(|| self.frames[self.frames.len() - unbroken].time)
    }

    /// `strains.csv`: frame, time, n_cells, then `count_NAME,fraction_NAME` per strain in table
    /// order (fraction empty for an empty frame).
    pub fn write_csv(&self, w: &mut dyn Write) -> std::io::Result<()> {
        write!(w, "frame,time,n_cells")?;
        for n in &self.names {
            write!(w, ",count_{n},fraction_{n}")?;
        }
        writeln!(w)?;
        for f in &self.frames {
            write!(w, "{},{},{}", f.frame, f.time, f.n_cells)?;
            for k in 0..self.names.len() {
                let frac = f.fraction(k).map(|v| v.to_string()).unwrap_or_default();
                write!(w, ",{},{frac}", f.counts[k])?;
            }
            writeln!(w)?;
        }
        Ok(())
    }

    /// The fates as JSON: `{"names": […], "fates": {NAME: {name, fixation_time, …}, …}}`, the
    /// `strains` key of summary.json. Keyed by name, not listed, so that the sweep aggregator,
    /// which flattens objects and skips arrays, gets columns `strains.fates.NAME.final_fraction`, …;
    /// `names` keeps the table's order.
    pub fn fates_json(&self) -> serde_json::Value {
        fates_json(&self.names, &self.fates())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::snapshot::Rod;

    /// A frame at time t whose rods have the strains `strains`.
    fn frame(t: f64, strains: &[u32]) -> Snapshot {
        let rods = strains
            .iter()
            .map(|&s| {
                let mut r = Rod::new(0.0, 0.0, 0.0, 1.0);
                r.strain = Some(s);
                r
            })
            .collect();
        Snapshot::new(rods, 0.1, t)
    }

    fn names() -> Vec<String> {
        vec!["A".into(), "B".into(), "C".into()]
    }

    #[test]
    fn counts_and_fractions_per_frame() {
        let s = count_strains(&names(), &[3, 7], &[frame(0.5, &[0, 1, 1, 0, 1]), frame(0.9, &[2])]).unwrap();
        assert_eq!(s.frames[0].counts, vec![2, 3, 0]);
        assert_eq!((s.frames[0].frame, s.frames[0].time, s.frames[0].n_cells), (3, 0.5, 5));
        assert_eq!(s.frames[0].fraction(1), Some(0.6));
        assert_eq!(s.frames[1].counts, vec![0, 0, 1]);
        let mut csv = Vec::new();
        s.write_csv(&mut csv).unwrap();
        assert_eq!(
            String::from_utf8(csv).unwrap(),
            "frame,time,n_cells,count_A,fraction_A,count_B,fraction_B,count_C,fraction_C\n\
             3,0.5,5,2,0.4,3,0.6,0,0\n7,0.9,1,0,0,0,0,1,1\n"
        );
    }

    #[test]
    fn fixation_and_extinction_hold_from_their_time_to_the_end() {
        // A is fixed early but loses it (no fixation); B takes over at t = 3 after a dip at t = 2;
        // C appears and vanishes (extinct from t = 2; its count 0 at t = 0 is not extinction)
        let frames = [
            frame(0.0, &[0, 0]),
            frame(1.0, &[0, 1, 2]),
            frame(2.0, &[0, 1, 1]),
            frame(3.0, &[1, 1, 1]),
            frame(4.0, &[1, 1, 1, 1]),
        ];
        let s = count_strains(&names(), &[0, 1, 2, 3, 4], &frames).unwrap();
        let f = s.fates();
        assert_eq!((f[0].fixation_time, f[0].extinction_time), (None, Some(3.0)));
        assert_eq!((f[1].fixation_time, f[1].extinction_time), (Some(3.0), None));
        assert_eq!((f[2].fixation_time, f[2].extinction_time), (None, Some(2.0)));
        assert_eq!((f[1].final_count, f[1].final_fraction), (4, Some(1.0)));
        assert_eq!((f[0].final_count, f[0].final_fraction), (0, Some(0.0)));
    }

    #[test]
    fn an_empty_last_frame_fixes_nothing_and_extinguishes_everything() {
        let s = count_strains(&names(), &[0, 1], &[frame(0.0, &[0]), frame(1.0, &[])]).unwrap();
        // A is gone from t = 1; B and C never were there
        for (f, gone) in s.fates().iter().zip([1.0, 0.0, 0.0]) {
            assert_eq!((f.fixation_time, f.extinction_time, f.final_fraction), (None, Some(gone), None));
        }
    }

    #[test]
    fn a_rod_without_or_outside_the_table_is_an_error() {
        let mut bad = frame(0.0, &[0, 1]);
        bad.rods[1].strain = None;
        assert_eq!(count_strains(&names(), &[4], &[bad]), Err(StrainError::Missing { frame: 4, rod: 1 }));
        let err = count_strains(&names(), &[0], &[frame(0.0, &[3])]).unwrap_err();
        assert_eq!(err, StrainError::OutOfTable { frame: 0, rod: 0, strain: 3, names: 3 });
        assert_eq!(count_strains(&names(), &[], &[]), Err(StrainError::NoFrames));
    }
}
