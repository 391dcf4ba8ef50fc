//! Parsers of the tables `colony analyze` writes (crates/analysis `outputs.rs`; columns in
//! docs/OUTPUT.md and docs/ANALYSIS.md) back into colony-analysis's own types, on colony-format's
//! CSV tokenizer. Every error names the file, the 1-based line and the column.
//!
//! The writer prints every number with Rust's `{}` (the shortest text that parses back to the
//! same f64) and `str::parse` is correctly rounded, so a table read here holds bit for bit
//! the values the analysis computed.

use colony_analysis::msd::MsdResult;
use colony_analysis::order::Curve;
use colony_analysis::phylo::TauSummary;
use colony_analysis::ring_heterozygosity::{HeterozygosityRing, LagHeterozygosity};
use colony_analysis::sectors::Ring;
use colony_analysis::tracking::DefectMotion;
use colony_format::csv::{self, Cell, TableError};
use std::path::Path;

/// Reads `path` in colony's CSV dialect and maps each data line's cells of `columns` (names
/// in lower case, in that order) through `row`. A table with a header and no rows is empty.
pub fn read_table<T>(
    path: &Path,
    columns: &[&str],
    mut row: impl FnMut(&[Cell]) -> Result<T, TableError>,
) -> Result<Vec<T>, TableError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TableError::Io { file: file.clone(), source })?;
    let mut recs = csv::records(&text);
    let header = csv::header(&file, recs.next())?;
    let idx = columns.iter().map(|c| header.require(&file, c)).collect::<Result<Vec<_>, _>>()?;
    let mut out = Vec::new();
    for (line, fields) in recs {
        header.check_fields(&file, line, fields.len())?;
        let cells: Vec<Cell> =
            columns.iter().zip(&idx).map(|(column, &i)| Cell { file: &file, line, column, value: fields[i] }).collect();
        out.push(row(&cells)?);
    }
    Ok(out)
}

fn count(c: &Cell) -> Result<usize, TableError> {
    let v = c.uint()?;
    usize::try_from(v).map_err(|_| c.range(format!("{v} is too large")))
}

/// Two columns that are both set or both empty (a vector such as `vx_track,vy_track`).
fn pair(a: &Cell, b: &Cell) -> Result<Option<[f64; 2]>, TableError> {
    match (a.real_or_empty()?, b.real_or_empty()?) {
        (Some(x), Some(y)) => Ok(Some([x, y])),
        (None, None) => Ok(None),
        (Some(_), None) => Err(b.range(format!("empty while `{}` is set (a vector has both components)", a.column))),
        (None, Some(_)) => Err(a.range(format!("empty while `{}` is set (a vector has both components)", b.column))),
    }
}

/// One row of `strain_front.csv` (`colony analyze strains RUN --spatial`, docs/ANALYSIS.md
/// "Strains at the front"), for one strain: the frame, the depth that defines the front, and
/// the strain's rods at the front.
#[derive(Clone, Debug, PartialEq)]
pub struct FrontRow {
    pub frame: usize,
    pub depth: f64,
    pub count: usize,
}

/// `strain_front.csv`'s rows for the strain `name` (its column `front_NAME`).
pub fn front_csv(path: &Path, name: &str) -> Result<Vec<FrontRow>, TableError> {
    let column = format!("front_{}", name.to_lowercase());
    read_table(path, &["frame", "depth", &column], |c| {
        Ok(FrontRow { frame: count(&c[0])?, depth: c[1].real()?, count: count(&c[2])? })
    })
}

/// `strain_sectors.csv`'s rings of its last frame, as the analysis's [`Ring`]s.
pub fn last_sectors_csv(path: &Path) -> Result<Vec<Ring>, TableError> {
    let rows = read_table(path, &["frame", "r", "points", "covered", "raw_changes", "changes", "sectors"], |c| {
        Ok((
            count(&c[0])?,
            Ring {
                r: c[1].real()?,
                points: count(&c[2])?,
                covered: c[3].real()?,
                raw_changes: count(&c[4])?,
                changes: count(&c[5])?,
                sectors: count(&c[6])?,
            },
        ))
    })?;
    let last = rows.iter().map(|r| r.0).max();
    Ok(rows.into_iter().filter(|r| Some(r.0) == last).map(|r| r.1).collect())
}

/// `strain_heterozygosity.csv`'s rings of its last frame (rows of one ring are consecutive, one
/// per lag), as the analysis's [`HeterozygosityRing`]s.
pub fn last_heterozygosity_csv(path: &Path) -> Result<Vec<HeterozygosityRing>, TableError> {
    let cols = ["frame", "r", "points", "covered", "h_mixed", "lag", "lag_points", "arc", "pairs", "h"];
    let rows = read_table(path, &cols, |c| {
        let ring = HeterozygosityRing {
            r: c[1].real()?,
            points: count(&c[2])?,
            covered: c[3].real()?,
            h_mixed: c[4].real_or_empty()?,
            lags: Vec::new(),
        };
        let lag = LagHeterozygosity {
            lag: c[5].real()?,
            lag_points: count(&c[6])?,
            arc: c[7].real()?,
            pairs: count(&c[8])?,
            h: c[9].real_or_empty()?,
        };
        Ok((count(&c[0])?, ring, lag))
    })?;
    let last = rows.iter().map(|r| r.0).max();
    let mut rings: Vec<HeterozygosityRing> = Vec::new();
    for (_, ring, lag) in rows.into_iter().filter(|r| Some(r.0) == last) {
        match rings.last_mut() {
            Some(g) if g.r == ring.r => g.lags.push(lag),
            _ => rings.push(HeterozygosityRing { lags: vec![lag], ..ring }),
        }
    }
    Ok(rings)
}

