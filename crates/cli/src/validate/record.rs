//! runs.csv: one row per grown colony, appended run by run so that a killed
//! command loses only the runs in flight and a rerun skips the rows present.
//!
//! Row format: `aspect,seed,integrator,gps,<one column per STATS entry>,steps,wall_s,diagnostics`.
//! Floats are written in Rust's shortest round-trip form; an undefined statistic
//! (e.g. no correlation length within r_max) is an empty field; `gps` is empty for
//! explicit runs; `diagnostics` is `name=count;…` from the integrator's counters.

use crate::UsageError;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// One statistic: its runs.csv column and its label in table.md.
pub struct StatDef {
    pub column: &'static str,
    pub label: &'static str,
}

/// Every statistic, in column order. What each is and which analysis function
/// computes it: see `measure.rs` and docs/VALIDATION.md.
pub const STATS: &[StatDef] = &[
    StatDef { column: "area_quarter", label: "colony area at N/4 (l0², field mask)" },
    StatDef { column: "area_half", label: "colony area at N/2 (l0², field mask)" },
    StatDef { column: "area_final", label: "colony area at N (l0², field mask)" },
    StatDef { column: "overlap_mean", label: "overlap h/d0: mean over touching pairs" },
    StatDef { column: "overlap_median", label: "overlap h/d0: median" },
    StatDef { column: "overlap_p95", label: "overlap h/d0: 95th percentile" },
    StatDef { column: "overlap_max", label: "overlap h/d0: max" },
    StatDef { column: "contacts", label: "touching pairs" },
    StatDef { column: "S", label: "global nematic order S" },
    StatDef { column: "cos2_near", label: "⟨cos 2Δθ⟩ over centres closer than l0/2" },
    StatDef { column: "correlation_length", label: "correlation length ξ of ⟨cos 2Δθ⟩(r) (l0)" },
    StatDef { column: "defects_plus", label: "+1/2 defects at N" },
    StatDef { column: "defects_minus", label: "−1/2 defects at N" },
    StatDef { column: "tau_mean", label: "τ̄ at N (generations)" },
    StatDef { column: "H0", label: "H0 at N (1/l0)" },
    StatDef { column: "t_final", label: "time to reach N (l0/g)" },
];

/// Which integrator a run used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Side {
    Explicit,
    Implicit,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Explicit => "explicit",
            Side::Implicit => "implicit",
        }
    }
}

/// What identifies a run: the rest of its parameters is the command's configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunKey {
    pub aspect: f64,
    pub seed: u64,
    pub side: Side,
    /// implicit_growth_per_step (implicit runs only)
    pub gps: Option<f64>,
}

impl std::fmt::Display for RunKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "aspect {} seed {} {}", self.aspect, self.seed, self.side.name())?;
        if let Some(g) = self.gps {
            write!(f, " gps {g}")?;
        }
        Ok(())
    }
}

/// One row of runs.csv.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub key: RunKey,
    /// in STATS order
    pub stats: Vec<Option<f64>>,
    pub steps: u64,
    pub wall_s: f64,
    pub diagnostics: String,
}

