//! The lineage (family tree) of a colony, validated as a forest.
//!
//! Two sources:
//! - the simulation's lineage CSV, header
//!   `cell_id,parent_id,birth_time,division_time,generation,growth_rate`
//!   (`parent_id` empty for a founder, `division_time` empty for a cell still
//!   alive or removed — death or outflow, in the optional `removal_time`,
//!   `removal_reason` columns; columns in any order, extra columns ignored);
//! - the `id`/`parent` columns of rod tables ([`Lineage::from_snapshots`]).
//!
//! Validation: ids unique, every parent present (or, for rod tables, optionally
//! added as an implicit founder), no cycles. Node depth = number of divisions
//! from its root (founders have depth 0).

use crate::snapshot::Snapshot;
use crate::table::TableError;
use std::collections::HashMap;
use std::path::Path;

/// One row of the simulation's lineage CSV (colony-format's row). Fields a rod table cannot
/// give are `None`.
pub use colony_format::LineageRow as LineageRecord;

/// Why a lineage was rejected. `origin` is a file name or "rod table"; `line`
/// is the 1-based CSV line when known.
#[derive(Debug, thiserror::Error)]
pub enum LineageError {
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{origin}{}: cell id {id} appears twice", at(*line))]
    DuplicateId { origin: String, line: Option<usize>, id: u64 },
    #[error("{origin}{}: cell {id} names parent {parent}, which is not in the lineage", at(*line))]
    MissingParent { origin: String, line: Option<usize>, id: u64, parent: u64 },
    #[error("{origin}: the lineage has a cycle through cells {ids:?}")]
    Cycle { origin: String, ids: Vec<u64> },
    #[error("{origin}: cell {id} has parent {first:?} in one frame and {second:?} in another")]
    InconsistentParent { origin: String, id: u64, first: Option<u64>, second: Option<u64> },
    #[error("{origin}: rod {rod} of the frame at time {time} has no id (the table needs an `id` column)")]
    MissingId { origin: String, rod: usize, time: f64 },
}

fn at(line: Option<usize>) -> String {
    line.map(|l| format!(": line {l}")).unwrap_or_default()
}

/// What to do with a parent id that is not itself a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MissingParents {
    /// Reject the lineage (right for the simulation's complete lineage file).
    Error,
    /// Add the parent as an implicit founder (right for a rod table whose
    /// first frame shows cells whose mothers divided before recording began).
    AddFounders,
}

/// A validated forest of cells. Nodes are indexed 0..len() in input order
/// (implicit founders appended at the end).
#[derive(Clone, Debug)]
pub struct Lineage {
    records: Vec<LineageRecord>,
    parent: Vec<Option<u32>>,
    depth: Vec<u32>,
    index: HashMap<u64, u32>,
}

impl Lineage {
    /// Validates records (duplicate ids, missing parents, cycles).
    /// `lines[k]` (if given) is the CSV line of record k, for error messages.
    pub fn from_records(
        mut records: Vec<LineageRecord>,
        missing: MissingParents,
        origin: &str,
        lines: Option<&[usize]>,
    ) -> Result<Self, LineageError> {
        let line = |k: usize| lines.and_then(|l| l.get(k).copied());
        let mut index = HashMap::with_capacity(records.len());
        for (k, r) in records.iter().enumerate() {
            if index.insert(r.cell_id, k as u32).is_some() {
                return Err(LineageError::DuplicateId { origin: origin.into(), line: line(k), id: r.cell_id });
            }
        }
        let n_given = records.len();
        for k in 0..n_given {
            let Some(p) = records[k].parent_id else { continue };
            if index.contains_key(&p) {
                continue;
            }
            match missing {
                MissingParents::Error => {
                    return Err(LineageError::MissingParent {
                        origin: origin.into(),
                        line: line(k),
                        id: records[k].cell_id,
                        parent: p,
                    })
                }
                MissingParents::AddFounders => {
                    index.insert(p, records.len() as u32);
                    records.push(LineageRecord::new(p, None));
                }
            }
        }
        let parent: Vec<Option<u32>> = records.iter().map(|r| r.parent_id.map(|p| index[&p])).collect();
        let depth = depths(&parent).map_err(|cycle| LineageError::Cycle {
            origin: origin.into(),
            ids: cycle.iter().map(|&k| records[k as usize].cell_id).collect(),
        })?;
        Ok(Lineage { records, parent, depth, index })
    }

