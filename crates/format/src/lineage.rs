//! `lineage.csv`: every cell ever born, one row each.
//!
//! Header `cell_id,parent_id,birth_time,division_time,generation,growth_rate`, and `,strain`
//! after it when the rows carry a strain (a run with a strain table; the first row decides);
//! then `,removal_time,removal_reason` for a run that removes cells (death or outflow: the
//! writer is told, [`write_csv_with_removal`]); `parent_id` empty for a founder,
//! `division_time` empty while the cell lives or after it was removed, `removal_time` and
//! `removal_reason` (`death` | `outflow`) empty unless the cell was removed. A file without the
//! removal columns (every file written before removal existed) reads with them `None`. Reals are written in
//! Rust's shortest round-trip form, so the file reproduces the engine's f64 values exactly.
//! The reader accepts the columns in any order and ignores extra ones; `cell_id` and
//! `parent_id` are required, the others optional (a lineage from elsewhere may lack them).

use crate::csv::{header, records, Cell, TableError};
use std::io::Write;
use std::path::Path;

/// The header the engine writes.
pub const HEADER: &str = "cell_id,parent_id,birth_time,division_time,generation,growth_rate";

/// One cell of the lineage. Fields a source cannot give are `None`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LineageRow {
    pub cell_id: u64,
    /// `None` for a founder.
    pub parent_id: Option<u64>,
    pub birth_time: Option<f64>,
    /// `None` while the cell is alive.
    pub division_time: Option<f64>,
    /// Divisions since the founder (founders: 0).
    pub generation: Option<u64>,
    pub growth_rate: Option<f64>,
    /// Strain index at birth (into run.json's `params.strains`, as the GSD's `typeid`);
    /// `None` for a run without a strain table.
    pub strain: Option<u64>,
    /// When the cell was removed from the colony without dividing (`None`: it divided, is
    /// alive, or the run removes no cells).
    pub removal_time: Option<f64>,
    /// Why it was removed.
    pub removal_reason: Option<RemovalReason>,
}

/// Why a cell left the colony other than by dividing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RemovalReason {
    /// Its strain's death hazard (docs/MODEL.md, "Death").
    Death,
    /// Its centre left the outflow box (docs/MODEL.md, "Outflow boundaries").
    Outflow,
}

impl RemovalReason {
    /// The word in the `removal_reason` column.
    pub fn as_str(self) -> &'static str {
        match self {
            RemovalReason::Death => "death",
            RemovalReason::Outflow => "outflow",
        }
    }

    /// The reason a column word names (`None` for another word).
    pub fn parse(word: &str) -> Option<RemovalReason> {
        match word {
            "death" => Some(RemovalReason::Death),
            "outflow" => Some(RemovalReason::Outflow),
            _ => None,
        }
    }
}

impl LineageRow {
    /// A row with only identity and parent.
    pub fn new(cell_id: u64, parent_id: Option<u64>) -> Self {
        LineageRow {
            cell_id,
            parent_id,
            birth_time: None,
            division_time: None,
            generation: None,
            growth_rate: None,
            strain: None,
            removal_time: None,
            removal_reason: None,
        }
    }
}

/// Writes the rows as `lineage.csv` (an absent optional value is an empty field). The `strain`
/// column is written when the first row has a strain, so a run without a strain table keeps
/// the bytes it had before strains existed. No removal columns ([`write_csv_with_removal`]).
pub fn write_csv<W: Write>(w: W, rows: impl IntoIterator<Item = LineageRow>) -> std::io::Result<()> {
    write_csv_with_removal(w, rows, false)
}

