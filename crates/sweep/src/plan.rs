//! Expansion of a manifest into numbered tasks (the cartesian product of the axes).

use crate::error::SweepError;
use crate::manifest::{set_dotted, Manifest};
use std::path::PathBuf;

/// One colony of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// Position in the cartesian product, `0..n_tasks`; also the SLURM array index.
    pub index: usize,
    /// The axis values of this task, in axis order.
    pub params: Vec<(String, toml::Value)>,
    /// The full colony config: the base table with the axis values set.
    pub config: toml::Table,
    /// The task's directory, `root/tasks/<index, zero-padded>`.
    pub dir: PathBuf,
}

impl Task {
    /// The config as TOML text, exactly as written to `config.toml` (its hash identifies the task's inputs).
    pub fn config_text(&self) -> String {
        toml::to_string(&self.config).expect("a toml::Table always serializes")
    }
}

/// Number of tasks: the product of the axis lengths (1 for a manifest without axes).
pub fn n_tasks(m: &Manifest) -> usize {
    m.axes.iter().map(|a| a.values.len()).product()
}

/// The task with number `index`.
///
/// Numbering is mixed-radix over the axes in their (sorted) order with the last axis varying fastest:
/// `index = sum_j i_j * prod_{k>j} n_k`, where `i_j` is the position of the value on axis `j`. It depends only
/// on the axis names and value lists, so it is stable across runs, machines and SLURM array tasks.
///
/// # Example
/// ```
/// use colony_sweep::{Manifest, plan};
/// let m = Manifest::parse("out='/o'\n[axes]\naspect_ratio=[2.0,5.0]\nseed=[1,2,3]",
///     "m".as_ref(), "/".as_ref(), "m", None).unwrap();
/// let t = plan::task(&m, 4).unwrap(); // aspect_ratio index 1, seed index 1
/// assert_eq!(t.params[0].1.as_float(), Some(5.0));
/// assert_eq!(t.params[1].1.as_integer(), Some(2));
/// assert!(t.dir.ends_with("tasks/0004"));
/// ```
pub fn task(m: &Manifest, index: usize) -> Result<Task, SweepError> {
    let n = n_tasks(m);
    if index >= n {
        return Err(SweepError::IndexOutOfRange { index, n_tasks: n });
    }
    let mut rest = index;
    let mut params = vec![(String::new(), toml::Value::Boolean(false)); m.axes.len()];
    for (j, axis) in m.axes.iter().enumerate().rev() {
        let len = axis.values.len();
        params[j] = (axis.key.clone(), axis.values[rest % len].clone());
        rest /= len;
    }
    let mut config = m.base.clone();
    for (k, v) in &params {
        set_dotted(&mut config, k, v.clone())?;
    }
    let dir = colony_format::layout::task_dir(&m.root, index, n);
    Ok(Task { index, params, config, dir })
}

/// All tasks in index order.
pub fn expand(m: &Manifest) -> Result<Vec<Task>, SweepError> {
    (0..n_tasks(m)).map(|i| task(m, i)).collect()
}

/// A value as shown in tables and CSV: strings bare, everything else as TOML writes it.
pub fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The task table printed by `colony sweep plan`: index, one column per axis, directory relative to the root.
pub fn format_table(m: &Manifest, tasks: &[Task]) -> String {
    let mut rows: Vec<Vec<String>> = Vec::with_capacity(tasks.len() + 1);
    let mut header = vec!["index".to_string()];
    header.extend(m.axes.iter().map(|a| a.key.clone()));
    header.push("dir".into());
    rows.push(header);
    for t in tasks {
        let mut r = vec![t.index.to_string()];
        r.extend(t.params.iter().map(|(_, v)| value_label(v)));
        r.push(t.dir.strip_prefix(&m.root).unwrap_or(&t.dir).display().to_string());
        rows.push(r);
    }
    let ncol = rows[0].len();
    let widths: Vec<usize> = (0..ncol).map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0)).collect();
    let mut out = String::new();
    for r in &rows {
        let line: Vec<String> = r.iter().zip(&widths).map(|(s, w)| format!("{s:<w$}")).collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn manifest(text: &str) -> Manifest {
        Manifest::parse(text, Path::new("m"), Path::new("/r"), "m", None).unwrap()
    }

    #[test]
    fn expansion_is_the_full_cartesian_product_without_repeats() {
        let m = manifest("out='o'\n[axes]\na=[1,2,3]\nb=['x','y']\nc=[true,false]");
        let tasks = expand(&m).unwrap();
        assert_eq!(tasks.len(), 12);
        // Brute-force reference: every combination appears exactly once.
        let mut seen = std::collections::BTreeSet::new();
        for t in &tasks {
            seen.insert(t.config_text());
        }
        assert_eq!(seen.len(), 12);
        for a in 1..=3 {
            for b in ["x", "y"] {
                for c in [true, false] {
                    let want = format!("a = {a}\nb = \"{b}\"\nc = {c}\n");
                    assert!(seen.contains(&want), "missing {want}");
                }
            }
        }
        // The last axis varies fastest.
        assert_eq!(tasks[1].params[2].1.as_bool(), Some(false));
        assert_eq!(tasks[2].params[1].1.as_str(), Some("y"));
    }

    #[test]
    fn dotted_axes_write_nested_config_and_base_is_kept() {
        let m = manifest("out='o'\n[base]\nmax_cells=50\n[base.sim]\nk=1\n[axes]\n'sim.dt'=[0.5]");
        let t = task(&m, 0).unwrap();
        assert_eq!(t.config["max_cells"].as_integer(), Some(50));
        assert_eq!(t.config["sim"]["k"].as_integer(), Some(1));
        assert_eq!(t.config["sim"]["dt"].as_float(), Some(0.5));
    }

    #[test]
    fn no_axes_is_one_task_and_out_of_range_is_an_error() {
        let m = manifest("out='o'\n[base]\nseed=1");
        assert_eq!(n_tasks(&m), 1);
        assert!(matches!(task(&m, 1), Err(SweepError::IndexOutOfRange { index: 1, n_tasks: 1 })));
    }

    #[test]
    fn table_lists_every_task_with_its_values() {
        let m = manifest("out='o'\n[axes]\naspect_ratio=[2.0,10.0]\nseed=[7]");
        let table = format_table(&m, &expand(&m).unwrap());
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines[0].split_whitespace().collect::<Vec<_>>(), ["index", "aspect_ratio", "seed", "dir"]);
        assert_eq!(lines[2].split_whitespace().collect::<Vec<_>>(), ["1", "10.0", "7", "tasks/0001"]);
    }
}
