//! Across-run tables: per group of non-seed axis values, mean / standard deviation / count of every numeric
//! field of the runs' `summary.json` (nested objects flattened with dotted names).

use crate::error::SweepError;
use crate::fsutil::{create_dir_all, read_text, write_atomic};
use crate::manifest::Manifest;
use crate::plan::{expand, Task};
use crate::task::task_run;
use crate::task::{read_done, run_analysis, toml_to_json, Context, StageEnd};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Mean, sample standard deviation and count of one measure over the runs of one group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stat {
    /// Arithmetic mean, `(1/n) Σ x_i`.
    pub mean: f64,
    /// Sample standard deviation, `sqrt(Σ (x_i - mean)² / (n - 1))`; `None` for a single run.
    pub std: Option<f64>,
    /// Number of runs that reported the measure.
    pub count: usize,
}

impl Stat {
    /// Statistics of `xs` (two-pass, so the variance does not suffer from cancellation); `None` if empty.
    ///
    /// # Example
    /// ```
    /// let s = colony_sweep::Stat::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
    /// assert_eq!(s.mean, 5.0);
    /// assert!((s.std.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
    /// ```
    pub fn of(xs: &[f64]) -> Option<Stat> {
        if xs.is_empty() {
            return None;
        }
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let std = (xs.len() > 1).then(|| (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt());
        Some(Stat { mean, std, count: xs.len() })
    }
}

/// One run's measures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// Task number.
    pub index: usize,
    /// All axis values of the task.
    pub params: BTreeMap<String, serde_json::Value>,
    /// Flattened numeric fields of `summary.json`.
    pub measures: BTreeMap<String, f64>,
}

/// The runs sharing one combination of the `group_by` axes (normally: one aspect ratio, all seeds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// The group's axis values.
    pub params: BTreeMap<String, serde_json::Value>,
    /// Tasks in the group that contributed.
    pub tasks: Vec<usize>,
    /// Per measure statistics.
    pub stats: BTreeMap<String, Stat>,
}

impl Group {
    /// A group parameter as a number (e.g. the aspect ratio for a plot's x axis).
    pub fn param_f64(&self, key: &str) -> Option<f64> {
        self.params.get(key).and_then(serde_json::Value::as_f64)
    }
}

/// The across-run table: what `aggregate.json` holds, and what figures are drawn from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AggregateTable {
    /// Sweep name.
    pub sweep: String,
    /// Axes that define the groups, in order.
    pub group_by: Vec<String>,
    /// Every measure seen in any run, sorted.
    pub measures: Vec<String>,
    /// Groups in task order.
    pub groups: Vec<Group>,
    /// Number of runs aggregated.
    pub n_runs: usize,
    /// Tasks that were not done (or had no usable summary) and are not in the table.
    pub missing_tasks: Vec<usize>,
}

impl AggregateTable {
    /// Reads a table written by [`write_tables`] (`aggregate.json`).
    pub fn load(path: &Path) -> Result<AggregateTable, SweepError> {
        serde_json::from_str(&read_text(path)?)
            .map_err(|e| SweepError::Json { path: path.to_path_buf(), message: e.to_string() })
    }

    /// `(group parameter, mean, std)` for one measure across groups, e.g. τ̄ versus aspect ratio.
    pub fn series(&self, param: &str, measure: &str) -> Vec<(f64, f64, Option<f64>)> {
        self.groups
            .iter()
            .filter_map(|g| Some((g.param_f64(param)?, g.stats.get(measure)?.mean, g.stats.get(measure)?.std)))
            .collect()
    }
}

/// Numeric leaves of a JSON value, nested object keys joined with `.`; strings, booleans, nulls and
/// arrays are not measures and are skipped.
///
/// # Example
/// ```
/// let v = serde_json::json!({"tau_bar": 3.5, "defects": {"plus": 4, "minus": 2}, "note": "x"});
/// let f = colony_sweep::flatten_numeric(&v);
/// assert_eq!(f["defects.plus"], 4.0);
/// assert_eq!(f.len(), 3);
/// ```
pub fn flatten_numeric(v: &serde_json::Value) -> BTreeMap<String, f64> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, f64>) {
        match v {
            serde_json::Value::Number(n) => {
                if let Some(x) = n.as_f64().filter(|x| x.is_finite()) {
                    out.insert(prefix.to_string(), x);
                }
            }
            serde_json::Value::Object(o) => {
                for (k, v) in o {
                    let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                    walk(&key, v, out);
                }
            }
            _ => {}
        }
    }
    let mut out = BTreeMap::new();
    walk("", v, &mut out);
    out
}

/// Reads one task's summary.
pub fn read_summary(task: &Task) -> Result<RunRow, SweepError> {
    let path = task_run(&task.dir).summary();
    let json: serde_json::Value = serde_json::from_str(&read_text(&path)?)
        .map_err(|e| SweepError::Json { path: path.clone(), message: e.to_string() })?;
    if !json.is_object() {
        return Err(SweepError::Json { path, message: "summary must be a JSON object".into() });
    }
    Ok(RunRow {
        index: task.index,
        params: task.params.iter().map(|(k, v)| (k.clone(), toml_to_json(v))).collect(),
        measures: flatten_numeric(&json),
    })
}