/// [`write_csv`], with the columns `removal_time,removal_reason` last when `removal_columns`
/// (a run that removes cells: every row has them, empty for a cell not removed). A run that
/// removes no cells passes false and keeps the bytes it had before removal existed.
pub fn write_csv_with_removal<W: Write>(
    mut w: W,
    rows: impl IntoIterator<Item = LineageRow>,
    removal_columns: bool,
) -> std::io::Result<()> {
    let mut rows = rows.into_iter().peekable();
    let strain_column = rows.peek().is_some_and(|r| r.strain.is_some());
    write!(w, "{HEADER}")?;
    if strain_column {
        write!(w, ",strain")?;
    }
    if removal_columns {
        write!(w, ",removal_time,removal_reason")?;
    }
    writeln!(w)?;
    for r in rows {
        write!(w, "{},", r.cell_id)?;
        if let Some(p) = r.parent_id {
            write!(w, "{p}")?;
        }
        write!(w, ",")?;
        if let Some(t) = r.birth_time {
            write!(w, "{t:?}")?;
        }
        write!(w, ",")?;
        if let Some(t) = r.division_time {
            write!(w, "{t:?}")?;
        }
        write!(w, ",")?;
        if let Some(g) = r.generation {
            write!(w, "{g}")?;
        }
        write!(w, ",")?;
        if let Some(g) = r.growth_rate {
            write!(w, "{g:?}")?;
        }
        if strain_column {
            write!(w, ",")?;
            if let Some(s) = r.strain {
                write!(w, "{s}")?;
            }
        }
        if removal_columns {
            write!(w, ",")?;
            if let Some(t) = r.removal_time {
                write!(w, "{t:?}")?;
            }
            write!(w, ",")?;
            if let Some(why) = r.removal_reason {
                write!(w, "{}", why.as_str())?;
            }
        }
        writeln!(w)?;
    }
    Ok(())
}

/// The rows of a lineage file and the 1-based line of each (for error messages).
pub fn read_csv(path: &Path) -> Result<(Vec<LineageRow>, Vec<usize>), TableError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TableError::Io { file: file.clone(), source })?;
    parse_csv(&text, &file)
}

