//! External rod tables (CSV), so that segmented microscopy images or another
//! simulator's output can be analysed like a `colony run`.
//!
//! # Format
//! - First non-blank, non-`#` line: the header. Column names are matched
//!   case-insensitively after trimming, in any order.
//! - Required columns: `x`, `y`, `theta` (radians, apolar), `length` (tip to tip,
//!   caps included; same length unit as `x`, `y`).
//! - Optional: `id`, `parent` (non-negative integers; an empty `parent` cell or
//!   `-1` means founder/unknown), `allele` (non-negative integer), `vx`, `vy`
//!   (length unit per time unit; 0 when absent), `frame` (a number; rows are
//!   grouped by it, frames sorted ascending, and it becomes [`Snapshot::time`]),
//!   `diameter` (must be the same on every row).
//! - Other columns are ignored. Fields are separated by commas; surrounding
//!   whitespace and CRLF line ends are accepted; quoting is not supported.
//! - Blank lines and lines starting with `#` are skipped.
//!
//! The rod diameter comes from the `diameter` argument or the `diameter` column;
//! when both are given they must agree (relative difference ≤ 1e-9).
//!
//! Every malformed input gives a [`TableError`] naming the file, the 1-based
//! line and the column.

use crate::snapshot::{Rod, Snapshot};
pub use colony_format::csv::TableError;
use colony_format::csv::{header, records, Cell};
use std::collections::BTreeMap;
use std::path::Path;

/// Reads a rod table from a file. See the module docs for the format.
///
/// # Arguments
/// - `path`: the CSV file.
/// - `diameter`: the rod diameter, if not given by a `diameter` column.
///
/// # Returns
/// One [`Snapshot`] per distinct `frame` value (ascending), or a single
/// snapshot at time 0 when there is no `frame` column.
pub fn read_rod_table(path: &Path, diameter: Option<f64>) -> Result<Vec<Snapshot>, TableError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TableError::Io { file: file.clone(), source })?;
    parse_rod_table(&text, &file, diameter)
}

/// Parses rod-table text; `file` is only used in error messages.
///
/// # Example
/// ```
/// use colony_analysis::table::parse_rod_table;
/// let text = "x,y,theta,length,frame\n0,0,0,1,0\n1,0,1.57,1,0\n0,0,0,1.2,1\n";
/// let frames = parse_rod_table(text, "rods.csv", Some(0.1)).unwrap();
/// assert_eq!(frames.len(), 2);
/// assert_eq!(frames[0].rods.len(), 2);
/// assert_eq!(frames[1].time, 1.0);
/// assert!(parse_rod_table("x,y,theta\n0,0,0\n", "rods.csv", Some(0.1)).is_err());
/// ```
pub fn parse_rod_table(text: &str, file: &str, diameter: Option<f64>) -> Result<Vec<Snapshot>, TableError> {
    let mut recs = records(text);
    let head = header(file, recs.next())?;
    let need = |name: &str| head.require(file, name);
    let (cx, cy, ct, cl) = (need("x")?, need("y")?, need("theta")?, need("length")?);
    let opt = |name: &str| head.find(name);
    let (cid, cpar, call, cvx, cvy, cfr, cdi) =
        (opt("id"), opt("parent"), opt("allele"), opt("vx"), opt("vy"), opt("frame"), opt("diameter"));
    if let Some(d) = diameter {
        if !(d.is_finite() && d > 0.0) {
            return Err(TableError::OutOfRange {
                file: file.into(),
                line: 0,
                column: "diameter".into(),
                message: format!("diameter argument {d} must be finite and > 0"),
            });
        }
    }
    let mut dia = diameter;
    // Frames keyed by the bit pattern of a non-negative-zero-normalised value, ordered by value.
    let mut frames: BTreeMap<OrdF64, Vec<Rod>> = BTreeMap::new();
    let mut n = 0usize;
    for (line, fields) in recs {
        head.check_fields(file, line, fields.len())?;
        let cell = |c: usize| Cell { file, line, column: &head.names[c], value: fields[c] };
        let mut rod = Rod::new(cell(cx).real()?, cell(cy).real()?, cell(ct).real()?, cell(cl).positive()?);
        if let Some(c) = cvx {
            rod.vx = cell(c).real()?;
        }
        if let Some(c) = cvy {
            rod.vy = cell(c).real()?;
        }
        if let Some(c) = cid {
            rod.id = Some(cell(c).uint()?);
        }
        if let Some(c) = cpar {
            rod.parent = cell(c).uint_or_none()?;
        }
        if let Some(c) = call {
            let a = cell(c).uint()?;
            rod.allele =
                Some(u32::try_from(a).map_err(|_| cell(c).range(format!("{a} is too large for an allele label")))?);
        }
        if let Some(c) = cdi {
            let d = cell(c).positive()?;
            match dia {
                None => dia = Some(d),
                Some(e) if (d - e).abs() > 1e-9 * e => {
                    return Err(TableError::InconsistentDiameter { file: file.into(), line, expected: e, found: d })
                }
                Some(_) => {}
            }
        }
        let frame = match cfr {
            Some(c) => cell(c).real()?,
            None => 0.0,
        };
        frames.entry(OrdF64(frame + 0.0)).or_default().push(rod);
        n += 1;
    }
    if n == 0 {
        return Err(TableError::NoRows { file: file.into(), line: head.line });
    }
    let d = dia.ok_or_else(|| TableError::NoDiameter { file: file.into() })?;
    Ok(frames.into_iter().map(|(t, rods)| Snapshot::new(rods, d, t.0)).collect())
}

/// Total order on finite floats (all values here are checked finite).
#[derive(Clone, Copy, PartialEq)]
struct OrdF64(f64);
impl Eq for OrdF64 {}
impl PartialOrd for OrdF64 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for OrdF64 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}