/// One row of `frames.csv`: the per-frame measures the across-run panels take at the last
/// analysed frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameRow {
    /// Index of the frame in the trajectory.
    pub frame: usize,
    pub time: f64,
    pub n_cells: usize,
    /// Global nematic order S.
    pub s: f64,
    pub correlation_length: Option<f64>,
    pub tau_mean: Option<f64>,
    pub tau_sd: Option<f64>,
    /// Heterozygosity: ensemble mean and standard deviation.
    pub h0: Option<f64>,
    pub h0_sd: Option<f64>,
    /// The colony's area from the fields' mask (l0²).
    pub mask_area: Option<f64>,
}

/// `frames.csv`.
pub fn frames_csv(path: &Path) -> Result<Vec<FrameRow>, TableError> {
    let cols =
        ["frame", "time", "n_cells", "s", "correlation_length", "tau_mean", "tau_sd", "h0", "h0_sd", "mask_area"];
    read_table(path, &cols, |c| {
        Ok(FrameRow {
            frame: count(&c[0])?,
            time: c[1].real()?,
            n_cells: count(&c[2])?,
            s: c[3].real()?,
            correlation_length: c[4].real_or_empty()?,
            tau_mean: c[5].real_or_empty()?,
            tau_sd: c[6].real_or_empty()?,
            h0: c[7].real_or_empty()?,
            h0_sd: c[8].real_or_empty()?,
            mask_area: c[9].real_or_empty()?,
        })
    })
}

/// `order.csv` (`r_lo,r_hi,r,pairs,g_N,…`): the g_N(r) curve of the last analysed frame.
/// The bins must be contiguous (each `r_lo` the previous `r_hi`).
pub fn order_csv(path: &Path) -> Result<Curve, TableError> {
    let rows = read_table(path, &["r_lo", "r_hi", "r", "pairs", "g_n"], |c| {
        let (lo, hi) = (c[0].real()?, c[1].real()?);
        if hi <= lo {
            return Err(c[1].range(format!("{hi} must exceed r_lo = {lo}")));
        }
        Ok((lo, hi, c[2].real()?, c[3].uint()?, c[4].real_or_empty()?, c[0].line))
    })?;
    let mut g = Curve { r: vec![], edges: vec![], value: vec![], pairs: vec![] };
    for (k, &(lo, hi, r, pairs, value, line)) in rows.iter().enumerate() {
        if k > 0 && lo != rows[k - 1].1 {
            let file = path.display().to_string();
            let cell = Cell { file: &file, line, column: "r_lo", value: "" };
            return Err(cell.range(format!("{lo} is not the previous bin's r_hi = {}", rows[k - 1].1)));
        }
        if k == 0 {
            g.edges.push(lo);
        }
        g.edges.push(hi);
        g.r.push(r);
        g.pairs.push(pairs);
        g.value.push(value);
    }
    Ok(g)
}

/// `tau_time.csv`: τ̄ of every analysed frame.
pub fn tau_time_csv(path: &Path) -> Result<Vec<TauSummary>, TableError> {
    let cols = ["time", "n_cells", "n_defined", "tau_mean", "tau_sd", "r_cut"];
    read_table(path, &cols, |c| {
        Ok(TauSummary {
            time: c[0].real()?,
            n_cells: count(&c[1])?,
            n_defined: count(&c[2])?,
            tau_mean: c[3].real_or_empty()?,
            tau_sd: c[4].real_or_empty()?,
            r_cut: c[5].real()?,
        })
    })
}

/// `tracks.csv`: one row per defect per frame of its track (`DefectMotion`), `frame` being
/// the trajectory index. Charges must be ±1/2 (the panels select rows by charge).
pub fn tracks_csv(path: &Path) -> Result<Vec<DefectMotion>, TableError> {
    let cols = [
        "track",
        "frame",
        "time",
        "charge",
        "x",
        "y",
        "heading_x",
        "heading_y",
        "radial_x",
        "radial_y",
        "vx_track",
        "vy_track",
        "vx_field",
        "vy_field",
        "heading_angle",
    ];
    read_table(path, &cols, |c| {
        let charge = c[3].real()?;
        if charge != 0.5 && charge != -0.5 {
            return Err(c[3].range(format!("{charge} is not a defect charge (0.5 or -0.5)")));
        }
        Ok(DefectMotion {
            track: count(&c[0])?,
            frame: count(&c[1])?,
            time: c[2].real()?,
            charge,
            x: c[4].real()?,
            y: c[5].real()?,
            heading: pair(&c[6], &c[7])?,
            radial: pair(&c[8], &c[9])?,
            v_track: pair(&c[10], &c[11])?,
            v_field: pair(&c[12], &c[13])?,
            heading_angle: c[14].real_or_empty()?,
        })
    })
}

