//! `run.json`: what a run is (its parameters) and where it stands (status, counters), rewritten
//! atomically at every checkpoint and at the end. Typed here, so writer and readers agree.
//!
//! Versions: 1 added `format_version` and `params_hash`; a file without `format_version` was
//! written before versioning (version 0, otherwise the same fields) and still opens. A file of
//! a newer version than [`RUN_JSON_FORMAT`] is refused with a message saying so.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The version this build writes, and the newest it reads.
pub const RUN_JSON_FORMAT: u32 = 1;

/// Where a run stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    Running,
    Complete,
    Failed,
}

/// The contents of run.json; `P` is the parameter table (the engine's `Params` when writing,
/// a JSON value for readers that do not depend on the engine).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunJson<P = serde_json::Value> {
    #[serde(default)]
    pub format_version: u32,
    pub colony_version: String,
    pub status: RunStatus,
    pub stop_reason: String,
    pub params: P,
    /// FNV-1a of the canonical JSON of `params` (see [`params_hash`]); `None` before version 1.
    #[serde(default)]
    pub params_hash: Option<String>,
    pub seed: u64,
    pub integrator: String,
    pub threads: usize,
    pub start_time: String,
    pub end_time: String,
    pub wall_time_s: f64,
    pub steps: u64,
    pub cells: usize,
    pub cells_ever: u64,
    pub time: f64,
    pub frames: u64,
    pub divisions: u64,
    pub neighbor_rebuilds: u64,
    pub pair_evaluations: u64,
    pub error: Option<String>,
    /// The run's walls and obstacles as drawable shapes (`{"units": "l0", "walls": [{"kind":
    /// "segment", "a": [x, y], "b": [x, y]}, ...]}`, docs/OUTPUT.md); absent for a run without any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<serde_json::Value>,
    /// Cells removed by death and by outflow so far (docs/MODEL.md, "Death", "Outflow
    /// boundaries"); absent for a run that removes no cells (and in every file from before
    /// removal existed), so such a run's run.json keeps its layout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deaths: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outflows: Option<u64>,
    /// Each time the run's limits were raised (`colony run --extend`, docs/OUTPUT.md "Extending
    /// a run"), oldest first; absent for a run never extended, so its run.json keeps its layout.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extensions: Vec<Extension>,
}

/// One raising of a run's limits: where the run stood and the limits before and after.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extension {
    /// frames in the trajectory when it was extended: the continuation's frames start at this index
    pub frames: u64,
    /// the simulated time (l0/g) and live cells of the state it continued from
    pub time: f64,
    pub cells: usize,
    /// the limits before and after
    pub from_max_cells: u64,
    pub from_max_time: f64,
    pub max_cells: u64,
    pub max_time: f64,
    /// when (RFC 3339, UTC)
    pub date: String,
}

impl<P> RunJson<P> {
    /// A parameter by name, for readers holding the table as JSON.
    pub fn param(&self, key: &str) -> Option<&serde_json::Value>
    where
        P: AsJson,
    {
        self.params.as_json().get(key)
    }
}

/// A parameter table readable as JSON.
pub trait AsJson {
    fn as_json(&self) -> &serde_json::Value;
}

impl AsJson for serde_json::Value {
    fn as_json(&self) -> &serde_json::Value {
        self
    }
}

/// The hash that ties a checkpoint and run.json to one parameter table: FNV-1a 64 of its
/// compact JSON (field order is the struct's, so the text is canonical), as hex.
pub fn params_hash<P: Serialize>(params: &P) -> String {
    let text = serde_json::to_vec(params).expect("parameters serialize");
    crate::fsutil::fnv1a_hex(&text)
}

#[derive(Debug, thiserror::Error)]
pub enum RunJsonError {
    #[error("{}: cannot read: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: not a colony run.json: {what}", path.display())]
    Invalid { path: PathBuf, what: String },
    #[error("{}: format version {found}, newer than this colony reads ({RUN_JSON_FORMAT}); use a newer colony", path.display())]
    Newer { path: PathBuf, found: u32 },
}

