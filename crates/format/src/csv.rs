//! The CSV dialect of colony's tables (the lineage file, users' rod tables): a header line of
//! column names (matched case-insensitively after trimming, in any order), comma-separated
//! fields with surrounding whitespace and CRLF line ends accepted, no quoting; blank lines and
//! lines starting with `#` skipped. Every error names the file, the 1-based line and the column.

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
pub struct Header {
    pub line: usize,
    pub names: Vec<String>,
}

impl Header {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
    /// The index of a required column of `file`.
    pub fn require(&self, file: &str, name: &str) -> Result<usize, TableError> {
        self.find(name).ok_or_else(|| TableError::MissingColumn {
            file: file.into(),
            line: self.line,
            column: name.into(),
        })
    }
    /// Checks that data line `line` of `file` has one field per column.
    pub fn check_fields(&self, file: &str, line: usize, found: usize) -> Result<(), TableError> {
        if found == self.names.len() {
            return Ok(());
        }
        Err(TableError::FieldCount { file: file.into(), line, expected: self.names.len(), found })
    }
}

/// Splits `text` into (1-based line number, trimmed fields), skipping blank and
/// `#` lines. Handles CRLF (the `\r` is trimmed with the whitespace) and a UTF-8 byte-order
/// mark at the start of the text (as spreadsheet programs write), which is dropped.
pub fn records(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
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
pub fn header(file: &str, first: Option<(usize, Vec<&str>)>) -> Result<Header, TableError> {
    let (line, fields) = first.ok_or_else(|| TableError::NoHeader { file: file.into() })?;
    let names: Vec<String> =
        fields.iter().map(|f| f.strip_prefix('\u{feff}').unwrap_or(f).trim().to_ascii_lowercase()).collect();
    for (i, n) in names.iter().enumerate() {
        if !n.is_empty() && names[..i].contains(n) {
            return Err(TableError::DuplicateColumn { file: file.into(), line, column: n.clone() });
        }
    }
    Ok(Header { line, names })
}

/// Field-level parsing with errors that carry file, line and column.
pub struct Cell<'a> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_leading_byte_order_mark_is_not_part_of_the_first_column() {
        let text = "\u{feff}x,y\r\n1,2\n";
        let mut recs = records(text);
        let h = header("t.csv", recs.next()).unwrap();
        assert_eq!(h.find("x"), Some(0));
        assert_eq!(recs.next(), Some((2, vec!["1", "2"])));
        // only at the start: elsewhere it is data (and fails to parse as a number)
        let mut recs = records("x\n\u{feff}1\n");
        header("t.csv", recs.next()).unwrap();
        let (line, f) = recs.next().unwrap();
        let c = Cell { file: "t.csv", line, column: "x", value: f[0] };
        assert!(c.real().is_err());
    }
}
