//! Trajectories from a table (the CSV dialect of colony_format::csv), in either of two forms:
//!
//! - a plain trajectory table, columns `t`, `id`, `x`, `y` (any order, others ignored), so that
//!   anyone's tracks can be measured;
//! - the `tracks.csv` of `colony analyze` (columns `track`, `time`, `x`, `y`, and `charge`, of
//!   which only the +½ rows are kept).
//!
//! The form is told by the header: `track`/`time` without `t`/`id` is a tracks.csv. `id` (or
//! `track`) is a non-negative integer, `t`, `x`, `y` finite numbers; the rows of one id must
//! come in strictly increasing time (rows of different ids may interleave), so that a repeated
//! or misordered observation is reported instead of guessed. Every error names the file, the
//! line and the column.

use super::trajectory::Trajectory;
use colony_format::csv::{header, records, Cell, TableError};
use std::collections::BTreeMap;

/// Which form a table had.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackTableForm {
    /// Columns t, id, x, y.
    Plain,
    /// The tracks.csv of `colony analyze` (+½ rows).
    AnalysisTracks,
}

/// Reads `path` ([`parse_tracks`]).
pub fn read_tracks(path: &std::path::Path) -> Result<(Vec<Trajectory>, TrackTableForm), TableError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TableError::Io { file: file.clone(), source })?;
    parse_tracks(&text, &file)
}

/// Parses a trajectory table (see the module docs); `file` names it in errors. Trajectories come
/// sorted by id.
pub fn parse_tracks(text: &str, file: &str) -> Result<(Vec<Trajectory>, TrackTableForm), TableError> {
    let mut recs = records(text);
    let head = header(file, recs.next())?;
    let analysis = (head.find("track").is_some() || head.find("time").is_some())
        && head.find("t").is_none()
        && head.find("id").is_none();
    let (form, id_col, t_col) =
        if analysis { (TrackTableForm::AnalysisTracks, "track", "time") } else { (TrackTableForm::Plain, "id", "t") };
    let (ct, cid) = (head.require(file, t_col)?, head.require(file, id_col)?);
    let (cx, cy) = (head.require(file, "x")?, head.require(file, "y")?);
    let ccharge = if analysis { Some(head.require(file, "charge")?) } else { None };
    let mut by_id: BTreeMap<u64, (Trajectory, usize)> = BTreeMap::new();
    let mut rows = 0usize;
    for (line, fields) in recs {
        head.check_fields(file, line, fields.len())?;
        rows += 1;
        let cell = |c: usize| Cell { file, line, column: &head.names[c], value: fields[c] };
        if let Some(c) = ccharge {
            if cell(c).real()? <= 0.0 {
                continue;
            }
        }
        let id = cell(cid).uint()?;
        let t = cell(ct).real()?;
        let xy = [cell(cx).real()?, cell(cy).real()?];
        let (tr, last_line) =
            by_id.entry(id).or_insert_with(|| (Trajectory { id, t: Vec::new(), xy: Vec::new() }, line));
        if let Some(&prev) = tr.t.last() {
            if t <= prev {
                return Err(cell(ct).range(format!(
                    "{t_col} = {t} is not after {t_col} = {prev} of the previous row of {id_col} {id} (line {last_line}): \
                     the rows of one {id_col} must come in strictly increasing {t_col}"
                )));
            }
        }
        tr.t.push(t);
        tr.xy.push(xy);
        *last_line = line;
    }
    if rows == 0 {
        return Err(TableError::NoRows { file: file.into(), line: head.line });
    }
    Ok((by_id.into_values().map(|(t, _)| t).collect(), form))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_forms_read() {
        let (trs, form) = parse_tracks("id,t,x,y\n2,0,1,1\n1,0,0,0\n2,1,2,2\n", "p.csv").unwrap();
        assert_eq!(form, TrackTableForm::Plain);
        assert_eq!(trs.iter().map(|t| t.id).collect::<Vec<_>>(), vec![1, 2]);
        assert_eq!(trs[1].t, vec![0.0, 1.0]);
        let text = "track,frame,time,charge,x,y,heading_x\n0,1,0.5,0.5,1,2,\n1,1,0.5,-0.5,0,0,\n0,2,0.6,0.5,1,3,\n";
        let (trs, form) = parse_tracks(text, "tracks.csv").unwrap();
        assert_eq!(form, TrackTableForm::AnalysisTracks);
        assert_eq!(trs.len(), 1, "−½ rows left out");
        assert_eq!(trs[0].xy, vec![[1.0, 2.0], [1.0, 3.0]]);
    }

    #[test]
    fn errors_name_the_column() {
        let e = parse_tracks("id,t,x\n1,0,0\n", "p.csv").unwrap_err().to_string();
        assert!(e.contains("`y`"), "{e}");
        let e = parse_tracks("id,t,x,y\n1,zero,0,0\n", "p.csv").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("`t`"), "{e}");
        let e = parse_tracks("id,t,x,y\n1,1,0,0\n2,0,0,0\n1,0.5,0,0\n", "p.csv").unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("`t`") && e.contains("line 2"), "{e}");
        let e = parse_tracks("id,t,x,y\n", "p.csv").unwrap_err().to_string();
        assert!(e.contains("no data rows"), "{e}");
        let e = parse_tracks("track,time,x,y\n0,0,0,0\n", "tracks.csv").unwrap_err().to_string();
        assert!(e.contains("`charge`"), "{e}");
    }
}