/// Writes run.json atomically (pretty-printed, with a final newline).
pub fn write<P: Serialize>(path: &Path, run: &RunJson<P>) -> std::io::Result<()> {
    crate::fsutil::write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, run).map_err(std::io::Error::other)?;
        use std::io::Write;
        writeln!(w)
    })
}

/// Reads run.json with any parameter type `P`.
pub fn read<P: serde::de::DeserializeOwned>(path: &Path) -> Result<RunJson<P>, RunJsonError> {
    let text = std::fs::read_to_string(path).map_err(|source| RunJsonError::Io { path: path.into(), source })?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| RunJsonError::Invalid { path: path.into(), what: format!("not valid JSON: {e}") })?;
    let found = value.get("format_version").and_then(|v| v.as_u64()).unwrap_or(0);
    if found > RUN_JSON_FORMAT as u64 {
        return Err(RunJsonError::Newer { path: path.into(), found: found.min(u32::MAX as u64) as u32 });
    }
    serde_json::from_value(value).map_err(|e| RunJsonError::Invalid { path: path.into(), what: e.to_string() })
}

/// RFC 3339 UTC time stamp of a system time (no time-zone database needed).
pub fn rfc3339(t: std::time::SystemTime) -> String {
    let secs = t.duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // civil-from-days (H. Hinnant)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = if m <= 2 { y + 1 } else { y };
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_known_dates() {
        let at = |s: u64| rfc3339(std::time::UNIX_EPOCH + std::time::Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        assert_eq!(at(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(at(1_796_992_496), "2026-12-11T12:34:56Z");
    }

    /// run.json as `colony run` wrote it before versioning (commit 6bb851e).
    const VERSION_0: &str = r#"{
  "colony_version": "0.1.0",
  "status": "complete",
  "stop_reason": "reached max_cells = 40",
  "params": { "aspect_ratio": 5.0, "seed": 3 },
  "seed": 3,
  "integrator": "explicit",
  "threads": 2,
  "start_time": "2026-12-20T03:00:00Z",
  "end_time": "2026-12-20T03:00:01Z",
  "wall_time_s": 1.5,
  "steps": 100,
  "cells": 40,
  "cells_ever": 79,
  "time": 2.5,
  "frames": 26,
  "divisions": 39,
  "neighbor_rebuilds": 12,
  "pair_evaluations": 1000,
  "error": null
}"#;

    #[test]
    fn reads_version_0_writes_and_reads_back_the_current_version() {
        let t = tempfile::tempdir().unwrap();
        let p = t.path().join("run.json");
        std::fs::write(&p, VERSION_0).unwrap();
        let old: RunJson = read(&p).unwrap();
        assert_eq!((old.format_version, old.status, old.cells), (0, RunStatus::Complete, 40));
        assert_eq!(old.param("aspect_ratio"), Some(&serde_json::json!(5.0)));
        assert_eq!(old.params_hash, None);
        let new = RunJson { format_version: RUN_JSON_FORMAT, params_hash: Some(params_hash(&old.params)), ..old };
        write(&p, &new).unwrap();
        assert_eq!(read::<serde_json::Value>(&p).unwrap(), new);
    }

    #[test]
    fn refuses_a_newer_version_and_names_a_missing_field() {
        let t = tempfile::tempdir().unwrap();
        let p = t.path().join("run.json");
        std::fs::write(&p, VERSION_0.replacen('{', "{\"format_version\": 7,", 1)).unwrap();
        let e = read::<serde_json::Value>(&p).unwrap_err().to_string();
        assert!(e.contains("format version 7") && e.contains("newer"), "{e}");
        std::fs::write(&p, VERSION_0.replace("\"steps\": 100,", "")).unwrap();
        let e = read::<serde_json::Value>(&p).unwrap_err().to_string();
        assert!(e.contains("steps"), "{e}");
    }

    #[test]
    fn params_hash_changes_with_any_parameter() {
        let a = serde_json::json!({"aspect_ratio": 5.0, "seed": 3});
        let b = serde_json::json!({"aspect_ratio": 5.0, "seed": 4});
        assert_ne!(params_hash(&a), params_hash(&b));
        assert_eq!(params_hash(&a), params_hash(&a.clone()));
    }
}