    /// Builds the lineage from the `id` and `parent` of the rods of all frames
    /// (a cell seen in several frames must name the same parent each time).
    pub fn from_snapshots(frames: &[Snapshot], missing: MissingParents) -> Result<Self, LineageError> {
        let origin = "rod table";
        let mut seen: HashMap<u64, Option<u64>> = HashMap::new();
        let mut recs = Vec::new();
        for f in frames {
            for (k, r) in f.rods.iter().enumerate() {
                let id = r.id.ok_or(LineageError::MissingId { origin: origin.into(), rod: k, time: f.time })?;
                match seen.get(&id) {
                    None => {
                        seen.insert(id, r.parent);
                        recs.push(LineageRecord::new(id, r.parent));
                    }
                    Some(&p) if p != r.parent => {
                        return Err(LineageError::InconsistentParent {
                            origin: origin.into(),
                            id,
                            first: p,
                            second: r.parent,
                        })
                    }
                    Some(_) => {}
                }
            }
        }
        Self::from_records(recs, missing, origin, None)
    }

    pub fn len(&self) -> usize {
        self.records.len()
    }
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }
    /// Node index of a cell id.
    pub fn node(&self, id: u64) -> Option<usize> {
        self.index.get(&id).map(|&k| k as usize)
    }
    /// Parent node of node `k` (`None` for a root).
    pub fn parent(&self, k: usize) -> Option<usize> {
        self.parent[k].map(|p| p as usize)
    }
    /// Divisions from the root of node `k`'s tree down to `k`.
    pub fn depth(&self, k: usize) -> u32 {
        self.depth[k]
    }
    pub fn record(&self, k: usize) -> &LineageRecord {
        &self.records[k]
    }
    pub fn records(&self) -> &[LineageRecord] {
        &self.records
    }
    /// Nodes ordered so that every parent comes before its children (by depth,
    /// then index).
    pub fn topological_order(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.len()).collect();
        order.sort_by_key(|&k| (self.depth[k], k));
        order
    }
}

/// Depth of every node following parent pointers, or the nodes of a cycle.
/// Each node is walked once (path to the first node of known depth), so O(n).
fn depths(parent: &[Option<u32>]) -> Result<Vec<u32>, Vec<u32>> {
    const UNKNOWN: u32 = u32::MAX;
    const ON_PATH: u32 = u32::MAX - 1;
    let mut depth = vec![UNKNOWN; parent.len()];
    let mut path = Vec::new();
    for start in 0..parent.len() {
        let mut k = start as u32;
        let mut base;
        loop {
            match depth[k as usize] {
                UNKNOWN => {
                    depth[k as usize] = ON_PATH;
                    path.push(k);
                    match parent[k as usize] {
                        Some(p) => k = p,
                        None => {
                            base = 0;
                            break;
                        }
                    }
                }
                ON_PATH => {
                    let pos = path.iter().position(|&q| q == k).unwrap_or(0);
                    return Err(path[pos..].to_vec());
                }
                d => {
                    base = d + 1;
                    break;
                }
            }
        }
        // `path` runs child → ancestor; the last element is the root or sits just below a known node.
        while let Some(q) = path.pop() {
            depth[q as usize] = base;
            base += 1;
        }
    }
    Ok(depth)
}

/// Reads the simulation's lineage CSV from a file.
pub fn read_lineage_csv(path: &Path) -> Result<Lineage, LineageError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TableError::Io { file: file.clone(), source })?;
    parse_lineage_csv(&text, &file)
}

/// Parses lineage CSV text (`file` names it in errors). Required columns:
/// `cell_id`, `parent_id`; optional: `birth_time`, `division_time`,
/// `generation`, `growth_rate`. An empty table (header only) is allowed and
/// gives an empty lineage.
///
/// # Example
/// ```
/// use colony_analysis::lineage::parse_lineage_csv;
/// let text = "cell_id,parent_id,birth_time,division_time,generation,growth_rate\n\
///             0,,0,1.0,0,1.0\n1,0,1.0,,1,0.9\n2,0,1.0,,1,1.1\n";
/// let lin = parse_lineage_csv(text, "lineage.csv").unwrap();
/// assert_eq!(lin.depth(lin.node(2).unwrap()), 1);
/// assert!(parse_lineage_csv("cell_id,parent_id\n1,7\n", "lineage.csv").is_err());
/// ```
pub fn parse_lineage_csv(text: &str, file: &str) -> Result<Lineage, LineageError> {
    let (out, lines) = colony_format::lineage::parse_csv(text, file)?;
    Lineage::from_records(out, MissingParents::Error, file, Some(&lines))
}