/// `msd_plus.csv` / `msd_minus.csv` (`lag_frames,lag_time,msd,pairs`). The fit is not in the
/// table: `exponent` and `prefactor` are `None` (the panels refit the pooled curve).
pub fn msd_csv(path: &Path) -> Result<MsdResult, TableError> {
    let rows = read_table(path, &["lag_frames", "lag_time", "msd", "pairs"], |c| {
        Ok((count(&c[0])?, c[1].real()?, c[2].real()?, count(&c[3])?))
    })?;
    Ok(MsdResult {
        lag_frames: rows.iter().map(|r| r.0).collect(),
        lag_time: rows.iter().map(|r| r.1).collect(),
        msd: rows.iter().map(|r| r.2).collect(),
        pairs: rows.iter().map(|r| r.3).collect(),
        exponent: None,
        prefactor: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use colony_analysis::tracking::write_motion_csv;

    fn file(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn motion_rows_round_trip_through_the_analysis_writer_bit_for_bit() {
        let t = tempfile::tempdir().unwrap();
        let rows = vec![
            DefectMotion {
                track: 3,
                frame: 17,
                time: 0.1 + 0.2, // 0.30000000000000004: needs all 17 digits
                charge: 0.5,
                x: -1.0 / 3.0,
                y: 2.0f64.sqrt(),
                heading: Some([0.6, -0.8]),
                radial: Some([1.0, 0.0]),
                v_track: None,
                v_field: Some([1e-300, -7.5e12]),
                heading_angle: Some(-std::f64::consts::PI),
            },
            DefectMotion {
                track: 4,
                frame: 18,
                time: 5.0,
                charge: -0.5,
                x: 0.0,
                y: -0.0,
                heading: None,
                radial: None,
                v_track: Some([f64::MIN_POSITIVE, 1.0]),
                v_field: None,
                heading_angle: None,
            },
        ];
        let mut text = Vec::new();
        write_motion_csv(&mut text, &rows).unwrap();
        let p = file(t.path(), "tracks.csv", std::str::from_utf8(&text).unwrap());
        let back = tracks_csv(&p).unwrap();
        assert_eq!(back.len(), 2);
        for (a, b) in rows.iter().zip(&back) {
            assert_eq!(a, b);
            assert_eq!(a.time.to_bits(), b.time.to_bits());
            assert_eq!(a.y.to_bits(), b.y.to_bits());
        }
    }

    #[test]
    fn a_malformed_row_names_file_line_and_column() {
        let t = tempfile::tempdir().unwrap();
        let p = file(t.path(), "msd_plus.csv", "lag_frames,lag_time,msd,pairs\n1,0.05,0.1,3\n2,0.1,abc,4\n");
        let e = msd_csv(&p).unwrap_err().to_string();
        assert!(e.contains("msd_plus.csv") && e.contains("line 3") && e.contains("`msd`") && e.contains("abc"), "{e}");
        let p = file(t.path(), "tracks.csv", "track,frame\n0,1\n");
        let e = tracks_csv(&p).unwrap_err().to_string();
        assert!(e.contains("missing required column `time`"), "{e}");
        let p = file(t.path(), "order.csv", "r_lo,r_hi,r,pairs,g_N\n0,0.05,0.025,0,\n0.06,0.1,0.08,2,0.5\n");
        let e = order_csv(&p).unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("r_lo") && e.contains("previous bin"), "{e}");
    }

    #[test]
    fn a_vector_needs_both_components_and_a_charge_is_one_half() {
        let t = tempfile::tempdir().unwrap();
        let head = "track,frame,time,charge,x,y,heading_x,heading_y,radial_x,radial_y,vx_track,vy_track,vx_field,vy_field,heading_angle\n";
        let p = file(t.path(), "a.csv", &format!("{head}0,1,0.5,0.5,0,0,1,,,,,,,,\n"));
        let e = tracks_csv(&p).unwrap_err().to_string();
        assert!(e.contains("line 2, column `heading_y`") && e.contains("both components"), "{e}");
        let p = file(t.path(), "b.csv", &format!("{head}0,1,0.5,1,0,0,,,,,,,,,\n"));
        let e = tracks_csv(&p).unwrap_err().to_string();
        assert!(e.contains("column `charge`") && e.contains("not a defect charge"), "{e}");
    }

    #[test]
    fn order_bins_become_a_curve_with_edges() {
        let t = tempfile::tempdir().unwrap();
        let p = file(t.path(), "order.csv", "r_lo,r_hi,r,pairs,g_N,cos2\n0,0.5,0.25,0,,\n0.5,1,0.75,4,0.625,0.25\n");
        let g = order_csv(&p).unwrap();
        assert_eq!(g.edges, vec![0.0, 0.5, 1.0]);
        assert_eq!(g.r, vec![0.25, 0.75]);
        assert_eq!(g.value, vec![None, Some(0.625)]);
        assert_eq!(g.pairs, vec![0, 4]);
    }
}