/// [`read_csv`] of text; `file` names it in errors. A header without rows is an empty lineage.
pub fn parse_csv(text: &str, file: &str) -> Result<(Vec<LineageRow>, Vec<usize>), TableError> {
    let mut recs = records(text);
    let head = header(file, recs.next())?;
    let need = |name: &str| head.require(file, name);
    let (cid, cpar) = (need("cell_id")?, need("parent_id")?);
    let (cb, cd, cg, cr) =
        (head.find("birth_time"), head.find("division_time"), head.find("generation"), head.find("growth_rate"));
    let cs = head.find("strain");
    let (crt, crr) = (head.find("removal_time"), head.find("removal_reason"));
    let mut out = Vec::new();
    let mut lines = Vec::new();
    for (line, fields) in recs {
        head.check_fields(file, line, fields.len())?;
        let cell = |c: usize| Cell { file, line, column: &head.names[c], value: fields[c] };
        let real = |c: Option<usize>| c.map(|c| cell(c).real_or_empty()).transpose().map(Option::flatten);
        out.push(LineageRow {
            cell_id: cell(cid).uint()?,
            parent_id: cell(cpar).uint_or_none()?,
            birth_time: real(cb)?,
            division_time: real(cd)?,
            generation: cg.map(|c| cell(c).uint()).transpose()?,
            growth_rate: real(cr)?,
            strain: cs.map(|c| cell(c).uint_or_none()).transpose()?.flatten(),
            removal_time: real(crt)?,
            removal_reason: match crr.map(cell) {
                None => None,
                Some(c) if c.value.is_empty() => None,
                Some(c) => Some(RemovalReason::parse(c.value).ok_or_else(|| {
                    c.range(format!("{:?} is not a removal reason (expected death, outflow or empty)", c.value))
                })?),
            },
        });
        lines.push(line);
    }
    Ok((out, lines))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(id: u64, parent: Option<u64>, birth: f64, div: Option<f64>, gen: u64, g: f64) -> LineageRow {
        LineageRow {
            cell_id: id,
            parent_id: parent,
            birth_time: Some(birth),
            division_time: div,
            generation: Some(gen),
            growth_rate: Some(g),
            strain: None,
            removal_time: None,
            removal_reason: None,
        }
    }

    #[test]
    fn writes_the_documented_layout_and_reads_it_back_exactly() {
        let rows = vec![row(0, None, 0.0, Some(0.7312), 0, 1.0 / 3.0), row(1, Some(0), 0.7312, None, 1, 0.1 + 0.2)];
        let mut buf = Vec::new();
        write_csv(&mut buf, rows.clone()).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert_eq!(text, format!("{HEADER}\n0,,0.0,0.7312,0,0.3333333333333333\n1,0,0.7312,,1,0.30000000000000004\n"));
        let (back, lines) = parse_csv(&text, "lineage.csv").unwrap();
        assert_eq!(back, rows);
        assert_eq!(lines, vec![2, 3]);
    }

    #[test]
    fn the_strain_column_is_written_only_when_rows_carry_a_strain_and_read_back() {
        let with = vec![
            LineageRow { strain: Some(1), ..row(0, None, 0.0, Some(0.5), 0, 1.0) },
            LineageRow { strain: Some(0), ..row(1, Some(0), 0.5, None, 1, 0.75) },
        ];
        let mut buf = Vec::new();
        write_csv(&mut buf, with.clone()).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert_eq!(text, format!("{HEADER},strain\n0,,0.0,0.5,0,1.0,1\n1,0,0.5,,1,0.75,0\n"));
        assert_eq!(parse_csv(&text, "lineage.csv").unwrap().0, with);
        let e = parse_csv(&format!("{HEADER},strain\n0,,0.0,,0,1.0,x\n"), "l.csv").unwrap_err().to_string();
        assert!(e.contains("strain") && e.contains("line 2"), "{e}");
    }

    /// The removal columns: written only when asked (so a run without removal keeps its bytes),
    /// empty for a cell not removed, read back exactly; a file without them reads as `None`; a
    /// bad reason names line and column.
    #[test]
    fn the_removal_columns_round_trip_and_old_files_still_read() {
        let rows = vec![
            LineageRow { strain: Some(0), ..row(0, None, 0.0, Some(0.5), 0, 1.0) },
            LineageRow {
                strain: Some(1),
                removal_time: Some(0.75),
                removal_reason: Some(RemovalReason::Death),
                ..row(1, Some(0), 0.5, None, 1, 0.75)
            },
            LineageRow {
                strain: Some(0),
                removal_time: Some(1.0 / 3.0),
                removal_reason: Some(RemovalReason::Outflow),
                ..row(2, Some(0), 0.5, None, 1, 0.5)
            },
        ];
        let mut buf = Vec::new();
        write_csv_with_removal(&mut buf, rows.clone(), true).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert_eq!(
            text,
            format!(
                "{HEADER},strain,removal_time,removal_reason\n0,,0.0,0.5,0,1.0,0,,\n1,0,0.5,,1,0.75,1,0.75,death\n\
                 2,0,0.5,,1,0.5,0,0.3333333333333333,outflow\n"
            )
        );
        assert_eq!(parse_csv(&text, "lineage.csv").unwrap().0, rows);
        // without the flag: the bytes of write_csv, no removal columns
        let plain: Vec<LineageRow> = rows.iter().map(|r| LineageRow::new(r.cell_id, r.parent_id)).collect();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        write_csv(&mut a, plain.clone()).unwrap();
        write_csv_with_removal(&mut b, plain, false).unwrap();
        assert_eq!(a, b);
        assert_eq!(String::from_utf8(a).unwrap().lines().next().unwrap(), HEADER);
        // an old file (no removal columns) reads with them None
        let (old, _) = parse_csv(&format!("{HEADER}\n0,,0.0,,0,1.0\n"), "l.csv").unwrap();
        assert_eq!((old[0].removal_time, old[0].removal_reason), (None, None));
        let e = parse_csv(&format!("{HEADER},removal_time,removal_reason\n0,,0.0,,0,1.0,0.5,eaten\n"), "l.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("removal_reason") && e.contains("line 2") && e.contains("eaten"), "{e}");
        let e = parse_csv(&format!("{HEADER},removal_time,removal_reason\n0,,0.0,,0,1.0,x,death\n"), "l.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("removal_time") && e.contains("line 2"), "{e}");
    }

    #[test]
    fn columns_in_any_order_extra_ignored_optional_missing() {
        let (rows, _) = parse_csv("parent_id,extra,cell_id\n,x,4\n4,y,5\n", "l.csv").unwrap();
        assert_eq!(rows, vec![LineageRow::new(4, None), LineageRow::new(5, Some(4))]);
    }

    #[test]
    fn bad_input_names_file_line_and_column() {
        let e = parse_csv("cell_id,parent_id\n0,\nx,0\n", "l.csv").unwrap_err().to_string();
        assert!(e.contains("l.csv") && e.contains("line 3") && e.contains("cell_id"), "{e}");
        let e = parse_csv("cell_id\n0\n", "l.csv").unwrap_err().to_string();
        assert!(e.contains("parent_id"), "{e}");
        let e = parse_csv("cell_id,parent_id,birth_time\n0,,nan\n", "l.csv").unwrap_err().to_string();
        assert!(e.contains("not finite"), "{e}");
    }
}