pub fn header() -> String {
    let mut h = vec!["aspect", "seed", "integrator", "gps"];
    h.extend(STATS.iter().map(|s| s.column));
    h.extend(["steps", "wall_s", "diagnostics"]);
    h.join(",")
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

impl Row {
    /// The CSV line, newline included.
    pub fn to_line(&self) -> String {
        let mut f = vec![
            self.key.aspect.to_string(),
            self.key.seed.to_string(),
            self.key.side.name().to_string(),
            opt(self.key.gps),
        ];
        f.extend(self.stats.iter().map(|&v| opt(v)));
        f.extend([self.steps.to_string(), self.wall_s.to_string(), self.diagnostics.replace([',', '\n'], ";")]);
        let mut line = f.join(",");
        line.push('\n');
        line
    }

    /// Parse one line (without its newline); the error says which field is wrong.
    pub fn parse(line: &str) -> Result<Row, String> {
        let f: Vec<&str> = line.split(',').collect();
        let want = 4 + STATS.len() + 3;
        if f.len() != want {
            return Err(format!("{} fields, expected {want}", f.len()));
        }
        let num = |k: usize| -> Result<Option<f64>, String> {
            if f[k].is_empty() {
                return Ok(None);
            }
            f[k].parse::<f64>().map(Some).map_err(|_| format!("field {} `{}` is not a number", k + 1, f[k]))
        };
        let side = match f[2] {
            "explicit" => Side::Explicit,
            "implicit" => Side::Implicit,
            other => return Err(format!("integrator `{other}` is neither explicit nor implicit")),
        };
        let aspect = num(0)?.ok_or("empty aspect")?;
        let seed = f[1].parse::<u64>().map_err(|_| format!("seed `{}` is not an integer", f[1]))?;
        let gps = num(3)?;
        if (side == Side::Implicit) != gps.is_some() {
            return Err("gps must be given for implicit runs and only for them".into());
        }
        let stats = (0..STATS.len()).map(|k| num(4 + k)).collect::<Result<Vec<_>, _>>()?;
        let base = 4 + STATS.len();
        let steps = f[base].parse::<u64>().map_err(|_| format!("steps `{}` is not an integer", f[base]))?;
        let wall_s = num(base + 1)?.ok_or("empty wall_s")?;
        Ok(Row { key: RunKey { aspect, seed, side, gps }, stats, steps, wall_s, diagnostics: f[base + 2].to_string() })
    }
}

/// Read the rows of an existing runs.csv (none if absent). A last line without
/// its newline is the remains of a killed write: it is cut off the file, so the
/// next append starts on a fresh line, and its run is redone.
pub fn load(path: &Path) -> Result<Vec<Row>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    let complete = text.rfind('\n').map(|k| k + 1).unwrap_or(0);
    if complete < text.len() {
        eprintln!(
            "{}: dropping an incomplete last line (a run killed while writing); it will be redone",
            path.display()
        );
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        f.set_len(complete as u64).with_context(|| format!("truncating {}", path.display()))?;
    }
    let mut lines = text[..complete].lines();
    match lines.next() {
        None => return Ok(Vec::new()),
        Some(h) if h == header() => {}
        Some(h) => {
            return Err(UsageError(format!(
                "{}: header `{h}` is not this version's `{}` (use another --out)",
                path.display(),
                header()
            ))
            .into());
        }
    }
    lines
        .enumerate()
        .map(|(k, l)| Row::parse(l).map_err(|e| UsageError(format!("{}:{}: {e}", path.display(), k + 2)).into()))
        .collect()
}

/// Appends rows, each as one complete line in one write followed by fsync.
pub struct Appender {
    file: std::fs::File,
}

impl Appender {
    /// Opens (creating, with the header) runs.csv for appending.
    pub fn open(path: &Path) -> Result<Appender> {
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        if file.metadata()?.len() == 0 {
            file.write_all(format!("{}\n", header()).as_bytes())?;
            file.sync_data()?;
        }
        Ok(Appender { file })
    }

    pub fn append(&mut self, row: &Row) -> Result<()> {
        // O_APPEND + one write of the whole line: concurrent or killed writers never interleave halves
        self.file.write_all(row.to_line().as_bytes())?;
        self.file.sync_data()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(side: Side) -> Row {
        let mut stats: Vec<Option<f64>> = (0..STATS.len()).map(|k| Some(k as f64 * 0.1 + 1e-7)).collect();
        stats[10] = None;
        let gps = (side == Side::Implicit).then_some(0.05);
        Row {
            key: RunKey { aspect: 5.0, seed: 3, side, gps },
            stats,
            steps: 17,
            wall_s: 0.25,
            diagnostics: "newton_iterations=4;cg_iterations=9".into(),
        }
    }

    #[test]
    fn rows_round_trip_exactly() {
        for side in [Side::Explicit, Side::Implicit] {
            let r = row(side);
            let line = r.to_line();
            assert!(line.ends_with('\n') && line.matches('\n').count() == 1);
            assert_eq!(line.trim_end().split(',').count(), header().split(',').count());
            assert_eq!(Row::parse(line.trim_end()).unwrap(), r);
        }
        assert!(Row::parse("5,1,implicit").unwrap_err().contains("fields"));
    }

    #[test]
    fn a_torn_last_line_is_dropped_and_appending_continues_cleanly() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("runs.csv");
        let mut a = Appender::open(&p).unwrap();
        a.append(&row(Side::Explicit)).unwrap();
        drop(a);
        // simulate a write killed half-way
        let half = row(Side::Implicit).to_line();
        let mut f = std::fs::OpenOptions::new().append(true).open(&p).unwrap();
        f.write_all(&half.as_bytes()[..20]).unwrap();
        drop(f);
        assert_eq!(load(&p).unwrap(), vec![row(Side::Explicit)]);
        Appender::open(&p).unwrap().append(&row(Side::Implicit)).unwrap();
        assert_eq!(load(&p).unwrap(), vec![row(Side::Explicit), row(Side::Implicit)]);
    }
}
