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
use std::collections::BTreeMap;
use std::path::Path;

/// What went wrong reading a table. Lines are 1-based, as an editor shows them.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: empty table (no header line)")]
    NoHeader { file: String },
    #[error("{file}: empty table (header on line {line} but no data rows)")]
    NoRows { file: String, line: usize },
    #[error("{file}: line {line}: missing required column `{column}`")]
    MissingColumn { file: String, line: usize, column: String },
    #[error("{file}: line {line}: column `{column}` appears twice in the header")]
    DuplicateColumn { file: String, line: usize, column: String },
    #[error("{file}: line {line}: expected {expected} fields, found {found}")]
    FieldCount { file: String, line: usize, expected: usize, found: usize },
    #[error("{file}: line {line}, column `{column}`: cannot parse {value:?} as {expected}")]
    BadValue { file: String, line: usize, column: String, value: String, expected: &'static str },
    #[error("{file}: line {line}, column `{column}`: value {value:?} is not finite")]
    NotFinite { file: String, line: usize, column: String, value: String },
    #[error("{file}: line {line}, column `{column}`: {message}")]
    OutOfRange { file: String, line: usize, column: String, message: String },
    #[error("{file}: no rod diameter: pass one or add a `diameter` column")]
    NoDiameter { file: String },
    #[error("{file}: line {line}, column `diameter`: {found} differs from {expected} (first row or argument); the diameter must be the same for every rod")]
    InconsistentDiameter { file: String, line: usize, expected: f64, found: f64 },
}

/// A parsed header: column name → field index.
pub(crate) struct Header {
    pub line: usize,
    pub names: Vec<String>,
}

impl Header {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Splits `text` into (1-based line number, trimmed fields), skipping blank and
/// `#` lines. Handles CRLF (the `\r` is trimmed with the whitespace).
pub(crate) fn records(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines().enumerate().filter_map(|(i, raw)| {
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            None
        } else {
            Some((i + 1, t.split(',').map(str::trim).collect()))
        }
    })
}

/// Reads the header from the first record; rejects duplicate names.
pub(crate) fn header(file: &str, first: Option<(usize, Vec<&str>)>) -> Result<Header, TableError> {
    let (line, fields) = first.ok_or_else(|| TableError::NoHeader { file: file.into() })?;
    let names: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
    for (i, n) in names.iter().enumerate() {
        if !n.is_empty() && names[..i].contains(n) {
            return Err(TableError::DuplicateColumn { file: file.into(), line, column: n.clone() });
        }
    }
    Ok(Header { line, names })
}

/// Field-level parsing with errors that carry file, line and column.
pub(crate) struct Cell<'a> {
    pub file: &'a str,
    pub line: usize,
    pub column: &'a str,
    pub value: &'a str,
}

impl Cell<'_> {
    fn bad(&self, expected: &'static str) -> TableError {
        TableError::BadValue {
            file: self.file.into(),
            line: self.line,
            column: self.column.into(),
            value: self.value.into(),
            expected,
        }
    }
    /// A finite real number (NaN and ±inf rejected).
    pub fn real(&self) -> Result<f64, TableError> {
        let v: f64 = self.value.parse().map_err(|_| self.bad("a number"))?;
        if !v.is_finite() {
            return Err(TableError::NotFinite {
                file: self.file.into(),
                line: self.line,
                column: self.column.into(),
                value: self.value.into(),
            });
        }
        Ok(v)
    }
    /// A finite real, or `None` for an empty field.
    pub fn real_or_empty(&self) -> Result<Option<f64>, TableError> {
        if self.value.is_empty() {
            Ok(None)
        } else {
            self.real().map(Some)
        }
    }
    /// A strictly positive finite real.
    pub fn positive(&self) -> Result<f64, TableError> {
        let v = self.real()?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.range(format!("{v} must be > 0")))
        }
    }
    pub fn range(&self, message: String) -> TableError {
        TableError::OutOfRange { file: self.file.into(), line: self.line, column: self.column.into(), message }
    }
    /// A non-negative integer.
    pub fn uint(&self) -> Result<u64, TableError> {
        self.value.parse().map_err(|_| self.bad("a non-negative integer"))
    }
    /// A non-negative integer, or `None` for an empty field or `-1`.
    pub fn uint_or_none(&self) -> Result<Option<u64>, TableError> {
        if self.value.is_empty() || self.value == "-1" {
            Ok(None)
        } else {
            self.uint().map(Some)
        }
    }
}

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
    let need = |name: &str| {
        head.find(name).ok_or_else(|| TableError::MissingColumn {
            file: file.into(),
            line: head.line,
            column: name.into(),
        })
    };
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
        if fields.len() != head.names.len() {
            return Err(TableError::FieldCount {
                file: file.into(),
                line,
                expected: head.names.len(),
                found: fields.len(),
            });
        }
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