/// Groups runs by the manifest's `group_by` axes and computes statistics. Runs are taken in task order,
/// so the result does not depend on the order in which tasks finished.
pub fn aggregate_runs(m: &Manifest, runs: &[RunRow], missing_tasks: Vec<usize>) -> AggregateTable {
    let mut runs: Vec<&RunRow> = runs.iter().collect();
    runs.sort_by_key(|r| r.index);
    let mut order: Vec<Vec<String>> = Vec::new();
    let mut members: BTreeMap<Vec<String>, Vec<&RunRow>> = BTreeMap::new();
    for r in &runs {
        let key: Vec<String> =
            m.group_by.iter().map(|k| r.params.get(k).map(|v| v.to_string()).unwrap_or_default()).collect();
        if !members.contains_key(&key) {
            order.push(key.clone());
        }
        members.entry(key).or_default().push(r);
    }
    let mut measures: Vec<String> = runs.iter().flat_map(|r| r.measures.keys().cloned()).collect();
    measures.sort();
    measures.dedup();
    let groups = order
        .iter()
        .map(|key| {
            let rs = &members[key];
            let params = m.group_by.iter().filter_map(|k| Some((k.clone(), rs[0].params.get(k)?.clone()))).collect();
            let stats = measures
                .iter()
                .filter_map(|name| {
                    let xs: Vec<f64> = rs.iter().filter_map(|r| r.measures.get(name).copied()).collect();
                    Some((name.clone(), Stat::of(&xs)?))
                })
                .collect();
            Group { params, tasks: rs.iter().map(|r| r.index).collect(), stats }
        })
        .collect();
    AggregateTable {
        sweep: m.name.clone(),
        group_by: m.group_by.clone(),
        measures,
        groups,
        n_runs: runs.len(),
        missing_tasks,
    }
}

/// Where the tables go: `root/aggregate/`.
pub fn aggregate_dir(m: &Manifest) -> PathBuf {
    m.root.join("aggregate")
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn json_label(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `aggregate.csv`: one row per group; group axes, `n_runs`, then `<measure>.mean,.std,.count` per measure
/// (an empty std for a single run). Numbers are written in Rust's shortest round-trip form.
pub fn aggregate_csv(t: &AggregateTable) -> String {
    let mut header: Vec<String> = t.group_by.clone();
    header.push("n_runs".into());
    for name in &t.measures {
        header.extend(["mean", "std", "count"].map(|s| format!("{name}.{s}")));
    }
    let mut out = header.iter().map(|h| csv_field(h)).collect::<Vec<_>>().join(",") + "\n";
    for g in &t.groups {
        let mut row: Vec<String> =
            t.group_by.iter().map(|k| g.params.get(k).map(json_label).unwrap_or_default()).collect();
        row.push(g.tasks.len().to_string());
        for name in &t.measures {
            match g.stats.get(name) {
                Some(s) => row.extend([
                    s.mean.to_string(),
                    s.std.map(|x| x.to_string()).unwrap_or_default(),
                    s.count.to_string(),
                ]),
                None => row.extend([String::new(), String::new(), "0".into()]),
            }
        }
        out.push_str(&(row.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(",") + "\n"));
    }
    out
}

/// `runs.csv`: one row per aggregated run; index, every axis, every measure.
pub fn runs_csv(m: &Manifest, runs: &[RunRow], measures: &[String]) -> String {
    let mut header = vec!["index".to_string()];
    header.extend(m.axes.iter().map(|a| a.key.clone()));
    header.extend(measures.iter().cloned());
    let mut out = header.iter().map(|h| csv_field(h)).collect::<Vec<_>>().join(",") + "\n";
    let mut sorted: Vec<&RunRow> = runs.iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        let mut row = vec![r.index.to_string()];
        row.extend(m.axes.iter().map(|a| r.params.get(&a.key).map(json_label).unwrap_or_default()));
        row.extend(measures.iter().map(|k| r.measures.get(k).map(|x| x.to_string()).unwrap_or_default()));
        out.push_str(&(row.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(",") + "\n"));
    }
    out
}

/// Writes `aggregate.csv`, `aggregate.json` and `runs.csv` into `dir`; returns their paths.
pub fn write_tables(m: &Manifest, t: &AggregateTable, runs: &[RunRow], dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    create_dir_all(dir)?;
    let files = [
        (dir.join("aggregate.csv"), aggregate_csv(t)),
        (dir.join("aggregate.json"), serde_json::to_string_pretty(t).expect("serializes") + "\n"),
        (dir.join("runs.csv"), runs_csv(m, runs, &t.measures)),
    ];
    for (p, text) in &files {
        write_atomic(p, text.as_bytes())?;
    }
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

/// Outcome of `colony sweep aggregate`.
#[derive(Debug, Clone, PartialEq)]
pub struct AggregateReport {
    /// The table.
    pub table: AggregateTable,
    /// The files written.
    pub files: Vec<PathBuf>,
    /// Tasks whose analysis failed now (index, reason): excluded from the table.
    pub analysis_failures: Vec<(usize, String)>,
    /// Whether a stop request cut the analyses short (no tables are written then).
    pub interrupted: bool,
}

/// Aggregates every finished task of the sweep: runs `colony analyze` first for finished tasks without a
/// `summary.json` (unless `analyze_missing` is false), then writes the tables into `root/aggregate/`.
pub fn run_aggregate(ctx: &Context, m: &Manifest, analyze_missing: bool) -> Result<AggregateReport, SweepError> {
    let mut runs = Vec::new();
    let mut missing = Vec::new();
    let mut analysis_failures = Vec::new();
    for task in expand(m)? {
        if read_done(&task).is_none() {
            missing.push(task.index);
            continue;
        }
        if !task_run(&task.dir).summary().is_file() {
            if !analyze_missing {
                missing.push(task.index);
                continue;
            }
            match run_analysis(ctx, &task)? {
                StageEnd::Ok => {}
                StageEnd::Stopped => {
                    let table = aggregate_runs(m, &runs, missing);
                    return Ok(AggregateReport { table, files: vec![], analysis_failures, interrupted: true });
                }
                StageEnd::Failed { stage, reason } => {
                    analysis_failures
                        .push((task.index, format!("{stage}: {reason}; log: {}", task.dir.join("log.txt").display())));
                    missing.push(task.index);
                    continue;
                }
            }
        }
        match read_summary(&task) {
            Ok(r) => runs.push(r),
            Err(e) => {
                analysis_failures.push((task.index, e.to_string()));
                missing.push(task.index);
            }
        }
    }
    if runs.is_empty() {
        return Err(SweepError::NothingToAggregate { root: m.root.clone() });
    }
    let table = aggregate_runs(m, &runs, missing);
    let files = write_tables(m, &table, &runs, &aggregate_dir(m))?;
    Ok(AggregateReport { table, files, analysis_failures, interrupted: false })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest() -> Manifest {
        Manifest::parse("out='/r'\n[axes]\naspect_ratio=[2.0,5.0]\nseed=[1,2,3]", "m".as_ref(), "/".as_ref(), "m", None)
            .unwrap()
    }

    fn row(index: usize, ar: f64, seed: i64, measures: &[(&str, f64)]) -> RunRow {
        RunRow {
            index,
            params: [
                ("aspect_ratio".to_string(), serde_json::json!(ar)),
                ("seed".to_string(), serde_json::json!(seed)),
            ]
            .into_iter()
            .collect(),
            measures: measures.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        }
    }

    #[test]
    fn single_value_has_no_std_and_empty_input_no_stat() {
        assert_eq!(Stat::of(&[3.0]), Some(Stat { mean: 3.0, std: None, count: 1 }));
        assert_eq!(Stat::of(&[]), None);
    }

    #[test]
    fn groups_by_non_seed_axes_with_per_measure_counts() {
        let m = manifest();
        let runs = vec![
            row(4, 5.0, 2, &[("tau", 10.0)]),
            row(0, 2.0, 1, &[("tau", 1.0), ("h0", 0.5)]),
            row(1, 2.0, 2, &[("tau", 3.0)]),
            row(3, 5.0, 1, &[("tau", 14.0), ("h0", 0.25)]),
        ];
        let t = aggregate_runs(&m, &runs, vec![2, 5]);
        assert_eq!(t.measures, ["h0", "tau"]);
        assert_eq!(t.groups.len(), 2);
        assert_eq!(t.groups[0].param_f64("aspect_ratio"), Some(2.0));
        assert_eq!(t.groups[0].tasks, [0, 1]);
        let tau = &t.groups[0].stats["tau"];
        assert_eq!((tau.mean, tau.count), (2.0, 2));
        assert!((tau.std.unwrap() - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(t.groups[1].stats["h0"].count, 1);
        assert_eq!(t.series("aspect_ratio", "tau").iter().map(|s| s.1).collect::<Vec<_>>(), [2.0, 12.0]);
        let csv = aggregate_csv(&t);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "aspect_ratio,n_runs,h0.mean,h0.std,h0.count,tau.mean,tau.std,tau.count");
        assert_eq!(lines[2], "5.0,2,0.25,,1,12,2.8284271247461903,2");
    }

    #[test]
    fn aggregate_json_round_trips() {
        let m = manifest();
        let t = aggregate_runs(&m, &[row(0, 2.0, 1, &[("a.b", 1.5)]), row(1, 2.0, 2, &[("a.b", 2.5)])], vec![]);
        let d = tempfile::tempdir().unwrap();
        let files = write_tables(&m, &t, &[], d.path()).unwrap();
        assert_eq!(AggregateTable::load(&files[1]).unwrap(), t);
    }

    #[test]
    fn csv_fields_with_commas_are_quoted() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
